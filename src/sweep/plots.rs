//! A sweep's plots: max η (predicted) and max slip speed (engine) against one parameter, one
//! line per combination of the others.

use std::collections::BTreeMap;
use std::path::Path;

use super::grid::Param;
use super::table::Row;
use crate::error::Result;
use crate::report::xy_chart;

/// (x, y) points of one plotted line.
type Curve = Vec<(f64, f64)>;

/// The plotted lines of `rows` against `x`: per combination of the other parameters (named
/// like `mu=0.3 payload=0`), max η (predicted) and max slip speed (engine). Rows whose run
/// failed are left out.
fn curves(rows: &[Row], x: Param) -> BTreeMap<String, (Curve, Curve)> {
    let mut groups: BTreeMap<String, (Curve, Curve)> = BTreeMap::new();
    for r in rows {
        let Ok(m) = &r.outcome else {
            continue;
        };
        let others: Vec<String> = Param::ALL
            .into_iter()
            .filter(|p| *p != x)
            .map(|p| format!("{}={}", p.flag(), r.value(p)))
            .collect();
        let g = groups.entry(others.join(" ")).or_default();
        g.0.push((r.value(x), m.max_eta_predicted));
        g.1.push((r.value(x), m.max_slip_speed_mps));
    }
    groups
}

/// Plots of a sweep into `dir`: `sweep_eta.png` (max η predicted) and `sweep_slip.png` (max
/// slip speed in the engine) against `x`, one line per combination of the other parameters.
pub(crate) fn plot(rows: &[Row], x: Param, dir: &Path) -> Result<()> {
    let groups = curves(rows, x);
    let eta: Vec<(String, Curve)> = groups
        .iter()
        .map(|(k, v)| (format!("max eta predicted {k}"), v.0.clone()))
        .collect();
    let slip: Vec<(String, Curve)> = groups
        .iter()
        .map(|(k, v)| (format!("max slip speed engine {k}"), v.1.clone()))
        .collect();
    xy_chart(
        &dir.join("sweep_eta.png"),
        "predicted max eta",
        x.column(),
        "max eta",
        eta,
    )?;
    xy_chart(
        &dir.join("sweep_slip.png"),
        "engine max slip speed",
        x.column(),
        "m/s",
        slip,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::table::fixtures::{measured, row};

    #[test]
    fn curves_group_by_the_other_parameters_and_skip_failed_runs() {
        let mut rows = vec![
            row(0, Ok(measured(None))),
            row(1, Ok(measured(None))),
            row(1, Err("failed".into())),
        ];
        rows[1].mu = 0.4;
        let by_speed = curves(&rows, Param::Speed);
        let keys: Vec<&String> = by_speed.keys().collect();
        assert_eq!(keys, ["mu=0.3 payload=0", "mu=0.4 payload=0"]);
        assert_eq!(by_speed["mu=0.3 payload=0"].0, vec![(0.2, 0.1)]);
        assert_eq!(by_speed["mu=0.4 payload=0"].1, vec![(0.4, 0.001)]);
        let by_mu = curves(&rows, Param::Mu);
        assert_eq!(by_mu.len(), 2);
        assert!(by_mu.contains_key("speed=0.2 payload=0"));
    }
}
