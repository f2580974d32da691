//! # nyquist-texture
//!
//! Texture storage and sampling: wrap modes, nearest, bilinear and bicubic magnification, mipmaps
//! with LOD from derivatives, trilinear, ripmaps, summed-area tables, anisotropic and EWA filtering,
//! cube and latitude-longitude environment maps, and height and normal maps ([`surface`]).
//!
//! Depends on `nyquist-math` and `nyquist-simd` (not on the rasterizer). Two default features add the rest:
//!
//! - `image`: `Image2D::load`, `Image2D::save`, `Texture2D::load` and `HeightMap::load`,
//!   through the `image` crate (PNG, JPEG, TIFF, BMP, TGA, HDR, EXR, GIF,
//!   PNM);
//! - `fft`: the FFT convolution of `fft` and the spectra of `spectrum`, through `rustfft`.
//!
//! With `default-features = false` the crate keeps every filter, mipmap, ripmap, SAT and
//! environment map on images made in memory, and depends on `nyquist-math`, `nyquist-simd` and `thiserror` only.
//!
//! ## Conventions
//!
//! - **Texture coordinates**: u to the right, v up (OBJ, the course), so texel row
//!   = (1 - v) * height; [`VAxis::Down`] selects row = v * height instead (the benchmark scene).
//!   Internally every filter works in normalized image coordinates (s, t) = (u, 1 - v) or (u, v):
//!   s right, t down the rows, texel (i, j) covering [i, i+1) x [j, j+1) in texel space
//!   (s * width, t * height), its centre at (i + 0.5, j + 0.5).
//! - **Colour**: filters average linear values. 8-bit sRGB texels are decoded through a table on
//!   fetch; mip, ripmap and cube levels are computed in linear light and re-encoded into the base
//!   format (so an sRGB texture's pyramid costs 4/3 of its bytes, not 4x).
//! - **Level of detail**: lambda = log2(rho) + bias, clamped, rho = max(|d(u,v)/dx|, |d(u,v)/dy|)
//!   in base texels (Vulkan's scale factor). lambda <= 0 magnifies.
//! - **Robustness**: any float is a valid input. NaN coordinates read the origin, NaN derivatives
//!   mean no footprint, huge ones the coarsest level; no read leaves the image.
//!
//! ## Speed against error
//!
//! `nyquist report --only texture` (the workspace's `nyquist` command) measures every filter
//! through the renderer against the texture integrated over each pixel's footprint; the
//! criterion figures of `benches/filters.rs` time the lookups alone. [`mod@reference`] holds the
//! procedural scenes and the zone plate.
//!
//! ## Example
//!
//! ```
//! use nyquist_math::glam::{Vec2, Vec4};
//! use nyquist_texture::{Derivatives, Image2D, Sampler, TexelFormat, Texture2D};
//!
//! let checker = Image2D::from_fn(64, 64, TexelFormat::Rgba8Unorm, |x, y| {
//!     if (x / 8 + y / 8) % 2 == 0 { Vec4::ONE } else { Vec4::new(0.0, 0.0, 0.0, 1.0) }
//! })
//! .unwrap();
//! let tex = Texture2D::new(checker);
//! // A footprint of 64 texels per pixel: trilinear reads the 1x1 level, the mean grey.
//! let d = Derivatives { dudx: 1.0, dvdx: 0.0, dudy: 0.0, dvdy: 1.0 };
//! let c = tex.sample(&Sampler::trilinear(), Vec2::new(0.3, 0.7), d);
//! assert!((c.x - 0.5).abs() < 0.01);
//! ```
#![forbid(unsafe_code)]

pub mod aniso;
pub mod batch;
pub mod convolve;
pub mod cube;
pub mod error;
pub mod ewa;
#[cfg(feature = "fft")]
pub mod fft;
pub mod filter;
pub mod format;
pub mod height;
pub mod image2d;
pub mod latlong;
pub mod lod;
pub mod mipmap;
pub mod reference;
pub mod ripmap;
pub mod sampler;
pub mod sat;
#[cfg(feature = "fft")]
pub mod spectrum;
pub mod surface;
pub mod texture;

pub use cube::{CubeFace, CubeMap};
pub use error::TextureError;
pub use filter::{Addressing, Cubic};
pub use format::{ColorSpace, TexelFormat};
pub use height::{HeightMap, HeightSource};
pub use image2d::Image2D;
pub use latlong::LatLongMap;
pub use lod::{Derivatives, LodControl};
pub use mipmap::MipFilter;
pub use nyquist_math::glam;
pub use sampler::{Filter, Footprint, MipMode, Prefilter, Sampler, VAxis};
pub use texture::Texture2D;
pub use wrap::WrapMode;

pub mod wrap;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
