//! Wires the two sides: reference → analytic prediction → engine run → comparison.

use std::time::Instant;

use serde::Serialize;

use crate::compare::confirm::Confirmation;
use crate::compare::{CompareInputs, Comparer, Comparison};
use crate::dynamics::{
    CriticalSearch, DynSample, LOWEST_SEARCHED_SPEED_MPS, PayloadLimit, Prediction, Predictor,
    ProfileLimits, ProfilePoint, critical_payload_kg, critical_speed_mps, friction_limited_profile,
    geometry_table, keeps_limits, normal_loads, predict_stream, profile_table,
};
use crate::engine::{DriveCommand, EngineRun, EngineStep, StartState};
use crate::error::{Error, Result};
use crate::friction::FrictionLaw;
use crate::model::DdmrParams;
use crate::scenario::Scenario;
use crate::trajectory::{
    MAX_CRUISE_SPEED_MPS, PathFeature, ProfileKind, Reference, Sample, Timing, TimingTable,
    find_features, retimed,
};

/// Arc-length grid of the critical-speed search, m.
const CRITICAL_GRID_M: f64 = 0.002;

/// Arc-length grid of the friction-limited profile, m.
pub const PROFILE_GRID_M: f64 = 0.005;

/// The friction-limited profile of a scenario's path ([`friction_limited_profile`]).
#[derive(Debug, Clone)]
pub struct FastestProfile {
    /// One point per [`PROFILE_GRID_M`] of arc length.
    pub points: Vec<ProfilePoint>,
    /// The profile's timing (before `profile_scale`).
    pub timing: TimingTable,
    /// The η bound it keeps, 1 − `eta_margin`.
    pub eta_max: f64,
}

impl FastestProfile {
    /// Duration from rest to rest, s.
    pub fn duration_s(&self) -> f64 {
        self.timing.duration_s()
    }
}

/// The friction-limited profile of the path of `reference` for the robot `params` under the
/// scenario's model, friction law and `[trajectory]` limits (`eta_margin`, `max_speed_mps`,
/// `accel_limit_mps2`) and the URDF's wheel joint limits. `None` for a spin in place.
pub fn fastest_profile(
    s: &Scenario,
    params: &DdmrParams,
    reference: &Reference,
) -> Result<Option<FastestProfile>> {
    let table = profile_table(reference, PROFILE_GRID_M);
    if table.is_empty() {
        return Ok(None);
    }
    let limits = profile_limits(s);
    let points = friction_limited_profile(params, &s.model, s.friction_law(), &table, &limits)
        .map_err(|at| {
            Error::invalid(
                &s.path,
                "trajectory.profile",
                format!(
                    "friction_limited: the robot cannot move at s = {at:.3} m within the limits (η ≤ {}, the motor limits): no speed keeps it there",
                    limits.eta_max
                ),
            )
        })?;
    let s_m: Vec<f64> = points.iter().map(|p| p.s_m).collect();
    let v: Vec<f64> = points.iter().map(|p| p.v_mps).collect();
    let timing = TimingTable::from_speeds(&s_m, &v).map_err(|at| {
        Error::invalid(
            &s.path,
            "trajectory.profile",
            format!("friction_limited: the profile stops at s = {at:.3} m"),
        )
    })?;
    Ok(Some(FastestProfile {
        points,
        timing,
        eta_max: limits.eta_max,
    }))
}

/// The limits of a scenario's friction-limited profile: `[trajectory]`'s `eta_margin`,
/// `max_speed_mps`, `max_yaw_rate_radps`, `accel_limit_mps2` and Ω convention, and the wheels'
/// motors.
pub(crate) fn profile_limits(s: &Scenario) -> ProfileLimits {
    let t = &s.trajectory;
    let wheels = [&s.robot.left, &s.robot.right];
    ProfileLimits {
        eta_max: 1.0 - t.eta_margin,
        speed_cap_mps: t.max_speed_mps.unwrap_or(MAX_CRUISE_SPEED_MPS),
        yaw_rate_cap_radps: t.max_yaw_rate_radps.unwrap_or(f64::INFINITY),
        accel_mps2: t.accel_limit_mps2,
        motors: wheels.map(|w| w.motor),
        omega_factor: t.omega.yaw_rate_factor(),
    }
}

/// The fastest constant-cruise profile (the scenario's profile shape: ramps at a constant
/// acceleration, a cruise) that keeps every limit of the friction-limited profile, point by
/// point on the same grid ([`keeps_limits`]): over ramp accelerations from the bound down to
/// 1/64 of it (a ×0.8 ladder), the largest cruise speed that keeps them (to 1 mm/s). Returns
/// (cruise speed m/s, ramp acceleration m/s², duration s); `None` for a spin or when no
/// cruise keeps the limits. The like-for-like baseline of `cosim profile`'s saving.
pub(crate) fn best_constant_cruise(s: &Scenario, a: &Analytic) -> Option<(f64, f64, f64)> {
    let table = profile_table(&a.reference, PROFILE_GRID_M);
    let &[length, _, _] = table.last()?;
    let limits = profile_limits(s);
    let cap = limits.speed_cap_mps.min(MAX_CRUISE_SPEED_MPS);
    let mut best: Option<(f64, f64, f64)> = None;
    let mut accel = s.trajectory.accel_limit_mps2;
    while accel >= s.trajectory.accel_limit_mps2 / 64.0 {
        let mut spec = s.trajectory.clone();
        spec.accel_limit_mps2 = accel;
        let keeps = |v: f64| {
            let profile = spec.path_profile(length, v);
            keeps_limits(
                &a.params,
                &s.model,
                s.friction_law(),
                &table,
                &limits,
                |x| profile.state_at_distance(x),
            )
        };
        let (mut lo, mut hi) = (0.0, cap);
        if keeps(hi) {
            lo = hi;
        } else {
            while hi - lo > 1e-3 {
                let m = 0.5 * (lo + hi);
                if keeps(m) {
                    lo = m;
                } else {
                    hi = m;
                }
            }
        }
        if lo > 1e-3 {
            let t = spec.path_profile(length, lo).duration_s();
            if best.is_none_or(|(_, _, tb)| t < tb) {
                best = Some((lo, accel, t));
            }
        }
        accel *= 0.8;
    }
    best
}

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

/// The speed the profile reaches, against the cruise speed the scenario asks for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ProfileReach {
    /// The requested cruise speed, m/s (rad/s for a spin).
    pub requested: f64,
    /// The largest speed of the reference, m/s (rad/s for a spin).
    pub peak: f64,
    /// When it is first reached, s.
    pub peak_at_t_s: f64,
    /// Where it is first reached along the path, m.
    pub peak_at_s_m: f64,
    /// Whether the peak is the requested speed (to 0.1 %).
    pub reached: bool,
}

impl ProfileReach {
    /// A warning when the profile never reaches the requested speed, else `None`.
    pub fn warning(&self) -> Option<String> {
        (!self.reached).then(|| {
            format!(
                "the profile never reaches the requested cruise speed {}: it peaks at {:.3} (t = {:.3} s, s = {:.2} m); the path is too short for the acceleration limit",
                self.requested, self.peak, self.peak_at_t_s, self.peak_at_s_m
            )
        })
    }
}

/// The analytic side of a scenario.
#[derive(Debug, Clone)]
pub struct Analytic {
    /// Robot parameters.
    pub params: DdmrParams,
    /// Reference.
    pub reference: Reference,
    /// Marked points.
    pub features: Vec<PathFeature>,
    /// Prediction.
    pub prediction: Prediction,
    /// Static normal loads (left, right, caster), N.
    pub static_loads_n: [f64; 3],
    /// The friction-limited profile that times the reference (`profile = "friction_limited"`).
    pub fastest: Option<FastestProfile>,
}

/// Everything a run produced.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// The scenario.
    pub scenario: Scenario,
    /// The analytic side.
    pub analytic: Analytic,
    /// Critical parameters.
    pub critical: Critical,
    /// The friction-limited profile of the path (`None`: a spin, or the limits let the robot
    /// stand only).
    pub fastest: Option<FastestProfile>,
    /// The engine side.
    pub engine: EngineRun,
    /// The comparison.
    pub comparison: Comparison,
    /// Wall time of the analytic side (with the critical searches), s.
    pub analytic_wall_s: f64,
    /// Wall time of the whole run, s.
    pub total_wall_s: f64,
    /// The other engine's run held against this one (`--confirm`; `None`: not asked).
    pub confirmation: Option<Confirmation>,
}

impl Analytic {
    /// The speed the reference reaches against the requested one.
    pub fn profile_reach(&self) -> ProfileReach {
        let spin = self.reference.path.is_none();
        let speed = |r: &crate::trajectory::Sample| {
            if spin {
                r.omega_radps.abs()
            } else {
                r.v_mps.abs()
            }
        };
        let requested = if spin {
            self.reference.spec.cruise_yaw_rate_radps
        } else {
            self.reference.spec.cruise_speed_mps
        };
        let mut best = self.reference.samples.first().copied();
        for r in &self.reference.samples {
            if best.is_some_and(|b| speed(r) > speed(&b)) {
                best = Some(*r);
            }
        }
        let peak = best.map_or(0.0, |b| speed(&b));
        ProfileReach {
            requested,
            peak,
            peak_at_t_s: best.map_or(0.0, |b| b.t_s),
            peak_at_s_m: best.map_or(0.0, |b| b.s_m),
            reached: peak >= requested * (1.0 - 1e-3),
        }
    }
}

/// The analytic side alone.
pub fn analytic(s: &Scenario) -> Result<Analytic> {
    analytic_from(s, s.reference())
}

/// What [`Scenario::reference`] made of a trajectory (its error: field, message).
pub(crate) type BuiltReference = std::result::Result<Reference, crate::error::FieldError>;

/// The analytic side from the scenario's reference, already built (scenarios with the same
/// `[trajectory]` share one).
pub(crate) fn analytic_from(s: &Scenario, built: BuiltReference) -> Result<Analytic> {
    let params = s.params();
    let mut reference = built.map_err(|e| e.in_file(&s.path, "trajectory"))?;
    let mut fastest = None;
    if s.trajectory.profile == ProfileKind::FrictionLimited
        && let Some(f) = fastest_profile(s, &params, &reference)?
    {
        let timing = Timing::Table(f.timing.scaled(s.trajectory.profile_scale));
        reference = retimed(&reference, timing).map_err(|e| e.in_file(&s.path, "trajectory"))?;
        fastest = Some(f);
    }
    check_slip_duration(s, &reference)?;
    let features = find_features(&reference);
    let prediction = predict_stream(
        &params,
        &s.model,
        s.friction_law(),
        reference.stream(),
        s.slip_rule(),
        [reference.count, reference.stride],
    );
    check_prediction(s, &prediction)?;
    let static_loads_n = normal_loads(&params, 0.0, 0.0, 0.0, 0.0).normal_n;
    Ok(Analytic {
        params,
        reference,
        features,
        prediction,
        static_loads_n,
        fastest,
    })
}

/// Refuses a prediction that holds a non-finite number at any sample, kept or not (the motion
/// is outside what the model covers). A wheel the no-slip motion lifts is a result, not an
/// error: its η is [`LIFTED_WHEEL_ETA`](crate::dynamics::LIFTED_WHEEL_ETA) and the path's
/// verdict says so.
fn check_prediction(s: &Scenario, p: &Prediction) -> Result<()> {
    if let Some((field, v)) = &p.first_non_finite {
        return Err(Error::invalid(
            &s.path,
            "trajectory",
            format!(
                "the analytic model gives {v} at {field}: the motion is outside what it covers"
            ),
        ));
    }
    Ok(())
}

/// Refuses a `slip.min_duration_s` at least as long as the run: no slip could ever last that
/// long, so every slip would be hidden.
fn check_slip_duration(s: &Scenario, r: &Reference) -> Result<()> {
    let duration_s = r.samples.last().map_or(0.0, |x| x.t_s);
    if s.slip.min_duration_s >= duration_s {
        return Err(Error::invalid(
            &s.path,
            "slip.min_duration_s",
            format!(
                "{} s is not shorter than the run ({duration_s:.3} s): no slip could last that long, so every slip would be hidden; use a duration well below the run's",
                s.slip.min_duration_s
            ),
        ));
    }
    Ok(())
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
    Ok(critical_speed(s, &analytic(s)?))
}

/// The engine's start: the reference's first pose and twist.
pub(crate) fn start_state(a: &Analytic) -> StartState {
    let first = a.reference.samples[0];
    StartState {
        x_m: first.x_m,
        y_m: first.y_m,
        theta_rad: first.theta_rad,
        v_mps: first.v_mps,
        omega_radps: first.omega_radps,
    }
}

/// The feed-forward command for the reference sample `x` and its prediction `d`.
fn command(x: &Sample, d: &DynSample) -> DriveCommand {
    DriveCommand {
        t_s: d.t_s,
        tau_ff_nm: d.tau_nm,
        wheel_speed_ref_radps: d.wheel_speed_radps,
        reference_position_m: [x.x_m, x.y_m],
    }
}

/// The model of a scenario's analytic side, one sample at a time.
fn predictor<'a>(s: &'a Scenario, a: &'a Analytic) -> Predictor<'a> {
    Predictor::new(&a.params, &s.model, s.friction_law(), s.slip_rule())
}

/// The engine alone, driven by every command of a scenario's analytic side, computed up front
/// (the bench's engine loop; a run streams them instead). `progress` gets (step, total steps).
pub(crate) fn engine_run(
    s: &Scenario,
    a: &Analytic,
    progress: impl FnMut(usize, usize),
) -> Result<EngineRun> {
    let model = predictor(s, a);
    let commands: Vec<DriveCommand> = a
        .reference
        .stream()
        .map(|x| command(&x, &model.sample(&x)))
        .collect();
    crate::backend::run(
        &s.robot,
        s.engine_friction_law(),
        &s.engine,
        s.trajectory.dt_s,
        &start_state(a),
        &commands,
        progress,
    )
}

/// Every compared sample as the run goes: the reference, its prediction and the engine's step
/// (the full-rate time series is written from here; an error stops the run).
pub type Observer<'a> = dyn FnMut(&Sample, &DynSample, &EngineStep) -> Result<()> + Send + 'a;

/// The engine driven by a scenario's analytic side, compared with it as it runs: each reference
/// sample with its prediction (the kept ones when every sample is kept; else streamed again,
/// [`Reference::stream`](crate::trajectory::Reference::stream), and solved again: the same
/// numbers), and the command, the engine's step and the comparison's sums made from them one
/// sample at a time; only the kept steps are held.
/// `progress` gets (engine step, total steps).
fn engine_and_compare(
    s: &Scenario,
    a: &Analytic,
    mut progress: impl FnMut(usize, usize),
    observe: &mut Observer<'_>,
) -> Result<(EngineRun, Comparison)> {
    let r = &a.reference;
    let mut session = crate::backend::session(
        &s.robot,
        s.engine_friction_law(),
        &s.engine,
        s.trajectory.dt_s,
        &start_state(a),
        r.reach_m,
    )?;
    let mut comparer = Comparer::new(CompareInputs {
        prediction: &a.prediction,
        features: &a.features,
        static_loads_n: a.static_loads_n,
        mu: s.mu,
        thresholds: &s.slip,
        tolerances: &s.tolerances,
        expect: &s.expect,
        track_m: 2.0 * a.params.half_track_m,
        dt_s: s.trajectory.dt_s,
        lift_min_s: s.engine.max_airborne_s,
        motors: [s.robot.left.motor, s.robot.right.motor],
        placeholder_wheels: s.urdf_robot.plausibility.placeholder_wheels(),
    });
    let model = predictor(s, a);
    // A run that keeps every sample has them at hand; a longer one computes them again.
    let samples: Box<dyn Iterator<Item = (Sample, DynSample)>> = if r.stride == 1 {
        Box::new(
            r.samples
                .iter()
                .copied()
                .zip(a.prediction.samples.iter().copied()),
        )
    } else {
        Box::new(r.stream().map(|x| (x, model.sample(&x))))
    };
    let mut kept = Vec::with_capacity(r.samples.len());
    let mut samples = samples.enumerate();
    for (k, (x, d)) in samples.by_ref() {
        let e = session.step(&command(&x, &d))?;
        comparer.push(&x, &d, &e);
        observe(&x, &d, &e)?;
        if crate::series::kept(k, r.count, r.stride) {
            kept.push(e);
        }
        if k % 1000 == 0 {
            progress(k, r.count);
        }
        if session.stopped_at_s().is_some() {
            break;
        }
    }
    // The model's side of the path verdict goes on to the path's end.
    for (_, (x, d)) in samples {
        comparer.push_model(&x, &d);
    }
    let engine = session.finish(kept);
    let comparison = comparer.finish(&engine);
    Ok((engine, comparison))
}

/// Runs both sides of a scenario and compares them; the critical searches run on one core
/// while the engine runs on the other. `progress` gets (engine step, total steps).
pub fn run_scenario(s: &Scenario, progress: impl FnMut(usize, usize) + Send) -> Result<RunResult> {
    let clock = Instant::now();
    run_analysed(s, analytic(s)?, clock, progress, &mut |_, _, _| Ok(()))
}

/// [`run_scenario`] from the scenario's analytic side, already computed (from the `clock` that
/// times the run), with every compared sample given to `observe` as the engine runs: its inputs
/// are known good before anything is written.
pub fn run_analysed(
    s: &Scenario,
    analytic: Analytic,
    clock: Instant,
    progress: impl FnMut(usize, usize) + Send,
    observe: &mut Observer<'_>,
) -> Result<RunResult> {
    let ((critical, fastest, analytic_wall_s), sides) = rayon::join(
        || {
            // The friction-limited profile of the path, for the run's outputs (a motion the
            // limits do not let move is simply not given one).
            let fastest = analytic.fastest.clone().or_else(|| {
                fastest_profile(s, &analytic.params, &analytic.reference)
                    .ok()
                    .flatten()
            });
            (
                critical(s, &analytic),
                fastest,
                clock.elapsed().as_secs_f64(),
            )
        },
        || engine_and_compare(s, &analytic, progress, observe),
    );
    let (engine, comparison) = sides?;
    Ok(RunResult {
        scenario: s.clone(),
        analytic,
        critical,
        fastest,
        engine,
        comparison,
        analytic_wall_s,
        total_wall_s: clock.elapsed().as_secs_f64(),
        confirmation: None,
    })
}

/// What a verdict needs and nothing more: both sides of a scenario and their comparison,
/// without the critical searches (`cosim check`, the speed sweeps and the bisections).
#[derive(Debug, Clone)]
pub struct Verdict {
    /// The analytic side.
    pub analytic: Analytic,
    /// The engine side.
    pub engine: EngineRun,
    /// The comparison.
    pub comparison: Comparison,
    /// Wall time of the whole run, s.
    pub total_wall_s: f64,
}

/// Runs both sides of a scenario and compares them, without the critical searches.
pub fn verdict(s: &Scenario) -> Result<Verdict> {
    verdict_with(s, s.reference())
}

/// [`verdict`], with the reference `reference` (a shared one, for instance).
pub(crate) fn verdict_with(s: &Scenario, reference: BuiltReference) -> Result<Verdict> {
    let clock = Instant::now();
    let analytic = analytic_from(s, reference)?;
    let (engine, comparison) = engine_and_compare(s, &analytic, |_, _| {}, &mut |_, _, _| Ok(()))?;
    Ok(Verdict {
        analytic,
        engine,
        comparison,
        total_wall_s: clock.elapsed().as_secs_f64(),
    })
}

/// Whether the engine's wheels slip when the scenario runs at `v_mps` (an engine error counts
/// as slip: the run did not hold).
pub(crate) fn engine_slips_at(base: &Scenario, v_mps: f64) -> bool {
    engine_fails_at(base, v_mps, |c| c.engine_slip)
}

/// Whether `fails` holds for the comparison of the scenario run at `v_mps` (an engine error
/// counts as failing).
fn engine_fails_at(base: &Scenario, v_mps: f64, fails: impl Fn(&Comparison) -> bool) -> bool {
    match base.with_speed(v_mps).and_then(|s| verdict(&s)) {
        Ok(r) => fails(&r.comparison),
        Err(_) => true,
    }
}

/// The engine's critical speed by bisection to `tol` m/s, bracketed from `hint`: the largest
/// cruise speed at which the scenario's slip criterion finds no engine slip.
pub fn engine_critical_speed(base: &Scenario, hint: f64, tol: f64) -> Option<f64> {
    bisect_speed(hint, tol, |v| engine_slips_at(base, v))
}

/// The model's critical speed next to the engine's (by the slip criterion, [`engine_critical`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EngineCritical {
    /// The model's critical speed, m/s (`None`: none found).
    pub(crate) predicted_mps: Option<f64>,
    /// The engine's critical speed, m/s (`None`: no slip up to the largest cruise speed).
    pub(crate) engine_mps: Option<f64>,
    /// The bisection's tolerance, m/s.
    pub(crate) tolerance_mps: f64,
}

impl EngineCritical {
    /// Engine over predicted critical speed (`None` unless both exist and the prediction is
    /// above zero).
    pub(crate) fn engine_over_predicted(&self) -> Option<f64> {
        speed_ratio(self.predicted_mps, self.engine_mps)
    }
}

/// `engine_mps / predicted_mps`, when both exist and the prediction is above zero.
pub(crate) fn speed_ratio(predicted_mps: Option<f64>, engine_mps: Option<f64>) -> Option<f64> {
    match (predicted_mps, engine_mps) {
        (Some(p), Some(e)) if p > 0.0 => Some(e / p),
        _ => None,
    }
}

/// The engine's critical speed ([`engine_critical_speed`], to `tol` m/s) next to the model's
/// `predicted_mps`: the bisection is bracketed from the prediction, or from `fallback_hint_mps`
/// when there is none.
pub(crate) fn engine_critical(
    base: &Scenario,
    predicted_mps: Option<f64>,
    fallback_hint_mps: f64,
    tol: f64,
) -> EngineCritical {
    EngineCritical {
        predicted_mps,
        engine_mps: engine_critical_speed(base, predicted_mps.unwrap_or(fallback_hint_mps), tol),
        tolerance_mps: tol,
    }
}

/// The largest cruise speed (bisection to `tol` m/s, bracketed from `hint`) at which the
/// engine's two wheel contacts never reach the friction limit together: the engine's
/// counterpart of the model's critical speed, with no slip-speed threshold involved.
pub fn engine_friction_limit_speed(base: &Scenario, hint: f64, tol: f64) -> Option<f64> {
    bisect_speed(hint, tol, |v| {
        engine_fails_at(base, v, |c| c.engine_friction_limit_at_s.is_some())
    })
}

/// Bisection for the largest speed at which `fails` is false (assumed monotone), from a bracket
/// grown from `hint`; `None` above [`crate::trajectory::MAX_CRUISE_SPEED_MPS`].
fn bisect_speed(hint: f64, tol: f64, fails: impl Fn(f64) -> bool) -> Option<f64> {
    let mut lo = 0.0;
    let mut hi = hint.max(0.05);
    while !fails(hi) {
        lo = hi;
        hi *= 1.5;
        if hi > crate::trajectory::MAX_CRUISE_SPEED_MPS {
            return None;
        }
    }
    while hi - lo > tol {
        let m = 0.5 * (lo + hi);
        if fails(m) {
            hi = m;
        } else {
            lo = m;
        }
    }
    Some(lo)
}
