//! The parts a robot is described with: the joint names that pick its wheels and casters, the
//! three bodies, their collision and visual shapes, a wheel and a caster.

use std::path::PathBuf;

use nalgebra::{Isometry3, Vector3};

use super::mass::RigidPart;

/// Names of the joints that identify the driven wheels and the casters in a URDF. Anything left
/// unnamed is detected: the wheels are the two continuous joints that mirror each other across
/// the robot's x–z plane with a cylinder or sphere collision; the casters are the other links
/// whose collision geometry touches the wheels' ground plane at rest.
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct JointNames {
    /// Continuous joint of the left wheel (paper's wheel 1); `None`: detect.
    pub left_wheel: Option<String>,
    /// Continuous joint of the right wheel (paper's wheel 2); `None`: detect.
    pub right_wheel: Option<String>,
    /// Joints of the casters (fixed, or a swivel); empty: detect.
    pub casters: Vec<String>,
}

impl JointNames {
    /// Everything named: the two wheel joints and the caster joints.
    pub fn named(left: &str, right: &str, casters: &[&str]) -> Self {
        JointNames {
            left_wheel: Some(left.into()),
            right_wheel: Some(right.into()),
            casters: casters.iter().map(|c| c.to_string()).collect(),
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

/// A drawable shape from the URDF's `<visual>` elements.
#[derive(Debug, Clone, PartialEq)]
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
    /// A capsule along its local z axis (`length_m` between the centres of its end spheres).
    Capsule {
        /// Radius, m.
        radius_m: f64,
        /// Length of the cylindrical part, m.
        length_m: f64,
    },
    /// Triangles read from a mesh file the recording cannot draw as a file (COLLADA `.dae`),
    /// drawn as a triangle mesh.
    Triangles(std::sync::Arc<TriMesh>),
    /// A mesh file that resolved (STL, OBJ, glTF or GLB), drawn as it is.
    Mesh {
        /// The resolved file.
        path: PathBuf,
        /// Scale along the mesh's axes.
        scale: [f64; 3],
    },
}

/// A triangle mesh read from a file, in the file's frame, its unit (COLLADA `<unit>`) and up axis
/// applied.
#[derive(Debug, Clone, PartialEq)]
pub struct TriMesh {
    /// The file it came from.
    pub path: PathBuf,
    /// Vertices, m (before `scale_xyz`).
    pub vertices: Vec<[f32; 3]>,
    /// Triangles, indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
    /// The URDF's scale along the mesh's axes.
    pub scale_xyz: [f64; 3],
}

impl TriMesh {
    /// The URDF's scale as a vector.
    pub fn scale(&self) -> Vector3<f64> {
        Vector3::from(self.scale_xyz)
    }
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
    /// Its width along the axle, m, where its collision is a cylinder (its length).
    pub width_m: Option<f64>,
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
    /// When the collision is a mesh: the cylinder taken from it, in words (a substitution).
    pub mesh_cylinder: Option<String>,
    /// The joint's `<limit effort>`, N m (`None`: not given, or 0, urdf-rs's value for a
    /// missing limit).
    pub effort_limit_nm: Option<f64>,
    /// The joint's `<limit velocity>`, rad/s (`None`: not given, or 0).
    pub velocity_limit_radps: Option<f64>,
    /// Its motor at the wheel: from the URDF's `<limit effort velocity>`, or the scenario's
    /// `[drive]` (`None`: unbounded).
    pub motor: Option<super::Motor>,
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

/// A caster: frictionless, it carries only a normal force. Whatever its collision shape, it
/// touches the ground at the geometry's lowest point at rest; the engine puts a frictionless ball
/// of `radius_m` there (for a sphere, the sphere itself).
#[derive(Debug, Clone, PartialEq)]
pub struct Caster {
    /// Its joint (fixed, or the swivel).
    pub joint: String,
    /// Its link (the child of `joint`).
    pub link: String,
    /// The collision geometry, in words (`box 0.030 x 0.009 x 0.020 m`).
    pub geometry: String,
    /// Centre of the ball that stands in for it, in `P`, m (its lowest point is the contact).
    pub center_m: Vector3<f64>,
    /// Radius of that ball, m.
    pub radius_m: f64,
    /// Movable joints of the caster (swivel, caster wheel) that both sides hold fixed.
    pub folded_joints: Vec<String>,
    /// How far the geometry's lowest point was above (+) or below (-) the wheels' ground plane;
    /// the ball is placed on the plane, m.
    pub ground_offset_m: f64,
}

impl Caster {
    /// Ground contact point in `P`, m.
    pub fn contact_m(&self) -> Vector3<f64> {
        self.center_m - Vector3::z() * self.radius_m
    }
}
