//! Decomposition of affine maps into translation, rotation, shear and scale.
//!
//! In: an [`Affine2`] or [`Affine3A`]. Out: the factors of
//!
//! ```text
//! 2D:  M = T(t) R(angle) H(shear) S(sx, sy),     H = [1 k; 0 1]
//! 3D:  M = T(t) R(q)     H(shear) S(sx, sy, sz), H = [1 hxy hxz; 0 1 hyz; 0 0 1]
//! ```
//!
//! which exist and are unique for every non-singular linear part with a positive determinant:
//! `R H S` is the QR decomposition of the linear part (Gram-Schmidt on its columns, in f64), with
//! the positive diagonal of `R` split into the shear `H` and the scale `S`. A pure
//! translate-rotate-scale map gives a zero shear.
//!
//! Singular maps (see [`crate::SINGULARITY_THRESHOLD`]), non-finite ones, and reflections
//! (negative determinant, which no rotation with positive scales reproduces) are reported as a
//! [`DecomposeError`]. The `*_with_reflection` variants instead return the reflection as a
//! negative last scale factor (`sy` in 2D, `sz` in 3D).
//!
//! ```
//! use nyquist_math::{affine2, decompose::decompose2, glam::Vec2};
//! let d = decompose2(&(affine2::translation(Vec2::Y) * affine2::scale(2.0))).unwrap();
//! assert_eq!((d.translation, d.scale, d.angle, d.shear), (Vec2::Y, Vec2::splat(2.0), 0.0, 0.0));
//! ```

use std::fmt;

use glam::{Affine2, Affine3A, DMat2, DMat3, DQuat, DVec2, DVec3, Quat, Vec2, Vec3};

use crate::{SINGULARITY_THRESHOLD, singular_ratio_2, singular_ratio_3};

/// Why an affine map has no decomposition.
///
/// ```
/// use nyquist_math::decompose::{decompose2, DecomposeError};
/// use nyquist_math::affine2;
/// assert_eq!(decompose2(&affine2::scale_xy(1.0, -1.0)), Err(DecomposeError::Reflection));
/// assert_eq!(decompose2(&affine2::scale(0.0)), Err(DecomposeError::Singular));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DecomposeError {
    /// An entry is NaN or infinite.
    NotFinite,
    /// The linear part is singular to f32 precision.
    Singular,
    /// The determinant is negative: the map mirrors, so no rotation with positive scales matches.
    Reflection,
}

impl fmt::Display for DecomposeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::NotFinite => "transform has a non-finite entry",
            Self::Singular => "transform is singular",
            Self::Reflection => "transform is a reflection (negative determinant)",
        })
    }
}

impl std::error::Error for DecomposeError {}

/// The factors of a 2D affine map: `T(translation) R(angle) H(shear) S(scale)`.
///
/// ```
/// use nyquist_math::decompose::Decomposition2;
/// use nyquist_math::glam::Vec2;
/// let d = Decomposition2 { translation: Vec2::X, angle: 0.0, shear: 0.0, scale: Vec2::ONE };
/// assert_eq!(d.to_affine().transform_point2(Vec2::ZERO), Vec2::X);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decomposition2 {
    /// The translation `t`.
    pub translation: Vec2,
    /// The counter-clockwise rotation angle, radians, in (-pi, pi].
    pub angle: f32,
    /// The horizontal shear `k` of `H = [1 k; 0 1]`.
    pub shear: f32,
    /// The axis scales (positive, except `scale.y` from [`decompose2_with_reflection`]).
    pub scale: Vec2,
}

impl Decomposition2 {
    /// The map these factors compose to (in f64, rounded once).
    ///
    /// ```
    /// use nyquist_math::{affine2, decompose::decompose2, glam::Vec2};
    /// let m = affine2::translation(Vec2::new(1.0, 2.0)) * affine2::rotation(0.5) * affine2::scale_xy(2.0, 3.0);
    /// assert!(decompose2(&m).unwrap().to_affine().abs_diff_eq(m, 1e-6));
    /// ```
    pub fn to_affine(&self) -> Affine2 {
        let (sin, cos) = f64::from(self.angle).sin_cos();
        let rotation = DMat2::from_cols(DVec2::new(cos, sin), DVec2::new(-sin, cos));
        let shear = DMat2::from_cols(DVec2::X, DVec2::new(f64::from(self.shear), 1.0));
        let scale = DMat2::from_diagonal(self.scale.as_dvec2());
        let linear = (rotation * shear * scale).as_mat2();
        Affine2::from_mat2_translation(linear, self.translation)
    }
}

/// The factors of a 3D affine map: `T(translation) R(rotation) H(shear) S(scale)`.
///
/// ```
/// use nyquist_math::decompose::Decomposition3;
/// use nyquist_math::glam::{Quat, Vec3};
/// let d = Decomposition3 { translation: Vec3::Z, rotation: Quat::IDENTITY, shear: Vec3::ZERO, scale: Vec3::splat(2.0) };
/// assert_eq!(d.to_affine().transform_point3(Vec3::X), Vec3::new(2.0, 0.0, 1.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decomposition3 {
    /// The translation `t`.
    pub translation: Vec3,
    /// The rotation, a unit quaternion.
    pub rotation: Quat,
    /// The shears `(hxy, hxz, hyz)` of `H = [1 hxy hxz; 0 1 hyz; 0 0 1]`.
    pub shear: Vec3,
    /// The axis scales (positive, except `scale.z` from [`decompose3_with_reflection`]).
    pub scale: Vec3,
}

impl Decomposition3 {
    /// The map these factors compose to (in f64, rounded once).
    ///
    /// ```
    /// use nyquist_math::{affine3, decompose::decompose3, glam::Vec3};
    /// let m = affine3::rotation_y(0.4) * affine3::scale(Vec3::new(1.0, 2.0, 3.0));
    /// assert!(decompose3(&m).unwrap().to_affine().abs_diff_eq(m, 1e-6));
    /// ```
    pub fn to_affine(&self) -> Affine3A {
        let rotation = DMat3::from_quat(self.rotation.as_dquat().normalize());
        let s = self.shear.as_dvec3();
        let shear = DMat3::from_cols(
            DVec3::X,
            DVec3::new(s.x, 1.0, 0.0),
            DVec3::new(s.y, s.z, 1.0),
        );
        let scale = DMat3::from_diagonal(self.scale.as_dvec3());
        Affine3A::from_mat3_translation((rotation * shear * scale).as_mat3(), self.translation)
    }
}

/// Decomposes a 2D affine map; reflections are an error.
///
/// ```
/// use nyquist_math::{affine2, decompose::decompose2, glam::Vec2};
/// let m = affine2::rotation(0.3) * affine2::shear_x(0.5) * affine2::scale_xy(2.0, 4.0);
/// let d = decompose2(&m).unwrap();
/// assert!((d.angle - 0.3).abs() < 1e-6 && (d.shear - 0.5).abs() < 1e-6);
/// assert!((d.scale - Vec2::new(2.0, 4.0)).length() < 1e-5);
/// ```
pub fn decompose2(m: &Affine2) -> Result<Decomposition2, DecomposeError> {
    let d = decompose2_with_reflection(m)?;
    if d.scale.y < 0.0 {
        return Err(DecomposeError::Reflection);
    }
    Ok(d)
}

/// Decomposes a 2D affine map; a reflection comes back as a negative `scale.y`.
///
/// ```
/// use nyquist_math::{affine2, decompose::decompose2_with_reflection};
/// let d = decompose2_with_reflection(&affine2::scale_xy(2.0, -3.0)).unwrap();
/// assert_eq!((d.angle, d.scale.x, d.scale.y), (0.0, 2.0, -3.0));
/// ```
pub fn decompose2_with_reflection(m: &Affine2) -> Result<Decomposition2, DecomposeError> {
    if !m.is_finite() {
        return Err(DecomposeError::NotFinite);
    }
    let l = m.matrix2;
    let (c0, c1) = (l.x_axis.as_dvec2(), l.y_axis.as_dvec2());
    if singular_ratio_2(c0, c1) <= SINGULARITY_THRESHOLD {
        return Err(DecomposeError::Singular);
    }
    // L = R [sx  k sy; 0  sy]: sx = |c0|, R from c0's direction, then R^T c1 = (k sy, sy).
    let sx = c0.length();
    let det = c0.perp_dot(c1);
    let sy = det / sx;
    let shear = c0.dot(c1) / det;
    Ok(Decomposition2 {
        translation: m.translation,
        angle: c0.y.atan2(c0.x) as f32,
        shear: shear as f32,
        scale: DVec2::new(sx, sy).as_vec2(),
    })
}

/// Decomposes a 3D affine map; reflections are an error.
///
/// ```
/// use nyquist_math::{affine3, decompose::decompose3, glam::{Quat, Vec3}};
/// let q = Quat::from_rotation_x(0.35) * Quat::from_rotation_y(-0.6);
/// let m = affine3::translation(Vec3::ONE) * glam::Affine3A::from_quat(q) * affine3::uniform_scale(2.0);
/// let d = decompose3(&m).unwrap();
/// assert!(d.rotation.angle_between(q) < 1e-3 && d.shear.length() < 1e-6);
/// assert!((d.scale - Vec3::splat(2.0)).length() < 1e-5);
/// ```
pub fn decompose3(m: &Affine3A) -> Result<Decomposition3, DecomposeError> {
    let d = decompose3_with_reflection(m)?;
    if d.scale.z < 0.0 {
        return Err(DecomposeError::Reflection);
    }
    Ok(d)
}

/// Decomposes a 3D affine map; a reflection comes back as a negative `scale.z`.
///
/// ```
/// use nyquist_math::{affine3, decompose::decompose3_with_reflection, glam::Vec3};
/// let d = decompose3_with_reflection(&affine3::scale(Vec3::new(1.0, 1.0, -2.0))).unwrap();
/// assert_eq!(d.scale, Vec3::new(1.0, 1.0, -2.0));
/// ```
pub fn decompose3_with_reflection(m: &Affine3A) -> Result<Decomposition3, DecomposeError> {
    if !m.is_finite() {
        return Err(DecomposeError::NotFinite);
    }
    let l = m.matrix3;
    let (c0, c1, c2) = (
        Vec3::from(l.x_axis).as_dvec3(),
        Vec3::from(l.y_axis).as_dvec3(),
        Vec3::from(l.z_axis).as_dvec3(),
    );
    if singular_ratio_3(c0, c1, c2) <= SINGULARITY_THRESHOLD {
        return Err(DecomposeError::Singular);
    }
    // Modified Gram-Schmidt: L = Q U, U upper triangular with a positive diagonal.
    let sx = c0.length();
    let q0 = c0 / sx;
    let u01 = q0.dot(c1);
    let c1_perp = c1 - u01 * q0;
    let sy = c1_perp.length();
    let q1 = c1_perp / sy;
    let u02 = q0.dot(c2);
    let c2_rest = c2 - u02 * q0;
    let u12 = q1.dot(c2_rest);
    let c2_perp = c2_rest - u12 * q1;
    let mut sz = c2_perp.length();
    let mut q2 = c2_perp / sz;
    // Q is a rotation or a reflection; move a reflection into the sign of sz.
    if q0.cross(q1).dot(q2) < 0.0 {
        q2 = -q2;
        sz = -sz;
    }
    let rotation = DQuat::from_mat3(&DMat3::from_cols(q0, q1, q2)).normalize();
    Ok(Decomposition3 {
        translation: Vec3::from(m.translation),
        rotation: rotation.as_quat(),
        shear: DVec3::new(u01 / sy, u02 / sz, u12 / sz).as_vec3(),
        scale: DVec3::new(sx, sy, sz).as_vec3(),
    })
}

/// Composes translation, rotation and scale (no shear): `T(t) R(q) S(s)`, the inverse of
/// [`decompose3`] for such maps.
///
/// ```
/// use nyquist_math::decompose::compose_trs;
/// use nyquist_math::glam::{Quat, Vec3};
/// let m = compose_trs(Vec3::X, Quat::IDENTITY, Vec3::splat(3.0));
/// assert_eq!(m.transform_point3(Vec3::Y), Vec3::new(1.0, 3.0, 0.0));
/// ```
pub fn compose_trs(translation: Vec3, rotation: Quat, scale: Vec3) -> Affine3A {
    Decomposition3 {
        translation,
        rotation,
        shear: Vec3::ZERO,
        scale,
    }
    .to_affine()
}
