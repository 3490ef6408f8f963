//! Chapter 2's in vivo Achilles tendon (AT) force (2.2.2–2.2.5, Eq. 2-1, 2-2; 3.2.5): the
//! tendon's length in 3D, its slack length and stiffness, the EMG-scaled force, the checks
//! against inverse dynamics and the sensitivity analysis.

use crate::convert::*;
use crate::muscles::ThesisTendon;
use musculotendon::achilles::{self, MomentCriterion, RampSelection, TricepsSurae};
use nalgebra::{Isometry3, Matrix3, Point2, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use pyo3::types::PyDict;

/// One value per triceps surae muscle from a dict keyed as the crate's `TricepsSurae`
/// ("medial_gastrocnemius", "lateral_gastrocnemius", "soleus"), every key required.
fn triceps_surae(name: &str, dict: &Bound<'_, PyDict>) -> PyResult<TricepsSurae<f64>> {
    let mut keywords = Keywords::new("TricepsSurae", Some(dict.clone()));
    let mut get = |key: &'static str| {
        keywords.optional(key)?.ok_or_else(|| PyValueError::new_err(format!("`{name}` has no `{key}`")))
    };
    let value = TricepsSurae {
        medial_gastrocnemius: get("medial_gastrocnemius")?,
        lateral_gastrocnemius: get("lateral_gastrocnemius")?,
        soleus: get("soleus")?,
    };
    keywords.finish()?;
    Ok(value)
}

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
    achilles::slack_length_from_cycling(&contiguous(&c), &contiguous(&l), crank_angle_deg.to_radians())
        .map_err(to_py)
}

/// n × 3 points (m) as nalgebra points.
fn points(name: &str, value: &Bound<'_, PyAny>) -> PyResult<Vec<Point3<f64>>> {
    rows(name, value)?
        .into_iter()
        .map(|r| match r.as_slice() {
            &[x, y, z] => Ok(Point3::new(x, y, z)),
            _ => Err(PyValueError::new_err(format!("`{name}` must be n × 3 (x, y, z in m)"))),
        })
        .collect()
}

/// A rigid transform from a 4 × 4 homogeneous matrix (a rotation, det +1 and orthonormal
/// to 1e-9, and a translation in m; bottom row 0 0 0 1).
fn isometry(name: &str, value: &Bound<'_, PyAny>) -> PyResult<Isometry3<f64>> {
    let m = rows(name, value)?;
    let bad = |why: &str| PyValueError::new_err(format!("`{name}` {why}"));
    if m.len() != 4 || m.iter().any(|r| r.len() != 4) {
        return Err(bad("must be a 4 × 4 homogeneous transform"));
    }
    if m[3] != [0.0, 0.0, 0.0, 1.0] {
        return Err(bad("must have the bottom row 0 0 0 1"));
    }
    let r = Matrix3::from_fn(|i, j| m[i][j]);
    if !r.iter().all(|v| v.is_finite())
        || (r.transpose() * r - Matrix3::identity()).norm() > 1e-9
        || r.determinant() < 0.0
    {
        return Err(bad("has a top-left 3 × 3 that is not a rotation (orthonormal, det +1, to 1e-9)"));
    }
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    Ok(Isometry3::from_parts(Translation3::new(m[0][3], m[1][3], m[2][3]), rotation))
}

/// AT length over a trial in 3D (2.2.3–2.2.4; `achilles::calcaneus_insertion`,
/// `probe_pose`, `image_point_to_lab`, `tendon_length`): per frame, the insertion is the
/// calcaneus marker moved by −(marker_height + skin_thickness) along `outward` (n × 3, or
/// one direction for every frame); the MTJ digitised in the image (`mtj_image`, n × 2, m)
/// is mapped through the image-to-probe `calibration` (4 × 4) and the probe's triad
/// (`probe_origin`, `probe_on_x_axis`, `probe_in_plane`, n × 3 m). Returns the lengths (m);
/// a `ValueError` names the first frame that fails.
#[pyfunction]
#[pyo3(signature = (
    *, calcaneus_marker, outward, marker_height, skin_thickness, probe_origin, probe_on_x_axis, probe_in_plane,
    calibration, mtj_image,
))]
#[allow(clippy::too_many_arguments)]
fn tendon_length_3d<'py>(
    py: Python<'py>,
    calcaneus_marker: &Bound<'py, PyAny>,
    outward: &Bound<'py, PyAny>,
    marker_height: f64,
    skin_thickness: f64,
    probe_origin: &Bound<'py, PyAny>,
    probe_on_x_axis: &Bound<'py, PyAny>,
    probe_in_plane: &Bound<'py, PyAny>,
    calibration: &Bound<'py, PyAny>,
    mtj_image: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let marker = points("calcaneus_marker", calcaneus_marker)?;
    let n = marker.len();
    let numpy = py.import("numpy")?;
    let outward = numpy.call_method1("atleast_2d", (outward,))?;
    let outward = points("outward", &outward)?;
    let [origin, on_x, in_plane] = [
        points("probe_origin", probe_origin)?,
        points("probe_on_x_axis", probe_on_x_axis)?,
        points("probe_in_plane", probe_in_plane)?,
    ];
    let image: Vec<Point2<f64>> = rows("mtj_image", mtj_image)?
        .into_iter()
        .map(|r| match r.as_slice() {
            &[u, v] => Ok(Point2::new(u, v)),
            _ => Err(PyValueError::new_err("`mtj_image` must be n × 2 (u, v in m)")),
        })
        .collect::<PyResult<_>>()?;
    let calibration = isometry("calibration", calibration)?;
    for (name, len) in [
        ("probe_origin", origin.len()),
        ("probe_on_x_axis", on_x.len()),
        ("probe_in_plane", in_plane.len()),
        ("mtj_image", image.len()),
    ] {
        if len != n {
            return Err(PyValueError::new_err(format!(
                "`{name}` has {len} frames but `calcaneus_marker` has {n}"
            )));
        }
    }
    if outward.len() != 1 && outward.len() != n {
        return Err(PyValueError::new_err(format!("`outward` has {} frames: give 1 or {n}", outward.len())));
    }
    let frame = |i: usize| -> musculotendon::Result<f64> {
        let direction: Vector3<f64> = outward[if outward.len() == 1 { 0 } else { i }].coords;
        let insertion = achilles::calcaneus_insertion(&marker[i], &direction, marker_height, skin_thickness)?;
        let pose = achilles::probe_pose(&origin[i], &on_x[i], &in_plane[i])?;
        let junction = achilles::image_point_to_lab(&image[i], &calibration, &pose)?;
        achilles::tendon_length(&insertion, &junction)
    };
    let lengths = py.detach(|| (0..n).map(|i| frame(i).map_err(|e| (i, e))).collect::<Result<Vec<f64>, _>>());
    let lengths = lengths.map_err(|(i, e)| {
        let inner = to_py(e);
        PyValueError::new_err(format!("frame {i}: {}", inner.value(py)))
    })?;
    Ok(PyArray1::from_vec(py, lengths))
}

/// A line fit as a dict: slope, intercept, r_squared, points.
fn line_dict<'py>(py: Python<'py>, fit: &achilles::LineFit<f64>) -> PyResult<Bound<'py, PyDict>> {
    let d =
        float_dict(py, &[("slope", fit.slope), ("intercept", fit.intercept), ("r_squared", fit.r_squared)])?;
    d.set_item("points", fit.points)?;
    Ok(d)
}

/// Linear-region stiffness of isometric ramps (Figure 2-3 B; `achilles::isometric_stiffness`):
/// each ramp a (length m, force N) pair of arrays, fitted over its rising part from
/// `min_force` (120 N, the toe threshold) to `max_fraction_of_peak` (0.95) of its peak. A
/// dict: `stiffness` (the mean slope, N/m) and `per_ramp` (each ramp's line fit).
#[pyfunction]
#[pyo3(signature = (ramps, *, min_force = 120.0, max_fraction_of_peak = 0.95))]
fn isometric_stiffness<'py>(
    py: Python<'py>,
    ramps: Vec<(Bound<'py, PyAny>, Bound<'py, PyAny>)>,
    min_force: f64,
    max_fraction_of_peak: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let arrays: Vec<[PyReadonlyArray1<'py, f64>; 2]> = ramps
        .iter()
        .map(|(l, f)| Ok([series("length", l)?, series("force", f)?]))
        .collect::<PyResult<_>>()?;
    let slices: Vec<[std::borrow::Cow<'_, [f64]>; 2]> =
        arrays.iter().map(|[l, f]| [contiguous(l), contiguous(f)]).collect();
    let pairs: Vec<(&[f64], &[f64])> = slices.iter().map(|[l, f]| (&l[..], &f[..])).collect();
    let selection = RampSelection { min_force, max_fraction_of_peak };
    let result = achilles::isometric_stiffness(&pairs, &selection).map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("stiffness", result.stiffness)?;
    let per_ramp = result.per_ramp.iter().map(|f| line_dict(py, f)).collect::<PyResult<Vec<_>>>()?;
    d.set_item("per_ramp", per_ramp)?;
    Ok(d)
}

/// The toe + linear two-segment fit of AT force against length (2.2.5, Figure 2-6): points
/// with 0 < F ≤ `force_threshold` (120 N) the toe, above it the linear region. A dict:
/// `toe` and `linear` (line fits), `toe_stiffness` and `linear_stiffness` (N/m),
/// `toe_start_length` and `linear_start_length` (m).
#[pyfunction]
#[pyo3(signature = (*, length, force, force_threshold = 120.0))]
fn two_segment_fit<'py>(
    length: &Bound<'py, PyAny>,
    force: &Bound<'py, PyAny>,
    force_threshold: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let py = length.py();
    let (l, f) = (series("length", length)?, series("force", force)?);
    let fit = achilles::two_segment_fit(&contiguous(&l), &contiguous(&f), force_threshold).map_err(to_py)?;
    let d = float_dict(
        py,
        &[
            ("toe_stiffness", fit.toe_stiffness),
            ("linear_stiffness", fit.linear_stiffness),
            ("toe_start_length", fit.toe_start_length),
            ("linear_start_length", fit.linear_start_length),
        ],
    )?;
    d.set_item("toe", line_dict(py, &fit.toe)?)?;
    d.set_item("linear", line_dict(py, &fit.linear)?)?;
    Ok(d)
}

/// PCSA = V / l_f,opt (m²) from muscle volume (m³) and optimal fibre length (m) (2.2.3).
#[pyfunction]
#[pyo3(signature = (*, volume, optimal_fiber_length))]
fn pcsa(volume: f64, optimal_fiber_length: f64) -> PyResult<f64> {
    achilles::pcsa(volume, optimal_fiber_length).map_err(to_py)
}

/// Each triceps surae value over their sum (the fractional PCSAs of Eq. 2-2 from PCSAs): a
/// dict keyed "medial_gastrocnemius", "lateral_gastrocnemius", "soleus", as its argument.
#[pyfunction]
fn pcsa_fractions<'py>(values: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyDict>> {
    let f = triceps_surae("values", values)?.fractions().map_err(to_py)?;
    triceps_dict(values.py(), &f)
}

fn triceps_dict<'py>(py: Python<'py>, v: &TricepsSurae<f64>) -> PyResult<Bound<'py, PyDict>> {
    float_dict(
        py,
        &[
            ("medial_gastrocnemius", v.medial_gastrocnemius),
            ("lateral_gastrocnemius", v.lateral_gastrocnemius),
            ("soleus", v.soleus),
        ],
    )
}

/// The EMG scale factor c_e of Eq. 2-2 from the trial excitations and the fractional
/// PCSAs (dicts keyed "medial_gastrocnemius", "lateral_gastrocnemius", "soleus").
#[pyfunction]
#[pyo3(signature = (*, excitations, pcsa_fractions))]
fn emg_scale_factor(excitations: &Bound<'_, PyDict>, pcsa_fractions: &Bound<'_, PyDict>) -> PyResult<f64> {
    let e = triceps_surae("excitations", excitations)?;
    let a = triceps_surae("pcsa_fractions", pcsa_fractions)?;
    achilles::emg_scale_factor(&e, &a).map_err(to_py)
}

/// A muscle's share of the AT linear stiffness (3.2.5): k_AT · F_max,muscle / F_max,TS (N/m).
#[pyfunction]
#[pyo3(signature = (*, total_linear_stiffness, max_isometric_force_muscle, max_isometric_force_triceps_surae))]
fn muscle_specific_stiffness(
    total_linear_stiffness: f64,
    max_isometric_force_muscle: f64,
    max_isometric_force_triceps_surae: f64,
) -> PyResult<f64> {
    achilles::muscle_specific_stiffness(
        total_linear_stiffness,
        max_isometric_force_muscle,
        max_isometric_force_triceps_surae,
    )
    .map_err(to_py)
}

/// The effective AT moment arm (m, 2.2.3): the MG, LG and SOL moment arms (each a number,
/// or an array over a trial) averaged with their fractional PCSAs; an array where the moment
/// arms are arrays.
#[pyfunction]
#[pyo3(signature = (*, moment_arms, pcsa_fractions))]
fn effective_moment_arm<'py>(
    moment_arms: &Bound<'py, PyDict>,
    pcsa_fractions: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyAny>> {
    let py = moment_arms.py();
    let fractions = triceps_surae("pcsa_fractions", pcsa_fractions)?;
    if let Ok(scalars) = triceps_surae("moment_arms", moment_arms) {
        let r = achilles::effective_moment_arm(&scalars, &fractions).map_err(to_py)?;
        return Ok(r.into_pyobject(py)?.into_any());
    }
    let get = |key: &str| required(moment_arms, "`moment_arms`", key);
    let arrays = [
        series("medial_gastrocnemius", &get("medial_gastrocnemius")?)?,
        series("lateral_gastrocnemius", &get("lateral_gastrocnemius")?)?,
        series("soleus", &get("soleus")?)?,
    ];
    let [mg, lg, sol] = [0, 1, 2].map(|k| contiguous(&arrays[k]));
    let arms =
        TricepsSurae { medial_gastrocnemius: &mg[..], lateral_gastrocnemius: &lg[..], soleus: &sol[..] };
    let r = achilles::effective_moment_arm_series(&arms, &fractions).map_err(to_py)?;
    Ok(PyArray1::from_vec(py, r).into_any())
}

/// AT plantarflexion moment = AT force (N) × effective moment arm (m), per sample (N·m).
#[pyfunction]
#[pyo3(signature = (*, force, moment_arm))]
fn tendon_moment<'py>(
    force: &Bound<'py, PyAny>,
    moment_arm: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (f, r) = (series("force", force)?, series("moment_arm", moment_arm)?);
    let m = achilles::tendon_moment(&contiguous(&f), &contiguous(&r)).map_err(to_py)?;
    Ok(PyArray1::from_vec(force.py(), m))
}

/// Peak AT moment over peak net ankle moment from inverse dynamics (plantarflexion
/// positive; the peaks may fall at different samples).
#[pyfunction]
#[pyo3(signature = (*, tendon_moment, net_ankle_moment))]
fn peak_moment_ratio(tendon_moment: &Bound<'_, PyAny>, net_ankle_moment: &Bound<'_, PyAny>) -> PyResult<f64> {
    let (t, n) = (series("tendon_moment", tendon_moment)?, series("net_ankle_moment", net_ankle_moment)?);
    achilles::peak_moment_ratio(&contiguous(&t), &contiguous(&n)).map_err(to_py)
}

/// Whether a peak-moment ratio meets the criterion share ± tolerance (the thesis's 91 ± 10 %,
/// 2.2.5; bounds included).
#[pyfunction]
#[pyo3(signature = (ratio, *, share = 0.91, tolerance = 0.10))]
fn meets_moment_criterion(ratio: f64, share: f64, tolerance: f64) -> PyResult<bool> {
    if !ratio.is_finite() {
        return Err(PyValueError::new_err(format!("`ratio` is not finite ({ratio})")));
    }
    Ok(MomentCriterion::new(share, tolerance).map_err(to_py)?.contains(ratio))
}

/// Fisher's exact test (two-sided) of the 2 × 2 table [[a, b], [c, d]] (Figure 2-13).
#[pyfunction]
fn fisher_exact(a: u64, b: u64, c: u64, d: u64) -> PyResult<f64> {
    achilles::fisher_exact(a, b, c, d).map_err(to_py)
}

/// The crank angle (rad, in [0, 2π)) at which AT force first exceeds zero: the first rise of
/// the tendon length through `slack_length` (m) after the crank passes `search_from_deg`
/// (270°; 2.3), interpolated between samples.
#[pyfunction]
#[pyo3(signature = (*, crank_angle, tendon_length, slack_length, search_from_deg = 270.0))]
fn force_onset_angle(
    crank_angle: &Bound<'_, PyAny>,
    tendon_length: &Bound<'_, PyAny>,
    slack_length: f64,
    search_from_deg: f64,
) -> PyResult<f64> {
    let (c, l) = (series("crank_angle", crank_angle)?, series("tendon_length", tendon_length)?);
    achilles::force_onset_angle(&contiguous(&c), &contiguous(&l), slack_length, search_from_deg.to_radians())
        .map_err(to_py)
}

/// The sensitivity analysis of 2.2.5 (Figure 2-14) on one trial: `tendon`'s force with its
/// slack length scaled by (1 + s) for each of `slack_changes` and its linear stiffness by
/// (1 + k) for each of `stiffness_changes`. A dict: `peak_force_change` ((peak′ −
/// peak)/peak, slack × stiffness changes), `onset_shift` (rad, per slack change),
/// `baseline_peak_force` (N), `baseline_onset` (rad) and the two axes.
#[pyfunction]
#[pyo3(signature = (tendon, *, crank_angle, tendon_length, slack_changes, stiffness_changes, search_from_deg = 270.0))]
fn sensitivity<'py>(
    tendon: &ThesisTendon,
    crank_angle: &Bound<'py, PyAny>,
    tendon_length: &Bound<'py, PyAny>,
    slack_changes: &Bound<'py, PyAny>,
    stiffness_changes: &Bound<'py, PyAny>,
    search_from_deg: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let py = crank_angle.py();
    let arrays = [
        series("crank_angle", crank_angle)?,
        series("tendon_length", tendon_length)?,
        series("slack_changes", slack_changes)?,
        series("stiffness_changes", stiffness_changes)?,
    ];
    let [c, l, s, k] = [0, 1, 2, 3].map(|i| contiguous(&arrays[i]));
    let result = py
        .detach(|| achilles::sensitivity(&tendon.tendon, &c, &l, &s, &k, search_from_deg.to_radians()))
        .map_err(to_py)?;
    let d = float_dict(
        py,
        &[("baseline_peak_force", result.baseline_peak_force), ("baseline_onset", result.baseline_onset)],
    )?;
    d.set_item("slack_changes", PyArray1::from_slice(py, &s))?;
    d.set_item("stiffness_changes", PyArray1::from_slice(py, &k))?;
    d.set_item(
        "peak_force_change",
        PyArray1::from_vec(py, result.peak_force_change).reshape([s.len(), k.len()])?,
    )?;
    d.set_item("onset_shift", PyArray1::from_vec(py, result.onset_shift))?;
    Ok(d)
}

/// Adds this module's functions and classes to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(slack_length_from_cycling, m)?)?;
    m.add_function(wrap_pyfunction!(tendon_length_3d, m)?)?;
    m.add_function(wrap_pyfunction!(isometric_stiffness, m)?)?;
    m.add_function(wrap_pyfunction!(two_segment_fit, m)?)?;
    m.add_function(wrap_pyfunction!(pcsa, m)?)?;
    m.add_function(wrap_pyfunction!(pcsa_fractions, m)?)?;
    m.add_function(wrap_pyfunction!(emg_scale_factor, m)?)?;
    m.add_function(wrap_pyfunction!(muscle_specific_stiffness, m)?)?;
    m.add_function(wrap_pyfunction!(effective_moment_arm, m)?)?;
    m.add_function(wrap_pyfunction!(tendon_moment, m)?)?;
    m.add_function(wrap_pyfunction!(peak_moment_ratio, m)?)?;
    m.add_function(wrap_pyfunction!(meets_moment_criterion, m)?)?;
    m.add_function(wrap_pyfunction!(fisher_exact, m)?)?;
    m.add_function(wrap_pyfunction!(force_onset_angle, m)?)?;
    m.add_function(wrap_pyfunction!(sensitivity, m)?)?;
    Ok(())
}
