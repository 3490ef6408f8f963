//! Fuzzing the lab-file readers: mutated bytes of each committed file
//! (tests/data/io/, one per format) never panic, and what parses keeps its
//! shape (`tests/harness/mod.rs`, `lab_files`; the same family runs under
//! `cargo fuzz` and `tests/hostile.rs`). Proptest shrinks a failure to the
//! fewest mutations; every truncation of each file is tried as well.
#![cfg(feature = "io")]

#[path = "harness/mod.rs"]
mod harness;

use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 10_000, ..ProptestConfig::default() })]

    /// Any file, up to eight mutations (byte changes, deletions,
    /// duplications, insertions, truncation, extreme 16-bit words).
    #[test]
    fn mutated_lab_files_are_errors_or_well_formed(data in prop::collection::vec(any::<u8>(), 0..48)) {
        harness::lab_files(&data);
    }
}

/// Every truncation of every file (each byte of the binary ones, each line of
/// the text ones, and within the last line) is an error or a well-formed read.
#[test]
fn every_truncation_is_an_error_or_a_well_formed_read() {
    for (name, bytes) in harness::LAB_FILES {
        let binary = name.ends_with(".c3d");
        for end in 0..bytes.len() {
            let at_line = end == 0 || bytes[end - 1] == b'\n' || bytes[end] == b'\n';
            if binary || at_line || end + 8 > bytes.len() {
                harness::parse_lab_file(name, &bytes[..end]);
            }
        }
    }
}
