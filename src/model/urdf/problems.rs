//! Every problem of a parsed URDF's elements in one pass, each with its element path
//! (`link 'swivel'.collision[0].geometry.box.size`), so that one run names them all; and the
//! repair of light links.
//!
//! **Light links are repaired, not refused.** A link lighter than [`LIGHT_LINK_FRACTION`] of the
//! robot (a sensor frame, an antenna) moves nothing either side computes; an invalid inertia on
//! it is replaced by a point mass at its stated centre of mass, and a collision with an invalid
//! geometry is dropped, each stated as a substitution and warned about. A driven wheel's link is
//! never repaired (its inertia is the wheel's): see `Converter::check_wheel_repairs`.

use std::collections::BTreeSet;

use nalgebra::Matrix3;

use crate::error::FieldError;
use crate::model::limits::MAX_LINK_MASS_KG;
use crate::model::mass::check_inertia;
use crate::units::fmt_num;

/// Whether every number of `pose` is finite.
pub(super) fn finite_pose(pose: &urdf_rs::Pose) -> bool {
    pose.xyz
        .0
        .iter()
        .chain(pose.rpy.0.iter())
        .all(|v| v.is_finite())
}

/// A link lighter than this share of the whole robot's mass is repaired where its inertia or a
/// collision geometry is invalid (PAL PMB2: a 1e-6 kg antenna on a 53 kg robot).
pub(super) const LIGHT_LINK_FRACTION: f64 = 1e-3;

/// One problem of one element, and whether it is on a link the repair rule may fix.
struct Problem {
    error: FieldError,
    /// The link and the repair, when the problem is one a light link gets repaired.
    repair: Option<(usize, Repair)>,
    /// An invalid inertia: on a link fixed to another, judged with the body it folds into.
    inertia: bool,
}

#[derive(Clone, Copy)]
enum Repair {
    /// Take the link as a point mass at its CoM.
    PointMass,
    /// Drop collision `k` of the link.
    DropCollision(usize),
}

/// One repair of a light link: the link, the problem and the statement of what was done.
#[derive(Debug)]
pub(super) struct Repaired {
    pub(super) link: String,
    pub(super) problem: FieldError,
    pub(super) note: String,
}

/// What the repair pass did, in the file's order.
pub(super) type Repairs = Vec<Repaired>;

/// A link whose own inertia is invalid, fixed to another link: no result depends on its own
/// tensor, only on the body it folds into (the chassis, a wheel), which is judged instead
/// (`Converter::check_folded`).
#[derive(Debug)]
pub(super) struct Folded {
    pub(super) link: String,
    pub(super) problem: FieldError,
}

/// What the check left to the converter: the light links repaired, the links judged after
/// folding, and the zero-size collisions left out (in words).
#[derive(Debug, Default)]
pub(super) struct Checked {
    pub(super) repairs: Repairs,
    pub(super) folded: Vec<Folded>,
    pub(super) empty_collisions: Vec<String>,
}

/// A collision geometry of zero size (`<box size="0 0 0"/>`, a zero radius or length) with no
/// negative or non-finite number, in words (`box.size [0, 0, 0]`): it collides with nothing.
fn zero_size(g: &urdf_rs::Geometry) -> Option<String> {
    let words = |what: &str, v: &[f64]| {
        let list = v.iter().map(|x| fmt_num(*x)).collect::<Vec<_>>().join(", ");
        format!("{what} [{list}]")
    };
    let (what, v): (&str, Vec<f64>) = match g {
        urdf_rs::Geometry::Sphere { radius } => ("sphere.radius", vec![*radius]),
        urdf_rs::Geometry::Box { size } => ("box.size", size.0.to_vec()),
        urdf_rs::Geometry::Cylinder { radius, length } => {
            ("cylinder (radius, length)", vec![*radius, *length])
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            ("capsule (radius, length)", vec![*radius, *length])
        }
        urdf_rs::Geometry::Mesh { .. } => return None,
    };
    let sane = v.iter().all(|x| x.is_finite() && *x >= 0.0);
    (sane && v.contains(&0.0)).then(|| words(what, &v))
}

/// Leaves out every zero-size collision (see [`zero_size`]) of every link, with a note each.
fn drop_zero_size(urdf: &mut urdf_rs::Robot) -> Vec<String> {
    let mut notes = Vec::new();
    for l in &mut urdf.links {
        let mut k = 0;
        l.collision.retain(|c| {
            let at = k;
            k += 1;
            match zero_size(&c.geometry) {
                None => true,
                Some(words) => {
                    notes.push(format!(
                        "link '{}'.collision[{at}].geometry: zero size ({words}): a zero-size collision collides with nothing; left out",
                        l.name
                    ));
                    false
                }
            }
        });
    }
    notes
}

/// A geometry's problems: every size finite and > 0 m, a mesh scale finite and non-zero.
fn geometry_problems(field: &str, g: &urdf_rs::Geometry) -> Vec<FieldError> {
    let positive = |what: &str, v: &[f64]| {
        (!v.iter().all(|x| x.is_finite() && *x > 0.0)).then(|| {
            let list = v.iter().map(|x| fmt_num(*x)).collect::<Vec<_>>().join(", ");
            FieldError::new(
                format!("{field}.{what}"),
                format!("must be > 0 m, got [{list}]"),
            )
        })
    };
    match g {
        urdf_rs::Geometry::Sphere { radius } => positive("sphere.radius", &[*radius]),
        urdf_rs::Geometry::Box { size } => positive("box.size", &size.0),
        urdf_rs::Geometry::Cylinder { radius, length } => positive("cylinder.radius", &[*radius])
            .or_else(|| positive("cylinder.length", &[*length])),
        urdf_rs::Geometry::Capsule { radius, length } => positive("capsule.radius", &[*radius])
            .or_else(|| positive("capsule.length", &[*length])),
        urdf_rs::Geometry::Mesh { scale, .. } => scale
            .filter(|s| !s.0.iter().all(|x| x.is_finite() && *x != 0.0))
            .map(|s| {
                FieldError::new(
                    format!("{field}.mesh.scale"),
                    format!("must be finite and non-zero, got {:?}", s.0),
                )
            }),
    }
    .into_iter()
    .collect()
}

/// The problems of one link, in element order.
fn link_problems(k: usize, l: &urdf_rs::Link) -> Vec<Problem> {
    let mut out = Vec::new();
    let field = format!("link '{}'", l.name);
    let m = l.inertial.mass.value;
    let fixed = |error: FieldError, repair| Problem {
        error,
        repair: Some((k, repair)),
        inertia: false,
    };
    if !m.is_finite() || m < 0.0 {
        out.push(Problem {
            error: FieldError::new(
                format!("{field}.inertial.mass"),
                format!("mass must be >= 0 kg, got {m}"),
            ),
            repair: None,
            inertia: false,
        });
    } else if m > MAX_LINK_MASS_KG {
        out.push(Problem {
            error: FieldError::new(
                format!("{field}.inertial.mass"),
                format!(
                    "{} kg is above the {} kg bound",
                    fmt_num(m),
                    fmt_num(MAX_LINK_MASS_KG)
                ),
            ),
            repair: None,
            inertia: false,
        });
    }
    if !finite_pose(&l.inertial.origin) {
        out.push(Problem {
            error: FieldError::new(format!("{field}.inertial.origin"), "non-finite number"),
            repair: None,
            inertia: false,
        });
    }
    let i = &l.inertial.inertia;
    let tensor = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    if m > 0.0
        && let Err(e) = check_inertia(&tensor)
    {
        out.push(Problem {
            inertia: true,
            ..fixed(
                FieldError::new(format!("{field}.inertial.inertia"), e),
                Repair::PointMass,
            )
        });
    }
    for (c, col) in l.collision.iter().enumerate() {
        let at = format!("{field}.collision[{c}]");
        if !finite_pose(&col.origin) {
            out.push(fixed(
                FieldError::new(format!("{at}.origin"), "non-finite number"),
                Repair::DropCollision(c),
            ));
        }
        for e in geometry_problems(&format!("{at}.geometry"), &col.geometry) {
            out.push(fixed(e, Repair::DropCollision(c)));
        }
    }
    out
}

/// The problems of a joint's `<limit>` and `<mimic>`: no NaN, no inverted range on a revolute
/// or prismatic joint (a continuous joint has none), a mimic of a joint that exists.
fn limit_and_mimic_problems(
    j: &urdf_rs::Joint,
    field: &str,
    joints: &BTreeSet<&str>,
) -> Vec<FieldError> {
    let mut out = Vec::new();
    let l = &j.limit;
    for (what, v) in [
        ("lower", l.lower),
        ("upper", l.upper),
        ("effort", l.effort),
        ("velocity", l.velocity),
    ] {
        if v.is_nan() {
            out.push(FieldError::new(
                format!("{field}.limit.{what}"),
                "is NaN: a limit must be a number",
            ));
        }
    }
    let ranged = matches!(
        j.joint_type,
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic
    );
    if ranged && l.lower > l.upper {
        out.push(FieldError::new(
            format!("{field}.limit"),
            format!(
                "lower = {} > upper = {}: the range is inverted (swap them)",
                fmt_num(l.lower),
                fmt_num(l.upper)
            ),
        ));
    }
    if let Some(m) = &j.mimic {
        if !joints.contains(m.joint.as_str()) {
            out.push(FieldError::new(
                format!("{field}.mimic.joint"),
                format!("mimics joint '{}', which does not exist", m.joint),
            ));
        } else if m.joint == j.name {
            out.push(FieldError::new(
                format!("{field}.mimic.joint"),
                "a joint cannot mimic itself",
            ));
        }
        for (what, v) in [("multiplier", m.multiplier), ("offset", m.offset)] {
            if v.is_some_and(|x| !x.is_finite()) {
                out.push(FieldError::new(
                    format!("{field}.mimic.{what}"),
                    "must be a finite number",
                ));
            }
        }
    }
    out
}

/// The problems of the joints: unique names, links that exist, finite origins and axes, a
/// direction for every moving joint's axis, limits and mimics ([`limit_and_mimic_problems`]).
fn joint_problems(urdf: &urdf_rs::Robot) -> Vec<FieldError> {
    let links: BTreeSet<&str> = urdf.links.iter().map(|l| l.name.as_str()).collect();
    let joints: BTreeSet<&str> = urdf.joints.iter().map(|j| j.name.as_str()).collect();
    let mut seen = BTreeSet::new();
    let mut out = Vec::new();
    for j in &urdf.joints {
        let field = format!("joint '{}'", j.name);
        if !seen.insert(j.name.as_str()) {
            out.push(FieldError::new(
                &field,
                "appears twice: joint names must be unique",
            ));
        }
        for l in [&j.parent.link, &j.child.link] {
            if !links.contains(l.as_str()) {
                out.push(FieldError::new(
                    &field,
                    format!("refers to link '{l}', which does not exist"),
                ));
            }
        }
        if !finite_pose(&j.origin) {
            out.push(FieldError::new(
                format!("{field}.origin"),
                "non-finite number",
            ));
        }
        let [x, y, z] = *j.axis.xyz;
        let norm = (x * x + y * y + z * z).sqrt();
        let moves = matches!(
            j.joint_type,
            urdf_rs::JointType::Continuous
                | urdf_rs::JointType::Revolute
                | urdf_rs::JointType::Prismatic
        );
        if !norm.is_finite() || (moves && norm <= 1e-9) {
            out.push(FieldError::new(
                format!("{field}.axis"),
                format!(
                    "xyz = [{x}, {y}, {z}] is not a direction: a moving joint needs a finite non-zero axis"
                ),
            ));
        }
        out.extend(limit_and_mimic_problems(j, &field, &joints));
    }
    out
}

/// Checks every element of `urdf`; leaves out its zero-size collisions; repairs the light links'
/// problems (in place) by the rule in the module doc; leaves an invalid inertia on a link fixed
/// to another to the body it folds into. Returns what was done, or every problem that is left.
pub(super) fn check_and_repair(
    urdf: &mut urdf_rs::Robot,
) -> std::result::Result<Checked, Vec<FieldError>> {
    let empty_collisions = drop_zero_size(urdf);
    let fixed_to_another: BTreeSet<String> = urdf
        .joints
        .iter()
        .filter(|j| matches!(j.joint_type, urdf_rs::JointType::Fixed))
        .flat_map(|j| [j.parent.link.clone(), j.child.link.clone()])
        .collect();
    let mut folded = Vec::new();
    let total_kg: f64 = urdf
        .links
        .iter()
        .map(|l| l.inertial.mass.value)
        .filter(|m| m.is_finite() && *m > 0.0)
        .sum();
    let mut fatal = Vec::new();
    let mut seen = BTreeSet::new();
    for l in &urdf.links {
        if !seen.insert(l.name.as_str()) {
            fatal.push(FieldError::new(
                format!("link '{}'", l.name),
                "appears twice: link names must be unique",
            ));
        }
    }
    let mut repairs = Vec::new();
    for (k, l) in urdf.links.iter().enumerate() {
        let m = l.inertial.mass.value;
        let light = m.is_finite() && m >= 0.0 && m < LIGHT_LINK_FRACTION * total_kg;
        for p in link_problems(k, l) {
            match p.repair {
                Some(r) if light => repairs.push((r, p.error)),
                _ if p.inertia && fixed_to_another.contains(&l.name) => folded.push(Folded {
                    link: l.name.clone(),
                    problem: p.error,
                }),
                _ => fatal.push(p.error),
            }
        }
    }
    fatal.extend(joint_problems(urdf));
    if !fatal.is_empty() {
        return Err(fatal);
    }
    let mut out = Repairs::new();
    // Drop collisions from the last, so that the indices of the others hold.
    repairs.sort_by_key(|((_, r), _)| match r {
        Repair::PointMass => 0,
        Repair::DropCollision(c) => usize::MAX - c,
    });
    let mut dropped: BTreeSet<(usize, usize)> = BTreeSet::new();
    for ((k, r), e) in repairs {
        let link = &mut urdf.links[k];
        let m = link.inertial.mass.value;
        let share = format!(
            "{} kg, {} % of the robot's {:.2} kg",
            fmt_num(m),
            fmt_num(100.0 * m / total_kg),
            total_kg
        );
        let rule = format!(
            "a link lighter than {} % of the robot is repaired, not refused",
            fmt_num(100.0 * LIGHT_LINK_FRACTION)
        );
        let note = match r {
            Repair::PointMass => {
                link.inertial.inertia = urdf_rs::Inertia::default();
                format!(
                    "{}: {} ({share}): taken as a point mass at its CoM ({rule})",
                    e.field, e.message
                )
            }
            Repair::DropCollision(c) => {
                if dropped.insert((k, c)) {
                    link.collision.remove(c);
                }
                format!(
                    "{}: {} ({share}): this collision is left out ({rule})",
                    e.field, e.message
                )
            }
        };
        out.push(Repaired {
            link: link.name.clone(),
            problem: e,
            note,
        });
    }
    out.sort_by(|a, b| a.problem.field.cmp(&b.problem.field));
    Ok(Checked {
        repairs: out,
        folded,
        empty_collisions,
    })
}
