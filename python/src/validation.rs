//! r² and RMSE (3.2.6).

use crate::convert::*;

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

/// Adds this module's functions and classes to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(r_squared, m)?)?;
    m.add_function(wrap_pyfunction!(rmse, m)?)?;
    Ok(())
}
