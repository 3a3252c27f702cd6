//! `timeseries.csv`: per sample, the analytic and the engine side by side.

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};
use crate::pipeline::RunResult;

const HEADER: &str = "t_s,ref_x_m,ref_y_m,ref_theta_rad,eng_x_m,eng_y_m,eng_theta_rad,ref_v_mps,eng_v_mps,ref_omega_radps,eng_omega_radps,ref_omega_dot_radps2,tau1_ff_nm,tau2_ff_nm,tau1_eng_nm,tau2_eng_nm,n1_pred_n,n2_pred_n,nc_pred_n,n1_eng_n,n2_eng_n,nc_eng_n,eta1_pred,eta2_pred,eta1_eng,eta2_eng,slip1_mps,slip2_mps,slip_ratio1,slip_ratio2,long1_pred_n,long2_pred_n,long1_eng_n,long2_eng_n,lat1_pred_n,lat2_pred_n,lat1_eng_n,lat2_eng_n";

/// Writes the time series.
pub fn write_timeseries(res: &RunResult, path: &Path) -> Result<()> {
    let f = std::fs::File::create(path).map_err(|e| Error::write(path, e))?;
    let mut w = std::io::BufWriter::new(f);
    let io = |e: std::io::Error| Error::write(path, e);
    writeln!(w, "{HEADER}").map_err(io)?;
    let r = &res.analytic.reference.samples;
    let d = &res.analytic.prediction.samples;
    let e = &res.engine.steps;
    for k in 0..e.len().min(r.len()).min(d.len()) {
        let (r, d, e) = (&r[k], &d[k], &e[k]);
        let row = [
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
        ];
        let line: Vec<String> = row.iter().map(|v| format!("{v}")).collect();
        writeln!(w, "{}", line.join(",")).map_err(io)?;
    }
    w.flush().map_err(io)
}
