//! Inverse dynamics, loads and utilisation against closed forms.

use cosim::dynamics::{
    CriticalSearch, FrictionReading, LateralSplit, ModelOptions, SlipRule, critical_speed_mps,
    geometry_table, predict, solve_sample,
};
use cosim::model::{DdmrParams, JointNames, load_robot};
use cosim::scenario::Scenario;
use cosim::trajectory::{TrajectorySpec, build_reference};

use crate::common::*;

fn params() -> DdmrParams {
    load_robot(&urdf(), &JointNames::default())
        .unwrap()
        .params()
}

const MU: f64 = 0.355;

#[test]
fn straight_line_acceleration_torques() {
    let p = params();
    let o = ModelOptions::default();
    for a in [0.1, 0.5, 1.5] {
        let d = solve_sample(&p, &o, MU, &sample(0.3, a, 0.0, 0.0));
        let r = p.wheel_radius_m;
        let expected = r * (p.mass_kg + 2.0 * p.wheel_axial_inertia_kgm2 / (r * r)) * a / 2.0;
        assert_close(d.tau_nm[0], expected, 1e-9, "tau1");
        assert_close(d.tau_nm[1], expected, 1e-9, "tau2");
    }
    // The paper's drag reading adds r mu N_i to each wheel.
    let drag = ModelOptions {
        friction_reading: FrictionReading::PaperDrag,
        ..ModelOptions::default()
    };
    let d0 = solve_sample(&p, &o, MU, &sample(0.3, 0.5, 0.0, 0.0));
    let d1 = solve_sample(&p, &drag, MU, &sample(0.3, 0.5, 0.0, 0.0));
    for i in 0..2 {
        assert_close(
            d1.tau_nm[i] - d0.tau_nm[i],
            p.wheel_radius_m * MU * d0.normal_n[i],
            1e-12,
            "drag term",
        );
    }
}

#[test]
fn spin_in_place_torques() {
    let p = params();
    for wd in [-2.0, 0.7, 3.0] {
        let d = solve_sample(&p, &ModelOptions::default(), MU, &sample(0.0, 0.0, 0.0, wd));
        let (r, l, iw) = (p.wheel_radius_m, p.half_track_m, p.wheel_axial_inertia_kgm2);
        let expected =
            r * (p.yaw_inertia_about_axle_kgm2 + 2.0 * l * l * iw / (r * r)) * wd / (2.0 * l);
        assert_close(d.tau_nm[1], expected, 1e-9, "tau2");
        assert_close(d.tau_nm[0], -expected, 1e-9, "tau1");
    }
}

#[test]
fn the_paper_com_on_axle_form_is_the_d_zero_case() {
    let mut p = params();
    p.com_m = [0.0, 0.0, p.com_m[2]];
    let (v, vd, w, wd) = (0.4, 0.2, 0.5, -0.3);
    let d = solve_sample(&p, &ModelOptions::default(), MU, &sample(v, vd, w, wd));
    let (m, r, l, iw, i) = (
        p.mass_kg,
        p.wheel_radius_m,
        p.half_track_m,
        p.wheel_axial_inertia_kgm2,
        p.yaw_inertia_about_axle_kgm2,
    );
    // (m + 2Iw/r²) V̇ = (τ1 + τ2)/r and (I + 2 l² Iw/r²) Ω̇ = (l/r)(τ2 − τ1).
    assert_close(
        (d.tau_nm[0] + d.tau_nm[1]) / r,
        (m + 2.0 * iw / (r * r)) * vd,
        1e-9,
        "V equation",
    );
    assert_close(
        l / r * (d.tau_nm[1] - d.tau_nm[0]),
        (i + 2.0 * l * l * iw / (r * r)) * wd,
        1e-9,
        "Omega equation",
    );
}

#[test]
fn steady_circle_lateral_demand_and_slip_speed() {
    let mut p = params();
    p.com_m = [0.0, 0.0, p.com_m[2]];
    p.product_xz_yz_kgm2 = [0.0, 0.0];
    let radius = 1.5;
    let v = 0.8;
    let lp = ModelOptions {
        lateral_split: LateralSplit::LoadProportional,
        ..ModelOptions::default()
    };
    let d = solve_sample(&p, &lp, MU, &sample(v, 0.0, v / radius, 0.0));
    let demand = p.mass_kg * v * v / radius;
    assert_close(
        d.lateral_n[0] + d.lateral_n[1],
        demand,
        1e-9,
        "lateral demand",
    );
    assert_close(
        d.lateral_n[0] / d.lateral_n[1],
        d.normal_n[0] / d.normal_n[1],
        1e-12,
        "split by load",
    );
    // Equal utilisation: eta = V^2 / (R mu g) on both wheels; slip at V* = sqrt(mu g R).
    let eta = v * v / (radius * MU * p.gravity_mps2);
    assert_close(d.eta[0], eta, 1e-9, "eta1");
    assert_close(d.eta[1], eta, 1e-9, "eta2");
    // The critical-speed search on an interpolated circle at constant speed finds V*.
    let pts: Vec<[f64; 2]> = (0..=32)
        .map(|k| {
            let a = std::f64::consts::PI * k as f64 / 32.0;
            [radius * a.cos(), radius * a.sin()]
        })
        .collect();
    let spec = TrajectorySpec::parse(
        std::path::Path::new("inline.toml"),
        &format!("points_m = {pts:?}\nprofile = \"paper_constant\"\ncruise_speed_mps = 0.5"),
    )
    .unwrap();
    let reference = build_reference(&spec).unwrap();
    let table: Vec<[f64; 3]> = geometry_table(&reference, 0.002)
        .into_iter()
        .filter(|g| g[0] > 0.3 && g[0] < reference.path.as_ref().unwrap().length_m() - 0.3)
        .collect();
    let search = CriticalSearch {
        params: &p,
        options: &lp,
        law: MU.into(),
        table: &table,
        reference: &reference,
    };
    let found = critical_speed_mps(&search).unwrap();
    let closed = (MU * p.gravity_mps2 * radius).sqrt();
    assert!(
        (found - closed).abs() <= 1e-3 * closed + 1e-3,
        "critical speed {found} vs sqrt(mu g R) = {closed}"
    );
}

#[test]
fn loads_sum_to_weight_with_payload_and_mirror_paths_mirror_torques() {
    let s = Scenario::load(&root().join("scenarios/paper.toml"))
        .unwrap()
        .with_payload_kg(2.0)
        .unwrap();
    let p = s.params();
    assert_close(p.mass_kg, 12.4, 1e-12, "mass with payload");
    let reference = build_reference(&s.trajectory).unwrap();
    let pred = predict(
        &p,
        &s.model,
        s.mu,
        &reference.samples,
        SlipRule::AT_THE_LIMIT,
    );
    let weight = p.mass_kg * p.gravity_mps2;
    for d in &pred.samples {
        assert_close(
            d.normal_n.iter().sum(),
            weight,
            1e-9 * weight,
            "sum of normal loads",
        );
        assert!(d.eta.iter().all(|e| *e >= 0.0));
    }
    let mut mirrored = s.trajectory.clone();
    mirrored.points_m.iter_mut().for_each(|q| q[1] = -q[1]);
    let mref = build_reference(&mirrored).unwrap();
    let mpred = predict(&p, &s.model, s.mu, &mref.samples, SlipRule::AT_THE_LIMIT);
    for (a, b) in pred.samples.iter().zip(&mpred.samples) {
        assert_close(a.tau_nm[0], b.tau_nm[1], 1e-9, "mirror tau1 -> tau2");
        assert_close(a.tau_nm[1], b.tau_nm[0], 1e-9, "mirror tau2 -> tau1");
    }
}

#[test]
fn equal_lateral_split_halves_the_demand_and_loads_the_inner_wheel_harder() {
    let mut p = params();
    p.com_m = [0.0, 0.0, p.com_m[2]];
    p.product_xz_yz_kgm2 = [0.0, 0.0];
    let (radius, v) = (1.5, 0.8);
    let eq = ModelOptions {
        lateral_split: LateralSplit::Equal,
        ..ModelOptions::default()
    };
    let d = solve_sample(&p, &eq, MU, &sample(v, 0.0, v / radius, 0.0));
    let demand = p.mass_kg * v * v / radius;
    for i in 0..2 {
        assert_close(d.lateral_n[i], 0.5 * demand, 1e-9, "half the demand");
        // No longitudinal force on a steady circle with the CoM on the axle.
        let eta = 0.5 * demand / (MU * d.normal_n[i]);
        assert_close(d.eta[i], eta, 1e-9, "eta of an equal share");
    }
    // A left turn moves load to the right (outer) wheel, so the inner (left) wheel works harder.
    assert!(d.normal_n[1] > d.normal_n[0] && d.eta[0] > d.eta[1]);
}

/// The bundled robot with its CoM over the axle midpoint and no products of inertia: the wheels
/// carry the whole weight (N1 + N2 = m g, the caster none) and, at constant speed on a circle,
/// no longitudinal force.
fn centred() -> DdmrParams {
    let mut p = params();
    p.com_m = [0.0, 0.0, p.com_m[2]];
    p.product_xz_yz_kgm2 = [0.0, 0.0];
    p
}

/// Issue 34: one saturation rule. At constant speed on a circle the lateral demand m V²/R past
/// the pair's capacity μ m g is shared in proportion to the wheels' rooms, so both wheels are
/// over their limit by the same factor (V²/R) / (μ g) whatever the load transfer; just below
/// it, the lighter wheel holds at exactly η = 1 and the other carries the rest.
#[test]
fn past_the_pairs_capacity_both_wheels_are_over_by_the_same_factor() {
    let p = centred();
    let o = ModelOptions::default();
    let g = p.gravity_mps2;
    let v: f64 = 1.0;
    for over in [1.02, 1.2, 1.5] {
        let r = v * v / (over * MU * g);
        let d = solve_sample(&p, &o, MU, &sample(v, 0.0, v / r, 0.0));
        assert!((d.normal_n[0] - d.normal_n[1]).abs() > 1.0, "load transfer");
        for w in 0..2 {
            assert_close(d.eta[w], over, 1e-9, "η past the capacity");
        }
    }
    // Just inside the capacity: held at 1 on the lighter (inner) wheel.
    let r = v * v / (0.999 * MU * g);
    let d = solve_sample(&p, &o, MU, &sample(v, 0.0, v / r, 0.0));
    let light = if d.normal_n[0] < d.normal_n[1] { 0 } else { 1 };
    assert_eq!(d.eta[light], 1.0);
    assert!(d.eta[1 - light] < 1.0, "{:?}", d.eta);
}

/// Issue 34: the model calls slip where the slide its over-demand predicts passes the engine's
/// own threshold. On that circle at constant speed (no longitudinal force), the axle slides at
/// V²/R − μ g (the lateral excess over the mass), so a slip with a threshold floor f (no speed
/// fraction) begins f / (V²/R − μ g) after the demand first exceeds the capacity; a lateral
/// excess too short to build f is no slip, though η > 1.
#[test]
fn the_predicted_slip_begins_when_the_slide_passes_the_threshold() {
    let p = centred();
    let o = ModelOptions::default();
    let g = p.gravity_mps2;
    let (v, dt) = (1.0, 1e-3);
    let r = v * v / (1.2 * MU * g);
    let rate = v * v / r - MU * g;
    let floor = 0.01;
    let rule = SlipRule {
        speed_floor_mps: floor,
        fraction_of_speed: 0.0,
        min_duration_s: 0.0,
        wheel_speed_gain_nms_per_rad: None,
    };
    let on_circle = |n: usize| -> Vec<cosim::trajectory::Sample> {
        (0..n)
            .map(|k| {
                let mut x = sample(v, 0.0, v / r, 0.0);
                x.t_s = k as f64 * dt;
                x
            })
            .collect()
    };
    let pred = predict(&p, &o, MU, &on_circle(200), rule);
    let onset = pred.slip_intervals[0][0].start_s;
    let expected = floor / rate;
    assert!(
        (onset - expected).abs() <= dt + 1e-12,
        "onset {onset} s, closed form {expected} s"
    );
    assert_eq!(pred.friction_limit_at_s, Some(0.0));
    // Over the limit for less than the slide needs: no slip, the limit still reported.
    let short = (expected / dt) as usize - 2;
    let pred = predict(&p, &o, MU, &on_circle(short), rule);
    assert!(pred.slip_intervals.iter().all(Vec::is_empty));
    assert!(pred.max_eta > 1.0 && pred.max_slide_mps[0] < floor);
    // With no threshold the rule is the friction limit itself.
    let pred = predict(&p, &o, MU, &on_circle(10), SlipRule::AT_THE_LIMIT);
    assert_eq!(pred.slip_intervals[0][0].start_s, dt);
}

/// Issue 34: a wheel whose load falls towards zero before it lifts has an η of any size
/// (6349 was printed); past [`LIFTED_WHEEL_ETA`] it is written as lifted.
#[test]
fn a_wheel_about_to_lift_is_written_as_lifted() {
    let p = params();
    let o = ModelOptions::default();
    // Bisect the yaw rate at V = 1 m/s at which the inner wheel's load reaches zero.
    let load = |w: f64| solve_sample(&p, &o, MU, &sample(1.0, 0.0, w, 0.0)).normal_n[0];
    let (mut a, mut b) = (0.0, 100.0);
    assert!(load(b) < 0.0);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if load(m) > 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    let x = sample(1.0, 0.0, a, 0.0);
    let raw = solve_sample(&p, &o, MU, &x);
    assert!(raw.normal_n[0] > 0.0 && raw.eta[0] > 100.0, "{:?}", raw.eta);
    let pred = predict(&p, &o, MU, &[x], SlipRule::AT_THE_LIMIT);
    assert_eq!(pred.max_eta, cosim::dynamics::LIFTED_WHEEL_ETA);
}
