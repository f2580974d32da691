//! # nyquist-math
//!
//! Homogeneous transforms on glam types: 2D and 3D affine maps, the view (look-at) transform,
//! orthographic and perspective projections with every common depth convention, the viewport
//! transform, decomposition, and depth-precision figures. It depends only on glam, which it
//! re-exports (`nyquist_math::glam`), so a user who wants only transforms pulls one small crate.
//!
//! ## A vertex, from model space to the window
//!
//! ```
//! use nyquist_math::{affine3, look_at, perspective, DepthRange, Viewport, normal_matrix};
//! use nyquist_math::glam::{Vec3, Vec4};
//!
//! // Model: rotate 140 degrees about Y, then scale by 2.5 (applied right to left).
//! let model = affine3::uniform_scale(2.5) * affine3::rotation_y(140f32.to_radians());
//! // View: camera at (0, 0, 10) looking at the origin, +Y up.
//! let view = look_at(Vec3::new(0.0, 0.0, 10.0), Vec3::ZERO, Vec3::Y);
//! // Projection: 45 degrees, square, near 0.1, far 50, depth in [0, 1].
//! let proj = perspective(45f32.to_radians(), 1.0, 0.1, 50.0, DepthRange::ZeroToOne);
//! let viewport = Viewport::new(700, 700).unwrap();
//!
//! let clip = proj * glam::Mat4::from(view * model) * Vec4::new(0.0, 0.0, 0.0, 1.0);
//! assert!((clip.w - 10.0).abs() < 1e-5); // w = distance in front of the camera
//! let window = viewport.ndc_to_window(clip.truncate() / clip.w);
//! assert!((window.x - 350.0).abs() < 1e-3 && (window.y - 350.0).abs() < 1e-3);
//!
//! // Normals use the inverse transpose of the linear part of view * model.
//! let n = normal_matrix(&(view * model)).unwrap() * Vec3::Y;
//! assert!((n.normalize() - Vec3::Y).length() < 1e-6);
//! ```
//!
//! ## Conventions
//!
//! - Column vectors, column-major matrices (glam): `M v`, and `a * b` applies `b` first.
//!   Angles are radians everywhere.
//! - World and view space are right-handed; the camera looks down -Z with +Y up.
//! - Affine maps are [`glam::Affine2`] / [`glam::Affine3A`] (the constant last row is not
//!   stored); a [`glam::Mat4`] appears only for projections.
//! - Points and vectors are both `Vec2`/`Vec3`, kept apart by the operation: glam's
//!   `transform_point3` (w = 1) and `transform_vector3` (w = 0, no translation), and
//!   [`normal_matrix`] (inverse transpose) for normals. [`homogeneous`] spells out w for 4x4
//!   matrices. Newtypes for points and vectors were rejected: every crate would convert at every
//!   call to glam, and the names already carry the distinction.
//! - Projections take `near` and `far` as positive distances (the planes `z = -near`,
//!   `z = -far`); clip `w = -z_view > 0` in front of the camera. NDC z lands in a
//!   [`DepthRange`] (`[0, 1]`, the renderer's, or `[-1, 1]`, OpenGL's and the course's), standard
//!   (near -> low) or reversed (near -> high; use with a GREATER test). The course's derivation
//!   ([`projection::course`]) is kept as code and the closed forms are tested against it.
//! - Window space: origin top-left, x right, y down, `[0, width] x [0, height]`; pixel `(i, j)`
//!   covers `[i, i+1) x [j, j+1)`, center `(i + 0.5, j + 0.5)` ([`Viewport`]).
//! - Precision: constructors are evaluated in f64 and rounded to f32 once; `*_f64` twins return
//!   glam's f64 types for callers that compose in f64 and round at the end (`SCENES.md`).
//! - Failure: nothing here panics on input. Fallible operations return `Option` (degenerate
//!   input: [`affine3::try_inverse`], [`view::try_look_at`], [`Viewport::new`]) or `Result` with
//!   a precise error ([`ProjectionError`], [`decompose::DecomposeError`]).
//!   "Singular" means `|det L| <= SINGULARITY_THRESHOLD * product of column lengths` (Hadamard's
//!   bound), so it does not depend on the overall scale.
//!
//! ## Choosing a depth convention
//!
//! | buffer | projection | depth test, clear |
//! |---|---|---|
//! | f32 (the precise choice) | [`perspective_reversed`] or [`perspective_infinite_reversed`] with [`DepthRange::ZeroToOne`] | GREATER, clear to 0 |
//! | 24-bit unorm, or matching OpenGL / the course | [`perspective`] with [`DepthRange::ZeroToOne`] or [`DepthRange::NegOneToOne`] | LESS, clear to 1 |
//!
//! [`depth_precision`] has the table that justifies it: at near = 0.01, reversed f32 resolves
//! 0.6 mm at 10 km where standard f32 resolves 600 m.
//!
//! ## Modules, in pipeline order
//!
//! [`affine2`], [`affine3`] (model transforms) -> [`view`] -> [`projection`] -> [`viewport`];
//! beside them [`decompose`], [`homogeneous`], [`batch`] (structure-of-arrays transforms) and
//! [`depth_precision`] (the depth-buffer precision table).
#![forbid(unsafe_code)]

pub use glam;

pub mod affine2;
pub mod affine3;
pub mod batch;
pub mod decompose;
pub mod depth_precision;
pub mod homogeneous;
pub mod projection;
pub mod view;
pub mod viewport;

pub use affine3::{
    normal_matrix, normal_matrix_f64, shading_normal_matrix, shading_normal_matrix_f64,
};
pub use projection::{
    DepthConvention, DepthRange, ProjectionError, frustum, frustum_f64, orthographic,
    orthographic_f64, orthographic_reversed, perspective, perspective_f64, perspective_fov_f64,
    perspective_infinite, perspective_infinite_reversed, perspective_reversed, try_orthographic,
    try_perspective,
};
pub use view::{
    look_at, look_towards, try_look_at, try_look_at_f64, try_look_towards, try_look_towards_f64,
};
pub use viewport::Viewport;

/// The ratio below which a linear map counts as singular: `|det L|` divided by the product of
/// the column lengths (Hadamard's bound, so the ratio is 1 for orthogonal columns and 0 for
/// dependent ones). About `8 * f32::EPSILON`: below it an f32 inverse keeps fewer than about
/// three significant bits.
///
/// ```
/// use nyquist_math::{affine2, SINGULARITY_THRESHOLD};
/// assert!(SINGULARITY_THRESHOLD < 1e-5);
/// // Columns 1e-7 radians apart: singular to f32 precision.
/// let m = glam::Affine2::from_cols_array(&[1.0, 0.0, 1.0, 1e-7, 0.0, 0.0]);
/// assert!(affine2::try_inverse(&m).is_none());
/// ```
pub const SINGULARITY_THRESHOLD: f64 = 1e-6;

/// `det(c0, c1) / (|c0| |c1|)`, computed on normalized columns so it neither overflows nor
/// underflows; 0 for a zero column.
pub(crate) fn singular_ratio_2(c0: glam::DVec2, c1: glam::DVec2) -> f64 {
    match (c0.try_normalize(), c1.try_normalize()) {
        (Some(a), Some(b)) => a.perp_dot(b).abs(),
        _ => 0.0,
    }
}

/// `det(c0, c1, c2) / (|c0| |c1| |c2|)`, as [`singular_ratio_2`].
pub(crate) fn singular_ratio_3(c0: glam::DVec3, c1: glam::DVec3, c2: glam::DVec3) -> f64 {
    match (c0.try_normalize(), c1.try_normalize(), c2.try_normalize()) {
        (Some(a), Some(b), Some(c)) => a.cross(b).dot(c).abs(),
        _ => 0.0,
    }
}

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
