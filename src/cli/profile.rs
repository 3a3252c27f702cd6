//! `cosim profile SCENARIO [--out DIR] [--force]`: the friction-limited speed profile of the
//! scenario's path (`profile.csv`, `profile.png`, `profile.json`) and the timed plan a planner
//! takes (`plan.csv`), checked by the engine at 1× and above.

use std::path::{Path, PathBuf};

use super::{Force, Outcome};
use crate::output::{Mode, OutDir};
use crate::profile::{ABOVE_LIMIT_SCALE, plan_csv, plan_rows, profile, profile_json};
use crate::report::{profile_csv, xy_chart};
use crate::scenario::Scenario;

#[derive(Debug, Clone, clap::Args)]
pub(super) struct ProfileCommand {
    /// A scenario `.toml` (its path, robot, friction, `eta_margin`, `max_speed_mps` and
    /// `accel_limit_mps2`).
    scenario: PathBuf,
    /// Output folder (default `out/<name>_profile`): its files are added to it, if cosim wrote
    /// it (it holds a `.cosim-output` file) or it is new or empty.
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    force: Force,
}

impl ProfileCommand {
    pub(super) fn run(&self) -> crate::Result<Outcome> {
        run(&self.scenario, self.out.clone(), self.force.force)
    }
}

fn run(file: &Path, out: Option<PathBuf>, force: bool) -> crate::Result<Outcome> {
    let s = Scenario::load(file)?;
    let out = out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}_profile", s.name)));
    let inputs = s.input_files();
    let inputs: Vec<&Path> = inputs.iter().map(PathBuf::as_path).collect();
    let dir = OutDir::check(&out, Mode::Add, force, &inputs)?;
    let r = profile(&s)?;
    let f = &r.fastest;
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
    for (what, c) in [
        ("the critical speed", r.critical),
        ("the same margin", r.margin_cruise),
    ] {
        if let Some((v, t)) = c {
            let constant = s.trajectory.path_profile(length, v);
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
        t.write("profile.csv", profile_csv(f))?;
        t.write("plan.csv", plan_csv(&r.reference))?;
        // `/plan` and `/cmd_vel`, every PLAN_PERIOD_S, as plan.csv.
        crate::bag::write_plan_and_commands(&t.join("plan.mcap"), &plan_rows(&r.reference))?;
        t.write("profile.json", profile_json(&r))?;
        xy_chart(
            &t.join("profile.png"),
            &format!("{}: the fastest speed profile that holds", s.name),
            "arc length s (m)",
            "speed V (m/s)",
            series,
        )
    })?;
    crate::text::outln!(
        "{}: friction-limited profile {:.3} s (η ≤ {:.2}, peak {:.3} m/s)",
        s.name,
        f.duration_s(),
        f.eta_max,
        f.points.iter().map(|p| p.v_mps).fold(0.0, f64::max)
    );
    for note in &s.drive_notes {
        crate::text::outln!("  drive:    {note}");
    }
    for (what, c) in [
        ("the critical speed (max η 1)", r.critical),
        (
            &*format!("the same margin (max η {:.2})", f.eta_max),
            r.margin_cruise,
        ),
    ] {
        match (c, r.saved_against(c)) {
            (Some((v, t)), Some(saved)) => crate::text::outln!(
                "  constant cruise at {what}: {v:.3} m/s, {t:.3} s; the profile saves {saved:.3} s ({:.1} %)",
                100.0 * saved / t
            ),
            _ => crate::text::outln!(
                "  constant cruise at {what}: none (with this acceleration bound its ramps alone slip, or it never slips)"
            ),
        }
    }
    for c in &r.checks {
        if let Some(e) = &c.health_error {
            crate::text::outln!("  engine at {:.2}x: an engine-health error: {e}", c.scale);
            continue;
        }
        let tips = c
            .engine_lifts_at
            .filter(|_| c.outcome == "TIPS")
            .map(|p| format!("; the engine's robot lifts the {}", p.words()))
            .unwrap_or_default();
        crate::text::outln!(
            "  engine at {:.2}x: {} (path {}, model max η {:.3}, final error {:.4} m){}{tips}",
            c.scale,
            if c.outcome == "TIPS" {
                "tips"
            } else if c.engine_slips {
                "slips"
            } else {
                "holds"
            },
            c.outcome,
            c.model_max_eta,
            c.final_position_error_m,
            match (c.engine_slip_from_s_m, c.onset_from_binding_m) {
                (Some(s), Some(d)) =>
                    format!("; slip from s = {s:.2} m, {d:.2} m from where friction binds"),
                (Some(s), None) => format!("; slip from s = {s:.2} m"),
                _ => String::new(),
            }
        );
    }
    if !r.friction_binds() {
        crate::text::outln!(
            "  friction never binds on this path (other limits hold the whole profile): nothing for the engine to confirm -> {}",
            dir.path().display()
        );
        return Ok(Outcome::Ok);
    }
    crate::text::outln!(
        "  {}: the profile holds at 1x and slips at {ABOVE_LIMIT_SCALE}x where friction binds -> {}",
        if r.confirmed() {
            "CONFIRMED"
        } else {
            "NOT CONFIRMED"
        },
        dir.path().display()
    );
    Ok(if r.confirmed() {
        Outcome::Ok
    } else {
        Outcome::Diverged
    })
}
