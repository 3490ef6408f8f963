//! The hostile-input harness: one function per family of public entry points,
//! each taking arbitrary bytes, decoding them into hostile arguments (NaN, ±∞,
//! ±0, subnormals, ±MAX, π/2 ± 1 ulp, 1e±150, huge counts, and plausible
//! values so that the deeper code is reached) and checking the crate's
//! promise: no panic, and `Ok` means finite (and in range where the API says
//! so). A violated promise panics, which the fuzzer (`cargo fuzz`, nightly)
//! and the stable runner (`tests/hostile.rs`) both report.
//!
//! Shared by `fuzz/fuzz_targets/*.rs` and `tests/hostile.rs` through `#[path]`.
#![allow(dead_code)]

use musculotendon::TendonCurve;
use musculotendon::activation::{
    Activation, ActivationDynamics, Excitation, ZajacActivation, activation_from_excitation,
};
use musculotendon::cycle::{FourierSeries, cycle_statistics, resample_cycles, split_cycles};
use musculotendon::force_length::{
    ForceLength, GaussianForceLength, OttenForceLength, QuadraticPassiveForceLength,
};
use musculotendon::force_velocity::{ForceVelocity, HillForceVelocity};
use musculotendon::geometry::InitialLoad;
use musculotendon::muscle::Scaled;
use musculotendon::muscle::{MuscleParameters, OneElementMuscle, OneElementTrial};
use musculotendon::series::Boundary;
use musculotendon::tendon::{PiecewiseLinearTendon, Tendon};
use musculotendon::validation::Comparison;

/// How many inputs of each family got past validation to an `Ok` (reported
/// by the stable runner, so that a harness that never reaches the code under
/// test shows).
pub static REACHED: [std::sync::atomic::AtomicUsize; 32] =
    [const { std::sync::atomic::AtomicUsize::new(0) }; 32];

fn reached(family: &str) {
    if let Some(i) = FAMILIES.iter().position(|(name, _)| *name == family) {
        REACHED[i].fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }
}

/// A reader of hostile values from fuzzer bytes (zeros once they run out).
pub struct Input<'a> {
    data: &'a [u8],
    at: usize,
}

const SPECIALS: [f64; 24] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    f64::MIN_POSITIVE,
    5e-324,
    1e-310,
    f64::MAX,
    -f64::MAX,
    core::f64::consts::FRAC_PI_2,
    -2.0, // π/2 − 1 ulp (replaced in `special`)
    -3.0, // π/2 + 1 ulp (replaced in `special`)
    1e-150,
    1e150,
    -1e150,
    1.0,
    -1.0,
    0.5,
    2.5,
    1e-3,
    1e3,
    1e300,
    -1e-300,
];

fn special(i: usize) -> f64 {
    let half_pi = core::f64::consts::FRAC_PI_2;
    match i {
        11 => f64::from_bits(half_pi.to_bits() - 1),
        12 => f64::from_bits(half_pi.to_bits() + 1),
        _ => SPECIALS[i],
    }
}

/// The hostile specials, π/2 ± 1 ulp included (shared with the proptest
/// suite, `tests/hostile_properties.rs`).
pub fn specials() -> Vec<f64> {
    (0..SPECIALS.len()).map(special).collect()
}

impl<'a> Input<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Self { data, at: 0 }
    }

    pub fn byte(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }

    pub fn bits(&mut self) -> u64 {
        (0..8).fold(0u64, |acc, _| (acc << 8) | u64::from(self.byte()))
    }

    /// A value: a special, one of the plausible physiological scales, or raw bits.
    pub fn f64(&mut self) -> f64 {
        let tag = self.byte();
        match tag {
            0..=71 => special(usize::from(tag) % SPECIALS.len()),
            72..=199 => {
                // Plausible: uniform in [0, 1) times a scale from 1e-3 to 1e3, either sign.
                let u = (self.bits() >> 11) as f64 / (1u64 << 53) as f64;
                let scale = [1e-3, 0.01, 0.05, 0.1, 0.3, 1.0, 2.0, 10.0, 100.0, 1e3][usize::from(tag % 10)];
                if tag.is_multiple_of(3) { -u * scale } else { u * scale }
            }
            _ => f64::from_bits(self.bits()),
        }
    }

    pub fn f32(&mut self) -> f32 {
        self.f64() as f32
    }

    /// A count: mostly small, sometimes huge.
    pub fn count(&mut self) -> usize {
        match self.byte() {
            0..=199 => usize::from(self.byte() % 64),
            200..=239 => usize::from(self.byte()) * 16,
            240..=247 => usize::MAX,
            248..=251 => 1 << 40,
            _ => (self.bits() as usize) | (1 << 30),
        }
    }

    /// A series of up to `max` values.
    pub fn series(&mut self, max: usize) -> Vec<f64> {
        let n = usize::from(self.byte()) % (max + 1);
        self.series_of(n)
    }

    /// `n` values: hostile one by one, or (half the time) a smooth series of
    /// one plausible scale, with at most one hostile sample put in, so that
    /// the code past the validation is reached too.
    pub fn series_of(&mut self, n: usize) -> Vec<f64> {
        let mode = self.byte();
        if mode < 128 {
            return (0..n).map(|_| self.f64()).collect();
        }
        let scale = [1e-3, 0.01, 0.05, 0.1, 0.3, 0.5, 1.0, 10.0][usize::from(mode % 8)];
        let base = self.unit() * scale;
        let amplitude = self.unit() * scale * 0.5;
        let phase = self.unit() * 6.0;
        let mut series: Vec<f64> =
            (0..n).map(|i| base + amplitude * (0.3 * i as f64 + phase).sin().abs()).collect();
        if mode >= 224 && n > 0 {
            let at = usize::from(self.byte()) % n;
            series[at] = self.f64();
        }
        series
    }

    /// `n` values of a physical series in [lo, hi): three times in four a
    /// smooth series there (a sixth of those with one hostile sample put in),
    /// else as [`series_of`](Self::series_of). For the families whose entry
    /// points need every sample plausible before they compute anything.
    pub fn series_in(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        let mode = self.byte();
        // (Bounds derived from a hostile parameter may be no interval at all.)
        let interval = lo.is_finite() && hi.is_finite() && lo < hi;
        if mode < 64 || !interval {
            return self.series_of(n);
        }
        let (a, b) = (lo + (hi - lo) * self.unit(), lo + (hi - lo) * self.unit());
        let (period, phase) = (2.0 + 30.0 * self.unit(), self.unit() * 6.3);
        let mut series: Vec<f64> = (0..n)
            .map(|i| {
                let w = 0.5 + 0.5 * (core::f64::consts::TAU * i as f64 / period + phase).sin();
                (a + (b - a) * w).clamp(lo, hi)
            })
            .collect();
        if mode >= 224 && n > 0 {
            let at = usize::from(self.byte()) % n;
            series[at] = self.f64();
        }
        series
    }

    /// A value in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.bits() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A plausible value in [lo, hi), or (an eighth of the time) a hostile one.
    pub fn between(&mut self, lo: f64, hi: f64) -> f64 {
        if self.byte() < 32 { self.f64() } else { lo + (hi - lo) * self.unit() }
    }
}

fn finite(what: &str, x: f64) {
    assert!(x.is_finite(), "{what} = {x} returned Ok");
}

fn all_finite(what: &str, x: &[f64]) {
    if let Some((i, v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        panic!("{what}[{i}] = {v} returned Ok");
    }
}

/// The curves and their constructors: a curve that constructs gives finite,
/// non-negative forces at finite arguments, and its documented values.
pub fn curves(data: &[u8]) {
    let mut input = Input::new(data);
    let (a, b, c) = (input.f64(), input.f64(), input.f64());
    let x = input.f64();
    // The curves' domain: a normalised length in [0, 10] (the trial APIs check
    // lengths > 0; the plausibility report flags those beyond 2.5).
    let length = (0.0..=10.0).contains(&x);
    if let Ok(curve) = OttenForceLength::new(a, b, c) {
        reached("curves");
        assert!(
            (curve.force(1.0) - 1.0).abs() < 1e-12,
            "Otten F̂_a(1) = {} for {a:e}, {b:e}, {c:e}",
            curve.force(1.0)
        );
        if length {
            let f = curve.force(x);
            assert!(f.is_finite() && f >= 0.0, "Otten({a:e}, {b:e}, {c:e}).force({x:e}) = {f}");
        }
    }
    if let (Ok(curve), true) = (GaussianForceLength::new(a), length) {
        let f = curve.force(x);
        assert!(f.is_finite() && f >= 0.0, "Gaussian({a:e}).force({x:e}) = {f}");
    }
    if let (Ok(curve), true) = (QuadraticPassiveForceLength::new(a, b, c), length) {
        let f = curve.force(x);
        assert!(f.is_finite() && f >= 0.0, "Quadratic({a:e}, {b:e}, {c:e}).force({x:e}) = {f}");
    }
    if let Ok(curve) = HillForceVelocity::new(a, b) {
        assert!(
            (curve.force(0.0) - 1.0).abs() < 1e-12,
            "Hill F̂_v(0) = {} for {a:e}, {b:e}",
            curve.force(0.0)
        );
        if x.is_finite() {
            let f = curve.force(x);
            assert!(f.is_finite() && f >= 0.0, "Hill({a:e}, {b:e}).force({x:e}) = {f}");
        }
    }
    let d = input.f64();
    if let (Ok(tendon), true) = (PiecewiseLinearTendon::new(a, b, c, d), length) {
        let f = tendon.force(x);
        assert!(f.is_finite() && f >= 0.0, "tendon({a:e}, {b:e}, {c:e}, {d:e}).force({x:e}) = {f}");
    }
}

/// Activation dynamics and a whole trial of them.
pub fn activation(data: &[u8]) {
    let mut input = Input::new(data);
    let (tau, beta) = (input.between(0.01, 0.1), input.between(0.1, 1.0));
    let n = usize::from(input.byte() % 65);
    let excitation = input.series_in(n, 0.0, 1.0);
    let (dt, a0) = (input.between(1e-4, 0.02), input.between(0.0, 1.0));
    if let Ok(dynamics) = ZajacActivation::new(tau, beta) {
        if let Ok(a) = activation_from_excitation(&dynamics, &excitation, dt, a0) {
            reached("activation");
            assert!(a.iter().all(|v| (0.0..=1.0).contains(v)), "Zajac({tau:e}, {beta:e}) gave {a:?}");
        }
        let (u, x) = (input.f64(), input.f64());
        if (0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&x) {
            finite("Zajac derivative", dynamics.derivative(Activation(x), Excitation(u)));
        }
    }
}

/// The one-element muscle over a trial.
pub fn muscles(data: &[u8]) {
    let mut input = Input::new(data);
    let (f_max, l0) = (input.between(1.0, 5000.0), input.between(0.01, 0.2));
    let n = usize::from(input.byte() % 16);
    let scale = if l0.is_finite() && l0 > 0.0 { l0.min(0.2) } else { 0.05 };
    let length = input.series_in(n, 0.3 * scale, 2.0 * scale);
    let pennation = input.series_in(n, 0.0, 1.2);
    let activation = input.series_in(n, 0.0, 1.0);
    let dt = input.between(1e-3, 0.02);
    if let Ok(parameters) = MuscleParameters::from_fascicle_slack_length(f_max, l0) {
        let muscle = OneElementMuscle::thesis(parameters);
        let trial = OneElementTrial {
            fascicle_length: &length,
            pennation: &pennation,
            activation: &activation,
            sample_interval: dt,
            boundary: Boundary::Open,
        };
        if let Ok(force) = muscle.force_series(&trial) {
            reached("muscles");
            all_finite("one-element force", &force);
        }
    }
}

/// The cycle tools.
pub fn cycle(data: &[u8]) {
    let mut input = Input::new(data);
    let angle = input.series(32);
    let values = input.series_of(angle.len());
    let harmonics = input.count();
    let points = input.count();
    if let Ok(spans) = split_cycles(&angle) {
        assert!(spans.len() <= angle.len(), "{} cycles from {} samples", spans.len(), angle.len());
    }
    if let Ok(cycles) = resample_cycles(&angle, &values, points) {
        for c in &cycles {
            all_finite("resampled cycle", c);
        }
        if let Ok(stats) = cycle_statistics(&cycles) {
            all_finite("cycle mean", &stats.mean);
        }
    }
    if let Ok(fit) = FourierSeries::fit(&angle, &values, harmonics) {
        reached("cycle");
        finite("Fourier mean", fit.mean());
        all_finite("Fourier cosines", fit.cosine());
        all_finite("Fourier sines", fit.sine());
        // evaluate is finite where the coefficients' magnitudes sum to a finite number.
        let total = fit.mean().abs() + fit.cosine().iter().chain(fit.sine()).map(|c| c.abs()).sum::<f64>();
        let angle = input.f64();
        if total.is_finite() && angle.is_finite() {
            finite("Fourier value", fit.evaluate(angle.clamp(-1e9, 1e9)));
        }
    }
}

/// The validation metrics.
pub fn validation(data: &[u8]) {
    let mut input = Input::new(data);
    let predicted = input.series(16);
    let reference = input.series_of(predicted.len());
    let scale = input.f64();
    if let Ok(c) = Comparison::new(&predicted, &reference, scale) {
        reached("validation");
        for (name, v) in [
            ("r²", c.r_squared),
            ("R²", c.coefficient_of_determination),
            ("RMSE", c.rmse),
            ("normalised RMSE", c.normalized_rmse),
            ("MAE", c.mean_absolute_error),
            ("peak difference", c.peak_difference),
            ("normalised peak difference", c.normalized_peak_difference),
        ] {
            finite(name, v);
        }
        assert!((0.0..=1.0).contains(&c.r_squared), "r² = {}", c.r_squared);
    }
}

/// The Achilles tendon fits.
pub fn achilles(data: &[u8]) {
    let mut input = Input::new(data);
    let x = input.series(24);
    let y = input.series_of(x.len());
    if let Ok(fit) = musculotendon::achilles::line_fit(&x, &y) {
        reached("achilles");
        finite("slope", fit.slope);
        finite("intercept", fit.intercept);
        assert!((0.0..=1.0).contains(&fit.r_squared), "line fit r² = {}", fit.r_squared);
    }
    let threshold = input.f64();
    if let Ok(fit) = musculotendon::achilles::two_segment_fit(&x, &y, threshold) {
        finite("toe start", fit.toe_start_length);
        finite("linear start", fit.linear_start_length);
    }
}

/// The EMG principal components.
pub fn emg(data: &[u8]) {
    let mut input = Input::new(data);
    let rows = usize::from(input.byte() % 6);
    let columns = usize::from(input.byte() % 6);
    let spectra: Vec<Vec<f64>> = (0..rows).map(|_| input.series_of(columns)).collect();
    if let Ok(pca) = musculotendon::emg::principal_components(&spectra) {
        reached("emg");
        all_finite("singular values", &pca.singular_values);
        for s in &pca.scores {
            all_finite("scores", s);
        }
    }
    // The EMG pipeline's plausibility reports: a finding names a sample of the series.
    let signal = input.series(64);
    for report in [
        musculotendon::emg::signal_plausibility(&signal),
        musculotendon::emg::excitation_plausibility(&signal),
    ]
    .into_iter()
    .flatten()
    {
        for f in &report.findings {
            assert!(f.first < signal.len() && f.count <= signal.len(), "{f:?} for {} samples", signal.len());
        }
    }
}

/// Every family, for the stable runner's random inputs.
/// OpenSim's De Groote curves and MuJoCo's muscle: finite at finite arguments.
pub fn peers(data: &[u8]) {
    use musculotendon::opensim::{DeGrooteActiveForceLength, DeGrooteForceVelocity};
    let mut input = Input::new(data);
    let (a, b, c) = (input.f64(), input.f64(), input.f64());
    let (x, v) = (input.f64(), input.f64());
    let length = (0.0..=10.0).contains(&x);
    if let (Ok(curve), true) = (DeGrooteActiveForceLength::new(a), length) {
        let f = curve.force(x);
        assert!(f.is_finite() && f >= 0.0, "De Groote active({a:e}).force({x:e}) = {f}");
    }
    // (Physiological lengths, up to 2.5 l₀, for the exponential passive curve.)
    if let (Ok(curve), true) =
        (musculotendon::opensim::DeGrootePassiveForceLength::new(a), x <= 2.5 && length)
    {
        finite("De Groote passive force", curve.force(x));
    }
    if let Ok(curve) = DeGrooteForceVelocity::new(a) {
        reached("peers");
        assert!((curve.force(0.0) - 1.0).abs() < 1e-12, "De Groote F̂_v(0) = {}", curve.force(0.0));
        if !v.is_nan() {
            finite("De Groote force-velocity", curve.force(v));
        }
    }
    // (Tendon strains up to 300 e_T, or 2 l_s.)
    let tendon = musculotendon::opensim::DeGrooteTendonCurve::new(c)
        .and_then(|curve| musculotendon::opensim::DeGrooteTendon::new(curve, a, b));
    if let (Ok(tendon), true) = (tendon, length) {
        let strain = (x * 0.2).min(300.0 * c);
        finite("De Groote tendon force", tendon.force((1.0 + strain) * a));
    }
    let prm = [
        input.f64(),
        input.f64(),
        input.f64(),
        input.f64(),
        input.f64(),
        input.f64(),
        input.f64(),
        input.f64(),
        input.f64(),
    ];
    let range = [input.f64(), input.f64()];
    if let Ok(muscle) = musculotendon::mujoco::MujocoMuscle::new(prm, range, input.f64()) {
        let act = input.f64();
        let [lo, hi] = muscle.lengthrange();
        if x.is_finite()
            && v.is_finite()
            && (0.0..=1.0).contains(&act)
            && x >= lo * 0.5
            && x <= hi * 2.0
            && v.abs() < 1e6
        {
            finite("MuJoCo actuator force", muscle.actuator_force(x, v, act));
        }
    }
}

/// The two-element muscle over a trial, and the batch kernels against the scalar API.
pub fn two_element_and_batch(data: &[u8]) {
    use musculotendon::batch::{OneElementBatch, TwoElementBatch};
    use musculotendon::muscle::{OneElementState, TwoElementMuscle, TwoElementTrial};
    let mut input = Input::new(data);
    let (f_max, l0) = (input.between(1.0, 5000.0), input.between(0.01, 0.2));
    let n = usize::from(input.byte() % 12) + 1;
    let scale = if l0.is_finite() && l0 > 0.0 { l0.min(0.2) } else { 0.05 };
    let length = input.series_in(n, 0.3 * scale, 2.0 * scale);
    let velocity = input.series_in(n, -10.0 * scale, 10.0 * scale);
    let pennation = input.series_in(n, 0.0, 1.2);
    let slow = input.series_in(n, 0.0, 1.0);
    let fast = input.series_in(n, 0.0, 1.0);
    let dt = input.between(1e-3, 0.02);
    let Ok(parameters) = MuscleParameters::from_fascicle_slack_length(f_max, l0) else { return };
    let two = TwoElementMuscle::thesis(parameters);
    let trial = TwoElementTrial {
        fascicle_length: &length,
        pennation: &pennation,
        slow_activation: &slow,
        fast_activation: &fast,
        sample_interval: dt,
        boundary: Boundary::Open,
    };
    if let Ok(force) = two.force_series(&trial) {
        reached("two_element_and_batch");
        all_finite("two-element force", &force);
    }
    let mut out = vec![0.0; n];
    let batch = TwoElementBatch {
        fascicle_length: &length,
        fascicle_velocity: &velocity,
        pennation: &pennation,
        slow_activation: &slow,
        fast_activation: &fast,
    };
    if two.force_batch_into(&batch, &mut out).is_ok() {
        all_finite("two-element batch force", &out);
        // Each state of an accepted batch is a state of the scalar API, and
        // the forces agree (1e-12 relative, or 1e-9 F_max absolute).
        let f_max = two.parameters().max_isometric_force();
        for i in 0..n {
            let state = musculotendon::muscle::TwoElementState {
                fascicle_length: length[i],
                fascicle_velocity: velocity[i],
                pennation: pennation[i],
                slow_activation: slow[i],
                fast_activation: fast[i],
            };
            let expected = two.force(&state).map(|f| f.along_tendon);
            let expected =
                expected.unwrap_or_else(|e| panic!("the two-element batch accepted state {i}: {e}"));
            let error = (out[i] - expected).abs();
            assert!(
                error <= 1e-12 * expected.abs() + 1e-9 * f_max,
                "two-element batch force {} against the scalar {expected} at state {i}",
                out[i]
            );
        }
    }
    // The one-element batch and kernel agree with the scalar API (1e-12
    // relative, or 1e-9 F_max absolute where cos β → 0 or the force is tiny).
    // The kernel (its table takes milliseconds to build) is built once, for
    // F_max = 1000 N and l_0 = 0.05 m.
    static KERNEL: std::sync::OnceLock<musculotendon::batch::OneElementKernel<f64>> =
        std::sync::OnceLock::new();
    let kernel = KERNEL.get_or_init(|| {
        OneElementMuscle::thesis(MuscleParameters::<f64>::from_fascicle_slack_length(1000.0, 0.05).unwrap())
            .batch_kernel()
    });
    let one = kernel.muscle();
    let f_max = 1000.0;
    let batch = OneElementBatch {
        fascicle_length: &length,
        fascicle_velocity: &velocity,
        pennation: &pennation,
        activation: &slow,
    };
    let batch_result = one.force_batch_into(&batch, &mut out);
    let mut kernel_out = vec![0.0; n];
    let kernel_result = kernel.force_into(&batch, &mut kernel_out);
    assert_eq!(batch_result.is_ok(), kernel_result.is_ok(), "batch and kernel disagree on validity");
    for i in 0..n {
        let scalar = one.force(&OneElementState {
            fascicle_length: length[i],
            fascicle_velocity: velocity[i],
            pennation: pennation[i],
            activation: slow[i],
        });
        match (&batch_result, scalar) {
            (Ok(()), Ok(force)) => {
                let expected = force.along_tendon;
                for (name, got) in [("batch", out[i]), ("kernel", kernel_out[i])] {
                    let error = (got - expected).abs();
                    assert!(
                        error <= 1e-12 * expected.abs() + 1e-9 * f_max,
                        "{name} force {got} against the scalar {expected} at state {i}"
                    );
                }
            }
            (Ok(()), Err(e)) => panic!("the batch accepted state {i} that the scalar API rejects: {e}"),
            _ => {}
        }
    }
}

/// The geometry solver over a short trial.
pub fn geometry(data: &[u8]) {
    use musculotendon::geometry::{ConstantVolume, GeometryTrial, SolverSettings, solve_trial};
    let mut input = Input::new(data);
    let (compliance, shape) = (input.between(0.0, 0.2), input.between(0.0, 1.0));
    let n = usize::from(input.byte() % 10) + 3;
    let belly = input.series_in(n, 0.15, 0.3);
    let activation = input.series_in(n, 0.0, 1.0);
    let (dt, l_init, beta_init) =
        (input.between(1e-3, 0.02), input.between(0.02, 0.08), input.between(0.1, 0.6));
    let start = if input.byte() < 224 { 0 } else { input.count() % (n + 2) };
    let Ok(geometry) = ConstantVolume::new(compliance, shape) else { return };
    let muscle =
        OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1000.0, 0.05).unwrap());
    let trial = GeometryTrial {
        belly_length: &belly,
        activation: &activation,
        sample_interval: dt,
        boundary: Boundary::Open,
        start,
        initial_fascicle_length: l_init,
        initial_pennation: beta_init,
        initial_load: InitialLoad::FascicleForce,
    };
    if let Ok(out) = solve_trial(&geometry, &muscle, &trial, &SolverSettings::default()) {
        reached("geometry");
        all_finite("geometry fascicle length", &out.fascicle_length);
        all_finite("geometry pennation", &out.pennation);
        assert!(
            out.pennation.iter().all(|b| (0.0..core::f64::consts::FRAC_PI_2).contains(b)),
            "pennation outside [0, π/2): {:?}",
            out.pennation
        );
        for f in &out.plausibility(muscle.parameters()).findings {
            assert!(f.first < n && f.count <= n, "{f:?} for {n} samples");
        }
    }
}

/// A De Groote unit and a trial of up to `modulus` samples, decoded in one
/// order for both unit families (the corpus depends on it).
struct UnitCase {
    unit: musculotendon::musculotendon::DeGrooteUnit<f64>,
    mtu: Vec<f64>,
    excitation: Vec<f64>,
    dt: f64,
    a0: f64,
}

impl UnitCase {
    fn decode(input: &mut Input, modulus: u8) -> Option<Self> {
        use musculotendon::musculotendon::{DeGrooteParameters, MusculotendonUnit};
        let pennation = input.between(0.0, 0.5);
        let (f_max, optimal, slack) =
            (input.between(10.0, 5000.0), input.between(0.02, 0.2), input.between(0.05, 0.4));
        let parameters = DeGrooteParameters {
            pennation_angle_at_optimal: pennation,
            ..DeGrooteParameters::new(f_max, optimal, slack)
        };
        let n = usize::from(input.byte() % modulus) + 1;
        // MTU lengths from a slack tendon with a short fibre to a stretched one with a long fibre.
        let (l, s) = (optimal.abs().min(1.0), slack.abs().min(1.0));
        let mtu = input.series_in(n, s + 0.4 * l, 1.05 * s + 1.6 * l);
        let excitation = input.series_in(n, 0.0, 1.0);
        let (dt, a0) = (input.between(1e-4, 0.01), input.between(0.0, 1.0));
        let unit = MusculotendonUnit::de_groote(&parameters).ok()?;
        Some(Self { unit, mtu, excitation, dt, a0 })
    }

    fn trial(&self) -> musculotendon::musculotendon::MusculotendonTrial<'_, f64> {
        musculotendon::musculotendon::MusculotendonTrial {
            mtu_length: &self.mtu,
            excitation: &self.excitation,
            sample_interval: self.dt,
            start: musculotendon::musculotendon::Start::Equilibrium { activation: self.a0 },
        }
    }
}

/// A De Groote musculotendon unit over a short trial.
pub fn units(data: &[u8]) {
    use musculotendon::musculotendon::FixedStep;
    let Some(case) = UnitCase::decode(&mut Input::new(data), 8) else { return };
    let (unit, trial) = (&case.unit, case.trial());
    if let Ok(out) = unit.simulate(&trial, &FixedStep::default()) {
        reached("units");
        all_finite("unit tendon force", &out.tendon_force);
        all_finite("unit fibre length", &out.fiber_length);
        all_finite("unit fibre velocity", &out.fiber_velocity);
    }
}

/// EMG intensity analysis.
pub fn emg_intensity(data: &[u8]) {
    use musculotendon::emg::IntensityAnalysis;
    let mut input = Input::new(data);
    let rate = input.between(500.0, 4000.0);
    let signal = input.series(255);
    if let Ok(mut analysis) = IntensityAnalysis::von_tscharner(rate) {
        if analysis.min_samples() > 4096 {
            return;
        }
        if let Ok(intensities) = analysis.analyze(&signal) {
            reached("emg_intensity");
            for w in &intensities.per_wavelet {
                all_finite("wavelet intensity", w);
                assert!(w.iter().all(|&x| x >= 0.0), "negative intensity");
            }
        }
    }
}

/// The Achilles tendon tools: moments, PCSA, the EMG scale factor, the scaled force.
pub fn achilles_tools(data: &[u8]) {
    use musculotendon::achilles::{
        TricepsSurae, emg_scale_factor, muscle_specific_stiffness, pcsa, peak_moment_ratio,
        scaled_tendon_force, tendon_moment,
    };
    let mut input = Input::new(data);
    let force = input.series(16);
    let arm = input.series_of(force.len());
    if let Ok(m) = tendon_moment(&force, &arm) {
        reached("achilles_tools");
        all_finite("tendon moment", &m);
        let net = input.series_of(m.len());
        if let Ok(r) = peak_moment_ratio(&m, &net) {
            finite("peak moment ratio", r);
        }
    }
    if let Ok(a) = pcsa(input.f64(), input.f64()) {
        finite("PCSA", a);
    }
    let triad = |input: &mut Input| TricepsSurae {
        medial_gastrocnemius: input.f64(),
        lateral_gastrocnemius: input.f64(),
        soleus: input.f64(),
    };
    let (e, f) = (triad(&mut input), triad(&mut input));
    if let Ok(c) = emg_scale_factor(&e, &f) {
        finite("EMG scale factor", c);
    }
    if let Ok(k) = muscle_specific_stiffness(input.f64(), input.f64(), input.f64()) {
        finite("muscle-specific stiffness", k);
    }
    let length = input.series(16);
    if let (Ok(tendon), Ok(forces)) = (
        PiecewiseLinearTendon::with_thesis_toe(0.2, 2e5),
        scaled_tendon_force(&PiecewiseLinearTendon::with_thesis_toe(0.2, 2e5).unwrap(), &length, input.f64()),
    ) {
        let _ = tendon;
        all_finite("scaled tendon force", &forces);
    }
}

/// A De Groote unit by the adaptive integrator over a short trial.
pub fn adaptive_units(data: &[u8]) {
    use musculotendon::musculotendon::Adaptive;
    let Some(case) = UnitCase::decode(&mut Input::new(data), 6) else { return };
    let (unit, trial) = (&case.unit, case.trial());
    let settings = Adaptive { max_steps: 20_000, ..Adaptive::default() };
    if let Ok(out) = unit.simulate_adaptive(&trial, &settings) {
        reached("adaptive_units");
        all_finite("adaptive tendon force", &out.tendon_force);
        all_finite("adaptive fibre velocity", &out.fiber_velocity);
    }
}

/// The synthetic lab: a cycle and its EMG trace from hostile settings.
pub fn synthetic(data: &[u8]) {
    use musculotendon::synthetic::{LabSettings, Muscle, Noise, TruthParameters, emg_trace, generate};
    use musculotendon::thesis::{PedallingCondition, TABLE_3_1};
    let mut input = Input::new(data);
    let subject = &TABLE_3_1[usize::from(input.byte()) % TABLE_3_1.len()];
    let muscle = if input.byte() < 128 { Muscle::MedialGastrocnemius } else { Muscle::LateralGastrocnemius };
    let condition = PedallingCondition {
        cadence_rpm: input.between(40.0, 140.0),
        crank_torque: input.between(5.0, 50.0),
        power: None,
    };
    let truth = TruthParameters {
        slow_force_velocity: (input.between(3.0, 6.0), input.between(0.1, 0.3)),
        fast_force_velocity: (input.between(8.0, 14.0), input.between(0.2, 0.4)),
        fast_scale: input.between(1.0, 2.0),
        compliance: input.between(0.0, 0.1),
        shape_factor: input.between(0.0, 1.0),
        optimum_spread: input.between(0.0, 0.3),
        activation_optimum_shift: input.between(0.0, 0.5),
        force_depression: input.between(0.0, 2.0),
        depression_time_constant: input.between(0.01, 1.0),
        probe_heterogeneity: input.between(-0.3, 0.3),
    };
    let noise = Noise {
        fascicle_length: input.between(0.0, 2e-3),
        pennation: input.between(0.0, 0.03),
        tendon_length: input.between(0.0, 1e-3),
        fascicle_length_drift: input.between(0.0, 5e-3),
        pennation_drift: input.between(0.0, 0.05),
        tendon_length_drift: input.between(0.0, 2e-3),
        tendon_stiffness: input.between(0.0, 0.5),
        fascicle_length_bias: input.between(0.0, 0.3),
        pennation_bias: input.between(0.0, 0.1),
        excursion_gain: input.between(0.0, 0.5),
        cadence_exponent: input.between(0.0, 2.0),
        lateral_scale: input.between(0.0, 3.0),
        emg_gain: input.between(0.0, 0.5),
        emg_delay: input.between(0.0, 0.05),
        emg_envelope: input.between(0.0, 0.5),
        emg_leak: input.between(0.0, 0.5),
    };
    // (Counts beyond the limit only where they are rejected at once: a cycle of
    // 2^20 samples takes seconds.)
    let samples_per_cycle = match input.byte() {
        0..=223 => 36 + usize::from(input.byte()),
        224..=239 => usize::MAX,
        _ => (1 << 20) + 1,
    };
    let settings = LabSettings { samples_per_cycle, noise, truth, seed: u64::from(input.byte()) };
    if let Ok(trial) = generate(subject, muscle, &condition, &settings) {
        reached("synthetic");
        for (name, series) in [
            ("force", &trial.force),
            ("fascicle length", &trial.fascicle_length),
            ("measured fascicle length", &trial.measured_fascicle_length),
            ("measured pennation", &trial.measured_pennation),
        ] {
            all_finite(name, series);
        }
        // (A huge count only where it is rejected at once: a trace of 2^28
        // samples is valid but takes a minute.)
        let cycles = if input.byte() < 240 { 1 } else { usize::MAX };
        if let Ok(trace) = emg_trace(&trial, input.between(1000.0, 2000.0), cycles, 1, false) {
            all_finite("EMG trace", &trace);
        }
    }
}

/// Whole-trial functions in f32: the metrics, the one-element muscle, activation.
pub fn f32_trials(data: &[u8]) {
    let mut input = Input::new(data);
    let to32 = |v: Vec<f64>| v.into_iter().map(|x| x as f32).collect::<Vec<f32>>();
    let predicted = to32(input.series(16));
    let reference = to32(input.series_of(predicted.len()));
    if let Ok(c) = Comparison::new(&predicted, &reference, input.f32()) {
        reached("f32_trials");
        for (name, v) in [("f32 r²", c.r_squared), ("f32 RMSE", c.rmse), ("f32 MAE", c.mean_absolute_error)]
        {
            assert!(v.is_finite(), "{name} = {v} returned Ok");
        }
        assert!((0.0..=1.0).contains(&c.r_squared), "f32 r² = {}", c.r_squared);
    }
    let (f_max, l0) = (input.between(1.0, 5000.0) as f32, input.between(0.01, 0.2) as f32);
    let n = usize::from(input.byte() % 12);
    let length = to32(input.series_of(n));
    let pennation = to32(input.series_of(n));
    let activation = to32(input.series_of(n));
    let dt = input.between(1e-3, 0.02) as f32;
    if let Ok(parameters) = MuscleParameters::from_fascicle_slack_length(f_max, l0) {
        let muscle = OneElementMuscle::thesis(parameters);
        let trial = OneElementTrial {
            fascicle_length: &length,
            pennation: &pennation,
            activation: &activation,
            sample_interval: dt,
            boundary: Boundary::Open,
        };
        if let Ok(force) = muscle.force_series(&trial) {
            assert!(force.iter().all(|f| f.is_finite()), "f32 one-element force {force:?}");
        }
    }
    let (tau, beta, a0) = (input.between(0.01, 0.1) as f32, input.between(0.1, 1.0) as f32, input.f32());
    if let Ok(a) = ZajacActivation::new(tau, beta)
        .and_then(|dynamics| activation_from_excitation(&dynamics, &activation, dt, a0))
    {
        assert!(a.iter().all(|v| (0.0..=1.0).contains(v)), "f32 activation {a:?}");
    }
}

/// A family's harness function.
pub type Family = fn(&[u8]);

pub const FAMILIES: [(&str, Family); 31] = [
    ("peers", peers),
    ("two_element_and_batch", two_element_and_batch),
    ("geometry", geometry),
    ("units", units),
    ("emg_intensity", emg_intensity),
    ("curves", curves),
    ("activation", activation),
    ("muscles", muscles),
    ("cycle", cycle),
    ("validation", validation),
    ("achilles", achilles),
    ("emg", emg),
    ("f32", curves_f32),
    ("fv_extremes", fv_extremes),
    ("achilles_tools", achilles_tools),
    ("adaptive_units", adaptive_units),
    ("synthetic", synthetic),
    ("f32_trials", f32_trials),
    ("achilles_analysis", achilles_analysis),
    ("achilles_geometry", achilles_geometry),
    ("geometry_tools", geometry_tools),
    ("unit_forms", unit_forms),
    ("f32_models", f32_models),
    ("opensim_muscles", opensim_muscles),
    ("signal", signal),
    ("lab", lab),
    ("lab_files", lab_files),
    ("emg_driven", emg_driven),
    ("calibration", calibration),
    ("c3d_headers", c3d_headers),
    ("writers", writers),
];

/// Force-velocity curves at the velocities that used to overflow or cancel.
pub fn fv_extremes(data: &[u8]) {
    use musculotendon::opensim::DeGrooteForceVelocity;
    let mut input = Input::new(data);
    let v = input.f64();
    if v.is_finite() {
        reached("fv_extremes");
        let f = DeGrooteForceVelocity::<f64>::default().multiplier(v);
        assert!(f.is_finite(), "De Groote multiplier({v:e}) = {f}");
        let h = HillForceVelocity::<f64>::one_element().force(v);
        assert!(h.is_finite() && h >= 0.0, "Hill({v:e}) = {h}");
    }
}

/// The curves in f32.
pub fn curves_f32(data: &[u8]) {
    let mut input = Input::new(data);
    let (a, b) = (input.f32(), input.f32());
    let x = input.f32();
    if let Ok(curve) = HillForceVelocity::new(a, b) {
        reached("f32");
        assert!(
            (curve.force(0.0) - 1.0).abs() < 1e-5,
            "f32 Hill F̂_v(0) = {} for {a:e}, {b:e}",
            curve.force(0.0)
        );
        if x.is_finite() {
            let f = curve.force(x);
            assert!(f.is_finite() && f >= 0.0, "f32 Hill({a:e}, {b:e}).force({x:e}) = {f}");
        }
    }
    if let Ok(dynamics) = ZajacActivation::new(a, b) {
        let a1 = dynamics.step(Activation(0.5), Excitation(1.0), x).0;
        if x.is_finite() && x > 0.0 {
            assert!((0.0..=1.0).contains(&a1), "f32 Zajac step = {a1}");
        }
    }
}

/// The Achilles analysis: Fisher's test, the effective moment arm, PCSA
/// fractions, the ramp stiffness fits, the force onset, the sensitivity grid
/// (Figure 2-14), the slack length from cycling.
pub fn achilles_analysis(data: &[u8]) {
    use musculotendon::achilles::{
        RampSelection, TricepsSurae, effective_moment_arm, effective_moment_arm_series, fisher_exact,
        force_onset_angle, isometric_stiffness, linear_onset_shift_force_change, linear_region_stiffness,
        sensitivity, slack_change_force_change, slack_length_from_cycling, tendon_length_at_crank_angle,
    };
    let mut input = Input::new(data);
    let count = |input: &mut Input| match input.byte() {
        0..=239 => u64::from(input.byte() % 40),
        240..=247 => u64::MAX,
        _ => input.bits(),
    };
    let table = [count(&mut input), count(&mut input), count(&mut input), count(&mut input)];
    if let Ok(p) = fisher_exact(table[0], table[1], table[2], table[3]) {
        assert!((0.0..=1.0).contains(&p), "Fisher p = {p} for {table:?}");
    }
    let triad = |input: &mut Input, lo: f64, hi: f64| TricepsSurae {
        medial_gastrocnemius: input.between(lo, hi),
        lateral_gastrocnemius: input.between(lo, hi),
        soleus: input.between(lo, hi),
    };
    let (arms, volumes) = (triad(&mut input, 0.03, 0.06), triad(&mut input, 1e-4, 1e-3));
    if let Ok(fractions) = volumes.fractions() {
        let sum = fractions.to_array().iter().sum::<f64>();
        assert!((sum - 1.0).abs() < 1e-12, "PCSA fractions sum to {sum}");
        if let Ok(r) = effective_moment_arm(&arms, &fractions) {
            finite("effective moment arm", r);
        }
        let n = usize::from(input.byte() % 8);
        let (mg, lg, sol) =
            (input.series_in(n, 0.03, 0.06), input.series_in(n, 0.03, 0.06), input.series_in(n, 0.03, 0.06));
        let series =
            TricepsSurae { medial_gastrocnemius: &mg[..], lateral_gastrocnemius: &lg[..], soleus: &sol[..] };
        if let Ok(r) = effective_moment_arm_series(&series, &fractions) {
            all_finite("effective moment arm series", &r);
        }
    }
    // A ramp: length and force rising together, as an isometric ramp contraction.
    let n = usize::from(input.byte() % 24);
    let length = input.series_in(n, 0.18, 0.22);
    let force = input.series_in(n, 0.0, 3000.0);
    let selection =
        RampSelection { min_force: input.between(0.0, 500.0), max_fraction_of_peak: input.between(0.5, 1.0) };
    if let Ok(fit) = linear_region_stiffness(&length, &force, &selection) {
        finite("ramp stiffness", fit.slope);
        finite("ramp intercept", fit.intercept);
    }
    let (length2, force2) = (input.series_in(n, 0.18, 0.22), input.series_in(n, 0.0, 3000.0));
    if let Ok(s) = isometric_stiffness(&[(&length, &force), (&length2, &force2)], &selection) {
        finite("isometric stiffness", s.stiffness);
    }
    // A cycle: crank angle rising through a revolution, tendon length rising and falling.
    // (At least one revolution where the step is plausible, so that every
    // crank angle is passed.)
    let m = usize::from(input.byte() % 40) + 2;
    let step =
        input.between(core::f64::consts::TAU / m as f64, 1.2 * core::f64::consts::TAU / m as f64 + 0.1);
    let offset = input.between(0.0, 6.3);
    let crank: Vec<f64> = (0..m).map(|i| offset + step * i as f64).collect();
    let tendon = input.series_in(m, 0.18, 0.22);
    let (slack, from) = (input.between(0.19, 0.21), input.between(0.0, 6.3));
    if let Ok(angle) = force_onset_angle(&crank, &tendon, slack, from) {
        assert!((0.0..core::f64::consts::TAU).contains(&angle), "onset angle {angle}");
    }
    if let Ok(lengths) = tendon_length_at_crank_angle(&crank, &tendon, input.between(0.0, 6.3)) {
        all_finite("tendon length at crank angle", &lengths);
    }
    if let Ok(l) = slack_length_from_cycling(&crank, &tendon, input.between(0.0, 6.3)) {
        finite("slack length from cycling", l);
    }
    let Ok(at) = PiecewiseLinearTendon::with_thesis_toe(input.between(0.19, 0.2), input.between(1e5, 3e5))
    else {
        return;
    };
    let grid = |input: &mut Input| {
        let k = usize::from(input.byte() % 5);
        input.series_in(k, -0.3, 0.3)
    };
    let (slack_changes, stiffness_changes) = (grid(&mut input), grid(&mut input));
    if let Ok(s) = sensitivity(&at, &crank, &tendon, &slack_changes, &stiffness_changes, from) {
        reached("achilles_analysis");
        all_finite("sensitivity peak force change", &s.peak_force_change);
        all_finite("sensitivity onset shift", &s.onset_shift);
        finite("sensitivity baseline peak", s.baseline_peak_force);
        assert_eq!(s.peak_force_change.len(), slack_changes.len() * stiffness_changes.len());
    }
    if let Ok(df) = linear_onset_shift_force_change(input.f64(), input.f64()) {
        finite("linear onset shift force change", df);
    }
    if let Ok(df) = slack_change_force_change(&at, input.between(0.18, 0.22), input.between(-0.01, 0.01)) {
        finite("slack change force change", df);
    }
}

/// The 3D tendon geometry (2.2.2): the calcaneus insertion, the probe's pose,
/// an image point in the lab frame, the tendon length.
pub fn achilles_geometry(data: &[u8]) {
    use musculotendon::achilles::{calcaneus_insertion, image_point_to_lab, probe_pose, tendon_length};
    use nalgebra::{Isometry3, Point2, Point3, Vector3};
    let mut input = Input::new(data);
    let point = |input: &mut Input| {
        Point3::new(input.between(-1.0, 1.0), input.between(-1.0, 1.0), input.between(0.0, 1.0))
    };
    let (marker, a, b, c) = (point(&mut input), point(&mut input), point(&mut input), point(&mut input));
    let outward = Vector3::new(input.between(-1.0, 1.0), input.between(-1.0, 1.0), input.between(-1.0, 1.0));
    let check = |what: &str, p: &Point3<f64>| {
        assert!(p.coords.iter().all(|x| x.is_finite()), "{what} = {p:?} returned Ok");
    };
    if let Ok(insertion) =
        calcaneus_insertion(&marker, &outward, input.between(0.0, 0.05), input.between(0.0, 0.01))
    {
        check("calcaneus insertion", &insertion);
        if let Ok(pose) = probe_pose(&a, &b, &c) {
            reached("achilles_geometry");
            let rotation = pose.rotation.to_rotation_matrix();
            let orthonormal = (rotation.matrix() * rotation.matrix().transpose()
                - nalgebra::Matrix3::identity())
            .abs()
            .max();
            assert!(orthonormal < 1e-9, "probe pose not a rotation: {pose:?}");
            let calibration = Isometry3::translation(input.between(-0.1, 0.1), input.between(-0.1, 0.1), 0.0);
            let image = Point2::new(input.between(-0.05, 0.05), input.between(-0.05, 0.05));
            if let Ok(junction) = image_point_to_lab(&image, &calibration, &pose) {
                check("junction", &junction);
                if let Ok(l) = tendon_length(&insertion, &junction) {
                    assert!(l.is_finite() && l >= 0.0, "tendon length {l}");
                }
            }
        }
    }
}

/// The geometry tools: the shape change (Eq. 4-8/4-9), the constant-thickness
/// pennation, the initial state, the 2D model's trial, the gearing, the
/// (C_apo, n) sweep.
pub fn geometry_tools(data: &[u8]) {
    use musculotendon::geometry::{
        ConstantArea, GeometryTrial, InitialState, MeasuredTrial, SolverSettings,
        constant_thickness_pennation, gearing_at_max_belly_shortening, shape_change, solve_trial, sweep,
    };
    let mut input = Input::new(data);
    if let Ok(s) = shape_change(input.between(-1.0, 1.0), input.between(-0.5, 0.5)) {
        finite("width change", s.width_change);
    }
    if let Ok(beta) = constant_thickness_pennation(input.between(0.0, 0.03), input.between(0.02, 0.08)) {
        assert!((0.0..=core::f64::consts::FRAC_PI_2).contains(&beta), "constant-thickness β = {beta}");
    }
    let (l, b, belly) = (input.between(0.02, 0.08), input.between(0.1, 0.6), input.between(0.15, 0.3));
    if let Ok(state) = InitialState::new(l, b, belly) {
        for (what, v) in [("aponeurosis", state.aponeurosis_length()), ("thickness", state.thickness())] {
            assert!(v.is_finite() && v > 0.0, "initial {what} = {v}");
        }
        if let Ok(loaded) = state.with_fascicle_force(input.between(0.0, 1.5)) {
            finite("initial fascicle force", loaded.normalized_fascicle_force());
        }
    }
    let n = usize::from(input.byte() % 10) + 3;
    let belly = input.series_in(n, 0.15, 0.3);
    let activation = input.series_in(n, 0.0, 1.0);
    let trial = GeometryTrial {
        belly_length: &belly,
        activation: &activation,
        sample_interval: input.between(1e-3, 0.02),
        boundary: if input.byte() < 128 { Boundary::Open } else { Boundary::Periodic },
        start: 0,
        initial_fascicle_length: input.between(0.02, 0.08),
        initial_pennation: input.between(0.1, 0.6),
        initial_load: if input.byte() < 128 { InitialLoad::FascicleForce } else { InitialLoad::Unloaded },
    };
    let muscle =
        OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1000.0, 0.05).unwrap());
    if let Ok(model) = ConstantArea::new(input.between(0.0, 0.2))
        && let Ok(out) = solve_trial(&model, &muscle, &trial, &SolverSettings::default())
    {
        all_finite("2D fascicle length", &out.fascicle_length);
        if let Ok(g) = out.gearing_at_max_belly_shortening() {
            finite("gearing", g.value);
        }
    }
    let (vb, vf) = (input.series(8), input.series(8));
    if let Ok(g) = gearing_at_max_belly_shortening(&vb, &vf) {
        finite("gearing of velocities", g.value);
    }
    let measured_length = input.series_in(n, 0.02, 0.08);
    let measured_pennation = input.series_in(n, 0.1, 0.6);
    let measured = [MeasuredTrial {
        muscle: &muscle,
        trial,
        fascicle_length: &measured_length,
        pennation: &measured_pennation,
    }];
    let axis = |input: &mut Input, lo: f64, hi: f64| {
        let k = usize::from(input.byte() % 3);
        input.series_in(k, lo, hi)
    };
    let (compliances, shapes) = (axis(&mut input, 0.0, 0.2), axis(&mut input, -1.0, 1.0));
    if let Ok(s) = sweep(&compliances, &shapes, &measured, &SolverSettings::default()) {
        reached("geometry_tools");
        assert_eq!(s.points.len(), compliances.len() * shapes.len());
        for p in &s.points {
            finite("sweep fascicle RMSE", p.mean.fascicle_length_rmse);
            finite("sweep pennation RMSE", p.mean.pennation_rmse);
        }
    }
}

/// The units' state-space forms and equilibria, and the thesis's unit presets
/// (one- and two-element MG with its Achilles tendon) over a short trial.
pub fn unit_forms(data: &[u8]) {
    use musculotendon::geometry::{ConstantVolume, InitialState};
    use musculotendon::musculotendon::{
        EquilibriumVelocity, ExplicitState, FiberLengthState, FixedStep, FixedWidth, MusculotendonTrial,
        MusculotendonUnit, Start, ThesisPennation, UnitInputs,
    };
    use musculotendon::roots::SolverSettings;
    use musculotendon::thesis::TABLE_3_1;
    let mut input = Input::new(data);
    let Some(case) = UnitCase::decode(&mut input, 8) else { return };
    let unit = &case.unit;
    let inputs = UnitInputs {
        excitation: input.between(0.0, 1.0),
        mtu_length: case.mtu.first().copied().unwrap_or(0.3),
        mtu_velocity: input.between(-1.0, 1.0),
    };
    let activation = input.between(0.0, 1.0);
    let explicit = ExplicitState { activation, normalized_tendon_force: input.between(0.0, 1.5) };
    if let Ok((d, s)) = unit.explicit_derivative(&explicit, &inputs) {
        finite("explicit da/dt", d.activation);
        finite("explicit df/dt", d.normalized_tendon_force);
        finite("explicit fibre velocity", s.fiber_velocity);
    }
    let fiber = FiberLengthState { activation, fiber_length: input.between(0.01, 0.3) };
    if let Ok((d, s)) = unit.fiber_length_derivative(&fiber, &inputs) {
        finite("fibre-length dl/dt", d.fiber_length);
        finite("fibre-length tendon force", s.tendon_force);
    }
    let velocity = if input.byte() < 128 {
        EquilibriumVelocity::Fiber(input.between(-0.5, 0.5))
    } else {
        EquilibriumVelocity::Musculotendon(input.between(-0.5, 0.5))
    };
    if let Ok(s) = unit.equilibrium(inputs.mtu_length, activation, velocity, &SolverSettings::default()) {
        finite("equilibrium tendon force", s.tendon_force);
        finite("equilibrium fibre length", s.fiber_length);
    }
    // The thesis presets, with a fixed-width or the 3D pennation model.
    let subject = &TABLE_3_1[usize::from(input.byte()) % TABLE_3_1.len()];
    let slack = input.between(0.03, 0.07);
    let beta = input.between(0.2, 0.5);
    let n = case.mtu.len();
    let mtu = input.series_in(n, 0.195 + 0.5 * slack, 0.205 + 1.2 * slack);
    let trial = MusculotendonTrial {
        mtu_length: &mtu,
        excitation: &case.excitation,
        sample_interval: case.dt,
        start: Start::Equilibrium { activation: case.a0 },
    };
    let check = |what: &str, out: &musculotendon::musculotendon::MusculotendonOutput<f64>| {
        all_finite(what, &out.tendon_force);
        all_finite(what, &out.fiber_length);
    };
    if let Ok(width) = FixedWidth::at_optimal(slack, beta)
        && let Ok(one) = MusculotendonUnit::thesis_medial_gastrocnemius(subject, slack, width)
        && let Ok(out) = one.simulate(&trial, &FixedStep::default())
    {
        check("thesis one-element unit", &out);
    }
    let (compliance, shape) = (input.between(0.0, 0.2), input.between(-1.0, 1.0));
    if let (Ok(model), Ok(reference)) =
        (ConstantVolume::new(compliance, shape), InitialState::new(slack, beta, 0.5 * slack + 0.02))
    {
        let pennation = ThesisPennation::constant_volume(&model, &reference);
        let excitation: Vec<[f64; 2]> = case.excitation.iter().map(|&u| [u, u * input.unit()]).collect();
        let trial = MusculotendonTrial {
            mtu_length: &mtu,
            excitation: &excitation,
            sample_interval: case.dt,
            start: Start::Equilibrium { activation: [case.a0, case.a0] },
        };
        if let Ok(two) = MusculotendonUnit::thesis_two_element_medial_gastrocnemius(subject, slack, pennation)
            && let Ok(out) = two.simulate(&trial, &FixedStep::default())
        {
            reached("unit_forms");
            all_finite("thesis two-element tendon force", &out.tendon_force);
            all_finite("thesis two-element fibre length", &out.fiber_length);
        }
    }
}

/// The models in f32, where overflow comes at 3.4e38: the geometry solver,
/// the De Groote unit, the Achilles line fit, the cycle tools.
pub fn f32_models(data: &[u8]) {
    use musculotendon::geometry::{ConstantVolume, GeometryTrial, SolverSettings, solve_trial};
    use musculotendon::musculotendon::{
        DeGrooteParameters, FixedStep, MusculotendonTrial, MusculotendonUnit, Start,
    };
    let mut input = Input::new(data);
    let to32 = |v: Vec<f64>| v.into_iter().map(|x| x as f32).collect::<Vec<f32>>();
    let n = usize::from(input.byte() % 10) + 3;
    let belly = to32(input.series_in(n, 0.15, 0.3));
    let activation = to32(input.series_in(n, 0.0, 1.0));
    let trial = GeometryTrial {
        belly_length: &belly,
        activation: &activation,
        sample_interval: input.between(1e-3, 0.02) as f32,
        boundary: Boundary::Open,
        start: 0,
        initial_fascicle_length: input.between(0.02, 0.08) as f32,
        initial_pennation: input.between(0.1, 0.6) as f32,
        initial_load: InitialLoad::FascicleForce,
    };
    let muscle =
        OneElementMuscle::thesis(MuscleParameters::<f32>::from_fascicle_slack_length(1000.0, 0.05).unwrap());
    if let Ok(model) = ConstantVolume::new(input.between(0.0, 0.2) as f32, input.between(-1.0, 1.0) as f32)
        && let Ok(out) = solve_trial(&model, &muscle, &trial, &SolverSettings::default())
    {
        reached("f32_models");
        assert!(
            out.fascicle_length.iter().chain(&out.pennation).all(|v| v.is_finite()),
            "f32 geometry {out:?}"
        );
    }
    let (f_max, optimal, slack) = (
        input.between(10.0, 5000.0) as f32,
        input.between(0.02, 0.2) as f32,
        input.between(0.05, 0.4) as f32,
    );
    let parameters = DeGrooteParameters {
        pennation_angle_at_optimal: input.between(0.0, 0.5) as f32,
        ..DeGrooteParameters::new(f_max, optimal, slack)
    };
    let (l, s) = (f64::from(optimal.abs().min(1.0)), f64::from(slack.abs().min(1.0)));
    let m = usize::from(input.byte() % 8) + 1;
    let mtu = to32(input.series_in(m, s + 0.4 * l, 1.05 * s + 1.6 * l));
    let excitation = to32(input.series_in(m, 0.0, 1.0));
    let unit_trial = MusculotendonTrial {
        mtu_length: &mtu,
        excitation: &excitation,
        sample_interval: input.between(1e-4, 0.01) as f32,
        start: Start::Equilibrium { activation: input.between(0.0, 1.0) as f32 },
    };
    if let Ok(unit) = MusculotendonUnit::de_groote(&parameters)
        && let Ok(out) = unit.simulate(&unit_trial, &FixedStep::default())
    {
        assert!(out.tendon_force.iter().chain(&out.fiber_length).all(|v| v.is_finite()), "f32 unit {out:?}");
    }
    let x = to32(input.series(16));
    let y = to32(input.series_of(x.len()));
    if let Ok(fit) = musculotendon::achilles::line_fit(&x, &y) {
        assert!(fit.slope.is_finite() && fit.intercept.is_finite(), "f32 line fit {fit:?}");
    }
    let angle = to32(input.series(32));
    let values = to32(input.series_of(angle.len()));
    if let Ok(cycles) = split_cycles(&angle) {
        assert!(cycles.len() <= angle.len(), "f32: {} cycles of {} samples", cycles.len(), angle.len());
    }
    if let Ok(series) = FourierSeries::fit(&angle, &values, usize::from(input.byte() % 4)) {
        // (Checked for no panic only: the series is finite where the sum of
        // its coefficients' magnitudes is.)
        let _ = series.evaluate(input.f32());
    }
}

/// OpenSim's Millard2012 and Thelen2003 components: constructors with
/// hostile parameters keep the curves' documented values; the curves are
/// finite at finite arguments; the fibres' forces and velocities, and the
/// presets over a short trial.
pub fn opensim_muscles(data: &[u8]) {
    use musculotendon::muscle::FascicleForce;
    use musculotendon::musculotendon::{
        FixedStep, Millard2012Parameters, MusculotendonUnit, Thelen2003Parameters,
    };
    use musculotendon::opensim::{
        MillardActiveForceLength, MillardActiveForceLengthParameters, MillardFiber, MillardFiberForceLength,
        MillardFiberForceLengthParameters, MillardForceVelocity, MillardForceVelocityParameters,
        MillardTendonCurve, MillardTendonParameters, ThelenFiber, ThelenForceVelocity,
        ThelenPassiveForceLength, ThelenTendon,
    };
    let mut input = Input::new(data);
    let x = input.f64();
    let close = |what: &str, got: f64, want: f64| {
        assert!((got - want).abs() <= 1e-9 * want.abs().max(1.0), "{what} = {got}, documented {want}");
    };
    let active = MillardActiveForceLengthParameters {
        min_norm_active_fiber_length: input.between(0.3, 0.6),
        transition_norm_fiber_length: input.between(0.65, 0.9),
        max_norm_active_fiber_length: input.between(1.5, 2.0),
        shallow_ascending_slope: input.between(0.0, 1.0),
        minimum_value: input.between(0.0, 0.2),
    };
    if let Ok(c) = MillardActiveForceLength::new(&active) {
        reached("opensim_muscles");
        close("Millard F̂_a(1)", c.force(1.0), 1.0);
        if x.is_finite() {
            let (v, d) = c.value_and_derivative(x);
            assert!(v.is_finite() && d.is_finite() && v >= 0.0, "Millard active({x:e}) = {v}, {d}");
        }
    }
    let passive = MillardFiberForceLengthParameters {
        strain_at_zero_force: input.between(-0.1, 0.2),
        strain_at_one_norm_force: input.between(0.3, 1.0),
        shape: None,
    };
    if let Ok(c) = MillardFiberForceLength::new(&passive) {
        close("Millard F̂_p(1 + e₁)", c.force(1.0 + passive.strain_at_one_norm_force), 1.0);
        if x.is_finite() && x.abs() < 1e300 {
            let v = c.force(x);
            assert!(v.is_finite() && v >= 0.0, "Millard passive({x:e}) = {v}");
        }
    }
    let velocity = MillardForceVelocityParameters {
        concentric_slope_near_vmax: input.between(0.05, 0.5),
        isometric_slope: input.between(2.0, 8.0),
        eccentric_slope_near_vmax: input.between(0.0, 0.3),
        max_eccentric_velocity_force_multiplier: input.between(1.2, 1.8),
        concentric_curviness: input.between(0.0, 1.0),
        eccentric_curviness: input.between(0.0, 1.0),
        max_contraction_velocity: input.between(5.0, 15.0),
        ..MillardForceVelocityParameters::default()
    };
    if let Ok(c) = MillardForceVelocity::new(&velocity) {
        close("Millard F̂_v(0)", c.multiplier(0.0), 1.0);
        if x.is_finite() && x.abs() < 1e300 {
            let v = c.multiplier(x);
            assert!(v.is_finite() && v >= 0.0, "Millard F̂_v({x:e}) = {v}");
        }
    }
    let tendon = MillardTendonParameters { strain_at_one_norm_force: input.between(0.01, 0.1), shape: None };
    if let Ok(c) = MillardTendonCurve::new(&tendon) {
        close("Millard f_T(1 + e)", c.normalized_force(1.0 + tendon.strain_at_one_norm_force), 1.0);
        if x.is_finite() && x.abs() < 1e300 {
            let v = c.normalized_force(x);
            assert!(v.is_finite() && v >= 0.0, "Millard tendon({x:e}) = {v}");
        }
    }
    let (strain, shape) = (input.between(0.3, 1.0), input.between(1.0, 8.0));
    if let Ok(c) = ThelenPassiveForceLength::new(strain, shape) {
        close("Thelen F̂_p(1 + ε₀)", c.force(1.0 + strain), 1.0);
        if (0.0..=10.0).contains(&x) {
            assert!(c.force(x).is_finite(), "Thelen passive({x:e})");
        }
    }
    let (slack, f_max, strain) =
        (input.between(0.05, 0.4), input.between(10.0, 5000.0), input.between(0.02, 0.1));
    if let Ok(t) = musculotendon::opensim::ThelenTendonCurve::new(strain)
        .and_then(|curve| ThelenTendon::new(curve, slack, f_max))
    {
        let (l, f) = (input.between(0.0, 0.5), input.between(0.0, 2.0) * t.max_isometric_force());
        if (0.0..=10.0).contains(&l) {
            assert!(t.force(l).is_finite() && t.stiffness(l).is_finite(), "Thelen tendon at {l:e}");
        }
        if f >= 0.0 && f.is_finite() {
            assert!(t.length_at_force(f).is_finite(), "Thelen tendon length at {f:e}");
        }
    }
    if let Ok(fv) = ThelenForceVelocity::new(
        input.between(0.1, 0.5),
        input.between(1.2, 1.8),
        input.between(0.9, 0.99),
        10.0,
    ) {
        let a = input.between(0.01, 1.0);
        if x.is_finite() && x.abs() < 1e300 && (0.01..=1.0).contains(&a) {
            let f = fv.multiplier(x, a);
            assert!(f.is_finite() && f >= 0.0, "Thelen f({x:e}, {a}) = {f}");
        }
    }
    // The fibres at hostile states: finite where the state is finite.
    let parameters = MuscleParameters::from_optimal_fiber_length(1000.0, 0.1).unwrap();
    let (l, v, a) = (input.between(0.3, 2.0), input.between(-12.0, 12.0), input.between(0.0, 1.0));
    let finite_state =
        [l, v, a].iter().all(|s| s.is_finite() && s.abs() < 1e300) && (0.0..=10.0).contains(&l);
    if let Ok(millard) = MillardFiber::opensim(parameters, input.between(0.0, 0.5)) {
        let thelen = ThelenFiber::opensim(parameters);
        if finite_state {
            for (name, f) in [
                ("Millard", millard.normalized_fascicle_force(l, v, a)),
                ("Thelen", thelen.normalized_fascicle_force(l, v, a)),
            ] {
                assert!(f.is_finite(), "{name} fibre force at ({l}, {v}, {a}) = {f}");
            }
            let force = input.between(0.0, 1.5);
            if force.is_finite() && force.abs() < 1e300 && (0.5..=1.6).contains(&l) {
                let velocity = thelen.velocity_carrying(l, force, a);
                assert!(!velocity.is_infinite(), "Thelen velocity carrying {force} at {l}: {velocity}");
                let _ = millard.velocity_carrying(l, force, a);
            }
        }
    }
    // The presets over a short trial.
    let n = usize::from(input.byte() % 6) + 1;
    let mtu = input.series_in(n, 0.25, 0.33);
    let excitation = input.series_in(n, 0.0, 1.0);
    let trial = musculotendon::musculotendon::MusculotendonTrial {
        mtu_length: &mtu,
        excitation: &excitation,
        sample_interval: input.between(1e-4, 0.01),
        start: musculotendon::musculotendon::Start::AtRest { activation: input.between(0.0, 1.0) },
    };
    let check = |what: &str, out: &musculotendon::musculotendon::MusculotendonOutput<f64>| {
        all_finite(what, &out.tendon_force);
        all_finite(what, &out.fiber_velocity);
    };
    // (Built once: a Millard curve tabulates its parameter when it is built.)
    static UNITS: std::sync::OnceLock<(
        musculotendon::musculotendon::Thelen2003Unit<f64>,
        musculotendon::musculotendon::Millard2012Unit<f64>,
    )> = std::sync::OnceLock::new();
    let (thelen_unit, millard_unit) = UNITS.get_or_init(|| {
        (
            MusculotendonUnit::thelen2003(&Thelen2003Parameters::new(1000.0, 0.1, 0.2)).unwrap(),
            MusculotendonUnit::millard2012(&Millard2012Parameters::new(1000.0, 0.1, 0.2)).unwrap(),
        )
    });
    if let Ok(out) = thelen_unit.simulate(&trial, &FixedStep::default()) {
        check("Thelen unit", &out);
    }
    if let Ok(out) = millard_unit.simulate(&trial, &FixedStep::default()) {
        check("Millard unit", &out);
    }
}

/// Signal conditioning: Butterworth designs from hostile orders, cut-offs and
/// rates; forward and forward-backward filtering, the notch, the envelope and
/// Savitzky–Golay filters of hostile series: `Ok` is finite, and a stable design's sections have
/// poles inside the unit circle.
pub fn signal(data: &[u8]) {
    use musculotendon::signal::{Band, Sos, linear_envelope};
    let mut input = Input::new(data);
    let order = match input.byte() {
        0..=239 => usize::from(input.byte() % 9),
        _ => input.count(),
    };
    let fs = input.between(50.0, 4000.0);
    let (a, b) = (input.between(0.0, 0.5) * fs, input.between(0.0, 0.5) * fs);
    let band = match input.byte() % 4 {
        0 => Band::LowPass(a),
        1 => Band::HighPass(a),
        2 => Band::BandPass(a.min(b), a.max(b)),
        _ => Band::BandStop(a.min(b), a.max(b)),
    };
    let n = usize::from(input.byte());
    let x = input.series_in(n, -1.0, 1.0);
    if let Ok(sos) = Sos::butterworth(order, band, fs) {
        reached("signal");
        for s in sos.sections() {
            let (a1, a2) = (s[4], s[5]);
            // Jury's conditions for a stable second-order denominator.
            assert!(
                a2.abs() < 1.0 + 1e-9 && a1.abs() < 1.0 + a2 + 1e-9,
                "unstable section {s:?} of {band:?}"
            );
            assert!(s.iter().all(|c| c.is_finite()), "section {s:?}");
        }
        if let Ok(y) = sos.filter(&x) {
            all_finite("sosfilt", &y);
        }
        if let Ok(y) = sos.filtfilt(&x) {
            all_finite("sosfiltfilt", &y);
        }
    }
    if let Ok(notch) = Sos::notch(a, input.between(1.0, 50.0), fs)
        && let Ok(y) = notch.filtfilt(&x)
    {
        all_finite("notch", &y);
    }
    if let Ok(y) = linear_envelope(&x, fs, a, order) {
        all_finite("linear envelope", &y);
    }
    if let Ok(r) = musculotendon::signal::residual_analysis(&x, fs, 8 + usize::from(input.byte() % 24), a) {
        finite("residual analysis cut-off", r.cutoff);
        finite("residual analysis noise", r.noise_rms);
    }
    if let Ok(v) = musculotendon::signal::filtered_derivative(&x, fs, a, order) {
        all_finite("filtered derivative", &v);
    }
    let settings = musculotendon::emg::EnvelopeSettings { band: (a.min(b), a.max(b)), ..Default::default() };
    if let Ok(e) = musculotendon::emg::emg_envelope(&x, fs, &settings) {
        all_finite("EMG envelope", &e);
        assert!(e.iter().all(|&v| v >= 0.0), "negative envelope");
    }
    let window = usize::from(input.byte() % 32) * 2 + 1;
    let (polynomial, derivative) = (usize::from(input.byte() % 6), usize::from(input.byte() % 3));
    if let Ok(sg) =
        musculotendon::signal::SavitzkyGolay::new(window, polynomial, derivative, input.between(1e-4, 0.01))
        && let Ok(y) = sg.apply(&x)
    {
        all_finite("Savitzky-Golay", &y);
    }
}

/// The labelled lab trial: time columns, channels, trimming, resampling.
pub fn lab(data: &[u8]) {
    use musculotendon::lab::{Interpolation, LabTrial};
    let mut input = Input::new(data);
    let n = usize::from(input.byte() % 64);
    let dt = input.between(1e-4, 0.05);
    let time: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    let mut time = time;
    if n > 0 && input.byte() > 200 {
        let at = usize::from(input.byte()) % n;
        time[at] = input.f64();
    }
    let Ok(mut trial) = LabTrial::from_time(&time, input.between(1e-6, 0.1)) else { return };
    reached("lab");
    let values = input.series_of(n);
    let _ = trial.add_channel("x", "m", values);
    let _ = trial.channel("y");
    if let Ok(t) = trial.trim(input.f64(), input.f64()) {
        assert!(t.len() <= trial.len());
    }
    // (Rates giving up to 2^28 samples are valid but take seconds: only those
    // giving few samples, or too many to be accepted, are tried.)
    let rate = input.between(1.0, 5000.0);
    let samples = rate * trial.len() as f64 * trial.sample_interval();
    let slow = (1e4..1e300).contains(&samples);
    if slow {
        return;
    }
    for interpolation in [Interpolation::Linear, Interpolation::Cubic] {
        if let Ok(r) = trial.resample(rate, interpolation)
            && let Ok(x) = r.channel("x")
        {
            all_finite("resampled channel", x);
        }
    }
}

/// The committed lab files the `lab_files` family mutates: one of each
/// format the readers take (tests/data/io/, written by OpenSim and ezc3d).
pub const LAB_FILES: [(&str, &[u8]); 9] = [
    ("motion.mot", include_bytes!("../data/io/motion.mot")),
    ("leg_MuscleAnalysis_Length.sto", include_bytes!("../data/io/leg_MuscleAnalysis_Length.sto")),
    ("markers.trc", include_bytes!("../data/io/markers.trc")),
    ("float.c3d", include_bytes!("../data/io/float.c3d")),
    ("integer_intel.c3d", include_bytes!("../data/io/integer_intel.c3d")),
    ("integer_dec.c3d", include_bytes!("../data/io/integer_dec.c3d")),
    ("float_mips.c3d", include_bytes!("../data/io/float_mips.c3d")),
    ("leg.osim", include_bytes!("../data/io/leg.osim")),
    ("opensim_read_back.csv", include_bytes!("../data/io/opensim_read_back.csv")),
];

/// `original` with up to eight mutations read from `input`: a byte changed
/// (to anything, or to a delimiter, digit, sign or line break), a range
/// deleted or duplicated, bytes inserted, or the file truncated.
pub fn mutate(original: &[u8], input: &mut Input<'_>) -> Vec<u8> {
    const CHARS: &[u8] = b"\t\n\r =-+.e0123456789nN#<>/\"\0\xff";
    let mut bytes = original.to_vec();
    for _ in 0..input.byte() % 8 + 1 {
        let kind = input.byte();
        let at = (usize::from(input.byte()) << 8 | usize::from(input.byte())) * (bytes.len() + 1) / 65536;
        let value = input.byte();
        let span = usize::from(input.byte() % 64) + 1;
        let end = (at + span).min(bytes.len());
        match kind % 7 {
            0 if at < bytes.len() => bytes[at] = value,
            1 if at < bytes.len() => bytes[at] = CHARS[usize::from(value) % CHARS.len()],
            2 => drop(bytes.drain(at..end)),
            3 => {
                let copy = bytes[at..end].to_vec();
                bytes.splice(at..at, copy);
            }
            4 => bytes
                .splice(at..at, core::iter::repeat_n(CHARS[usize::from(value) % CHARS.len()], span))
                .for_each(drop),
            5 => bytes.truncate(at),
            // A 16-bit word set to an extreme (C3D counts, offsets and rates).
            _ if at + 1 < bytes.len() => {
                let word = [0x7fff_u16, 0x8000, 0xffff, 0, 1][usize::from(value) % 5].to_le_bytes();
                bytes[at..at + 2].copy_from_slice(&word);
            }
            _ => {}
        }
    }
    bytes
}

/// Parses `bytes` as the format of `name` and checks what an `Ok` promises:
/// columns as long as the times, markers of as many frames as each other,
/// muscles whose parameters build units or report why not.
pub fn parse_lab_file(name: &str, bytes: &[u8]) {
    use musculotendon::io::{self, Angles, CsvOptions, Gaps, Table};
    let table_ok = |t: &Table| {
        assert_eq!(t.columns().len(), t.labels().len());
        assert_eq!(t.units().len(), t.labels().len());
        assert!(t.columns().iter().all(|c| c.len() == t.time().len()));
        if let Ok(trial) = t.to_trial(1e-3) {
            assert_eq!(trial.len(), t.len());
        }
    };
    let markers_ok = |m: &io::Markers| {
        assert_eq!(m.positions.len(), m.labels.len());
        assert!(m.positions.iter().all(|p| p.len() == m.frames()));
        assert!(m.positions.iter().flatten().flatten().all(|v| v.is_finite() || v.is_nan()));
        if let Ok(t) = m.to_trial(Gaps::Linear { max_frames: 3 }) {
            assert_eq!(t.len(), m.frames());
        }
    };
    let text = || String::from_utf8_lossy(bytes).into_owned();
    match name.rsplit('.').next() {
        Some("mot" | "sto") => {
            if let Ok(s) = io::sto::parse_sto(name, &text(), Angles::Columns(&["knee_angle"])) {
                reached("lab_files");
                table_ok(&s.table);
            }
            if let Ok(s) = io::sto::parse_sto(name, &text(), Angles::None) {
                table_ok(&s.table);
                text_round_trips(&s.table);
            }
        }
        Some("trc") => {
            if let Ok(m) = io::trc::parse_trc(name, &text()) {
                reached("lab_files");
                markers_ok(&m);
            }
        }
        Some("c3d") => {
            if let Ok(c) = io::c3d::parse_c3d(name, bytes) {
                reached("lab_files");
                markers_ok(&c.markers);
                if let Some(a) = &c.analog {
                    assert!(
                        a.channels()
                            .iter()
                            .all(|ch| ch.values.len() == a.len() && ch.values.iter().all(|v| v.is_finite()))
                    );
                }
                // What the crate writes of what it read, it reads back (or refuses).
                c3d_round_trips(&c.markers, c.analog.as_ref());
            }
        }
        Some("osim") => {
            if let Ok(model) = io::osim::parse_osim(name, &text()) {
                reached("lab_files");
                use musculotendon::musculotendon::MusculotendonUnit;
                for m in &model.muscles {
                    if let Ok(p) = m.de_groote() {
                        let _ = MusculotendonUnit::de_groote(p);
                    }
                    if let Ok(p) = m.millard() {
                        let _ = MusculotendonUnit::millard2012(p);
                    }
                    if let Ok(p) = m.thelen() {
                        let _ = MusculotendonUnit::thelen2003(p);
                    }
                    let _ = m.supported();
                }
            }
        }
        _ => {
            let options = CsvOptions::default();
            if let Ok(t) = io::csv::parse_csv(name, bytes, &options) {
                reached("lab_files");
                table_ok(&t);
                // What the crate writes of what it read, it reads back the same (or refuses).
                text_round_trips(&t);
            }
        }
    }
}

/// The lab-file readers on mutated copies of the committed files (`LAB_FILES`).
pub fn lab_files(data: &[u8]) {
    let mut input = Input::new(data);
    let (name, original) = LAB_FILES[usize::from(input.byte()) % LAB_FILES.len()];
    let bytes = mutate(original, &mut input);
    parse_lab_file(name, &bytes);
}

/// EMG-driven activation: the delay, Lloyd & Besier's filter, both shapes.
pub fn emg_driven(data: &[u8]) {
    use musculotendon::emg_driven::{ActivationShape, EmgToActivation, RecursiveFilter, delayed};
    let mut input = Input::new(data);
    let n = usize::from(input.byte() % 64);
    let excitation = if input.byte() > 60 { input.series_in(n, 0.0, 1.0) } else { input.series_of(n) };
    let dt = if input.byte() > 40 { input.between(1e-4, 0.02) } else { input.f64() };
    let delay = if input.byte() > 40 { input.between(0.0, 0.1) } else { input.f64() };
    if let Ok(d) = delayed(&excitation, delay, dt) {
        assert_eq!(d.len(), excitation.len());
        all_finite("delayed", &d);
    }
    let (c1, c2) = if input.byte() > 40 {
        (input.between(-0.99, 0.99), input.between(-0.99, 0.99))
    } else {
        (input.f64(), input.f64())
    };
    let Ok(filter) = RecursiveFilter::new(c1, c2) else { return };
    let factor = input.f64();
    let shapes = [
        ActivationShape::exponential(factor),
        ActivationShape::piecewise(factor),
        ActivationShape::exponential(-1.5),
        ActivationShape::piecewise(0.1),
    ];
    for shape in shapes.into_iter().flatten() {
        for u in [0.0, 1.0, input.unit()] {
            let a = shape.apply(u);
            assert!((-1e-12..=1.0 + 1e-12).contains(&a), "shape {shape:?} at {u}: {a}");
        }
        let model = EmgToActivation { delay, filter, shape };
        if let Ok(a) = model.activation(&excitation, dt) {
            reached("emg_driven");
            assert!(a.iter().all(|v| (-1e-12..=1.0 + 1e-12).contains(v)), "activation {a:?}");
        }
    }
}

/// The calibration core on hostile bounds, starts, priors, settings and data.
pub fn calibration(data: &[u8]) {
    use musculotendon::calibration::{FitSettings, Parameter, Prior, least_squares};
    let mut input = Input::new(data);
    let n = usize::from(input.byte() % 4);
    let mut parameters = Vec::new();
    for k in 0..n {
        let (lo, hi) = if input.byte() > 40 {
            (input.between(-10.0, 0.0), input.between(0.5, 10.0))
        } else {
            (input.f64(), input.f64())
        };
        let start = if input.byte() > 40 { lo + (hi - lo) * input.unit() } else { input.f64() };
        match Parameter::new(&format!("p{k}"), start, lo, hi) {
            Ok(p) => parameters.push(p),
            Err(_) => return,
        }
    }
    let m = usize::from(input.byte() % 32);
    let x = input.series_in(m, -2.0, 2.0);
    let y = if input.byte() > 60 { input.series_in(m, -5.0, 5.0) } else { input.series_of(m) };
    let priors: Vec<Prior> = (0..usize::from(input.byte() % 2))
        .map(|_| Prior { index: usize::from(input.byte() % 4), value: input.f64(), sigma: input.f64() })
        .collect();
    let settings = if input.byte() > 40 {
        FitSettings { max_evaluations: 200, ..FitSettings::default() }
    } else {
        FitSettings {
            tolerance: input.f64(),
            max_evaluations: usize::from(input.byte()),
            difference_step: input.f64(),
            identifiability_limit: input.f64(),
        }
    };
    // y ≈ p₀ + p₁ x + p₂ sin(p₃ x), as many terms as parameters.
    let model = |p: &[f64], r: &mut [f64]| {
        for ((r, &x), &y) in r.iter_mut().zip(&x).zip(&y) {
            let terms = [1.0, x, (p.get(3).copied().unwrap_or(1.0) * x).sin(), 0.0];
            *r = p.iter().zip(terms).map(|(p, t)| p * t).sum::<f64>() - y;
        }
        Ok(())
    };
    if let Ok(fit) = least_squares(&parameters, &priors, m, &settings, model) {
        reached("calibration");
        for (v, p) in fit.values.iter().zip(&parameters) {
            assert!(*v >= p.lower && *v <= p.upper, "{v} outside [{}, {}]", p.lower, p.upper);
        }
        assert!(fit.rms.is_finite(), "rms {}", fit.rms);
        assert!(fit.standard_errors.iter().all(|s| s.is_nan() || *s >= 0.0));
    }
}

// ---------------------------------------------------------------------------
// Files from other labs: any C3D header, and every writer's round trip.
// ---------------------------------------------------------------------------

/// A C3D parameter value as a header attack writes it: a 16-bit integer, a
/// 32-bit float (a `USED` of 1.3e8 fits only there), or no parameter.
#[derive(Debug, Clone, Copy)]
pub enum Word {
    Int(i16),
    Float(f32),
    Absent,
}

/// A C3D file with any header: what the header-attack tests and the
/// `c3d_headers` family build (an Intel float file, one parameter block per
/// 512 bytes of parameters, then `data`).
#[derive(Debug, Clone)]
pub struct C3dHeader {
    /// `POINT:USED`.
    pub points: Word,
    /// `POINT:FRAMES`.
    pub frames: Word,
    /// `ANALOG:USED`.
    pub analog: Word,
    /// `POINT:RATE` and `ANALOG:RATE`, Hz.
    pub rate: f32,
    pub analog_rate: f32,
    /// `POINT:SCALE` (negative: float data).
    pub scale: f32,
    /// The POINT group's id (its id byte is −id: 128 writes 0x80).
    pub point_group: u8,
    /// `POINT:LABELS` and `ANALOG:LABELS` (each at most 255 bytes wide, 65 025 of them).
    pub labels: Vec<String>,
    pub analog_labels: Vec<String>,
    /// Header words 2 (points), 3 (analog samples per frame), 4 and 5 (first and last frame).
    pub words: [u16; 4],
    /// The data section.
    pub data: Vec<u8>,
}

impl Default for C3dHeader {
    fn default() -> Self {
        Self {
            points: Word::Int(1),
            frames: Word::Int(2),
            analog: Word::Int(0),
            rate: 100.0,
            analog_rate: 1000.0,
            scale: -0.1,
            point_group: 1,
            labels: vec!["HEEL".into()],
            analog_labels: Vec::new(),
            words: [1, 0, 1, 2],
            data: vec![0; 2 * 16],
        }
    }
}

impl C3dHeader {
    /// The file's bytes.
    pub fn bytes(&self) -> Vec<u8> {
        let mut params = Vec::new();
        let group = |out: &mut Vec<u8>, id: u8, name: &str| {
            out.extend([name.len() as u8, id.wrapping_neg()]);
            out.extend(name.as_bytes());
            out.extend(3i16.to_le_bytes());
            out.push(0);
        };
        let parameter = |out: &mut Vec<u8>, id: u8, name: &str, kind: i8, dims: &[u8], data: &[u8]| {
            out.extend([name.len() as u8, id]);
            out.extend(name.as_bytes());
            // (An entry past a 16-bit offset can only be the last: offset 0 ends the section.)
            let offset = i16::try_from(5 + dims.len() + data.len()).unwrap_or(0);
            out.extend(offset.to_le_bytes());
            out.extend([kind as u8, dims.len() as u8]);
            out.extend(dims);
            out.extend(data);
            out.push(0);
        };
        let word = |out: &mut Vec<u8>, id: u8, name: &str, w: Word| match w {
            Word::Int(v) => parameter(out, id, name, 2, &[], &v.to_le_bytes()),
            Word::Float(v) => parameter(out, id, name, 4, &[], &v.to_le_bytes()),
            Word::Absent => {}
        };
        // More than 255 texts take a third dimension (255 × pages), as many as 65 025.
        let strings = |out: &mut Vec<u8>, id: u8, name: &str, values: &[String]| {
            let width = values.iter().map(String::len).max().unwrap_or(0).clamp(1, 255);
            let (rows, pages) = if values.len() <= 255 {
                (values.len(), 1)
            } else {
                (255, values.len().div_ceil(255).min(255))
            };
            let data: Vec<u8> = values
                .iter()
                .take(rows * pages)
                .flat_map(|v| {
                    let mut b = v.as_bytes()[..v.len().min(width)].to_vec();
                    b.resize(width, b' ');
                    b
                })
                .chain(core::iter::repeat(b' '))
                .take(width * rows * pages)
                .collect();
            let dims: &[u8] =
                if pages == 1 { &[width as u8, rows as u8] } else { &[width as u8, rows as u8, pages as u8] };
            parameter(out, id, name, -1, dims, &data);
        };
        let p = self.point_group;
        let a = if p == 2 { 3 } else { 2 };
        group(&mut params, p, "POINT");
        word(&mut params, p, "USED", self.points);
        parameter(&mut params, p, "SCALE", 4, &[], &self.scale.to_le_bytes());
        parameter(&mut params, p, "RATE", 4, &[], &self.rate.to_le_bytes());
        word(&mut params, p, "FRAMES", self.frames);
        strings(&mut params, p, "LABELS", &self.labels);
        group(&mut params, a, "ANALOG");
        word(&mut params, a, "USED", self.analog);
        parameter(&mut params, a, "RATE", 4, &[], &self.analog_rate.to_le_bytes());
        strings(&mut params, a, "LABELS", &self.analog_labels);
        let blocks = (4 + params.len()).div_ceil(512).min(255);
        let mut out = vec![0u8; 512];
        out[0] = 2;
        out[1] = 0x50;
        for (k, w) in self.words.iter().enumerate() {
            out[2 + 2 * k..4 + 2 * k].copy_from_slice(&w.to_le_bytes());
        }
        out[12..16].copy_from_slice(&self.scale.to_le_bytes());
        out[16..18].copy_from_slice(&((2 + blocks) as u16).to_le_bytes());
        out[20..24].copy_from_slice(&self.rate.to_le_bytes());
        out.extend([1, 0x50, blocks as u8, 84]);
        out.extend(&params);
        out.resize(512 * (1 + blocks), 0);
        out.extend(&self.data);
        out
    }
}

/// The C3D reader on headers that lie: counts as integers or floats at the
/// extremes (0, 65535, 1.3e8, 2^62, 1e30, negative), group ids up to 0x80,
/// labels all alike, rates at the float's limits, data shorter or longer
/// than the header says. An `Ok` keeps its shape, and no count read from the
/// header allocates beyond what the file holds (checked in `tests/hostile.rs`).
pub fn c3d_headers(data: &[u8]) {
    let mut input = Input::new(data);
    // (Mostly plausible counts, so that the reader gets past them; a lie one time in eight.)
    let word = |input: &mut Input<'_>| match input.byte() % 16 {
        0 => Word::Absent,
        1 => Word::Int(input.byte() as i8 as i16),
        2 => Word::Int(i16::from_le_bytes([input.byte(), input.byte()])),
        3 => Word::Float(
            [1.3e8, 2e7, 1e30, 4.611_686e18, 1e5, 65535.0, 65536.0, -1.0][usize::from(input.byte() % 8)],
        ),
        4 => Word::Float(input.f32()),
        _ => Word::Int(i16::from(input.byte() % 8)),
    };
    let mut h = C3dHeader {
        points: word(&mut input),
        frames: word(&mut input),
        analog: word(&mut input),
        ..C3dHeader::default()
    };
    if input.byte() > 200 {
        h.rate = input.f32();
        h.analog_rate = input.f32();
    }
    if input.byte() > 200 {
        h.scale = input.f32();
    }
    h.point_group = [1, 2, 127, 128, 0, 255][usize::from(input.byte() % 6)];
    let labels = usize::from(input.byte());
    let alike = input.byte() > 128;
    let label = |i: usize| if alike { "A".to_owned() } else { format!("M{i}") };
    h.labels = (0..labels).map(label).collect();
    h.analog_labels = (0..usize::from(input.byte())).map(label).collect();
    for w in &mut h.words {
        if input.byte() > 192 {
            *w = [0, 1, 0x7fff, 0x8000, 0xffff][usize::from(input.byte() % 5)];
        }
    }
    let data_len = usize::from(input.byte()) * 64;
    h.data = if input.byte() > 100 {
        // Plausible samples (1.0: present markers, finite analog values), so a header that fits is read.
        (0..data_len / 4).flat_map(|_| 1.0f32.to_le_bytes()).collect()
    } else {
        (0..data_len).map(|_| input.byte()).collect()
    };
    let bytes = h.bytes();
    if let Ok(c) = musculotendon::io::c3d::parse_c3d("header.c3d", &bytes) {
        reached("c3d_headers");
        let m = &c.markers;
        assert_eq!(m.positions.len(), m.labels.len());
        assert!(m.positions.iter().all(|p| p.len() == m.frames()));
        assert!(m.positions.iter().flatten().flatten().all(|v| v.is_finite() || v.is_nan()));
        if let Some(a) = &c.analog {
            assert!(
                a.channels()
                    .iter()
                    .all(|ch| ch.values.len() == a.len() && ch.values.iter().all(|v| v.is_finite()))
            );
        }
        // (The marker trial and the round trip of a few hundred markers at most: a header
        // claiming 65 535 is refused by the writer, and its trial would take milliseconds.)
        if m.labels.len() <= 300 {
            parse_lab_file("header.c3d", &bytes);
        }
    }
}

/// Whether two tables are the same, bit for bit (NaN as NaN, −0 as −0).
pub fn same_table(a: &musculotendon::io::Table, b: &musculotendon::io::Table) -> bool {
    let same = |x: &[f64], y: &[f64]| {
        x.len() == y.len()
            && x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits() || (p.is_nan() && q.is_nan()))
    };
    a.labels() == b.labels()
        && a.units() == b.units()
        && same(a.time(), b.time())
        && a.columns().len() == b.columns().len()
        && a.columns().iter().zip(b.columns()).all(|(x, y)| same(x, y))
}

/// Every text writer's promise on `table`: what it writes reads back the same
/// table bit for bit, or it refuses with [`Error::Unwritable`] (never another
/// error, never a file it cannot read).
pub fn text_round_trips(table: &musculotendon::io::Table) {
    use musculotendon::Error;
    use musculotendon::io::{self, Angles, CsvOptions};
    match io::sto::sto_text("trial", table) {
        Ok(text) => {
            let back = io::sto::parse_sto("back.sto", &text, Angles::None)
                .unwrap_or_else(|e| panic!("the STO written does not read: {e}\n{text}"));
            assert!(same_table(&back.table, table), "STO round trip changed {table:?} into {:?}", back.table);
        }
        Err(Error::Unwritable { format: "STO", .. }) => {}
        Err(e) => panic!("write_sto failed otherwise than Unwritable: {e}"),
    }
    match io::csv::csv_bytes(table) {
        Ok(bytes) => {
            let back = io::csv::parse_csv("back.csv", &bytes, &CsvOptions::default()).unwrap_or_else(|e| {
                panic!("the CSV written does not read: {e}\n{}", String::from_utf8_lossy(&bytes))
            });
            assert!(same_table(&back, table), "CSV round trip changed {table:?} into {back:?}");
        }
        Err(Error::Unwritable { format: "CSV", .. }) => {}
        Err(e) => panic!("write_csv failed otherwise than Unwritable: {e}"),
    }
}

/// The C3D writer's promise: what it writes reads back with the same labels,
/// units, missing samples, start frame and rates, values as the nearest f32;
/// or it refuses with [`Error::Unwritable`] (or names an inconsistent input).
pub fn c3d_round_trips(
    markers: &musculotendon::io::Markers,
    analog: Option<&musculotendon::lab::LabTrial<f64>>,
) {
    use musculotendon::Error;
    use musculotendon::io::c3d;
    let bytes = match c3d::c3d_bytes(markers, analog) {
        Ok(b) => b,
        Err(Error::Unwritable { format: "C3D", .. } | Error::InvalidInput { name: "analog", .. }) => return,
        Err(Error::LengthMismatch { .. } | Error::Channel { .. }) => return,
        Err(e) => panic!("write_c3d failed otherwise than Unwritable: {e}"),
    };
    let back =
        c3d::parse_c3d("back.c3d", &bytes).unwrap_or_else(|e| panic!("the C3D written does not read: {e}"));
    let m = &back.markers;
    assert_eq!(m.labels, markers.labels);
    assert_eq!(m.rate, f64::from(markers.rate as f32));
    let frames = (markers.start_time * markers.rate).round();
    assert_eq!(m.start_time, frames / f64::from(markers.rate as f32), "start time {}", markers.start_time);
    let near = |got: f64, want: f64, to_mm: f64| {
        let expected = f64::from((want * to_mm) as f32) / to_mm;
        got.to_bits() == expected.to_bits()
            || (got - expected).abs() <= 1e-15 * expected.abs().max(f64::MIN_POSITIVE)
            || (got.is_nan() && want.is_nan())
    };
    for (p, q) in m.positions.iter().zip(&markers.positions) {
        assert_eq!(p.len(), q.len());
        for (a, b) in p.iter().zip(q) {
            assert!((0..3).all(|k| near(a[k], b[k], 1e3)), "marker sample {a:?} read back for {b:?}");
        }
    }
    match (analog, &back.analog) {
        (None, None) => {}
        (Some(a), None) if a.channels().is_empty() => {}
        (Some(a), Some(b)) => {
            assert_eq!(b.len(), a.len());
            for (x, y) in a.channels().iter().zip(b.channels()) {
                assert_eq!((&x.name, &x.unit), (&y.name, &y.unit));
                assert!(x.values.iter().zip(&y.values).all(|(v, w)| near(*w, *v, 1.0)), "channel {}", x.name);
            }
        }
        (a, b) => panic!("the analog channels came back otherwise: {a:?} → {b:?}"),
    }
}

/// Text from hostile characters: the delimiters and brackets the writers must
/// keep or refuse, blanks, line breaks, `=`, `#`, quotes, non-ASCII.
pub fn hostile_text(input: &mut Input<'_>) -> String {
    const PIECES: [&str; 24] = [
        "a",
        "mg",
        "force",
        " ",
        "\t",
        "\n",
        "\r",
        "[",
        "]",
        "(",
        ")",
        "=",
        "#",
        "\"",
        ",",
        ";",
        "time",
        "endheader",
        "é",
        "µV",
        "N·m",
        "\0",
        "x [m]",
        "nan",
    ];
    (0..input.byte() % 5).map(|_| PIECES[usize::from(input.byte()) % PIECES.len()]).collect()
}

/// Every writer on a table, markers and analog channels decoded from the
/// input: hostile labels and units, values at the float's limits (±0,
/// subnormals, ±MAX, NaN, ±∞), hostile times and rates.
pub fn writers(data: &[u8]) {
    use musculotendon::io::{Markers, Table};
    let mut input = Input::new(data);
    let columns = usize::from(input.byte() % 6);
    let rows = usize::from(input.byte() % 12);
    let labels: Vec<String> = (0..columns).map(|_| hostile_text(&mut input)).collect();
    const UNITS: [&str; 10] = ["", "m", "N", "rad", "mm", "deg", " m", "[x]", "N·m", "Nm"];
    let units: Vec<String> =
        (0..columns).map(|_| UNITS[usize::from(input.byte()) % UNITS.len()].to_owned()).collect();
    let time: Vec<f64> = if input.byte() > 64 {
        let dt = input.between(1e-4, 0.1);
        (0..rows).map(|i| i as f64 * dt).collect()
    } else {
        (0..rows).map(|_| input.f64()).collect()
    };
    let values: Vec<Vec<f64>> = (0..columns).map(|_| (0..rows).map(|_| input.f64()).collect()).collect();
    if let Ok(table) = Table::from_columns(labels.clone(), units.clone(), time, values.clone()) {
        reached("writers");
        text_round_trips(&table);
    }
    let rate = if input.byte() > 64 {
        [100.0, 120.0, 148.5, 1e-3][usize::from(input.byte() % 4)]
    } else {
        input.f64()
    };
    let start_time = if input.byte() > 64 { f64::from(input.byte() % 4) / rate } else { input.f64() };
    let positions = values
        .iter()
        .map(|v| {
            v.iter().map(|&x| if input.byte() > 32 { [x, x * 0.5, -x] } else { [x, f64::NAN, x] }).collect()
        })
        .collect();
    let markers = Markers { labels, rate, start_time, positions };
    let analog = if input.byte() > 128 {
        let k = usize::from(input.byte() % 4) + 1;
        musculotendon::lab::LabTrial::new(start_time, rate * k as f64, rows * k).ok().map(|mut t| {
            for (c, unit) in units.iter().enumerate() {
                let v: Vec<f64> = (0..rows * k).map(|_| input.between(-10.0, 10.0)).collect();
                let _ = t.add_channel(&format!("A{c}"), unit, v);
            }
            t
        })
    } else {
        None
    };
    c3d_round_trips(&markers, analog.as_ref());
}
