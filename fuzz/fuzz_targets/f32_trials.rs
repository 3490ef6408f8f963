#![no_main]
//! Fuzz target: the `f32_trials` family of the harness (see ../../tests/harness/mod.rs).
#[path = "../../tests/harness/mod.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::f32_trials(data));
