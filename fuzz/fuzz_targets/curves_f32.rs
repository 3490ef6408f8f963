#![no_main]
//! Fuzz target: the `curves_f32` family of the harness (see ../../tests/harness/mod.rs).
#[path = "../../tests/harness/mod.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::curves_f32(data));
