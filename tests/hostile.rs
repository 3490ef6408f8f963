//! Hostile input: the fuzz harness (`tests/harness/mod.rs`) run on stable over its
//! seed corpus and bounded random inputs, and child-process tests for the
//! cases that once hung or aborted (a hang cannot be caught in-process).
//!
//! `MUSCULOTENDON_HOSTILE_CASES` sets the random inputs per family (default
//! 20 000; `.ci/run` runs more in release) and `MUSCULOTENDON_HOSTILE_SEED`
//! their seed.

#[path = "harness/mod.rs"]
mod harness;

use musculotendon::Error;
use std::alloc::{GlobalAlloc, Layout, System};
use std::process::Command;
use std::sync::atomic::{AtomicBool, AtomicIsize, Ordering};
use std::time::{Duration, Instant};

/// A deterministic generator (SplitMix64) of fuzz inputs.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| self.next() as u8).collect()
    }
}

fn seed() -> u64 {
    std::env::var("MUSCULOTENDON_HOSTILE_SEED").ok().and_then(|v| v.parse().ok()).unwrap_or(0x5EED)
}

fn cases() -> usize {
    std::env::var("MUSCULOTENDON_HOSTILE_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(20_000)
}

/// Every family over its committed corpus (`fuzz/corpus/<family>/`, where
/// present) and random inputs of 0 to 512 bytes: no panic, `Ok` finite.
#[test]
fn every_family_keeps_its_promise_on_hostile_input() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus");
    if !root.is_dir() {
        // The crates.io package leaves the fuzz corpus out (a clone has it).
        eprintln!("note: {} is absent: random inputs only, no corpus replay", root.display());
    }
    for (family, run) in harness::FAMILIES {
        if let Ok(entries) = std::fs::read_dir(root.join(family)) {
            for entry in entries.flatten() {
                let data = std::fs::read(entry.path()).unwrap();
                run(&data);
            }
        }
        let mut rng = SplitMix(seed() ^ family.len() as u64);
        let start = Instant::now();
        // (The intensity analysis plans FFTs for each input, Millard's curves
        // tabulate their parameter when built, the adaptive integrator takes
        // about 0.2 ms per trial: fewer inputs for those.)
        let count = match family {
            "emg_intensity" | "opensim_muscles" | "signal" => cases() / 10,
            "adaptive_units" => cases() / 50,
            // (A header that lies about 65 535 markers builds them all: a millisecond a case.)
            "c3d_headers" => cases() / 40,
            "synthetic" => cases() / 1000,
            _ => cases(),
        };
        for case in 0..count {
            let len = (rng.next() % 513) as usize;
            let data = rng.bytes(len);
            // On a failure, the input that caused it, to add to fuzz/corpus/<family>/.
            if let Err(panic) = std::panic::catch_unwind(|| run(&data)) {
                let hex: String = data.iter().map(|b| format!("{b:02x}")).collect();
                eprintln!("{family}: case {case} (seed {}) failed on input {hex}", seed());
                std::panic::resume_unwind(panic);
            }
        }
        eprintln!("{family}: {count} inputs in {:.2?}", start.elapsed());
    }
    for (i, (family, _)) in harness::FAMILIES.iter().enumerate() {
        let reached = harness::REACHED[i].load(std::sync::atomic::Ordering::Relaxed);
        eprintln!("{family}: {reached} reached an Ok");
    }
}

/// Runs the ignored test `name` of this binary in a child process, which must
/// pass within `limit` (it is killed, and the test fails, where it does not).
fn in_child(name: &str, limit: Duration) {
    in_child_within(name, limit, None);
}

/// As [`in_child`], the child's address space limited to `address_space`
/// bytes where given (`ulimit -v`, as the hostile calls ran: an
/// allocation past it fails, and aborts the child, where a reader trusts a header).
fn in_child_within(name: &str, limit: Duration, address_space: Option<u64>) {
    let exe = std::env::current_exe().unwrap();
    let args = ["--exact", name, "--ignored", "--test-threads=1", "--nocapture"];
    let mut command = match address_space {
        None => Command::new(&exe),
        Some(bytes) => {
            let mut c = Command::new("sh");
            c.arg("-c").arg(format!("ulimit -v {} && exec \"$0\" \"$@\"", bytes / 1024)).arg(&exe);
            c
        }
    };
    let mut child = command.args(args).spawn().unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.success(), "{name} failed in its child process: {status}");
            return;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("{name} did not return within {limit:?} (a hang)");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn the_cases_that_hung_or_aborted_return() {
    for name in [
        "child_fourier_fit_at_huge_angles",
        "child_pca_of_spectra_spanning_every_magnitude",
        "child_line_fit_whose_mean_overflows",
        "child_split_cycles_over_a_huge_span",
        "child_huge_counts",
    ] {
        in_child(name, Duration::from_secs(60));
    }
}

#[test]
#[ignore = "run in a child process by the_cases_that_hung_or_aborted_return"]
fn child_fourier_fit_at_huge_angles() {
    let angle: Vec<f64> = (0..8).map(|i| f64::MAX / (i + 1) as f64).collect();
    let values = [1.0; 8];
    assert!(matches!(
        musculotendon::cycle::FourierSeries::fit(&angle, &values, 2),
        Err(Error::OutOfRange { series: "angle", index: 0, .. })
    ));
    // Within the domain, values of every magnitude fit or fail cleanly.
    let angle: Vec<f64> = (0..8).map(|i| i as f64).collect();
    for v in [1e308, 5e-324, 1e-150, 1e150] {
        match musculotendon::cycle::FourierSeries::fit(&angle, &[v; 8], 2) {
            Ok(fit) => assert!(fit.mean().is_finite()),
            Err(e) => {
                assert!(matches!(e, Error::InvalidInput { .. } | Error::NotRepresentable { .. }), "{e}")
            }
        }
    }
}

#[test]
#[ignore = "run in a child process by the_cases_that_hung_or_aborted_return"]
fn child_pca_of_spectra_spanning_every_magnitude() {
    let spectra = vec![vec![5e-324, 1e308, 1.0], vec![1e-300, 2.0, 1e200], vec![3.0, 1e-100, 1e308]];
    match musculotendon::emg::principal_components(&spectra) {
        Ok(p) => assert!(p.singular_values.iter().all(|s: &f64| s.is_finite())),
        Err(e) => assert!(matches!(e, Error::NotRepresentable { .. } | Error::NoConvergence { .. }), "{e}"),
    }
    let spectra: Vec<Vec<f64>> = (0..4).map(|i| vec![1e150 * (i + 1) as f64, 2e150, 3e150]).collect();
    assert!(musculotendon::emg::principal_components(&spectra).is_ok());
}

#[test]
#[ignore = "run in a child process by the_cases_that_hung_or_aborted_return"]
fn child_line_fit_whose_mean_overflows() {
    let x = [f64::MAX, f64::MAX * 0.5, -f64::MAX, 0.0];
    let y = [1.0, 2.0, 3.0, 4.0];
    match musculotendon::achilles::line_fit(&x, &y) {
        Ok(f) => assert!(f.slope.is_finite() && f.intercept.is_finite()),
        Err(e) => assert!(matches!(e, Error::NotRepresentable { .. }), "{e}"),
    }
    // A line at 1e150 and 1e-150 fits as one of order 1 does.
    for s in [1e150, 1e-150] {
        let x: Vec<f64> = (0..5).map(|i| i as f64 * s).collect();
        let y: Vec<f64> = (0..5).map(|i| (2.0 * i as f64 + 1.0) * s).collect();
        let f = musculotendon::achilles::line_fit(&x, &y).unwrap();
        assert!((f.slope - 2.0).abs() < 1e-12 && (f.intercept / s - 1.0).abs() < 1e-12, "{f:?}");
    }
}

#[test]
#[ignore = "run in a child process by the_cases_that_hung_or_aborted_return"]
fn child_split_cycles_over_a_huge_span() {
    use musculotendon::cycle::split_cycles;
    assert!(matches!(split_cycles(&[0.0, 1e300]), Err(Error::OutOfRange { index: 1, .. })));
    assert!(matches!(split_cycles(&[0.0, 1e8]), Err(Error::OutOfRange { index: 1, .. })));
    assert!(matches!(split_cycles(&[-f64::MAX, f64::MAX]), Err(Error::OutOfRange { index: 0, .. })));
}

#[test]
#[ignore = "run in a child process by the_cases_that_hung_or_aborted_return"]
fn child_huge_counts() {
    use musculotendon::cycle::{FourierSeries, crank_angle_from_cadence, resample_cycles};
    assert!(matches!(crank_angle_from_cadence(usize::MAX, 0.01, 1.0, 0.0), Err(Error::InvalidInput { .. })));
    let fit = FourierSeries::new(1.0, vec![0.5], vec![0.25]).unwrap();
    assert!(matches!(fit.sample(usize::MAX), Err(Error::InvalidInput { name: "points", .. })));
    let angle: Vec<f64> = (0..100).map(|i| i as f64 * 0.5).collect();
    assert!(matches!(resample_cycles(&angle, &angle, usize::MAX), Err(Error::InvalidInput { .. })));
    assert!(matches!(resample_cycles(&angle, &angle, 1 << 27), Err(Error::InvalidInput { .. })));
    assert!(matches!(FourierSeries::fit(&angle, &angle, usize::MAX), Err(Error::TooFewPoints { .. })));
}

/// Structs with public fields, changed by hand so that their series disagree,
/// give `None` or an error from their methods, not a panic.
#[test]
fn hand_edited_public_fields_do_not_panic() {
    use musculotendon::emg::{Intensities, PrincipalComponents, WaveletBank, extreme_spectra};
    let intensities = Intensities {
        sampling_rate: 2000.0,
        wavelets: WaveletBank::<f64>::von_tscharner().wavelets()[..2].to_vec(),
        per_wavelet: vec![vec![1.0, 2.0, 3.0], vec![1.0]],
    };
    assert_eq!(intensities.spectrum_at(2), None);
    assert_eq!(intensities.spectrum_at(0), Some(vec![1.0, 1.0]));
    assert!(matches!(intensities.mean_spectrum(0..3), Err(Error::InvalidInput { name: "range", .. })));
    assert_eq!(intensities.total(), vec![2.0, 2.0, 3.0]);
    let pca = PrincipalComponents {
        components: vec![vec![0.6, 0.8], vec![0.8, -0.6]],
        singular_values: vec![2.0, 1.0],
        scores: vec![vec![], vec![1.0]],
    };
    assert!(matches!(extreme_spectra(&pca, &[10.0, 20.0]), Err(Error::EmptySeries { .. })));
    let ragged = PrincipalComponents { components: vec![vec![0.6, 0.8], vec![0.8]], ..pca };
    assert!(matches!(extreme_spectra(&ragged, &[10.0, 20.0]), Err(Error::LengthMismatch { .. })));
}

/// The bugs the harness found, each as a direct check (the harness's decoding
/// may change; these stay): a least-normal Δt in a muscle trial (its velocity
/// overflowed to NaN) and in a unit, a Fisher table whose total overflows, and
/// a 3D tendon geometry at the float's limits.
#[test]
fn the_bugs_the_harness_found_stay_fixed() {
    use musculotendon::achilles::{MAX_FISHER_COUNT, fisher_exact, probe_pose, tendon_length};
    use musculotendon::muscle::{MuscleParameters, OneElementMuscle, OneElementTrial};
    use musculotendon::musculotendon::{
        DeGrooteParameters, FixedStep, MusculotendonTrial, MusculotendonUnit, Start,
    };
    use nalgebra::Point3;
    let muscle =
        OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1000.0, 0.05).unwrap());
    let (length, pennation, activation) = ([0.05, 0.051, 0.049], [0.3; 3], [0.5; 3]);
    let trial = OneElementTrial {
        fascicle_length: &length,
        pennation: &pennation,
        activation: &activation,
        sample_interval: f64::MIN_POSITIVE,
        boundary: musculotendon::series::Boundary::Open,
    };
    // Shortening and lengthening at about 10³⁰⁵ m/s: finite forces (the plateau and zero).
    let force = muscle.force_series(&trial).unwrap();
    assert!(force.iter().all(|f| f.is_finite()), "{force:?}");
    let unit = MusculotendonUnit::de_groote(&DeGrooteParameters::new(1000.0, 0.1, 0.2)).unwrap();
    let mtu = [0.3, 0.3001];
    let unit_trial = MusculotendonTrial {
        mtu_length: &mtu,
        excitation: &[0.5, 0.5],
        sample_interval: f64::MIN_POSITIVE,
        start: Start::Equilibrium { activation: 0.5 },
    };
    assert!(matches!(
        unit.simulate(&unit_trial, &FixedStep::default()),
        Err(Error::InvalidInput { name: "sample_interval", .. })
    ));
    assert!(matches!(fisher_exact(u64::MAX, 1, 0, 0), Err(Error::InvalidInput { name: "table", .. })));
    assert!(fisher_exact(MAX_FISHER_COUNT + 1, 0, 0, 0).is_err());
    assert!((fisher_exact(3, 1, 1, 3).unwrap() - 34.0 / 70.0).abs() < 1e-12);
    // A probe triad 10³⁰⁰ m across: its offsets' norms overflowed, and the pose was NaN.
    let pose = probe_pose(
        &Point3::new(0.0f64, 0.0, 0.0),
        &Point3::new(1e300, 0.0, 0.0),
        &Point3::new(0.0, 1e300, 0.0),
    )
    .unwrap();
    assert!((pose.rotation.angle()).abs() < 1e-15, "{pose:?}");
    // A tendon 10³⁰⁰ m long is represented; one of 10³⁰⁸ in each axis is not.
    let far: f64 = tendon_length(&Point3::new(0.0, 0.0, 0.0), &Point3::new(3e300, 4e300, 0.0)).unwrap();
    assert!((far / 5e300 - 1.0).abs() < 1e-15);
    assert!(matches!(
        tendon_length(&Point3::new(-1e308, -1e308, 0.0), &Point3::new(1e308, 1e308, 0.0)),
        Err(Error::NotRepresentable { .. })
    ));
}

// ---------------------------------------------------------------------------
// Files from other labs and counts from callers (#33): each of the issue's
// hostile calls in a child process of 4 GiB of address space, within a time
// limit; peak memory of each reader against its stated bound.
// ---------------------------------------------------------------------------

/// Counts the bytes allocated while [`peak_of`] runs (off otherwise: one relaxed
/// load per allocation for the rest of this binary).
struct Counting;

static COUNTING: AtomicBool = AtomicBool::new(false);
static LIVE: AtomicIsize = AtomicIsize::new(0);
static PEAK: AtomicIsize = AtomicIsize::new(0);

fn grow(bytes: isize) {
    let now = LIVE.fetch_add(bytes, Ordering::Relaxed) + bytes;
    PEAK.fetch_max(now, Ordering::Relaxed);
}

// SAFETY: every call is passed to the system allocator unchanged; the counting only reads sizes.
// (The workspace denies `unsafe`: a global allocator is one by definition.)
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() && COUNTING.load(Ordering::Relaxed) {
            grow(layout.size() as isize);
        }
        p
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() && COUNTING.load(Ordering::Relaxed) {
            grow(layout.size() as isize);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        unsafe { System.dealloc(p, layout) };
        if COUNTING.load(Ordering::Relaxed) {
            LIVE.fetch_sub(layout.size() as isize, Ordering::Relaxed);
        }
    }
    unsafe fn realloc(&self, p: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let q = unsafe { System.realloc(p, layout, new_size) };
        if !q.is_null() && COUNTING.load(Ordering::Relaxed) {
            // Both buffers may live while a reallocation moves: counted so.
            grow(new_size as isize);
            LIVE.fetch_sub(layout.size() as isize, Ordering::Relaxed);
        }
        q
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// `f`'s result and the most bytes it held allocated at once (what it allocated beyond what it freed).
fn peak_of<R>(f: impl FnOnce() -> R) -> (R, usize) {
    LIVE.store(0, Ordering::Relaxed);
    PEAK.store(0, Ordering::Relaxed);
    COUNTING.store(true, Ordering::Relaxed);
    let r = f();
    COUNTING.store(false, Ordering::Relaxed);
    (r, PEAK.load(Ordering::Relaxed).max(0) as usize)
}

const FOUR_GIB: u64 = 4 << 30;

#[test]
fn hostile_files_and_counts_return_within_memory_and_time() {
    for name in [
        "child_c3d_headers_that_lie",
        "child_special_files_are_refused",
        "child_tables_wide_long_and_infinite",
        "child_counts_beyond_the_limits",
        "child_osim_nested_deeply",
    ] {
        in_child_within(name, Duration::from_secs(60), Some(FOUR_GIB));
    }
}

#[test]
#[ignore = "run in a child process by hostile_files_and_counts_return_within_memory_and_time"]
fn child_c3d_headers_that_lie() {
    use harness::{C3dHeader, Word};
    use musculotendon::FormatFault;
    use musculotendon::io::c3d::parse_c3d;
    let refused = |h: &C3dHeader, what: &str| match parse_c3d("lie.c3d", &h.bytes()) {
        Err(Error::Format { fault: FormatFault::Invalid { field, .. }, .. }) => {
            assert!(field.contains(what), "{field}")
        }
        other => panic!("{what}: {other:?}"),
    };
    // POINT:USED 1.3e8 as a float with 0 frames (it aborted allocating 3 120 000 000 bytes), 2e7
    // markers (Ok after 1 989 MiB), 1e30 (a capacity overflow), 2^62 (a multiplication overflow).
    for used in [1.3e8f32, 2e7, 1e30, 4.611_686e18, -1e9, f32::NAN] {
        let h = C3dHeader { points: Word::Float(used), frames: Word::Int(0), ..C3dHeader::default() };
        refused(&h, "POINT:USED");
    }
    // ANALOG:USED 1e5 (past 20 s).
    let h = C3dHeader { analog: Word::Float(1e5), ..C3dHeader::default() };
    refused(&h, "ANALOG:USED");
    // 65 025 analog channels all labelled `A` (quadratic to cubic label checks): named A, A_2, …, in linear time.
    let h = C3dHeader {
        analog: Word::Int(65_025u16 as i16),
        frames: Word::Int(0),
        analog_labels: vec!["A".to_owned(); 65_025],
        ..C3dHeader::default()
    };
    let c3d = parse_c3d("alike.c3d", &h.bytes()).unwrap();
    let analog = c3d.analog.unwrap();
    assert_eq!(analog.channels().len(), 65_025);
    assert_eq!(
        (analog.channels()[0].name.as_str(), analog.channels()[65_024].name.as_str()),
        ("A", "A_65025")
    );
    // A group id byte of 0x80 (id 128: "attempt to negate with overflow"). Its parameters'
    // id bytes are 0x80 too, which read as groups: the file reads, without them.
    let h = C3dHeader { point_group: 128, ..C3dHeader::default() };
    let c3d = parse_c3d("group.c3d", &h.bytes()).unwrap();
    assert_eq!(c3d.markers.labels, ["point1"]);
    // The largest id a group's parameters can carry, 127, reads as any other.
    let h = C3dHeader { point_group: 127, ..C3dHeader::default() };
    let c3d = parse_c3d("group.c3d", &h.bytes()).unwrap();
    assert_eq!(c3d.markers.labels, ["HEEL"]);
    assert_eq!(c3d.parameter("POINT", "RATE").map(|p| p.group.as_str()), Some("POINT"));
    // 65 535 markers and no frames: at most the limit's names, a bounded allocation.
    let h = C3dHeader { points: Word::Int(-1), frames: Word::Int(0), ..C3dHeader::default() };
    let (c3d, peak) = peak_of(|| parse_c3d("many.c3d", &h.bytes()).unwrap());
    assert_eq!(c3d.markers.labels.len(), 65_535);
    assert!(peak < 16 << 20, "{peak} bytes for a header of 65 535 markers");
}

#[test]
#[ignore = "run in a child process by hostile_files_and_counts_return_within_memory_and_time"]
fn child_special_files_are_refused() {
    use musculotendon::IoFault;
    use musculotendon::io::{self, Angles, CsvOptions, MuscleAnalysis};
    let dir = std::env::temp_dir().join(format!("musculotendon_special_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("leg_MuscleAnalysis_MomentArm_knee.sto");
    let made = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo (coreutils) runs");
    assert!(made.success(), "mkfifo failed");
    let not_regular = |r: Result<(), Error>, what: &str| match r {
        Err(Error::Io { fault: IoFault::NotRegularFile { kind }, .. }) => kind,
        other => panic!("{what}: {other:?}"),
    };
    // A FIFO without a writer (it hung every reader), /dev/zero (read to 2 GiB), a directory.
    for path in [fifo.as_path(), std::path::Path::new("/dev/zero"), dir.as_path()] {
        let shown = path.display().to_string();
        let kinds = [
            not_regular(io::read_sto(path, Angles::None).map(drop), &shown),
            not_regular(io::read_csv(path, &CsvOptions::default()).map(drop), &shown),
            not_regular(io::read_trc(path).map(drop), &shown),
            not_regular(io::read_c3d(path).map(drop), &shown),
            not_regular(io::read_osim(path).map(drop), &shown),
        ];
        assert!(kinds.iter().all(|k| *k == kinds[0]), "{kinds:?}");
    }
    // A FIFO lying in a MuscleAnalysis directory, named as a moment-arm file.
    let lengths =
        "x\nversion=1\nnRows=2\nnColumns=2\ninDegrees=no\nendheader\ntime\tmg\n0\t0.3\n0.01\t0.31\n";
    std::fs::write(dir.join("leg_MuscleAnalysis_Length.sto"), lengths).unwrap();
    not_regular(MuscleAnalysis::read(&dir, "leg").map(drop), "MuscleAnalysis");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
#[ignore = "run in a child process by hostile_files_and_counts_return_within_memory_and_time"]
fn child_tables_wide_long_and_infinite() {
    use musculotendon::io::{self, Angles, CsvOptions, TimeBase};
    use musculotendon::{FormatFault, TimeFault};
    // 10^5 columns (17–19 s before): read, in linear time.
    let labels: Vec<String> = (0..100_000).map(|i| format!("c{i}")).collect();
    let sto = format!("endheader\ntime\t{}\n0\t{}\n", labels.join("\t"), vec!["1"; labels.len()].join("\t"));
    assert_eq!(io::sto::parse_sto("wide.sto", &sto, Angles::None).unwrap().table.labels().len(), 100_000);
    let csv = format!("time,{}\n0,{}\n", labels.join(","), vec!["1"; labels.len()].join(","));
    assert_eq!(
        io::csv::parse_csv("wide.csv", csv.as_bytes(), &CsvOptions::default()).unwrap().labels().len(),
        100_000
    );
    // A 200 MB header (more than 4 GiB before): refused, in a bounded allocation.
    let header = "k=v\n".repeat(50_000_000);
    let text = format!("{header}endheader\ntime\ta\n0\t1\n");
    let (r, peak) = peak_of(|| io::sto::parse_sto("header.sto", &text, Angles::None));
    assert!(matches!(r, Err(Error::Format { fault: FormatFault::Oversized { .. }, .. })), "{r:?}");
    assert!(peak < 64 << 20, "{peak} bytes for a 200 MB header");
    drop(text);
    // A 200 MB line of labels: refused before a label is stored.
    let text = format!("endheader\ntime{}\n", "\ta".repeat(100_000_000));
    let (r, peak) = peak_of(|| io::sto::parse_sto("labels.sto", &text, Angles::None));
    assert!(matches!(r, Err(Error::Format { fault: FormatFault::Oversized { .. }, .. })), "{r:?}");
    assert!(peak < 64 << 20, "{peak} bytes for a 200 MB line of labels");
    drop(text);
    // LabTrial::add_channel 10^5 times (past 20 s before).
    let mut trial = musculotendon::lab::LabTrial::new(0.0, 100.0, 2).unwrap();
    for i in 0..100_000 {
        trial.add_channel(&format!("c{i}"), "m", vec![0.0, 1.0]).unwrap();
    }
    assert!(trial.add_channel("c99999", "m", vec![0.0, 1.0]).is_err());
    // Cells of inf and 1e999 are refused in .sto and CSV, as in TRC and C3D; NaN is a missing sample.
    for cell in ["inf", "-inf", "1e999", "-Infinity"] {
        let sto = format!("endheader\ntime\ta\n0\t{cell}\n");
        let e = io::sto::parse_sto("inf.sto", &sto, Angles::None).unwrap_err();
        assert!(
            matches!(e, Error::Format { line: Some(3), fault: FormatFault::NonFinite { .. }, .. }),
            "{e}"
        );
        let csv = format!("time,a\n0,{cell}\n");
        let e = io::csv::parse_csv("inf.csv", csv.as_bytes(), &CsvOptions::default()).unwrap_err();
        assert!(
            matches!(e, Error::Format { line: Some(2), fault: FormatFault::NonFinite { .. }, .. }),
            "{e}"
        );
    }
    assert!(
        io::sto::parse_sto("nan.sto", "endheader\ntime\ta\n0\tnan\n", Angles::None)
            .unwrap()
            .table
            .column("a")
            .unwrap()[0]
            .is_nan()
    );
    // Times from a rate that overflow ([1.7e308, inf, inf] before).
    let options =
        CsvOptions { time: TimeBase::Rate { rate: 2.3e-308, start: 1.7e308 }, ..CsvOptions::default() };
    let e = io::csv::parse_csv("rate.csv", b"a\n1\n2\n3\n", &options).unwrap_err();
    assert!(
        matches!(e, Error::Format { line: Some(3), fault: FormatFault::Time(TimeFault::NonFinite), .. }),
        "{e}"
    );
}

#[test]
#[ignore = "run in a child process by hostile_files_and_counts_return_within_memory_and_time"]
fn child_counts_beyond_the_limits() {
    use musculotendon::FitFault;
    use musculotendon::calibration::{
        CalibrationSettings, FitSettings, Measured, Parameter, Trial, calibrate, least_squares,
    };
    let p = [Parameter::new("a", 1.0, 0.0, 2.0).unwrap()];
    let too_large = |r: Result<(), Error>| {
        assert!(matches!(r, Err(Error::Fit { fault: FitFault::TooLarge { .. }, .. })), "{r:?}");
    };
    // m = usize::MAX or 2^36 (a panic, or 549 755 813 888 bytes).
    for m in [usize::MAX, 1 << 36] {
        too_large(least_squares(&p, &[], m, &FitSettings::default(), |_, _| Ok(())).map(drop));
    }
    // 10^4 parameters (past 60 s).
    let many: Vec<Parameter> =
        (0..10_000).map(|i| Parameter::new(&format!("p{i}"), 1.0, 0.0, 2.0).unwrap()).collect();
    too_large(least_squares(&many, &[], 10, &FitSettings::default(), |_, _| Ok(())).map(drop));
    // starts usize::MAX or 10^9 (200 GB).
    let trials = [Trial {
        name: "t".into(),
        measured: vec![Measured { name: "y".into(), values: vec![1.0, 2.0, 3.0], weight: 1.0, scale: 1.0 }],
    }];
    for starts in [usize::MAX, 1_000_000_000] {
        let settings = CalibrationSettings { starts, ..CalibrationSettings::default() };
        too_large(
            calibrate(&p, &[], &trials, &settings, |_, _, out| {
                out[0].copy_from_slice(&[1.0, 2.0, 3.0]);
                Ok(())
            })
            .map(drop),
        );
    }
    // Bounds of ±1.7e308: refused before the model is called with NaN.
    assert!(matches!(
        Parameter::new("wide", 0.0, -1.7e308, 1.7e308),
        Err(Error::Fit { fault: FitFault::Parameter { .. }, .. })
    ));
    // The largest path shape, 3003 terms (past 60 s): refused before the design is built.
    use musculotendon::musculotendon::PolynomialPath;
    let q: Vec<[f64; 6]> =
        (0..3003).map(|i| core::array::from_fn(|k| ((i * (k + 3)) % 101) as f64 / 100.0)).collect();
    let l = vec![0.3; q.len()];
    assert!(matches!(
        PolynomialPath::<f64, 6>::fit(8, &q, &l),
        Err(Error::InvalidInput { name: "coordinates", .. })
    ));
}

/// The last round's leftovers (#33): each a typed error or a finite, documented value.
#[test]
fn the_last_rounds_leftovers_are_errors_or_finite() {
    use musculotendon::emg::{Wavelet, gaussian_smooth, normalized_intensity};
    use musculotendon::fastmath::FastMath;
    // (1e308 + 1e308 overflowed, and the scale was Ok(0)): 1 / 2e308, a subnormal.
    let k = musculotendon::activation::summed_activation_scale(&[1e308], &[1e308], &[1.0]).unwrap();
    assert!(k > 0.0 && (k * 1e308 * 2.0 - 1.0f64).abs() < 1e-3, "{k}");
    assert!(musculotendon::activation::summed_activation_scale(&[1e-308], &[0.0], &[1e308]).is_err());
    // A mode f_c s of 1e400 (ψ was NaN).
    assert!(Wavelet::new(1e200f64, 1e200).is_err());
    let w = Wavelet::new(1e200f64, 1e-199).unwrap();
    assert_eq!(w.response(1e200), 1.0);
    assert_eq!(Wavelet::new(1e-300f64, 1.0).unwrap().response(1e300), 0.0);
    // Intensities over a tiny reference (∞ was Ok).
    assert!(matches!(normalized_intensity(&[1.0, 1e308], 1e-300), Err(Error::OutOfRange { index: 1, .. })));
    // A series at 1e308 (all NaN was Ok): smoothed as a series of 1 is, times 1e308.
    let big = vec![1e308; 64];
    let smooth = gaussian_smooth(&big, 1000.0, 0.01).unwrap();
    assert!(smooth.iter().all(|v| (v / 1e308 - 1.0f64).abs() < 1e-9), "{smooth:?}");
    let tiny: Vec<f64> = (0..64).map(|i| 5e-324 * (i % 3) as f64).collect();
    assert!(gaussian_smooth(&tiny, 1000.0, 0.01).unwrap().iter().all(|v| v.is_finite()));
    // The batch kernels' cosine near π/2 (36 % off the scalar one), relatively.
    for k in [0u64, 1, 10, 1000, 1 << 20] {
        let x = f64::from_bits(core::f64::consts::FRAC_PI_2.to_bits() - k);
        assert!((x.fast_cos() / x.cos() - 1.0).abs() < 4e-16, "{x}");
        let y = f32::from_bits(core::f32::consts::FRAC_PI_2.to_bits() - k as u32);
        assert!((f64::from(y.fast_cos()) / f64::from(y).cos() - 1.0).abs() < 3e-7, "{y}");
    }
}

/// The stated bound on a reader's peak memory (docs/reliability.md): at most
/// `READER_MEMORY_FACTOR` × the file's size plus 16 MiB, on the worst shapes
/// a text or binary file can take (one-character cells, 16-bit samples).
const READER_MEMORY_FACTOR: usize = 8;

#[test]
fn readers_stay_within_their_memory_bound() {
    in_child_within("child_readers_memory", Duration::from_secs(120), Some(FOUR_GIB));
}

#[test]
#[ignore = "run in a child process by readers_stay_within_their_memory_bound"]
fn child_readers_memory() {
    use harness::{C3dHeader, Word};
    use musculotendon::io::{self, Angles, CsvOptions};
    let check = |what: &str, bytes: usize, peak: usize| {
        eprintln!("{what}: {bytes} bytes read in at most {peak} bytes ({:.2}×)", peak as f64 / bytes as f64);
        assert!(
            peak <= READER_MEMORY_FACTOR * bytes + (16 << 20),
            "{what}: {peak} bytes for a file of {bytes}"
        );
    };
    let rows = 1 << 20;
    let sto = format!("endheader\ntime\n{}", "0\n".repeat(rows));
    let (r, peak) = peak_of(|| io::sto::parse_sto("t.sto", &sto, Angles::None));
    assert_eq!(r.unwrap().table.len(), rows);
    check(".sto of one-character rows", sto.len(), peak);
    let sto = format!("endheader\ntime\ta\tb\n{}", "0\t0\t0\n".repeat(rows / 2));
    let (r, peak) = peak_of(|| io::sto::parse_sto("t.sto", &sto, Angles::None));
    assert_eq!(r.unwrap().table.len(), rows / 2);
    check(".sto of one-character cells", sto.len(), peak);
    let csv = format!("time,a,b\n{}", "0,0,0\n".repeat(rows / 2));
    let (r, peak) = peak_of(|| io::csv::parse_csv("t.csv", csv.as_bytes(), &CsvOptions::default()));
    assert_eq!(r.unwrap().len(), rows / 2);
    check("CSV of one-character cells", csv.len(), peak);
    let trc_rows: String = (0..rows / 4).map(|i| format!("{i}\t{}\t0\t0\t0\n", i as f64 / 100.0)).collect();
    let trc = format!(
        "PathFileType\t4\t(X/Y/Z)\tm.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t{}\t1\tmm\nFrame#\tTime\tM\nX1\tY1\tZ1\n{trc_rows}",
        rows / 4
    );
    let (r, peak) = peak_of(|| io::trc::parse_trc("t.trc", &trc));
    assert_eq!(r.unwrap().frames(), rows / 4);
    check(".trc", trc.len(), peak);
    // An integer C3D: 16-bit samples, one marker and 8 analog channels at 10 samples a frame.
    let frames = 20_000usize;
    let h = C3dHeader {
        points: Word::Int(1),
        frames: Word::Int(frames as i16),
        analog: Word::Int(8),
        scale: 0.1,
        analog_labels: (0..8).map(|i| format!("EMG{i}")).collect(),
        words: [1, 80, 1, frames as u16],
        data: vec![0; frames * (4 + 80) * 2],
        ..C3dHeader::default()
    };
    let c3d = h.bytes();
    let (r, peak) = peak_of(|| io::c3d::parse_c3d("t.c3d", &c3d));
    assert_eq!(r.unwrap().analog.unwrap().len(), frames * 10);
    check("integer C3D", c3d.len(), peak);
    // A model of 4000 muscles, each its properties and nothing else (in the package: no file read).
    let muscles: String = (0..4000)
        .map(|i| {
            format!(
                "<Thelen2003Muscle name=\"m{i}\"><max_isometric_force>1000</max_isometric_force>\
                 <optimal_fiber_length>0.1</optimal_fiber_length><tendon_slack_length>0.2</tendon_slack_length>\
                 </Thelen2003Muscle>"
            )
        })
        .collect();
    let osim = format!(
        "<OpenSimDocument Version=\"40000\"><Model name=\"m\"><ForceSet><objects>{muscles}</objects></ForceSet></Model></OpenSimDocument>"
    );
    let (r, peak) = peak_of(|| io::osim::parse_osim("many.osim", &osim));
    assert_eq!(r.unwrap().muscles.len(), 4000);
    check(".osim", osim.len(), peak);
}

#[test]
#[ignore = "run in a child process by hostile_files_and_counts_return_within_memory_and_time"]
fn child_osim_nested_deeply() {
    // Joints nested 16 000 deep (each joint's coordinates were gathered again for every joint
    // around it: 128 M coordinates from 1.4 MB, 53 s): each element read once.
    let depth = 16_000;
    let open =
        "<objects><PinJoint name=\"j\"><coordinates><Coordinate name=\"q\"/></coordinates>".repeat(depth);
    let close = "</PinJoint></objects>".repeat(depth);
    let text = format!(
        "<OpenSimDocument><Model name=\"m\"><JointSet>{open}{close}</JointSet></Model></OpenSimDocument>"
    );
    let (model, peak) = peak_of(|| musculotendon::io::osim::parse_osim("nested.osim", &text).unwrap());
    assert!(model.coordinates.len() <= depth, "{} coordinates", model.coordinates.len());
    assert!(peak <= READER_MEMORY_FACTOR * text.len() + (16 << 20), "{peak} bytes");
    // A DTD (entities that expand a billion times) is refused, not expanded.
    let laughs = "<?xml version=\"1.0\"?><!DOCTYPE l [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;\">]><OpenSimDocument><Model name=\"&b;\"/></OpenSimDocument>";
    assert!(matches!(
        musculotendon::io::osim::parse_osim("laughs.osim", laughs),
        Err(Error::Format { fault: musculotendon::FormatFault::NotXml { .. }, .. })
    ));
}
