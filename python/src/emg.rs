//! The EMG analysis of 3.2.4.

use crate::convert::*;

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

/// Adds this module's functions and classes to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(wavelet_intensities, m)?)?;
    Ok(())
}
