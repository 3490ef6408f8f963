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
use std::process::Command;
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
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args(["--exact", name, "--ignored", "--test-threads=1", "--nocapture"])
        .spawn()
        .unwrap();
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
