//! Musculotendon units: OpenSim's De Groote, Millard, Thelen and rigid-tendon muscles, each
//! the crate's `OpenSimUnit` (every flag of an `.osim` applied, as `OsimMuscle::unit`), and
//! the thesis's, driven by MTU length and excitation, simulated by the crate's implicit
//! fixed-step integrator.

use crate::convert::*;
use crate::curves::MillardCurves;
use musculotendon::musculotendon::{
    ActivationState, DeGrooteParameters, FixedStep, FixedWidth, Millard2012Parameters, MusculotendonOutput,
    MusculotendonTrial, MusculotendonUnit, OpenSimFlags, OpenSimUnit, RigidTendonParameters, Start,
    StepOrder, Thelen2003Parameters, ThesisTwoElementUnit as TwoElementUnit, ThesisUnit as OneElementUnit,
    UnitDetails,
};
use musculotendon::opensim::{FunctionKind, OpenSimFunction};
use pyo3::types::PyDict;

/// A trial's start: "default" (as the tool the unit mirrors starts it: OpenSim's Millard
/// muscle at rest, its Thelen muscle with the MTU velocity split by stiffness, its De
/// Groote muscle and the thesis's units at equilibrium), "equilibrium" (the force balance
/// solved at the first sample, the MTU velocity given to the fibre) or "at_rest" (the
/// fibre at rest), at activation `activation`.
fn start<E>(kind: &str, activation: E) -> PyResult<Start<f64, E>> {
    match kind {
        "default" => Ok(Start::Default { activation }),
        "equilibrium" => Ok(Start::Equilibrium { activation }),
        "at_rest" => Ok(Start::AtRest { activation }),
        other => Err(PyValueError::new_err(format!(
            "start `{other}`: must be \"default\", \"equilibrium\" or \"at_rest\""
        ))),
    }
}

/// The backward difference formula's order, 1 or 2.
fn step_order(order: u8) -> PyResult<StepOrder> {
    match order {
        1 => Ok(StepOrder::First),
        2 => Ok(StepOrder::Second),
        other => Err(PyValueError::new_err(format!("order {other}: must be 1 or 2"))),
    }
}

/// Any unit's trial (`run`: its `simulate`; `details`: its `details`) with the GIL released,
/// as a dict of its output series and what OpenSim reports beside them; `excitation` per sample and element (a float, or [slow, fast]), and activation
/// returned alike (an array, or samples × 2).
#[allow(clippy::too_many_arguments)]
fn simulate<'py, E>(
    py: Python<'py>,
    mtu_length: &Bound<'py, PyAny>,
    excitation: &[E],
    sample_interval: f64,
    initial_activation: f64,
    start_kind: &str,
    order: u8,
    run: impl FnOnce(
        &MusculotendonTrial<'_, f64, E>,
        &FixedStep<f64>,
    ) -> musculotendon::Result<MusculotendonOutput<f64, E>>
    + Send,
    details: impl FnOnce(&MusculotendonOutput<f64, E>) -> musculotendon::Result<UnitDetails<f64>> + Send,
) -> PyResult<Bound<'py, PyDict>>
where
    E: ActivationState<f64> + Send + Sync,
{
    let settings = FixedStep { order: step_order(order)?, ..FixedStep::default() };
    let start = start(start_kind, E::splat(initial_activation))?;
    let l = series("mtu_length", mtu_length)?;
    let l = contiguous(&l);
    let trial = MusculotendonTrial { mtu_length: &l, excitation, sample_interval, start };
    let (out, more) = py
        .detach(|| run(&trial, &settings).and_then(|out| details(&out).map(|more| (out, more))))
        .map_err(to_py)?;
    let d = PyDict::new(py);
    let count = E::COUNT;
    let flat: Vec<f64> = out.activation.iter().flat_map(|a| (0..count).map(move |i| a.get(i))).collect();
    if count == 1 {
        d.set_item("activation", PyArray1::from_vec(py, flat))?;
    } else {
        d.set_item("activation", PyArray1::from_vec(py, flat).reshape([out.activation.len(), count])?)?;
    }
    for (name, values) in [
        ("fiber_length", out.fiber_length),
        ("fiber_velocity", out.fiber_velocity),
        ("pennation", out.pennation),
        ("length_along_tendon", out.length_along_tendon),
        ("tendon_length", out.tendon_length),
        ("tendon_velocity", out.tendon_velocity),
        ("tendon_force", out.tendon_force),
        ("fiber_force", out.fiber_force),
        ("fiber_power", out.fiber_power),
        ("tendon_power", out.tendon_power),
        ("residual", out.residual),
    ] {
        d.set_item(name, PyArray1::from_vec(py, values))?;
    }
    let evaluations: Vec<i64> = out.evaluations.iter().map(|&n| n as i64).collect();
    d.set_item("evaluations", PyArray1::from_vec(py, evaluations))?;
    // What OpenSim reports beside the state (`MusculotendonUnit::details`); a series the
    // unit's components do not offer is left out.
    for (name, values) in [
        ("normalized_fiber_length", more.normalized_fiber_length),
        ("normalized_fiber_velocity", more.normalized_fiber_velocity),
        ("active_fiber_force", more.active_fiber_force),
        ("passive_fiber_force", more.passive_fiber_force),
        ("active_force_length_multiplier", more.active_force_length_multiplier),
        ("force_velocity_multiplier", more.force_velocity_multiplier),
        ("passive_force_multiplier", more.passive_force_multiplier),
        ("fiber_stiffness", more.fiber_stiffness),
        ("fiber_stiffness_along_tendon", more.fiber_stiffness_along_tendon),
        ("tendon_stiffness", more.tendon_stiffness),
        ("muscle_stiffness", more.muscle_stiffness),
        ("fiber_potential_energy", more.fiber_potential_energy),
        ("tendon_potential_energy", more.tendon_potential_energy),
        ("muscle_potential_energy", more.muscle_potential_energy),
    ] {
        if !values.is_empty() {
            d.set_item(name, PyArray1::from_vec(py, values))?;
        }
    }
    Ok(d)
}

/// A unit's Python class of OpenSim: the struct (the crate's `OpenSimUnit`, its parameters,
/// the file's flags) and the methods every such unit has — `simulate`, the `parameters`
/// dict, the flags, pickling through the constructor, `repr` — besides its constructor
/// `new`. `keywords(&self, py)` (written per class) gives the constructor's keyword
/// arguments that rebuild it, flags excluded.
macro_rules! unit_class {
    ($(#[$doc:meta])* $class:ident, $parameters:ty, $build:expr, { $($new:tt)* }) => {
        $(#[$doc])*
        #[pyclass(module = "musculotendon._musculotendon", frozen)]
        pub(crate) struct $class {
            unit: OpenSimUnit<f64>,
            parameters: $parameters,
            flags: OpenSimFlags,
        }

        impl $class {
            /// The unit of `parameters` with `flags` (the constructor's, and `read_osim`'s,
            /// one way in: the crate's `OpenSimUnit`, as `OsimMuscle::unit` builds it).
            pub(crate) fn from_parameters(parameters: $parameters, flags: OpenSimFlags) -> PyResult<Self> {
                let build: fn(&$parameters, OpenSimFlags) -> musculotendon::Result<OpenSimUnit<f64>> = $build;
                let unit = build(&parameters, flags).map_err(to_py)?;
                Ok(Self::with_unit(unit, parameters, flags))
            }

            /// The class around a unit already built from `parameters` and `flags`
            /// (`read_osim`'s, by `OsimMuscle::unit`).
            pub(crate) fn with_unit(unit: OpenSimUnit<f64>, parameters: $parameters, flags: OpenSimFlags) -> Self {
                Self { unit, parameters, flags }
            }
        }

        #[pymethods]
        impl $class {
            $($new)*

            /// A trial from MTU length (m) and excitation (0–1) sampled every
            /// `sample_interval` s, from `initial_activation` at `start` ("default": as
            /// OpenSim starts this muscle; "equilibrium": the force balance solved at the
            /// first sample with the MTU velocity given to the fibre; "at_rest": the fibre
            /// at rest), by the crate's implicit fixed-step integrator (the backward
            /// difference formula of `order` 1 or 2) at the data's rate, with the GIL
            /// released. A dict of arrays: activation, fiber_length (m), fiber_velocity
            /// (m/s), pennation (rad), length_along_tendon (m: OpenSim's getFiberLengthAlongTendon, not its getLength), tendon_length
            /// (m), tendon_velocity (m/s), tendon_force (N), fiber_force (N, along the
            /// fibre), fiber_power and tendon_power (W, positive doing work), residual
            /// (the force balance's, F_T/F_max) and evaluations (int, per sample). A fibre
            /// is clamped at OpenSim's minimum fibre length, as OpenSim clamps it.
            #[pyo3(signature = (*, mtu_length, excitation, sample_interval, initial_activation, start = "default", order = 2))]
            #[allow(clippy::too_many_arguments)]
            fn simulate<'py>(
                &self,
                py: Python<'py>,
                mtu_length: &Bound<'py, PyAny>,
                excitation: &Bound<'py, PyAny>,
                sample_interval: f64,
                initial_activation: f64,
                start: &str,
                order: u8,
            ) -> PyResult<Bound<'py, PyDict>> {
                let e = series("excitation", excitation)?;
                let e = contiguous(&e);
                let unit = &self.unit;
                simulate(py, mtu_length, &e, sample_interval, initial_activation, start, order, |t, s| unit.simulate(t, s), |o| unit.details(o))
            }

            /// The constructor's keyword arguments (OpenSim's property names, SI), every
            /// parameter and flag included.
            #[getter]
            fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
                let d = self.keywords(py)?;
                d.set_item("ignore_tendon_compliance", self.flags.ignore_tendon_compliance)?;
                d.set_item("ignore_activation_dynamics", self.flags.ignore_activation_dynamics)?;
                Ok(d)
            }

            /// Whether the tendon is rigid (OpenSim's `ignore_tendon_compliance`).
            #[getter]
            fn ignore_tendon_compliance(&self) -> bool {
                self.flags.ignore_tendon_compliance
            }

            /// Whether activation is the excitation (OpenSim's `ignore_activation_dynamics`).
            #[getter]
            fn ignore_activation_dynamics(&self) -> bool {
                self.flags.ignore_activation_dynamics
            }

            /// OpenSim's least fibre length for this muscle (m), where OpenSim and the unit
            /// clamp the fibre (0: never).
            #[getter]
            fn minimum_fiber_length(&self) -> f64 {
                self.unit.minimum_fiber_length()
            }

            /// Pickling (Dask tasks carry units): rebuilt through the validating constructor.
            fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
                let this = slf.get();
                reduce_with(slf.as_any(), None, this.parameters(slf.py())?)
            }

            fn __repr__(&self) -> String {
                format!(
                    "{}(max_isometric_force={}, optimal_fiber_length={}, tendon_slack_length={}, ...)",
                    stringify!($class),
                    self.parameters.max_isometric_force,
                    self.parameters.optimal_fiber_length,
                    self.parameters.tendon_slack_length,
                )
            }
        }
    };
}

unit_class! {
    /// OpenSim's `DeGrooteFregly2016Muscle` as a musculotendon unit (activation, fibre,
    /// fixed-width pennation and compliant tendon in series). Parameters are OpenSim's
    /// property names, in SI, as keywords; those left out take OpenSim's defaults.
    DeGrooteUnit,
    DeGrooteParameters<f64>,
    |p, flags| OpenSimUnit::de_groote(p, flags),
    {
    #[new]
    #[pyo3(signature = (
        *, max_isometric_force, optimal_fiber_length, tendon_slack_length, pennation_angle_at_optimal = 0.0,
        max_contraction_velocity = 10.0, tendon_strain_at_one_norm_force = 0.049,
        passive_fiber_strain_at_one_norm_force = 0.6, active_force_width_scale = 1.0,
        activation_time_constant = 0.015, deactivation_time_constant = 0.060, activation_dynamics_smoothing = 0.1,
        ignore_tendon_compliance = false, ignore_activation_dynamics = false,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        max_isometric_force: f64,
        optimal_fiber_length: f64,
        tendon_slack_length: f64,
        pennation_angle_at_optimal: f64,
        max_contraction_velocity: f64,
        tendon_strain_at_one_norm_force: f64,
        passive_fiber_strain_at_one_norm_force: f64,
        active_force_width_scale: f64,
        activation_time_constant: f64,
        deactivation_time_constant: f64,
        activation_dynamics_smoothing: f64,
        ignore_tendon_compliance: bool,
        ignore_activation_dynamics: bool,
    ) -> PyResult<Self> {
        let parameters = DeGrooteParameters {
            max_isometric_force,
            optimal_fiber_length,
            tendon_slack_length,
            pennation_angle_at_optimal,
            max_contraction_velocity,
            tendon_strain_at_one_norm_force,
            passive_fiber_strain_at_one_norm_force,
            active_force_width_scale,
            activation_time_constant,
            deactivation_time_constant,
            activation_dynamics_smoothing,
        };
        Self::from_parameters(parameters, OpenSimFlags { ignore_tendon_compliance, ignore_activation_dynamics })
    }
    }
}

impl DeGrooteUnit {
    fn keywords<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = &self.parameters;
        float_dict(
            py,
            &[
                ("max_isometric_force", p.max_isometric_force),
                ("optimal_fiber_length", p.optimal_fiber_length),
                ("tendon_slack_length", p.tendon_slack_length),
                ("pennation_angle_at_optimal", p.pennation_angle_at_optimal),
                ("max_contraction_velocity", p.max_contraction_velocity),
                ("tendon_strain_at_one_norm_force", p.tendon_strain_at_one_norm_force),
                ("passive_fiber_strain_at_one_norm_force", p.passive_fiber_strain_at_one_norm_force),
                ("active_force_width_scale", p.active_force_width_scale),
                ("activation_time_constant", p.activation_time_constant),
                ("deactivation_time_constant", p.deactivation_time_constant),
                ("activation_dynamics_smoothing", p.activation_dynamics_smoothing),
            ],
        )
    }
}

unit_class! {
    /// OpenSim's `Millard2012EquilibriumMuscle` as a musculotendon unit: Millard's fibre
    /// (with OpenSim's adjustments of its curves for the damped or the classic model),
    /// tendon, first-order activation and fixed-width pennation. Parameters are OpenSim's
    /// property names, in SI, as keywords; the four curves' properties are dicts
    /// (`active_force_length`, `fiber_force_length`, `force_velocity`,
    /// `tendon_force_length`, with the keys of the `millard_*` curve functions); those
    /// left out take OpenSim 4.6's defaults.
    Millard2012Unit,
    Millard2012Parameters<f64>,
    |p, flags| OpenSimUnit::millard2012(p, flags),
    {
    #[new]
    #[pyo3(signature = (
        *, max_isometric_force, optimal_fiber_length, tendon_slack_length, pennation_angle_at_optimal = 0.0,
        max_contraction_velocity = 10.0, fiber_damping = 0.1, minimum_activation = 0.01,
        activation_time_constant = 0.01, deactivation_time_constant = 0.04, maximum_pennation_angle = 1.4706289056333368,
        active_force_length = None, fiber_force_length = None, force_velocity = None, tendon_force_length = None,
        ignore_tendon_compliance = false, ignore_activation_dynamics = false,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        max_isometric_force: f64,
        optimal_fiber_length: f64,
        tendon_slack_length: f64,
        pennation_angle_at_optimal: f64,
        max_contraction_velocity: f64,
        fiber_damping: f64,
        minimum_activation: f64,
        activation_time_constant: f64,
        deactivation_time_constant: f64,
        maximum_pennation_angle: f64,
        active_force_length: Option<Bound<'_, PyDict>>,
        fiber_force_length: Option<Bound<'_, PyDict>>,
        force_velocity: Option<Bound<'_, PyDict>>,
        tendon_force_length: Option<Bound<'_, PyDict>>,
        ignore_tendon_compliance: bool,
        ignore_activation_dynamics: bool,
    ) -> PyResult<Self> {
        let curves = MillardCurves::read([active_force_length, fiber_force_length, force_velocity, tendon_force_length])?;
        let parameters = Millard2012Parameters {
            max_isometric_force,
            optimal_fiber_length,
            tendon_slack_length,
            pennation_angle_at_optimal,
            max_contraction_velocity,
            fiber_damping,
            minimum_activation,
            activation_time_constant,
            deactivation_time_constant,
            active_force_length: curves.active_force_length,
            fiber_force_length: curves.fiber_force_length,
            force_velocity: curves.force_velocity,
            tendon_force_length: curves.tendon_force_length,
            maximum_pennation_angle,
        };
        Self::from_parameters(parameters, OpenSimFlags { ignore_tendon_compliance, ignore_activation_dynamics })
    }
    }
}

impl Millard2012Unit {
    fn keywords<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = &self.parameters;
        let d = float_dict(
            py,
            &[
                ("max_isometric_force", p.max_isometric_force),
                ("optimal_fiber_length", p.optimal_fiber_length),
                ("tendon_slack_length", p.tendon_slack_length),
                ("pennation_angle_at_optimal", p.pennation_angle_at_optimal),
                ("max_contraction_velocity", p.max_contraction_velocity),
                ("fiber_damping", p.fiber_damping),
                ("minimum_activation", p.minimum_activation),
                ("activation_time_constant", p.activation_time_constant),
                ("deactivation_time_constant", p.deactivation_time_constant),
                ("maximum_pennation_angle", p.maximum_pennation_angle),
            ],
        )?;
        MillardCurves {
            active_force_length: p.active_force_length,
            fiber_force_length: p.fiber_force_length,
            force_velocity: p.force_velocity,
            tendon_force_length: p.tendon_force_length,
        }
        .write(py, &d)?;
        Ok(d)
    }
}

unit_class! {
    /// OpenSim's `Thelen2003Muscle` as a musculotendon unit: Thelen's fibre (Gaussian
    /// active curve, exponential passive curve, activation-dependent force-velocity
    /// relation), tendon, first-order activation and fixed-width pennation. Parameters are
    /// OpenSim's property names as OpenSim spells them (`FmaxTendonStrain`, `Af`, …), in
    /// SI, as keywords; those left out take OpenSim 4.6's defaults. OpenSim 4.6 implements
    /// neither flag for this class, and neither does the crate (a ValueError).
    Thelen2003Unit,
    Thelen2003Parameters<f64>,
    |p, flags| OpenSimUnit::thelen2003(p, flags),
    {
    #[new]
    #[pyo3(signature = (
        *, max_isometric_force, optimal_fiber_length, tendon_slack_length, pennation_angle_at_optimal = 0.0,
        max_contraction_velocity = 10.0, FmaxTendonStrain = 0.04, FmaxMuscleStrain = 0.6,
        KshapeActive = 0.45, KshapePassive = 5.0, Af = 0.25, Flen = 1.4, fv_linear_extrap_threshold = 0.95,
        activation_time_constant = 0.015, deactivation_time_constant = 0.05, minimum_activation = 0.01,
        maximum_pennation_angle = 1.4706289056333368, ignore_tendon_compliance = false,
        ignore_activation_dynamics = false,
    ))]
    #[allow(clippy::too_many_arguments, non_snake_case)]
    fn new(
        max_isometric_force: f64,
        optimal_fiber_length: f64,
        tendon_slack_length: f64,
        pennation_angle_at_optimal: f64,
        max_contraction_velocity: f64,
        FmaxTendonStrain: f64,
        FmaxMuscleStrain: f64,
        KshapeActive: f64,
        KshapePassive: f64,
        Af: f64,
        Flen: f64,
        fv_linear_extrap_threshold: f64,
        activation_time_constant: f64,
        deactivation_time_constant: f64,
        minimum_activation: f64,
        maximum_pennation_angle: f64,
        ignore_tendon_compliance: bool,
        ignore_activation_dynamics: bool,
    ) -> PyResult<Self> {
        let parameters = Thelen2003Parameters {
            max_isometric_force,
            optimal_fiber_length,
            tendon_slack_length,
            pennation_angle_at_optimal,
            max_contraction_velocity,
            fmax_tendon_strain: FmaxTendonStrain,
            fmax_muscle_strain: FmaxMuscleStrain,
            kshape_active: KshapeActive,
            kshape_passive: KshapePassive,
            af: Af,
            flen: Flen,
            fv_linear_extrap_threshold,
            activation_time_constant,
            deactivation_time_constant,
            minimum_activation,
            maximum_pennation_angle,
        };
        Self::from_parameters(parameters, OpenSimFlags { ignore_tendon_compliance, ignore_activation_dynamics })
    }
    }
}

impl Thelen2003Unit {
    fn keywords<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = &self.parameters;
        float_dict(
            py,
            &[
                ("max_isometric_force", p.max_isometric_force),
                ("optimal_fiber_length", p.optimal_fiber_length),
                ("tendon_slack_length", p.tendon_slack_length),
                ("pennation_angle_at_optimal", p.pennation_angle_at_optimal),
                ("max_contraction_velocity", p.max_contraction_velocity),
                ("FmaxTendonStrain", p.fmax_tendon_strain),
                ("FmaxMuscleStrain", p.fmax_muscle_strain),
                ("KshapeActive", p.kshape_active),
                ("KshapePassive", p.kshape_passive),
                ("Af", p.af),
                ("Flen", p.flen),
                ("fv_linear_extrap_threshold", p.fv_linear_extrap_threshold),
                ("activation_time_constant", p.activation_time_constant),
                ("deactivation_time_constant", p.deactivation_time_constant),
                ("minimum_activation", p.minimum_activation),
                ("maximum_pennation_angle", p.maximum_pennation_angle),
            ],
        )
    }
}

/// A curve of a rigid-tendon muscle as a dict: {"function": "SimmSpline" or
/// "PiecewiseLinearFunction", "x": [...], "y": [...]}, or {"function": "Constant", "value": v}.
fn function_dict<'py>(py: Python<'py>, f: &OpenSimFunction<f64>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    match f.kind() {
        FunctionKind::Constant => {
            d.set_item("function", "Constant")?;
            d.set_item("value", f.y()[0])?;
        }
        kind => {
            d.set_item(
                "function",
                if kind == FunctionKind::SimmSpline { "SimmSpline" } else { "PiecewiseLinearFunction" },
            )?;
            d.set_item("x", f.x().to_vec())?;
            d.set_item("y", f.y().to_vec())?;
        }
    }
    Ok(d)
}

/// The curve of dict `d` (as `function_dict` writes it), named `what` in errors.
fn function_from(what: &str, d: &Bound<'_, PyDict>) -> PyResult<OpenSimFunction<f64>> {
    let function: String = required(d, what, "function")?.extract()?;
    let known = |k: &str| matches!(k, "function" | "x" | "y" | "value");
    reject_unknown(d, known, |key| format!("{what} has no key `{key}` (function, x, y, value)"))?;
    let knots = || -> PyResult<(Vec<f64>, Vec<f64>)> {
        Ok((required(d, what, "x")?.extract()?, required(d, what, "y")?.extract()?))
    };
    match function.as_str() {
        "SimmSpline" | "NaturalCubicSpline" => {
            let (x, y) = knots()?;
            OpenSimFunction::simm_spline(x, y).map_err(to_py)
        }
        "PiecewiseLinearFunction" => {
            let (x, y) = knots()?;
            OpenSimFunction::piecewise_linear(x, y).map_err(to_py)
        }
        "Constant" => OpenSimFunction::constant(required(d, what, "value")?.extract()?).map_err(to_py),
        other => Err(PyValueError::new_err(format!(
            "{what}: function `{other}` must be \"SimmSpline\", \"PiecewiseLinearFunction\" or \"Constant\""
        ))),
    }
}

/// OpenSim's `RigidTendonMuscle` as a unit without state: the tendon at its slack length,
/// activation the excitation, the force from the MTU length and its lengthening speed at
/// each sample (the fibre given the whole path speed, as OpenSim). Parameters are OpenSim's
/// property names, in SI; the three curves are dicts ({"function": "SimmSpline", "x": [...],
/// "y": [...]}, or a PiecewiseLinearFunction, or {"function": "Constant", "value": v}),
/// OpenSim's default SimmSplines where left out.
#[pyclass(module = "musculotendon._musculotendon", frozen)]
pub(crate) struct RigidTendonUnit {
    unit: OpenSimUnit<f64>,
    parameters: RigidTendonParameters<f64>,
}

impl RigidTendonUnit {
    pub(crate) fn from_parameters(parameters: RigidTendonParameters<f64>) -> PyResult<Self> {
        let unit = OpenSimUnit::rigid_tendon(parameters.clone()).map_err(to_py)?;
        Ok(Self::with_unit(unit, parameters))
    }

    /// The class around a unit already built from `parameters` (`read_osim`'s).
    pub(crate) fn with_unit(unit: OpenSimUnit<f64>, parameters: RigidTendonParameters<f64>) -> Self {
        Self { unit, parameters }
    }
}

#[pymethods]
impl RigidTendonUnit {
    #[new]
    #[pyo3(signature = (
        *, max_isometric_force, optimal_fiber_length, tendon_slack_length, pennation_angle_at_optimal = 0.0,
        max_contraction_velocity = 10.0, active_force_length_curve = None, passive_force_length_curve = None,
        force_velocity_curve = None,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        max_isometric_force: f64,
        optimal_fiber_length: f64,
        tendon_slack_length: f64,
        pennation_angle_at_optimal: f64,
        max_contraction_velocity: f64,
        active_force_length_curve: Option<Bound<'_, PyDict>>,
        passive_force_length_curve: Option<Bound<'_, PyDict>>,
        force_velocity_curve: Option<Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let mut p =
            RigidTendonParameters::new(max_isometric_force, optimal_fiber_length, tendon_slack_length);
        p.pennation_angle_at_optimal = pennation_angle_at_optimal;
        p.max_contraction_velocity = max_contraction_velocity;
        for (name, given, curve) in [
            ("active_force_length_curve", active_force_length_curve, &mut p.active_force_length_curve),
            ("passive_force_length_curve", passive_force_length_curve, &mut p.passive_force_length_curve),
            ("force_velocity_curve", force_velocity_curve, &mut p.force_velocity_curve),
        ] {
            if let Some(d) = given {
                *curve = function_from(name, &d)?;
            }
        }
        Self::from_parameters(p)
    }

    /// A trial from MTU length (m) and excitation (0–1), as the other OpenSim units'
    /// `simulate` (the start and order are checked but not used: the unit has no state;
    /// the MTU speed is the samples' central differences, one-sided second-order at the
    /// ends).
    #[pyo3(signature = (*, mtu_length, excitation, sample_interval, initial_activation = 0.0, start = "default", order = 2))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        mtu_length: &Bound<'py, PyAny>,
        excitation: &Bound<'py, PyAny>,
        sample_interval: f64,
        initial_activation: f64,
        start: &str,
        order: u8,
    ) -> PyResult<Bound<'py, PyDict>> {
        let e = series("excitation", excitation)?;
        let e = contiguous(&e);
        let unit = &self.unit;
        simulate(
            py,
            mtu_length,
            &e,
            sample_interval,
            initial_activation,
            start,
            order,
            |t, s| unit.simulate(t, s),
            |o| unit.details(o),
        )
    }

    /// The constructor's keyword arguments (OpenSim's property names, SI; the curves as dicts).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = &self.parameters;
        let d = float_dict(
            py,
            &[
                ("max_isometric_force", p.max_isometric_force),
                ("optimal_fiber_length", p.optimal_fiber_length),
                ("tendon_slack_length", p.tendon_slack_length),
                ("pennation_angle_at_optimal", p.pennation_angle_at_optimal),
                ("max_contraction_velocity", p.max_contraction_velocity),
            ],
        )?;
        d.set_item("active_force_length_curve", function_dict(py, &p.active_force_length_curve)?)?;
        d.set_item("passive_force_length_curve", function_dict(py, &p.passive_force_length_curve)?)?;
        d.set_item("force_velocity_curve", function_dict(py, &p.force_velocity_curve)?)?;
        Ok(d)
    }

    /// Pickling: rebuilt through the validating constructor.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let this = slf.get();
        reduce_with(slf.as_any(), None, this.parameters(slf.py())?)
    }

    fn __repr__(&self) -> String {
        format!(
            "RigidTendonUnit(max_isometric_force={}, optimal_fiber_length={}, tendon_slack_length={}, ...)",
            self.parameters.max_isometric_force,
            self.parameters.optimal_fiber_length,
            self.parameters.tendon_slack_length,
        )
    }
}

/// A thesis unit's `repr`.
fn thesis_repr(
    class: &str,
    subject: usize,
    fascicle_slack_length: f64,
    pennation_angle_at_optimal: f64,
) -> String {
    format!(
        "{class}(subject={subject}, fascicle_slack_length={fascicle_slack_length}, \
         pennation_angle_at_optimal={pennation_angle_at_optimal})"
    )
}

/// The thesis units' constructor keywords, for pickling.
fn thesis_keywords<'py>(
    py: Python<'py>,
    subject: usize,
    fascicle_slack_length: f64,
    pennation_angle_at_optimal: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let d = float_dict(
        py,
        &[
            ("fascicle_slack_length", fascicle_slack_length),
            ("pennation_angle_at_optimal", pennation_angle_at_optimal),
        ],
    )?;
    d.set_item("subject", subject)?;
    Ok(d)
}

/// The thesis's medial gastrocnemius as a musculotendon unit (3.2.1, 3.2.5): the
/// one-element muscle (Eq. 3-1) normalised by the fascicle slack length, total-excitation
/// Zajac dynamics (Table 3-3), Table 3-1's F_max and MG tendon stiffness of `subject` with
/// the thesis's toe (Eq. 3-11) from the Table 2-1 mean slack length (195.1 mm), and a
/// fixed-width pennation model of `pennation_angle_at_optimal` (rad) at l0.
#[pyclass(module = "musculotendon._musculotendon", frozen)]
struct ThesisUnit {
    unit: OneElementUnit<f64, FixedWidth<f64>>,
    subject: usize,
    fascicle_slack_length: f64,
    pennation_angle_at_optimal: f64,
}

#[pymethods]
impl ThesisUnit {
    #[new]
    #[pyo3(signature = (*, subject, fascicle_slack_length, pennation_angle_at_optimal))]
    fn new(subject: usize, fascicle_slack_length: f64, pennation_angle_at_optimal: f64) -> PyResult<Self> {
        let width =
            FixedWidth::at_optimal(fascicle_slack_length, pennation_angle_at_optimal).map_err(to_py)?;
        let unit = MusculotendonUnit::thesis_medial_gastrocnemius(
            table_3_1_subject(subject)?,
            fascicle_slack_length,
            width,
        )
        .map_err(to_py)?;
        Ok(Self { unit, subject, fascicle_slack_length, pennation_angle_at_optimal })
    }

    /// A trial from MTU length (m) and excitation (0–1), as the OpenSim units' `simulate`.
    #[pyo3(signature = (*, mtu_length, excitation, sample_interval, initial_activation, start = "default", order = 2))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        mtu_length: &Bound<'py, PyAny>,
        excitation: &Bound<'py, PyAny>,
        sample_interval: f64,
        initial_activation: f64,
        start: &str,
        order: u8,
    ) -> PyResult<Bound<'py, PyDict>> {
        let e = series("excitation", excitation)?;
        let e = contiguous(&e);
        let unit = &self.unit;
        simulate(
            py,
            mtu_length,
            &e,
            sample_interval,
            initial_activation,
            start,
            order,
            |t, s| unit.simulate(t, s),
            |o| unit.details(o),
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let this = slf.get();
        let kwargs = thesis_keywords(
            slf.py(),
            this.subject,
            this.fascicle_slack_length,
            this.pennation_angle_at_optimal,
        )?;
        reduce_with(slf.as_any(), None, kwargs)
    }

    fn __repr__(&self) -> String {
        thesis_repr("ThesisUnit", self.subject, self.fascicle_slack_length, self.pennation_angle_at_optimal)
    }
}

/// The thesis's two-element (slow/fast) medial gastrocnemius as a musculotendon unit
/// (Eq. 3-2, c1 = 2): slow and fast Zajac dynamics (Table 3-3, τ 45 and 25 ms) and
/// force-velocity curves, with `ThesisUnit`'s tendon, normalisation and pennation. Its
/// trials take slow and fast excitations and give activations as samples × 2 (slow, fast).
#[pyclass(module = "musculotendon._musculotendon", frozen)]
struct ThesisTwoElementUnit {
    unit: TwoElementUnit<f64, FixedWidth<f64>>,
    subject: usize,
    fascicle_slack_length: f64,
    pennation_angle_at_optimal: f64,
}

#[pymethods]
impl ThesisTwoElementUnit {
    #[new]
    #[pyo3(signature = (*, subject, fascicle_slack_length, pennation_angle_at_optimal))]
    fn new(subject: usize, fascicle_slack_length: f64, pennation_angle_at_optimal: f64) -> PyResult<Self> {
        let width =
            FixedWidth::at_optimal(fascicle_slack_length, pennation_angle_at_optimal).map_err(to_py)?;
        let unit = MusculotendonUnit::thesis_two_element_medial_gastrocnemius(
            table_3_1_subject(subject)?,
            fascicle_slack_length,
            width,
        )
        .map_err(to_py)?;
        Ok(Self { unit, subject, fascicle_slack_length, pennation_angle_at_optimal })
    }

    /// A trial from MTU length (m) and slow and fast excitations (0–1), from
    /// `initial_activation` in both elements; otherwise as the OpenSim units' `simulate`
    /// (`activation` is samples × 2).
    #[pyo3(signature = (
        *, mtu_length, slow_excitation, fast_excitation, sample_interval, initial_activation, start = "default",
        order = 2,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        mtu_length: &Bound<'py, PyAny>,
        slow_excitation: &Bound<'py, PyAny>,
        fast_excitation: &Bound<'py, PyAny>,
        sample_interval: f64,
        initial_activation: f64,
        start: &str,
        order: u8,
    ) -> PyResult<Bound<'py, PyDict>> {
        let arrays =
            [series("slow_excitation", slow_excitation)?, series("fast_excitation", fast_excitation)?];
        let [slow, fast] = [0, 1].map(|k| contiguous(&arrays[k]));
        if slow.len() != fast.len() {
            return Err(PyValueError::new_err(format!(
                "series `fast_excitation` has {} samples but `slow_excitation` has {}",
                fast.len(),
                slow.len()
            )));
        }
        let e: Vec<[f64; 2]> = slow.iter().zip(fast.iter()).map(|(&s, &f)| [s, f]).collect();
        let unit = &self.unit;
        simulate(
            py,
            mtu_length,
            &e,
            sample_interval,
            initial_activation,
            start,
            order,
            |t, s| unit.simulate(t, s),
            |o| unit.details(o),
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let this = slf.get();
        let kwargs = thesis_keywords(
            slf.py(),
            this.subject,
            this.fascicle_slack_length,
            this.pennation_angle_at_optimal,
        )?;
        reduce_with(slf.as_any(), None, kwargs)
    }

    fn __repr__(&self) -> String {
        thesis_repr(
            "ThesisTwoElementUnit",
            self.subject,
            self.fascicle_slack_length,
            self.pennation_angle_at_optimal,
        )
    }
}

/// An excitation series clamped to [0, 1] (`musculotendon::musculotendon::clamp_excitation`),
/// as OpenSim and MuJoCo clamp controls, where a unit's `simulate` refuses an excitation
/// outside [0, 1]: a dict of `excitation` (the clamped array), `below` and `above` (how many
/// samples were), `first` (the first clamped sample, or None) and `furthest` (the value
/// furthest outside).
#[pyfunction]
fn clamp_excitation<'py>(py: Python<'py>, excitation: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let e = series("excitation", excitation)?;
    let clamped = musculotendon::musculotendon::clamp_excitation(&contiguous(&e)).map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("excitation", PyArray1::from_vec(py, clamped.excitation))?;
    d.set_item("below", clamped.below)?;
    d.set_item("above", clamped.above)?;
    d.set_item("first", clamped.first)?;
    d.set_item("furthest", clamped.furthest)?;
    Ok(d)
}

/// Adds this module's functions and classes to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(clamp_excitation, m)?)?;
    m.add_class::<DeGrooteUnit>()?;
    m.add_class::<Millard2012Unit>()?;
    m.add_class::<Thelen2003Unit>()?;
    m.add_class::<RigidTendonUnit>()?;
    m.add_class::<ThesisUnit>()?;
    m.add_class::<ThesisTwoElementUnit>()?;
    Ok(())
}
