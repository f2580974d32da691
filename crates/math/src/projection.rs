//! Projections: view space (right-handed, camera down -Z) to clip space, as [`Mat4`] / [`DMat4`].
//!
//! In: the view volume, with `near` and `far` as positive distances in front of the camera (the
//! planes `z = -near` and `z = -far`), and a [`DepthConvention`]. Out: a clip-space matrix. Divide
//! by `w` to get NDC: x and y in [-1, 1] (y up), z in the chosen depth range.
//!
//! # Where the closed forms come from
//!
//! [`course`] builds the matrices exactly as the course notes derive them: the orthographic box
//! `[l,r] x [b,t] x [f,n]` (with `n > f` the planes' z-coordinates, both negative) is translated to
//! the origin and scaled to the cube `[-1,1]^3`, and the perspective projection is
//! `M_persp = M_ortho * M_persp->ortho`, where the "squish" `M_persp->ortho` keeps the near plane
//! fixed and pulls the frustum into the box. That cube maps the near plane to `z = +1` (it keeps
//! the view space's handedness) and its perspective matrix has `w = z` (negative in front of the
//! camera). The closed forms below flip z and, for perspective, negate the whole matrix (the same
//! projective map) so that `w = -z > 0` in front of the camera, as near-plane clipping needs; then
//! the depth is remapped to the convention asked for. The tests prove
//! `closed form == -(course::to_clip(depth) * course::perspective(..))` to rounding.
//!
//! With `N = near`, `F = far`, focal length `f = cot(fovy / 2)`, and `z_clip = A z + B`,
//! `w_clip = -z`:
//!
//! | convention | near -> far | A | B | A (F = inf) | B (F = inf) |
//! |---|---|---|---|---|---|
//! | `[-1, 1]` (OpenGL) | -1 -> 1 | -(F+N)/(F-N) | -2FN/(F-N) | -1 | -2N |
//! | `[0, 1]` | 0 -> 1 | -F/(F-N) | -FN/(F-N) | -1 | -N |
//! | `[0, 1]` reversed | 1 -> 0 | N/(F-N) | FN/(F-N) | 0 | N |
//! | `[-1, 1]` reversed | 1 -> -1 | (F+N)/(F-N) | 2FN/(F-N) | 1 | 2N |
//!
//! Reversed `[0, 1]` with an f32 depth buffer (test GREATER) is the precise choice (see
//! [`crate::depth_precision`]). Note that the course's own cube is, in z/w, the reversed
//! `[-1, 1]` convention.
//!
//! All matrices are evaluated in f64 and rounded to f32 once. The plain functions do not check
//! their input (a zero aspect gives infinities, as in glam); [`try_perspective`] and
//! [`try_orthographic`] validate it.
//!
//! ```
//! use nyquist_math::{perspective, perspective_reversed, DepthRange, glam::Vec3};
//! let std = perspective(1.0, 1.0, 0.5, 10.0, DepthRange::ZeroToOne);
//! let rev = perspective_reversed(1.0, 1.0, 0.5, 10.0, DepthRange::ZeroToOne);
//! let p = Vec3::new(0.0, 0.0, -10.0);
//! assert!((std.project_point3(p).z - 1.0).abs() < 1e-6 && rev.project_point3(p).z.abs() < 1e-6);
//! ```

use std::fmt;

use glam::{DMat4, DVec4, Mat4};

/// The NDC depth range a projection maps `[near, far]` onto.
///
/// ```
/// use nyquist_math::DepthRange;
/// assert_eq!(DepthRange::ZeroToOne.standard().far_ndc(), 1.0);
/// assert_eq!(DepthRange::ZeroToOne.reversed().far_ndc(), 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DepthRange {
    /// z/w in [0, 1] (Direct3D, Vulkan, Metal, and the nyquist renderer).
    ZeroToOne,
    /// z/w in [-1, 1] (OpenGL, and the course's canonical cube).
    NegOneToOne,
}

impl DepthRange {
    /// This range with near at its low end and far at its high end (test LESS).
    ///
    /// ```
    /// use nyquist_math::DepthRange;
    /// assert_eq!(DepthRange::NegOneToOne.standard().near_ndc(), -1.0);
    /// ```
    pub const fn standard(self) -> DepthConvention {
        DepthConvention {
            range: self,
            reversed: false,
        }
    }

    /// This range with near at its high end and far at its low end (test GREATER).
    ///
    /// ```
    /// use nyquist_math::DepthRange;
    /// assert_eq!(DepthRange::NegOneToOne.reversed().near_ndc(), 1.0);
    /// ```
    pub const fn reversed(self) -> DepthConvention {
        DepthConvention {
            range: self,
            reversed: true,
        }
    }
}

/// A depth range and its direction: where the near and far planes land in NDC z.
///
/// ```
/// use nyquist_math::{DepthConvention, DepthRange};
/// let d = DepthConvention::new(DepthRange::ZeroToOne, true);
/// assert_eq!((d.near_ndc(), d.far_ndc()), (1.0, 0.0));
/// assert_eq!(d, DepthRange::ZeroToOne.reversed());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct DepthConvention {
    /// The NDC z interval.
    pub range: DepthRange,
    /// `true`: near maps to the high end of the range and far to the low end.
    pub reversed: bool,
}

impl DepthConvention {
    /// OpenGL's: near -> -1, far -> 1.
    ///
    /// ```
    /// use nyquist_math::DepthConvention;
    /// assert_eq!(DepthConvention::OPENGL.far_ndc(), 1.0);
    /// ```
    pub const OPENGL: Self = DepthRange::NegOneToOne.standard();

    /// The convention from its two parts.
    ///
    /// ```
    /// use nyquist_math::{DepthConvention, DepthRange};
    /// assert_eq!(DepthConvention::new(DepthRange::NegOneToOne, false), DepthConvention::OPENGL);
    /// ```
    pub const fn new(range: DepthRange, reversed: bool) -> Self {
        Self { range, reversed }
    }

    /// NDC z of the near plane.
    ///
    /// ```
    /// use nyquist_math::DepthRange;
    /// assert_eq!(DepthRange::ZeroToOne.standard().near_ndc(), 0.0);
    /// ```
    pub const fn near_ndc(self) -> f64 {
        match (self.range, self.reversed) {
            (DepthRange::ZeroToOne, false) => 0.0,
            (DepthRange::NegOneToOne, false) => -1.0,
            (_, true) => 1.0,
        }
    }

    /// NDC z of the far plane.
    ///
    /// ```
    /// use nyquist_math::DepthRange;
    /// assert_eq!(DepthRange::NegOneToOne.reversed().far_ndc(), -1.0);
    /// ```
    pub const fn far_ndc(self) -> f64 {
        match (self.range, self.reversed) {
            (_, false) => 1.0,
            (DepthRange::ZeroToOne, true) => 0.0,
            (DepthRange::NegOneToOne, true) => -1.0,
        }
    }
}

/// Why a projection's parameters were rejected by [`try_perspective`] or [`try_orthographic`].
///
/// ```
/// use nyquist_math::{try_perspective, DepthRange, ProjectionError};
/// let e = try_perspective(1.0, 1.0, 0.0, 10.0, DepthRange::ZeroToOne.standard());
/// assert_eq!(e, Err(ProjectionError::Near));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProjectionError {
    /// A parameter is NaN or infinite (only `far` may be infinite, for perspective).
    NotFinite,
    /// The vertical field of view is not in (0, pi).
    FieldOfView,
    /// The aspect ratio is not positive.
    Aspect,
    /// `near` is not positive (perspective) or negative (orthographic).
    Near,
    /// `far` is not greater than `near`.
    Far,
    /// `left == right` or `bottom == top`.
    EmptyExtent,
}

impl fmt::Display for ProjectionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::NotFinite => "projection parameter is not finite",
            Self::FieldOfView => "vertical field of view must lie in (0, pi) radians",
            Self::Aspect => "aspect ratio must be positive",
            Self::Near => "near distance out of range (perspective: > 0, orthographic: >= 0)",
            Self::Far => "far distance must be greater than near",
            Self::EmptyExtent => "left/right or bottom/top coincide",
        })
    }
}

impl std::error::Error for ProjectionError {}

/// `(A, B)` of `z_clip = A z_view + B` for a perspective projection (`w_clip = -z_view`): the
/// table in the module docs. `far = inf` takes the limit.
fn perspective_depth(near: f64, far: f64, depth: DepthConvention) -> (f64, f64) {
    if far == f64::INFINITY {
        return match (depth.range, depth.reversed) {
            (DepthRange::NegOneToOne, false) => (-1.0, -2.0 * near),
            (DepthRange::ZeroToOne, false) => (-1.0, -near),
            (DepthRange::ZeroToOne, true) => (0.0, near),
            (DepthRange::NegOneToOne, true) => (1.0, 2.0 * near),
        };
    }
    let depth_span = far - near;
    match (depth.range, depth.reversed) {
        (DepthRange::NegOneToOne, false) => {
            (-(far + near) / depth_span, -2.0 * far * near / depth_span)
        }
        (DepthRange::ZeroToOne, false) => (-far / depth_span, -far * near / depth_span),
        (DepthRange::ZeroToOne, true) => (near / depth_span, far * near / depth_span),
        (DepthRange::NegOneToOne, true) => {
            ((far + near) / depth_span, 2.0 * far * near / depth_span)
        }
    }
}

/// The perspective matrix from its scalars: `x_c = sx x + ox z`, `y_c = sy y + oy z`,
/// `z_c = a z + b`, `w_c = -z`.
fn perspective_from_parts(sx: f64, sy: f64, ox: f64, oy: f64, (a, b): (f64, f64)) -> DMat4 {
    DMat4::from_cols(
        DVec4::new(sx, 0.0, 0.0, 0.0),
        DVec4::new(0.0, sy, 0.0, 0.0),
        DVec4::new(ox, oy, a, -1.0),
        DVec4::new(0.0, 0.0, b, 0.0),
    )
}

/// The symmetric perspective projection in f64, closed form: vertical field of view `fovy`
/// (radians), `aspect = width / height`, near and far as positive distances. `far` may be
/// `f64::INFINITY` for an infinite far plane. `x_c = f / aspect * x`, `y_c = f * y` with
/// `f = cos(fovy/2) / sin(fovy/2)`.
///
/// ```
/// use nyquist_math::{perspective_f64, DepthRange, glam::DVec4};
/// let p = perspective_f64(1.0, 1.5, 0.1, 100.0, DepthRange::ZeroToOne.standard());
/// let near = p * DVec4::new(0.0, 0.0, -0.1, 1.0);
/// assert!((near.z / near.w).abs() < 1e-12);
/// ```
pub fn perspective_f64(
    fovy: f64,
    aspect: f64,
    near: f64,
    far: f64,
    depth: DepthConvention,
) -> DMat4 {
    let (sin, cos) = (0.5 * fovy).sin_cos();
    let focal = cos / sin;
    perspective_from_parts(
        focal / aspect,
        focal,
        0.0,
        0.0,
        perspective_depth(near, far, depth),
    )
}

/// [`perspective_f64`] with the aspect given as a frame size, rounded exactly as GLM's
/// `perspectiveFov` and vek's `perspective_fov_rh_no` do: `h = cos(fovy/2) / sin(fovy/2)`,
/// `x scale = h * height / width`. This is the formula of `SCENES.md` section 2; with
/// [`DepthConvention::OPENGL`] it reproduces that scene's f32 MVP bit for bit.
///
/// ```
/// use nyquist_math::{perspective_fov_f64, DepthConvention};
/// let p = perspective_fov_f64(45f64.to_radians(), 1920.0, 1080.0, 0.1, 100.0, DepthConvention::OPENGL);
/// assert_eq!(p.y_axis.y, 2.414213562373095);
/// ```
pub fn perspective_fov_f64(
    fovy: f64,
    width: f64,
    height: f64,
    near: f64,
    far: f64,
    depth: DepthConvention,
) -> DMat4 {
    let (sin, cos) = (0.5 * fovy).sin_cos();
    let h = cos / sin;
    perspective_from_parts(
        h * height / width,
        h,
        0.0,
        0.0,
        perspective_depth(near, far, depth),
    )
}

/// A general (possibly off-center) perspective frustum in f64, like `glFrustum`: `l, r, b, t`
/// bound the window on the near plane `z = -near`. `far` may be infinite.
///
/// ```
/// use nyquist_math::{frustum_f64, DepthConvention, glam::DVec4};
/// let p = frustum_f64(-1.0, 3.0, -1.0, 1.0, 1.0, 10.0, DepthConvention::OPENGL);
/// let c = p * DVec4::new(3.0, 1.0, -1.0, 1.0); // the near window's top-right corner
/// assert_eq!(c.truncate() / c.w, glam::DVec3::new(1.0, 1.0, -1.0));
/// ```
pub fn frustum_f64(
    l: f64,
    r: f64,
    b: f64,
    t: f64,
    near: f64,
    far: f64,
    depth: DepthConvention,
) -> DMat4 {
    perspective_from_parts(
        2.0 * near / (r - l),
        2.0 * near / (t - b),
        (r + l) / (r - l),
        (t + b) / (t - b),
        perspective_depth(near, far, depth),
    )
}

/// The orthographic projection of the box `[l,r] x [b,t] x [-far,-near]` in f64 (like
/// `glOrtho`: near and far are distances in front of the camera, and may be negative to reach
/// behind it). `z_clip = A z + B`, `w = 1`.
///
/// ```
/// use nyquist_math::{orthographic_f64, DepthRange, glam::DVec3};
/// let o = orthographic_f64(-2.0, 2.0, -1.0, 1.0, 1.0, 5.0, DepthRange::ZeroToOne.standard());
/// assert_eq!(o.project_point3(DVec3::new(2.0, 1.0, -5.0)), DVec3::new(1.0, 1.0, 1.0));
/// ```
pub fn orthographic_f64(
    l: f64,
    r: f64,
    b: f64,
    t: f64,
    near: f64,
    far: f64,
    depth: DepthConvention,
) -> DMat4 {
    let depth_span = far - near;
    let (a, bz) = match (depth.range, depth.reversed) {
        (DepthRange::NegOneToOne, false) => (-2.0 / depth_span, -(far + near) / depth_span),
        (DepthRange::ZeroToOne, false) => (-1.0 / depth_span, -near / depth_span),
        (DepthRange::ZeroToOne, true) => (1.0 / depth_span, far / depth_span),
        (DepthRange::NegOneToOne, true) => (2.0 / depth_span, (far + near) / depth_span),
    };
    DMat4::from_cols(
        DVec4::new(2.0 / (r - l), 0.0, 0.0, 0.0),
        DVec4::new(0.0, 2.0 / (t - b), 0.0, 0.0),
        DVec4::new(0.0, 0.0, a, 0.0),
        DVec4::new(-(r + l) / (r - l), -(t + b) / (t - b), bz, 1.0),
    )
}

/// [`perspective_f64`] for f32 parameters, rounded once to f32.
fn perspective_rounded(
    fovy: f32,
    aspect: f32,
    near: f32,
    far: f64,
    depth: DepthConvention,
) -> Mat4 {
    perspective_f64(
        f64::from(fovy),
        f64::from(aspect),
        f64::from(near),
        far,
        depth,
    )
    .as_mat4()
}

/// The symmetric perspective projection, closed form (near -> the low end of `depth`, far -> the
/// high end). Right-handed, camera down -Z, `near` and `far` positive distances.
///
/// ```
/// use nyquist_math::{perspective, DepthRange, glam::Vec3};
/// let p = perspective(45f32.to_radians(), 1.0, 0.1, 50.0, DepthRange::NegOneToOne);
/// assert!((p.project_point3(Vec3::new(0.0, 0.0, -0.1)).z + 1.0).abs() < 1e-5);
/// assert!((p.project_point3(Vec3::new(0.0, 0.0, -50.0)).z - 1.0).abs() < 1e-5);
/// ```
pub fn perspective(fovy_radians: f32, aspect: f32, near: f32, far: f32, depth: DepthRange) -> Mat4 {
    perspective_rounded(fovy_radians, aspect, near, f64::from(far), depth.standard())
}

/// [`perspective`] with reversed depth: near -> the high end of `depth` (1), far -> the low end
/// (0 or -1). Use with a depth test GREATER and a clear to the far value.
///
/// ```
/// use nyquist_math::{perspective_reversed, DepthRange, glam::Vec3};
/// let p = perspective_reversed(1.0, 1.0, 0.1, 100.0, DepthRange::ZeroToOne);
/// assert!((p.project_point3(Vec3::new(0.0, 0.0, -0.1)).z - 1.0).abs() < 1e-6);
/// assert!(p.project_point3(Vec3::new(0.0, 0.0, -100.0)).z.abs() < 1e-6);
/// ```
pub fn perspective_reversed(
    fovy_radians: f32,
    aspect: f32,
    near: f32,
    far: f32,
    depth: DepthRange,
) -> Mat4 {
    perspective_rounded(fovy_radians, aspect, near, f64::from(far), depth.reversed())
}

/// [`perspective`] with the far plane at infinity: near -> the low end of `depth`, points at
/// infinity -> the high end.
///
/// ```
/// use nyquist_math::{perspective_infinite, DepthRange, glam::Vec3};
/// let p = perspective_infinite(1.0, 1.0, 0.5, DepthRange::ZeroToOne);
/// assert_eq!(p.project_point3(Vec3::new(0.0, 0.0, -0.5)).z, 0.0);
/// assert!(p.project_point3(Vec3::new(0.0, 0.0, -1e30)).z <= 1.0);
/// ```
pub fn perspective_infinite(fovy_radians: f32, aspect: f32, near: f32, depth: DepthRange) -> Mat4 {
    perspective_rounded(fovy_radians, aspect, near, f64::INFINITY, depth.standard())
}

/// Reversed depth with the far plane at infinity: with [`DepthRange::ZeroToOne`],
/// `z_clip = near`, `w_clip = -z`, so `z/w = near / distance`; the usual choice for an f32 depth
/// buffer.
///
/// ```
/// use nyquist_math::{perspective_infinite_reversed, DepthRange, glam::Vec3};
/// let p = perspective_infinite_reversed(1.0, 1.0, 0.5, DepthRange::ZeroToOne);
/// assert_eq!(p.project_point3(Vec3::new(0.0, 0.0, -2.0)).z, 0.25);
/// ```
pub fn perspective_infinite_reversed(
    fovy_radians: f32,
    aspect: f32,
    near: f32,
    depth: DepthRange,
) -> Mat4 {
    perspective_rounded(fovy_radians, aspect, near, f64::INFINITY, depth.reversed())
}

/// [`frustum_f64`] in f32 (standard depth direction).
///
/// ```
/// use nyquist_math::{frustum, perspective, DepthRange};
/// let a = frustum(-0.1, 0.1, -0.1, 0.1, 0.1, 10.0, DepthRange::ZeroToOne);
/// let b = perspective(std::f32::consts::FRAC_PI_2, 1.0, 0.1, 10.0, DepthRange::ZeroToOne);
/// assert!(a.abs_diff_eq(b, 1e-6));
/// ```
pub fn frustum(l: f32, r: f32, b: f32, t: f32, near: f32, far: f32, depth: DepthRange) -> Mat4 {
    let [l, r, b, t, near, far] = [l, r, b, t, near, far].map(f64::from);
    frustum_f64(l, r, b, t, near, far, depth.standard()).as_mat4()
}

/// The orthographic projection of the box `[l,r] x [b,t] x [-far,-near]` (near and far as
/// distances in front of the camera) onto x, y in [-1, 1] and z in `depth` (near -> low end).
///
/// ```
/// use nyquist_math::{orthographic, DepthRange, glam::Vec3};
/// let o = orthographic(0.0, 4.0, 0.0, 2.0, 0.0, 10.0, DepthRange::NegOneToOne);
/// assert_eq!(o.transform_point3(Vec3::new(2.0, 1.0, -5.0)), Vec3::ZERO);
/// ```
pub fn orthographic(
    l: f32,
    r: f32,
    b: f32,
    t: f32,
    near: f32,
    far: f32,
    depth: DepthRange,
) -> Mat4 {
    let [l, r, b, t, near, far] = [l, r, b, t, near, far].map(f64::from);
    orthographic_f64(l, r, b, t, near, far, depth.standard()).as_mat4()
}

/// [`orthographic`] with reversed depth (near -> 1, far -> the low end).
///
/// ```
/// use nyquist_math::{orthographic_reversed, DepthRange, glam::Vec3};
/// let o = orthographic_reversed(-1.0, 1.0, -1.0, 1.0, 1.0, 3.0, DepthRange::ZeroToOne);
/// assert_eq!(o.transform_point3(Vec3::new(0.0, 0.0, -1.0)).z, 1.0);
/// ```
pub fn orthographic_reversed(
    l: f32,
    r: f32,
    b: f32,
    t: f32,
    near: f32,
    far: f32,
    depth: DepthRange,
) -> Mat4 {
    let [l, r, b, t, near, far] = [l, r, b, t, near, far].map(f64::from);
    orthographic_f64(l, r, b, t, near, far, depth.reversed()).as_mat4()
}

/// [`perspective_f64`] after validating its input: `fovy` in (0, pi), `aspect > 0`,
/// `near > 0`, `far > near` (`far` may be `f32::INFINITY`), all finite otherwise.
///
/// ```
/// use nyquist_math::{try_perspective, DepthRange, ProjectionError};
/// let ok = try_perspective(1.0, 1.0, 0.1, f32::INFINITY, DepthRange::ZeroToOne.reversed());
/// assert!(ok.is_ok());
/// let bad = try_perspective(1.0, 1.0, 1.0, 0.5, DepthRange::ZeroToOne.standard());
/// assert_eq!(bad, Err(ProjectionError::Far));
/// ```
pub fn try_perspective(
    fovy_radians: f32,
    aspect: f32,
    near: f32,
    far: f32,
    depth: DepthConvention,
) -> Result<Mat4, ProjectionError> {
    if !(fovy_radians.is_finite() && aspect.is_finite() && near.is_finite()) || far.is_nan() {
        return Err(ProjectionError::NotFinite);
    }
    if !(fovy_radians > 0.0 && f64::from(fovy_radians) < std::f64::consts::PI) {
        return Err(ProjectionError::FieldOfView);
    }
    if aspect <= 0.0 {
        return Err(ProjectionError::Aspect);
    }
    if near <= 0.0 {
        return Err(ProjectionError::Near);
    }
    if far <= near {
        return Err(ProjectionError::Far);
    }
    let [fovy, aspect, near, far] = [fovy_radians, aspect, near, far].map(f64::from);
    Ok(perspective_f64(fovy, aspect, near, far, depth).as_mat4())
}

/// [`orthographic_f64`] after validating its input: all finite, `l != r`, `b != t`,
/// `far > near`.
///
/// ```
/// use nyquist_math::{try_orthographic, DepthConvention, ProjectionError};
/// let bad = try_orthographic(1.0, 1.0, 0.0, 1.0, 0.0, 1.0, DepthConvention::OPENGL);
/// assert_eq!(bad, Err(ProjectionError::EmptyExtent));
/// ```
pub fn try_orthographic(
    l: f32,
    r: f32,
    b: f32,
    t: f32,
    near: f32,
    far: f32,
    depth: DepthConvention,
) -> Result<Mat4, ProjectionError> {
    let values = [l, r, b, t, near, far];
    if !values.iter().all(|v| v.is_finite()) {
        return Err(ProjectionError::NotFinite);
    }
    if l == r || b == t {
        return Err(ProjectionError::EmptyExtent);
    }
    if far <= near {
        return Err(ProjectionError::Far);
    }
    let [l, r, b, t, near, far] = values.map(f64::from);
    Ok(orthographic_f64(l, r, b, t, near, far, depth).as_mat4())
}

/// The course's derivation, step by step, in f64 (the reference the closed forms are tested
/// against; not meant for the hot path).
///
/// Here `n` and `f` are the z-coordinates of the near and far planes, so `n > f` (both negative
/// for a camera looking down -Z): `n = -near`, `f = -far`.
///
/// ```
/// use nyquist_math::{perspective_f64, DepthConvention, projection::course};
/// let derived = course::perspective_fov(1.0, 1.5, -0.1, -100.0);
/// let closed = perspective_f64(1.0, 1.5, 0.1, 100.0, DepthConvention::OPENGL);
/// assert!((-(course::to_clip(DepthConvention::OPENGL) * derived)).abs_diff_eq(closed, 1e-12));
/// ```
pub mod course {
    use glam::{DMat4, DVec4};

    use super::{DepthConvention, DepthRange};

    /// `M_ortho = scale * translate`: moves the box `[l,r] x [b,t] x [f,n]` to the origin, then
    /// scales it to `[-1,1]^3`. The near plane `z = n` maps to `+1`, the far plane to `-1`.
    ///
    /// ```
    /// use nyquist_math::projection::course;
    /// use glam::DVec3;
    /// let m = course::ortho(-1.0, 1.0, -1.0, 1.0, -1.0, -3.0);
    /// assert_eq!(m.project_point3(DVec3::new(1.0, 1.0, -1.0)), DVec3::ONE);
    /// ```
    pub fn ortho(l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) -> DMat4 {
        let scale =
            DMat4::from_diagonal(DVec4::new(2.0 / (r - l), 2.0 / (t - b), 2.0 / (n - f), 1.0));
        let translate = DMat4::from_cols(
            DVec4::X,
            DVec4::Y,
            DVec4::Z,
            DVec4::new(-(r + l) / 2.0, -(t + b) / 2.0, -(n + f) / 2.0, 1.0),
        );
        scale * translate
    }

    /// `M_persp->ortho`, the "squish": `[[n,0,0,0],[0,n,0,0],[0,0,n+f,-nf],[0,0,1,0]]` (rows).
    /// It keeps every point of the near plane, keeps the far plane's z, and sends the frustum
    /// onto the box.
    ///
    /// ```
    /// use nyquist_math::projection::course;
    /// use glam::DVec3;
    /// let m = course::persp_to_ortho(-1.0, -10.0);
    /// let p = DVec3::new(0.3, -0.2, -1.0); // on the near plane
    /// assert_eq!(m.project_point3(p), p);
    /// ```
    pub fn persp_to_ortho(n: f64, f: f64) -> DMat4 {
        DMat4::from_cols(
            DVec4::new(n, 0.0, 0.0, 0.0),
            DVec4::new(0.0, n, 0.0, 0.0),
            DVec4::new(0.0, 0.0, n + f, 1.0),
            DVec4::new(0.0, 0.0, -n * f, 0.0),
        )
    }

    /// `M_persp = M_ortho * M_persp->ortho` for the frustum whose near window is
    /// `[l,r] x [b,t]`.
    ///
    /// ```
    /// use nyquist_math::projection::course;
    /// use glam::DVec3;
    /// let m = course::perspective(-1.0, 1.0, -1.0, 1.0, -1.0, -10.0);
    /// assert!((m.project_point3(DVec3::new(0.0, 0.0, -10.0)).z + 1.0).abs() < 1e-15);
    /// ```
    pub fn perspective(l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) -> DMat4 {
        ortho(l, r, b, t, n, f) * persp_to_ortho(n, f)
    }

    /// [`perspective`] from a vertical field of view: `t = |n| tan(fovy / 2)`, `r = aspect t`,
    /// `b = -t`, `l = -r`.
    ///
    /// ```
    /// use nyquist_math::projection::course;
    /// let m = course::perspective_fov(std::f64::consts::FRAC_PI_2, 1.0, -1.0, -10.0);
    /// assert!((m.y_axis.y + 1.0).abs() < 1e-15); // 2n / (t - b) = -1: w = z is negative
    /// ```
    pub fn perspective_fov(fovy: f64, aspect: f64, n: f64, f: f64) -> DMat4 {
        let t = n.abs() * (0.5 * fovy).tan();
        let r = aspect * t;
        perspective(-r, r, -t, t, n, f)
    }

    /// The map from the course's canonical cube to clip space with `depth`: flip z (the cube
    /// puts near at +1), then remap `[-1, 1]` to the range and direction asked for. For
    /// orthographic matrices `closed form = to_clip(depth) * course::ortho(..)`; for perspective
    /// `closed form = -(to_clip(depth) * course::perspective(..))`, the minus (the same
    /// projective map) making `w = -z` positive in front of the camera.
    ///
    /// ```
    /// use nyquist_math::{orthographic_f64, DepthConvention, projection::course};
    /// let derived = course::to_clip(DepthConvention::OPENGL) * course::ortho(-1.0, 2.0, -1.0, 1.0, -0.5, -8.0);
    /// let closed = orthographic_f64(-1.0, 2.0, -1.0, 1.0, 0.5, 8.0, DepthConvention::OPENGL);
    /// assert!(derived.abs_diff_eq(closed, 1e-15));
    /// ```
    pub fn to_clip(depth: DepthConvention) -> DMat4 {
        // z_out = s z_gl + o w, where z_gl = -z_cube is OpenGL's NDC depth.
        let (s, o) = match (depth.range, depth.reversed) {
            (DepthRange::NegOneToOne, false) => (1.0, 0.0),
            (DepthRange::ZeroToOne, false) => (0.5, 0.5),
            (DepthRange::ZeroToOne, true) => (-0.5, 0.5),
            (DepthRange::NegOneToOne, true) => (-1.0, 0.0),
        };
        DMat4::from_cols(
            DVec4::X,
            DVec4::Y,
            DVec4::new(0.0, 0.0, -s, 0.0),
            DVec4::new(0.0, 0.0, o, 1.0),
        )
    }
}
