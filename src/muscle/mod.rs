//! Hill-type muscles: the one-element (Eq. 3-1) and two-element slow/fast (Eq. 3-2)
//! models of thesis chapter 3, and their parameters (Eq. 3-3).
//!
//! A muscle is a struct of components (force-length, passive, force-velocity)
//! plus [`MuscleParameters`]; its force is a pure function of a state. Two ways in:
//!
//! - one state: [`OneElementMuscle::force`] / [`TwoElementMuscle::force`] take a
//!   named-field state, validate it and return the active, passive and
//!   along-tendon parts;
//! - a whole trial: [`OneElementMuscle::force_series_into`] and friends take
//!   equally sampled fascicle length, pennation and activation series, derive
//!   fascicle velocity from length (central differences, optionally periodic
//!   for one crank cycle), validate everything once and then run a loop that
//!   neither checks nor allocates.

mod one_element;
mod parameters;
mod two_element;

pub use one_element::{
    MuscleForce, OneElementMuscle, OneElementState, OneElementTrial, force_series, force_series_into,
};
pub use parameters::{
    MAX_ISOMETRIC_FORCE, MAX_NORMALIZED_LENGTH, MuscleParameters, NORMALIZING_LENGTH_RANGE,
    NormalizingLength, THESIS_SPECIFIC_TENSION, max_isometric_force_from_volume,
};
pub use two_element::{
    THESIS_FAST_SCALE, TwoElementForce, TwoElementMuscle, TwoElementState, TwoElementTrial,
};

use crate::error::Result;
use crate::force_length::{LocalExpansion, OttenForceLength, QuadraticPassiveForceLength};
use crate::force_velocity::HillForceVelocity;
use crate::num::half_pi;
use crate::series::{
    Boundary, central_difference, check_buffer, check_input, check_min_len, check_pennations, check_same_len,
    check_sample_interval,
};
use num_traits::Float;

/// F_max and the normalising length l_0 that scale a normalised muscle model: the one
/// `parameters` of every fascicle and fibre force model, the supertrait of [`FascicleForce`]
/// and of [`UnitFiber`](crate::musculotendon::UnitFiber), so that a model implementing both
/// has one method of that name.
pub trait Scaled<T: Float> {
    /// F_max and the normalising length l_0.
    fn parameters(&self) -> &MuscleParameters<T>;
}

crate::forward::forward_to_pointee!(Scaled {
    fn parameters(&self) -> &MuscleParameters<T>;
});

/// A fascicle force model driven by one activation: what the geometry solvers
/// of chapter 4 need (Eq. 4-5). Object-safe; [`OneElementMuscle`] implements it.
///
/// # Implementing it
/// [`Scaled::parameters`] gives F_max and l_0, and
/// [`normalized_fascicle_force`](Self::normalized_fascicle_force) the force over F_max at a
/// normalised length, velocity and activation; the one other method, the opt-in fast path
/// [`separable_active`](Self::separable_active), has a default. A model
/// with a linear force-velocity relation over the thesis's curves:
/// ```
/// use musculotendon::ForceLength;
/// use musculotendon::force_length::{OttenForceLength, QuadraticPassiveForceLength};
/// use musculotendon::muscle::{FascicleForce, MuscleParameters, Scaled};
/// struct LinearHill { parameters: MuscleParameters<f64> }
/// impl Scaled<f64> for LinearHill {
///     fn parameters(&self) -> &MuscleParameters<f64> { &self.parameters }
/// }
/// impl FascicleForce<f64> for LinearHill {
///     fn normalized_fascicle_force(&self, l: f64, v: f64, a: f64) -> f64 {
///         let active = OttenForceLength::thesis().force(l) * (1.0 + v / 7.5).clamp(0.0, 1.5);
///         a * active + QuadraticPassiveForceLength::thesis().force(l)
///     }
/// }
/// let muscle = LinearHill { parameters: MuscleParameters::from_fascicle_slack_length(1000.0, 0.05)? };
/// assert_eq!(muscle.normalized_fascicle_force(1.0, 0.0, 1.0), 1.0);
/// musculotendon::testing::check_fascicle_force(&muscle, &Default::default())?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait FascicleForce<T: Float>: Scaled<T> {
    /// Normalised fascicle force F̂_f = â F̂_a(l̂) F̂_a(v̂) + F̂_p(l̂) (Eq. 4-5) at
    /// normalised length l̂ = l_f/l_0, normalised velocity v̂ = v_f/l_0 and activation â.
    fn normalized_fascicle_force(&self, normalized_length: T, normalized_velocity: T, activation: T) -> T;

    /// The model as a [`SeparableActive`] model, for solvers that evaluate it
    /// many times near one length (the geometry trial); `None`, the default,
    /// where it is not one. A model implementing `SeparableActive` returns
    /// `Some(self)`.
    fn separable_active(&self) -> Option<&dyn SeparableActive<T>> {
        None
    }

    /// The force's parts at a state, as OpenSim reports them
    /// ([`FiberForceParts`]); `None`, the default, where the model does not
    /// split its force so.
    fn force_parts(
        &self,
        normalized_length: T,
        normalized_velocity: T,
        activation: T,
    ) -> Option<FiberForceParts<T>> {
        let _ = (normalized_length, normalized_velocity, activation);
        None
    }

    /// The passive curve's integral ∫ F̂_p dl̂ to l̂ ([`ForceLength::integral`](crate::ForceLength::integral)):
    /// the fibre's normalised elastic energy; `None`, the default, where the
    /// model offers none.
    fn passive_integral(&self, normalized_length: T) -> Option<T> {
        let _ = normalized_length;
        None
    }
}

crate::forward::forward_to_pointee!(FascicleForce {
    fn normalized_fascicle_force(&self, normalized_length: T, normalized_velocity: T, activation: T) -> T;
    fn separable_active(&self) -> Option<&dyn SeparableActive<T>>;
    fn force_parts(&self, normalized_length: T, normalized_velocity: T, activation: T) -> Option<FiberForceParts<T>>;
    fn passive_integral(&self, normalized_length: T) -> Option<T>;
});

/// A fibre's normalised force split as OpenSim reports it: F̂_f = â F̂_a(l̂)
/// F̂_v(v̂) + F̂_p(l̂) + d, with OpenSim's names.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FiberForceParts<T> {
    /// The activation the curves take (OpenSim's Millard and Thelen fibres clamp it at a_min).
    pub activation: T,
    /// F̂_a(l̂), OpenSim's `getActiveForceLengthMultiplier`.
    pub active_force_length_multiplier: T,
    /// F̂_v(v̂), OpenSim's `getForceVelocityMultiplier`.
    pub force_velocity_multiplier: T,
    /// F̂_p(l̂), OpenSim's `getPassiveForceMultiplier` (elastic).
    pub passive_force_multiplier: T,
    /// The normalised damping force d (Millard's fibre damping; 0 elsewhere).
    pub damping: T,
}

impl<T: Float> FiberForceParts<T> {
    /// â F̂_a F̂_v: the active part.
    pub fn active(&self) -> T {
        self.activation * self.active_force_length_multiplier * self.force_velocity_multiplier
    }

    /// F̂_p + d: the passive part (OpenSim's `getPassiveFiberForce` counts the damping in it).
    pub fn passive(&self) -> T {
        self.passive_force_multiplier + self.damping
    }
}

/// A fascicle force model whose active force-length factor F̂_a(l̂) of Eq. 4-5
/// can be supplied from outside: the opt-in fast path of the geometry trial.
/// A solver step evaluates the force at a few lengths within about 10⁻⁷ of
/// each other; the trial expands F̂_a about the first
/// ([`active_expansion`](Self::active_expansion)) and passes the expansion's
/// value at the others ([`normalized_fascicle_force_with_active`](Self::normalized_fascicle_force_with_active)),
/// skipping the curve's transcendentals. [`OneElementMuscle`] implements it
/// (and returns itself from [`FascicleForce::separable_active`]); a model of
/// one's own need not.
///
/// [`check_fascicle_force`](crate::testing::check_fascicle_force) checks that
/// the two methods give the model's own force.
pub trait SeparableActive<T: Float> {
    /// The active force-length curve's local expansion at l̂
    /// ([`ForceLength::local_expansion`](crate::ForceLength::local_expansion));
    /// `None` where the curve offers none.
    fn active_expansion(&self, normalized_length: T) -> Option<LocalExpansion<T>>;

    /// F̂_f as [`FascicleForce::normalized_fascicle_force`] with F̂_a(l̂) given
    /// (the expansion's value at l̂).
    fn normalized_fascicle_force_with_active(
        &self,
        active_force_length: T,
        normalized_length: T,
        normalized_velocity: T,
        activation: T,
    ) -> T;
}

/// The thesis's one-element muscle type (3.2.1): Otten active curve (Eq. 3-4),
/// quadratic passive curve (Eq. 3-5/3-6), Hill force-velocity (Eq. 3-7/3-8).
/// Built by [`OneElementMuscle::thesis`].
pub type ThesisOneElementMuscle<T> =
    OneElementMuscle<T, OttenForceLength<T>, QuadraticPassiveForceLength<T>, HillForceVelocity<T>>;

/// The thesis's two-element muscle type (3.2.1, Eq. 3-2), built by [`TwoElementMuscle::thesis`].
pub type ThesisTwoElementMuscle<T> = TwoElementMuscle<
    T,
    OttenForceLength<T>,
    QuadraticPassiveForceLength<T>,
    HillForceVelocity<T>,
    HillForceVelocity<T>,
>;

/// What a fascicle length must be, in words.
pub(crate) const FASCICLE_LENGTH_DOMAIN: &str =
    "in (0, 5 l_0] (MAX_NORMALIZED_LENGTH; a length in mm with l_0 in m?)";

fn fascicle_length_ok<T: Float>(length: T, l0: T) -> bool {
    length > T::zero() && length <= l0 * crate::num::lit(parameters::MAX_NORMALIZED_LENGTH)
}

/// Validates the kinematic part of a single state.
fn check_state_kinematics<T: Float>(
    l0: T,
    fascicle_length: T,
    fascicle_velocity: T,
    pennation: T,
) -> Result<()> {
    check_input("fascicle_length", fascicle_length, FASCICLE_LENGTH_DOMAIN, |l| fascicle_length_ok(l, l0))?;
    check_input("fascicle_velocity", fascicle_velocity, "finite", |_| true)?;
    check_input("pennation", pennation, "in [0, π/2) rad", |b| b >= T::zero() && b < half_pi())
}

fn check_state_activation<T: Float>(name: &'static str, activation: T) -> Result<()> {
    check_input(name, activation, "in [0, 1]", |a| a >= T::zero() && a <= T::one())
}

/// Validates the kinematic series of a trial (shared by both muscles).
fn check_trial_kinematics<T: Float>(
    l0: T,
    fascicle_length: &[T],
    pennation: &[T],
    sample_interval: T,
    boundary: Boundary,
) -> Result<()> {
    check_sample_interval(sample_interval)?;
    check_min_len("fascicle_length", fascicle_length, boundary.min_samples())?;
    check_same_len("pennation", pennation, "fascicle_length", fascicle_length)?;
    check_fascicle_lengths("fascicle_length", fascicle_length, l0)?;
    check_pennations("pennation", pennation)
}

/// Fascicle lengths in (0, 5 l_0] ([`FASCICLE_LENGTH_DOMAIN`]), the first offender named.
pub(crate) fn check_fascicle_lengths<T: Float>(series: &'static str, values: &[T], l0: T) -> Result<()> {
    crate::series::check_each(series, values, FASCICLE_LENGTH_DOMAIN, |l| fascicle_length_ok(l, l0))
}

/// The plausibility report of a validated trial (shared by both muscles):
/// the fibre checks, and shortening where `floored(v̂)` (the force-velocity
/// curve gives no force there).
fn trial_report<T: Float>(
    parameters: &MuscleParameters<T>,
    fascicle_length: &[T],
    pennation: &[T],
    sample_interval: T,
    boundary: Boundary,
    floored: impl Fn(T) -> bool,
) -> crate::plausibility::Report {
    let mut report = crate::plausibility::Report::default();
    let inv_l0 = T::one() / parameters.normalizing_length();
    report.fibre("fascicle_length", fascicle_length, inv_l0, pennation);
    let inv_two_dt = T::one() / (sample_interval + sample_interval);
    report.scan(
        crate::plausibility::Concern::BeyondMaxShorteningVelocity,
        "fascicle velocity (from fascicle_length)",
        fascicle_length,
        |i, _| central_difference(fascicle_length, i, inv_two_dt, boundary),
        |_, v| v < T::zero() && floored(v * inv_l0),
    );
    report
}

/// The unchecked trial loop shared by both muscles.
///
/// For each sample it hands `fascicle_force(i, l̂, v̂)` the normalised length and
/// velocity and writes F_max · fascicle_force · cos β into `out`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn run_trial<T: Float>(
    parameters: &MuscleParameters<T>,
    fascicle_length: &[T],
    pennation: &[T],
    sample_interval: T,
    boundary: Boundary,
    out: &mut [T],
    fascicle_force: impl Fn(usize, T, T) -> T,
) -> Result<()> {
    check_buffer("out", out, fascicle_length.len())?;
    let inv_l0 = T::one() / parameters.normalizing_length();
    // 1/(2Δt) is finite for a normal Δt, but inv_l0/(2Δt) need not be: the
    // two factors are applied apart (a zero difference stays 0, not 0 · ∞).
    let inv_two_dt = T::one() / (sample_interval + sample_interval);
    let f_max = parameters.max_isometric_force();
    for (i, (o, (&l, &beta))) in out.iter_mut().zip(fascicle_length.iter().zip(pennation)).enumerate() {
        let v_hat = central_difference(fascicle_length, i, inv_two_dt, boundary) * inv_l0;
        *o = f_max * fascicle_force(i, l * inv_l0, v_hat) * beta.cos();
    }
    Ok(())
}
