//! §7: the engine's per-wheel lateral force against the two split rules, and the warm start's
//! relaxation length.

use std::fmt::Write as _;
use std::path::Path;

use super::words::{claim, load};
use crate::dynamics::LateralSplit;
use crate::error::Result;
use crate::pipeline::{RunResult, run_scenario};
use crate::scenario::Scenario;
use crate::series::rms;

/// One row of §7's table: a run's engine lateral force per wheel against the two split rules
/// applied to the model's total, N; the force left at rest, N; and the worst η of each side.
struct SplitRow {
    vs_load_proportional_n: [f64; 2],
    vs_equal_n: [f64; 2],
    rest_n: [f64; 2],
    engine_max_eta: f64,
    model_max_eta: f64,
}

impl SplitRow {
    fn of(r: &RunResult) -> SplitRow {
        let eng = &r.engine.steps;
        let pred = &r.analytic.prediction.samples;
        let split = |rule: LateralSplit, w: usize| {
            rms(pred.iter().zip(eng).map(|(p, e)| {
                let model = rule.split(
                    p.lateral_n[0] + p.lateral_n[1],
                    [p.normal_n[0], p.normal_n[1]],
                );
                e.friction_lateral_n[w] - model[w]
            }))
        };
        let max_eta =
            |f: &dyn Fn(usize) -> f64| (0..eng.len().min(pred.len())).map(f).fold(0.0, f64::max);
        SplitRow {
            vs_load_proportional_n: [0, 1].map(|w| split(LateralSplit::LoadProportional, w)),
            vs_equal_n: [0, 1].map(|w| split(LateralSplit::Equal, w)),
            rest_n: eng.last().map_or([0.0; 2], |e| e.friction_lateral_n),
            engine_max_eta: max_eta(&|k| eng[k].eta[0].max(eng[k].eta[1])),
            model_max_eta: max_eta(&|k| pred[k].eta[0].max(pred[k].eta[1])),
        }
    }
}

/// The relaxation lengths §7 runs besides rapier's own (∞) and the scenario's: one long enough
/// to keep some preload, m.
const LONG_RELAXATION_M: f64 = 0.05;
/// ... and one shorter than the default, m.
const SHORT_RELAXATION_M: f64 = 0.002;
/// The cruise speeds of §7's open-loop runs, m/s.
const OPEN_LOOP_SPEEDS_MPS: [f64; 2] = [0.2, 1.0];

/// §7: the engine's per-wheel lateral force against the two split rules, and what the warm
/// start's relaxation length does to it.
pub(super) fn section_lateral_split(
    o: &mut String,
    scenarios: &Path,
    near: &RunResult,
) -> Result<()> {
    let s = &near.scenario;
    let _ = writeln!(o, "## 7. How the lateral force splits between the wheels\n");
    let _ = writeln!(
        o,
        "Two rigid contacts on one axle make the split of the lateral force statically indeterminate: the model needs a rule (`model.lateral_split`), and the engine's solver picks one by how it converges. rapier warm-starts every contact with the impulse of the previous step; left as it is, that keeps whatever antisymmetric pair (the wheels squeezing each other) a bend leaves behind, for ever. cosim makes the engine's contacts forget their impulse over a rolling distance, `engine.friction_relaxation_length_m` = {} m (as a tyre relaxes its lateral deflection; at rest nothing is forgotten, so stiction holds). On the paper path at {} m/s (`{}`), RMS of engine minus model lateral force per wheel (left, right), with the model's lateral force RMS for scale:\n",
        s.engine.friction_relaxation_length_m, s.trajectory.cruise_speed_mps, s.name
    );
    let _ = writeln!(
        o,
        "| relaxation length | vs load-proportional | vs equal | at rest after the path | engine max η (model, equal) |\n|---|---|---|---|---|"
    );
    let lengths = [
        f64::INFINITY,
        LONG_RELAXATION_M,
        s.engine.friction_relaxation_length_m,
        SHORT_RELAXATION_M,
    ];
    let mut rows = Vec::new();
    for l in lengths {
        let row = if l == s.engine.friction_relaxation_length_m {
            SplitRow::of(near)
        } else {
            let mut v = s.clone();
            v.engine.friction_relaxation_length_m = l;
            SplitRow::of(&run_scenario(&v, |_, _| {})?)
        };
        let _ = writeln!(
            o,
            "| {} | {:.3} / {:.3} N | {:.3} / {:.3} N | {:+.3} / {:+.3} N | {:.3} ({:.3}) |",
            if l.is_finite() {
                format!("{l} m")
            } else {
                "∞ (rapier's own)".into()
            },
            row.vs_load_proportional_n[0],
            row.vs_load_proportional_n[1],
            row.vs_equal_n[0],
            row.vs_equal_n[1],
            row.rest_n[0],
            row.rest_n[1],
            row.engine_max_eta,
            row.model_max_eta,
        );
        rows.push(row);
    }
    // rows: ∞, long, the scenario's, short.
    let worst = |v: [f64; 2]| v[0].max(v[1]);
    let equal_sentence = claim(
        worst(rows[2].vs_equal_n) < worst(rows[2].vs_load_proportional_n),
        "Once the preload is gone the engine shares the lateral force equally, not in proportion to the loads",
        "at the scenario's relaxation length the engine is not closer to `equal` than to `load_proportional`",
    )?;
    let hundredths = claim(
        worst(rows[2].vs_equal_n) < 0.05 && worst(rows[1].vs_equal_n) > worst(rows[2].vs_equal_n),
        "the split is within a few hundredths of a newton of `equal`",
        "the scenario's row is not within 0.05 N of `equal`, or the longer length's row is not farther",
    )?;
    let lateral_rms = rms(near
        .analytic
        .prediction
        .samples
        .iter()
        .flat_map(|p| p.lateral_n));
    let open = load(scenarios, "paper_open_loop")?;
    let l0 = open.engine.friction_relaxation_length_m;
    let err_mm = open_loop_errors_mm(
        &open,
        [f64::INFINITY, l0, SHORT_RELAXATION_M],
        OPEN_LOOP_SPEEDS_MPS,
    )?;
    let [v_slow, v_fast] = OPEN_LOOP_SPEEDS_MPS;
    let _ = writeln!(
        o,
        "\n(model lateral force RMS per wheel {lateral_rms:.3} N.) {equal_sentence}, as two rigid contacts of equal lateral compliance do; so `equal` is the model's default (with the saturation rule of §5). The relaxation length trades the preload against open-loop tracking: the shorter it is, the less of its last impulse a contact keeps and the more the robot creeps sideways in every bend. `paper_open_loop`, final position error at {v_slow:.1} / {v_fast:.1} m/s: {:.1} / {:.1} mm with rapier's own warm start, {:.1} / {:.1} mm at {l0} m, {:.1} / {:.1} mm at {SHORT_RELAXATION_M} m. At {l0} m {hundredths} (at {LONG_RELAXATION_M} m it is not yet) while the open-loop error stays near an independent soft-contact engine's on a like robot and path (7 mm and 31 mm, measured outside cosim and not re-run here).\n",
        err_mm[0][0], err_mm[0][1], err_mm[1][0], err_mm[1][1], err_mm[2][0], err_mm[2][1],
    );
    Ok(())
}

/// The open-loop scenario's final position error, mm, per relaxation length (rows) and
/// cruise speed (columns).
fn open_loop_errors_mm(
    open: &Scenario,
    lengths_m: [f64; 3],
    speeds_mps: [f64; 2],
) -> Result<Vec<[f64; 2]>> {
    let err_mm = |l: f64, v: f64| -> Result<f64> {
        let mut s = open.with_speed(v)?;
        s.engine.friction_relaxation_length_m = l;
        Ok(1e3
            * run_scenario(&s, |_, _| {})?
                .comparison
                .final_position_error_m)
    };
    lengths_m
        .into_iter()
        .map(|l| Ok([err_mm(l, speeds_mps[0])?, err_mm(l, speeds_mps[1])?]))
        .collect()
}
