//! Units that reproduce OpenSim 4.6's `Thelen2003Muscle` and
//! `Millard2012EquilibriumMuscle`, with their parameters named as OpenSim
//! names them.

use super::{DefaultStart, Fascicle, FixedWidth, MusculotendonUnit, NormalizingLength};
use crate::error::Result;
use crate::force_length::GaussianForceLength;
use crate::muscle::MuscleParameters;
use crate::num::{half_pi, lit};
use crate::opensim::{
    FirstOrderActivation, MillardActiveForceLengthParameters, MillardFiber,
    MillardFiberForceLengthParameters, MillardForceVelocityParameters, MillardTendon, MillardTendonCurve,
    MillardTendonParameters, ThelenFiber, ThelenForceVelocity, ThelenPassiveForceLength, ThelenTendon,
};
use crate::series::check_parameter;
use num_traits::Float;

fn check_pennation<T: Float>(pennation: T) -> Result<()> {
    check_parameter("pennation_angle_at_optimal", pennation, "in [0, π/2) rad", |b| {
        b >= T::zero() && b < half_pi()
    })
}

/// The parameters of OpenSim's `Thelen2003Muscle`, named as OpenSim names
/// them; [`Thelen2003Parameters::new`] sets OpenSim's defaults for the rest.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Thelen2003Parameters<T> {
    /// `max_isometric_force` F_max, in N.
    pub max_isometric_force: T,
    /// `optimal_fiber_length` l_opt, in m.
    pub optimal_fiber_length: T,
    /// `tendon_slack_length` l_s, in m.
    pub tendon_slack_length: T,
    /// `pennation_angle_at_optimal` β_opt, in rad (default 0).
    pub pennation_angle_at_optimal: T,
    /// `max_contraction_velocity` v_max, in l_opt/s (default 10).
    pub max_contraction_velocity: T,
    /// `FmaxTendonStrain`: tendon strain at F_max (default 0.04).
    pub fmax_tendon_strain: T,
    /// `FmaxMuscleStrain`: passive fibre strain at F_max (default 0.6).
    pub fmax_muscle_strain: T,
    /// `KshapeActive`: the active curve's γ (default 0.45).
    pub kshape_active: T,
    /// `KshapePassive`: the passive curve's k_PE (default 5).
    pub kshape_passive: T,
    /// `Af`: the force-velocity shape factor (default 0.25).
    pub af: T,
    /// `Flen`: the eccentric force at full lengthening (default 1.4).
    pub flen: T,
    /// `fv_linear_extrap_threshold` (default 0.95).
    pub fv_linear_extrap_threshold: T,
    /// `activation_time_constant` τ_a, in s (default 0.015).
    pub activation_time_constant: T,
    /// `deactivation_time_constant` τ_d, in s (default 0.050).
    pub deactivation_time_constant: T,
    /// `minimum_activation` a_min (default 0.01).
    pub minimum_activation: T,
    /// `maximum_pennation_angle`, in rad (default acos 0.1, 84.26°): OpenSim
    /// clamps the fibre at l_opt sin β_opt / sin of it, and so does the unit
    /// [`OpenSimUnit`](super::OpenSimUnit) builds.
    pub maximum_pennation_angle: T,
}

impl<T: Float> Thelen2003Parameters<T> {
    /// F_max (N), l_opt (m) and l_s (m), with OpenSim's defaults for the rest.
    pub fn new(max_isometric_force: T, optimal_fiber_length: T, tendon_slack_length: T) -> Self {
        Self {
            max_isometric_force,
            optimal_fiber_length,
            tendon_slack_length,
            pennation_angle_at_optimal: T::zero(),
            max_contraction_velocity: lit(10.0),
            fmax_tendon_strain: lit(0.04),
            fmax_muscle_strain: lit(0.6),
            kshape_active: lit(0.45),
            kshape_passive: lit(5.0),
            af: lit(0.25),
            flen: lit(1.4),
            fv_linear_extrap_threshold: lit(0.95),
            activation_time_constant: lit(0.015),
            deactivation_time_constant: lit(0.05),
            minimum_activation: lit(0.01),
            maximum_pennation_angle: lit::<T>(0.1).acos(),
        }
    }
}

/// The unit type of [`MusculotendonUnit::thelen2003`].
pub type Thelen2003Unit<T> =
    MusculotendonUnit<T, FirstOrderActivation<T>, Fascicle<ThelenFiber<T>>, ThelenTendon<T>, FixedWidth<T>>;

impl<T: Float> Thelen2003Unit<T> {
    /// OpenSim 4.6's `Thelen2003Muscle`: [`ThelenFiber`] (the Gaussian active
    /// curve, Thelen's passive curve and activation-dependent force-velocity
    /// relation, the activation clamp), [`ThelenTendon`], the first-order
    /// activation dynamics ([`FirstOrderActivation`]) and the fixed-width
    /// pennation model, l_0 = l_opt. (OpenSim clamps pennation at its
    /// `maximum_pennation_angle`, acos 0.1; the crate's fixed-width model
    /// reports the angle as is; the unit [`OpenSimUnit`](super::OpenSimUnit)
    /// builds clamps the fibre as OpenSim does.) [`Start::Default`](super::Start::Default)
    /// splits the MTU velocity by stiffness, as OpenSim's equilibrium.
    ///
    /// # Errors
    /// Any parameter outside its component's domain (see [`ThelenFiber`],
    /// [`ThelenPassiveForceLength::new`], [`ThelenForceVelocity::new`],
    /// [`ThelenTendon::new`], [`FirstOrderActivation::new`]); β_opt outside
    /// [0, π/2); γ not a positive normal float.
    ///
    /// # Example
    /// ```
    /// use musculotendon::musculotendon::{EquilibriumVelocity, MusculotendonUnit, Thelen2003Parameters};
    /// use musculotendon::roots::SolverSettings;
    /// let unit = MusculotendonUnit::thelen2003(&Thelen2003Parameters::new(1000.0f64, 0.1, 0.2))?;
    /// let state = unit.equilibrium(0.3, 0.5, EquilibriumVelocity::Fiber(0.0), &SolverSettings::default())?;
    /// assert!(state.tendon_force > 0.0 && state.fiber_length < 0.11);
    /// # Ok::<(), musculotendon::Error>(())
    /// ```
    pub fn thelen2003(p: &Thelen2003Parameters<T>) -> Result<Self> {
        check_pennation(p.pennation_angle_at_optimal)?;
        let fiber = ThelenFiber::new(
            MuscleParameters::from_optimal_fiber_length(p.max_isometric_force, p.optimal_fiber_length)?,
            GaussianForceLength::new(p.kshape_active)?,
            ThelenPassiveForceLength::new(p.fmax_muscle_strain, p.kshape_passive)?,
            ThelenForceVelocity::new(p.af, p.flen, p.fv_linear_extrap_threshold, p.max_contraction_velocity)?,
            p.minimum_activation,
        )?;
        let tendon = ThelenTendon::new(
            crate::opensim::ThelenTendonCurve::new(p.fmax_tendon_strain)?,
            p.tendon_slack_length,
            p.max_isometric_force,
        )?;
        let activation = FirstOrderActivation::new(
            p.activation_time_constant,
            p.deactivation_time_constant,
            p.minimum_activation,
        )?;
        let pennation = FixedWidth::at_optimal(p.optimal_fiber_length, p.pennation_angle_at_optimal)?;
        Ok(Self::new(activation, Fascicle(fiber), tendon, pennation, NormalizingLength::OptimalFiberLength)
            .with_default_start(DefaultStart::StiffnessSplit))
    }
}

/// The parameters of OpenSim's `Millard2012EquilibriumMuscle`, named as
/// OpenSim names them; [`Millard2012Parameters::new`] sets OpenSim's
/// defaults for the rest.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Millard2012Parameters<T> {
    /// `max_isometric_force` F_max, in N.
    pub max_isometric_force: T,
    /// `optimal_fiber_length` l_opt, in m.
    pub optimal_fiber_length: T,
    /// `tendon_slack_length` l_s, in m.
    pub tendon_slack_length: T,
    /// `pennation_angle_at_optimal` β_opt, in rad (default 0).
    pub pennation_angle_at_optimal: T,
    /// `max_contraction_velocity` v_max, in l_opt/s (default 10; it replaces
    /// the force-velocity parameters' own).
    pub max_contraction_velocity: T,
    /// `fiber_damping` β (default 0.1; below 0.001 the classic Hill model).
    pub fiber_damping: T,
    /// `minimum_activation` a_min (default 0.01).
    pub minimum_activation: T,
    /// `activation_time_constant` τ_a, in s (default 0.010).
    pub activation_time_constant: T,
    /// `deactivation_time_constant` τ_d, in s (default 0.040).
    pub deactivation_time_constant: T,
    /// `ActiveForceLengthCurve` (OpenSim's defaults).
    pub active_force_length: MillardActiveForceLengthParameters<T>,
    /// `FiberForceLengthCurve` (OpenSim's defaults).
    pub fiber_force_length: MillardFiberForceLengthParameters<T>,
    /// `ForceVelocityCurve` (OpenSim's defaults).
    pub force_velocity: MillardForceVelocityParameters<T>,
    /// `TendonForceLengthCurve` (OpenSim's defaults).
    pub tendon_force_length: MillardTendonParameters<T>,
    /// `maximum_pennation_angle`, in rad (default acos 0.1, 84.26°): OpenSim
    /// clamps the fibre at the longer of l_opt sin β_opt / sin of it and the
    /// active curve's `min_norm_active_fiber_length` l_opt, and so does the
    /// unit [`OpenSimUnit`](super::OpenSimUnit) builds.
    pub maximum_pennation_angle: T,
}

impl<T: Float> Millard2012Parameters<T> {
    /// F_max (N), l_opt (m) and l_s (m), with OpenSim's defaults for the rest.
    pub fn new(max_isometric_force: T, optimal_fiber_length: T, tendon_slack_length: T) -> Self {
        Self {
            max_isometric_force,
            optimal_fiber_length,
            tendon_slack_length,
            pennation_angle_at_optimal: T::zero(),
            max_contraction_velocity: lit(10.0),
            fiber_damping: lit(0.1),
            minimum_activation: lit(0.01),
            activation_time_constant: lit(0.01),
            deactivation_time_constant: lit(0.04),
            active_force_length: MillardActiveForceLengthParameters::default(),
            fiber_force_length: MillardFiberForceLengthParameters::default(),
            force_velocity: MillardForceVelocityParameters::default(),
            tendon_force_length: MillardTendonParameters::default(),
            maximum_pennation_angle: lit::<T>(0.1).acos(),
        }
    }
}

/// The unit type of [`MusculotendonUnit::millard2012`].
pub type Millard2012Unit<T> =
    MusculotendonUnit<T, FirstOrderActivation<T>, Fascicle<MillardFiber<T>>, MillardTendon<T>, FixedWidth<T>>;

impl<T: Float> Millard2012Unit<T> {
    /// OpenSim 4.6's `Millard2012EquilibriumMuscle`: [`MillardFiber`] with
    /// OpenSim's adjustments to its curves for the damped or the classic
    /// model ([`MillardFiber::adjusted`]), [`MillardTendon`], the first-order
    /// activation dynamics and the fixed-width pennation model, l_0 = l_opt.
    /// (OpenSim clamps pennation at its `maximum_pennation_angle`; the crate's
    /// fixed-width model reports the angle as is; the unit
    /// [`OpenSimUnit`](super::OpenSimUnit) builds clamps the fibre as OpenSim
    /// does.) [`Start::Default`](super::Start::Default) starts the
    /// fibre at rest, as OpenSim's equilibrium.
    ///
    /// # Errors
    /// Any parameter outside its component's domain; β_opt outside [0, π/2).
    ///
    /// # Example
    /// ```
    /// use musculotendon::musculotendon::{EquilibriumVelocity, Millard2012Parameters, MusculotendonUnit};
    /// use musculotendon::roots::SolverSettings;
    /// let unit = MusculotendonUnit::millard2012(&Millard2012Parameters::new(1000.0f64, 0.1, 0.2))?;
    /// let state = unit.equilibrium(0.3, 0.5, EquilibriumVelocity::Fiber(0.0), &SolverSettings::default())?;
    /// assert!(state.tendon_force > 0.0 && state.fiber_length < 0.11);
    /// # Ok::<(), musculotendon::Error>(())
    /// ```
    pub fn millard2012(p: &Millard2012Parameters<T>) -> Result<Self> {
        check_pennation(p.pennation_angle_at_optimal)?;
        let force_velocity = MillardForceVelocityParameters {
            max_contraction_velocity: p.max_contraction_velocity,
            ..p.force_velocity
        };
        let fiber = MillardFiber::adjusted(
            MuscleParameters::from_optimal_fiber_length(p.max_isometric_force, p.optimal_fiber_length)?,
            &p.active_force_length,
            &p.fiber_force_length,
            &force_velocity,
            p.fiber_damping,
            p.minimum_activation,
        )?;
        let tendon = MillardTendon::new(
            MillardTendonCurve::new(&p.tendon_force_length)?,
            p.tendon_slack_length,
            p.max_isometric_force,
        )?;
        let activation = FirstOrderActivation::new(
            p.activation_time_constant,
            p.deactivation_time_constant,
            p.minimum_activation,
        )?;
        let pennation = FixedWidth::at_optimal(p.optimal_fiber_length, p.pennation_angle_at_optimal)?;
        Ok(Self::new(activation, Fascicle(fiber), tendon, pennation, NormalizingLength::OptimalFiberLength)
            .with_default_start(DefaultStart::AtRest))
    }
}
