//! A plausibility report on a robot's mass numbers: each wheel's and the chassis's radius of
//! gyration against its geometry, links with mass but no geometry, the total mass, and a
//! warning wherever a number looks like a placeholder, with the number that gives it away and
//! the figures it moves.
//!
//! The rules (mass cannot lie outside the geometry that holds it):
//! - a wheel's radius of gyration about its axle, k = √(Iw / m), is at most its radius r (a
//!   ring); below [`MIN_WHEEL_GYRATION_RATIO`] r the wheel is too light in rotation for any
//!   wheel (a solid disc has 0.71 r);
//! - the chassis's yaw radius of gyration about its own CoM is at most the distance from that CoM
//!   to the farthest point of the robot's drawn geometry seen from above (visuals, wheels,
//!   caster contacts); below [`MIN_CHASSIS_GYRATION_RATIO`] of it, a placeholder;
//! - a link heavier than [`MASSIVE_LINK_FRACTION`] of the robot with neither a visual nor a
//!   collision is named with how far it moves the CoM;
//! - a wheel lighter than [`MIN_WHEEL_MASS_OF_DISC`] of a solid disc of its radius and width
//!   (its collision cylinder) at [`WHEEL_DENSITY_KG_PER_M3`] is a placeholder mass (a hub, a
//!   tyre and a motor's rotor weigh more);
//! - a whole-robot CoM lower than [`MIN_COM_HEIGHT_OVER_RADIUS`] of the wheel radius above the
//!   floor is a placeholder CoM (a chassis rides above its wheels' contact: such a CoM is
//!   usually a link's origin given as its CoM).
//!
//! This file holds the report, its thresholds and its words; `assess.rs` applies the rules to a
//! [`Robot`](super::Robot).

/// Below this share of its radius a wheel's radius of gyration about the axle is a placeholder.
pub const MIN_WHEEL_GYRATION_RATIO: f64 = 0.2;
/// Below this share of its reach the chassis's yaw radius of gyration is a placeholder.
pub const MIN_CHASSIS_GYRATION_RATIO: f64 = 0.1;
/// A link without geometry heavier than this share of the robot's mass is named.
pub const MASSIVE_LINK_FRACTION: f64 = 0.01;
/// The density of the solid disc a wheel's mass is compared with, kg/m³: the plastics of hubs and
/// the lighter foams of tyres (rubber is 1100 to 1500).
pub const WHEEL_DENSITY_KG_PER_M3: f64 = 1000.0;
/// Below this share of a solid disc of its size at [`WHEEL_DENSITY_KG_PER_M3`], a wheel's mass is
/// a placeholder (measured on published robots: TurtleBot 3 0.46, a 0.01 kg Create 2 wheel 0.1).
pub const MIN_WHEEL_MASS_OF_DISC: f64 = 0.15;
/// Below this share of the wheel radius above the floor, the whole robot's CoM is a placeholder.
pub const MIN_COM_HEIGHT_OVER_RADIUS: f64 = 0.5;

/// One wheel's numbers against its geometry.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct WheelGyration {
    /// The wheel's link.
    pub link: String,
    /// Its mass, kg.
    pub mass_kg: f64,
    /// Its inertia about the axle Iw, kg m².
    pub axial_inertia_kgm2: f64,
    /// Its rolling radius r, m.
    pub radius_m: f64,
    /// √(Iw / m), m.
    pub radius_of_gyration_m: f64,
    /// The radius of gyration over the radius (≤ 1 for any wheel).
    pub gyration_over_radius: f64,
}

/// The chassis's yaw numbers against the robot's extent.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct ChassisGyration {
    /// The chassis's mass (every link not below a wheel joint), kg.
    pub mass_kg: f64,
    /// Its yaw inertia about its own CoM, kg m².
    pub yaw_inertia_kgm2: f64,
    /// √(Izz / m), m.
    pub yaw_radius_of_gyration_m: f64,
    /// The horizontal distance from the chassis CoM to the farthest point of the robot's
    /// geometry (visuals, wheels, caster contacts), m.
    pub reach_m: f64,
    /// The radius of gyration over the reach (≤ 1 for mass inside the geometry).
    pub gyration_over_reach: f64,
}

/// A link with mass and neither a visual nor a collision.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct MassWithoutGeometry {
    /// The link.
    pub link: String,
    /// Its mass, kg.
    pub mass_kg: f64,
    /// How far it moves the robot's CoM (the CoM with it minus the CoM without it), m.
    pub com_shift_m: f64,
}

/// The plausibility report of a robot's mass numbers.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct Plausibility {
    /// Total mass of the robot as the URDF gives it, kg.
    pub total_mass_kg: f64,
    /// Left, then right.
    pub wheels: Vec<WheelGyration>,
    /// The chassis.
    pub chassis: ChassisGyration,
    /// Links heavier than [`MASSIVE_LINK_FRACTION`] of the robot without geometry.
    pub mass_without_geometry: Vec<MassWithoutGeometry>,
    /// Numbers that look like placeholders: the number, the rule it breaks, what it moves.
    pub warnings: Vec<String>,
    /// The wheels lighter than [`MIN_WHEEL_MASS_OF_DISC`] of a solid disc of their size: link,
    /// mass (kg), share of the disc.
    pub light_wheels: Vec<(String, f64, f64)>,
}

impl Plausibility {
    /// in words (`'left_wheel' 0.0100 kg, 0.10 of a solid disc of its size`), if any.
    pub fn placeholder_wheels(&self) -> Option<String> {
        let light: Vec<String> = self
            .light_wheels
            .iter()
            .map(|(link, kg, share)| {
                format!("'{link}' {kg:.4} kg, {share:.2} of a solid disc of its size")
            })
            .collect();
        (!light.is_empty()).then(|| {
            format!(
                "{} (plausibility: below {MIN_WHEEL_MASS_OF_DISC} of a solid disc at {WHEEL_DENSITY_KG_PER_M3} kg/m^3)",
                light.join(", ")
            )
        })
    }

    /// The report as indented lines for `cosim inspect` and the reports.
    pub fn lines(&self) -> Vec<String> {
        let mut o = vec![format!("total mass {:.3} kg", self.total_mass_kg)];
        for w in &self.wheels {
            o.push(format!(
                "wheel '{}': radius of gyration about the axle {:.4} m = {:.2} of its radius {:.4} m (rule: <= 1, >= {MIN_WHEEL_GYRATION_RATIO})",
                w.link, w.radius_of_gyration_m, w.gyration_over_radius, w.radius_m
            ));
        }
        let c = &self.chassis;
        o.push(format!(
            "chassis: yaw radius of gyration {:.4} m = {:.2} of its reach {:.4} m (rule: <= 1, >= {MIN_CHASSIS_GYRATION_RATIO})",
            c.yaw_radius_of_gyration_m, c.gyration_over_reach, c.reach_m
        ));
        for m in &self.mass_without_geometry {
            o.push(format!(
                "link '{}': {:.3} kg without geometry",
                m.link, m.mass_kg
            ));
        }
        o.extend(self.warnings.iter().map(|w| format!("warning: {w}")));
        o
    }
}
