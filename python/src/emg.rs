//! The EMG analysis of 3.2.4 (von Tscharner's wavelets, the optimised slow and fast
//! wavelets, intensity → excitation) and the classical linear envelope.

use crate::convert::*;
use musculotendon::emg::{
    self, EnvelopeSettings, IntensityAnalysis, OptimizedWavelets, PrincipalComponents, Wavelet, WaveletBank,
};
use pyo3::types::PyDict;

/// Two arrays (the extreme spectra, low and high).
type ArrayPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// Wavelets from (centre frequency in Hz, scale) pairs.
fn wavelets(pairs: &[(f64, f64)]) -> PyResult<Vec<Wavelet<f64>>> {
    pairs.iter().map(|&(fc, s)| Wavelet::new(fc, s).map_err(to_py)).collect()
}

/// An optimised pair as {"low": (f_c, s), "high": (f_c, s)}.
fn pair_dict<'py>(py: Python<'py>, pair: &OptimizedWavelets<f64>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("low", (pair.low.centre_frequency(), pair.low.scale()))?;
    d.set_item("high", (pair.high.centre_frequency(), pair.high.scale()))?;
    Ok(d)
}

/// ψ(f) of Eq. 3-9 at frequencies (Hz) for a wavelet of `centre_frequency` (Hz) and
/// `scale`: 1 at the centre frequency, 0 at f ≤ 0.
#[pyfunction]
#[pyo3(signature = (frequency, *, centre_frequency, scale))]
fn wavelet_response<'py>(
    frequency: &Bound<'py, PyAny>,
    centre_frequency: f64,
    scale: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let wavelet = Wavelet::new(centre_frequency, scale).map_err(to_py)?;
    map_array("frequency", frequency, move |f| wavelet.response(f))
}

/// The thesis's EMG wavelet intensity analysis (3.2.4; von Tscharner 2000): the signal
/// (any unit, e.g. V) sampled at `sampling_rate` (Hz) through von Tscharner's 11 wavelets
/// (above 791 Hz), or through `wavelets` ((centre frequency Hz, scale) pairs: a muscle's
/// optimised low and high ones give its slow and fast intensities), each intensity the
/// wavelet output's power envelope smoothed by a Gaussian of `time_resolution` s (50 ms).
/// A dict: `centre_frequencies` (Hz), `intensity` (wavelets × samples, unit²) and `total`
/// (their sum per sample), with the GIL released.
#[pyfunction]
// (time_resolution's default is the crate's THESIS_TIME_RESOLUTION, 50 ms.)
#[pyo3(signature = (signal, *, sampling_rate, wavelets = None, time_resolution = 0.05))]
fn wavelet_intensities<'py>(
    signal: &Bound<'py, PyAny>,
    sampling_rate: f64,
    wavelets: Option<Vec<(f64, f64)>>,
    time_resolution: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let py = signal.py();
    let array = series("signal", signal)?;
    let x = contiguous(&array);
    let bank = wavelets.as_deref().map(self::wavelets).transpose()?;
    let result = py
        .detach(|| {
            let bank = bank.unwrap_or_else(|| WaveletBank::von_tscharner().wavelets());
            let mut analysis = IntensityAnalysis::new(bank, sampling_rate, time_resolution)?;
            analysis.analyze(&x)
        })
        .map_err(to_py)?;
    let d = PyDict::new(py);
    let centres: Vec<f64> = result.wavelets.iter().map(|w| w.centre_frequency()).collect();
    d.set_item("centre_frequencies", PyArray1::from_vec(py, centres))?;
    d.set_item("total", PyArray1::from_vec(py, result.total()))?;
    d.set_item("intensity", matrix(py, &result.per_wavelet)?)?;
    Ok(d)
}

/// Table 3-2's optimised wavelets of `muscle` ("LG" or "MG"): {"low": (f_c Hz, scale),
/// "high": (f_c Hz, scale)}, the low one for slow motor units, the high for fast.
#[pyfunction]
fn table_3_2_wavelets<'py>(py: Python<'py>, muscle: &str) -> PyResult<Bound<'py, PyDict>> {
    let pair = match muscle {
        "LG" => OptimizedWavelets::lateral_gastrocnemius(),
        "MG" => OptimizedWavelets::medial_gastrocnemius(),
        other => return Err(PyValueError::new_err(format!("muscle `{other}`: must be \"LG\" or \"MG\""))),
    };
    pair_dict(py, &pair)
}

/// Principal components of `spectra` (spectra × frequencies; uncentred, as in the EMG
/// literature, 3.2.4): a dict of `components` (components × frequencies, unit length,
/// strongest first, the first of non-negative sum), `singular_values` and `scores`
/// (spectra × components).
#[pyfunction]
fn principal_components<'py>(py: Python<'py>, spectra: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let spectra = rows("spectra", spectra)?;
    let pcs = py.detach(|| emg::principal_components(&spectra)).map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("components", matrix(py, &pcs.components)?)?;
    d.set_item("singular_values", PyArray1::from_vec(py, pcs.singular_values))?;
    d.set_item("scores", matrix(py, &pcs.scores)?)?;
    Ok(d)
}

/// The extreme low- and high-frequency spectra spanned by the first two of `components`
/// (`principal_components`' dict): the mean first-component spectrum moved along the
/// second as far as it stays non-negative, both ways (3.2.4). (low, high), ordered by
/// their intensity-weighted mean frequency over `frequencies` (Hz).
#[pyfunction]
#[pyo3(signature = (components, *, frequencies))]
fn extreme_spectra<'py>(
    components: &Bound<'py, PyDict>,
    frequencies: &Bound<'py, PyAny>,
) -> PyResult<ArrayPair<'py>> {
    let py = components.py();
    let item = |key: &str| required(components, "`components` (principal_components' dict)", key);
    let pcs = PrincipalComponents {
        components: rows("components", &item("components")?)?,
        singular_values: contiguous(&series("singular_values", &item("singular_values")?)?).into_owned(),
        scores: rows("scores", &item("scores")?)?,
    };
    let f = series("frequencies", frequencies)?;
    let f = contiguous(&f);
    let (low, high) = emg::extreme_spectra(&pcs, &f).map_err(to_py)?;
    Ok((PyArray1::from_vec(py, low), PyArray1::from_vec(py, high)))
}

/// The least-squares fit of Eq. 3-9, amplitude · ψ(f; f_c, s), to a spectrum sampled at
/// `frequencies` (Hz) (Levenberg–Marquardt over the logarithms): a dict of
/// `centre_frequency` (Hz), `scale`, `amplitude`, `rms_residual` and `iterations`.
#[pyfunction]
#[pyo3(signature = (*, frequencies, spectrum))]
fn fit_wavelet<'py>(
    frequencies: &Bound<'py, PyAny>,
    spectrum: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let py = frequencies.py();
    let (f, s) = (series("frequencies", frequencies)?, series("spectrum", spectrum)?);
    let (f, s) = (contiguous(&f), contiguous(&s));
    let fit = py.detach(|| emg::fit_wavelet(&f, &s)).map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("centre_frequency", fit.wavelet.centre_frequency())?;
    d.set_item("scale", fit.wavelet.scale())?;
    d.set_item("amplitude", fit.amplitude)?;
    d.set_item("rms_residual", fit.rms_residual)?;
    d.set_item("iterations", fit.iterations)?;
    Ok(d)
}

/// A muscle's slow and fast wavelets derived as the thesis derives them (3.2.4): PCA of
/// the normalised intensity spectra (spectra × frequencies), the extreme spectra of the
/// first two components, an Eq. 3-9 fit to each. {"low": (f_c, s), "high": (f_c, s)}.
#[pyfunction]
#[pyo3(signature = (*, frequencies, spectra))]
fn optimized_wavelets<'py>(
    frequencies: &Bound<'py, PyAny>,
    spectra: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let py = frequencies.py();
    let f = series("frequencies", frequencies)?;
    let f = contiguous(&f);
    let spectra = rows("spectra", spectra)?;
    let pair = py.detach(|| emg::optimized_wavelets(&f, &spectra)).map_err(to_py)?;
    pair_dict(py, &pair)
}

/// The peak of a reference (maximum-effort) trial's intensity (or any non-negative
/// amplitude measure, as an envelope): the normalising value.
#[pyfunction]
fn reference_peak(reference_intensity: &Bound<'_, PyAny>) -> PyResult<f64> {
    let r = series("reference_intensity", reference_intensity)?;
    emg::reference_peak(&contiguous(&r)).map_err(to_py)
}

/// Intensity normalised by the reference peak, I / I_ref,max.
#[pyfunction]
#[pyo3(signature = (intensity, *, reference_peak))]
fn normalized_intensity<'py>(
    intensity: &Bound<'py, PyAny>,
    reference_peak: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let i = series("intensity", intensity)?;
    let out = emg::normalized_intensity(&contiguous(&i), reference_peak).map_err(to_py)?;
    Ok(PyArray1::from_vec(intensity.py(), out))
}

/// Excitation sqrt(I / I_ref,max) per sample (2.2.4, 3.2.4); values above 1 are kept, so
/// the activation functions reject a wrong reference by sample.
#[pyfunction]
#[pyo3(signature = (intensity, *, reference_peak))]
fn excitation<'py>(
    intensity: &Bound<'py, PyAny>,
    reference_peak: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let i = series("intensity", intensity)?;
    let out = emg::excitation(&contiguous(&i), reference_peak).map_err(to_py)?;
    Ok(PyArray1::from_vec(intensity.py(), out))
}

/// A trial's excitation sqrt(mean normalised intensity) (2.2.4: the input of c_e, Eq. 2-2).
#[pyfunction]
fn trial_excitation(normalized_intensity: &Bound<'_, PyAny>) -> PyResult<f64> {
    let i = series("normalized_intensity", normalized_intensity)?;
    emg::trial_excitation(&contiguous(&i)).map_err(to_py)
}

/// The classical linear envelope of a raw EMG trace (as pyomeca and CEINMS process EMG):
/// a Butterworth band-pass (`band` Hz, `band_order`), full-wave rectification and a
/// Butterworth low-pass (`envelope_cutoff` Hz, `envelope_order`), each run forward and
/// backward as scipy's `sosfiltfilt`, floored at 0; in the trace's units.
#[pyfunction]
#[pyo3(
    signature = (raw, *, sampling_rate, band = (20.0, 450.0), band_order = 4, envelope_cutoff = 6.0, envelope_order = 4),
    text_signature = "(raw, /, *, sampling_rate, band=(20.0, 450.0), band_order=4, envelope_cutoff=6.0, envelope_order=4)"
)]
fn emg_envelope<'py>(
    raw: &Bound<'py, PyAny>,
    sampling_rate: f64,
    band: (f64, f64),
    band_order: usize,
    envelope_cutoff: f64,
    envelope_order: usize,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let py = raw.py();
    let r = series("raw", raw)?;
    let r = contiguous(&r);
    let settings = EnvelopeSettings { band, band_order, envelope_cutoff, envelope_order };
    let out = py.detach(|| emg::emg_envelope(&r, sampling_rate, &settings)).map_err(to_py)?;
    Ok(PyArray1::from_vec(py, out))
}

/// Excitation → activation as EMG-driven models (CEINMS) calibrate it
/// (`emg_driven::EmgToActivation`): an electromechanical `delay` (s), Lloyd and Besier's
/// (2003) recursive filter of coefficients `c1`, `c2` (each in (−1, 1), per sample) and an
/// activation shape: `"linear"`, `"exponential"` (Lloyd and Besier, A = `shape_factor` in
/// [−3, 0)) or `"piecewise"` (Manal and Buchanan 2003, A in [0, 0.12]).
#[pyclass(module = "musculotendon._musculotendon", frozen)]
struct EmgToActivation {
    model: musculotendon::emg_driven::EmgToActivation<f64>,
    shape: String,
}

#[pymethods]
impl EmgToActivation {
    #[new]
    #[pyo3(signature = (*, delay, c1, c2, shape = "linear", shape_factor = 0.0))]
    fn new(delay: f64, c1: f64, c2: f64, shape: &str, shape_factor: f64) -> PyResult<Self> {
        use musculotendon::emg_driven::{ActivationShape, RecursiveFilter};
        let curve = match shape {
            "linear" if shape_factor == 0.0 => ActivationShape::Linear,
            "linear" => return Err(PyValueError::new_err("a linear shape takes no shape_factor")),
            "exponential" => ActivationShape::exponential(shape_factor).map_err(to_py)?,
            "piecewise" => ActivationShape::piecewise(shape_factor).map_err(to_py)?,
            other => {
                return Err(PyValueError::new_err(format!(
                    "shape `{other}`: must be \"linear\", \"exponential\" or \"piecewise\""
                )));
            }
        };
        if !(delay.is_finite() && delay >= 0.0) {
            return Err(PyValueError::new_err(format!("`delay` must be finite and ≥ 0 s, not {delay}")));
        }
        let filter = RecursiveFilter::new(c1, c2).map_err(to_py)?;
        let model = musculotendon::emg_driven::EmgToActivation { delay, filter, shape: curve };
        Ok(Self { model, shape: shape.to_owned() })
    }

    /// The activation (0–1) of an excitation series (a normalised envelope, 0–1) sampled
    /// every `sample_interval` s, with the GIL released.
    #[pyo3(signature = (excitation, *, sample_interval))]
    fn activation<'py>(
        &self,
        excitation: &Bound<'py, PyAny>,
        sample_interval: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let py = excitation.py();
        let e = series("excitation", excitation)?;
        let e = contiguous(&e);
        let model = &self.model;
        let a = py.detach(|| model.activation(&e, sample_interval)).map_err(to_py)?;
        Ok(PyArray1::from_vec(py, a))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let this = slf.get();
        let kwargs = float_dict(
            slf.py(),
            &[
                ("delay", this.model.delay),
                ("c1", this.model.filter.c1()),
                ("c2", this.model.filter.c2()),
                ("shape_factor", this.shape_factor()),
            ],
        )?;
        kwargs.set_item("shape", &this.shape)?;
        reduce_with(slf.as_any(), None, kwargs)
    }

    fn __repr__(&self) -> String {
        format!(
            "EmgToActivation(delay={}, c1={}, c2={}, shape={:?}, shape_factor={})",
            self.model.delay,
            self.model.filter.c1(),
            self.model.filter.c2(),
            self.shape,
            self.shape_factor()
        )
    }
}

impl EmgToActivation {
    fn shape_factor(&self) -> f64 {
        use musculotendon::emg_driven::ActivationShape;
        match self.model.shape {
            ActivationShape::Linear => 0.0,
            ActivationShape::Exponential { shape_factor } => shape_factor,
            ActivationShape::Piecewise(p) => p.shape_factor(),
        }
    }
}

/// Adds this module's functions and classes to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(wavelet_response, m)?)?;
    m.add_function(wrap_pyfunction!(wavelet_intensities, m)?)?;
    m.add_function(wrap_pyfunction!(table_3_2_wavelets, m)?)?;
    m.add_function(wrap_pyfunction!(principal_components, m)?)?;
    m.add_function(wrap_pyfunction!(extreme_spectra, m)?)?;
    m.add_function(wrap_pyfunction!(fit_wavelet, m)?)?;
    m.add_function(wrap_pyfunction!(optimized_wavelets, m)?)?;
    m.add_function(wrap_pyfunction!(reference_peak, m)?)?;
    m.add_function(wrap_pyfunction!(normalized_intensity, m)?)?;
    m.add_function(wrap_pyfunction!(excitation, m)?)?;
    m.add_function(wrap_pyfunction!(trial_excitation, m)?)?;
    m.add_function(wrap_pyfunction!(emg_envelope, m)?)?;
    m.add_class::<EmgToActivation>()?;
    Ok(())
}
