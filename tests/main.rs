//! The `nyquist` package's tests: the command, the golden images and the whole renderer.
//!
//! Each file of this folder is a module of this one binary, so the package's tests compile and
//! link once. One file's tests: `cargo test -p nyquist --test end_to_end MODULE`.

mod bad_input;
mod bench_scene_file;
mod example_scenes;
mod fuzz_corpus;
mod golden;
#[cfg(feature = "cli")]
mod report;
mod simd_levels;
mod threads;
