//! nyquist-math's integration tests.
//!
//! Each file of this folder is a module of this one binary, so the package's tests compile and
//! link once. One file's tests: `cargo test -p nyquist-math --test math MODULE`.

mod depth_precision;
mod hard_cases;
mod laws;
mod projection;
mod scenes;
