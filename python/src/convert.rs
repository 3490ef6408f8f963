//! The binding's one way to take arrays in, give arrays out, raise the crate's errors and
//! pickle objects through their constructors.

use musculotendon::Error;
use musculotendon::error::IoFault;
use musculotendon::series::Boundary;
pub(crate) use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
pub(crate) use pyo3::exceptions::{PyRuntimeError, PyValueError};
pub(crate) use pyo3::prelude::*;
use std::borrow::Cow;

/// The crate's error as the Python exception a caller expects: `RuntimeError` where a
/// solver or integrator did not converge, `FileNotFoundError` or `OSError` where a file
/// cannot be read, `ValueError` for everything the input decides (a file's format too).
pub(crate) fn to_py(error: Error) -> PyErr {
    let message = error.to_string();
    match error {
        Error::NoConvergence { .. }
        | Error::SolverNoConvergence { .. }
        | Error::MusculotendonNoConvergence { .. }
        | Error::IntegrationFailed { .. } => PyRuntimeError::new_err(message),
        Error::Io { fault: IoFault::System { kind: std::io::ErrorKind::NotFound, .. }, .. } => {
            pyo3::exceptions::PyFileNotFoundError::new_err(message)
        }
        Error::Io { .. } => pyo3::exceptions::PyOSError::new_err(message),
        _ => PyValueError::new_err(message),
    }
}

/// An input series: any array-like of numbers, as a one-dimensional float64 numpy array
/// (numpy.asarray converts lists and other dtypes; a float64 array passes as it is).
pub(crate) fn series<'py>(name: &str, value: &Bound<'py, PyAny>) -> PyResult<PyReadonlyArray1<'py, f64>> {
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
pub(crate) fn contiguous<'a>(array: &'a PyReadonlyArray1<'_, f64>) -> Cow<'a, [f64]> {
    match array.as_slice() {
        Ok(slice) => Cow::Borrowed(slice),
        Err(_) => Cow::Owned(array.as_array().iter().copied().collect()),
    }
}

/// The float64 array of `n` values that `fill` writes with the GIL released: the caller's
/// `out` (numpy's convention: a contiguous, writeable float64 array of length `n`, reused
/// across calls to save the allocation) or a new one.
pub(crate) fn output<'py>(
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
pub(crate) fn checked(named: &[(&str, &[f64])]) -> PyResult<()> {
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
pub(crate) fn map_array<'py>(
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

/// What `__reduce__` returns: `musculotendon._rebuild(cls, kwargs)`, which calls the
/// validating constructor with the keywords `fields` names.
pub(crate) type Reduced<'py> = (Bound<'py, PyAny>, (Bound<'py, PyAny>, Bound<'py, pyo3::types::PyDict>));

/// `__reduce__` of an object rebuilt from the keyword arguments `fields`.
pub(crate) fn reduce<'py>(slf: &Bound<'py, PyAny>, fields: &[(&str, f64)]) -> PyResult<Reduced<'py>> {
    reduce_by(slf, None, fields)
}

/// `__reduce__` of an object rebuilt by its class's static method `method` (or the class
/// itself) from the keyword arguments `fields`: `musculotendon._rebuild(callable, kwargs)`.
pub(crate) fn reduce_by<'py>(
    slf: &Bound<'py, PyAny>,
    method: Option<&str>,
    fields: &[(&str, f64)],
) -> PyResult<Reduced<'py>> {
    reduce_with(slf, method, float_dict(slf.py(), fields)?)
}

/// `__reduce__` of an object rebuilt by its class's static method `method` (or the class
/// itself) from the keyword arguments `kwargs`.
pub(crate) fn reduce_with<'py>(
    slf: &Bound<'py, PyAny>,
    method: Option<&str>,
    kwargs: Bound<'py, pyo3::types::PyDict>,
) -> PyResult<Reduced<'py>> {
    let callable = match method {
        Some(name) => slf.get_type().getattr(name)?,
        None => slf.get_type().into_any(),
    };
    let rebuild = slf.py().import("musculotendon")?.getattr("_rebuild")?;
    Ok((rebuild, (callable, kwargs)))
}

/// Periodic (a crank cycle) or one-sided differences at the ends.
pub(crate) fn boundary(periodic: bool) -> Boundary {
    if periodic { Boundary::Periodic } else { Boundary::Open }
}

/// A dict of float parameters read key by key (a curve's keyword arguments, or one of a
/// unit's per-curve dicts): every key read is taken, and [`Keywords::finish`] rejects the
/// keys left, so a misspelt parameter is a `ValueError` naming the accepted ones instead of
/// silently taking its default.
pub(crate) struct Keywords<'py> {
    what: &'static str,
    dict: Option<Bound<'py, pyo3::types::PyDict>>,
    accepted: Vec<&'static str>,
}

impl<'py> Keywords<'py> {
    /// The parameters of `what` (named in errors) in `dict` (`None`: all defaults).
    pub(crate) fn new(what: &'static str, dict: Option<Bound<'py, pyo3::types::PyDict>>) -> Self {
        Self { what, dict, accepted: Vec::new() }
    }

    /// The value of `key`, where given.
    pub(crate) fn optional(&mut self, key: &'static str) -> PyResult<Option<f64>> {
        self.accepted.push(key);
        let Some(dict) = &self.dict else { return Ok(None) };
        match dict.get_item(key)? {
            None => Ok(None),
            Some(value) => value.extract::<f64>().map(Some).map_err(|_| {
                PyValueError::new_err(format!("{} parameter `{key}` must be a number", self.what))
            }),
        }
    }

    /// The value of `key`, or `default`.
    pub(crate) fn float(&mut self, key: &'static str, default: f64) -> PyResult<f64> {
        Ok(self.optional(key)?.unwrap_or(default))
    }

    /// Every key of `keys` or none of them (a curve shape OpenSim computes when left out).
    pub(crate) fn all_or_none<const N: usize>(
        &mut self,
        keys: [&'static str; N],
    ) -> PyResult<Option<[f64; N]>> {
        let mut values = [None; N];
        for (value, key) in values.iter_mut().zip(keys) {
            *value = self.optional(key)?;
        }
        if values.iter().all(Option::is_none) {
            return Ok(None);
        }
        match values.iter().position(Option::is_none) {
            Some(missing) => Err(PyValueError::new_err(format!(
                "{} parameters {keys:?} go together: `{}` is missing",
                self.what, keys[missing]
            ))),
            None => Ok(Some(values.map(|v| v.unwrap_or_default()))),
        }
    }

    /// Rejects any key not read.
    pub(crate) fn finish(self) -> PyResult<()> {
        let Some(dict) = &self.dict else { return Ok(()) };
        reject_unknown(
            dict,
            |key| self.accepted.contains(&key),
            |key| format!("{} has no parameter `{key}`; its parameters are {:?}", self.what, self.accepted),
        )
    }
}

/// A dict of named floats (the inverse of [`Keywords`]: what `__reduce__` and the
/// `parameters` getters return).
pub(crate) fn float_dict<'py>(
    py: Python<'py>,
    fields: &[(&str, f64)],
) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    let dict = pyo3::types::PyDict::new(py);
    for (name, value) in fields {
        dict.set_item(name, value)?;
    }
    Ok(dict)
}

/// An input matrix: any two-dimensional array-like of numbers, as its rows (copied: the
/// crate's matrix inputs are rows of `Vec`s).
pub(crate) fn rows(name: &str, value: &Bound<'_, PyAny>) -> PyResult<Vec<Vec<f64>>> {
    let py = value.py();
    let converted = py.import("numpy")?.call_method1("asarray", (value, "float64"))?;
    let array = converted
        .extract::<numpy::PyReadonlyArray2<'_, f64>>()
        .map_err(|_| PyValueError::new_err(format!("`{name}` must be a two-dimensional array of numbers")))?;
    Ok(array.as_array().rows().into_iter().map(|r| r.to_vec()).collect())
}

/// A matrix output: `rows` (all of one length) as a two-dimensional float64 array.
pub(crate) fn matrix<'py>(py: Python<'py>, rows: &[Vec<f64>]) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    numpy::PyArray2::from_vec2(py, rows).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// Table 3-1's subject `subject` (numbered 1 to 16, as the thesis numbers them).
pub(crate) fn table_3_1_subject(
    subject: usize,
) -> PyResult<&'static musculotendon::thesis::ChapterThreeSubject> {
    let table = &musculotendon::thesis::TABLE_3_1;
    subject.checked_sub(1).and_then(|i| table.get(i)).ok_or_else(|| {
        PyValueError::new_err(format!(
            "subject {subject}: Table 3-1 numbers its subjects 1 to {}",
            table.len()
        ))
    })
}

/// The entry `key` of the dict `what` (named in the error where it is missing).
pub(crate) fn required<'py>(
    dict: &Bound<'py, pyo3::types::PyDict>,
    what: &str,
    key: &str,
) -> PyResult<Bound<'py, PyAny>> {
    dict.get_item(key)?.ok_or_else(|| PyValueError::new_err(format!("{what} has no `{key}`")))
}

/// A `ValueError` (`message(key)`) for the first key of `dict` that `known` does not accept:
/// a misspelt key is an error, never silently ignored.
pub(crate) fn reject_unknown(
    dict: &Bound<'_, pyo3::types::PyDict>,
    known: impl Fn(&str) -> bool,
    message: impl Fn(&str) -> String,
) -> PyResult<()> {
    for key in dict.keys() {
        let key: String = key.extract()?;
        if !known(&key) {
            return Err(PyValueError::new_err(message(&key)));
        }
    }
    Ok(())
}
