//! The plausibility rules (`plausibility.rs`) applied to a robot: its wheels' and
//! chassis's radii of gyration against their geometry, its light wheels, a low CoM.

use nalgebra::{Point3, Vector3};

use super::mass::RigidPart;
use super::mesh;
use super::parts::{Body, Shape};
use super::plausibility::*;
use super::robot::Robot;

impl Plausibility {
    /// The report on `robot` (its wheels, chassis and visuals), the links with mass but no
    /// geometry, `without_geometry` (name and mass properties in `P`, any mass), and the
    /// chassis's heaviest link `chassis_link` (named in a chassis warning).
    pub fn assess(
        robot: &Robot,
        without_geometry: &[(String, RigidPart)],
        chassis_link: &str,
    ) -> Plausibility {
        let whole = robot.whole();
        let total_mass_kg = whole.mass_kg;
        let mut warnings = Vec::new();
        let wheels: Vec<WheelGyration> = [&robot.left, &robot.right]
            .into_iter()
            .map(|w| {
                let iw = w.axial_inertia_kgm2();
                let k = (iw / w.part.mass_kg).sqrt();
                WheelGyration {
                    link: w.link.clone(),
                    mass_kg: w.part.mass_kg,
                    axial_inertia_kgm2: iw,
                    radius_m: w.radius_m,
                    radius_of_gyration_m: k,
                    gyration_over_radius: k / w.radius_m,
                }
            })
            .collect();
        let extra_kg: f64 = wheels
            .iter()
            .map(|w| w.axial_inertia_kgm2 / (w.radius_m * w.radius_m))
            .sum();
        for w in &wheels {
            if w.gyration_over_radius > 1.0 || w.gyration_over_radius < MIN_WHEEL_GYRATION_RATIO {
                let why = if w.gyration_over_radius > 1.0 {
                    "larger than the wheel: no wheel whose mass lies within its radius has it (a ring has k = r, a solid disc 0.71 r)"
                } else {
                    "far below any wheel's (a solid disc has k = 0.71 r)"
                };
                warnings.push(format!(
                    "link '{}'.inertial.inertia: the wheel's inertia about its axle Iw = {:.4e} kg m^2 on {:.4} kg gives a radius of gyration of {:.4} m = {:.2} r (r = {:.4} m), {why}; it looks like a placeholder. Iw sets the effective mass m + 2 Iw / r^2 = {:.3} kg ({:.3} kg of it from both wheels' Iw; with solid-disc wheels it would be {:.3} kg) and the yaw term 2 l^2 Iw / r^2: it moves the feed-forward torques, eta and the critical speed",
                    w.link,
                    w.axial_inertia_kgm2,
                    w.mass_kg,
                    w.radius_of_gyration_m,
                    w.gyration_over_radius,
                    w.radius_m,
                    total_mass_kg + extra_kg,
                    extra_kg,
                    total_mass_kg + (robot.left.part.mass_kg + robot.right.part.mass_kg) * 0.5,
                ));
            }
        }
        let light_wheels = light_wheels(robot);
        warnings.extend(light_wheels.iter().map(|w| w.3.clone()));
        let light_wheels: Vec<(String, f64, f64)> = light_wheels
            .into_iter()
            .map(|(l, kg, share, _)| (l, kg, share))
            .collect();
        warnings.extend(low_com_warning(robot, chassis_link));
        let chassis = chassis_gyration(robot);
        if chassis.gyration_over_reach > 1.0
            || chassis.gyration_over_reach < MIN_CHASSIS_GYRATION_RATIO
        {
            let why = if chassis.gyration_over_reach > 1.0 {
                "larger than the farthest point of the robot's geometry from the chassis CoM: mass inside the geometry cannot have it"
            } else {
                "a small fraction of the robot's extent (a uniform box has k = its half-diagonal / 1.73)"
            };
            let p = robot.params();
            warnings.push(format!(
                "link '{chassis_link}'.inertial.inertia (the heaviest chassis link): the chassis's Izz = {:.4} kg m^2 about its CoM on {:.3} kg gives a yaw radius of gyration of {:.4} m = {:.2} of its reach {:.4} m, {why}; it looks like a placeholder. It sets the robot's yaw inertia about the axle ({:.4} kg m^2), hence the torque difference in bends, eta and the critical speed",
                chassis.yaw_inertia_kgm2,
                chassis.mass_kg,
                chassis.yaw_radius_of_gyration_m,
                chassis.gyration_over_reach,
                chassis.reach_m,
                p.yaw_inertia_about_axle_kgm2,
            ));
        }
        let mut mass_without_geometry = Vec::new();
        for (link, part) in without_geometry {
            if part.mass_kg <= MASSIVE_LINK_FRACTION * total_mass_kg {
                continue;
            }
            let rest_kg = total_mass_kg - part.mass_kg;
            let com_shift_m = if rest_kg > 0.0 {
                (part.mass_kg / rest_kg) * (part.com_m - whole.com_m).norm()
            } else {
                0.0
            };
            warnings.push(format!(
                "link '{link}'.inertial.mass: {:.3} kg ({:.1} % of the robot's {:.3} kg) on a link with neither a visual nor a collision (a dummy link?); it is counted: it moves the CoM by {:.1} mm, the static loads and the total mass",
                part.mass_kg,
                100.0 * part.mass_kg / total_mass_kg,
                total_mass_kg,
                1e3 * com_shift_m
            ));
            mass_without_geometry.push(MassWithoutGeometry {
                link: link.clone(),
                mass_kg: part.mass_kg,
                com_shift_m,
            });
        }
        Plausibility {
            total_mass_kg,
            wheels,
            chassis,
            mass_without_geometry,
            warnings,
            light_wheels,
        }
    }
}

/// A wheel's mass against a solid disc of its radius and width (where its collision is a
/// cylinder): each wheel below [`MIN_WHEEL_MASS_OF_DISC`] of it, with its link, mass (kg), share
/// and warning.
fn light_wheels(robot: &Robot) -> Vec<(String, f64, f64, String)> {
    [&robot.left, &robot.right]
        .into_iter()
        .filter_map(|w| {
            let width = w.width_m.filter(|x| x.is_finite() && *x > 0.0)?;
            let disc_kg =
                WHEEL_DENSITY_KG_PER_M3 * std::f64::consts::PI * w.radius_m * w.radius_m * width;
            let share = w.part.mass_kg / disc_kg;
            (share < MIN_WHEEL_MASS_OF_DISC).then(|| {
                let words = format!(
                    "link '{}'.inertial.mass: the wheel weighs {:.4} kg, {share:.2} of a solid disc of its size (r = {:.4} m, width {:.4} m) at {WHEEL_DENSITY_KG_PER_M3} kg/m^3 ({disc_kg:.4} kg; rule: >= {MIN_WHEEL_MASS_OF_DISC}); it looks like a placeholder. The wheel's mass is the mass behind its contact in the engine (rapier's soft contacts are stiff in proportion to it: a light wheel's contact is soft, and can creep) and part of the effective mass m + 2 Iw / r^2",
                    w.link,
                    w.part.mass_kg,
                    w.radius_m,
                    width
                );
                (w.link.clone(), w.part.mass_kg, share, words)
            })
        })
        .collect()
}

/// The whole robot's CoM height against the wheel radius: a warning below
/// [`MIN_COM_HEIGHT_OVER_RADIUS`] of it.
fn low_com_warning(robot: &Robot, chassis_link: &str) -> Option<String> {
    let p = robot.params();
    let ratio = p.com_height_m / p.wheel_radius_m;
    (ratio < MIN_COM_HEIGHT_OVER_RADIUS).then(|| {
        format!(
            "link '{chassis_link}'.inertial.origin (the heaviest chassis link): the robot's CoM is {:.1} mm above the floor, {ratio:.2} of the wheel radius {:.4} m (rule: >= {MIN_COM_HEIGHT_OVER_RADIUS}); a chassis rides above its wheels' contact, so this looks like a placeholder (a link's origin given as its CoM?). The CoM height sets the load transfer in acceleration and bends, hence the wheel loads, eta, the critical speed and tipping",
            1e3 * p.com_height_m,
            p.wheel_radius_m
        )
    })
}

/// The chassis's yaw radius of gyration against the farthest point of the robot's geometry.
fn chassis_gyration(robot: &Robot) -> ChassisGyration {
    let c = &robot.chassis;
    let outline = outline_m(robot);
    let reach_m = outline
        .iter()
        .map(|p| (p[0] - c.com_m.x).hypot(p[1] - c.com_m.y))
        .fold(0.0, f64::max);
    let izz = c.inertia_kgm2[(2, 2)];
    let k = (izz / c.mass_kg).sqrt();
    ChassisGyration {
        mass_kg: c.mass_kg,
        yaw_inertia_kgm2: izz,
        yaw_radius_of_gyration_m: k,
        reach_m,
        gyration_over_reach: if reach_m > 0.0 {
            k / reach_m
        } else {
            f64::INFINITY
        },
    }
}

/// The robot seen from above: points (x, y) in `P` of every visual (primitives by their bounding
/// box, meshes by their vertices when readable), the wheels' rims and the caster contacts, m.
fn outline_m(robot: &Robot) -> Vec<[f64; 2]> {
    let mut pts = Vec::new();
    for v in &robot.visuals {
        let offset = match v.body {
            Body::Chassis => Vector3::zeros(),
            Body::LeftWheel => robot.left.center_m,
            Body::RightWheel => robot.right.center_m,
        };
        let local: Vec<Vector3<f64>> = match &v.shape {
            Shape::Box { half_extents_m: h } => corners(*h),
            Shape::Cylinder { radius_m, length_m } | Shape::Capsule { radius_m, length_m } => {
                corners(Vector3::new(
                    *radius_m,
                    *radius_m,
                    0.5 * length_m + radius_m,
                ))
            }
            Shape::Sphere { radius_m } => corners(Vector3::repeat(*radius_m)),
            Shape::Mesh { path, scale } => mesh::vertices(path)
                .map(|vs| {
                    vs.into_iter()
                        .map(|p| p.component_mul(&Vector3::from(*scale)))
                        .collect()
                })
                .unwrap_or_default(),
            Shape::Triangles(t) => t
                .vertices
                .iter()
                .map(|p| {
                    Vector3::new(p[0] as f64, p[1] as f64, p[2] as f64).component_mul(&t.scale())
                })
                .collect(),
        };
        for p in local {
            let q = v.body_from_shape * Point3::from(p);
            pts.push([q.x + offset.x, q.y + offset.y]);
        }
    }
    for w in [&robot.left, &robot.right] {
        pts.push([w.center_m.x + w.radius_m, w.center_m.y]);
        pts.push([w.center_m.x - w.radius_m, w.center_m.y]);
    }
    for c in &robot.casters {
        let p = c.contact_m();
        pts.push([p.x, p.y]);
    }
    pts
}

fn corners(h: Vector3<f64>) -> Vec<Vector3<f64>> {
    (0..8)
        .map(|k| {
            let s = |b: usize| if k & b == 0 { -1.0 } else { 1.0 };
            Vector3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z)
        })
        .collect()
}
