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
//! geometry's lowest point), `inertial` (mass properties), `visuals` (drawable shapes),
//! `converter` (the conversion's state, which each of them extends with `impl Converter`),
//! `assemble` (the checked file assembled into the [`Robot`]); this file reads the URDF.

mod assemble;
mod casters;
mod contact;
mod converter;
mod inertial;
mod mesh_wheel;
mod passive;
mod problems;
mod tree;
mod visuals;
mod wheels;
mod xacro;
mod xml;

use std::path::{Path, PathBuf};

use super::mesh;
use super::parts::JointNames;
use super::robot::Robot;
use crate::error::{Error, FieldError, Result, read_text};
use converter::Converter;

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
