//! The thesis's muscles, activation dynamics and tendon; MuJoCo's muscle.

use crate::convert::*;
use musculotendon::batch::{OneElementBatch, OneElementKernel, TwoElementBatch, TwoElementKernel};
use musculotendon::muscle::{
    MuscleParameters, OneElementMuscle, OneElementTrial, TwoElementMuscle, TwoElementTrial,
};
use musculotendon::tendon::PiecewiseLinearTendon;
use musculotendon::{Activation, ActivationDynamics, Excitation, Tendon};

/// The two numbers a thesis muscle is built from (keywords of both muscles' constructors).
fn thesis_parameters(
    max_isometric_force: f64,
    fascicle_slack_length: f64,
) -> PyResult<MuscleParameters<f64>> {
    MuscleParameters::from_fascicle_slack_length(max_isometric_force, fascicle_slack_length).map_err(to_py)
}

/// A thesis muscle's constructor keywords, for `__reduce__`.
fn parameter_fields(p: &MuscleParameters<f64>) -> [(&'static str, f64); 2] {
    [("max_isometric_force", p.max_isometric_force()), ("fascicle_slack_length", p.normalizing_length())]
}

/// A thesis muscle's `repr`.
fn muscle_repr(class: &str, p: &MuscleParameters<f64>) -> String {
    format!(
        "{class}(max_isometric_force={}, fascicle_slack_length={})",
        p.max_isometric_force(),
        p.normalizing_length()
    )
}

/// A thesis muscle's Python class: the struct (its prepared kernel and parameters) and its
/// methods, the constructor from F_max and l0 (keywords, so they cannot be swapped), their
/// getters, pickling through the constructor and `repr`, besides the methods `extra`.
macro_rules! thesis_muscle {
    ($(#[$doc:meta])* $class:ident, $kernel:ty, $muscle:ident, { $($extra:tt)* }) => {
        $(#[$doc])*
        #[pyclass(module = "musculotendon._musculotendon", frozen)]
        pub(crate) struct $class {
            pub(crate) kernel: $kernel,
            parameters: MuscleParameters<f64>,
        }

        #[pymethods]
        impl $class {
            /// F_max in N, the fascicle slack length l0 in m (keywords).
            #[new]
            #[pyo3(signature = (*, max_isometric_force, fascicle_slack_length))]
            fn new(max_isometric_force: f64, fascicle_slack_length: f64) -> PyResult<Self> {
                let parameters = thesis_parameters(max_isometric_force, fascicle_slack_length)?;
                Ok(Self { kernel: $muscle::thesis(parameters).batch_kernel(), parameters })
            }

            /// F_max, N.
            #[getter]
            fn max_isometric_force(&self) -> f64 {
                self.parameters.max_isometric_force()
            }

            /// The fascicle slack length l0, m.
            #[getter]
            fn fascicle_slack_length(&self) -> f64 {
                self.parameters.normalizing_length()
            }

            /// Pickling (Dask tasks carry muscles): rebuilt from F_max and l0 by
            /// `musculotendon._rebuild(cls, kwargs)`, through the validating constructor.
            fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
                reduce(slf.as_any(), &parameter_fields(&slf.get().parameters))
            }

            fn __repr__(&self) -> String {
                muscle_repr(stringify!($class), &self.parameters)
            }

            $($extra)*
        }
    };
}

thesis_muscle! {
    /// The thesis's one-element Hill muscle (Eq. 3-1): Otten's active curve, the quadratic
    /// passive curve and the one-element force-velocity curve, scaled by F_max and the
    /// fascicle slack length l0.
    OneElementThesisMuscle,
    OneElementKernel<f64>,
    OneElementMuscle,
    {

    /// Muscle force (N) along the tendon at each state (fascicle length m, velocity m/s,
    /// pennation rad, activation 0–1), by the crate's prepared batch kernel (Otten's curve
    /// tabulated once per muscle) with the GIL released.
    /// `out`, where given, is a float64 array of the states' length that receives the
    /// forces (and is returned), so repeated calls need not allocate.
    #[pyo3(signature = (*, fascicle_length, fascicle_velocity, pennation, activation, out = None))]
    #[allow(clippy::too_many_arguments)]
    fn force<'py>(
        &self,
        py: Python<'py>,
        fascicle_length: &Bound<'py, PyAny>,
        fascicle_velocity: &Bound<'py, PyAny>,
        pennation: &Bound<'py, PyAny>,
        activation: &Bound<'py, PyAny>,
        out: Option<Bound<'py, PyArray1<f64>>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let arrays = [
            series("fascicle_length", fascicle_length)?,
            series("fascicle_velocity", fascicle_velocity)?,
            series("pennation", pennation)?,
            series("activation", activation)?,
        ];
        let [l, v, b, a] = [0, 1, 2, 3].map(|k| contiguous(&arrays[k]));
        let batch =
            OneElementBatch { fascicle_length: &l, fascicle_velocity: &v, pennation: &b, activation: &a };
        let muscle = &self.kernel;
        output(py, l.len(), out, |out| muscle.force_into(&batch, out))
    }

    /// Muscle force (N) over a trial sampled every `sample_interval` s: fascicle length (m),
    /// pennation (rad) and activation (0–1), the fascicle velocity by central differences
    /// (periodic, as over a crank cycle, where `periodic`; one-sided at the ends otherwise).
    #[pyo3(signature = (*, fascicle_length, pennation, activation, sample_interval, periodic = true))]
    fn force_trial<'py>(
        &self,
        py: Python<'py>,
        fascicle_length: &Bound<'py, PyAny>,
        pennation: &Bound<'py, PyAny>,
        activation: &Bound<'py, PyAny>,
        sample_interval: f64,
        periodic: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let arrays = [
            series("fascicle_length", fascicle_length)?,
            series("pennation", pennation)?,
            series("activation", activation)?,
        ];
        let [l, b, a] = [0, 1, 2].map(|k| contiguous(&arrays[k]));
        let trial = OneElementTrial {
            fascicle_length: &l,
            pennation: &b,
            activation: &a,
            sample_interval,
            boundary: boundary(periodic),
        };
        let muscle = self.kernel.muscle();
        output(py, l.len(), None, |out| muscle.force_series_into(&trial, out))
    }

    }
}

thesis_muscle! {
    /// The thesis's two-element (slow/fast) Hill muscle (Eq. 3-2): the slow and fast
    /// elements' force-velocity curves weighted by their activations, the fast one scaled by
    /// c1 = 2.
    TwoElementThesisMuscle,
    TwoElementKernel<f64>,
    TwoElementMuscle,
    {

    /// Muscle force (N) along the tendon at each state (fascicle length m, velocity m/s,
    /// pennation rad, slow and fast activations 0–1), by the crate's prepared kernel with
    /// the GIL released; `out` as for the one-element muscle.
    #[pyo3(signature = (*, fascicle_length, fascicle_velocity, pennation, slow_activation, fast_activation, out = None))]
    #[allow(clippy::too_many_arguments)]
    fn force<'py>(
        &self,
        py: Python<'py>,
        fascicle_length: &Bound<'py, PyAny>,
        fascicle_velocity: &Bound<'py, PyAny>,
        pennation: &Bound<'py, PyAny>,
        slow_activation: &Bound<'py, PyAny>,
        fast_activation: &Bound<'py, PyAny>,
        out: Option<Bound<'py, PyArray1<f64>>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let arrays = [
            series("fascicle_length", fascicle_length)?,
            series("fascicle_velocity", fascicle_velocity)?,
            series("pennation", pennation)?,
            series("slow_activation", slow_activation)?,
            series("fast_activation", fast_activation)?,
        ];
        let [l, v, b, slow, fast] = [0, 1, 2, 3, 4].map(|k| contiguous(&arrays[k]));
        let batch = TwoElementBatch {
            fascicle_length: &l,
            fascicle_velocity: &v,
            pennation: &b,
            slow_activation: &slow,
            fast_activation: &fast,
        };
        let muscle = &self.kernel;
        output(py, l.len(), out, |out| muscle.force_into(&batch, out))
    }

    /// Muscle force (N) over a trial, as the one-element muscle's `force_trial`, with slow
    /// and fast activations.
    #[pyo3(signature = (*, fascicle_length, pennation, slow_activation, fast_activation, sample_interval, periodic = true))]
    #[allow(clippy::too_many_arguments)]
    fn force_trial<'py>(
        &self,
        py: Python<'py>,
        fascicle_length: &Bound<'py, PyAny>,
        pennation: &Bound<'py, PyAny>,
        slow_activation: &Bound<'py, PyAny>,
        fast_activation: &Bound<'py, PyAny>,
        sample_interval: f64,
        periodic: bool,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let arrays = [
            series("fascicle_length", fascicle_length)?,
            series("pennation", pennation)?,
            series("slow_activation", slow_activation)?,
            series("fast_activation", fast_activation)?,
        ];
        let [l, b, slow, fast] = [0, 1, 2, 3].map(|k| contiguous(&arrays[k]));
        let trial = TwoElementTrial {
            fascicle_length: &l,
            pennation: &b,
            slow_activation: &slow,
            fast_activation: &fast,
            sample_interval,
            boundary: boundary(periodic),
        };
        let muscle = self.kernel.muscle();
        output(py, l.len(), None, |out| muscle.force_series_into(&trial, out))
    }

    }
}

/// Zajac's first-order activation dynamics (Eq. 3-10): a time constant τ (s) and the
/// ratio β = τ / τ_deactivation; the thesis's elements are `slow()`, `fast()`, `total()`
/// (Table 3-3).
#[pyclass(module = "musculotendon._musculotendon", frozen)]
struct ZajacActivation {
    dynamics: musculotendon::activation::ZajacActivation<f64>,
}

#[pymethods]
impl ZajacActivation {
    /// τ in s, β in (0, 1] (keywords).
    #[new]
    #[pyo3(signature = (*, time_constant, deactivation_ratio))]
    fn new(time_constant: f64, deactivation_ratio: f64) -> PyResult<Self> {
        let dynamics = musculotendon::activation::ZajacActivation::new(time_constant, deactivation_ratio)
            .map_err(to_py)?;
        Ok(Self { dynamics })
    }

    /// The slow element of Table 3-3 (τ 45 ms).
    #[staticmethod]
    fn slow() -> Self {
        Self { dynamics: musculotendon::activation::ZajacActivation::slow() }
    }

    /// The fast element of Table 3-3 (τ 25 ms).
    #[staticmethod]
    fn fast() -> Self {
        Self { dynamics: musculotendon::activation::ZajacActivation::fast() }
    }

    /// The one-element (total) dynamics of Table 3-3 (τ 35 ms).
    #[staticmethod]
    fn total() -> Self {
        Self { dynamics: musculotendon::activation::ZajacActivation::total() }
    }

    /// τ, s.
    #[getter]
    fn time_constant(&self) -> f64 {
        self.dynamics.time_constant()
    }

    /// β = τ / τ_deactivation.
    #[getter]
    fn deactivation_ratio(&self) -> f64 {
        self.dynamics.deactivation_ratio()
    }

    /// Activation (0–1) from an excitation series (0–1) sampled every `sample_interval`
    /// seconds, from `initial_activation`, with the GIL released.
    #[pyo3(signature = (excitation, *, sample_interval, initial_activation = 0.0, out = None))]
    fn activation<'py>(
        &self,
        py: Python<'py>,
        excitation: &Bound<'py, PyAny>,
        sample_interval: f64,
        initial_activation: f64,
        out: Option<Bound<'py, PyArray1<f64>>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        activation_trial(py, &self.dynamics, excitation, sample_interval, initial_activation, out)
    }

    /// da/dt (1/s) at each activation and excitation (Eq. 3-10).
    #[pyo3(signature = (*, activation, excitation))]
    fn derivative<'py>(
        &self,
        activation: &Bound<'py, PyAny>,
        excitation: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        activation_derivative(&self.dynamics, activation, excitation)
    }

    /// Pickling: rebuilt from τ and β through the validating constructor.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let this = slf.get();
        reduce(
            slf.as_any(),
            &[("time_constant", this.time_constant()), ("deactivation_ratio", this.deactivation_ratio())],
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "ZajacActivation(time_constant={}, deactivation_ratio={})",
            self.time_constant(),
            self.deactivation_ratio()
        )
    }
}

/// MuJoCo's muscle (`mju_muscleGain`, `mju_muscleBias`): `prm` is MuJoCo's nine
/// `gainprm` (range, force, scale, lmin, lmax, vmax, fpmax, fvmax; MuJoCo's defaults when
/// left out), `lengthrange` the actuator's length range (m) and `acc0` MuJoCo's `acc0`
/// (which sets the force when `prm`'s force is −1).
#[pyclass(module = "musculotendon._musculotendon", frozen)]
struct MujocoMuscle {
    muscle: musculotendon::mujoco::MujocoMuscle<f64>,
    prm: [f64; 9],
    lengthrange: [f64; 2],
    acc0: f64,
}

#[pymethods]
impl MujocoMuscle {
    #[new]
    #[pyo3(signature = (*, lengthrange, acc0, prm = None))]
    fn new(lengthrange: [f64; 2], acc0: f64, prm: Option<[f64; 9]>) -> PyResult<Self> {
        let prm = prm.unwrap_or(musculotendon::mujoco::MujocoMuscle::<f64>::DEFAULT_PRM);
        let muscle = musculotendon::mujoco::MujocoMuscle::new(prm, lengthrange, acc0).map_err(to_py)?;
        Ok(Self { muscle, prm, lengthrange, acc0 })
    }

    /// The actuator force gain · activation + bias (N, negative pulling, as MuJoCo's) at
    /// actuator lengths (m), velocities (m/s) and activations (0–1), with the GIL released.
    #[pyo3(signature = (*, length, velocity, activation, out = None))]
    fn actuator_force<'py>(
        &self,
        py: Python<'py>,
        length: &Bound<'py, PyAny>,
        velocity: &Bound<'py, PyAny>,
        activation: &Bound<'py, PyAny>,
        out: Option<Bound<'py, PyArray1<f64>>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let arrays =
            [series("length", length)?, series("velocity", velocity)?, series("activation", activation)?];
        let [l, v, a] = [0, 1, 2].map(|k| contiguous(&arrays[k]));
        checked(&[("length", &l), ("velocity", &v), ("activation", &a)])?;
        let muscle = &self.muscle;
        output(py, l.len(), out, |out| {
            for (k, o) in out.iter_mut().enumerate() {
                *o = muscle.actuator_force(l[k], v[k], a[k]);
            }
            Ok(())
        })
    }

    /// MuJoCo's `mju_muscleGain` at actuator lengths (m) and velocities (m/s).
    #[pyo3(signature = (*, length, velocity))]
    fn gain<'py>(
        &self,
        py: Python<'py>,
        length: &Bound<'py, PyAny>,
        velocity: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let arrays = [series("length", length)?, series("velocity", velocity)?];
        let [l, v] = [0, 1].map(|k| contiguous(&arrays[k]));
        checked(&[("length", &l), ("velocity", &v)])?;
        let muscle = &self.muscle;
        output(py, l.len(), None, |out| {
            for (k, o) in out.iter_mut().enumerate() {
                *o = muscle.gain(l[k], v[k]);
            }
            Ok(())
        })
    }

    /// MuJoCo's `mju_muscleBias` at actuator lengths (m).
    fn bias<'py>(&self, length: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let array = series("length", length)?;
        let l = contiguous(&array);
        checked(&[("length", &l)])?;
        let muscle = &self.muscle;
        output(length.py(), l.len(), None, |out| {
            for (o, &x) in out.iter_mut().zip(l.iter()) {
                *o = muscle.bias(x);
            }
            Ok(())
        })
    }

    /// Pickling: rebuilt from prm, lengthrange and acc0 through the validating constructor.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let this = slf.get();
        let (rebuild, (class, kwargs)) = reduce(slf.as_any(), &[("acc0", this.acc0)])?;
        kwargs.set_item("prm", this.prm.to_vec())?;
        kwargs.set_item("lengthrange", this.lengthrange.to_vec())?;
        Ok((rebuild, (class, kwargs)))
    }

    fn __repr__(&self) -> String {
        format!("MujocoMuscle(lengthrange={:?}, acc0={}, prm={:?})", self.lengthrange, self.acc0, self.prm)
    }
}

/// The thesis's tendon (Eq. 2-1, 3-11): a toe region then a linear region of stiffness
/// `stiffness` (N/m) from the slack length `slack_length` (m), the toe as in Table 2-1.
#[pyclass(module = "musculotendon._musculotendon", frozen)]
pub(crate) struct ThesisTendon {
    pub(crate) tendon: PiecewiseLinearTendon<f64>,
}

#[pymethods]
impl ThesisTendon {
    /// Slack length in m, linear stiffness in N/m (keywords).
    #[new]
    #[pyo3(signature = (*, slack_length, stiffness))]
    fn new(slack_length: f64, stiffness: f64) -> PyResult<Self> {
        Ok(Self { tendon: PiecewiseLinearTendon::with_thesis_toe(slack_length, stiffness).map_err(to_py)? })
    }

    /// Slack length, m.
    #[getter]
    fn slack_length(&self) -> f64 {
        self.tendon.slack_length()
    }

    /// Linear-region stiffness, N/m.
    #[getter]
    fn stiffness(&self) -> f64 {
        self.tendon.linear_stiffness()
    }

    /// Tendon force (N) at tendon lengths (m), scaled by the EMG scale factor `c_e` (Eq. 2-2;
    /// 1 for the unscaled Eq. 2-1 force) (`achilles::scaled_tendon_force`, which checks every
    /// length), with the GIL released.
    #[pyo3(signature = (tendon_length, *, c_e = 1.0))]
    fn force<'py>(&self, tendon_length: &Bound<'py, PyAny>, c_e: f64) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let py = tendon_length.py();
        let array = series("tendon_length", tendon_length)?;
        let lengths = contiguous(&array);
        let tendon = &self.tendon;
        let force = py
            .detach(|| musculotendon::achilles::scaled_tendon_force(tendon, &lengths, c_e))
            .map_err(to_py)?;
        Ok(PyArray1::from_vec(py, force))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let this = slf.get();
        reduce(slf.as_any(), &[("slack_length", this.slack_length()), ("stiffness", this.stiffness())])
    }

    fn __repr__(&self) -> String {
        format!("ThesisTendon(slack_length={}, stiffness={})", self.slack_length(), self.stiffness())
    }
}

/// The scale of slow + fast activation (3.2.4): the peak total activation of a reference
/// (maximum-effort) trial over its peak slow + fast, so that the two-element model's
/// activations sum to the one-element model's.
#[pyfunction]
#[pyo3(signature = (*, slow, fast, total))]
fn summed_activation_scale(
    slow: &Bound<'_, PyAny>,
    fast: &Bound<'_, PyAny>,
    total: &Bound<'_, PyAny>,
) -> PyResult<f64> {
    let (s, f, t) = (series("slow", slow)?, series("fast", fast)?, series("total", total)?);
    musculotendon::activation::summed_activation_scale(&contiguous(&s), &contiguous(&f), &contiguous(&t))
        .map_err(to_py)
}

/// Any activation dynamics' activation from an excitation series (the crate's
/// `activation_from_excitation_into`, which checks the series), with the GIL released.
fn activation_trial<'py>(
    py: Python<'py>,
    dynamics: &(impl ActivationDynamics<f64> + Sync),
    excitation: &Bound<'py, PyAny>,
    sample_interval: f64,
    initial_activation: f64,
    out: Option<Bound<'py, PyArray1<f64>>>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let array = series("excitation", excitation)?;
    let e = contiguous(&array);
    output(py, e.len(), out, |out| {
        musculotendon::activation::activation_from_excitation_into(
            dynamics,
            &e,
            sample_interval,
            initial_activation,
            out,
        )
    })
}

/// Any activation dynamics' da/dt at each (activation, excitation) pair.
fn activation_derivative<'py>(
    dynamics: &(impl ActivationDynamics<f64> + Sync),
    activation: &Bound<'py, PyAny>,
    excitation: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let arrays = [series("activation", activation)?, series("excitation", excitation)?];
    let [a, u] = [0, 1].map(|k| contiguous(&arrays[k]));
    checked(&[("activation", &a), ("excitation", &u)])?;
    output(activation.py(), a.len(), None, |out| {
        for (k, o) in out.iter_mut().enumerate() {
            *o = dynamics.derivative(Activation(a[k]), Excitation(u[k]));
        }
        Ok(())
    })
}

/// An OpenSim activation model's Python class: three parameters as keywords (OpenSim's
/// property names and defaults), their getters, `derivative`, `activation`, pickling
/// through the constructor and `repr`.
macro_rules! opensim_activation {
    ($(#[$doc:meta])* $class:ident, $dynamics:ty, [$($name:ident = $default:tt),+ $(,)?]) => {
        $(#[$doc])*
        #[pyclass(module = "musculotendon._musculotendon", frozen)]
        struct $class {
            dynamics: $dynamics,
        }

        #[pymethods]
        impl $class {
            #[new]
            #[pyo3(signature = (*, $($name = $default),+))]
            fn new($($name: f64),+) -> PyResult<Self> {
                Ok(Self { dynamics: <$dynamics>::new($($name),+).map_err(to_py)? })
            }

            $(
                /// The parameter of this name (s for time constants).
                #[getter]
                fn $name(&self) -> f64 {
                    self.dynamics.$name()
                }
            )+

            /// da/dt (1/s) at each activation and excitation, as OpenSim's `calcDerivative`.
            #[pyo3(signature = (*, activation, excitation))]
            fn derivative<'py>(
                &self,
                activation: &Bound<'py, PyAny>,
                excitation: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyArray1<f64>>> {
                activation_derivative(&self.dynamics, activation, excitation)
            }

            /// Activation from an excitation series (0–1) every `sample_interval` s, from
            /// `initial_activation`, with the rate frozen over each step (exact for a frozen
            /// rate; OpenSim's integrators update it continuously), with the GIL released.
            #[pyo3(signature = (excitation, *, sample_interval, initial_activation = 0.0, out = None))]
            fn activation<'py>(
                &self,
                py: Python<'py>,
                excitation: &Bound<'py, PyAny>,
                sample_interval: f64,
                initial_activation: f64,
                out: Option<Bound<'py, PyArray1<f64>>>,
            ) -> PyResult<Bound<'py, PyArray1<f64>>> {
                activation_trial(py, &self.dynamics, excitation, sample_interval, initial_activation, out)
            }

            fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
                let this = slf.get();
                reduce(slf.as_any(), &[$((stringify!($name), this.$name())),+])
            }

            fn __repr__(&self) -> String {
                let fields: Vec<String> = vec![$(format!("{}={}", stringify!($name), self.$name())),+];
                format!("{}({})", stringify!($class), fields.join(", "))
            }
        }
    };
}

opensim_activation! {
    /// OpenSim's `MuscleFirstOrderActivationDynamicModel` (the Millard and Thelen muscles'):
    /// da/dt = (u − ã)/τ, τ = τ_a (0.5 + 1.5 ã) activating and τ_d / (0.5 + 1.5 ã)
    /// deactivating, ã clamped to [a_min, 1]; OpenSim's defaults (Thelen2003Muscle's are
    /// 0.015 and 0.050 s).
    FirstOrderActivation,
    musculotendon::opensim::FirstOrderActivation<f64>,
    [activation_time_constant = 0.01, deactivation_time_constant = 0.04, minimum_activation = 0.01]
}

opensim_activation! {
    /// OpenSim's `DeGrooteFregly2016Muscle` activation dynamics: a smooth (tanh, `smoothing`)
    /// switch between τ_a (0.5 + 1.5 a) and τ_d / (0.5 + 1.5 a); neither a nor u clamped.
    DeGrooteActivation,
    musculotendon::opensim::DeGrooteActivation<f64>,
    [activation_time_constant = 0.015, deactivation_time_constant = 0.06, smoothing = 0.1]
}

/// MuJoCo's muscle activation dynamics (`mju_muscleDynamics`): `dynprm` = (τ_act, τ_deact,
/// smoothing width) in s, MuJoCo's (0.01, 0.04, 0) when left out; τ scaled by 0.5 + 1.5 a
/// (activation) or divided by it (deactivation), as MuJoCo's. `activation` integrates a
/// series with τ frozen over each step (exact for a frozen τ; MuJoCo's Euler step agrees
/// to O(Δt²) per step).
#[pyclass(module = "musculotendon._musculotendon", frozen)]
struct MujocoActivation {
    dynamics: musculotendon::mujoco::MujocoActivation<f64>,
}

#[pymethods]
impl MujocoActivation {
    #[new]
    #[pyo3(signature = (*, dynprm = None))]
    fn new(dynprm: Option<[f64; 3]>) -> PyResult<Self> {
        let dynprm = dynprm.unwrap_or(musculotendon::mujoco::MujocoActivation::<f64>::DEFAULT_DYNPRM);
        Ok(Self { dynamics: musculotendon::mujoco::MujocoActivation::new(dynprm).map_err(to_py)? })
    }

    /// (τ_act, τ_deact, smoothing width).
    #[getter]
    fn dynprm(&self) -> [f64; 3] {
        self.dynamics.dynprm()
    }

    /// `mju_muscleDynamics`: da/dt (1/s) at each activation and control (excitation).
    #[pyo3(signature = (*, activation, excitation))]
    fn derivative<'py>(
        &self,
        activation: &Bound<'py, PyAny>,
        excitation: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        activation_derivative(&self.dynamics, activation, excitation)
    }

    /// Activation (0–1) from an excitation series (0–1) every `sample_interval` s, from
    /// `initial_activation`, with the GIL released.
    #[pyo3(signature = (excitation, *, sample_interval, initial_activation = 0.0, out = None))]
    fn activation<'py>(
        &self,
        py: Python<'py>,
        excitation: &Bound<'py, PyAny>,
        sample_interval: f64,
        initial_activation: f64,
        out: Option<Bound<'py, PyArray1<f64>>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        activation_trial(py, &self.dynamics, excitation, sample_interval, initial_activation, out)
    }

    /// Pickling: rebuilt from `dynprm` through the validating constructor.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let kwargs = float_dict(slf.py(), &[])?;
        kwargs.set_item("dynprm", slf.get().dynprm().to_vec())?;
        reduce_with(slf.as_any(), None, kwargs)
    }

    fn __repr__(&self) -> String {
        format!("MujocoActivation(dynprm={:?})", self.dynprm())
    }
}

/// Adds this module's functions and classes to the extension module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(summed_activation_scale, m)?)?;
    m.add_class::<OneElementThesisMuscle>()?;
    m.add_class::<TwoElementThesisMuscle>()?;
    m.add_class::<ZajacActivation>()?;
    m.add_class::<ThesisTendon>()?;
    m.add_class::<MujocoMuscle>()?;
    m.add_class::<MujocoActivation>()?;
    m.add_class::<FirstOrderActivation>()?;
    m.add_class::<DeGrooteActivation>()?;
    Ok(())
}
