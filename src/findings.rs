//! The findings document (`docs/findings.md`): the paper's claims next to what cosim measures.
//! Every measured number in it comes from runs made while it is generated (the settings it
//! names, such as §7's relaxation lengths and speeds, are the constants those runs use),
//! except the independent engine's figures quoted in §7, which say so. Every qualitative
//! sentence is chosen from the numbers it summarises ([`slip_words`], [`both_sides_words`], …)
//! or asserted against them ([`claim`]: a premise that no longer holds stops the generation).

use std::fmt::Write as _;
use std::path::Path;

use crate::compare::{ENGINE_AT_LIMIT_ETA, both_contacts_at_limit};
use crate::dynamics::LateralSplit;
use crate::engine::EngineStep;
use crate::error::Result;
use crate::friction::FrictionEstimate;
use crate::output::OutFile;
use crate::pipeline::{
    RunResult, critical_speed_of, engine_critical, engine_friction_limit_speed, run_scenario,
    speed_ratio,
};
use crate::scenario::Scenario;
use crate::series::rms;
use crate::trajectory::PathFeatureKind;

fn load(root: &Path, name: &str) -> Result<Scenario> {
    Scenario::load(&root.join(format!("{name}.toml")))
}

fn run(root: &Path, name: &str) -> Result<RunResult> {
    run_scenario(&load(root, name)?, |_, _| {})
}

fn mps(v: Option<f64>) -> String {
    v.map_or("none".into(), |v| format!("{v:.3} m/s"))
}

/// A scenario's `engine.abort_divergence_m`, m.
fn fmt_limit(limit_m: Option<f64>) -> String {
    limit_m.map_or("(no limit)".into(), |m| format!("{m}"))
}

/// Size of the step in `f` across time `t`: the change over the two samples around it (to be
/// set against [`median_step`], to tell a jump from smooth change).
fn jump_at(t_s: &[f64], f: &[f64], t: f64) -> f64 {
    let k = t_s.partition_point(|x| *x < t).clamp(1, f.len() - 1);
    (f[k] - f[k - 1]).abs()
}

/// The median step size of `f` over the run.
fn median_step(f: &[f64]) -> f64 {
    let mut d: Vec<f64> = f.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    d.sort_by(f64::total_cmp);
    d.get(d.len() / 2).copied().unwrap_or(0.0)
}

/// Who slips, in words, from the two sides' verdicts.
fn slip_words(predicted: bool, engine: bool) -> &'static str {
    match (predicted, engine) {
        (false, false) => "**no slip on either side**",
        (true, true) => "**slip on both sides**",
        (true, false) => "**slip predicted, none in the engine**",
        (false, true) => "**slip in the engine, none predicted**",
    }
}

/// What the two sides' slip verdicts say together, for a run whose model reading is in doubt.
fn both_sides_words(predicted: bool, engine: bool) -> &'static str {
    match (predicted, engine) {
        (false, true) => {
            "predicts no slip, so the two sides disagree completely: this reading of the paper's model cannot produce its own trajectory"
        }
        (true, true) => "predicts slip too, so both sides agree that this reading slips",
        (true, false) => {
            "predicts slip while the engine's wheels hold, so the two sides disagree the other way round"
        }
        (false, false) => {
            "predicts no slip either: the two sides agree that this reading does not make the wheels slip, but neither follows the trajectory the torques were computed for"
        }
    }
}

/// Whether the engine's wheels slip, in words (`still reports no slip` / `slips`).
fn engine_slip_words(engine: bool) -> &'static str {
    if engine {
        "does slip"
    } else {
        "still reports no slip"
    }
}

/// A sentence whose premise `holds` is asserted: `sentence` when it holds, else an error that
/// stops the generation and names the premise.
fn claim<'a>(holds: bool, sentence: &'a str, premise: &str) -> Result<&'a str> {
    if holds {
        Ok(sentence)
    } else {
        Err(crate::Error::invalid(
            Path::new("docs/findings.md"),
            "findings",
            format!(
                "the sentence \"{sentence}\" no longer follows from the runs ({premise}): rewrite it"
            ),
        ))
    }
}

/// The scenarios of `scenarios` and every file they read: what the findings must not
/// overwrite.
pub(crate) fn input_files(scenarios: &Path) -> Result<Vec<std::path::PathBuf>> {
    let mut files = Vec::new();
    let entries = std::fs::read_dir(scenarios).map_err(|source| crate::Error::Read {
        path: scenarios.to_path_buf(),
        source,
    })?;
    for entry in entries.flatten() {
        let p = entry.path();
        files.push(p.clone());
        if p.extension().is_some_and(|e| e == "toml") {
            files.extend(Scenario::load(&p)?.input_files());
        }
    }
    Ok(files)
}

/// Writes the findings document ([`generate`]) to `out`, which must not be one of the
/// scenarios' [`input_files`] (checked before any run).
pub(crate) fn write(scenarios: &Path, out: &Path, force: bool) -> Result<()> {
    let inputs = input_files(scenarios)?;
    let inputs: Vec<&Path> = inputs.iter().map(std::path::PathBuf::as_path).collect();
    let file = OutFile::check(out, TITLE, force, &inputs)?;
    let doc = generate(scenarios)?;
    file.write(doc.as_bytes())
}

/// The findings document, from runs of the scenarios in `scenarios` (Markdown).
pub(crate) fn generate(scenarios: &Path) -> Result<String> {
    let mut o = String::new();
    title(&mut o);
    let paper = run(scenarios, "paper")?;
    section_paper_slip(&mut o, scenarios, &paper)?;
    section_torque_jumps(&mut o, scenarios, &paper)?;
    section_omega(&mut o, scenarios, &paper)?;
    section_friction_drag(&mut o, scenarios, &paper)?;
    let base = &paper.scenario;
    let predicted = paper.critical.speed_mps;
    section_critical_speed(&mut o, base, predicted)?;
    section_load_and_mu(&mut o, base, predicted)?;
    let near = run(scenarios, "paper_near_critical")?;
    section_lateral_split(&mut o, scenarios, &near)?;
    section_fastest_profile(&mut o, scenarios)?;
    section_second_engine(&mut o);
    Ok(o)
}

/// §9: where the engine-against-engine figures are. They need the `mujoco` feature and its
/// library, which this document's build does not, so they live in docs/mujoco.md, regenerated
/// by `check --confirm`.
fn section_second_engine(o: &mut String) {
    let _ = writeln!(
        o,
        "\n## 9. A second contact model: MuJoCo against rapier\n\nEvery engine figure above is rapier's. The same robot, commands and start run on MuJoCo (`--features mujoco`, `[engine] backend = \"mujoco\"`, `cosim check --confirm`); docs/mujoco.md has, for every shipped scenario, the per-wheel normal and lateral force RMS differences, the slip onsets and intervals and the final positions of the two engines, with each disagreement measured and explained (regenerated by `cosim check --confirm --out DIR` and `scripts/mujoco-table.py`), and docs/engine-formulation.md the two rapier defects that comparison found (the friction read-back above 4.6 m/s, the wheel spin rapier resolves)."
    );
}

/// §8: the friction-limited profile of the paper path (`paper_fastest`), its time against the
/// constant cruise at the critical speed, and the engine's check of it.
fn section_fastest_profile(o: &mut String, scenarios: &Path) -> Result<()> {
    let s = load(scenarios, "paper_fastest")?;
    let r = crate::profile::profile(&s)?;
    let f = &r.fastest;
    let _ = writeln!(
        o,
        "## 8. The fastest profile that holds on the paper path
"
    );
    let peak = f.points.iter().map(|p| p.v_mps).fold(0.0, f64::max);
    let share = |b: crate::dynamics::Binding| {
        100.0 * f.points.iter().filter(|p| p.binds == b).count() as f64 / f.points.len() as f64
    };
    let _ = writeln!(
        o,
        "`cosim profile scenarios/paper_fastest.toml` times the paper path for the fastest motion from rest to rest that keeps both wheels at η ≤ {:.2} under the model (load transfer and lateral split included), with |V̇| ≤ {} m/s² (TOPP-RA's reachability passes on a {} mm arc-length grid): {:.3} s, peaking at {peak:.3} m/s. Friction holds the speed over {:.0} % of the path, the acceleration bound over {:.0} %, and braking for a bend ahead over {:.0} %.",
        f.eta_max,
        s.trajectory.accel_limit_mps2,
        crate::pipeline::PROFILE_GRID_M * 1e3,
        f.duration_s(),
        share(crate::dynamics::Binding::Friction),
        share(crate::dynamics::Binding::Accel),
        share(crate::dynamics::Binding::Braking),
    );
    match (r.margin_cruise, r.saved()) {
        (Some((v, a, t)), Some(saved)) => {
            let _ = writeln!(
                o,
                "The fastest constant-cruise profile within the same limits (η ≤ {:.2} under the same model and saturation rule, ramps at {a:.3} m/s², the best of a ladder down from the bound) cruises at {v:.3} m/s and takes {t:.3} s: the friction-limited profile is {saved:.3} s ({:.0} %) faster, by going faster on the straights and braking only for the bends.",
                f.eta_max,
                100.0 * saved / t
            );
        }
        _ => {
            let _ = writeln!(
                o,
                "No constant-cruise profile keeps the profile's limits on this path, so there is no constant cruise to compare with."
            );
        }
    }
    let words = |c: &crate::profile::EngineCheck| {
        let model = if c.model_slips {
            format!(
                "the model predicts slip from s = {:.2} m (max η {:.2})",
                c.model_slip_from_s_m.unwrap_or(f64::NAN),
                c.model_max_eta
            )
        } else {
            format!("the model predicts none (max η {:.3})", c.model_max_eta)
        };
        let engine = if c.engine_slips {
            format!(
                "slips from s = {:.2} m",
                c.engine_slip_from_s_m.unwrap_or(f64::NAN)
            )
        } else {
            format!(
                "holds (final position error {:.3} m)",
                c.final_position_error_m
            )
        };
        format!(
            "{engine}; {model}: {}",
            c.disagreement
                .as_deref()
                .map_or("they agree".to_string(), |d| format!("they part ({d})"))
        )
    };
    if let [one, above] = r.checks.as_slice() {
        let _ = writeln!(
            o,
            "\nThe engine, driven by the model's torques along this profile, {} at 1×; with every speed × {} (accelerations × {:.2}) it {}.\n",
            words(one),
            above.scale,
            above.scale * above.scale,
            words(above)
        );
    }
    Ok(())
}

/// The document's title and where it comes from.
/// The document's first line: what marks a file as one `findings` wrote (and may replace).
const TITLE: &str = "# Findings: the paper's claims against a contact model\n";

fn title(o: &mut String) {
    let _ = writeln!(o, "{TITLE}");
    let _ = writeln!(
        o,
        "Generated by `cargo run -- findings` from the scenarios in `scenarios/`; do not edit by hand.\n"
    );
}

/// The motion phase of a sample with acceleration `v_dot_mps2`, in words.
fn phase(v_dot_mps2: f64) -> &'static str {
    if v_dot_mps2 > 0.0 {
        "start-up acceleration"
    } else if v_dot_mps2 < 0.0 {
        "final braking"
    } else {
        "cruise"
    }
}

/// §1: the model's slip prediction and the engine's slip on the paper's path (`paper`), and
/// how far the engine's robot ends from the path open loop (`paper_open_loop`) and with the PI.
fn section_paper_slip(o: &mut String, scenarios: &Path, paper: &RunResult) -> Result<()> {
    let p = &paper.analytic;
    let w = p.prediction.max_eta_at.1;
    let at = p.prediction.tightest.unwrap_or(p.reference.samples[0]);
    let residual =
        paper.comparison.torque_residual_rms_nm[0].max(paper.comparison.torque_residual_rms_nm[1]);
    let _ = writeln!(
        o,
        "## 1. Does the robot slip on the paper's path at {:.1} m/s?\n",
        paper.scenario.trajectory.cruise_speed_mps
    );
    let _ = writeln!(
        o,
        "The paper concludes that at the inflexion points \"there is a slippage between the wheel and the road surface\". With the traction reading of friction (μ = {:.4} from Table 1), cosim predicts max η = {:.4} (margin {:.3}) on the {} wheel at t = {:.2} s, s = {:.2} m, during the {}. The engine's largest contact-point slip speed is {:.2e} m/s (left) and {:.2e} m/s (right), {} the {:.0} mm/s threshold: {}. The PI's residual torque is {:.1e} N m RMS{}. Peak torques: τ1 = {:.4} N m, τ2 = {:.4} N m.\n",
        paper.scenario.mu,
        p.prediction.max_eta,
        p.prediction.margin(),
        crate::model::WHEEL_NAMES[w],
        at.t_s,
        at.s_m,
        phase(at.v_dot_mps2),
        paper.comparison.slip[0].max_slip_speed_mps,
        paper.comparison.slip[1].max_slip_speed_mps,
        if paper.comparison.slip.iter().all(|w| {
            w.max_slip_speed_mps
                < paper
                    .scenario
                    .slip
                    .threshold_mps(paper.scenario.trajectory.cruise_speed_mps)
        }) {
            "below"
        } else {
            "against"
        },
        1e3 * paper
            .scenario
            .slip
            .threshold_mps(paper.scenario.trajectory.cruise_speed_mps),
        slip_words(
            paper.comparison.predicted_slip,
            paper.comparison.engine_slip
        ),
        residual,
        residual_words(residual, p.prediction.peak_tau_nm),
        p.prediction.peak_tau_nm[0],
        p.prediction.peak_tau_nm[1]
    );
    let open = run(scenarios, "paper_open_loop")?;
    let sink_m = paper.engine.consistency.wheel_radius_m - paper.engine.consistency.axle_height_m;
    let creep = paper.comparison.slip[0]
        .creep
        .fraction_of_rolled
        .max(paper.comparison.slip[1].creep.fraction_of_rolled);
    let _ = writeln!(
        o,
        "Driven open loop by the analytic torques alone (`paper_open_loop`), the engine's robot ends {:.4} m from the end of the path (worst on the way {:.4} m). With the wheel-speed PI (`paper`) it ends {:.4} m off. The engine's wheels sink {:.3} mm into the contact; a ball of the URDF's radius would roll on r minus half of it ({:.2} % less distance per turn) and the PI, pulling the wheels toward V/r, would leave the robot behind by as much. The engine grows each ball by half its settled sinkage (`engine.settled_rolling_radius`), and the contact points now creep {:.3} % of the distance rolled.\n",
        open.comparison.final_position_error_m,
        open.comparison.max_path_divergence_m,
        paper.comparison.final_position_error_m,
        1e3 * sink_m,
        50.0 * sink_m / paper.analytic.params.wheel_radius_m,
        100.0 * creep
    );
    Ok(())
}

/// What the PI's residual torque says about the feed-forward torques: below 1 % of the peak
/// torque they are what the contact model needs.
fn residual_words(residual_nm: f64, peak_tau_nm: [f64; 2]) -> &'static str {
    if residual_nm < 0.01 * peak_tau_nm[0].max(peak_tau_nm[1]) {
        ", under 1 % of the peak torque, so the feed-forward torques are what the contact model needs"
    } else {
        ", 1 % of the peak torque or more: the feed-forward torques miss part of what the contact model needs"
    }
}

/// The reference's yaw rate per sample, rad/s.
fn omega_radps(r: &RunResult) -> Vec<f64> {
    r.analytic
        .reference
        .samples
        .iter()
        .map(|s| s.omega_radps)
        .collect()
}

/// The largest change of `f` from one sample to the next.
fn max_step(f: &[f64]) -> f64 {
    f.windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max)
}

/// §2: the step of τ2 − τ1 at each knot and inflexion of the cubic path (`paper`), and the
/// jump of Ω on a degree-2 path (`paper_degree2`).
fn section_torque_jumps(o: &mut String, scenarios: &Path, paper: &RunResult) -> Result<()> {
    let p = &paper.analytic;
    let _ = writeln!(o, "## 2. Where do the torques jump: inflexions or knots?\n");
    let t: Vec<f64> = p.prediction.samples.iter().map(|d| d.t_s).collect();
    let diff: Vec<f64> = p
        .prediction
        .samples
        .iter()
        .map(|d| d.tau_nm[1] - d.tau_nm[0])
        .collect();
    let omega = omega_radps(paper);
    let med = median_step(&diff);
    let _ = writeln!(
        o,
        "Change of τ2 − τ1 across one {:.0} ms step at each marked point of the cubic path (median step over the run: {med:.2e} N m):\n",
        1e3 * paper.scenario.trajectory.dt_s
    );
    let _ = writeln!(
        o,
        "| point | kind | t (s) | ρ (m) | step of τ2 − τ1 (N m) | × median | Ω (rad/s) |\n|---|---|---|---|---|---|---|"
    );
    for f in p
        .features
        .iter()
        .filter(|f| matches!(f.kind, PathFeatureKind::Knot | PathFeatureKind::Inflexion))
    {
        let j = jump_at(&t, &diff, f.t_s);
        let kk = t.partition_point(|x| *x < f.t_s).min(omega.len() - 1);
        let _ = writeln!(
            o,
            "| {} | {:?} | {:.2} | {} | {:.2e} | {:.1} | {:+.4} |",
            f.label,
            f.kind,
            f.t_s,
            f.radius_m.map_or("∞".into(), |r| format!("{r:.3}")),
            j,
            j / med.max(1e-300),
            omega[kk]
        );
    }
    let d2 = run(scenarios, "paper_degree2")?;
    let _ = writeln!(
        o,
        "\nWith a cubic NURBS, κ is continuous: Ω passes through zero smoothly at a true inflexion (no jump), while dκ/ds, hence Ω̇ and τ2 − τ1, jumps by a finite amount at the knots. The paper's \"sudden jump from positive to negative\" of Ω is not a property of a C² curve. {}: its largest one-step change of Ω is {:.2e} rad/s against {:.2e} rad/s for the cubic, {} at {:.1} m/s the engine {} (max slip speed {:.2e} m/s).\n",
        claim(
            max_step(&omega_radps(&d2)) > 10.0 * max_step(&omega),
            "A degree-2 curve does jump",
            "its largest step of Ω is not ten times the cubic's"
        )?,
        max_step(&omega_radps(&d2)),
        max_step(&omega),
        if d2.comparison.engine_slip {
            "and"
        } else {
            "yet"
        },
        d2.scenario.trajectory.cruise_speed_mps,
        engine_slip_words(d2.comparison.engine_slip),
        d2.comparison.slip[0]
            .max_slip_speed_mps
            .max(d2.comparison.slip[1].max_slip_speed_mps)
    );
    Ok(())
}

/// §3: the heading drift of Eq. 9's Ω = 2V/ρ and where the engine's robot leaves the path
/// with it (`paper_omega`).
fn section_omega(o: &mut String, scenarios: &Path, paper: &RunResult) -> Result<()> {
    let om = run(scenarios, "paper_omega")?;
    let _ = writeln!(o, "## 3. The effect of Ω = 2V/ρ (Eq. 9 as printed)\n");
    let _ = writeln!(
        o,
        "Kinematics gives Ω = V/ρ. Integrated over the path, Eq. 9's Ω = 2V/ρ turns the robot by {:.3} rad more than the path does (the path's own heading change from start to end is {:.3} rad; the kinematic convention's drift is {:.1e} rad). Driven with those wheel speeds, the engine's robot {}.\n",
        om.analytic.reference.heading_drift_rad(),
        om.analytic
            .reference
            .samples
            .last()
            .map_or(0.0, |s| s.theta_rad)
            - om.analytic.reference.samples[0].theta_rad,
        paper.analytic.reference.heading_drift_rad(),
        match om.comparison.engine_stopped_off_path_at_s() {
            Some(t) => format!(
                "leaves the path by {} m at t = {t:.2} s",
                fmt_limit(om.scenario.engine.abort_divergence_m)
            ),
            None => format!(
                "stays on it (it ends {:.3} m off, worst {:.3} m)",
                om.comparison.final_position_error_m, om.comparison.max_path_divergence_m
            ),
        }
    );
    Ok(())
}

/// §4: the paper's friction reading as a torque loss, with both its conventions
/// (`paper_conventions`): the torques it asks for and what the engine does with them.
fn section_friction_drag(o: &mut String, scenarios: &Path, paper: &RunResult) -> Result<()> {
    let p = &paper.analytic;
    let drag = run(scenarios, "paper_conventions")?;
    let _ = writeln!(
        o,
        "## 4. The paper's friction reading (μN as a drag) in a contact model\n"
    );
    let _ = writeln!(
        o,
        "Reading Fms,i = μ N_i as a torque loss adds r μ N_i to each wheel. With both of the paper's conventions (`paper_conventions`: this reading and Eq. 9's Ω) the peak torques become τ1 = {:.4} N m and τ2 = {:.4} N m (traction reading: {:.4} and {:.4} N m). A real contact has no such drag, so the extra torque is all traction: {}. The model itself (max η {:.3}) {}.\n",
        drag.analytic.prediction.peak_tau_nm[0],
        drag.analytic.prediction.peak_tau_nm[1],
        p.prediction.peak_tau_nm[0],
        p.prediction.peak_tau_nm[1],
        match (
            drag.comparison.first_engine_slip_s(),
            drag.comparison.engine_stopped_off_path_at_s()
        ) {
            (Some(t), Some(stop)) => format!(
                "the engine's wheels start to slip at t = {t:.2} s and the robot is {} m off the path at t = {stop:.2} s",
                fmt_limit(drag.scenario.engine.abort_divergence_m)
            ),
            (Some(t), None) => format!(
                "the engine's wheels start to slip at t = {t:.2} s, and the robot ends {:.3} m off the path",
                drag.comparison.final_position_error_m
            ),
            (None, Some(stop)) => format!(
                "the engine's wheels grip (friction use up to {:.2}, under the limit) and the extra torque accelerates the robot, which is {} m off the path at t = {stop:.2} s",
                max_engine_eta(&drag.engine.steps),
                fmt_limit(drag.scenario.engine.abort_divergence_m)
            ),
            (None, None) => format!(
                "yet the engine's wheels do not slip (friction use up to {:.2}; the robot ends {:.3} m off the path)",
                max_engine_eta(&drag.engine.steps),
                drag.comparison.final_position_error_m
            ),
        },
        drag.analytic.prediction.max_eta,
        both_sides_words(drag.comparison.predicted_slip, drag.comparison.engine_slip)
    );
    Ok(())
}

/// Where §5's bisections start when the model finds no critical speed, m/s.
const HINT_WITHOUT_PREDICTION_MPS: f64 = 1.0;

/// How far §5's bisections narrow the engine's critical speed, m/s.
const BISECTION_TOLERANCE_MPS: f64 = 0.005;

/// An engine critical speed against the model's `predicted`, in percent (`-` without both).
fn vs_model(predicted: Option<f64>, engine_mps: Option<f64>) -> String {
    speed_ratio(predicted, engine_mps)
        .map_or("-".into(), |r| format!("{:+.1} %", 100.0 * (r - 1.0)))
}

/// The larger friction use η of the two wheels, worst over the steps.
fn max_engine_eta(steps: &[EngineStep]) -> f64 {
    steps
        .iter()
        .flat_map(|s| s.eta)
        .filter(|e| e.is_finite())
        .fold(0.0, f64::max)
}

/// The larger contact-point slip speed of the two wheels, worst over the steps, m/s.
fn max_contact_slip_speed_mps(steps: &[EngineStep]) -> f64 {
    steps
        .iter()
        .map(|s| s.slip_speed_mps[0].max(s.slip_speed_mps[1]))
        .fold(0.0, f64::max)
}

/// How long the engine's two contacts are at the friction limit together, s: each kept step
/// stands for the time to the next kept one (a long run keeps every few steps), the last for
/// `dt_s`.
fn time_at_friction_limit_s(steps: &[EngineStep], dt_s: f64) -> f64 {
    steps
        .iter()
        .enumerate()
        .filter(|(_, s)| both_contacts_at_limit(s))
        .map(|(k, s)| steps.get(k + 1).map_or(dt_s, |next| next.t_s - s.t_s))
        .sum()
}

/// §5: the model's critical speed against the engine's, by the friction limit and by the slip
/// criterion, and how much of the difference the criterion makes.
fn section_critical_speed(o: &mut String, base: &Scenario, predicted: Option<f64>) -> Result<()> {
    let _ = writeln!(o, "## 5. Critical speed: predicted vs the engine\n");
    let hint = predicted.unwrap_or(HINT_WITHOUT_PREDICTION_MPS);
    let tol = BISECTION_TOLERANCE_MPS;
    let at_limit = engine_friction_limit_speed(base, hint, tol);
    let slipping = engine_critical(base, predicted, HINT_WITHOUT_PREDICTION_MPS, tol).engine_mps;
    let _ = writeln!(
        o,
        "The model's critical speed is the largest cruise speed (same {:.2} m/s² ramps) at which the demand never exceeds what the two wheels can carry together (max η ≤ 1; a wheel at its limit while the other has room is held there, η = 1, since neither can slide sideways alone on a rigid axle): {} on the paper path. The engine's counterpart, with no threshold involved, is the largest speed at which its two wheel contacts never reach the friction limit together (both η ≥ {ENGINE_AT_LIMIT_ETA}): {} ({} against the model; bisection to {tol} m/s). The engine's slip criterion (contact-point slip speed above max({} m/s, {} V) for {} s) holds up to {} ({}) and fires above it.\n",
        base.trajectory.accel_limit_mps2,
        mps(predicted),
        mps(at_limit),
        vs_model(predicted, at_limit),
        base.slip.speed_floor_mps,
        base.slip.fraction_of_speed,
        base.slip.min_duration_s,
        mps(slipping),
        vs_model(predicted, slipping),
    );
    if let Some(v) = slipping {
        let steps = run_scenario(&base.with_speed(v)?, |_, _| {})?
            .verdict
            .engine
            .steps;
        let _ = writeln!(
            o,
            "At {}, the last speed the slip criterion passes, the engine's two contacts are at the friction limit together for {:.3} s and its contact points reach {:.1} mm/s (the criterion: above {:.1} mm/s for {:.0} ms): the gap between the friction limit and detected slip is the time a short excess of demand needs to build a measurable sliding speed, not a difference in the physics.\n",
            mps(Some(v)),
            time_at_friction_limit_s(&steps, base.trajectory.dt_s),
            1e3 * max_contact_slip_speed_mps(&steps),
            1e3 * base.slip.threshold_mps(v),
            1e3 * base.slip.min_duration_s,
        );
    }
    let creep = max_contact_slip_speed_mps(
        &run_scenario(&base.with_speed(0.9 * hint)?, |_, _| {})?
            .engine
            .steps,
    );
    let _ = writeln!(
        o,
        "The slip criterion moves the engine's critical speed (fraction of V set to 0, so the threshold is the floor alone; model {}). Rolling without sliding, at {:.3} m/s, the engine's contact points already move at up to {:.1} mm/s (the soft contact's creep under the moving load: a wheel's sinkage, which its grown ball makes up for at rest, changes with the load transfer), {}:\n",
        mps(predicted),
        0.9 * hint,
        1e3 * creep,
        if creep > THRESHOLD_FLOORS_MPS[0] {
            "so a threshold below that fires without any sliding"
        } else {
            "below every threshold of the table"
        }
    );
    threshold_table(o, base, predicted);
    Ok(())
}

/// The engine's critical speed by the slip criterion with the threshold `floor_mps` alone (no
/// fraction of V) held for `min_duration_s`, m/s.
fn critical_with_threshold(
    base: &Scenario,
    predicted: Option<f64>,
    floor_mps: f64,
    min_duration_s: f64,
) -> Option<f64> {
    let mut s = base.clone();
    s.slip.speed_floor_mps = floor_mps;
    s.slip.fraction_of_speed = 0.0;
    s.slip.min_duration_s = min_duration_s;
    engine_critical(
        &s,
        predicted,
        HINT_WITHOUT_PREDICTION_MPS,
        BISECTION_TOLERANCE_MPS,
    )
    .engine_mps
}

/// The slip-speed thresholds of §5's table, m/s (smallest first).
const THRESHOLD_FLOORS_MPS: [f64; 5] = [0.001, 0.002, 0.005, 0.01, 0.02];

/// §5's table: the engine's critical speed per slip-speed threshold (rows) and duration
/// (columns).
fn threshold_table(o: &mut String, base: &Scenario, predicted: Option<f64>) {
    let durations_s = [0.005, 0.02, 0.05];
    let _ = writeln!(
        o,
        "| slip-speed threshold | {} |\n|---|---|---|---|",
        durations_s
            .map(|d| format!("{:.0} ms", 1e3 * d))
            .join(" | ")
    );
    for floor in THRESHOLD_FLOORS_MPS {
        let cells = durations_s.map(|d| {
            let v = critical_with_threshold(base, predicted, floor, d);
            format!("{} ({})", mps(v), vs_model(predicted, v))
        });
        let _ = writeln!(o, "| {:.0} mm/s | {} |", 1e3 * floor, cells.join(" | "));
    }
    let _ = writeln!(o);
}

/// The μ of each load case of the identification, then μ_c and μ_c ± one between-case
/// standard deviation (in the order −, 0, +).
fn mu_cases(est: &FrictionEstimate) -> Vec<(String, f64)> {
    let mut cases: Vec<(String, f64)> = est.cases.iter().map(|c| (c.name.clone(), c.mu)).collect();
    cases.push((
        "μ_c − 1σ between cases".into(),
        est.mu_c - est.mu_between_case_std,
    ));
    cases.push(("μ_c".into(), est.mu_c));
    cases.push((
        "μ_c + 1σ between cases".into(),
        est.mu_c + est.mu_between_case_std,
    ));
    cases
}

/// The payloads §6 runs, kg.
const PAYLOADS_KG: [f64; 2] = [1.0, 2.0];

/// `n` as an English word, for prose ("three load cases"); digits above ten.
fn count_word(n: usize) -> String {
    const WORDS: [&str; 11] = [
        "no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
    ];
    WORDS.get(n).map_or(n.to_string(), |w| (*w).to_string())
}

/// §6: the model's critical speed for each identified μ and with a payload, and the spread
/// of μ carried to it.
fn section_load_and_mu(o: &mut String, base: &Scenario, predicted: Option<f64>) -> Result<()> {
    let _ = writeln!(
        o,
        "## 6. Load and the μ uncertainty carried to the critical speed\n"
    );
    let _ = writeln!(
        o,
        "| case | μ | payload (kg) | predicted critical speed |\n|---|---|---|---|"
    );
    let mut speeds = Vec::new();
    if let Some(est) = &base.friction {
        for (name, mu) in mu_cases(est) {
            let v = critical_speed_of(&base.with_mu(mu)?)?;
            speeds.push(v);
            let _ = writeln!(o, "| {name} | {mu:.4} | 0 | {} |", mps(v));
        }
    }
    let mut loaded = Vec::new();
    for kg in PAYLOADS_KG {
        let s = base.with_payload_kg(kg)?;
        let v = critical_speed_of(&s)?;
        loaded.push(v);
        let _ = writeln!(o, "| load case | {:.4} | {kg} | {} |", s.mu, mps(v));
    }
    // The spread of the critical speed over the load cases (the rows before the ±1σ ones).
    let case_speeds: Option<Vec<f64>> = base
        .friction
        .as_ref()
        .map(|est| speeds.iter().take(est.cases.len()).copied().collect())
        .and_then(|v: Vec<Option<f64>>| v.into_iter().collect());
    let span = case_speeds.filter(|v| !v.is_empty()).map(|v| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    });
    if let (Some(est), Some((lo, hi)), Some(v0)) = (&base.friction, span, predicted) {
        let mu_spread = 100.0 * (est.mu_range[1] - est.mu_range[0]) / est.mu_c;
        let v_spread = 100.0 * (hi - lo) / v0;
        let load_shift = loaded
            .last()
            .copied()
            .flatten()
            .map_or(0.0, |v| 100.0 * (v - v0) / v0);
        let _ = writeln!(
            o,
            "\nAcross the paper's {} load cases μ spans {mu_spread:.1} % of μ_c and the critical speed {v_spread:.1} % of its μ_c value (on curves η ∝ V²/μ, so V_crit ∝ √μ would give {:.1} %). A {} kg payload moves the critical speed by {load_shift:+.2} %{}.\n",
            count_word(est.cases.len()),
            mu_spread / 2.0,
            PAYLOADS_KG[PAYLOADS_KG.len() - 1],
            if load_shift.abs() < 1.0 {
                ": friction and inertia scale together"
            } else {
                ": more than friction and inertia scaling together would (the payload moves the CoM and its height)"
            }
        );
    }
    Ok(())
}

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
fn section_lateral_split(o: &mut String, scenarios: &Path, near: &RunResult) -> Result<()> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flipped_premise_changes_the_sentence_or_stops_the_generation() {
        // §1: who slips.
        assert_eq!(slip_words(false, false), "**no slip on either side**");
        for flipped in [(true, false), (false, true), (true, true)] {
            assert!(!slip_words(flipped.0, flipped.1).contains("no slip on either side"));
        }
        // §4: the two sides together.
        assert!(both_sides_words(false, true).contains("disagree completely"));
        for flipped in [(true, true), (false, false), (true, false)] {
            assert!(!both_sides_words(flipped.0, flipped.1).contains("disagree completely"));
        }
        // §2: the degree-2 run.
        assert_eq!(engine_slip_words(false), "still reports no slip");
        assert!(!engine_slip_words(true).contains("no slip"));
        // §1: the residual against the peak torque.
        assert!(residual_words(3e-5, [0.1, 0.1]).contains("are what the contact model needs"));
        assert!(residual_words(2e-3, [0.1, 0.1]).contains("miss part"));
        // An asserted sentence stops the generation when its premise fails.
        assert_eq!(claim(true, "A jumps", "p").unwrap(), "A jumps");
        let e = claim(false, "A jumps", "it does not")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("no longer follows") && e.contains("it does not"),
            "{e}"
        );
    }
}
