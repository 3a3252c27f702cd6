//! §8: the friction-limited profile of the paper path against the constant cruise.

use std::fmt::Write as _;
use std::path::Path;

use super::words::load;
use crate::error::Result;

/// §8: the friction-limited profile of the paper path (`paper_fastest`), its time against the
/// constant cruise at the critical speed, and the engine's check of it.
pub(super) fn section_fastest_profile(o: &mut String, scenarios: &Path) -> Result<()> {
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
