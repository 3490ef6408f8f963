//! The lab-data readers: OpenSim's `.sto`/`.mot`, `.trc` and `.osim`, C3D, CSV and a
//! MuscleAnalysis's outputs, as dicts of numpy arrays in SI (the crate's readers convert
//! units; angles in rad).

use crate::convert::*;
use crate::units::{DeGrooteUnit, Millard2012Unit, RigidTendonUnit, Thelen2003Unit};
use musculotendon::io::osim::{Coordinate, CoordinateKind, MuscleModel};
use musculotendon::io::{
    self as lab, Angles, CsvOptions, Markers, MuscleAnalysis, OsimModel, Table, TimeBase,
};
use pyo3::types::PyDict;

/// A table as a dict: `time` (s), `columns` (label → array, SI) and `units` (label → unit).
fn table_dict<'py>(py: Python<'py>, table: &Table) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("time", PyArray1::from_slice(py, table.time()))?;
    let (columns, units) = (PyDict::new(py), PyDict::new(py));
    for ((label, unit), values) in table.labels().iter().zip(table.units()).zip(table.columns()) {
        columns.set_item(label, PyArray1::from_slice(py, values))?;
        units.set_item(label, unit)?;
    }
    d.set_item("columns", columns)?;
    d.set_item("units", units)?;
    Ok(d)
}

/// Markers as a dict: `labels`, `rate` (Hz), `start_time` (s) and `positions` (m, an array
/// of shape markers × frames × 3, NaN where a marker is missing).
fn markers_dict<'py>(py: Python<'py>, markers: &Markers) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("labels", markers.labels.clone())?;
    d.set_item("rate", markers.rate)?;
    d.set_item("start_time", markers.start_time)?;
    let frames = markers.frames();
    let flat: Vec<f64> = markers.positions.iter().flat_map(|m| m.iter().flatten().copied()).collect();
    d.set_item("positions", PyArray1::from_vec(py, flat).reshape([markers.labels.len(), frames, 3])?)?;
    Ok(d)
}

/// Reads a `.sto` or `.mot` file (`musculotendon::io::read_sto`): the columns labelled in
/// `angles` are angles (`angles=[]`: none), or, given `model` (the path of an `.osim`, or
/// the dict `read_osim` returned), its rotational coordinates are; their degrees
/// (`inDegrees=yes`) are converted to rad. A file in degrees with neither, or with a column
/// the model cannot classify, is refused (a `ValueError` naming the columns). A dict: `name`
/// (a Storage header's, or None), `header` (key → value), `in_degrees`, `time` (s),
/// `columns` (label → array) and `units` (label → unit).
#[pyfunction]
#[pyo3(signature = (path, *, angles = None, model = None))]
fn read_sto<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    angles: Option<Vec<String>>,
    model: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let coordinates = model.map(|m| model_coordinates(&m)).transpose()?;
    let labels: Vec<&str> = angles.iter().flatten().map(String::as_str).collect();
    let angles = match (&coordinates, angles.is_some()) {
        (Some(_), true) => {
            return Err(PyValueError::new_err("give `angles` or `model`, not both"));
        }
        (Some(coordinates), false) => Angles::Coordinates(coordinates),
        (None, true) => Angles::Columns(&labels),
        (None, false) => Angles::None,
    };
    let storage = py.detach(|| lab::read_sto(&path, angles)).map_err(to_py)?;
    let d = table_dict(py, &storage.table)?;
    d.set_item("name", storage.name.clone())?;
    let header = PyDict::new(py);
    for (key, value) in &storage.header {
        header.set_item(key, value)?;
    }
    d.set_item("header", header)?;
    d.set_item("in_degrees", storage.in_degrees)?;
    Ok(d)
}

/// A coordinate's kind as `read_osim` names it.
fn kind_name(kind: CoordinateKind) -> &'static str {
    match kind {
        CoordinateKind::Rotational => "rotational",
        CoordinateKind::Translational => "translational",
        CoordinateKind::Unknown => "unknown",
    }
}

/// The coordinates of `model`: the path of an `.osim`, or the dict `read_osim` returned
/// (its `coordinates`, name → {"joint", "kind"}).
fn model_coordinates(model: &Bound<'_, PyAny>) -> PyResult<Vec<Coordinate>> {
    let Ok(dict) = model.cast::<PyDict>() else {
        let path: std::path::PathBuf = model.extract()?;
        return Ok(lab::read_osim(&path).map_err(to_py)?.coordinates);
    };
    let coordinates = required(dict, "the model", "coordinates")?;
    let coordinates = coordinates
        .cast::<PyDict>()
        .map_err(|_| PyValueError::new_err("the model's `coordinates` must be a dict"))?;
    coordinates
        .iter()
        .map(|(name, entry)| {
            let name: String = name.extract()?;
            let entry = entry.cast::<PyDict>().map_err(|_| {
                PyValueError::new_err(format!("coordinate `{name}`: must be a dict of `joint` and `kind`"))
            })?;
            let what = format!("coordinate `{name}`");
            let joint: String = required(entry, &what, "joint")?.extract()?;
            let kind: String = required(entry, &what, "kind")?.extract()?;
            let kind = [CoordinateKind::Rotational, CoordinateKind::Translational, CoordinateKind::Unknown]
                .into_iter()
                .find(|k| kind_name(*k) == kind)
                .ok_or_else(|| {
                    PyValueError::new_err(format!(
                        "{what}: kind `{kind}` must be \"rotational\", \"translational\" or \"unknown\""
                    ))
                })?;
            Ok(Coordinate { name, joint, kind })
        })
        .collect()
}

/// Reads a CSV file (`musculotendon::io::read_csv`): header cells `label [unit]` (units
/// converted to SI), rows of numbers, lines starting with `comment` skipped ("": none); times from the column `time_column`, or, given
/// `rate` (Hz), row i at `start + i / rate` s. A dict: `time`, `columns`, `units`.
#[pyfunction]
#[pyo3(signature = (path, *, delimiter = ",", comment = "#", time_column = "time", rate = None, start = 0.0))]
fn read_csv<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    delimiter: &str,
    comment: &str,
    time_column: &str,
    rate: Option<f64>,
    start: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let byte = |what: &str, s: &str| match s.as_bytes() {
        [b] => Ok(*b),
        _ => Err(PyValueError::new_err(format!("`{what}` must be one ASCII character, not {s:?}"))),
    };
    let options = CsvOptions {
        delimiter: byte("delimiter", delimiter)?,
        comment: if comment.is_empty() { None } else { Some(byte("comment", comment)?) },
        time: match rate {
            Some(rate) => TimeBase::Rate { rate, start },
            None => TimeBase::Column(time_column.to_owned()),
        },
    };
    let table = py.detach(|| lab::read_csv(&path, &options)).map_err(to_py)?;
    table_dict(py, &table)
}

/// Reads a `.trc` marker file (`musculotendon::io::read_trc`): a dict of `labels`, `rate`
/// (Hz), `start_time` (s) and `positions` (m, markers × frames × 3, NaN where missing).
#[pyfunction]
fn read_trc<'py>(py: Python<'py>, path: std::path::PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let markers = py.detach(|| lab::read_trc(&path)).map_err(to_py)?;
    markers_dict(py, &markers)
}

/// Reads a C3D file (`musculotendon::io::read_c3d`; Intel, DEC and MIPS, integer and
/// float): a dict of `markers` (as `read_trc`'s, in m), `analog` (the channels scaled to
/// their units at the analog rate, as a table dict with time 0 at the first frame; None
/// where the file has none) and `parameters` ("GROUP:NAME" → a list of strings or numbers).
#[pyfunction]
fn read_c3d<'py>(py: Python<'py>, path: std::path::PathBuf) -> PyResult<Bound<'py, PyDict>> {
    use musculotendon::io::c3d::ParameterValue;
    let file = py.detach(|| lab::read_c3d(&path)).map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("markers", markers_dict(py, &file.markers)?)?;
    match &file.analog {
        Some(analog) => d.set_item("analog", table_dict(py, &Table::from_trial(analog))?)?,
        None => d.set_item("analog", py.None())?,
    }
    let parameters = PyDict::new(py);
    for p in &file.parameters {
        let key = format!("{}:{}", p.group, p.name);
        match &p.value {
            ParameterValue::Text(strings) => parameters.set_item(key, strings.clone())?,
            _ => parameters.set_item(key, p.numbers().unwrap_or_default())?,
        }
    }
    d.set_item("parameters", parameters)?;
    Ok(d)
}

/// Reads an OpenSim model (`musculotendon::io::read_osim`): a dict of `name`,
/// `coordinates` (name → {"joint", "kind": "rotational", "translational" or "unknown"}) and
/// `muscles` (name → {"class", "unit": the crate's unit of it, every flag of the file
/// applied (`OsimMuscle::unit`) — a DeGrooteUnit, Millard2012Unit, Thelen2003Unit or
/// RigidTendonUnit — or None where the crate does not model it, "unsupported": why (or
/// None), "ignore_tendon_compliance",
/// "ignore_activation_dynamics", "applies_force"}).
#[pyfunction]
fn read_osim<'py>(py: Python<'py>, path: std::path::PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let model: OsimModel = py.detach(|| lab::read_osim(&path)).map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("name", &model.name)?;
    let coordinates = PyDict::new(py);
    for c in &model.coordinates {
        let entry = PyDict::new(py);
        entry.set_item("joint", &c.joint)?;
        entry.set_item("kind", kind_name(c.kind))?;
        coordinates.set_item(&c.name, entry)?;
    }
    d.set_item("coordinates", coordinates)?;
    let muscles = PyDict::new(py);
    for m in &model.muscles {
        let entry = PyDict::new(py);
        entry.set_item("class", &m.class)?;
        // The crate's one way from a muscle to its unit decides what is supported.
        let flags = m.flags();
        let unit: PyResult<Bound<'py, PyAny>> = match (m.unit(), &m.model) {
            (Err(e), _) => Err(to_py(e)),
            (Ok(u), MuscleModel::DeGroote(p)) => {
                Ok(Bound::new(py, DeGrooteUnit::with_unit(u, *p, flags))?.into_any())
            }
            (Ok(u), MuscleModel::Millard(p)) => {
                Ok(Bound::new(py, Millard2012Unit::with_unit(u, **p, flags))?.into_any())
            }
            (Ok(u), MuscleModel::Thelen(p)) => {
                Ok(Bound::new(py, Thelen2003Unit::with_unit(u, *p, flags))?.into_any())
            }
            (Ok(u), MuscleModel::RigidTendon(p)) => {
                Ok(Bound::new(py, RigidTendonUnit::with_unit(u, (**p).clone()))?.into_any())
            }
            (Ok(_), MuscleModel::Unsupported { .. }) => Err(PyValueError::new_err("unsupported")),
        };
        match unit {
            Ok(unit) => {
                entry.set_item("unit", unit)?;
                entry.set_item("unsupported", py.None())?;
            }
            Err(e) => {
                entry.set_item("unit", py.None())?;
                entry.set_item("unsupported", e.value(py).str()?)?;
            }
        }
        entry.set_item("ignore_tendon_compliance", m.ignore_tendon_compliance)?;
        entry.set_item("ignore_activation_dynamics", m.ignore_activation_dynamics)?;
        entry.set_item("applies_force", m.applies_force)?;
        muscles.set_item(&m.name, entry)?;
    }
    d.set_item("muscles", muscles)?;
    Ok(d)
}

/// Reads an OpenSim MuscleAnalysis's outputs in `directory` (`<prefix>_MuscleAnalysis_Length.sto`
/// and every `…_MomentArm_<coordinate>.sto`): a dict of `lengths` (a table dict, m) and
/// `moment_arms` (coordinate → a table dict, m; OpenSim's sign, r = −∂l/∂q).
#[pyfunction]
#[pyo3(signature = (directory, *, prefix))]
fn read_muscle_analysis<'py>(
    py: Python<'py>,
    directory: std::path::PathBuf,
    prefix: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let analysis = py.detach(|| MuscleAnalysis::read(&directory, prefix)).map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("lengths", table_dict(py, &analysis.lengths)?)?;
    let arms = PyDict::new(py);
    for (coordinate, table) in &analysis.moment_arms {
        arms.set_item(coordinate, table_dict(py, table)?)?;
    }
    d.set_item("moment_arms", arms)?;
    Ok(d)
}

/// A table from `time` (s) and `columns` (label → array, in the dict's order), with
/// `units` (label → unit; "" for a label left out), every column as long as `time`.
fn table_from(
    time: &Bound<'_, PyAny>,
    columns: &Bound<'_, PyDict>,
    units: Option<&Bound<'_, PyDict>>,
) -> PyResult<Table> {
    let time = contiguous(&series("time", time)?).into_owned();
    let mut labels = Vec::new();
    let mut values = Vec::new();
    for (label, column) in columns.iter() {
        let label: String = label.extract()?;
        let column = contiguous(&series(&label, &column)?).into_owned();
        labels.push(label);
        values.push(column);
    }
    if let Some(given) = units {
        reject_unknown(
            given,
            |key| labels.iter().any(|l| l == key),
            |key| format!("`units` names `{key}`, which is not a column"),
        )?;
    }
    let units: Vec<String> = labels
        .iter()
        .map(|l| -> PyResult<String> {
            match units.map(|u| u.get_item(l)).transpose()?.flatten() {
                Some(unit) => unit.extract(),
                None => Ok(String::new()),
            }
        })
        .collect::<PyResult<_>>()?;
    Table::from_columns(labels, units, time, values).map_err(to_py)
}

/// Writes a `.sto` that OpenSim reads (`musculotendon::io::write_sto`, an OpenSim 4
/// header named `name`): `time` (s) and `columns` (label → array, in order), with `units`.
#[pyfunction]
#[pyo3(signature = (path, *, name, time, columns, units = None))]
fn write_sto(
    path: std::path::PathBuf,
    name: &str,
    time: &Bound<'_, PyAny>,
    columns: &Bound<'_, PyDict>,
    units: Option<Bound<'_, PyDict>>,
) -> PyResult<()> {
    let table = table_from(time, columns, units.as_ref())?;
    lab::write_sto(&path, name, &table).map_err(to_py)
}

/// Writes a CSV (`musculotendon::io::write_csv`): a `time [s]` column, then `label [unit]`
/// columns, as `read_csv` reads them back.
#[pyfunction]
#[pyo3(signature = (path, *, time, columns, units = None))]
fn write_csv(
    path: std::path::PathBuf,
    time: &Bound<'_, PyAny>,
    columns: &Bound<'_, PyDict>,
    units: Option<Bound<'_, PyDict>>,
) -> PyResult<()> {
    let table = table_from(time, columns, units.as_ref())?;
    lab::write_csv(&path, &table).map_err(to_py)
}

/// Writes a C3D (`musculotendon::io::write_c3d`, float, Intel): `markers` as `read_c3d` and
/// `read_trc` return them (`labels`, `rate` Hz, `start_time` s, `positions` m, markers ×
/// frames × 3, NaN where missing) and, optionally, `analog` as a table dict (`time` on a
/// uniform grid, `columns`, `units`).
#[pyfunction]
#[pyo3(signature = (path, *, markers, analog = None))]
fn write_c3d(
    path: std::path::PathBuf,
    markers: &Bound<'_, PyDict>,
    analog: Option<Bound<'_, PyDict>>,
) -> PyResult<()> {
    let labels: Vec<String> = required(markers, "`markers`", "labels")?.extract()?;
    let rate: f64 = required(markers, "`markers`", "rate")?.extract()?;
    let start_time: f64 = match markers.get_item("start_time")? {
        Some(v) => v.extract()?,
        None => 0.0,
    };
    let positions = required(markers, "`markers`", "positions")?;
    let positions = positions
        .py()
        .import("numpy")?
        .call_method1("asarray", (positions, "float64"))?
        .extract::<numpy::PyReadonlyArray3<'_, f64>>()
        .map_err(|_| PyValueError::new_err("`positions` must be markers × frames × 3 (m)"))?;
    let view = positions.as_array();
    let (count, frames, axes) = view.dim();
    if count != labels.len() || axes != 3 {
        return Err(PyValueError::new_err(format!(
            "`positions` is {count} × {frames} × {axes}: it must be {} markers × frames × 3",
            labels.len()
        )));
    }
    let positions: Vec<Vec<[f64; 3]>> = (0..count)
        .map(|m| (0..frames).map(|f| [view[[m, f, 0]], view[[m, f, 1]], view[[m, f, 2]]]).collect())
        .collect();
    let markers = Markers { labels, rate, start_time, positions };
    let analog = match &analog {
        None => None,
        Some(d) => {
            let table = table_from(
                &required(d, "`analog`", "time")?,
                &required(d, "`analog`", "columns")?.cast_into()?,
                d.get_item("units")?.map(|u| u.cast_into::<PyDict>()).transpose()?.as_ref(),
            )?;
            Some(table.to_trial(1e-6).map_err(to_py)?)
        }
    };
    lab::write_c3d(&path, &markers, analog.as_ref()).map_err(to_py)
}

/// A table dict (`time`, `columns`, `units`, as the readers return it) resampled at `rate`
/// (Hz) onto a uniform time base through OpenSim's SimmSpline of each column
/// (`musculotendon::io::Table::resample`): a table of uneven times (an OpenSim forward
/// simulation's) made a uniform trial out loud. A table dict (`time`, `columns`, `units`;
/// a `.sto`'s name, header and in_degrees are not carried over) with `resampling`: rows,
/// samples, rate, smallest_interval and largest_interval (s).
#[pyfunction]
#[pyo3(signature = (table, *, rate))]
fn resample<'py>(py: Python<'py>, table: &Bound<'py, PyDict>, rate: f64) -> PyResult<Bound<'py, PyDict>> {
    reject_unknown(
        table,
        |k| matches!(k, "time" | "columns" | "units" | "name" | "header" | "in_degrees"),
        |k| format!("the table has an entry `{k}` a table does not have"),
    )?;
    let columns = required(table, "the table", "columns")?;
    let columns = columns.cast::<PyDict>().map_err(|_| PyValueError::new_err("`columns` must be a dict"))?;
    let units = table.get_item("units")?;
    let units = units
        .as_ref()
        .map(|u| u.cast::<PyDict>())
        .transpose()
        .map_err(|_| PyValueError::new_err("`units` must be a dict"))?;
    let source = table_from(&required(table, "the table", "time")?, columns, units)?;
    let (trial, report) = py.detach(|| source.resample(rate)).map_err(to_py)?;
    let d = table_dict(py, &Table::from_trial(&trial))?;
    let r = float_dict(
        py,
        &[
            ("rate", report.rate),
            ("smallest_interval", report.smallest_interval),
            ("largest_interval", report.largest_interval),
        ],
    )?;
    r.set_item("rows", report.rows)?;
    r.set_item("samples", report.samples)?;
    d.set_item("resampling", r)?;
    Ok(d)
}

/// Adds this module's functions and classes to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(resample, m)?)?;
    m.add_function(wrap_pyfunction!(read_sto, m)?)?;
    m.add_function(wrap_pyfunction!(read_csv, m)?)?;
    m.add_function(wrap_pyfunction!(read_trc, m)?)?;
    m.add_function(wrap_pyfunction!(read_c3d, m)?)?;
    m.add_function(wrap_pyfunction!(read_osim, m)?)?;
    m.add_function(wrap_pyfunction!(read_muscle_analysis, m)?)?;
    m.add_function(wrap_pyfunction!(write_sto, m)?)?;
    m.add_function(wrap_pyfunction!(write_csv, m)?)?;
    m.add_function(wrap_pyfunction!(write_c3d, m)?)?;
    Ok(())
}
