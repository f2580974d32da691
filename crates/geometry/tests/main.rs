//! nyquist-geometry's integration tests.
//!
//! Each file of this folder is a module of this one binary, so the package's tests compile and
//! link once. One file's tests: `cargo test -p nyquist-geometry --test geometry MODULE`.

mod barycentric_accuracy;
mod benchmark_sphere;
mod crease_normals;
mod hard_cases;
mod interpolation;
mod normals_sphere;
mod oracles;
mod tessellation;
