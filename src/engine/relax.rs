//! How far a wheel's contact remembers the friction impulse it carried.
//!
//! rapier warm-starts every contact constraint with the impulse it ended the previous solver
//! substep with. Two rigid wheel contacts joined through the chassis form a statically
//! indeterminate pair along the axle: any antisymmetric lateral pair (the wheels squeezing or
//! spreading each other) satisfies every constraint, so whatever pair a bend leaves behind is
//! carried forward from step to step and never relaxes while the robot rolls (measured: ~5 N per
//! wheel after the paper path at 1 m/s, per-wheel η several times the model's; docs/findings.md).
//!
//! A real wheel forgets its lateral deflection over a rolling distance, its relaxation length
//! (a tyre's is of the order of its contact patch). cosim gives the engine's contacts the same
//! law: before each step the warm-start impulses are scaled, per substep, by
//! `exp(−s / L)`, with `s` the distance the faster wheel rolls in that substep and
//! `L = engine.friction_relaxation_length_m`. A robot at rest rolls nowhere and keeps its
//! impulses in full (stiction is untouched); a rolling one forgets a preload within a few `L`.
//! rapier applies one warm-start coefficient to every contact of the world; here every contact
//! is a wheel's or the caster's, so the coefficient is the robot's.

/// The warm-start coefficient rapier applies at each substep, for wheels rolling at
/// `rolling_speed_mps` (the faster wheel's contact-point travel speed), a step of `dt_s` split into
/// `substeps`, and a relaxation length of `length_m`.
pub(crate) fn warmstart_coefficient(
    rolling_speed_mps: f64,
    dt_s: f64,
    substeps: usize,
    length_m: f64,
) -> f64 {
    let rolled_m = rolling_speed_mps.abs() * dt_s / substeps.max(1) as f64;
    (-rolled_m / length_m).exp()
}

#[cfg(test)]
mod tests {
    use super::warmstart_coefficient;

    #[test]
    fn the_warm_start_is_kept_at_rest_and_forgotten_over_the_relaxation_length() {
        assert_eq!(warmstart_coefficient(0.0, 0.001, 4, 0.01), 1.0);
        // Rolling L at any speed and step forgets by 1/e in total.
        let (v, dt, n) = (0.7, 0.001, 4);
        let steps = 0.01 / (v * dt);
        let left = warmstart_coefficient(v, dt, n, 0.01).powf(steps * n as f64);
        assert!((left - (-1.0f64).exp()).abs() < 1e-12, "{left}");
        assert_eq!(warmstart_coefficient(1.0, 0.001, 4, f64::INFINITY), 1.0);
    }
}
