//! # nyquist-raster
//!
//! The heart of nyquist: which samples a triangle covers (fixed-point edge functions with the
//! top-left rule), which one is nearest (the z-buffer), and how samples become pixels (SSAA, MSAA,
//! resolve). Bands of rows are rasterized in parallel on disjoint `&mut` slices, so the output is
//! the same bits with one thread or many.
//!
//! Depends on `nyquist-math`, `nyquist-geometry` and `nyquist-simd`, and on rayon for threads.
//!
//! ## Conventions
//! - **Window space:** origin at the top-left, x right, y down, in pixels. Pixel `(i, j)` covers
//!   `[i, i+1) x [j, j+1)`; with one sample it is sampled at `(i + 0.5, j + 0.5)`.
//! - **Fixed point:** positions are snapped to 1/256 pixel (round to nearest); edge functions are
//!   exact integers (`i64` setup, `i32` steps where the range allows).
//! - **Fill rule:** top-left. A sample exactly on a shared edge belongs to exactly one of the two
//!   triangles; zero-area triangles cover nothing.
//! - **Winding:** front faces are counter-clockwise as seen on screen (in y-up NDC) by default
//!   ([`FrontFace`]).
//! - **Samples:** the standard (Vulkan / D3D) positions for 1, 2, 4, 8 and 16 samples
//!   ([`SampleCount`]).
//! - **Depth:** interpolated linearly in window space, tested per sample ([`DepthFunc`]), stored as
//!   f32 or 24-bit unorm ([`DepthFormat`]).
//! - **Guard band:** window positions must lie within +-16384 pixels ([`GUARD_BAND_PX`]); clip
//!   beyond it in clip space first.
//!
//! ## Example
//! ```
//! use nyquist_raster::*;
//! let mut raster = Rasterizer::new(1).unwrap();
//! let mut vis = VisibilityBuffer::new(16, 16, SampleCount::X1).unwrap();
//! let near = [WindowVertex::new(0.0, 0.0, 0.2, 1.0), WindowVertex::new(16.0, 0.0, 0.2, 1.0),
//!             WindowVertex::new(0.0, 16.0, 0.2, 1.0)];
//! let far = [WindowVertex::new(0.0, 0.0, 0.8, 1.0), WindowVertex::new(16.0, 0.0, 0.8, 1.0),
//!            WindowVertex::new(0.0, 16.0, 0.8, 1.0)];
//! let verts = [near, far].concat();
//! // Drawn far-last, the near triangle still wins: the z-buffer does not care about order.
//! raster.draw(&mut vis, &verts, &[[0, 1, 2], [3, 4, 5]], &RasterState::default());
//! assert_eq!(vis.id(2, 2, 0), 0);
//! assert_eq!(vis.depth(2, 2, 0), 0.2);
//! ```
#![forbid(unsafe_code)]
// Lane loops index several fixed-size arrays by the same `k`: that is the shape LLVM vectorizes.
#![allow(clippy::needless_range_loop)]

pub mod blend;
mod coverage;
mod cull;
mod depth;
pub mod forward;
pub mod line;
pub mod painter;
mod rasterizer;
pub mod reference;
pub mod resolve;
mod sample;
mod setup;
mod setup_fast;
mod target;

pub use depth::{DepthFormat, DepthFunc};
pub use nyquist_simd::{gather8, gather8_into};
pub use rasterizer::{
    BAND_ROWS, DrawStats, FragmentStage, RasterState, Rasterizer, ShadeRow, SimdLevel,
    ThreadPoolError, band_rows,
};
/// The thread pools of [`Rasterizer::with_pool`], at the version this crate uses.
pub use rayon;
pub use sample::{SUBPIXEL_BITS, SUBPIXEL_ONE, SampleCount};
pub use setup::{
    CullMode, FrontFace, GUARD_BAND_PX, Interpolator, PixelRect, Rejection, TriangleSetup,
    WindowVertex, snap,
};
pub use target::{MAX_TARGET_SIZE, NO_TRIANGLE, TargetError, VisibilityBuffer};

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
