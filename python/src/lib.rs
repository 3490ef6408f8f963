//! Python bindings of `musculotendon` (the `musculotendon._musculotendon` extension
//! module; the Python package `musculotendon` re-exports it with docstrings and stubs).
//!
//! Conventions, as in the crate: SI units (m, s, N, rad), shortening velocity negative,
//! normalised quantities named so. Arrays are float64 numpy arrays; inputs are read in
//! place where they are contiguous (copied once otherwise), outputs are new arrays.
//! Long loops run with the GIL released. Errors carry the crate's message: bad input is
//! `ValueError`, a solver that did not converge is `RuntimeError`.

use musculotendon::batch::OneElementBatch;
use musculotendon::force_length::{OttenForceLength, QuadraticPassiveForceLength};
use musculotendon::force_velocity::HillForceVelocity;
use musculotendon::muscle::{MuscleParameters, OneElementMuscle, ThesisOneElementMuscle};
use musculotendon::{Error, ForceLength, ForceVelocity};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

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

/// A float64 array as a slice: in place when contiguous, else one copy.
fn values(array: &PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    match array.as_slice() {
        Ok(slice) => slice.to_vec(),
        Err(_) => array.as_array().iter().copied().collect(),
    }
}

/// Applies `f` to every element of `x` with the GIL released.
fn map_array<'py>(
    py: Python<'py>,
    x: PyReadonlyArray1<'py, f64>,
    f: impl Fn(f64) -> f64 + Send + Sync,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let input = values(&x);
    let out: Vec<f64> = py.detach(|| input.iter().map(|&v| f(v)).collect());
    Ok(PyArray1::from_vec(py, out))
}

/// Otten's active force-length curve (Eq. 3-4), at normalised fascicle lengths l / l0.
#[pyfunction]
fn otten_force_length<'py>(
    py: Python<'py>,
    normalized_length: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let curve = OttenForceLength::<f64>::thesis();
    map_array(py, normalized_length, move |l| curve.force(l))
}

/// The thesis's quadratic passive force-length curve (Eq. 3-5, 3-6), at l / l0.
#[pyfunction]
fn passive_force_length<'py>(
    py: Python<'py>,
    normalized_length: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let curve = QuadraticPassiveForceLength::<f64>::thesis();
    map_array(py, normalized_length, move |l| curve.force(l))
}

/// Hill's force-velocity curve (Eq. 3-7, 3-8) of the thesis's `element` ("one", "slow" or
/// "fast"), at normalised velocities v / l0 (1/s, shortening negative).
#[pyfunction]
#[pyo3(signature = (normalized_velocity, *, element))]
fn hill_force_velocity<'py>(
    py: Python<'py>,
    normalized_velocity: PyReadonlyArray1<'py, f64>,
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
    map_array(py, normalized_velocity, move |v| curve.force(v))
}

/// r² of `predicted` against `reference` (squared Pearson correlation, 3.2.6).
#[pyfunction]
#[pyo3(signature = (*, predicted, reference))]
fn r_squared(predicted: PyReadonlyArray1<'_, f64>, reference: PyReadonlyArray1<'_, f64>) -> PyResult<f64> {
    musculotendon::validation::r_squared(&values(&predicted), &values(&reference)).map_err(to_py)
}

/// Root-mean-square error of `predicted` against `reference`, in their unit (3.2.6).
#[pyfunction]
#[pyo3(signature = (*, predicted, reference))]
fn rmse(predicted: PyReadonlyArray1<'_, f64>, reference: PyReadonlyArray1<'_, f64>) -> PyResult<f64> {
    musculotendon::validation::rmse(&values(&predicted), &values(&reference)).map_err(to_py)
}

/// The thesis's one-element Hill muscle (Eq. 3-1): Otten's active curve, the quadratic
/// passive curve and the one-element force-velocity curve, scaled by F_max and the
/// fascicle slack length l0.
#[pyclass(module = "musculotendon._musculotendon", frozen)]
struct OneElementThesisMuscle {
    muscle: ThesisOneElementMuscle<f64>,
    parameters: MuscleParameters<f64>,
}

#[pymethods]
impl OneElementThesisMuscle {
    /// F_max in N, the fascicle slack length l0 in m (keywords, so they cannot be swapped).
    #[new]
    #[pyo3(signature = (*, max_isometric_force, fascicle_slack_length))]
    fn new(max_isometric_force: f64, fascicle_slack_length: f64) -> PyResult<Self> {
        let parameters =
            MuscleParameters::from_fascicle_slack_length(max_isometric_force, fascicle_slack_length)
                .map_err(to_py)?;
        Ok(Self { muscle: OneElementMuscle::thesis(parameters), parameters })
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

    /// Muscle force (N) along the tendon at each state (fascicle length m, velocity m/s,
    /// pennation rad, activation 0–1), by the crate's batch kernel with the GIL released.
    #[pyo3(signature = (*, fascicle_length, fascicle_velocity, pennation, activation))]
    fn force<'py>(
        &self,
        py: Python<'py>,
        fascicle_length: PyReadonlyArray1<'py, f64>,
        fascicle_velocity: PyReadonlyArray1<'py, f64>,
        pennation: PyReadonlyArray1<'py, f64>,
        activation: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (l, v, b, a) =
            (values(&fascicle_length), values(&fascicle_velocity), values(&pennation), values(&activation));
        let muscle = &self.muscle;
        let out = py.detach(|| {
            let batch =
                OneElementBatch { fascicle_length: &l, fascicle_velocity: &v, pennation: &b, activation: &a };
            let mut out = vec![0.0; l.len()];
            muscle.force_batch_into(&batch, &mut out).map(|()| out)
        });
        Ok(PyArray1::from_vec(py, out.map_err(to_py)?))
    }

    /// Pickling (Dask tasks carry muscles): rebuilt from F_max and l0 by
    /// `musculotendon._rebuild(cls, kwargs)`, through the validating constructor.
    #[allow(clippy::type_complexity)]
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, pyo3::types::PyType>, Bound<'py, pyo3::types::PyDict>))>
    {
        let py = slf.py();
        let this = slf.get();
        let kwargs = pyo3::types::PyDict::new(py);
        kwargs.set_item("max_isometric_force", this.max_isometric_force())?;
        kwargs.set_item("fascicle_slack_length", this.fascicle_slack_length())?;
        let rebuild = py.import("musculotendon")?.getattr("_rebuild")?;
        Ok((rebuild, (slf.get_type(), kwargs)))
    }

    fn __repr__(&self) -> String {
        format!(
            "OneElementThesisMuscle(max_isometric_force={}, fascicle_slack_length={})",
            self.max_isometric_force(),
            self.fascicle_slack_length()
        )
    }
}

/// The extension module.
#[pymodule]
fn _musculotendon(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(otten_force_length, m)?)?;
    m.add_function(wrap_pyfunction!(passive_force_length, m)?)?;
    m.add_function(wrap_pyfunction!(hill_force_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(r_squared, m)?)?;
    m.add_function(wrap_pyfunction!(rmse, m)?)?;
    m.add_class::<OneElementThesisMuscle>()?;
    Ok(())
}
