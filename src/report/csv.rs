//! `timeseries.csv`: per sample, the analytic and the engine side by side.

use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::pipeline::RunResult;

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
