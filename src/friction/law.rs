//! The wheel–ground friction law: the one place both sides ask what the ground can carry.
//!
//! The analytic model asks it for the traction limit under a normal load (`limit_n`), the
//! utilisation η of a (longitudinal, lateral) force pair (`utilisation`), the lateral force a
//! wheel has room for beside its longitudinal one (`lateral_room_n`, for the lateral split)
//! and the coefficient at which a utilisation reaches 1 (`critical_mu`). The engine's contacts
//! are rapier's Coulomb friction only: it builds them with the Coulomb coefficient that stands
//! for the law (`coulomb_mu`) and reads back η with `measured_utilisation`.
//!
//! The law is an enum, not a trait: it is plain data (`Copy`: the critical searches pass it by
//! value to every sample; `PartialEq`), and each method is one `match` over the variants. A new
//! law (Stribeck, slip-dependent) is one new variant plus its tests, and the compiler lists
//! every method that needs its case; a trait object would give up `Copy` and `PartialEq` and
//! put a `dyn` or a type parameter on `CriticalSearch` and every function that passes the law
//! on. A law that depends on the slip itself would also need the engine to leave rapier's
//! Coulomb contacts (a custom contact modification): `coulomb_mu` is where that shows.

/// A wheel–ground friction law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FrictionLaw {
    /// Coulomb friction: the contact carries any tangential force up to μ N, whatever the slip.
    Coulomb {
        /// The friction coefficient μ.
        mu: f64,
    },
}

impl From<f64> for FrictionLaw {
    /// A bare coefficient is the Coulomb law with it (what a scenario's `friction.mu` means).
    fn from(mu: f64) -> Self {
        FrictionLaw::Coulomb { mu }
    }
}

impl FrictionLaw {
    /// The largest tangential force the contact can carry under the normal load `normal_n`, N:
    /// μ N for Coulomb.
    pub(crate) fn limit_n(&self, normal_n: f64) -> f64 {
        match *self {
            FrictionLaw::Coulomb { mu } => mu * normal_n,
        }
    }

    /// Friction utilisation η = |(F_long, F_lat)| / limit(N) of the force pair `long_n`,
    /// `lat_n` (N) under the normal load `normal_n` (N); the contact slips where η > 1.
    ///
    /// A load of zero or less has no traction to give, so η is infinite there. That is the
    /// model's rule for a wheel it would lift (the pipeline refuses a prediction in which a
    /// driven wheel lifts, and the critical searches count it as slip). The engine's read-back
    /// uses [`Self::measured_utilisation`], which reads a wheel out of contact as η = 0.
    pub(crate) fn utilisation(&self, long_n: f64, lat_n: f64, normal_n: f64) -> f64 {
        if normal_n <= 0.0 {
            f64::INFINITY
        } else {
            long_n.hypot(lat_n) / self.limit_n(normal_n)
        }
    }

    /// The utilisation the engine reports for a contact that measured the force pair `long_n`,
    /// `lat_n` (N) under the normal load `normal_n` (N): [`Self::utilisation`] on a positive
    /// load; a wheel out of contact (no load) carries no force and reads η = 0, not ∞.
    pub(crate) fn measured_utilisation(&self, long_n: f64, lat_n: f64, normal_n: f64) -> f64 {
        if normal_n > 0.0 {
            self.utilisation(long_n, lat_n, normal_n)
        } else {
            0.0
        }
    }

    /// The largest lateral force a contact under `normal_n` (N) can add to the longitudinal
    /// force `long_n` (N) before it slips, N: √(L² − F_long²) with L = [`Self::limit_n`] (the
    /// friction circle of an isotropic law), 0 once `long_n` alone reaches L.
    pub(crate) fn lateral_room_n(&self, long_n: f64, normal_n: f64) -> f64 {
        match *self {
            FrictionLaw::Coulomb { .. } => {
                let limit = self.limit_n(normal_n);
                (limit * limit - long_n * long_n).max(0.0).sqrt()
            }
        }
    }

    /// The coefficient at which a motion whose utilisation under this law is `eta` has η = 1,
    /// the forces and loads of the motion being fixed: Coulomb's η = |F| / (μ N) is ∝ 1/μ, so
    /// it is μ η.
    pub(crate) fn critical_mu(&self, eta: f64) -> f64 {
        match *self {
            FrictionLaw::Coulomb { mu } => mu * eta,
        }
    }

    /// The Coulomb coefficient that stands for this law where only Coulomb friction exists: the
    /// engine's wheel and ground colliders (rapier's `FrictionModel::Coulomb`) and the paper's
    /// drag reading Fms = μ N. For Coulomb, μ itself.
    pub(crate) fn coulomb_mu(&self) -> f64 {
        match *self {
            FrictionLaw::Coulomb { mu } => mu,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::FrictionLaw;

    const MU: f64 = 0.355;

    #[test]
    fn the_coulomb_limit_is_mu_times_the_load() {
        let law = FrictionLaw::Coulomb { mu: MU };
        assert_eq!(FrictionLaw::from(0.25).limit_n(40.0), 10.0);
        assert_eq!(law.limit_n(0.0), 0.0);
        assert_eq!(FrictionLaw::from(0.5).limit_n(10.0), 5.0);
    }

    #[test]
    fn utilisation_of_a_3_4_5_force_pair() {
        // |(3, 4)| = 5 N on 20 N at μ = 0.5: limit 10 N, η = 0.5.
        let law = FrictionLaw::Coulomb { mu: 0.5 };
        assert_eq!(law.utilisation(3.0, 4.0, 20.0), 0.5);
        assert_eq!(law.utilisation(-3.0, 4.0, 20.0), 0.5);
        assert_eq!(law.utilisation(0.0, 0.0, 20.0), 0.0);
        // At the limit exactly: η = 1 (held, not slip).
        assert_eq!(law.utilisation(6.0, 8.0, 20.0), 1.0);
    }

    #[test]
    fn utilisation_of_an_uneven_force_pair_is_its_closed_form_value() {
        // |(1.234567, −0.7654321)| / (0.355 × 41.3) = 0.099075698510346957900… (40 digits by
        // hand: √(1.524155677489 + 0.58588629971041) / 14.6615), to 1e-16.
        let law = FrictionLaw::Coulomb { mu: MU };
        let eta = law.utilisation(1.234_567, -0.765_432_1, 41.3);
        assert!((eta - 0.099_075_698_510_346_96).abs() < 1e-16, "{eta:e}");
    }

    #[test]
    fn the_lateral_room_is_the_rest_of_the_friction_circle() {
        // μ = 0.5 on 20 N: L = 10 N; with 6 N along, 8 N are left across.
        let law = FrictionLaw::Coulomb { mu: 0.5 };
        assert_eq!(law.lateral_room_n(6.0, 20.0), 8.0);
        assert_eq!(law.lateral_room_n(-6.0, 20.0), 8.0);
        assert_eq!(law.lateral_room_n(0.0, 20.0), 10.0);
        assert_eq!(law.lateral_room_n(12.0, 20.0), 0.0);
    }

    #[test]
    fn the_engine_reads_an_unloaded_wheel_as_unused_not_infinite() {
        let law = FrictionLaw::Coulomb { mu: 0.5 };
        assert_eq!(law.measured_utilisation(3.0, 4.0, 20.0), 0.5);
        assert_eq!(law.measured_utilisation(0.0, 0.0, 0.0), 0.0);
        assert_eq!(law.measured_utilisation(1.0, 0.0, -1.0), 0.0);
    }

    #[test]
    fn an_unloaded_wheel_has_infinite_utilisation() {
        let law = FrictionLaw::Coulomb { mu: MU };
        assert_eq!(law.utilisation(1.0, 0.0, 0.0), f64::INFINITY);
        assert_eq!(law.utilisation(0.0, 0.0, 0.0), f64::INFINITY);
        assert_eq!(law.utilisation(1.0, 2.0, -3.0), f64::INFINITY);
    }

    #[test]
    fn the_critical_mu_brings_the_utilisation_to_one() {
        let law = FrictionLaw::Coulomb { mu: 0.5 };
        let eta = law.utilisation(3.0, 4.0, 20.0);
        let critical = law.critical_mu(eta);
        assert_eq!(critical, 0.25);
        assert_eq!(FrictionLaw::from(critical).utilisation(3.0, 4.0, 20.0), 1.0);
        // A utilisation above 1 needs a larger coefficient.
        assert_eq!(law.critical_mu(2.0), 1.0);
        // μ = 0.355 at η = 0.7: 0.2485.
        let at_0_7 = FrictionLaw::from(MU).critical_mu(0.7);
        assert!((at_0_7 - 0.2485).abs() < 1e-15, "{at_0_7}");
    }
}
