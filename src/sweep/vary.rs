//! The command line's `--vary NAME=A:B:STEP` (or `NAME=A,B,C`) read into the grid's axes.

#[cfg(test)]
use super::grid::Grid;
use super::grid::{Axis, MAX_GRID_POINTS, Param};
use crate::units::fmt_num;

/// Parses `speed=0.2:2.0:0.1` (start:stop:step, stop included, each value rounded to 1e-9) or
/// `mu=0.3,0.35,0.4`.
pub(crate) fn parse_axis(text: &str) -> std::result::Result<Axis, String> {
    let (name, spec) = text
        .split_once('=')
        .ok_or_else(|| format!("--vary {text}: expected NAME=A:B:STEP"))?;
    let param = Param::from_name(name.trim()).ok_or_else(|| {
        format!(
            "--vary {text}: unknown parameter '{}' (speed, mu, payload)",
            name.trim()
        )
    })?;
    let num = |s: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|_| format!("--vary {text}: '{s}' is not a number"))
            .and_then(|v| {
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(format!("--vary {text}: '{s}' is not finite"))
                }
            })
    };
    let values = if spec.contains(':') {
        let parts: Vec<&str> = spec.split(':').collect();
        let [a, b, step] = parts.as_slice() else {
            return Err(format!("--vary {text}: expected A:B:STEP"));
        };
        let (a, b, step) = (num(a)?, num(b)?, num(step)?);
        if step <= 0.0 || b < a {
            return Err(format!("--vary {text}: need A <= B and STEP > 0"));
        }
        // Counted in floating point first: a tiny STEP must not overflow the count.
        let n_f = ((b - a) / step + 1e-9).floor();
        if !(n_f.is_finite() && n_f < MAX_GRID_POINTS as f64) {
            return Err(format!(
                "--vary {text}: {} points on one axis, above the grid limit of {MAX_GRID_POINTS}",
                fmt_num(n_f + 1.0)
            ));
        }
        let n = n_f as usize;
        (0..=n)
            .map(|k| ((a + step * k as f64) * 1e9).round() / 1e9)
            .collect()
    } else {
        spec.split(',')
            .map(num)
            .collect::<std::result::Result<Vec<f64>, String>>()?
    };
    if values.is_empty() {
        return Err(format!("--vary {text}: no values"));
    }
    Ok(Axis { param, values })
}

/// Parses every `--vary`; at least one is needed.
pub(crate) fn parse_axes(vary: &[String]) -> std::result::Result<Vec<Axis>, String> {
    let axes: Vec<Axis> = vary
        .iter()
        .map(|v| parse_axis(v))
        .collect::<std::result::Result<_, _>>()?;
    if axes.is_empty() {
        return Err("give at least one --vary NAME=A:B:STEP".into());
    }
    Ok(axes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(text: &str) -> Axis {
        parse_axis(text).unwrap()
    }

    #[test]
    fn a_range_includes_its_stop_and_rounds_its_values() {
        let a = axis("speed=0.2:0.6:0.2");
        assert_eq!(a.param, Param::Speed);
        assert_eq!(a.values, vec![0.2, 0.4, 0.6]);
        // 0.1 * 3 is 0.30000000000000004 in floating point; the value is rounded to 1e-9.
        assert_eq!(axis("mu=0:0.3:0.1").values, vec![0.0, 0.1, 0.2, 0.3]);
        assert_eq!(axis("payload=1:1:0.5").values, vec![1.0]);
    }

    #[test]
    fn a_list_keeps_its_order_and_repeats() {
        let a = axis(" mu =0.4, 0.3,0.4");
        assert_eq!(a.param, Param::Mu);
        assert_eq!(a.values, vec![0.4, 0.3, 0.4]);
    }

    #[test]
    fn a_range_and_the_list_of_its_values_make_one_grid() {
        let range = Grid::new(vec![axis("speed=0.3:0.5:0.1")]).unwrap();
        let list = Grid::new(vec![axis("speed=0.3,0.4,0.5")]).unwrap();
        assert_eq!(range.id(), list.id());
    }

    #[test]
    fn bad_axes_are_refused_with_the_reason() {
        for (text, needle) in [
            ("speed", "expected NAME=A:B:STEP"),
            ("temperature=1", "unknown parameter 'temperature'"),
            ("speed=a", "'a' is not a number"),
            ("speed=inf", "not finite"),
            ("speed=1:2", "expected A:B:STEP"),
            ("speed=1:0:0.1", "need A <= B and STEP > 0"),
            ("speed=0:1:0", "need A <= B and STEP > 0"),
            ("speed=0.1:1:1e-300", "above the grid limit"),
            ("mu=", "'' is not a number"),
        ] {
            let e = parse_axis(text).unwrap_err();
            assert!(e.contains(needle), "{text}: {e}");
        }
        assert!(parse_axes(&[]).unwrap_err().contains("at least one --vary"));
    }
}
