//! Python bindings of `musculotendon` (the `musculotendon._musculotendon` extension
//! module; the Python package `musculotendon` re-exports it with docstrings and stubs).
//!
//! Conventions, as in the crate: SI units (m, s, N, rad), shortening velocity negative,
//! normalised quantities named so. Arrays are float64 numpy arrays; inputs are read in
//! place where they are contiguous (copied once otherwise), outputs are new arrays.
//! Long loops run with the GIL released. Errors carry the crate's message: bad input is
//! `ValueError`, a solver that did not converge is `RuntimeError`.

use musculotendon::batch::{OneElementBatch, OneElementKernel, TwoElementBatch, TwoElementKernel};
use musculotendon::force_length::{OttenForceLength, QuadraticPassiveForceLength};
use musculotendon::force_velocity::HillForceVelocity;
use musculotendon::geometry::{ConstantArea, ConstantVolume};
use musculotendon::muscle::{
    MuscleParameters, OneElementMuscle, OneElementTrial, TwoElementMuscle, TwoElementTrial,
};
use musculotendon::opensim::{
    DeGrooteActiveForceLength, DeGrooteForceVelocity, DeGrootePassiveForceLength, DeGrooteTendonCurve,
    MillardActiveForceLength, MillardActiveForceLengthParameters, MillardFiberForceLength,
    MillardForceVelocity, MillardTendonCurve,
};
use musculotendon::series::Boundary;
use musculotendon::tendon::PiecewiseLinearTendon;
use musculotendon::{Error, ForceLength, ForceVelocity, Tendon, TendonCurve};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::borrow::Cow;

/// The crate's error as the Python exception a caller expects: `RuntimeError` where a
/// solver or integrator did not converge, `ValueError` for everything the input decides.
fn to_py(error: Error) -> PyErr {
    let message = error.to_string();
    match error {
        Error::NoConvergence { .. }
        | Error::SolverNoConvergence { .. }
        | Error::MusculotendonNoConvergence { .. }
        | Error::IntegrationFailed { .. } => PyRuntimeError::new_err(message),
        _ => PyValueError::new_err(message),
    }
}

/// An input series: any array-like of numbers, as a one-dimensional float64 numpy array
/// (numpy.asarray converts lists and other dtypes; a float64 array passes as it is).
fn series<'py>(name: &str, value: &Bound<'py, PyAny>) -> PyResult<PyReadonlyArray1<'py, f64>> {
    if let Ok(array) = value.extract::<PyReadonlyArray1<'py, f64>>() {
        return Ok(array);
    }
    let py = value.py();
    let converted = py.import("numpy")?.call_method1("asarray", (value, "float64"))?;
    converted
        .extract::<PyReadonlyArray1<'py, f64>>()
        .map_err(|_| PyValueError::new_err(format!("`{name}` must be a one-dimensional array of numbers")))
}

/// The array's values as a slice: in place when contiguous, one copy otherwise. (While a
/// call runs with the GIL released, the caller must not write to its inputs from another
/// thread.)
fn contiguous<'a>(array: &'a PyReadonlyArray1<'_, f64>) -> Cow<'a, [f64]> {
    match array.as_slice() {
        Ok(slice) => Cow::Borrowed(slice),
        Err(_) => Cow::Owned(array.as_array().iter().copied().collect()),
    }
}

/// The float64 array of `n` values that `fill` writes with the GIL released: the caller's
/// `out` (numpy's convention: a contiguous, writeable float64 array of length `n`, reused
/// across calls to save the allocation) or a new one.
fn output<'py>(
    py: Python<'py>,
    n: usize,
    out: Option<Bound<'py, PyArray1<f64>>>,
    fill: impl FnOnce(&mut [f64]) -> musculotendon::Result<()> + Send,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let out = match out {
        Some(out) => out,
        None => PyArray1::<f64>::zeros(py, n, false),
    };
    {
        let mut write = out
            .try_readwrite()
            .map_err(|e| PyValueError::new_err(format!("`out` cannot be written: {e}")))?;
        let slice = write
            .as_slice_mut()
            .map_err(|_| PyValueError::new_err("`out` must be a contiguous float64 array"))?;
        if slice.len() != n {
            return Err(PyValueError::new_err(format!(
                "`out` has {} elements; the inputs have {n}",
                slice.len()
            )));
        }
        py.detach(|| fill(slice)).map_err(to_py)?;
    }
    Ok(out)
}

/// Series that must be as long as the first and finite (for the binding's scalar-API loops,
/// which the crate leaves unchecked): a `ValueError` naming the series and sample.
fn checked(named: &[(&str, &[f64])]) -> PyResult<()> {
    let n = named.first().map_or(0, |(_, v)| v.len());
    for (name, values) in named {
        if values.len() != n {
            return Err(PyValueError::new_err(format!(
                "series `{name}` has {} samples but `{}` has {n}",
                values.len(),
                named[0].0
            )));
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "sample {i} of `{name}` is not finite ({})",
                values[i]
            )));
        }
    }
    Ok(())
}

/// Applies `f` to every element of `x` with the GIL released.
fn map_array<'py>(
    name: &str,
    x: &Bound<'py, PyAny>,
    f: impl Fn(f64) -> f64 + Send + Sync,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let array = series(name, x)?;
    let input = contiguous(&array);
    output(x.py(), input.len(), None, |out| {
        for (o, &v) in out.iter_mut().zip(input.iter()) {
            *o = f(v);
        }
        Ok(())
    })
}

/// Otten's active force-length curve (Eq. 3-4), at normalised fascicle lengths l / l0.
#[pyfunction]
fn otten_force_length<'py>(normalized_length: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let curve = OttenForceLength::<f64>::thesis();
    map_array("normalized_length", normalized_length, move |l| curve.force(l))
}

/// The thesis's quadratic passive force-length curve (Eq. 3-5, 3-6), at l / l0.
#[pyfunction]
fn passive_force_length<'py>(normalized_length: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let curve = QuadraticPassiveForceLength::<f64>::thesis();
    map_array("normalized_length", normalized_length, move |l| curve.force(l))
}

/// Hill's force-velocity curve (Eq. 3-7, 3-8) of the thesis's `element` ("one", "slow" or
/// "fast"), at normalised velocities v / l0 (1/s, shortening negative).
#[pyfunction]
#[pyo3(signature = (normalized_velocity, *, element))]
fn hill_force_velocity<'py>(
    normalized_velocity: &Bound<'py, PyAny>,
    element: &str,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let curve = match element {
        "one" => HillForceVelocity::<f64>::one_element(),
        "slow" => HillForceVelocity::slow(),
        "fast" => HillForceVelocity::fast(),
        other => {
            return Err(PyValueError::new_err(format!(
                "element `{other}`: must be \"one\", \"slow\" or \"fast\""
            )));
        }
    };
    map_array("normalized_velocity", normalized_velocity, move |v| curve.force(v))
}

/// OpenSim's `DeGrooteFregly2016Muscle` active force-length multiplier at normalised fibre
/// lengths l / l_opt, with `active_force_width_scale` (OpenSim's property; default 1).
#[pyfunction]
#[pyo3(signature = (normalized_length, *, width_scale = 1.0))]
fn de_groote_active_force_length<'py>(
    normalized_length: &Bound<'py, PyAny>,
    width_scale: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let curve = DeGrooteActiveForceLength::<f64>::new(width_scale).map_err(to_py)?;
    map_array("normalized_length", normalized_length, move |l| curve.force(l))
}

/// OpenSim's `DeGrooteFregly2016Muscle` passive force multiplier at l / l_opt, with
/// `passive_fiber_strain_at_one_norm_force` (default 0.6).
#[pyfunction]
#[pyo3(signature = (normalized_length, *, strain_at_one_norm_force = 0.6))]
fn de_groote_passive_force_length<'py>(
    normalized_length: &Bound<'py, PyAny>,
    strain_at_one_norm_force: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let curve = DeGrootePassiveForceLength::<f64>::new(strain_at_one_norm_force).map_err(to_py)?;
    map_array("normalized_length", normalized_length, move |l| curve.force(l))
}

/// OpenSim's `DeGrooteFregly2016Muscle::calcForceVelocityMultiplier` at fibre velocities
/// over the maximum contraction velocity, v / v_max (shortening negative).
#[pyfunction]
fn de_groote_force_velocity<'py>(
    velocity_over_vmax: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let curve = DeGrooteForceVelocity::<f64>::default();
    map_array("velocity_over_vmax", velocity_over_vmax, move |v| curve.multiplier(v))
}

/// OpenSim's `DeGrooteFregly2016Muscle` tendon force multiplier at tendon lengths over the
/// slack length, with `tendon_strain_at_one_norm_force` (default 0.049).
#[pyfunction]
#[pyo3(signature = (normalized_tendon_length, *, strain_at_one_norm_force = 0.049))]
fn de_groote_tendon_force<'py>(
    normalized_tendon_length: &Bound<'py, PyAny>,
    strain_at_one_norm_force: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let curve = DeGrooteTendonCurve::<f64>::new(strain_at_one_norm_force).map_err(to_py)?;
    map_array("normalized_tendon_length", normalized_tendon_length, move |l| curve.normalized_force(l))
}

/// OpenSim's `ActiveForceLengthCurve` (Millard 2012) at l / l_opt, with its properties as
/// keywords (OpenSim 4.6's defaults).
#[pyfunction]
#[pyo3(signature = (
    normalized_length, *, min_norm_active_fiber_length = 0.4441, transition_norm_fiber_length = 0.73,
    max_norm_active_fiber_length = 1.8123, shallow_ascending_slope = 0.8616, minimum_value = 0.1,
))]
fn millard_active_force_length<'py>(
    normalized_length: &Bound<'py, PyAny>,
    min_norm_active_fiber_length: f64,
    transition_norm_fiber_length: f64,
    max_norm_active_fiber_length: f64,
    shallow_ascending_slope: f64,
    minimum_value: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let curve = MillardActiveForceLength::new(&MillardActiveForceLengthParameters {
        min_norm_active_fiber_length,
        transition_norm_fiber_length,
        max_norm_active_fiber_length,
        shallow_ascending_slope,
        minimum_value,
    })
    .map_err(to_py)?;
    map_array("normalized_length", normalized_length, move |l| curve.force(l))
}

/// OpenSim's `FiberForceLengthCurve` (Millard 2012, defaults) at l / l_opt.
#[pyfunction]
fn millard_fiber_force_length<'py>(
    normalized_length: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let curve = MillardFiberForceLength::<f64>::default();
    map_array("normalized_length", normalized_length, move |l| curve.force(l))
}

/// OpenSim's `ForceVelocityCurve` (Millard 2012, defaults) at v / v_max (shortening negative).
#[pyfunction]
fn millard_force_velocity<'py>(
    velocity_over_vmax: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let curve = MillardForceVelocity::<f64>::default();
    map_array("velocity_over_vmax", velocity_over_vmax, move |v| curve.multiplier_and_derivative(v).0)
}

/// OpenSim's `TendonForceLengthCurve` (Millard 2012, defaults) at l_T / l_slack.
#[pyfunction]
fn millard_tendon_force_length<'py>(
    normalized_tendon_length: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let curve = MillardTendonCurve::<f64>::default();
    map_array("normalized_tendon_length", normalized_tendon_length, move |l| curve.normalized_force(l))
}

/// r² of `predicted` against `reference` (squared Pearson correlation, 3.2.6).
#[pyfunction]
#[pyo3(signature = (*, predicted, reference))]
fn r_squared(predicted: &Bound<'_, PyAny>, reference: &Bound<'_, PyAny>) -> PyResult<f64> {
    let (p, r) = (series("predicted", predicted)?, series("reference", reference)?);
    musculotendon::validation::r_squared(&contiguous(&p), &contiguous(&r)).map_err(to_py)
}

/// Root-mean-square error of `predicted` against `reference`, in their unit (3.2.6).
#[pyfunction]
#[pyo3(signature = (*, predicted, reference))]
fn rmse(predicted: &Bound<'_, PyAny>, reference: &Bound<'_, PyAny>) -> PyResult<f64> {
    let (p, r) = (series("predicted", predicted)?, series("reference", reference)?);
    musculotendon::validation::rmse(&contiguous(&p), &contiguous(&r)).map_err(to_py)
}

/// The two numbers a thesis muscle is built from (keywords of both muscles' constructors).
fn thesis_parameters(
    max_isometric_force: f64,
    fascicle_slack_length: f64,
) -> PyResult<MuscleParameters<f64>> {
    MuscleParameters::from_fascicle_slack_length(max_isometric_force, fascicle_slack_length).map_err(to_py)
}

/// A thesis muscle's constructor keywords, for `__reduce__`.
fn parameter_fields(p: &MuscleParameters<f64>) -> [(&'static str, f64); 2] {
    [("max_isometric_force", p.max_isometric_force()), ("fascicle_slack_length", p.normalizing_length())]
}

/// A thesis muscle's `repr`.
fn muscle_repr(class: &str, p: &MuscleParameters<f64>) -> String {
    format!(
        "{class}(max_isometric_force={}, fascicle_slack_length={})",
        p.max_isometric_force(),
        p.normalizing_length()
    )
}

/// A thesis muscle's Python class: the struct (its prepared kernel and parameters) and its
/// methods, the constructor from F_max and l0 (keywords, so they cannot be swapped), their
/// getters, pickling through the constructor and `repr`, besides the methods `extra`.
macro_rules! thesis_muscle {
    ($(#[$doc:meta])* $class:ident, $kernel:ty, $muscle:ident, { $($extra:tt)* }) => {
        $(#[$doc])*
        #[pyclass(module = "musculotendon._musculotendon", frozen)]
        struct $class {
            kernel: $kernel,
            parameters: MuscleParameters<f64>,
        }

        #[pymethods]
        impl $class {
            /// F_max in N, the fascicle slack length l0 in m (keywords).
            #[new]
            #[pyo3(signature = (*, max_isometric_force, fascicle_slack_length))]
            fn new(max_isometric_force: f64, fascicle_slack_length: f64) -> PyResult<Self> {
                let parameters = thesis_parameters(max_isometric_force, fascicle_slack_length)?;
                Ok(Self { kernel: $muscle::thesis(parameters).batch_kernel(), parameters })
            }

            /// F_max, N.
            #[getter]
            fn max_isometric_force(&self) -> f64 {
                self.parameters.max_isometric_force()
            }

            /// The fascicle slack length l0, m.
            #[getter]
            fn fascicle_slack_length(&self) -> f64 {
                self.parameters.normalizing_length()
            }

            /// Pickling (Dask tasks carry muscles): rebuilt from F_max and l0 by
            /// `musculotendon._rebuild(cls, kwargs)`, through the validating constructor.
            fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
                reduce(slf.as_any(), &parameter_fields(&slf.get().parameters))
            }

            fn __repr__(&self) -> String {
                muscle_repr(stringify!($class), &self.parameters)
            }

            $($extra)*
        }
    };
}

thesis_muscle! {
    /// The thesis's one-element Hill muscle (Eq. 3-1): Otten's active curve, the quadratic
    /// passive curve and the one-element force-velocity curve, scaled by F_max and the
    /// fascicle slack length l0.
    OneElementThesisMuscle,
    OneElementKernel<f64>,
    OneElementMuscle,
    {

    /// Muscle force (N) along the tendon at each state (fascicle length m, velocity m/s,
    /// pennation rad, activation 0–1), by the crate's prepared batch kernel (Otten's curve
    /// tabulated once per muscle) with the GIL released.
    /// `out`, where given, is a float64 array of the states' length that receives the
    /// forces (and is returned), so repeated calls need not allocate.
    #[pyo3(signature = (*, fascicle_length, fascicle_velocity, pennation, activation, out = None))]
    #[allow(clippy::too_many_arguments)]
    fn force<'py>(
        &self,
        py: Python<'py>,
        fascicle_length: &Bound<'py, PyAny>,
        fascicle_velocity: &Bound<'py, PyAny>,
        pennation: &Bound<'py, PyAny>,
        activation: &Bound<'py, PyAny>,
        out: Option<Bound<'py, PyArray1<f64>>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let arrays = [
            series("fascicle_length", fascicle_length)?,
            series("fascicle_velocity", fascicle_velocity)?,
            series("pennation", pennation)?,
            series("activation", activation)?,
        ];
        let [l, v, b, a] = [0, 1, 2, 3].map(|k| contiguous(&arrays[k]));
        let batch =
            OneElementBatch { fascicle_length: &l, fascicle_velocity: &v, pennation: &b, activation: &a };
        let muscle = &self.kernel;
        output(py, l.len(), out, |out| muscle.force_into(&batch, out))
    }

    /// Muscle force (N) over a trial sampled every `sample_interval` s: fascicle length (m),
    /// pennation (rad) and activation (0–1), the fascicle velocity by central differences
    /// (periodic, as over a crank cycle, where `periodic`; one-sided at the ends otherwise).
    #[pyo3(signature = (*, fascicle_length, pennation, activation, sample_interval, periodic = true))]
    fn force_trial<'py>(
        &self,
        py: Python<'py>,
        fascicle_length: &Bound<'py, PyAny>,
        pennation: &Bound<'py, PyAny>,
        activation: &Bound<'py, PyAny>,
        sample_interval: f64,
        periodic: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let arrays = [
            series("fascicle_length", fascicle_length)?,
            series("pennation", pennation)?,
            series("activation", activation)?,
        ];
        let [l, b, a] = [0, 1, 2].map(|k| contiguous(&arrays[k]));
        let trial = OneElementTrial {
            fascicle_length: &l,
            pennation: &b,
            activation: &a,
            sample_interval,
            boundary: boundary(periodic),
        };
        let muscle = self.kernel.muscle();
        output(py, l.len(), None, |out| muscle.force_series_into(&trial, out))
    }

    }
}

thesis_muscle! {
    /// The thesis's two-element (slow/fast) Hill muscle (Eq. 3-2): the slow and fast
    /// elements' force-velocity curves weighted by their activations, the fast one scaled by
    /// c1 = 2.
    TwoElementThesisMuscle,
    TwoElementKernel<f64>,
    TwoElementMuscle,
    {

    /// Muscle force (N) along the tendon at each state (fascicle length m, velocity m/s,
    /// pennation rad, slow and fast activations 0–1), by the crate's prepared kernel with
    /// the GIL released; `out` as for the one-element muscle.
    #[pyo3(signature = (*, fascicle_length, fascicle_velocity, pennation, slow_activation, fast_activation, out = None))]
    #[allow(clippy::too_many_arguments)]
    fn force<'py>(
        &self,
        py: Python<'py>,
        fascicle_length: &Bound<'py, PyAny>,
        fascicle_velocity: &Bound<'py, PyAny>,
        pennation: &Bound<'py, PyAny>,
        slow_activation: &Bound<'py, PyAny>,
        fast_activation: &Bound<'py, PyAny>,
        out: Option<Bound<'py, PyArray1<f64>>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let arrays = [
            series("fascicle_length", fascicle_length)?,
            series("fascicle_velocity", fascicle_velocity)?,
            series("pennation", pennation)?,
            series("slow_activation", slow_activation)?,
            series("fast_activation", fast_activation)?,
        ];
        let [l, v, b, slow, fast] = [0, 1, 2, 3, 4].map(|k| contiguous(&arrays[k]));
        let batch = TwoElementBatch {
            fascicle_length: &l,
            fascicle_velocity: &v,
            pennation: &b,
            slow_activation: &slow,
            fast_activation: &fast,
        };
        let muscle = &self.kernel;
        output(py, l.len(), out, |out| muscle.force_into(&batch, out))
    }

    /// Muscle force (N) over a trial, as the one-element muscle's `force_trial`, with slow
    /// and fast activations.
    #[pyo3(signature = (*, fascicle_length, pennation, slow_activation, fast_activation, sample_interval, periodic = true))]
    #[allow(clippy::too_many_arguments)]
    fn force_trial<'py>(
        &self,
        py: Python<'py>,
        fascicle_length: &Bound<'py, PyAny>,
        pennation: &Bound<'py, PyAny>,
        slow_activation: &Bound<'py, PyAny>,
        fast_activation: &Bound<'py, PyAny>,
        sample_interval: f64,
        periodic: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let arrays = [
            series("fascicle_length", fascicle_length)?,
            series("pennation", pennation)?,
            series("slow_activation", slow_activation)?,
            series("fast_activation", fast_activation)?,
        ];
        let [l, b, slow, fast] = [0, 1, 2, 3].map(|k| contiguous(&arrays[k]));
        let trial = TwoElementTrial {
            fascicle_length: &l,
            pennation: &b,
            slow_activation: &slow,
            fast_activation: &fast,
            sample_interval,
            boundary: boundary(periodic),
        };
        let muscle = self.kernel.muscle();
        output(py, l.len(), None, |out| muscle.force_series_into(&trial, out))
    }

    }
}

/// What `__reduce__` returns: `musculotendon._rebuild(cls, kwargs)`, which calls the
/// validating constructor with the keywords `fields` names.
type Reduced<'py> = (Bound<'py, PyAny>, (Bound<'py, PyAny>, Bound<'py, pyo3::types::PyDict>));

/// `__reduce__` of an object rebuilt from the keyword arguments `fields`.
fn reduce<'py>(slf: &Bound<'py, PyAny>, fields: &[(&str, f64)]) -> PyResult<Reduced<'py>> {
    reduce_by(slf, None, fields)
}

/// `__reduce__` of an object rebuilt by its class's static method `method` (or the class
/// itself) from the keyword arguments `fields`: `musculotendon._rebuild(callable, kwargs)`.
fn reduce_by<'py>(
    slf: &Bound<'py, PyAny>,
    method: Option<&str>,
    fields: &[(&str, f64)],
) -> PyResult<Reduced<'py>> {
    let py = slf.py();
    let kwargs = pyo3::types::PyDict::new(py);
    for (name, value) in fields {
        kwargs.set_item(name, value)?;
    }
    let callable = match method {
        Some(name) => slf.get_type().getattr(name)?,
        None => slf.get_type().into_any(),
    };
    let rebuild = py.import("musculotendon")?.getattr("_rebuild")?;
    Ok((rebuild, (callable, kwargs)))
}

/// Zajac's first-order activation dynamics (Eq. 3-10): a time constant τ (s) and the
/// ratio β = τ / τ_deactivation; the thesis's elements are `slow()`, `fast()`, `total()`
/// (Table 3-3).
#[pyclass(module = "musculotendon._musculotendon", frozen)]
struct ZajacActivation {
    dynamics: musculotendon::activation::ZajacActivation<f64>,
}

#[pymethods]
impl ZajacActivation {
    /// τ in s, β in (0, 1] (keywords).
    #[new]
    #[pyo3(signature = (*, time_constant, deactivation_ratio))]
    fn new(time_constant: f64, deactivation_ratio: f64) -> PyResult<Self> {
        let dynamics = musculotendon::activation::ZajacActivation::new(time_constant, deactivation_ratio)
            .map_err(to_py)?;
        Ok(Self { dynamics })
    }

    /// The slow element of Table 3-3 (τ 45 ms).
    #[staticmethod]
    fn slow() -> Self {
        Self { dynamics: musculotendon::activation::ZajacActivation::slow() }
    }

    /// The fast element of Table 3-3 (τ 25 ms).
    #[staticmethod]
    fn fast() -> Self {
        Self { dynamics: musculotendon::activation::ZajacActivation::fast() }
    }

    /// The one-element (total) dynamics of Table 3-3 (τ 35 ms).
    #[staticmethod]
    fn total() -> Self {
        Self { dynamics: musculotendon::activation::ZajacActivation::total() }
    }

    /// τ, s.
    #[getter]
    fn time_constant(&self) -> f64 {
        self.dynamics.time_constant()
    }

    /// β = τ / τ_deactivation.
    #[getter]
    fn deactivation_ratio(&self) -> f64 {
        self.dynamics.deactivation_ratio()
    }

    /// Activation (0–1) from an excitation series (0–1) sampled every `sample_interval`
    /// seconds, from `initial_activation`, with the GIL released.
    #[pyo3(signature = (excitation, *, sample_interval, initial_activation = 0.0, out = None))]
    fn activation<'py>(
        &self,
        py: Python<'py>,
        excitation: &Bound<'py, PyAny>,
        sample_interval: f64,
        initial_activation: f64,
        out: Option<Bound<'py, PyArray1<f64>>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let array = series("excitation", excitation)?;
        let e = contiguous(&array);
        let dynamics = &self.dynamics;
        output(py, e.len(), out, |out| {
            musculotendon::activation::activation_from_excitation_into(
                dynamics,
                &e,
                sample_interval,
                initial_activation,
                out,
            )
        })
    }

    /// Pickling: rebuilt from τ and β through the validating constructor.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let this = slf.get();
        reduce(
            slf.as_any(),
            &[("time_constant", this.time_constant()), ("deactivation_ratio", this.deactivation_ratio())],
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "ZajacActivation(time_constant={}, deactivation_ratio={})",
            self.time_constant(),
            self.deactivation_ratio()
        )
    }
}

/// OpenSim's `DeGrooteFregly2016Muscle` as a musculotendon unit (activation, fibre,
/// fixed-width pennation and compliant tendon in series), driven by MTU length and
/// excitation. Parameters are OpenSim's property names, in SI, as keywords; those left out
/// take OpenSim's defaults.
#[pyclass(module = "musculotendon._musculotendon", frozen)]
struct DeGrooteUnit {
    unit: musculotendon::musculotendon::DeGrooteUnit<f64>,
    parameters: musculotendon::musculotendon::DeGrooteParameters<f64>,
}

#[pymethods]
impl DeGrooteUnit {
    #[new]
    #[pyo3(signature = (
        *, max_isometric_force, optimal_fiber_length, tendon_slack_length, pennation_angle_at_optimal = 0.0,
        max_contraction_velocity = 10.0, tendon_strain_at_one_norm_force = 0.049,
        passive_fiber_strain_at_one_norm_force = 0.6, active_force_width_scale = 1.0,
        activation_time_constant = 0.015, deactivation_time_constant = 0.060, activation_dynamics_smoothing = 0.1,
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
    ) -> PyResult<Self> {
        let parameters = musculotendon::musculotendon::DeGrooteParameters {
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
        let unit = musculotendon::musculotendon::MusculotendonUnit::de_groote(&parameters).map_err(to_py)?;
        Ok(Self { unit, parameters })
    }

    /// A trial from MTU length (m) and excitation (0–1) sampled every `sample_interval` s,
    /// starting at equilibrium with `initial_activation`, by the crate's implicit
    /// fixed-step integrator (BDF2) at the data's rate, with the GIL released. A dict of
    /// arrays: activation, fiber_length (m), fiber_velocity (m/s), pennation (rad),
    /// tendon_length (m), tendon_force (N), fiber_force (N).
    #[pyo3(signature = (*, mtu_length, excitation, sample_interval, initial_activation))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        mtu_length: &Bound<'py, PyAny>,
        excitation: &Bound<'py, PyAny>,
        sample_interval: f64,
        initial_activation: f64,
    ) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        use musculotendon::musculotendon::{FixedStep, MusculotendonTrial, Start};
        let (l, e) = (series("mtu_length", mtu_length)?, series("excitation", excitation)?);
        let (l, e) = (contiguous(&l), contiguous(&e));
        let unit = &self.unit;
        let out = py
            .detach(|| {
                unit.simulate(
                    &MusculotendonTrial {
                        mtu_length: &l,
                        excitation: &e,
                        sample_interval,
                        start: Start::Equilibrium { activation: initial_activation },
                    },
                    &FixedStep::default(),
                )
            })
            .map_err(to_py)?;
        let d = pyo3::types::PyDict::new(py);
        for (name, values) in [
            ("activation", out.activation),
            ("fiber_length", out.fiber_length),
            ("fiber_velocity", out.fiber_velocity),
            ("pennation", out.pennation),
            ("tendon_length", out.tendon_length),
            ("tendon_force", out.tendon_force),
            ("fiber_force", out.fiber_force),
        ] {
            d.set_item(name, PyArray1::from_vec(py, values))?;
        }
        Ok(d)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let p = &slf.get().parameters;
        reduce(
            slf.as_any(),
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

    fn __repr__(&self) -> String {
        let p = &self.parameters;
        format!(
            "DeGrooteUnit(max_isometric_force={}, optimal_fiber_length={}, tendon_slack_length={}, ...)",
            p.max_isometric_force, p.optimal_fiber_length, p.tendon_slack_length
        )
    }
}

/// A geometric pennation model of chapter 4 (Eq. 4-1 to 4-12): `constant_thickness()`
/// (1D), `constant_area(compliance)` (2D) or `constant_volume(compliance, shape_factor)`
/// (3D), with the aponeurosis compliance C_apo and the shape factor n.
#[pyclass(module = "musculotendon._musculotendon", frozen)]
struct PennationModel {
    model: GeometryModel,
}

enum GeometryModel {
    Thickness,
    Area(f64),
    Volume(f64, f64),
}

#[pymethods]
impl PennationModel {
    /// The 1D model: constant muscle thickness (Eq. 4-1 to 4-3).
    #[staticmethod]
    fn constant_thickness() -> Self {
        Self { model: GeometryModel::Thickness }
    }

    /// The 2D model: constant fascicle-plane area with aponeurosis compliance C_apo (Eq. 4-4 to 4-7).
    #[staticmethod]
    #[pyo3(signature = (*, compliance))]
    fn constant_area(compliance: f64) -> PyResult<Self> {
        ConstantArea::new(compliance).map_err(to_py)?;
        Ok(Self { model: GeometryModel::Area(compliance) })
    }

    /// The 3D model: constant volume with C_apo and the shape factor n (Eq. 4-8 to 4-12).
    #[staticmethod]
    #[pyo3(signature = (*, compliance, shape_factor))]
    fn constant_volume(compliance: f64, shape_factor: f64) -> PyResult<Self> {
        ConstantVolume::new(compliance, shape_factor).map_err(to_py)?;
        Ok(Self { model: GeometryModel::Volume(compliance, shape_factor) })
    }

    /// Fascicle length and pennation over a trial (`geometry::solve_trial`): belly length
    /// (m) and activation (0–1) every `sample_interval` s, the initial state (l_f,i in m,
    /// β_i in rad) at sample `start`, the force from `muscle` (a thesis one-element muscle).
    /// `periodic` for one crank cycle (the run starts at `start` and wraps); `initial_load`
    /// "fascicle_force" (an initial state read off an active trial) or "unloaded". A dict of
    /// arrays: fascicle_length (m), pennation (rad), fascicle_velocity (m/s),
    /// aponeurosis_length (m), muscle_thickness (m), force_along_line_of_action (N).
    #[pyo3(signature = (
        muscle, *, belly_length, activation, sample_interval, start, initial_fascicle_length, initial_pennation,
        periodic = true, initial_load = "fascicle_force",
    ))]
    #[allow(clippy::too_many_arguments)]
    fn solve_trial<'py>(
        &self,
        py: Python<'py>,
        muscle: &OneElementThesisMuscle,
        belly_length: &Bound<'py, PyAny>,
        activation: &Bound<'py, PyAny>,
        sample_interval: f64,
        start: usize,
        initial_fascicle_length: f64,
        initial_pennation: f64,
        periodic: bool,
        initial_load: &str,
    ) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        use musculotendon::geometry::{
            ConstantThickness, GeometryTrial, InitialLoad, SolverSettings, solve_trial,
        };
        let initial_load = match initial_load {
            "fascicle_force" => InitialLoad::FascicleForce,
            "unloaded" => InitialLoad::Unloaded,
            other => {
                return Err(PyValueError::new_err(format!(
                    "initial_load `{other}`: must be \"fascicle_force\" or \"unloaded\""
                )));
            }
        };
        let (l, a) = (series("belly_length", belly_length)?, series("activation", activation)?);
        let (l, a) = (contiguous(&l), contiguous(&a));
        let trial = GeometryTrial {
            belly_length: &l,
            activation: &a,
            sample_interval,
            boundary: boundary(periodic),
            start,
            initial_fascicle_length,
            initial_pennation,
            initial_load,
        };
        let force = muscle.kernel.muscle();
        let settings = SolverSettings::default();
        let out = py
            .detach(|| match self.model {
                GeometryModel::Thickness => solve_trial(&ConstantThickness, force, &trial, &settings),
                GeometryModel::Area(c) => solve_trial(&ConstantArea::new(c)?, force, &trial, &settings),
                GeometryModel::Volume(c, n) => {
                    solve_trial(&ConstantVolume::new(c, n)?, force, &trial, &settings)
                }
            })
            .map_err(to_py)?;
        let d = pyo3::types::PyDict::new(py);
        for (name, values) in [
            ("fascicle_length", out.fascicle_length),
            ("pennation", out.pennation),
            ("fascicle_velocity", out.fascicle_velocity),
            ("aponeurosis_length", out.aponeurosis_length),
            ("muscle_thickness", out.muscle_thickness),
            ("force_along_line_of_action", out.force_along_line_of_action),
        ] {
            d.set_item(name, PyArray1::from_vec(py, values))?;
        }
        Ok(d)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        match slf.get().model {
            GeometryModel::Thickness => reduce_by(slf.as_any(), Some("constant_thickness"), &[]),
            GeometryModel::Area(c) => reduce_by(slf.as_any(), Some("constant_area"), &[("compliance", c)]),
            GeometryModel::Volume(c, n) => {
                reduce_by(slf.as_any(), Some("constant_volume"), &[("compliance", c), ("shape_factor", n)])
            }
        }
    }

    fn __repr__(&self) -> String {
        match self.model {
            GeometryModel::Thickness => "PennationModel.constant_thickness()".into(),
            GeometryModel::Area(c) => format!("PennationModel.constant_area(compliance={c})"),
            GeometryModel::Volume(c, n) => {
                format!("PennationModel.constant_volume(compliance={c}, shape_factor={n})")
            }
        }
    }
}

/// MuJoCo's muscle (`mju_muscleGain`, `mju_muscleBias`): `prm` is MuJoCo's nine
/// `gainprm` (range, force, scale, lmin, lmax, vmax, fpmax, fvmax; MuJoCo's defaults when
/// left out), `lengthrange` the actuator's length range (m) and `acc0` MuJoCo's `acc0`
/// (which sets the force when `prm`'s force is −1).
#[pyclass(module = "musculotendon._musculotendon", frozen)]
struct MujocoMuscle {
    muscle: musculotendon::mujoco::MujocoMuscle<f64>,
    prm: [f64; 9],
    lengthrange: [f64; 2],
    acc0: f64,
}

#[pymethods]
impl MujocoMuscle {
    #[new]
    #[pyo3(signature = (*, lengthrange, acc0, prm = None))]
    fn new(lengthrange: [f64; 2], acc0: f64, prm: Option<[f64; 9]>) -> PyResult<Self> {
        let prm = prm.unwrap_or(musculotendon::mujoco::MujocoMuscle::<f64>::DEFAULT_PRM);
        let muscle = musculotendon::mujoco::MujocoMuscle::new(prm, lengthrange, acc0).map_err(to_py)?;
        Ok(Self { muscle, prm, lengthrange, acc0 })
    }

    /// The actuator force gain · activation + bias (N, negative pulling, as MuJoCo's) at
    /// actuator lengths (m), velocities (m/s) and activations (0–1), with the GIL released.
    #[pyo3(signature = (*, length, velocity, activation, out = None))]
    fn actuator_force<'py>(
        &self,
        py: Python<'py>,
        length: &Bound<'py, PyAny>,
        velocity: &Bound<'py, PyAny>,
        activation: &Bound<'py, PyAny>,
        out: Option<Bound<'py, PyArray1<f64>>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let arrays =
            [series("length", length)?, series("velocity", velocity)?, series("activation", activation)?];
        let [l, v, a] = [0, 1, 2].map(|k| contiguous(&arrays[k]));
        checked(&[("length", &l), ("velocity", &v), ("activation", &a)])?;
        let muscle = &self.muscle;
        output(py, l.len(), out, |out| {
            for (k, o) in out.iter_mut().enumerate() {
                *o = muscle.actuator_force(l[k], v[k], a[k]);
            }
            Ok(())
        })
    }

    /// MuJoCo's `mju_muscleGain` at actuator lengths (m) and velocities (m/s).
    #[pyo3(signature = (*, length, velocity))]
    fn gain<'py>(
        &self,
        py: Python<'py>,
        length: &Bound<'py, PyAny>,
        velocity: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let arrays = [series("length", length)?, series("velocity", velocity)?];
        let [l, v] = [0, 1].map(|k| contiguous(&arrays[k]));
        checked(&[("length", &l), ("velocity", &v)])?;
        let muscle = &self.muscle;
        output(py, l.len(), None, |out| {
            for (k, o) in out.iter_mut().enumerate() {
                *o = muscle.gain(l[k], v[k]);
            }
            Ok(())
        })
    }

    /// MuJoCo's `mju_muscleBias` at actuator lengths (m).
    fn bias<'py>(&self, length: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let array = series("length", length)?;
        let l = contiguous(&array);
        checked(&[("length", &l)])?;
        let muscle = &self.muscle;
        output(length.py(), l.len(), None, |out| {
            for (o, &x) in out.iter_mut().zip(l.iter()) {
                *o = muscle.bias(x);
            }
            Ok(())
        })
    }

    /// Pickling: rebuilt from prm, lengthrange and acc0 through the validating constructor.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let this = slf.get();
        let (rebuild, (class, kwargs)) = reduce(slf.as_any(), &[("acc0", this.acc0)])?;
        kwargs.set_item("prm", this.prm.to_vec())?;
        kwargs.set_item("lengthrange", this.lengthrange.to_vec())?;
        Ok((rebuild, (class, kwargs)))
    }
}

/// Periodic (a crank cycle) or one-sided differences at the ends.
fn boundary(periodic: bool) -> Boundary {
    if periodic { Boundary::Periodic } else { Boundary::Open }
}

/// The thesis's tendon (Eq. 2-1, 3-11): a toe region then a linear region of stiffness
/// `stiffness` (N/m) from the slack length `slack_length` (m), the toe as in Table 2-1.
#[pyclass(module = "musculotendon._musculotendon", frozen)]
struct ThesisTendon {
    tendon: PiecewiseLinearTendon<f64>,
}

#[pymethods]
impl ThesisTendon {
    /// Slack length in m, linear stiffness in N/m (keywords).
    #[new]
    #[pyo3(signature = (*, slack_length, stiffness))]
    fn new(slack_length: f64, stiffness: f64) -> PyResult<Self> {
        Ok(Self { tendon: PiecewiseLinearTendon::with_thesis_toe(slack_length, stiffness).map_err(to_py)? })
    }

    /// Slack length, m.
    #[getter]
    fn slack_length(&self) -> f64 {
        self.tendon.slack_length()
    }

    /// Linear-region stiffness, N/m.
    #[getter]
    fn stiffness(&self) -> f64 {
        self.tendon.linear_stiffness()
    }

    /// Tendon force (N) at tendon lengths (m) (`achilles::scaled_tendon_force`, which checks
    /// every length), with the GIL released.
    fn force<'py>(&self, tendon_length: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let py = tendon_length.py();
        let array = series("tendon_length", tendon_length)?;
        let lengths = contiguous(&array);
        let tendon = &self.tendon;
        let force = py
            .detach(|| musculotendon::achilles::scaled_tendon_force(tendon, &lengths, 1.0))
            .map_err(to_py)?;
        Ok(PyArray1::from_vec(py, force))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let this = slf.get();
        reduce(slf.as_any(), &[("slack_length", this.slack_length()), ("stiffness", this.stiffness())])
    }

    fn __repr__(&self) -> String {
        format!("ThesisTendon(slack_length={}, stiffness={})", self.slack_length(), self.stiffness())
    }
}

/// The AT slack length (m): the mean tendon length at `crank_angle_deg` (310° in the
/// thesis, 2.2.3) over every pass of the crank through it.
#[pyfunction]
#[pyo3(signature = (*, crank_angle, tendon_length, crank_angle_deg = 310.0))]
fn slack_length_from_cycling(
    crank_angle: &Bound<'_, PyAny>,
    tendon_length: &Bound<'_, PyAny>,
    crank_angle_deg: f64,
) -> PyResult<f64> {
    let (c, l) = (series("crank_angle", crank_angle)?, series("tendon_length", tendon_length)?);
    musculotendon::achilles::slack_length_from_cycling(
        &contiguous(&c),
        &contiguous(&l),
        crank_angle_deg.to_radians(),
    )
    .map_err(to_py)
}

/// One synthetic chapter 3 trial (`musculotendon::synthetic::generate`): Table 3-1's
/// subject `subject` (1–16), muscle "LG" or "MG", a pedalling condition, the lab's
/// thesis-like noise (or "none"), seeded. A dict of numpy arrays (SI) and scalars.
#[pyfunction]
#[pyo3(signature = (*, subject, muscle, cadence_rpm, crank_torque, seed, noise = "thesis_like"))]
fn synthetic_trial<'py>(
    py: Python<'py>,
    subject: usize,
    muscle: &str,
    cadence_rpm: f64,
    crank_torque: f64,
    seed: u64,
    noise: &str,
) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    use musculotendon::synthetic::{LabSettings, Muscle, Noise, generate};
    let table = &musculotendon::thesis::TABLE_3_1;
    let who = subject.checked_sub(1).and_then(|i| table.get(i)).ok_or_else(|| {
        PyValueError::new_err(format!(
            "subject {subject}: Table 3-1 numbers its subjects 1 to {}",
            table.len()
        ))
    })?;
    let muscle = match muscle {
        "LG" => Muscle::LateralGastrocnemius,
        "MG" => Muscle::MedialGastrocnemius,
        other => return Err(PyValueError::new_err(format!("muscle `{other}`: must be \"LG\" or \"MG\""))),
    };
    let noise = match noise {
        "thesis_like" => Noise::thesis_like(),
        "none" => Noise::none(),
        other => {
            return Err(PyValueError::new_err(format!(
                "noise `{other}`: must be \"thesis_like\" or \"none\""
            )));
        }
    };
    let condition = musculotendon::thesis::PedallingCondition { cadence_rpm, crank_torque, power: None };
    let settings = LabSettings { noise, seed, ..LabSettings::default() };
    let t = py.detach(|| generate(who, muscle, &condition, &settings)).map_err(to_py)?;
    let d = pyo3::types::PyDict::new(py);
    d.set_item("sample_interval", t.sample_interval)?;
    d.set_item("max_isometric_force", t.parameters.max_isometric_force())?;
    d.set_item("fascicle_slack_length", t.parameters.normalizing_length())?;
    d.set_item("measured_tendon_stiffness", t.measured_tendon_stiffness)?;
    let arrays: [(&str, Vec<f64>); 15] = [
        ("activation_slow", t.activation.slow),
        ("activation_fast", t.activation.fast),
        ("activation_total", t.activation.total),
        ("crank_angle", t.crank_angle),
        ("force", t.force),
        ("measured_fascicle_length", t.measured_fascicle_length),
        ("measured_pennation", t.measured_pennation),
        ("measured_tendon_length", t.measured_tendon_length),
        ("measured_activation_slow", t.measured_activation.slow),
        ("measured_activation_fast", t.measured_activation.fast),
        ("measured_activation_total", t.measured_activation.total),
        ("fascicle_length", t.fascicle_length),
        ("pennation", t.pennation),
        ("tendon_length", t.tendon_length),
        ("belly_length", t.belly_length),
    ];
    for (name, values) in arrays {
        d.set_item(name, PyArray1::from_vec(py, values))?;
    }
    Ok(d)
}

/// The scale of slow + fast activation (3.2.4): the peak total activation of a reference
/// (maximum-effort) trial over its peak slow + fast, so that the two-element model's
/// activations sum to the one-element model's.
#[pyfunction]
#[pyo3(signature = (*, slow, fast, total))]
fn summed_activation_scale(
    slow: &Bound<'_, PyAny>,
    fast: &Bound<'_, PyAny>,
    total: &Bound<'_, PyAny>,
) -> PyResult<f64> {
    let (s, f, t) = (series("slow", slow)?, series("fast", fast)?, series("total", total)?);
    musculotendon::activation::summed_activation_scale(&contiguous(&s), &contiguous(&f), &contiguous(&t))
        .map_err(to_py)
}

/// The thesis's EMG wavelet intensity analysis (3.2.4; von Tscharner 2000): the signal
/// (any unit, e.g. V) sampled at `sampling_rate` (Hz, above 791) through von Tscharner's
/// 11 wavelets, each intensity the wavelet output's power envelope smoothed over 50 ms. A
/// dict: `centre_frequencies` (Hz, 11), `intensity` (11 × samples, unit²) and `total`
/// (their sum per sample), with the GIL released.
#[pyfunction]
#[pyo3(signature = (signal, *, sampling_rate))]
fn wavelet_intensities<'py>(
    signal: &Bound<'py, PyAny>,
    sampling_rate: f64,
) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    let py = signal.py();
    let array = series("signal", signal)?;
    let x = contiguous(&array);
    let result = py
        .detach(|| {
            let mut analysis = musculotendon::emg::IntensityAnalysis::von_tscharner(sampling_rate)?;
            analysis.analyze(&x)
        })
        .map_err(to_py)?;
    let d = pyo3::types::PyDict::new(py);
    let centres: Vec<f64> = result.wavelets.iter().map(|w| w.centre_frequency()).collect();
    d.set_item("centre_frequencies", PyArray1::from_vec(py, centres))?;
    d.set_item("total", PyArray1::from_vec(py, result.total()))?;
    let intensity = numpy::PyArray2::from_vec2(py, &result.per_wavelet)
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    d.set_item("intensity", intensity)?;
    Ok(d)
}

/// The extension module.
#[pymodule]
fn _musculotendon(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(otten_force_length, m)?)?;
    m.add_function(wrap_pyfunction!(passive_force_length, m)?)?;
    m.add_function(wrap_pyfunction!(hill_force_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(de_groote_active_force_length, m)?)?;
    m.add_function(wrap_pyfunction!(de_groote_passive_force_length, m)?)?;
    m.add_function(wrap_pyfunction!(de_groote_force_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(de_groote_tendon_force, m)?)?;
    m.add_function(wrap_pyfunction!(millard_active_force_length, m)?)?;
    m.add_function(wrap_pyfunction!(millard_fiber_force_length, m)?)?;
    m.add_function(wrap_pyfunction!(millard_force_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(millard_tendon_force_length, m)?)?;
    m.add_function(wrap_pyfunction!(r_squared, m)?)?;
    m.add_function(wrap_pyfunction!(rmse, m)?)?;
    m.add_class::<OneElementThesisMuscle>()?;
    m.add_class::<TwoElementThesisMuscle>()?;
    m.add_class::<ZajacActivation>()?;
    m.add_class::<ThesisTendon>()?;
    m.add_class::<DeGrooteUnit>()?;
    m.add_class::<PennationModel>()?;
    m.add_class::<MujocoMuscle>()?;
    m.add_function(wrap_pyfunction!(slack_length_from_cycling, m)?)?;
    m.add_function(wrap_pyfunction!(synthetic_trial, m)?)?;
    m.add_function(wrap_pyfunction!(summed_activation_scale, m)?)?;
    m.add_function(wrap_pyfunction!(wavelet_intensities, m)?)?;
    Ok(())
}
