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
    let rhs = Vector3::new(force_n, moment_x_n_m, moment_y_n_m);
    let coeffs = gram_inverse(points_m, stiffness).map(|inv| inv * rhs);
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

fn basis(p: &[f64; 2]) -> Vector3<f64> {
    Vector3::new(1.0, p[0], p[1])
}

/// The supports (points and stiffnesses, bit for bit) whose Gram inverse a thread computed
/// last, and that inverse.
struct LastSupports {
    count: usize,
    bits: [[u64; 3]; MAX_SUPPORTS],
    inverse: Option<Matrix3<f64>>,
}

impl LastSupports {
    fn holds(&self, points_m: &[[f64; 2]], stiffness: &[f64]) -> bool {
        self.count == points_m.len()
            && points_m
                .iter()
                .zip(stiffness)
                .zip(&self.bits)
                .all(|((p, s), b)| *b == [p[0].to_bits(), p[1].to_bits(), s.to_bits()])
    }
}

thread_local! {
    /// The last supports' Gram inverse: it depends only on the robot, and the model asks for
    /// the loads at every sample of every search.
    static LAST_SUPPORTS: std::cell::RefCell<Option<LastSupports>> =
        const { std::cell::RefCell::new(None) };
}

/// The inverse of the supports' stiffness-weighted Gram matrix Σ s_k b_k b_kᵀ (b_k = (1, x_k,
/// y_k)), `None` when the points are collinear (singular relative to its scale): computed once
/// per thread for each new set of supports (at most [`MAX_SUPPORTS`]; more are not kept).
fn gram_inverse(points_m: &[[f64; 2]], stiffness: &[f64]) -> Option<Matrix3<f64>> {
    let keep = points_m.len() <= MAX_SUPPORTS && stiffness.len() == points_m.len();
    if keep
        && let Some(inv) = LAST_SUPPORTS.with_borrow(|last| {
            last.as_ref()
                .filter(|l| l.holds(points_m, stiffness))
                .map(|l| l.inverse)
        })
    {
        return inv;
    }
    let gram = points_m
        .iter()
        .zip(stiffness)
        .fold(Matrix3::zeros(), |acc, (p, s)| {
            acc + basis(p) * basis(p).transpose() * *s
        });
    // Collinear points make the Gram matrix singular (relative to its scale).
    let scale = gram.norm().max(f64::MIN_POSITIVE);
    let inv = gram
        .try_inverse()
        .filter(|_| gram.determinant().abs() > 1e-12 * scale.powi(3));
    if keep {
        let mut bits = [[0u64; 3]; MAX_SUPPORTS];
        for (b, (p, s)) in bits.iter_mut().zip(points_m.iter().zip(stiffness)) {
            *b = [p[0].to_bits(), p[1].to_bits(), s.to_bits()];
        }
        LAST_SUPPORTS.set(Some(LastSupports {
            count: points_m.len(),
            bits,
            inverse: inv,
        }));
    }
    inv
}
