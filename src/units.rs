//! Numbers in messages and their bounds: how a value is written for a person, and the check
//! that a field lies in its range. Used by every layer that reads input; depends on nothing but
//! the error type.

use crate::error::FieldError;

/// A number written for a message: plain when moderate, in scientific notation when extreme.
pub fn fmt_num(v: f64) -> String {
    if v == 0.0 || (v.is_finite() && (1e-3..1e6).contains(&v.abs())) {
        // At most 6 decimals, trailing zeros dropped: 0.355, 647.805426, 20.
        let s = format!("{v:.6}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.3e}")
    }
}

/// `v` as [`fmt_num`] writes it, with more digits where that would not read as less than `bound`
/// (0.0099999 against 0.01 is "0.0099999", not "0.01"); `v` at or above `bound` is [`fmt_num`]'s.
pub(crate) fn fmt_num_below(v: f64, bound: f64) -> String {
    let reads_below = |s: &String| s.parse::<f64>().is_ok_and(|p| p < bound);
    let shown = fmt_num(v);
    if v >= bound || !v.is_finite() || reads_below(&shown) {
        return shown;
    }
    let fixed = v == 0.0 || (1e-3..1e6).contains(&v.abs());
    (7..=17)
        .map(|digits| {
            if fixed {
                let s = format!("{v:.digits$}");
                s.trim_end_matches('0').trim_end_matches('.').to_string()
            } else {
                format!("{v:.digits$e}", digits = digits - 3)
            }
        })
        .find(reads_below)
        .unwrap_or_else(|| v.to_string())
}

/// `v` must be finite and within [lo, hi].
pub fn within(field: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<(), FieldError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(FieldError::new(
            field,
            format!(
                "must be a finite number in [{}, {}]{}{unit}, got {}",
                fmt_num(lo),
                fmt_num(hi),
                if unit.is_empty() { "" } else { " " },
                fmt_num(v)
            ),
        ))
    }
}
