//! nyquist-shade's integration tests.
//!
//! Each file of this folder is a module of this one binary, so the package's tests compile and
//! link once. One file's tests: `cargo test -p nyquist-shade --test shade MODULE`.

mod batch;
mod frequency;
mod hard_cases;
mod kernel;
mod model;
mod pow;
