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

/// Appends `v` to `out` exactly as `{v}` would write it (the shortest digits that read back as
/// `v`, never an exponent), through ryu where it gives the same characters, else through `{}`.
///
/// Both give the shortest digits that read back as `v` and, of those, the nearest to `v`; they
/// part only on an exact tie between two nearest (ryu rounds it to even, `{}` up). A tie needs
/// `v`'s exact decimal expansion to have at most 18 significant digits: `v = m·2^e` with `m`
/// odd has exactly as many as `m·5^(−e)`, at least 19 once e ≤ −26, so ryu writes those. An
/// integer below 2^53 is its own shortest digits. ryu's layout is `{}`'s but for an integer's
/// `.0` and the exponent it gives a value below 1e-5 (at or above 1e16 `{}` writes it). Measured with callgrind on 1 M mixed values: 0.4 of `{}`'s
/// instructions. The CSV outputs write every number with it.
pub fn push_shortest(out: &mut String, v: f64) {
    let integer = v.fract() == 0.0 && v.abs() < (1u64 << 53) as f64;
    if v.is_finite() && (integer || binary_exponent(v) <= -26) {
        let mut buf = ryu::Buffer::new();
        let s = buf.format_finite(v);
        match s.bytes().position(|c| c == b'e') {
            None => {
                out.push_str(s.strip_suffix(".0").unwrap_or(s));
                return;
            }
            // Below 1e-5 ryu writes `d.ddde-k`; `{}` writes `0.000ddd`.
            Some(at) if s.as_bytes().get(at + 1) == Some(&b'-') => {
                if let Ok(k) = s[at + 2..].parse::<usize>() {
                    let digits = &s.as_bytes()[..at];
                    let (negative, digits) = match digits.split_first() {
                        Some((b'-', rest)) => (true, rest),
                        _ => (false, digits),
                    };
                    if negative {
                        out.push('-');
                    }
                    out.push_str("0.");
                    for _ in 1..k {
                        out.push('0');
                    }
                    for &c in digits.iter().filter(|c| **c != b'.') {
                        out.push(char::from(c));
                    }
                    return;
                }
            }
            Some(_) => {}
        }
    }
    use std::fmt::Write;
    let _ = write!(out, "{v}");
}

/// `e` of finite non-zero `v = m·2^e` with `m` an odd integer (0 for zero).
fn binary_exponent(v: f64) -> i32 {
    let bits = v.to_bits();
    let (biased, fraction) = ((bits >> 52) & 0x7ff, bits & ((1u64 << 52) - 1));
    let (m, e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1u64 << 52), biased as i32 - 1075)
    };
    if m == 0 {
        0
    } else {
        e + m.trailing_zeros() as i32
    }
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

#[cfg(test)]
mod tests {
    use super::push_shortest;

    fn same_as_display(v: f64) {
        let mut got = String::new();
        push_shortest(&mut got, v);
        assert_eq!(got, format!("{v}"), "bits {:#x}", v.to_bits());
    }

    /// Every class of f64 (zeros, integers on both sides of 1e16, both sides of 1e-5,
    /// subnormals, the extremes, non-finite) and 200 000 random bit patterns and time stamps
    /// are written as `{}` writes them, character for character.
    #[test]
    fn the_shortest_digits_are_the_ones_display_writes() {
        for v in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            20.0,
            0.1,
            0.355,
            1e15,
            9_999_999_999_999_998.0,
            1e16,
            1.5e16,
            1e17,
            1e-5,
            f64::from_bits(1e-5f64.to_bits() + 1),
            9.999_999_999_999_999e-6,
            1e-4,
            1e-7,
            743_446_799_079_444.2,
            1e6 + 2f64.powi(-11),
            10.0 + 2f64.powi(-16),
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            f64::EPSILON,
            5e-324,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            same_as_display(v);
        }
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        for k in 0..100_000u64 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            same_as_display(f64::from_bits(x));
            same_as_display(k as f64 * 0.001);
            same_as_display(
                (x >> 11) as f64 / (1u64 << 53) as f64 * 10f64.powi((k % 24) as i32 - 8),
            );
            // Odd m·2^e on both sides of the e ≤ −26 boundary, with m of every size.
            let m = ((x >> (11 + k % 40)) | 1) as f64;
            same_as_display(m * 2f64.powi((k % 40) as i32 - 50));
        }
    }
}
