//! Musculotendon units: activation dynamics, a fibre force model, a pennation
//! model and a compliant (or rigid) tendon in series, driven by
//! musculotendon (MTU) length and excitation (Zajac 1989; De Groote et al.
//! 2016; Millard et al. 2013).
//!
//! The thesis drives its muscles with measured fascicle length (chapter 3) or
//! belly length (chapter 4); a researcher whose data are an MTU length from a
//! musculoskeletal model (OpenSim's MuscleAnalysis, MuJoCo's actuator length)
//! and an excitation needs the unit: the fibre length at which the tendon
//! force equals the fibre force along the tendon,
//!
//! F_T(l_T) = F_max F̂_f(l̂_f, v̂_f, a) cos β,  l_MTU = l_T + l_M(l_f, β, F_T),
//!
//! where l_M is the muscle length along the tendon (the fibre's projection for
//! OpenSim's pennation; the thesis's belly, aponeurosis included, for its
//! geometries; see [`PennationModel`]).
//!
//! - [`MusculotendonUnit::equilibrium`]: the state at one instant from MTU
//!   length, activation and a fibre or MTU velocity (what initialises every
//!   simulation);
//! - [`MusculotendonUnit::explicit_derivative`] and
//!   [`MusculotendonUnit::fiber_length_derivative`]: the state-space forms, in
//!   (activation, tendon force) and (activation, fibre length), for users with
//!   their own integrators or optimal control;
//! - [`MusculotendonUnit::simulate_adaptive`]: a trial by an adaptive,
//!   error-controlled integrator on the explicit form;
//! - [`MusculotendonUnit::simulate`]: a whole trial from sampled MTU length and
//!   excitation, by an implicit fixed-step integrator at the data's own rate
//!   (backward differences of order 1 or 2 in activation and fibre length, one
//!   bracketed solve per step; [`FixedStep`]);
//! - [`PolynomialPath`]: the MTU length and moment arms as one polynomial of
//!   the joint angles, fitted to a musculoskeletal model's path (what drives a
//!   unit from joint kinematics).
//!
//! Every solve is one residual in the normalised tendon force handed to the
//! crate's root finder ([`roots::find_root`](crate::roots::find_root)); its
//! slope is at least 1, so it has one root, which cannot be missed.
//!
//! # Example
//! ```
//! use musculotendon::musculotendon::{DeGrooteParameters, FixedStep, MusculotendonTrial, MusculotendonUnit, Start};
//! // OpenSim's DeGrooteFregly2016Muscle: F_max 1000 N, l_opt 0.1 m, l_s 0.2 m, 10° at optimal length.
//! let unit = MusculotendonUnit::de_groote(&DeGrooteParameters {
//!     pennation_angle_at_optimal: 10f64.to_radians(),
//!     ..DeGrooteParameters::new(1000.0, 0.1, 0.2)
//! })?;
//! let dt = 1e-3;
//! let mtu_length: Vec<f64> = (0..500).map(|i| 0.3 + 0.01 * (i as f64 * dt * 6.0).sin()).collect();
//! let excitation = vec![0.5; 500];
//! let out = unit.simulate(
//!     &MusculotendonTrial { mtu_length: &mtu_length, excitation: &excitation, sample_interval: dt, start: Start::Equilibrium { activation: 0.5 } },
//!     &FixedStep::default(),
//! )?;
//! // Tendon force is the fibre force along the tendon at every sample.
//! assert!(out.tendon_force.iter().all(|f| *f > 0.0 && *f < 1000.0));
//! # Ok::<(), musculotendon::Error>(())
//! ```

mod balance;
mod details;
mod explicit;
mod fiber;
mod opensim_presets;
mod opensim_unit;
mod path;
mod pennation;
mod rigid_tendon;
mod set;
mod trial;

pub use details::{SampleDetails, UnitDetails};
pub use explicit::{
    Adaptive, ExplicitDerivative, ExplicitState, FiberLengthDerivative, FiberLengthState, UnitInputs,
};
pub use fiber::{ActivationState, Dynamics, Fascicle, SlowFast, UnitActivation, UnitFiber};
pub use opensim_presets::{Millard2012Parameters, Millard2012Unit, Thelen2003Parameters, Thelen2003Unit};
pub use opensim_unit::{OpenSimClass, OpenSimFlags, OpenSimUnit};
pub use path::{MAX_PATH_COORDINATES, MAX_PATH_DEGREE, MAX_PATH_FIT_WORK, PolynomialPath, path_terms};
pub use pennation::{
    FiberConfiguration, FixedWidth, PennationModel, ThesisPennation, UncoupledPennation, Unpennated,
};
pub use rigid_tendon::{RigidTendonParameters, RigidTendonUnit};
pub use set::UnitSet;
pub use trial::{
    Checkpoint, ClampedExcitation, FixedStep, MusculotendonOutput, MusculotendonTrial, Start, StepOrder,
    clamp_excitation,
};

use crate::activation::ZajacActivation;
use crate::error::Result;
use crate::force_length::{OttenForceLength, QuadraticPassiveForceLength};
use crate::force_velocity::HillForceVelocity;
use crate::muscle::{MuscleParameters, OneElementMuscle, TwoElementMuscle};
use crate::num::{half_pi, lit};
use crate::opensim::{
    DeGrooteActivation, DeGrooteActiveForceLength, DeGrooteForceVelocity, DeGrootePassiveForceLength,
    DeGrooteTendon,
};
use crate::roots::SolverSettings;
use crate::series::{check_input, check_parameter, check_positive_parameter};
use crate::tendon::{PiecewiseLinearTendon, Tendon};
use crate::thesis::ChapterThreeSubject;
use balance::{Balance, VelocityRule};
use num_traits::Float;

/// What the fibre model's normalising length l_0 is (l̂ = l_f / l_0). A unit
/// states it, so that a result is read with the convention it was computed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum NormalizingLength {
    /// The optimal fibre length l_opt, at which the active curve peaks
    /// (OpenSim, MuJoCo, De Groote et al. 2016, Millard et al. 2013).
    OptimalFiberLength,
    /// The fascicle slack length l_0,f, the fascicle length at tendon slack
    /// length (the thesis, 3.2.1).
    FascicleSlackLength,
}

/// Whether the tendon stretches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum TendonCompliance {
    /// The tendon follows its force-length curve.
    Compliant,
    /// The tendon stays at its slack length (OpenSim's `ignore_tendon_compliance`):
    /// the fibre follows the MTU length, and the step needs no solve unless the
    /// pennation model is force-coupled.
    Rigid,
}

/// A musculotendon unit: activation dynamics `A`, fibre force model `M`
/// (F_max and l_0 in its [`MuscleParameters`]), tendon `Tn` (its slack length
/// is the unit's) and pennation model `P`, in series.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MusculotendonUnit<T, A, M, Tn, P> {
    activation: A,
    muscle: M,
    tendon: Tn,
    pennation: P,
    normalizing_length: NormalizingLength,
    compliance: TendonCompliance,
    #[cfg_attr(feature = "serde", serde(default))]
    activation_mode: ActivationMode,
    #[cfg_attr(feature = "serde", serde(default))]
    default_start: DefaultStart,
    #[cfg_attr(feature = "serde", serde(default = "no_clamp"))]
    minimum_fiber_length: Option<T>,
    #[cfg_attr(feature = "serde", serde(skip))]
    _float: core::marker::PhantomData<T>,
}

/// No clamp of the fibre (a stored unit that names none; without `T: Default`).
#[cfg(feature = "serde")]
fn no_clamp<T>() -> Option<T> {
    None
}

/// Whether a unit integrates its activation dynamics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ActivationMode {
    /// Activation follows the excitation through the unit's activation dynamics.
    #[default]
    Dynamics,
    /// Activation is the excitation at every sample, through the dynamics'
    /// [`UnitActivation::activation_without_dynamics`] (OpenSim's
    /// `ignore_activation_dynamics`: De Groote's takes the excitation as it is,
    /// the first-order model of Millard's clamps it to [a_min, 1]); a trial's
    /// start activation is then not read. Only the implicit fixed-step
    /// integrator ([`MusculotendonUnit::simulate`]) takes it: the explicit
    /// forms have activation as a state.
    FollowsExcitation,
}

/// What [`Start::Default`] means for a unit: how the tool the unit mirrors
/// initialises it. The presets set it (OpenSim's
/// `Millard2012EquilibriumMuscle` starts [`AtRest`](DefaultStart::AtRest), its
/// `Thelen2003Muscle` with the [`StiffnessSplit`](DefaultStart::StiffnessSplit),
/// its `DeGrooteFregly2016Muscle` and the thesis's units at
/// [`Equilibrium`](DefaultStart::Equilibrium)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum DefaultStart {
    /// [`Start::Equilibrium`]: the fibre takes up the MTU velocity.
    #[default]
    Equilibrium,
    /// [`Start::AtRest`]: the fibre at rest.
    AtRest,
    /// At equilibrium with the MTU velocity split between tendon and fibre by
    /// their stiffnesses ([`EquilibriumVelocity::StiffnessSplit`]; OpenSim's
    /// `Thelen2003Muscle`).
    StiffnessSplit,
}

/// The state of a unit at one instant. SI units; shortening negative.
/// `E` is the activation: `T`, or `[T; 2]` (slow, fast) for a two-element unit.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct UnitState<T, E = T> {
    /// Activation a, in [0, 1] (per element).
    pub activation: E,
    /// Fibre length l_f, in m.
    pub fiber_length: T,
    /// Fibre velocity v_f, in m/s.
    pub fiber_velocity: T,
    /// Pennation β, in rad.
    pub pennation: T,
    /// The muscle's length along the tendon, l_MTU − l_T, in m: for OpenSim's
    /// muscles the fibre's projection l_f cos β (OpenSim's
    /// `getFiberLengthAlongTendon`), for the thesis's geometries the belly
    /// (aponeurosis included). Not OpenSim's `Muscle.getLength()`, which is the
    /// whole path (the trial's MTU length).
    pub length_along_tendon: T,
    /// Tendon length l_T, in m (below the slack length only where the tendon is slack).
    pub tendon_length: T,
    /// Tendon force F_T, in N (= fibre force along the tendon).
    pub tendon_force: T,
    /// Normalised fibre force F̂_f (Eq. 4-5), along the fibre.
    pub normalized_fiber_force: T,
    /// Evaluations of the balance the solve used.
    pub evaluations: usize,
    /// |F_T/F_max − F̂_f cos β| at the last point evaluated.
    pub residual: T,
}

/// The velocity an equilibrium is solved at.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum EquilibriumVelocity<T> {
    /// The fibre velocity v_f (m/s).
    Fiber(T),
    /// The MTU velocity v_MTU (m/s), taken up by the fibre with the tendon
    /// force constant (OpenSim's `computeInitialFiberEquilibrium`, which sets
    /// the tendon force's derivative to zero).
    Musculotendon(T),
    /// The MTU velocity v_MTU (m/s) split between the tendon and the fibre by
    /// their stiffnesses along the tendon, the muscle length along the tendon
    /// changing at k_T/(k_M + k_T) v_MTU (OpenSim's `Thelen2003Muscle`
    /// `computeInitialFiberEquilibrium`; 0 where the tendon is slack).
    StiffnessSplit(T),
}

impl<T, A, M, Tn, P> MusculotendonUnit<T, A, M, Tn, P> {
    /// Composes a unit from its components (each validated when built), and
    /// states what the fibre model's normalising length is.
    pub fn new(
        activation: A,
        muscle: M,
        tendon: Tn,
        pennation: P,
        normalizing_length: NormalizingLength,
    ) -> Self {
        Self {
            activation,
            muscle,
            tendon,
            pennation,
            normalizing_length,
            compliance: TendonCompliance::Compliant,
            activation_mode: ActivationMode::Dynamics,
            default_start: DefaultStart::Equilibrium,
            minimum_fiber_length: None,
            _float: core::marker::PhantomData,
        }
    }

    /// The same unit with a rigid (or, again, compliant) tendon.
    pub fn with_tendon_compliance(self, compliance: TendonCompliance) -> Self {
        Self { compliance, ..self }
    }

    /// The same unit with its activation dynamics integrated, or ignored
    /// (activation = excitation; OpenSim's `ignore_activation_dynamics`).
    pub fn with_activation_mode(self, activation_mode: ActivationMode) -> Self {
        Self { activation_mode, ..self }
    }

    /// The same unit, [`Start::Default`] meaning `default_start`.
    pub fn with_default_start(self, default_start: DefaultStart) -> Self {
        Self { default_start, ..self }
    }

    /// The same unit with OpenSim's clamp of the fibre at `minimum_fiber_length`
    /// (m; `None`: none, the default): where the force balance would put the
    /// fibre shorter, it is held there at rest and carries no force, and the
    /// tendon takes the rest of the MTU length with the force its curve gives
    /// (the state is then out of balance, as OpenSim's: `residual` says by how
    /// much). OpenSim's `Millard2012EquilibriumMuscle` and `Thelen2003Muscle`
    /// clamp so (`isFiberStateClamped`); [`OpenSimUnit`] sets their lengths.
    pub fn with_minimum_fiber_length(self, minimum_fiber_length: Option<T>) -> Self {
        Self { minimum_fiber_length, ..self }
    }

    /// The length the fibre is clamped at, if any ([`with_minimum_fiber_length`](Self::with_minimum_fiber_length)).
    pub fn minimum_fiber_length(&self) -> Option<T>
    where
        T: Copy,
    {
        self.minimum_fiber_length
    }

    /// Whether the activation dynamics are integrated.
    pub fn activation_mode(&self) -> ActivationMode {
        self.activation_mode
    }

    /// What [`Start::Default`] means for this unit.
    pub fn default_start(&self) -> DefaultStart {
        self.default_start
    }

    /// The activation dynamics.
    pub fn activation_dynamics(&self) -> &A {
        &self.activation
    }

    /// The fibre force model.
    pub fn muscle(&self) -> &M {
        &self.muscle
    }

    /// The tendon.
    pub fn tendon(&self) -> &Tn {
        &self.tendon
    }

    /// The pennation model.
    pub fn pennation(&self) -> &P {
        &self.pennation
    }

    /// What the fibre model's l_0 is.
    pub fn normalizing_length(&self) -> NormalizingLength {
        self.normalizing_length
    }

    /// Rigid or compliant tendon.
    pub fn tendon_compliance(&self) -> TendonCompliance {
        self.compliance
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
    /// F_max, in N.
    pub fn max_isometric_force(&self) -> T {
        self.muscle.parameters().max_isometric_force()
    }

    /// The tendon slack length l_s, in m.
    pub fn tendon_slack_length(&self) -> T {
        self.tendon.slack_length()
    }

    /// What in a simulated trial looks like a units slip
    /// ([`plausibility`](crate::plausibility)): fibre lengths outside
    /// [0.3, 2] l_0, pennation above 60°, tendon strain above 10 %.
    pub fn plausibility<E: Copy>(&self, output: &MusculotendonOutput<T, E>) -> crate::plausibility::Report {
        let mut report = crate::plausibility::Report::default();
        let inv_l0 = T::one() / self.muscle.parameters().normalizing_length();
        report.fibre("fiber_length", &output.fiber_length, inv_l0, &output.pennation);
        let slack = self.tendon.slack_length();
        let limit = lit::<T>(1.1) * slack;
        report.scan(
            crate::plausibility::Concern::TendonStrainBeyondLinearRegion,
            "tendon_length",
            &output.tendon_length,
            |_, &l| l,
            |_, l| self.tendon_compliance() == TendonCompliance::Compliant && l > limit,
        );
        report
    }

    fn balance(
        &self,
        mtu_length: T,
        activation: A::State,
        rule: VelocityRule<T>,
        rest_length: T,
        constants: balance::Constants<T>,
    ) -> Balance<'_, T, M, Tn, P> {
        Balance {
            muscle: &self.muscle,
            tendon: &self.tendon,
            pennation: &self.pennation,
            rigid: self.compliance == TendonCompliance::Rigid,
            mtu_length,
            activation,
            rule,
            rest_length,
            constants,
        }
    }

    fn constants(&self) -> balance::Constants<T> {
        balance::Constants::of(&self.muscle, &self.tendon, self.compliance == TendonCompliance::Rigid)
    }

    /// The equilibrium at MTU length `mtu_length` (m) and activation
    /// `activation`: the fibre length at which the tendon force equals the
    /// fibre force along the tendon, at the given fibre or MTU velocity.
    /// A slack tendon (the thesis's, where the fibre cannot pull it taut)
    /// carries no force, and the fibre, not determined by force, is returned at
    /// its normalising length l_0 where it fits (else the nearest length that
    /// fits); at a given fibre velocity it is shortened as far as it must be to
    /// carry no force, and at a given MTU velocity (which the slack tendon takes
    /// up) it is given the slowest shortening at which it carries none (0 for
    /// an inactive fibre; the maximum speed for an active Hill fibre).
    ///
    /// # Errors
    /// MTU length outside (0, 10] m, activation outside [0, 1], a velocity not
    /// finite: [`Error::InvalidInput`](crate::Error::InvalidInput).
    /// [`Error::InfeasibleMusculotendon`](crate::Error::InfeasibleMusculotendon)
    /// where no state exists, and
    /// [`Error::MusculotendonNoConvergence`](crate::Error::MusculotendonNoConvergence);
    /// both report sample 0.
    pub fn equilibrium(
        &self,
        mtu_length: T,
        activation: A::State,
        velocity: EquilibriumVelocity<T>,
        settings: &SolverSettings<T>,
    ) -> Result<UnitState<T, A::State>> {
        crate::series::check_body_length("mtu_length", mtu_length)?;
        for i in 0..A::State::COUNT {
            check_input("activation", activation.get(i), "in [0, 1]", |a| a >= T::zero() && a <= T::one())?;
        }
        let rule = match velocity {
            EquilibriumVelocity::Fiber(v) => {
                check_input("fiber_velocity", v, "finite", |_| true)?;
                VelocityRule::Fiber(v)
            }
            EquilibriumVelocity::Musculotendon(v) => {
                check_input("mtu_velocity", v, "finite", |_| true)?;
                VelocityRule::Muscle(v)
            }
            EquilibriumVelocity::StiffnessSplit(v) => {
                check_input("mtu_velocity", v, "finite", |_| true)?;
                VelocityRule::StiffnessSplit(v)
            }
        };
        let rest = self.muscle.parameters().normalizing_length();
        let balanced = self.balance(mtu_length, activation, rule, rest, self.constants()).solve(
            0,
            lit(0.1),
            T::zero(),
            T::zero(),
            settings,
        )?;
        let state = self.state(activation, &balanced);
        Ok(self.clamped(mtu_length, &state).map_or(state, |(clamped, _)| clamped))
    }

    /// The state clamped at the minimum fibre length, and its line force, where
    /// `state`'s fibre is shorter ([`with_minimum_fiber_length`](Self::with_minimum_fiber_length));
    /// `None` where it is not (or the unit has no clamp).
    pub(super) fn clamped(
        &self,
        mtu_length: T,
        state: &UnitState<T, A::State>,
    ) -> Option<(UnitState<T, A::State>, T)> {
        let least = self.minimum_fiber_length?;
        if state.fiber_length >= least {
            return None;
        }
        let configuration = self.pennation.configuration(least, T::zero())?;
        let f_max = self.max_isometric_force();
        let (tendon_length, tendon_force) = if self.compliance == TendonCompliance::Rigid {
            (self.tendon.slack_length(), T::zero())
        } else {
            let length = mtu_length - configuration.muscle_length;
            (length, self.tendon.force(length))
        };
        let clamped = UnitState {
            activation: state.activation,
            fiber_length: least,
            fiber_velocity: T::zero(),
            pennation: pennation_angle(&configuration),
            length_along_tendon: configuration.muscle_length,
            tendon_length,
            tendon_force,
            normalized_fiber_force: T::zero(),
            evaluations: state.evaluations,
            residual: (tendon_force / f_max).abs(),
        };
        Some((clamped, tendon_force / f_max))
    }

    fn state(&self, activation: A::State, b: &balance::Balanced<T>) -> UnitState<T, A::State> {
        UnitState {
            activation,
            fiber_length: b.configuration.fiber_length,
            fiber_velocity: b.fiber_velocity,
            pennation: pennation_angle(&b.configuration),
            length_along_tendon: b.configuration.muscle_length,
            tendon_length: b.tendon_length,
            tendon_force: b.line_force * self.max_isometric_force(),
            normalized_fiber_force: b.normalized_fiber_force,
            evaluations: b.evaluations,
            residual: b.residual,
        }
    }
}

/// β from sin β and cos β (β ∈ [0, π/2]): the crate's inline arctangent of
/// their ratio (within 2 ulp of atan2, a third of its cost).
#[inline]
pub(crate) fn pennation_angle<T: Float>(c: &FiberConfiguration<T>) -> T {
    if c.sin_pennation > T::zero() && c.cos_pennation > T::zero() {
        crate::num::atan_of_ratio(c.sin_pennation, c.cos_pennation)
    } else {
        c.sin_pennation.atan2(c.cos_pennation)
    }
}

/// The parameters of OpenSim's `DeGrooteFregly2016Muscle`, named as OpenSim
/// names them; [`DeGrooteParameters::new`] sets OpenSim's defaults for the rest.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DeGrooteParameters<T> {
    /// `max_isometric_force` F_max, in N.
    pub max_isometric_force: T,
    /// `optimal_fiber_length` l_opt, in m.
    pub optimal_fiber_length: T,
    /// `tendon_slack_length` l_s, in m.
    pub tendon_slack_length: T,
    /// `pennation_angle_at_optimal` β_opt, in rad (OpenSim's default 0).
    pub pennation_angle_at_optimal: T,
    /// `max_contraction_velocity` v_max, in l_opt/s (default 10).
    pub max_contraction_velocity: T,
    /// `tendon_strain_at_one_norm_force` (default 0.049).
    pub tendon_strain_at_one_norm_force: T,
    /// `passive_fiber_strain_at_one_norm_force` (default 0.6).
    pub passive_fiber_strain_at_one_norm_force: T,
    /// `active_force_width_scale` (default 1).
    pub active_force_width_scale: T,
    /// `activation_time_constant` τ_a, in s (default 0.015).
    pub activation_time_constant: T,
    /// `deactivation_time_constant` τ_d, in s (default 0.060).
    pub deactivation_time_constant: T,
    /// `activation_dynamics_smoothing` b (default 0.1).
    pub activation_dynamics_smoothing: T,
}

impl<T: Float> DeGrooteParameters<T> {
    /// F_max (N), l_opt (m) and l_s (m), with OpenSim's defaults for the rest.
    pub fn new(max_isometric_force: T, optimal_fiber_length: T, tendon_slack_length: T) -> Self {
        Self {
            max_isometric_force,
            optimal_fiber_length,
            tendon_slack_length,
            pennation_angle_at_optimal: T::zero(),
            max_contraction_velocity: lit(10.0),
            tendon_strain_at_one_norm_force: lit(0.049),
            passive_fiber_strain_at_one_norm_force: lit(0.6),
            active_force_width_scale: T::one(),
            activation_time_constant: lit(0.015),
            deactivation_time_constant: lit(0.06),
            activation_dynamics_smoothing: lit(0.1),
        }
    }
}

/// The unit type of [`MusculotendonUnit::de_groote`].
pub type DeGrooteUnit<T> = MusculotendonUnit<
    T,
    DeGrooteActivation<T>,
    OneElementMuscle<
        T,
        DeGrooteActiveForceLength<T>,
        DeGrootePassiveForceLength<T>,
        DeGrooteForceVelocity<T>,
    >,
    DeGrooteTendon<T>,
    FixedWidth<T>,
>;

impl<T: Float> DeGrooteUnit<T> {
    /// OpenSim 4.6's `DeGrooteFregly2016Muscle` with fibre damping 0 (its
    /// default): De Groote et al.'s (2016) curves and activation dynamics
    /// ([`opensim`](crate::opensim)), the fixed-width pennation model, l_0 = l_opt.
    ///
    /// # Errors
    /// Any parameter outside OpenSim's bounds (F_max, l_opt, l_s, v_max, the
    /// strains and time constants > 0; β_opt in [0, π/2); width scale ≥ 1;
    /// smoothing ≥ 0).
    pub fn de_groote(p: &DeGrooteParameters<T>) -> Result<Self> {
        check_parameter(
            "pennation_angle_at_optimal",
            p.pennation_angle_at_optimal,
            "in [0, π/2) rad",
            |b| b >= T::zero() && b < half_pi(),
        )?;
        let muscle = OneElementMuscle::new(
            MuscleParameters::from_optimal_fiber_length(p.max_isometric_force, p.optimal_fiber_length)?,
            DeGrooteActiveForceLength::new(p.active_force_width_scale)?,
            DeGrootePassiveForceLength::new(p.passive_fiber_strain_at_one_norm_force)?,
            DeGrooteForceVelocity::new(p.max_contraction_velocity)?,
        );
        let tendon = DeGrooteTendon::new(
            crate::opensim::DeGrooteTendonCurve::new(p.tendon_strain_at_one_norm_force)?,
            p.tendon_slack_length,
            p.max_isometric_force,
        )?;
        let activation = DeGrooteActivation::new(
            p.activation_time_constant,
            p.deactivation_time_constant,
            p.activation_dynamics_smoothing,
        )?;
        let pennation = FixedWidth::at_optimal(p.optimal_fiber_length, p.pennation_angle_at_optimal)?;
        Ok(Self::new(activation, muscle, tendon, pennation, NormalizingLength::OptimalFiberLength))
    }
}

/// The unit type of [`MusculotendonUnit::thesis_medial_gastrocnemius`].
pub type ThesisUnit<T, P> = MusculotendonUnit<
    T,
    ZajacActivation<T>,
    OneElementMuscle<T, OttenForceLength<T>, QuadraticPassiveForceLength<T>, HillForceVelocity<T>>,
    PiecewiseLinearTendon<T>,
    P,
>;

/// The Achilles tendon slack length of the thesis's preset: the mean of
/// Table 2-1's slack lengths at 310° (195.1 mm, 2.4), in m.
pub const THESIS_TENDON_SLACK_LENGTH: f64 = 0.1951;

impl<T: Float, P: PennationModel<T>> ThesisUnit<T, P> {
    /// The thesis's medial gastrocnemius as a unit: the one-element model of
    /// 3.2.1 (Otten, quadratic passive, Hill force-velocity, normalised by the
    /// fascicle slack length `fascicle_slack_length`), total-excitation Zajac
    /// dynamics (Table 3-3), F_max and the MG tendon stiffness of `subject`
    /// (Table 3-1) with the thesis's toe region (Eq. 3-11) and the Table 2-1
    /// mean slack length [`THESIS_TENDON_SLACK_LENGTH`], and `pennation`.
    ///
    /// # Errors
    /// `fascicle_slack_length` not finite or ≤ 0.
    pub fn thesis_medial_gastrocnemius(
        subject: &ChapterThreeSubject,
        fascicle_slack_length: T,
        pennation: P,
    ) -> Result<Self> {
        let (parameters, tendon) = thesis_mg(subject, fascicle_slack_length)?;
        Ok(Self::new(
            ZajacActivation::total(),
            OneElementMuscle::thesis(parameters),
            tendon,
            pennation,
            NormalizingLength::FascicleSlackLength,
        ))
    }
}

/// The thesis MG's F_max and normalisation, and its Achilles tendon (Tables 2-1, 3-1; Eq. 3-11).
fn thesis_mg<T: Float>(
    subject: &ChapterThreeSubject,
    fascicle_slack_length: T,
) -> Result<(MuscleParameters<T>, PiecewiseLinearTendon<T>)> {
    check_positive_parameter("fascicle_slack_length", fascicle_slack_length)?;
    let parameters = MuscleParameters::from_fascicle_slack_length(
        lit(subject.mg_max_isometric_force),
        fascicle_slack_length,
    )?;
    let tendon = PiecewiseLinearTendon::with_thesis_toe(
        lit(THESIS_TENDON_SLACK_LENGTH),
        lit(subject.mg_tendon_stiffness),
    )?;
    Ok((parameters, tendon))
}

/// The unit type of [`MusculotendonUnit::thesis_two_element_medial_gastrocnemius`].
pub type ThesisTwoElementUnit<T, P> = MusculotendonUnit<
    T,
    SlowFast<ZajacActivation<T>, ZajacActivation<T>>,
    TwoElementMuscle<
        T,
        OttenForceLength<T>,
        QuadraticPassiveForceLength<T>,
        HillForceVelocity<T>,
        HillForceVelocity<T>,
    >,
    PiecewiseLinearTendon<T>,
    P,
>;

impl<T: Float, P: PennationModel<T>> ThesisTwoElementUnit<T, P> {
    /// The thesis's two-element (slow/fast) medial gastrocnemius as a unit
    /// (Eq. 3-2, c1 = 2): slow and fast Zajac dynamics (Table 3-3, τ = 45 and
    /// 25 ms), slow (v0 = 5, α = 0.18) and fast (v0 = 10, α = 0.29) force-velocity
    /// curves, with the tendon and normalisation of
    /// [`thesis_medial_gastrocnemius`](MusculotendonUnit::thesis_medial_gastrocnemius).
    /// Its trials take excitations and give activations as `[slow, fast]`.
    ///
    /// # Errors
    /// `fascicle_slack_length` not finite or ≤ 0.
    pub fn thesis_two_element_medial_gastrocnemius(
        subject: &ChapterThreeSubject,
        fascicle_slack_length: T,
        pennation: P,
    ) -> Result<Self> {
        let (parameters, tendon) = thesis_mg(subject, fascicle_slack_length)?;
        Ok(Self::new(
            SlowFast { slow: ZajacActivation::slow(), fast: ZajacActivation::fast() },
            TwoElementMuscle::thesis(parameters),
            tendon,
            pennation,
            NormalizingLength::FascicleSlackLength,
        ))
    }
}
