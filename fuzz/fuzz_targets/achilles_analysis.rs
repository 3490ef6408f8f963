#![no_main]
//! Fuzz target: the `achilles_analysis` family of the harness (see ../../tests/harness/mod.rs).
#[path = "../../tests/harness/mod.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::achilles_analysis(data));
