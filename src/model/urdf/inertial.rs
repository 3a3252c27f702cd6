//! Mass properties: each link's `<inertial>` checked and moved into the robot frame `P`,
//! gathered per rigid body.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Matrix3, Vector3};

use super::converter::Converter;
use super::problems::finite_pose;
use super::tree::{Tree, iso};
use crate::error::Result;
use crate::model::mass::{RigidPart, check_inertia};
use crate::model::parts::Body;

impl Converter<'_> {
    /// The mass properties of every link in `P` (`origin` in the root frame), per body, in link
    /// order.
    pub(super) fn parts(
        &self,
        tree: &Tree<'_>,
        body_of: &BTreeMap<&str, Body>,
        origin: Vector3<f64>,
    ) -> Result<BTreeMap<Body, Vec<RigidPart>>> {
        let mut parts: BTreeMap<Body, Vec<RigidPart>> = BTreeMap::new();
        for (name, link) in &tree.links {
            let root_from = tree.root_from_link[name];
            parts
                .entry(body_of[name])
                .or_default()
                .push(self.inertial_part(name, link, &root_from, origin)?);
        }
        Ok(parts)
    }

    fn inertial_part(
        &self,
        name: &str,
        link: &urdf_rs::Link,
        root_from: &Isometry3<f64>,
        origin: Vector3<f64>,
    ) -> Result<RigidPart> {
        let inertial = &link.inertial;
        let field = format!("link '{name}'.inertial");
        let m = inertial.mass.value;
        if !m.is_finite() || m < 0.0 {
            return Err(self.err(
                format!("{field}.mass"),
                format!("mass must be >= 0 kg, got {m}"),
            ));
        }
        if !finite_pose(&inertial.origin) {
            return Err(self.err(format!("{field}.origin"), "non-finite number"));
        }
        let i = &inertial.inertia;
        let tensor = Matrix3::new(
            i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
        );
        // A zero tensor is a light link repaired to a point mass (`problems`), which already
        // refused every other invalid inertia but those of links fixed to another, judged
        // with the body they fold into (`Converter::check_folded`).
        let folded = self.folded.iter().any(|f| f.link == name);
        if m > 0.0 && tensor != Matrix3::zeros() && !folded {
            check_inertia(&tensor).map_err(|e| self.err(format!("{field}.inertia"), e))?;
        }
        let frame = root_from * iso(&inertial.origin);
        let rot = frame.rotation.to_rotation_matrix();
        Ok(RigidPart {
            mass_kg: m,
            com_m: frame.translation.vector - origin,
            inertia_kgm2: rot.matrix() * tensor * rot.matrix().transpose(),
        })
    }
}
