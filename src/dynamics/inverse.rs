//! Inverse dynamics, normal loads and friction utilisation, sample by sample.
//!
//! Reference point P = axle midpoint (it moves along the heading: no lateral slip). With the CoM
//! at (d, e) in P and h above the ground, m the total mass, I_P the rigid yaw inertia about P:
//!
//! - CoM acceleration in the body frame: a_x = V̇ − e Ω̇ − d Ω², a_y = V Ω + d Ω̇ − e Ω²
//! - longitudinal ground forces on the wheels: F1 + F2 = m a_x,
//!   l (F2 − F1) = I_P Ω̇ + m (d V Ω − e V̇)
//! - each wheel: Iw φ̈_i = τ_i − r F_i − r c N_i sgn φ̇_i, with φ̇_{1,2} = (V ∓ l Ω)/r and c the
//!   friction reading's coefficient (μ for the paper's drag, c_rr for the traction model)
//! - lateral: the wheels carry m a_y (the free caster carries none), split by the model's
//!   [`LateralSplit`](super::LateralSplit) rule
//! - friction utilisation: η_i of (F_i, lateral_i) at N_i under the
//!   [`FrictionLaw`](crate::friction::FrictionLaw)
//! - normal loads from the moments about the ground point under P (three-point support; with
//!   more casters, the equal-stiffness rule of `model::split_loads`):
//!   N1 + N2 + Nc = m g, x_c Nc = m g d − m h a_x − Ḣ_y,
//!   l (N1 − N2) + y_c Nc = m g e − m h a_y + Ḣ_x,
//!   with Ḣ the rate of the angular momentum about the CoM (products of inertia and wheel spin).
//!
//! With d = e = 0 this is the paper's reduced model:
//! (m + 2Iw/r²) V̇ = (τ1 + τ2)/r − ΣF, (I + 2 l² Iw/r²) Ω̇ = (l/r)(τ2 − τ1) − l ΔF.

use serde::Serialize;

use super::options::ModelOptions;
use crate::friction::FrictionLaw;
use crate::model::{DdmrParams, MAX_CASTERS};
use crate::series::{Interval, IntervalTracker};
use crate::trajectory::Sample;

/// Normal loads, N.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WheelLoads {
    /// Left wheel (1), right wheel (2), all casters together.
    pub normal_n: [f64; 3],
    /// Each caster (entries past the number of casters are 0).
    pub caster_n: [f64; MAX_CASTERS],
}

/// The analytic state at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DynSample {
    /// Time, s.
    pub t_s: f64,
    /// Wheel torques τ1 (left), τ2 (right), N m.
    pub tau_nm: [f64; 2],
    /// Wheel speeds φ̇, rad/s.
    pub wheel_speed_radps: [f64; 2],
    /// Wheel accelerations φ̈, rad/s².
    pub wheel_accel_radps2: [f64; 2],
    /// Longitudinal ground force on each wheel (along the heading), N.
    pub longitudinal_n: [f64; 2],
    /// Lateral ground force on each wheel (along +y of the robot), N.
    pub lateral_n: [f64; 2],
    /// Normal loads: left, right, caster, N.
    pub normal_n: [f64; 3],
    /// Friction utilisation η_i = |F_i| / (μ N_i) for Coulomb (`utilisation` of the
    /// [`FrictionLaw`]: infinite when the wheel lifts; exactly 1 for a wheel held at its limit by
    /// the other, see [`LateralSplit::share`](super::LateralSplit::share)).
    pub eta: [f64; 2],
}

/// The η [`predict`] gives a driving wheel whose normal load is zero or below (the no-slip
/// motion lifts it, and |F| / (μN) is undefined): ten times the limit, so it counts as slip
/// and every output stays a finite number. A solved sample ([`solve_sample`]) keeps the
/// friction law's ∞.
pub const LIFTED_WHEEL_ETA: f64 = 10.0;

/// The analytic prediction over a whole reference.
#[derive(Debug, Clone)]
pub struct Prediction {
    /// One per kept reference sample ([`Reference::samples`](crate::trajectory::Reference)).
    pub samples: Vec<DynSample>,
    /// Predicted slip (η > 1) intervals per wheel.
    pub slip_intervals: [Vec<Interval>; 2],
    /// Intervals where a support load goes non-positive (lift-off), any support.
    pub lift_intervals: Vec<Interval>,
    /// max over samples and wheels of η.
    pub max_eta: f64,
    /// Index of the sample where η is largest (among every sample, kept or not), and the wheel
    /// (0 = left).
    pub max_eta_at: (usize, usize),
    /// The reference sample where η is largest (`None`: no samples).
    pub tightest: Option<Sample>,
    /// Peak |τ| per wheel, N m.
    pub peak_tau_nm: [f64; 2],
    /// The first non-finite number of any sample, kept or not, with its path
    /// (`analytic[k].tau_nm[0]`).
    pub first_non_finite: Option<(String, f64)>,
}

impl Prediction {
    /// 1 − max η: the friction margin (negative when slip is predicted).
    pub fn margin(&self) -> f64 {
        1.0 - self.max_eta
    }
}

/// Normal loads for body-frame CoM acceleration (a_x, a_y) and angular-momentum rates Ḣ_x, Ḣ_y.
///
/// The three equilibrium equations about the ground point under P (ΣN = m g,
/// Σ x N = m g d − m h a_x − Ḣ_y, Σ y N = m g e − m h a_y + Ḣ_x) fix the loads of two wheels and
/// one caster; with more casters the loads follow the equal-stiffness rule of
/// [`crate::model::split_loads`] (linear in the contact position), statically and in motion.
pub fn normal_loads(p: &DdmrParams, a_x: f64, a_y: f64, hdot_x: f64, hdot_y: f64) -> WheelLoads {
    let (m, g, h) = (p.mass_kg, p.gravity_mps2, p.com_height_m);
    let (d, e) = (p.com_m[0], p.com_m[1]);
    let all = p.support_loads(
        m * g,
        m * g * d - m * h * a_x - hdot_y,
        m * g * e - m * h * a_y + hdot_x,
    );
    let mut caster_n = [0.0; MAX_CASTERS];
    caster_n.copy_from_slice(&all[2..]);
    WheelLoads {
        normal_n: [all[0], all[1], caster_n.iter().sum()],
        caster_n,
    }
}

/// The analytic state for one reference sample under the friction law `law` (a bare μ is the
/// Coulomb law).
pub fn solve_sample(
    p: &DdmrParams,
    opts: &ModelOptions,
    law: impl Into<FrictionLaw>,
    s: &Sample,
) -> DynSample {
    let law = law.into();
    let (m, r, l) = (p.mass_kg, p.wheel_radius_m, p.half_track_m);
    let (d, e) = (p.com_m[0], p.com_m[1]);
    let iw = p.wheel_axial_inertia_kgm2;
    let (v, vd, w, wd) = (s.v_mps, s.v_dot_mps2, s.omega_radps, s.omega_dot_radps2);
    let phid = [(v - l * w) / r, (v + l * w) / r];
    let phidd = [(vd - l * wd) / r, (vd + l * wd) / r];
    let a_x = vd - e * wd - d * w * w;
    let a_y = v * w + d * wd - e * w * w;
    let f_sum = m * a_x;
    let f_diff = (p.yaw_inertia_about_axle_kgm2 * wd + m * (d * v * w - e * vd)) / l;
    let f = [0.5 * (f_sum - f_diff), 0.5 * (f_sum + f_diff)];
    let [ixz, iyz] = p.product_xz_yz_kgm2;
    let hdot_x = ixz * wd - iyz * w * w - w * iw * (phid[0] + phid[1]);
    let hdot_y = iyz * wd + ixz * w * w + iw * (phidd[0] + phidd[1]);
    let loads = normal_loads(p, a_x, a_y, hdot_x, hdot_y).normal_n;
    let c = opts.resist_coefficient(&law);
    let sgn = |x: f64| if x.abs() < 1e-12 { 0.0 } else { x.signum() };
    let tau = [0, 1].map(|i| r * f[i] + iw * phidd[i] + r * c * loads[i].max(0.0) * sgn(phid[i]));
    let (lateral, held) = opts
        .lateral_split
        .share(m * a_y, f, [loads[0], loads[1]], &law);
    // `share` holds a wheel only when both carry a positive load.
    let eta = [0, 1].map(|i| {
        if held[i] {
            1.0
        } else {
            law.utilisation(f[i], lateral[i], loads[i])
        }
    });
    DynSample {
        t_s: s.t_s,
        tau_nm: tau,
        wheel_speed_radps: phid,
        wheel_accel_radps2: phidd,
        longitudinal_n: f,
        lateral_n: lateral,
        normal_n: loads,
        eta,
    }
}

/// Runs the analytic model over reference samples under the friction law `law` (a bare μ is the
/// Coulomb law), keeping every one; slip intervals shorter than `min_slip_s` are dropped.
pub fn predict(
    p: &DdmrParams,
    opts: &ModelOptions,
    law: impl Into<FrictionLaw>,
    samples: &[Sample],
    min_slip_s: f64,
) -> Prediction {
    let n = samples.len();
    predict_stream(p, opts, law, samples.iter().copied(), min_slip_s, [n, 1])
}

/// [`predict`] over a reference sample stream of `count` samples
/// ([`Reference::stream`](crate::trajectory::Reference::stream)), keeping those at `stride`
/// (see [`kept`](crate::series::kept)).
pub fn predict_stream(
    p: &DdmrParams,
    opts: &ModelOptions,
    law: impl Into<FrictionLaw>,
    samples: impl IntoIterator<Item = Sample>,
    min_slip_s: f64,
    [count, stride]: [usize; 2],
) -> Prediction {
    let mut predictor = Predictor::new(p, opts, law.into(), min_slip_s);
    for (k, s) in samples.into_iter().enumerate() {
        let d = predictor.sample(&s);
        predictor.push(k, &s, d, crate::series::kept(k, count, stride));
    }
    predictor.finish()
}

/// The analytic model one reference sample at a time ([`predict`]), with the run's aggregates.
pub(crate) struct Predictor<'a> {
    p: &'a DdmrParams,
    opts: &'a ModelOptions,
    law: FrictionLaw,
    kept: Vec<DynSample>,
    slip: [IntervalTracker<()>; 2],
    lift: IntervalTracker<()>,
    max_eta: f64,
    max_eta_at: (usize, usize),
    tightest: Option<Sample>,
    peak: [f64; 2],
    first_non_finite: Option<(String, f64)>,
}

impl<'a> Predictor<'a> {
    /// No samples yet.
    pub(crate) fn new(
        p: &'a DdmrParams,
        opts: &'a ModelOptions,
        law: FrictionLaw,
        min_slip_s: f64,
    ) -> Self {
        Predictor {
            p,
            opts,
            law,
            kept: Vec::new(),
            slip: [
                IntervalTracker::new(min_slip_s),
                IntervalTracker::new(min_slip_s),
            ],
            lift: IntervalTracker::new(0.0),
            max_eta: 0.0,
            max_eta_at: (0, 0),
            tightest: None,
            peak: [0.0; 2],
            first_non_finite: None,
        }
    }

    /// The model at the reference sample `s` (a lifted wheel's η is [`LIFTED_WHEEL_ETA`]).
    pub(crate) fn sample(&self, s: &Sample) -> DynSample {
        let mut d = solve_sample(self.p, self.opts, self.law, s);
        for w in 0..2 {
            if d.normal_n[w] <= 0.0 {
                d.eta[w] = LIFTED_WHEEL_ETA;
            }
        }
        d
    }

    /// Adds sample `k` (`s`, its model `d`) to the aggregates, and to the kept samples if `keep`.
    pub(crate) fn push(&mut self, k: usize, s: &Sample, d: DynSample, keep: bool) {
        for w in 0..2 {
            self.slip[w].push(d.t_s, d.eta[w] > 1.0, || ());
        }
        self.lift
            .push(d.t_s, d.normal_n.iter().any(|n| *n <= 0.0), || ());
        if self.tightest.is_none() {
            self.tightest = Some(*s);
        }
        for w in 0..2 {
            if d.eta[w] > self.max_eta {
                self.max_eta = d.eta[w];
                self.max_eta_at = (k, w);
                self.tightest = Some(*s);
            }
            self.peak[w] = self.peak[w].max(d.tau_nm[w].abs());
        }
        if self.first_non_finite.is_none() && crate::finite::first_non_finite("", &d).is_some() {
            self.first_non_finite = crate::finite::first_non_finite(&format!("analytic[{k}]"), &d);
        }
        if keep {
            self.kept.push(d);
        }
    }

    /// The prediction.
    pub(crate) fn finish(self) -> Prediction {
        let list = |t: IntervalTracker<()>| -> Vec<Interval> {
            t.finish().0.into_iter().map(|(iv, ())| iv).collect()
        };
        let [l, r] = self.slip;
        Prediction {
            slip_intervals: [list(l), list(r)],
            lift_intervals: list(self.lift),
            samples: self.kept,
            max_eta: self.max_eta,
            max_eta_at: self.max_eta_at,
            tightest: self.tightest,
            peak_tau_nm: self.peak,
            first_non_finite: self.first_non_finite,
        }
    }
}
