#![no_main]
//! Fuzz target: the `unit_forms` family of the harness (see ../harness.rs).
#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::unit_forms(data));
