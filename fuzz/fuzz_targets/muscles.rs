#![no_main]
//! Fuzz target: the `muscles` family of the harness (see ../../tests/harness/mod.rs).
#[path = "../../tests/harness/mod.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::muscles(data));
