//! The grid: the swept parameters ([`Param`]), their axes ([`Axis`]), the grid they span
//! ([`Grid`], never materialised: a point is decoded from its index), the slices it is cut into
//! ([`Shard`]), and a grid point applied to the base scenario ([`apply`]).
//!
//! Reading `--vary` and `--shard` off the command line is the CLI's job (`cli/sweep.rs`): this
//! module takes the parsed values.

use std::collections::BTreeMap;
use std::path::Path;

use crate::error::{Error, Result};
use crate::scenario::Scenario;
use crate::units::fmt_num;

/// Most points in a whole grid (before sharding): every point is a full simulation.
pub(crate) const MAX_GRID_POINTS: usize = 1_000_000;

/// A swept parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Param {
    /// Cruise speed, m/s.
    Speed,
    /// μ (both sides), –.
    Mu,
    /// Payload mass, kg.
    Payload,
}

impl Param {
    /// Every parameter, in grid (and CSV column) order.
    pub(crate) const ALL: [Param; 3] = [Param::Speed, Param::Mu, Param::Payload];

    /// The parameter named `name` on the command line (`speed`, `mu`, `payload`).
    pub(crate) fn from_name(name: &str) -> Option<Param> {
        Param::ALL.into_iter().find(|p| p.flag() == name)
    }

    /// Its name on the command line and in the grid's description.
    pub(crate) fn flag(self) -> &'static str {
        match self {
            Param::Speed => "speed",
            Param::Mu => "mu",
            Param::Payload => "payload",
        }
    }

    /// Its CSV column, with the unit.
    pub(crate) const fn column(self) -> &'static str {
        match self {
            Param::Speed => "speed_mps",
            Param::Mu => "mu",
            Param::Payload => "payload_kg",
        }
    }
}

/// One `--vary` axis.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Axis {
    /// What varies.
    pub(crate) param: Param,
    /// The values, in order.
    pub(crate) values: Vec<f64>,
}

impl Axis {
    /// The axis in one CSV token: `param:first..last/count` when its values are evenly
    /// spaced (as `A:B:STEP` makes them), else every value, `param=v1;v2;...`.
    fn id(&self) -> String {
        let v = &self.values;
        let (first, last) = (v[0], v[v.len() - 1]);
        let step = if v.len() > 1 {
            (last - first) / (v.len() - 1) as f64
        } else {
            0.0
        };
        let even = v.iter().enumerate().all(|(k, x)| {
            let expected = first + step * k as f64;
            (x - expected).abs() <= 1e-9 * expected.abs().max(1.0)
        });
        if even {
            format!("{}:{first}..{last}/{}", self.param.flag(), v.len())
        } else {
            let list: Vec<String> = v.iter().map(f64::to_string).collect();
            format!("{}={}", self.param.flag(), list.join(";"))
        }
    }
}

/// Whether `id` has the form [`Grid::id`] writes: space-separated axes, each
/// `param:first..last/count` or `param=v1;v2;...`, with numbers.
pub(crate) fn is_grid_id(id: &str) -> bool {
    let number = |s: &str| s.parse::<f64>().is_ok_and(f64::is_finite);
    let param = |s: &str| Param::from_name(s).is_some();
    !id.is_empty()
        && id.split(' ').all(|axis| {
            if let Some((p, list)) = axis.split_once('=') {
                param(p) && list.split(';').all(number)
            } else if let Some((p, range)) = axis.split_once(':') {
                let Some((ends, count)) = range.split_once('/') else {
                    return false;
                };
                let Some((a, b)) = ends.split_once("..") else {
                    return false;
                };
                param(p) && number(a) && number(b) && count.parse::<usize>().is_ok()
            } else {
                false
            }
        })
}

/// One slice of a grid: the points `index`, `index + count`, `index + 2 count`, ...
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Shard {
    /// Where the slice starts (I of `I/N`).
    pub(crate) index: usize,
    /// How many slices the grid is cut into (N of `I/N`).
    pub(crate) count: usize,
}

impl Shard {
    /// The whole grid in one slice.
    pub(crate) const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Whether this is the whole grid.
    pub(crate) fn is_whole(self) -> bool {
        self.count == 1
    }

    /// The CSV file this slice writes: `sweep.csv` for the whole grid, else
    /// `sweep.shard-I-of-N.csv`.
    pub(crate) fn csv_name(self) -> String {
        if self.is_whole() {
            "sweep.csv".into()
        } else {
            format!("sweep.shard-{}-of-{}.csv", self.index, self.count)
        }
    }
}

/// A parameter grid: the axes sorted by parameter, the last varying fastest. Never
/// materialised: a point is decoded from its index.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Grid {
    axes: Vec<Axis>,
    /// How many points, at most [`MAX_GRID_POINTS`].
    points: usize,
}

impl Grid {
    /// The grid of `axes`; refused above [`MAX_GRID_POINTS`] points, or when a parameter has
    /// two axes.
    pub(crate) fn new(mut axes: Vec<Axis>) -> std::result::Result<Grid, String> {
        for (k, a) in axes.iter().enumerate() {
            if axes[..k].iter().any(|b| b.param == a.param) {
                return Err(format!(
                    "--vary {} is given twice: give each parameter once (a comma list takes any values)",
                    a.param.flag()
                ));
            }
        }
        axes.sort_by_key(|a| a.param);
        let points = axes
            .iter()
            .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
            .filter(|n| *n <= MAX_GRID_POINTS)
            .ok_or_else(|| {
                let n: f64 = axes.iter().map(|a| a.values.len() as f64).product();
                format!(
                    "the grid has {} points, above the limit of {MAX_GRID_POINTS} (each point is a full simulation)",
                    fmt_num(n)
                )
            })?;
        Ok(Grid { axes, points })
    }

    /// How many points the whole grid has.
    pub(crate) fn len(&self) -> usize {
        self.points
    }

    /// The point with index `k` (the last axis varies fastest).
    pub(crate) fn point(&self, mut k: usize) -> BTreeMap<Param, f64> {
        let mut point = BTreeMap::new();
        for a in self.axes.iter().rev() {
            point.insert(a.param, a.values[k % a.values.len()]);
            k /= a.values.len();
        }
        point
    }

    /// The grid in one CSV field: each axis's [`Axis::id`], in axis order; two grids with
    /// different points have different ids.
    pub(crate) fn id(&self) -> String {
        self.axes.iter().map(Axis::id).collect::<Vec<_>>().join(" ")
    }

    /// The grid indices of `shard`'s points, after every value of every axis is checked on
    /// its own against `base`, so that an impossible one is refused before any run. No point's
    /// scenario is built here: each is built when it runs.
    pub(crate) fn shard_points(&self, base: &Scenario, shard: Shard) -> Result<Vec<usize>> {
        for a in &self.axes {
            for v in &a.values {
                apply(base, &BTreeMap::from([(a.param, *v)]))?;
            }
        }
        Ok((shard.index..self.points).step_by(shard.count).collect())
    }

    /// An upper estimate of the engine steps that `points` take on `base`: the base motion's
    /// duration over its time step, scaled up by base speed / point speed for slower points.
    pub(crate) fn estimated_steps(&self, base: &Scenario, points: &[usize]) -> Result<f64> {
        let t = &base.trajectory;
        let duration_s = crate::trajectory::motion_duration_s(t, base.plan.as_deref())
            .map_err(|e| e.in_file(&base.path, "trajectory"))?;
        let base_steps = duration_s / t.dt_s;
        let speed_axis = self.axes.iter().position(|a| a.param == Param::Speed);
        Ok(points
            .iter()
            .map(|&k| {
                let v = speed_axis.map_or(t.cruise_speed_mps, |_| self.point(k)[&Param::Speed]);
                base_steps * (t.cruise_speed_mps / v).max(1.0)
            })
            .sum())
    }
}

/// The base scenario with one grid point applied; an impossible value is blamed on the
/// command line's `--vary`, with the scenario field it would set.
pub(crate) fn apply(base: &Scenario, point: &BTreeMap<Param, f64>) -> Result<Scenario> {
    let mut s = base.clone();
    for (p, v) in point {
        let r = match p {
            Param::Speed => s.with_speed(*v),
            Param::Mu => s.with_mu(*v),
            Param::Payload => s.with_payload_kg(*v),
        };
        s = r.map_err(|e| {
            let why = match e {
                Error::Invalid { field, message, .. } => format!("{field} {message}"),
                other => format!("{other:#}"),
            };
            Error::invalid(
                Path::new("<command line>"),
                format!("--vary {}={}", p.flag(), fmt_num(*v)),
                why,
            )
        })?;
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(param: Param, values: &[f64]) -> Axis {
        Axis {
            param,
            values: values.to_vec(),
        }
    }

    #[test]
    fn shards_name_their_files() {
        assert_eq!(
            Shard { index: 1, count: 3 }.csv_name(),
            "sweep.shard-1-of-3.csv"
        );
        assert_eq!(Shard::WHOLE.csv_name(), "sweep.csv");
    }

    #[test]
    fn the_grid_sorts_its_axes_refuses_a_repeated_one_and_varies_the_last_fastest() {
        let repeated = Grid::new(vec![
            axis(Param::Payload, &[0.0, 1.0]),
            axis(Param::Payload, &[5.0]),
        ]);
        assert!(
            repeated
                .unwrap_err()
                .contains("--vary payload is given twice")
        );
        let grid = Grid::new(vec![
            axis(Param::Payload, &[0.0, 1.0]),
            axis(Param::Speed, &[0.3, 0.5]),
            axis(Param::Mu, &[0.3, 0.4, 0.5]),
        ])
        .unwrap();
        assert_eq!(grid.len(), 2 * 3 * 2);
        assert_eq!(grid.id(), "speed:0.3..0.5/2 mu:0.3..0.5/3 payload:0..1/2");
        let at = |k| grid.point(k).into_values().collect::<Vec<f64>>();
        assert_eq!(at(0), vec![0.3, 0.3, 0.0]);
        assert_eq!(at(1), vec![0.3, 0.3, 1.0]);
        assert_eq!(at(2), vec![0.3, 0.4, 0.0]);
        assert_eq!(at(11), vec![0.5, 0.5, 1.0]);
    }

    #[test]
    fn a_grid_above_the_limit_is_refused() {
        let long: Vec<f64> = (0..=100_000).map(|k| k as f64 * 1e-5).collect();
        let e = Grid::new(vec![axis(Param::Speed, &long), axis(Param::Mu, &long)]).unwrap_err();
        assert!(e.contains("above the limit of 1000000"), "{e}");
    }

    #[test]
    fn grids_with_different_points_have_different_ids_that_read_back() {
        let even = Grid::new(vec![axis(Param::Speed, &[0.3, 0.4, 0.5])]).unwrap();
        let uneven = Grid::new(vec![
            axis(Param::Speed, &[0.3, 0.45, 0.5]),
            axis(Param::Mu, &[0.3]),
        ])
        .unwrap();
        assert_eq!(even.id(), "speed:0.3..0.5/3");
        assert_eq!(uneven.id(), "speed=0.3;0.45;0.5 mu:0.3..0.3/1");
        for id in [even.id(), uneven.id()] {
            assert!(is_grid_id(&id), "{id}");
        }
        for bad in [
            "",
            "=1+1",
            "speed:0.3..0.5",
            "speed=0.3;x",
            "wind:0..1/2",
            "speed:a..1/2",
        ] {
            assert!(!is_grid_id(bad), "{bad}");
        }
    }
}
