//! What a unit's fibre model and its activation dynamics share: the
//! activation, one value (the one-element muscle, Eq. 3-1) or one per
//! element (the slow/fast two-element muscle, Eq. 3-2).

use crate::activation::{Activation, ActivationDynamics, Excitation, ZajacActivation};
use crate::force_length::ForceLength;
use crate::force_velocity::ForceVelocity;
use crate::mujoco::MujocoActivation;
use crate::muscle::{FascicleForce, MuscleParameters, OneElementMuscle, Scaled, TwoElementMuscle};
use crate::opensim::{DeGrooteActivation, FirstOrderActivation};
use num_traits::Float;

/// A unit's activation: one value (`f64`, `f32`) or one per element
/// (`[T; 2]`, slow then fast). Its excitation has the same shape.
pub trait ActivationState<T: Float>: Copy + PartialEq + core::fmt::Debug {
    /// How many elements.
    const COUNT: usize;
    /// The excitation series' names, per element, for error reports.
    const NAMES: &'static [&'static str];
    /// Element `i`'s value.
    fn get(&self, i: usize) -> T;
    /// Sets element `i`'s value.
    fn set(&mut self, i: usize, value: T);
    /// Every element at `value`.
    fn splat(value: T) -> Self;
}

macro_rules! single_state {
    ($t:ty) => {
        impl ActivationState<$t> for $t {
            const COUNT: usize = 1;
            const NAMES: &'static [&'static str] = &["excitation"];
            #[inline]
            fn get(&self, _i: usize) -> $t {
                *self
            }
            #[inline]
            fn set(&mut self, _i: usize, value: $t) {
                *self = value;
            }
            #[inline]
            fn splat(value: $t) -> Self {
                value
            }
        }
    };
}
single_state!(f64);
single_state!(f32);

impl<T: Float + core::fmt::Debug> ActivationState<T> for [T; 2] {
    const COUNT: usize = 2;
    const NAMES: &'static [&'static str] = &["excitation (slow)", "excitation (fast)"];
    #[inline]
    fn get(&self, i: usize) -> T {
        self[i]
    }
    #[inline]
    fn set(&mut self, i: usize, value: T) {
        self[i] = value;
    }
    #[inline]
    fn splat(value: T) -> Self {
        [value; 2]
    }
}

/// A unit's activation dynamics: one excitation → activation relation, or
/// one per element ([`SlowFast`]). The crate's activation dynamics implement
/// it; wrap one of your own in [`Dynamics`].
pub trait UnitActivation<T: Float> {
    /// The activation (and excitation) of the unit.
    type State: ActivationState<T>;
    /// da/dt of element `element` at its activation and excitation, in 1/s.
    fn element_derivative(&self, element: usize, activation: Activation<T>, excitation: Excitation<T>) -> T;

    /// Element `element`'s activation at `excitation` where the dynamics are
    /// ignored ([`ActivationMode::FollowsExcitation`](super::ActivationMode::FollowsExcitation)):
    /// the excitation itself, or as the dynamics clamp it
    /// ([`FirstOrderActivation`]: to [a_min, 1], as OpenSim's Millard muscle).
    fn activation_without_dynamics(&self, element: usize, excitation: T) -> T {
        let _ = element;
        excitation
    }
}

macro_rules! single_dynamics {
    ($name:ident) => {
        impl<T: Float + ActivationState<T>> UnitActivation<T> for $name<T> {
            type State = T;
            #[inline]
            fn element_derivative(
                &self,
                _element: usize,
                activation: Activation<T>,
                excitation: Excitation<T>,
            ) -> T {
                self.derivative(activation, excitation)
            }
        }
    };
}
single_dynamics!(ZajacActivation);
single_dynamics!(DeGrooteActivation);
single_dynamics!(MujocoActivation);

impl<T: Float + ActivationState<T>> UnitActivation<T> for FirstOrderActivation<T> {
    type State = T;
    #[inline]
    fn element_derivative(&self, _element: usize, activation: Activation<T>, excitation: Excitation<T>) -> T {
        self.derivative(activation, excitation)
    }
    /// OpenSim's `clampActivation`: the excitation clamped to [a_min, 1].
    fn activation_without_dynamics(&self, _element: usize, excitation: T) -> T {
        excitation.max(self.minimum_activation()).min(T::one())
    }
}

/// Any [`ActivationDynamics`] as a unit's one activation.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Dynamics<A>(pub A);

impl<T: Float + ActivationState<T>, A: ActivationDynamics<T>> UnitActivation<T> for Dynamics<A> {
    type State = T;
    #[inline]
    fn element_derivative(&self, _element: usize, activation: Activation<T>, excitation: Excitation<T>) -> T {
        self.0.derivative(activation, excitation)
    }
}

/// Slow and fast activation dynamics for a two-element unit (the thesis's
/// Table 3-3: [`ZajacActivation::slow`] and [`ZajacActivation::fast`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SlowFast<S, F> {
    /// The slow motor units' dynamics.
    pub slow: S,
    /// The fast motor units' dynamics.
    pub fast: F,
}

impl<T, S, F> UnitActivation<T> for SlowFast<S, F>
where
    T: Float + core::fmt::Debug,
    S: ActivationDynamics<T>,
    F: ActivationDynamics<T>,
{
    type State = [T; 2];
    #[inline]
    fn element_derivative(&self, element: usize, activation: Activation<T>, excitation: Excitation<T>) -> T {
        if element == 0 {
            self.slow.derivative(activation, excitation)
        } else {
            self.fast.derivative(activation, excitation)
        }
    }
}

/// A unit's fibre force model: F_max and l_0, and the normalised fibre force
/// F̂_f at a normalised length and velocity and its activation. The crate's
/// one- and two-element muscles implement it; wrap a [`FascicleForce`] of your
/// own in [`Fascicle`].
pub trait UnitFiber<T: Float>: Scaled<T> {
    /// One activation, or one per element.
    type Activation: ActivationState<T>;
    /// F̂_f (Eq. 4-5; the bracket of Eq. 3-1 or 3-2) at l̂, v̂ (l_0/s) and the activation.
    fn normalized_fiber_force(
        &self,
        normalized_length: T,
        normalized_velocity: T,
        activation: Self::Activation,
    ) -> T;

    /// The force's parts as OpenSim reports them ([`FascicleForce::force_parts`]);
    /// `None`, the default, where the model does not split its force so (the
    /// two-element muscle, whose pools have a force-velocity curve each).
    fn force_parts(
        &self,
        normalized_length: T,
        normalized_velocity: T,
        activation: Self::Activation,
    ) -> Option<crate::muscle::FiberForceParts<T>> {
        let _ = (normalized_length, normalized_velocity, activation);
        None
    }

    /// ∫ F̂_p dl̂ to l̂ ([`FascicleForce::passive_integral`]); `None`, the default.
    fn passive_integral(&self, normalized_length: T) -> Option<T> {
        let _ = normalized_length;
        None
    }
}

impl<T, FL, FP, FV> UnitFiber<T> for OneElementMuscle<T, FL, FP, FV>
where
    T: Float + ActivationState<T>,
    FL: ForceLength<T>,
    FP: ForceLength<T>,
    FV: ForceVelocity<T>,
{
    type Activation = T;
    #[inline]
    fn normalized_fiber_force(&self, normalized_length: T, normalized_velocity: T, activation: T) -> T {
        FascicleForce::normalized_fascicle_force(self, normalized_length, normalized_velocity, activation)
    }
    fn force_parts(&self, l: T, v: T, a: T) -> Option<crate::muscle::FiberForceParts<T>> {
        FascicleForce::force_parts(self, l, v, a)
    }
    fn passive_integral(&self, normalized_length: T) -> Option<T> {
        FascicleForce::passive_integral(self, normalized_length)
    }
}

impl<T, FL, FP, FS, FF> UnitFiber<T> for TwoElementMuscle<T, FL, FP, FS, FF>
where
    T: Float + core::fmt::Debug,
    FL: ForceLength<T>,
    FP: ForceLength<T>,
    FS: ForceVelocity<T>,
    FF: ForceVelocity<T>,
{
    type Activation = [T; 2];
    #[inline]
    fn normalized_fiber_force(
        &self,
        normalized_length: T,
        normalized_velocity: T,
        [slow, fast]: [T; 2],
    ) -> T {
        TwoElementMuscle::normalized_fascicle_force(self, normalized_length, normalized_velocity, slow, fast)
    }
}

/// Any [`FascicleForce`] as a unit's one-activation fibre model.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Fascicle<M>(pub M);

impl<T: Float, M: Scaled<T>> Scaled<T> for Fascicle<M> {
    #[inline]
    fn parameters(&self) -> &MuscleParameters<T> {
        self.0.parameters()
    }
}

impl<T: Float + ActivationState<T>, M: FascicleForce<T>> UnitFiber<T> for Fascicle<M> {
    type Activation = T;
    #[inline]
    fn normalized_fiber_force(&self, normalized_length: T, normalized_velocity: T, activation: T) -> T {
        self.0.normalized_fascicle_force(normalized_length, normalized_velocity, activation)
    }
    fn force_parts(&self, l: T, v: T, a: T) -> Option<crate::muscle::FiberForceParts<T>> {
        self.0.force_parts(l, v, a)
    }
    fn passive_integral(&self, normalized_length: T) -> Option<T> {
        self.0.passive_integral(normalized_length)
    }
}
