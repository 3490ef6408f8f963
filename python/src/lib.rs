//! Python bindings of `musculotendon` (the `musculotendon._musculotendon` extension
//! module; the Python package `musculotendon` re-exports it with docstrings and stubs).
//!
//! Conventions, as in the crate: SI units (m, s, N, rad), shortening velocity negative,
//! normalised quantities named so. Arrays are float64 numpy arrays; inputs are read in
//! place where they are contiguous (copied once otherwise), outputs are new arrays.
//! Long loops run with the GIL released. Errors carry the crate's message: bad input is
//! `ValueError`, a solver that did not converge is `RuntimeError`.

mod achilles;
mod calibration;
mod convert;
mod curves;
mod emg;
mod geometry;
mod io;
mod muscles;
mod synthetic;
mod units;
mod validation;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _musculotendon(m: &Bound<'_, PyModule>) -> PyResult<()> {
    curves::register(m)?;
    validation::register(m)?;
    muscles::register(m)?;
    units::register(m)?;
    geometry::register(m)?;
    achilles::register(m)?;
    calibration::register(m)?;
    synthetic::register(m)?;
    emg::register(m)?;
    io::register(m)?;
    Ok(())
}
