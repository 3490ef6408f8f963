//! # musculotendon
//!
//! Hill-type muscle-tendon models driven by measured data: ultrasound fascicle
//! lengths and pennation angles, EMG-derived activations, tendon lengths.
//! The crate implements, as reusable components, the models and methods of
//! the PhD thesis of T. Dick on the gastrocnemii and Achilles tendon during cycling
//! (Simon Fraser University): the one-element and two-element (slow/fast)
//! Hill models of chapter 3, and the metrics they are scored with.
//!
//! ## Ten lines: drive the thesis's one-element MG model and score it
//!
//! ```
//! use musculotendon::prelude::*;
//!
//! // Medial gastrocnemius, Table 3-1 subject 1: F_max = 1179 N; l0 = 55 mm (assumed).
//! let mg = OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1179.0, 0.055)?);
//! // One synthetic crank cycle at 80 r.p.m., 100 samples (0.75 s).
//! let n = 100;
//! let dt = 0.75 / n as f64;
//! let phase = |i: usize| 2.0 * std::f64::consts::PI * i as f64 / n as f64;
//! let length: Vec<f64> = (0..n).map(|i| 0.055 * (1.0 + 0.08 * phase(i).sin())).collect();
//! let pennation = vec![0.35; n];
//! let excitation: Vec<f64> = (0..n).map(|i| 0.4 * (1.0 + phase(i).cos()) / 2.0).collect();
//! let activation = periodic_activation(&ZajacActivation::total(), &excitation, dt, 1e-12, 100)?;
//! let force = mg.force_series(&OneElementTrial {
//!     fascicle_length: &length, pennation: &pennation, activation: &activation,
//!     sample_interval: dt, boundary: Boundary::Periodic,
//! })?;
//! // Score against a reference force (here a scaled copy, so r² = 1).
//! let reference: Vec<f64> = force.iter().map(|f| 0.9 * f).collect();
//! let score = Comparison::new(&force, &reference, mg.parameters().max_isometric_force())?;
//! assert!((score.r_squared - 1.0).abs() < 1e-9);
//! # Ok::<(), musculotendon::Error>(())
//! ```
//!
//! ## Conventions (stated once, here)
//!
//! - **SI units at the API**: lengths in m, time in s, force in N, stiffness in
//!   N/m, stress in Pa, angles in rad. The thesis quotes mm, N/mm, ms and
//!   degrees; presets convert.
//! - **Normalised quantities say so**: `normalized_length` = l_f / l_0 and
//!   `normalized_velocity` = v_f / l_0 (in l_0 per second, equivalent to strain
//!   rate); curve outputs are force / F_max. l_0 is
//!   [`MuscleParameters::normalizing_length`](muscle::MuscleParameters::normalizing_length).
//! - **Shortening velocity is negative**, lengthening positive (thesis 3.2.1).
//!   The maximum intrinsic speed v0 is given positive and used as −v0.
//! - **Pennation** β is in [0, π/2); the muscle force along the line of action
//!   is the fascicle force times cos β.
//! - **Activation and excitation** are normalised to [0, 1].
//! - **Series** are equally sampled, sample `i` at time `i · sample_interval`.
//!   A periodic series (one crank cycle) must not repeat its first sample at the end.
//! - **Strain** in the thesis (Eq. 1-1) is ε = (l − l0)/l, dividing by the
//!   current length, not the conventional (l − l0)/l0; the crate uses
//!   normalised lengths l/l0 instead and says which wherever strain appears.
//! - **Spelling**: identifiers say "fiber", as OpenSim does (`fiber_length`,
//!   `optimal_fiber_length`, `FiberForceParts`), and OpenSim's properties keep
//!   OpenSim's names (Rust fields in snake case, the OpenSim name in each
//!   field's doc; Python keywords as OpenSim spells them, `FmaxTendonStrain`);
//!   the prose of the docs says "fibre". The thesis's own quantities keep the
//!   thesis's words (`fascicle_length`, `fascicle_slack_length`).
//! - **OpenSim's conventions** are followed where the crate mirrors OpenSim
//!   (names, defaults, a unit's starting state: [`musculotendon::Start::Default`]);
//!   (a Millard or Thelen fibre clamped at OpenSim's least length:
//!   [`musculotendon::OpenSimUnit`]); where it departs, the API says so: an
//!   excitation outside [0, 1] is refused unless clamped out loud
//!   ([`musculotendon::clamp_excitation`]), uneven times are refused unless
//!   resampled out loud ([`io::Table::resample`]).
//!
//! ## Errors and the hot path
//!
//! Constructors validate parameters and return [`Result`]; functions over a
//! whole trial validate lengths, finiteness and ranges once and name the
//! offending series and sample in an [`Error`]. After that the evaluation loop
//! neither checks nor allocates. Nothing a user passes in panics. For sweeps
//! and calibrations, [`batch`] evaluates the thesis's models over
//! structure-of-arrays inputs with vectorised kernels, and its prepared
//! kernels (`batch_kernel()`) tabulate Otten's curve once for repeated batches
//! (see `docs/performance.md`).
//!
//! ## Map
//!
//! | module | thesis | what |
//! |---|---|---|
//! | [`activation`] | 3.2.4, Eq. 3-10 / 4-1, Table 3-3 | excitation → activation |
//! | [`force_length`] | 3.2.1, Eq. 3-4 to 3-6 | active and passive force-length curves |
//! | [`force_velocity`] | 3.2.1, Eq. 3-7, 3-8 | force-velocity curves |
//! | [`tendon`] | 2.2.5, Eq. 2-1 / 3-11 | tendon force-length |
//! | [`achilles`] | chapter 2, 3.2.5, Eq. 2-1, 2-2 | in vivo Achilles tendon force: lengths in 3D, slack, stiffness fits, c_e, moments, sensitivity |
//! | [`geometry`] | chapter 4, Eq. 4-2 to 4-12, Table 4-1 | 1D/2D/3D geometric models, trial solver, (C_apo, n) sweep |
//! | [`musculotendon`] | 1.4, 2.2.5, chapter 4 | musculotendon units: activation, fibre, pennation and tendon in series, equilibrium and trials from MTU length |
//! | [`muscle`] | 1.4, 3.2.1, Eq. 1-4, 3-1 to 3-3 | one- and two-element Hill muscles |
//! | [`emg`] | 2.2.4, 3.2.4, Eq. 3-9, Table 3-2 | wavelet intensity analysis, optimised wavelets, excitation |
//! | [`validation`] | 3.2.6 | r², RMSE and friends |
//! | [`thesis`] | Tables 2-1, 2-2, 3-1, 3-4, 4-1 | the published data and constants |
//! | [`synthetic`] | 3.3, 3.4.2 | a deterministic synthetic cycling lab with known ground truth |
//! | [`series`] | 3.2.1, 4.2.2 | derivatives of sampled series, validation |
//! | [`cycle`] | 2.2.4, 3.2.3, 4.2.2 | crank angle, cycles, resampling, 180° shift, Fourier fits |
//! | [`batch`] | Eq. 3-1, 3-2, 3-10 | vectorised batch kernels of the thesis's models (f64, f32) |
//! | [`fastmath`] | — | branch-free exp, ln, cos for the kernels |
//! | [`opensim`] | — | OpenSim 4.6's De Groote (2016) curves and first-order activation, as components |
//! | [`mujoco`] | — | MuJoCo's muscle gain, bias and activation dynamics, as components |
//! | [`roots`] | — | the crate's one bracketed root finder (bracket search, Brent), shared by the geometry and musculotendon solves |
//! | [`calibration`] | — | bounded non-linear least squares with standard errors, correlations and an identifiability check |
//! | [`emg_driven`] | — | EMG-driven activation as CEINMS calibrates it: electromechanical delay, Lloyd & Besier's (2003) recursive filter, exponential or Manal & Buchanan's (2003) shape |
//! | [`signal`] | 3.2.4 | signal conditioning as scipy.signal: Butterworth filters, filtfilt, notch, envelope, Savitzky–Golay, residual analysis |
//! | [`lab`] | — | `LabTrial`: named channels with units on a uniform time base (trim, resample, cycles) |
//! | [`io`] | — | lab files (feature `io`, default): C3D, OpenSim `.sto`/`.mot`/`.trc`/`.osim`, MuscleAnalysis, CSV (`docs/lab-data.md`) |
//!
//! `docs/equations.md` in the repository maps every thesis equation to the item
//! that implements it.

// The lint policy is the workspace's (`Cargo.toml`, `[workspace.lints]`): `unsafe` is denied everywhere
// but in `batch`, which calls its AVX2+FMA and AVX-512 builds after checking the CPU has those features,
// and issues prefetch hints (each carries its SAFETY argument); every public item is documented.

pub mod achilles;
pub mod activation;
#[allow(unsafe_code)]
pub mod batch;
mod bezier;
pub mod calibration;
pub mod cycle;
pub mod emg;
pub mod emg_driven;
pub mod error;
pub mod fastmath;
pub mod force_length;
pub mod force_velocity;
mod forward;
pub mod geometry;
#[cfg(feature = "io")]
pub mod io;
pub mod lab;
mod linalg;
pub mod mujoco;
pub mod muscle;
pub mod musculotendon;
mod num;
mod ode;
pub mod opensim;
mod persist;
pub mod plausibility;
pub mod roots;
pub mod series;
pub mod signal;
pub mod synthetic;
pub mod tendon;
pub mod testing;
pub mod thesis;
pub mod validation;

pub use activation::{Activation, ActivationDynamics, Excitation};
pub use error::{
    ChannelFault, Error, FitFault, FormatFault, IoFault, Result, TimeFault, TrialFault, UnsupportedFault,
    WriteFault,
};
pub use force_length::ForceLength;
pub use force_velocity::ForceVelocity;
pub use geometry::Geometry;
pub use tendon::{Tendon, TendonCurve};

/// The README's example, compiled and run as a doc test so it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

/// The musculotendon guide's examples, likewise.
#[cfg(doctest)]
#[doc = include_str!("../docs/musculotendon.md")]
pub struct MusculotendonGuideDoctests;

/// The calibration guide's examples, likewise.
#[cfg(doctest)]
#[doc = include_str!("../docs/calibration.md")]
pub struct CalibrationGuideDoctests;

/// The lab-data guide's examples, likewise.
#[cfg(all(doctest, feature = "io"))]
#[doc = include_str!("../docs/lab-data.md")]
pub struct LabDataGuideDoctests;

/// The items most programs need, for `use musculotendon::prelude::*`.
///
/// It does not bring the crate's one-parameter `Result` alias into scope, so
/// a user's own `Result<T, E>` keeps meaning `std`'s:
/// ```
/// use musculotendon::prelude::*;
/// fn parse(text: &str) -> Result<f64, std::num::ParseFloatError> {
///     text.parse()
/// }
/// let mg = OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1179.0, 0.055).unwrap());
/// assert_eq!(parse("1.5"), Ok(1.5));
/// # let _ = mg;
/// ```
pub mod prelude {
    pub use crate::activation::{
        Activation, ActivationDynamics, Excitation, ZajacActivation, activation_from_excitation,
        periodic_activation, summed_activation_scale,
    };
    pub use crate::error::Error;
    pub use crate::force_length::{
        ForceLength, GaussianForceLength, OttenForceLength, QuadraticPassiveForceLength, TabulatedOtten,
    };
    pub use crate::force_velocity::{ForceVelocity, HillForceVelocity, InvertibleForceVelocity};
    pub use crate::geometry::{
        ConstantArea, ConstantThickness, ConstantVolume, FixedPennation, Geometry, GeometryTrial,
        SolverSettings, solve_trial,
    };
    pub use crate::muscle::{
        FascicleForce, MuscleForce, MuscleParameters, OneElementMuscle, OneElementState, OneElementTrial,
        Scaled, ThesisOneElementMuscle, ThesisTwoElementMuscle, TwoElementForce, TwoElementMuscle,
        TwoElementState, TwoElementTrial,
    };
    pub use crate::series::{Boundary, derivative};
    pub use crate::tendon::{PiecewiseLinearTendon, Tendon, TendonCurve};
    pub use crate::validation::{Comparison, r_squared, rmse};
}
