//! Parameter sweeps: a grid of cruise speeds, μ and payloads over one scenario, each point a
//! full run; the CSV of its results (one typed [`Row`] a point) and the plots drawn from those
//! rows.
//!
//! A grid too large for one machine runs in shards ([`Shard`]: every N-th point starting at I);
//! [`merge_shards`] reads the shards' CSVs back into rows and checks that they make one whole
//! grid.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::output::{Mode, OutDir};
use crate::pipeline::{
    EngineCritical, critical_speed, critical_speed_of, engine_critical, engine_slips_at, verdict,
};
use crate::report::{check_finite_verdict, xy_chart};
use crate::scenario::Scenario;
use crate::units::fmt_num;

/// Tolerance of the engine critical-speed bisection, m/s.
const ENGINE_CRITICAL_TOLERANCE_MPS: f64 = 0.01;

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
    const ALL: [Param; 3] = [Param::Speed, Param::Mu, Param::Payload];

    /// The parameter named `name` on the command line (`speed`, `mu`, `payload`).
    pub(crate) fn from_name(name: &str) -> Option<Param> {
        Param::ALL.into_iter().find(|p| p.flag() == name)
    }

    /// Its name on the command line and in the grid's description.
    fn flag(self) -> &'static str {
        match self {
            Param::Speed => "speed",
            Param::Mu => "mu",
            Param::Payload => "payload",
        }
    }

    /// Its CSV column, with the unit.
    fn column(self) -> &'static str {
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
fn parse_axes(vary: &[String]) -> std::result::Result<Vec<Axis>, String> {
    let axes: Vec<Axis> = vary
        .iter()
        .map(|v| parse_axis(v))
        .collect::<std::result::Result<_, _>>()?;
    if axes.is_empty() {
        return Err("give at least one --vary NAME=A:B:STEP".into());
    }
    Ok(axes)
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

    /// Parses `I/N` (0 <= I < N).
    pub(crate) fn parse(text: &str) -> std::result::Result<Shard, String> {
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| format!("--shard {text}: expected I/N"))?;
        let index: usize = i
            .parse()
            .map_err(|_| format!("--shard {text}: I is not a whole number"))?;
        let count: usize = n
            .parse()
            .map_err(|_| format!("--shard {text}: N is not a whole number"))?;
        if count == 0 || index >= count {
            return Err(format!("--shard {text}: need 0 <= I < N"));
        }
        Ok(Shard { index, count })
    }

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

/// A parameter grid: the axes sorted by parameter, the last varying fastest. Never materialised: a point is decoded from its index.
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
    fn point(&self, mut k: usize) -> BTreeMap<Param, f64> {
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
    fn estimated_steps(&self, base: &Scenario, points: &[usize]) -> Result<f64> {
        let t = &base.trajectory;
        let duration_s = crate::trajectory::motion_duration_s(t)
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
fn apply(base: &Scenario, point: &BTreeMap<Param, f64>) -> Result<Scenario> {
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

/// What a run of one grid point gave.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Measured {
    /// The model's largest η.
    pub(crate) max_eta_predicted: f64,
    /// 1 − max η.
    pub(crate) margin: f64,
    /// Whether the model predicts slip.
    pub(crate) predicted_slip: bool,
    /// The model's critical speed, m/s (`None`: none found).
    pub(crate) critical_speed_predicted_mps: Option<f64>,
    /// Whether the engine's wheels slipped.
    pub(crate) engine_slip: bool,
    /// The larger wheel's largest contact-point slip speed in the engine, m/s.
    pub(crate) max_slip_speed_mps: f64,
    /// The engine's final position error, m.
    pub(crate) final_position_error_m: f64,
}

/// One row of a sweep CSV: a grid point and what its run gave.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Row {
    /// The point's index in the whole grid.
    pub(crate) index: usize,
    /// Cruise speed of the point's scenario, m/s.
    pub(crate) speed_mps: f64,
    /// μ of the point's scenario.
    pub(crate) mu: f64,
    /// Payload of the point's scenario, kg.
    pub(crate) payload_kg: f64,
    /// The results, or the error the run ended with.
    pub(crate) outcome: std::result::Result<Measured, String>,
    /// The base scenario's name.
    pub(crate) scenario: String,
    /// How many points the whole grid has.
    pub(crate) grid_points: usize,
    /// The grid ([`Grid::id`]).
    pub(crate) grid: String,
}

impl Row {
    /// The value of `p` at this row's point.
    fn value(&self, p: Param) -> f64 {
        match p {
            Param::Speed => self.speed_mps,
            Param::Mu => self.mu,
            Param::Payload => self.payload_kg,
        }
    }
}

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
    Row::of(index, grid, &s.name, values, outcome)
}

impl Row {
    /// The row of grid point `index` of `grid` (base scenario `scenario`), at (speed, μ,
    /// payload) = `values`.
    fn of(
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
                    Row::of(k, grid, &base.name, values, Err(format!("{e:#}")))
                }
            };
            done();
            r
        })
        .collect()
}

/// The most engine steps one shard of a sweep may take: 10⁹, about three hours of one core at
/// 100 000 steps/s. A larger grid is cut with `--shard I/N`.
pub(crate) const MAX_SHARD_ENGINE_STEPS: f64 = 1e9;

/// How many of `speeds` make the base scenario's engine slip ([`engine_slips_at`]), run on
/// all cores.
pub(crate) fn engine_slip_count(base: &Scenario, speeds: &[f64]) -> usize {
    speeds
        .par_iter()
        .filter(|v| engine_slips_at(base, **v))
        .count()
}

/// A sweep ready to run: one shard of a grid over a base scenario, every axis value checked,
/// its work within [`MAX_SHARD_ENGINE_STEPS`], and the folder it writes into.
#[derive(Debug, Clone)]
pub(crate) struct Sweep {
    grid: Grid,
    /// The parameter the plots are drawn against: the first `--vary` given.
    x: Param,
    shard: Shard,
    base: Scenario,
    /// The grid indices this shard runs.
    points: Vec<usize>,
    out: OutDir,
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
    /// The sweep of `base` over the `--vary` axes, restricted to `shard` (`I/N`; `None`: the
    /// whole grid), into `out`. Checked before any run, in this order: the axes, the shard,
    /// the grid's size, every value on its own and every point, the output folder; a bad axis,
    /// shard or grid is blamed on the command line.
    pub(crate) fn new(
        base: &Scenario,
        vary: &[String],
        shard: Option<&str>,
        out: &Path,
        force: bool,
    ) -> Result<Sweep> {
        let bad = |m: String| Error::invalid(Path::new("<command line>"), "--vary/--shard", m);
        let axes = parse_axes(vary).map_err(bad)?;
        let x = axes[0].param;
        let shard = shard
            .map(Shard::parse)
            .transpose()
            .map_err(bad)?
            .unwrap_or(Shard::WHOLE);
        let grid = Grid::new(axes).map_err(bad)?;
        let points = grid.shard_points(base, shard)?;
        let steps = grid.estimated_steps(base, &points)?;
        if steps > MAX_SHARD_ENGINE_STEPS {
            return Err(bad(format!(
                "this {} runs {} grid points of about {} engine steps in all, above the limit of \
                 {} (about three hours of one core): cut it with --shard I/N or use fewer points",
                if shard.is_whole() { "sweep" } else { "shard" },
                points.len(),
                fmt_num(steps.round()),
                fmt_num(MAX_SHARD_ENGINE_STEPS)
            )));
        }
        let inputs = base.input_files();
        let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
        let out = OutDir::check(out, Mode::Add, force, &inputs)?;
        Ok(Sweep {
            grid,
            x,
            shard,
            base: base.clone(),
            points,
            out,
        })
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

    /// Runs the points on all cores (`done` is called after each), writes their CSV and, for
    /// the whole grid, the plots against the first parameter given.
    pub(crate) fn run(&self, done: impl Fn() + Sync) -> Result<Swept> {
        let clock = Instant::now();
        let rows = run_points(&self.grid, &self.base, &self.points, done);
        let grid_s = clock.elapsed().as_secs_f64();
        let name = self.shard.csv_name();
        self.out.add(|t| {
            t.write(&name, csv(&rows))?;
            if self.shard.is_whole() {
                plot(&rows, self.x, t.path())?;
            }
            Ok(())
        })?;
        let csv_path = self.out.path().join(name);
        Ok(Swept {
            rows,
            csv_path,
            grid_s,
        })
    }

    /// The base scenario's critical speed, predicted and by the engine (bisection on engine
    /// runs to [`ENGINE_CRITICAL_TOLERANCE_MPS`], from the predicted speed or else the cruise
    /// speed), written as `critical.json` in the output folder.
    pub(crate) fn critical(&self, base: &Scenario) -> Result<EngineCritical> {
        let predicted = critical_speed_of(base)?;
        let c = engine_critical(
            base,
            predicted,
            base.trajectory.cruise_speed_mps,
            ENGINE_CRITICAL_TOLERANCE_MPS,
        );
        self.out
            .add(|t| t.write("critical.json", critical_json(&base.name, &c)))?;
        Ok(c)
    }
}

/// The CSV header of a sweep.
const HEADER: &str = "index,speed_mps,mu,payload_kg,max_eta_predicted,margin,predicted_slip,critical_speed_predicted_mps,engine_slip,max_slip_speed_mps,final_position_error_m,scenario,grid_points,grid,error";

/// Columns of [`HEADER`].
const COLUMNS: usize = 15;

/// One CSV line of `r` (no line end): numbers as Rust prints them (shortest round trip), an
/// empty field for a missing number, the error (if any) in double quotes with its own double
/// quotes turned into single ones.
fn csv_line(r: &Row) -> String {
    let head = format!("{},{},{},{}", r.index, r.speed_mps, r.mu, r.payload_kg);
    let tail = format!("{},{},{}", text_cell(&r.scenario), r.grid_points, r.grid);
    match &r.outcome {
        Ok(m) => format!(
            "{head},{},{},{},{},{},{},{},{tail},",
            m.max_eta_predicted,
            m.margin,
            m.predicted_slip,
            m.critical_speed_predicted_mps
                .map_or(String::new(), |v| v.to_string()),
            m.engine_slip,
            m.max_slip_speed_mps,
            m.final_position_error_m
        ),
        Err(e) => format!(
            "{head},,,,,,,,{tail},\"{}\"",
            text_cell(&e.replace('"', "'"))
        ),
    }
}

/// The first characters that make a spreadsheet read a cell as a formula.
const FORMULA_STARTS: [char; 6] = ['=', '+', '-', '@', '\t', '\r'];

/// A text cell as spreadsheet tools expect it: one that would read as a formula gets a
/// leading `'` (read back off by [`parse_line`]).
fn text_cell(text: &str) -> String {
    if text.starts_with(FORMULA_STARTS) {
        format!("'{text}")
    } else {
        text.to_string()
    }
}

/// A text cell read back: [`text_cell`]'s leading `'` removed.
fn untext_cell(cell: &str) -> &str {
    match cell.strip_prefix('\'') {
        Some(rest) if rest.starts_with(FORMULA_STARTS) => rest,
        _ => cell,
    }
}

/// Whether `id` has the form [`Grid::id`] writes: space-separated axes, each
/// `param:first..last/count` or `param=v1;v2;...`, with numbers.
fn is_grid_id(id: &str) -> bool {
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

/// The sweep CSV of `rows`, in their order.
pub(crate) fn csv(rows: &[Row]) -> String {
    let lines: Vec<String> = rows.iter().map(csv_line).collect();
    format!("{HEADER}\n{}\n", lines.join("\n"))
}

/// Reads one CSV line back into a row: every column, numbers where numbers belong, the index
/// inside the grid, results or an error but not both.
fn parse_line(line: &str) -> std::result::Result<Row, String> {
    let r: Vec<&str> = line.splitn(COLUMNS, ',').collect();
    if r.len() != COLUMNS {
        return Err(format!("has {} columns, not {COLUMNS}", r.len()));
    }
    let index: usize = r[0]
        .parse()
        .map_err(|_| format!("index '{}' is not a whole number", r[0]))?;
    let grid_points: usize = r[12]
        .parse()
        .map_err(|_| format!("grid_points '{}' is not a whole number", r[12]))?;
    if grid_points > MAX_GRID_POINTS {
        return Err(format!(
            "grid_points {grid_points} is above the limit of {MAX_GRID_POINTS}: not a cosim sweep"
        ));
    }
    if index >= grid_points {
        return Err(format!(
            "index {index} is outside the grid of {grid_points} points"
        ));
    }
    let col = |c: usize| HEADER.split(',').nth(c).unwrap_or("?");
    // Every numeric column: a finite number, or nothing (allowed after the point's values).
    let mut num = [None; COLUMNS];
    for c in [1, 2, 3, 4, 5, 7, 9, 10] {
        let v = r[c];
        if c > 3 && v.is_empty() {
            continue;
        }
        match v.parse::<f64>() {
            Ok(x) if x.is_finite() => num[c] = Some(x),
            _ => return Err(format!("{} '{v}' is not a finite number", col(c))),
        }
    }
    let scenario = untext_cell(r[11]);
    crate::scenario::check_name(scenario).map_err(|m| format!("scenario {m}"))?;
    if !is_grid_id(r[13]) {
        return Err(format!(
            "grid '{}' is not a grid as cosim writes it (speed:0.2..1/5 mu=0.3;0.4 ...)",
            r[13]
        ));
    }
    let error = r[14];
    let outcome = if error.is_empty() {
        let flag = |c: usize| match r[c] {
            "true" => Ok(true),
            "false" => Ok(false),
            v => Err(format!("{} '{v}' is not true or false", col(c))),
        };
        let need = |c: usize| num[c].ok_or_else(|| format!("{} is empty", col(c)));
        Ok(Measured {
            max_eta_predicted: need(4)?,
            margin: need(5)?,
            predicted_slip: flag(6)?,
            critical_speed_predicted_mps: num[7],
            engine_slip: flag(8)?,
            max_slip_speed_mps: need(9)?,
            final_position_error_m: need(10)?,
        })
    } else {
        if let Some(c) = (4..=10).find(|c| !r[*c].is_empty()) {
            return Err(format!(
                "{} '{}' is given beside an error: a row holds results or an error",
                col(c),
                r[c]
            ));
        }
        let quoted = error.strip_prefix('"').unwrap_or(error);
        Err(untext_cell(quoted.strip_suffix('"').unwrap_or(quoted)).to_string())
    };
    Ok(Row {
        index,
        speed_mps: num[1].unwrap_or_default(),
        mu: num[2].unwrap_or_default(),
        payload_kg: num[3].unwrap_or_default(),
        outcome,
        scenario: scenario.to_string(),
        grid_points,
        grid: r[13].to_string(),
    })
}

/// Reads the shards' CSVs (every shard of one sweep, each once) into one grid's rows, sorted by
/// index: at least one shard must be given, and the shards must come from one sweep (one
/// scenario, one grid), hold each index exactly once, and together cover the whole grid. Each
/// row is checked as it is read, so the first bad row in the order given is the one blamed.
pub(crate) fn merge_shards(shards: &[impl AsRef<Path>]) -> Result<Vec<Row>> {
    let Some(first_file) = shards.first() else {
        return Err(Error::invalid(
            Path::new("<command line>"),
            "SHARDS",
            "give at least one shard CSV",
        ));
    };
    let mut rows: BTreeMap<usize, (Row, &Path)> = BTreeMap::new();
    // The first row read, and its file: what every other row must match.
    let mut first: Option<(Row, &Path)> = None;
    for f in shards {
        let f = f.as_ref();
        let text = read_shard(f)?;
        for row in shard_rows(f, &text) {
            let (line, r) = row?;
            match &first {
                None => first = Some((r.clone(), f)),
                Some((r0, f0)) => same_sweep(r0, f0, &r, f, line)?,
            }
            if let Some((_, f0)) = rows.get(&r.index) {
                return Err(Error::invalid(
                    f,
                    format!("row {line} index"),
                    format!(
                        "grid index {} is also in {}: a shard given twice?",
                        r.index,
                        f0.display()
                    ),
                ));
            }
            rows.insert(r.index, (r, f));
        }
    }
    let Some((r0, _)) = first else {
        return Err(Error::invalid(
            first_file.as_ref(),
            "rows",
            "the shards hold no rows",
        ));
    };
    covers_grid(r0.grid_points, |k| rows.contains_key(&k))?;
    Ok(rows.into_values().map(|(r, _)| r).collect())
}

/// The text of shard CSV `f`, refused unless its first line is a sweep's [`HEADER`].
fn read_shard(f: &Path) -> Result<String> {
    let text = crate::error::read_text(f)?;
    if text.lines().next() != Some(HEADER) {
        return Err(Error::invalid(f, "header", "not a cosim sweep CSV"));
    }
    Ok(text)
}

/// The rows of shard CSV `text` (read from `f`) after its header, blank lines skipped, each
/// with its row number (the header is 1, the first row after it 2; blank lines are not
/// counted); a row that does not parse is an error blamed on its number.
fn shard_rows<'a>(f: &'a Path, text: &'a str) -> impl Iterator<Item = Result<(usize, Row)>> + 'a {
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .enumerate()
        .map(move |(k, line)| {
            let n = k + 2;
            parse_line(line)
                .map(|r| (n, r))
                .map_err(|m| Error::invalid(f, format!("row {n}"), m))
        })
}

/// Refuses row `r` (line `line` of `f`) unless it comes from the same sweep (scenario, grid
/// size, grid) as row `r0` of `f0`.
fn same_sweep(r0: &Row, f0: &Path, r: &Row, f: &Path, line: usize) -> Result<()> {
    if r0.scenario == r.scenario && r0.grid_points == r.grid_points && r0.grid == r.grid {
        return Ok(());
    }
    Err(Error::invalid(
        f,
        format!("row {line} scenario, grid_points, grid"),
        format!(
            "from scenario '{}', grid {} ({} points), but {} is from '{}', grid {} ({} points): shards of different sweeps",
            r.scenario,
            r.grid,
            r.grid_points,
            f0.display(),
            r0.scenario,
            r0.grid,
            r0.grid_points,
        ),
    ))
}

/// Refuses a grid of `n` points unless `has(k)` for every index `k`, naming how many are
/// missing and the first.
fn covers_grid(n: usize, has: impl Fn(usize) -> bool) -> Result<()> {
    let missing: Vec<usize> = (0..n).filter(|k| !has(*k)).collect();
    match missing.first() {
        None => Ok(()),
        Some(k) => Err(Error::invalid(
            Path::new("<command line>"),
            "SHARDS",
            format!(
                "{} of the {n} grid points are in no shard (the first: index {k}): a shard is missing",
                missing.len()
            ),
        )),
    }
}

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

/// `critical.json` of a sweep: the base scenario's critical speed, predicted and by the engine.
fn critical_json(scenario: &str, c: &EngineCritical) -> String {
    let json = serde_json::json!({
        "scenario": scenario,
        "critical_speed_predicted_mps": c.predicted_mps,
        "critical_speed_engine_mps": c.engine_mps,
        "engine_over_predicted": c.engine_over_predicted(),
        "engine_bisection_tolerance_mps": c.tolerance_mps,
    });
    serde_json::to_string_pretty(&json).expect("plain data") + "\n"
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

    #[test]
    fn shards_parse_and_name_their_files() {
        assert_eq!(Shard::parse("1/3"), Ok(Shard { index: 1, count: 3 }));
        assert_eq!(
            Shard::parse("1/3").unwrap().csv_name(),
            "sweep.shard-1-of-3.csv"
        );
        assert_eq!(Shard::WHOLE.csv_name(), "sweep.csv");
        for bad in ["3/3", "0/0", "1", "a/2", "1/b"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn the_grid_sorts_its_axes_refuses_a_repeated_one_and_varies_the_last_fastest() {
        let repeated = Grid::new(vec![axis("payload=0,1"), axis("payload=5")]);
        assert!(
            repeated
                .unwrap_err()
                .contains("--vary payload is given twice")
        );
        let grid = Grid::new(vec![
            axis("payload=0,1"),
            axis("speed=0.3,0.5"),
            axis("mu=0.3:0.5:0.1"),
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
        let e = Grid::new(vec![axis("speed=0:1:0.00001"), axis("mu=0:1:0.00001")]).unwrap_err();
        assert!(e.contains("above the limit of 1000000"), "{e}");
    }

    fn row(index: usize, outcome: std::result::Result<Measured, String>) -> Row {
        Row {
            index,
            speed_mps: 0.2 * (index + 1) as f64,
            mu: 0.3,
            payload_kg: 0.0,
            outcome,
            scenario: "s".into(),
            grid_points: 2,
            grid: "speed:0.2..0.4/2".into(),
        }
    }

    fn measured(critical: Option<f64>) -> Measured {
        Measured {
            max_eta_predicted: 0.1,
            margin: 0.9,
            predicted_slip: false,
            critical_speed_predicted_mps: critical,
            engine_slip: true,
            max_slip_speed_mps: 0.001,
            final_position_error_m: 0.002,
        }
    }

    #[test]
    fn rows_are_written_as_csv_and_read_back_unchanged() {
        let rows = [
            row(0, Ok(measured(Some(1.25)))),
            row(1, Err("engine: \"bad\", really".into())),
        ];
        let text = csv(&rows);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], HEADER);
        assert_eq!(
            lines[1],
            "0,0.2,0.3,0,0.1,0.9,false,1.25,true,0.001,0.002,s,2,speed:0.2..0.4/2,"
        );
        assert_eq!(
            lines[2],
            "1,0.4,0.3,0,,,,,,,,s,2,speed:0.2..0.4/2,\"engine: 'bad', really\""
        );
        assert_eq!(parse_line(lines[1]).unwrap(), rows[0]);
        let back = parse_line(lines[2]).unwrap();
        assert_eq!(back.outcome, Err("engine: 'bad', really".into()));
        let none = csv_line(&row(0, Ok(measured(None))));
        assert_eq!(parse_line(&none).unwrap().outcome, Ok(measured(None)));
    }

    #[test]
    fn grids_with_different_points_have_different_ids_that_read_back() {
        let even = Grid::new(vec![axis("speed=0.3,0.4,0.5")]).unwrap();
        let range = Grid::new(vec![axis("speed=0.3:0.5:0.1")]).unwrap();
        let uneven = Grid::new(vec![axis("speed=0.3,0.45,0.5"), axis("mu=0.3")]).unwrap();
        assert_eq!(even.id(), range.id());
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

    #[test]
    fn text_cells_that_read_as_formulas_get_a_leading_quote_and_lose_it_when_read() {
        for (text, cell) in [
            ("=1+1", "'=1+1"),
            ("-x", "'-x"),
            ("@A", "'@A"),
            ("plain", "plain"),
        ] {
            assert_eq!(text_cell(text), cell);
            assert_eq!(untext_cell(cell), text);
        }
        assert_eq!(untext_cell("'quoted"), "'quoted");
    }

    #[test]
    fn malformed_rows_are_refused() {
        let good = "0,0.2,0.3,0,0.1,0.9,false,,true,0.001,0.002,s,2,speed:0.2..0.4/2,";
        assert!(parse_line(good).is_ok());
        for (line, needle) in [
            ("0,1", "columns"),
            (
                "x,0.2,0.3,0,0.1,0.9,false,,true,0.001,0.002,s,2,speed:0.2..0.4/2,",
                "index",
            ),
            (
                "2,0.2,0.3,0,0.1,0.9,false,,true,0.001,0.002,s,2,speed:0.2..0.4/2,",
                "outside",
            ),
            (
                "0,nan,0.3,0,0.1,0.9,false,,true,0.001,0.002,s,2,speed:0.2..0.4/2,",
                "speed_mps",
            ),
            (
                "0,0.2,0.3,0,,0.9,false,,true,0.001,0.002,s,2,speed:0.2..0.4/2,",
                "max_eta_predicted",
            ),
            (
                "0,0.2,0.3,0,0.1,0.9,no,,true,0.001,0.002,s,2,speed:0.2..0.4/2,",
                "predicted_slip",
            ),
            (
                "0,0.2,0.3,0,0.1,,,,,,,s,2,speed:0.2..0.4/2,\"e\"",
                "beside an error",
            ),
        ] {
            let e = parse_line(line).unwrap_err();
            assert!(e.contains(needle), "{line}: {e}");
        }
    }

    /// A fresh folder for one test's shard files.
    fn shard_dir(test: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("cosim-sweep-{}-{test}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Writes `rows` as shard `name` in `dir`.
    fn shard(dir: &Path, name: &str, rows: &[Row]) -> PathBuf {
        let path = dir.join(name);
        std::fs::write(&path, csv(rows)).unwrap();
        path
    }

    fn merge_error(shards: &[PathBuf]) -> String {
        merge_shards(shards).unwrap_err().to_string()
    }

    #[test]
    fn no_shards_are_an_error_not_a_panic() {
        let none: [PathBuf; 0] = [];
        let e = merge_shards(&none).unwrap_err().to_string();
        assert!(e.contains("SHARDS: give at least one shard CSV"), "{e}");
    }

    #[test]
    fn shards_merge_into_one_sorted_grid() {
        let dir = shard_dir("merge");
        let r0 = row(0, Ok(measured(None)));
        let r1 = row(1, Err("failed".into()));
        let b = shard(&dir, "b.csv", std::slice::from_ref(&r1));
        let a = shard(&dir, "a.csv", std::slice::from_ref(&r0));
        assert_eq!(merge_shards(&[b, a]).unwrap(), vec![r0, r1]);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn bad_shard_sets_are_refused_with_the_reason() {
        let dir = shard_dir("refuse");
        let (r0, r1) = (row(0, Ok(measured(None))), row(1, Ok(measured(None))));
        let a = shard(&dir, "a.csv", std::slice::from_ref(&r0));
        let both = shard(&dir, "both.csv", &[r0.clone(), r1.clone()]);
        let mut other = r1.clone();
        other.scenario = "t".into();
        let other = shard(&dir, "other.csv", &[other]);
        let empty = dir.join("empty.csv");
        std::fs::write(&empty, format!("{HEADER}\n\n")).unwrap();
        let foreign = dir.join("foreign.csv");
        std::fs::write(&foreign, "a,b\n").unwrap();
        for (shards, needle) in [
            (
                vec![a.clone()],
                "1 of the 2 grid points are in no shard (the first: index 1)",
            ),
            (
                vec![a.clone(), both.clone()],
                "row 2 index: grid index 0 is also in",
            ),
            (
                vec![a.clone(), other],
                "row 2 scenario, grid_points, grid: from scenario 't'",
            ),
            (vec![empty.clone()], "rows: the shards hold no rows"),
            (vec![empty, foreign], "header: not a cosim sweep CSV"),
        ] {
            let e = merge_error(&shards);
            assert!(e.contains(needle), "{shards:?}: {e}");
        }
        assert_eq!(merge_shards(&[both]).unwrap(), vec![r0, r1]);
        let _ = std::fs::remove_dir_all(&dir);
    }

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
