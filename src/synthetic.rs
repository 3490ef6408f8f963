//! A deterministic synthetic cycling lab with known ground truth (the thesis's
//! measured data are not public).
//!
//! For a subject of Table 3-1, a muscle (LG or MG) and a pedalling condition,
//! [`generate`] builds one crank cycle on a grid of crank angles:
//!
//! 1. slow and fast excitations bursting in the downstroke, the slow one
//!    growing with load and falling with cadence, the fast one growing with
//!    both (3.3); total excitation √(e_slow² + e_fast²) (intensities add);
//! 2. activations through Zajac dynamics (Table 3-3) at the cycle's periodic
//!    steady state;
//! 3. belly length over the cycle, and fascicle length and pennation from a 3D
//!    geometric model ([`TruthParameters::compliance`], `shape_factor`) started
//!    at 270°;
//! 4. the "true" muscle force from a two-element model whose force-velocity
//!    parameters differ from the thesis's ([`TruthParameters`]);
//! 5. tendon length from the muscle's tendon curve (Eq. 3-11 with the Table 3-1
//!    stiffness) at that force, and MTU length = belly + tendon;
//! 6. "measured" fascicle length, pennation and tendon length with seeded
//!    noise whose size grows with cadence (3.4.2: digitising is harder at high
//!    cadence); [`Noise::none`] gives the truth itself.
//!
//! [`emg_trace`] synthesises a raw EMG carrying the slow and fast excitations.

use crate::achilles::TricepsSurae;
use crate::activation::{ZajacActivation, periodic_activation};
use crate::error::Result;
use crate::force_length::ForceLength;
use crate::force_length::{OttenForceLength, QuadraticPassiveForceLength};
use crate::force_velocity::ForceVelocity;
use crate::force_velocity::HillForceVelocity;
use crate::geometry::{ConstantVolume, GeometryTrial, SolverSettings, solve_trial};
use crate::muscle::{MuscleParameters, OneElementMuscle};
use crate::series::{Boundary, check_input};
use crate::tendon::{PiecewiseLinearTendon, Tendon};
use crate::thesis::{ChapterThreeSubject, PedallingCondition};
use std::f64::consts::TAU;

mod leg;
#[rustfmt::skip]
mod rajagopal;

pub use leg::{
    AnkleMuscle, Pedalling, RAJAGOPAL_HEIGHT, RAJAGOPAL_MASS, RAJAGOPAL_SPECIFIC_TENSION, ScaledLeg,
    THESIS_SPECIFIC_TENSION, handsfield_leg_volume,
};

/// The gastrocnemius simulated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Muscle {
    /// Lateral gastrocnemius.
    LateralGastrocnemius,
    /// Medial gastrocnemius.
    MedialGastrocnemius,
}

/// Measurement errors: what separates the lab's "measured" series from the truth.
/// Ultrasound and MTJ tracking errors are standard deviations at 80 r.p.m. and grow
/// with cadence; the EMG errors are per trial.
///
/// - **white**: sample-to-sample digitising noise;
/// - **drift**: a smooth periodic error over the cycle (a tracked feature that wanders
///   and is corrected once per cycle), a random Fourier series of harmonics 1–4 with
///   amplitudes falling as 1/h, scaled to the given standard deviation;
/// - **EMG**: the excitations the models are driven with come from the EMG, not the
///   truth: a per-trial normalisation gain (log-normal), a timing error (the
///   electromechanical delay is not known), a smooth multiplicative envelope error,
///   and slow and fast intensities that leak into each other (the wavelet split is not
///   clean).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Noise {
    /// Fascicle-length white noise, m.
    pub fascicle_length: f64,
    /// Pennation white noise per digitised frame, rad. The thesis-like 3.2° is
    /// mostly averaged out of the Fourier-fitted series, but the geometric models
    /// start from one frame ([`SyntheticTrial::initial_pennation`]), so it sets
    /// Figure 4-8's pennation RMSE.
    pub pennation: f64,
    /// Tendon-length (MTJ digitising) white noise, m.
    pub tendon_length: f64,
    /// Fascicle-length tracking drift, m.
    pub fascicle_length_drift: f64,
    /// Pennation tracking drift, rad.
    pub pennation_drift: f64,
    /// Tendon-length (MTJ) tracking drift, m.
    pub tendon_length_drift: f64,
    /// Standard deviation of the log of the true tendon's stiffness over the measured
    /// one (Table 3-1's, which the force estimate uses): the isometric protocol's error.
    pub tendon_stiffness: f64,
    /// Standard deviation of a per-trial relative error of the fascicle length (a
    /// fascicle extrapolated beyond the image, a scale error): constant over the cycle.
    pub fascicle_length_bias: f64,
    /// Standard deviation of a per-trial pennation error (the aponeurosis's angle
    /// misread), rad: constant over the cycle.
    pub pennation_bias: f64,
    /// Standard deviation of a per-trial relative error of the fascicle length's and the
    /// pennation's excursions about their cycle means (a curved fascicle read as its
    /// chord, an image plane off the fascicle's): it leaves r² unchanged and raises the
    /// RMSE.
    pub excursion_gain: f64,
    /// The tracking errors scale with (cadence / 80 r.p.m.)^exponent.
    pub cadence_exponent: f64,
    /// The tracking errors of the lateral gastrocnemius, whose thinner belly images less
    /// clearly (3.4.2), are this multiple of the medial's.
    pub lateral_scale: f64,
    /// Standard deviation of the log of the EMG normalisation gain (0: the truth's scale).
    pub emg_gain: f64,
    /// Standard deviation of the EMG timing error, s.
    pub emg_delay: f64,
    /// Standard deviation of the smooth multiplicative envelope error (0.1 = 10 %).
    pub emg_envelope: f64,
    /// Share of each of the slow and fast intensities read as the other, in [0, ½].
    pub emg_leak: f64,
}

impl Noise {
    /// No errors: the measured series are the truth.
    pub fn none() -> Self {
        Self {
            fascicle_length: 0.0,
            pennation: 0.0,
            tendon_length: 0.0,
            fascicle_length_drift: 0.0,
            pennation_drift: 0.0,
            tendon_length_drift: 0.0,
            tendon_stiffness: 0.0,
            fascicle_length_bias: 0.0,
            pennation_bias: 0.0,
            excursion_gain: 0.0,
            cadence_exponent: 0.0,
            lateral_scale: 1.0,
            emg_gain: 0.0,
            emg_delay: 0.0,
            emg_envelope: 0.0,
            emg_leak: 0.0,
        }
    }

    /// Errors of the size the thesis's experiment suggests, tuned so that the crate's
    /// scores of the thesis's models land in the ranges the thesis reports (Table 3-4,
    /// Figure 4-8; `docs/figures.md` puts them side by side).
    pub fn thesis_like() -> Self {
        Self {
            fascicle_length: 1e-3,
            pennation: 3.2f64.to_radians(),
            tendon_length: 3e-4,
            fascicle_length_drift: 3e-3,
            pennation_drift: 0.8f64.to_radians(),
            tendon_length_drift: 8e-4,
            tendon_stiffness: 0.15,
            fascicle_length_bias: 0.04,
            pennation_bias: 3f64.to_radians(),
            excursion_gain: 0.15,
            cadence_exponent: 1.25,
            lateral_scale: 1.6,
            emg_gain: 0.2,
            emg_delay: 0.015,
            emg_envelope: 0.2,
            emg_leak: 0.2,
        }
    }
}

/// The parameters of the "true" muscle: a muscle none of the crate's tested models
/// is, so that a model comparison has something to find.
///
/// The true fascicle force comes from three fibre groups of optimal length λ l₀
/// (λ = 1 − `optimum_spread`, 1, 1 + `optimum_spread`; weights ¼, ½, ¼), each of slow
/// and fast fibres with their own force-velocity curves (Eq. 3-7/3-8 at v̂/λ); the
/// optimal length lengthens at low activation (by `activation_optimum_shift` ×
/// (1 − â), length-dependent activation); and the active force is depressed after
/// shortening, by `force_depression` × the shortening power F̂_a · max(0, −v̂)/v0_slow
/// low-pass filtered with `depression_time_constant`. The geometry is a 3D model
/// ([`ConstantVolume`]) whose probe site differs from the mean fascicle: the
/// ultrasound sees l_f (1 + `probe_heterogeneity` â), a fascicle that shortens less
/// than the mean as the muscle activates.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TruthParameters {
    /// Slow fibres' v0 (l0/s) and α.
    pub slow_force_velocity: (f64, f64),
    /// Fast fibres' v0 (l0/s) and α.
    pub fast_force_velocity: (f64, f64),
    /// Fast-fibre scale c1.
    pub fast_scale: f64,
    /// Aponeurosis compliance of the geometric model.
    pub compliance: f64,
    /// Shape factor n of the geometric model.
    pub shape_factor: f64,
    /// Relative spread of the fibre groups' optimal lengths, in [0, 0.3].
    pub optimum_spread: f64,
    /// Lengthening of the optimal length at zero activation, relative, in [0, 0.5].
    pub activation_optimum_shift: f64,
    /// Force depression per unit of filtered shortening power, in [0, 2].
    pub force_depression: f64,
    /// Time constant of the force depression's filter, s, in (0, 10].
    pub depression_time_constant: f64,
    /// How much less than the mean the probe site's fascicle shortens, per unit
    /// activation, relative, in [−0.3, 0.3].
    pub probe_heterogeneity: f64,
}

impl Default for TruthParameters {
    fn default() -> Self {
        Self {
            slow_force_velocity: (4.5, 0.20),
            fast_force_velocity: (11.0, 0.32),
            fast_scale: 1.6,
            compliance: 0.06,
            shape_factor: 0.3,
            optimum_spread: 0.1,
            activation_optimum_shift: 0.15,
            force_depression: 0.5,
            depression_time_constant: 0.2,
            probe_heterogeneity: -0.06,
        }
    }
}

impl TruthParameters {
    /// The parameters of a truth that is the thesis's two-element model with these
    /// force-velocity curves and this geometry (no fibre distribution, no
    /// length-dependent activation, no force depression, a uniform muscle).
    pub fn two_element(self) -> Self {
        Self {
            optimum_spread: 0.0,
            activation_optimum_shift: 0.0,
            force_depression: 0.0,
            probe_heterogeneity: 0.0,
            ..self
        }
    }

    fn check(&self) -> Result<()> {
        let ranges: [(&'static str, f64, &'static str, f64, f64); 5] = [
            ("truth.optimum_spread", self.optimum_spread, "in [0, 0.3]", 0.0, 0.3),
            ("truth.activation_optimum_shift", self.activation_optimum_shift, "in [0, 0.5]", 0.0, 0.5),
            ("truth.force_depression", self.force_depression, "in [0, 2]", 0.0, 2.0),
            ("truth.probe_heterogeneity", self.probe_heterogeneity, "in [−0.3, 0.3]", -0.3, 0.3),
            ("truth.depression_time_constant", self.depression_time_constant, "in (0, 10] s", 1e-9, 10.0),
        ];
        for (name, value, expected, lo, hi) in ranges {
            check_input(name, value, expected, |v| (lo..=hi).contains(&v))?;
        }
        check_input("truth.fast_scale", self.fast_scale, "in (0, 10]", |c| c > 0.0 && c <= 10.0)
    }
}

/// The true fascicle force of [`TruthParameters`] (see there), normalised by F_max, over
/// one periodic cycle: three fibre groups, length-dependent activation, force
/// depression after shortening.
///
/// # Errors
/// Series of unequal length or fewer than 3 samples; a sample interval that is not a
/// positive normal number; parameters out of their documented ranges; non-finite inputs.
pub fn true_normalized_fascicle_force(
    truth: &TruthParameters,
    normalized_length: &[f64],
    slow_activation: &[f64],
    fast_activation: &[f64],
    total_activation: &[f64],
    sample_interval: f64,
) -> Result<Vec<f64>> {
    truth.check()?;
    crate::series::check_min_len("normalized_length", normalized_length, 3)?;
    for (name, series) in [
        ("slow_activation", slow_activation),
        ("fast_activation", fast_activation),
        ("total_activation", total_activation),
    ] {
        crate::series::check_same_len(name, series, "normalized_length", normalized_length)?;
        crate::series::check_unit_interval(name, series)?;
    }
    crate::series::check_finite("normalized_length", normalized_length)?;
    let velocity = crate::series::derivative(normalized_length, sample_interval, Boundary::Periodic)?;
    let active_curve = OttenForceLength::<f64>::thesis();
    let passive_curve = QuadraticPassiveForceLength::<f64>::thesis();
    let slow_fv = HillForceVelocity::new(truth.slow_force_velocity.0, truth.slow_force_velocity.1)?;
    let fast_fv = HillForceVelocity::new(truth.fast_force_velocity.0, truth.fast_force_velocity.1)?;
    let groups = [(1.0 - truth.optimum_spread, 0.25), (1.0, 0.5), (1.0 + truth.optimum_spread, 0.25)];
    let active: Vec<f64> = (0..normalized_length.len())
        .map(|k| {
            let shift = 1.0 + truth.activation_optimum_shift * (1.0 - total_activation[k]);
            groups
                .iter()
                .map(|&(lambda, weight)| {
                    let optimum = lambda * shift;
                    let fl = active_curve.force(normalized_length[k] / optimum);
                    let v = velocity[k] / optimum;
                    weight
                        * fl
                        * (slow_activation[k] * slow_fv.force(v)
                            + truth.fast_scale * fast_activation[k] * fast_fv.force(v))
                })
                .sum::<f64>()
        })
        .collect();
    // Force depression: the shortening power low-pass filtered, at its periodic steady
    // state (two passes round the cycle).
    let power: Vec<f64> =
        active.iter().zip(&velocity).map(|(f, v)| f * (-v).max(0.0) / truth.slow_force_velocity.0).collect();
    let decay = (-sample_interval / truth.depression_time_constant).exp();
    let mut state = 0.0;
    let mut depression = vec![0.0; power.len()];
    for _ in 0..2 {
        for (d, p) in depression.iter_mut().zip(&power) {
            state = state * decay + (1.0 - decay) * p;
            *d = state;
        }
    }
    Ok(active
        .iter()
        .zip(&depression)
        .zip(normalized_length)
        .map(|((a, d), &l)| a * (1.0 - truth.force_depression * d).max(0.0) + passive_curve.force(l))
        .collect())
}

/// A smooth periodic error over a cycle of `n` samples: harmonics 1–4 with random
/// phases and amplitudes falling as 1/h, scaled to standard deviation `sd`.
fn drift(n: usize, sd: f64, rng: &mut Normal) -> Result<Vec<f64>> {
    let (cosine, sine): (Vec<f64>, Vec<f64>) =
        (1..=4).map(|h| (rng.sample() / h as f64, rng.sample() / h as f64)).unzip();
    let raw = crate::cycle::FourierSeries::new(0.0, cosine, sine)?.sample(n)?;
    let mean = raw.iter().sum::<f64>() / n as f64;
    let spread = (raw.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
    Ok(raw.iter().map(|r| if spread > 0.0 { sd * (r - mean) / spread } else { 0.0 }).collect())
}

/// How to generate a trial.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LabSettings {
    /// Grid points per crank cycle.
    pub samples_per_cycle: usize,
    /// Measurement noise.
    pub noise: Noise,
    /// The true muscle.
    pub truth: TruthParameters,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for LabSettings {
    fn default() -> Self {
        Self { samples_per_cycle: 360, noise: Noise::none(), truth: TruthParameters::default(), seed: 1 }
    }
}

/// One synthetic crank cycle. Series are on the grid `crank_angle` (rad, 0 at
/// top dead centre), one sample every `sample_interval` s. SI units.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SyntheticTrial {
    /// The muscle.
    pub muscle: Muscle,
    /// The condition.
    pub condition: PedallingCondition,
    /// Crank angle grid, rad.
    pub crank_angle: Vec<f64>,
    /// Sample interval, s.
    pub sample_interval: f64,
    /// F_max (Table 3-1) and normalising length.
    pub parameters: MuscleParameters<f64>,
    /// The true tendon (40 N/mm toe; its linear stiffness Table 3-1's times the
    /// [`Noise::tendon_stiffness`] error).
    pub tendon: PiecewiseLinearTendon<f64>,
    /// The tendon's linear stiffness as measured (Table 3-1), N/m: what a force estimate uses.
    pub measured_tendon_stiffness: f64,
    /// Slow, fast and total excitation.
    pub excitation: Components,
    /// Slow, fast and total activation.
    pub activation: Components,
    /// Slow, fast and total excitation as the EMG reads them ([`Noise`]'s EMG errors).
    pub measured_excitation: Components,
    /// Slow, fast and total activation from the measured excitations (the models' input).
    pub measured_activation: Components,
    /// Belly length, m.
    pub belly_length: Vec<f64>,
    /// MTU length, m.
    pub mtu_length: Vec<f64>,
    /// True fascicle length (the muscle's mean fascicle), m.
    pub fascicle_length: Vec<f64>,
    /// True fascicle length at the ultrasound probe's site, m (see
    /// [`TruthParameters::probe_heterogeneity`]).
    pub probe_fascicle_length: Vec<f64>,
    /// True pennation, rad.
    pub pennation: Vec<f64>,
    /// True tendon length, m.
    pub tendon_length: Vec<f64>,
    /// True muscle force along the line of action, N.
    pub force: Vec<f64>,
    /// Measured fascicle length, m.
    pub measured_fascicle_length: Vec<f64>,
    /// Measured pennation, rad.
    pub measured_pennation: Vec<f64>,
    /// Measured tendon length, m.
    pub measured_tendon_length: Vec<f64>,
    /// Index of the 270° initial state of the geometric model.
    pub initial_index: usize,
    /// The fascicle length digitised in the one frame at 270° the geometric model
    /// starts from (the raw measurement, with its frame noise: smoothing the
    /// measured series does not change it), m.
    pub initial_fascicle_length: f64,
    /// The pennation digitised in that frame, rad.
    pub initial_pennation: f64,
}

impl SyntheticTrial {
    /// The trial as a geometric model sees it (4.2.3): belly length, the measured
    /// total activation, and the initial state digitised in the one frame at 270°
    /// ([`initial_fascicle_length`](Self::initial_fascicle_length),
    /// [`initial_pennation`](Self::initial_pennation); the truth when the lab has no
    /// noise). The thesis took its initial conditions "from the experimental data
    /// during pedal upstroke before the muscle was active" (4.2.3).
    ///
    /// # Errors
    /// [`Error::InvalidInput`](crate::Error::InvalidInput) where the public
    /// fields were changed so that `initial_index` is not a sample of the belly
    /// length.
    pub fn geometry_trial(&self) -> crate::Result<GeometryTrial<'_, f64>> {
        let i = self.initial_index;
        if i >= self.belly_length.len() {
            return Err(crate::Error::InvalidInput {
                name: "initial_index",
                value: i as f64,
                expected: "an index of belly_length",
            });
        }
        Ok(GeometryTrial {
            belly_length: &self.belly_length,
            activation: &self.measured_activation.total,
            sample_interval: self.sample_interval,
            boundary: Boundary::Periodic,
            start: i,
            initial_fascicle_length: self.initial_fascicle_length,
            initial_pennation: self.initial_pennation,
            initial_load: crate::geometry::InitialLoad::FascicleForce,
        })
    }
}

/// Slow, fast and total series.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Components {
    /// Slow motor units.
    pub slow: Vec<f64>,
    /// Fast motor units.
    pub fast: Vec<f64>,
    /// Whole muscle.
    pub total: Vec<f64>,
}

/// A deterministic standard-normal generator (SplitMix64 + Box–Muller): the
/// synthetic lab's noise, and the one to use for reproducible noisy trials
/// (a seed gives the same samples on every machine).
///
/// # Example
/// ```
/// use musculotendon::synthetic::Normal;
/// let mut a = Normal::new(7);
/// let mut b = Normal::new(7);
/// assert_eq!(a.sample(), b.sample());
/// let u = a.uniform();
/// assert!(u > 0.0 && u < 1.0);
/// ```
#[derive(Debug, Clone)]
pub struct Normal(u64);

impl Normal {
    /// The generator of seed `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// A uniform sample in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard-normal sample.
    pub fn sample(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (TAU * v).cos()
    }
}

/// A smooth bump (0…1) peaking at `centre_deg`, `sharpness` its power.
fn bump(theta: f64, centre_deg: f64, sharpness: i32) -> f64 {
    (0.5 * (1.0 + (theta - centre_deg.to_radians()).cos())).powi(sharpness)
}

/// Peak slow and fast excitation for a condition (3.3: slow falls with cadence
/// and rises with load; fast rises with both).
pub fn excitation_peaks(condition: &PedallingCondition) -> (f64, f64) {
    let load = condition.crank_torque / 44.0;
    let cadence = ((condition.cadence_rpm - 60.0) / 80.0).clamp(0.0, 1.0);
    let slow = (0.26 + 0.25 * load - 0.25 * cadence).clamp(0.05, 0.9);
    let fast = (0.05 + 0.12 * load + 0.40 * cadence).clamp(0.02, 0.9);
    (slow, fast)
}

/// Generates one synthetic cycle (see the module doc).
///
/// # Errors
/// Fewer than 36 or more than 2²⁰ samples per cycle; noise standard
/// deviations outside [0, 1] or a cadence exponent outside [−4, 4]; a cadence
/// outside [1, 500] r.p.m. or a torque outside (0, 1000] N·m; any error of the crate's own models (none for the thesis's
/// subjects and conditions).
pub fn generate(
    subject: &ChapterThreeSubject,
    muscle: Muscle,
    condition: &PedallingCondition,
    settings: &LabSettings,
) -> Result<SyntheticTrial> {
    check_input("cadence_rpm", condition.cadence_rpm, "in [1, 500] r.p.m.", |c| (1.0..=500.0).contains(&c))?;
    check_input("crank_torque", condition.crank_torque, "in (0, 1000] N·m", |c| c > 0.0 && c <= 1000.0)?;
    let n = settings.samples_per_cycle;
    // Twenty series of this length are generated: at most 2^20 samples each.
    if !(36..=1 << 20).contains(&n) {
        return Err(crate::Error::InvalidInput {
            name: "samples_per_cycle",
            value: n as f64,
            expected: "at least 36 and at most 2^20 (1 048 576)",
        });
    }
    let noise = &settings.noise;
    for (name, sd) in [
        ("noise.fascicle_length", noise.fascicle_length),
        ("noise.pennation", noise.pennation),
        ("noise.tendon_length", noise.tendon_length),
        ("noise.fascicle_length_drift", noise.fascicle_length_drift),
        ("noise.pennation_drift", noise.pennation_drift),
        ("noise.tendon_length_drift", noise.tendon_length_drift),
        ("noise.tendon_stiffness", noise.tendon_stiffness),
        ("noise.fascicle_length_bias", noise.fascicle_length_bias),
        ("noise.pennation_bias", noise.pennation_bias),
        ("noise.excursion_gain", noise.excursion_gain),
        ("noise.emg_gain", noise.emg_gain),
        ("noise.emg_delay", noise.emg_delay),
        ("noise.emg_envelope", noise.emg_envelope),
    ] {
        check_input(name, sd, "finite, ≥ 0 and at most 1 (m, rad, s or relative)", |v| {
            (0.0..=1.0).contains(&v)
        })?;
    }
    check_input("noise.emg_leak", noise.emg_leak, "in [0, 0.5]", |v| (0.0..=0.5).contains(&v))?;
    check_input("noise.cadence_exponent", noise.cadence_exponent, "in [−4, 4]", |e| e.abs() <= 4.0)?;
    check_input("noise.lateral_scale", noise.lateral_scale, "in [0, 10]", |e| (0.0..=10.0).contains(&e))?;
    settings.truth.check()?;
    let period = 60.0 / condition.cadence_rpm;
    let dt = period / n as f64;
    let crank_angle: Vec<f64> = (0..n).map(|i| TAU * i as f64 / n as f64).collect();
    let (f_max, stiffness, l0, beta_i_deg, tendon_slack, belly_mean): (f64, f64, f64, f64, f64, f64) =
        match muscle {
            Muscle::LateralGastrocnemius => {
                (subject.lg_max_isometric_force, subject.lg_tendon_stiffness, 0.06, 14.0, 0.215, 0.24)
            }
            Muscle::MedialGastrocnemius => {
                (subject.mg_max_isometric_force, subject.mg_tendon_stiffness, 0.05, 20.0, 0.20, 0.25)
            }
        };
    let parameters = MuscleParameters::from_fascicle_slack_length(f_max, l0)?;
    // The true tendon's stiffness differs from the measured (Table 3-1) one; its own
    // stream of draws, so that the other errors do not depend on it.
    let stiffness_error =
        (noise.tendon_stiffness * Normal(settings.seed ^ 0x7E4D_0A5E_5717_FF00).sample()).exp();
    let tendon = PiecewiseLinearTendon::with_thesis_toe(tendon_slack, stiffness * stiffness_error)?;

    // 1–2. Excitations and activations.
    let (slow_peak, fast_peak) = excitation_peaks(condition);
    let slow: Vec<f64> = crank_angle.iter().map(|&t| 0.004 + slow_peak * bump(t, 95.0, 4)).collect();
    let fast: Vec<f64> = crank_angle.iter().map(|&t| 0.002 + fast_peak * bump(t, 115.0, 8)).collect();
    let total: Vec<f64> = slow.iter().zip(&fast).map(|(s, f)| (s * s + f * f).sqrt()).collect();
    let activation = Components {
        slow: periodic_activation(&ZajacActivation::slow(), &slow, dt, 1e-13, 500)?,
        fast: periodic_activation(&ZajacActivation::fast(), &fast, dt, 1e-13, 500)?,
        total: periodic_activation(&ZajacActivation::total(), &total, dt, 1e-13, 500)?,
    };

    // 3. Belly length (longest near top dead centre, shortening through the downstroke) and geometry.
    let belly_amplitude = 0.007 - 0.002 * (condition.crank_torque / 44.0);
    let belly_length: Vec<f64> =
        crank_angle.iter().map(|&t| belly_mean + belly_amplitude * (t - 0.35).cos()).collect();
    let truth = &settings.truth;
    let geometry_force = OneElementMuscle::new(
        parameters,
        OttenForceLength::thesis(),
        QuadraticPassiveForceLength::thesis(),
        HillForceVelocity::new(
            0.5 * (truth.slow_force_velocity.0 + truth.fast_force_velocity.0),
            0.5 * (truth.slow_force_velocity.1 + truth.fast_force_velocity.1),
        )?,
    );
    let initial_index = 3 * n / 4;
    let geometry = solve_trial(
        &ConstantVolume::new(truth.compliance, truth.shape_factor)?,
        &geometry_force,
        &GeometryTrial {
            belly_length: &belly_length,
            activation: &activation.total,
            sample_interval: dt,
            boundary: Boundary::Periodic,
            start: initial_index,
            initial_fascicle_length: 0.97 * l0,
            initial_pennation: beta_i_deg.to_radians(),
            initial_load: crate::geometry::InitialLoad::FascicleForce,
        },
        &SolverSettings::default(),
    )?;

    // 4. True force: the distributed-fibre muscle of `TruthParameters`.
    let normalized_length: Vec<f64> = geometry.fascicle_length.iter().map(|l| l / l0).collect();
    let fascicle_force = true_normalized_fascicle_force(
        truth,
        &normalized_length,
        &activation.slow,
        &activation.fast,
        &activation.total,
        dt,
    )?;
    let force: Vec<f64> =
        fascicle_force.iter().zip(&geometry.pennation).map(|(f, b)| f_max * f * b.cos()).collect();
    let probe_fascicle_length: Vec<f64> = geometry
        .fascicle_length
        .iter()
        .zip(&activation.total)
        .map(|(l, a)| l * (1.0 + truth.probe_heterogeneity * a))
        .collect();

    // 5. Tendon and MTU.
    let tendon_length: Vec<f64> = force.iter().map(|&f| tendon.length_at_force(f.max(0.0))).collect();
    let mtu_length = belly_length.iter().zip(&tendon_length).map(|(b, t)| b + t).collect();

    // 6. Measurements.
    let mut rng = Normal(
        settings.seed
            ^ ((condition.cadence_rpm as u64) << 20)
            ^ (condition.crank_torque as u64)
            ^ ((muscle as u64) << 40),
    );
    let muscle_scale = if muscle == Muscle::LateralGastrocnemius { noise.lateral_scale } else { 1.0 };
    let scale = muscle_scale * (condition.cadence_rpm / 80.0).max(1.0).powf(noise.cadence_exponent);
    let noisy = |truth: &[f64], sd: f64, drift_sd: f64, rng: &mut Normal| -> Result<Vec<f64>> {
        let wander = drift(truth.len(), drift_sd * scale, rng)?;
        Ok(truth.iter().zip(&wander).map(|(&v, w)| v + w + sd * scale * rng.sample()).collect())
    };
    let mut measured_fascicle_length =
        noisy(&probe_fascicle_length, noise.fascicle_length, noise.fascicle_length_drift, &mut rng)?;
    let mut measured_pennation =
        noisy(&geometry.pennation, noise.pennation, noise.pennation_drift, &mut rng)?;
    let (length_bias, pennation_bias) =
        (1.0 + noise.fascicle_length_bias * rng.sample(), noise.pennation_bias * rng.sample());
    measured_fascicle_length.iter_mut().for_each(|l| *l *= length_bias.max(0.5));
    measured_pennation.iter_mut().for_each(|b| *b += pennation_bias);
    for series in [&mut measured_fascicle_length, &mut measured_pennation] {
        let gain = (1.0 + noise.excursion_gain * rng.sample()).max(0.2);
        let mean = series.iter().sum::<f64>() / n as f64;
        series.iter_mut().for_each(|v| *v = mean + gain * (*v - mean));
    }
    let measured_tendon_length =
        noisy(&tendon_length, noise.tendon_length, noise.tendon_length_drift, &mut rng)?;

    // 7. Excitations as the EMG reads them, and the activations the models are given.
    let gain = (noise.emg_gain * rng.sample()).exp();
    let shift = TAU * noise.emg_delay * rng.sample() / period;
    let envelope = drift(n, noise.emg_envelope, &mut rng)?;
    // The EMG reads each series `shift` late: read(θ) = series(θ − shift).
    let read = |series: &[f64]| -> Result<Vec<f64>> {
        let late = crate::cycle::shift_cycle(series, -shift)?;
        Ok(late.iter().zip(&envelope).map(|(v, e)| (gain * v * (1.0 + e)).clamp(0.0, 1.0)).collect())
    };
    let leak = noise.emg_leak;
    let mixed_slow: Vec<f64> = slow.iter().zip(&fast).map(|(s, f)| (1.0 - leak) * s + leak * f).collect();
    let mixed_fast: Vec<f64> = slow.iter().zip(&fast).map(|(s, f)| (1.0 - leak) * f + leak * s).collect();
    let measured_excitation =
        Components { slow: read(&mixed_slow)?, fast: read(&mixed_fast)?, total: read(&total)? };
    let measured_activation = Components {
        slow: periodic_activation(&ZajacActivation::slow(), &measured_excitation.slow, dt, 1e-13, 500)?,
        fast: periodic_activation(&ZajacActivation::fast(), &measured_excitation.fast, dt, 1e-13, 500)?,
        total: periodic_activation(&ZajacActivation::total(), &measured_excitation.total, dt, 1e-13, 500)?,
    };

    let (initial_fascicle_length, initial_pennation) =
        (measured_fascicle_length[initial_index], measured_pennation[initial_index]);
    Ok(SyntheticTrial {
        initial_fascicle_length,
        initial_pennation,
        muscle,
        condition: *condition,
        crank_angle,
        sample_interval: dt,
        parameters,
        tendon,
        measured_tendon_stiffness: stiffness,
        excitation: Components { slow, fast, total },
        activation,
        measured_excitation,
        measured_activation,
        belly_length,
        mtu_length,
        fascicle_length: geometry.fascicle_length,
        probe_fascicle_length,
        pennation: geometry.pennation,
        tendon_length,
        force,
        measured_fascicle_length,
        measured_pennation,
        measured_tendon_length,
        initial_index,
    })
}

/// A raw EMG trace (V) carrying a trial's slow and fast excitations for `cycles`
/// crank cycles at `sampling_rate` Hz: band-limited tone sums at 40–90 Hz (slow)
/// and 150–320 Hz (fast), amplitude-modulated by the excitations (interpolated
/// over crank angle), with phases from `seed`. The same call with `reference =
/// true` gives the "maximum-effort" trial (both excitations 1) that normalises it.
///
/// The tones beat, so the intensity fluctuates about its mean as real EMG does;
/// normalising by the reference's *peak* intensity (the thesis's rule) therefore
/// recovers the excitations' shape but reads their size low (by about 0.6 here).
///
/// # Errors
/// `sampling_rate` not above 700 Hz (the fast band needs it); `cycles` = 0; a
/// trace longer than [`MAX_SAMPLES`](crate::series::MAX_SAMPLES); a trial
/// whose (public) sample interval or excitations were made invalid.
pub fn emg_trace(
    trial: &SyntheticTrial,
    sampling_rate: f64,
    cycles: usize,
    seed: u64,
    reference: bool,
) -> Result<Vec<f64>> {
    check_input("sampling_rate", sampling_rate, "finite and > 700 Hz", |f| f > 700.0)?;
    check_input("cycles", cycles as f64, "at least 1", |c| c >= 1.0)?;
    // (The trial's fields are public: its interval and excitations are checked here.)
    crate::series::check_sample_interval(trial.sample_interval)?;
    crate::series::check_nonempty("trial.excitation.slow", &trial.excitation.slow)?;
    crate::series::check_nonempty("trial.excitation.fast", &trial.excitation.fast)?;
    crate::series::check_finite("trial.excitation.slow", &trial.excitation.slow)?;
    crate::series::check_finite("trial.excitation.fast", &trial.excitation.fast)?;
    let total = cycles as f64 * trial.sample_interval * trial.crank_angle.len() as f64 * sampling_rate;
    let within = total <= crate::series::MAX_SAMPLES as f64; // (false for NaN)
    if !within {
        return Err(crate::Error::InvalidInput {
            name: "cycles",
            value: cycles as f64,
            expected: "a trace of at most MAX_SAMPLES (2^28) samples (cycles × period × sampling_rate)",
        });
    }
    let period = trial.sample_interval * trial.crank_angle.len() as f64;
    let samples = (cycles as f64 * period * sampling_rate) as usize;
    Ok(tone_emg(samples, sampling_rate, seed, |t| {
        if reference {
            (1.0, 1.0)
        } else {
            let theta = TAU * (t / period).fract();
            (
                crate::cycle::periodic_interpolate(&trial.excitation.slow, theta).unwrap_or(0.0),
                crate::cycle::periodic_interpolate(&trial.excitation.fast, theta).unwrap_or(0.0),
            )
        }
    }))
}

/// A raw EMG of `samples` at `sampling_rate` (Hz): 16 tones of random phase
/// (seeded) in a slow band (40–90 Hz) and 16 in a fast band (150–320 Hz), each
/// band's amplitude the envelope's (slow, fast) at time t (1 → 1 mV r.m.s.).
fn tone_emg(samples: usize, sampling_rate: f64, seed: u64, envelope: impl Fn(f64) -> (f64, f64)) -> Vec<f64> {
    let mut rng = Normal(seed);
    let tones = |lo: f64, hi: f64, rng: &mut Normal| -> Vec<(f64, f64)> {
        (0..16).map(|k| (lo + (hi - lo) * k as f64 / 15.0, TAU * rng.uniform())).collect()
    };
    let slow_tones = tones(40.0, 90.0, &mut rng);
    let fast_tones = tones(150.0, 320.0, &mut rng);
    let amplitude = 1e-3 / 8f64.sqrt(); // 16 unit tones: power 8 → 1 mV r.m.s. at full excitation
    (0..samples)
        .map(|i| {
            let t = i as f64 / sampling_rate;
            let (e_slow, e_fast) = envelope(t);
            let s: f64 = slow_tones.iter().map(|&(f, p)| (TAU * f * t + p).sin()).sum();
            let f: f64 = fast_tones.iter().map(|&(f, p)| (TAU * f * t + p).sin()).sum();
            amplitude * (e_slow * s + e_fast * f)
        })
        .collect()
}

/// Cadence of the synthetic chapter 2 lab: 80 r.p.m. (a crank cycle of 0.75 s).
pub const ACHILLES_CADENCE_RPM: f64 = 80.0;

/// A raw EMG (V) of `muscle` over the whole of a chapter 2 trial at
/// `sampling_rate` (Hz), its power following the muscle's normalised intensity
/// (half in the slow band, half in the fast; 1 mV r.m.s. at intensity 1), with
/// random tone phases from `seed` (Figure 2-2).
///
/// # Errors
/// A muscle without an intensity in the trial (only MG, LG, SOL and TA have
/// one); `sampling_rate` not above 700 Hz; a trial whose (public) crank angles
/// and intensities differ in length, hold a non-finite value or a negative intensity.
pub fn achilles_emg(
    trial: &AchillesTrial,
    muscle: AnkleMuscle,
    sampling_rate: f64,
    seed: u64,
) -> Result<Vec<f64>> {
    check_input("sampling_rate", sampling_rate, "finite and > 700 Hz", |f| f > 700.0)?;
    let intensity = match muscle {
        AnkleMuscle::MedialGastrocnemius => &trial.intensity.medial_gastrocnemius,
        AnkleMuscle::LateralGastrocnemius => &trial.intensity.lateral_gastrocnemius,
        AnkleMuscle::Soleus => &trial.intensity.soleus,
        AnkleMuscle::TibialisAnterior => &trial.tibialis_anterior_intensity,
        _ => {
            return Err(crate::Error::InvalidInput {
                name: "muscle",
                value: muscle as usize as f64,
                expected: "MG, LG, SOL or TA (the muscles whose EMG the lab records)",
            });
        }
    };
    crate::series::check_nonempty("trial.crank_angle", &trial.crank_angle)?;
    crate::series::check_same_len("intensity", intensity, "trial.crank_angle", &trial.crank_angle)?;
    crate::series::check_each("intensity", intensity, "≥ 0", |v| v >= 0.0)?;
    let period = 60.0 / ACHILLES_CADENCE_RPM;
    let per_cycle = 360usize;
    let duration = period * trial.crank_angle.len() as f64 / per_cycle as f64;
    let samples = (duration * sampling_rate) as usize;
    let dt = period / per_cycle as f64;
    Ok(tone_emg(samples, sampling_rate, seed, |t| {
        let i = ((t / dt) as usize).min(intensity.len() - 1);
        let a = (0.5 * intensity[i]).sqrt();
        (a, a)
    }))
}

/// One crank load of the synthetic chapter 2 lab (80 r.p.m.).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AchillesLoad {
    /// Crank torque, N·m.
    pub crank_torque: f64,
    /// Peak true AT force as a fraction of the subject's F_max.
    pub peak_force_fraction: f64,
    /// Mean normalised EMG intensity of the trial, per muscle: the excitations
    /// behind the EMG scale factor c_e (2.2.5) are its square roots.
    pub intensity: TricepsSurae<f64>,
}

impl AchillesLoad {
    /// The low load (14 N·m): peak AT force 25 % of F_max, a soleus less excited than the gastrocnemii.
    pub fn low() -> Self {
        Self {
            crank_torque: 14.0,
            peak_force_fraction: 0.25,
            intensity: TricepsSurae { medial_gastrocnemius: 0.16, lateral_gastrocnemius: 0.14, soleus: 0.07 },
        }
    }

    /// The high load (44 N·m): peak AT force 42 % of F_max, the three muscles about equally excited.
    pub fn high() -> Self {
        Self {
            crank_torque: 44.0,
            peak_force_fraction: 0.42,
            intensity: TricepsSurae { medial_gastrocnemius: 0.36, lateral_gastrocnemius: 0.34, soleus: 0.33 },
        }
    }

    /// A load at `crank_torque` N·m, interpolated linearly between [`low`](Self::low)
    /// (14 N·m) and [`high`](Self::high) (44 N·m): the chapter's 26 and 35 N·m loads.
    ///
    /// # Errors
    /// A torque outside [14, 44] N·m.
    pub fn at(crank_torque: f64) -> Result<Self> {
        check_input("crank_torque", crank_torque, "in [14, 44] N·m", |t| (14.0..=44.0).contains(&t))?;
        let (low, high) = (Self::low(), Self::high());
        let w = (crank_torque - low.crank_torque) / (high.crank_torque - low.crank_torque);
        let mix = |a: f64, b: f64| a + w * (b - a);
        Ok(Self {
            crank_torque,
            peak_force_fraction: mix(low.peak_force_fraction, high.peak_force_fraction),
            intensity: TricepsSurae {
                medial_gastrocnemius: mix(
                    low.intensity.medial_gastrocnemius,
                    high.intensity.medial_gastrocnemius,
                ),
                lateral_gastrocnemius: mix(
                    low.intensity.lateral_gastrocnemius,
                    high.intensity.lateral_gastrocnemius,
                ),
                soleus: mix(low.intensity.soleus, high.intensity.soleus),
            },
        })
    }
}

/// What errs in the synthetic chapter 2 lab, as in the thesis's experiment (2.4 discusses
/// each): the MTJ's digitising and tracking, the scaled model's moment arms, the isometric
/// protocol's stiffness, the tibialis anterior's co-contraction and the inverse dynamics.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AchillesNoise {
    /// Half-width of the uniform digitising error of the MTJ in the image, per frame, m.
    pub mtj_digitising: f64,
    /// Standard deviation of a smooth tracking drift of the MTJ along the tendon, m.
    pub mtj_drift: f64,
    /// Standard deviation of the scaled model's relative moment-arm error, per subject
    /// (the true arms are the model's × (1 + error); the method uses the model's).
    pub moment_arm_error: f64,
    /// Standard deviation of the isometric protocol's relative stiffness error, per subject
    /// (the true tendon is Table 2-1's stiffness × (1 + error); the method uses Table 2-1's).
    pub stiffness_error: f64,
    /// Tibialis anterior force at full intensity as a fraction of its F_max (225 kPa);
    /// its dorsiflexion moment lowers the net moment while it is active (260°–360°).
    pub co_contraction: f64,
    /// Standard deviation of the inverse dynamics' white noise, N·m.
    pub net_moment: f64,
}

impl AchillesNoise {
    /// Digitising only (±0.15 mm): the truth otherwise.
    pub fn none() -> Self {
        Self {
            mtj_digitising: 1.5e-4,
            mtj_drift: 0.0,
            moment_arm_error: 0.0,
            stiffness_error: 0.0,
            co_contraction: 0.0,
            net_moment: 0.0,
        }
    }

    /// Errors of the size the thesis's experiment suggests, tuned so that Figure 2-13's
    /// 91 ± 10 % counts land near the thesis's (`docs/figures.md`).
    pub fn thesis_like() -> Self {
        Self {
            mtj_digitising: 1.5e-4,
            mtj_drift: 4e-4,
            moment_arm_error: 0.05,
            stiffness_error: 0.05,
            co_contraction: 1.0,
            net_moment: 0.5,
        }
    }
}

/// Cycles of crank angle (360 samples each) of a synthetic chapter 2 trial at 80 r.p.m.
pub const ACHILLES_CYCLES: usize = 5;

/// A synthetic chapter 2 trial: what the Achilles-force method (2.2.5) measures and
/// the truth it should recover. The lab's PCSA fractions are
/// [`achilles_pcsa_fractions`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AchillesTrial {
    /// Crank angle, rad in [0, 2π), 360 samples per cycle.
    pub crank_angle: Vec<f64>,
    /// AT length from the digitised MTJ (probe, calibration and calcaneus markers), m.
    pub tendon_length: Vec<f64>,
    /// True AT force, N: it starts at 315° and peaks at 100° of the crank cycle.
    pub true_force: Vec<f64>,
    /// Effective moment arm of the triceps surae (Eq. 2-2), m.
    pub moment_arm: Vec<f64>,
    /// Net ankle moment from "inverse dynamics": the true AT moment (true force × true
    /// moment arm) / 0.91, less the tibialis anterior's moment, with the noise of
    /// [`AchillesNoise::net_moment`], N·m.
    pub net_moment: Vec<f64>,
    /// The trial's EMG scale factor c_e (2.2.5).
    pub excitation_scale: f64,
    /// Knee flexion from the pedalling linkage ([`Pedalling`]), rad (0 straight).
    pub knee_flexion: Vec<f64>,
    /// Ankle dorsiflexion (plantarflexion negative), rad.
    pub ankle_dorsiflexion: Vec<f64>,
    /// MTU lengths of the triceps surae from the subject's scaled paths ([`ScaledLeg`]), m.
    pub mtu_length: TricepsSurae<Vec<f64>>,
    /// Plantarflexion moment arms of the triceps surae (positive), m; [`moment_arm`](Self::moment_arm)
    /// is their PCSA-weighted mean (Eq. 2-2).
    pub moment_arms: TricepsSurae<Vec<f64>>,
    /// Pedal reaction force normal to the crank (effective, propulsive positive), N:
    /// one leg's share of a crank torque whose cycle mean is the load.
    pub effective_pedal_force: Vec<f64>,
    /// Pedal reaction force along the crank (ineffective, towards the bottom bracket positive), N.
    pub radial_pedal_force: Vec<f64>,
    /// Normalised EMG intensities of the triceps surae (1: the maximum-effort reference).
    pub intensity: TricepsSurae<Vec<f64>>,
    /// Normalised EMG intensity of the tibialis anterior (active in the upstroke only).
    pub tibialis_anterior_intensity: Vec<f64>,
    /// The cycle means of [`intensity`](Self::intensity): the subject's intensities at this
    /// load (the load's, times a subject factor), behind c_e.
    pub mean_intensity: TricepsSurae<f64>,
    /// The true effective moment arm ([`moment_arm`](Self::moment_arm) is the scaled
    /// model's, which the method uses), m.
    pub true_moment_arm: Vec<f64>,
    /// The true AT linear stiffness at the MTJ (Table 2-1's is what was measured), N/m.
    pub true_stiffness: f64,
}

/// PCSA fractions of the synthetic chapter 2 lab's triceps surae: the volumes
/// and optimal fibre lengths of OpenSim's Rajagopal et al. (2016) model
/// ([`ScaledLeg`]; the fractions do not change with scaling).
///
/// # Errors
/// None for the model's constants (the crate's checks run on them).
pub fn achilles_pcsa_fractions() -> Result<TricepsSurae<f64>> {
    ScaledLeg::new(RAJAGOPAL_HEIGHT, RAJAGOPAL_MASS)?.triceps_surae_pcsa().fractions()
}

/// Burst shape (peak 1) centred at `centre_deg` with concentration `kappa` (a von Mises bump).
fn burst(deg: f64, centre_deg: f64, kappa: f64) -> f64 {
    (kappa * ((deg - centre_deg).to_radians().cos() - 1.0)).exp()
}

/// True AT force shape (0…1) at crank angle `deg`: rises from 315° to a peak at 100°,
/// falls to zero at 260°.
fn achilles_force_shape(deg: f64) -> f64 {
    let d = deg.rem_euclid(360.0);
    if (260.0..315.0).contains(&d) {
        0.0
    } else {
        let since_onset = (d - 315.0).rem_euclid(360.0);
        let quarter = core::f64::consts::FRAC_PI_2;
        if since_onset <= 145.0 {
            (quarter * since_onset / 145.0).sin().powi(2)
        } else {
            (quarter * (since_onset - 145.0) / 160.0).cos().powi(2)
        }
    }
}

/// A synthetic chapter 2 trial of a Table 2-1 subject at `load` (see [`AchillesTrial`]):
/// the true tendon is the subject's (slack length, stiffness); the MTJ carries the
/// gastrocnemii's share of the force (F = c_e F(l)); the foot and shank move with the
/// crank; the MTJ is digitised in the probe's image with 0.15 mm noise (seeded) and
/// taken back to the lab frame through the probe pose and calibration, and the
/// calcaneus insertion is estimated from its marker.
///
/// The subject's leg is OpenSim's Rajagopal model scaled to their height and mass
/// ([`ScaledLeg`]), pedalling through [`Pedalling`]; the moment arms and MTU lengths
/// come from its paths at the linkage's knee and ankle angles. Each subject (by
/// number, not by `seed`) has their own ankle pattern (mean ± 3°, amplitude ± 15 %,
/// phase ± 8°; 2° more dorsiflexion at 44 than at 14 N·m), burst timing (± 8°) and intensity factors (log-normal, 20 %) of
/// MG, LG and SOL, the same at every load, and their own systematic errors of
/// moment arm and stiffness ([`AchillesNoise`]); `seed` draws the digitising noise,
/// the tracking drift and the inverse dynamics' noise.
///
/// # Errors
/// An F_max outside (0, 10⁵] N, a peak force fraction outside [0, 1] or an intensity
/// outside (0, 1]; a noise term negative or not finite, a relative error above 0.2 or
/// a co-contraction above 1; a height or mass [`ScaledLeg::new`] rejects; a slack length or
/// stiffness the tendon rejects; any error of the crate's own geometry functions
/// (none for Table 2-1's subjects).
pub fn achilles_trial(
    subject: &crate::thesis::FemaleSubject,
    load: &AchillesLoad,
    noise: &AchillesNoise,
    seed: u64,
) -> Result<AchillesTrial> {
    use crate::achilles::{
        calcaneus_insertion, effective_moment_arm, emg_scale_factor, image_point_to_lab, probe_pose,
        tendon_length,
    };
    use nalgebra::{Isometry3, Point2, Point3, Translation3, UnitQuaternion, Vector3};
    check_input("subject.max_isometric_force", subject.max_isometric_force, "in (0, 1e5] N", |f| {
        f > 0.0 && f <= 1e5
    })?;
    check_input("load.peak_force_fraction", load.peak_force_fraction, "in [0, 1]", |f| {
        (0.0..=1.0).contains(&f)
    })?;
    check_input("load.crank_torque", load.crank_torque, "in [0, 200] N·m", |t| (0.0..=200.0).contains(&t))?;
    for (name, v) in [
        ("load.intensity.medial_gastrocnemius", load.intensity.medial_gastrocnemius),
        ("load.intensity.lateral_gastrocnemius", load.intensity.lateral_gastrocnemius),
        ("load.intensity.soleus", load.intensity.soleus),
    ] {
        check_input(name, v, "in (0, 1]", |i| i > 0.0 && i <= 1.0)?;
    }
    for (name, v) in [
        ("noise.mtj_digitising", noise.mtj_digitising),
        ("noise.mtj_drift", noise.mtj_drift),
        ("noise.moment_arm_error", noise.moment_arm_error),
        ("noise.stiffness_error", noise.stiffness_error),
        ("noise.co_contraction", noise.co_contraction),
        ("noise.net_moment", noise.net_moment),
    ] {
        check_input(name, v, "finite and ≥ 0", |x| x >= 0.0)?;
    }
    check_input("noise.moment_arm_error", noise.moment_arm_error, "at most 0.2", |x| x <= 0.2)?;
    check_input("noise.stiffness_error", noise.stiffness_error, "at most 0.2", |x| x <= 0.2)?;
    check_input("noise.co_contraction", noise.co_contraction, "at most 1", |x| x <= 1.0)?;
    let leg = ScaledLeg::new(subject.height, subject.mass)?;
    let fractions = leg.triceps_surae_pcsa().fractions()?;
    // The subject's own pedalling and EMG (by subject number: the same at every load).
    let mut own = Normal::new(0xC4A2_0000 + u64::from(subject.subject));
    let mut pedalling = Pedalling::for_height(subject.height);
    pedalling.ankle_mean += 3f64.to_radians() * own.sample();
    pedalling.ankle_amplitude *= 1.0 + 0.15 * own.sample();
    pedalling.ankle_phase += 8f64.to_radians() * own.sample();
    let timing = 8.0 * own.sample();
    // Heavier loads drop the heel a little (2° more dorsiflexion at 44 than at 14 N·m).
    let weight = ((load.crank_torque - 14.0) / 30.0).clamp(0.0, 1.0);
    pedalling.ankle_mean += 2f64.to_radians() * weight;
    let mut factor = || (0.2 * own.sample()).exp();
    let factors = [factor(), factor(), factor()];
    // The subject's systematic errors: the scaled model's moment arms and the isometric stiffness.
    let arm_scale = (1.0 + noise.moment_arm_error * own.sample()).clamp(0.5, 1.5);
    let true_stiffness = subject.stiffness * (1.0 + noise.stiffness_error * own.sample()).clamp(0.5, 1.5);
    let per_cycle = 360;
    // EMG bursts (von Mises bumps at MG 110°, LG 120°, SOL 95°, TA 330°), scaled to the
    // subject's mean intensities and clipped at the maximum-effort reference (1).
    let targets = [
        load.intensity.medial_gastrocnemius * factors[0],
        load.intensity.lateral_gastrocnemius * factors[1],
        load.intensity.soleus * factors[2],
        0.04 + 0.04 * weight,
    ];
    let bursts = [(110.0, 1.2), (120.0, 1.2), (95.0, 1.0), (330.0, 2.5)];
    let cycle_intensity: Vec<Vec<f64>> = bursts
        .iter()
        .zip(targets)
        .map(|(&(centre, kappa), target)| {
            let shape: Vec<f64> = (0..per_cycle).map(|d| burst(d as f64, centre + timing, kappa)).collect();
            let mean = shape.iter().sum::<f64>() / per_cycle as f64;
            shape.iter().map(|v| (target * v / mean).min(1.0)).collect()
        })
        .collect();
    let cycle_mean = |m: usize| cycle_intensity[m].iter().sum::<f64>() / per_cycle as f64;
    let mean_intensity = TricepsSurae {
        medial_gastrocnemius: cycle_mean(0),
        lateral_gastrocnemius: cycle_mean(1),
        soleus: cycle_mean(2),
    };
    let excitation = TricepsSurae {
        medial_gastrocnemius: mean_intensity.medial_gastrocnemius.sqrt(),
        lateral_gastrocnemius: mean_intensity.lateral_gastrocnemius.sqrt(),
        soleus: mean_intensity.soleus.sqrt(),
    };
    let c_e = emg_scale_factor(&excitation, &fractions)?;
    let truth = PiecewiseLinearTendon::with_thesis_toe(subject.slack_length, true_stiffness)?;
    let n = per_cycle * ACHILLES_CYCLES;
    // Image-to-probe calibration (Prager et al. 1998): image plane 15 mm below the triad, rotated 90° about x.
    let calibration = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, -0.015),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), core::f64::consts::FRAC_PI_2),
    );
    let mut rng = Normal::new(seed);
    let tracking = drift(n, noise.mtj_drift, &mut rng)?;
    let tibialis_force = noise.co_contraction
        * leg.max_isometric_force(AnkleMuscle::TibialisAnterior, THESIS_SPECIFIC_TENSION);
    let series = || Vec::with_capacity(n);
    let triple =
        || TricepsSurae { medial_gastrocnemius: series(), lateral_gastrocnemius: series(), soleus: series() };
    let mut trial = AchillesTrial {
        crank_angle: series(),
        tendon_length: series(),
        true_force: series(),
        moment_arm: series(),
        net_moment: series(),
        excitation_scale: c_e,
        knee_flexion: series(),
        ankle_dorsiflexion: series(),
        mtu_length: triple(),
        moment_arms: triple(),
        effective_pedal_force: series(),
        radial_pedal_force: series(),
        intensity: triple(),
        tibialis_anterior_intensity: series(),
        mean_intensity,
        true_moment_arm: series(),
        true_stiffness,
    };
    let per_leg = 0.5 * load.crank_torque / pedalling.crank_length;
    for i in 0..n {
        let theta = (i % per_cycle) as f64 * TAU / per_cycle as f64;
        let deg = theta.to_degrees();
        let f = load.peak_force_fraction * subject.max_isometric_force * achilles_force_shape(deg);
        // Below slack when unloaded.
        let l_true = if f > 0.0 {
            truth.length_at_force(f / c_e)
        } else {
            truth.slack_length() - 0.001 * (core::f64::consts::PI * (deg - 260.0) / 55.0).sin().max(0.0)
        };
        let tilt = 0.15 * theta.sin();
        let along = Vector3::new(tilt.sin(), 0.0, tilt.cos());
        let outward = Vector3::new(tilt.cos(), 0.0, -tilt.sin());
        let insertion = Point3::new(0.1 * theta.cos(), 0.3, 0.1 * theta.sin());
        let mtj = insertion + along * l_true;
        let origin = mtj + outward * 0.03;
        let pose = probe_pose(&origin, &(origin + along * 0.05), &(origin + Vector3::y() * 0.04))?;
        let in_image = (pose * calibration).inverse() * mtj;
        // Digitising noise, uniform in ±mtj_digitising, and the tracking drift along the
        // tendon (the image's x axis is the probe's, along the tendon).
        let mut jitter = || noise.mtj_digitising * (2.0 * rng.uniform() - 1.0);
        let digitised = Point2::new(in_image.x + tracking[i] + jitter(), in_image.y + jitter());
        let marker = insertion + outward * (0.012 + 0.004);
        let estimated_insertion = calcaneus_insertion(&marker, &outward, 0.012, 0.004)?;
        let junction = image_point_to_lab(&digitised, &calibration, &pose)?;
        let (knee, ankle) = pedalling.joint_angles(theta).ok_or(crate::Error::InvalidInput {
            name: "subject.height",
            value: subject.height,
            expected: "a leg that reaches the pedal through the whole crank cycle",
        })?;
        let at = |m: AnkleMuscle| leg.length_and_plantarflexion_arm(m, knee, ankle);
        let (mg, lg, sol) = (
            at(AnkleMuscle::MedialGastrocnemius),
            at(AnkleMuscle::LateralGastrocnemius),
            at(AnkleMuscle::Soleus),
        );
        let arms = TricepsSurae { medial_gastrocnemius: mg.1, lateral_gastrocnemius: lg.1, soleus: sol.1 };
        let arm = effective_moment_arm(&arms, &fractions)?;
        trial.crank_angle.push(theta);
        trial.tendon_length.push(tendon_length(&estimated_insertion, &junction)?);
        trial.true_force.push(f);
        trial.moment_arm.push(arm);
        // Inverse dynamics: the true AT moment over the triceps surae's 91 %, less the
        // tibialis anterior's dorsiflexion moment (its arm is negative), with white noise.
        let true_arm = arm * arm_scale;
        let tibialis =
            at(AnkleMuscle::TibialisAnterior).1 * tibialis_force * cycle_intensity[3][i % per_cycle].sqrt();
        trial.true_moment_arm.push(true_arm);
        trial.net_moment.push(
            f * true_arm / crate::achilles::THESIS_TRICEPS_SURAE_SHARE
                + tibialis
                + noise.net_moment * rng.sample(),
        );
        trial.knee_flexion.push(knee);
        trial.ankle_dorsiflexion.push(ankle);
        for (series, value) in [
            (&mut trial.mtu_length.medial_gastrocnemius, mg.0),
            (&mut trial.mtu_length.lateral_gastrocnemius, lg.0),
            (&mut trial.mtu_length.soleus, sol.0),
            (&mut trial.moment_arms.medial_gastrocnemius, mg.1),
            (&mut trial.moment_arms.lateral_gastrocnemius, lg.1),
            (&mut trial.moment_arms.soleus, sol.1),
            (&mut trial.intensity.medial_gastrocnemius, cycle_intensity[0][i % per_cycle]),
            (&mut trial.intensity.lateral_gastrocnemius, cycle_intensity[1][i % per_cycle]),
            (&mut trial.intensity.soleus, cycle_intensity[2][i % per_cycle]),
            (&mut trial.tibialis_anterior_intensity, cycle_intensity[3][i % per_cycle]),
        ] {
            series.push(value);
        }
        // One leg's crank torque: peak near 100°, slightly negative in the upstroke, mean half the load.
        let phase = (deg - 100.0).to_radians();
        trial.effective_pedal_force.push(per_leg * (1.0 + 1.8 * phase.cos() + 0.45 * (2.0 * phase).cos()));
        trial.radial_pedal_force.push(per_leg * (0.6 + 0.9 * (deg - 160.0).to_radians().cos()));
    }
    Ok(trial)
}
