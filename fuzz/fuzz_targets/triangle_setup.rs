//! cargo-fuzz target: [`harness::triangle_setup`].
#![no_main]

#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::triangle_setup(data));
