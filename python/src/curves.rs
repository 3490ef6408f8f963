//! The crate's curves as functions of numpy arrays: the thesis's, OpenSim's (De Groote,
//! Millard, Thelen) and MuJoCo's.

use crate::convert::*;
use musculotendon::force_length::{GaussianForceLength, OttenForceLength, QuadraticPassiveForceLength};
use musculotendon::force_velocity::HillForceVelocity;
use musculotendon::opensim::{
    DeGrooteActiveForceLength, DeGrooteForceVelocity, DeGrootePassiveForceLength, DeGrooteTendonCurve,
    MillardActiveForceLength, MillardActiveForceLengthParameters, MillardFiberForceLength,
    MillardFiberForceLengthParameters, MillardForceVelocity, MillardForceVelocityParameters,
    MillardPassiveShape, MillardTendonCurve, MillardTendonParameters, MillardTendonShape,
    ThelenForceVelocity, ThelenPassiveForceLength, ThelenTendonCurve,
};
use musculotendon::{ForceLength, ForceVelocity, TendonCurve};
use pyo3::types::PyDict;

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

/// A flat parameter struct read from and written to [`Keywords`], its fields named once:
/// `$read(keywords)` takes each field (its default from `Default`), `$fields(p)` lists them.
macro_rules! keyword_struct {
    ($read:ident, $fields:ident, $ty:ty, [$($field:ident),+ $(,)?]) => {
        fn $read(k: &mut Keywords<'_>) -> PyResult<$ty> {
            let mut p = <$ty>::default();
            $(p.$field = k.float(stringify!($field), p.$field)?;)+
            Ok(p)
        }

        fn $fields(p: &$ty) -> Vec<(&'static str, f64)> {
            vec![$((stringify!($field), p.$field)),+]
        }
    };
}

keyword_struct!(
    read_active,
    active_fields,
    MillardActiveForceLengthParameters<f64>,
    [
        min_norm_active_fiber_length,
        transition_norm_fiber_length,
        max_norm_active_fiber_length,
        shallow_ascending_slope,
        minimum_value,
    ]
);
// (`max_contraction_velocity` is not a curve parameter here: the curve takes v / v_max, and
// a unit sets it from its own.)
keyword_struct!(
    read_velocity,
    velocity_fields,
    MillardForceVelocityParameters<f64>,
    [
        concentric_slope_at_vmax,
        concentric_slope_near_vmax,
        isometric_slope,
        eccentric_slope_at_vmax,
        eccentric_slope_near_vmax,
        max_eccentric_velocity_force_multiplier,
        concentric_curviness,
        eccentric_curviness,
    ]
);

/// `FiberForceLengthCurve`'s shape keys: OpenSim computes all three when they are left out.
const PASSIVE_SHAPE: [&str; 3] = ["stiffness_at_low_force", "stiffness_at_one_norm_force", "curviness"];
/// `TendonForceLengthCurve`'s shape keys, likewise.
const TENDON_SHAPE: [&str; 3] = ["stiffness_at_one_norm_force", "norm_force_at_toe_end", "curviness"];

fn read_passive(k: &mut Keywords<'_>) -> PyResult<MillardFiberForceLengthParameters<f64>> {
    let d = MillardFiberForceLengthParameters::<f64>::default();
    Ok(MillardFiberForceLengthParameters {
        strain_at_zero_force: k.float("strain_at_zero_force", d.strain_at_zero_force)?,
        strain_at_one_norm_force: k.float("strain_at_one_norm_force", d.strain_at_one_norm_force)?,
        shape: k.all_or_none(PASSIVE_SHAPE)?.map(|[low, one, curviness]| MillardPassiveShape {
            stiffness_at_low_force: low,
            stiffness_at_one_norm_force: one,
            curviness,
        }),
    })
}

fn passive_fields(p: &MillardFiberForceLengthParameters<f64>) -> Vec<(&'static str, f64)> {
    let mut fields = vec![
        ("strain_at_zero_force", p.strain_at_zero_force),
        ("strain_at_one_norm_force", p.strain_at_one_norm_force),
    ];
    if let Some(s) = &p.shape {
        fields.extend(PASSIVE_SHAPE.into_iter().zip([
            s.stiffness_at_low_force,
            s.stiffness_at_one_norm_force,
            s.curviness,
        ]));
    }
    fields
}

fn read_tendon(k: &mut Keywords<'_>) -> PyResult<MillardTendonParameters<f64>> {
    let d = MillardTendonParameters::<f64>::default();
    Ok(MillardTendonParameters {
        strain_at_one_norm_force: k.float("strain_at_one_norm_force", d.strain_at_one_norm_force)?,
        shape: k.all_or_none(TENDON_SHAPE)?.map(|[one, toe, curviness]| MillardTendonShape {
            stiffness_at_one_norm_force: one,
            norm_force_at_toe_end: toe,
            curviness,
        }),
    })
}

fn tendon_fields(p: &MillardTendonParameters<f64>) -> Vec<(&'static str, f64)> {
    let mut fields = vec![("strain_at_one_norm_force", p.strain_at_one_norm_force)];
    if let Some(s) = &p.shape {
        fields.extend(TENDON_SHAPE.into_iter().zip([
            s.stiffness_at_one_norm_force,
            s.norm_force_at_toe_end,
            s.curviness,
        ]));
    }
    fields
}

/// The parameters of one of Millard's four curves, from a dict of OpenSim's property names
/// (`None`: OpenSim's defaults), every key checked.
fn parameters<'py, P>(
    what: &'static str,
    dict: Option<Bound<'py, PyDict>>,
    read: impl FnOnce(&mut Keywords<'py>) -> PyResult<P>,
) -> PyResult<P> {
    let mut keywords = Keywords::new(what, dict);
    let p = read(&mut keywords)?;
    keywords.finish()?;
    Ok(p)
}

/// The four Millard curves' parameters of a unit, as dicts of OpenSim's property names (the
/// unit's keyword arguments `active_force_length`, `fiber_force_length`, `force_velocity`,
/// `tendon_force_length`), read and written by the functions the curve functions use.
pub(crate) struct MillardCurves {
    pub(crate) active_force_length: MillardActiveForceLengthParameters<f64>,
    pub(crate) fiber_force_length: MillardFiberForceLengthParameters<f64>,
    pub(crate) force_velocity: MillardForceVelocityParameters<f64>,
    pub(crate) tendon_force_length: MillardTendonParameters<f64>,
}

impl MillardCurves {
    /// From the four dicts (each `None` for OpenSim's defaults).
    pub(crate) fn read<'py>(dicts: [Option<Bound<'py, PyDict>>; 4]) -> PyResult<Self> {
        let [active, passive, velocity, tendon] = dicts;
        Ok(Self {
            active_force_length: parameters("ActiveForceLengthCurve", active, read_active)?,
            fiber_force_length: parameters("FiberForceLengthCurve", passive, read_passive)?,
            force_velocity: parameters("ForceVelocityCurve", velocity, read_velocity)?,
            tendon_force_length: parameters("TendonForceLengthCurve", tendon, read_tendon)?,
        })
    }

    /// The four dicts, keyed by the unit's keyword names.
    pub(crate) fn write<'py>(&self, py: Python<'py>, into: &Bound<'py, PyDict>) -> PyResult<()> {
        into.set_item("active_force_length", float_dict(py, &active_fields(&self.active_force_length))?)?;
        into.set_item("fiber_force_length", float_dict(py, &passive_fields(&self.fiber_force_length))?)?;
        into.set_item("force_velocity", float_dict(py, &velocity_fields(&self.force_velocity))?)?;
        into.set_item("tendon_force_length", float_dict(py, &tendon_fields(&self.tendon_force_length))?)?;
        Ok(())
    }
}

/// OpenSim's `ActiveForceLengthCurve` (Millard 2012) at l / l_opt; its properties
/// (min_norm_active_fiber_length, transition_norm_fiber_length,
/// max_norm_active_fiber_length, shallow_ascending_slope, minimum_value) as keywords,
/// OpenSim 4.6's defaults for those left out.
#[pyfunction]
#[pyo3(signature = (normalized_length, **parameters))]
fn millard_active_force_length<'py>(
    normalized_length: &Bound<'py, PyAny>,
    parameters: Option<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = self::parameters("ActiveForceLengthCurve", parameters, read_active)?;
    let curve = MillardActiveForceLength::new(&p).map_err(to_py)?;
    map_array("normalized_length", normalized_length, move |l| curve.force(l))
}

/// OpenSim's `FiberForceLengthCurve` (Millard 2012) at l / l_opt; its properties
/// (strain_at_zero_force, strain_at_one_norm_force, and stiffness_at_low_force,
/// stiffness_at_one_norm_force, curviness together or not at all) as keywords.
#[pyfunction]
#[pyo3(signature = (normalized_length, **parameters))]
fn millard_fiber_force_length<'py>(
    normalized_length: &Bound<'py, PyAny>,
    parameters: Option<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = self::parameters("FiberForceLengthCurve", parameters, read_passive)?;
    let curve = MillardFiberForceLength::new(&p).map_err(to_py)?;
    map_array("normalized_length", normalized_length, move |l| curve.force(l))
}

/// OpenSim's `ForceVelocityCurve` (Millard 2012) at v / v_max (shortening negative); its
/// properties (concentric_slope_at_vmax, concentric_slope_near_vmax, isometric_slope,
/// eccentric_slope_at_vmax, eccentric_slope_near_vmax,
/// max_eccentric_velocity_force_multiplier, concentric_curviness, eccentric_curviness) as
/// keywords.
#[pyfunction]
#[pyo3(signature = (velocity_over_vmax, **parameters))]
fn millard_force_velocity<'py>(
    velocity_over_vmax: &Bound<'py, PyAny>,
    parameters: Option<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = self::parameters("ForceVelocityCurve", parameters, read_velocity)?;
    let curve = MillardForceVelocity::new(&p).map_err(to_py)?;
    map_array("velocity_over_vmax", velocity_over_vmax, move |v| curve.multiplier_and_derivative(v).0)
}

/// OpenSim's `TendonForceLengthCurve` (Millard 2012) at l_T / l_slack; its properties
/// (strain_at_one_norm_force, and stiffness_at_one_norm_force, norm_force_at_toe_end,
/// curviness together or not at all) as keywords.
#[pyfunction]
#[pyo3(signature = (normalized_tendon_length, **parameters))]
fn millard_tendon_force_length<'py>(
    normalized_tendon_length: &Bound<'py, PyAny>,
    parameters: Option<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = self::parameters("TendonForceLengthCurve", parameters, read_tendon)?;
    let curve = MillardTendonCurve::new(&p).map_err(to_py)?;
    map_array("normalized_tendon_length", normalized_tendon_length, move |l| curve.normalized_force(l))
}

/// OpenSim's `Thelen2003Muscle` active force-length curve (a Gaussian of width
/// `KshapeActive`, default 0.45) at l / l_opt.
#[pyfunction]
#[allow(non_snake_case)]
#[pyo3(signature = (normalized_length, *, KshapeActive = 0.45))]
fn thelen_active_force_length<'py>(
    normalized_length: &Bound<'py, PyAny>,
    KshapeActive: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let curve = GaussianForceLength::<f64>::new(KshapeActive).map_err(to_py)?;
    map_array("normalized_length", normalized_length, move |l| curve.force(l))
}

/// OpenSim's `Thelen2003Muscle` passive force-length curve at l / l_opt, with
/// `FmaxMuscleStrain` (default 0.6) and `KshapePassive` (default 5).
#[pyfunction]
#[allow(non_snake_case)]
#[pyo3(signature = (normalized_length, *, FmaxMuscleStrain = 0.6, KshapePassive = 5.0))]
fn thelen_passive_force_length<'py>(
    normalized_length: &Bound<'py, PyAny>,
    FmaxMuscleStrain: f64,
    KshapePassive: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let curve = ThelenPassiveForceLength::<f64>::new(FmaxMuscleStrain, KshapePassive).map_err(to_py)?;
    map_array("normalized_length", normalized_length, move |l| curve.force(l))
}

/// OpenSim's `Thelen2003Muscle` force-velocity multiplier at v / v_max (shortening
/// negative) and activation (0–1, per sample), with `Af` (0.25), `Flen` (1.4)
/// and `fv_linear_extrap_threshold` (0.95); floored at 0 as OpenSim's `calcfvInv` is.
#[pyfunction]
#[allow(non_snake_case)]
#[pyo3(signature = (velocity_over_vmax, *, activation, Af = 0.25, Flen = 1.4, fv_linear_extrap_threshold = 0.95))]
fn thelen_force_velocity<'py>(
    velocity_over_vmax: &Bound<'py, PyAny>,
    activation: &Bound<'py, PyAny>,
    Af: f64,
    Flen: f64,
    fv_linear_extrap_threshold: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    // (v_max only converts l_opt/s to v / v_max, which the curve is given directly.)
    let curve = ThelenForceVelocity::<f64>::new(Af, Flen, fv_linear_extrap_threshold, 10.0).map_err(to_py)?;
    let arrays = [series("velocity_over_vmax", velocity_over_vmax)?, series("activation", activation)?];
    let [x, a] = [0, 1].map(|k| contiguous(&arrays[k]));
    checked(&[("velocity_over_vmax", &x), ("activation", &a)])?;
    if let Some(i) = a.iter().position(|a| !(0.0..=1.0).contains(a)) {
        return Err(PyValueError::new_err(format!(
            "sample {i} of `activation` is outside [0, 1] ({})",
            a[i]
        )));
    }
    output(activation.py(), x.len(), None, |out| {
        for (k, o) in out.iter_mut().enumerate() {
            *o = curve.multiplier(x[k], a[k]);
        }
        Ok(())
    })
}

/// OpenSim's `Thelen2003Muscle` tendon force multiplier at l_T / l_slack, with
/// `FmaxTendonStrain` (default 0.04).
#[pyfunction]
#[allow(non_snake_case)]
#[pyo3(signature = (normalized_tendon_length, *, FmaxTendonStrain = 0.04))]
fn thelen_tendon_force<'py>(
    normalized_tendon_length: &Bound<'py, PyAny>,
    FmaxTendonStrain: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let curve = ThelenTendonCurve::<f64>::new(FmaxTendonStrain).map_err(to_py)?;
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
    m.add_function(wrap_pyfunction!(thelen_active_force_length, m)?)?;
    m.add_function(wrap_pyfunction!(thelen_passive_force_length, m)?)?;
    m.add_function(wrap_pyfunction!(thelen_force_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(thelen_tendon_force, m)?)?;
    Ok(())
}
