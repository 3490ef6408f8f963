//! Chapter 2's in vivo Achilles tendon force.

use crate::convert::*;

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

/// Adds this module's functions and classes to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(slack_length_from_cycling, m)?)?;
    Ok(())
}
