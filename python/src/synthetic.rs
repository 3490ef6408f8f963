//! The synthetic labs: trials with their truth.

use crate::convert::*;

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
    let who = table_3_1_subject(subject)?;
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
    // The geometric models' initial state: the frame digitised at 270° (its sample index).
    d.set_item("initial_index", t.initial_index)?;
    d.set_item("initial_fascicle_length", t.initial_fascicle_length)?;
    d.set_item("initial_pennation", t.initial_pennation)?;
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

/// Adds this module's functions and classes to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(synthetic_trial, m)?)?;
    Ok(())
}
