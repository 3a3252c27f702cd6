//! Marked points of a path: waypoints, knots, true inflexion points (κ changes sign) and
//! curvature extrema (local minima of the radius ρ = 1/|κ|).

use serde::Serialize;

use super::path::NurbsPath;
use super::sample::Reference;

/// What a marked point is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum PathFeatureKind {
    /// An interpolated waypoint (the paper's B_i).
    Waypoint,
    /// An interior knot: dκ/ds (cubic) or κ (quadratic) jumps there.
    Knot,
    /// κ changes sign: the heading rate passes through zero.
    Inflexion,
    /// A local maximum of |κ| (a local minimum of the radius).
    CurvatureExtremum,
}

/// One marked point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PathFeature {
    /// What it is.
    pub kind: PathFeatureKind,
    /// A label (`B3`, `K2`, `I1`, `E4`).
    pub label: String,
    /// Arc length, m.
    pub s_m: f64,
    /// Time the reference reaches it, s.
    pub t_s: f64,
    /// Position, m.
    pub x_m: f64,
    /// Position, m.
    pub y_m: f64,
    /// Radius of curvature, m (`None` where κ = 0).
    pub radius_m: Option<f64>,
    /// Signed curvature, 1/m.
    pub kappa_1pm: f64,
    /// Whether the heading rate changes sign here.
    pub heading_rate_sign_change: bool,
}

const SCAN_PER_SPAN: usize = 64;
/// |κ| below this is treated as straight, 1/m.
const STRAIGHT_1PM: f64 = 1e-9;

fn kappa(path: &NurbsPath, u: f64) -> f64 {
    path.point_at_parameter(u).curvature_1pm
}

/// All marked points of the reference's path, sorted by arc length then kind. Empty for a spin.
pub fn find_features(reference: &Reference) -> Vec<PathFeature> {
    let Some(path) = &reference.path else {
        return Vec::new();
    };
    let make = |kind: PathFeatureKind, label: String, u: f64| {
        let g = path.point_at_parameter(u);
        let s = path.arc_length_at(u);
        PathFeature {
            kind,
            label,
            s_m: s,
            t_s: reference.profile.time_at(s),
            x_m: g.position_m[0],
            y_m: g.position_m[1],
            radius_m: (g.curvature_1pm.abs() > STRAIGHT_1PM).then(|| 1.0 / g.curvature_1pm.abs()),
            kappa_1pm: g.curvature_1pm,
            heading_rate_sign_change: kind == PathFeatureKind::Inflexion,
        }
    };
    let knots = path.knots();
    let grid = scan_grid(&knots);
    let ks: Vec<f64> = grid.iter().map(|u| kappa(path, *u)).collect();
    let found = [
        (
            PathFeatureKind::Waypoint,
            "B",
            waypoint_parameters(&reference.spec.points_m),
        ),
        (
            PathFeatureKind::Knot,
            "K",
            knots[1..knots.len() - 1].to_vec(),
        ),
        (
            PathFeatureKind::Inflexion,
            "I",
            inflexion_parameters(path, &grid, &ks),
        ),
        (
            PathFeatureKind::CurvatureExtremum,
            "E",
            extremum_parameters(path, &grid, &ks),
        ),
    ];
    let mut out: Vec<PathFeature> = found
        .into_iter()
        .flat_map(|(kind, prefix, us)| {
            us.into_iter()
                .enumerate()
                .map(|(i, u)| make(kind, format!("{prefix}{}", i + 1), u))
                .collect::<Vec<_>>()
        })
        .collect();
    out.sort_by(|a, b| a.s_m.total_cmp(&b.s_m).then(a.kind.cmp(&b.kind)));
    out
}

/// The waypoints' chord-length parameters: the first at 0, each next one further by its chord
/// over the polygon's length.
fn waypoint_parameters(points_m: &[[f64; 2]]) -> Vec<f64> {
    let chords: Vec<f64> = points_m
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .collect();
    let total: f64 = chords.iter().sum();
    let mut acc = 0.0;
    let mut out = Vec::with_capacity(points_m.len());
    for i in 0..points_m.len() {
        if i > 0 {
            acc += chords[i - 1];
        }
        out.push(acc / total);
    }
    out
}

/// The scan parameters: [`SCAN_PER_SPAN`] evenly spaced in each knot span, then 1.
fn scan_grid(knots: &[f64]) -> Vec<f64> {
    let mut grid = Vec::new();
    for w in knots.windows(2) {
        for k in 0..SCAN_PER_SPAN {
            grid.push(w[0] + (w[1] - w[0]) * k as f64 / SCAN_PER_SPAN as f64);
        }
    }
    grid.push(1.0);
    grid
}

/// Where κ changes sign between two successive non-straight scan points (`ks` is κ on `grid`),
/// each bisected to 1e-15 in the parameter.
fn inflexion_parameters(path: &NurbsPath, grid: &[f64], ks: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    let mut last_nonzero: Option<usize> = None;
    for i in 0..grid.len() {
        if ks[i].abs() < STRAIGHT_1PM {
            continue;
        }
        if let Some(j) = last_nonzero
            && ks[j].signum() != ks[i].signum()
        {
            let (mut lo, mut hi) = (grid[j], grid[i]);
            let sign_lo = ks[j].signum();
            while hi - lo > 1e-15 {
                let mid = 0.5 * (lo + hi);
                if kappa(path, mid).signum() == sign_lo {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            out.push(0.5 * (lo + hi));
        }
        last_nonzero = Some(i);
    }
    out
}

/// Where |κ| has a local maximum above 1e-6 1/m on the scan (`ks` is κ on `grid`), each refined
/// by a golden-section search on its two neighbouring scan intervals.
fn extremum_parameters(path: &NurbsPath, grid: &[f64], ks: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    for i in 1..grid.len() - 1 {
        let (a, b, c) = (ks[i - 1].abs(), ks[i].abs(), ks[i + 1].abs());
        if b > 1e-6 && b >= a && b > c {
            out.push(max_abs_kappa(path, grid[i - 1], grid[i + 1]));
        }
    }
    out
}

/// Golden-section search for the maximum of |κ| on [lo, hi], to 1e-12 in the parameter.
fn max_abs_kappa(path: &NurbsPath, mut lo: f64, mut hi: f64) -> f64 {
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let f = |u: f64| -kappa(path, u).abs();
    let mut x1 = hi - phi * (hi - lo);
    let mut x2 = lo + phi * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    while hi - lo > 1e-12 {
        if f1 < f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - phi * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + phi * (hi - lo);
            f2 = f(x2);
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn waypoints_at_chord_fractions() {
        let u = waypoint_parameters(&[[0.0, 0.0], [3.0, 4.0], [3.0, 9.0], [3.0, 19.0]]);
        assert_eq!(u, vec![0.0, 0.25, 0.5, 1.0]);
    }

    #[test]
    fn scan_grid_covers_each_span_then_one() {
        let g = scan_grid(&[0.0, 0.5, 1.0]);
        assert_eq!(g.len(), 2 * SCAN_PER_SPAN + 1);
        assert_eq!(g[0], 0.0);
        assert_eq!(g[SCAN_PER_SPAN], 0.5);
        assert_eq!(*g.last().unwrap(), 1.0);
        assert!(g.windows(2).all(|w| w[0] < w[1]));
    }
}
