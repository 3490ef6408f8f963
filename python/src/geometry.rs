//! Chapter 4's pennation models over trials.

use crate::convert::*;
use crate::muscles::OneElementThesisMuscle;
use musculotendon::geometry::{
    ConstantArea, ConstantVolume, GeometryTrial, InitialLoad, MeasuredTrial, TrialScore,
};
use pyo3::types::PyDict;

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
        use musculotendon::geometry::{ConstantThickness, SolverSettings, solve_trial};
        let initial_load = self::initial_load(initial_load)?;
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

/// `initial_load`: "fascicle_force" (an initial state read off an active trial) or "unloaded".
fn initial_load(name: &str) -> PyResult<InitialLoad> {
    match name {
        "fascicle_force" => Ok(InitialLoad::FascicleForce),
        "unloaded" => Ok(InitialLoad::Unloaded),
        other => Err(PyValueError::new_err(format!(
            "initial_load `{other}`: must be \"fascicle_force\" or \"unloaded\""
        ))),
    }
}

/// One trial of a sweep, read from its dict while the GIL is held: the arrays (read in
/// place where contiguous) and the scalars `PennationModel.solve_trial` takes.
struct SweepTrial<'py> {
    muscle: Bound<'py, OneElementThesisMuscle>,
    arrays: [PyReadonlyArray1<'py, f64>; 4],
    sample_interval: f64,
    start: usize,
    initial_fascicle_length: f64,
    initial_pennation: f64,
    periodic: bool,
    initial_load: InitialLoad,
}

/// The keys of a sweep trial's dict.
const SWEEP_KEYS: [&str; 11] = [
    "muscle",
    "belly_length",
    "activation",
    "measured_fascicle_length",
    "measured_pennation",
    "sample_interval",
    "start",
    "initial_fascicle_length",
    "initial_pennation",
    "periodic",
    "initial_load",
];

impl<'py> SweepTrial<'py> {
    fn read(k: usize, dict: &Bound<'py, PyDict>) -> PyResult<Self> {
        let context = |e: PyErr| PyValueError::new_err(format!("trial {k}: {}", e.value(dict.py())));
        reject_unknown(
            dict,
            |key| SWEEP_KEYS.contains(&key),
            |key| format!("trial {k} has no key `{key}`; its keys are {SWEEP_KEYS:?}"),
        )?;
        let what = format!("trial {k}");
        let get = |key: &str| required(dict, &what, key);
        let optional = |key: &str| dict.get_item(key);
        let array = |key: &str| get(key).and_then(|v| series(key, &v)).map_err(context);
        Ok(Self {
            muscle: get("muscle")?.cast_into::<OneElementThesisMuscle>().map_err(|_| {
                PyValueError::new_err(format!("trial {k}: `muscle` must be a OneElementThesisMuscle"))
            })?,
            arrays: [
                array("belly_length")?,
                array("activation")?,
                array("measured_fascicle_length")?,
                array("measured_pennation")?,
            ],
            sample_interval: get("sample_interval")?.extract().map_err(context)?,
            start: get("start")?.extract().map_err(context)?,
            initial_fascicle_length: get("initial_fascicle_length")?.extract().map_err(context)?,
            initial_pennation: get("initial_pennation")?.extract().map_err(context)?,
            periodic: optional("periodic")?
                .map(|v| v.extract())
                .transpose()
                .map_err(context)?
                .unwrap_or(true),
            initial_load: match optional("initial_load")? {
                Some(v) => initial_load(&v.extract::<String>().map_err(context)?).map_err(context)?,
                None => InitialLoad::FascicleForce,
            },
        })
    }
}

/// The five scores of `TrialScore`, in the order the sweep's dict names them.
const SCORES: [&str; 5] = [
    "fascicle_length_r_squared",
    "fascicle_length_rmse",
    "pennation_r_squared",
    "pennation_rmse",
    "gearing_difference",
];

fn scores(s: &TrialScore<f64>) -> [f64; 5] {
    [
        s.fascicle_length_r_squared,
        s.fascicle_length_rmse,
        s.pennation_r_squared,
        s.pennation_rmse,
        s.gearing_difference,
    ]
}

/// The (C_apo, n) sweep of Figure 4-9 (thesis 4.2.4; `geometry::sweep`, or
/// `geometry::sweep_parallel` on every core where `parallel`): the 3D model (the 2D at
/// n = 0, the 1D at n = 0 and C_apo = 0) at every grid point over every trial, scored
/// against the trial's measurements. Each trial is a dict of `PennationModel.solve_trial`'s
/// arguments (`muscle`, `belly_length`, `activation`, `sample_interval`, `start`,
/// `initial_fascicle_length`, `initial_pennation`, optionally `periodic` and
/// `initial_load`) and the measured `measured_fascicle_length` (m) and
/// `measured_pennation` (rad). A dict: `compliances`, `shape_factors`, and per score
/// (fascicle_length_r_squared, fascicle_length_rmse — over l0 —, pennation_r_squared,
/// pennation_rmse — rad —, gearing_difference — measured − predicted) an array of the
/// mean over trials, compliances × shape factors, and under `per_trial` one of
/// compliances × shape factors × trials. r² is NaN where a prediction is constant.
#[pyfunction]
#[pyo3(signature = (*, compliances, shape_factors, trials, parallel = true))]
fn geometry_sweep<'py>(
    py: Python<'py>,
    compliances: &Bound<'py, PyAny>,
    shape_factors: &Bound<'py, PyAny>,
    trials: Vec<Bound<'py, PyDict>>,
    parallel: bool,
) -> PyResult<Bound<'py, PyDict>> {
    use musculotendon::geometry::{SolverSettings, sweep, sweep_parallel};
    let (c, n) = (series("compliances", compliances)?, series("shape_factors", shape_factors)?);
    let (c, n) = (contiguous(&c), contiguous(&n));
    let read: Vec<SweepTrial<'py>> =
        trials.iter().enumerate().map(|(k, d)| SweepTrial::read(k, d)).collect::<PyResult<_>>()?;
    let slices: Vec<[std::borrow::Cow<'_, [f64]>; 4]> =
        read.iter().map(|t| [0, 1, 2, 3].map(|i| contiguous(&t.arrays[i]))).collect();
    let measured: Vec<MeasuredTrial<'_, f64, _>> = read
        .iter()
        .zip(&slices)
        .map(|(t, [belly, activation, fascicle, pennation])| MeasuredTrial {
            muscle: t.muscle.get().kernel.muscle(),
            trial: GeometryTrial {
                belly_length: belly,
                activation,
                sample_interval: t.sample_interval,
                boundary: boundary(t.periodic),
                start: t.start,
                initial_fascicle_length: t.initial_fascicle_length,
                initial_pennation: t.initial_pennation,
                initial_load: t.initial_load,
            },
            fascicle_length: fascicle,
            pennation,
        })
        .collect();
    let settings = SolverSettings::default();
    let result = py
        .detach(|| {
            if parallel {
                sweep_parallel(&c, &n, &measured, &settings)
            } else {
                sweep(&c, &n, &measured, &settings)
            }
        })
        .map_err(to_py)?;
    let (nc, nn, nt) = (c.len(), n.len(), measured.len());
    let d = PyDict::new(py);
    d.set_item("compliances", PyArray1::from_slice(py, &c))?;
    d.set_item("shape_factors", PyArray1::from_slice(py, &n))?;
    let per_trial = PyDict::new(py);
    for (s, name) in SCORES.iter().enumerate() {
        let mean: Vec<f64> = result.points.iter().map(|p| scores(&p.mean)[s]).collect();
        d.set_item(name, PyArray1::from_vec(py, mean).reshape([nc, nn])?)?;
        let each: Vec<f64> =
            result.points.iter().flat_map(|p| p.per_trial.iter().map(move |t| scores(t)[s])).collect();
        per_trial.set_item(name, PyArray1::from_vec(py, each).reshape([nc, nn, nt])?)?;
    }
    d.set_item("per_trial", per_trial)?;
    Ok(d)
}

/// Adds this module's functions and classes to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PennationModel>()?;
    m.add_function(wrap_pyfunction!(geometry_sweep, m)?)?;
    Ok(())
}
