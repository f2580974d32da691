//! # nyquist-render
//!
//! The thin composition of the nyquist crates: scenes, cameras, materials and lights; the vertex
//! and fragment stages; OBJ/MTL and image loading; PNG output.
//!
//! Depends on every other nyquist crate.
#![forbid(unsafe_code)]
