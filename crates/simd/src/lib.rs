//! # nyquist-simd
//!
//! The workspace's one crate with `unsafe`: which instruction set this CPU has, run-time
//! dispatch into kernels compiled for it, and safe forms of the loads and stores that portable
//! Rust cannot express. Every other nyquist crate is `#![forbid(unsafe_code)]`.
//!
//! No dependencies.
//!
//! ## How a kernel uses it
//!
//! A kernel is plain safe Rust over `[T; 8]` lane arrays, which LLVM vectorizes, written once
//! as a [`Task`] generic over an [`Isa`]. [`dispatch`] runs it with the [`Level`] the caller
//! holds: at AVX2 and above a copy of the whole task compiled with AVX2, FMA and F16C, else the
//! portable copy; [`dispatch_wide`] adds a copy compiled with AVX-512F, whose `Isa` has 16
//! lanes, for the kernels generic over their width. The `Isa` supplies the per-lane loads
//! (texel, table and vertex gathers) and the exact FMA form of the 8-bit decode; [`Portable`]
//! is their reference, and every implementation gives its bits.
//!
//! - [`Level::detect`]: the CPU's best level, lowered by `NYQUIST_SIMD=portable` (the
//!   baseline) or `NYQUIST_SIMD=avx2` (at most 8 lanes), read once per process.
//! - [`gather8`] and [`gather8_into`]: eight records to lanes (an 8x8 transpose in registers
//!   with AVX2).
//! - [`stream_copy`], [`stream_fence`], [`prefetch`]: non-temporal stores and prefetch hints.
//!
//! ## Soundness, in one place
//!
//! An intrinsic is sound when the CPU has its feature and every address it touches is inside
//! the Rust object it came from. The first holds because the tokens ([`Avx2`]) and the levels
//! above [`Level::PORTABLE`] are made only by detection; the second because each gather clamps
//! or masks its indices into the slice first (the slice's length bounded to what a signed
//! 32-bit index reaches), each stated in a `// SAFETY:` line beside the block.
//!
//! ## Example
//!
//! ```
//! use nyquist_simd::{Isa, Level, Task, dispatch};
//!
//! /// Eight texels of a 4-texel image, indices clamped to the last.
//! struct Fetch<'a>(&'a [[u8; 4]], [u32; 8]);
//! impl Task for Fetch<'_> {
//!     type Output = [u32; 8];
//!     #[inline(always)]
//!     fn run<I: Isa>(self, isa: I) -> [u32; 8] {
//!         isa.gather(self.0, &self.1)
//!     }
//! }
//! let texels = [[1, 0, 0, 0], [2, 0, 0, 0], [3, 0, 0, 0], [4, 0, 0, 0]];
//! let got = dispatch(Level::detect(), Fetch(&texels, [0, 1, 2, 3, 4, 9, u32::MAX, 1]));
//! assert_eq!(got, [1, 2, 3, 4, 4, 4, 4, 2]);
//! ```

mod dispatch;
mod level;
mod records;
mod stream;
mod vertex;
#[cfg(target_arch = "x86_64")]
mod x86;

pub use dispatch::{Isa, Portable, Task, dispatch, dispatch_each, dispatch_wide};
pub use level::Level;
pub use records::{gather8, gather8_into, gather8_portable};
pub use stream::{prefetch, stream_copy, stream_fence};
pub use vertex::SnappedVertex;
#[cfg(target_arch = "x86_64")]
pub use x86::{Avx2, Avx512};

/// Without x86-64 there is no AVX2: an uninhabited token.
#[cfg(not(target_arch = "x86_64"))]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Avx2 {}

/// Without x86-64 there is no AVX-512: an uninhabited token.
#[cfg(not(target_arch = "x86_64"))]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Avx512 {}

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
