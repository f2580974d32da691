//! cargo-fuzz target: [`harness::scene_toml`].
#![no_main]

#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::scene_toml(data));
