//! The path's derivatives, evaluated without allocating: the same algorithm as curvo's
//! `NurbsCurve::rational_derivatives` (The NURBS Book A2.1 span search, A2.3 basis function
//! derivatives, A4.2 rational derivatives), operation for operation, in stack arrays.
//!
//! curvo builds and interpolates the curve; this evaluator answers the reference's hot
//! questions (about twenty derivative evaluations for every sample of the reference, through
//! the arc-length inversion). curvo's version allocates three vectors and zeroes three square
//! buffers at each call, and always computes the basis functions' derivatives up to the order
//! asked for; a speed needs only the first. Measured with callgrind on the paper run: 5.95 G
//! instructions in curvo's derivatives before this evaluator. The unit tests hold it to
//! curvo's numbers bit for bit.

use nalgebra::Vector2;

/// The largest order (degree + 1) the stack arrays hold: degrees 2..=5 are accepted from
/// scenarios and a plan fit uses 3.
pub const MAX_ORDER: usize = 8;

/// A clamped NURBS curve in the plane: degree, full knot vector and homogeneous control
/// points `[w·x, w·y, w]`.
#[derive(Debug, Clone)]
pub struct Basis {
    degree: usize,
    knots: Vec<f64>,
    points: Vec<[f64; 3]>,
}

impl Basis {
    /// `None` when the degree is 0 or its order beyond [`MAX_ORDER`] (the caller then asks
    /// curvo).
    pub fn new(degree: usize, knots: Vec<f64>, points: Vec<[f64; 3]>) -> Option<Self> {
        ((1..MAX_ORDER).contains(&degree) && knots.len() == points.len() + degree + 1).then_some(
            Self {
                degree,
                knots,
                points,
            },
        )
    }

    /// The knot span of `u` as curvo's `KnotVector::find_knot_span_index` gives it: the end
    /// spans within one machine epsilon of either end, else the binary search.
    fn span(&self, u: f64) -> usize {
        let (n, p, k) = (self.knots.len() - self.degree - 2, self.degree, &self.knots);
        if u > k[n + 1] - f64::EPSILON {
            return n;
        }
        if u < k[p] + f64::EPSILON {
            return p;
        }
        let (mut low, mut high) = (p, n + 1);
        let mut mid = (low + high) / 2;
        while u < k[mid] || k[mid + 1] <= u {
            if u < k[mid] {
                high = mid;
            } else {
                low = mid;
            }
            let next = (low + high) / 2;
            if mid == next {
                break;
            }
            mid = next;
        }
        mid
    }

    /// C(u) and its first `D − 1` derivatives with respect to u (`D` ≤ 4), as curvo's
    /// `rational_derivatives(u, D − 1)` gives them.
    pub fn derivatives<const D: usize>(&self, u: f64) -> [Vector2<f64>; D] {
        // The order as a constant: the loops unroll and the arrays fit the degree.
        match self.degree {
            1 => self.derivatives_of_order::<2, D>(u),
            2 => self.derivatives_of_order::<3, D>(u),
            3 => self.derivatives_of_order::<4, D>(u),
            4 => self.derivatives_of_order::<5, D>(u),
            5 => self.derivatives_of_order::<6, D>(u),
            6 => self.derivatives_of_order::<7, D>(u),
            // `new` keeps the degree in 1..MAX_ORDER: this is 7.
            _ => self.derivatives_of_order::<MAX_ORDER, D>(u),
        }
    }

    /// [`Self::derivatives`] for order `O` = degree + 1.
    fn derivatives_of_order<const O: usize, const D: usize>(&self, u: f64) -> [Vector2<f64>; D] {
        let p = O - 1;
        let span = self.span(u);
        let du = (D - 1).min(p);
        let nders = basis_derivatives::<O>(&self.knots, span, u, du);
        // Homogeneous derivatives A^(k) and w^(k), summed over the span's control points.
        let mut hom = [[0.0f64; 3]; D];
        let points: &[[f64; 3]; O] = self.points[span - p..=span]
            .try_into()
            .expect("a span has degree + 1 control points");
        for (h, row) in hom.iter_mut().zip(nders.iter()).take(du + 1) {
            for (cp, b) in points.iter().zip(row) {
                for (c, x) in h.iter_mut().zip(cp) {
                    *c += x * b;
                }
            }
        }
        let mut ck = [Vector2::zeros(); D];
        for k in 0..D {
            let mut v = Vector2::new(hom[k][0], hom[k][1]);
            for i in 1..=k {
                let coef = binomial(k, i) * hom[i][2];
                v -= ck[k - i] * coef;
            }
            ck[k] = v / hom[0][2];
        }
        ck
    }
}

/// The basis functions of order `O` at `u` in span `span` of `knots` and their first `n`
/// derivatives (n ≤ O − 1), `ders[k][j]`: The NURBS Book A2.3 in curvo's order of operations.
fn basis_derivatives<const O: usize>(
    knots: &[f64],
    span: usize,
    u: f64,
    n: usize,
) -> [[f64; O]; O] {
    let p = O - 1;
    let k = knots;
    let mut ders = [[0.0; O]; O];
    let mut ndu = [[0.0; O]; O];
    let mut left = [0.0; O];
    let mut right = [0.0; O];
    ndu[0][0] = 1.0;
    for j in 1..=p {
        left[j] = u - k[span + 1 - j];
        right[j] = k[span + j] - u;
        let mut saved = 0.0;
        for r in 0..j {
            ndu[j][r] = right[r + 1] + left[j - r];
            let temp = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    for j in 0..=p {
        ders[0][j] = ndu[j][p];
    }
    let (ip, n) = (p as isize, n as isize);
    let mut a = [[0.0; O]; 2];
    for r in 0..=ip {
        let (mut s1, mut s2) = (0, 1);
        a[0][0] = 1.0;
        for kd in 1..=n {
            let mut d = 0.0;
            let rk = r - kd;
            let pk = ip - kd;
            let pk1 = (pk + 1) as usize;
            if r >= kd {
                a[s2][0] = a[s1][0] / ndu[pk1][rk as usize];
                d = a[s2][0] * ndu[rk as usize][pk as usize];
            }
            let j1 = if rk >= -1 { 1 } else { -rk };
            let j2 = if r - 1 <= pk { kd - 1 } else { ip - r };
            for j in j1..=j2 {
                let ju = j as usize;
                a[s2][ju] = (a[s1][ju] - a[s1][ju - 1]) / ndu[pk1][(rk + j) as usize];
                d += a[s2][ju] * ndu[(rk + j) as usize][pk as usize];
            }
            let (uk, ur) = (kd as usize, r as usize);
            if r <= pk {
                a[s2][uk] = -a[s1][uk - 1] / ndu[pk1][ur];
                d += a[s2][uk] * ndu[ur][pk as usize];
            }
            ders[uk][ur] = d;
            std::mem::swap(&mut s1, &mut s2);
        }
    }
    let mut acc = ip;
    for (kd, row) in ders.iter_mut().enumerate().take(n as usize + 1).skip(1) {
        for v in row.iter_mut() {
            *v *= acc as f64;
        }
        acc *= ip - kd as isize;
    }
    ders
}

/// C(k, i) for k ≤ 3, as f64 (curvo's `BinomialCoefficients::get` below 25).
fn binomial(k: usize, i: usize) -> f64 {
    let i = i.min(k - i);
    let mut c: u64 = 1;
    for m in 0..i {
        c = c * (k - m) as u64 / (m + 1) as u64;
    }
    c as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use curvo::prelude::{Interpolation, NurbsCurve2D};
    use nalgebra::Point2;

    fn curve(points: &[[f64; 2]], degree: usize) -> NurbsCurve2D<f64> {
        let pts: Vec<Point2<f64>> = points.iter().map(|p| Point2::new(p[0], p[1])).collect();
        NurbsCurve2D::<f64>::interpolate(&pts, degree).unwrap()
    }

    fn basis(c: &NurbsCurve2D<f64>) -> Basis {
        Basis::new(
            c.degree(),
            c.knots().iter().copied().collect(),
            c.control_points().iter().map(|p| [p.x, p.y, p.z]).collect(),
        )
        .unwrap()
    }

    /// Every derivative, of every degree the scenarios accept, at 4001 parameters, at every
    /// knot and within an epsilon of both ends, is curvo's to the bit; so is the first
    /// derivative computed alone.
    #[test]
    fn the_evaluator_gives_curvos_numbers_bit_for_bit() {
        let paper = [
            [0.0, 0.0],
            [0.5, 0.3],
            [1.0, 0.1],
            [1.6, 0.6],
            [2.0, 1.4],
            [2.3, 0.9],
            [3.1, 1.0],
            [3.5, 1.9],
            [4.2, 2.0],
            [5.0, 1.2],
        ];
        let wide = [
            [0.0, 0.0],
            [40.0, 3.0],
            [80.0, -20.0],
            [95.0, 10.0],
            [130.0, 12.0],
            [150.0, 60.0],
        ];
        let mut checked = 0;
        for points in [&paper[..], &wide[..]] {
            for degree in 2..=5 {
                let c = curve(points, degree);
                let b = basis(&c);
                let mut us: Vec<f64> = (0..=4000).map(|i| i as f64 / 4000.0).collect();
                us.extend(c.knots().iter().copied());
                us.extend([
                    f64::EPSILON,
                    0.5 * f64::EPSILON,
                    1.0 - f64::EPSILON,
                    1.0 - 1e-17,
                ]);
                for u in us {
                    let want = c.rational_derivatives(u, 3);
                    let got = b.derivatives::<4>(u);
                    let first = b.derivatives::<2>(u);
                    for k in 0..4 {
                        for i in 0..2 {
                            assert_eq!(
                                got[k][i].to_bits(),
                                want[k][i].to_bits(),
                                "degree {degree}, u = {u}, derivative {k}, axis {i}: {} vs curvo's {}",
                                got[k][i],
                                want[k][i]
                            );
                        }
                    }
                    for i in 0..2 {
                        assert_eq!(first[1][i].to_bits(), want[1][i].to_bits(), "u = {u}");
                        assert_eq!(first[0][i].to_bits(), want[0][i].to_bits(), "u = {u}");
                    }
                    checked += 1;
                }
            }
        }
        assert!(checked > 32_000, "{checked}");
    }

    #[test]
    fn a_degree_past_the_stack_arrays_is_left_to_curvo() {
        assert!(
            Basis::new(
                MAX_ORDER,
                vec![0.0; 2 * MAX_ORDER + 2],
                vec![[0.0; 3]; MAX_ORDER + 1]
            )
            .is_none()
        );
    }
}
