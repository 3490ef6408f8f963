//! The explicit (state-space) form of a unit (De Groote et al. 2016,
//! formulation 1; OpenSim's `DeGrooteFregly2016Muscle` in "explicit" tendon
//! compliance mode), and the adaptive integrator built on it.
//!
//! States x = (a, f̃_T), activation and normalised tendon force; inputs
//! (u, l_MTU, v_MTU). From f̃_T: the tendon length l_T = F_T⁻¹(F_max f̃_T), the
//! fibre from l_M = l_MTU − l_T, the force-velocity multiplier the balance
//! needs, f_V = (f̃_T / cos β − F̂_p(l̂)) / (a F̂_a(l̂)), the fibre velocity from
//! the curve's inverse, the muscle velocity v_M = v_f / (dl_f/dl_M), and
//!
//! ȧ = (activation dynamics)(a, u),  f̃_T′ = F_T′(l_T)/F_max · (v_MTU − v_M).
//!
//! The form needs an invertible force-velocity curve
//! ([`InvertibleForceVelocity`]) and a pennation model without force coupling
//! ([`UncoupledPennation`]). It is singular where a F̂_a(l̂) = 0 and stiff near
//! it: ∂f̃_T′/∂f̃_T grows as 1/(a F̂_a) (with OpenSim's defaults, about
//! −5·10³ s⁻¹ at a = 0.01), so an explicit integrator takes steps of a few
//! tenths of a millisecond at low activation; the implicit fixed-step
//! integrator ([`MusculotendonUnit::simulate`]) has no such limit.

use super::fiber::{ActivationState, UnitActivation};
use super::pennation::UncoupledPennation;
use super::trial::{MusculotendonOutput, Start, validate};
use super::{MusculotendonTrial, MusculotendonUnit, TendonCompliance, UnitState};
use crate::activation::{Activation, Excitation};
use crate::error::{Error, Result};
use crate::force_length::ForceLength;
use crate::force_velocity::InvertibleForceVelocity;
use crate::muscle::OneElementMuscle;
use crate::muscle::{FascicleForce, Scaled};
use crate::num::{lit, report};
use crate::ode::{OdeFailure, Tolerance, dopri5};
use crate::roots::SolverSettings;
use crate::series::{CubicSpline, check_input};
use crate::tendon::Tendon;
use num_traits::Float;

/// The state of the explicit form.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ExplicitState<T> {
    /// Activation a.
    pub activation: T,
    /// Normalised tendon force f̃_T = F_T / F_max (ignored by a rigid unit,
    /// whose tendon force follows from the kinematics).
    pub normalized_tendon_force: T,
}

/// The inputs of a unit at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct UnitInputs<T> {
    /// Excitation u.
    pub excitation: T,
    /// MTU length l_MTU, in m.
    pub mtu_length: T,
    /// MTU velocity v_MTU, in m/s (lengthening positive).
    pub mtu_velocity: T,
}

/// The time derivative of an [`ExplicitState`], in 1/s.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ExplicitDerivative<T> {
    /// da/dt.
    pub activation: T,
    /// df̃_T/dt (0 for a rigid unit).
    pub normalized_tendon_force: T,
}

/// The state of the fibre-length form (Millard et al. 2013; OpenSim's
/// `Thelen2003Muscle` and `Millard2012EquilibriumMuscle`): activation and
/// fibre length.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FiberLengthState<T> {
    /// Activation a.
    pub activation: T,
    /// Fibre length l_f, in m.
    pub fiber_length: T,
}

/// The time derivative of a [`FiberLengthState`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FiberLengthDerivative<T> {
    /// da/dt, in 1/s.
    pub activation: T,
    /// dl_f/dt = v_f, in m/s.
    pub fiber_length: T,
}

/// Settings of the adaptive integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: num_traits::Float + serde::Serialize",
        deserialize = "T: num_traits::Float + serde::Deserialize<'de>"
    ))
)]
pub struct Adaptive<T> {
    /// Relative tolerance on each state per step.
    pub relative_tolerance: T,
    /// Absolute tolerance on each state (both are normalised, of order 1).
    pub absolute_tolerance: T,
    /// Most steps, accepted and rejected.
    pub max_steps: usize,
    /// Tolerances of the initial equilibrium.
    pub solver: SolverSettings<T>,
}

impl<T: Float> Default for Adaptive<T> {
    /// Relative and absolute tolerance 10⁻⁸ (f64; 10⁻⁵ for f32), 10⁶ steps.
    fn default() -> Self {
        let tolerance = lit::<T>(1e-8).max(T::epsilon() * lit(100.0));
        Self {
            relative_tolerance: tolerance,
            absolute_tolerance: tolerance,
            max_steps: 1_000_000,
            solver: SolverSettings::default(),
        }
    }
}

impl<T, A, FL, FP, FV, Tn, P> MusculotendonUnit<T, A, OneElementMuscle<T, FL, FP, FV>, Tn, P>
where
    T: Float + ActivationState<T>,
    A: UnitActivation<T, State = T>,
    FL: ForceLength<T>,
    FP: ForceLength<T>,
    FV: InvertibleForceVelocity<T>,
    Tn: Tendon<T>,
    P: UncoupledPennation<T>,
{
    /// The explicit form's derivative at `state` and `inputs`, with the unit's
    /// state there (the force balance holds by construction).
    ///
    /// # Errors
    /// A value not finite, or an MTU length outside (0, 10] m ([`Error::InvalidInput`]);
    /// [`Error::InfeasibleMusculotendon`] (sample 0) where the state has no
    /// fibre (l_M ≤ 0, a tendon force below the tendon's least), or the
    /// force-velocity curve has no velocity for the multiplier the balance
    /// needs (a F̂_a = 0; the thesis's curve also below 0 and at its eccentric plateau).
    pub fn explicit_derivative(
        &self,
        state: &ExplicitState<T>,
        inputs: &UnitInputs<T>,
    ) -> Result<(ExplicitDerivative<T>, UnitState<T>)> {
        self.explicit_form_exists()?;
        check_input("activation", state.activation, "finite", |_| true)?;
        check_input("normalized_tendon_force", state.normalized_tendon_force, "finite", |_| true)?;
        check_input("excitation", inputs.excitation, "finite", |_| true)?;
        crate::series::check_body_length("mtu_length", inputs.mtu_length)?;
        check_input("mtu_velocity", inputs.mtu_velocity, "finite", |_| true)?;
        self.explicit_unchecked(state, inputs).map(|(d, s, _)| (d, s)).ok_or(Error::InfeasibleMusculotendon {
            sample: 0,
            reason: "the explicit form is undefined here (no fibre fits, or the force-velocity curve has no velocity for the balance); normalised tendon force",
            value: report(state.normalized_tendon_force),
        })
    }

    /// The fibre-length form's derivative at `state` and `inputs` (Millard et
    /// al. 2013, with a rigid tendon Zajac 1989): from l_f, the pennation
    /// model's configuration, the tendon length l_MTU − l_M and its force, the
    /// force-velocity multiplier the balance needs,
    /// f_V = (F_T/(F_max cos β) − F̂_p(l̂)) / (a F̂_a(l̂)), and v_f = l_0 F_V⁻¹(f_V):
    /// l_f′ = v_f. A rigid unit's fibre length follows the MTU (l_f′ from v_MTU).
    /// Like the tendon-force form it is singular where a F̂_a = 0, and it is
    /// stiff where the tendon is stiff (∂l_f′/∂l_f grows with the tendon's
    /// stiffness over a F̂_a).
    ///
    /// # Errors
    /// A value not finite, or a fibre or MTU length outside (0, 10] m ([`Error::InvalidInput`]);
    /// [`Error::InfeasibleMusculotendon`] (sample 0) where the fibre has no
    /// configuration or the force-velocity curve no velocity for the balance
    /// (a F̂_a = 0; with the thesis's curve, a slack tendon under an active
    /// fibre, which needs F̂_v ≤ 0).
    pub fn fiber_length_derivative(
        &self,
        state: &FiberLengthState<T>,
        inputs: &UnitInputs<T>,
    ) -> Result<(FiberLengthDerivative<T>, UnitState<T>)> {
        self.explicit_form_exists()?;
        check_input("activation", state.activation, "finite", |_| true)?;
        crate::series::check_body_length("fiber_length", state.fiber_length)?;
        check_input("excitation", inputs.excitation, "finite", |_| true)?;
        crate::series::check_body_length("mtu_length", inputs.mtu_length)?;
        check_input("mtu_velocity", inputs.mtu_velocity, "finite", |_| true)?;
        let undefined = Error::InfeasibleMusculotendon {
            sample: 0,
            reason: "the fibre-length form is undefined here (no configuration, or no velocity for the balance); fibre length",
            value: report(state.fiber_length),
        };
        if self.compliance == TendonCompliance::Rigid {
            // The fibre follows the MTU: its length is not a state; the
            // tendon-force form's rigid branch gives the rest.
            let (d, s, _) = self
                .explicit_unchecked(
                    &ExplicitState { activation: state.activation, normalized_tendon_force: T::zero() },
                    inputs,
                )
                .ok_or(undefined)?;
            return Ok((
                FiberLengthDerivative { activation: d.activation, fiber_length: s.fiber_velocity },
                s,
            ));
        }
        let muscle = &self.muscle;
        let (f_max, l0) =
            (muscle.parameters().max_isometric_force(), muscle.parameters().normalizing_length());
        let a = state.activation;
        // The line force enters only coupled pennation models, which this form excludes.
        let configuration =
            self.pennation.configuration(state.fiber_length, T::zero()).ok_or(undefined.clone())?;
        let tendon_length = inputs.mtu_length - configuration.muscle_length;
        let tendon_force = self.tendon.force(tendon_length);
        let line_force = tendon_force / f_max;
        let fiber_force = line_force / configuration.cos_pennation;
        let velocity = self.velocity_carrying(configuration.fiber_length / l0, fiber_force, a);
        let da = self.activation.element_derivative(0, Activation(a), Excitation(inputs.excitation));
        if !(velocity.is_finite() && da.is_finite() && tendon_force.is_finite()) {
            return Err(undefined);
        }
        let unit_state =
            self.balanced_state(a, tendon_length, line_force, configuration, velocity, fiber_force);
        Ok((FiberLengthDerivative { activation: da, fiber_length: velocity }, unit_state))
    }

    /// The fibre velocity (m/s) at which the fibre carries normalised force
    /// `fiber_force` at l̂ and activation a: l_0 F_V⁻¹((F̂ − F̂_p(l̂)) / (a F̂_a(l̂))).
    #[inline]
    fn velocity_carrying(&self, l_hat: T, fiber_force: T, a: T) -> T {
        let muscle = &self.muscle;
        let passive = muscle.passive_force_length().force(l_hat);
        let multiplier = (fiber_force - passive) / (a * muscle.active_force_length().force(l_hat));
        muscle.force_velocity().velocity_at(multiplier) * muscle.parameters().normalizing_length()
    }

    /// The unit's state at a configuration whose forces balance by construction.
    #[inline]
    fn balanced_state(
        &self,
        activation: T,
        tendon_length: T,
        line_force: T,
        configuration: super::FiberConfiguration<T>,
        fiber_velocity: T,
        fiber_force: T,
    ) -> UnitState<T> {
        self.state(
            activation,
            &super::balance::Balanced {
                line_force,
                tendon_length,
                configuration,
                fiber_velocity,
                normalized_fiber_force: fiber_force,
                evaluations: 0,
                residual: T::zero(),
                slope: T::nan(),
            },
        )
    }

    /// The derivative, the state and the tendon velocity, or `None` where the form is undefined.
    #[inline]
    /// `Err` where the activation follows the excitation: the explicit forms
    /// have activation as a state.
    fn explicit_form_exists(&self) -> Result<()> {
        if let Some(least) = self.minimum_fiber_length {
            return Err(Error::InvalidInput {
                name: "minimum_fiber_length",
                value: report(least),
                expected: "none: the explicit forms and the adaptive integrator do not clamp the fibre (a unit with OpenSim's clamp runs in simulate)",
            });
        }
        match self.activation_mode {
            super::ActivationMode::Dynamics => Ok(()),
            super::ActivationMode::FollowsExcitation => Err(Error::InvalidInput {
                name: "activation_mode",
                value: f64::NAN,
                expected: "ActivationMode::Dynamics: the explicit forms and the adaptive integrator have activation as a state (a unit whose activation follows the excitation runs in simulate)",
            }),
        }
    }

    fn explicit_unchecked(
        &self,
        state: &ExplicitState<T>,
        inputs: &UnitInputs<T>,
    ) -> Option<(ExplicitDerivative<T>, UnitState<T>, T)> {
        let muscle = &self.muscle;
        let f_max = muscle.parameters().max_isometric_force();
        let l0 = muscle.parameters().normalizing_length();
        let a = state.activation;
        let da = self.activation.element_derivative(0, Activation(a), Excitation(inputs.excitation));
        let rigid = self.compliance == TendonCompliance::Rigid;
        let (tendon_length, line_force) = if rigid {
            (self.tendon.slack_length(), T::nan())
        } else {
            let f = state.normalized_tendon_force;
            (self.tendon.length_at_force(f * f_max), f)
        };
        let configuration = self.pennation.fiber(inputs.mtu_length - tendon_length, line_force)?;
        let gearing = self.pennation.fiber_velocity(T::one(), &configuration);
        let l_hat = configuration.fiber_length / l0;
        let (fiber_velocity, fiber_force, line_force, d_force, tendon_velocity) = if rigid {
            let v = gearing * inputs.mtu_velocity;
            let fiber_force = muscle.normalized_fascicle_force(l_hat, v / l0, a);
            (v, fiber_force, fiber_force * configuration.cos_pennation, T::zero(), T::zero())
        } else {
            let fiber_force = line_force / configuration.cos_pennation;
            let v = self.velocity_carrying(l_hat, fiber_force, a);
            let muscle_velocity = v / gearing;
            let tendon_velocity = inputs.mtu_velocity - muscle_velocity;
            let d_force = self.tendon.stiffness(tendon_length) / f_max * tendon_velocity;
            (v, fiber_force, line_force, d_force, tendon_velocity)
        };
        if !(fiber_velocity.is_finite() && d_force.is_finite() && da.is_finite()) {
            return None;
        }
        let unit_state =
            self.balanced_state(a, tendon_length, line_force, configuration, fiber_velocity, fiber_force);
        Some((
            ExplicitDerivative { activation: da, normalized_tendon_force: d_force },
            unit_state,
            tendon_velocity,
        ))
    }

    /// Simulates a trial with the adaptive, error-controlled integrator on
    /// the explicit form (Dormand–Prince 5(4) with dense output; see
    /// `docs/equations.md`), for reference-quality answers: the MTU length and
    /// the excitation are read between samples from clamped cubic splines of
    /// the samples (the excitation's clamped to [0, 1]), and the outputs are
    /// reported at the sample times. It starts at equilibrium
    /// ([`Start::Equilibrium`]) at the spline's MTU velocity, or at rest
    /// ([`Start::AtRest`]).
    ///
    /// `fiber_velocity` and `tendon_velocity` are the explicit form's; the
    /// balance holds by construction (`residual` 0); `evaluations` counts the
    /// derivative evaluations since the previous sample.
    ///
    /// # Errors
    /// As [`simulate`](Self::simulate) for the trial; [`Start::Continue`]
    /// ([`Error::InvalidInput`]: a checkpoint is the fixed-step integrator's);
    /// [`Error::IntegrationFailed`] where the step size collapses or the step
    /// limit is used up.
    pub fn simulate_adaptive(
        &self,
        trial: &MusculotendonTrial<'_, T>,
        settings: &Adaptive<T>,
    ) -> Result<MusculotendonOutput<T>> {
        validate(trial)?;
        self.explicit_form_exists()?;
        let activation = match trial.start {
            Start::Equilibrium { activation }
            | Start::AtRest { activation }
            | Start::Default { activation } => activation,
            Start::Continue(_) => {
                return Err(Error::InvalidInput {
                    name: "start",
                    value: f64::NAN,
                    expected: "an equilibrium start (a checkpoint belongs to the fixed-step integrator)",
                });
            }
        };
        check_input("start activation", activation, "in [0, 1]", |a| a >= T::zero() && a <= T::one())?;
        for (name, value) in [
            ("relative_tolerance", settings.relative_tolerance),
            ("absolute_tolerance", settings.absolute_tolerance),
        ] {
            crate::series::check_positive_parameter(name, value)?;
        }
        let n = trial.mtu_length.len();
        let dt = trial.sample_interval;
        let mtu = CubicSpline::new(trial.mtu_length, dt);
        let excitation = CubicSpline::new(trial.excitation, dt);
        let inputs = |t: T| {
            let (mtu_length, mtu_velocity) = mtu.at(t);
            let u = excitation.at(t).0.max(T::zero()).min(T::one());
            UnitInputs { excitation: u, mtu_length, mtu_velocity }
        };
        let first = inputs(T::zero());
        let velocity = self.start_velocity(&trial.start, first.mtu_velocity);
        let start = self.equilibrium(trial.mtu_length[0], activation, velocity, &settings.solver)?;
        let f_max = self.max_isometric_force();
        let mut out = MusculotendonOutput::with_capacity(n);
        out.push(&start, T::zero(), f_max);
        if n == 1 {
            return Ok(out);
        }
        let evaluations = core::cell::Cell::new(0usize);
        let rhs = |t: T, y: &[T; 2]| {
            evaluations.set(evaluations.get() + 1);
            let state = ExplicitState { activation: y[0], normalized_tendon_force: y[1] };
            self.explicit_unchecked(&state, &inputs(t))
                .map(|(d, _, _)| [d.activation, d.normalized_tendon_force])
        };
        let tolerance = Tolerance {
            relative: settings.relative_tolerance,
            absolute: [settings.absolute_tolerance; 2],
            max_steps: settings.max_steps,
        };
        let mut failed = None;
        let t_end = dt * lit((n - 1) as f64);
        let y0 = [activation, start.tendon_force / f_max];
        let result = dopri5(rhs, T::zero(), y0, t_end, dt, &tolerance, |t, y| {
            if failed.is_some() {
                return;
            }
            let here = inputs(t);
            let state = ExplicitState { activation: y[0], normalized_tendon_force: y[1] };
            match self.explicit_unchecked(&state, &here) {
                Some((_, s, tendon_velocity)) => {
                    let s = UnitState { evaluations: evaluations.replace(0), ..s };
                    out.push(&s, tendon_velocity, f_max);
                }
                None => failed = Some(t),
            }
        });
        if let Some(t) = failed {
            return Err(Error::IntegrationFailed {
                time: report(t),
                step: f64::NAN,
                reason: "the explicit form is undefined at an output time",
            });
        }
        match result {
            Ok(_) if out.len() == n => out.check_finite().map(|()| out),
            Ok(_) => Err(Error::IntegrationFailed {
                time: report(t_end),
                step: report(dt),
                reason: "the dense output missed sample times",
            }),
            Err(OdeFailure::StepTooSmall { time, step }) => Err(Error::IntegrationFailed {
                time: report(time),
                step: report(step),
                reason: "the step size fell below the resolution of the time (stiff, or undefined nearby)",
            }),
            Err(OdeFailure::TooManySteps { time, steps }) => Err(Error::IntegrationFailed {
                time: report(time),
                step: steps as f64,
                reason: "the step limit was used up (the step column holds the number of steps)",
            }),
            Err(OdeFailure::Undefined { time }) => Err(Error::IntegrationFailed {
                time: report(time),
                step: 0.0,
                reason: "the explicit form is undefined at the initial equilibrium",
            }),
        }
    }
}
