#![no_main]
//! Fuzz target: the `two_element_and_batch` family of the harness (see ../harness.rs).
#[path = "../harness.rs"]
mod harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::two_element_and_batch(data));
