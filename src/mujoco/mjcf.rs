//! The MJCF text of one robot on a floor, from the same [`Robot`] and [`EngineSettings`] the
//! rapier side builds from (see the module doc of [`super`] for the contact settings).

use std::fmt::Write as _;

use nalgebra::{Matrix3, Vector3};

use crate::engine::{CasterMount, DriveMode, EngineSettings, StartState};
use crate::model::{GRAVITY_MPS2, RigidPart, Robot};

/// Contact time constant at least, s (MuJoCo's `solref[0]`; at least 2 dt).
pub(super) const CONTACT_TIMECONST_S: f64 = 0.005;
/// Contact damping ratio (MuJoCo's `solref[1]`): critical.
pub(super) const CONTACT_DAMPRATIO: f64 = 1.0;
/// MuJoCo's `solimp`: impedance 0.95 → 0.99 over 1 mm, midpoint 0.5, power 2.
pub(super) const CONTACT_SOLIMP: [f64; 5] = [0.95, 0.99, 0.001, 0.5, 2.0];
/// MuJoCo's `impratio`: friction this much harder than the normal (elliptic cones).
pub(super) const IMPRATIO: f64 = 10.0;

/// MuJoCo's integrator for the drive mode `drive`. Velocity mode: `discrete`, whose constraint
/// solve works in the metric M + h D, so the contacts answer the velocity actuators' damping as
/// the wheels do: the backward-Euler law kv (target − speed at the step's end). `implicitfast`
/// integrates the damping implicitly only after its constraint solve, which sees the explicit
/// kv (target − speed at the step's start): at kv = 50 N m s/rad on `straight_velocity` that is
/// 0.51 N m on each wheel at the first step, 4 times the torque the ramp needs, and the wheels
/// slip from the start and hop. The torque modes have no velocity-dependent applied force, so
/// there `implicitfast` is semi-implicit Euler, MuJoCo's default path.
pub(super) fn integrator(drive: DriveMode) -> &'static str {
    match drive {
        DriveMode::Velocity => "discrete",
        DriveMode::OpenLoop | DriveMode::FeedforwardPi => "implicitfast",
    }
}

/// Names of the model's geoms and joints (the world looks them up by name).
pub(super) const FLOOR: &str = "floor";
pub(super) const CHASSIS: &str = "chassis";
pub(super) const WHEELS: [&str; 2] = ["wheel_left", "wheel_right"];

/// The name of caster `i`'s geom (and body, when it has one).
pub(super) fn caster_name(i: usize) -> String {
    format!("caster{i}")
}

/// The contact time constant at the step `dt_s`, s.
pub(super) fn timeconst_s(dt_s: f64) -> f64 {
    CONTACT_TIMECONST_S.max(2.0 * dt_s)
}

/// Each contact pair's time constant (the wheels', then each caster's), s, for pairs whose
/// robot bodies have the mean inverse masses `invweight_per_kg` (MuJoCo's `body_invweight0`,
/// translational; the floor's is 0), so that every support has the same force stiffness, as the
/// model's load split assumes. MuJoCo's soft contact in equilibrium carries
/// f = k imp² / ((1 − imp) A) × penetration, with k = 1 / (dmax² tc²) (critical damping) and A
/// the pair's `invweight0`, not the body's mass: at one `tc` a support of larger A is the softer
/// (on `gallery_front_rear_casters` the wheels' 0.454, the front caster's 0.487 and the rear
/// caster's 0.608 per kg left the rear caster 8 % of the weight short). So k ∝ A:
/// tc = tc0 √(A_max / A), the most mobile pair at `timeconst_s(dt_s)` (at least 2 dt). These
/// are the normal's; the wheels' friction rows all keep `timeconst_s(dt_s)` (`solreffriction`).
pub(super) fn equal_stiffness_timeconsts_s(dt_s: f64, invweight_per_kg: &[f64]) -> Vec<f64> {
    let most = invweight_per_kg.iter().copied().fold(0.0, f64::max);
    invweight_per_kg
        .iter()
        .map(|&a| timeconst_s(dt_s) * (most / a).sqrt())
        .collect()
}

/// The robot standing at `start` (at rest; its wheels' lowest points on z = 0), wheels gripping
/// the floor with Coulomb `mu`, stepped at `dt_s`, in the drive mode of `settings` (velocity
/// mode: a velocity actuator of gain `motor_damping_nms_per_rad` on each wheel hinge), each
/// contact pair (the wheels', then each caster's) with its time constant in `timeconsts_s`
/// (default: `timeconst_s(dt_s)`, see [`equal_stiffness_timeconsts_s`]).
pub(super) fn mjcf(
    robot: &Robot,
    mu: f64,
    settings: &EngineSettings,
    dt_s: f64,
    start: &StartState,
    timeconsts_s: Option<&[f64]>,
) -> String {
    let mount = settings.casters.for_casters(robot.casters.len());
    let parts = match mount {
        CasterMount::Body => robot.caster_stand_ins(),
        CasterMount::Compound | CasterMount::Auto => Vec::new(),
    };
    let chassis = robot.chassis.without(&parts);
    let z = robot.left.radius_m - robot.left.center_m.z;
    let half = 0.5 * start.theta_rad;
    // The friction rows keep one time constant: two wheels on one rigid axle cannot creep
    // sideways at two speeds, so friction rows damped at two rates squeeze the axle between
    // them (a 0.4 % difference put 0.14 N RMS of antisymmetric lateral force on `circle_arc`).
    let friction_solref = format!("{} {CONTACT_DAMPRATIO}", timeconst_s(dt_s));
    let solref = |pair: usize| {
        let tc = timeconsts_s.map_or(timeconst_s(dt_s), |t| t[pair]);
        format!("{tc} {CONTACT_DAMPRATIO}")
    };
    let solimp = CONTACT_SOLIMP.map(|v| v.to_string()).join(" ");
    let mut x = String::new();
    let w = &mut x;
    // Writing into a String cannot fail.
    let _ = writeln!(w, r#"<mujoco model="cosim">"#);
    let _ = writeln!(
        w,
        r#"  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>"#
    );
    let _ = writeln!(
        w,
        r#"  <option timestep="{dt_s}" gravity="0 0 {}" integrator="{}" cone="elliptic" impratio="{IMPRATIO}" solver="Newton" iterations="100" tolerance="1e-8"/>"#,
        -GRAVITY_MPS2,
        integrator(settings.drive)
    );
    let _ = writeln!(w, "  <worldbody>");
    let _ = writeln!(
        w,
        r#"    <geom name="{FLOOR}" type="plane" size="0 0 1" contype="0" conaffinity="0"/>"#
    );
    let _ = writeln!(
        w,
        r#"    <body name="{CHASSIS}" pos="{} {} {z}" quat="{} 0 0 {}">"#,
        start.x_m,
        start.y_m,
        half.cos(),
        half.sin()
    );
    let _ = writeln!(w, r#"      <freejoint name="{CHASSIS}"/>"#);
    let _ = writeln!(w, "      {}", inertial(&chassis.com_m, &chassis));
    for (i, c) in robot.casters.iter().enumerate() {
        let name = caster_name(i);
        let geom = format!(
            r#"<geom name="{name}" type="sphere" size="{}" contype="0" conaffinity="0"/>"#,
            c.radius_m
        );
        match parts.get(i) {
            Some(part) => {
                let _ = writeln!(w, r#"      <body name="{name}" pos="{}">"#, v3(&c.center_m));
                let _ = writeln!(w, "        {}", inertial(&Vector3::zeros(), part));
                let _ = writeln!(w, "        {geom}");
                let _ = writeln!(w, "      </body>");
            }
            None => {
                let geom = geom.replace("/>", &format!(r#" pos="{}"/>"#, v3(&c.center_m)));
                let _ = writeln!(w, "      {geom}");
            }
        }
    }
    for (wheel, name) in [&robot.left, &robot.right].into_iter().zip(WHEELS) {
        let _ = writeln!(
            w,
            r#"      <body name="{name}" pos="{}">"#,
            v3(&wheel.center_m)
        );
        let _ = writeln!(
            w,
            r#"        <joint name="{name}" type="hinge" axis="0 1 0" damping="0" armature="0" frictionloss="0"/>"#
        );
        let _ = writeln!(
            w,
            "        {}",
            inertial(&(wheel.part.com_m - wheel.center_m), &wheel.part)
        );
        let _ = writeln!(
            w,
            r#"        <geom name="{name}" type="sphere" size="{}" contype="0" conaffinity="0"/>"#,
            wheel.radius_m
        );
        let _ = writeln!(w, "      </body>");
    }
    let _ = writeln!(w, "    </body>");
    let _ = writeln!(w, "  </worldbody>");
    let _ = writeln!(w, "  <contact>");
    for (pair, name) in WHEELS.into_iter().enumerate() {
        let _ = writeln!(
            w,
            r#"    <pair geom1="{FLOOR}" geom2="{name}" condim="3" friction="{mu} {mu} 0.005 0.0001 0.0001" solref="{}" solreffriction="{}" solimp="{solimp}"/>"#,
            solref(pair),
            friction_solref
        );
    }
    for i in 0..robot.casters.len() {
        let _ = writeln!(
            w,
            r#"    <pair geom1="{FLOOR}" geom2="{}" condim="1" friction="0 0 0 0 0" solref="{}" solimp="{solimp}"/>"#,
            caster_name(i),
            solref(2 + i)
        );
    }
    let _ = writeln!(w, "  </contact>");
    if settings.drive == DriveMode::Velocity {
        let _ = writeln!(w, "  <actuator>");
        for name in WHEELS {
            let _ = writeln!(
                w,
                r#"    <velocity name="{name}" joint="{name}" kv="{}"/>"#,
                settings.motor_damping_nms_per_rad
            );
        }
        let _ = writeln!(w, "  </actuator>");
    }
    let _ = writeln!(w, "</mujoco>");
    x
}

/// `x y z`, each number in Rust's shortest round-trip form (MuJoCo reads it back exactly).
fn v3(v: &Vector3<f64>) -> String {
    format!("{} {} {}", v.x, v.y, v.z)
}

/// An `<inertial>` of `part` (its inertia about its CoM, axes of `P`) with the CoM at `pos` in
/// the body's frame (aligned with `P`).
fn inertial(pos: &Vector3<f64>, part: &RigidPart) -> String {
    let i: &Matrix3<f64> = &part.inertia_kgm2;
    format!(
        r#"<inertial pos="{}" mass="{}" fullinertia="{} {} {} {} {} {}"/>"#,
        v3(pos),
        part.mass_kg,
        i[(0, 0)],
        i[(1, 1)],
        i[(2, 2)],
        i[(0, 1)],
        i[(0, 2)],
        i[(1, 2)]
    )
}
