//! Mass properties of rigid parts and their composition.

use nalgebra::{Matrix3, Vector3};

/// Mass properties of a rigid part, expressed in the robot frame `P`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidPart {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass in `P`, m.
    pub com_m: Vector3<f64>,
    /// Inertia tensor about the centre of mass, axes of `P`, kg m².
    pub inertia_kgm2: Matrix3<f64>,
}

impl RigidPart {
    /// A part with no mass.
    pub const EMPTY: RigidPart = RigidPart {
        mass_kg: 0.0,
        com_m: Vector3::new(0.0, 0.0, 0.0),
        inertia_kgm2: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// A point mass at `com_m`.
    pub fn point(mass_kg: f64, com_m: Vector3<f64>) -> Self {
        RigidPart {
            mass_kg,
            com_m,
            inertia_kgm2: Matrix3::zeros(),
        }
    }

    /// Inertia tensor of this part about the point `p_m` (parallel-axis theorem), kg m².
    pub fn inertia_about(&self, p_m: &Vector3<f64>) -> Matrix3<f64> {
        let r = self.com_m - p_m;
        self.inertia_kgm2
            + self.mass_kg * (Matrix3::identity() * r.norm_squared() - r * r.transpose())
    }

    /// The rigid union of several parts. An empty list (or parts of zero total mass) gives
    /// [`RigidPart::EMPTY`].
    pub fn combine<'a>(parts: impl IntoIterator<Item = &'a RigidPart>) -> RigidPart {
        let parts: Vec<&RigidPart> = parts.into_iter().collect();
        let mass_kg: f64 = parts.iter().map(|p| p.mass_kg).sum();
        if mass_kg <= 0.0 {
            return RigidPart::EMPTY;
        }
        let com_m = parts
            .iter()
            .fold(Vector3::zeros(), |acc, p| acc + p.com_m * p.mass_kg)
            / mass_kg;
        let inertia_kgm2 = parts
            .iter()
            .fold(Matrix3::zeros(), |acc, p| acc + p.inertia_about(&com_m));
        RigidPart {
            mass_kg,
            com_m,
            inertia_kgm2,
        }
    }
}

impl RigidPart {
    /// This part with `others` (rigidly inside it) taken out: the inverse of
    /// [`RigidPart::combine`], so `combine([self.without(o), o...]) == self` up to rounding.
    pub fn without<'a>(&self, others: impl IntoIterator<Item = &'a RigidPart>) -> RigidPart {
        let others: Vec<&RigidPart> = others.into_iter().collect();
        let mass_kg = self.mass_kg - others.iter().map(|p| p.mass_kg).sum::<f64>();
        let com_m = (self.com_m * self.mass_kg
            - others
                .iter()
                .fold(Vector3::zeros(), |acc, p| acc + p.com_m * p.mass_kg))
            / mass_kg;
        let inertia_kgm2 = others.iter().fold(self.inertia_about(&com_m), |acc, p| {
            acc - p.inertia_about(&com_m)
        });
        RigidPart {
            mass_kg,
            com_m,
            inertia_kgm2,
        }
    }
}

/// Checks that a symmetric inertia tensor is physically valid: finite, positive-definite and
/// satisfying the triangle inequalities of its principal moments.
///
/// Returns a description of the first violation.
pub(super) fn check_inertia(inertia: &Matrix3<f64>) -> Result<(), String> {
    if inertia.iter().any(|v| !v.is_finite()) {
        return Err("inertia has a non-finite element".into());
    }
    let eig = inertia.symmetric_eigen().eigenvalues;
    let mut p = [eig[0], eig[1], eig[2]];
    p.sort_by(f64::total_cmp);
    if p[0] <= 0.0 {
        return Err(format!(
            "inertia is not positive-definite (principal moments {:.4e}, {:.4e}, {:.4e} kg m^2)",
            p[0], p[1], p[2]
        ));
    }
    if p[0] + p[1] < p[2] * (1.0 - 1e-9) {
        return Err(format!(
            "principal moments {:.4e}, {:.4e}, {:.4e} kg m^2 violate the triangle inequality",
            p[0], p[1], p[2]
        ));
    }
    Ok(())
}
