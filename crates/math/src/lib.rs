//! # nyquist-math
//!
//! Homogeneous transforms on glam types: 2D and 3D affine maps, view (look-at), orthographic and
//! perspective projection, and the viewport transform.
#![forbid(unsafe_code)]

pub use glam;
