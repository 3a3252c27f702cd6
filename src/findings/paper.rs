//! §1–§4, the paper's path: who slips, the torque jumps at knots and inflexions, Eq. 9's Ω,
//! and the paper's friction reading as a torque loss.

use std::fmt::Write as _;
use std::path::Path;

use super::words::{
    both_sides_words, claim, engine_slip_words, fmt_limit, jump_at, max_engine_eta, max_step,
    median_step, omega_radps, phase, residual_words, run, slip_words,
};
use crate::error::Result;
use crate::pipeline::RunResult;
use crate::trajectory::PathFeatureKind;

/// §1: the model's slip prediction and the engine's slip on the paper's path (`paper`), and
/// how far the engine's robot ends from the path open loop (`paper_open_loop`) and with the PI.
pub(super) fn section_paper_slip(
    o: &mut String,
    scenarios: &Path,
    paper: &RunResult,
) -> Result<()> {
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

/// §2: the step of τ2 − τ1 at each knot and inflexion of the cubic path (`paper`), and the
/// jump of Ω on a degree-2 path (`paper_degree2`).
pub(super) fn section_torque_jumps(
    o: &mut String,
    scenarios: &Path,
    paper: &RunResult,
) -> Result<()> {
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
pub(super) fn section_omega(o: &mut String, scenarios: &Path, paper: &RunResult) -> Result<()> {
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
pub(super) fn section_friction_drag(
    o: &mut String,
    scenarios: &Path,
    paper: &RunResult,
) -> Result<()> {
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
