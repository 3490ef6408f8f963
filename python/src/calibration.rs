//! Calibration from Python: bounded least squares over a Python model (`least_squares`),
//! and calibration over trials of measured series with their scores (`calibrate`,
//! `cross_validate`), by the crate's Levenberg–Marquardt core and its statistics.
//!
//! The model is a Python callable. Where it raises, the fit stops and its exception is
//! raised as it was; the crate's own errors (bounds, sizes, a non-finite residual naming
//! the parameter values) are `ValueError`s.

use crate::convert::*;
use musculotendon::calibration::{
    self, Calibration, CalibrationSettings, Fit, FitSettings, Measured, Parameter, Prior, SeriesScore,
    Termination, Trial,
};
use pyo3::types::PyDict;
use std::sync::Mutex;

/// The first exception a Python model raised, kept while the crate unwinds the fit.
#[derive(Default)]
struct Raised(Mutex<Option<PyErr>>);

impl Raised {
    /// Keeps `error` (the first one) and returns the crate error that stops the fit.
    fn keep(&self, error: PyErr) -> musculotendon::Error {
        if let Ok(mut slot) = self.0.lock() {
            slot.get_or_insert(error);
        }
        musculotendon::Error::InvalidInput {
            name: "model",
            value: f64::NAN,
            expected: "a Python model that returns",
        }
    }

    /// The kept exception, or the crate's error.
    fn into_error(self, error: musculotendon::Error) -> PyErr {
        match self.0.into_inner().ok().flatten() {
            Some(raised) => raised,
            None => to_py(error),
        }
    }
}

/// Parameters from (name, start, lower, upper) tuples.
fn parameters(list: Vec<(String, f64, f64, f64)>) -> PyResult<Vec<Parameter>> {
    list.iter().map(|(name, start, lo, hi)| Parameter::new(name, *start, *lo, *hi).map_err(to_py)).collect()
}

/// Priors from {name: (value, sigma)}.
fn priors(parameters: &[Parameter], priors: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<Prior>> {
    let Some(priors) = priors else { return Ok(Vec::new()) };
    let mut out = Vec::new();
    for (name, prior) in priors.iter() {
        let name: String = name.extract()?;
        let index = parameters
            .iter()
            .position(|p| p.name == name)
            .ok_or_else(|| PyValueError::new_err(format!("prior `{name}`: no parameter of that name")))?;
        let (value, sigma): (f64, f64) = prior
            .extract()
            .map_err(|_| PyValueError::new_err(format!("prior `{name}` must be (value, sigma)")))?;
        out.push(Prior { index, value, sigma });
    }
    Ok(out)
}

fn termination(t: Termination) -> &'static str {
    match t {
        Termination::Converged => "converged",
        Termination::Orthogonal => "orthogonal",
        Termination::ResidualsZero => "residuals_zero",
        Termination::NoImprovementPossible => "no_improvement_possible",
        Termination::EvaluationLimit => "evaluation_limit",
    }
}

/// A fit as a dict of its values and statistics.
fn fit_dict<'py>(py: Python<'py>, fit: &Fit) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("names", fit.names.clone())?;
    d.set_item("values", PyArray1::from_slice(py, &fit.values))?;
    d.set_item("residuals", PyArray1::from_slice(py, &fit.residuals))?;
    d.set_item("rms", fit.rms)?;
    d.set_item("jacobian", matrix(py, &fit.jacobian)?)?;
    d.set_item("standard_errors", PyArray1::from_slice(py, &fit.standard_errors))?;
    d.set_item("correlation", matrix(py, &fit.correlation)?)?;
    d.set_item("condition_number", fit.condition_number)?;
    d.set_item("identifiable", fit.identifiable)?;
    d.set_item("at_bound", fit.at_bound.clone())?;
    d.set_item("evaluations", fit.evaluations)?;
    d.set_item("termination", termination(fit.termination))?;
    Ok(d)
}

fn scores_list<'py>(py: Python<'py>, scores: &[SeriesScore]) -> PyResult<Vec<Bound<'py, PyDict>>> {
    scores
        .iter()
        .map(|s| {
            let c = &s.comparison;
            let d = float_dict(
                py,
                &[
                    ("r_squared", c.r_squared),
                    ("coefficient_of_determination", c.coefficient_of_determination),
                    ("rmse", c.rmse),
                    ("normalized_rmse", c.normalized_rmse),
                    ("mean_absolute_error", c.mean_absolute_error),
                    ("peak_difference", c.peak_difference),
                    ("normalized_peak_difference", c.normalized_peak_difference),
                ],
            )?;
            d.set_item("trial", &s.trial)?;
            d.set_item("series", &s.series)?;
            Ok(d)
        })
        .collect()
}

fn calibration_dict<'py>(py: Python<'py>, c: &Calibration) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("fit", fit_dict(py, &c.fit)?)?;
    d.set_item("scores", scores_list(py, &c.scores)?)?;
    let starts: Vec<(Bound<'py, PyArray1<f64>>, f64)> =
        c.starts.iter().map(|(v, rms)| (PyArray1::from_slice(py, v), *rms)).collect();
    d.set_item("starts", starts)?;
    Ok(d)
}

fn settings(
    tolerance: f64,
    max_evaluations: usize,
    difference_step: f64,
    identifiability_limit: f64,
) -> FitSettings {
    FitSettings { tolerance, max_evaluations, difference_step, identifiability_limit }
}

/// Bounded least squares (`calibration::least_squares`): minimises ½ Σ r(p)² (with the
/// `priors`' residuals (p − value)/sigma) over `parameters`, (name, start, lower, upper)
/// tuples, by Levenberg–Marquardt with the bounds kept by MINUIT's transformation.
/// `residuals(p)` takes the values as a float64 array and returns the residuals (any
/// array-like of a fixed length, called once at the start to learn it). A dict: names,
/// values, residuals, rms, jacobian, standard_errors, correlation, condition_number,
/// identifiable, at_bound, evaluations, termination.
#[pyfunction]
#[pyo3(signature = (
    residuals, *, parameters, priors = None, tolerance = 1e-10, max_evaluations = 2000, difference_step = 1e-7,
    identifiability_limit = 1e8,
))]
#[allow(clippy::too_many_arguments)]
fn least_squares<'py>(
    py: Python<'py>,
    residuals: Bound<'py, PyAny>,
    parameters: Vec<(String, f64, f64, f64)>,
    priors: Option<Bound<'py, PyDict>>,
    tolerance: f64,
    max_evaluations: usize,
    difference_step: f64,
    identifiability_limit: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let parameters = self::parameters(parameters)?;
    let priors = self::priors(&parameters, priors.as_ref())?;
    let evaluate = |p: &[f64]| -> PyResult<Vec<f64>> {
        let r = residuals.call1((PyArray1::from_slice(py, p),))?;
        Ok(contiguous(&series("residuals", &r)?).into_owned())
    };
    let starts: Vec<f64> = parameters.iter().map(|p| p.start).collect();
    let m = evaluate(&starts)?.len();
    let raised = Raised::default();
    let fit = calibration::least_squares(
        &parameters,
        &priors,
        m,
        &settings(tolerance, max_evaluations, difference_step, identifiability_limit),
        |p, r| {
            let values = evaluate(p).map_err(|e| raised.keep(e))?;
            if values.len() != r.len() {
                let e = PyValueError::new_err(format!(
                    "`residuals` returned {} values; at the start it returned {}",
                    values.len(),
                    r.len()
                ));
                return Err(raised.keep(e));
            }
            r.copy_from_slice(&values);
            Ok(())
        },
    );
    match fit {
        Ok(fit) => fit_dict(py, &fit),
        Err(e) => Err(raised.into_error(e)),
    }
}

/// Trials from dicts {"name": str, "measured": [{"name", "values", "weight", "scale"}]}.
fn trials<'py>(list: &[Bound<'py, PyDict>]) -> PyResult<Vec<Trial>> {
    let field = |d: &Bound<'py, PyDict>, key: &str, what: &str| required(d, what, key);
    list.iter()
        .enumerate()
        .map(|(k, t)| {
            let what = format!("trial {k}");
            let name: String = field(t, "name", &what)?.extract()?;
            let measured: Vec<Bound<'py, PyDict>> = field(t, "measured", &what)?.extract()?;
            let measured = measured
                .iter()
                .enumerate()
                .map(|(j, s)| {
                    let what = format!("series {j} of trial `{name}`");
                    Ok(Measured {
                        name: field(s, "name", &what)?.extract()?,
                        values: contiguous(&series("values", &field(s, "values", &what)?)?).into_owned(),
                        weight: field(s, "weight", &what)?.extract()?,
                        scale: field(s, "scale", &what)?.extract()?,
                    })
                })
                .collect::<PyResult<_>>()?;
            Ok(Trial { name, measured })
        })
        .collect()
}

/// The crate's `predict(p, k, out)` over a Python `predict(p, k)` returning one array per
/// measured series; run from the crate's worker threads, each call takes the GIL.
fn predictor<'a>(
    predict: &'a Py<PyAny>,
    raised: &'a Raised,
) -> impl Fn(&[f64], usize, &mut [Vec<f64>]) -> musculotendon::Result<()> + Sync + 'a {
    move |p, k, out| {
        Python::attach(|py| -> PyResult<()> {
            let result = predict.bind(py).call1((PyArray1::from_slice(py, p), k))?;
            let series_list: Vec<Bound<'_, PyAny>> = result.extract().map_err(|_| {
                PyValueError::new_err("`predict` must return a list of arrays, one per measured series")
            })?;
            if series_list.len() != out.len() {
                return Err(PyValueError::new_err(format!(
                    "`predict` returned {} series for trial {k}, which measures {}",
                    series_list.len(),
                    out.len()
                )));
            }
            for (o, s) in out.iter_mut().zip(&series_list) {
                *o = contiguous(&series("predicted", s)?).into_owned();
            }
            Ok(())
        })
        .map_err(|e| raised.keep(e))
    }
}

/// What `calibrate` and `cross_validate` read from their arguments.
struct Setup {
    parameters: Vec<Parameter>,
    priors: Vec<Prior>,
    trials: Vec<Trial>,
    settings: CalibrationSettings,
}

impl Setup {
    #[allow(clippy::too_many_arguments)]
    fn read(
        parameters: Vec<(String, f64, f64, f64)>,
        priors: Option<&Bound<'_, PyDict>>,
        trials: &[Bound<'_, PyDict>],
        starts: usize,
        tolerance: f64,
        max_evaluations: usize,
        difference_step: f64,
        identifiability_limit: f64,
    ) -> PyResult<Self> {
        let parameters = self::parameters(parameters)?;
        Ok(Self {
            priors: self::priors(&parameters, priors)?,
            parameters,
            trials: self::trials(trials)?,
            settings: CalibrationSettings {
                fit: settings(tolerance, max_evaluations, difference_step, identifiability_limit),
                starts,
            },
        })
    }
}

/// Calibrates `parameters` ((name, start, lower, upper)) to every trial's measured series
/// (`calibration::calibrate`): residuals weight × (prediction − measurement) over every
/// sample, `predict(p, k)` returning trial k's predictions (a list of arrays, one per
/// measured series); `starts` > 1 adds starts spread over the bounds and keeps the best.
/// Trials are dicts {"name", "measured": [{"name", "values", "weight" (1/units), "scale"
/// (of the normalised RMSE, e.g. F_max)}]}. A dict: `fit` (as `least_squares`'), `scores`
/// (per trial and series: r_squared, rmse, normalized_rmse, …) and `starts`.
#[pyfunction]
#[pyo3(signature = (
    predict, *, parameters, trials, priors = None, starts = 1, tolerance = 1e-10, max_evaluations = 2000,
    difference_step = 1e-7, identifiability_limit = 1e8,
))]
#[allow(clippy::too_many_arguments)]
fn calibrate<'py>(
    py: Python<'py>,
    predict: Py<PyAny>,
    parameters: Vec<(String, f64, f64, f64)>,
    trials: Vec<Bound<'py, PyDict>>,
    priors: Option<Bound<'py, PyDict>>,
    starts: usize,
    tolerance: f64,
    max_evaluations: usize,
    difference_step: f64,
    identifiability_limit: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let Setup { parameters, priors, trials, settings } = Setup::read(
        parameters,
        priors.as_ref(),
        &trials,
        starts,
        tolerance,
        max_evaluations,
        difference_step,
        identifiability_limit,
    )?;
    let raised = Raised::default();
    let result = py.detach(|| {
        calibration::calibrate(&parameters, &priors, &trials, &settings, predictor(&predict, &raised))
    });
    match result {
        Ok(c) => calibration_dict(py, &c),
        Err(e) => Err(raised.into_error(e)),
    }
}

/// Calibrates on the trials at indices `training` and scores the others at the calibrated
/// values (`calibration::cross_validate`: the thesis's design, calibrating on 60, 100 and
/// 140 r.p.m. and predicting 80 and 120); `predict` takes indices into `trials`. A dict:
/// `calibration` (as `calibrate`'s) and `held_out` (the other trials' scores).
#[pyfunction]
#[pyo3(signature = (
    predict, *, parameters, trials, training, priors = None, starts = 1, tolerance = 1e-10, max_evaluations = 2000,
    difference_step = 1e-7, identifiability_limit = 1e8,
))]
#[allow(clippy::too_many_arguments)]
fn cross_validate<'py>(
    py: Python<'py>,
    predict: Py<PyAny>,
    parameters: Vec<(String, f64, f64, f64)>,
    trials: Vec<Bound<'py, PyDict>>,
    training: Vec<usize>,
    priors: Option<Bound<'py, PyDict>>,
    starts: usize,
    tolerance: f64,
    max_evaluations: usize,
    difference_step: f64,
    identifiability_limit: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let Setup { parameters, priors, trials, settings } = Setup::read(
        parameters,
        priors.as_ref(),
        &trials,
        starts,
        tolerance,
        max_evaluations,
        difference_step,
        identifiability_limit,
    )?;
    let raised = Raised::default();
    let result = py.detach(|| {
        calibration::cross_validate(
            &parameters,
            &priors,
            &trials,
            &training,
            &settings,
            predictor(&predict, &raised),
        )
    });
    match result {
        Ok(cv) => {
            let d = PyDict::new(py);
            d.set_item("calibration", calibration_dict(py, &cv.calibration)?)?;
            d.set_item("held_out", scores_list(py, &cv.held_out)?)?;
            Ok(d)
        }
        Err(e) => Err(raised.into_error(e)),
    }
}

/// Adds this module's functions and classes to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(least_squares, m)?)?;
    m.add_function(wrap_pyfunction!(calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(cross_validate, m)?)?;
    Ok(())
}
