//! Plain geometry of the recording: the extent of the run, the robot's footprint, where the
//! engine's wheels slipped, the labels worth showing.

use nalgebra::{Point3, Vector3};

use crate::model::{Body, Robot, Shape};
use crate::pipeline::RunResult;
use crate::series::Interval;
use crate::trajectory::{PathFeature, PathFeatureKind};

/// An axis-aligned rectangle in the ground plane, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Rect {
    /// Smallest x, m.
    pub x_min_m: f64,
    /// Largest x, m.
    pub x_max_m: f64,
    /// Smallest y, m.
    pub y_min_m: f64,
    /// Largest y, m.
    pub y_max_m: f64,
}

impl Rect {
    /// The smallest rectangle holding `points` (`None` when there are none).
    pub(super) fn around(points: impl IntoIterator<Item = [f64; 2]>) -> Option<Rect> {
        let mut r: Option<Rect> = None;
        for [x, y] in points {
            let g = r.get_or_insert(Rect {
                x_min_m: x,
                x_max_m: x,
                y_min_m: y,
                y_max_m: y,
            });
            g.x_min_m = g.x_min_m.min(x);
            g.x_max_m = g.x_max_m.max(x);
            g.y_min_m = g.y_min_m.min(y);
            g.y_max_m = g.y_max_m.max(y);
        }
        r
    }

    /// Grown by `margin_m` on every side, then to at least `min_side_m` along each axis.
    pub(super) fn padded(self, margin_m: f64, min_side_m: f64) -> Rect {
        let grow = |lo: f64, hi: f64| {
            let (lo, hi) = (lo - margin_m, hi + margin_m);
            let extra = 0.5 * (min_side_m - (hi - lo)).max(0.0);
            (lo - extra, hi + extra)
        };
        let (x_min_m, x_max_m) = grow(self.x_min_m, self.x_max_m);
        let (y_min_m, y_max_m) = grow(self.y_min_m, self.y_max_m);
        Rect {
            x_min_m,
            x_max_m,
            y_min_m,
            y_max_m,
        }
    }

    /// Centre, m.
    pub(super) fn center_m(&self) -> [f64; 2] {
        [
            0.5 * (self.x_min_m + self.x_max_m),
            0.5 * (self.y_min_m + self.y_max_m),
        ]
    }

    /// The longer side, m.
    pub(super) fn size_m(&self) -> f64 {
        (self.x_max_m - self.x_min_m).max(self.y_max_m - self.y_min_m)
    }
}

/// Where the run happens: the reference path and the engine's track, with the robot's reach.
pub(super) fn run_extent(res: &RunResult) -> Rect {
    let reach_m = footprint(&res.scenario.robot).size_m();
    let pts = res
        .analytic
        .reference
        .samples
        .iter()
        .map(|s| [s.x_m, s.y_m])
        .chain(
            res.engine
                .steps
                .iter()
                .map(|s| [s.position_m[0], s.position_m[1]]),
        );
    Rect::around(pts)
        .unwrap_or(Rect {
            x_min_m: 0.0,
            x_max_m: 0.0,
            y_min_m: 0.0,
            y_max_m: 0.0,
        })
        .padded(reach_m, 4.0 * reach_m)
}

/// The robot's outline seen from above, in the chassis frame `P` (x forward, y left), m: the
/// chassis primitives and the wheels.
pub(super) fn footprint(robot: &Robot) -> Rect {
    let mut pts: Vec<[f64; 2]> = Vec::new();
    for v in robot.visuals.iter().filter(|v| v.body == Body::Chassis) {
        let c = v.body_from_shape.translation.vector;
        match v.shape {
            Shape::Box { half_extents_m: h } => {
                for sx in [-1.0, 1.0] {
                    for sy in [-1.0, 1.0] {
                        for sz in [-1.0, 1.0] {
                            let p = v.body_from_shape * Point3::new(sx * h.x, sy * h.y, sz * h.z);
                            pts.push([p.x, p.y]);
                        }
                    }
                }
            }
            Shape::Cylinder { radius_m, .. }
            | Shape::Sphere { radius_m }
            | Shape::Capsule { radius_m, .. } => {
                pts.push([c.x - radius_m, c.y - radius_m]);
                pts.push([c.x + radius_m, c.y + radius_m]);
            }
            Shape::Triangles(ref mesh) => {
                for p in &mesh.vertices {
                    let local =
                        Point3::from(Vector3::from(p.map(f64::from)).component_mul(&mesh.scale()));
                    let q = v.body_from_shape * local;
                    pts.push([q.x, q.y]);
                }
            }
            Shape::Mesh { .. } => {}
        }
    }
    for w in [&robot.left, &robot.right] {
        pts.push([w.center_m.x - w.radius_m, w.center_m.y]);
        pts.push([w.center_m.x + w.radius_m, w.center_m.y]);
    }
    Rect::around(pts).unwrap_or(Rect {
        x_min_m: -0.1,
        x_max_m: 0.1,
        y_min_m: -0.1,
        y_max_m: 0.1,
    })
}

/// The footprint's outline (closed) and a heading tick, in the world, at pose (x, y, θ).
pub(super) fn footprint_outline(
    fp: &Rect,
    x_m: f64,
    y_m: f64,
    theta_rad: f64,
) -> Vec<Vec<[f64; 2]>> {
    let (c, s) = (theta_rad.cos(), theta_rad.sin());
    let at = |px: f64, py: f64| [x_m + c * px - s * py, y_m + s * px + c * py];
    let outline = vec![
        at(fp.x_min_m, fp.y_min_m),
        at(fp.x_max_m, fp.y_min_m),
        at(fp.x_max_m, fp.y_max_m),
        at(fp.x_min_m, fp.y_max_m),
        at(fp.x_min_m, fp.y_min_m),
    ];
    let heading = vec![at(0.0, 0.0), at(fp.x_max_m.max(0.05), 0.0)];
    vec![outline, heading]
}

/// Per time of `times_s` (ascending), whether it lies inside one of `intervals` (sorted,
/// disjoint: the comparison's engine slip intervals, above the threshold for at least
/// `slip.min_duration_s`).
pub(super) fn in_intervals(times_s: &[f64], intervals: &[Interval]) -> Vec<bool> {
    let mut next = 0;
    times_s
        .iter()
        .map(|&t| {
            while next < intervals.len() && intervals[next].end_s < t {
                next += 1;
            }
            intervals.get(next).is_some_and(|i| i.start_s <= t)
        })
        .collect()
}

/// A label worth showing: an inflexion or a curvature extremum (features at one place merge,
/// the first one's label leads).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Label {
    /// Position, m.
    pub xy_m: [f64; 2],
    /// Short text (`I1`, `E2 ρ=0.42 m`).
    pub text: String,
}

/// Distance below which two marked points count as one place, m.
const SAME_PLACE_M: f64 = 0.01;

/// The labels of inflexions and curvature extrema, one per place, short.
pub(super) fn labels(features: &[PathFeature]) -> Vec<Label> {
    let mut out: Vec<Label> = Vec::new();
    for f in features.iter().filter(|f| {
        matches!(
            f.kind,
            PathFeatureKind::Inflexion | PathFeatureKind::CurvatureExtremum
        )
    }) {
        let xy = [f.x_m, f.y_m];
        let same = |l: &Label| (l.xy_m[0] - xy[0]).hypot(l.xy_m[1] - xy[1]) < SAME_PLACE_M;
        let text = match (f.kind, f.radius_m) {
            (PathFeatureKind::CurvatureExtremum, Some(r)) => format!("{} ρ={r:.2} m", f.label),
            _ => f.label.clone(),
        };
        match out.iter_mut().find(|l| same(l)) {
            Some(l) => l.text = format!("{} · {text}", l.text),
            None => out.push(Label { xy_m: xy, text }),
        }
    }
    out
}

/// Green (η = 0) through yellow to red (η ≥ 1), sRGB.
pub(super) fn eta_rgb(eta: f64) -> [u8; 3] {
    let e = eta.clamp(0.0, 1.0) as f32;
    let (r, g) = if e < 0.5 {
        (2.0 * e, 1.0)
    } else {
        (1.0, 2.0 - 2.0 * e)
    };
    [(r * 255.0) as u8, (g * 200.0) as u8, 40]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn padding_reaches_the_minimum_side() {
        let r = Rect::around([[0.0, 0.0], [2.0, 0.0]])
            .unwrap()
            .padded(0.5, 2.0);
        assert_eq!((r.x_min_m, r.x_max_m), (-0.5, 2.5));
        assert_eq!((r.y_min_m, r.y_max_m), (-1.0, 1.0));
    }

    #[test]
    fn interval_membership_is_closed() {
        let iv = [
            Interval {
                start_s: 1.0,
                end_s: 2.0,
            },
            Interval {
                start_s: 3.0,
                end_s: 3.0,
            },
        ];
        assert_eq!(
            in_intervals(&[0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5], &iv),
            [false, true, true, true, false, true, false]
        );
    }

    fn feature(kind: PathFeatureKind, label: &str, x_m: f64, radius_m: Option<f64>) -> PathFeature {
        PathFeature {
            kind,
            label: label.into(),
            s_m: x_m,
            t_s: x_m,
            x_m,
            y_m: 0.0,
            radius_m,
            kappa_1pm: radius_m.map_or(0.0, |r| 1.0 / r),
            heading_rate_sign_change: kind == PathFeatureKind::Inflexion,
        }
    }

    #[test]
    fn labels_only_at_inflexions_and_extrema_one_per_place() {
        use PathFeatureKind::*;
        let feats = [
            feature(Waypoint, "B1", 0.0, Some(2.0)),
            feature(Knot, "K1", 1.0, Some(0.5)),
            feature(CurvatureExtremum, "E1", 1.0, Some(0.5)),
            feature(Inflexion, "I1", 2.0, None),
            feature(CurvatureExtremum, "E2", 3.0, Some(0.416)),
        ];
        let got: Vec<String> = labels(&feats).into_iter().map(|l| l.text).collect();
        assert_eq!(got, ["E1 ρ=0.50 m", "I1", "E2 ρ=0.42 m"]);
        let twice = [
            feature(Inflexion, "I1", 2.0, None),
            feature(CurvatureExtremum, "E1", 2.0, Some(1.0)),
        ];
        let got: Vec<String> = labels(&twice).into_iter().map(|l| l.text).collect();
        assert_eq!(got, ["I1 · E1 ρ=1.00 m"]);
    }

    #[test]
    fn eta_colour_runs_green_to_red() {
        assert_eq!(eta_rgb(0.0), [0, 200, 40]);
        assert_eq!(eta_rgb(1.5), [255, 0, 40]);
    }
}
