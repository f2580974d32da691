//! nyquist-raster's integration tests.
//!
//! Each file of this folder is a module of this one binary, so the package's tests compile and
//! link once. One file's tests: `cargo test -p nyquist-raster --test raster MODULE`.

mod common;
mod depth;
mod geometry_oracle;
mod line;
mod passes;
mod setup_chunks;
mod shade_rows;
mod speed_vs_error;
mod watertight;
