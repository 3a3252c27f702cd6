//! The robot's plain-data description and the parameters both sides of cosim derive from it.

use std::path::PathBuf;

use nalgebra::{Isometry3, Matrix3, Vector3};

use super::mass::RigidPart;
use super::support::{CasterContacts, SupportSplit};

/// Standard gravity used throughout, m/s² (the paper's g).
pub const GRAVITY_MPS2: f64 = 9.81;

/// The driven wheels' names in outputs, in the paper's order (wheel 1 = left, wheel 2 = right).
pub const WHEEL_NAMES: [&str; 2] = ["left", "right"];

/// The smallest share of the weight a support may carry at rest: nearer the edge of the support
/// polygon, the engine's contact sinkage pitches the robot past it.
pub const MIN_SUPPORT_LOAD_FRACTION: f64 = 0.02;

/// The smallest share of a wheel's mass a caster's engine stand-in may get: its contact is then a
/// hundredth as stiff as a wheel's (rapier's soft contacts are stiff in proportion to the mass
/// behind them), sinking a hundred times as far under the same load.
pub const MIN_STAND_IN_SCALE: f64 = 0.01;

/// The share of its mass the chassis keeps at least when it gives up the caster stand-ins.
pub const STAND_IN_KEEP_MASS: f64 = 0.25;
/// The share of its smallest principal second moment the chassis keeps at least when it gives up
/// the caster stand-ins.
pub const STAND_IN_KEEP_MOMENT: f64 = 0.1;

/// The smallest principal second moment ∫ u² dm of a part with inertia tensor `inertia` about its
/// CoM (the second-moment tensor is ½ tr(I) 1 − I), kg m², and its axis.
fn smallest_second_moment(inertia: &Matrix3<f64>) -> (f64, Vector3<f64>) {
    let second = Matrix3::identity() * (0.5 * inertia.trace()) - inertia;
    let eig = second.symmetric_eigen();
    let k = eig.eigenvalues.imin();
    (eig.eigenvalues[k], eig.eigenvectors.column(k).into_owned())
}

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
    /// The casters (one to four).
    pub casters: Vec<Caster>,
    /// Drawable geometry.
    pub visuals: Vec<VisualShape>,
    /// What was detected rather than named, in words (for `cosim inspect`).
    pub detected: Vec<String>,
    /// Every continuous joint the wheel detection considered and why it took or left it, in
    /// words (for `cosim inspect`; empty when both wheels are named).
    pub considered: Vec<String>,
    /// Problems that did not stop the load (unresolved meshes), in words.
    pub warnings: Vec<String>,
    /// Every mesh file the URDF names that resolved (visual and collision): inputs of a run.
    pub mesh_files: Vec<PathBuf>,
    /// Changes made to the URDF's numbers so that both sides model the same robot, in words.
    pub substitutions: Vec<String>,
    /// How plausible the URDF's mass numbers are against its geometry.
    pub plausibility: super::plausibility::Plausibility,
    /// The links folded into the chassis that have mass, with their masses (kg), in the file's
    /// order: what a message about the chassis's mass folds.
    pub chassis_masses_kg: Vec<(String, f64)>,
    /// The URDF text xacro expanded `source` into, when `source` needed xacro (written into a
    /// run's output folder as `robot.urdf`, so the run can be repeated without xacro).
    pub expanded_urdf: Option<String>,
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
    /// Caster contact points (x, y) in `P`, m (one to four).
    pub caster_contacts_m: CasterContacts,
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
            out.chassis_masses_kg.push(("payload".to_string(), mass_kg));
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

    /// The body that carries each caster's ball in the engine: a point at the ball centre with
    /// [`Robot::caster_stand_in_scale`] times the mass and axial inertia of a wheel (the inertia
    /// at most a ring's, m r²), all taken out of the chassis (so the whole robot is unchanged).
    /// rapier's soft contacts are stiff in proportion to the mass behind the contact (the
    /// constraint's projected mass: the body's mass, as the contact lies under its CoM), so at
    /// scale 1 every support has the same stiffness and the engine follows the equal-stiffness
    /// load rule ([`super::split_loads`]) when more than three supports make the loads
    /// indeterminate.
    pub fn caster_stand_ins(&self) -> Vec<RigidPart> {
        self.stand_ins_at(self.caster_stand_in_scale())
    }

    /// The stand-ins at `scale` of a wheel's mass and (capped) axial inertia.
    fn stand_ins_at(&self, scale: f64) -> Vec<RigidPart> {
        let (l, r) = (&self.left, &self.right);
        let mass_kg = 0.5 * (l.part.mass_kg + r.part.mass_kg);
        let iw = 0.5 * (l.axial_inertia_kgm2() + r.axial_inertia_kgm2());
        let ring = mass_kg * l.radius_m * l.radius_m;
        self.casters
            .iter()
            .map(|c| RigidPart {
                mass_kg: scale * mass_kg,
                com_m: c.center_m,
                inertia_kgm2: Matrix3::from_diagonal_element(scale * iw.min(ring)),
            })
            .collect()
    }

    /// Whether the chassis keeps at least [`STAND_IN_KEEP_MASS`] of its mass and
    /// [`STAND_IN_KEEP_MOMENT`] of its smallest principal second moment when the stand-ins at
    /// `scale` are taken out of it.
    fn chassis_keeps_enough(&self, scale: f64) -> bool {
        let rest = self.chassis.without(&self.stand_ins_at(scale));
        let min_moment = |p: &RigidPart| smallest_second_moment(&p.inertia_kgm2).0;
        rest.mass_kg >= STAND_IN_KEEP_MASS * self.chassis.mass_kg
            && rest.inertia_kgm2.iter().all(|v| v.is_finite())
            && min_moment(&rest) >= STAND_IN_KEEP_MOMENT * min_moment(&self.chassis)
    }

    /// The share of a wheel's mass each caster's stand-in body gets: 1 (every support equally
    /// stiff) when the chassis keeps at least a quarter of its mass and a tenth of its smallest
    /// principal second moment ∫ u² dm after giving them up, else the largest share that keeps both
    /// (bisection, 60 halvings). The rule cannot make the chassis invalid: what remains is the
    /// chassis less point-like parts, its second-moment tensor is a Schur complement affine in
    /// the share, hence concave, so the shares that keep the bound form one interval from 0.
    pub fn caster_stand_in_scale(&self) -> f64 {
        if self.casters.is_empty() || self.chassis_keeps_enough(1.0) {
            return 1.0;
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.chassis_keeps_enough(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    /// Checks that the caster stand-ins ([`Robot::caster_stand_ins`]) get at least
    /// [`MIN_STAND_IN_SCALE`] of a wheel's mass; otherwise returns the field of the chassis link
    /// `heaviest_link` whose numbers decide it (`inertial.mass` when the chassis is too light
    /// for the share, else `inertial.inertia`) and the message saying what to change.
    pub fn check_caster_stand_ins(&self, heaviest_link: &str) -> Result<(), (String, String)> {
        let scale = self.caster_stand_in_scale();
        let wheel_kg = 0.5 * (self.left.part.mass_kg + self.right.part.mass_kg);
        let n = self.casters.len() as f64;
        if scale >= MIN_STAND_IN_SCALE {
            return Ok(());
        }
        let head = format!(
            "the engine carries each caster on a body of its own, taken out of the chassis, of a share of a wheel's mass that keeps the chassis at least a quarter of its mass and a tenth of its smallest second moment; this {} can give only {scale:.4} of a wheel's {wheel_kg:.4} kg per caster, below the {MIN_STAND_IN_SCALE} that keeps a caster's contact stiff enough (rapier's soft contacts are stiff in proportion to the mass behind them)",
            self.chassis_words()
        );
        let by_mass = (1.0 - STAND_IN_KEEP_MASS) * self.chassis.mass_kg / (n * wheel_kg);
        if by_mass < MIN_STAND_IN_SCALE {
            return Err((
                format!("link '{heaviest_link}'.inertial.mass"),
                format!(
                    "{head}: the chassis is too light for its {n} caster(s); it needs at least {:.4} kg",
                    n * MIN_STAND_IN_SCALE * wheel_kg / (1.0 - STAND_IN_KEEP_MASS)
                ),
            ));
        }
        let (moment, axis) = smallest_second_moment(&self.chassis.inertia_kgm2);
        Err((
            format!("link '{heaviest_link}'.inertial.inertia"),
            format!(
                "{head}: its inertia is nearly flat for its mass (smallest second moment {moment:.3e} kg m^2 about its CoM, along ({:.2}, {:.2}, {:.2})); give the link the inertia of its geometry (a solid box a x b x c of mass m: ixx = m (b^2 + c^2) / 12, iyy = m (a^2 + c^2) / 12, izz = m (a^2 + b^2) / 12)",
                axis.x, axis.y, axis.z
            ),
        ))
    }

    /// Each caster contact's stiffness relative to a wheel's, as the engine builds them: the
    /// stand-ins' share of a wheel's mass where the split depends on stiffness
    /// ([`Robot::split_depends_on_stiffness`]), else 1 (the share then moves no load).
    pub fn caster_stiffness_ratio(&self) -> f64 {
        if self.split_depends_on_stiffness() {
            self.caster_stand_in_scale()
        } else {
            1.0
        }
    }

    /// Whether the static split between the supports depends on their contact stiffness: more
    /// than one caster, unless two mirror each other across the x–z plane (within 1 mm) under a
    /// CoM on it (within 1 mm), which symmetry and the three equilibrium equations fix.
    pub fn split_depends_on_stiffness(&self) -> bool {
        const TOL_M: f64 = 1e-3;
        match self.casters.as_slice() {
            [] | [_] => false,
            [a, b] => {
                let (pa, pb) = (a.contact_m(), b.contact_m());
                let com_y = self.whole().com_m.y;
                !((pa.x - pb.x).abs() <= TOL_M
                    && (pa.y + pb.y).abs() <= TOL_M
                    && com_y.abs() <= TOL_M)
            }
            _ => true,
        }
    }

    /// The substitution made for the caster stand-ins when they get less than a wheel's mass.
    pub fn stand_in_substitution(&self) -> Option<String> {
        let scale = self.caster_stand_in_scale();
        (scale < 1.0).then(|| {
            let m = 0.5 * (self.left.part.mass_kg + self.right.part.mass_kg);
            let loads = if self.split_depends_on_stiffness() {
                format!(
                    "the split between these {} supports depends on their stiffness, so both sides split the load by these stiffnesses (the equal-stiffness rule with each caster's contact {scale:.3} times as stiff: loads = stiffness x a deflection linear in the position); a chassis of at least {:.4} kg would give every caster a wheel's mass and equal stiffness",
                    self.casters.len() + 2,
                    self.chassis_mass_for_full_stand_ins()
                )
            } else {
                "which leaves the loads as they are: the supports are determinate (one caster, or two mirrored across the x-z plane under a CoM on it)".to_string()
            };
            format!(
                "caster stand-ins: {:.4} kg each, {scale:.3} of a wheel's {m:.4} kg (the most the {} gives up keeping a quarter of its mass and a tenth of its smallest second moment); their contacts are {scale:.3} times as stiff as the wheels' (rapier's soft contacts are stiff in proportion to the mass behind them), {loads}",
                scale * m,
                self.chassis_words()
            )
        })
    }

    /// The chassis's mass that would give every caster stand-in a wheel's mass by the mass
    /// bound alone (a quarter of the chassis kept), kg.
    fn chassis_mass_for_full_stand_ins(&self) -> f64 {
        let wheel_kg = 0.5 * (self.left.part.mass_kg + self.right.part.mass_kg);
        self.casters.len() as f64 * wheel_kg / (1.0 - STAND_IN_KEEP_MASS)
    }

    /// The chassis in words with the masses it folds: `0.5000 kg chassis (base_link 0.3000 kg,
    /// caster_front 0.1000 kg, caster_rear 0.1000 kg)`.
    pub fn chassis_words(&self) -> String {
        let parts: Vec<String> = self
            .chassis_masses_kg
            .iter()
            .map(|(l, m)| format!("{l} {m:.4} kg"))
            .collect();
        if parts.len() <= 1 {
            format!("{:.4} kg chassis", self.chassis.mass_kg)
        } else {
            format!(
                "{:.4} kg chassis ({})",
                self.chassis.mass_kg,
                parts.join(", ")
            )
        }
    }

    /// The lumped model parameters.
    pub fn params(&self) -> DdmrParams {
        let whole = self.whole();
        let r = 0.5 * (self.left.radius_m + self.right.radius_m);
        let l = 0.5 * (self.left.center_m - self.right.center_m).norm();
        let about_p = whole.inertia_about(&Vector3::zeros());
        let contacts: Vec<[f64; 2]> = self
            .casters
            .iter()
            .map(|c| {
                let p = c.contact_m();
                [p.x, p.y]
            })
            .collect();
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
            caster_contacts_m: CasterContacts::new(&contacts)
                .with_stiffness_ratio(self.caster_stiffness_ratio()),
            gravity_mps2: GRAVITY_MPS2,
        }
    }

    /// Checks that every support carries a positive static load: for one caster, that the
    /// whole-robot CoM lies strictly inside the support triangle; for more, that the equal
    /// stiffness rule (see [`super::split_loads`]) loads every support.
    pub fn check_support(&self) -> Result<(), String> {
        let p = self.params();
        let loads = p.static_support_loads();
        let n = 2 + p.caster_contacts_m.len();
        let min_n = MIN_SUPPORT_LOAD_FRACTION * p.mass_kg * p.gravity_mps2;
        if loads[..n].iter().all(|v| *v >= min_n) {
            return Ok(());
        }
        let l = p.half_track_m;
        let list = p
            .caster_contacts_m
            .as_slice()
            .iter()
            .map(|c| format!("({:.4}, {:.4})", c[0], c[1]))
            .collect::<Vec<_>>()
            .join(", ");
        let (shape, what) = if n == 3 {
            ("triangle", "the caster")
        } else {
            ("polygon", "the casters")
        };
        let names = ["left wheel".to_string(), "right wheel".to_string()]
            .into_iter()
            .chain(self.casters.iter().map(|c| format!("caster '{}'", c.joint)));
        let bad = names
            .zip(loads)
            .filter(|(_, v)| v.is_nan() || *v < min_n)
            .map(|(name, v)| format!("{name} {v:.3} N"))
            .collect::<Vec<_>>()
            .join(", ");
        Err(format!(
            "the CoM ({:.4}, {:.4}) m is outside the support {shape} of the wheels (0, +-{l:.4}) and {what} {list} m, or so close to its edge that a support carries less than {:.0} % of the weight ({min_n:.3} N): static loads {bad}. The engine's soft contacts let the wheels sink and the robot pitch by more than such a margin (measured: a robot balancing with 0.8 % of its weight on the caster tipped over in the engine)",
            p.com_m[0],
            p.com_m[1],
            100.0 * MIN_SUPPORT_LOAD_FRACTION
        ) + &self.softer_casters_words(p.caster_contacts_m.stiffness_ratio()))
    }

    /// Why the loads of a support that depends on stiffness are as they are when the caster
    /// stand-ins are lighter than a wheel (`ratio` < 1), and the ways on; empty otherwise.
    fn softer_casters_words(&self, ratio: f64) -> String {
        if ratio >= 1.0 {
            return String::new();
        }
        format!(
            ". These loads split the weight by the contacts' stiffness, with each caster's contact {ratio:.3} times as stiff as a wheel's: the engine carries each caster on a stand-in body of {ratio:.3} of a wheel's mass, the most the {} can give; a chassis of at least {:.4} kg would give them a wheel's mass and equal stiffness. Ways on: name a determinate set of casters (--caster-joint J, or [robot] caster_joints: one caster, or two mirrored across the x-z plane), or give the chassis link its real mass",
            self.chassis_words(),
            self.chassis_mass_for_full_stand_ins()
        )
    }
}

impl DdmrParams {
    /// Static normal loads of every support (left, right, then each caster), N.
    pub fn static_support_loads(&self) -> [f64; super::MAX_SUPPORTS] {
        let w = self.mass_kg * self.gravity_mps2;
        self.support_loads(w, w * self.com_m[0], w * self.com_m[1])
    }

    /// Loads of every support (left, right, then each caster) for a total vertical load
    /// `force_n` and the moments Σ x N and Σ y N about the ground point under the axle midpoint,
    /// by the equal-stiffness rule, N.
    pub fn support_loads(
        &self,
        force_n: f64,
        moment_x_n_m: f64,
        moment_y_n_m: f64,
    ) -> [f64; super::MAX_SUPPORTS] {
        self.support_split()
            .loads(force_n, moment_x_n_m, moment_y_n_m)
    }

    /// The equal-stiffness split among the supports (left, right, then each caster), made once
    /// for many loads ([`Self::support_loads`] makes it at each call).
    pub fn support_split(&self) -> SupportSplit {
        let l = self.half_track_m;
        let casters = self.caster_contacts_m.as_slice();
        let n = 2 + casters.len();
        let mut points = [[0.0; 2]; super::MAX_SUPPORTS];
        points[0] = [0.0, l];
        points[1] = [0.0, -l];
        points[2..n].copy_from_slice(casters);
        let mut stiffness = [self.caster_contacts_m.stiffness_ratio(); super::MAX_SUPPORTS];
        stiffness[..2].fill(1.0);
        SupportSplit::new(&points[..n], &stiffness[..n])
    }
}
