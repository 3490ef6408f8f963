//! Chapter 4's pennation models over trials.

use crate::convert::*;
use crate::muscles::OneElementThesisMuscle;
use musculotendon::geometry::{ConstantArea, ConstantVolume};

/// A geometric pennation model of chapter 4 (Eq. 4-1 to 4-12): `constant_thickness()`
/// (1D), `constant_area(compliance)` (2D) or `constant_volume(compliance, shape_factor)`
/// (3D), with the aponeurosis compliance C_apo and the shape factor n.
#[pyclass(module = "musculotendon._musculotendon", frozen)]
struct PennationModel {
    model: GeometryModel,
}

enum GeometryModel {
    Thickness,
    Area(f64),
    Volume(f64, f64),
}

#[pymethods]
impl PennationModel {
    /// The 1D model: constant muscle thickness (Eq. 4-1 to 4-3).
    #[staticmethod]
    fn constant_thickness() -> Self {
        Self { model: GeometryModel::Thickness }
    }

    /// The 2D model: constant fascicle-plane area with aponeurosis compliance C_apo (Eq. 4-4 to 4-7).
    #[staticmethod]
    #[pyo3(signature = (*, compliance))]
    fn constant_area(compliance: f64) -> PyResult<Self> {
        ConstantArea::new(compliance).map_err(to_py)?;
        Ok(Self { model: GeometryModel::Area(compliance) })
    }

    /// The 3D model: constant volume with C_apo and the shape factor n (Eq. 4-8 to 4-12).
    #[staticmethod]
    #[pyo3(signature = (*, compliance, shape_factor))]
    fn constant_volume(compliance: f64, shape_factor: f64) -> PyResult<Self> {
        ConstantVolume::new(compliance, shape_factor).map_err(to_py)?;
        Ok(Self { model: GeometryModel::Volume(compliance, shape_factor) })
    }

    /// Fascicle length and pennation over a trial (`geometry::solve_trial`): belly length
    /// (m) and activation (0–1) every `sample_interval` s, the initial state (l_f,i in m,
    /// β_i in rad) at sample `start`, the force from `muscle` (a thesis one-element muscle).
    /// `periodic` for one crank cycle (the run starts at `start` and wraps); `initial_load`
    /// "fascicle_force" (an initial state read off an active trial) or "unloaded". A dict of
    /// arrays: fascicle_length (m), pennation (rad), fascicle_velocity (m/s),
    /// aponeurosis_length (m), muscle_thickness (m), force_along_line_of_action (N).
    #[pyo3(signature = (
        muscle, *, belly_length, activation, sample_interval, start, initial_fascicle_length, initial_pennation,
        periodic = true, initial_load = "fascicle_force",
    ))]
    #[allow(clippy::too_many_arguments)]
    fn solve_trial<'py>(
        &self,
        py: Python<'py>,
        muscle: &OneElementThesisMuscle,
        belly_length: &Bound<'py, PyAny>,
        activation: &Bound<'py, PyAny>,
        sample_interval: f64,
        start: usize,
        initial_fascicle_length: f64,
        initial_pennation: f64,
        periodic: bool,
        initial_load: &str,
    ) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        use musculotendon::geometry::{
            ConstantThickness, GeometryTrial, InitialLoad, SolverSettings, solve_trial,
        };
        let initial_load = match initial_load {
            "fascicle_force" => InitialLoad::FascicleForce,
            "unloaded" => InitialLoad::Unloaded,
            other => {
                return Err(PyValueError::new_err(format!(
                    "initial_load `{other}`: must be \"fascicle_force\" or \"unloaded\""
                )));
            }
        };
        let (l, a) = (series("belly_length", belly_length)?, series("activation", activation)?);
        let (l, a) = (contiguous(&l), contiguous(&a));
        let trial = GeometryTrial {
            belly_length: &l,
            activation: &a,
            sample_interval,
            boundary: boundary(periodic),
            start,
            initial_fascicle_length,
            initial_pennation,
            initial_load,
        };
        let force = muscle.kernel.muscle();
        let settings = SolverSettings::default();
        let out = py
            .detach(|| match self.model {
                GeometryModel::Thickness => solve_trial(&ConstantThickness, force, &trial, &settings),
                GeometryModel::Area(c) => solve_trial(&ConstantArea::new(c)?, force, &trial, &settings),
                GeometryModel::Volume(c, n) => {
                    solve_trial(&ConstantVolume::new(c, n)?, force, &trial, &settings)
                }
            })
            .map_err(to_py)?;
        let d = pyo3::types::PyDict::new(py);
        for (name, values) in [
            ("fascicle_length", out.fascicle_length),
            ("pennation", out.pennation),
            ("fascicle_velocity", out.fascicle_velocity),
            ("aponeurosis_length", out.aponeurosis_length),
            ("muscle_thickness", out.muscle_thickness),
            ("force_along_line_of_action", out.force_along_line_of_action),
        ] {
            d.set_item(name, PyArray1::from_vec(py, values))?;
        }
        Ok(d)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        match slf.get().model {
            GeometryModel::Thickness => reduce_by(slf.as_any(), Some("constant_thickness"), &[]),
            GeometryModel::Area(c) => reduce_by(slf.as_any(), Some("constant_area"), &[("compliance", c)]),
            GeometryModel::Volume(c, n) => {
                reduce_by(slf.as_any(), Some("constant_volume"), &[("compliance", c), ("shape_factor", n)])
            }
        }
    }

    fn __repr__(&self) -> String {
        match self.model {
            GeometryModel::Thickness => "PennationModel.constant_thickness()".into(),
            GeometryModel::Area(c) => format!("PennationModel.constant_area(compliance={c})"),
            GeometryModel::Volume(c, n) => {
                format!("PennationModel.constant_volume(compliance={c}, shape_factor={n})")
            }
        }
    }
}

/// Adds this module's functions and classes to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PennationModel>()?;
    Ok(())
}
