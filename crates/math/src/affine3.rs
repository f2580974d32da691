//! 3D affine maps as [`Affine3A`] (f32) and [`DAffine3`] (f64): the homogeneous 4x4 matrix
//! without its constant last row `(0, 0, 0, 1)`.
//!
//! In: angles in radians, axes, points and vectors as [`Vec3`]. Out: affine maps composed with
//! `*` (`a * b` applies `b` first) and applied with [`Affine3A::transform_point3`] (w = 1) or
//! [`Affine3A::transform_vector3`] (w = 0); normals go through [`normal_matrix`].
//!
//! The rotations are the course's matrices, written out (right-handed, counter-clockwise when
//! the axis points at the viewer):
//!
//! ```text
//! Rx(a) = [1 0 0; 0 cos a -sin a; 0 sin a cos a]
//! Ry(a) = [cos a 0 sin a; 0 1 0; -sin a 0 cos a]
//! Rz(a) = [cos a -sin a 0; sin a cos a 0; 0 0 1]
//! ```
//!
//! and Rodrigues' formula for an arbitrary unit axis `n`:
//! `R(n, a) = cos a I + (1 - cos a) n n^T + sin a N`, with `N` the cross-product matrix of `n`
//! (`N v = n x v`).
//!
//! Each f32 constructor evaluates its f64 twin (`*_f64`) and rounds once, so the f32 matrix is the
//! correctly rounded version of the f64 one, and a renderer that builds in f64 and rounds at the
//! end (as `SCENES.md` prescribes) gets identical factors.
//!
//! ```
//! use nyquist_math::{affine3, glam::Vec3};
//! let m = affine3::translation(Vec3::X) * affine3::rotation_z(std::f32::consts::FRAC_PI_2);
//! assert!((m.transform_point3(Vec3::X) - Vec3::new(1.0, 1.0, 0.0)).length() < 1e-6);
//! assert!((m.transform_vector3(Vec3::X) - Vec3::Y).length() < 1e-6);
//! ```

use glam::{Affine3A, DAffine3, DMat3, DVec3, Mat3, Mat3A, Vec3};

use crate::{SINGULARITY_THRESHOLD, singular_ratio_3};

/// Translation by `t`.
///
/// ```
/// use nyquist_math::{affine3, glam::Vec3};
/// let m = affine3::translation(Vec3::new(1.0, 2.0, 3.0));
/// assert_eq!(m.transform_point3(Vec3::ZERO), Vec3::new(1.0, 2.0, 3.0));
/// assert_eq!(m.transform_vector3(Vec3::X), Vec3::X); // vectors ignore translation
/// ```
pub fn translation(t: Vec3) -> Affine3A {
    Affine3A::from_translation(t)
}

/// Non-uniform scale about the origin (negative factors reflect).
///
/// ```
/// use nyquist_math::{affine3, glam::Vec3};
/// let m = affine3::scale(Vec3::new(2.0, 3.0, 4.0));
/// assert_eq!(m.transform_point3(Vec3::ONE), Vec3::new(2.0, 3.0, 4.0));
/// ```
pub fn scale(s: Vec3) -> Affine3A {
    Affine3A::from_scale(s)
}

/// Uniform scale by `s` about the origin.
///
/// ```
/// use nyquist_math::{affine3, glam::Vec3};
/// assert_eq!(affine3::uniform_scale(2.5).transform_point3(Vec3::ONE), Vec3::splat(2.5));
/// ```
pub fn uniform_scale(s: f32) -> Affine3A {
    Affine3A::from_scale(Vec3::splat(s))
}

/// Rotation by `angle` radians about the x axis (`Rx` above).
///
/// ```
/// use nyquist_math::{affine3, glam::Vec3};
/// let p = affine3::rotation_x(std::f32::consts::FRAC_PI_2).transform_point3(Vec3::Y);
/// assert!((p - Vec3::Z).length() < 1e-7);
/// ```
pub fn rotation_x(angle: f32) -> Affine3A {
    rotation_x_f64(f64::from(angle)).as_affine3a()
}

/// Rotation by `angle` radians about the y axis (`Ry` above).
///
/// ```
/// use nyquist_math::{affine3, glam::Vec3};
/// let p = affine3::rotation_y(std::f32::consts::FRAC_PI_2).transform_point3(Vec3::Z);
/// assert!((p - Vec3::X).length() < 1e-7);
/// ```
pub fn rotation_y(angle: f32) -> Affine3A {
    rotation_y_f64(f64::from(angle)).as_affine3a()
}

/// Rotation by `angle` radians about the z axis (`Rz` above).
///
/// ```
/// use nyquist_math::{affine3, glam::Vec3};
/// let p = affine3::rotation_z(std::f32::consts::FRAC_PI_2).transform_point3(Vec3::X);
/// assert!((p - Vec3::Y).length() < 1e-7);
/// ```
pub fn rotation_z(angle: f32) -> Affine3A {
    rotation_z_f64(f64::from(angle)).as_affine3a()
}

/// [`rotation_x`] in f64: `[1 0 0; 0 c -s; 0 s c]`.
///
/// ```
/// use nyquist_math::{affine3, glam::DVec3};
/// let m = affine3::rotation_x_f64(0.35);
/// assert_eq!(m.matrix3.y_axis, DVec3::new(0.0, 0.35f64.cos(), 0.35f64.sin()));
/// ```
pub fn rotation_x_f64(angle: f64) -> DAffine3 {
    let (s, c) = angle.sin_cos();
    DAffine3::from_mat3(DMat3::from_cols(
        DVec3::X,
        DVec3::new(0.0, c, s),
        DVec3::new(0.0, -s, c),
    ))
}

/// [`rotation_y`] in f64: `[c 0 s; 0 1 0; -s 0 c]`.
///
/// ```
/// use nyquist_math::{affine3, glam::DVec3};
/// let m = affine3::rotation_y_f64(-0.6);
/// assert_eq!(m.matrix3.x_axis, DVec3::new((-0.6f64).cos(), 0.0, -(-0.6f64).sin()));
/// ```
pub fn rotation_y_f64(angle: f64) -> DAffine3 {
    let (s, c) = angle.sin_cos();
    DAffine3::from_mat3(DMat3::from_cols(
        DVec3::new(c, 0.0, -s),
        DVec3::Y,
        DVec3::new(s, 0.0, c),
    ))
}

/// [`rotation_z`] in f64: `[c -s 0; s c 0; 0 0 1]`.
///
/// ```
/// use nyquist_math::{affine3, glam::DVec3};
/// let m = affine3::rotation_z_f64(1.0);
/// assert_eq!(m.matrix3.y_axis, DVec3::new(-(1.0f64).sin(), 1.0f64.cos(), 0.0));
/// ```
pub fn rotation_z_f64(angle: f64) -> DAffine3 {
    let (s, c) = angle.sin_cos();
    DAffine3::from_mat3(DMat3::from_cols(
        DVec3::new(c, s, 0.0),
        DVec3::new(-s, c, 0.0),
        DVec3::Z,
    ))
}

/// Rotation by `angle` about the axis through the origin with direction `axis` (normalized
/// here), by Rodrigues' formula. `None` when `axis` is zero or not finite.
///
/// ```
/// use nyquist_math::{affine3, glam::Vec3};
/// let m = affine3::rotation_axis(Vec3::new(1.0, 1.0, 1.0), 2.0 * std::f32::consts::FRAC_PI_3)
///     .unwrap();
/// // A third of a turn about the diagonal cycles the axes.
/// assert!((m.transform_vector3(Vec3::X) - Vec3::Y).length() < 1e-6);
/// assert!(affine3::rotation_axis(Vec3::ZERO, 1.0).is_none());
/// ```
pub fn rotation_axis(axis: Vec3, angle: f32) -> Option<Affine3A> {
    rotation_axis_f64(axis.as_dvec3(), f64::from(angle)).map(|m| m.as_affine3a())
}

/// [`rotation_axis`] in f64.
///
/// ```
/// use nyquist_math::{affine3, glam::DVec3};
/// let m = affine3::rotation_axis_f64(DVec3::Z, 0.5).unwrap();
/// assert!(m.abs_diff_eq(affine3::rotation_z_f64(0.5), 1e-16));
/// ```
pub fn rotation_axis_f64(axis: DVec3, angle: f64) -> Option<DAffine3> {
    let len = axis.length();
    if !(len.is_finite() && len > 0.0 && angle.is_finite()) {
        return None;
    }
    let n = axis / len;
    let (s, c) = angle.sin_cos();
    let k = 1.0 - c;
    // R = c I + k n n^T + s N, column j = c e_j + k n n_j + s (n x e_j).
    let column = |e: DVec3, n_j: f64| c * e + (k * n_j) * n + s * n.cross(e);
    Some(DAffine3::from_mat3(DMat3::from_cols(
        column(DVec3::X, n.x),
        column(DVec3::Y, n.y),
        column(DVec3::Z, n.z),
    )))
}

/// Rotation by `angle` about the line through `point` with direction `axis`:
/// `T(point) R(axis, angle) T(-point)`. `None` when `axis` is zero or not finite.
///
/// ```
/// use nyquist_math::{affine3, glam::Vec3};
/// let c = Vec3::new(1.0, 2.0, 3.0);
/// let m = affine3::rotation_axis_about(c, Vec3::Y, 1.0).unwrap();
/// assert!((m.transform_point3(c) - c).length() < 1e-6);
/// ```
pub fn rotation_axis_about(point: Vec3, axis: Vec3, angle: f32) -> Option<Affine3A> {
    let p = point.as_dvec3();
    let r = rotation_axis_f64(axis.as_dvec3(), f64::from(angle))?;
    Some((DAffine3::from_translation(p) * r * DAffine3::from_translation(-p)).as_affine3a())
}

/// The product of `chain` in the order written: `compose(&[a, b, c]) == a * b * c`, which applies
/// `c` first (right to left). The empty chain is the identity.
///
/// ```
/// use nyquist_math::{affine3, glam::Vec3};
/// let m = affine3::compose(&[affine3::translation(Vec3::X), affine3::uniform_scale(2.0)]);
/// assert_eq!(m.transform_point3(Vec3::Y), Vec3::new(1.0, 2.0, 0.0));
/// ```
pub fn compose(chain: &[Affine3A]) -> Affine3A {
    chain.iter().fold(Affine3A::IDENTITY, |acc, m| acc * *m)
}

/// The inverse of `m`, or `None` when `m` is not finite or its linear part is singular to f32
/// precision (`|det L| <= SINGULARITY_THRESHOLD * |c0| |c1| |c2|`, Hadamard's bound, so the
/// test does not depend on the overall scale). Computed in f64, rounded once.
///
/// ```
/// use nyquist_math::{affine3, glam::{Affine3A, Vec3}};
/// let m = affine3::translation(Vec3::X) * affine3::rotation_y(0.7) * affine3::uniform_scale(3.0);
/// let inv = affine3::try_inverse(&m).unwrap();
/// assert!((m * inv).abs_diff_eq(Affine3A::IDENTITY, 1e-6));
/// assert!(affine3::try_inverse(&affine3::scale(Vec3::new(1.0, 1.0, 0.0))).is_none());
/// ```
pub fn try_inverse(m: &Affine3A) -> Option<Affine3A> {
    try_inverse_f64(&m.as_daffine3()).map(|inv| inv.as_affine3a())
}

/// [`try_inverse`] in f64 (same threshold).
///
/// ```
/// use nyquist_math::{affine3, glam::{DAffine3, DVec3}};
/// let inv = affine3::try_inverse_f64(&DAffine3::from_scale(DVec3::splat(1e20))).unwrap();
/// assert!((inv.matrix3.z_axis.z / 1e-20 - 1.0).abs() < 1e-15);
/// ```
pub fn try_inverse_f64(m: &DAffine3) -> Option<DAffine3> {
    if !m.is_finite() {
        return None;
    }
    let l = m.matrix3;
    if singular_ratio_3(l.x_axis, l.y_axis, l.z_axis) <= SINGULARITY_THRESHOLD {
        return None;
    }
    let inv = m.inverse();
    inv.is_finite().then_some(inv)
}

/// The inverse of a rigid map (rotation and translation only), by transposing the rotation:
/// `(R, t)^-1 = (R^T, -R^T t)`. Exact up to rounding and cheaper than a general inverse; the
/// caller promises that the linear part is orthonormal (check with [`orthonormality_error`]).
///
/// ```
/// use nyquist_math::{affine3, glam::{Affine3A, Vec3}};
/// let m = affine3::translation(Vec3::new(1.0, 2.0, 3.0)) * affine3::rotation_x(0.4);
/// assert!((m * affine3::inverse_rigid(&m)).abs_diff_eq(Affine3A::IDENTITY, 1e-6));
/// ```
pub fn inverse_rigid(m: &Affine3A) -> Affine3A {
    let rt = m.matrix3.transpose();
    Affine3A {
        matrix3: rt,
        translation: -(rt * m.translation),
    }
}

/// The normal matrix of `m`: the inverse transpose of its linear part, which keeps transformed
/// normals perpendicular to transformed surfaces (a normal is a covector: `n^T v = 0` must
/// survive `v -> L v`). `None` when the linear part is singular (see [`try_inverse`]).
/// The result does not preserve length; normalize after transforming.
///
/// ```
/// use nyquist_math::{affine3, glam::Vec3};
/// // A plane x = y, squashed in x: its normal must stay perpendicular to it.
/// let m = affine3::scale(Vec3::new(2.0, 1.0, 1.0));
/// let n = affine3::normal_matrix(&m).unwrap() * Vec3::new(1.0, -1.0, 0.0);
/// let tangent = m.transform_vector3(Vec3::new(1.0, 1.0, 0.0));
/// assert!(n.dot(tangent).abs() < 1e-6);
/// ```
pub fn normal_matrix(m: &Affine3A) -> Option<Mat3> {
    normal_matrix_f64(&m.as_daffine3()).map(|n| n.as_mat3())
}

/// [`normal_matrix`] in f64.
///
/// ```
/// use nyquist_math::{affine3, glam::DMat3};
/// let r = affine3::rotation_x_f64(0.35) * affine3::rotation_y_f64(-0.6);
/// // A rotation is its own normal matrix.
/// assert!(affine3::normal_matrix_f64(&r).unwrap().abs_diff_eq(r.matrix3, 1e-15));
/// ```
pub fn normal_matrix_f64(m: &DAffine3) -> Option<DMat3> {
    try_inverse_f64(&DAffine3::from_mat3(m.matrix3)).map(|inv| inv.matrix3.transpose())
}

/// [`normal_matrix`] scaled by the power of two that brings its largest absolute entry into
/// `[0.5, 1)`: the same normal directions with entries in [-1, 1], so that transforming and
/// normalizing in f32 neither overflows nor underflows whatever the model's scale (with
/// `scale(1e-20)` the plain normal matrix is `1e20 I`, and `|n|^2 = 1e40` overflows f32). A
/// power of two rounds nothing, so the entries are the normal matrix's own, rounded once.
/// Use it for shading normals that are renormalized anyway. `None` when the linear part is
/// singular.
///
/// ```
/// use nyquist_math::{affine3, glam::{Mat3, Vec3}};
/// let m = affine3::uniform_scale(1e-20);
/// let n = affine3::shading_normal_matrix(&m).unwrap();
/// assert!(n.x_axis.x >= 0.5 && n.x_axis.x < 1.0 && n.x_axis.y == 0.0);
/// assert_eq!((n * Vec3::Y).normalize(), Vec3::Y);
/// assert_eq!((affine3::normal_matrix(&m).unwrap() * Vec3::Y).normalize_or_zero(), Vec3::ZERO);
/// ```
pub fn shading_normal_matrix(m: &Affine3A) -> Option<Mat3> {
    shading_normal_matrix_f64(&m.as_daffine3()).map(|n| n.as_mat3())
}

/// [`shading_normal_matrix`] of an f64 transform, before rounding to f32.
///
/// ```
/// use nyquist_math::affine3;
/// let r = affine3::rotation_x_f64(0.35) * affine3::rotation_y_f64(-0.6);
/// let n = affine3::shading_normal_matrix_f64(&r).unwrap();
/// // A rotation's largest entry is below 1: its normal matrix is itself, unscaled.
/// assert!(n.abs_diff_eq(r.matrix3, 1e-15));
/// ```
pub fn shading_normal_matrix_f64(m: &DAffine3) -> Option<DMat3> {
    let n = normal_matrix_f64(m)?;
    let largest = [n.x_axis, n.y_axis, n.z_axis]
        .iter()
        .map(|c| c.abs().max_element())
        .fold(0.0, f64::max);
    if !(largest.is_finite() && largest > 0.0) {
        return None;
    }
    let exponent = largest.log2().floor() + 1.0;
    Some(n * (-exponent).exp2())
}

/// The cofactor matrix of the linear part, `det(L) L^-T`: the normal matrix without the division,
/// defined for every input (zero rows for a flattened axis) and satisfying
/// `cof(L) (a x b) = (L a) x (L b)`, so it maps a triangle's edge cross product to the transformed
/// triangle's, reflections included (the inverse transpose instead keeps "outward" outward).
///
/// ```
/// use nyquist_math::{affine3, glam::Vec3};
/// let m = affine3::scale(Vec3::new(2.0, 3.0, 0.0)); // singular: no normal matrix
/// assert!(affine3::normal_matrix(&m).is_none());
/// let cof = affine3::cofactor_matrix(&m);
/// assert_eq!(cof * Vec3::Z, Vec3::new(0.0, 0.0, 6.0)); // the flattened plane's normal
/// ```
pub fn cofactor_matrix(m: &Affine3A) -> Mat3 {
    let l = m.matrix3;
    // Columns of cof(L) are the cross products of pairs of columns of L.
    Mat3::from_cols(
        Vec3::from(l.y_axis.cross(l.z_axis)),
        Vec3::from(l.z_axis.cross(l.x_axis)),
        Vec3::from(l.x_axis.cross(l.y_axis)),
    )
}

/// How far `m` is from orthonormal: the largest entry of `|M^T M - I|` (computed in f64).
///
/// ```
/// use nyquist_math::{affine3, glam::Mat3};
/// assert!(affine3::orthonormality_error(&Mat3::from(affine3::rotation_z(1.0).matrix3)) < 1e-7);
/// assert_eq!(affine3::orthonormality_error(&Mat3::from_diagonal(glam::Vec3::new(1.0, 1.0, 2.0))), 3.0);
/// ```
pub fn orthonormality_error(m: &Mat3) -> f32 {
    let d = m.as_dmat3();
    let e = d.transpose() * d - DMat3::IDENTITY;
    [e.x_axis, e.y_axis, e.z_axis]
        .iter()
        .map(|c| c.abs().max_element())
        .fold(0.0, f64::max) as f32
}

/// The orthogonal matrix nearest to `m` (in the Frobenius norm): the orthogonal factor of its
/// polar decomposition, by Higham's scaled Newton iteration `X <- (g X + X^-T / g) / 2`
/// (N. J. Higham, "Computing the polar decomposition", SIAM J. Sci. Stat. Comput. 7, 1986),
/// in f64. Unlike Gram-Schmidt it treats the three axes alike. The sign of the determinant is
/// kept (a reflection stays a reflection). `None` when `m` is singular or not finite.
///
/// Use it to repair drift after composing many rotations.
///
/// ```
/// use nyquist_math::{affine3, glam::Mat3};
/// let drifted = Mat3::from(affine3::rotation_y(0.3).matrix3) * 1.001;
/// let fixed = affine3::reorthonormalize(&drifted).unwrap();
/// assert!(affine3::orthonormality_error(&fixed) < 1e-6);
/// ```
pub fn reorthonormalize(m: &Mat3) -> Option<Mat3> {
    reorthonormalize_f64(&m.as_dmat3()).map(|r| r.as_mat3())
}

/// [`reorthonormalize`] in f64.
///
/// ```
/// use nyquist_math::{affine3, glam::DMat3};
/// let r = affine3::reorthonormalize_f64(&(DMat3::IDENTITY * 3.0)).unwrap();
/// assert!(r.abs_diff_eq(DMat3::IDENTITY, 1e-15));
/// ```
pub fn reorthonormalize_f64(m: &DMat3) -> Option<DMat3> {
    if !m.is_finite() || singular_ratio_3(m.x_axis, m.y_axis, m.z_axis) <= SINGULARITY_THRESHOLD {
        return None;
    }
    let frobenius = |a: &DMat3| {
        (a.x_axis.length_squared() + a.y_axis.length_squared() + a.z_axis.length_squared()).sqrt()
    };
    let mut x = *m;
    // Quadratic convergence: a handful of steps reach f64 round-off from any conditioning the
    // threshold admits; the bound only guards against a non-converging loop.
    for _ in 0..64 {
        let inv_t = x.inverse().transpose();
        let gamma = (frobenius(&inv_t) / frobenius(&x)).sqrt();
        let next = (x * gamma + inv_t * (1.0 / gamma)) * 0.5;
        let step = frobenius(&(next - x));
        x = next;
        if step <= 1e-15 {
            break;
        }
    }
    x.is_finite().then_some(x)
}

/// [`reorthonormalize`] applied to the linear part of `m`; the translation is kept.
///
/// ```
/// use nyquist_math::{affine3, glam::{Mat3, Vec3}};
/// let mut m = affine3::translation(Vec3::X) * affine3::rotation_x(0.2);
/// m.matrix3 *= 1.01;
/// let fixed = affine3::reorthonormalize_affine(&m).unwrap();
/// assert!(affine3::orthonormality_error(&Mat3::from(fixed.matrix3)) < 1e-6);
/// assert_eq!(Vec3::from(fixed.translation), Vec3::X);
/// ```
pub fn reorthonormalize_affine(m: &Affine3A) -> Option<Affine3A> {
    let r = reorthonormalize(&Mat3::from(m.matrix3))?;
    Some(Affine3A {
        matrix3: Mat3A::from(r),
        translation: m.translation,
    })
}
