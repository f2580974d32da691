//! Points and vectors in homogeneous coordinates, kept apart.
//!
//! nyquist stores points and vectors both as glam's [`Vec3`] and keeps them apart by the
//! operation's name, as glam does: `transform_point3` (w = 1, translation applies) against
//! `transform_vector3` (w = 0, translation ignored), and [`crate::normal_matrix`] for normals. The
//! helpers here make the fourth coordinate explicit where a 4x4 matrix is involved.
//!
//! ```
//! use nyquist_math::{affine3, homogeneous::{point, vector}, glam::{Mat4, Vec3}};
//! let m = Mat4::from(affine3::translation(Vec3::Z));
//! assert_eq!((m * point(Vec3::X)).truncate(), Vec3::new(1.0, 0.0, 1.0));
//! assert_eq!((m * vector(Vec3::X)).truncate(), Vec3::X);
//! ```

use glam::{DMat4, Mat4, Vec3, Vec4};

use crate::SINGULARITY_THRESHOLD;

/// The homogeneous form of a point: `(p, 1)`.
///
/// ```
/// use nyquist_math::{homogeneous::point, glam::{Vec3, Vec4}};
/// assert_eq!(point(Vec3::X), Vec4::new(1.0, 0.0, 0.0, 1.0));
/// ```
pub fn point(p: Vec3) -> Vec4 {
    p.extend(1.0)
}

/// The homogeneous form of a direction vector: `(v, 0)`, unaffected by translation.
///
/// ```
/// use nyquist_math::{affine3, homogeneous::vector, glam::{Mat4, Vec3}};
/// let m = Mat4::from(affine3::translation(Vec3::ONE));
/// assert_eq!(m * vector(Vec3::X), vector(Vec3::X));
/// ```
pub fn vector(v: Vec3) -> Vec4 {
    v.extend(0.0)
}

/// The perspective divide: `(x, y, z) / w`, or `None` when `w` is zero or the result is not
/// finite (a point at infinity or on the eye plane).
///
/// ```
/// use nyquist_math::{homogeneous::divide, glam::{Vec3, Vec4}};
/// assert_eq!(divide(Vec4::new(2.0, 4.0, 6.0, 2.0)), Some(Vec3::new(1.0, 2.0, 3.0)));
/// assert_eq!(divide(Vec4::new(1.0, 0.0, 0.0, 0.0)), None);
/// ```
pub fn divide(h: Vec4) -> Option<Vec3> {
    if h.w == 0.0 {
        return None;
    }
    let p = h.truncate() / h.w;
    p.is_finite().then_some(p)
}

/// Applies a projective matrix to a point and divides by w: `divide(m * (p, 1))`.
///
/// ```
/// use nyquist_math::{homogeneous::project_point, perspective, DepthRange, glam::Vec3};
/// let p = perspective(1.0, 1.0, 1.0, 10.0, DepthRange::ZeroToOne);
/// assert!(project_point(&p, Vec3::new(0.0, 0.0, -1.0)).unwrap().z.abs() < 1e-6);
/// assert_eq!(project_point(&p, Vec3::ZERO), None); // the eye itself
/// ```
pub fn project_point(m: &Mat4, p: Vec3) -> Option<Vec3> {
    divide(*m * point(p))
}

/// The inverse of a projective (or any) 4x4 matrix, or `None` when it is not finite or singular
/// to f32 precision (`|det| <= SINGULARITY_THRESHOLD * product of column lengths`, as for the
/// affine inverses). Computed in f64, rounded once. Use it to unproject: NDC back to view space.
///
/// ```
/// use nyquist_math::{homogeneous::{project_point, try_inverse4}, perspective, DepthRange, glam::Vec3};
/// let p = perspective(1.0, 1.5, 0.1, 100.0, DepthRange::ZeroToOne);
/// let inv = try_inverse4(&p).unwrap();
/// let view = Vec3::new(1.0, -2.0, -7.0);
/// let back = project_point(&inv, project_point(&p, view).unwrap()).unwrap();
/// assert!((back - view).length() < 1e-4);
/// assert_eq!(try_inverse4(&glam::Mat4::ZERO), None);
/// ```
pub fn try_inverse4(m: &Mat4) -> Option<Mat4> {
    let d = m.as_dmat4();
    if !d.is_finite() {
        return None;
    }
    let columns = [d.x_axis, d.y_axis, d.z_axis, d.w_axis];
    let mut unit = [glam::DVec4::ZERO; 4];
    for (u, c) in unit.iter_mut().zip(columns) {
        *u = c.try_normalize()?;
    }
    let ratio = DMat4::from_cols(unit[0], unit[1], unit[2], unit[3])
        .determinant()
        .abs();
    if ratio <= SINGULARITY_THRESHOLD {
        return None;
    }
    let inv = d.inverse();
    inv.is_finite().then(|| inv.as_mat4())
}
