//! nyquist-render's integration tests.
//!
//! Each file of this folder is a module of this one binary, so the package's tests compile and
//! link once. One file's tests: `cargo test -p nyquist-render --test render MODULE`.

mod environment;
mod filters;
mod loading;
mod painter;
mod pipeline;
mod plan;
mod point_kernel;
mod post_fxaa;
mod post_render;
mod post_taa;
mod prefilter;
mod progress;
mod surface;
mod taa;
mod transparency;
mod weld;
