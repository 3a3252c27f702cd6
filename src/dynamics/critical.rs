//! Critical no-slip parameters: the cruise speed and payload at which max η reaches 1, and the
//! critical μ, searched ([`critical_mu`]: where the saturation rule holds a wheel at its limit
//! the utilisations are not ∝ 1/μ).
//!
//! The path geometry does not depend on speed, so the speed search samples the geometry once on
//! a fine arc-length grid and re-times it for each candidate speed.

use super::inverse::Solver;
use super::options::ModelOptions;
use crate::friction::FrictionLaw;
use crate::model::DdmrParams;
use crate::trajectory::MAX_CRUISE_SPEED_MPS;
use crate::trajectory::{Reference, Sample};

/// Path geometry on a uniform arc-length grid: (s, κ, dκ/ds), at most `ds_m` apart, the last
/// point at the path's end.
pub fn geometry_table(reference: &Reference, ds_m: f64) -> Vec<[f64; 3]> {
    let Some(path) = &reference.path else {
        return Vec::new();
    };
    let length = path.length_m();
    // The path's length is rarely a whole number of cells: a count rounded up past a float's
    // last bit would put two points at the end.
    let n = (length / ds_m - 1e-9).ceil().max(1.0) as usize;
    (0..=n)
        .map(|k| {
            let s = if k == n {
                length
            } else {
                k as f64 * length / n as f64
            };
            let g = path.point_at(s);
            [s, g.curvature_1pm, g.curvature_rate_1pm2]
        })
        .collect()
}

/// How far either side of a knot the profile's grid holds the one-sided dκ/ds, m.
const KNOT_SIDE_M: f64 = 1e-6;

/// [`geometry_table`] with a pair of points [`KNOT_SIDE_M`] either side of each interior knot
/// of the spline, where dκ/ds jumps: the friction-limited profile's grid.
pub fn profile_table(reference: &Reference, ds_m: f64) -> Vec<[f64; 3]> {
    let mut table = geometry_table(reference, ds_m);
    let Some(path) = &reference.path else {
        return table;
    };
    let knots = path.knots();
    let uniform = table.len();
    for u in knots.iter().skip(1).take(knots.len().saturating_sub(2)) {
        let s_k = path.arc_length_at(*u);
        for s in [s_k - KNOT_SIDE_M, s_k + KNOT_SIDE_M] {
            // The uniform points are sorted: a binary search finds one already there.
            let i = table[..uniform].partition_point(|r| r[0] < s);
            let taken = [i.checked_sub(1), Some(i)]
                .into_iter()
                .flatten()
                .any(|j| table.get(j).is_some_and(|r| (r[0] - s).abs() <= 1e-9));
            if s > 0.0 && s < path.length_m() && !taken {
                let g = path.point_at(s);
                table.push([s, g.curvature_1pm, g.curvature_rate_1pm2]);
            }
        }
    }
    table.sort_by(|a, b| a[0].total_cmp(&b[0]));
    table
}

/// A critical-speed search over one path.
pub struct CriticalSearch<'a> {
    /// Robot parameters.
    pub params: &'a DdmrParams,
    /// Model options.
    pub options: &'a ModelOptions,
    /// The wheel–ground friction law.
    pub law: FrictionLaw,
    /// Geometry from [`geometry_table`].
    pub table: &'a [[f64; 3]],
    /// The reference whose profile shape (kind, acceleration bound, Ω convention) is kept.
    pub reference: &'a Reference,
}

impl CriticalSearch<'_> {
    /// max η over the path driven at cruise speed `v_mps` with the reference's profile shape.
    pub fn max_eta_at_speed(&self, v_mps: f64) -> f64 {
        self.tightest_at_speed(v_mps).0
    }

    /// max η over the path driven at cruise speed `v_mps` with the reference's profile shape,
    /// and the profile's acceleration where it is reached, m/s² (positive: the start ramp,
    /// negative: the braking ramp, zero: cruise).
    pub fn tightest_at_speed(&self, v_mps: f64) -> (f64, f64) {
        let Some(&[length, _, _]) = self.table.last() else {
            return (0.0, 0.0);
        };
        let spec = &self.reference.spec;
        let profile = spec.path_profile(length, v_mps);
        let (mut max_eta, mut accel_there) = (0.0f64, 0.0);
        let solver = Solver::new(self.params, self.options, self.law);
        for &[s, k, dk] in self.table {
            let (v, a) = profile.state_at_distance(s);
            let (omega_radps, omega_dot_radps2) = spec.omega.yaw_rate(v, a, k, dk);
            let sample = Sample {
                t_s: 0.0,
                s_m: s,
                x_m: 0.0,
                y_m: 0.0,
                theta_rad: 0.0,
                kappa_1pm: k,
                dkappa_ds_1pm2: dk,
                v_mps: v,
                v_dot_mps2: a,
                omega_radps,
                omega_dot_radps2,
            };
            let d = solver.solve(&sample);
            let eta = d.eta[0].max(d.eta[1]);
            if eta > max_eta {
                (max_eta, accel_there) = (eta, a);
            }
        }
        (max_eta, accel_there)
    }

    /// The largest speed the reference's profile shape reaches on this path at any cruise
    /// speed up to [`MAX_CRUISE_SPEED_MPS`], m/s (`None` for a spin).
    pub fn profile_cap_mps(&self) -> Option<f64> {
        let &[length, _, _] = self.table.last()?;
        Some(
            self.reference
                .spec
                .path_profile(length, MAX_CRUISE_SPEED_MPS)
                .peak_speed,
        )
    }
}

/// Bisection for the parameter x in (lo, hi_limit] at which `f(x)` (increasing) passes 1, to
/// `tol` (η = 1 exactly is a wheel held at its limit, not slip). `None` when f stays at or below
/// 1 up to `hi_limit`; `Some(lo)` when it is already above 1 at `lo`.
fn crossing(f: impl Fn(f64) -> f64, lo: f64, start: f64, hi_limit: f64, tol: f64) -> Option<f64> {
    if f(lo) > 1.0 {
        return Some(lo);
    }
    let mut a = lo;
    let mut b = start.min(hi_limit);
    while f(b) <= 1.0 {
        if b >= hi_limit {
            return None;
        }
        a = b;
        b = (2.0 * b).min(hi_limit);
    }
    while b - a > tol {
        let m = 0.5 * (a + b);
        if f(m) <= 1.0 {
            a = m;
        } else {
            b = m;
        }
    }
    Some(a)
}

/// The largest cruise speed (m/s, to 1 mm/s) at which max η ≤ 1 along the path, with the
/// reference's profile shape; `None` when the path does not slip up to
/// [`MAX_CRUISE_SPEED_MPS`] or is a spin.
pub fn critical_speed_mps(search: &CriticalSearch<'_>) -> Option<f64> {
    if search.table.is_empty() {
        return None;
    }
    let start = search.reference.spec.cruise_speed_mps.max(0.01);
    crossing(
        |v| search.max_eta_at_speed(v),
        LOWEST_SEARCHED_SPEED_MPS,
        start,
        MAX_CRUISE_SPEED_MPS,
        1e-3,
    )
}

/// The smallest μ (to 1e-6 of `mu`) at which `max_eta_with_mu(μ)` ≤ 1 (`None` when max η at
/// `mu` is not finite: a lifted wheel, which no μ holds). With a wheel held at its limit by the other (the saturation
/// rule of [`LateralSplit::share`](super::LateralSplit::share)) the utilisations are not
/// ∝ 1/μ, so the critical μ is searched, not scaled. `mu · max η` is an upper bound: the split at
/// `mu` fits within the limits at that μ.
pub fn critical_mu(max_eta_with_mu: impl Fn(f64) -> f64, mu: f64) -> Option<f64> {
    let at_mu = max_eta_with_mu(mu);
    if !at_mu.is_finite() {
        return None;
    }
    let (mut a, mut b) = (0.0, mu * at_mu);
    while b - a > 1e-6 * mu {
        let m = 0.5 * (a + b);
        if max_eta_with_mu(m) <= 1.0 {
            b = m;
        } else {
            a = m;
        }
    }
    Some(b)
}

/// The cruise speed below which [`critical_speed_mps`] does not search: a crossing there means
/// the acceleration ramps alone slip, m/s.
pub const LOWEST_SEARCHED_SPEED_MPS: f64 = 1e-4;

/// Where a payload search ended.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PayloadLimit {
    /// The path slips with no payload at all: no payload holds.
    SlipsUnloaded,
    /// The largest payload with max η ≤ 1, kg (to 1 g).
    Slips {
        /// kg.
        kg: f64,
    },
    /// No slip up to the payload where the model refuses the robot (the reason), kg (to 1 g):
    /// the search ends there and says why, rather than counting the refusal as slip.
    Refused {
        /// The last payload the model accepts, kg.
        beyond_kg: f64,
        /// Why the next one is refused.
        reason: String,
    },
    /// No slip and no refusal up to the search's limit, kg.
    NoneUpTo {
        /// kg.
        kg: f64,
    },
}

impl PayloadLimit {
    /// The finding in words.
    pub fn words(&self) -> String {
        match self {
            PayloadLimit::SlipsUnloaded => "none: past the friction limit without payload".into(),
            PayloadLimit::Slips { kg } => format!("{kg:.3} kg"),
            PayloadLimit::Refused { beyond_kg, reason } => {
                format!(
                    "none by slip: beyond {beyond_kg:.3} kg the model refuses the robot ({reason})"
                )
            }
            PayloadLimit::NoneUpTo { kg } => format!("none up to {kg} kg"),
        }
    }
}

/// The largest payload (kg, to 1 g) for which `max_eta_with_payload(kg)` stays at or below 1,
/// searched up to `limit_kg`. A payload the model refuses (`Err(reason)`) ends the search: the
/// boundary between accepted and refused is bisected, and a slip found on the way wins.
pub fn critical_payload_kg(
    max_eta_with_payload: impl Fn(f64) -> Result<f64, String>,
    limit_kg: f64,
) -> PayloadLimit {
    const TOL_KG: f64 = 1e-3;
    let slips = |r: &Result<f64, String>| matches!(r, Ok(eta) if *eta > 1.0);
    let first = max_eta_with_payload(0.0);
    if slips(&first) {
        return PayloadLimit::SlipsUnloaded;
    }
    if let Err(reason) = first {
        return PayloadLimit::Refused {
            beyond_kg: 0.0,
            reason,
        };
    }
    // Grow the bracket until the payload slips or is refused.
    let (mut a, mut b) = (0.0, 1.0f64.min(limit_kg));
    let mut at_b = max_eta_with_payload(b);
    while matches!(at_b, Ok(eta) if eta <= 1.0) {
        if b >= limit_kg {
            return PayloadLimit::NoneUpTo { kg: limit_kg };
        }
        a = b;
        b = (2.0 * b).min(limit_kg);
        at_b = max_eta_with_payload(b);
    }
    // a holds; b slips or is refused. Bisect, keeping the kind of b's failure up to date.
    while b - a > TOL_KG {
        let m = 0.5 * (a + b);
        let at_m = max_eta_with_payload(m);
        if matches!(at_m, Ok(eta) if eta <= 1.0) {
            a = m;
        } else {
            b = m;
            at_b = at_m;
        }
    }
    match at_b {
        Err(reason) => PayloadLimit::Refused {
            beyond_kg: a,
            reason,
        },
        Ok(_) => PayloadLimit::Slips { kg: a },
    }
}

#[cfg(test)]
mod payload_tests {
    use super::*;

    #[test]
    fn a_refused_payload_ends_the_search_with_its_reason_and_is_never_slip() {
        let refused_beyond = |limit: f64, eta_per_kg: f64| {
            move |kg: f64| {
                if kg > limit {
                    Err(format!("{kg} kg is too much"))
                } else {
                    Ok(eta_per_kg * kg)
                }
            }
        };
        // Slip at 10 kg, refused beyond 2.5 kg: the refusal ends the search.
        match critical_payload_kg(refused_beyond(2.5, 0.1), 100.0) {
            PayloadLimit::Refused { beyond_kg, reason } => {
                assert!((beyond_kg - 2.5).abs() <= 1e-3, "{beyond_kg}");
                assert!(reason.contains("too much"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
        // Slip at 2 kg before the refusal at 2.5 kg: slip wins.
        match critical_payload_kg(refused_beyond(2.5, 0.5), 100.0) {
            PayloadLimit::Slips { kg } => assert!((kg - 2.0).abs() <= 1e-3, "{kg}"),
            other => panic!("{other:?}"),
        }
        // Neither up to the limit.
        assert_eq!(
            critical_payload_kg(refused_beyond(1e9, 1e-3), 100.0),
            PayloadLimit::NoneUpTo { kg: 100.0 }
        );
    }
}

#[cfg(test)]
mod critical_mu_tests {
    use super::critical_mu;
    use crate::dynamics::LateralSplit;
    use crate::friction::FrictionLaw;

    /// Loads 10 and 30 N, a lateral demand of 8 N and no longitudinal force: under the equal
    /// split η = 4/(10 μ) on the lighter wheel, so μ · max η would give 0.4; the saturation rule
    /// holds that wheel at its limit and passes the rest on, and the pair holds down to the μ at
    /// which the two rooms carry 8 N together, μ (10 + 30) = 8: 0.2.
    #[test]
    fn a_held_pairs_critical_mu_is_the_pairs_capacity_not_the_scaled_eta() {
        let max_eta = |mu: f64| {
            let law = FrictionLaw::from(mu);
            let (fy, held) = LateralSplit::Equal.share(8.0, [0.0, 0.0], [10.0, 30.0], &law);
            (0..2)
                .map(|i| {
                    if held[i] {
                        1.0
                    } else {
                        law.utilisation(0.0, fy[i], [10.0, 30.0][i])
                    }
                })
                .fold(0.0, f64::max)
        };
        let mu = 1.0;
        assert!((mu * max_eta(mu) - 0.4).abs() < 1e-12);
        let c = critical_mu(max_eta, mu).unwrap();
        assert!((c - 0.2).abs() <= 1e-6, "{c}");
        assert!(max_eta(c) <= 1.0, "the answer holds");
        assert!(max_eta(c - 1e-5) > 1.0, "and is the smallest that does");
        assert_eq!(critical_mu(|_| f64::INFINITY, mu), None);
    }
}
