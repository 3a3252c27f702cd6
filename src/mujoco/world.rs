//! The MuJoCo world of one robot: actuation, stepping, read-back (in the units and signs of the
//! rapier side's `engine/readback.rs`), the consistency report and the health checks, behind
//! the [`Physics`] seam.

use mujoco_rs::prelude::*;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

use super::mjcf::{self, FLOOR, WHEELS};
use crate::engine::{
    Actuation, CasterMount, ChassisReading, Consistency, Drive, EngineSettings, EngineStep,
    Physics, ReadBack, StartState, WheelReading,
};
use crate::error::{Error, Result};
use crate::friction::FrictionLaw;
use crate::model::Robot;

/// The MuJoCo world of `robot` standing at `start`, behind the [`Physics`] seam that the run
/// loop drives (built through [`crate::backend`]).
pub(crate) fn world(
    robot: &Robot,
    law: impl Into<FrictionLaw>,
    settings: &EngineSettings,
    dt_s: f64,
    start: &StartState,
) -> Result<Box<dyn Physics>> {
    Ok(Box::new(World::new(
        robot,
        law.into(),
        settings,
        dt_s,
        start,
    )?))
}

/// A contact's force on the robot's geom, world frame, N, and its friction coefficient.
struct ContactForce {
    normal_n: f64,
    friction_n: Vector3<f64>,
    mu: f64,
}

/// One robot on a floor in MuJoCo.
pub(super) struct World {
    data: MjData<Box<MjModel>>,
    law: FrictionLaw,
    wheel_radius_m: f64,
    dt_s: f64,
    /// Geom ids: floor, wheels, casters.
    floor: usize,
    wheel_geoms: [usize; 2],
    caster_geoms: Vec<usize>,
    /// qvel address of each wheel hinge (qpos address is one more: the free joint has 7 qpos and
    /// 6 dofs).
    wheel_dof: [usize; 2],
    /// Velocity mode: the wheels carry velocity actuators.
    velocity_actuators: bool,
    /// MuJoCo's integrator ([`mjcf::integrator`]).
    integrator: &'static str,
    /// Each contact pair's time constant (wheels, then casters), s.
    timeconsts_s: Vec<f64>,
    caster_words: Vec<String>,
}

impl World {
    /// The robot standing at `start` on the floor (see [`mjcf::mjcf`]).
    pub(super) fn new(
        robot: &Robot,
        law: FrictionLaw,
        settings: &EngineSettings,
        dt_s: f64,
        start: &StartState,
    ) -> Result<World> {
        let compile = |timeconsts_s: Option<&[f64]>| {
            let xml = mjcf::mjcf(robot, law.coulomb_mu(), settings, dt_s, start, timeconsts_s);
            MjModel::from_xml_string(&xml).map_err(|e| Error::EngineHealth {
                message: format!("MuJoCo refused the robot's model: {e}"),
                time_s: 0.0,
            })
        };
        // The model at one time constant gives each pair's inverse mass; the model run gives
        // every support the same force stiffness (`mjcf::equal_stiffness_timeconsts_s`).
        let uniform = compile(None)?;
        let invweight_per_kg: Vec<f64> = WHEELS
            .map(String::from)
            .into_iter()
            .chain((0..robot.casters.len()).map(mjcf::caster_name))
            .map(|n| {
                let g = uniform
                    .name_to_id(MjtObjBase::mjOBJ_GEOM, &n)
                    .expect("the supports are in the model");
                uniform.body_invweight0()[uniform.geom_bodyid()[g] as usize][0]
            })
            .collect();
        let timeconsts_s = mjcf::equal_stiffness_timeconsts_s(dt_s, &invweight_per_kg);
        let model = Box::new(compile(Some(&timeconsts_s))?);
        let geom = |name: &str| model.name_to_id(MjtObjBase::mjOBJ_GEOM, name);
        let floor = geom(FLOOR).expect("the floor is in the model");
        let wheel_geoms = WHEELS.map(|n| geom(n).expect("the wheels are in the model"));
        let caster_geoms = (0..robot.casters.len())
            .map(|i| geom(&mjcf::caster_name(i)).expect("the casters are in the model"))
            .collect();
        let wheel_dof = WHEELS.map(|n| {
            let j = model
                .name_to_id(MjtObjBase::mjOBJ_JOINT, n)
                .expect("the wheel joints are in the model");
            model.jnt_dofadr()[j] as usize
        });
        let mount = settings.casters.for_casters(robot.casters.len());
        let mut data = MjData::new(model);
        data.forward();
        Ok(World {
            data,
            law,
            wheel_radius_m: robot.left.radius_m,
            dt_s,
            floor,
            wheel_geoms,
            caster_geoms,
            wheel_dof,
            velocity_actuators: settings.drive == crate::engine::DriveMode::Velocity,
            integrator: mjcf::integrator(settings.drive),
            timeconsts_s,
            caster_words: caster_words(robot, mount),
        })
    }

    /// The chassis's orientation (world from `P`).
    fn rotation(&self) -> UnitQuaternion<f64> {
        let q = &self.data.qpos()[3..7];
        UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]))
    }

    /// The chassis origin `P`, world, m.
    fn origin(&self) -> Vector3<f64> {
        let q = self.data.qpos();
        Vector3::new(q[0], q[1], q[2])
    }

    /// The chassis's linear velocity at `P` and angular velocity, world frame.
    fn chassis_twist(&self) -> (Vector3<f64>, Vector3<f64>) {
        let v = self.data.qvel();
        let lin = Vector3::new(v[0], v[1], v[2]);
        // MuJoCo's free joint carries the angular velocity in the body's frame.
        let ang = self.rotation() * Vector3::new(v[3], v[4], v[5]);
        (lin, ang)
    }

    /// The axle direction (the chassis's +y), world.
    fn axle(&self) -> Vector3<f64> {
        self.rotation() * Vector3::y()
    }

    /// Wheel `i`'s centre (world, m) from the chassis pose (its body sits at the wheel centre).
    fn wheel_center(&self, i: usize) -> Vector3<f64> {
        let pos = &self.data.model().body_pos()[self.wheel_body(i)];
        self.origin() + self.rotation() * Vector3::new(pos[0], pos[1], pos[2])
    }

    fn wheel_body(&self, i: usize) -> usize {
        self.data.model().geom_bodyid()[self.wheel_geoms[i]] as usize
    }

    /// The contact of the floor with the geom `geom` in the last step (its force averaged over
    /// the step: MuJoCo's contact forces are the ones that moved the state through the step):
    /// the force on the robot's geom, world frame.
    fn contact(&self, geom: usize) -> ContactForce {
        let mut out = ContactForce {
            normal_n: 0.0,
            friction_n: Vector3::zeros(),
            mu: f64::NAN,
        };
        for (k, c) in self.data.contact().iter().enumerate() {
            let g = [c.geom[0] as usize, c.geom[1] as usize];
            let sign = if g == [self.floor, geom] {
                // The force in the contact frame is the one geom1 exerts on geom2.
                1.0
            } else if g == [geom, self.floor] {
                -1.0
            } else {
                continue;
            };
            let f = self.data.contact_force(k);
            let frame = &c.frame;
            let n = Vector3::new(frame[0], frame[1], frame[2]);
            let t1 = Vector3::new(frame[3], frame[4], frame[5]);
            let t2 = Vector3::new(frame[6], frame[7], frame[8]);
            let world = (n * f[0] + t1 * f[1] + t2 * f[2]) * sign;
            // The floor's normal is +z: the normal force is the force's z, the friction the rest.
            out.normal_n += world.z;
            out.friction_n += Vector3::new(world.x, world.y, 0.0);
            out.mu = if c.dim > 1 { c.friction[0] } else { 0.0 };
        }
        out
    }

    fn caster_loads(&self) -> Vec<f64> {
        self.caster_geoms
            .iter()
            .map(|g| self.contact(*g).normal_n)
            .collect()
    }

    /// Wheel torques (left, right) about the axle, N m, on the hinge dofs (MuJoCo's generalized
    /// force on a hinge acts on the wheel and reacts on the chassis).
    fn apply_torques(&mut self, tau_nm: [f64; 2]) {
        let dofs = self.wheel_dof;
        let q = self.data.qfrc_applied_mut();
        for (d, t) in dofs.into_iter().zip(tau_nm) {
            q[d] = t;
        }
    }
}

impl Drive for World {
    fn fit_ground(&mut self, _half_extent_m: f64) {
        // The floor is an infinite plane.
    }

    fn settle(&mut self, settle_s: f64) {
        self.apply_torques([0.0; 2]);
        let n = (settle_s.max(self.dt_s) / self.dt_s).round() as usize;
        for _ in 0..n {
            self.step();
        }
    }

    fn set_twist(&mut self, v_mps: f64, omega_radps: f64) {
        let rot = self.rotation();
        let heading = rot * Vector3::x();
        let p = self.origin();
        let ang = Vector3::new(0.0, 0.0, omega_radps);
        let spins = [0, 1].map(|i| {
            let c = self.wheel_center(i);
            (heading * v_mps + ang.cross(&(c - p))).dot(&heading) / self.wheel_radius_m
        });
        let ang_local = rot.inverse() * ang;
        let dofs = self.wheel_dof;
        let q = self.data.qvel_mut();
        let lin = heading * v_mps;
        q[..3].copy_from_slice(lin.as_slice());
        q[3..6].copy_from_slice(ang_local.as_slice());
        for (d, s) in dofs.into_iter().zip(spins) {
            q[d] = s;
        }
    }

    fn actuate(&mut self, actuation: &Actuation) {
        match *actuation {
            Actuation::Torque { tau_nm, .. } => self.apply_torques(tau_nm),
            Actuation::MotorSpeed { speed_radps, .. } => {
                // The gain (the damping) is the actuators' kv, set from the same settings.
                self.apply_torques([0.0; 2]);
                if self.velocity_actuators {
                    self.data.ctrl_mut()[..2].copy_from_slice(&speed_radps);
                }
            }
        }
    }

    fn step(&mut self) {
        self.data.step();
        // The step leaves the kinematics (xpos, xipos, ...) at the state it started from; bring
        // them to the new state (the contacts and their forces stay the step's).
        self.data.kinematics();
    }
}

impl ReadBack for World {
    fn consistency(&self) -> Consistency {
        let m = self.data.model();
        let rot = self.rotation();
        let p = self.origin();
        let r_inv = rot.inverse();
        let mut mass = 0.0;
        let mut moment = Vector3::zeros();
        let mut yaw = 0.0;
        // Body 0 is the world; every other body is the robot's.
        for b in 1..m.ffi().nbody as usize {
            let mb = m.body_mass()[b];
            let xi = self.data.xipos()[b];
            let com = r_inv * (Vector3::new(xi[0], xi[1], xi[2]) - p);
            let xm = self.data.ximat()[b];
            let r_world = Matrix3::new(
                xm[0], xm[1], xm[2], xm[3], xm[4], xm[5], xm[6], xm[7], xm[8],
            );
            let r_local = r_inv.to_rotation_matrix().matrix() * r_world;
            let d = m.body_inertia()[b];
            let i_com = r_local
                * Matrix3::from_diagonal(&Vector3::new(d[0], d[1], d[2]))
                * r_local.transpose();
            yaw += i_com[(2, 2)] + mb * (com.x * com.x + com.y * com.y);
            mass += mb;
            moment += com * mb;
        }
        let com = moment / mass;
        let [l, r] = self.wheel_geoms.map(|g| self.contact(g));
        let caster_loads = self.caster_loads();
        let mu_c = self
            .caster_geoms
            .iter()
            .map(|g| self.contact(*g).mu)
            .fold(f64::NAN, f64::max);
        Consistency {
            mass_kg: mass,
            com_m: [com.x, com.y, com.z],
            yaw_inertia_about_axle_kgm2: yaw,
            wheel_radius_m: m.geom_size()[self.wheel_geoms[0]][0],
            static_normal_n: [l.normal_n, r.normal_n, caster_loads.iter().sum()],
            caster_static_normal_n: caster_loads,
            contact_mu: [l.mu, r.mu],
            caster_contact_mu: mu_c,
            axle_height_m: p.z,
            substitutions: [
                format!(
                    "engine: MuJoCo {} (elliptic cones, impratio {}, solref (normal time constant {} s for the wheels and the casters: one force stiffness for every support; friction {} s; damping ratio {}), solimp {:?}, {}, Newton)",
                    mujoco_version(),
                    mjcf::IMPRATIO,
                    self.timeconsts_s
                        .iter()
                        .map(|t| format!("{t:.5}"))
                        .collect::<Vec<_>>()
                        .join(" / "),
                    mjcf::timeconst_s(self.dt_s),
                    mjcf::CONTACT_DAMPRATIO,
                    mjcf::CONTACT_SOLIMP,
                    self.integrator
                ),
                format!(
                    "wheel collision: a sphere of radius {:.4} m (one contact point, condim 3: sliding friction, no torsional or rolling friction) instead of the URDF's cylinder",
                    self.wheel_radius_m
                ),
                "chassis: no collision geometry (only the wheels and the casters touch the floor)".into(),
            ]
            .into_iter()
            .chain(self.caster_words.iter().cloned())
            .collect(),
        }
    }

    fn wheel_speeds(&self) -> [f64; 2] {
        let v = self.data.qvel();
        self.wheel_dof.map(|d| v[d])
    }

    fn wheel_spins(&self) -> [f64; 2] {
        let (_, ang) = self.chassis_twist();
        let about_axle = ang.dot(&self.axle());
        self.wheel_speeds().map(|w| w + about_axle)
    }

    fn health(&self, t_s: f64, max_speed_mps: f64) -> Result<()> {
        let finite = self.data.qpos().iter().all(|v| v.is_finite())
            && self.data.qvel().iter().all(|v| v.is_finite());
        if !finite {
            return Err(Error::EngineHealth {
                message: "a body's pose or velocity became NaN or infinite".into(),
                time_s: t_s,
            });
        }
        let (lin, ang) = self.chassis_twist();
        let p = self.origin();
        for i in 0..2 {
            let v = (lin + ang.cross(&(self.wheel_center(i) - p))).norm();
            let speed = lin.norm().max(v);
            if speed > max_speed_mps {
                return Err(Error::EngineHealth {
                    message: format!(
                        "a body moves at {speed:.2} m/s, above engine.max_speed_mps = {max_speed_mps}"
                    ),
                    time_s: t_s,
                });
            }
        }
        Ok(())
    }

    fn read(&self, t_s: f64, theta_prev_rad: f64) -> EngineStep {
        let rot = self.rotation();
        let (yaw, pitch, roll) = {
            let (r, p, y) = rot.euler_angles();
            (y, p, r)
        };
        let theta = crate::series::unwrap_near(theta_prev_rad, yaw);
        let heading = Vector3::new(yaw.cos(), yaw.sin(), 0.0);
        let lateral = Vector3::new(-yaw.sin(), yaw.cos(), 0.0);
        let p = self.origin();
        let (vp, ang) = self.chassis_twist();
        let axle = self.axle();
        let wheel_speed = self.wheel_speeds();
        let wheels = [0, 1].map(|i| {
            let c = self.contact(self.wheel_geoms[i]);
            let center = self.wheel_center(i);
            let v_center = vp + ang.cross(&(center - p));
            let w_wheel = ang + axle * wheel_speed[i];
            let vc = v_center + w_wheel.cross(&(-Vector3::z() * self.wheel_radius_m));
            WheelReading {
                normal_n: c.normal_n,
                friction_n: [c.friction_n.dot(&heading), c.friction_n.dot(&lateral)],
                contact_velocity_mps: [vc.dot(&heading), vc.dot(&lateral)],
                center_forward_mps: v_center.dot(&heading),
                wheel_speed_radps: wheel_speed[i],
            }
        });
        let chassis = ChassisReading {
            t_s,
            position_m: [p.x, p.y],
            axle_height_m: p.z,
            theta_rad: theta,
            roll_pitch_rad: [roll, pitch],
            v_mps: vp.dot(&heading),
            v_lateral_mps: vp.dot(&lateral),
            omega_radps: ang.z,
        };
        EngineStep::from_readings(
            chassis,
            wheels,
            self.caster_loads().iter().sum(),
            &self.law,
            self.wheel_radius_m,
        )
    }

    fn wheel_radius_m(&self) -> f64 {
        self.wheel_radius_m
    }
}

/// The MuJoCo library's version, as it reports it.
fn mujoco_version() -> String {
    // SAFETY: mj_versionString returns a pointer to a static NUL-terminated string.
    unsafe { std::ffi::CStr::from_ptr(mujoco_rs::mujoco_c::mj_versionString()) }
        .to_string_lossy()
        .into_owned()
}

/// One substitution statement per caster, for the consistency report.
fn caster_words(robot: &Robot, mount: CasterMount) -> Vec<String> {
    let parts = robot.caster_stand_ins();
    robot
        .casters
        .iter()
        .zip(parts)
        .map(|(c, part)| {
            let p = c.contact_m();
            let carried = if mount == CasterMount::Body {
                format!(
                    "on a body of {:.4} kg taken out of the chassis and welded to it (engine.casters = \"body\"; in MuJoCo a welded body is part of the chassis's rigid body)",
                    part.mass_kg
                )
            } else {
                "a geom of the chassis body (engine.casters = \"compound\")".to_string()
            };
            format!(
                "caster '{}' ({}): a frictionless sphere (condim 1) of radius {:.4} m touching the floor at its lowest point ({:.4}, {:.4}) m, {carried}",
                c.joint, c.geometry, c.radius_m, p.x, p.y
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{JointNames, load_robot};

    fn robot() -> Robot {
        let urdf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/ddmr.urdf");
        load_robot(&urdf, &JointNames::default())
            .unwrap()
            .with_isotropic_wheels()
    }

    #[test]
    fn mujoco_velocity_actuators_apply_kv_times_the_speed_error_at_the_steps_end_contacts_included()
    {
        // The stated law torque = kv (target − speed), backward Euler: the torque of the step is
        // kv times the error left at its end, and the contacts answer that torque (the
        // `discrete` integrator, `mjcf::integrator`). From rest toward 1 rad/s on the ground:
        // MuJoCo reports kv × the error at the step's start (its `actuator_force`), while the
        // torque the wheel's balance shows (Iw dω/dt + r F_x, as the run loop reads it) is kv ×
        // the error at the end. Under `implicitfast` the contacts answered the start-of-step
        // torque instead: on `straight_velocity` 0.51 N m at the first step, 4 times the ramp's.
        let settings = EngineSettings {
            drive: crate::engine::DriveMode::Velocity,
            ..EngineSettings::default()
        };
        let law = FrictionLaw::Coulomb { mu: 0.355 };
        let robot = robot();
        let iw = robot.left.part.inertia_kgm2[(1, 1)];
        let dt = 0.001;
        let mut w = World::new(&robot, law, &settings, dt, &StartState::default()).unwrap();
        w.settle(0.2);
        let kv = settings.motor_damping_nms_per_rad;
        for k in 0..5 {
            let before = w.wheel_speeds();
            let spins_before = w.wheel_spins();
            w.actuate(&Actuation::MotorSpeed {
                speed_radps: [1.0, 1.0],
                damping_nms_per_rad: kv,
                max_torque_nm: [f64::INFINITY; 2],
            });
            w.step();
            let reported = w.data.actuator_force();
            let step = w.read(0.0, 0.0);
            let (after, spins) = (w.wheel_speeds(), w.wheel_spins());
            for i in 0..2 {
                let at_start = kv * (1.0 - before[i]);
                assert!(
                    (reported[i] - at_start).abs() <= 1e-6 * kv,
                    "step {k}: reported {} N m, kv × the error at the start {at_start} N m",
                    reported[i]
                );
                let balance = iw * (spins[i] - spins_before[i]) / dt
                    + w.wheel_radius_m * step.friction_longitudinal_n[i];
                let at_end = kv * (1.0 - after[i]);
                assert!(
                    (balance - at_end).abs() <= 1e-3 * at_end.abs().max(0.01),
                    "step {k}: the wheel's balance {balance} N m, kv × the error at the end {at_end} N m"
                );
                assert!(after[i] <= 1.0 + 1e-9, "overshoot at step {k}");
            }
        }
    }
}
