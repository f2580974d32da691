//! # nyquist-shade
//!
//! Lights and the reflection model of the course notes: ambient, Lambert diffuse and Blinn-Phong
//! specular with 1/r^2 falloff, and the three shading frequencies (flat, Gouraud, Phong).
//!
//! Depends on `nyquist-math` only: inputs are vectors and colors, not pixels or textures.
#![forbid(unsafe_code)]
