//! nalgebra ⇄ rapier (glam) conversions, in one place.

use nalgebra::{Matrix3, Vector3};
use rapier3d_f64::math::{Matrix, Vector};

pub(super) fn vec(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

pub(super) fn mat(m: &Matrix3<f64>) -> Matrix {
    // glam matrices are column-major.
    Matrix::from_cols(
        Vector::new(m[(0, 0)], m[(1, 0)], m[(2, 0)]),
        Vector::new(m[(0, 1)], m[(1, 1)], m[(2, 1)]),
        Vector::new(m[(0, 2)], m[(1, 2)], m[(2, 2)]),
    )
}

pub(super) fn from_mat(m: &Matrix) -> Matrix3<f64> {
    Matrix3::new(
        m.x_axis.x, m.y_axis.x, m.z_axis.x, m.x_axis.y, m.y_axis.y, m.z_axis.y, m.x_axis.z,
        m.y_axis.z, m.z_axis.z,
    )
}

pub(super) fn to_na(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}
