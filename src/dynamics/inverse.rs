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
use crate::model::{DdmrParams, MAX_CASTERS, SupportSplit};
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
/// motion lifts it, and |F| / (μN) is undefined), or whose load is below
/// [`UNLOADED_FRACTION`] of its static load with an η past this value (a wheel about to lift):
/// ten times the limit, so it counts as slip and every output stays a finite number. A solved sample ([`solve_sample`]) keeps the
/// friction law's ∞.
pub const LIFTED_WHEEL_ETA: f64 = 10.0;

/// When the model calls a wheel's over-demand slip: the same rule as the engine's slip detector
/// (`[slip]` of a scenario), applied to the slide the over-demand predicts.
///
/// Where a wheel's demand exceeds its friction limit (η > 1), the contact supplies only the
/// limit: the excess E = (η − 1) μN, along the demanded force, drives the slide.
/// - Across, the axle slides at ∫ ΣE_y dt / m (one rigid axle: both wheels slide together).
/// - Along the wheel, under torque drive the rim spins up against the ground at
///   ∫ E_x (r²/I_w + 1/m) dt (the wheel's own inertia, and the body that lags). Under a
///   wheel-speed controller of proportional gain k (the engine's `feedforward_pi` per wheel,
///   or the `velocity` motors' damping), the rim slips by E_x r²/k at once (the controller's
///   torque balances the excess) and the body lags by ∫ E_x dt / m.
///
/// The slide is zero again once η ≤ 1. The wheel slips once its predicted slide speed passes
/// the threshold max(`speed_floor_mps`, `fraction_of_speed` × V), for at least
/// `min_duration_s`; a wheel the no-slip motion lifts slips at once. An over-demand too small
/// or too short to reach the threshold is the contact at its friction limit, which the
/// engine's detector does not call slip either. (The controller's integral action, left out,
/// only shrinks a longitudinal slip over time: the rule predicts it no later than the engine.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipRule {
    /// Floor of the slide-speed threshold, m/s.
    pub speed_floor_mps: f64,
    /// The threshold's fraction of the reference speed.
    pub fraction_of_speed: f64,
    /// Shorter slips are dropped, s.
    pub min_duration_s: f64,
    /// The proportional gain of the controller that holds each wheel's speed, N m per rad/s
    /// (`None`: torque drive, the rim free to spin up).
    pub wheel_speed_gain_nms_per_rad: Option<f64>,
}

impl SlipRule {
    /// Slip as soon as η exceeds 1 (no threshold, no duration): the friction limit itself.
    pub const AT_THE_LIMIT: SlipRule = SlipRule {
        speed_floor_mps: 0.0,
        fraction_of_speed: 0.0,
        min_duration_s: 0.0,
        wheel_speed_gain_nms_per_rad: None,
    };

    /// The slide-speed threshold at reference speed `v_mps`, m/s.
    pub fn threshold_mps(&self, v_mps: f64) -> f64 {
        self.speed_floor_mps
            .max(self.fraction_of_speed * v_mps.abs())
    }
}

/// The fraction of a wheel's static load below which a wheel is unloaded (about to lift).
pub const UNLOADED_FRACTION: f64 = 0.01;

/// The analytic prediction over a whole reference.
#[derive(Debug, Clone)]
pub struct Prediction {
    /// One per kept reference sample ([`Reference::samples`](crate::trajectory::Reference)).
    pub samples: Vec<DynSample>,
    /// Predicted slip intervals per wheel ([`SlipRule`]).
    pub slip_intervals: [Vec<Interval>; 2],
    /// Intervals where a support load goes non-positive (lift-off), any support.
    pub lift_intervals: Vec<Interval>,
    /// The first time a wheel's η exceeds 1 (the friction limit), s, even if the slide it
    /// predicts never reaches the slip threshold.
    pub friction_limit_at_s: Option<f64>,
    /// The fastest predicted slide of each wheel ([`SlipRule`]), m/s.
    pub max_slide_mps: [f64; 2],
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
    loads_by(p, &p.support_split(), a_x, a_y, hdot_x, hdot_y)
}

/// [`normal_loads`] with the robot's support split made once.
fn loads_by(
    p: &DdmrParams,
    split: &SupportSplit,
    a_x: f64,
    a_y: f64,
    hdot_x: f64,
    hdot_y: f64,
) -> WheelLoads {
    let (m, g, h) = (p.mass_kg, p.gravity_mps2, p.com_height_m);
    let (d, e) = (p.com_m[0], p.com_m[1]);
    let all = split.loads(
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
    Solver::new(p, opts, law).solve(s)
}

/// The model of one robot under one friction law, made once for many samples (the searches
/// solve millions): [`solve_sample`]'s answers, bit for bit.
#[derive(Debug, Clone, Copy)]
pub struct Solver<'a> {
    p: &'a DdmrParams,
    opts: &'a ModelOptions,
    law: FrictionLaw,
    split: SupportSplit,
}

impl<'a> Solver<'a> {
    /// The model of robot `p` with `opts` under the friction law `law`.
    pub fn new(p: &'a DdmrParams, opts: &'a ModelOptions, law: impl Into<FrictionLaw>) -> Self {
        Solver {
            p,
            opts,
            law: law.into(),
            split: p.support_split(),
        }
    }

    /// The analytic state for one reference sample.
    pub fn solve(&self, s: &Sample) -> DynSample {
        solve_by(self.p, &self.split, self.opts, self.law, s)
    }
}

fn solve_by(
    p: &DdmrParams,
    split: &SupportSplit,
    opts: &ModelOptions,
    law: FrictionLaw,
    s: &Sample,
) -> DynSample {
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
    let loads = loads_by(p, split, a_x, a_y, hdot_x, hdot_y).normal_n;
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
/// Coulomb law), keeping every one; slip by `rule`.
pub fn predict(
    p: &DdmrParams,
    opts: &ModelOptions,
    law: impl Into<FrictionLaw>,
    samples: &[Sample],
    rule: SlipRule,
) -> Prediction {
    let n = samples.len();
    predict_stream(p, opts, law, samples.iter().copied(), rule, [n, 1])
}

/// [`predict`] over a reference sample stream of `count` samples
/// ([`Reference::stream`](crate::trajectory::Reference::stream)), keeping those at `stride`
/// (see [`kept`](crate::series::kept)).
pub fn predict_stream(
    p: &DdmrParams,
    opts: &ModelOptions,
    law: impl Into<FrictionLaw>,
    samples: impl IntoIterator<Item = Sample>,
    rule: SlipRule,
    [count, stride]: [usize; 2],
) -> Prediction {
    let mut predictor = Predictor::new(p, opts, law.into(), rule);
    for (k, s) in samples.into_iter().enumerate() {
        let d = predictor.sample(&s);
        predictor.push(k, &s, d, crate::series::kept(k, count, stride));
    }
    predictor.finish()
}

/// The analytic model one reference sample at a time ([`predict`]), with the run's aggregates.
pub(crate) struct Predictor<'a> {
    p: &'a DdmrParams,
    solver: Solver<'a>,
    law: FrictionLaw,
    rule: SlipRule,
    /// Each wheel's static load, N.
    static_n: [f64; 2],
    kept: Vec<DynSample>,
    slip: [IntervalTracker<()>; 2],
    /// Each wheel's predicted slide speed built up so far (along, across), m/s, and the last
    /// sample's time, s.
    slide_mps: [[f64; 2]; 2],
    last_t_s: Option<f64>,
    max_slide_mps: [f64; 2],
    friction_limit_at_s: Option<f64>,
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
        rule: SlipRule,
    ) -> Self {
        Predictor {
            p,
            solver: Solver::new(p, opts, law),
            law,
            rule,
            static_n: {
                let n = normal_loads(p, 0.0, 0.0, 0.0, 0.0).normal_n;
                [n[0], n[1]]
            },
            kept: Vec::new(),
            slip: [
                IntervalTracker::new(rule.min_duration_s),
                IntervalTracker::new(rule.min_duration_s),
            ],
            slide_mps: [[0.0; 2]; 2],
            last_t_s: None,
            max_slide_mps: [0.0; 2],
            friction_limit_at_s: None,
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
        let mut d = self.solver.solve(s);
        for w in 0..2 {
            // A load falling to zero before the wheel lifts sends |F| / (μN) to any size
            // (6349 on a tipping launch): below [`UNLOADED_FRACTION`] of its static load, a
            // wheel past the lifted value is written as lifted. A loaded wheel keeps its η,
            // however far over its limit.
            let unloaded = d.normal_n[w] < UNLOADED_FRACTION * self.static_n[w];
            if d.normal_n[w] <= 0.0
                || d.eta[w].is_nan()
                || (unloaded && d.eta[w] > LIFTED_WHEEL_ETA)
            {
                d.eta[w] = LIFTED_WHEEL_ETA;
            }
        }
        d
    }

    /// Adds sample `k` (`s`, its model `d`) to the aggregates, and to the kept samples if `keep`.
    pub(crate) fn push(&mut self, k: usize, s: &Sample, d: DynSample, keep: bool) {
        let dt = self.last_t_s.map_or(0.0, |t| d.t_s - t);
        self.last_t_s = Some(d.t_s);
        let (rate, instant) = self.slide_rates(&d);
        for w in 0..2 {
            let over = d.eta[w] > 1.0;
            if over {
                self.friction_limit_at_s.get_or_insert(d.t_s);
                if dt > 0.0 {
                    for (x, r) in self.slide_mps[w].iter_mut().zip(rate[w]) {
                        *x += dt * r;
                    }
                }
            } else {
                self.slide_mps[w] = [0.0; 2];
            }
            let [along, across] = self.slide_mps[w];
            let slide = (along + instant[w]).hypot(across);
            self.max_slide_mps[w] = self.max_slide_mps[w].max(slide);
            let threshold = self.rule.threshold_mps(s.v_mps);
            let slips = over
                && (d.normal_n[w] <= 0.0 || slide > threshold || (dt > 0.0 && threshold == 0.0));
            self.slip[w].push(d.t_s, slips, || ());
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

    /// Each wheel's slide acceleration (along, across) at `d`, m/s², and the slip a wheel-speed
    /// controller's proportional action gives at once, m/s ([`SlipRule`]): 0 within its limit.
    fn slide_rates(&self, d: &DynSample) -> ([[f64; 2]; 2], [f64; 2]) {
        let (m, r, iw) = (
            self.p.mass_kg,
            self.p.wheel_radius_m,
            self.p.wheel_axial_inertia_kgm2,
        );
        let mut rate = [[0.0; 2]; 2];
        let mut instant = [0.0; 2];
        let mut across_n = 0.0;
        for w in 0..2 {
            if !(d.eta[w] > 1.0 && d.normal_n[w] > 0.0) {
                continue;
            }
            let limit = self.law.limit_n(d.normal_n[w]);
            let force = d.longitudinal_n[w].hypot(d.lateral_n[w]);
            if force.is_nan() || force <= 0.0 {
                continue;
            }
            let excess = force - limit;
            let along_n = (excess * d.longitudinal_n[w] / force).abs();
            if along_n > 0.0 {
                match self.rule.wheel_speed_gain_nms_per_rad {
                    Some(k) if k > 0.0 => {
                        instant[w] = along_n * r * r / k;
                        rate[w][0] = along_n / m;
                    }
                    _ => {
                        let spin = if iw > 0.0 { r * r / iw } else { f64::INFINITY };
                        rate[w][0] = along_n * (spin + 1.0 / m);
                    }
                }
            }
            across_n += excess * d.lateral_n[w] / force;
        }
        for (w, row) in rate.iter_mut().enumerate() {
            if d.eta[w] > 1.0 {
                row[1] = across_n.abs() / m;
            }
        }
        (rate, instant)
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
            friction_limit_at_s: self.friction_limit_at_s,
            max_slide_mps: self.max_slide_mps,
            max_eta: self.max_eta,
            max_eta_at: self.max_eta_at,
            tightest: self.tightest,
            peak_tau_nm: self.peak,
            first_non_finite: self.first_non_finite,
        }
    }
}
