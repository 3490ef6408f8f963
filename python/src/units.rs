//! Musculotendon units: OpenSim's De Groote, Millard and Thelen muscles.

use crate::convert::*;

/// OpenSim's `DeGrooteFregly2016Muscle` as a musculotendon unit (activation, fibre,
/// fixed-width pennation and compliant tendon in series), driven by MTU length and
/// excitation. Parameters are OpenSim's property names, in SI, as keywords; those left out
/// take OpenSim's defaults.
#[pyclass(module = "musculotendon._musculotendon", frozen)]
struct DeGrooteUnit {
    unit: musculotendon::musculotendon::DeGrooteUnit<f64>,
    parameters: musculotendon::musculotendon::DeGrooteParameters<f64>,
}

#[pymethods]
impl DeGrooteUnit {
    #[new]
    #[pyo3(signature = (
        *, max_isometric_force, optimal_fiber_length, tendon_slack_length, pennation_angle_at_optimal = 0.0,
        max_contraction_velocity = 10.0, tendon_strain_at_one_norm_force = 0.049,
        passive_fiber_strain_at_one_norm_force = 0.6, active_force_width_scale = 1.0,
        activation_time_constant = 0.015, deactivation_time_constant = 0.060, activation_dynamics_smoothing = 0.1,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        max_isometric_force: f64,
        optimal_fiber_length: f64,
        tendon_slack_length: f64,
        pennation_angle_at_optimal: f64,
        max_contraction_velocity: f64,
        tendon_strain_at_one_norm_force: f64,
        passive_fiber_strain_at_one_norm_force: f64,
        active_force_width_scale: f64,
        activation_time_constant: f64,
        deactivation_time_constant: f64,
        activation_dynamics_smoothing: f64,
    ) -> PyResult<Self> {
        let parameters = musculotendon::musculotendon::DeGrooteParameters {
            max_isometric_force,
            optimal_fiber_length,
            tendon_slack_length,
            pennation_angle_at_optimal,
            max_contraction_velocity,
            tendon_strain_at_one_norm_force,
            passive_fiber_strain_at_one_norm_force,
            active_force_width_scale,
            activation_time_constant,
            deactivation_time_constant,
            activation_dynamics_smoothing,
        };
        let unit = musculotendon::musculotendon::MusculotendonUnit::de_groote(&parameters).map_err(to_py)?;
        Ok(Self { unit, parameters })
    }

    /// A trial from MTU length (m) and excitation (0–1) sampled every `sample_interval` s,
    /// starting at equilibrium with `initial_activation`, by the crate's implicit
    /// fixed-step integrator (BDF2) at the data's rate, with the GIL released. A dict of
    /// arrays: activation, fiber_length (m), fiber_velocity (m/s), pennation (rad),
    /// tendon_length (m), tendon_force (N), fiber_force (N).
    #[pyo3(signature = (*, mtu_length, excitation, sample_interval, initial_activation))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        mtu_length: &Bound<'py, PyAny>,
        excitation: &Bound<'py, PyAny>,
        sample_interval: f64,
        initial_activation: f64,
    ) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        use musculotendon::musculotendon::{FixedStep, MusculotendonTrial, Start};
        let (l, e) = (series("mtu_length", mtu_length)?, series("excitation", excitation)?);
        let (l, e) = (contiguous(&l), contiguous(&e));
        let unit = &self.unit;
        let out = py
            .detach(|| {
                unit.simulate(
                    &MusculotendonTrial {
                        mtu_length: &l,
                        excitation: &e,
                        sample_interval,
                        start: Start::Equilibrium { activation: initial_activation },
                    },
                    &FixedStep::default(),
                )
            })
            .map_err(to_py)?;
        let d = pyo3::types::PyDict::new(py);
        for (name, values) in [
            ("activation", out.activation),
            ("fiber_length", out.fiber_length),
            ("fiber_velocity", out.fiber_velocity),
            ("pennation", out.pennation),
            ("tendon_length", out.tendon_length),
            ("tendon_force", out.tendon_force),
            ("fiber_force", out.fiber_force),
        ] {
            d.set_item(name, PyArray1::from_vec(py, values))?;
        }
        Ok(d)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let p = &slf.get().parameters;
        reduce(
            slf.as_any(),
            &[
                ("max_isometric_force", p.max_isometric_force),
                ("optimal_fiber_length", p.optimal_fiber_length),
                ("tendon_slack_length", p.tendon_slack_length),
                ("pennation_angle_at_optimal", p.pennation_angle_at_optimal),
                ("max_contraction_velocity", p.max_contraction_velocity),
                ("tendon_strain_at_one_norm_force", p.tendon_strain_at_one_norm_force),
                ("passive_fiber_strain_at_one_norm_force", p.passive_fiber_strain_at_one_norm_force),
                ("active_force_width_scale", p.active_force_width_scale),
                ("activation_time_constant", p.activation_time_constant),
                ("deactivation_time_constant", p.deactivation_time_constant),
                ("activation_dynamics_smoothing", p.activation_dynamics_smoothing),
            ],
        )
    }

    fn __repr__(&self) -> String {
        let p = &self.parameters;
        format!(
            "DeGrooteUnit(max_isometric_force={}, optimal_fiber_length={}, tendon_slack_length={}, ...)",
            p.max_isometric_force, p.optimal_fiber_length, p.tendon_slack_length
        )
    }
}

/// Adds this module's functions and classes to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<DeGrooteUnit>()?;
    Ok(())
}
