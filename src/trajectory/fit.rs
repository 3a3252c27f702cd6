//! Least-squares B-spline fits of a logged motion: the curve through noisy poses, and the arc
//! length against time (with `curvo` for the curves and their derivatives, as in
//! [`super::path`]).
//!
//! The rules (stated in `docs/physics.md` and the `[trajectory]` field docs):
//! - The path of a clean log, by default ([`fit_clean_log`]: its noise, estimated from its third
//!   differences by [`noise_sigma_m`], below [`CLEAN_NOISE_PER_SPACING`] of its pose spacing): a
//!   penalised B-spline (P-spline, Eilers & Marx 1996) of the scenario's degree with a knot span
//!   per two poses, its second-difference penalty the largest whose RMS residual stays within
//!   that noise. Tight bends keep their curvature.
//! - Any other path (a noisier log, or `fit_knot_spacing_m` set), and the timing: a clamped
//!   B-spline with uniformly spaced knots (one span per `fit_knot_spacing_m`, default 0.25 m, of
//!   chord length; per `fit_knot_spacing_s` of time), fitted by least squares with a
//!   second-difference penalty of weight [`PENALTY`] (relative to the data's) so that a span
//!   without data stays defined. The knot spacing is the filter: features shorter than about
//!   one span are smoothed away.

use curvo::prelude::{KnotVector, NurbsCurve};
use nalgebra::{Const, OPoint};

/// Weight of the second-difference penalty, relative to the mean weight of the data on one
/// control point.
const PENALTY: f64 = 1e-6;

/// Fewest data per knot span of a fit: the spans are fewer where the data are sparse.
pub(super) const MIN_DATA_PER_SPAN: usize = 4;

/// The number of spans of a fit over `extent` (in the data's unit) with one span per
/// `spacing`, and at most one per [`MIN_DATA_PER_SPAN`] data.
pub(super) fn span_count(extent: f64, spacing: f64, data: usize) -> usize {
    ((extent / spacing).round() as usize)
        .min(data / MIN_DATA_PER_SPAN)
        .max(1)
}

/// A clamped knot vector on [0, 1] with `spans` uniform spans. Uniform in the data's
/// parameter (chord length, or time), not placed by the data: where a robot slows, its poses
/// crowd, and knots that followed them would make spans short enough to turn the smallest
/// approximation error into a large dκ/ds.
pub(super) fn clamped_knots(degree: usize, spans: usize) -> Vec<f64> {
    let mut k = vec![0.0; degree + 1];
    k.extend((1..spans).map(|i| i as f64 / spans as f64));
    k.extend(std::iter::repeat_n(1.0, degree + 1));
    k
}

/// Control points of the least-squares B-spline of `degree` on the clamped knot vector
/// `knots` (on [0, 1]) through `values` at parameters `u` (each in [0, 1]). The normal equations are banded
/// (bandwidth `degree`) and solved by a banded Cholesky factorisation: linear in the number of
/// control points. Fails when the system is singular (fewer data than the curve needs).
pub(super) fn least_squares<const D: usize>(
    u: &[f64],
    values: &[[f64; D]],
    degree: usize,
    knots: &[f64],
) -> Result<Vec<[f64; D]>, String> {
    penalised_least_squares(u, values, degree, knots, PENALTY)
}

/// [`least_squares`] with the second-difference penalty's weight `penalty` (relative to the
/// mean weight of the data on one control point).
fn penalised_least_squares<const D: usize>(
    u: &[f64],
    values: &[[f64; D]],
    degree: usize,
    knots: &[f64],
    penalty: f64,
) -> Result<Vec<[f64; D]>, String> {
    let n = knots.len() - degree - 1;
    let knots = KnotVector::new(knots.to_vec());
    let bw = degree + 1;
    // Lower band of the normal matrix: a[i][j] = A[i][i - j].
    let mut a = vec![vec![0.0; bw]; n];
    let mut rhs = vec![[0.0; D]; n];
    for (&ui, v) in u.iter().zip(values) {
        let span = knots.find_knot_span_index(n - 1, degree, ui);
        let basis = knots.basis_functions(span, ui, degree);
        let first = span - degree;
        for (p, bp) in basis.iter().enumerate() {
            for (q, bq) in basis.iter().enumerate().take(p + 1) {
                a[first + p][p - q] += bp * bq;
            }
            for d in 0..D {
                rhs[first + p][d] += bp * v[d];
            }
        }
    }
    let mean_diag = a.iter().map(|r| r[0]).sum::<f64>() / n as f64;
    let w = penalty * mean_diag.max(f64::MIN_POSITIVE);
    // Second differences c[i] - 2 c[i+1] + c[i+2]: add w Dᵀ D.
    for i in 0..n.saturating_sub(2) {
        let row = [(i, 1.0), (i + 1, -2.0), (i + 2, 1.0)];
        for &(p, cp) in &row {
            for &(q, cq) in &row {
                if q <= p && p - q < bw {
                    a[p][p - q] += w * cp * cq;
                }
            }
        }
    }
    banded_cholesky_solve(&mut a, &mut rhs)?;
    Ok(rhs)
}

/// RMS over the data of the distance between each value and the spline (`ctrl` on `knots`) at
/// its parameter, in the values' unit.
fn rms_residual<const D: usize>(
    u: &[f64],
    values: &[[f64; D]],
    degree: usize,
    knots: &[f64],
    ctrl: &[[f64; D]],
) -> f64 {
    let n = knots.len() - degree - 1;
    let knots = KnotVector::new(knots.to_vec());
    let mut sum = 0.0;
    for (&ui, v) in u.iter().zip(values) {
        let span = knots.find_knot_span_index(n - 1, degree, ui);
        let basis = knots.basis_functions(span, ui, degree);
        let first = span - degree;
        for d in 0..D {
            let fit: f64 = basis
                .iter()
                .enumerate()
                .map(|(p, b)| b * ctrl[first + p][d])
                .sum();
            sum += (fit - v[d]).powi(2);
        }
    }
    (sum / u.len().max(1) as f64).sqrt()
}

/// The noise σ of a sequence of points (each coordinate), m: the median absolute third
/// difference over 0.6745 √20 (a third difference of independent noise has variance 20 σ²;
/// the median keeps the few large third differences of a real feature out). A smooth curve
/// sampled every h adds about h³ |d³p/ds³| to a third difference: 0.1 mm at 3 cm on a 0.5 m
/// S-bend.
pub(super) fn noise_sigma_m(points: &[[f64; 2]]) -> f64 {
    let mut d3: Vec<f64> = points
        .windows(4)
        .flat_map(|w| [0, 1].map(|c| (w[3][c] - 3.0 * w[2][c] + 3.0 * w[1][c] - w[0][c]).abs()))
        .collect();
    if d3.is_empty() {
        return 0.0;
    }
    let mid = d3.len() / 2;
    let (_, median, _) = d3.select_nth_unstable_by(mid, f64::total_cmp);
    *median / (0.6745 * 20f64.sqrt())
}

/// Poses per knot span of the default path fit.
const POSES_PER_SPAN: usize = 2;

/// The path fit's penalty range, relative to the data's weight: from near interpolation to a
/// near straight line.
const PENALTY_RANGE: [f64; 2] = [1e-8, 1e10];

/// A fitted spline: its knot vector and control points, m.
pub(super) type KnotsAndPoints = (Vec<f64>, Vec<[f64; 2]>);

/// A log counts as clean when its noise σ is below this fraction of its mean pose spacing.
pub(super) const CLEAN_NOISE_PER_SPACING: f64 = 0.02;

/// The default path fit ([`super::path::NurbsPath::fit`] without a knot spacing) of a clean
/// log: knots and control points of the P-spline of `degree` through `points` at parameters
/// `u` (normalised chord length over `length_m`), one knot span per [`POSES_PER_SPAN`] poses,
/// with the largest penalty (the smoothest curve) whose RMS residual per coordinate stays
/// within the poses' own noise σ ([`noise_sigma_m`]; the discrepancy principle, bisected in log
/// of the penalty, 40 steps). `None` when the log is not clean (σ at or above
/// [`CLEAN_NOISE_PER_SPACING`] of the mean pose spacing): a position fit that follows noise
/// that close would put it into the curvature, a second derivative, and the uniform-knot rule
/// is the filter then.
pub(super) fn fit_clean_log(
    u: &[f64],
    points: &[[f64; 2]],
    degree: usize,
    length_m: f64,
) -> Result<Option<KnotsAndPoints>, String> {
    let sigma = noise_sigma_m(points);
    let spacing_m = length_m / points.len().saturating_sub(1).max(1) as f64;
    if sigma.partial_cmp(&(CLEAN_NOISE_PER_SPACING * spacing_m)) != Some(std::cmp::Ordering::Less) {
        return Ok(None);
    }
    let spans = (points.len() / POSES_PER_SPAN).max(1);
    let knots = clamped_knots(degree, spans);
    let at = |log_w: f64| -> Result<(f64, Vec<[f64; 2]>), String> {
        let ctrl = penalised_least_squares(u, points, degree, &knots, 10f64.powf(log_w))?;
        Ok((rms_residual(u, points, degree, &knots, &ctrl), ctrl))
    };
    let [lo, hi] = PENALTY_RANGE.map(f64::log10);
    let (r_hi, c_hi) = at(hi)?;
    if r_hi <= sigma {
        return Ok(Some((knots, c_hi)));
    }
    let (r_lo, c_lo) = at(lo)?;
    if r_lo >= sigma {
        return Ok(Some((knots, c_lo)));
    }
    let (mut a, mut b) = (lo, hi);
    let mut best = c_lo;
    for _ in 0..40 {
        let m = 0.5 * (a + b);
        let (r, c) = at(m)?;
        if r <= sigma {
            a = m;
            best = c;
        } else {
            b = m;
        }
    }
    Ok(Some((knots, best)))
}

/// Solves A x = b in place (b becomes x) for a symmetric positive-definite band matrix given by
/// its lower band `a[i][j] = A[i][i - j]`.
fn banded_cholesky_solve<const D: usize>(
    a: &mut [Vec<f64>],
    b: &mut [[f64; D]],
) -> Result<(), String> {
    let n = a.len();
    let bw = a.first().map_or(0, Vec::len);
    for i in 0..n {
        for j in i.saturating_sub(bw - 1)..=i {
            let mut sum = a[i][i - j];
            for k in i.saturating_sub(bw - 1).max(j.saturating_sub(bw - 1))..j {
                sum -= a[i][i - k] * a[j][j - k];
            }
            if i == j {
                if !(sum > 0.0 && sum.is_finite()) {
                    return Err(format!(
                        "the least-squares system is singular at control point {i} (too few poses for the knot spacing)"
                    ));
                }
                a[i][0] = sum.sqrt();
            } else {
                a[i][i - j] = sum / a[j][0];
            }
        }
    }
    for i in 0..n {
        for k in i.saturating_sub(bw - 1)..i {
            let (l, bk) = (a[i][i - k], b[k]);
            b[i].iter_mut().zip(bk).for_each(|(x, y)| *x -= l * y);
        }
        let diag = a[i][0];
        b[i].iter_mut().for_each(|x| *x /= diag);
    }
    for i in (0..n).rev() {
        for k in i + 1..(i + bw).min(n) {
            let (l, bk) = (a[k][k - i], b[k]);
            b[i].iter_mut().zip(bk).for_each(|(x, y)| *x -= l * y);
        }
        let diag = a[i][0];
        b[i].iter_mut().for_each(|x| *x /= diag);
    }
    Ok(())
}

/// Arc length against time, fitted to timed poses: s(t) and its first two derivatives.
#[derive(Debug, Clone)]
pub struct TimingFit {
    curve: NurbsCurve<f64, Const<2>>,
    /// Duration of the fitted motion, s.
    pub duration_s: f64,
}

impl TimingFit {
    /// The least-squares fit of arc lengths `s_m` at times `t_s` (from 0, increasing), one knot
    /// span per `spacing_s` and at most one per [`MIN_DATA_PER_SPAN`] poses.
    pub fn fit(
        t_s: &[f64],
        s_m: &[f64],
        degree: usize,
        spacing_s: f64,
    ) -> Result<TimingFit, String> {
        let duration_s = *t_s.last().ok_or("no poses")?;
        if duration_s.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return Err("the poses span no time".into());
        }
        let spans = span_count(duration_s, spacing_s, t_s.len());
        let u: Vec<f64> = t_s.iter().map(|t| t / duration_s).collect();
        let knots = clamped_knots(degree, spans);
        let values: Vec<[f64; 1]> = s_m.iter().map(|s| [*s]).collect();
        let ctrl = least_squares(&u, &values, degree, &knots)?;
        let points = ctrl.iter().map(|c| OPoint::from([c[0], 1.0])).collect();
        let curve = NurbsCurve::try_new(degree, points, knots)
            .map_err(|e| format!("timing curve: {e:#}"))?;
        Ok(TimingFit { curve, duration_s })
    }

    /// (s, ds/dt, d²s/dt²) at time `t_s`, clamped to [0, duration].
    pub fn at(&self, t_s: f64) -> (f64, f64, f64) {
        let t = t_s.clamp(0.0, self.duration_s);
        let d = self.curve.rational_derivatives(t / self.duration_s, 2);
        let scale = 1.0 / self.duration_s;
        (d[0].x, d[1].x * scale, d[2].x * scale * scale)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_polynomial_of_the_degree_is_reproduced_exactly() {
        // s(t) = 1 + 2t + 3t² − t³ is a cubic: the cubic fit reproduces it and its derivatives.
        let t: Vec<f64> = (0..=200).map(|i| i as f64 * 0.01).collect();
        let f = |t: f64| 1.0 + 2.0 * t + 3.0 * t * t - t * t * t;
        let s: Vec<f64> = t.iter().map(|t| f(*t)).collect();
        let fit = TimingFit::fit(&t, &s, 3, 0.25).unwrap();
        for t in [0.0, 0.37, 1.0, 1.99] {
            let (s, v, a) = fit.at(t);
            assert!((s - f(t)).abs() < 1e-5, "s at {t}: {s} vs {}", f(t));
            assert!((v - (2.0 + 6.0 * t - 3.0 * t * t)).abs() < 1e-4, "v at {t}");
            assert!((a - (6.0 - 6.0 * t)).abs() < 1e-3, "a at {t}");
        }
    }

    #[test]
    fn sparse_data_make_fewer_spans() {
        assert_eq!(span_count(10.0, 0.5, 1000), 20);
        assert_eq!(span_count(10.0, 0.5, 40), 10);
        assert_eq!(span_count(10.0, 0.5, 2), 1);
    }

    #[test]
    fn a_span_without_data_is_bridged_not_singular() {
        // Data on [0, 0.3] and [0.7, 1] only; ten spans, so some have no data.
        let u: Vec<f64> = (0..=30)
            .map(|i| i as f64 * 0.01)
            .chain((70..=100).map(|i| i as f64 * 0.01))
            .collect();
        let v: Vec<[f64; 1]> = u.iter().map(|u| [2.0 * u]).collect();
        let c = least_squares(&u, &v, 3, &clamped_knots(3, 10)).unwrap();
        assert!(c.iter().all(|c| c[0].is_finite()));
        // A straight line is in the space and has no second difference: it is recovered.
        let fit_mid = c[6][0];
        assert!(
            (fit_mid - 2.0 * (6.0 - 1.0) / 10.0).abs() < 0.05,
            "{fit_mid}"
        );
    }

    #[test]
    fn too_few_data_for_the_spans_is_an_error_or_a_finite_curve() {
        let u = [0.0, 1.0];
        let v = [[0.0], [1.0]];
        // Two points, a cubic of 13 control points: the penalty makes it solvable (a line).
        let c = least_squares(&u, &v, 3, &clamped_knots(3, 10)).unwrap();
        assert!(c.iter().all(|c| c[0].is_finite()));
    }
}
