//! What OpenSim users plot beside a unit's forces: normalised fibre length
//! and velocity, the fibre force's parts and multipliers, the stiffnesses and
//! the elastic energies, at the states a trial gave. Computed after the trial
//! from its output, so the trial's loop is untouched.

use super::fiber::{ActivationState, UnitActivation, UnitFiber};
use super::{MusculotendonOutput, MusculotendonUnit, PennationModel, TendonCompliance, UnitState};
use crate::muscle::FiberForceParts;
use crate::num::lit;
use crate::tendon::Tendon;
use num_traits::Float;

/// What OpenSim reports of a unit's state at one instant, beside the state
/// itself ([`MusculotendonUnit::details_at`]), with OpenSim's getter named at
/// each. SI units; stiffnesses in N/m, energies in J.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SampleDetails<T> {
    /// l_f / l_0, `getNormalizedFiberLength`.
    pub normalized_fiber_length: T,
    /// v_f / l_0, in l_0/s (OpenSim's `getNormalizedFiberVelocity` is this over `max_contraction_velocity`).
    pub normalized_fiber_velocity: T,
    /// The fibre force's parts and multipliers, where the fibre model splits it (not the two-element muscle).
    pub parts: Option<FiberForceParts<T>>,
    /// dF_f/dl_f at the fibre velocity held, `getFiberStiffness`.
    pub fiber_stiffness: T,
    /// d(F_f cos β)/d(l_f cos β), `getFiberStiffnessAlongTendon`.
    pub fiber_stiffness_along_tendon: T,
    /// dF_T/dl_T, `getTendonStiffness` (infinite for a rigid tendon).
    pub tendon_stiffness: T,
    /// The two in series, `getMuscleStiffness` (the fibre's along the tendon for a rigid tendon).
    pub muscle_stiffness: T,
    /// F_max l_0 ∫ F̂_p dl̂, `getFiberPotentialEnergy`, where the passive curve has a closed-form integral.
    pub fiber_potential_energy: Option<T>,
    /// ∫ F_T dl_T from slack, `getTendonPotentialEnergy` (0 for a rigid tendon), where the tendon has one.
    pub tendon_potential_energy: Option<T>,
}

/// [`SampleDetails`] over a trial, one entry per sample (structure of
/// arrays; [`MusculotendonUnit::details`]). A series the unit's components
/// do not offer (the parts of a two-element fibre, the energies of curves
/// without a closed-form integral) is empty.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct UnitDetails<T> {
    /// l_f / l_0 (`getNormalizedFiberLength`).
    pub normalized_fiber_length: Vec<T>,
    /// v_f / l_0, in l_0/s (OpenSim's `getNormalizedFiberVelocity` divides by v_max too).
    pub normalized_fiber_velocity: Vec<T>,
    /// F_max â F̂_a F̂_v along the fibre, in N (`getActiveFiberForce`).
    pub active_fiber_force: Vec<T>,
    /// F_max (F̂_p + d) along the fibre, in N (`getPassiveFiberForce`; damping included, as OpenSim).
    pub passive_fiber_force: Vec<T>,
    /// F̂_a(l̂) (`getActiveForceLengthMultiplier`).
    pub active_force_length_multiplier: Vec<T>,
    /// F̂_v(v̂) (`getForceVelocityMultiplier`).
    pub force_velocity_multiplier: Vec<T>,
    /// F̂_p(l̂) (`getPassiveForceMultiplier`).
    pub passive_force_multiplier: Vec<T>,
    /// N/m (`getFiberStiffness`).
    pub fiber_stiffness: Vec<T>,
    /// N/m (`getFiberStiffnessAlongTendon`).
    pub fiber_stiffness_along_tendon: Vec<T>,
    /// N/m (`getTendonStiffness`).
    pub tendon_stiffness: Vec<T>,
    /// N/m (`getMuscleStiffness`).
    pub muscle_stiffness: Vec<T>,
    /// J (`getFiberPotentialEnergy`).
    pub fiber_potential_energy: Vec<T>,
    /// J (`getTendonPotentialEnergy`).
    pub tendon_potential_energy: Vec<T>,
    /// Fibre plus tendon, J (`getMusclePotentialEnergy`).
    pub muscle_potential_energy: Vec<T>,
}

impl<T> Default for UnitDetails<T> {
    fn default() -> Self {
        Self {
            normalized_fiber_length: Vec::new(),
            normalized_fiber_velocity: Vec::new(),
            active_fiber_force: Vec::new(),
            passive_fiber_force: Vec::new(),
            active_force_length_multiplier: Vec::new(),
            force_velocity_multiplier: Vec::new(),
            passive_force_multiplier: Vec::new(),
            fiber_stiffness: Vec::new(),
            fiber_stiffness_along_tendon: Vec::new(),
            tendon_stiffness: Vec::new(),
            muscle_stiffness: Vec::new(),
            fiber_potential_energy: Vec::new(),
            tendon_potential_energy: Vec::new(),
            muscle_potential_energy: Vec::new(),
        }
    }
}

impl<T: Float> UnitDetails<T> {
    fn push(&mut self, d: &SampleDetails<T>, f_max: T) {
        self.normalized_fiber_length.push(d.normalized_fiber_length);
        self.normalized_fiber_velocity.push(d.normalized_fiber_velocity);
        if let Some(p) = d.parts {
            self.active_fiber_force.push(f_max * p.active());
            self.passive_fiber_force.push(f_max * p.passive());
            self.active_force_length_multiplier.push(p.active_force_length_multiplier);
            self.force_velocity_multiplier.push(p.force_velocity_multiplier);
            self.passive_force_multiplier.push(p.passive_force_multiplier);
        }
        self.fiber_stiffness.push(d.fiber_stiffness);
        self.fiber_stiffness_along_tendon.push(d.fiber_stiffness_along_tendon);
        self.tendon_stiffness.push(d.tendon_stiffness);
        self.muscle_stiffness.push(d.muscle_stiffness);
        if let (Some(fiber), Some(tendon)) = (d.fiber_potential_energy, d.tendon_potential_energy) {
            self.fiber_potential_energy.push(fiber);
            self.tendon_potential_energy.push(tendon);
            self.muscle_potential_energy.push(fiber + tendon);
        }
    }
}

impl<T, A, M, Tn, P> MusculotendonUnit<T, A, M, Tn, P>
where
    T: Float,
    A: UnitActivation<T>,
    M: UnitFiber<T, Activation = A::State>,
    Tn: Tendon<T>,
    P: PennationModel<T>,
{
    /// What OpenSim reports of `state` (a sample of a trial, or a state of
    /// one's own): its fibre force's parts, the stiffnesses (the fibre's by
    /// central differences of its force at the velocity held, at ± 10⁻⁶ l_0
    /// (ε^⅓ l_0 in f32): within about 10⁻⁹ of OpenSim's closed forms in f64;
    /// along the tendon through the pennation model) and the energies where the curves integrate in
    /// closed form (De Groote's). Unchecked: a state the unit did not give
    /// may give NaN.
    pub fn details_at(&self, state: &UnitState<T, A::State>) -> SampleDetails<T> {
        let l0 = self.muscle.parameters().normalizing_length();
        let f_max = self.muscle.parameters().max_isometric_force();
        let (l_hat, v_hat) = (state.fiber_length / l0, state.fiber_velocity / l0);
        let force = |l: T| self.muscle.normalized_fiber_force(l / l0, v_hat, state.activation);
        let h = lit::<T>(1e-6).max(T::epsilon().cbrt()) * l0;
        let l = state.fiber_length;
        let fiber_stiffness = f_max * (force(l + h) - force(l - h)) / (h + h);
        let line_force = state.tendon_force / f_max;
        let along = match (
            self.pennation.configuration(l + h, line_force),
            self.pennation.configuration(l - h, line_force),
        ) {
            (Some(longer), Some(shorter)) => {
                f_max * (force(l + h) * longer.cos_pennation - force(l - h) * shorter.cos_pennation)
                    / (longer.muscle_length - shorter.muscle_length)
            }
            _ => T::nan(),
        };
        let rigid = self.compliance == TendonCompliance::Rigid;
        let tendon_stiffness = if rigid { T::infinity() } else { self.tendon.stiffness(state.tendon_length) };
        let muscle_stiffness =
            if rigid { along } else { along * tendon_stiffness / (along + tendon_stiffness) };
        SampleDetails {
            normalized_fiber_length: l_hat,
            normalized_fiber_velocity: v_hat,
            parts: self.muscle.force_parts(l_hat, v_hat, state.activation),
            fiber_stiffness,
            fiber_stiffness_along_tendon: along,
            tendon_stiffness,
            muscle_stiffness,
            fiber_potential_energy: self.muscle.passive_integral(l_hat).map(|e| e * f_max * l0),
            tendon_potential_energy: if rigid {
                Some(T::zero())
            } else {
                self.tendon.potential_energy(state.tendon_length)
            },
        }
    }

    /// [`details_at`](Self::details_at) at every sample of `output` (a trial of this unit).
    ///
    /// # Errors
    /// [`Error::LengthMismatch`](crate::Error::LengthMismatch) where the
    /// output's series are not all as long (an output edited, or stored and
    /// read back).
    pub fn details(&self, output: &MusculotendonOutput<T, A::State>) -> crate::Result<UnitDetails<T>> {
        output.check_lengths()?;
        let f_max = self.muscle.parameters().max_isometric_force();
        let mut details = UnitDetails::default();
        for k in 0..output.len() {
            details.push(&self.details_at(&output.state(k, f_max)), f_max);
        }
        Ok(details)
    }
}

impl<T: Float, E: ActivationState<T>> MusculotendonOutput<T, E> {
    /// The state at sample `k` (< `len()`) of a unit of maximum isometric force `f_max`.
    fn state(&self, k: usize, f_max: T) -> UnitState<T, E> {
        UnitState {
            activation: self.activation[k],
            fiber_length: self.fiber_length[k],
            fiber_velocity: self.fiber_velocity[k],
            pennation: self.pennation[k],
            length_along_tendon: self.length_along_tendon[k],
            tendon_length: self.tendon_length[k],
            tendon_force: self.tendon_force[k],
            normalized_fiber_force: self.fiber_force[k] / f_max,
            evaluations: self.evaluations[k],
            residual: self.residual[k],
        }
    }
}

impl<T: Float + ActivationState<T>> super::RigidTendonUnit<T> {
    /// What OpenSim reports of a trial of this unit: the normalised fibre
    /// length and velocity (the path's speed over l_opt, as OpenSim), the
    /// fibre force's parts and multipliers (F̂_p clamped to [0, 10], as
    /// OpenSim). OpenSim reports no stiffness and no energy for the class:
    /// those series are empty.
    ///
    /// # Errors
    /// As [`MusculotendonUnit::details`].
    pub fn details(&self, output: &MusculotendonOutput<T>) -> crate::Result<UnitDetails<T>> {
        output.check_lengths()?;
        let p = self.parameters();
        let mut details = UnitDetails::default();
        for k in 0..output.len() {
            let l_hat = output.fiber_length[k] / p.optimal_fiber_length;
            let v_hat = output.fiber_velocity[k] / p.optimal_fiber_length;
            let parts = self.parts(output.fiber_length[k], output.fiber_velocity[k], output.activation[k]);
            details.normalized_fiber_length.push(l_hat);
            details.normalized_fiber_velocity.push(v_hat);
            details.active_fiber_force.push(p.max_isometric_force * parts.active());
            details.passive_fiber_force.push(p.max_isometric_force * parts.passive());
            details.active_force_length_multiplier.push(parts.active_force_length_multiplier);
            details.force_velocity_multiplier.push(parts.force_velocity_multiplier);
            details.passive_force_multiplier.push(parts.passive_force_multiplier);
        }
        Ok(details)
    }
}
