//! The CSV files: `timeseries.csv` (per sample, the analytic and the engine side by side), and
//! `cosim path`'s sampled reference and its marked points.

use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

use crate::dynamics::DynSample;
use crate::engine::EngineStep;
use crate::error::{Error, Result};
use crate::pipeline::{Observer, RunResult};
use crate::trajectory::{PathFeature, Reference, Sample};

const HEADER: &str = "t_s,ref_x_m,ref_y_m,ref_theta_rad,eng_x_m,eng_y_m,eng_theta_rad,ref_v_mps,eng_v_mps,ref_omega_radps,eng_omega_radps,ref_omega_dot_radps2,tau1_ff_nm,tau2_ff_nm,tau1_eng_nm,tau2_eng_nm,n1_pred_n,n2_pred_n,nc_pred_n,n1_eng_n,n2_eng_n,nc_eng_n,eta1_pred,eta2_pred,eta1_eng,eta2_eng,slip1_mps,slip2_mps,slip_ratio1,slip_ratio2,long1_pred_n,long2_pred_n,long1_eng_n,long2_eng_n,lat1_pred_n,lat2_pred_n,lat1_eng_n,lat2_eng_n";

/// Rows per chunk sent to the writer.
const ROWS_PER_CHUNK: usize = 4096;

/// Writes the time series of the kept samples of `res` (every sample of a run up to
/// [`MAX_KEPT_SAMPLES`](crate::series::MAX_KEPT_SAMPLES); a run streams its own with
/// [`stream_timeseries`]).
pub(super) fn write_timeseries(res: &RunResult, path: &Path) -> Result<()> {
    let e = &res.engine.steps;
    let a = &res.analytic;
    let rows = a
        .reference
        .samples
        .iter()
        .zip(&a.prediction.samples)
        .zip(e)
        .map(|((r, d), e)| row(r, d, e));
    let rows: Vec<[f64; COLUMNS]> = rows.collect();
    write_rows(path, rows.chunks(ROWS_PER_CHUNK))
}

/// Chunks of rows on their way to the writer at most: the memory of a streamed time series.
const CHUNKS_IN_FLIGHT: usize = 4;

/// Runs `run` with an observer that streams every sample it is given to `path` as the time
/// series, formatted and written by a second thread while the run goes on (at most
/// [`CHUNKS_IN_FLIGHT`] chunks of [`ROWS_PER_CHUNK`] rows held); the run's error comes first,
/// then the writer's.
pub(crate) fn stream_timeseries<T>(
    path: &Path,
    run: impl FnOnce(&mut Observer<'_>) -> Result<T>,
) -> Result<T> {
    let (tx, rx) = std::sync::mpsc::sync_channel::<Vec<[f64; COLUMNS]>>(CHUNKS_IN_FLIGHT);
    std::thread::scope(|scope| {
        let writer = scope.spawn(move || write_rows(path, rx));
        let mut chunk = Vec::with_capacity(ROWS_PER_CHUNK);
        let ran = run(&mut |r, d, e| {
            chunk.push(row(r, d, e));
            if chunk.len() == ROWS_PER_CHUNK {
                let full = std::mem::replace(&mut chunk, Vec::with_capacity(ROWS_PER_CHUNK));
                // A closed channel: the writer failed, and says why below.
                tx.send(full)
                    .map_err(|_| Error::write(path, "the time-series writer stopped"))?;
            }
            Ok(())
        });
        if ran.is_ok() {
            let _ = tx.send(chunk);
        }
        drop(tx);
        let written = writer
            .join()
            .expect("the time-series writer does not panic");
        match (ran, written) {
            (Ok(v), Ok(())) => Ok(v),
            (Err(e), _) | (Ok(_), Err(e)) => Err(e),
        }
    })
}

/// The header, then each chunk of rows as it comes (from the run's channel, or stored).
fn write_rows<C: AsRef<[[f64; COLUMNS]]>>(
    path: &Path,
    rows: impl IntoIterator<Item = C>,
) -> Result<()> {
    let f = std::fs::File::create(path).map_err(|e| Error::write(path, e))?;
    let mut w = std::io::BufWriter::new(f);
    let io = |e: std::io::Error| Error::write(path, e);
    writeln!(w, "{HEADER}").map_err(io)?;
    let mut text = String::new();
    for chunk in rows {
        text.clear();
        format_rows(chunk.as_ref(), &mut text);
        w.write_all(text.as_bytes()).map_err(io)?;
    }
    w.flush().map_err(io)
}

/// Rows of the time series in CSV, each ending in a newline, appended to `out`.
fn format_rows(rows: &[[f64; COLUMNS]], out: &mut String) {
    for row in rows {
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            crate::units::push_shortest(out, *v);
        }
        out.push('\n');
    }
}

/// Columns of the time series.
const COLUMNS: usize = 38;

/// The values of one row, in [`HEADER`]'s order: the reference sample `r`, its prediction `d`
/// and the engine's step `e`.
fn row(r: &Sample, d: &DynSample, e: &EngineStep) -> [f64; COLUMNS] {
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

/// The sampled reference as CSV: a header and one row per sample (every one, kept or not), every
/// line ending in a newline.
pub(crate) fn reference_csv(reference: &Reference) -> String {
    let mut text = format!("{REFERENCE_HEADER}\n");
    for r in reference.stream() {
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
