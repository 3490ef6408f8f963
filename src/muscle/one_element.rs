//! The one-element Hill-type muscle, thesis Eq. 1-4 / Eq. 3-1.

use super::{
    MuscleParameters, check_state_activation, check_state_kinematics, check_trial_kinematics, run_trial,
};
use crate::error::Result;
use crate::force_length::{ForceLength, OttenForceLength, QuadraticPassiveForceLength};
use crate::force_velocity::{ForceVelocity, HillForceVelocity};
use crate::series::{Boundary, check_same_len, check_unit_interval};
use num_traits::Float;

/// The state a one-element muscle's force depends on. SI units; shortening negative.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OneElementState<T> {
    /// Fascicle length l_f, in m (> 0).
    pub fascicle_length: T,
    /// Fascicle velocity dl_f/dt, in m/s (shortening < 0).
    pub fascicle_velocity: T,
    /// Pennation angle β, in rad, in [0, π/2).
    pub pennation: T,
    /// Normalised activation â, in [0, 1].
    pub activation: T,
}

/// A one-element muscle's force at one state, split into its parts.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MuscleForce<T> {
    /// Active fascicle force F_max â F̂_a(l) F̂_a(v), in N, along the fascicle.
    pub active: T,
    /// Passive fascicle force F_max F̂_p(l), in N, along the fascicle.
    pub passive: T,
    /// Muscle force along the line of action, F_m = (active + passive) cos β, in N (Eq. 3-1).
    pub along_tendon: T,
}

impl<T: Float> MuscleForce<T> {
    /// Total fascicle force, active + passive, in N.
    pub fn fascicle(&self) -> T {
        self.active + self.passive
    }
}

/// A whole trial for a one-element muscle: equally sampled series, one sample
/// every `sample_interval` seconds.
#[derive(Debug, Clone, Copy)]
pub struct OneElementTrial<'a, T> {
    /// Fascicle length l_f, in m. Fascicle velocity is derived from it.
    pub fascicle_length: &'a [T],
    /// Pennation angle β, in rad (measured, or from a [`Geometry`](crate::Geometry)).
    pub pennation: &'a [T],
    /// Normalised activation â, in [0, 1].
    pub activation: &'a [T],
    /// Sample interval Δt, in s.
    pub sample_interval: T,
    /// How the velocity derivative treats the ends: [`Boundary::Periodic`] for one full crank cycle.
    pub boundary: Boundary,
}

/// The traditional one-element Hill-type muscle, thesis Eq. 3-1 (and Eq. 1-4):
///
/// F_m = F_max [â F̂_a(l̂) F̂_a(v̂) + F̂_p(l̂)] cos β
///
/// with l̂ = l_f / l_0 and v̂ = v_f / l_0. Generic over its active force-length
/// curve `FL`, passive curve `FP` and force-velocity curve `FV`;
/// [`OneElementMuscle::thesis`] builds the thesis's homogeneous model (Otten
/// curve, quadratic passive curve, v0 = 7.5 l_0/s, α = 0.235).
///
/// **Fast paths:** the vectorised batch kernels
/// ([`force_batch_into`](crate::muscle::ThesisOneElementMuscle::force_batch_into),
/// [`batch_kernel`](crate::muscle::ThesisOneElementMuscle::batch_kernel)) exist for the
/// thesis's composition, [`ThesisOneElementMuscle`](crate::muscle::ThesisOneElementMuscle), in
/// f64 and f32; a muscle of other curves runs through [`force`](Self::force) and
/// [`force_series`](Self::force_series) (`docs/performance.md` gives the costs).
///
/// # Example
/// ```
/// use musculotendon::muscle::{MuscleParameters, OneElementMuscle, OneElementState};
/// let mg = OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1179.0, 0.055)?);
/// let f = mg.force(&OneElementState {
///     fascicle_length: 0.055, fascicle_velocity: 0.0, pennation: 0.0, activation: 1.0,
/// })?;
/// assert!((f.along_tendon - 1179.0f64).abs() < 1e-9); // F_max at l0, v = 0, β = 0
/// # Ok::<(), musculotendon::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: num_traits::Float + serde::Serialize, FL: serde::Serialize, FP: serde::Serialize, FV: serde::Serialize",
        deserialize = "T: num_traits::Float + serde::Deserialize<'de>, FL: serde::Deserialize<'de>, FP: serde::Deserialize<'de>, FV: serde::Deserialize<'de>"
    ))
)]
pub struct OneElementMuscle<T, FL, FP, FV> {
    parameters: MuscleParameters<T>,
    active_force_length: FL,
    passive_force_length: FP,
    force_velocity: FV,
}

impl<T: Float>
    OneElementMuscle<T, OttenForceLength<T>, QuadraticPassiveForceLength<T>, HillForceVelocity<T>>
{
    /// The thesis's one-element model (3.2.1) for a muscle with `parameters`.
    pub fn thesis(parameters: MuscleParameters<T>) -> Self {
        Self::new(
            parameters,
            OttenForceLength::thesis(),
            QuadraticPassiveForceLength::thesis(),
            HillForceVelocity::one_element(),
        )
    }
}

impl<T: Float, FL, FP, FV> super::Scaled<T> for OneElementMuscle<T, FL, FP, FV> {
    #[inline]
    fn parameters(&self) -> &MuscleParameters<T> {
        &self.parameters
    }
}

impl<T, FL, FP, FV> super::FascicleForce<T> for OneElementMuscle<T, FL, FP, FV>
where
    T: Float,
    FL: ForceLength<T>,
    FP: ForceLength<T>,
    FV: ForceVelocity<T>,
{
    /// F̂_f = â F̂_a(l̂) F̂_a(v̂) + F̂_p(l̂) (Eq. 4-5; the bracket of Eq. 3-1). Unchecked: the
    /// caller passes l̂ > 0 and â in [0, 1].
    #[inline]
    fn normalized_fascicle_force(&self, normalized_length: T, normalized_velocity: T, activation: T) -> T {
        let (active, passive) = self.normalized_parts(normalized_length, normalized_velocity, activation);
        active + passive
    }

    fn force_parts(
        &self,
        normalized_length: T,
        normalized_velocity: T,
        activation: T,
    ) -> Option<super::FiberForceParts<T>> {
        Some(super::FiberForceParts {
            activation,
            active_force_length_multiplier: self.active_force_length.force(normalized_length),
            force_velocity_multiplier: self.force_velocity.force(normalized_velocity),
            passive_force_multiplier: self.passive_force_length.force(normalized_length),
            damping: T::zero(),
        })
    }

    fn passive_integral(&self, normalized_length: T) -> Option<T> {
        self.passive_force_length.integral(normalized_length)
    }

    #[inline]
    fn separable_active(&self) -> Option<&dyn super::SeparableActive<T>> {
        Some(self)
    }
}

/// F̂_a from the active curve's expansion (Eq. 4-5 with F̂_a given).
impl<T, FL, FP, FV> super::SeparableActive<T> for OneElementMuscle<T, FL, FP, FV>
where
    T: Float,
    FL: ForceLength<T>,
    FP: ForceLength<T>,
    FV: ForceVelocity<T>,
{
    #[inline]
    fn active_expansion(&self, normalized_length: T) -> Option<crate::force_length::LocalExpansion<T>> {
        self.active_force_length.local_expansion(normalized_length)
    }

    #[inline]
    fn normalized_fascicle_force_with_active(
        &self,
        active_force_length: T,
        normalized_length: T,
        normalized_velocity: T,
        activation: T,
    ) -> T {
        let (active, passive) = self.normalized_parts_with_active(
            active_force_length,
            normalized_length,
            normalized_velocity,
            activation,
        );
        active + passive
    }
}

impl<T, FL, FP, FV> OneElementMuscle<T, FL, FP, FV>
where
    T: Float,
    FL: ForceLength<T>,
    FP: ForceLength<T>,
    FV: ForceVelocity<T>,
{
    /// Composes a muscle from its parameters and components (each validated when built).
    pub fn new(
        parameters: MuscleParameters<T>,
        active_force_length: FL,
        passive_force_length: FP,
        force_velocity: FV,
    ) -> Self {
        Self { parameters, active_force_length, passive_force_length, force_velocity }
    }

    /// The active force-length curve F̂_a(l̂).
    pub fn active_force_length(&self) -> &FL {
        &self.active_force_length
    }

    /// The passive force-length curve F̂_p(l̂).
    pub fn passive_force_length(&self) -> &FP {
        &self.passive_force_length
    }

    /// The force-velocity curve F̂_a(v̂).
    pub fn force_velocity(&self) -> &FV {
        &self.force_velocity
    }

    /// Normalised fascicle force â F̂_a(l̂) F̂_a(v̂) + F̂_p(l̂) (the bracket of Eq. 3-1;
    /// Eq. 4-5), split into (active, passive). Unchecked.
    #[inline(always)]
    fn normalized_parts(&self, normalized_length: T, normalized_velocity: T, activation: T) -> (T, T) {
        let active_force_length = self.active_force_length.force(normalized_length);
        self.normalized_parts_with_active(
            active_force_length,
            normalized_length,
            normalized_velocity,
            activation,
        )
    }

    /// As `normalized_parts`, with F̂_a(l̂) given.
    #[inline(always)]
    fn normalized_parts_with_active(
        &self,
        active_force_length: T,
        normalized_length: T,
        normalized_velocity: T,
        activation: T,
    ) -> (T, T) {
        let active = activation * active_force_length * self.force_velocity.force(normalized_velocity);
        (active, self.passive_force_length.force(normalized_length))
    }

    /// Force at one state (Eq. 3-1), with its active, passive and along-tendon parts.
    ///
    /// # Errors
    /// Fascicle length ≤ 0, pennation outside [0, π/2), activation outside [0, 1],
    /// or any value not finite.
    pub fn force(&self, state: &OneElementState<T>) -> Result<MuscleForce<T>> {
        check_state_kinematics(
            self.parameters.normalizing_length(),
            state.fascicle_length,
            state.fascicle_velocity,
            state.pennation,
        )?;
        check_state_activation("activation", state.activation)?;
        let inv_l0 = T::one() / self.parameters.normalizing_length();
        let (active, passive) = self.normalized_parts(
            state.fascicle_length * inv_l0,
            state.fascicle_velocity * inv_l0,
            state.activation,
        );
        let f_max = self.parameters.max_isometric_force();
        let (active, passive) = (f_max * active, f_max * passive);
        Ok(MuscleForce { active, passive, along_tendon: (active + passive) * state.pennation.cos() })
    }

    /// Force along the line of action (Eq. 3-1), in N, for every sample of a trial,
    /// written into `out` (same length as the series).
    ///
    /// Fascicle velocity is the time derivative of `trial.fascicle_length`
    /// ([`series::derivative`](crate::series::derivative) with `trial.boundary`).
    ///
    /// # Errors
    /// Series empty, too short for the derivative, or of unequal length; any
    /// sample not finite or out of range (named by series and index); a
    /// non-positive sample interval; a wrongly sized `out`.
    pub fn force_series_into(&self, trial: &OneElementTrial<'_, T>, out: &mut [T]) -> Result<()> {
        force_series_into(self, trial, out)
    }

    fn validate(&self, trial: &OneElementTrial<'_, T>) -> Result<()> {
        validate_trial(&self.parameters, trial)
    }

    /// What in the trial looks like a units slip
    /// ([`plausibility`](crate::plausibility)): normalised lengths outside
    /// [0.3, 2], shortening where the force-velocity curve gives no force
    /// (at or beyond v0), pennation above 60°. The trial is validated as by
    /// [`force_series_into`](Self::force_series_into).
    ///
    /// # Errors
    /// As [`force_series_into`](Self::force_series_into).
    ///
    /// # Example
    /// ```
    /// use musculotendon::muscle::{MuscleParameters, OneElementMuscle, OneElementTrial};
    /// use musculotendon::series::Boundary;
    /// let muscle = OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1000.0, 0.05)?);
    /// // Lengths in cm with l_0 in m would be an error (beyond 5 l_0); lengths of
    /// // 0.12 m are 2.4 l_0: valid, but outside the curves' range.
    /// let length = [0.12, 0.121, 0.122];
    /// let trial = OneElementTrial {
    ///     fascicle_length: &length,
    ///     pennation: &[0.3; 3],
    ///     activation: &[0.5; 3],
    ///     sample_interval: 0.01,
    ///     boundary: Boundary::Open,
    /// };
    /// let report = muscle.plausibility(&trial)?;
    /// assert_eq!(report.findings[0].count, 3);
    /// assert!(report.strict().is_err());
    /// # Ok::<(), musculotendon::Error>(())
    /// ```
    pub fn plausibility(&self, trial: &OneElementTrial<'_, T>) -> Result<crate::plausibility::Report> {
        self.validate(trial)?;
        Ok(super::trial_report(
            &self.parameters,
            trial.fascicle_length,
            trial.pennation,
            trial.sample_interval,
            trial.boundary,
            |v_hat| self.force_velocity.force(v_hat) <= T::zero(),
        ))
    }

    /// As [`force_series_into`](Self::force_series_into), returning a new vector.
    ///
    /// # Errors
    /// As [`force_series_into`](Self::force_series_into).
    #[must_use = "returns a newly allocated output; `force_series_into` fills a buffer you reuse"]
    pub fn force_series(&self, trial: &OneElementTrial<'_, T>) -> Result<Vec<T>> {
        let mut out = vec![T::zero(); trial.fascicle_length.len()];
        self.force_series_into(trial, &mut out)?;
        Ok(out)
    }
}

/// The checks of a one-element trial (shared by every fascicle force model).
fn validate_trial<T: Float>(parameters: &MuscleParameters<T>, trial: &OneElementTrial<'_, T>) -> Result<()> {
    check_trial_kinematics(
        parameters.normalizing_length(),
        trial.fascicle_length,
        trial.pennation,
        trial.sample_interval,
        trial.boundary,
    )?;
    check_same_len("activation", trial.activation, "fascicle_length", trial.fascicle_length)?;
    check_unit_interval("activation", trial.activation)
}

/// Force along the line of action, in N, of any fascicle force model over a
/// one-element trial, written into `out`: F_max F̂_f(l̂, v̂, â) cos β at every
/// sample (Eq. 3-1 with the model's F̂_f, Eq. 4-5), the velocity the time
/// derivative of the fascicle length as in
/// [`OneElementMuscle::force_series_into`] (which is this for its own
/// curves). For models that are not a [`OneElementMuscle`]: OpenSim's
/// [`ThelenFiber`](crate::opensim::ThelenFiber) and
/// [`MillardFiber`](crate::opensim::MillardFiber), or one's own.
///
/// # Errors
/// As [`OneElementMuscle::force_series_into`].
///
/// # Example
/// ```
/// use musculotendon::muscle::{MuscleParameters, OneElementTrial, force_series};
/// use musculotendon::opensim::MillardFiber;
/// use musculotendon::series::Boundary;
/// let fiber = MillardFiber::opensim(MuscleParameters::from_optimal_fiber_length(1000.0, 0.1)?, 0.1)?;
/// let trial = OneElementTrial {
///     fascicle_length: &[0.1, 0.1, 0.1],
///     pennation: &[0.0; 3],
///     activation: &[1.0; 3],
///     sample_interval: 0.01,
///     boundary: Boundary::Open,
/// };
/// // Isometric at l_opt, full activation: F_max.
/// assert!(force_series(&fiber, &trial)?.iter().all(|f| (f - 1000.0f64).abs() < 1e-9));
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn force_series_into<T: Float, M: super::FascicleForce<T> + ?Sized>(
    muscle: &M,
    trial: &OneElementTrial<'_, T>,
    out: &mut [T],
) -> Result<()> {
    let parameters = muscle.parameters();
    validate_trial(parameters, trial)?;
    let activation = trial.activation;
    run_trial(
        parameters,
        trial.fascicle_length,
        trial.pennation,
        trial.sample_interval,
        trial.boundary,
        out,
        |i, l_hat, v_hat| muscle.normalized_fascicle_force(l_hat, v_hat, activation[i]),
    )
}

/// As [`force_series_into`], returning a new vector.
///
/// # Errors
/// As [`force_series_into`].
#[must_use = "returns a newly allocated output; `force_series_into` fills a buffer you reuse"]
pub fn force_series<T: Float, M: super::FascicleForce<T> + ?Sized>(
    muscle: &M,
    trial: &OneElementTrial<'_, T>,
) -> Result<Vec<T>> {
    let mut out = vec![T::zero(); trial.fascicle_length.len()];
    force_series_into(muscle, trial, &mut out)?;
    Ok(out)
}
