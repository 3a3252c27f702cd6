//! Running a sweep: one shard of a grid over a base scenario ([`Sweep`]), each point a run on
//! all cores ([`run_point`]), its CSV and (for the whole grid) its plots written into the output
//! folder; the engine's critical speed by bisection ([`Sweep::critical`]).

use std::path::PathBuf;
use std::time::Instant;

use rayon::prelude::*;

use super::critical::{critical_json, engine_critical_of};
use super::grid::{Grid, Param, Shard, apply};
use super::plots::plot;
use super::table::{Measured, Row, csv};
use crate::error::{Error, Result};
use crate::output::OutDir;
use crate::pipeline::{EngineCritical, critical_speed, engine_slips_at, verdict};
use crate::report::check_finite_verdict;
use crate::scenario::Scenario;

/// The most engine steps one shard of a sweep may take: 10⁹, about three hours of one core at
/// 100 000 steps/s. A larger grid is cut with `--shard I/N`.
pub(crate) const MAX_SHARD_ENGINE_STEPS: f64 = 1e9;

/// Runs grid point `index` (scenario `s`) and gives its row; a failed run (or a non-finite
/// result) gives a row with the error.
pub(crate) fn run_point(index: usize, grid: &Grid, s: &Scenario) -> Row {
    // Both sides and the model's critical speed only: the μ and payload searches of
    // `run_scenario` would be thrown away.
    let outcome = verdict(s)
        .and_then(|r| check_finite_verdict(s, &r).map(|()| r))
        .map(|r| Measured {
            max_eta_predicted: r.analytic.prediction.max_eta,
            margin: r.analytic.prediction.margin(),
            predicted_slip: r.comparison.predicted_slip,
            critical_speed_predicted_mps: critical_speed(s, &r.analytic),
            engine_slip: r.comparison.engine_slip,
            max_slip_speed_mps: r.comparison.slip[0]
                .max_slip_speed_mps
                .max(r.comparison.slip[1].max_slip_speed_mps),
            final_position_error_m: r.comparison.final_position_error_m,
        })
        .map_err(|e| format!("{e:#}"));
    let values = [s.trajectory.cruise_speed_mps, s.mu, s.payload.mass_kg];
    row_of(index, grid, &s.name, values, outcome)
}

/// The row of grid point `index` of `grid` (base scenario `scenario`), at (speed, μ,
/// payload) = `values`.
fn row_of(
    index: usize,
    grid: &Grid,
    scenario: &str,
    [speed_mps, mu, payload_kg]: [f64; 3],
    outcome: std::result::Result<Measured, String>,
) -> Row {
    Row {
        index,
        speed_mps,
        mu,
        payload_kg,
        outcome,
        scenario: scenario.to_string(),
        grid_points: grid.len(),
        grid: grid.id(),
    }
}

/// Runs `points` of `grid` over `base` on all cores, in their order, each point's scenario built
/// as it runs; `done` is called after each.
fn run_points(grid: &Grid, base: &Scenario, points: &[usize], done: impl Fn() + Sync) -> Vec<Row> {
    points
        .par_iter()
        .map(|&k| {
            let point = grid.point(k);
            let r = match apply(base, &point) {
                Ok(s) => run_point(k, grid, &s),
                Err(e) => {
                    let value =
                        |p: Param, base_value: f64| point.get(&p).copied().unwrap_or(base_value);
                    let values = [
                        value(Param::Speed, base.trajectory.cruise_speed_mps),
                        value(Param::Mu, base.mu),
                        value(Param::Payload, base.payload.mass_kg),
                    ];
                    row_of(k, grid, &base.name, values, Err(format!("{e:#}")))
                }
            };
            done();
            r
        })
        .collect()
}

/// How many of `speeds` make the base scenario's engine slip ([`engine_slips_at`]), run on
/// all cores.
pub(crate) fn engine_slip_count(base: &Scenario, speeds: &[f64]) -> usize {
    speeds
        .par_iter()
        .filter(|v| engine_slips_at(base, **v))
        .count()
}

/// A sweep ready to run: one shard of a grid over a base scenario, every axis value checked
/// against the scenario.
#[derive(Debug, Clone)]
pub(crate) struct Sweep {
    grid: Grid,
    /// The parameter the plots are drawn against.
    x: Param,
    shard: Shard,
    base: Scenario,
    /// The grid indices this shard runs.
    points: Vec<usize>,
}

/// What running a [`Sweep`] gave.
#[derive(Debug, Clone)]
pub(crate) struct Swept {
    /// One row a point of the shard, in grid order.
    pub(crate) rows: Vec<Row>,
    /// The CSV the rows were written to ([`Shard::csv_name`] in the output folder).
    pub(crate) csv_path: PathBuf,
    /// Wall time of running the points, s.
    pub(crate) grid_s: f64,
}

impl Sweep {
    /// The sweep of `base` over `grid`, restricted to `shard`, plotted against `x`; every value
    /// of every axis is checked on its own against `base` before any run.
    pub(crate) fn new(base: &Scenario, grid: Grid, x: Param, shard: Shard) -> Result<Sweep> {
        let points = grid.shard_points(base, shard)?;
        Ok(Sweep {
            grid,
            x,
            shard,
            base: base.clone(),
            points,
        })
    }

    /// An upper estimate of the engine steps this shard takes (to hold it to
    /// [`MAX_SHARD_ENGINE_STEPS`] before it runs).
    pub(crate) fn estimated_steps(&self) -> Result<f64> {
        self.grid.estimated_steps(&self.base, &self.points)
    }

    /// Whether this sweep runs the whole grid (not one shard of it).
    pub(crate) fn is_whole(&self) -> bool {
        self.shard.is_whole()
    }

    /// Refused once written (exit 2): a sweep whose every point failed has no result, only the
    /// errors in its CSV.
    pub(crate) fn refuse_all_failed(&self, swept: &Swept) -> Result<()> {
        let mut errors = swept.rows.iter().map(|r| r.outcome.as_ref().err());
        match errors.next() {
            Some(Some(first)) if errors.all(|e| e.is_some()) => Err(Error::invalid(
                &self.base.path,
                "sweep",
                format!(
                    "every one of the {} grid points failed ({} holds each error); the first: {first}",
                    swept.rows.len(),
                    swept.csv_path.display()
                ),
            )),
            _ => Ok(()),
        }
    }

    /// How many points this shard runs.
    pub(crate) fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether this shard is the one that finds the critical speeds (the first; so a sharded
    /// sweep bisects once).
    pub(crate) fn finds_critical(&self) -> bool {
        self.shard.index == 0
    }

    /// Runs the points on all cores (`done` is called after each), writes their CSV into `out`
    /// and, for the whole grid, the plots against the first parameter given.
    pub(crate) fn run(&self, out: &OutDir, done: impl Fn() + Sync) -> Result<Swept> {
        let clock = Instant::now();
        let rows = run_points(&self.grid, &self.base, &self.points, done);
        let grid_s = clock.elapsed().as_secs_f64();
        let name = self.shard.csv_name();
        out.add(|t| {
            t.write(&name, csv(&rows))?;
            if self.shard.is_whole() {
                plot(&rows, self.x, t.path())?;
            }
            Ok(())
        })?;
        let csv_path = out.path().join(name);
        Ok(Swept {
            rows,
            csv_path,
            grid_s,
        })
    }

    /// The base scenario's critical speed, predicted and by the engine
    /// ([`engine_critical_of`]), written as `critical.json` into `out`.
    pub(crate) fn critical(&self, out: &OutDir) -> Result<EngineCritical> {
        let c = engine_critical_of(&self.base)?;
        out.add(|t| t.write("critical.json", critical_json(&self.base.name, &c)))?;
        Ok(c)
    }
}
