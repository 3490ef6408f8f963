#![no_main]
//! Fuzz target: the `emg_driven` family of the harness (see ../../tests/harness/mod.rs).
#[path = "../../tests/harness/mod.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::emg_driven(data));
