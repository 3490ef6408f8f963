//! OpenSim 4.6's `RigidTendonMuscle`: no state at all. The tendon stays at
//! its slack length, activation is the excitation, and the force follows from
//! the MTU length and its lengthening speed at each sample.

use super::trial::validate;
use super::{MusculotendonOutput, MusculotendonTrial, UnitState};
use crate::error::Result;
use crate::num::lit;
use crate::opensim::OpenSimFunction;
use crate::series::{Boundary, central_difference, check_max_isometric_force, check_parameter};
use num_traits::Float;

/// The parameters of OpenSim's `RigidTendonMuscle`, named as OpenSim names
/// them; [`RigidTendonParameters::new`] sets OpenSim's defaults for the rest
/// (its three `SimmSpline` curves among them).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: num_traits::Float + serde::Serialize",
        deserialize = "T: num_traits::Float + serde::Deserialize<'de>"
    ))
)]
pub struct RigidTendonParameters<T> {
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
    /// `active_force_length_curve`: F̂_a of l_f/l_opt.
    pub active_force_length_curve: OpenSimFunction<T>,
    /// `passive_force_length_curve`: F̂_p of l_f/l_opt (clamped to [0, 10] as OpenSim does).
    pub passive_force_length_curve: OpenSimFunction<T>,
    /// `force_velocity_curve`: F̂_v of v/(v_max l_opt), v the MTU's lengthening speed.
    pub force_velocity_curve: OpenSimFunction<T>,
}

/// OpenSim's default `active_force_length_curve` knots (RigidTendonMuscle.cpp).
const ACTIVE_X: [f64; 21] = [
    -5.307692, -4.307692, -1.923077, -0.884615, -0.269231, 0.230769, 0.461538, 0.52725, 0.62875, 0.71875,
    0.86125, 1.045, 1.2175, 1.43875, 1.5, 1.615385, 2.0, 2.961538, 3.692308, 5.461538, 9.901902,
];
const ACTIVE_Y: [f64; 21] = [
    0.012188, 0.021899, 0.036466, 0.052493, 0.075312, 0.114158, 0.157859, 0.226667, 0.636667, 0.856667, 0.95,
    0.993333, 0.77, 0.246667, 0.193821, 0.133252, 0.072683, 0.044417, 0.036341, 0.021899, 0.007332,
];
/// OpenSim's default `passive_force_length_curve` knots.
const PASSIVE_X: [f64; 13] = [-5.0, 0.998, 0.999, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.601, 1.602, 5.0];
const PASSIVE_Y: [f64; 13] = [0.0, 0.0, 0.0, 0.0, 0.035, 0.12, 0.26, 0.55, 1.17, 2.0, 2.0, 2.0, 2.0];
/// OpenSim's default `force_velocity_curve` values at −1.001, −1, −0.95, …, 1.
const VELOCITY_Y: [f64; 42] = [
    0.0, 0.0, 0.010417, 0.021739, 0.034091, 0.047619, 0.0625, 0.078947, 0.097222, 0.117647, 0.140625,
    0.166667, 0.196429, 0.230769, 0.270833, 0.318182, 0.375, 0.444444, 0.53125, 0.642857, 0.791667, 1.0,
    1.482014, 1.601571, 1.655791, 1.686739, 1.706751, 1.720753, 1.731099, 1.739055, 1.745365, 1.75049,
    1.754736, 1.758312, 1.761364, 1.763999, 1.766298, 1.768321, 1.770115, 1.771717, 1.773155, 1.774455,
];

fn spline<T: Float>(x: &[f64], y: &[f64]) -> OpenSimFunction<T> {
    let x = x.iter().map(|&v| lit(v)).collect();
    let y = y.iter().map(|&v| lit(v)).collect();
    // OpenSim's own knots: strictly increasing and finite in every float type.
    OpenSimFunction::simm_spline(x, y).unwrap_or_else(|_| unreachable!("OpenSim's default knots"))
}

impl<T: Float> RigidTendonParameters<T> {
    /// F_max (N), l_opt (m) and l_s (m), with OpenSim's defaults for the rest.
    pub fn new(max_isometric_force: T, optimal_fiber_length: T, tendon_slack_length: T) -> Self {
        let velocity_x: Vec<f64> =
            [-1.001].into_iter().chain((0..41).map(|i| -1.0 + 0.05 * f64::from(i))).collect();
        Self {
            max_isometric_force,
            optimal_fiber_length,
            tendon_slack_length,
            pennation_angle_at_optimal: T::zero(),
            max_contraction_velocity: lit(10.0),
            active_force_length_curve: spline(&ACTIVE_X, &ACTIVE_Y),
            passive_force_length_curve: spline(&PASSIVE_X, &PASSIVE_Y),
            force_velocity_curve: spline(&velocity_x, &VELOCITY_Y),
        }
    }
}

/// OpenSim 4.6's `RigidTendonMuscle`: a Hill fibre of F_max and l_opt on a
/// tendon that stays at its slack length, its three curves OpenSim
/// [`OpenSimFunction`]s. It has no state: the activation is the excitation
/// (no activation dynamics, as OpenSim), and at each sample
///
/// z = max(l_MTU − l_s, 0), l_f = √(z² + h²) (h = l_opt sin β_opt; l_f = z where
/// h ≤ √ε), cos β = z / l_f,
/// F_T = F_max (a F̂_a(l_f/l_opt) F̂_v(v/(v_max l_opt)) + clamp(F̂_p(l_f/l_opt), 0, 10)) cos β,
///
/// with v the MTU's lengthening speed (the trial's central differences, its
/// second-order one-sided differences at the ends; a first-order difference
/// for a trial of two samples, 0 for one), **not** the fibre's: OpenSim
/// gives the fibre the whole path speed, unprojected. The output's
/// `fiber_velocity` is that speed, as OpenSim's `getFiberVelocity`.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidTendonUnit<T> {
    parameters: RigidTendonParameters<T>,
    width: T,
}

crate::persist::serde_via_constructor!(
    RigidTendonUnit { parameters: RigidTendonParameters<T> },
    |s| Record { parameters: s.parameters.clone() },
    |r| RigidTendonUnit::new(r.parameters),
);

impl<T: Float> RigidTendonUnit<T> {
    /// The unit of `parameters`.
    ///
    /// # Errors
    /// F_max, l_opt, l_s or v_max not finite or ≤ 0; β_opt outside [0, π/2).
    pub fn new(parameters: RigidTendonParameters<T>) -> Result<Self> {
        let p = &parameters;
        check_max_isometric_force("max_isometric_force", p.max_isometric_force)?;
        crate::series::check_length_parameter("optimal_fiber_length", p.optimal_fiber_length)?;
        crate::series::check_length_parameter("tendon_slack_length", p.tendon_slack_length)?;
        crate::series::check_positive_parameter("max_contraction_velocity", p.max_contraction_velocity)?;
        check_parameter(
            "pennation_angle_at_optimal",
            p.pennation_angle_at_optimal,
            "in [0, π/2) rad",
            |b| b >= T::zero() && b < crate::num::half_pi(),
        )?;
        let width = p.optimal_fiber_length * p.pennation_angle_at_optimal.sin();
        Ok(Self { parameters, width })
    }

    /// Its parameters.
    pub fn parameters(&self) -> &RigidTendonParameters<T> {
        &self.parameters
    }

    /// F_max, in N.
    pub fn max_isometric_force(&self) -> T {
        self.parameters.max_isometric_force
    }

    /// The tendon slack length l_s, in m.
    pub fn tendon_slack_length(&self) -> T {
        self.parameters.tendon_slack_length
    }
}

impl<T: Float + super::ActivationState<T>> RigidTendonUnit<T> {
    /// The fibre force's parts at fibre length `fiber_length` (m), MTU
    /// lengthening speed `mtu_velocity` (m/s) and activation `activation`:
    /// OpenSim's three curves, the passive one clamped to [0, 10] as OpenSim does.
    pub(super) fn parts(
        &self,
        fiber_length: T,
        mtu_velocity: T,
        activation: T,
    ) -> crate::muscle::FiberForceParts<T> {
        let p = &self.parameters;
        let normalized_length = fiber_length / p.optimal_fiber_length;
        crate::muscle::FiberForceParts {
            activation,
            active_force_length_multiplier: p.active_force_length_curve.value(normalized_length),
            force_velocity_multiplier: p
                .force_velocity_curve
                .value(mtu_velocity / (p.optimal_fiber_length * p.max_contraction_velocity)),
            passive_force_multiplier: p
                .passive_force_length_curve
                .value(normalized_length)
                .max(T::zero())
                .min(lit(10.0)),
            damping: T::zero(),
        }
    }

    /// The state at MTU length `mtu_length` (m), lengthening speed
    /// `mtu_velocity` (m/s) and activation (= excitation) `activation`, as
    /// OpenSim's `calcMuscleLengthInfo`, `calcFiberVelocityInfo` and
    /// `calcMuscleDynamicsInfo` give it. Unchecked: the trial validates.
    pub fn state(&self, mtu_length: T, mtu_velocity: T, activation: T) -> UnitState<T> {
        let p = &self.parameters;
        let z = (mtu_length - p.tendon_slack_length).max(T::zero());
        let (fiber_length, cos) = if self.width > T::epsilon().sqrt() {
            let l = (z * z + self.width * self.width).sqrt();
            (l, z / l)
        } else {
            (z, T::one())
        };
        let parts = self.parts(fiber_length, mtu_velocity, activation);
        let normalized_fiber_force = parts.active() + parts.passive();
        UnitState {
            activation,
            fiber_length,
            fiber_velocity: mtu_velocity,
            pennation: cos.min(T::one()).acos(),
            length_along_tendon: fiber_length * cos,
            tendon_length: p.tendon_slack_length,
            tendon_force: p.max_isometric_force * normalized_fiber_force * cos,
            normalized_fiber_force,
            evaluations: 1,
            residual: T::zero(),
        }
    }

    /// A trial: the state at every sample (the `start` is not read: the unit
    /// has no state; the output has no checkpoint).
    ///
    /// # Errors
    /// As [`MusculotendonUnit::simulate`](super::MusculotendonUnit::simulate)
    /// for the trial's series and sample interval.
    pub fn simulate(&self, trial: &MusculotendonTrial<'_, T>) -> Result<MusculotendonOutput<T>> {
        validate(trial)?;
        let l = trial.mtu_length;
        let n = l.len();
        let inv_two_dt = lit::<T>(0.5) / trial.sample_interval;
        let mut out = MusculotendonOutput::with_capacity(n);
        for (i, (&length, &u)) in l.iter().zip(trial.excitation).enumerate() {
            let speed = if n == 1 { T::zero() } else { central_difference(l, i, inv_two_dt, Boundary::Open) };
            out.push(&self.state(length, speed, u), T::zero(), self.parameters.max_isometric_force);
        }
        out.check_finite()?;
        Ok(out)
    }
}
