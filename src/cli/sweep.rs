//! `cosim sweep SCENARIO --vary NAME=A:B:STEP ...`: a parameter grid run in parallel, and the
//! critical speed predicted vs found by the engine (bisection on engine runs).
//!
//! For grids too large for one machine, `--shard I/N` runs every N-th point starting at I, and
//! `cosim sweep-merge` combines the shards' CSVs.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use super::Outcome;
use crate::error::{Error, Result};
use crate::pipeline::{analytic, critical, engine_critical_speed, run_scenario};
use crate::report::xy_chart;
use crate::report::{check_finite, check_out_folder, write_atomic};
use crate::scenario::Scenario;
use crate::trajectory::fmt_num;

/// A swept parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Param {
    /// Cruise speed, m/s.
    Speed,
    /// μ (both sides), –.
    Mu,
    /// Payload mass, kg.
    Payload,
}

impl Param {
    fn name(self) -> &'static str {
        match self {
            Param::Speed => "speed_mps",
            Param::Mu => "mu",
            Param::Payload => "payload_kg",
        }
    }
}

/// One `--vary` axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// What varies.
    pub param: Param,
    /// The values, in order.
    pub values: Vec<f64>,
}

/// Parses `speed=0.2:2.0:0.1` (start:stop:step, stop included) or `mu=0.3,0.35,0.4`.
pub fn parse_axis(text: &str) -> std::result::Result<Axis, String> {
    let (name, spec) = text
        .split_once('=')
        .ok_or_else(|| format!("--vary {text}: expected NAME=A:B:STEP"))?;
    let param = match name.trim() {
        "speed" => Param::Speed,
        "mu" => Param::Mu,
        "payload" => Param::Payload,
        other => {
            return Err(format!(
                "--vary {text}: unknown parameter '{other}' (speed, mu, payload)"
            ));
        }
    };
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

/// Most points in a whole grid (before sharding): every point is a full simulation.
pub const MAX_GRID_POINTS: usize = 1_000_000;

/// Parses `I/N`.
pub fn parse_shard(text: &str) -> std::result::Result<(usize, usize), String> {
    let (i, n) = text
        .split_once('/')
        .ok_or_else(|| format!("--shard {text}: expected I/N"))?;
    let i: usize = i
        .parse()
        .map_err(|_| format!("--shard {text}: I is not a whole number"))?;
    let n: usize = n
        .parse()
        .map_err(|_| format!("--shard {text}: N is not a whole number"))?;
    if n == 0 || i >= n {
        return Err(format!("--shard {text}: need 0 <= I < N"));
    }
    Ok((i, n))
}

const HEADER: &str = "index,speed_mps,mu,payload_kg,max_eta_predicted,margin,predicted_slip,critical_speed_predicted_mps,engine_slip,max_slip_speed_mps,final_position_error_m,scenario,grid_points,grid,error";

/// Columns of [`HEADER`].
const COLUMNS: usize = 15;

/// The columns that hold a number (or nothing, when the run failed) after the index.
const NUMERIC: [usize; 8] = [1, 2, 3, 4, 5, 7, 9, 10];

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
            let name = ["speed", "mu", "payload"][*p as usize];
            Error::invalid(
                Path::new("<command line>"),
                format!("--vary {name}={}", fmt_num(*v)),
                why,
            )
        })?;
    }
    Ok(s)
}

/// The grid point with index `k` (the last axis varies fastest).
fn point_at(axes: &[Axis], mut k: usize) -> BTreeMap<Param, f64> {
    let mut point = BTreeMap::new();
    for a in axes.iter().rev() {
        point.insert(a.param, a.values[k % a.values.len()]);
        k /= a.values.len();
    }
    point
}

/// The grid in one CSV field: each axis as `param:first..last/count`, in axis order.
fn grid_id(axes: &[Axis]) -> String {
    axes.iter()
        .map(|a| {
            let name = ["speed", "mu", "payload"][a.param as usize];
            let (first, last) = (a.values[0], a.values[a.values.len() - 1]);
            format!("{name}:{first}..{last}/{}", a.values.len())
        })
        .collect::<Vec<_>>()
        .join(" ")
}

fn row(index: usize, grid_points: usize, grid: &str, s: &Scenario) -> String {
    let tail = format!("{},{grid_points},{grid}", s.name);
    let head = format!(
        "{index},{},{},{}",
        s.trajectory.cruise_speed_mps, s.mu, s.payload.mass_kg
    );
    match run_scenario(s, |_, _| {}).and_then(|r| check_finite(&r).map(|()| r)) {
        Ok(r) => format!(
            "{head},{},{},{},{},{},{},{},{tail},",
            r.analytic.prediction.max_eta,
            r.analytic.prediction.margin(),
            r.comparison.predicted_slip,
            r.critical
                .speed_mps
                .map_or(String::new(), |v| v.to_string()),
            r.comparison.engine_slip,
            r.comparison.slip[0]
                .max_slip_speed_mps
                .max(r.comparison.slip[1].max_slip_speed_mps),
            r.comparison.final_position_error_m
        ),
        Err(e) => format!(
            "{head},,,,,,,,{tail},\"{}\"",
            format!("{e:#}").replace('"', "'")
        ),
    }
}

/// (x, y) points of one plotted line.
type Curve = Vec<(f64, f64)>;

/// Plots of a sweep CSV: max η (predicted) and max slip speed (engine) against the first varied
/// parameter, one line per combination of the others.
fn plot(rows: &[Vec<String>], first: Param, dir: &Path) -> Result<()> {
    let col = |p: Param| match p {
        Param::Speed => 1,
        Param::Mu => 2,
        Param::Payload => 3,
    };
    let x = col(first);
    let mut groups: BTreeMap<String, (Curve, Curve)> = BTreeMap::new();
    for r in rows {
        let others: Vec<String> = [1, 2, 3]
            .iter()
            .filter(|c| **c != x)
            .map(|c| format!("{}={}", ["", "speed", "mu", "payload"][*c], r[*c]))
            .collect();
        let (Ok(xv), Ok(eta), Ok(slip)) = (
            r[x].parse::<f64>(),
            r[4].parse::<f64>(),
            r[9].parse::<f64>(),
        ) else {
            continue;
        };
        let g = groups.entry(others.join(" ")).or_default();
        g.0.push((xv, eta));
        g.1.push((xv, slip));
    }
    let eta: Vec<(String, Vec<(f64, f64)>)> = groups
        .iter()
        .map(|(k, v)| (format!("max eta predicted {k}"), v.0.clone()))
        .collect();
    let slip: Vec<(String, Vec<(f64, f64)>)> = groups
        .iter()
        .map(|(k, v)| (format!("max slip speed engine {k}"), v.1.clone()))
        .collect();
    xy_chart(
        &dir.join("sweep_eta.png"),
        "predicted max eta",
        first.name(),
        "max eta",
        eta,
    )?;
    xy_chart(
        &dir.join("sweep_slip.png"),
        "engine max slip speed",
        first.name(),
        "m/s",
        slip,
    )
}

fn parse_rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.splitn(COLUMNS, ',').map(str::to_string).collect())
        .collect()
}

pub fn run(
    file: &Path,
    vary: Vec<String>,
    shard: Option<String>,
    out: Option<PathBuf>,
    engine_critical: bool,
) -> Result<Outcome> {
    let base = Scenario::load(file)?;
    let bad = |m: String| Error::invalid(Path::new("<command line>"), "--vary/--shard", m);
    let mut axes: Vec<Axis> = vary
        .iter()
        .map(|v| parse_axis(v))
        .collect::<std::result::Result<_, _>>()
        .map_err(bad)?;
    if axes.is_empty() {
        return Err(bad("give at least one --vary NAME=A:B:STEP".into()));
    }
    let first = axes[0].param;
    axes.sort_by_key(|a| a.param);
    axes.dedup_by_key(|a| a.param);
    let (shard_i, shard_n) = shard
        .as_deref()
        .map(parse_shard)
        .transpose()
        .map_err(bad)?
        .unwrap_or((0, 1));
    // The grid, in a fixed order, never materialised: its size is bounded up front and a shard
    // decodes its own indices.
    let grid_points = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
        .filter(|n| *n <= MAX_GRID_POINTS)
        .ok_or_else(|| {
            let n: f64 = axes.iter().map(|a| a.values.len() as f64).product();
            bad(format!(
                "the grid has {} points, above the limit of {MAX_GRID_POINTS} (each point is a full simulation)",
                fmt_num(n)
            ))
        })?;
    // Every value of every axis must be possible on its own, before any run.
    for a in &axes {
        for v in &a.values {
            apply(&base, &BTreeMap::from([(a.param, *v)]))?;
        }
    }
    let grid = grid_id(&axes);
    let points: Vec<(usize, Scenario)> = (shard_i..grid_points)
        .step_by(shard_n)
        .map(|k| apply(&base, &point_at(&axes, k)).map(|s| (k, s)))
        .collect::<Result<_>>()?;
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}_sweep", base.name)));
    check_out_folder(&out)?;
    let bar = ProgressBar::new(points.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("sweep [{bar:40}] {pos}/{len} ({eta})")
            .expect("static template")
            .progress_chars("=> "),
    );
    let clock = std::time::Instant::now();
    let rows: Vec<String> = points
        .par_iter()
        .map(|(k, s)| {
            let r = row(*k, grid_points, &grid, s);
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    let grid_s = clock.elapsed().as_secs_f64();
    let csv_name = if shard_n > 1 {
        format!("sweep.shard-{shard_i}-of-{shard_n}.csv")
    } else {
        "sweep.csv".into()
    };
    let body = format!("{HEADER}\n{}\n", rows.join("\n"));
    write_atomic(&out.join(&csv_name), body.as_bytes())?;
    if shard_n == 1 {
        plot(&parse_rows(&body), first, &out)?;
    }
    println!(
        "{} grid points in {grid_s:.1} s -> {}",
        rows.len(),
        out.join(&csv_name).display()
    );
    if engine_critical && shard_i == 0 {
        let a = analytic(&base)?;
        let predicted = critical(&base, &a).speed_mps;
        let engine = engine_critical_speed(
            &base,
            predicted.unwrap_or(base.trajectory.cruise_speed_mps),
            0.01,
        );
        let ratio = match (predicted, engine) {
            (Some(p), Some(e)) if p > 0.0 => Some(e / p),
            _ => None,
        };
        let json = serde_json::json!({
            "scenario": base.name,
            "critical_speed_predicted_mps": predicted,
            "critical_speed_engine_mps": engine,
            "engine_over_predicted": ratio,
            "engine_bisection_tolerance_mps": 0.01,
        });
        write_atomic(
            &out.join("critical.json"),
            (serde_json::to_string_pretty(&json).expect("plain data") + "\n").as_bytes(),
        )?;
        println!(
            "critical speed: predicted {}, engine {}, ratio {}",
            predicted.map_or("none".into(), |v| format!("{v:.3} m/s")),
            engine.map_or("none".into(), |v| format!("{v:.3} m/s")),
            ratio.map_or("-".into(), |r| format!("{r:.3}"))
        );
    }
    Ok(Outcome::Ok)
}

/// `cosim sweep-merge OUT SHARD.csv...`: one CSV (sorted by grid index) and its plots. The
/// shards must come from one sweep (one scenario, one grid size), each index exactly once, and
/// together cover the whole grid.
pub fn merge(out: &Path, shards: &[PathBuf], first: &str) -> Result<Outcome> {
    let cli = Path::new("<command line>");
    let first = match first {
        "speed" => Param::Speed,
        "mu" => Param::Mu,
        "payload" => Param::Payload,
        other => {
            return Err(Error::invalid(
                cli,
                "--by",
                format!("unknown parameter '{other}' (speed, mu, payload)"),
            ));
        }
    };
    if shards.is_empty() {
        return Err(Error::invalid(cli, "SHARDS", "give at least one shard CSV"));
    }
    check_out_folder(out)?;
    let mut rows: BTreeMap<usize, (Vec<String>, &Path)> = BTreeMap::new();
    let mut sweep: Option<(String, usize, String, &Path)> = None;
    for f in shards {
        let text = crate::error::read_text(f)?;
        if text.lines().next() != Some(HEADER) {
            return Err(Error::invalid(f, "header", "not a cosim sweep CSV"));
        }
        for (line, r) in parse_rows(&text).into_iter().enumerate() {
            let at = |what: &str| format!("row {}{what}", line + 2);
            let (k, name, n, grid) = check_row(&r).map_err(|m| Error::invalid(f, at(""), m))?;
            match &sweep {
                None => sweep = Some((name.to_string(), n, grid.to_string(), f.as_path())),
                Some((s0, n0, g0, f0)) if s0 != name || *n0 != n || g0 != grid => {
                    return Err(Error::invalid(
                        f,
                        at(" scenario, grid_points, grid"),
                        format!(
                            "from scenario '{name}', grid {grid} ({n} points), but {} is from '{s0}', grid {g0} ({n0} points): shards of different sweeps",
                            f0.display()
                        ),
                    ));
                }
                _ => {}
            }
            if let Some((_, f0)) = rows.get(&k) {
                return Err(Error::invalid(
                    f,
                    at(" index"),
                    format!(
                        "grid index {k} is also in {}: a shard given twice?",
                        f0.display()
                    ),
                ));
            }
            rows.insert(k, (r, f.as_path()));
        }
    }
    let Some((_, n, _, _)) = sweep else {
        return Err(Error::invalid(
            &shards[0],
            "rows",
            "the shards hold no rows",
        ));
    };
    let missing: Vec<usize> = (0..n).filter(|k| !rows.contains_key(k)).collect();
    if let Some(k) = missing.first() {
        return Err(Error::invalid(
            cli,
            "SHARDS",
            format!(
                "{} of the {n} grid points are in no shard (the first: index {k}): a shard is missing",
                missing.len()
            ),
        ));
    }
    let body: Vec<String> = rows.values().map(|(r, _)| r.join(",")).collect();
    let text = format!("{HEADER}\n{}\n", body.join("\n"));
    write_atomic(&out.join("sweep.csv"), text.as_bytes())?;
    plot(&parse_rows(&text), first, out)?;
    println!(
        "{} rows from {} shards -> {}",
        rows.len(),
        shards.len(),
        out.join("sweep.csv").display()
    );
    Ok(Outcome::Ok)
}

/// Checks one shard row: every column, numbers where numbers belong, the index inside the grid.
/// Gives (index, scenario, grid points, grid).
fn check_row(r: &[String]) -> std::result::Result<(usize, &str, usize, &str), String> {
    if r.len() != COLUMNS {
        return Err(format!("has {} columns, not {COLUMNS}", r.len()));
    }
    let k: usize = r[0]
        .parse()
        .map_err(|_| format!("index '{}' is not a whole number", r[0]))?;
    let n: usize = r[12]
        .parse()
        .map_err(|_| format!("grid_points '{}' is not a whole number", r[12]))?;
    if n > MAX_GRID_POINTS {
        return Err(format!(
            "grid_points {n} is above the limit of {MAX_GRID_POINTS}: not a cosim sweep"
        ));
    }
    if k >= n {
        return Err(format!("index {k} is outside the grid of {n} points"));
    }
    for c in NUMERIC {
        let v = &r[c];
        let required = c <= 3;
        if (required || !v.is_empty()) && !v.parse::<f64>().is_ok_and(f64::is_finite) {
            let col = HEADER.split(',').nth(c).unwrap_or("?");
            return Err(format!("{col} '{v}' is not a finite number"));
        }
    }
    Ok((k, &r[11], n, &r[13]))
}
