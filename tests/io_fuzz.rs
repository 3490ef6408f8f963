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

/// A value at the float's limits as often as an ordinary one: ±0, subnormals,
/// ±MAX, the least normal, NaN, ±∞, and any bit pattern.
fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-0.0),
        Just(5e-324),
        Just(-2.2e-308),
        Just(f64::MIN_POSITIVE),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(f64::NAN),
        Just(f64::INFINITY),
        -1e3..1e3f64,
        any::<f64>(),
    ]
}

/// A label or unit of any characters, or of the ones the writers must keep or refuse.
fn text() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<String>(),
        "[a-z \\[\\]()=#\"',;\t\n\r]{0,12}",
        Just("time".to_owned()),
        Just("force (left)".to_owned()),
        Just("x [m]".to_owned()),
    ]
}

fn unit() -> impl Strategy<Value = String> {
    prop_oneof![
        Just(String::new()),
        Just("m".to_owned()),
        Just("N·m".to_owned()),
        Just("mm".to_owned()),
        Just("deg".to_owned()),
        text(),
    ]
}

/// A table of up to 5 columns and 8 rows: hostile labels, units and values, and times
/// increasing or not.
fn table() -> impl Strategy<Value = musculotendon::io::Table> {
    (0..6usize, 0..9usize)
        .prop_flat_map(|(columns, rows)| {
            (
                prop::collection::vec((text(), unit()), columns),
                prop::collection::vec(value(), rows),
                prop::collection::vec(prop::collection::vec(value(), rows), columns),
            )
        })
        .prop_filter_map("labels unique", |(named, time, columns)| {
            let (labels, units) = named.into_iter().unzip();
            musculotendon::io::Table::from_columns(labels, units, time, columns).ok()
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2_000, ..ProptestConfig::default() })]

    /// `write_sto` and `write_csv` write what reads back bit for bit, or refuse
    /// with `Error::Unwritable`.
    #[test]
    fn text_writers_reproduce_or_refuse(table in table()) {
        harness::text_round_trips(&table);
    }

    /// `write_c3d` writes markers and analog channels that read back (labels,
    /// units, missing samples, start frame and rates exactly, values as f32), or refuses.
    #[test]
    fn the_c3d_writer_reproduces_or_refuses(
        labels in prop::collection::vec(text(), 0..4),
        frames in 0..6usize,
        rate in prop_oneof![Just(100.0), Just(148.0), Just(1e-40), value()],
        start_frame in prop_oneof![0..5i32, Just(-1)],
        start_offset in prop_oneof![Just(0.0), Just(0.3)],
        samples in prop::collection::vec(value(), 0..64),
        per_frame in 0..4usize,
        units in prop::collection::vec(unit(), 0..3),
    ) {
        let at = |i: usize| samples.get(i % samples.len().max(1)).copied().unwrap_or(0.0);
        let positions = (0..labels.len())
            .map(|m| (0..frames).map(|f| [at(3 * (m + f)), at(3 * (m + f) + 1), at(3 * (m + f) + 2)]).collect())
            .collect();
        let start_time = (f64::from(start_frame) + start_offset) / rate;
        let markers = musculotendon::io::Markers { labels, rate, start_time, positions };
        let analog = musculotendon::lab::LabTrial::new(start_time, rate * per_frame.max(1) as f64, frames * per_frame.max(1))
            .ok()
            .map(|mut trial| {
                for (c, u) in units.iter().enumerate() {
                    let values = (0..trial.len()).map(|i| at(i + c).clamp(-1e30, 1e30)).map(|v| if v.is_nan() { 0.0 } else { v }).collect();
                    let _ = trial.add_channel(&format!("EMG{c}"), u, values);
                }
                trial
            });
        harness::c3d_round_trips(&markers, analog.as_ref());
    }
}
