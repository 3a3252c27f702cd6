//! Building worlds: the physics every cosim world shares (gravity, step, solver, Coulomb
//! friction, contact softness, the ground, how a collider's μ combines with the ground's), and
//! the robot's world on top of it.

use nalgebra::{Matrix3, Vector3};
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::prelude::*;

use super::convert::{mat, vec};
use super::physics::Drive;
use super::settings::{
    CasterMount, DRIFT_TURN_PER_STEP_RAD, DriveMode, EngineSettings, FrictionFormulation,
    JointFormulation, SplitRule,
};
use super::types::StartState;
use crate::friction::FrictionLaw;
use crate::model::{GRAVITY_MPS2, RigidPart, Robot};

/// Half extent of the ground in x and y, m (grown to fit a longer path).
pub(super) const GROUND_HALF_EXTENT_M: f64 = 1.0e3;

/// How long the first build of a robot settles to measure its wheels' sinkage, s (the 200 Hz
/// contact settles within about 30 ms).
const SINKAGE_SETTLE_S: f64 = 0.3;

/// Half thickness of the ground slab, m (its top face is z = 0).
pub(super) const GROUND_HALF_THICKNESS_M: f64 = 0.5;

/// An empty world with the physics of every cosim world: gravity along −z, the step `dt_s`,
/// `settings.solver_iterations` substeps of `settings.pgs_iterations` and
/// `settings.stabilization_iterations` passes, the friction model and CCD of `settings`, and
/// contact constraints at `settings.contact_frequency_hz`.
pub(super) fn physics_world(settings: &EngineSettings, dt_s: f64) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -GRAVITY_MPS2);
    let ip = &mut world.integration_parameters;
    ip.dt = dt_s;
    ip.num_solver_iterations = settings.solver_iterations;
    ip.num_internal_pgs_iterations = settings.pgs_iterations;
    ip.num_internal_stabilization_iterations = settings.stabilization_iterations;
    ip.friction_model = match settings.friction_model {
        FrictionFormulation::Coulomb => FrictionModel::Coulomb,
        FrictionFormulation::Simplified => FrictionModel::Simplified,
    };
    ip.max_ccd_substeps = usize::from(settings.ccd);
    ip.static_contact_softness.natural_frequency = settings.contact_frequency_hz;
    // Body–body contacts (none on this robot: only wheels and casters touch, and only the
    // ground) at half the frequency, rapier's own ratio of the two defaults.
    ip.contact_softness.natural_frequency = 0.5 * settings.contact_frequency_hz;
    world
}

/// A collider that grips the ground with friction coefficient `mu` (the ground has the same
/// `mu`, and the pair's coefficient is their average, so the contact's is `mu`).
pub(super) fn gripping(collider: ColliderBuilder, mu: f64) -> ColliderBuilder {
    collider
        .friction(mu)
        .friction_combine_rule(CoefficientCombineRule::Average)
}

/// The ground: a slab covering ±`half_extent_m` in x and y, its top face at z = 0, with friction
/// coefficient `mu`.
pub(super) fn ground(half_extent_m: f64, mu: f64) -> ColliderBuilder {
    gripping(
        ColliderBuilder::cuboid(half_extent_m, half_extent_m, GROUND_HALF_THICKNESS_M)
            .translation(Vector::new(0.0, 0.0, -GROUND_HALF_THICKNESS_M)),
        mu,
    )
}

/// How much larger than its URDF radius each support's ball is built, m.
struct Growth {
    wheels_m: [f64; 2],
    casters_m: Vec<f64>,
}

/// The handles of the robot's bodies, joints and colliders, and of the ground.
pub(super) struct Handles {
    pub(super) chassis: RigidBodyHandle,
    pub(super) wheels: [RigidBodyHandle; 2],
    pub(super) joints: [JointHandle; 2],
    pub(super) wheel_colliders: [ColliderHandle; 2],
    pub(super) casters: Vec<RigidBodyHandle>,
    pub(super) caster_colliders: Vec<ColliderHandle>,
    pub(super) ground: ColliderHandle,
}

/// A wheel's joint, in the formulation of `engine.joints`.
#[derive(Debug, Clone, Copy)]
pub(super) enum JointHandle {
    Impulse(ImpulseJointHandle),
    Multibody(MultibodyJointHandle),
}

/// Joins `body` to `parent` with `joint` in the formulation `kind`; a multibody joint's default
/// angular damping (0.1 N m s on every free angular DOF of the articulation) is zeroed.
fn insert_joint(
    world: &mut PhysicsWorld,
    kind: JointFormulation,
    parent: RigidBodyHandle,
    body: RigidBodyHandle,
    joint: impl Into<GenericJoint>,
) -> JointHandle {
    match kind {
        JointFormulation::Impulse => {
            JointHandle::Impulse(world.insert_impulse_joint(parent, body, joint))
        }
        JointFormulation::Multibody => {
            let h = world
                .insert_multibody_joint(parent, body, joint)
                .expect("a tree of joints (the chassis is the root of every one)");
            if let Some((mb, _)) = world.multibody_joints.get_mut(h) {
                mb.damping_mut().fill(0.0);
            }
            JointHandle::Multibody(h)
        }
    }
}

/// The rapier world of one robot on flat ground, and what the read-back needs to know of it.
pub(super) struct Sim {
    pub(super) world: PhysicsWorld,
    pub(super) handles: Handles,
    /// One substitution statement per caster.
    pub(super) caster_words: Vec<String>,
    /// The wheel–ground friction law; rapier's contacts carry its Coulomb coefficient.
    pub(super) law: FrictionLaw,
    pub(super) wheel_radius_m: f64,
    pub(super) dt_s: f64,
    pub(super) relaxation_length_m: f64,
    /// [`resolved_wheel_spin_radps`](super::settings::resolved_wheel_spin_radps) of the world's
    /// step and contacts, rad/s.
    pub(super) resolved_spin_radps: f64,
    /// When a step is split into rapier steps (`engine.spin_turn_per_step_rad`).
    pub(super) split_rule: SplitRule,
    /// The last step's contact forces when it was split (see [`Sim::step`]): for each wheel
    /// collider, then each caster collider, (normal force, friction force on the wheel or caster,
    /// contact μ) averaged over the split steps. `None` after a step taken whole.
    pub(super) split_contacts: Option<Vec<(f64, Vector, f64)>>,
    /// rapier steps taken so far (the split steps counted one by one).
    pub(super) rapier_steps: u64,
    /// Each wheel's settled sinkage into the ground on a first build of the robot, m.
    pub(super) sinkage_m: [f64; 2],
    /// How many rapier steps the last step took.
    pub(super) split: usize,
    /// The solver substeps of a whole step (`engine.solver_iterations`).
    pub(super) solver_iterations: usize,
}

fn yaw_rotation(theta: f64) -> Rotation {
    Rotation::from_rotation_z(theta)
}

/// A dynamic body at `pose` carrying the mass properties given (centre of mass `com` in the
/// body's frame), never put to sleep.
fn dynamic_body(
    pose: Pose,
    com: &Vector3<f64>,
    mass: f64,
    inertia: &Matrix3<f64>,
) -> RigidBodyBuilder {
    RigidBodyBuilder::dynamic()
        .pose(pose)
        .additional_mass_properties(MassProperties::with_inertia_matrix(
            vec(com),
            mass,
            mat(inertia),
        ))
        .can_sleep(false)
        .allow_fast_rotation(true)
}

impl Sim {
    /// The robot standing at `start` (at rest) on the ground, wheels and ground gripping with
    /// the Coulomb coefficient of `law`.
    ///
    /// With `engine.settled_rolling_radius` (the default) each wheel's ball is grown by half the
    /// sinkage δ it settles to under its static load (measured on a first build of the same
    /// robot): rapier's friction acts between the ball's surface point and the ground's, δ apart,
    /// so a ball of radius r rolls on r − δ/2 and its contact point creeps δ / 2r of the distance
    /// rolled (0.10 % on the bundled robot, 1 m behind after 1 km). The grown ball rolls on the
    /// URDF's r. Each caster's ball is grown by half its own sinkage too: the settled sinkages of
    /// a rigid chassis's supports lie on a plane, so growing every support by half of its own
    /// shifts that plane and leaves the split of four supports (the equal-stiffness rule) as it
    /// was.
    pub(super) fn new(
        robot: &Robot,
        law: FrictionLaw,
        settings: &EngineSettings,
        dt_s: f64,
        start: &StartState,
    ) -> Sim {
        let none = Growth {
            wheels_m: [0.0; 2],
            casters_m: vec![0.0; robot.casters.len()],
        };
        let mut probe = Sim::build(robot, law, settings, dt_s, &StartState::default(), &none);
        probe.settle(SINKAGE_SETTLE_S);
        let sinkage_m = probe.wheel_sinkage_m().map(|d| d.max(0.0));
        let growth = if settings.settled_rolling_radius {
            Growth {
                wheels_m: sinkage_m.map(|d| 0.5 * d),
                casters_m: probe
                    .handles
                    .caster_colliders
                    .iter()
                    .map(|c| 0.5 * probe.sinkage_of_m(*c).max(0.0))
                    .collect(),
            }
        } else {
            none
        };
        let rule = match settings.spin_turn_per_step_rad {
            Some(rad) => SplitRule {
                resolve_rad: rad,
                drift: None,
            },
            None => {
                let each = [0, 1].map(|i| {
                    let r = [&robot.left, &robot.right][i].radius_m;
                    super::settings::default_turn_per_step_rad(sinkage_m[i], r)
                });
                SplitRule {
                    resolve_rad: each[0].min(each[1]),
                    drift: Some((DRIFT_TURN_PER_STEP_RAD, settings.solver_iterations)),
                }
            }
        };
        let turn_rad = rule.resolve_rad;
        let mut sim = Sim::build(robot, law, settings, dt_s, start, &growth);
        sim.split_rule = rule;
        sim.resolved_spin_radps = super::settings::resolved_wheel_spin_radps(dt_s, turn_rad);
        sim.sinkage_m = sinkage_m;
        sim
    }

    /// The colliders that touch the ground: each wheel's, then each caster's (the order of
    /// [`Sim::split_contacts`]).
    pub(super) fn support_colliders(&self) -> impl Iterator<Item = ColliderHandle> + '_ {
        self.handles
            .wheel_colliders
            .iter()
            .chain(&self.handles.caster_colliders)
            .copied()
    }

    /// How far each wheel's centre is below its ball's radius, m (the contact's sinkage).
    pub(super) fn wheel_sinkage_m(&self) -> [f64; 2] {
        self.handles.wheel_colliders.map(|c| self.sinkage_of_m(c))
    }

    /// How far the ball collider `c`'s centre is below its radius, m.
    fn sinkage_of_m(&self, c: ColliderHandle) -> f64 {
        let collider = &self.world.colliders[c];
        let radius = collider.shape().as_ball().map_or(f64::NAN, |b| b.radius);
        radius - collider.position().translation.z
    }

    /// [`Sim::new`] with each support's ball grown by `growth`.
    fn build(
        robot: &Robot,
        law: FrictionLaw,
        settings: &EngineSettings,
        dt_s: f64,
        start: &StartState,
        growth: &Growth,
    ) -> Sim {
        let mu = law.coulomb_mu();
        let mut world = physics_world(settings, dt_s);
        let r = robot.left.radius_m;
        let rot = yaw_rotation(start.theta_rad);
        let robot_origin_m = Vector::new(start.x_m, start.y_m, r - robot.left.center_m.z);
        let world_from_robot = Pose::from_parts(robot_origin_m, rot);
        let mount = settings.casters.for_casters(robot.casters.len());
        let parts = match mount {
            CasterMount::Body => robot.caster_stand_ins(),
            CasterMount::Compound | CasterMount::Auto => Vec::new(),
        };
        let c = robot.chassis.without(&parts);
        let chassis = world.insert_body(dynamic_body(
            world_from_robot,
            &c.com_m,
            c.mass_kg,
            &c.inertia_kgm2,
        ));
        let (casters, caster_colliders) = insert_casters(
            &mut world,
            robot,
            settings,
            mount,
            chassis,
            world_from_robot,
            &growth.casters_m,
        );
        let (wheels, joints, wheel_colliders) = insert_wheels(
            &mut world,
            robot,
            mu,
            settings,
            chassis,
            world_from_robot,
            growth.wheels_m,
        );
        let ground = world.insert_collider(ground(GROUND_HALF_EXTENT_M, mu), None);
        Sim {
            world,
            caster_words: caster_words(robot, &robot.caster_stand_ins(), mount),
            handles: Handles {
                chassis,
                wheels,
                joints,
                wheel_colliders,
                casters,
                caster_colliders,
                ground,
            },
            law,
            wheel_radius_m: r,
            dt_s,
            relaxation_length_m: settings.friction_relaxation_length_m,
            resolved_spin_radps: f64::INFINITY,
            split_rule: SplitRule {
                resolve_rad: super::settings::RESOLVED_SPIN_PER_STEP_RAD,
                drift: None,
            },
            sinkage_m: [0.0; 2],
            split: 1,
            solver_iterations: settings.solver_iterations,
            split_contacts: None,
            rapier_steps: 0,
        }
    }
}

/// Each caster as a frictionless ball at its place in the robot frame `world_from_robot`: with
/// `mount` `body` on its own body (the stand-in part, its mass taken out of the chassis) fixed
/// to the chassis in the formulation of `engine.joints`, with `compound` a collider of the
/// chassis itself. Returns the caster bodies (none when compound) and the colliders.
fn insert_casters(
    world: &mut PhysicsWorld,
    robot: &Robot,
    settings: &EngineSettings,
    mount: CasterMount,
    chassis: RigidBodyHandle,
    world_from_robot: Pose,
    growth_m: &[f64],
) -> (Vec<RigidBodyHandle>, Vec<ColliderHandle>) {
    let mut casters = Vec::new();
    let mut caster_colliders = Vec::new();
    let ball = |radius_m: f64| {
        ColliderBuilder::ball(radius_m)
            .density(0.0)
            .friction(0.0)
            .friction_combine_rule(CoefficientCombineRule::Min)
    };
    for ((caster, part), grow) in robot
        .casters
        .iter()
        .zip(robot.caster_stand_ins())
        .zip(growth_m.iter().chain(std::iter::repeat(&0.0)))
    {
        let radius_m = caster.radius_m + grow;
        if mount != CasterMount::Body {
            let collider = ball(radius_m).translation(vec(&caster.center_m));
            caster_colliders.push(world.insert_collider(collider, Some(chassis)));
            continue;
        }
        let pose = placed(world_from_robot, &caster.center_m);
        let body = world.insert_body(dynamic_body(
            pose,
            &Vector3::zeros(),
            part.mass_kg,
            &part.inertia_kgm2,
        ));
        caster_colliders.push(world.insert_collider(ball(radius_m), Some(body)));
        let joint = FixedJointBuilder::new()
            .local_anchor1(vec(&caster.center_m))
            .local_anchor2(Vector::ZERO)
            .contacts_enabled(false);
        insert_joint(world, settings.joints, chassis, body, joint);
        casters.push(body);
    }
    (casters, caster_colliders)
}

/// The two wheels as balls of their radius gripping the ground with `mu`, on revolute joints
/// about the chassis's y axis (with velocity motors in velocity mode), at their places in the
/// robot frame `world_from_robot`; returns (left, right) bodies, joints and colliders.
fn insert_wheels(
    world: &mut PhysicsWorld,
    robot: &Robot,
    mu: f64,
    settings: &EngineSettings,
    chassis: RigidBodyHandle,
    world_from_robot: Pose,
    growth_m: [f64; 2],
) -> ([RigidBodyHandle; 2], [JointHandle; 2], [ColliderHandle; 2]) {
    let inserted = [(&robot.left, growth_m[0]), (&robot.right, growth_m[1])].map(|(w, grow)| {
        let local_com = w.part.com_m - w.center_m;
        let body = world.insert_body(dynamic_body(
            placed(world_from_robot, &w.center_m),
            &local_com,
            w.part.mass_kg,
            &w.part.inertia_kgm2,
        ));
        let collider = world.insert_collider(
            gripping(ColliderBuilder::ball(w.radius_m + grow).density(0.0), mu),
            Some(body),
        );
        let mut joint = RevoluteJointBuilder::new(Vector::Y)
            .local_anchor1(vec(&w.center_m))
            .local_anchor2(Vector::ZERO)
            .contacts_enabled(false);
        if settings.drive == DriveMode::Velocity {
            joint = joint
                .motor_model(MotorModel::ForceBased)
                .motor_velocity(0.0, settings.motor_damping_nms_per_rad);
        }
        let joint = insert_joint(world, settings.joints, chassis, body, joint);
        (body, joint, collider)
    });
    (
        inserted.map(|(body, _, _)| body),
        inserted.map(|(_, joint, _)| joint),
        inserted.map(|(_, _, collider)| collider),
    )
}

/// The pose of a body centred at `center_m` in the robot frame `world_from_robot`, aligned with it.
fn placed(world_from_robot: Pose, center_m: &Vector3<f64>) -> Pose {
    Pose::from_parts(
        world_from_robot.transform_point(vec(center_m)),
        world_from_robot.rotation,
    )
}

/// One substitution statement per caster, for the consistency report.
fn caster_words(robot: &Robot, parts: &[RigidPart], mount: CasterMount) -> Vec<String> {
    if mount != CasterMount::Body {
        return robot
            .casters
            .iter()
            .map(|c| {
                let p = c.contact_m();
                format!(
                    "caster '{}' ({}): a frictionless ball of radius {:.4} m touching the ground at its lowest point ({:.4}, {:.4}) m, a collider of the chassis body (engine.casters = \"compound\"; a free caster carries no lateral force)",
                    c.joint, c.geometry, c.radius_m, p.x, p.y
                )
            })
            .collect();
    }
    let scale = robot.caster_stand_in_scale();
    let share = if scale >= 1.0 {
        "a wheel's mass, so that every support has the same contact stiffness".to_string()
    } else {
        format!(
            "{scale:.3} of a wheel's mass: its contact is {scale:.3} times as stiff as a wheel's"
        )
    };
    robot
        .casters
        .iter()
        .zip(parts)
        .map(|(c, part)| {
            let p = c.contact_m();
            format!(
                "caster '{}' ({}): a frictionless ball of radius {:.4} m touching the ground at its lowest point ({:.4}, {:.4}) m, on its own body of {:.4} kg taken out of the chassis and fixed to it ({}; a free caster carries no lateral force)",
                c.joint, c.geometry, c.radius_m, p.x, p.y, part.mass_kg, share
            )
        })
        .collect()
}
