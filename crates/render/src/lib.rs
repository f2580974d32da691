//! # nyquist-render
//!
//! The thin composition of the nyquist crates: scenes, cameras, materials and lights; the vertex
//! and fragment stages; OBJ/MTL and image loading; PNG output.
//!
//! Depends on every other nyquist crate.
#![forbid(unsafe_code)]
// Lane loops index several fixed-size arrays by the same `k`: that is the shape LLVM vectorizes.
#![allow(clippy::needless_range_loop)]

pub mod benchmark;
