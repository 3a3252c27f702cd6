//! What `cosim run` prints of a run: the headline and the verdict's figures, one line each
//! (the gates' table is the command's own).

use super::headline;
use crate::pipeline::RunResult;

/// The short verdict at the end of a run, one line each: the one-line headline (the path's
/// verdict, then the agreement's), the check's result, then the numbers; the gates follow it.
pub(crate) fn verdict_lines(res: &RunResult) -> Vec<String> {
    let mut out = Vec::new();
    let c = &res.comparison;
    let a = &res.analytic;
    out.push(format!(
        "{}: {}: {}",
        res.scenario.name,
        if c.pass { "PASS" } else { "DIVERGED" },
        headline(res)
    ));
    if let Some(w) = a.profile_reach().warning() {
        out.push(format!("  warning:  {w}"));
    }
    for note in &res.scenario.drive_notes {
        out.push(format!("  drive:    {note}"));
    }
    out.push(format!(
        "  analytic: peak tau {:.4} / {:.4} N m, max eta {:.4}{}, {}, critical payload {}",
        a.prediction.peak_tau_nm[0],
        a.prediction.peak_tau_nm[1],
        a.prediction.max_eta,
        if a.prediction.max_eta == crate::dynamics::LIFTED_WHEEL_ETA {
            " (a wheel lifted, or unloaded: the value written for it)"
        } else {
            ""
        },
        res.critical.speed_words(),
        res.critical.payload_words()
    ));
    if let Some(f) = res.fastest() {
        out.push(format!(
            "  fastest:  the friction-limited profile (η ≤ {:.2}) drives the path in {:.3} s, peak {:.3} m/s (profile.csv; `cosim profile` checks it in the engine)",
            f.eta_max,
            f.duration_s(),
            f.points.iter().map(|p| p.v_mps).fold(0.0, f64::max)
        ));
    }
    out.push(format!(
        "  engine:   {} steps ({} of the physics engine) in {:.2} s ({:.0} steps/s), final position error {:.4} m, max slip speed {:.4} / {:.4} m/s",
        res.engine.step_count,
        res.engine.physics_steps,
        res.engine.wall_s,
        res.engine.step_count as f64 / res.engine.wall_s.max(1e-9),
        c.final_position_error_m,
        c.slip[0].max_slip_speed_mps,
        c.slip[1].max_slip_speed_mps
    ));
    if let Some(stop) = &c.engine_stop {
        out.push(format!("  stopped:  {}", stop.describe()));
    }
    if let Some(slide) = &c.engine_slide {
        out.push(format!("  slide:    {}", slide.words()));
    }
    out.push(format!(
        "  slip:     predicted {} (slide up to {:.1} / {:.1} mm/s), engine {}; creep below the threshold {:.2} / {:.2} mm/s mean, {:.4} / {:.4} m ({:.3} / {:.3} % of the distance rolled)",
        c.predicted_slip,
        1e3 * a.prediction.max_slide_mps[0],
        1e3 * a.prediction.max_slide_mps[1],
        c.engine_slip,
        1e3 * c.slip[0].creep.mean_speed_mps,
        1e3 * c.slip[1].creep.mean_speed_mps,
        c.slip[0].creep.distance_m,
        c.slip[1].creep.distance_m,
        100.0 * c.slip[0].creep.fraction_of_rolled,
        100.0 * c.slip[1].creep.fraction_of_rolled
    ));
    out
}
