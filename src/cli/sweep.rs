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
use crate::report::write_atomic;
use crate::report::xy_chart;
use crate::scenario::Scenario;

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
        let n = ((b - a) / step + 1e-9).floor() as usize;
        if n > 100_000 {
            return Err(format!("--vary {text}: {} points is too many", n + 1));
        }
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

const HEADER: &str = "index,speed_mps,mu,payload_kg,max_eta_predicted,margin,predicted_slip,critical_speed_predicted_mps,engine_slip,max_slip_speed_mps,final_position_error_m,error";

fn apply(base: &Scenario, point: &BTreeMap<Param, f64>) -> Result<Scenario> {
    let mut s = base.clone();
    for (p, v) in point {
        s = match p {
            Param::Speed => s.with_speed(*v)?,
            Param::Mu => s.with_mu(*v)?,
            Param::Payload => s.with_payload_kg(*v)?,
        };
    }
    Ok(s)
}

fn row(index: usize, s: &Scenario) -> String {
    let head = format!(
        "{index},{},{},{}",
        s.trajectory.cruise_speed_mps, s.mu, s.payload.mass_kg
    );
    match run_scenario(s, |_, _| {}) {
        Ok(r) => format!(
            "{head},{},{},{},{},{},{},{},",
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
        Err(e) => format!("{head},,,,,,,,\"{}\"", format!("{e:#}").replace('"', "'")),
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
        .map(|l| l.splitn(12, ',').map(str::to_string).collect())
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
    // The grid, in a fixed order.
    let mut grid: Vec<BTreeMap<Param, f64>> = vec![BTreeMap::new()];
    for a in &axes {
        grid = grid
            .into_iter()
            .flat_map(|p| {
                a.values.iter().map(move |v| {
                    let mut q = p.clone();
                    q.insert(a.param, *v);
                    q
                })
            })
            .collect();
    }
    let points: Vec<(usize, Scenario)> = grid
        .iter()
        .enumerate()
        .filter(|(k, _)| k % shard_n == shard_i)
        .map(|(k, p)| apply(&base, p).map(|s| (k, s)))
        .collect::<Result<_>>()?;
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}_sweep", base.name)));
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
            let r = row(*k, s);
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

/// `cosim sweep-merge OUT SHARD.csv...`: one CSV (sorted by grid index) and its plots.
pub fn merge(out: &Path, shards: &[PathBuf], first: &str) -> Result<Outcome> {
    let first = parse_axis(&format!("{first}=0"))
        .map_err(|m| Error::invalid(Path::new("<command line>"), "--by", m))?
        .param;
    let mut rows: BTreeMap<usize, Vec<String>> = BTreeMap::new();
    for f in shards {
        let text = crate::error::read_text(f)?;
        if text.lines().next() != Some(HEADER) {
            return Err(Error::invalid(f, "header", "not a cosim sweep CSV"));
        }
        for r in parse_rows(&text) {
            let k: usize = r[0]
                .parse()
                .map_err(|_| Error::invalid(f, "index", format!("bad index '{}'", r[0])))?;
            rows.insert(k, r);
        }
    }
    let body: Vec<String> = rows.values().map(|r| r.join(",")).collect();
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
