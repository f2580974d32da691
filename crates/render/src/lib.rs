//! # nyquist-render
//!
//! The thin composition of the nyquist crates: scenes, cameras, materials and lights; the vertex
//! and fragment stages; OBJ/MTL and image loading; PNG output.
//!
//! Depends on every other nyquist crate.
//!
//! ## A user's guide
//!
//! ```
//! use nyquist_render::{default_scene, RenderSettings, Renderer};
//! let scene = default_scene::scene().unwrap();
//! let settings = RenderSettings::new(48, 32).with_samples(4).unwrap();
//! let frame = Renderer::new(1).unwrap().render(&scene, &settings).unwrap();
//! assert_eq!(frame.pixels.len(), 48 * 32);
//! assert!(frame.stats.rasterized > 0);
//! ```
//!
//! - [`Scene`] holds objects (a [`nyquist_geometry::Mesh`] and a transform), [`Material`]s,
//!   lights ([`nyquist_shade::Light`]) and a [`Camera`].
//! - [`RenderSettings`] chooses size, samples (MSAA or SSAA), texture filter, [`Shader`],
//!   shading frequency, depth format and threads.
//! - [`Renderer::render`] returns a [`Frame`] (linear RGBA f32, depth, stats, plan, timings);
//!   [`Frame::write_png`] writes 8-bit sRGB atomically.
//! - [`plan()`] returns the [`Plan`] (`--explain`): buffers, interpolated attributes, textures and
//!   pyramids, passes.
//! - [`obj::load_obj`] and [`scene_file::load`] read OBJ/MTL and TOML scenes;
//!   [`default_scene::scene`] builds the embedded procedural scene.
//! - Antialiasing beyond MSAA/SSAA: [`RenderSettings::post`] runs FXAA ([`post::fxaa`]) on the
//!   resolved linear image; [`taa::TemporalAa`] accumulates jittered frames
//!   ([`RenderSettings::jitter`]) along camera motion vectors; [`prefilter`] antialiases by
//!   convolving coverage sampled at `r x r` per pixel with a pixel filter before sampling.
//!   [`flat::scene_from_flat`] turns nyquist-raster's edge scenes (with their exact-area truth)
//!   into renderer scenes, and [`reference::supersampled`] makes the 16x-SSAA reference of
//!   any frame.
//!
//! ## Conventions
//! - World space right-handed, y up; the camera looks down -Z. Clip depth in `[0, w]` (near 0),
//!   or reversed. Window origin top-left, y down.
//! - Shading happens in world space, with the scene's eye; colors are linear RGB in f32.
//! - Only what the shader reads is interpolated ([`plan::needs`]); flat and Gouraud shading
//!   light per triangle and per vertex, and read a material's textures per pixel.
//! - Loaders and [`warning::settings_warnings`] return [`warning::Warning`]s for what they do
//!   other than what a file asks; nothing falls back silently.
#![forbid(unsafe_code)]
// Lane loops index several fixed-size arrays by the same `k`: that is the shape LLVM vectorizes.
#![allow(clippy::needless_range_loop)]

pub mod bench_scene;
pub mod default_scene;
pub mod environment;
pub mod error;
pub mod flat;
pub mod input;
pub mod limits;
pub mod mtl;
pub mod obj;
pub mod output;
pub mod painter_scene;
pub mod pipeline;
pub mod plan;
pub mod post;
pub mod prefilter;
pub mod progress;
pub mod rays;
pub mod reference;
pub mod scene;
pub mod scene_file;
pub mod settings;
pub mod surface;
pub mod taa;
pub mod transparency_scene;
pub mod warning;

pub use environment::EnvironmentMap;
pub use error::RenderError;
pub use nyquist_math::glam;
/// The thread pools of [`Renderer::with_pool`], at the version the renderer uses.
pub use nyquist_raster::rayon;
pub use output::{Frame, write_png_atomically};
pub use pipeline::{FrameTimes, Renderer, plan};
pub use plan::Plan;
pub use scene::{BumpParams, Camera, Glass, Material, Object, Projection, Scene};
pub use settings::{
    Antialias, ColorMode, KernelChoice, Lighting, OutputFormat, PostProcess, RenderSettings,
    SampleFormat, Shader, TextureFilter, Transparency, Visibility,
};
pub use surface::{SurfaceMethod, SurfaceSettings};

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
