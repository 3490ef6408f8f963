//! The two-element (slow/fast) Hill-type muscle, thesis Eq. 3-2.

use super::{
    MuscleParameters, check_state_activation, check_state_kinematics, check_trial_kinematics, run_trial,
};
use crate::error::Result;
use crate::force_length::{ForceLength, OttenForceLength, QuadraticPassiveForceLength};
use crate::force_velocity::{ForceVelocity, HillForceVelocity};
use crate::num::lit;
use crate::series::{Boundary, check_parameter, check_same_len, check_unit_interval};
use num_traits::Float;

/// The thesis's scale c1 on the fast element: 2 (3.2.1, Eq. 3-2).
pub const THESIS_FAST_SCALE: f64 = 2.0;

/// The state a two-element muscle's force depends on. SI units; shortening negative.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TwoElementState<T> {
    /// Fascicle length l_f, in m (> 0).
    pub fascicle_length: T,
    /// Fascicle velocity dl_f/dt, in m/s (shortening < 0).
    pub fascicle_velocity: T,
    /// Pennation angle β, in rad, in [0, π/2).
    pub pennation: T,
    /// Normalised activation of the slow motor units â_slow, in [0, 1].
    pub slow_activation: T,
    /// Normalised activation of the fast motor units â_fast, in [0, 1].
    pub fast_activation: T,
}

/// A two-element muscle's force at one state, split into its parts.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TwoElementForce<T> {
    /// Slow element's active force F_max â_slow F̂_a(l) F̂_slow(v), in N, along the fascicle.
    pub slow_active: T,
    /// Fast element's active force F_max c1 â_fast F̂_a(l) F̂_fast(v), in N, along the fascicle.
    pub fast_active: T,
    /// Passive fascicle force F_max F̂_p(l), in N, along the fascicle.
    pub passive: T,
    /// Muscle force along the line of action (Eq. 3-2), in N.
    pub along_tendon: T,
}

impl<T: Float, FL, FP, FS, FF> super::Scaled<T> for TwoElementMuscle<T, FL, FP, FS, FF> {
    #[inline]
    fn parameters(&self) -> &MuscleParameters<T> {
        &self.parameters
    }
}

impl<T: Float> TwoElementForce<T> {
    /// Total active fascicle force, slow + fast, in N.
    pub fn active(&self) -> T {
        self.slow_active + self.fast_active
    }

    /// Total fascicle force, active + passive, in N.
    pub fn fascicle(&self) -> T {
        self.active() + self.passive
    }
}

/// A whole trial for a two-element muscle: equally sampled series, one sample
/// every `sample_interval` seconds.
#[derive(Debug, Clone, Copy)]
pub struct TwoElementTrial<'a, T> {
    /// Fascicle length l_f, in m. Fascicle velocity is derived from it.
    pub fascicle_length: &'a [T],
    /// Pennation angle β, in rad.
    pub pennation: &'a [T],
    /// Normalised slow activation â_slow, in [0, 1].
    pub slow_activation: &'a [T],
    /// Normalised fast activation â_fast, in [0, 1].
    pub fast_activation: &'a [T],
    /// Sample interval Δt, in s.
    pub sample_interval: T,
    /// How the velocity derivative treats the ends: [`Boundary::Periodic`] for one full crank cycle.
    pub boundary: Boundary,
}

/// The differential two-element Hill-type muscle, thesis Eq. 3-2: slow and fast
/// contractile elements in parallel, each with its own activation and
/// force-velocity curve, sharing the force-length curves:
///
/// F_m = F_max [c1 â_fast F̂_a(l̂) F̂_fast(v̂) + â_slow F̂_a(l̂) F̂_slow(v̂) + F̂_p(l̂)] cos β
///
/// c1 (the thesis's 2) accounts for the lower EMG power expected from fast,
/// high-frequency action potentials. With equal slow and fast curves and
/// c1 â_fast + â_slow = â the model equals [`OneElementMuscle`](super::OneElementMuscle).
///
/// **Fast paths:** the batch kernels (`force_batch_into`, `batch_kernel`) exist for
/// [`ThesisTwoElementMuscle`](crate::muscle::ThesisTwoElementMuscle) in f64 and f32; other
/// compositions run through the per-state and trial APIs.
///
/// # Example
/// ```
/// use musculotendon::muscle::{MuscleParameters, TwoElementMuscle, TwoElementState};
/// let mg = TwoElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1179.0, 0.055)?);
/// let f = mg.force(&TwoElementState {
///     fascicle_length: 0.055, fascicle_velocity: 0.0, pennation: 0.0,
///     slow_activation: 0.2, fast_activation: 0.1,
/// })?;
/// // Isometric at l0: F_max (0.2 + 2 · 0.1).
/// assert!((f.along_tendon - 1179.0f64 * 0.4).abs() < 1e-9);
/// # Ok::<(), musculotendon::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TwoElementMuscle<T, FL, FP, FS, FF> {
    parameters: MuscleParameters<T>,
    active_force_length: FL,
    passive_force_length: FP,
    slow_force_velocity: FS,
    fast_force_velocity: FF,
    fast_scale: T,
}

impl<T: Float>
    TwoElementMuscle<
        T,
        OttenForceLength<T>,
        QuadraticPassiveForceLength<T>,
        HillForceVelocity<T>,
        HillForceVelocity<T>,
    >
{
    /// The thesis's two-element model (3.2.1): Otten and quadratic passive curves,
    /// slow (v0 = 5, α = 0.18) and fast (v0 = 10, α = 0.29) force-velocity, c1 = 2.
    pub fn thesis(parameters: MuscleParameters<T>) -> Self {
        Self {
            parameters,
            active_force_length: OttenForceLength::thesis(),
            passive_force_length: QuadraticPassiveForceLength::thesis(),
            slow_force_velocity: HillForceVelocity::slow(),
            fast_force_velocity: HillForceVelocity::fast(),
            fast_scale: lit(THESIS_FAST_SCALE),
        }
    }
}

impl<T, FL, FP, FS, FF> TwoElementMuscle<T, FL, FP, FS, FF>
where
    T: Float,
    FL: ForceLength<T>,
    FP: ForceLength<T>,
    FS: ForceVelocity<T>,
    FF: ForceVelocity<T>,
{
    /// Composes a muscle from its parameters, components and the fast-element scale c1.
    ///
    /// # Errors
    /// `fast_scale` not finite or ≤ 0.
    pub fn new(
        parameters: MuscleParameters<T>,
        active_force_length: FL,
        passive_force_length: FP,
        slow_force_velocity: FS,
        fast_force_velocity: FF,
        fast_scale: T,
    ) -> Result<Self> {
        check_parameter(
            "fast_scale",
            fast_scale,
            crate::series::POSITIVE_NORMAL,
            crate::series::positive_normal,
        )?;
        Ok(Self {
            parameters,
            active_force_length,
            passive_force_length,
            slow_force_velocity,
            fast_force_velocity,
            fast_scale,
        })
    }

    /// The shared active force-length curve F̂_a(l̂).
    pub fn active_force_length(&self) -> &FL {
        &self.active_force_length
    }

    /// The passive force-length curve F̂_p(l̂).
    pub fn passive_force_length(&self) -> &FP {
        &self.passive_force_length
    }

    /// The slow element's force-velocity curve.
    pub fn slow_force_velocity(&self) -> &FS {
        &self.slow_force_velocity
    }

    /// The fast element's force-velocity curve.
    pub fn fast_force_velocity(&self) -> &FF {
        &self.fast_force_velocity
    }

    /// The scale c1 on the fast element.
    pub fn fast_scale(&self) -> T {
        self.fast_scale
    }

    /// Normalised (slow active, fast active, passive) parts of Eq. 3-2's bracket. Unchecked.
    #[inline(always)]
    fn normalized_parts(&self, l_hat: T, v_hat: T, slow_activation: T, fast_activation: T) -> (T, T, T) {
        let fl = self.active_force_length.force(l_hat);
        let slow = slow_activation * fl * self.slow_force_velocity.force(v_hat);
        let fast = self.fast_scale * fast_activation * fl * self.fast_force_velocity.force(v_hat);
        (slow, fast, self.passive_force_length.force(l_hat))
    }

    /// Normalised fascicle force c1 â_fast F̂_a(l̂) F̂_fast(v̂) + â_slow F̂_a(l̂) F̂_slow(v̂) + F̂_p(l̂)
    /// (the bracket of Eq. 3-2), from normalised length and velocity. Unchecked:
    /// the caller passes l̂ > 0 and activations in [0, 1].
    #[inline]
    pub fn normalized_fascicle_force(
        &self,
        normalized_length: T,
        normalized_velocity: T,
        slow_activation: T,
        fast_activation: T,
    ) -> T {
        let (slow, fast, passive) =
            self.normalized_parts(normalized_length, normalized_velocity, slow_activation, fast_activation);
        slow + fast + passive
    }

    /// Force at one state (Eq. 3-2), with its slow, fast, passive and along-tendon parts.
    ///
    /// # Errors
    /// Fascicle length ≤ 0, pennation outside [0, π/2), either activation outside
    /// [0, 1], or any value not finite.
    pub fn force(&self, state: &TwoElementState<T>) -> Result<TwoElementForce<T>> {
        check_state_kinematics(
            self.parameters.normalizing_length(),
            state.fascicle_length,
            state.fascicle_velocity,
            state.pennation,
        )?;
        check_state_activation("slow_activation", state.slow_activation)?;
        check_state_activation("fast_activation", state.fast_activation)?;
        let inv_l0 = T::one() / self.parameters.normalizing_length();
        let (slow, fast, passive) = self.normalized_parts(
            state.fascicle_length * inv_l0,
            state.fascicle_velocity * inv_l0,
            state.slow_activation,
            state.fast_activation,
        );
        let f_max = self.parameters.max_isometric_force();
        let (slow_active, fast_active, passive) = (f_max * slow, f_max * fast, f_max * passive);
        Ok(TwoElementForce {
            slow_active,
            fast_active,
            passive,
            along_tendon: (slow_active + fast_active + passive) * state.pennation.cos(),
        })
    }

    /// Force along the line of action (Eq. 3-2), in N, for every sample of a trial,
    /// written into `out`. Fascicle velocity is derived from fascicle length.
    ///
    /// # Errors
    /// As [`OneElementMuscle::force_series_into`](super::OneElementMuscle::force_series_into),
    /// for both activation series.
    pub fn force_series_into(&self, trial: &TwoElementTrial<'_, T>, out: &mut [T]) -> Result<()> {
        self.validate(trial)?;
        let (slow_activation, fast_activation) = (trial.slow_activation, trial.fast_activation);
        run_trial(
            &self.parameters,
            trial.fascicle_length,
            trial.pennation,
            trial.sample_interval,
            trial.boundary,
            out,
            |i, l_hat, v_hat| {
                let (slow, fast, passive) =
                    self.normalized_parts(l_hat, v_hat, slow_activation[i], fast_activation[i]);
                slow + fast + passive
            },
        )
    }

    fn validate(&self, trial: &TwoElementTrial<'_, T>) -> Result<()> {
        check_trial_kinematics(
            self.parameters.normalizing_length(),
            trial.fascicle_length,
            trial.pennation,
            trial.sample_interval,
            trial.boundary,
        )?;
        check_same_len("slow_activation", trial.slow_activation, "fascicle_length", trial.fascicle_length)?;
        check_same_len("fast_activation", trial.fast_activation, "fascicle_length", trial.fascicle_length)?;
        check_unit_interval("slow_activation", trial.slow_activation)?;
        check_unit_interval("fast_activation", trial.fast_activation)
    }

    /// What in the trial looks like a units slip
    /// ([`plausibility`](crate::plausibility)), as
    /// [`OneElementMuscle::plausibility`](super::OneElementMuscle::plausibility);
    /// the shortening check flags where even the fast fibres give no force.
    ///
    /// # Errors
    /// As [`force_series_into`](Self::force_series_into).
    pub fn plausibility(&self, trial: &TwoElementTrial<'_, T>) -> Result<crate::plausibility::Report> {
        self.validate(trial)?;
        Ok(super::trial_report(
            &self.parameters,
            trial.fascicle_length,
            trial.pennation,
            trial.sample_interval,
            trial.boundary,
            |v_hat| self.fast_force_velocity.force(v_hat) <= T::zero(),
        ))
    }

    /// As [`force_series_into`](Self::force_series_into), returning a new vector.
    ///
    /// # Errors
    /// As [`force_series_into`](Self::force_series_into).
    #[must_use = "returns a newly allocated output; `force_series_into` fills a buffer you reuse"]
    pub fn force_series(&self, trial: &TwoElementTrial<'_, T>) -> Result<Vec<T>> {
        let mut out = vec![T::zero(); trial.fascicle_length.len()];
        self.force_series_into(trial, &mut out)?;
        Ok(out)
    }
}

#[cfg(feature = "serde")]
impl<T, FL, FP, FS, FF> serde::Serialize for TwoElementMuscle<T, FL, FP, FS, FF>
where
    T: Float + serde::Serialize,
    FL: serde::Serialize,
    FP: serde::Serialize,
    FS: serde::Serialize,
    FF: serde::Serialize,
{
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> core::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut s = serializer.serialize_struct("TwoElementMuscle", 6)?;
        s.serialize_field("parameters", &self.parameters)?;
        s.serialize_field("active_force_length", &self.active_force_length)?;
        s.serialize_field("passive_force_length", &self.passive_force_length)?;
        s.serialize_field("slow_force_velocity", &self.slow_force_velocity)?;
        s.serialize_field("fast_force_velocity", &self.fast_force_velocity)?;
        s.serialize_field("fast_scale", &self.fast_scale)?;
        s.end()
    }
}

/// Read back through [`TwoElementMuscle::new`] (which checks the fast scale).
#[cfg(feature = "serde")]
impl<'de, T, FL, FP, FS, FF> serde::Deserialize<'de> for TwoElementMuscle<T, FL, FP, FS, FF>
where
    T: Float + serde::Deserialize<'de>,
    FL: ForceLength<T> + serde::Deserialize<'de>,
    FP: ForceLength<T> + serde::Deserialize<'de>,
    FS: ForceVelocity<T> + serde::Deserialize<'de>,
    FF: ForceVelocity<T> + serde::Deserialize<'de>,
{
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> core::result::Result<Self, D::Error> {
        #[derive(serde::Deserialize)]
        #[serde(rename = "TwoElementMuscle", deny_unknown_fields)]
        #[serde(bound(deserialize = "T: Float + serde::Deserialize<'de>, FL: serde::Deserialize<'de>, \
                 FP: serde::Deserialize<'de>, FS: serde::Deserialize<'de>, FF: serde::Deserialize<'de>"))]
        struct Record<T, FL, FP, FS, FF> {
            parameters: MuscleParameters<T>,
            active_force_length: FL,
            passive_force_length: FP,
            slow_force_velocity: FS,
            fast_force_velocity: FF,
            fast_scale: T,
        }
        let r = Record::<T, FL, FP, FS, FF>::deserialize(deserializer)?;
        TwoElementMuscle::new(
            r.parameters,
            r.active_force_length,
            r.passive_force_length,
            r.slow_force_velocity,
            r.fast_force_velocity,
            r.fast_scale,
        )
        .map_err(serde::de::Error::custom)
    }
}
