//! How the weight of a robot on more than three support points is shared.
//!
//! Two wheels and one caster are statically determinate: the three equilibrium equations (vertical
//! force, moments about x and y) fix the three normal loads. With two to four casters (four to six
//! supports) they do not, and cosim uses one stated rule on both sides: **equal contact
//! stiffness**. The chassis is rigid and every contact is a linear spring of the same stiffness,
//! so the contact deflections, and with them the loads, are linear in the contact position:
//! `N_k = a + b x_k + c y_k`; the three equilibrium equations fix `a, b, c`. This is the
//! minimum-norm load vector that satisfies equilibrium, and for three supports it is the exact
//! static solution. The engine follows the same rule (see `engine::build`: every support sits on
//! a body of the same mass, and rapier's soft contacts are stiff in proportion to that mass).

use nalgebra::{Matrix3, Vector3};

/// At most this many casters (so at most six support points).
pub const MAX_CASTERS: usize = 4;

/// Two wheels and up to [`MAX_CASTERS`] casters.
pub const MAX_SUPPORTS: usize = 2 + MAX_CASTERS;

/// The contact points (x, y) of up to [`MAX_CASTERS`] casters in the robot frame, m.
///
/// A fixed-size, `Copy` list (it lives in [`super::DdmrParams`]); serialised as the used entries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CasterContacts {
    count: usize,
    xy_m: [[f64; 2]; MAX_CASTERS],
    /// Each caster contact's stiffness relative to a wheel's (1: equal stiffness).
    stiffness_ratio: f64,
}

impl CasterContacts {
    /// The list of `points` (at most [`MAX_CASTERS`]; extra points are ignored, the URDF loader
    /// rejects them first).
    pub fn new(points: &[[f64; 2]]) -> Self {
        let mut xy_m = [[0.0; 2]; MAX_CASTERS];
        let count = points.len().min(MAX_CASTERS);
        xy_m[..count].copy_from_slice(&points[..count]);
        CasterContacts {
            count,
            xy_m,
            stiffness_ratio: 1.0,
        }
    }

    /// The same contacts, each `ratio` times as stiff as a wheel's (the engine's caster
    /// stand-ins when the chassis gives less than a wheel's mass to each).
    pub fn with_stiffness_ratio(self, ratio: f64) -> Self {
        CasterContacts {
            stiffness_ratio: ratio,
            ..self
        }
    }

    /// Each caster contact's stiffness relative to a wheel's.
    pub fn stiffness_ratio(&self) -> f64 {
        self.stiffness_ratio
    }

    /// The used entries.
    pub fn as_slice(&self) -> &[[f64; 2]] {
        &self.xy_m[..self.count]
    }

    /// Number of casters.
    pub fn len(&self) -> usize {
        self.count
    }

    /// No casters.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }
}

impl serde::Serialize for CasterContacts {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.as_slice().serialize(s)
    }
}

/// Normal loads of the supports at `points_m` (x, y in the robot frame, m) of relative contact
/// stiffness `stiffness` (one per point; all 1: the equal stiffness rule), for a total vertical
/// load `force_n` and the moments `moment_x_n_m = Σ x_k N_k` and `moment_y_n_m = Σ y_k N_k`
/// that equilibrium requires: the deflections are linear in the position and each load is its
/// stiffness times its deflection, `N_k = s_k (a + b x_k + c y_k)`. Entries past
/// `points_m.len()` are 0; all entries are NaN when the points are collinear (no plane through
/// them is fixed). For three supports the stiffnesses do not matter (the exact static solution).
pub fn split_loads(
    points_m: &[[f64; 2]],
    stiffness: &[f64],
    force_n: f64,
    moment_x_n_m: f64,
    moment_y_n_m: f64,
) -> [f64; MAX_SUPPORTS] {
    let inverse = gram_inverse(points_m, stiffness);
    apply(
        inverse,
        points_m,
        stiffness,
        [force_n, moment_x_n_m, moment_y_n_m],
    )
}

/// [`split_loads`] for supports fixed once: the same loads, bit for bit, with the Gram inverse
/// computed when the split is made rather than at every call (the model asks for the loads at
/// every sample of every search: measured with callgrind on the paper run, 1.3 G instructions
/// went to rebuilding and inverting the same matrix).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportSplit {
    count: usize,
    points_m: [[f64; 2]; MAX_SUPPORTS],
    stiffness: [f64; MAX_SUPPORTS],
    inverse: Option<Matrix3<f64>>,
}

impl SupportSplit {
    /// The split among `points_m` of relative stiffness `stiffness` (as [`split_loads`]; at
    /// most [`MAX_SUPPORTS`] points, one stiffness each: extra entries are ignored).
    pub fn new(points_m: &[[f64; 2]], stiffness: &[f64]) -> Self {
        let count = points_m.len().min(stiffness.len()).min(MAX_SUPPORTS);
        let mut split = SupportSplit {
            count,
            points_m: [[0.0; 2]; MAX_SUPPORTS],
            stiffness: [0.0; MAX_SUPPORTS],
            inverse: None,
        };
        split.points_m[..count].copy_from_slice(&points_m[..count]);
        split.stiffness[..count].copy_from_slice(&stiffness[..count]);
        split.inverse = gram_inverse(&points_m[..count], &stiffness[..count]);
        split
    }

    /// The loads for a total vertical load `force_n` and the moments Σ x N and Σ y N, N (as
    /// [`split_loads`]).
    pub fn loads(&self, force_n: f64, moment_x_n_m: f64, moment_y_n_m: f64) -> [f64; MAX_SUPPORTS] {
        apply(
            self.inverse,
            &self.points_m[..self.count],
            &self.stiffness[..self.count],
            [force_n, moment_x_n_m, moment_y_n_m],
        )
    }
}

fn basis(p: &[f64; 2]) -> Vector3<f64> {
    Vector3::new(1.0, p[0], p[1])
}

/// The inverse of the supports' stiffness-weighted Gram matrix Σ s_k b_k b_kᵀ (b_k = (1, x_k,
/// y_k)), `None` when the points are collinear (singular relative to its scale).
fn gram_inverse(points_m: &[[f64; 2]], stiffness: &[f64]) -> Option<Matrix3<f64>> {
    let gram = points_m
        .iter()
        .zip(stiffness)
        .fold(Matrix3::zeros(), |acc, (p, s)| {
            acc + basis(p) * basis(p).transpose() * *s
        });
    let scale = gram.norm().max(f64::MIN_POSITIVE);
    gram.try_inverse()
        .filter(|_| gram.determinant().abs() > 1e-12 * scale.powi(3))
}

/// Each support's load `s_k b_k · (G⁻¹ rhs)` (all NaN without an inverse).
fn apply(
    inverse: Option<Matrix3<f64>>,
    points_m: &[[f64; 2]],
    stiffness: &[f64],
    rhs: [f64; 3],
) -> [f64; MAX_SUPPORTS] {
    let coeffs = inverse.map(|inv| inv * Vector3::from(rhs));
    let mut out = [0.0; MAX_SUPPORTS];
    for (k, (p, s)) in points_m
        .iter()
        .zip(stiffness)
        .take(MAX_SUPPORTS)
        .enumerate()
    {
        out[k] = coeffs.map_or(f64::NAN, |c| basis(p).dot(&c) * s);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A split made once gives [`split_loads`]'s loads bit for bit, for three to six supports
    /// of any stiffness, collinear ones (NaN) included.
    #[test]
    fn a_split_made_once_gives_the_same_loads_as_one_made_per_call() {
        let layouts: [&[[f64; 2]]; 4] = [
            &[[0.0, 0.2], [0.0, -0.2], [-0.3, 0.0]],
            &[
                [0.0, 0.16],
                [0.0, -0.16],
                [0.25, 0.1],
                [0.25, -0.1],
                [-0.2, 0.0],
            ],
            &[
                [0.0, 0.2],
                [0.0, -0.2],
                [0.1, 0.1],
                [0.1, -0.1],
                [-0.1, 0.1],
                [-0.1, -0.1],
            ],
            &[[0.0, 0.2], [0.0, -0.2], [0.0, 0.0]],
        ];
        let mut x: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for points in layouts {
            for ratio in [1.0, 0.05, 3.0] {
                let mut stiffness = vec![ratio; points.len()];
                stiffness[..2].fill(1.0);
                let split = SupportSplit::new(points, &stiffness);
                for _ in 0..2000 {
                    let (f, mx, my) = (100.0 * (next() + 1.0), 20.0 * next(), 20.0 * next());
                    let once = split.loads(f, mx, my);
                    let each = split_loads(points, &stiffness, f, mx, my);
                    for (a, b) in once.iter().zip(&each) {
                        assert_eq!(a.to_bits(), b.to_bits(), "{points:?}: {a} vs {b}");
                    }
                }
            }
        }
        let collinear = SupportSplit::new(layouts[3], &[1.0; 3]).loads(50.0, 0.0, 0.0);
        assert!(collinear[..3].iter().all(|n| n.is_nan()), "{collinear:?}");
    }
}
