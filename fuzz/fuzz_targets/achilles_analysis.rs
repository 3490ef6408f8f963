#![no_main]
//! Fuzz target: the `achilles_analysis` family of the harness (see ../harness.rs).
#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::achilles_analysis(data));
