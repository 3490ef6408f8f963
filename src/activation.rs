//! Excitation–activation dynamics (thesis 3.2.4, Eq. 3-10; chapter 4, Eq. 4-1).
//!
//! Excitation `e(t)` (the square root of EMG intensity, normalised to [0, 1])
//! drives the active state `a(t)` through a first-order transfer function.
//! The thesis uses Zajac's (1989) form, [`ZajacActivation`], with the constants
//! of Table 3-3.

use crate::error::Result;
use crate::num::lit;
use crate::series::{
    check_buffer, check_each, check_input, check_parameter, check_positive_parameter, check_same_len,
    check_sample_interval, check_unit_interval,
};
use num_traits::Float;

/// A normalised activation a ∈ [0, 1]: the state of activation dynamics (the active state of
/// Eq. 3-10).
///
/// A newtype, as is [`Excitation`]: an activation and an excitation are both floats in [0, 1],
/// and MuJoCo's `mju_muscleDynamics(ctrl, act)` takes them in the opposite order to this
/// crate's `(activation, excitation)`, so bare floats would let a swapped call compile and
/// return a plausible wrong rate. There is deliberately no `From<T>`: `x.into()` would
/// convert to either.
///
/// ```compile_fail,E0308
/// use musculotendon::activation::{Activation, ActivationDynamics, Excitation, ZajacActivation};
/// // Two bare floats do not compile: which is which?
/// ZajacActivation::<f64>::total().derivative(0.2, 0.5);
/// ```
///
/// ```compile_fail,E0308
/// use musculotendon::activation::{Activation, ActivationDynamics, Excitation, ZajacActivation};
/// // Nor does the swapped order.
/// ZajacActivation::<f64>::total().derivative(Excitation(0.5), Activation(0.2));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[repr(transparent)]
pub struct Activation<T>(pub T);

/// A normalised neural excitation u ∈ [0, 1]: the input of activation dynamics (e(t) of
/// Eq. 3-10, MuJoCo's `ctrl`). A newtype for the reason given at [`Activation`].
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[repr(transparent)]
pub struct Excitation<T>(pub T);

/// First-order excitation → activation dynamics.
///
/// Object-safe: a `Box<dyn ActivationDynamics<f64>>` can be chosen at run time.
/// Excitation and activation are normalised to [0, 1] and typed ([`Activation`],
/// [`Excitation`]) so that they cannot be passed in each other's place; time is in seconds.
///
/// ```
/// use musculotendon::activation::{Activation, ActivationDynamics, Excitation, ZajacActivation};
/// let z = ZajacActivation::<f64>::total();
/// // Eq. 3-10 at a = 0.2, e = 0.5: (0.5 − (0.6 + 0.4·0.5)·0.2) / 0.035 s.
/// let rate = z.derivative(Activation(0.2), Excitation(0.5));
/// assert!((rate - 0.34 / 0.035).abs() < 1e-12);
/// let Activation(next) = z.step(Activation(0.2), Excitation(0.5), 1e-3);
/// assert!(next > 0.2);
/// ```
///
/// # Implementing it
/// `derivative` is da/dt; `step` integrates it over one step with the excitation held (the
/// crate's models integrate exactly). One time constant, 20 ms, for rise and fall:
/// ```
/// use musculotendon::activation::{Activation, ActivationDynamics, Excitation};
/// struct FirstOrder;
/// impl ActivationDynamics<f64> for FirstOrder {
///     fn derivative(&self, Activation(a): Activation<f64>, Excitation(u): Excitation<f64>) -> f64 {
///         (u - a) / 0.02
///     }
///     fn step(&self, Activation(a): Activation<f64>, Excitation(u): Excitation<f64>, dt: f64) -> Activation<f64> {
///         Activation(u + (a - u) * (-dt / 0.02).exp())
///     }
/// }
/// musculotendon::testing::check_activation_dynamics(&FirstOrder, &Default::default())?;
/// # Ok::<(), musculotendon::testing::Nonconformance>(())
/// ```
pub trait ActivationDynamics<T: Float> {
    /// da/dt at `activation` and `excitation`, in 1/s.
    fn derivative(&self, activation: Activation<T>, excitation: Excitation<T>) -> T;

    /// Activation after `dt` seconds with `excitation` held constant over the step
    /// (zero-order hold). Implementations integrate exactly where they can.
    fn step(&self, activation: Activation<T>, excitation: Excitation<T>, dt: T) -> Activation<T>;
}

crate::forward::forward_to_pointee!(ActivationDynamics {
    fn derivative(&self, activation: Activation<T>, excitation: Excitation<T>) -> T;
    fn step(&self, activation: Activation<T>, excitation: Excitation<T>, dt: T) -> Activation<T>;
});

/// Zajac (1989) activation dynamics, thesis Eq. 3-10 (and Eq. 4-1):
///
/// da/dt = [e − (β + (1 − β) e) a] / τ
///
/// `τ` is the activation time constant (s) and `β` (the thesis's symbol; here
/// `deactivation_ratio`, since β is the pennation angle everywhere else in the crate) the
/// ratio of the activation to the deactivation time constant, so deactivation runs with τ/β.
///
/// For excitation held over a step the equation is linear in `a`, and
/// [`step`](ActivationDynamics::step) integrates it exactly:
/// a ← a∞ + (a − a∞) exp(−k Δt), with k = (β + (1 − β) e)/τ and
/// a∞ = e/(β + (1 − β) e). The step is unconditionally stable and keeps
/// a ∈ [0, 1] for any Δt > 0.
///
/// # Example
/// ```
/// use musculotendon::activation::{Activation, ActivationDynamics, Excitation, ZajacActivation};
/// let fast = ZajacActivation::<f64>::fast(); // τ = 25 ms, β = 0.6 (Table 3-3)
/// // Steady state at half excitation: 0.5 / (0.6 + 0.4 · 0.5) = 0.625.
/// let a = fast.step(Activation(0.0), Excitation(0.5), 10.0).0;
/// assert!((a - 0.625).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZajacActivation<T> {
    time_constant: T,
    deactivation_ratio: T,
    inv_time_constant: T,
}

impl<T: Float> ZajacActivation<T> {
    /// Builds the dynamics from τ (s) and the ratio β = τ / τ_deactivation.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) when τ is outside
    /// [10⁻⁴, 10] s ([`TIME_CONSTANT_RANGE`](crate::series::TIME_CONSTANT_RANGE)) or
    /// not finite, or the ratio outside (0, 1].
    pub fn new(time_constant: T, deactivation_ratio: T) -> Result<Self> {
        crate::series::check_time_constant("time_constant", time_constant)?;
        check_parameter("deactivation_ratio", deactivation_ratio, "in (0, 1]", |b| {
            b > T::zero() && b <= T::one()
        })?;
        Ok(Self { time_constant, deactivation_ratio, inv_time_constant: T::one() / time_constant })
    }

    /// Fast motor units: τ = 25 ms, β = 0.6 (Table 3-3, "Fast Excitation").
    pub fn fast() -> Self {
        Self::preset(0.025)
    }

    /// Slow motor units: τ = 45 ms, β = 0.6 (Table 3-3, "Slow Excitation").
    pub fn slow() -> Self {
        Self::preset(0.045)
    }

    /// Whole muscle, driven by total EMG intensity: τ = 35 ms (mean of slow and
    /// fast), β = 0.6 (Table 3-3, "Total Excitation").
    pub fn total() -> Self {
        Self::preset(0.035)
    }

    fn preset(tau: f64) -> Self {
        let time_constant = lit::<T>(tau);
        Self { time_constant, deactivation_ratio: lit(0.6), inv_time_constant: T::one() / time_constant }
    }

    /// Activation time constant τ, in s.
    pub fn time_constant(&self) -> T {
        self.time_constant
    }

    /// The ratio β of the activation to the deactivation time constant (Eq. 3-10's β).
    pub fn deactivation_ratio(&self) -> T {
        self.deactivation_ratio
    }

    /// Deactivation time constant τ/β, in s.
    pub fn deactivation_time_constant(&self) -> T {
        self.time_constant / self.deactivation_ratio
    }

    /// Steady-state activation for a constant excitation: e / (β + (1 − β) e).
    #[inline]
    pub fn steady_state(&self, excitation: T) -> T {
        excitation / (self.deactivation_ratio + (T::one() - self.deactivation_ratio) * excitation)
    }
}

impl<T: Float> ActivationDynamics<T> for ZajacActivation<T> {
    #[inline]
    fn derivative(&self, Activation(activation): Activation<T>, Excitation(excitation): Excitation<T>) -> T {
        (excitation
            - (self.deactivation_ratio + (T::one() - self.deactivation_ratio) * excitation) * activation)
            * self.inv_time_constant
    }

    #[inline]
    fn step(
        &self,
        Activation(activation): Activation<T>,
        Excitation(excitation): Excitation<T>,
        dt: T,
    ) -> Activation<T> {
        let rate_scale = self.deactivation_ratio + (T::one() - self.deactivation_ratio) * excitation;
        let target = excitation / rate_scale;
        let decay = (-(rate_scale * self.inv_time_constant) * dt).exp();
        Activation(target + (activation - target) * decay)
    }
}

/// Turns an excitation series into an activation series (Eq. 3-10), returned as a new vector.
///
/// Sample `i` is at time `i · sample_interval`. `activation[0] = initial_activation`,
/// and each later sample is one [`step`](ActivationDynamics::step) from the one
/// before, with `excitation[i]` held over `[tᵢ, tᵢ₊₁)`.
///
/// # Errors
/// Empty series, excitation samples outside [0, 1] or not finite (named by index),
/// `initial_activation` outside [0, 1], and a non-positive `sample_interval`.
///
/// # Example
/// ```
/// use musculotendon::activation::{activation_from_excitation, ZajacActivation};
/// let excitation = vec![1.0; 200];                      // a step of full excitation
/// let a = activation_from_excitation(&ZajacActivation::total(), &excitation, 0.001, 0.0)?;
/// // After one time constant (35 ms) activation has risen by 1 − 1/e of the way to 1.
/// assert!((a[35] - (1.0 - (-1.0f64).exp())).abs() < 1e-9);
/// # Ok::<(), musculotendon::Error>(())
/// ```
#[must_use = "returns a newly allocated output; `activation_from_excitation_into` fills a buffer you reuse"]
pub fn activation_from_excitation<T: Float, A: ActivationDynamics<T> + ?Sized>(
    dynamics: &A,
    excitation: &[T],
    sample_interval: T,
    initial_activation: T,
) -> Result<Vec<T>> {
    let mut out = vec![T::zero(); excitation.len()];
    activation_from_excitation_into(dynamics, excitation, sample_interval, initial_activation, &mut out)?;
    Ok(out)
}

/// As [`activation_from_excitation`], writing into a caller-owned buffer of the
/// same length as `excitation`.
///
/// # Errors
/// As [`activation_from_excitation`], plus a wrongly sized `out`.
pub fn activation_from_excitation_into<T: Float, A: ActivationDynamics<T> + ?Sized>(
    dynamics: &A,
    excitation: &[T],
    sample_interval: T,
    initial_activation: T,
    out: &mut [T],
) -> Result<()> {
    check_activation_call(excitation, sample_interval, initial_activation, out)?;
    check_unit_interval("excitation", excitation)?;
    integrate(dynamics, excitation, sample_interval, initial_activation, out);
    Ok(())
}

/// The checks of an activation-from-excitation call other than the excitations' range
/// (which the batch kernel checks in its own pass): the sample interval, a non-empty
/// series, the initial activation in [0, 1] and `out` as long as the series.
pub(crate) fn check_activation_call<T: Float>(
    excitation: &[T],
    sample_interval: T,
    initial_activation: T,
    out: &[T],
) -> Result<()> {
    check_sample_interval(sample_interval)?;
    crate::series::check_nonempty("excitation", excitation)?;
    check_input("initial_activation", initial_activation, "in [0, 1]", |a| a >= T::zero() && a <= T::one())?;
    check_buffer("out", out, excitation.len())
}

/// The most cycles [`periodic_activation`] may be asked to run: 10 000.
pub const MAX_PERIODIC_CYCLES: usize = 10_000;

/// Activation over one full period of a periodic excitation (a crank cycle),
/// started from its periodic steady state: the activation at the end of the
/// cycle equals the activation at its start.
///
/// The steady state is found by repeating the cycle, each repetition starting
/// from where the last ended (a contraction for any dissipative dynamics), until
/// the start value changes by less than `tolerance` (or by less than a few ulps
/// of the float type, whichever is larger), at most `max_cycles` times.
///
/// # Errors
/// As [`activation_from_excitation`]; a `tolerance` that is not positive;
/// `max_cycles` outside [1, [`MAX_PERIODIC_CYCLES`]]; and
/// [`Error::NoConvergence`](crate::Error::NoConvergence) when `max_cycles`
/// repetitions do not reach the tolerance.
///
/// # Example
/// ```
/// use musculotendon::activation::{periodic_activation, Activation, ActivationDynamics, Excitation, ZajacActivation};
/// let n = 400;
/// let dt = 0.75 / n as f64; // one crank cycle at 80 r.p.m.
/// let e: Vec<f64> = (0..n).map(|i| if i < n / 2 { 0.8 } else { 0.05 }).collect();
/// let dyn_total = ZajacActivation::total();
/// let a = periodic_activation(&dyn_total, &e, dt, 1e-12, 100)?;
/// // Stepping once more from the end comes back to the start.
/// let Activation(next) = dyn_total.step(Activation(a[n - 1]), Excitation(e[n - 1]), dt);
/// assert!((next - a[0]).abs() < 1e-10);
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn periodic_activation<T: Float, A: ActivationDynamics<T> + ?Sized>(
    dynamics: &A,
    excitation: &[T],
    sample_interval: T,
    tolerance: T,
    max_cycles: usize,
) -> Result<Vec<T>> {
    check_sample_interval(sample_interval)?;
    crate::series::check_nonempty("excitation", excitation)?;
    check_unit_interval("excitation", excitation)?;
    check_positive_parameter("tolerance", tolerance)?;
    // A bound on the work a count can ask for (a trial converges in a few
    // cycles; usize::MAX cycles would be a hang).
    if !(1..=MAX_PERIODIC_CYCLES).contains(&max_cycles) {
        return Err(crate::Error::InvalidInput {
            name: "max_cycles",
            value: max_cycles as f64,
            expected: "in [1, 10 000] (MAX_PERIODIC_CYCLES)",
        });
    }
    let n = excitation.len();
    let mut out = vec![T::zero(); n];
    let mut start = T::zero();
    let mut change = T::infinity();
    for _ in 0..max_cycles {
        integrate(dynamics, excitation, sample_interval, start, &mut out);
        let Activation(next) =
            dynamics.step(Activation(out[n - 1]), Excitation(excitation[n - 1]), sample_interval);
        change = (next - start).abs();
        start = next;
        // A tolerance below the float's resolution cannot be met by a rounding map; stop there too.
        let resolution = T::epsilon() * lit(8.0) * start.abs().max(T::one());
        if change <= tolerance.max(resolution) {
            integrate(dynamics, excitation, sample_interval, start, &mut out);
            return Ok(out);
        }
    }
    Err(crate::Error::NoConvergence {
        procedure: "periodic activation steady state",
        iterations: max_cycles,
        residual: crate::num::report(change),
    })
}

/// The thesis's amplitude scaling of slow and fast activations (section 3.2.4):
/// "the activation level of the summed slow and fast motor units was scaled in
/// amplitude to equal the total activation during the maximum-effort pedalling
/// trials".
///
/// Returns the factor k = max(â_total) / max(â_slow + â_fast) over the
/// reference (maximum-effort) trial. Multiply the slow and fast activations of
/// every trial of that muscle by k before driving the two-element model.
///
/// # Errors
/// Empty or unequal-length series, samples that are negative or not finite
/// (named by index), and a reference whose total or summed slow + fast peak is
/// zero ([`Error::NonPositivePeak`](crate::Error::NonPositivePeak)); a factor
/// beyond the float's range ([`Error::NotRepresentable`](crate::Error::NotRepresentable)).
///
/// # Example
/// ```
/// use musculotendon::activation::summed_activation_scale;
/// let slow = [0.1, 0.3, 0.2];
/// let fast = [0.1, 0.2, 0.4];
/// let total = [0.2, 0.9, 0.5];
/// // Peak of slow + fast is 0.6 (the last sample); peak total is 0.9.
/// assert!((summed_activation_scale(&slow, &fast, &total)? - 1.5f64).abs() < 1e-12);
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn summed_activation_scale<T: Float>(
    reference_slow: &[T],
    reference_fast: &[T],
    reference_total: &[T],
) -> Result<T> {
    crate::series::check_nonempty("reference_total", reference_total)?;
    check_same_len("reference_slow", reference_slow, "reference_total", reference_total)?;
    check_same_len("reference_fast", reference_fast, "reference_total", reference_total)?;
    for (name, series) in [
        ("reference_slow", reference_slow),
        ("reference_fast", reference_fast),
        ("reference_total", reference_total),
    ] {
        check_each(name, series, "[0, ∞)", |a| a >= T::zero())?;
    }
    // Halves throughout: (s + f)/2 cannot overflow where s + f would (1e308 + 1e308).
    let half = lit::<T>(0.5);
    let summed_half_peak =
        reference_slow.iter().zip(reference_fast).map(|(&s, &f)| s * half + f * half).fold(T::zero(), T::max);
    let total_peak = reference_total.iter().copied().fold(T::zero(), T::max);
    for (series, peak) in
        [("reference_slow + reference_fast", summed_half_peak), ("reference_total", total_peak)]
    {
        if peak <= T::zero() {
            return Err(crate::Error::NonPositivePeak { series, value: crate::num::report(peak) });
        }
    }
    crate::series::finite_result("the activation scale", total_peak * half / summed_half_peak)
}

/// The unchecked loop behind the series functions.
#[inline]
fn integrate<T: Float, A: ActivationDynamics<T> + ?Sized>(
    dynamics: &A,
    excitation: &[T],
    dt: T,
    initial: T,
    out: &mut [T],
) {
    let mut a = initial;
    for (o, &e) in out.iter_mut().zip(excitation) {
        *o = a;
        a = dynamics.step(Activation(a), Excitation(e), dt).0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;
    use approx::assert_relative_eq;

    #[test]
    fn table_3_3_presets() {
        let f = ZajacActivation::<f64>::fast();
        let s = ZajacActivation::<f64>::slow();
        let t = ZajacActivation::<f64>::total();
        assert_relative_eq!(f.time_constant(), 0.025);
        assert_relative_eq!(s.time_constant(), 0.045);
        assert_relative_eq!(t.time_constant(), 0.035);
        for p in [f, s, t] {
            assert_relative_eq!(p.deactivation_ratio(), 0.6);
        }
        // Total τ is the mean of slow and fast (thesis 3.2.4).
        assert_relative_eq!(
            t.time_constant(),
            0.5 * (f.time_constant() + s.time_constant()),
            epsilon = 1e-15
        );
        assert_relative_eq!(t.deactivation_time_constant(), 0.035 / 0.6, epsilon = 1e-15);
    }

    #[test]
    fn derivative_matches_eq_3_10_by_hand() {
        // τ = 35 ms, β = 0.6, e = 0.5, a = 0.2:
        // da/dt = (0.5 − (0.6 + 0.4·0.5)·0.2)/0.035 = (0.5 − 0.16)/0.035 = 9.714285…
        let z = ZajacActivation::<f64>::total();
        assert_relative_eq!(z.derivative(Activation(0.2), Excitation(0.5)), 0.34 / 0.035, epsilon = 1e-12);
    }

    #[test]
    fn exact_step_by_hand() {
        // From a = 0 with e = 1: k = 1/τ, a∞ = 1 → a(Δt) = 1 − exp(−Δt/τ).
        let z = ZajacActivation::<f64>::fast();
        assert_relative_eq!(
            z.step(Activation(0.0), Excitation(1.0), 0.025).0,
            1.0 - (-1.0f64).exp(),
            epsilon = 1e-14
        );
        // From a = 1 with e = 0: k = β/τ, a∞ = 0 → a(Δt) = exp(−β Δt/τ).
        assert_relative_eq!(
            z.step(Activation(1.0), Excitation(0.0), 0.025).0,
            (-0.6f64).exp(),
            epsilon = 1e-14
        );
    }

    #[test]
    fn steady_states_from_equations_md() {
        let z = ZajacActivation::<f64>::slow();
        assert_relative_eq!(z.steady_state(1.0), 1.0);
        assert_relative_eq!(z.steady_state(0.5), 0.625, epsilon = 1e-15);
        assert_relative_eq!(z.steady_state(0.0), 0.0);
    }

    #[test]
    fn constructor_rejects_invalid_parameters() {
        for (tau, beta) in [(0.0, 0.6), (-0.01, 0.6), (f64::NAN, 0.6), (f64::INFINITY, 0.6)] {
            assert!(matches!(
                ZajacActivation::new(tau, beta),
                Err(Error::InvalidParameter { name: "time_constant", .. })
            ));
        }
        for beta in [0.0, -0.1, 1.0001, f64::NAN] {
            assert!(matches!(
                ZajacActivation::new(0.03, beta),
                Err(Error::InvalidParameter { name: "deactivation_ratio", .. })
            ));
        }
        assert!(ZajacActivation::new(0.03, 1.0).is_ok());
    }

    #[test]
    fn series_rejects_bad_excitation() {
        let z = ZajacActivation::<f64>::total();
        assert!(matches!(
            activation_from_excitation(&z, &[0.1, 1.2, 0.3], 0.001, 0.0),
            Err(Error::OutOfRange { series: "excitation", index: 1, .. })
        ));
        assert!(matches!(
            activation_from_excitation(&z, &[0.1, -0.01], 0.001, 0.0),
            Err(Error::OutOfRange { index: 1, .. })
        ));
        assert!(matches!(
            activation_from_excitation(&z, &[0.1, f64::NAN], 0.001, 0.0),
            Err(Error::NonFinite { index: 1, .. })
        ));
        assert!(matches!(
            activation_from_excitation(&z, &[0.1], 0.001, 1.5),
            Err(Error::InvalidInput { name: "initial_activation", .. })
        ));
        assert!(matches!(
            activation_from_excitation(&z, &[0.1], 0.0, 0.0),
            Err(Error::InvalidTimeStep { .. })
        ));
        assert!(matches!(
            activation_from_excitation::<f64, _>(&z, &[], 0.001, 0.0),
            Err(Error::EmptySeries { .. })
        ));
    }

    #[test]
    fn periodic_converges_in_f32_with_a_tight_tolerance() {
        let z = ZajacActivation::<f32>::slow();
        let e: Vec<f32> = (0..200).map(|i| if i < 80 { 0.9 } else { 0.1 }).collect();
        let a = periodic_activation(&z, &e, 0.003, 1e-12, 100).unwrap();
        assert!((z.step(Activation(a[199]), Excitation(e[199]), 0.003).0 - a[0]).abs() < 1e-6);
    }

    #[test]
    fn periodic_reports_non_convergence() {
        let z = ZajacActivation::<f64>::total();
        let e = vec![0.5; 10];
        assert!(matches!(periodic_activation(&z, &e, 0.001, 1e-14, 1), Err(Error::NoConvergence { .. })));
    }

    #[test]
    fn summed_scale_rejects_degenerate_references() {
        assert!(matches!(
            summed_activation_scale(&[0.0f64, 0.0], &[0.0, 0.0], &[0.1, 0.2]),
            Err(Error::NonPositivePeak { .. })
        ));
        assert!(matches!(
            summed_activation_scale(&[0.1f64], &[0.1, 0.2], &[0.1]),
            Err(Error::LengthMismatch { series: "reference_fast", .. })
        ));
        assert!(matches!(
            summed_activation_scale(&[0.1f64, -0.2], &[0.1, 0.2], &[0.1, 0.3]),
            Err(Error::OutOfRange { series: "reference_slow", index: 1, .. })
        ));
        assert!(matches!(summed_activation_scale::<f64>(&[], &[], &[]), Err(Error::EmptySeries { .. })));
    }

    #[test]
    fn dynamics_are_object_safe() {
        let boxed: Box<dyn ActivationDynamics<f64>> = Box::new(ZajacActivation::fast());
        let a = activation_from_excitation(&boxed, &[1.0, 1.0], 0.01, 0.0).unwrap();
        assert_relative_eq!(a[1], 1.0 - (-0.4f64).exp(), epsilon = 1e-14);
    }
}

crate::persist::serde_via_constructor!(
    ZajacActivation { time_constant: T, deactivation_ratio: T },
    |s| Record { time_constant: s.time_constant, deactivation_ratio: s.deactivation_ratio },
    |r| ZajacActivation::new(r.time_constant, r.deactivation_ratio),
);
