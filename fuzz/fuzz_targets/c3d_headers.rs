#![no_main]
//! Fuzz target: the `c3d_headers` family of the harness (see ../../tests/harness/mod.rs).
#[path = "../../tests/harness/mod.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::c3d_headers(data));
