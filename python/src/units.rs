//! Musculotendon units: OpenSim's De Groote, Millard and Thelen muscles, each an
//! activation, fibre, pennation model and tendon in series driven by MTU length and
//! excitation, simulated by the crate's implicit fixed-step integrator.

use crate::convert::*;
use crate::curves::MillardCurves;
use musculotendon::Tendon;
use musculotendon::musculotendon::{
    ActivationState, DeGrooteParameters, FixedStep, FixedWidth, Millard2012Parameters, MusculotendonTrial,
    MusculotendonUnit, PennationModel, Start, StepOrder, TendonCompliance, Thelen2003Parameters,
    ThesisTwoElementUnit as TwoElementUnit, ThesisUnit as OneElementUnit, UnitActivation, UnitFiber,
};
use pyo3::types::PyDict;

/// A trial's start: "equilibrium" (the force balance solved at the first sample, the
/// MTU velocity given to the fibre) or "at_rest" (the fibre at rest, as OpenSim's
/// equilibrium muscles start), at activation `activation`.
fn start<E>(kind: &str, activation: E) -> PyResult<Start<f64, E>> {
    match kind {
        "equilibrium" => Ok(Start::Equilibrium { activation }),
        "at_rest" => Ok(Start::AtRest { activation }),
        other => {
            Err(PyValueError::new_err(format!("start `{other}`: must be \"equilibrium\" or \"at_rest\"")))
        }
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

/// OpenSim's `ignore_tendon_compliance`.
fn compliance(ignore_tendon_compliance: bool) -> TendonCompliance {
    if ignore_tendon_compliance { TendonCompliance::Rigid } else { TendonCompliance::Compliant }
}

/// Any unit's trial (`MusculotendonUnit::simulate`) with the GIL released, as a dict of
/// its output series; `excitation` per sample and element (a float, or [slow, fast]), and
/// activation returned alike (an array, or samples × 2).
#[allow(clippy::too_many_arguments)]
fn simulate<'py, A, M, Tn, P>(
    py: Python<'py>,
    unit: &MusculotendonUnit<f64, A, M, Tn, P>,
    mtu_length: &Bound<'py, PyAny>,
    excitation: &[A::State],
    sample_interval: f64,
    initial_activation: f64,
    start_kind: &str,
    order: u8,
) -> PyResult<Bound<'py, PyDict>>
where
    A: UnitActivation<f64> + Sync,
    A::State: Send + Sync,
    M: UnitFiber<f64, Activation = A::State> + Sync,
    Tn: Tendon<f64> + Sync,
    P: PennationModel<f64> + Sync,
{
    let settings = FixedStep { order: step_order(order)?, ..FixedStep::default() };
    let start = start(start_kind, A::State::splat(initial_activation))?;
    let l = series("mtu_length", mtu_length)?;
    let l = contiguous(&l);
    let trial = MusculotendonTrial { mtu_length: &l, excitation, sample_interval, start };
    let out = py.detach(|| unit.simulate(&trial, &settings)).map_err(to_py)?;
    let d = PyDict::new(py);
    let count = A::State::COUNT;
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
        ("muscle_length", out.muscle_length),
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
    Ok(d)
}

/// A unit's Python class: the struct (the unit, its parameters, its tendon compliance) and
/// the methods every unit has — `simulate`, the `parameters` dict, pickling through the
/// constructor, `repr` — besides its constructor `new`. `keywords(&self, py)` (written per
/// class) gives the constructor's keyword arguments that rebuild it.
macro_rules! unit_class {
    ($(#[$doc:meta])* $class:ident, $unit:ty, $parameters:ty, $build:path, { $($new:tt)* }) => {
        $(#[$doc])*
        #[pyclass(module = "musculotendon._musculotendon", frozen)]
        pub(crate) struct $class {
            unit: $unit,
            parameters: $parameters,
            ignore_tendon_compliance: bool,
        }

        impl $class {
            /// The unit of `parameters` (the constructor's, and `read_osim`'s, one way in).
            pub(crate) fn from_parameters(parameters: $parameters, ignore_tendon_compliance: bool) -> PyResult<Self> {
                let unit = $build(&parameters)
                    .map_err(to_py)?
                    .with_tendon_compliance(compliance(ignore_tendon_compliance));
                Ok(Self { unit, parameters, ignore_tendon_compliance })
            }
        }

        #[pymethods]
        impl $class {
            $($new)*

            /// A trial from MTU length (m) and excitation (0–1) sampled every
            /// `sample_interval` s, from `initial_activation` at `start` ("equilibrium":
            /// the force balance solved at the first sample with the MTU velocity given to
            /// the fibre; "at_rest": the fibre at rest, as OpenSim's equilibrium muscles
            /// start), by the crate's implicit fixed-step integrator (the backward
            /// difference formula of `order` 1 or 2) at the data's rate, with the GIL
            /// released. A dict of arrays: activation, fiber_length (m), fiber_velocity
            /// (m/s), pennation (rad), muscle_length (m, along the tendon), tendon_length
            /// (m), tendon_velocity (m/s), tendon_force (N), fiber_force (N, along the
            /// fibre), fiber_power and tendon_power (W, positive doing work), residual
            /// (the force balance's, F_T/F_max) and evaluations (int, per sample).
            #[pyo3(signature = (*, mtu_length, excitation, sample_interval, initial_activation, start = "equilibrium", order = 2))]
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
                simulate(py, &self.unit, mtu_length, &e, sample_interval, initial_activation, start, order)
            }

            /// The constructor's keyword arguments (OpenSim's property names, SI), every
            /// parameter included.
            #[getter]
            fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
                self.keywords(py)
            }

            /// Whether the tendon is rigid (OpenSim's `ignore_tendon_compliance`).
            #[getter]
            fn ignore_tendon_compliance(&self) -> bool {
                self.ignore_tendon_compliance
            }

            /// Pickling (Dask tasks carry units): rebuilt through the validating constructor.
            fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
                reduce_with(slf.as_any(), None, slf.get().keywords(slf.py())?)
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
    musculotendon::musculotendon::DeGrooteUnit<f64>,
    DeGrooteParameters<f64>,
    MusculotendonUnit::de_groote,
    {
    #[new]
    #[pyo3(signature = (
        *, max_isometric_force, optimal_fiber_length, tendon_slack_length, pennation_angle_at_optimal = 0.0,
        max_contraction_velocity = 10.0, tendon_strain_at_one_norm_force = 0.049,
        passive_fiber_strain_at_one_norm_force = 0.6, active_force_width_scale = 1.0,
        activation_time_constant = 0.015, deactivation_time_constant = 0.060, activation_dynamics_smoothing = 0.1,
        ignore_tendon_compliance = false,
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
        Self::from_parameters(parameters, ignore_tendon_compliance)
    }
    }
}

impl DeGrooteUnit {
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
                ("tendon_strain_at_one_norm_force", p.tendon_strain_at_one_norm_force),
                ("passive_fiber_strain_at_one_norm_force", p.passive_fiber_strain_at_one_norm_force),
                ("active_force_width_scale", p.active_force_width_scale),
                ("activation_time_constant", p.activation_time_constant),
                ("deactivation_time_constant", p.deactivation_time_constant),
                ("activation_dynamics_smoothing", p.activation_dynamics_smoothing),
            ],
        )?;
        d.set_item("ignore_tendon_compliance", self.ignore_tendon_compliance)?;
        Ok(d)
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
    musculotendon::musculotendon::Millard2012Unit<f64>,
    Millard2012Parameters<f64>,
    MusculotendonUnit::millard2012,
    {
    #[new]
    #[pyo3(signature = (
        *, max_isometric_force, optimal_fiber_length, tendon_slack_length, pennation_angle_at_optimal = 0.0,
        max_contraction_velocity = 10.0, fiber_damping = 0.1, minimum_activation = 0.01,
        activation_time_constant = 0.01, deactivation_time_constant = 0.04, active_force_length = None,
        fiber_force_length = None, force_velocity = None, tendon_force_length = None,
        ignore_tendon_compliance = false,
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
        active_force_length: Option<Bound<'_, PyDict>>,
        fiber_force_length: Option<Bound<'_, PyDict>>,
        force_velocity: Option<Bound<'_, PyDict>>,
        tendon_force_length: Option<Bound<'_, PyDict>>,
        ignore_tendon_compliance: bool,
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
        };
        Self::from_parameters(parameters, ignore_tendon_compliance)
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
            ],
        )?;
        MillardCurves {
            active_force_length: p.active_force_length,
            fiber_force_length: p.fiber_force_length,
            force_velocity: p.force_velocity,
            tendon_force_length: p.tendon_force_length,
        }
        .write(py, &d)?;
        d.set_item("ignore_tendon_compliance", self.ignore_tendon_compliance)?;
        Ok(d)
    }
}

unit_class! {
    /// OpenSim's `Thelen2003Muscle` as a musculotendon unit: Thelen's fibre (Gaussian
    /// active curve, exponential passive curve, activation-dependent force-velocity
    /// relation), tendon, first-order activation and fixed-width pennation. Parameters are
    /// OpenSim's property names in snake case (`fmax_tendon_strain` is `FmaxTendonStrain`),
    /// in SI, as keywords; those left out take OpenSim 4.6's defaults.
    Thelen2003Unit,
    musculotendon::musculotendon::Thelen2003Unit<f64>,
    Thelen2003Parameters<f64>,
    MusculotendonUnit::thelen2003,
    {
    #[new]
    #[pyo3(signature = (
        *, max_isometric_force, optimal_fiber_length, tendon_slack_length, pennation_angle_at_optimal = 0.0,
        max_contraction_velocity = 10.0, fmax_tendon_strain = 0.04, fmax_muscle_strain = 0.6,
        kshape_active = 0.45, kshape_passive = 5.0, af = 0.25, flen = 1.4, fv_linear_extrap_threshold = 0.95,
        activation_time_constant = 0.015, deactivation_time_constant = 0.05, minimum_activation = 0.01,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        max_isometric_force: f64,
        optimal_fiber_length: f64,
        tendon_slack_length: f64,
        pennation_angle_at_optimal: f64,
        max_contraction_velocity: f64,
        fmax_tendon_strain: f64,
        fmax_muscle_strain: f64,
        kshape_active: f64,
        kshape_passive: f64,
        af: f64,
        flen: f64,
        fv_linear_extrap_threshold: f64,
        activation_time_constant: f64,
        deactivation_time_constant: f64,
        minimum_activation: f64,
    ) -> PyResult<Self> {
        let parameters = Thelen2003Parameters {
            max_isometric_force,
            optimal_fiber_length,
            tendon_slack_length,
            pennation_angle_at_optimal,
            max_contraction_velocity,
            fmax_tendon_strain,
            fmax_muscle_strain,
            kshape_active,
            kshape_passive,
            af,
            flen,
            fv_linear_extrap_threshold,
            activation_time_constant,
            deactivation_time_constant,
            minimum_activation,
        };
        // (OpenSim's Thelen2003Muscle has no rigid-tendon mode.)
        Self::from_parameters(parameters, false)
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
                ("fmax_tendon_strain", p.fmax_tendon_strain),
                ("fmax_muscle_strain", p.fmax_muscle_strain),
                ("kshape_active", p.kshape_active),
                ("kshape_passive", p.kshape_passive),
                ("af", p.af),
                ("flen", p.flen),
                ("fv_linear_extrap_threshold", p.fv_linear_extrap_threshold),
                ("activation_time_constant", p.activation_time_constant),
                ("deactivation_time_constant", p.deactivation_time_constant),
                ("minimum_activation", p.minimum_activation),
            ],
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
    #[pyo3(signature = (*, mtu_length, excitation, sample_interval, initial_activation, start = "equilibrium", order = 2))]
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
        simulate(py, &self.unit, mtu_length, &e, sample_interval, initial_activation, start, order)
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
        *, mtu_length, slow_excitation, fast_excitation, sample_interval, initial_activation, start = "equilibrium",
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
        simulate(py, &self.unit, mtu_length, &e, sample_interval, initial_activation, start, order)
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

/// Adds this module's functions and classes to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<DeGrooteUnit>()?;
    m.add_class::<Millard2012Unit>()?;
    m.add_class::<Thelen2003Unit>()?;
    m.add_class::<ThesisUnit>()?;
    m.add_class::<ThesisTwoElementUnit>()?;
    Ok(())
}
