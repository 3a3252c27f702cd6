//! `cosim profile`'s outputs: the files (`profile.csv`, `plan.csv`, `plan.mcap`,
//! `profile.json`, `profile.png`) and the lines it prints.

use std::fmt::Write as _;
use std::path::Path;

use super::{ABOVE_LIMIT_SCALE, ProfileReport};
use crate::dynamics::Binding;
use crate::error::Result;
use crate::output::OutDir;
use crate::report::{profile_csv, xy_chart};
use crate::trajectory::Reference;

impl ProfileReport {
    /// Adds the report's files to `dir`: the profile, the timed plan (CSV and MCAP), the JSON
    /// and the chart of the profile against the constant cruises.
    pub(crate) fn write(&self, dir: &OutDir) -> Result<()> {
        let (s, r, f) = (&self.scenario, self, &self.fastest);
        let fastest: Vec<(f64, f64)> = f.points.iter().map(|p| (p.s_m, p.v_mps)).collect();
        let mut series = vec![(
            format!(
                "friction-limited (η ≤ {:.2}): {:.2} s",
                f.eta_max,
                f.duration_s()
            ),
            fastest,
        )];
        let length = f.points.last().map_or(0.0, |p| p.s_m);
        let cruises = [
            (
                "the critical speed",
                r.critical
                    .map(|(v, t)| (v, s.trajectory.accel_limit_mps2, t)),
            ),
            ("the same limits", r.margin_cruise),
        ];
        for (what, c) in cruises {
            if let Some((v, a, t)) = c {
                let mut spec = s.trajectory.clone();
                spec.accel_limit_mps2 = a;
                let constant = spec.path_profile(length, v);
                let pts = f
                    .points
                    .iter()
                    .map(|p| (p.s_m, constant.state_at_distance(p.s_m).0))
                    .collect();
                series.push((
                    format!("constant cruise at {what}, {v:.3} m/s: {t:.2} s"),
                    pts,
                ));
            }
        }
        dir.add(|t| {
            if let Some(urdf) = &s.urdf_robot.expanded_urdf {
                t.write(crate::model::EXPANDED_URDF, urdf)?;
            }
            t.write("profile.csv", profile_csv(f))?;
            t.write("plan.csv", plan_csv(&r.reference))?;
            // `/plan` and `/cmd_vel`, every PLAN_PERIOD_S, as plan.csv.
            crate::bag::write_plan_and_commands(&t.join("plan.mcap"), &plan_rows(&r.reference))?;
            t.write("profile.json", profile_json(r))?;
            xy_chart(
                &t.join("profile.png"),
                &format!("{}: the fastest speed profile that holds", s.name),
                "arc length s (m)",
                "speed V (m/s)",
                series,
            )
        })
    }

    /// What `cosim profile` prints of the report, one line each (`dir`: where its files went).
    pub(crate) fn lines(&self, dir: &Path) -> Vec<String> {
        let (s, r, f) = (&self.scenario, self, &self.fastest);
        let mut out = Vec::new();
        out.push(format!(
            "{}: friction-limited profile {:.3} s (η ≤ {:.2}, peak {:.3} m/s)",
            s.name,
            f.duration_s(),
            f.eta_max,
            f.points.iter().map(|p| p.v_mps).fold(0.0, f64::max)
        ));
        for note in &s.drive_notes {
            out.push(format!("  drive:    {note}"));
        }
        match r.critical {
            Some((v, t)) => out.push(format!(
                "  constant cruise at the critical speed (max η 1, ramps {} m/s²): {v:.3} m/s, {t:.3} s",
                s.trajectory.accel_limit_mps2
            )),
            None => out.push("  constant cruise at the critical speed: none (with this acceleration bound its ramps alone slip, or it never slips)".to_string()),
        }
        match (r.margin_cruise, r.saved()) {
            (Some((_, a, t)), Some(saved)) if saved.abs() < 5e-4 => out.push(format!(
                "  fastest constant cruise within the same limits (ramps {a:.3} m/s²): {t:.3} s, the profile's own time (no limit but the ramps' binds)"
            )),
            (Some((v, a, t)), Some(saved)) => out.push(format!(
                "  fastest constant cruise within the same limits (η ≤ {:.2}): {v:.3} m/s, ramps {a:.3} m/s², {t:.3} s; the profile saves {saved:.3} s ({:.1} %)",
                f.eta_max,
                100.0 * saved / t
            )),
            _ => out.push("  fastest constant cruise within the same limits: none keeps them (every ramp down to 1/64 of the bound breaks one)".to_string()),
        }
        for c in &r.checks {
            if let Some(e) = &c.health_error {
                out.push(format!(
                    "  engine at {:.2}x: an engine-health error: {e}",
                    c.scale
                ));
                continue;
            }
            let model = if c.model_tips {
                "tips".to_string()
            } else if c.model_slips {
                format!(
                    "slips from s = {:.2} m",
                    c.model_slip_from_s_m.unwrap_or(f64::NAN)
                )
            } else {
                "holds".to_string()
            };
            let engine = match (c.engine_words(), c.engine_slip_from_s_m, c.engine_lifts_at) {
                ("tips", _, Some(p)) => {
                    format!("tips (the engine's robot lifts the {})", p.words())
                }
                ("slips", Some(from), _) => format!("slips from s = {from:.2} m"),
                (w, _, _) => w.to_string(),
            };
            out.push(format!(
                "  engine at {:.2}x: {engine}; model {model} (max η {:.3}); path {}, final error {:.4} m; {}",
                c.scale,
                c.model_max_eta,
                c.outcome,
                c.final_position_error_m,
                c.disagreement
                    .as_deref()
                    .map_or("AGREE".to_string(), |d| format!("DISAGREE: {d}"))
            ));
        }
        // Where friction never binds there is no friction bound to confirm, but the engine must
        // still do what the model predicts at each factor.
        if !r.friction_binds() && r.failed_part().is_none() {
            out.push(format!(
                "  friction never binds on this path (other limits hold the whole profile), and the engine does what the model predicts -> {}",
                dir.display()
            ));
            return out;
        }
        match r.failed_part() {
            None => out.push(format!(
                "  CONFIRMED: the engine does what the model predicts at 1x and at {ABOVE_LIMIT_SCALE}x -> {}",
                dir.display()
            )),
            Some(part) => out.push(format!("  NOT CONFIRMED: {part} -> {}", dir.display())),
        }
        out
    }
}

/// Period of the timed plan a planner takes, s.
pub(crate) const PLAN_PERIOD_S: f64 = 0.02;

/// The friction-limited motion every [`PLAN_PERIOD_S`] (and its last sample): (t, x, y, θ,
/// V, Ω).
pub(crate) fn plan_rows(r: &Reference) -> Vec<[f64; 6]> {
    let stride = crate::series::samples_per_period(PLAN_PERIOD_S, r.dt_s());
    let last = r.count.saturating_sub(1);
    r.stream()
        .enumerate()
        .filter(|(k, _)| k % stride == 0 || *k == last)
        .map(|(_, x)| [x.t_s, x.x_m, x.y_m, x.theta_rad, x.v_mps, x.omega_radps])
        .collect()
}

/// The friction-limited motion as a timed plan (`t_s,x_m,y_m,theta_rad,v_mps,omega_radps`,
/// [`plan_rows`]): the CSV plan cosim itself reads back.
pub(crate) fn plan_csv(r: &Reference) -> String {
    let mut text = String::from("t_s,x_m,y_m,theta_rad,v_mps,omega_radps\n");
    for x in plan_rows(r) {
        let _ = writeln!(
            text,
            "{},{},{},{},{},{}",
            x[0], x[1], x[2], x[3], x[4], x[5]
        );
    }
    text
}

/// The report as JSON.
pub(crate) fn profile_json(r: &ProfileReport) -> String {
    let count = |b: Binding| r.fastest.points.iter().filter(|p| p.binds == b).count();
    let share: serde_json::Map<String, serde_json::Value> = [
        Binding::Friction,
        Binding::Tip,
        Binding::Effort,
        Binding::WheelSpeed,
        Binding::Accel,
        Binding::SpeedCap,
        Binding::Braking,
    ]
    .iter()
    .map(|b| {
        (
            b.name().to_string(),
            serde_json::json!(count(*b) as f64 / r.fastest.points.len().max(1) as f64),
        )
    })
    .collect();
    let v = serde_json::json!({
        "scenario": r.scenario.name,
        "eta_max": r.fastest.eta_max,
        "grid_m": crate::pipeline::PROFILE_GRID_M,
        "duration_s": r.fastest.duration_s(),
        "peak_speed_mps": r.fastest.points.iter().map(|p| p.v_mps).fold(0.0, f64::max),
        "critical_speed_mps": r.critical.map(|c| c.0),
        "constant_at_critical_duration_s": r.critical.map(|c| c.1),
        "margin_cruise_speed_mps": r.margin_cruise.map(|c| c.0),
        "margin_cruise_accel_mps2": r.margin_cruise.map(|c| c.1),
        "constant_at_margin_duration_s": r.margin_cruise.map(|c| c.2),
        "time_saved_vs_margin_cruise_s": r.saved(),
        "friction_binds": r.friction_binds(),
        "binding_share": share,
        "engine_checks": r.checks,
        "confirmed": r.confirmed(),
    });
    serde_json::to_string_pretty(&v).expect("JSON of plain values") + "\n"
}
