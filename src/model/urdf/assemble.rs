//! A checked URDF assembled into a [`Robot`]: the wheels, the casters, the chassis folded from
//! every other link, the held joints, the support and stand-in checks, the plausibility report.

use std::collections::BTreeMap;
use std::path::PathBuf;

use nalgebra::Vector3;

use super::casters;
use super::converter::Converter;
use super::tree::{Tree, is_fixed};
use crate::error::{Error, FieldError, Result};
use crate::model::mass::{RigidPart, check_inertia};
use crate::model::mesh;
use crate::model::parts::{Body, Caster, JointNames, Wheel};
use crate::model::plausibility::Plausibility;
use crate::model::robot::Robot;

impl Converter<'_> {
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

    /// The robot: the link tree, the wheels, the robot frame at the axle, mass properties and
    /// shapes per body, the casters and the substitutions made, checked as a whole.
    pub(super) fn robot(&self, names: &JointNames) -> Result<Robot> {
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
        crate::model::limits::check_robot(self.path, &robot)?;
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
    use std::path::Path;

    use crate::model::urdf::problems::Repairs;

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
