//! Muscle geometry: how belly length, fascicle length and pennation are tied
//! together (thesis chapter 4, sections 4.2.3–4.2.4, Eq. 4-2 to 4-12, Figure 4-2).
//!
//! The thesis drives three geometric models with measured belly length l_b(t)
//! and activation â(t), and predicts fascicle length l_f(t) and pennation β(t):
//!
//! | model | constraint | struct |
//! |---|---|---|
//! | 1D, constant thickness | l_f sin β = l_f,i sin β_i (Eq. 4-3) | [`ConstantThickness`] (closed form) |
//! | 2D, constant area, stretchy aponeurosis | l_f sin β l_apo = const, l_apo/l_apo,i = 1 + C_apo F̂_f cos β (Eq. 4-4 to 4-7) | [`ConstantArea`] |
//! | 3D, constant fascicle volume, shape factor n | Eq. 4-8 to 4-12 | [`ConstantVolume`] |
//! | fixed pennation | β = β_i | [`FixedPennation`] (closed form) |
//!
//! All share the parallelogram relation between belly, aponeurosis and fascicle,
//! **l_b = l_apo + l_f cos β**. The thesis prints Eq. 4-2 as
//! l_f = (l_apo − l_b)/cos β; that sign makes the belly lengthen when the
//! fascicles shorten and gives negative gearing, contrary to its own results
//! (4.1, 4.3: gearing > 1, belly and fascicles shorten together). The crate uses
//! l_f = (l_b − l_apo)/cos β.
//!
//! The 2D and 3D models couple geometry to force: the aponeurosis stretches with
//! the fascicle force F̂_f (Eq. 4-5), which depends on fascicle length and
//! velocity. Each sample is one equation in l_f (Eq. 4-12 with cos β eliminated),
//! solved by a bracketed Brent iteration that cannot diverge (see
//! [`solve_trial`]); velocity is the backward difference from the previous
//! sample, so each step is implicit (backward Euler) and stable.
//!
//! [`solve_trial`] runs a whole trial; [`sweep`](fn@sweep) runs a grid of (C_apo, n) for
//! Figure 4-9; [`shape_change`] gives Table 4-1.

mod models;
mod shape;
mod solver;
mod sweep;
mod trial;

pub use crate::roots::SolverSettings;
pub use models::{
    ConstantArea, ConstantThickness, ConstantVolume, FixedPennation, constant_thickness_pennation,
};
pub use models::{MAX_SHAPE_FACTOR, MIN_SHAPE_FACTOR};
pub use shape::{ShapeChange, shape_change};
#[cfg(feature = "rayon")]
pub use sweep::sweep_parallel;
pub use sweep::{MeasuredTrial, Sweep, SweepPoint, TrialScore, sweep};
pub use trial::{
    ForceFree, Gearing, GeometryOutput, GeometryTrial, InitialLoad, KinematicTrial, Kinematics,
    gearing_at_max_belly_shortening, solve_kinematics, solve_trial, solve_trial_into,
};

use crate::error::Result;
use crate::num::half_pi;
use crate::series::check_input;
use num_traits::Float;

/// The state a geometric model starts from, and what it fixes: the aponeurosis
/// length l_apo,i = l_b,i − l_f,i cos β_i (Eq. 4-2, corrected) and the muscle
/// thickness t = l_f,i sin β_i. The thesis takes it at 270° of the crank cycle,
/// before the muscle is active (4.2.3). Lengths in m, angle in rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialState<T> {
    fascicle_length: T,
    pennation: T,
    belly_length: T,
    aponeurosis_length: T,
    sin_pennation: T,
    cos_pennation: T,
    normalized_fascicle_force: T,
}

impl<T: Float> InitialState<T> {
    /// From initial fascicle length l_f,i (m), pennation β_i (rad) and belly length l_b,i (m).
    ///
    /// # Errors
    /// [`Error::InvalidInput`](crate::Error::InvalidInput): a length outside [10⁻⁴, 10] m (the
    /// domain of the crate's length parameters); β_i outside (0, π/2) or
    /// subnormal; a belly no longer than the fascicle's projection (l_apo,i ≤ 0).
    pub fn new(fascicle_length: T, pennation: T, belly_length: T) -> Result<Self> {
        let [lo, hi] = crate::muscle::NORMALIZING_LENGTH_RANGE;
        let length = |l: T| l >= crate::num::lit(lo) && l <= crate::num::lit(hi);
        check_input("initial_fascicle_length", fascicle_length, "in [1e-4, 10] m (a length in mm?)", length)?;
        check_input("initial_pennation", pennation, "in (0, π/2) rad, and not subnormal", |b| {
            b >= T::min_positive_value() && b < half_pi()
        })?;
        check_input("initial_belly_length", belly_length, "in [1e-4, 10] m (a length in mm?)", length)?;
        let (sin_pennation, cos_pennation) = pennation.sin_cos();
        let aponeurosis_length = belly_length - fascicle_length * cos_pennation;
        check_input(
            "initial_belly_length",
            belly_length,
            "longer than l_f,i cos β_i (the aponeurosis length l_b,i − l_f,i cos β_i must be > 0)",
            |_| aponeurosis_length >= T::min_positive_value(),
        )?;
        Ok(Self {
            fascicle_length,
            pennation,
            belly_length,
            aponeurosis_length,
            sin_pennation,
            cos_pennation,
            normalized_fascicle_force: T::zero(),
        })
    }

    /// The same state carrying normalised fascicle force F̂_i (Eq. 4-5): the load
    /// under which l_apo,i was measured. The thesis takes the initial state
    /// "before the muscle was active", F̂_i = 0 (the default). Where passive
    /// force or residual activation load the aponeurosis at the initial state,
    /// the force-coupled models treat l_apo,i as stretched by
    /// K_i = 1 + C_apo F̂_i cos β_i, so that the initial state satisfies them
    /// (see `docs/equations.md`); [`solve_trial`] sets F̂_i from the force model
    /// at zero velocity.
    ///
    /// # Errors
    /// F̂_i negative or not finite.
    pub fn with_fascicle_force(self, normalized_fascicle_force: T) -> Result<Self> {
        check_input("initial_fascicle_force", normalized_fascicle_force, "finite and ≥ 0", |f| {
            f >= T::zero()
        })?;
        Ok(Self { normalized_fascicle_force, ..self })
    }

    /// F̂_i, the normalised fascicle force at the initial state (0 unless set).
    pub fn normalized_fascicle_force(&self) -> T {
        self.normalized_fascicle_force
    }

    /// l_f,i, in m.
    pub fn fascicle_length(&self) -> T {
        self.fascicle_length
    }

    /// β_i, in rad.
    pub fn pennation(&self) -> T {
        self.pennation
    }

    /// l_b,i, in m.
    pub fn belly_length(&self) -> T {
        self.belly_length
    }

    /// l_apo,i = l_b,i − l_f,i cos β_i, in m.
    pub fn aponeurosis_length(&self) -> T {
        self.aponeurosis_length
    }

    /// Muscle thickness t = l_f,i sin β_i, in m (constant in the 1D model, Eq. 4-3).
    pub fn thickness(&self) -> T {
        self.fascicle_length * self.sin_pennation
    }

    /// sin β_i.
    pub fn sin_pennation(&self) -> T {
        self.sin_pennation
    }

    /// cos β_i.
    pub fn cos_pennation(&self) -> T {
        self.cos_pennation
    }
}

/// One sample's geometry problem, as the trial solver hands it to a [`Geometry`].
pub struct StepProblem<'a, T> {
    /// Index of the sample (for error reports).
    pub sample: usize,
    /// The initial state of the trial.
    pub initial: &'a InitialState<T>,
    /// Current belly length l_b, in m.
    pub belly_length: T,
    /// Normalised fascicle force F̂_f (Eq. 4-5) as a function of the current
    /// fascicle length (m), with velocity and activation of this sample built in.
    pub fascicle_force: &'a dyn Fn(T) -> T,
    /// Where to start looking: the previous sample's fascicle length (or an
    /// extrapolation of the previous two), in m.
    pub warm_start: T,
    /// The first step of the bracket search from `warm_start`, in m (grown, at
    /// least doubling, until the root is bracketed; see [`SolverSettings`]); 0
    /// lets the solver choose (10⁻³ of `warm_start`).
    pub search_step: T,
    /// Tolerances and iteration limits.
    pub settings: &'a SolverSettings<T>,
}

/// One sample's solution.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepSolution<T> {
    /// Fascicle length l_f, in m.
    pub fascicle_length: T,
    /// Pennation β, in rad, in (0, π/2).
    pub pennation: T,
    /// Evaluations of the constraint used (0 for a closed form).
    pub iterations: usize,
    /// |residual| of the model's constraint at the solution (0 for a closed form).
    /// The solvers of Eq. 4-12 may return a final interpolation step unevaluated
    /// (where their last three evaluations show it accurate to the tolerance);
    /// this is then |residual| at the last point evaluated, one step back, which
    /// bounds it at the solution. For Eq. 4-12, A = sin β_i K_i with A = (l_f/l_f,i)^(1−n) sin β (1 + C F̂ cos β),
    /// the solvers use (A² − (sin β_i K_i)²)/(2 sin β_i K_i), which has the
    /// same root and equals A − sin β_i K_i to first order.
    pub residual: T,
    /// F̂_f at the solution, where the model evaluated it (the trial runner
    /// evaluates it otherwise).
    pub normalized_fascicle_force: Option<T>,
}

/// A geometric muscle model: finds the fascicle length and pennation that
/// satisfy its constraint at a given belly length (and, for force-coupled
/// models, fascicle force). Object-safe; implement it to add a model.
///
/// # Implementing it
/// A model solves one sample: from the [`StepProblem`] (belly length, initial state, the
/// fascicle force as a function of fascicle length, a warm start and the settings) to a
/// [`StepSolution`]. At the initial belly length it must return the initial state. A model
/// that keeps the aponeurosis at its initial length and the pennation at β_i (the crate's
/// [`FixedPennation`]):
/// ```
/// use musculotendon::geometry::{Geometry, StepProblem, StepSolution};
/// struct Rigid;
/// impl Geometry<f64> for Rigid {
///     fn solve(&self, p: &StepProblem<'_, f64>) -> musculotendon::Result<StepSolution<f64>> {
///         let projection = p.belly_length - p.initial.aponeurosis_length();
///         Ok(StepSolution {
///             fascicle_length: projection / p.initial.cos_pennation(),
///             pennation: p.initial.pennation(),
///             iterations: 0,
///             residual: 0.0,
///             normalized_fascicle_force: None,
///         })
///     }
/// }
/// musculotendon::testing::check_geometry(&Rigid, &Default::default())?;
/// # Ok::<(), musculotendon::testing::Nonconformance>(())
/// ```
/// (A real model also returns [`Error::InfeasibleGeometry`](crate::Error::InfeasibleGeometry)
/// where the belly is shorter than the aponeurosis.)
pub trait Geometry<T: Float> {
    /// Solves one sample.
    ///
    /// # Errors
    /// [`Error::InfeasibleGeometry`](crate::Error::InfeasibleGeometry) where no
    /// state exists; [`Error::SolverNoConvergence`](crate::Error::SolverNoConvergence)
    /// where an iterative model does not meet its tolerance. Both name `problem.sample`.
    fn solve(&self, problem: &StepProblem<'_, T>) -> Result<StepSolution<T>>;
}

crate::forward::forward_to_pointee!(Geometry {
    fn solve(&self, problem: &StepProblem<'_, T>) -> Result<StepSolution<T>>;
});

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;
    use approx::assert_relative_eq;

    #[test]
    fn initial_state_fixes_aponeurosis_and_thickness() {
        // l_f = 50 mm at 20°, belly 240 mm: l_apo = 240 − 50 cos 20° = 193.015 mm; t = 17.101 mm.
        let s = InitialState::new(0.05f64, 20f64.to_radians(), 0.24).unwrap();
        assert_relative_eq!(s.aponeurosis_length(), 0.24 - 0.05 * 20f64.to_radians().cos(), epsilon = 1e-15);
        assert_relative_eq!(s.thickness(), 0.05 * 20f64.to_radians().sin(), epsilon = 1e-15);
    }

    #[test]
    fn initial_state_rejections() {
        for beta in [0.0, -0.1, std::f64::consts::FRAC_PI_2, 2.0, f64::NAN] {
            assert!(matches!(
                InitialState::new(0.05, beta, 0.24),
                Err(Error::InvalidInput { name: "initial_pennation", .. })
            ));
        }
        assert!(matches!(
            InitialState::new(0.0f64, 0.3, 0.24),
            Err(Error::InvalidInput { name: "initial_fascicle_length", .. })
        ));
        // Belly shorter than the fascicle's projection: no room for an aponeurosis.
        assert!(matches!(
            InitialState::new(0.05f64, 0.3, 0.04),
            Err(Error::InvalidInput { name: "initial_belly_length", .. })
        ));
    }
}

crate::persist::serde_via_constructor!(
    InitialState { fascicle_length: T, pennation: T, belly_length: T, normalized_fascicle_force: T },
    |s| Record {
        fascicle_length: s.fascicle_length,
        pennation: s.pennation,
        belly_length: s.belly_length,
        normalized_fascicle_force: s.normalized_fascicle_force,
    },
    |r| InitialState::new(r.fascicle_length, r.pennation, r.belly_length)
        .and_then(|s| s.with_fascicle_force(r.normalized_fascicle_force)),
);
