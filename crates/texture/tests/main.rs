//! nyquist-texture's integration tests.
//!
//! Each file of this folder is a module of this one binary, so the package's tests compile and
//! link once. One file's tests: `cargo test -p nyquist-texture --test texture MODULE`.

mod batch;
mod convolution;
mod env;
#[cfg(feature = "fft")]
mod fft_conv;
mod hard_cases;
mod height_and_data;
mod laws;
mod reference;
#[cfg(feature = "fft")]
mod spectrum;
