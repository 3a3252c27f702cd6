//! The NURBS path through the waypoints, or fitted to a plan's poses (with [`super::fit`], the
//! only users of `curvo`), its arc length and its differential geometry.

use curvo::prelude::{Interpolation, NurbsCurve2D};
use nalgebra::{Point2, Vector2};

use super::basis::Basis;

/// Gauss–Legendre nodes and weights on [-1, 1], 10 points.
const GL_X: [f64; 5] = [
    0.148_874_338_981_631_2,
    0.433_395_394_129_247_2,
    0.679_409_568_299_024_4,
    0.865_063_366_688_984_5,
    0.973_906_528_517_171_7,
];
const GL_W: [f64; 5] = [
    0.295_524_224_714_752_9,
    0.269_266_719_309_996_4,
    0.219_086_362_515_982,
    0.149_451_349_150_580_6,
    0.066_671_344_308_688_1,
];

/// Knot spacing of the uniform-knot path fit when a scenario sets none, m.
pub const DEFAULT_KNOT_SPACING_M: f64 = 0.25;

/// Sub-intervals per knot span of the arc-length table.
const SUBDIVISIONS: usize = 16;

/// Geometry at one arc length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    /// Curve parameter.
    pub u: f64,
    /// Position, m.
    pub position_m: [f64; 2],
    /// Tangent heading, rad.
    pub heading_rad: f64,
    /// Signed curvature κ, 1/m (positive turning left).
    pub curvature_1pm: f64,
    /// dκ/ds, 1/m².
    pub curvature_rate_1pm2: f64,
}

/// A clamped NURBS curve interpolating the waypoints, with an arc-length table.
#[derive(Debug, Clone)]
pub struct NurbsPath {
    curve: NurbsCurve2D<f64>,
    /// The same curve for the allocation-free evaluator (`None` past its largest degree).
    basis: Option<Basis>,
    /// Parameter at each table node.
    table_u: Vec<f64>,
    /// Arc length at each table node, m.
    table_s: Vec<f64>,
}

impl NurbsPath {
    /// Global interpolation (The NURBS Book A9.1: chord-length parameters, knots by averaging)
    /// through `points_m` with the given degree.
    pub fn interpolate(points_m: &[[f64; 2]], degree: usize) -> Result<Self, String> {
        let pts: Vec<Point2<f64>> = points_m.iter().map(|p| Point2::new(p[0], p[1])).collect();
        let curve = NurbsCurve2D::<f64>::interpolate(&pts, degree)
            .map_err(|e| format!("NURBS interpolation failed: {e:#}"))?;
        Ok(Self::from_curve(curve))
    }

    /// The B-spline of `degree` fitted to `points_m` (a logged or planned path, noisy and
    /// dense): without `knot_spacing_m`, a clean log's penalised fit matched to its own noise;
    /// otherwise (or for a noisier log) the least-squares fit with one knot span per
    /// `knot_spacing_m` (default [`DEFAULT_KNOT_SPACING_M`]) of the points' chord length and at
    /// most one per four points, uniformly spaced (the rules of [`super::fit`]). Also gives each
    /// point's curve parameter (its normalised chord length).
    pub fn fit(
        points_m: &[[f64; 2]],
        degree: usize,
        knot_spacing_m: Option<f64>,
    ) -> Result<(Self, Vec<f64>), String> {
        let mut chord = vec![0.0];
        for w in points_m.windows(2) {
            let last = *chord.last().expect("non-empty");
            chord.push(last + (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]));
        }
        let total = *chord.last().expect("non-empty");
        if !(total > 0.0 && total.is_finite()) {
            return Err("the poses do not move".into());
        }
        let u: Vec<f64> = chord.iter().map(|c| c / total).collect();
        let clean = match knot_spacing_m {
            Some(_) => None,
            None => super::fit::fit_clean_log(&u, points_m, degree, total)?,
        };
        let (knots, ctrl) = match clean {
            Some(fit) => fit,
            None => {
                let spacing = knot_spacing_m.unwrap_or(DEFAULT_KNOT_SPACING_M);
                let spans = super::fit::span_count(total, spacing, u.len());
                let knots = super::fit::clamped_knots(degree, spans);
                let ctrl = super::fit::least_squares(&u, points_m, degree, &knots)?;
                (knots, ctrl)
            }
        };
        let pts = ctrl
            .iter()
            .map(|c| nalgebra::Point3::new(c[0], c[1], 1.0))
            .collect();
        let curve = NurbsCurve2D::<f64>::try_new(degree, pts, knots)
            .map_err(|e| format!("fitted curve: {e:#}"))?;
        Ok((Self::from_curve(curve), u))
    }

    /// The arc-length table of a clamped curve on [0, 1].
    fn from_curve(curve: NurbsCurve2D<f64>) -> Self {
        let mut table_u = Vec::new();
        let knots = Self::distinct_knots(&curve);
        for w in knots.windows(2) {
            for k in 0..SUBDIVISIONS {
                table_u.push(w[0] + (w[1] - w[0]) * k as f64 / SUBDIVISIONS as f64);
            }
        }
        table_u.push(*knots.last().expect("a clamped curve has knots"));
        let mut table_s = vec![0.0];
        let basis = Basis::new(
            curve.degree(),
            curve.knots().iter().copied().collect(),
            curve
                .control_points()
                .iter()
                .map(|c| [c.x, c.y, c.z])
                .collect(),
        );
        let mut path = NurbsPath {
            curve,
            basis,
            table_u: table_u.clone(),
            table_s: Vec::new(),
        };
        for w in table_u.windows(2) {
            let last = *table_s.last().expect("non-empty");
            table_s.push(last + path.length_between(w[0], w[1]));
        }
        path.table_s = table_s;
        path
    }

    fn distinct_knots(curve: &NurbsCurve2D<f64>) -> Vec<f64> {
        let mut v: Vec<f64> = curve.knots().iter().copied().collect();
        v.dedup();
        v
    }

    /// The curve's distinct knots (the first is 0, the last 1).
    pub fn knots(&self) -> Vec<f64> {
        Self::distinct_knots(&self.curve)
    }

    /// The full knot vector, with multiplicities.
    pub fn knot_vector(&self) -> Vec<f64> {
        self.curve.knots().iter().copied().collect()
    }

    /// Control points (all weights are 1), m.
    pub fn control_points_m(&self) -> Vec<[f64; 2]> {
        self.curve
            .dehomogenized_control_points()
            .iter()
            .map(|p| [p.x, p.y])
            .collect()
    }

    /// Degree.
    pub fn degree(&self) -> usize {
        self.curve.degree()
    }

    /// Total arc length, m.
    pub fn length_m(&self) -> f64 {
        *self.table_s.last().expect("non-empty")
    }

    /// C(u) and its first three derivatives with respect to u.
    pub fn derivatives(&self, u: f64) -> [Vector2<f64>; 4] {
        let u = u.clamp(0.0, 1.0);
        match &self.basis {
            Some(b) => b.derivatives::<4>(u),
            None => {
                let d = self.curve.rational_derivatives(u, 3);
                [d[0], d[1], d[2], d[3]]
            }
        }
    }

    /// |C'(u)|: the same number as `derivatives(u)[1].norm()`, from the first derivative alone.
    fn speed(&self, u: f64) -> f64 {
        match &self.basis {
            Some(b) => b.derivatives::<2>(u.clamp(0.0, 1.0))[1].norm(),
            None => self.derivatives(u)[1].norm(),
        }
    }

    /// Arc length between parameters a ≤ b inside one table interval (10-point Gauss–Legendre).
    fn length_between(&self, a: f64, b: f64) -> f64 {
        let (h, m) = (0.5 * (b - a), 0.5 * (a + b));
        let mut acc = 0.0;
        for (x, w) in GL_X.iter().zip(GL_W.iter()) {
            acc += w * (self.speed(m - h * x) + self.speed(m + h * x));
        }
        acc * h
    }

    /// Arc length at parameter `u`, m.
    pub fn arc_length_at(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        let i = self
            .table_u
            .partition_point(|v| *v <= u)
            .saturating_sub(1)
            .min(self.table_u.len() - 2);
        self.table_s[i] + self.length_between(self.table_u[i], u)
    }

    /// Newton on `excess(u)` = arc length to `u` minus the target (increasing in u, derivative
    /// |C'(u)|) inside the bracket [lo, hi], guarded by bisection. `Some(u)` once |excess| <
    /// 1e-12 m.
    fn invert(
        &self,
        mut u: f64,
        mut lo: f64,
        mut hi: f64,
        excess: impl Fn(f64) -> f64,
    ) -> Option<f64> {
        for _ in 0..60 {
            let f = excess(u);
            if f.abs() < 1e-12 {
                return Some(u);
            }
            if f > 0.0 {
                hi = u;
            } else {
                lo = u;
            }
            let step = u - f / self.speed(u);
            u = if step > lo && step < hi {
                step
            } else {
                0.5 * (lo + hi)
            };
        }
        None
    }

    /// Parameter at arc length `s` (Newton on the arc-length function, bracketed by the table
    /// interval and guarded by bisection), converged to 1e-12 m.
    pub fn parameter_at(&self, s: f64) -> f64 {
        let s = s.clamp(0.0, self.length_m());
        let i = self
            .table_s
            .partition_point(|v| *v <= s)
            .saturating_sub(1)
            .min(self.table_s.len() - 2);
        let (lo, hi) = (self.table_u[i], self.table_u[i + 1]);
        let (s0, s1) = (self.table_s[i], self.table_s[i + 1]);
        let guess = lo + (hi - lo) * if s1 > s0 { (s - s0) / (s1 - s0) } else { 0.0 };
        // 60 guarded steps halve the bracket to below 1e-18 of a knot span at worst.
        self.invert(guess, lo, hi, |u| s0 + self.length_between(lo, u) - s)
            .unwrap_or(guess)
    }

    /// Arc length between nearby parameters a ≤ b (3-point Gauss–Legendre: exact for quintics,
    /// error ~ (b − a)⁶ — for the short hops of a sample stream).
    fn short_length_between(&self, a: f64, b: f64) -> f64 {
        let (h, m) = (0.5 * (b - a), 0.5 * (a + b));
        let x = (0.6f64).sqrt();
        h * (5.0 / 9.0 * (self.speed(m - h * x) + self.speed(m + h * x))
            + 8.0 / 9.0 * self.speed(m))
    }

    /// Parameter at arc length `s` ≥ `s0`, starting from a known pair (`u0`, `s0`) a short way
    /// back (a sample stream's previous point); falls back to [`Self::parameter_at`] for a long
    /// hop. Converged to 1e-12 m.
    pub fn parameter_from(&self, s: f64, u0: f64, s0: f64) -> f64 {
        let s = s.clamp(0.0, self.length_m());
        if s < s0 || s - s0 > 0.01 {
            return self.parameter_at(s);
        }
        let guess = (u0 + (s - s0) / self.speed(u0)).min(1.0);
        self.invert(guess, u0, 1.0, |u| {
            s0 + self.short_length_between(u0, u) - s
        })
        .unwrap_or_else(|| self.parameter_at(s))
    }

    /// Geometry at parameter `u`.
    pub fn point_at_parameter(&self, u: f64) -> PathPoint {
        let [c, d1, d2, d3] = self.derivatives(u);
        let speed = d1.norm();
        let cross12 = d1.x * d2.y - d1.y * d2.x;
        let cross13 = d1.x * d3.y - d1.y * d3.x;
        let kappa = cross12 / speed.powi(3);
        let dkappa_du = (cross13 * speed * speed - 3.0 * cross12 * d1.dot(&d2)) / speed.powi(5);
        PathPoint {
            u,
            position_m: [c.x, c.y],
            heading_rad: d1.y.atan2(d1.x),
            curvature_1pm: kappa,
            curvature_rate_1pm2: dkappa_du / speed,
        }
    }

    /// The parameter of the curve's point nearest `p` (Newton on (C(u) − p)·C'(u) from
    /// `u_guess`, kept in [0, 1]) and the distance to it, m.
    pub fn project(&self, p: [f64; 2], u_guess: f64) -> (f64, f64) {
        let target = Vector2::new(p[0], p[1]);
        let mut u = u_guess.clamp(0.0, 1.0);
        for _ in 0..8 {
            let [c, d1, d2, _] = self.derivatives(u);
            let e = c - target;
            let f = e.dot(&d1);
            let df = d1.dot(&d1) + e.dot(&d2);
            if df.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                break;
            }
            let next = (u - f / df).clamp(0.0, 1.0);
            if (next - u).abs() < 1e-14 {
                u = next;
                break;
            }
            u = next;
        }
        (u, (self.derivatives(u)[0] - target).norm())
    }

    /// Geometry at arc length `s`.
    pub fn point_at(&self, s: f64) -> PathPoint {
        self.point_at_parameter(self.parameter_at(s))
    }
}
