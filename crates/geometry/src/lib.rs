//! # nyquist-geometry
//!
//! Everything the rasterizer and renderer need to know about triangles: inside tests, barycentric
//! coordinates, perspective-correct interpolation, homogeneous clipping, indexed meshes, vertex
//! normals, tangent frames and tessellation.
//!
//! Depends on `nyquist-math` only.
#![forbid(unsafe_code)]
