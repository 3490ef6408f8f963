//! Running a geometric model over a whole trial (thesis 4.2.3–4.2.4), and gearing (4.2.2).

use super::{Geometry, InitialState, SolverSettings, StepProblem};
use crate::error::{Error, Result};
use crate::force_length::LocalExpansion;
use crate::muscle::FascicleForce;
use crate::num::{lit, report};
use crate::roots::WarmStart;
use crate::series::{
    Boundary, check_body_lengths, check_input, check_min_len, check_same_len, check_sample_interval,
    check_unit_interval, derivative_into,
};
use num_traits::Float;

/// A trial for a geometric model: belly length and activation, equally sampled,
/// and the initial state at sample `start`.
#[derive(Debug, Clone, Copy)]
pub struct GeometryTrial<'a, T> {
    /// Belly length l_b, in m (the thesis: MTU length from a scaled model minus
    /// ultrasound tendon length).
    pub belly_length: &'a [T],
    /// Normalised activation â, in [0, 1].
    pub activation: &'a [T],
    /// Sample interval Δt, in s.
    pub sample_interval: T,
    /// [`Boundary::Periodic`] for one crank cycle: the run starts at `start` and
    /// wraps around. [`Boundary::Open`] requires `start == 0`.
    pub boundary: Boundary,
    /// Index of the sample at which the initial state holds (the thesis: 270° of the crank cycle).
    pub start: usize,
    /// l_f,i, in m, at sample `start`.
    pub initial_fascicle_length: T,
    /// β_i, in rad, in (0, π/2), at sample `start`.
    pub initial_pennation: T,
    /// How the aponeurosis was loaded when l_f,i and β_i were measured.
    pub initial_load: InitialLoad,
}

/// The load on the aponeurosis in a trial's initial state, which fixes its unloaded length
/// (Eq. 4-6, 4-7: l_apo = l_apo,0 (1 + C_apo F̂ cos β)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum InitialLoad {
    /// Loaded by the fascicle force there at zero velocity (at the start sample's activation):
    /// l_apo,i is stretched by K_i = 1 + C_apo F̂_i cos β_i. The choice for an initial state read
    /// off an active trial.
    FascicleForce,
    /// Unloaded: l_apo,i is the unloaded length (K_i = 1), as for an image taken at rest, or the
    /// thesis's initial state at 270° where it takes the muscle as relaxed (4.2.3).
    Unloaded,
}

/// Everything a geometric model predicts over a trial, one entry per sample
/// (structure of arrays; index as the trial's series).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GeometryOutput<T> {
    /// Fascicle length l_f, in m.
    pub fascicle_length: Vec<T>,
    /// Pennation β, in rad.
    pub pennation: Vec<T>,
    /// Fascicle velocity v_f = dl_f/dt (central differences with the trial's boundary), in m/s.
    pub fascicle_velocity: Vec<T>,
    /// Aponeurosis length l_apo = l_b − l_f cos β, in m.
    pub aponeurosis_length: Vec<T>,
    /// Muscle thickness l_f sin β, in m.
    pub muscle_thickness: Vec<T>,
    /// Fascicle thickness ratio l_ft/l_ft,i = (l_apo/l_apo,i)(sin β / sin β_i) (Eq. 4-10/4-11).
    pub fascicle_thickness_ratio: Vec<T>,
    /// Fascicle width ratio l_fw/l_fw,i, from constant fascicle volume (Eq. 4-8).
    pub fascicle_width_ratio: Vec<T>,
    /// Normalised fascicle force F̂_f (Eq. 4-5) used by the solve.
    pub normalized_fascicle_force: Vec<T>,
    /// Force along the line of action F_max F̂_f cos β, in N.
    pub force_along_line_of_action: Vec<T>,
    /// Belly velocity v_b = dl_b/dt (central differences), in m/s.
    pub belly_velocity: Vec<T>,
    /// Gearing v_b / v_f; `None` where v_f is exactly 0 (a turning point).
    pub gearing: Vec<Option<T>>,
    /// Solver diagnostics: constraint evaluations per sample (0 for a closed form or the start sample).
    pub iterations: Vec<usize>,
    /// Solver diagnostics: |residual| of the constraint per sample.
    pub residual: Vec<T>,
}

impl<T> Default for GeometryOutput<T> {
    fn default() -> Self {
        Self {
            fascicle_length: Vec::new(),
            pennation: Vec::new(),
            fascicle_velocity: Vec::new(),
            aponeurosis_length: Vec::new(),
            muscle_thickness: Vec::new(),
            fascicle_thickness_ratio: Vec::new(),
            fascicle_width_ratio: Vec::new(),
            normalized_fascicle_force: Vec::new(),
            force_along_line_of_action: Vec::new(),
            belly_velocity: Vec::new(),
            gearing: Vec::new(),
            iterations: Vec::new(),
            residual: Vec::new(),
        }
    }
}

impl<T: Float> GeometryOutput<T> {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.fascicle_length.len()
    }

    /// Whether the output holds no samples.
    pub fn is_empty(&self) -> bool {
        self.fascicle_length.is_empty()
    }

    fn resize(&mut self, n: usize) {
        for v in [
            &mut self.fascicle_length,
            &mut self.pennation,
            &mut self.fascicle_velocity,
            &mut self.aponeurosis_length,
            &mut self.muscle_thickness,
            &mut self.fascicle_thickness_ratio,
            &mut self.fascicle_width_ratio,
            &mut self.normalized_fascicle_force,
            &mut self.force_along_line_of_action,
            &mut self.belly_velocity,
            &mut self.residual,
        ] {
            v.resize(n, T::zero());
        }
        self.gearing.resize(n, None);
        self.iterations.resize(n, 0);
    }

    /// Predicted gearing at the time of maximum belly shortening velocity (4.2.2).
    ///
    /// # Errors
    /// As [`gearing_at_max_belly_shortening`].
    pub fn gearing_at_max_belly_shortening(&self) -> Result<Gearing<T>> {
        gearing_at_max_belly_shortening(&self.belly_velocity, &self.fascicle_velocity)
    }

    /// What in a solved trial looks like a slip ([`plausibility`](crate::plausibility)):
    /// fascicle lengths outside [0.3, 2] l_0 of the muscle the trial was
    /// solved with (an initial fascicle length or a belly in other units, or
    /// the wrong subject's l_0), and pennation above 60° (an initial pennation
    /// typed in degrees, or a geometry that drifted there).
    ///
    /// # Example
    /// ```
    /// use musculotendon::geometry::{ConstantThickness, GeometryTrial, InitialLoad, SolverSettings, solve_trial};
    /// use musculotendon::muscle::{MuscleParameters, OneElementMuscle};
    /// use musculotendon::series::Boundary;
    /// let parameters = MuscleParameters::from_fascicle_slack_length(1000.0, 0.05)?;
    /// let muscle = OneElementMuscle::thesis(parameters);
    /// let trial = GeometryTrial {
    ///     belly_length: &[0.25, 0.249, 0.248],
    ///     activation: &[0.2; 3],
    ///     sample_interval: 0.01,
    ///     boundary: Boundary::Open,
    ///     start: 0,
    ///     initial_fascicle_length: 0.012, // 12 mm for a 50 mm fascicle: 0.24 l_0
    ///     initial_pennation: 0.4,
    ///     initial_load: InitialLoad::FascicleForce,
    /// };
    /// let out = solve_trial(&ConstantThickness, &muscle, &trial, &SolverSettings::default())?;
    /// let report = out.plausibility(&parameters);
    /// assert_eq!(report.findings[0].first, 0);
    /// # Ok::<(), musculotendon::Error>(())
    /// ```
    pub fn plausibility(
        &self,
        parameters: &crate::muscle::MuscleParameters<T>,
    ) -> crate::plausibility::Report {
        let mut report = crate::plausibility::Report::default();
        let inv_l0 = T::one() / parameters.normalizing_length();
        report.fibre("fascicle_length", &self.fascicle_length, inv_l0, &self.pennation);
        report
    }
}

/// A geometry whose solution needs no fascicle force: fascicle length and pennation follow from
/// the belly length and the initial state alone ([`ConstantThickness`](super::ConstantThickness),
/// Eq. 4-2/4-3, and [`FixedPennation`](super::FixedPennation)). [`solve_kinematics`] runs one
/// over a trial without a muscle; [`solve_trial`] still runs it with one, for the forces.
pub trait ForceFree<T: Float>: Geometry<T> {}

impl<T: Float, G: ForceFree<T> + ?Sized> ForceFree<T> for &G {}
impl<T: Float, G: ForceFree<T> + ?Sized> ForceFree<T> for Box<G> {}

/// A trial for a [`ForceFree`] geometry: belly length, time base and the initial state (no
/// activation, no muscle).
#[derive(Debug, Clone, Copy)]
pub struct KinematicTrial<'a, T> {
    /// Belly length l_b, in m.
    pub belly_length: &'a [T],
    /// Sample interval Δt, in s (for the velocities and gearing).
    pub sample_interval: T,
    /// As [`GeometryTrial::boundary`].
    pub boundary: Boundary,
    /// Index of the sample at which the initial state holds.
    pub start: usize,
    /// l_f,i, in m, at sample `start`.
    pub initial_fascicle_length: T,
    /// β_i, in rad, in (0, π/2), at sample `start`.
    pub initial_pennation: T,
}

/// What a [`ForceFree`] geometry predicts over a trial (the kinematic part of
/// [`GeometryOutput`], with the same meanings).
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Kinematics<T> {
    /// Fascicle length l_f, in m.
    pub fascicle_length: Vec<T>,
    /// Pennation β, in rad.
    pub pennation: Vec<T>,
    /// Fascicle velocity dl_f/dt, in m/s.
    pub fascicle_velocity: Vec<T>,
    /// Aponeurosis length l_b − l_f cos β, in m.
    pub aponeurosis_length: Vec<T>,
    /// Muscle thickness l_f sin β, in m.
    pub muscle_thickness: Vec<T>,
    /// Belly velocity dl_b/dt, in m/s.
    pub belly_velocity: Vec<T>,
    /// Gearing v_b / v_f; `None` where v_f is exactly 0.
    pub gearing: Vec<Option<T>>,
}

/// No force at all: what a force-free geometry is solved with.
struct NoForce<T> {
    parameters: crate::muscle::MuscleParameters<T>,
}

impl<T: Float> crate::muscle::Scaled<T> for NoForce<T> {
    fn parameters(&self) -> &crate::muscle::MuscleParameters<T> {
        &self.parameters
    }
}

impl<T: Float> FascicleForce<T> for NoForce<T> {
    fn normalized_fascicle_force(&self, _: T, _: T, _: T) -> T {
        T::zero()
    }
}

/// Runs a [`ForceFree`] geometry over a trial: the kinematics of [`solve_trial`] without a
/// muscle or activation.
///
/// # Errors
/// As [`solve_trial`] (for the series, `start` and the initial state).
///
/// # Example
/// ```
/// use musculotendon::geometry::{ConstantThickness, KinematicTrial, solve_kinematics};
/// use musculotendon::series::Boundary;
/// let belly: Vec<f64> = (0..100).map(|i| 0.25 + 0.008 * (i as f64 / 100.0 * std::f64::consts::TAU).cos()).collect();
/// let trial = KinematicTrial {
///     belly_length: &belly,
///     sample_interval: 0.0075,
///     boundary: Boundary::Periodic,
///     start: 75,
///     initial_fascicle_length: 0.055,
///     initial_pennation: 18f64.to_radians(),
/// };
/// let out = solve_kinematics(&ConstantThickness, &trial)?;
/// // Eq. 4-3: the thickness l_f sin β stays that of the initial state.
/// let thickness = 0.055 * 18f64.to_radians().sin();
/// assert!(out.muscle_thickness.iter().all(|t| (t - thickness).abs() < 1e-12));
/// # Ok::<(), musculotendon::Error>(())
/// ```
///
/// A geometry that needs the fascicle force does not compile here:
/// ```compile_fail,E0277
/// use musculotendon::geometry::{ConstantVolume, KinematicTrial, solve_kinematics};
/// use musculotendon::series::Boundary;
/// let trial = KinematicTrial { belly_length: &[0.25; 4], sample_interval: 0.01, boundary: Boundary::Open,
///     start: 0, initial_fascicle_length: 0.055, initial_pennation: 0.3 };
/// let out = solve_kinematics(&ConstantVolume::new(0.06, 0.3).unwrap(), &trial);
/// ```
pub fn solve_kinematics<T, G>(geometry: &G, trial: &KinematicTrial<'_, T>) -> Result<Kinematics<T>>
where
    T: Float,
    G: ForceFree<T> + ?Sized,
{
    // F_max and l_0 of the stand-in scale a force that is zero: any valid pair will do.
    let muscle = NoForce {
        parameters: crate::muscle::MuscleParameters::from_fascicle_slack_length(T::one(), T::one())?,
    };
    let activation = vec![T::zero(); trial.belly_length.len()];
    let full = GeometryTrial {
        belly_length: trial.belly_length,
        activation: &activation,
        sample_interval: trial.sample_interval,
        boundary: trial.boundary,
        start: trial.start,
        initial_fascicle_length: trial.initial_fascicle_length,
        initial_pennation: trial.initial_pennation,
        initial_load: InitialLoad::Unloaded,
    };
    let out = solve_trial(geometry, &muscle, &full, &SolverSettings::default())?;
    Ok(Kinematics {
        fascicle_length: out.fascicle_length,
        pennation: out.pennation,
        fascicle_velocity: out.fascicle_velocity,
        aponeurosis_length: out.aponeurosis_length,
        muscle_thickness: out.muscle_thickness,
        belly_velocity: out.belly_velocity,
        gearing: out.gearing,
    })
}

/// Runs geometric model `geometry` with fascicle force model `muscle` over a
/// trial: at every sample, the fascicle length and pennation that satisfy the
/// model at the measured belly length, with the fascicle force (Eq. 4-5) at
/// that sample's activation and at the backward-difference fascicle velocity
/// (l_f − l_f,prev)/Δt. The sample `start` holds the initial state; the run
/// proceeds forward from it (wrapping around for a periodic trial), each solve
/// warm-started from the sample before.
///
/// The initial state's aponeurosis is loaded as the trial's
/// [`initial_load`](GeometryTrial::initial_load) says: by the fascicle force there at zero
/// velocity ([`InitialState::with_fascicle_force`]), or not at all. For an unloaded initial
/// state this is Eq. 4-6 to 4-12 exactly. The integration in time is backward Euler: first
/// order in Δt.
///
/// # Errors
/// Empty, too short, mismatched or non-finite series, belly lengths outside (0, 10] m and
/// activations outside [0, 1] (named by index); Δt ≤ 0; `start` out of range,
/// or ≠ 0 for an open trial; an invalid initial state; and per sample
/// [`Error::InfeasibleGeometry`] or [`Error::SolverNoConvergence`] naming the sample.
///
/// # Example
/// ```
/// use musculotendon::geometry::{solve_trial, ConstantVolume, GeometryTrial, InitialLoad, SolverSettings};
/// use musculotendon::muscle::{MuscleParameters, OneElementMuscle};
/// use musculotendon::series::Boundary;
/// // One pedal cycle at 80 r.p.m.: a belly shortening by up to 8 mm, activation bursting.
/// let n = 120;
/// let theta = |i: usize| std::f64::consts::TAU * i as f64 / n as f64;
/// let belly: Vec<f64> = (0..n).map(|i| 0.25 + 0.008 * (theta(i) - 0.5).cos()).collect();
/// let activation: Vec<f64> = (0..n).map(|i| 0.05 + 0.3 * (0.5 * (1.0 + (theta(i) - 2.1).cos())).powi(4)).collect();
/// let muscle = OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1000.0, 0.05)?);
/// let trial = GeometryTrial {
///     belly_length: &belly,
///     activation: &activation,
///     sample_interval: 0.75 / n as f64,
///     boundary: Boundary::Periodic,
///     start: n * 3 / 4,                    // the initial state at 270° of the crank
///     initial_fascicle_length: 0.055,
///     initial_pennation: 18f64.to_radians(),
///     initial_load: InitialLoad::FascicleForce, // l_apo,i loaded by the fascicle force there
/// };
/// // The thesis's 3D model (Eq. 4-8 to 4-12) with C_apo = 0.06, n = 0.3.
/// let out = solve_trial(&ConstantVolume::new(0.06, 0.3)?, &muscle, &trial, &SolverSettings::default())?;
/// assert_eq!(out.fascicle_length.len(), n);
/// assert!((out.fascicle_length[n * 3 / 4] - 0.055).abs() < 1e-12); // the initial state
/// assert!(out.pennation.iter().all(|b| *b > 0.0 && *b < 1.0));
/// # Ok::<(), musculotendon::Error>(())
/// ```
#[must_use = "returns a newly allocated output; `solve_trial_into` fills a buffer you reuse"]
pub fn solve_trial<T, G, M>(
    geometry: &G,
    muscle: &M,
    trial: &GeometryTrial<'_, T>,
    settings: &SolverSettings<T>,
) -> Result<GeometryOutput<T>>
where
    T: Float,
    G: Geometry<T> + ?Sized,
    M: FascicleForce<T> + ?Sized,
{
    let mut out = GeometryOutput::default();
    solve_trial_into(geometry, muscle, trial, settings, &mut out)?;
    Ok(out)
}

/// As [`solve_trial`], writing into `out` (resized to the trial; its capacity is
/// reused, so a sweep allocates once).
///
/// # Errors
/// As [`solve_trial`].
pub fn solve_trial_into<T, G, M>(
    geometry: &G,
    muscle: &M,
    trial: &GeometryTrial<'_, T>,
    settings: &SolverSettings<T>,
    out: &mut GeometryOutput<T>,
) -> Result<()>
where
    T: Float,
    G: Geometry<T> + ?Sized,
    M: FascicleForce<T> + ?Sized,
{
    let n = trial.belly_length.len();
    check_sample_interval(trial.sample_interval)?;
    check_min_len("belly_length", trial.belly_length, trial.boundary.min_samples())?;
    check_same_len("activation", trial.activation, "belly_length", trial.belly_length)?;
    check_body_lengths("belly_length", trial.belly_length)?;
    check_unit_interval("activation", trial.activation)?;
    let start = trial.start;
    if start >= n || (trial.boundary == Boundary::Open && start != 0) {
        return Err(Error::InvalidInput {
            name: "start",
            value: start as f64,
            expected: "an index into the series (and 0 for an open trial)",
        });
    }
    let parameters = muscle.parameters();
    let inv_l0 = T::one() / parameters.normalizing_length();
    let inv_dt = T::one() / trial.sample_interval;
    let f_max = parameters.max_isometric_force();

    // The start sample is the initial state; its fascicle force at zero velocity is the
    // output there, and loads the aponeurosis unless the trial says it was unloaded.
    let initial_force = muscle.normalized_fascicle_force(
        trial.initial_fascicle_length * inv_l0,
        T::zero(),
        trial.activation[start],
    );
    let load = match trial.initial_load {
        InitialLoad::FascicleForce => initial_force,
        InitialLoad::Unloaded => T::zero(),
    };
    let initial =
        InitialState::new(trial.initial_fascicle_length, trial.initial_pennation, trial.belly_length[start])?
            .with_fascicle_force(load)?;
    out.resize(n);
    out.fascicle_length[start] = initial.fascicle_length();
    out.pennation[start] = initial.pennation();
    out.iterations[start] = 0;
    out.residual[start] = T::zero();
    out.normalized_fascicle_force[start] = initial_force;

    let mut previous = start;
    let mut warm = WarmStart::new(initial.fascicle_length(), initial.fascicle_length() * lit(1e-10));
    for k in (start + 1..n).chain(0..start) {
        let l_prev = out.fascicle_length[previous];
        let (warm_start, search_step) = warm.predict();
        let activation = trial.activation[k];
        // The solver evaluates the force at a few lengths within ~10⁻⁷ of each
        // other: the active curve is expanded about the first.
        let nearby = NearbyForce::new(muscle);
        let force = |l: T| nearby.force(l * inv_l0, (l - l_prev) * inv_dt * inv_l0, activation);
        let step = geometry.solve(&StepProblem {
            sample: k,
            initial: &initial,
            belly_length: trial.belly_length[k],
            fascicle_force: &force,
            warm_start,
            search_step,
            settings,
        })?;
        check_step(k, step.fascicle_length, step.pennation)?;
        out.fascicle_length[k] = step.fascicle_length;
        out.pennation[k] = step.pennation;
        out.iterations[k] = step.iterations;
        out.residual[k] = step.residual;
        out.normalized_fascicle_force[k] =
            step.normalized_fascicle_force.filter(|f| f.is_finite()).unwrap_or_else(|| {
                let l = step.fascicle_length;
                muscle.normalized_fascicle_force(l * inv_l0, (l - l_prev) * inv_dt * inv_l0, activation)
            });
        warm.update(step.fascicle_length);
        previous = k;
    }

    let inv_apo_i = T::one() / initial.aponeurosis_length();
    let inv_sin_i = T::one() / initial.sin_pennation();
    let l_f_i = initial.fascicle_length();
    for k in 0..n {
        let (l, (sin, cos)) = (out.fascicle_length[k], out.pennation[k].sin_cos());
        let apo = trial.belly_length[k] - l * cos;
        let thickness_ratio = apo * inv_apo_i * sin * inv_sin_i;
        out.aponeurosis_length[k] = apo;
        out.muscle_thickness[k] = l * sin;
        out.fascicle_thickness_ratio[k] = thickness_ratio;
        out.fascicle_width_ratio[k] = l_f_i / (l * thickness_ratio);
        out.force_along_line_of_action[k] = f_max * out.normalized_fascicle_force[k] * cos;
    }
    derivative_into(&out.fascicle_length, trial.sample_interval, trial.boundary, &mut out.fascicle_velocity)?;
    derivative_into(trial.belly_length, trial.sample_interval, trial.boundary, &mut out.belly_velocity)?;
    for k in 0..n {
        let v_f = out.fascicle_velocity[k];
        out.gearing[k] = if v_f == T::zero() { None } else { Some(out.belly_velocity[k] / v_f) };
    }
    Ok(())
}

/// A user's [`Geometry`] may return anything: reject what would poison the series.
fn check_step<T: Float>(sample: usize, fascicle_length: T, pennation: T) -> Result<()> {
    if !(fascicle_length.is_finite() && fascicle_length > T::zero()) {
        return Err(Error::InfeasibleGeometry {
            sample,
            reason: "the geometry returned a fascicle length that is not finite and positive",
            value: report(fascicle_length),
        });
    }
    if !(pennation.is_finite() && pennation > T::zero() && pennation < crate::num::half_pi()) {
        return Err(Error::InfeasibleGeometry {
            sample,
            reason: "the geometry returned a pennation outside (0, π/2) rad",
            value: report(pennation),
        });
    }
    Ok(())
}

/// Gearing at one instant: belly velocity over fascicle velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Gearing<T> {
    /// Sample index of the maximum belly shortening velocity.
    pub index: usize,
    /// Belly velocity there, in m/s (negative: shortening).
    pub belly_velocity: T,
    /// Fascicle velocity there, in m/s.
    pub fascicle_velocity: T,
    /// Gearing v_b / v_f.
    pub value: T,
}

/// Gearing v_b/v_f at the time of maximum belly shortening velocity (the most
/// negative v_b), as the thesis reports it (4.2.2). Use the same velocities
/// for measured and predicted gearing; the difference measured − predicted
/// is Figure 4-8 E.
///
/// # Errors
/// Empty, mismatched or non-finite series; a belly that never shortens
/// (no negative velocity); a fascicle velocity of exactly 0 at that instant;
/// a ratio beyond the float's range ([`Error::NotRepresentable`]: a fascicle
/// velocity negligible against the belly's).
///
/// # Example
/// ```
/// use musculotendon::geometry::gearing_at_max_belly_shortening;
/// let v_belly = [0.01, -0.20, -0.12, 0.05];
/// let v_fascicle = [0.01, -0.16, -0.10, 0.04];
/// let g = gearing_at_max_belly_shortening(&v_belly, &v_fascicle)?;
/// assert_eq!(g.index, 1);
/// assert!((g.value - 1.25f64).abs() < 1e-12);
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn gearing_at_max_belly_shortening<T: Float>(
    belly_velocity: &[T],
    fascicle_velocity: &[T],
) -> Result<Gearing<T>> {
    crate::series::check_nonempty("belly_velocity", belly_velocity)?;
    check_same_len("fascicle_velocity", fascicle_velocity, "belly_velocity", belly_velocity)?;
    crate::series::check_finite("belly_velocity", belly_velocity)?;
    crate::series::check_finite("fascicle_velocity", fascicle_velocity)?;
    let (index, &v_b) = belly_velocity
        .iter()
        .enumerate()
        .fold((0, &belly_velocity[0]), |best, (i, v)| if *v < *best.1 { (i, v) } else { best });
    check_input("belly_velocity", v_b, "negative somewhere (the belly must shorten)", |v| v < T::zero())?;
    let v_f = fascicle_velocity[index];
    check_input("fascicle_velocity", v_f, "non-zero at the time of maximum belly shortening", |v| {
        v != T::zero()
    })?;
    let value = crate::series::finite_result("the gearing v_b / v_f", v_b / v_f)?;
    Ok(Gearing { index, belly_velocity: v_b, fascicle_velocity: v_f, value })
}

/// F̂_f of a fascicle force model evaluated many times near one length (a
/// solver's evaluations within one step lie within about 10⁻⁷ of each other):
/// where the model is [`SeparableActive`](crate::muscle::SeparableActive), its
/// active curve is expanded about the first length and read from the expansion
/// wherever that agrees to rounding ([`LocalExpansion::value_at`]); the model
/// itself elsewhere.
struct NearbyForce<'a, T, M: ?Sized> {
    muscle: &'a M,
    /// Not yet asked (`None`), or the expansion about the first length, if any.
    expansion: core::cell::Cell<Option<Option<LocalExpansion<T>>>>,
}

impl<'a, T: Float, M: FascicleForce<T> + ?Sized> NearbyForce<'a, T, M> {
    fn new(muscle: &'a M) -> Self {
        Self { muscle, expansion: core::cell::Cell::new(None) }
    }

    /// F̂_f at normalised length, velocity and activation.
    #[inline]
    fn force(&self, normalized_length: T, normalized_velocity: T, activation: T) -> T {
        let muscle = self.muscle;
        // Asked at every evaluation, not cached: for a concrete model the call inlines to
        // `Some(self)` with a constant vtable, so the calls below are direct and inline.
        let Some(split) = muscle.separable_active() else {
            return muscle.normalized_fascicle_force(normalized_length, normalized_velocity, activation);
        };
        let active = match self.expansion.get() {
            None => {
                let e = split.active_expansion(normalized_length);
                self.expansion.set(Some(e));
                e.map(|e| e.value())
            }
            Some(e) => e.and_then(|e| e.value_at(normalized_length)),
        };
        match active {
            Some(fa) => split.normalized_fascicle_force_with_active(
                fa,
                normalized_length,
                normalized_velocity,
                activation,
            ),
            None => muscle.normalized_fascicle_force(normalized_length, normalized_velocity, activation),
        }
    }
}
