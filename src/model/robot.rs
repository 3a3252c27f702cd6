//! The robot's plain-data description and the parameters both sides of cosim derive from it.

use std::path::PathBuf;

use nalgebra::{Isometry3, Matrix3, Vector3};

use super::mass::RigidPart;

/// Standard gravity used throughout, m/s² (the paper's g).
pub const GRAVITY_MPS2: f64 = 9.81;

/// Names of the joints that identify the driven wheels and the caster in a URDF.
#[derive(Debug, Clone, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct JointNames {
    /// Continuous joint of the left wheel (paper's wheel 1).
    pub left_wheel: String,
    /// Continuous joint of the right wheel (paper's wheel 2).
    pub right_wheel: String,
    /// Fixed joint of the ball caster.
    pub caster: String,
}

impl Default for JointNames {
    fn default() -> Self {
        JointNames {
            left_wheel: "left_wheel_joint".into(),
            right_wheel: "right_wheel_joint".into(),
            caster: "caster_joint".into(),
        }
    }
}

/// Which rigid body of the robot a link belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Body {
    /// The platform and everything fixed to it (caster, payload).
    Chassis,
    /// The left driven wheel.
    LeftWheel,
    /// The right driven wheel.
    RightWheel,
}

/// A drawable primitive from the URDF's `<visual>` elements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// An axis-aligned box, half extents in m.
    Box {
        /// Half extents, m.
        half_extents_m: Vector3<f64>,
    },
    /// A cylinder along its local z axis.
    Cylinder {
        /// Radius, m.
        radius_m: f64,
        /// Length, m.
        length_m: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius, m.
        radius_m: f64,
    },
}

/// One visual primitive, posed in the frame of its body.
#[derive(Debug, Clone, PartialEq)]
pub struct VisualShape {
    /// The URDF link it came from.
    pub link: String,
    /// The body that carries it.
    pub body: Body,
    /// Pose of the shape in its body's frame (the chassis frame is `P`; a wheel's frame is
    /// centred on the wheel, axes parallel to `P` at rest).
    pub body_from_shape: Isometry3<f64>,
    /// The primitive.
    pub shape: Shape,
    /// Colour, RGBA in 0..1.
    pub rgba: [f32; 4],
}

/// A driven wheel.
#[derive(Debug, Clone, PartialEq)]
pub struct Wheel {
    /// Its continuous joint.
    pub joint: String,
    /// Its link.
    pub link: String,
    /// Wheel centre in `P`, m.
    pub center_m: Vector3<f64>,
    /// Rolling radius from the collision geometry, m.
    pub radius_m: f64,
    /// Mass properties of the wheel (and anything fixed to it).
    pub part: RigidPart,
    /// +1 when a positive joint angle rolls the robot forward (axis +y), -1 when the URDF's
    /// axis is -y.
    pub axis_sign: f64,
}

impl Wheel {
    /// Moment of inertia about the axle (`Iw`), kg m².
    pub fn axial_inertia_kgm2(&self) -> f64 {
        self.part.inertia_kgm2[(1, 1)]
    }
    /// Moment of inertia about a diameter (`Im`, the vertical one), kg m².
    pub fn diametral_inertia_kgm2(&self) -> f64 {
        self.part.inertia_kgm2[(2, 2)]
    }
}

/// The ball caster: frictionless, carries only a normal force.
#[derive(Debug, Clone, PartialEq)]
pub struct Caster {
    /// Its fixed joint.
    pub joint: String,
    /// Its link.
    pub link: String,
    /// Ball centre in `P`, m.
    pub center_m: Vector3<f64>,
    /// Ball radius, m.
    pub radius_m: f64,
}

impl Caster {
    /// Ground contact point in `P`, m.
    pub fn contact_m(&self) -> Vector3<f64> {
        self.center_m - Vector3::z() * self.radius_m
    }
}

/// The robot, as parsed from a URDF: three rigid bodies and their geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// The URDF's robot name.
    pub name: String,
    /// The URDF file.
    pub source: PathBuf,
    /// The chassis body: every link not below a wheel joint, caster included.
    pub chassis: RigidPart,
    /// Wheel 1.
    pub left: Wheel,
    /// Wheel 2.
    pub right: Wheel,
    /// The caster.
    pub caster: Caster,
    /// Drawable geometry.
    pub visuals: Vec<VisualShape>,
    /// Changes made to the URDF's numbers so that both sides model the same robot, in words.
    pub substitutions: Vec<String>,
}

/// The lumped parameters of the reduced DDMR model, derived from a [`Robot`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DdmrParams {
    /// Total mass (platform, wheels, payload), kg.
    pub mass_kg: f64,
    /// Whole-robot CoM in `P`, m (z relative to the axle).
    pub com_m: [f64; 3],
    /// CoM height above the ground, m.
    pub com_height_m: f64,
    /// Wheel radius r, m.
    pub wheel_radius_m: f64,
    /// Half track l, m.
    pub half_track_m: f64,
    /// Mass of one wheel, kg (mean of the two).
    pub wheel_mass_kg: f64,
    /// Wheel inertia about its axle Iw, kg m² (mean of the two).
    pub wheel_axial_inertia_kgm2: f64,
    /// Wheel inertia about a diameter Im, kg m² (mean of the two).
    pub wheel_diametral_inertia_kgm2: f64,
    /// Yaw inertia of the whole rigid robot about the vertical through the axle midpoint, kg m².
    pub yaw_inertia_about_axle_kgm2: f64,
    /// Yaw inertia about the vertical through the CoM, kg m².
    pub yaw_inertia_about_com_kgm2: f64,
    /// Products of inertia Ixz, Iyz of the whole robot about its CoM, kg m² (they couple yaw
    /// acceleration into roll and pitch moments, hence into normal loads).
    pub product_xz_yz_kgm2: [f64; 2],
    /// Caster contact point (x, y) in `P`, m.
    pub caster_contact_m: [f64; 2],
    /// Gravity, m/s².
    pub gravity_mps2: f64,
}

impl Robot {
    /// All three bodies as one rigid part.
    pub fn whole(&self) -> RigidPart {
        RigidPart::combine([&self.chassis, &self.left.part, &self.right.part])
    }

    /// The same robot with a payload rigidly attached to the chassis, as a point mass.
    pub fn with_payload(&self, mass_kg: f64, position_m: Vector3<f64>) -> Robot {
        let mut out = self.clone();
        if mass_kg > 0.0 {
            out.chassis =
                RigidPart::combine([&self.chassis, &RigidPart::point(mass_kg, position_m)]);
        }
        out
    }

    /// The same robot with each wheel's diametral inertia set equal to its axial one
    /// (`Im := Iw`), which the engine needs for a correct friction direction under combined slip.
    pub fn with_isotropic_wheels(&self) -> Robot {
        let mut out = self.clone();
        for w in [&mut out.left, &mut out.right] {
            let iw = w.axial_inertia_kgm2();
            let im = w.diametral_inertia_kgm2();
            w.part.inertia_kgm2 = Matrix3::from_diagonal_element(iw);
            out.substitutions.push(format!(
                "{}: isotropic wheel inertia Im := Iw = {iw:.4e} kg m^2 (URDF Im = {im:.4e})",
                w.link
            ));
        }
        out
    }

    /// The lumped model parameters.
    pub fn params(&self) -> DdmrParams {
        let whole = self.whole();
        let r = 0.5 * (self.left.radius_m + self.right.radius_m);
        let l = 0.5 * (self.left.center_m - self.right.center_m).norm();
        let about_p = whole.inertia_about(&Vector3::zeros());
        let c = self.caster.contact_m();
        DdmrParams {
            mass_kg: whole.mass_kg,
            com_m: [whole.com_m.x, whole.com_m.y, whole.com_m.z],
            com_height_m: whole.com_m.z + r,
            wheel_radius_m: r,
            half_track_m: l,
            wheel_mass_kg: 0.5 * (self.left.part.mass_kg + self.right.part.mass_kg),
            wheel_axial_inertia_kgm2: 0.5
                * (self.left.axial_inertia_kgm2() + self.right.axial_inertia_kgm2()),
            wheel_diametral_inertia_kgm2: 0.5
                * (self.left.diametral_inertia_kgm2() + self.right.diametral_inertia_kgm2()),
            yaw_inertia_about_axle_kgm2: about_p[(2, 2)],
            yaw_inertia_about_com_kgm2: whole.inertia_kgm2[(2, 2)],
            product_xz_yz_kgm2: [whole.inertia_kgm2[(0, 2)], whole.inertia_kgm2[(1, 2)]],
            caster_contact_m: [c.x, c.y],
            gravity_mps2: GRAVITY_MPS2,
        }
    }

    /// Checks that the whole-robot CoM lies strictly inside the support triangle (both wheel
    /// contacts and the caster contact), so that all three static loads are positive.
    pub fn check_support(&self) -> Result<(), String> {
        let p = self.params();
        let l = p.half_track_m;
        let tri = [
            [0.0, l],
            [p.caster_contact_m[0], p.caster_contact_m[1]],
            [0.0, -l],
        ];
        let q = [p.com_m[0], p.com_m[1]];
        let cross = |a: [f64; 2], b: [f64; 2]| {
            (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])
        };
        let s = [
            cross(tri[0], tri[1]),
            cross(tri[1], tri[2]),
            cross(tri[2], tri[0]),
        ];
        let inside = s.iter().all(|v| *v > 0.0) || s.iter().all(|v| *v < 0.0);
        if inside {
            Ok(())
        } else {
            Err(format!(
                "the CoM ({:.4}, {:.4}) m is outside the support triangle of the wheels (0, +-{l:.4}) and the caster ({:.4}, {:.4}) m",
                q[0], q[1], p.caster_contact_m[0], p.caster_contact_m[1]
            ))
        }
    }
}
