//! `report.md`: the tables of a run, readable on their own.

use std::fmt::Write;

use crate::pipeline::RunResult;
use crate::series::Interval;
use crate::text::{md_cell, terminal};

fn opt(v: Option<f64>, digits: usize, unit: &str) -> String {
    v.map_or("none".into(), |v| format!("{v:.digits$} {unit}"))
}

fn intervals(v: &[Interval]) -> String {
    if v.is_empty() {
        return "none".into();
    }
    let parts: Vec<String> = v
        .iter()
        .take(6)
        .map(|i| format!("{:.3}–{:.3} s", i.start_s, i.end_s))
        .collect();
    let more = if v.len() > 6 {
        format!(" (+{} more)", v.len() - 6)
    } else {
        String::new()
    };
    parts.join(", ") + &more
}

/// The report as Markdown: a title and verdict, then one section after another.
pub(super) fn report(res: &RunResult) -> String {
    let mut o = String::new();
    title(&mut o, res);
    setup(&mut o, res);
    prediction(&mut o, res);
    slip(&mut o, res);
    divergence(&mut o, res);
    marked_points(&mut o, res);
    gates(&mut o, res);
    plausibility(&mut o, res);
    o
}

/// The title, the two verdicts (the path's first), the profile's warning, the check's result
/// and the scenario's description.
fn title(o: &mut String, res: &RunResult) {
    let s = &res.scenario;
    let c = &res.comparison;
    let _ = writeln!(o, "# cosim report: {}\n", md_cell(&s.name));
    let _ = writeln!(
        o,
        "**Path: {}.** {}\n",
        c.path.outcome.word(),
        c.path.headline(Some(&res.critical.speed_words()))
    );
    let _ = writeln!(
        o,
        "**Agreement: {}.** {}\n",
        if c.agree { "AGREE" } else { "DISAGREE" },
        c.agreement_words()
    );
    if let Some(w) = res.analytic.profile_reach().warning() {
        let _ = writeln!(o, "**Warning:** {w}.\n");
    }
    let _ = writeln!(
        o,
        "Check: **{}** (path gates {}, agreement gates {}).\n",
        if c.pass { "pass" } else { "diverged" },
        if c.path_pass() { "hold" } else { "fail" },
        if c.agree { "hold" } else { "fail" }
    );
    if !s.description.is_empty() {
        let _ = writeln!(o, "{}\n", terminal(s.description.trim()));
    }
}

/// The setup table: robot, mass, geometry, friction, trajectory, engine, substitutions.
fn setup(o: &mut String, res: &RunResult) {
    let s = &res.scenario;
    let a = &res.analytic;
    let p = &a.params;
    let r = &a.reference;
    if r.stride > 1 {
        let _ = writeln!(
            o,
            "The run has {} samples: its metrics, verdicts and `timeseries.csv` use every one; the plots, the recording and this report's points use one in {} (and the last), {} in all.\n",
            r.count,
            r.stride,
            r.samples.len()
        );
    }
    let _ = writeln!(o, "## Setup\n\n| quantity | value |\n|---|---|");
    let _ = writeln!(
        o,
        "| robot | {} ({}) |",
        md_cell(&s.robot.name),
        md_cell(&s.robot.source.display().to_string())
    );
    let _ = writeln!(
        o,
        "| mass m | {:.3} kg (payload {:.2} kg) |",
        p.mass_kg, s.payload.mass_kg
    );
    let _ = writeln!(
        o,
        "| r, l | {:.4} m, {:.4} m |",
        p.wheel_radius_m, p.half_track_m
    );
    let _ = writeln!(
        o,
        "| CoM (x, y, height) | {:.4}, {:.4}, {:.4} m |",
        p.com_m[0], p.com_m[1], p.com_height_m
    );
    let _ = writeln!(
        o,
        "| yaw inertia about axle | {:.5} kg m² |",
        p.yaw_inertia_about_axle_kgm2
    );
    let _ = writeln!(
        o,
        "| μ (analytic / engine) | {:.4} / {:.4} ({}) |",
        s.mu,
        s.engine_mu,
        md_cell(&s.mu_source.to_string())
    );
    let _ = writeln!(
        o,
        "| friction reading | {:?}, c_rr = {} |",
        s.model.friction_reading, s.model.rolling_resistance
    );
    let _ = writeln!(
        o,
        "| trajectory | {:?} profile, Ω {:?}, V = {} m/s, dt = {} s, {:.2} s |",
        s.trajectory.profile,
        s.trajectory.omega,
        s.trajectory.cruise_speed_mps,
        s.trajectory.dt_s,
        a.reference.profile.duration_s()
    );
    let _ = writeln!(
        o,
        "| engine | {:?}, {} solver iterations |",
        s.engine.drive, s.engine.solver_iterations
    );
    for sub in s
        .robot
        .substitutions
        .iter()
        .chain(&res.engine.consistency.substitutions)
    {
        let _ = writeln!(o, "| substitution | {} |", md_cell(&sub.to_string()));
    }
}

/// The analytic prediction table: peak torques, max η and where, critical values, heading drift.
fn prediction(o: &mut String, res: &RunResult) {
    let a = &res.analytic;
    let pred = &a.prediction;
    let w = pred.max_eta_at.1;
    let at = pred.tightest.unwrap_or(a.reference.samples[0]);
    let _ = writeln!(
        o,
        "\n## Analytic prediction\n\n| quantity | value |\n|---|---|"
    );
    let _ = writeln!(
        o,
        "| peak τ1, τ2 | {:.4}, {:.4} N m |",
        pred.peak_tau_nm[0], pred.peak_tau_nm[1]
    );
    let _ = writeln!(
        o,
        "| max η | {:.4} ({} wheel, t = {:.3} s, s = {:.3} m, at ({:.3}, {:.3}) m) |",
        pred.max_eta,
        crate::model::WHEEL_NAMES[w],
        at.t_s,
        at.s_m,
        at.x_m,
        at.y_m
    );
    let _ = writeln!(o, "| friction margin 1 − max η | {:.4} |", pred.margin());
    let reach = a.profile_reach();
    let _ = writeln!(
        o,
        "| peak speed reached | {:.3} (requested {}) at t = {:.3} s, s = {:.2} m |",
        reach.peak, reach.requested, reach.peak_at_t_s, reach.peak_at_s_m
    );
    let _ = writeln!(o, "| critical speed | {} |", res.critical.speed_words());
    let _ = writeln!(
        o,
        "| critical μ at this speed | {} |",
        opt(res.critical.mu, 4, "").trim_end()
    );
    let _ = writeln!(
        o,
        "| critical payload at this speed | {} |",
        res.critical.payload_words()
    );
    let _ = writeln!(
        o,
        "| heading drift ∫Ω dt − Δθ | {:.6} rad |",
        a.reference.heading_drift_rad()
    );
}

/// The slip table: predicted vs engine intervals per wheel.
fn slip(o: &mut String, res: &RunResult) {
    let _ = writeln!(
        o,
        "\n## Slip: predicted vs engine\n\n| wheel | predicted | engine | IoU | onset error | missed | false | max slip speed | creep below the threshold |\n|---|---|---|---|---|---|---|---|---|"
    );
    for sc in &res.comparison.slip {
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} | {} | {} | {} | {:.4} m/s | {:.4} m at {:.2} mm/s mean ({:.3} % of the distance rolled) |",
            sc.wheel,
            intervals(&sc.predicted),
            intervals(&sc.engine),
            opt(sc.iou, 3, ""),
            opt(sc.onset_error_s, 3, "s"),
            sc.missed,
            sc.false_alarms,
            sc.max_slip_speed_mps,
            sc.creep.distance_m,
            1e3 * sc.creep.mean_speed_mps,
            100.0 * sc.creep.fraction_of_rolled
        );
    }
}

/// The divergence, loads and torques table.
fn divergence(o: &mut String, res: &RunResult) {
    let a = &res.analytic;
    let c = &res.comparison;
    let _ = writeln!(
        o,
        "\n## Divergence, loads, torques\n\n| metric | value |\n|---|---|"
    );
    if let Some(stop) = &c.engine_stop {
        let _ = writeln!(o, "| engine run stopped | {} |", md_cell(&stop.describe()));
    }
    if let Some(slide) = &c.engine_slide {
        let _ = writeln!(o, "| engine slide | {} |", slide.words());
    }
    let _ = writeln!(
        o,
        "| final position error | {:.4} m |",
        c.final_position_error_m
    );
    let _ = writeln!(
        o,
        "| max path divergence | {:.4} m |",
        c.max_path_divergence_m
    );
    let _ = writeln!(
        o,
        "| max heading divergence | {:.4} rad |",
        c.max_heading_divergence_rad
    );
    let _ = writeln!(
        o,
        "| static loads engine | {:.3}, {:.3}, {:.3} N (analytic {:.3}, {:.3}, {:.3}) |",
        res.engine.consistency.static_normal_n[0],
        res.engine.consistency.static_normal_n[1],
        res.engine.consistency.static_normal_n[2],
        a.static_loads_n[0],
        a.static_loads_n[1],
        a.static_loads_n[2]
    );
    let _ = writeln!(
        o,
        "| normal load RMS difference | {:.3}, {:.3}, {:.3} N |",
        c.normal_load_rms_n[0], c.normal_load_rms_n[1], c.normal_load_rms_n[2]
    );
    let _ = writeln!(o, "| contact μ error | {:.2e} |", c.contact_mu_error);
    let _ = writeln!(
        o,
        "| η engine − predicted, RMS | {:.4}, {:.4} |",
        c.eta_rms_difference[0], c.eta_rms_difference[1]
    );
    let _ = writeln!(
        o,
        "| PI residual RMS | {:.4}, {:.4} N m |",
        c.torque_residual_rms_nm[0], c.torque_residual_rms_nm[1]
    );
}

/// The marked-points and waypoints tables, each only when there are such points.
fn marked_points(o: &mut String, res: &RunResult) {
    let c = &res.comparison;
    if let Some(table) = crate::record::points_table(&c.features, crate::record::STORY_KINDS) {
        let _ = write!(
            o,
            "\n## Marked points: inflexions, knots, curvature extrema\n\nThe per-point story (also in the recording's table view): radius ρ, the larger η of the two wheels predicted and in the engine, the engine's larger slip speed.\n\n{table}"
        );
    }
    let waypoints = [crate::trajectory::PathFeatureKind::Waypoint];
    if let Some(table) = crate::record::points_table(&c.features, &waypoints) {
        let _ = write!(o, "\n## Waypoints\n\n{table}");
    }
}

/// The gates table: each gate's verdict, value, limit and result.
fn gates(o: &mut String, res: &RunResult) {
    let _ = writeln!(
        o,
        "\n## Gates\n\n| verdict | metric | value | limit | result |\n|---|---|---|---|---|"
    );
    for g in &res.comparison.gates {
        let _ = writeln!(
            o,
            "| {} | {} | {:.6} | {} | {} |",
            g.question.word(),
            md_cell(&g.metric.to_string()),
            g.value,
            md_cell(&g.limit.to_string()),
            if g.pass { "pass" } else { "FAIL" }
        );
    }
}

/// Issue 19 (robots as published): the URDF's mass numbers against its geometry, each number
/// that looks like a placeholder with what it moves.
fn plausibility(o: &mut String, res: &RunResult) {
    let p = &res.scenario.robot.plausibility;
    let _ = writeln!(
        o,
        "\n## Plausibility of the URDF's mass numbers\n\n| part | number | against | ratio (rule) |\n|---|---|---|---|"
    );
    for w in &p.wheels {
        let _ = writeln!(
            o,
            "| wheel `{}` | radius of gyration about the axle {:.4} m | radius {:.4} m | {:.2} (<= 1, >= {}) |",
            md_cell(&w.link),
            w.radius_of_gyration_m,
            w.radius_m,
            w.gyration_over_radius,
            crate::model::MIN_WHEEL_GYRATION_RATIO
        );
    }
    let c = &p.chassis;
    let _ = writeln!(
        o,
        "| chassis | yaw radius of gyration {:.4} m | reach from its CoM {:.4} m | {:.2} (<= 1, >= {}) |",
        c.yaw_radius_of_gyration_m,
        c.reach_m,
        c.gyration_over_reach,
        crate::model::MIN_CHASSIS_GYRATION_RATIO
    );
    for m in &p.mass_without_geometry {
        let _ = writeln!(
            o,
            "| link `{}` | {:.3} kg, no geometry | total {:.3} kg | moves the CoM {:.1} mm |",
            md_cell(&m.link),
            m.mass_kg,
            p.total_mass_kg,
            1e3 * m.com_shift_m
        );
    }
    let _ = writeln!(o, "\nTotal mass {:.3} kg.", p.total_mass_kg);
    for w in &p.warnings {
        let _ = writeln!(o, "\n- **warning:** {}", md_cell(w));
    }
}
