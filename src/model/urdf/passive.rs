//! Passive joints between the chassis and a driven wheel (a prismatic wheel drop, a suspension
//! link, a revolute rocker), and where both sides hold them.
//!
//! **The rule.** A real robot stands on its wheels and its chassis's supports at once: springs
//! push a wheel drop or a suspension out until the wheel meets the floor. So when, with the
//! passive joints at zero, a part of the chassis (a caster) reaches below the wheels' ground
//! plane, each wheel's passive joint nearest the wheel is moved, within its limits, until the
//! wheel's lowest point comes down to the lowest point of the chassis; otherwise the passive
//! joints are held at zero. Either way the position is stated as a substitution. Without limits
//! in the file (`lower = upper`, or infinite), a prismatic joint may move by one wheel radius
//! and a revolute one by 90°.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Point3};

use super::converter::Converter;
use super::tree::{Positions, Tree, iso, motion};
use super::wheels::round_radius;
use crate::model::parts::Body;

/// Supports within this of the wheels' plane rest on it, m (as in `casters`).
const LEVEL_M: f64 = 1e-3;

fn is_passive(j: &urdf_rs::Joint) -> bool {
    matches!(
        j.joint_type,
        urdf_rs::JointType::Prismatic | urdf_rs::JointType::Revolute
    )
}

/// A position in words: mm for a prismatic joint, degrees for a revolute one.
fn amount(j: &urdf_rs::Joint, q: f64) -> String {
    match j.joint_type {
        urdf_rs::JointType::Prismatic => format!("{:+.2} mm", 1e3 * q),
        _ => format!("{:+.2} deg", q.to_degrees()),
    }
}

/// The range a passive joint may move in: its limits, or the default range without them.
fn range(j: &urdf_rs::Joint, wheel_radius_m: f64) -> ([f64; 2], bool) {
    let (lo, hi) = (j.limit.lower, j.limit.upper);
    if lo.is_finite() && hi.is_finite() && lo < hi {
        return ([lo, hi], true);
    }
    let r = match j.joint_type {
        urdf_rs::JointType::Prismatic => wheel_radius_m,
        _ => std::f64::consts::FRAC_PI_2,
    };
    ([-r, r], false)
}

impl Converter<'_> {
    /// Where the passive joints between the chassis and the wheels `[left, right]` are held
    /// (by the rule in the module doc), given the tree at zero, and the statement of each.
    pub(super) fn hold_passive(
        &self,
        tree: &Tree<'_>,
        wheels: [&urdf_rs::Joint; 2],
    ) -> (Positions, Vec<String>) {
        let mut positions = Positions::new();
        let passive: Vec<Vec<&urdf_rs::Joint>> = wheels
            .iter()
            .map(|w| {
                tree.path_to(w.child.link.as_str())
                    .into_iter()
                    .filter(|j| is_passive(j))
                    .collect()
            })
            .collect();
        if passive.iter().all(|p| p.is_empty()) {
            return (positions, Vec::new());
        }
        let radius = |w: &urdf_rs::Joint| round_radius(tree.links[w.child.link.as_str()]);
        let bottom = |w: &urdf_rs::Joint| {
            tree.root_from_link[w.child.link.as_str()].translation.z - radius(w).unwrap_or(0.0)
        };
        let ground = 0.5 * (bottom(wheels[0]) + bottom(wheels[1]));
        let lowest = self.chassis_lowest(tree, wheels, &passive);
        let mut notes = Vec::new();
        for (w, chain) in wheels.iter().zip(&passive) {
            let side = if std::ptr::eq(*w, wheels[0]) {
                "left"
            } else {
                "right"
            };
            let r = radius(w).unwrap_or(0.0);
            // The passive joint nearest the wheel that moves it up or down.
            let solve = lowest
                .as_ref()
                .filter(|(z, _)| *z < ground - LEVEL_M)
                .and_then(|(z, _)| {
                    chain.iter().rev().find_map(|j| {
                        let height = |q: f64| self.wheel_bottom_with(tree, w, j, q, r);
                        let ([lo, hi], _) = range(j, r);
                        let step = 1e-3 * (hi - lo);
                        ((height(step) - height(0.0)).abs() > 1e-12
                            || (height(-step) - height(0.0)).abs() > 1e-12)
                            .then(|| (*j, solve_height(height, *z, [lo, hi])))
                    })
                });
            for j in chain {
                let ([lo, hi], limited) = range(j, r);
                let limits = if limited {
                    format!("limits [{}, {}]", amount(j, lo), amount(j, hi))
                } else {
                    format!(
                        "no limits in the file: taken as [{}, {}]",
                        amount(j, lo),
                        amount(j, hi)
                    )
                };
                let head = format!(
                    "joint '{}' ({:?}) between the chassis and the {side} wheel '{}'",
                    j.name, j.joint_type, w.name
                );
                let rides = format!("link '{}' rides with the chassis", j.child.link);
                match solve {
                    Some((s, q)) if s.name == j.name => {
                        let (z, link) = lowest.as_ref().expect("solved against the lowest point");
                        positions.insert(j.name.clone(), q);
                        let reached = self.wheel_bottom_with(tree, w, j, q, r) - z;
                        let how = if reached.abs() <= 1e-6 {
                            format!(
                                "where the wheel comes down to the chassis's lowest point (link '{link}', {:.2} mm below the wheels' plane with the joint at zero), as its spring would push it",
                                1e3 * (ground - z)
                            )
                        } else {
                            format!(
                                "at its limit: the wheel stops {:.2} mm above the chassis's lowest point (link '{link}')",
                                1e3 * reached
                            )
                        };
                        notes.push(format!("{head}: held at {} ({limits}), {how}; {rides}", amount(j, q)));
                    }
                    _ => notes.push(format!(
                        "{head}: held at zero ({limits}): no part of the chassis reaches below the wheels' ground plane there; {rides}"
                    )),
                }
            }
        }
        (positions, notes)
    }

    /// The lowest point of every collision of the chassis (the links not below a wheel joint nor
    /// between the chassis and a wheel) and its link, with the joints at zero.
    fn chassis_lowest(
        &self,
        tree: &Tree<'_>,
        wheels: [&urdf_rs::Joint; 2],
        passive: &[Vec<&urdf_rs::Joint>],
    ) -> Option<(f64, String)> {
        let mut body_of: BTreeMap<&str, Body> =
            tree.links.keys().map(|l| (*l, Body::Chassis)).collect();
        for w in wheels {
            for l in tree.subtree(w.child.link.as_str(), &self.urdf.joints) {
                body_of.insert(l, Body::LeftWheel);
            }
        }
        let between: Vec<&str> = passive
            .iter()
            .flatten()
            .map(|j| j.child.link.as_str())
            .collect();
        let mut quiet = Vec::new();
        tree.links
            .keys()
            .filter(|l| body_of[*l] == Body::Chassis && !between.contains(l))
            .filter_map(|l| {
                let low = self.detectable_lowest(l, tree, &mut quiet).ok().flatten()?;
                Some((low.z_m, l.to_string()))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// The lowest point of wheel `w` (radius `r`) with the passive joint `j` at `q`, the others
    /// at zero, in the root frame, m.
    fn wheel_bottom_with(
        &self,
        tree: &Tree<'_>,
        w: &urdf_rs::Joint,
        j: &urdf_rs::Joint,
        q: f64,
        r: f64,
    ) -> f64 {
        let child_from_wheel: Isometry3<f64> = tree.root_from_link[j.child.link.as_str()].inverse()
            * tree.root_from_link[w.child.link.as_str()];
        let at = tree.root_from_link[j.parent.link.as_str()]
            * iso(&j.origin)
            * motion(j, q)
            * child_from_wheel;
        (at * Point3::origin()).z - r
    }
}

/// The position in `[lo, hi]` nearest zero where `height(q) = target`, or the position that
/// comes nearest it when none reaches it (an end of the range for a monotone joint).
fn solve_height(height: impl Fn(f64) -> f64, target: f64, [lo, hi]: [f64; 2]) -> f64 {
    const SAMPLES: usize = 256;
    let f = |q: f64| height(q) - target;
    let start = 0.0_f64.clamp(lo, hi);
    let mut nearest = (f(start).abs(), start);
    let mut roots = Vec::new();
    // Walk out from the start both ways; the first sign change on each side is bisected.
    for end in [hi, lo] {
        let mut prev = start;
        for k in 1..=SAMPLES {
            let q = start + (end - start) * k as f64 / SAMPLES as f64;
            if f(q).abs() < nearest.0 {
                nearest = (f(q).abs(), q);
            }
            if f(prev) * f(q) <= 0.0 {
                let (mut a, mut b) = (prev, q);
                for _ in 0..100 {
                    let m = 0.5 * (a + b);
                    if f(a) * f(m) <= 0.0 {
                        b = m;
                    } else {
                        a = m;
                    }
                }
                roots.push(0.5 * (a + b));
                break;
            }
            prev = q;
        }
    }
    roots
        .into_iter()
        .min_by(|a, b| a.abs().total_cmp(&b.abs()))
        .unwrap_or(nearest.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_height_is_reached_nearest_zero_or_the_range_ends_nearest_it() {
        // A rocker: height 0.05 sin(q); 2.25 mm down is reached at -2.58 deg.
        let q = solve_height(|q| 0.05 * q.sin(), -0.00225, [-0.1, 0.1]);
        assert!((q - (-0.00225_f64 / 0.05).asin()).abs() < 1e-12, "{q}");
        // Out of reach: the end of the range that comes nearest.
        assert_eq!(solve_height(|q| -q, -0.05, [0.0, 0.03]), 0.03);
        // Two crossings: the one nearer zero.
        let q = solve_height(|q| q * q, 0.01, [-0.3, 0.2]);
        assert!((q.abs() - 0.1).abs() < 1e-12, "{q}");
    }
}
