//! A whole trial of a unit: the implicit fixed-step integrator.

use super::balance::VelocityRule;
use super::fiber::{ActivationState, UnitActivation, UnitFiber};
use super::{EquilibriumVelocity, MusculotendonUnit, PennationModel, UnitState};
use crate::activation::{Activation, Excitation};
use crate::error::{Error, Result};
use crate::num::{lit, report};
use crate::roots::{Search, SolverSettings, WarmStart, find_root, same};
use crate::series::{
    Boundary, central_difference, check_body_lengths, check_each_of, check_input, check_min_len,
    check_same_len, check_sample_interval,
};
use crate::tendon::Tendon;
use num_traits::Float;

/// The order of the backward difference formula (BDF) of the implicit step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum StepOrder {
    /// Backward Euler: x′_n ≈ (x_n − x_{n−1})/Δt. First order; L-stable.
    First,
    /// BDF2: x′_n ≈ (3x_n − 4x_{n−1} + x_{n−2})/(2Δt), started by one backward
    /// Euler step. Second order; L-stable (the default).
    #[default]
    Second,
}

/// Settings of the implicit fixed-step integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: num_traits::Float + serde::Serialize",
        deserialize = "T: num_traits::Float + serde::Deserialize<'de>"
    ))
)]
pub struct FixedStep<T> {
    /// The order of the backward difference formula.
    pub order: StepOrder,
    /// Tolerances of each step's solves (the line force's tolerance is
    /// relative to F_max).
    pub solver: SolverSettings<T>,
}

impl<T: Float> Default for FixedStep<T> {
    /// BDF2; each step's solves to 10⁻¹⁰ in activation and in F_T/F_max (or
    /// 64 ε where that is coarser, as in f32; OpenSim's equilibrium bisects to
    /// the same 10⁻¹⁰), |residual| within √ε: far below the step's own
    /// truncation error (about 10⁻⁴ F_max at 1 kHz, 2·10⁻⁶ at 8 kHz), and
    /// about half the cost of solving to 64 ε.
    fn default() -> Self {
        let tolerance = lit::<T>(1e-10).max(T::epsilon() * lit(64.0));
        let defaults = SolverSettings::<T>::default();
        let solver = SolverSettings::new(
            tolerance,
            defaults.residual_tolerance(),
            defaults.max_iterations(),
            defaults.max_bracket_steps(),
        )
        .unwrap_or(defaults);
        Self { order: StepOrder::Second, solver }
    }
}

/// Where a trial starts. `E` is the unit's activation: `T`, or `[T; 2]` (slow,
/// fast) for a two-element unit.
#[derive(Debug, Clone, Copy)]
pub enum Start<T, E = T> {
    /// At equilibrium at the first sample, with this activation (in [0, 1]),
    /// the fibre taking up the MTU velocity with the tendon force constant
    /// (OpenSim's `computeInitialFiberEquilibrium`). The MTU velocity there is
    /// the second-order one-sided difference of the first three samples (the
    /// first-order one of two; 0 for a trial of one sample).
    Equilibrium {
        /// Activation at the first sample.
        activation: E,
    },
    /// At equilibrium at the first sample, with this activation, and the
    /// fibre at rest (velocity 0, whatever the MTU's): OpenSim's
    /// `Millard2012EquilibriumMuscle` starts so (its
    /// `computeInitialFiberEquilibrium` equilibrates at zero path speed). A
    /// rigid tendon's fibre moves with the MTU: for a rigid unit this is
    /// [`Start::Equilibrium`].
    AtRest {
        /// Activation at the first sample.
        activation: E,
    },
    /// At equilibrium at the first sample, with this activation, as the tool
    /// the unit mirrors initialises it ([`DefaultStart`](super::DefaultStart),
    /// set by the presets): OpenSim's Millard muscle [`AtRest`](Start::AtRest),
    /// its Thelen muscle with the MTU velocity split by stiffness
    /// ([`EquilibriumVelocity::StiffnessSplit`]),
    /// its De Groote muscle and the thesis's units at
    /// [`Equilibrium`](Start::Equilibrium); a rigid tendon's fibre moves with
    /// the MTU. What [`MusculotendonTrial::new`] starts from.
    Default {
        /// Activation at the first sample.
        activation: E,
    },
    /// Continuing a previous trial ([`MusculotendonOutput::checkpoint`]): the
    /// first sample is the step after the checkpoint's, at the same sample
    /// interval, and the result is the one an unsplit trial gives.
    Continue(Checkpoint<T, E>),
}

impl<T: Float, E: ActivationState<T>> PartialEq for Start<T, E> {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Start::Equilibrium { activation: a }, Start::Equilibrium { activation: b }) => a == b,
            (Start::AtRest { activation: a }, Start::AtRest { activation: b }) => a == b,
            (Start::Default { activation: a }, Start::Default { activation: b }) => a == b,
            (Start::Continue(a), Start::Continue(b)) => a == b,
            _ => false,
        }
    }
}

/// A trial: sampled MTU length and excitation. `E` is the unit's excitation:
/// `T`, or `[T; 2]` (slow, fast) for a two-element unit.
#[derive(Debug, Clone, Copy)]
pub struct MusculotendonTrial<'a, T, E = T> {
    /// MTU length l_MTU, in m (> 0).
    pub mtu_length: &'a [T],
    /// Excitation u, in [0, 1] (per element).
    pub excitation: &'a [E],
    /// Sample interval Δt, in s.
    pub sample_interval: T,
    /// The initial state.
    pub start: Start<T, E>,
}

impl<'a, T, E> MusculotendonTrial<'a, T, E> {
    /// A trial from the unit's default start ([`Start::Default`]) at
    /// activation `initial_activation`: as the tool the unit mirrors starts it.
    pub fn new(mtu_length: &'a [T], excitation: &'a [E], sample_interval: T, initial_activation: E) -> Self {
        Self {
            mtu_length,
            excitation,
            sample_interval,
            start: Start::Default { activation: initial_activation },
        }
    }
}

/// What a trial's last two samples leave to the next step: resume from it with
/// [`Start::Continue`].
#[derive(Debug, Clone, Copy)]
pub struct Checkpoint<T, E = T> {
    activation: [E; 2],
    fiber_length: [T; 2],
    tendon_length: [T; 2],
    /// How many of the two are known (1 right after the first sample).
    known: usize,
    /// Warm starts and the last two slopes of the two solves (line force, activation), newest first.
    warm: WarmStart<T>,
    /// Per element (one or two).
    warm_activation: [WarmStart<T>; 2],
    slope: [T; 2],
    slope_activation: [[T; 2]; 2],
    sample_interval: T,
}

impl<T: Float, E: ActivationState<T>> PartialEq for Checkpoint<T, E> {
    /// Field by field, a NaN (a history not yet known) equal to NaN: two
    /// checkpoints are equal where they continue a trial alike.
    fn eq(&self, other: &Self) -> bool {
        let all = |a: &[T], b: &[T]| a.iter().zip(b).all(|(x, y)| same(*x, *y));
        let activations = |c: &Self| -> Vec<T> {
            c.activation.iter().flat_map(|a| (0..E::COUNT).map(move |i| a.get(i))).collect()
        };
        self.known == other.known
            && all(&activations(self), &activations(other))
            && all(&self.fiber_length, &other.fiber_length)
            && all(&self.tendon_length, &other.tendon_length)
            && self.warm == other.warm
            && self.warm_activation == other.warm_activation
            && all(&self.slope, &other.slope)
            && all(&self.slope_activation.concat(), &other.slope_activation.concat())
            && same(self.sample_interval, other.sample_interval)
    }
}

/// A simulated trial, one entry per sample (structure of arrays). SI units;
/// shortening negative; powers positive where the element does work.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MusculotendonOutput<T, E = T> {
    /// Activation a (per element).
    pub activation: Vec<E>,
    /// Fibre length l_f, in m.
    pub fiber_length: Vec<T>,
    /// Fibre velocity v_f, in m/s (the step's backward difference; at an
    /// equilibrium start, the velocity it was solved at).
    pub fiber_velocity: Vec<T>,
    /// Pennation β, in rad.
    pub pennation: Vec<T>,
    /// The muscle's length along the tendon l_MTU − l_T, in m (OpenSim's
    /// `getFiberLengthAlongTendon` for its muscles; the belly for the thesis's
    /// geometries; not OpenSim's `Muscle.getLength()`, the whole path).
    pub length_along_tendon: Vec<T>,
    /// Tendon length l_T, in m.
    pub tendon_length: Vec<T>,
    /// Tendon velocity v_T (the same backward difference), in m/s.
    pub tendon_velocity: Vec<T>,
    /// Tendon force F_T, in N.
    pub tendon_force: Vec<T>,
    /// Fibre force F_max F̂_f along the fibre, in N.
    pub fiber_force: Vec<T>,
    /// Fibre power −F_f v_f, in W (positive while the fibre shortens under load).
    pub fiber_power: Vec<T>,
    /// Tendon power −F_T v_T, in W (positive while the tendon recoils).
    pub tendon_power: Vec<T>,
    /// Evaluations of the force balance per sample.
    pub evaluations: Vec<usize>,
    /// |F_T/F_max − F̂_f cos β| per sample, at the last point evaluated.
    pub residual: Vec<T>,
    /// (Not stored by serde: a stored output does not continue a trial.)
    #[cfg_attr(feature = "serde", serde(skip))]
    checkpoint: Option<Checkpoint<T, E>>,
}

impl<T: Float, E: ActivationState<T>> PartialEq for MusculotendonOutput<T, E> {
    /// Every series, and the checkpoint.
    fn eq(&self, other: &Self) -> bool {
        self.activation == other.activation
            && self.fiber_length == other.fiber_length
            && self.fiber_velocity == other.fiber_velocity
            && self.pennation == other.pennation
            && self.length_along_tendon == other.length_along_tendon
            && self.tendon_length == other.tendon_length
            && self.tendon_velocity == other.tendon_velocity
            && self.tendon_force == other.tendon_force
            && self.fiber_force == other.fiber_force
            && self.fiber_power == other.fiber_power
            && self.tendon_power == other.tendon_power
            && self.evaluations == other.evaluations
            && self.residual == other.residual
            && self.checkpoint == other.checkpoint
    }
}

impl<T, E> Default for MusculotendonOutput<T, E> {
    fn default() -> Self {
        Self {
            activation: Vec::new(),
            fiber_length: Vec::new(),
            fiber_velocity: Vec::new(),
            pennation: Vec::new(),
            length_along_tendon: Vec::new(),
            tendon_length: Vec::new(),
            tendon_velocity: Vec::new(),
            tendon_force: Vec::new(),
            fiber_force: Vec::new(),
            fiber_power: Vec::new(),
            tendon_power: Vec::new(),
            evaluations: Vec::new(),
            residual: Vec::new(),
            checkpoint: None,
        }
    }
}

impl<T: Float, E: Copy> MusculotendonOutput<T, E> {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.fiber_length.len()
    }

    /// Whether the output holds no samples.
    pub fn is_empty(&self) -> bool {
        self.fiber_length.is_empty()
    }

    /// The state after the last sample, to continue the trial from
    /// ([`Start::Continue`]).
    pub fn checkpoint(&self) -> Option<Checkpoint<T, E>> {
        self.checkpoint
    }

    /// `Err` naming the first series that is not as long as `fiber_length`
    /// (an output edited or stored and read back).
    pub(super) fn check_lengths(&self) -> Result<()> {
        let n = self.fiber_length.len();
        let lengths: [(&'static str, usize); 13] = [
            ("activation", self.activation.len()),
            ("fiber_velocity", self.fiber_velocity.len()),
            ("pennation", self.pennation.len()),
            ("length_along_tendon", self.length_along_tendon.len()),
            ("tendon_length", self.tendon_length.len()),
            ("tendon_velocity", self.tendon_velocity.len()),
            ("tendon_force", self.tendon_force.len()),
            ("fiber_force", self.fiber_force.len()),
            ("fiber_power", self.fiber_power.len()),
            ("tendon_power", self.tendon_power.len()),
            ("evaluations", self.evaluations.len()),
            ("residual", self.residual.len()),
            ("fiber_length", n),
        ];
        match lengths.iter().find(|(_, len)| *len != n) {
            None => Ok(()),
            Some(&(series, found)) => {
                Err(Error::LengthMismatch { series, reference: "fiber_length", expected: n, found })
            }
        }
    }

    /// The guard after a trial's loop (which does not check): every output
    /// finite, else the first sample where one is not (a velocity or power
    /// that overflowed: lengths changing too fast for the sample interval).
    pub(super) fn check_finite(&self) -> Result<()> {
        let series: [(&'static str, &[T]); 11] = [
            ("fiber_length", &self.fiber_length),
            ("fiber_velocity", &self.fiber_velocity),
            ("pennation", &self.pennation),
            ("length_along_tendon", &self.length_along_tendon),
            ("tendon_length", &self.tendon_length),
            ("tendon_velocity", &self.tendon_velocity),
            ("tendon_force", &self.tendon_force),
            ("fiber_force", &self.fiber_force),
            ("fiber_power", &self.fiber_power),
            ("tendon_power", &self.tendon_power),
            ("residual", &self.residual),
        ];
        let first = series
            .iter()
            .filter_map(|(name, values)| {
                values.iter().position(|v| !v.is_finite()).map(|i| (i, *name, values[i]))
            })
            .min_by_key(|(i, _, _)| *i);
        match first {
            None => Ok(()),
            Some((sample, _, value)) => Err(Error::InfeasibleMusculotendon {
                sample,
                reason: "an output (a velocity, power or force) is not finite: the lengths change too fast for the sample interval, or the state is far outside the curves; value",
                value: report(value),
            }),
        }
    }

    pub(super) fn with_capacity(n: usize) -> Self {
        let v = || Vec::with_capacity(n);
        Self {
            activation: Vec::with_capacity(n),
            fiber_length: v(),
            fiber_velocity: v(),
            pennation: v(),
            length_along_tendon: v(),
            tendon_length: v(),
            tendon_velocity: v(),
            tendon_force: v(),
            fiber_force: v(),
            fiber_power: v(),
            tendon_power: v(),
            evaluations: Vec::with_capacity(n),
            residual: v(),
            checkpoint: None,
        }
    }

    pub(super) fn push(&mut self, s: &UnitState<T, E>, tendon_velocity: T, f_max: T) {
        self.activation.push(s.activation);
        self.push_balanced(s, tendon_velocity, f_max);
    }

    /// Every series but the activation.
    fn push_balanced(&mut self, s: &UnitState<T, E>, tendon_velocity: T, f_max: T) {
        let fiber_force = f_max * s.normalized_fiber_force;
        self.fiber_length.push(s.fiber_length);
        self.fiber_velocity.push(s.fiber_velocity);
        self.pennation.push(s.pennation);
        self.length_along_tendon.push(s.length_along_tendon);
        self.tendon_length.push(s.tendon_length);
        self.tendon_velocity.push(tendon_velocity);
        self.tendon_force.push(s.tendon_force);
        self.fiber_force.push(fiber_force);
        self.fiber_power.push(-fiber_force * s.fiber_velocity);
        self.tendon_power.push(-s.tendon_force * tendon_velocity);
        self.evaluations.push(s.evaluations);
        self.residual.push(s.residual);
    }
}

/// An excitation series clamped to [0, 1] by [`clamp_excitation`], and what
/// the clamp changed.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ClampedExcitation<T> {
    /// The excitation, every sample in [0, 1].
    pub excitation: Vec<T>,
    /// Samples that were below 0.
    pub below: usize,
    /// Samples that were above 1.
    pub above: usize,
    /// The first sample that was clamped, if any.
    pub first: Option<usize>,
    /// The value furthest outside [0, 1] (0 where none was).
    pub furthest: T,
}

/// Clamps an excitation series to [0, 1], as OpenSim's and MuJoCo's controls
/// are clamped (an EMG normalised to a maximum voluntary contraction exceeds
/// 1): the explicit choice a trial's validation otherwise refuses
/// (`OutOfRange` naming the sample). The count and the furthest value are
/// reported for the caller to look at.
///
/// # Errors
/// A sample not finite ([`Error::NonFinite`] naming it).
///
/// # Example
/// ```
/// use musculotendon::musculotendon::clamp_excitation;
/// let clamped = clamp_excitation(&[0.2, 1.3, -0.1, 0.9])?;
/// assert_eq!(clamped.excitation, [0.2, 1.0, 0.0, 0.9]);
/// assert_eq!((clamped.above, clamped.below, clamped.first), (1, 1, Some(1)));
/// assert_eq!(clamped.furthest, 1.3);
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn clamp_excitation<T: Float>(excitation: &[T]) -> Result<ClampedExcitation<T>> {
    crate::series::check_finite("excitation", excitation)?;
    let mut out = ClampedExcitation {
        excitation: Vec::with_capacity(excitation.len()),
        below: 0,
        above: 0,
        first: None,
        furthest: T::zero(),
    };
    let mut furthest_by = T::zero();
    for (i, &u) in excitation.iter().enumerate() {
        let by = if u < T::zero() {
            out.below += 1;
            -u
        } else if u > T::one() {
            out.above += 1;
            u - T::one()
        } else {
            out.excitation.push(u);
            continue;
        };
        out.first.get_or_insert(i);
        if by > furthest_by {
            furthest_by = by;
            out.furthest = u;
        }
        out.excitation.push(u.max(T::zero()).min(T::one()));
    }
    Ok(out)
}

/// Validates a trial's series (named by series, element and sample) and sample interval.
pub(super) fn validate<T: Float, E: ActivationState<T>>(trial: &MusculotendonTrial<'_, T, E>) -> Result<()> {
    check_sample_interval(trial.sample_interval)?;
    // A unit's step: 0.1 µs to 10 s (below, velocities of a real MTU's length
    // changes overflow; activation dynamics run at 10 to 100 ms).
    crate::series::check_input("sample_interval", trial.sample_interval, "in [1e-7, 10] s", |dt| {
        dt >= lit(1e-7) && dt <= lit(10.0)
    })?;
    check_min_len("mtu_length", trial.mtu_length, 1)?;
    check_same_len("excitation", trial.excitation, "mtu_length", trial.mtu_length)?;
    check_body_lengths("mtu_length", trial.mtu_length)?;
    for (element, &series) in E::NAMES.iter().enumerate() {
        check_each_of(
            series,
            trial.excitation,
            |u| u.get(element),
            "[0, 1]",
            |v| v >= T::zero() && v <= T::one(),
        )?;
    }
    Ok(())
}

impl<T: Float, A, M, Tn, P> MusculotendonUnit<T, A, M, Tn, P> {
    /// The velocity an equilibrium start is solved at: the MTU's taken up by
    /// the fibre ([`Start::Equilibrium`]), or the fibre at rest
    /// ([`Start::AtRest`]) where the tendon is compliant (a rigid tendon's
    /// fibre moves with the MTU).
    pub(super) fn start_velocity<E>(&self, start: &Start<T, E>, mtu_velocity: T) -> EquilibriumVelocity<T> {
        let rigid = self.compliance == super::TendonCompliance::Rigid;
        let rule = match start {
            Start::AtRest { .. } => super::DefaultStart::AtRest,
            Start::Default { .. } => self.default_start,
            _ => super::DefaultStart::Equilibrium,
        };
        match rule {
            super::DefaultStart::AtRest if !rigid => EquilibriumVelocity::Fiber(T::zero()),
            super::DefaultStart::StiffnessSplit if !rigid => {
                EquilibriumVelocity::StiffnessSplit(mtu_velocity)
            }
            _ => EquilibriumVelocity::Musculotendon(mtu_velocity),
        }
    }
}

/// The slope for the next step's Newton probe, extrapolated linearly from the
/// last two steps' (the slope drifts smoothly with the state: the
/// extrapolation is about a hundred times closer than the last slope, enough
/// for the Newton probe to end most steps), or the last one where only it is
/// known or the extrapolation is not positive; 0 (none) where no slope is a
/// finite positive number. (A change of the formula's order between steps
/// changes the slope by at most the ratio of the α₀, which the bracket search
/// absorbs.)
fn usable<T: Float>([newest, older]: [T; 2]) -> T {
    let positive = |s: T| s.is_finite() && s > T::zero();
    let extrapolated = newest + newest - older;
    if positive(newest) && positive(older) && positive(extrapolated) {
        extrapolated
    } else if positive(newest) {
        newest
    } else {
        T::zero()
    }
}

/// (α₀, α₁, α₂) of the backward difference x′_n ≈ (α₀ x_n + α₁ x_{n−1} + α₂ x_{n−2})/Δt.
fn coefficients<T: Float>(order: StepOrder, known: usize) -> [T; 3] {
    if order == StepOrder::Second && known >= 2 {
        [lit(1.5), lit(-2.0), lit(0.5)]
    } else {
        [T::one(), -T::one(), T::zero()]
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
    /// Simulates a trial with the implicit fixed-step integrator at the data's
    /// own sample interval: at each sample, the backward difference formula of
    /// `settings.order` in activation (one bracketed solve of
    /// α₀a_n/Δt + … = ȧ(a_n, u_n)) and in fibre length (v_f from the formula,
    /// the force balance solved in the tendon force). Being implicit it is
    /// unconditionally stable, at zero activation and with stiff tendons alike;
    /// its global error is O(Δt) or O(Δt²).
    ///
    /// The trial is validated once; the loop neither checks nor allocates
    /// (the output is allocated before it).
    ///
    /// # Errors
    /// Series empty, of unequal length, not finite,
    /// MTU lengths outside (0, 10] m or excitations outside [0, 1] (named by series and
    /// sample); Δt outside [10⁻⁷, 10] s; a start activation outside [0, 1]; a
    /// checkpoint of another sample interval; per sample,
    /// [`Error::InfeasibleMusculotendon`] (also where an output is not finite,
    /// checked once after the loop) or [`Error::MusculotendonNoConvergence`].
    pub fn simulate(
        &self,
        trial: &MusculotendonTrial<'_, T, A::State>,
        settings: &FixedStep<T>,
    ) -> Result<MusculotendonOutput<T, A::State>> {
        validate(trial)?;
        let n = trial.mtu_length.len();
        let dt = trial.sample_interval;
        let f_max = self.max_isometric_force();
        let inv_dt = T::one() / dt;
        let elements = A::State::COUNT;
        let mut out = MusculotendonOutput::with_capacity(n);
        let (mut history, first) = match trial.start {
            Start::Equilibrium { activation }
            | Start::AtRest { activation }
            | Start::Default { activation } => {
                let activation = if self.activation_mode == super::ActivationMode::FollowsExcitation {
                    let u = trial.excitation[0];
                    let mut a = activation;
                    for i in 0..elements {
                        a.set(i, self.activation.activation_without_dynamics(i, u.get(i)));
                    }
                    a
                } else {
                    activation
                };
                for i in 0..elements {
                    check_input("start activation", activation.get(i), "in [0, 1]", |a| {
                        a >= T::zero() && a <= T::one()
                    })?;
                }
                let l = trial.mtu_length;
                let mtu_velocity = if n == 1 {
                    T::zero()
                } else {
                    central_difference(l, 0, inv_dt * lit(0.5), Boundary::Open)
                };
                let velocity = self.start_velocity(&trial.start, mtu_velocity);
                let state = self.equilibrium(l[0], activation, velocity, &settings.solver)?;
                out.push(&state, T::zero(), f_max);
                let line_force = state.tendon_force / f_max;
                let warm = |i: usize| {
                    WarmStart::new(if i < elements { activation.get(i) } else { T::zero() }, lit(1e-10))
                };
                let checkpoint = Checkpoint {
                    activation: [activation, A::State::splat(T::nan())],
                    fiber_length: [state.fiber_length, T::nan()],
                    tendon_length: [state.tendon_length, T::nan()],
                    known: 1,
                    warm: WarmStart::new(line_force, lit(1e-10)),
                    warm_activation: [warm(0), warm(1)],
                    slope: [T::zero(); 2],
                    slope_activation: [[T::zero(); 2]; 2],
                    sample_interval: dt,
                };
                (checkpoint, 1)
            }
            Start::Continue(checkpoint) => {
                if checkpoint.sample_interval != dt {
                    return Err(Error::InvalidInput {
                        name: "sample_interval",
                        value: report(dt),
                        expected: "the checkpoint's sample interval",
                    });
                }
                (checkpoint, 0)
            }
        };
        let constants = self.constants();
        // The activation depends on the excitation only: all of it first, as a
        // chain of its own that the processor overlaps with the balances'.
        // (Where a step fails, the balances run up to it, so that the first
        // failing sample is the one reported.)
        let mut failed = None;
        {
            let mut known = history.known;
            for k in first..n {
                let [c0, c1, c2] = coefficients::<T>(settings.order, known);
                let [a1, a2] = history.activation;
                let second = c2 != T::zero();
                let u = trial.excitation[k];
                let mut activation = a1;
                if self.activation_mode == super::ActivationMode::FollowsExcitation {
                    for i in 0..elements {
                        activation.set(i, self.activation.activation_without_dynamics(i, u.get(i)));
                    }
                    out.activation.push(activation);
                    history.activation = [activation, a1];
                    known = (known + 1).min(2);
                    continue;
                }
                for i in 0..elements {
                    let rest = c1 * a1.get(i) + if second { c2 * a2.get(i) } else { T::zero() };
                    match self.activation_step(
                        k,
                        i,
                        (c0, rest),
                        history.warm_activation[i].predict(),
                        usable(history.slope_activation[i]),
                        u.get(i),
                        dt,
                        &settings.solver,
                    ) {
                        Ok((a, slope)) => {
                            activation.set(i, a);
                            history.warm_activation[i].update(a);
                            // (A solve that ended at its first point has no slope: keep the last.)
                            if slope.is_finite() {
                                history.slope_activation[i] = [slope, history.slope_activation[i][0]];
                            }
                        }
                        Err(e) => {
                            failed = Some((k, e));
                            break;
                        }
                    }
                }
                if failed.is_some() {
                    break;
                }
                out.activation.push(activation);
                history.activation = [activation, a1];
                known = (known + 1).min(2);
            }
        }
        let end = failed.as_ref().map_or(n, |(k, _)| *k);
        for k in first..end {
            let [c0, c1, c2] = coefficients::<T>(settings.order, history.known);
            let [l1, l2] = history.fiber_length;
            let [t1, t2] = history.tendon_length;
            // BDF1 reads one sample back: the unknown second is never touched.
            let second = c2 != T::zero();
            let (l2, t2) = if second { (l2, t2) } else { (T::zero(), T::zero()) };
            let activation = out.activation[k];
            let slope = c0 * inv_dt;
            let offset = (c1 * l1 + c2 * l2) * inv_dt;
            let (start, step) = history.warm.predict();
            let balanced = self
                .balance(
                    trial.mtu_length[k],
                    activation,
                    VelocityRule::Difference { slope, offset },
                    -offset / slope,
                    constants,
                )
                .solve(k, start, step, usable(history.slope), &settings.solver)?;
            let state = self.state(activation, &balanced);
            // OpenSim's clamp of the fibre at its least length, where the unit has one.
            let (state, line_force) =
                self.clamped(trial.mtu_length[k], &state).unwrap_or((state, balanced.line_force));
            let tendon_velocity = (c0 * state.tendon_length + c1 * t1 + c2 * t2) * inv_dt;
            out.push_balanced(&state, tendon_velocity, f_max);
            history.warm.update(line_force);
            if balanced.slope.is_finite() {
                history.slope = [balanced.slope, history.slope[0]];
            }
            history.fiber_length = [state.fiber_length, l1];
            history.tendon_length = [state.tendon_length, t1];
            history.known = (history.known + 1).min(2);
        }
        if let Some((_, e)) = failed {
            return Err(e);
        }
        out.checkpoint = Some(history);
        out.check_finite()?;
        Ok(out)
    }

    /// One implicit activation step: a solving α₀ a + rest = Δt ȧ(a, u) (in
    /// units of activation, so that its rounding stays below the tolerance in
    /// f32), whose left side minus right side increases with a at a slope of at
    /// least α₀ ≥ 1 (da/dt falls as a rises): a point where it is within the
    /// tolerance is within the tolerance of the root. From the warm start, with
    /// the Newton step of the last step's slope where known; returns a and the slope.
    #[allow(clippy::too_many_arguments)]
    fn activation_step(
        &self,
        sample: usize,
        element: usize,
        (c0, rest): (T, T),
        (start, step): (T, T),
        slope: T,
        excitation: T,
        dt: T,
        settings: &SolverSettings<T>,
    ) -> Result<(T, T)> {
        let dynamics = &self.activation;
        let residual = |a: T| {
            c0 * a + rest - dt * dynamics.element_derivative(element, Activation(a), Excitation(excitation))
        };
        let search = Search {
            step,
            floor: -T::one(),
            slope,
            residual_stop: settings.tolerance(),
            ..Search::new(start)
        };
        find_root(residual, &search, settings, |_, _, _| false).map(|root| (root.x, root.slope)).map_err(
            |_| Error::InfeasibleMusculotendon {
                sample,
                reason: "the implicit activation step found no activation; excitation",
                value: report(excitation),
            },
        )
    }
}
