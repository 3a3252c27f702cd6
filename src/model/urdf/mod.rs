//! The only module (with the files below it) that knows `urdf-rs`: a URDF file in, a [`Robot`] out.
//!
//! What a real URDF may contain and how cosim reads it:
//! - any tree with one root (a massless `base_footprint` is fine); links without `<inertial>` or
//!   with zero mass add nothing; every link not below a wheel joint is part of the chassis;
//! - every problem of the file's elements in one error, each with its element path; a link
//!   lighter than 0.1 % of the robot is repaired instead (`problems`); urdf-rs's own parse errors
//!   are located at their element and line (`xml`);
//! - wheels: the two continuous joints that mirror each other across the root's x–z plane with a
//!   cylinder, sphere or mesh collision (a mesh gives the cylinder of its extent about the joint
//!   axis, stated; named joints override), hanging from the chassis through fixed or passive
//!   (prismatic, revolute) joints; rotated joint frames (`rpy="-1.57 0 0"`, `axis="0 0 1"`) are
//!   resolved to the root frame; the passive joints are held where the wheels and the chassis's
//!   supports rest on one plane (`passive`); more continuous wheel joints on the ground than the
//!   pair are "not a differential drive" unless named as casters;
//! - casters: one to four, of any collision shape (sphere, box, cylinder, capsule, STL/OBJ mesh);
//!   the contact point is the geometry's lowest point at rest. A caster with a swivel (a
//!   continuous joint) and a wheel below it is one free caster; its joints are held fixed;
//! - every other movable joint is held at its zero position (stated as a substitution);
//! - mesh URIs (`package://`, `file://`, relative) resolve against the package roots and the
//!   URDF's folder; COLLADA visuals are read as triangles; a visual mesh that does not resolve
//!   or read is drawn as its link's collision shapes where they can be drawn, with one warning
//!   saying which;
//! - the caster stand-ins' share of a wheel's mass and the plausibility report (radii of
//!   gyration against the geometry, mass without geometry) are worked out here too;
//! - a file that needs xacro (a `.xacro` name, a `xacro:` element, a `${...}` or `$(...)` outside
//!   comments) is expanded by xacro first (`xacro`, with `$(find PKG)` in the package roots); a
//!   `xmlns:xacro` declaration needs nothing.
//!
//! The files below it, one job each: `xml` (the light scan before urdf-rs), `problems` (every
//! element's problems, light-link repairs), `tree` (the link tree and joint lookup), `wheels`,
//! `passive` (joints between the chassis and a wheel), `casters`, `contact` (a collision
//! geometry's lowest point), `inertial` (mass properties), `visuals` (drawable shapes); this file
//! reads the URDF and assembles the [`Robot`].

mod casters;
mod contact;
mod inertial;
mod mesh_wheel;
mod passive;
mod problems;
mod tree;
mod visuals;
mod wheels;
mod xacro;
mod xml;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use nalgebra::Vector3;

use super::mass::{RigidPart, check_inertia};
use super::mesh;
use super::plausibility::Plausibility;
use super::robot::{Body, Caster, JointNames, Robot, Wheel};
use crate::error::{Error, FieldError, Result, read_text};
use problems::{Folded, Repairs};
use tree::{Tree, is_fixed};

/// Reads and checks the URDF at `path`; `names` say which joints are the wheels and the casters
/// (anything unnamed is detected). Mesh URIs resolve against `ROS_PACKAGE_PATH`.
///
/// Fails with [`Error::Invalid`] naming the element when a wheel joint is missing or not
/// continuous, the wheels differ in radius, a mass is not positive, an inertia is not
/// positive-definite, a caster does not touch the wheels' ground plane, detection finds no
/// unique answer, or some support would carry no load.
pub fn load_robot(path: &Path, names: &JointNames) -> Result<Robot> {
    load_robot_with(path, names, &[])
}

/// Most links a URDF may have: the tree's work grows with the square of the count (measured:
/// 5 000 links 0.5 s, 20 000 links 4.1 s for `cosim inspect`); published robots have a few
/// hundred at most.
const MAX_LINKS: usize = 10_000;

/// The file a run's output folder holds the robot's URDF in when xacro expanded it (so the run
/// can be repeated without xacro).
pub const EXPANDED_URDF: &str = "robot.urdf";

/// Where a robot file's references resolve and what xacro is given.
#[derive(Debug, Clone, Default)]
pub struct Sources {
    /// Folders searched for packages (`package://PKG`, `$(find PKG)`) before `ROS_PACKAGE_PATH`
    /// and `AMENT_PREFIX_PATH`.
    pub package_paths: Vec<PathBuf>,
    /// xacro's arguments (`name:=value`), in order: the last of a name wins.
    pub xacro_args: Vec<(String, String)>,
}

/// [`load_robot`], with `package_paths` searched for `package://` URIs before
/// `ROS_PACKAGE_PATH`; a file of more than [`MAX_LINKS`] links is refused.
pub fn load_robot_with(
    path: &Path,
    names: &JointNames,
    package_paths: &[PathBuf],
) -> Result<Robot> {
    let sources = Sources {
        package_paths: package_paths.to_vec(),
        xacro_args: Vec::new(),
    };
    load_robot_from(path, names, &sources)
}

/// [`load_robot_with`] for any robot file: one that needs xacro (see [`xacro`]) is expanded
/// first, with `sources`' packages and arguments, and its expansion kept in
/// [`Robot::expanded_urdf`].
pub fn load_robot_from(path: &Path, names: &JointNames, sources: &Sources) -> Result<Robot> {
    let text = read_text(path)?;
    let roots = mesh::package_roots(&sources.package_paths);
    let mut xacro_warnings = Vec::new();
    let mut xacro_note = None;
    let why = if xacro::named_xacro(path) {
        Some("its name ends in .xacro".to_string())
    } else {
        xml::scan(&text).ok().and_then(|s| s.needs_xacro())
    };
    let (text, expanded) = match why {
        Some(why) => {
            let (t, w) = xacro::expand(path, &why, &roots, &sources.xacro_args)?;
            xacro_warnings = w;
            let args: Vec<String> = sources
                .xacro_args
                .iter()
                .map(|(k, v)| format!("{k}:={v}"))
                .collect();
            xacro_note = Some(format!(
                "xacro: expanded ({why}) with {}; the expansion is written into a run's output folder as {}",
                if args.is_empty() {
                    "the file's default arguments".to_string()
                } else {
                    args.join(" ")
                },
                EXPANDED_URDF
            ));
            (t.clone(), Some(t))
        }
        None => (text, None),
    };
    let mut urdf = parse(path, &text)?;
    if urdf.links.len() > MAX_LINKS {
        return Err(Error::invalid(
            path,
            "robot",
            format!(
                "{} links, above the limit of {MAX_LINKS} (published robots have a few hundred at most; the tree's work grows faster than the count)",
                urdf.links.len()
            ),
        ));
    }
    let checked = problems::check_and_repair(&mut urdf).map_err(|p| Error::problems(path, p))?;
    let converter = Converter {
        path,
        urdf: &urdf,
        roots,
        repairs: checked.repairs,
        folded: checked.folded,
        empty_collisions: checked.empty_collisions,
    };
    let mut robot = converter.robot(names)?;
    robot.expanded_urdf = expanded;
    robot.detected.splice(0..0, xacro_note);
    robot.warnings.splice(0..0, xacro_warnings);
    for w in robot.warnings.iter().chain(&robot.plausibility.warnings) {
        crate::text::errln!("warning: {}: {w}", path.display());
    }
    Ok(robot)
}

/// The text of a URDF read by urdf-rs, after the light scan (`xml`): the nesting depth bounded,
/// the root `<robot>`, nothing to expand with xacro; urdf-rs's errors located at their elements.
fn parse(path: &Path, text: &str) -> Result<urdf_rs::Robot> {
    let scan = match xml::scan(text) {
        Ok(scan) => Some(scan),
        Err(xml::ScanError::TooDeep(line)) => {
            return Err(Error::invalid(
                path,
                format!("robot (line {line})"),
                format!(
                    "the XML nests deeper than {} elements, cosim's bound (a URDF nests about 6 deep)",
                    xml::MAX_DEPTH
                ),
            ));
        }
        // Not well-formed: urdf-rs says where.
        Err(xml::ScanError::Malformed) => None,
    };
    if let Some(scan) = &scan {
        if scan.root_name() != "robot" {
            return Err(Error::invalid(
                path,
                "robot (line 1)",
                format!(
                    "the root element is <{}>, not <robot>: this is not a URDF. For an SDF <model> or <sdf>, no converter to URDF ships with Gazebo (`gz sdf -p` converts URDF to SDF, not back; ROS 2's `sdformat_urdf` reads SDFormat only as a parser plugin inside ROS): give cosim the robot's URDF or xacro source",
                    scan.root_name()
                ),
            ));
        }
        if let Some(at) = scan.needs_xacro() {
            return Err(Error::invalid(
                path,
                "robot",
                format!(
                    "this file still needs xacro after its expansion ({at}): a substitution xacro left in place"
                ),
            ));
        }
    }
    urdf_rs::read_from_string(text).map_err(|e| {
        let located: Vec<FieldError> = scan.map(|s| s.locate(text)).unwrap_or_default();
        if located.is_empty() {
            Error::invalid(path, "robot", format!("malformed URDF: {e}"))
        } else {
            Error::problems(path, located)
        }
    })
}

struct Converter<'a> {
    path: &'a Path,
    urdf: &'a urdf_rs::Robot,
    roots: Vec<PathBuf>,
    /// The light links repaired before (see `problems`).
    repairs: Repairs,
    /// The links whose own inertia is invalid, judged with the body they fold into.
    folded: Vec<Folded>,
    /// The zero-size collisions left out, in words.
    empty_collisions: Vec<String>,
}

impl Converter<'_> {
    fn err(&self, field: impl Into<String>, message: impl Into<String>) -> Error {
        Error::invalid(self.path, field, message)
    }

    /// Every mesh file named by a visual or a collision that resolves.
    fn mesh_files(&self) -> Vec<PathBuf> {
        let mut files: Vec<PathBuf> = self
            .urdf
            .links
            .iter()
            .flat_map(|l| {
                let visuals = l.visual.iter().map(|v| &v.geometry);
                visuals.chain(l.collision.iter().map(|c| &c.geometry))
            })
            .filter_map(|g| match g {
                urdf_rs::Geometry::Mesh { filename, .. } => {
                    mesh::resolve(filename, self.urdf_dir(), &self.roots)
                }
                _ => None,
            })
            .collect();
        files.sort();
        files.dedup();
        files
    }

    fn urdf_dir(&self) -> &Path {
        self.path.parent().unwrap_or(Path::new("."))
    }

    /// The robot: the link tree, the wheels, the robot frame at the axle, mass properties and
    /// shapes per body, the casters and the substitutions made, checked as a whole.
    fn robot(&self, names: &JointNames) -> Result<Robot> {
        let mut detected = Vec::new();
        let mut considered = Vec::new();
        let at_zero = self.tree()?;
        let (left_joint, right_joint) =
            self.pick_wheels(names, &at_zero, &mut detected, &mut considered)?;
        self.check_mimics([left_joint, right_joint])?;
        let (positions, passive_notes) = self.hold_passive(&at_zero, [left_joint, right_joint]);
        let tree = self.tree_at(&positions)?;
        let body_of = self.bodies(&tree, [left_joint, right_joint]);
        self.check_wheel_repairs(&body_of)?;
        let [left_center, right_center] = [left_joint, right_joint].map(|j| {
            tree.root_from_link[j.child.link.as_str()]
                .translation
                .vector
        });
        let origin = self.robot_origin(left_joint, left_center, right_center)?;
        let parts = self.parts(&tree, &body_of, origin)?;
        let (visuals, mut warnings) =
            self.visuals(&tree, &body_of, origin, [left_center, right_center]);
        warnings.extend(self.repairs.iter().map(|r| r.note.clone()));
        warnings.extend(self.empty_collisions.iter().cloned());
        let part = |b: Body| RigidPart::combine(parts.get(&b).into_iter().flatten());
        let folded_notes = self.check_folded(&body_of, &part)?;
        let chassis = self.chassis(tree.root, part(Body::Chassis))?;
        let robot_mass_kg = RigidPart::combine(parts.values().flatten()).mass_kg;
        let wheel = |joint, center_m: Vector3<f64>, body| {
            self.wheel(joint, &tree, center_m - origin, part(body), robot_mass_kg)
        };
        let left = wheel(left_joint, left_center, Body::LeftWheel)?;
        let right = wheel(right_joint, right_center, Body::RightWheel)?;
        self.check_same_radius(&left, &right)?;
        let ground_z = left.center_m.z - left.radius_m;
        self.check_two_driven(
            names,
            &tree,
            [left_joint, right_joint],
            ground_z + origin.z,
            casters::GROUND_SNAP_M,
        )?;
        let (casters, left_out) = self.pick_casters(
            names,
            &tree,
            &body_of,
            origin,
            ground_z,
            &mut detected,
            &mut warnings,
        )?;
        let mut substitutions = passive_notes;
        substitutions.extend(substitutions_of(
            &self.held_joints(&tree, [left_joint, right_joint]),
            &casters,
        ));
        substitutions.extend(left_out);
        substitutions.extend(self.repairs.iter().map(|r| r.note.clone()));
        substitutions.extend(self.empty_collisions.iter().cloned());
        substitutions.extend(folded_notes);
        let mut robot = Robot {
            name: self.urdf.name.clone(),
            source: self.path.to_path_buf(),
            chassis,
            left,
            right,
            casters,
            visuals,
            detected,
            considered,
            warnings,
            substitutions,
            mesh_files: self.mesh_files(),
            plausibility: Plausibility::default(),
            chassis_masses_kg: self.chassis_masses(&body_of),
            expanded_urdf: None,
        };
        let mesh_wheels = [&robot.left, &robot.right].map(|w| w.mesh_cylinder.clone());
        robot
            .substitutions
            .extend(mesh_wheels.into_iter().flatten());
        robot.substitutions.extend(robot.stand_in_substitution());
        let heaviest = self.heaviest_chassis_link(&body_of, tree.root);
        let without_geometry = self.mass_without_geometry(&tree, &body_of, &parts);
        robot.plausibility = Plausibility::assess(&robot, &without_geometry, heaviest);
        self.check_robot(tree.root, heaviest, robot)
    }

    /// The chassis's links with mass and their masses, kg, in the file's order.
    fn chassis_masses(&self, body_of: &BTreeMap<&str, Body>) -> Vec<(String, f64)> {
        self.urdf
            .links
            .iter()
            .filter(|l| body_of.get(l.name.as_str()) == Some(&Body::Chassis))
            .filter(|l| l.inertial.mass.value > 0.0)
            .map(|l| (l.name.clone(), l.inertial.mass.value))
            .collect()
    }

    /// Judges each link whose own inertia is invalid (see `problems::Folded`) by the body it
    /// folds into: the body's combined mass, CoM and inertia (`part`). A valid body gives one
    /// substitution per link; every invalid one is refused, all in one message, naming the link,
    /// its own problem and the body's.
    fn check_folded(
        &self,
        body_of: &BTreeMap<&str, Body>,
        part: &dyn Fn(Body) -> RigidPart,
    ) -> Result<Vec<String>> {
        let mut notes = Vec::new();
        let mut bad = Vec::new();
        for f in &self.folded {
            let Some(&body) = body_of.get(f.link.as_str()) else {
                continue;
            };
            let whole = part(body);
            let name = match body {
                Body::Chassis => "the chassis",
                Body::LeftWheel => "the left wheel",
                Body::RightWheel => "the right wheel",
            };
            let i = whole.inertia_kgm2;
            let principal = i.symmetric_eigenvalues();
            let mut p: Vec<f64> = principal.iter().copied().collect();
            p.sort_by(f64::total_cmp);
            let figures = format!(
                "{} kg, CoM ({:.4}, {:.4}, {:.4}) m, principal moments [{:.4e}, {:.4e}, {:.4e}] kg m^2",
                crate::units::fmt_num(whole.mass_kg),
                whole.com_m.x,
                whole.com_m.y,
                whole.com_m.z,
                p[0],
                p[1],
                p[2]
            );
            match check_inertia(&i) {
                Ok(()) => notes.push(format!(
                    "{}: {} on its own; it is fixed to another link, so no result depends on its own tensor: judged folded into {name} ({figures}), which is valid",
                    f.problem.field, f.problem.message
                )),
                Err(e) => bad.push(FieldError::new(
                    &f.problem.field,
                    format!(
                        "{}; folded into {name} ({figures}) the body is still invalid: {e}",
                        f.problem.message
                    ),
                )),
            }
        }
        if bad.is_empty() {
            Ok(notes)
        } else {
            Err(Error::problems(self.path, bad))
        }
    }

    /// Refuses a `<mimic>` that couples a drive wheel: a differential drive turns its two wheels
    /// independently, and cosim drives each on its own, so a wheel that follows another joint,
    /// or a joint that follows a wheel, is not modelled.
    fn check_mimics(&self, wheels: [&urdf_rs::Joint; 2]) -> Result<()> {
        let is_wheel = |name: &str| wheels.iter().any(|w| w.name == name);
        let bad: Vec<FieldError> = self
            .urdf
            .joints
            .iter()
            .filter_map(|j| j.mimic.as_ref().map(|m| (j, m)))
            .filter(|(j, m)| is_wheel(&j.name) || is_wheel(&m.joint))
            .map(|(j, m)| {
                let why = if is_wheel(&j.name) && is_wheel(&m.joint) {
                    "ties the two drive wheels together: a differential drive steers by turning them differently"
                } else if is_wheel(&j.name) {
                    "makes a drive wheel follow another joint: cosim drives each wheel by its own command"
                } else {
                    "makes a joint follow a drive wheel: cosim holds every joint other than the wheels and the passive ones fixed, so a joint turning with a wheel is not modelled"
                };
                FieldError::new(
                    format!("joint '{}'.mimic", j.name),
                    format!(
                        "mimics '{}': this {why}; remove the <mimic> (or the joint, if it only drives a visual)",
                        m.joint
                    ),
                )
            })
            .collect();
        if bad.is_empty() {
            Ok(())
        } else {
            Err(Error::problems(self.path, bad))
        }
    }

    /// Refuses a repaired link (see `problems`) that belongs to a driven wheel: the wheel's
    /// inertia and rolling radius are its own numbers.
    fn check_wheel_repairs(&self, body_of: &BTreeMap<&str, Body>) -> Result<()> {
        let bad: Vec<FieldError> = self
            .repairs
            .iter()
            .filter(|r| body_of.get(r.link.as_str()) != Some(&Body::Chassis))
            .map(|r| {
                FieldError::new(
                    &r.problem.field,
                    format!(
                        "{}; a driven wheel's link is not repaired (its inertia and radius are the wheel's): fix it in the URDF",
                        r.problem.message
                    ),
                )
            })
            .collect();
        if bad.is_empty() {
            Ok(())
        } else {
            Err(Error::problems(self.path, bad))
        }
    }

    /// Which body each link belongs to: a wheel joint's subtree to that wheel, the rest to the
    /// chassis.
    fn bodies<'t>(
        &'t self,
        tree: &Tree<'t>,
        [left, right]: [&'t urdf_rs::Joint; 2],
    ) -> BTreeMap<&'t str, Body> {
        let mut body_of: BTreeMap<&str, Body> =
            tree.links.keys().map(|l| (*l, Body::Chassis)).collect();
        for (j, body) in [(left, Body::LeftWheel), (right, Body::RightWheel)] {
            for l in tree.subtree(j.child.link.as_str(), &self.urdf.joints) {
                body_of.insert(l, body);
            }
        }
        body_of
    }

    /// The origin of the robot frame P in the root frame: the axle midpoint (P has the root
    /// link's axes). Fails unless the left wheel sits on the +y side of the right one along y.
    fn robot_origin(
        &self,
        left_joint: &urdf_rs::Joint,
        left_center: Vector3<f64>,
        right_center: Vector3<f64>,
    ) -> Result<Vector3<f64>> {
        let axle = left_center - right_center;
        if axle.norm() <= 0.0 || (axle.normalize().y) < 1.0 - 1e-6 {
            return Err(self.err(
                format!("joint '{}'.origin", left_joint.name),
                format!(
                    "the left wheel must sit on the +y side of the right wheel along the root link's y axis (REP-103: x forward, y left); the axle runs along ({:.3}, {:.3}, {:.3})",
                    axle.x, axle.y, axle.z
                ),
            ));
        }
        Ok(0.5 * (left_center + right_center))
    }

    /// The chassis part, refused when it has no mass or its inertia is not positive-definite.
    fn chassis(&self, root: &str, chassis: RigidPart) -> Result<RigidPart> {
        if chassis.mass_kg <= 0.0 {
            return Err(self.err(
                format!("link '{root}'.inertial.mass"),
                "the chassis has no mass: the links fixed to the root weigh 0 kg",
            ));
        }
        check_inertia(&chassis.inertia_kgm2)
            .map_err(|e| self.err(format!("link '{root}'.inertial.inertia"), e))?;
        Ok(chassis)
    }

    /// Refuses wheels whose radii differ by more than 1e-9 relative.
    fn check_same_radius(&self, left: &Wheel, right: &Wheel) -> Result<()> {
        if (left.radius_m - right.radius_m).abs() > 1e-9 * left.radius_m.max(right.radius_m) {
            return Err(self.err(
                format!("link '{}'.collision", right.link),
                format!(
                    "the wheels differ in radius: left {} m, right {} m",
                    left.radius_m, right.radius_m
                ),
            ));
        }
        Ok(())
    }

    /// The movable joints other than the wheels' and those between the chassis and a wheel
    /// (stated by `hold_passive`), in URDF order: each is held at zero.
    fn held_joints(&self, tree: &Tree<'_>, wheels: [&urdf_rs::Joint; 2]) -> Vec<&urdf_rs::Joint> {
        let to_wheels: Vec<&str> = wheels
            .iter()
            .flat_map(|w| tree.path_to(w.child.link.as_str()))
            .map(|j| j.name.as_str())
            .collect();
        self.urdf
            .joints
            .iter()
            .filter(|j| !is_fixed(j) && !to_wheels.contains(&j.name.as_str()))
            .collect()
    }

    /// The robot's checks as a whole: its supports, its physical bounds, its caster stand-ins.
    fn check_robot(&self, root: &str, heaviest: &str, robot: Robot) -> Result<Robot> {
        robot
            .check_support()
            .map_err(|e| self.err(format!("link '{root}'.inertial.origin (CoM)"), e))?;
        // The physical bounds first: a CoM far off also breaks the stand-in check below.
        super::limits::check_robot(self.path, &robot)?;
        robot
            .check_caster_stand_ins(heaviest)
            .map_err(|(field, e)| self.err(field, e))?;
        Ok(robot)
    }

    /// The heaviest link that rides with the chassis (not below a wheel joint): the one whose
    /// numbers decide the chassis's mass distribution (`root` when none has mass).
    fn heaviest_chassis_link<'t>(
        &'t self,
        body_of: &BTreeMap<&str, Body>,
        root: &'t str,
    ) -> &'t str {
        self.urdf
            .links
            .iter()
            .filter(|l| body_of.get(l.name.as_str()) == Some(&Body::Chassis))
            .filter(|l| l.inertial.mass.value > 0.0)
            .max_by(|a, b| a.inertial.mass.value.total_cmp(&b.inertial.mass.value))
            .map_or(root, |l| l.name.as_str())
    }

    /// The links with mass but neither a visual nor a collision, with their mass properties in
    /// `P` (`parts` per body, in the tree's link order).
    fn mass_without_geometry(
        &self,
        tree: &Tree<'_>,
        body_of: &BTreeMap<&str, Body>,
        parts: &BTreeMap<Body, Vec<RigidPart>>,
    ) -> Vec<(String, RigidPart)> {
        let mut index: BTreeMap<Body, usize> = BTreeMap::new();
        let mut out = Vec::new();
        for (name, link) in &tree.links {
            let body = body_of[name];
            let k = index.entry(body).or_default();
            let part = parts.get(&body).and_then(|p| p.get(*k)).copied();
            *k += 1;
            if link.visual.is_empty()
                && link.collision.is_empty()
                && let Some(p) = part.filter(|p| p.mass_kg > 0.0)
            {
                out.push((name.to_string(), p));
            }
        }
        out
    }
}

/// The substitutions cosim makes, in words: each held joint (a caster's, or one whose link
/// rides with the chassis), how more than one caster shares the load, and each caster whose
/// contact is moved onto the wheels' ground plane.
fn substitutions_of(held: &[&urdf_rs::Joint], casters: &[Caster]) -> Vec<String> {
    let mut substitutions: Vec<String> = held
        .iter()
        .map(|j| {
            let caster = casters.iter().find(|c| c.folded_joints.contains(&j.name));
            match caster {
                Some(c) => format!(
                    "joint '{}' ({:?}) of caster '{}': held fixed at zero (a free caster carries only a normal load either way)",
                    j.name, j.joint_type, c.joint
                ),
                None => format!(
                    "joint '{}' ({:?}): held fixed at zero; link '{}' rides with the chassis",
                    j.name, j.joint_type, j.child.link
                ),
            }
        })
        .collect();
    if casters.len() > 1 {
        substitutions.push(format!(
            "{} supports are statically indeterminate: both sides share the load by equal contact stiffness (loads linear in the contact position, fixed by the three equilibrium equations), statically and in motion",
            casters.len() + 2
        ));
    }
    for c in casters.iter().filter(|c| c.ground_offset_m.abs() > 1e-9) {
        substitutions.push(format!(
            "caster '{}': its lowest point is {:+.2} mm off the wheels' ground plane; its contact is taken on the plane (a support from {} mm above to {} mm below it is: a tyre, a suspension or the floor takes up that much)",
            c.joint,
            1e3 * c.ground_offset_m,
            1e3 * casters::GROUND_TOLERANCE_M,
            1e3 * casters::GROUND_SNAP_M
        ));
    }
    substitutions
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chassis, two wheels at y = ±`wheel_y_m` (joints `lw`, `rw`), a ball caster and an
    /// arm on a revolute joint.
    fn urdf(wheel_y_m: f64) -> String {
        let inertial = r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;
        let wheel = |name: &str, y: f64| {
            format!(
                r#"<link name="{name}">{inertial}<collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision></link>
<joint name="{name}_j" type="continuous"><parent link="base"/><child link="{name}"/><origin xyz="0 {y} 0"/><axis xyz="0 1 0"/></joint>"#
            )
        };
        format!(
            r#"<robot name="t"><link name="base">{inertial}</link>
{}
{}
<link name="ball">{inertial}<collision><geometry><sphere radius="0.02"/></geometry></collision></link>
<joint name="ball_j" type="fixed"><parent link="base"/><child link="ball"/><origin xyz="-0.2 0 -0.03"/></joint>
<link name="arm">{inertial}</link>
<joint name="arm_j" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#,
            wheel("lw", wheel_y_m),
            wheel("rw", -wheel_y_m)
        )
    }

    fn convert(text: &str, names: &JointNames) -> Result<Robot> {
        let urdf = urdf_rs::read_from_string(text).expect("a valid URDF");
        let converter = Converter {
            path: Path::new("t.urdf"),
            urdf: &urdf,
            roots: Vec::new(),
            repairs: Repairs::new(),
            folded: Vec::new(),
            empty_collisions: Vec::new(),
        };
        converter.robot(names)
    }

    #[test]
    fn robot_frame_at_the_axle_with_the_other_movable_joint_held() {
        let robot = convert(&urdf(0.1), &JointNames::default()).expect("converts");
        assert_eq!(
            (robot.left.joint.as_str(), robot.right.joint.as_str()),
            ("lw_j", "rw_j")
        );
        assert!((robot.left.center_m.y - 0.1).abs() < 1e-12);
        assert!((robot.left.center_m.y + robot.right.center_m.y).abs() < 1e-12);
        assert_eq!(robot.casters.len(), 1);
        assert_eq!(robot.substitutions.len(), 1, "{:?}", robot.substitutions);
        assert!(robot.substitutions[0].starts_with("joint 'arm_j' (Revolute): held fixed"));
    }

    #[test]
    fn left_wheel_on_the_right_side_is_refused() {
        let names = JointNames {
            left_wheel: Some("rw_j".into()),
            right_wheel: Some("lw_j".into()),
            casters: Vec::new(),
        };
        let e = convert(&urdf(0.1), &names)
            .expect_err("left wheel on -y")
            .to_string();
        assert!(e.contains("+y side of the right wheel"), "{e}");
    }
}
