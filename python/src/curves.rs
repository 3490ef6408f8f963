//! The crate's curves as functions of numpy arrays: the thesis's, OpenSim's (De Groote,
//! Millard, Thelen) and MuJoCo's.

use crate::convert::*;
use musculotendon::force_length::{OttenForceLength, QuadraticPassiveForceLength};
use musculotendon::force_velocity::HillForceVelocity;
use musculotendon::opensim::{
    DeGrooteActiveForceLength, DeGrooteForceVelocity, DeGrootePassiveForceLength, DeGrooteTendonCurve,
    MillardActiveForceLength, MillardActiveForceLengthParameters, MillardFiberForceLength,
    MillardForceVelocity, MillardTendonCurve,
};
use musculotendon::{ForceLength, ForceVelocity, TendonCurve};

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

/// Adds this module's functions and classes to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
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
    Ok(())
}
