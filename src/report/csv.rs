//! The CSV files: `timeseries.csv` (per sample, the analytic and the engine side by side), and
//! `cosim path`'s sampled reference and its marked points.

use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::pipeline::RunResult;
use crate::trajectory::{PathFeature, Reference};

const HEADER: &str = "t_s,ref_x_m,ref_y_m,ref_theta_rad,eng_x_m,eng_y_m,eng_theta_rad,ref_v_mps,eng_v_mps,ref_omega_radps,eng_omega_radps,ref_omega_dot_radps2,tau1_ff_nm,tau2_ff_nm,tau1_eng_nm,tau2_eng_nm,n1_pred_n,n2_pred_n,nc_pred_n,n1_eng_n,n2_eng_n,nc_eng_n,eta1_pred,eta2_pred,eta1_eng,eta2_eng,slip1_mps,slip2_mps,slip_ratio1,slip_ratio2,long1_pred_n,long2_pred_n,long1_eng_n,long2_eng_n,lat1_pred_n,lat2_pred_n,lat1_eng_n,lat2_eng_n";

/// Rows formatted per chunk, one chunk per task (both cores share them).
const ROWS_PER_CHUNK: usize = 4096;

/// Writes the time series: the rows are formatted in chunks on all cores and written in order
/// (the bytes do not depend on the number of cores).
pub(super) fn write_timeseries(res: &RunResult, path: &Path) -> Result<()> {
    let f = std::fs::File::create(path).map_err(|e| Error::write(path, e))?;
    let mut w = std::io::BufWriter::new(f);
    let io = |e: std::io::Error| Error::write(path, e);
    writeln!(w, "{HEADER}").map_err(io)?;
    let e = &res.engine.steps;
    let n = e
        .len()
        .min(res.analytic.reference.samples.len())
        .min(res.analytic.prediction.samples.len());
    let starts: Vec<usize> = (0..n).step_by(ROWS_PER_CHUNK).collect();
    let chunks: Vec<String> = starts
        .par_iter()
        .map(|&k0| format_rows(res, k0..(k0 + ROWS_PER_CHUNK).min(n)))
        .collect();
    for c in &chunks {
        w.write_all(c.as_bytes()).map_err(io)?;
    }
    w.flush().map_err(io)
}

/// The rows `ks`, each ending in a newline.
fn format_rows(res: &RunResult, ks: std::ops::Range<usize>) -> String {
    let mut out = String::with_capacity(ks.len() * 38 * 20);
    for k in ks {
        let row = row(res, k);
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            let _ = write!(out, "{v}");
        }
        out.push('\n');
    }
    out
}

/// The values of row `k`, in [`HEADER`]'s order.
fn row(res: &RunResult, k: usize) -> [f64; 38] {
    let r = &res.analytic.reference.samples[k];
    let d = &res.analytic.prediction.samples[k];
    let e = &res.engine.steps[k];
    [
        r.t_s,
        r.x_m,
        r.y_m,
        r.theta_rad,
        e.position_m[0],
        e.position_m[1],
        e.theta_rad,
        r.v_mps,
        e.v_mps,
        r.omega_radps,
        e.omega_radps,
        r.omega_dot_radps2,
        d.tau_nm[0],
        d.tau_nm[1],
        e.tau_applied_nm[0],
        e.tau_applied_nm[1],
        d.normal_n[0],
        d.normal_n[1],
        d.normal_n[2],
        e.normal_n[0],
        e.normal_n[1],
        e.normal_n[2],
        d.eta[0],
        d.eta[1],
        e.eta[0],
        e.eta[1],
        e.slip_speed_mps[0],
        e.slip_speed_mps[1],
        e.slip_ratio[0],
        e.slip_ratio[1],
        d.longitudinal_n[0],
        d.longitudinal_n[1],
        e.friction_longitudinal_n[0],
        e.friction_longitudinal_n[1],
        d.lateral_n[0],
        d.lateral_n[1],
        e.friction_lateral_n[0],
        e.friction_lateral_n[1],
    ]
}

/// The header of [`reference_csv`].
const REFERENCE_HEADER: &str = "t_s,s_m,x_m,y_m,theta_rad,kappa_1pm,dkappa_ds_1pm2,v_mps,v_dot_mps2,omega_radps,omega_dot_radps2";

/// The sampled reference as CSV: a header and one row per sample, every line ending in a newline.
pub(crate) fn reference_csv(reference: &Reference) -> String {
    let mut text = format!("{REFERENCE_HEADER}\n");
    for r in &reference.samples {
        let _ = writeln!(
            text,
            "{},{},{},{},{},{},{},{},{},{},{}",
            r.t_s,
            r.s_m,
            r.x_m,
            r.y_m,
            r.theta_rad,
            r.kappa_1pm,
            r.dkappa_ds_1pm2,
            r.v_mps,
            r.v_dot_mps2,
            r.omega_radps,
            r.omega_dot_radps2
        );
    }
    text
}

/// The header of [`features_csv`].
const FEATURES_HEADER: &str =
    "label,kind,t_s,s_m,x_m,y_m,radius_m,kappa_1pm,heading_rate_sign_change";

/// The marked points as CSV: a header and one row per point (the kind in its Rust name, an empty
/// radius where κ = 0), every line ending in a newline.
pub(crate) fn features_csv(features: &[PathFeature]) -> String {
    let mut text = format!("{FEATURES_HEADER}\n");
    for f in features {
        let _ = writeln!(
            text,
            "{},{:?},{},{},{},{},{},{},{}",
            f.label,
            f.kind,
            f.t_s,
            f.s_m,
            f.x_m,
            f.y_m,
            f.radius_m.map_or(String::new(), |r| r.to_string()),
            f.kappa_1pm,
            f.heading_rate_sign_change
        );
    }
    text
}

/// The profile table: one row per grid point.
pub(crate) fn profile_csv(f: &crate::pipeline::FastestProfile) -> String {
    let mut text = String::from("s_m,t_s,v_mps,a_mps2,omega_radps,eta_left,eta_right,binds\n");
    for (p, n) in f.points.iter().zip(&f.timing.nodes) {
        let _ = writeln!(
            text,
            "{},{},{},{},{},{},{},{}",
            p.s_m,
            n.t_s,
            p.v_mps,
            p.a_mps2,
            p.omega_radps,
            p.eta[0],
            p.eta[1],
            p.binds.name()
        );
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::PathFeatureKind;

    fn feature(label: &str, radius_m: Option<f64>) -> PathFeature {
        PathFeature {
            kind: PathFeatureKind::CurvatureExtremum,
            label: label.into(),
            s_m: 1.5,
            t_s: 2.0,
            x_m: 0.25,
            y_m: -1.0,
            radius_m,
            kappa_1pm: 0.5,
            heading_rate_sign_change: false,
        }
    }

    #[test]
    fn features_rows_follow_the_header_with_an_empty_radius_on_a_straight() {
        let text = features_csv(&[feature("E1", Some(2.0)), feature("E2", None)]);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], FEATURES_HEADER);
        assert_eq!(lines[1], "E1,CurvatureExtremum,2,1.5,0.25,-1,2,0.5,false");
        assert_eq!(lines[2], "E2,CurvatureExtremum,2,1.5,0.25,-1,,0.5,false");
        assert_eq!(lines.len(), 3);
        assert!(text.ends_with('\n'));
    }

    #[test]
    fn reference_rows_have_as_many_fields_as_the_header() {
        let spec = crate::trajectory::TrajectorySpec::parse(
            std::path::Path::new("test.toml"),
            "points_m = [[0.0, 0.0], [1.0, 0.0], [2.0, 1.0], [3.0, 1.0]]\n",
        )
        .unwrap();
        let reference = crate::trajectory::build_reference(&spec).unwrap();
        let text = reference_csv(&reference);
        let fields = REFERENCE_HEADER.split(',').count();
        assert_eq!(text.lines().count(), reference.samples.len() + 1);
        assert!(text.lines().all(|l| l.split(',').count() == fields));
        let first = text.lines().nth(1).unwrap();
        assert!(first.starts_with("0,0,0,0,"), "{first}");
    }
}
