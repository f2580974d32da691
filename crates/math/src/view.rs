//! The view (camera, look-at) transform: world space to view space, where the camera sits at the
//! origin, looks down -Z, with +Y up and +X to the right (right-handed).
//!
//! In: the eye position, the gaze direction (or a point to look at) and an up direction. Out: an
//! [`Affine3A`] built the way the course derives it, translate then rotate:
//!
//! ```text
//! V = R_view * T(-eye),   g = gaze / |gaze|,  r = (g x up) / |g x up|,  u = r x g,
//! R_view = [ r^T ; u^T ; -g^T ]   (rows)
//! ```
//!
//! `R_view` maps `r -> +X`, `u -> +Y`, `-g -> +Z`. Its rows are orthonormal by construction, so
//! its inverse is its transpose (the tests check both), and [`crate::affine3::inverse_rigid`]
//! turns a view into the camera-to-world map.
//!
//! The `try_` functions return `None` for degenerate input (eye at the target, zero or
//! non-finite vectors, up parallel to the gaze). The plain ones never fail: they substitute a
//! documented fallback, which suits an interactive camera that may look straight down.
//!
//! ```
//! use nyquist_math::{try_look_at, glam::Vec3};
//! let v = try_look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y).unwrap();
//! assert_eq!(v.transform_point3(Vec3::ZERO), Vec3::new(0.0, 0.0, -5.0));
//! ```

use glam::{Affine3A, DAffine3, DMat3, DVec3, Vec3};

use crate::SINGULARITY_THRESHOLD;

/// The rotation `R_view` whose rows are `r`, `u`, `-g` (see the module docs), or `None` when
/// `gaze` or `up` is zero or not finite, or they are parallel: `|g x up| <= 1e-6 |up|` after
/// normalizing `g`, so up must be at least about 1e-6 radians away from the gaze line.
///
/// ```
/// use nyquist_math::{view, glam::{DMat3, DVec3}};
/// // Looking down -Z with +Y up needs no rotation.
/// assert_eq!(view::try_view_rotation_f64(-DVec3::Z, DVec3::Y), Some(DMat3::IDENTITY));
/// assert!(view::try_view_rotation_f64(DVec3::Y, DVec3::Y).is_none());
/// ```
pub fn try_view_rotation_f64(gaze: DVec3, up: DVec3) -> Option<DMat3> {
    let g = gaze.try_normalize()?;
    let up_len = up.length();
    if !(up_len.is_finite() && up_len > 0.0) {
        return None;
    }
    let side = g.cross(up);
    if side.length() <= SINGULARITY_THRESHOLD * up_len {
        return None;
    }
    let r = side.normalize();
    let u = r.cross(g);
    // Rows r, u, -g; glam stores columns, so build the transpose.
    Some(DMat3::from_cols(r, u, -g).transpose())
}

/// The view transform `R_view * T(-eye)` for a camera at `eye` looking along `gaze`, in f64.
/// `None` for degenerate input (see [`try_view_rotation_f64`]).
///
/// ```
/// use nyquist_math::{view, glam::DVec3};
/// let v = view::try_look_towards_f64(DVec3::new(0.0, 0.0, 5.0), -DVec3::Z, DVec3::Y).unwrap();
/// assert_eq!(v.transform_point3(DVec3::ZERO), DVec3::new(0.0, 0.0, -5.0));
/// ```
pub fn try_look_towards_f64(eye: DVec3, gaze: DVec3, up: DVec3) -> Option<DAffine3> {
    if !eye.is_finite() {
        return None;
    }
    let rotation = try_view_rotation_f64(gaze, up)?;
    // Translate first (the eye to the origin), then rotate the axes into place.
    Some(DAffine3::from_mat3(rotation) * DAffine3::from_translation(-eye))
}

/// [`try_look_towards_f64`] with the gaze `center - eye`. `None` when `eye == center` or for the
/// other degenerate inputs.
///
/// ```
/// use nyquist_math::{view, glam::DVec3};
/// let eye = DVec3::new(0.0, 0.0, 2.7309505665516336);
/// let v = view::try_look_at_f64(eye, DVec3::ZERO, DVec3::Y).unwrap();
/// // On the z axis, looking at the origin: just a translation by -eye.
/// assert_eq!(v.translation, -eye);
/// ```
pub fn try_look_at_f64(eye: DVec3, center: DVec3, up: DVec3) -> Option<DAffine3> {
    try_look_towards_f64(eye, center - eye, up)
}

/// [`try_look_towards_f64`] in f32 (built in f64, rounded once).
///
/// ```
/// use nyquist_math::{view, glam::Vec3};
/// let v = view::try_look_towards(Vec3::ZERO, Vec3::X, Vec3::Y).unwrap();
/// // Looking along +X: +X becomes the view direction -Z.
/// assert!((v.transform_vector3(Vec3::X) + Vec3::Z).length() < 1e-7);
/// ```
pub fn try_look_towards(eye: Vec3, gaze: Vec3, up: Vec3) -> Option<Affine3A> {
    try_look_towards_f64(eye.as_dvec3(), gaze.as_dvec3(), up.as_dvec3()).map(|v| v.as_affine3a())
}

/// [`try_look_at_f64`] in f32 (built in f64, rounded once).
///
/// ```
/// use nyquist_math::{view, glam::Vec3};
/// let eye = Vec3::new(3.0, 4.0, 5.0);
/// let v = view::try_look_at(eye, Vec3::ZERO, Vec3::Y).unwrap();
/// assert!(v.transform_point3(eye).length() < 1e-6);
/// assert!(view::try_look_at(eye, eye, Vec3::Y).is_none());
/// ```
pub fn try_look_at(eye: Vec3, center: Vec3, up: Vec3) -> Option<Affine3A> {
    try_look_towards(eye, center - eye, up)
}

/// The view transform for a camera at `eye` looking along `gaze`; never fails.
///
/// Fallbacks for degenerate input, in this order: a zero or non-finite gaze becomes `-Z`; an up
/// that is zero, non-finite or parallel to the gaze becomes the coordinate axis least aligned
/// with the gaze (the smallest `|g_i|`, x before y before z on ties); a non-finite eye becomes the
/// origin. Use [`try_look_towards`] to detect these cases instead.
///
/// ```
/// use nyquist_math::{view, glam::Vec3};
/// // Looking straight down with +Y up is degenerate; the fallback up is +X.
/// let v = view::look_towards(Vec3::new(0.0, 10.0, 0.0), -Vec3::Y, Vec3::Y);
/// assert!((v.transform_point3(Vec3::ZERO) - Vec3::new(0.0, 0.0, -10.0)).length() < 1e-6);
/// ```
pub fn look_towards(eye: Vec3, gaze: Vec3, up: Vec3) -> Affine3A {
    let eye = if eye.is_finite() { eye } else { Vec3::ZERO };
    let gaze = gaze
        .as_dvec3()
        .try_normalize()
        .map_or(-Vec3::Z, glam::DVec3::as_vec3);
    if let Some(v) = try_look_towards(eye, gaze, up) {
        return v;
    }
    let g = gaze.abs();
    let fallback_up = if g.x <= g.y && g.x <= g.z {
        Vec3::X
    } else if g.y <= g.z {
        Vec3::Y
    } else {
        Vec3::Z
    };
    // The least aligned axis is at least ~54.7 degrees from a unit gaze: never degenerate.
    try_look_towards(eye, gaze, fallback_up).unwrap_or(Affine3A::IDENTITY)
}

/// The view transform for a camera at `eye` looking at `center`; never fails. When
/// `eye == center` the gaze falls back to `-Z`; see [`look_towards`] for the other fallbacks.
///
/// ```
/// use nyquist_math::{look_at, glam::Vec3};
/// let v = look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y);
/// assert_eq!(v.transform_point3(Vec3::new(2.0, 0.0, -2.0)), Vec3::new(2.0, 0.0, -7.0));
/// ```
pub fn look_at(eye: Vec3, center: Vec3, up: Vec3) -> Affine3A {
    look_towards(eye, center - eye, up)
}
