//! 2D affine maps as [`Affine2`]: the homogeneous 3x3 matrix without its constant last row
//! `(0, 0, 1)`.
//!
//! In: angles in radians, vectors and points as [`Vec2`]. Out: [`Affine2`] values to compose with
//! `*` (`a * b` applies `b` first, then `a`) and to apply with
//! [`Affine2::transform_point2`] (w = 1, translation applies) or
//! [`Affine2::transform_vector2`] (w = 0, translation ignored).
//!
//! Every constructor with trigonometry or more than one factor is evaluated in f64 and rounded
//! to f32 once, so the stored matrix is the correctly rounded one whatever the factors.
//!
//! ```
//! use nyquist_math::{affine2, glam::Vec2};
//! // Rotate a quarter turn about (1, 1): the origin goes to (2, 0).
//! let m = affine2::rotation_about(std::f32::consts::FRAC_PI_2, Vec2::ONE);
//! assert!((m.transform_point2(Vec2::ZERO) - Vec2::new(2.0, 0.0)).length() < 1e-6);
//! ```

use glam::{Affine2, DAffine2, DMat2, DVec2, Mat2, Vec2};

use crate::singular_ratio_2;

/// Translation by `t`: `(x, y) -> (x + t.x, y + t.y)`; vectors are unchanged.
///
/// ```
/// use nyquist_math::{affine2, glam::Vec2};
/// let m = affine2::translation(Vec2::new(3.0, -1.0));
/// assert_eq!(m.transform_point2(Vec2::ZERO), Vec2::new(3.0, -1.0));
/// assert_eq!(m.transform_vector2(Vec2::X), Vec2::X);
/// ```
pub fn translation(t: Vec2) -> Affine2 {
    Affine2::from_translation(t)
}

/// Uniform scale by `s` about the origin.
///
/// ```
/// use nyquist_math::{affine2, glam::Vec2};
/// assert_eq!(affine2::scale(2.0).transform_point2(Vec2::new(1.0, 3.0)), Vec2::new(2.0, 6.0));
/// ```
pub fn scale(s: f32) -> Affine2 {
    Affine2::from_scale(Vec2::splat(s))
}

/// Non-uniform scale `(x, y) -> (sx * x, sy * y)` about the origin.
///
/// ```
/// use nyquist_math::{affine2, glam::Vec2};
/// let m = affine2::scale_xy(2.0, -3.0);
/// assert_eq!(m.transform_point2(Vec2::new(1.0, 1.0)), Vec2::new(2.0, -3.0));
/// ```
pub fn scale_xy(sx: f32, sy: f32) -> Affine2 {
    Affine2::from_scale(Vec2::new(sx, sy))
}

/// Horizontal shear: `(x, y) -> (x + a * y, y)`, the matrix `[[1, a], [0, 1]]`.
///
/// ```
/// use nyquist_math::{affine2, glam::Vec2};
/// assert_eq!(affine2::shear_x(0.5).transform_point2(Vec2::new(1.0, 2.0)), Vec2::new(2.0, 2.0));
/// ```
pub fn shear_x(a: f32) -> Affine2 {
    Affine2::from_mat2(Mat2::from_cols(Vec2::X, Vec2::new(a, 1.0)))
}

/// Vertical shear: `(x, y) -> (x, y + a * x)`, the matrix `[[1, 0], [a, 1]]`.
///
/// ```
/// use nyquist_math::{affine2, glam::Vec2};
/// assert_eq!(affine2::shear_y(0.5).transform_point2(Vec2::new(2.0, 1.0)), Vec2::new(2.0, 2.0));
/// ```
pub fn shear_y(a: f32) -> Affine2 {
    Affine2::from_mat2(Mat2::from_cols(Vec2::new(1.0, a), Vec2::Y))
}

/// Counter-clockwise rotation by `theta` radians about the origin,
/// `[[cos t, -sin t], [sin t, cos t]]` (cos and sin evaluated in f64, rounded once).
///
/// ```
/// use nyquist_math::{affine2, glam::Vec2};
/// let p = affine2::rotation(std::f32::consts::FRAC_PI_2).transform_point2(Vec2::X);
/// assert!((p - Vec2::Y).length() < 1e-7);
/// ```
pub fn rotation(theta: f32) -> Affine2 {
    rotation_f64(f64::from(theta)).as_affine2()
}

/// [`rotation`] in f64.
///
/// ```
/// use nyquist_math::{affine2, glam::DVec2};
/// let p = affine2::rotation_f64(std::f64::consts::PI).transform_point2(DVec2::X);
/// assert!((p + DVec2::X).length() < 1e-15);
/// ```
pub fn rotation_f64(theta: f64) -> DAffine2 {
    let (sin, cos) = theta.sin_cos();
    DAffine2::from_mat2(DMat2::from_cols(
        DVec2::new(cos, sin),
        DVec2::new(-sin, cos),
    ))
}

/// Counter-clockwise rotation by `theta` about the point `center`: `T(c) R(theta) T(-c)`.
///
/// ```
/// use nyquist_math::{affine2, glam::Vec2};
/// let c = Vec2::new(2.0, 1.0);
/// let m = affine2::rotation_about(1.0, c);
/// assert!((m.transform_point2(c) - c).length() < 1e-6);
/// ```
pub fn rotation_about(theta: f32, center: Vec2) -> Affine2 {
    let c = center.as_dvec2();
    (DAffine2::from_translation(c)
        * rotation_f64(f64::from(theta))
        * DAffine2::from_translation(-c))
    .as_affine2()
}

/// Reflection across the line through the origin with direction `direction`:
/// `2 d d^T / |d|^2 - I`. `None` when `direction` is zero or not finite.
///
/// ```
/// use nyquist_math::{affine2, glam::Vec2};
/// // Across the x axis: y -> -y.
/// let m = affine2::reflection(Vec2::X).unwrap();
/// assert_eq!(m.transform_point2(Vec2::new(1.0, 2.0)), Vec2::new(1.0, -2.0));
/// assert!(affine2::reflection(Vec2::ZERO).is_none());
/// ```
pub fn reflection(direction: Vec2) -> Option<Affine2> {
    let d = direction.as_dvec2();
    let len2 = d.length_squared();
    if !(len2.is_finite() && len2 > 0.0) {
        return None;
    }
    let (a, b, c) = (d.x * d.x / len2, d.x * d.y / len2, d.y * d.y / len2);
    let m = DMat2::from_cols(
        DVec2::new(2.0 * a - 1.0, 2.0 * b),
        DVec2::new(2.0 * b, 2.0 * c - 1.0),
    );
    Some(DAffine2::from_mat2(m).as_affine2())
}

/// The product of `chain` in the order written: `compose(&[a, b, c]) == a * b * c`, which applies
/// `c` first and `a` last (right to left, like the matrices on paper). The empty chain is the
/// identity.
///
/// ```
/// use nyquist_math::{affine2, glam::Vec2};
/// let m = affine2::compose(&[affine2::translation(Vec2::X), affine2::scale(2.0)]);
/// // Scale first, then translate.
/// assert_eq!(m.transform_point2(Vec2::Y), Vec2::new(1.0, 2.0));
/// ```
pub fn compose(chain: &[Affine2]) -> Affine2 {
    chain.iter().fold(Affine2::IDENTITY, |acc, m| acc * *m)
}

/// The inverse of `m`, or `None` when `m` is not finite or is singular to f32 precision.
///
/// Singular means `|det L| <= SINGULARITY_THRESHOLD * |c0| |c1|` for the linear part `L` with
/// columns `c0`, `c1` (the right side is Hadamard's bound on `|det L|`, so the test is scale
/// invariant: `scale(1e-20)` is invertible, two nearly parallel columns are not). The inverse
/// is computed in f64 and rounded once.
///
/// ```
/// use nyquist_math::{affine2, glam::Vec2};
/// let m = affine2::rotation_about(0.3, Vec2::new(1.0, 2.0)) * affine2::scale_xy(2.0, 0.5);
/// let inv = affine2::try_inverse(&m).unwrap();
/// assert!((m * inv).abs_diff_eq(glam::Affine2::IDENTITY, 1e-6));
/// assert!(affine2::try_inverse(&affine2::scale_xy(1.0, 0.0)).is_none());
/// ```
pub fn try_inverse(m: &Affine2) -> Option<Affine2> {
    try_inverse_f64(&m.as_daffine2()).map(|inv| inv.as_affine2())
}

/// [`try_inverse`] in f64 (same threshold).
///
/// ```
/// use nyquist_math::{affine2, glam::{DAffine2, DVec2}};
/// let m = DAffine2::from_scale(DVec2::splat(1e-20));
/// let inv = affine2::try_inverse_f64(&m).unwrap();
/// assert_eq!(inv.matrix2.x_axis.x, 1e20);
/// ```
pub fn try_inverse_f64(m: &DAffine2) -> Option<DAffine2> {
    if !m.is_finite() {
        return None;
    }
    let (c0, c1) = (m.matrix2.x_axis, m.matrix2.y_axis);
    if singular_ratio_2(c0, c1) <= crate::SINGULARITY_THRESHOLD {
        return None;
    }
    let inv = m.inverse();
    inv.is_finite().then_some(inv)
}
