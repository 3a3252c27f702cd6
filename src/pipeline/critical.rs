//! The model's critical searches: speed, μ and payload from slip only, and their findings in
//! words.

use serde::Serialize;

use super::Analytic;
use crate::dynamics::{
    CriticalSearch, LOWEST_SEARCHED_SPEED_MPS, PayloadLimit, critical_payload_kg,
    critical_speed_mps, geometry_table,
};
use crate::error::Result;
use crate::friction::FrictionLaw;
use crate::scenario::Scenario;

/// Arc-length grid of the critical-speed search, m.
const CRITICAL_GRID_M: f64 = 0.002;

/// Critical no-slip parameters of a scenario (analytic), from slip only.
#[derive(Debug, Clone, Serialize)]
pub struct Critical {
    /// Largest cruise speed with max η ≤ 1, m/s (`None`: no slip at any speed the profile
    /// reaches, the acceleration ramps alone slip, or a spin; [`Critical::speed_words`] says
    /// which).
    pub speed_mps: Option<f64>,
    /// The largest speed the profile reaches on this path at any cruise speed up to
    /// [`MAX_CRUISE_SPEED_MPS`](crate::trajectory::MAX_CRUISE_SPEED_MPS), m/s (`None`: a spin).
    pub profile_cap_mps: Option<f64>,
    /// max η at a vanishing cruise speed when above 1: the acceleration limit alone passes the
    /// friction limit.
    pub ramp_alone_eta: Option<f64>,
    /// Which ramp that is: `start` or `braking`.
    pub ramp_alone_on: Option<&'static str>,
    /// Smallest μ with max η ≤ 1 at the scenario's speed: the friction law's
    /// smallest Coulomb μ with max η ≤ 1 on the critical searches' grid, searched
    /// ([`critical_mu`](crate::dynamics::critical_mu)): where the lateral split holds a wheel at
    /// its limit the utilisations are not ∝ 1/μ. For a spin, the friction law's `critical_mu`
    /// of max η (no lateral force to share). `None` where the no-slip motion lifts a wheel: no
    /// μ holds it.
    pub mu: Option<f64>,
    /// Largest payload (at the scenario's payload position) with max η ≤ 1, kg (`None`: see
    /// [`Critical::payload_limit`]).
    pub payload_kg: Option<f64>,
    /// Where the payload search ended: slip, a payload the model refuses, or the search limit.
    pub payload_limit: Option<PayloadLimit>,
}

impl Critical {
    /// The critical-speed finding in words: `critical speed 1.190 m/s`, `the acceleration limit
    /// alone passes the friction limit (η 1.08 on the start ramp)`, `within the friction limit at
    /// any cruise speed, and the profile never exceeds 1.66 m/s on this path`.
    pub fn speed_words(&self) -> String {
        match (self.speed_mps, self.ramp_alone_eta, self.profile_cap_mps) {
            (Some(v), _, _) => format!("critical speed {v:.3} m/s"),
            (None, Some(eta), _) => format!(
                "no critical speed: the acceleration limit alone passes the friction limit (η {eta:.2} on the {} ramp)",
                self.ramp_alone_on.unwrap_or("start")
            ),
            (None, None, Some(cap)) => format!(
                "no critical speed: within the friction limit at any cruise speed, and the profile never exceeds {cap:.2} m/s on this path"
            ),
            (None, None, None) => "no critical speed (a spin in place)".into(),
        }
    }

    /// The critical-payload finding in words.
    pub fn payload_words(&self) -> String {
        self.payload_limit
            .as_ref()
            .map_or("not searched (a spin in place)".into(), PayloadLimit::words)
    }
}

/// The critical searches' view of a scenario's analytic side over the geometry `table`.
fn search<'a>(s: &'a Scenario, a: &'a Analytic, table: &'a [[f64; 3]]) -> CriticalSearch<'a> {
    CriticalSearch {
        params: &a.params,
        options: &s.model,
        law: s.friction_law(),
        table,
        reference: &a.reference,
    }
}

/// The model's critical speed of a scenario's analytic side alone (the first of
/// [`critical`]'s searches), m/s.
pub(crate) fn critical_speed(s: &Scenario, a: &Analytic) -> Option<f64> {
    let table = geometry_table(&a.reference, CRITICAL_GRID_M);
    critical_speed_mps(&search(s, a, &table))
}

/// Critical speed, μ and payload of a scenario, from slip only: a payload the model refuses
/// ends the payload search with the reason ([`PayloadLimit::Refused`]), a crossing at a vanishing
/// speed is the ramps' own slip ([`Critical::ramp_alone_eta`]).
pub fn critical(s: &Scenario, a: &Analytic) -> Critical {
    let table = geometry_table(&a.reference, CRITICAL_GRID_M);
    let search = search(s, a, &table);
    let found = critical_speed_mps(&search);
    let ramp = found
        .filter(|v| *v <= LOWEST_SEARCHED_SPEED_MPS)
        .map(|v| search.tightest_at_speed(v));
    let max_eta_now = if table.is_empty() {
        a.prediction.max_eta
    } else {
        search.max_eta_at_speed(s.trajectory.cruise_speed_mps)
    };
    let lifts = a
        .prediction
        .samples
        .iter()
        .any(|d| d.normal_n[0] <= 0.0 || d.normal_n[1] <= 0.0);
    let payload_limit = (!table.is_empty()).then(|| {
        critical_payload_kg(
            |kg| match s.with_payload_kg(kg) {
                Ok(sp) => {
                    let p = sp.params();
                    Ok(CriticalSearch {
                        params: &p,
                        ..search
                    }
                    .max_eta_at_speed(s.trajectory.cruise_speed_mps))
                }
                Err(e) => Err(e.to_string()),
            },
            crate::scenario::MAX_PAYLOAD_KG,
        )
    });
    Critical {
        speed_mps: found.filter(|_| ramp.is_none()),
        profile_cap_mps: search.profile_cap_mps(),
        ramp_alone_eta: ramp.map(|(eta, _)| eta),
        ramp_alone_on: ramp.map(|(_, accel)| if accel < 0.0 { "braking" } else { "start" }),
        mu: if lifts || !max_eta_now.is_finite() {
            None
        } else if table.is_empty() {
            Some(s.friction_law().critical_mu(max_eta_now))
        } else {
            crate::dynamics::critical_mu(
                |mu| {
                    CriticalSearch {
                        law: FrictionLaw::from(mu),
                        ..search
                    }
                    .max_eta_at_speed(s.trajectory.cruise_speed_mps)
                },
                s.friction_law().coulomb_mu(),
            )
        },
        payload_kg: match payload_limit {
            Some(PayloadLimit::Slips { kg }) => Some(kg),
            _ => None,
        },
        payload_limit,
    }
}

/// The model's critical speed of a scenario ([`critical_speed`]), m/s.
pub(crate) fn critical_speed_of(s: &Scenario) -> Result<Option<f64>> {
    Ok(critical_speed(s, &super::analytic(s)?))
}
