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
    #[command(flatten)]
    package_paths: super::PackagePaths,
}

impl ProfileCommand {
    pub(super) fn run(&self) -> crate::Result<Outcome> {
        run(
            &self.scenario,
            self.out.clone(),
            self.force.force,
            &self.package_paths.sources(),
        )
    }
}

fn run(
    file: &Path,
    out: Option<PathBuf>,
    force: bool,
    sources: &crate::model::Sources,
) -> crate::Result<Outcome> {
    let s = Scenario::load_with_sources(file, sources)?;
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
    match r.critical {
        Some((v, t)) => crate::text::outln!(
            "  constant cruise at the critical speed (max η 1, ramps {} m/s²): {v:.3} m/s, {t:.3} s",
            s.trajectory.accel_limit_mps2
        ),
        None => crate::text::outln!(
            "  constant cruise at the critical speed: none (with this acceleration bound its ramps alone slip, or it never slips)"
        ),
    }
    match (r.margin_cruise, r.saved()) {
        (Some((_, a, t)), Some(saved)) if saved.abs() < 5e-4 => crate::text::outln!(
            "  fastest constant cruise within the same limits (ramps {a:.3} m/s²): {t:.3} s, the profile's own time (no limit but the ramps' binds)"
        ),
        (Some((v, a, t)), Some(saved)) => crate::text::outln!(
            "  fastest constant cruise within the same limits (η ≤ {:.2}): {v:.3} m/s, ramps {a:.3} m/s², {t:.3} s; the profile saves {saved:.3} s ({:.1} %)",
            f.eta_max,
            100.0 * saved / t
        ),
        _ => crate::text::outln!(
            "  fastest constant cruise within the same limits: none keeps them (every ramp down to 1/64 of the bound breaks one)"
        ),
    }
    for c in &r.checks {
        if let Some(e) = &c.health_error {
            crate::text::outln!("  engine at {:.2}x: an engine-health error: {e}", c.scale);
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
            ("tips", _, Some(p)) => format!("tips (the engine's robot lifts the {})", p.words()),
            ("slips", Some(from), _) => format!("slips from s = {from:.2} m"),
            (w, _, _) => w.to_string(),
        };
        crate::text::outln!(
            "  engine at {:.2}x: {engine}; model {model} (max η {:.3}); path {}, final error {:.4} m; {}",
            c.scale,
            c.model_max_eta,
            c.outcome,
            c.final_position_error_m,
            c.disagreement
                .as_deref()
                .map_or("AGREE".to_string(), |d| format!("DISAGREE: {d}"))
        );
    }
    // Where friction never binds there is no friction bound to confirm, but the engine must
    // still do what the model predicts at each factor.
    if !r.friction_binds() && r.failed_part().is_none() {
        crate::text::outln!(
            "  friction never binds on this path (other limits hold the whole profile), and the engine does what the model predicts -> {}",
            dir.path().display()
        );
        return Ok(Outcome::Ok);
    }
    match r.failed_part() {
        None => crate::text::outln!(
            "  CONFIRMED: the engine does what the model predicts at 1x and at {ABOVE_LIMIT_SCALE}x -> {}",
            dir.path().display()
        ),
        Some(part) => crate::text::outln!("  NOT CONFIRMED: {part} -> {}", dir.path().display()),
    }
    Ok(if r.confirmed() {
        Outcome::Ok
    } else {
        Outcome::Diverged
    })
}
