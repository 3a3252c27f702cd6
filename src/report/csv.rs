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
pub fn write_timeseries(res: &RunResult, path: &Path) -> Result<()> {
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
    let mut out = String::with_capacity(ks.len() * 38 * 12);
    for k in ks {
        let row = row(res, k);
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            push_display(&mut out, *v);
        }
        out.push('\n');
    }
    out
}

/// Appends `v` exactly as `format!("{v}")` writes it (the shortest digits that read back as
/// `v`, positional, no exponent), from ryu's digits: the standard formatter took 80 % of the
/// time of writing the time series.
fn push_display(out: &mut String, v: f64) {
    if !v.is_finite() || v == 0.0 || halfway_possible(v) {
        let _ = write!(out, "{v}");
        return;
    }
    let mut buf = ryu::Buffer::new();
    let (digits, exp) = shortest_digits(buf.format_finite(v.abs()));
    if v < 0.0 {
        out.push('-');
    }
    // v = 0.d1 d2 ... dn × 10^exp.
    let n = digits.len() as i32;
    if exp <= 0 {
        out.push_str("0.");
        out.extend(std::iter::repeat_n('0', (-exp) as usize));
        out.push_str(&digits);
    } else if exp >= n {
        out.push_str(&digits);
        out.extend(std::iter::repeat_n('0', (exp - n) as usize));
    } else {
        out.push_str(&digits[..exp as usize]);
        out.push('.');
        out.push_str(&digits[exp as usize..]);
    }
}

/// Whether `v` may lie exactly halfway between two shortest candidates, where ryu (ties to
/// even) and the standard formatter (ties away) choose differently: only when the exact decimal
/// expansion of `v` has at most 18 significant digits (a short dyadic fraction, or an integer
/// above 2^53), which a lower bound on that count excludes for almost every measured number.
fn halfway_possible(v: f64) -> bool {
    const LOG10_2: f64 = std::f64::consts::LOG10_2;
    const LOG10_5: f64 = 1.0 - std::f64::consts::LOG10_2;
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1u64 << 52) - 1);
    let (mut m, mut e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1u64 << 52), biased - 1075)
    };
    let zeros = m.trailing_zeros();
    m >>= zeros;
    e += zeros as i32;
    // v = m × 2^e with m odd, of `bits_m` bits: its exact decimal expansion has at least
    // 1 + floor(lower) significant digits.
    let bits_m = (64 - m.leading_zeros()) as i32;
    let lower = if e >= 0 {
        f64::from(bits_m - 1 + e) * LOG10_2
    } else {
        f64::from(bits_m - 1) * LOG10_2 + f64::from(-e) * LOG10_5
    };
    lower < 19.0
}

/// The significant digits (no leading or trailing zeros) of ryu's text of a positive number,
/// and the exponent `e` with value = 0.digits × 10^e.
fn shortest_digits(text: &str) -> (String, i32) {
    let (mantissa, e10) = match text.split_once('e') {
        Some((m, e)) => (m, e.parse::<i32>().expect("ryu writes an integer exponent")),
        None => (text, 0),
    };
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let all: String = int.chars().chain(frac.chars()).collect();
    let lead = all.len() - all.trim_start_matches('0').len();
    let digits = all.trim_start_matches('0').trim_end_matches('0').to_string();
    (digits, int.len() as i32 - lead as i32 + e10)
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

#[cfg(test)]
mod tests {
    use super::push_display;

    fn shown(v: f64) -> String {
        let mut s = String::new();
        push_display(&mut s, v);
        s
    }

    #[test]
    fn numbers_are_written_as_the_standard_formatter_writes_them() {
        let edge = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            0.2 + 0.1,
            1e-7,
            -1.5e-12,
            123456.789,
            1e15,
            1e16,
            1e21,
            1.7976931348623157e308,
            5e-324,
            2.2250738585072014e-308,
            0.001,
            100.0,
            12.5,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            // Exactly halfway between 1658206780088562.2 and .3 (ryu alone writes .2).
            f64::from_bits(0x4317_9085_685d_83c9),
            9007199254740993.0,
            0.25,
            0.375,
        ];
        for v in edge {
            assert_eq!(shown(v), format!("{v}"), "{v:e}");
        }
        // A deterministic spread of bit patterns over the whole range.
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..200_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = f64::from_bits(x);
            assert_eq!(shown(v), format!("{v}"), "bits {x:#x}");
            // And in the range of measured numbers (1e-6 to 1e4, either sign).
            let scale = 10f64.powi((x % 11) as i32 - 6);
            let m = (x >> 11) as f64 / (1u64 << 53) as f64 * scale;
            let m = if x & 1 == 0 { m } else { -m };
            assert_eq!(shown(m), format!("{m}"), "{m:e}");
        }
    }
}
