//! # nyquist-geometry
//!
//! Everything the rasterizer and renderer need to know about triangles, done exactly: inside
//! tests, barycentric coordinates, perspective-correct interpolation, homogeneous clipping,
//! indexed meshes, vertex normals, tangent frames, procedural primitives and tessellation.
//! Depends on `nyquist-math` only (and uses glam through its re-export).
//!
//! The modules follow the data as it flows through the pipeline:
//!
//! | module | in | out |
//! |---|---|---|
//! | [`primitives`], [`mesh`] | parameters, arrays | a validated [`Mesh`] |
//! | [`normals`], [`tangent`] | positions, uvs, triangles | vertex normals, tangent frames |
//! | [`tessellate`] | a mesh, a projection | a finer, crack-free mesh |
//! | [`displace`] | a mesh, heights by uv | the displaced mesh, welded across seams, new normals |
//! | [`clip`] | clip-space triangle | convex polygon with barycentric weights |
//! | [`fixed`] | window positions | 1/256 px points, exact `i64` edge functions, top-left rule |
//! | [`triangle`] | 2D triangle and point | `f32`/`f64` edge functions, orientation, inside test |
//! | [`barycentric`] | 2D triangle and point | `(alpha, beta, gamma)` in two forms |
//! | [`interpolate`] | screen weights, `w`, values | perspective-correct attributes, window depth |
//!
//! ## Conventions
//!
//! - Vectors are columns (glam). Object, world and view space are right-handed, y up; triangles
//!   are counter-clockwise seen from their front.
//! - Clip space is homogeneous `(x, y, z, w)`; the renderer's depth is in `[0, w]` (near -> 0),
//!   with the `[-w, w]` cube and reversed depth available ([`clip::DepthRange`]). Nothing here
//!   divides by a `w <= 0`: [`clip::clip_triangle`] guarantees `w >= W_MIN > 0`.
//! - Window space: origin at the top-left corner, x right, **y down**, pixel `(i, j)` covers
//!   `[i, i+1) x [j, j+1)` and is sampled at `(i + 0.5, j + 0.5)`. In these axes a triangle
//!   that is counter-clockwise in y-up NDC is clockwise on screen and has *negative*
//!   [`orient2d_fixed`](fixed::orient2d_fixed); see [`Orientation`].
//! - Coverage is decided exactly in fixed point (8 fractional bits, round to nearest with ties
//!   away from zero, `i64` edge functions) with the top-left rule ([`fixed`]). The float inside
//!   tests exist for tools and tests; the rasterizer uses the fixed-point one.
//! - Texture coordinates: u right, v up (texel row `(1 - v) h`), except
//!   [`primitives::benchmark_sphere`], which reproduces the peers' benchmark mesh (v down).
//! - Fallible constructors return `Result<_, MeshError>` or `Option`; nothing panics on user input.
//!
//! ## A whole triangle, end to end
//!
//! ```
//! use nyquist_geometry::clip::{clip_triangle, ClipPlanes, DepthRange};
//! use nyquist_geometry::fixed::{inside_fixed, FixedPoint};
//! use nyquist_math::glam::{Vec2, Vec4};
//!
//! // A clip-space triangle with one vertex behind the near plane.
//! let clip = [Vec4::new(-0.5, -0.5, 0.5, 1.0), Vec4::new(0.5, -0.5, 0.5, 1.0), Vec4::new(0.0, 0.5, -0.5, 1.0)];
//! let polygon = clip_triangle(clip, ClipPlanes::new(DepthRange::ZeroToOne));
//! assert_eq!(polygon.len(), 4);
//! // Divide, map to a 64 x 64 window (y down), snap, and test the centre pixel.
//! let window = |v: Vec4| Vec2::new((v.x / v.w + 1.0) * 32.0, (1.0 - v.y / v.w) * 32.0);
//! let covered = polygon.triangles().any(|tri| {
//!     let snapped = tri.map(|v| FixedPoint::snap(window(v.position)).unwrap());
//!     inside_fixed(snapped, FixedPoint::pixel_center(32, 40))
//! });
//! assert!(covered);
//! ```
#![forbid(unsafe_code)]

pub mod barycentric;
pub mod clip;
pub mod displace;
pub mod fixed;
pub mod interpolate;
pub mod mesh;
pub mod normals;
pub mod primitives;
pub mod tangent;
pub mod tessellate;
pub mod triangle;

pub use mesh::{Mesh, MeshError};
pub use triangle::Orientation;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
