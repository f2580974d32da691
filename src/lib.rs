//! # nyquist
//!
//! A CPU software rasterizer, built as a workspace of focused crates that can be used one at a
//! time. This umbrella crate re-exports them all under short names:
//!
//! | module | crate | what it does |
//! |---|---|---|
//! | [`math`] | `nyquist-math` | homogeneous transforms, view, projection, viewport |
//! | [`geometry`] | `nyquist-geometry` | triangles, barycentrics, clipping, meshes |
//! | [`raster`] | `nyquist-raster` | fixed-point coverage, z-buffer, MSAA, resolve |
//! | [`texture`] | `nyquist-texture` | textures and filters, nearest to EWA |
//! | [`shade`] | `nyquist-shade` | lights, Lambert, Blinn-Phong |
//! | [`render`] | `nyquist-render` | scenes, loading, the pipeline end to end |
//! | [`simd`] | `nyquist-simd` | CPU detection, run-time dispatch, gathers (the `unsafe`) |
//!
//! With the `report` feature (on with the default `cli`), [`report`] holds the experiments of
//! `nyquist report`: speed against error for every approximate choice, as tables and plots.
#![forbid(unsafe_code)]

pub use nyquist_geometry as geometry;
pub use nyquist_math as math;
pub use nyquist_raster as raster;
pub use nyquist_render as render;
pub use nyquist_shade as shade;
pub use nyquist_simd as simd;
pub use nyquist_texture as texture;

#[cfg(feature = "report")]
pub mod report;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
