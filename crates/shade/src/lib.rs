//! # nyquist-shade
//!
//! Lights and the reflection model of the course notes (ambient, Lambert diffuse and
//! Blinn-Phong specular with `1/r^2` falloff), the three shading frequencies (flat, Gouraud,
//! Phong), and batched kernels for a renderer's hot loop.
//!
//! Depends on `nyquist-math` only: inputs are vectors and colors, not pixels or textures.
//! Coefficients that come from textures are passed per fragment.
//!
//! ## A user's guide
//!
//! ```
//! use nyquist_shade::{shade, Fragment, Light, LightSet, Material};
//! use nyquist_shade::glam::Vec3;
//!
//! // GAMES101 assignment 3's lights and material.
//! let lights = LightSet::new(&[
//!     Light::ambient(Vec3::splat(10.0)).unwrap(),
//!     Light::point(Vec3::new(20.0, 20.0, 20.0), Vec3::splat(500.0)).unwrap(),
//!     Light::point(Vec3::new(-20.0, 20.0, 0.0), Vec3::splat(500.0)).unwrap(),
//! ]);
//! let kd = Vec3::new(148.0, 121.0, 92.0) / 255.0;
//! let material = Material::new(Vec3::splat(0.005), kd, Vec3::splat(0.7937), 150.0).unwrap();
//!
//! let eye = Vec3::new(0.0, 0.0, 10.0);
//! let fragment = Fragment { position: Vec3::new(0.0, 0.0, 1.0), normal: Vec3::Z };
//! let color = shade(&material, &lights, eye, fragment);
//! assert!(color.min_element() > material.ka().x * 10.0); // lit: more than ambient
//! ```
//!
//! - [`shade`] shades one fragment, [`shade_batch`] `N` at once in structure-of-arrays form
//!   ([`Fragments`], [`Vec3Soa`]), bit-identical lane by lane.
//! - [`PointBlinnPhong`] is the hot-loop kernel for point lights in the benchmark scene's
//!   exact formula (scalar ambient or a constant ambient colour, a grey or coloured
//!   specular coefficient, integer exponent, per-fragment albedo), summed over up to eight
//!   lights.
//! - [`ShadingFrequency`] selects flat, Gouraud or Phong shading; [`ShadingFrequency::prepare`]
//!   does the per-triangle part and [`TriangleShading::shade`] the per-fragment part.
//! - [`Material`] options: [`SpecularModel::Phong`] (reflection vector) and
//!   [`Normalization::Energy`] (`(p + 8) / (8 pi)`); [`color`] has the sRGB encoding of the
//!   gamma-correct pipeline and what it changes.
//!
//! ## Conventions
//!
//! - Colors, coefficients and intensities are linear RGB in `f32`, one value per channel;
//!   8-bit values only at the edges ([`color`]).
//! - Fragments, lights and the eye share one space (world or view: the caller's choice). `l`
//!   and `v` point *from* the surface towards the light and the eye. Normals may have any
//!   length; they are renormalized.
//! - A front face runs counter-clockwise (as everywhere in nyquist); see [`face_normal`].
//! - The rules for the hard cases (light behind the surface, zero normals, `r = 0`, `p = 0`,
//!   huge `p`, never NaN) are in [`model`]'s documentation.
//! - `x^p` is computed by [`pow`]: repeated squaring for integer `p` up to
//!   [`SpecularExponent::MAX_SQUARING`], `exp2(p log2 x)` otherwise; both vectorize.
#![forbid(unsafe_code)]

pub mod color;
mod error;
mod frequency;
mod kernel;
mod lanes;
mod light;
mod material;
pub mod model;
pub mod pow;

pub use error::ParameterError;
pub use frequency::{
    ShadingFrequency, ShadingTriangle, TriangleShading, face_normal, interpolate,
    interpolate_normal,
};
pub use kernel::PointBlinnPhong;
pub use light::{Light, LightKind, LightSet};
pub use material::{Material, Normalization, SpecularModel};
pub use model::{Fragment, Fragments, LightSums, Vec3Soa, light_sums, shade, shade_batch};
pub use nyquist_math::glam;
pub use pow::SpecularExponent;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
