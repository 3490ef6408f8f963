//! The activation-dynamics kernel (Eq. 3-10, exact step) and its batch API.

use super::BatchFloat;
use super::curves::activation_ok;
use super::float::KernelFloat;
use super::{FeatureKernel, run_kernel};
use crate::activation::ZajacActivation;
use crate::error::Result;
use crate::fastmath::ONE_MINUS_EXP_OVER_MAX;
use crate::series::check_unit_interval;

impl<T: BatchFloat> ZajacActivation<T> {
    /// Activation series from excitation (Eq. 3-10, exact step), as
    /// [`activation_from_excitation_into`](crate::activation::activation_from_excitation_into),
    /// with the per-step decays exp(−k Δt) and offsets computed vectorised,
    /// eight steps ahead (for Δt/τ ≤ 1/4 from the Taylor series of
    /// (1 − e^(−z))/z, without exp or division); the recurrence is then one
    /// multiply-add per sample.
    ///
    /// # Errors
    /// As [`activation_from_excitation_into`](crate::activation::activation_from_excitation_into).
    /// On error the contents of `out` are unspecified.
    pub fn activation_batch_into(
        &self,
        excitation: &[T],
        sample_interval: T,
        initial_activation: T,
        out: &mut [T],
    ) -> Result<()> {
        crate::activation::check_activation_call(excitation, sample_interval, initial_activation, out)?;
        let step = ActivationLoop::<T, true> {
            deactivation_ratio: self.deactivation_ratio(),
            inv_tau: T::one() / self.time_constant(),
            dt: sample_interval,
            initial: initial_activation,
            excitation,
            out,
        };
        // The excitations' range is checked in the pass that computes the steps;
        // where it fails, the named check finds the offender.
        let checked = if step.series_applies() { run_kernel(step) } else { run_kernel(step.exact()) };
        if !checked {
            check_unit_interval("excitation", excitation)?;
        }
        Ok(())
    }
}

/// The activation recurrence over one excitation series. `SERIES`:
/// Δt/τ ≤ [`ONE_MINUS_EXP_OVER_MAX`], so the step may use the series. The loop
/// returns whether every excitation was in [0, 1] (else `out` is unfinished).
struct ActivationLoop<'a, T, const SERIES: bool> {
    deactivation_ratio: T,
    inv_tau: T,
    dt: T,
    initial: T,
    excitation: &'a [T],
    out: &'a mut [T],
}

impl<'a, T: KernelFloat> ActivationLoop<'a, T, true> {
    /// Whether Δt/τ (the largest z of the exact step, as the rate is ≤ 1) is
    /// small enough for the series form of the step.
    fn series_applies(&self) -> bool {
        self.inv_tau.widen() * self.dt.widen() <= ONE_MINUS_EXP_OVER_MAX
    }

    /// The loop with the exact exponential step.
    fn exact(self) -> ActivationLoop<'a, T, false> {
        let Self { deactivation_ratio, inv_tau, dt, initial, excitation, out } = self;
        ActivationLoop { deactivation_ratio, inv_tau, dt, initial, excitation, out }
    }
}

impl<T: KernelFloat, const SERIES: bool> FeatureKernel for ActivationLoop<'_, T, SERIES> {
    type Output = bool;

    #[inline(always)]
    fn run<const FMA: bool>(self) -> bool {
        // Each step's decay d = exp(−k Δt) and offset c = a∞ (1 − d) are computed
        // GROUP samples at a time (vectorised); the recurrence a ← a d + c is one
        // multiply-add per step but a serial chain. Software-pipelined: the chain
        // of one group runs while the next group's decays are computed, so the
        // out-of-order core overlaps the chain's latency with that work.
        //
        // With z = k Δt ≤ 1/4 (every sampling rate above 4/τ; rate ≤ 1 since β ≤ 1),
        // φ(z) = (1 − e^(−z))/z comes from its Taylor series, and then
        // d = 1 − z φ and c = e Δt/τ φ need neither an exp nor a division.
        const GROUP: usize = 8;
        let Self { deactivation_ratio: beta, inv_tau, dt, initial, excitation, out } = self;
        let k = inv_tau * dt;
        let mut bad = 0u64;
        let mut step = |e: &[T], d: &mut [T; GROUP], c: &mut [T; GROUP]| {
            for ((d, c), &e) in d.iter_mut().zip(c.iter_mut()).zip(e) {
                bad |= u64::from(!activation_ok(e));
                let rate = beta + (T::one() - beta) * e;
                if SERIES {
                    let z = rate * k;
                    let phi = T::one_minus_exp_over::<FMA>(z);
                    *d = T::one() - z * phi;
                    *c = e * k * phi;
                } else {
                    *d = T::vexp::<FMA>(-rate * inv_tau * dt);
                    *c = e / rate * (T::one() - *d);
                }
            }
        };
        let mut a = initial;
        let mut groups = out.chunks_mut(GROUP).zip(excitation.chunks(GROUP)).peekable();
        let (mut d, mut c) = ([T::zero(); GROUP], [T::zero(); GROUP]);
        if let Some((_, e)) = groups.peek() {
            step(e, &mut d, &mut c);
        }
        while let Some((o, _)) = groups.next() {
            let (mut d_next, mut c_next) = ([T::zero(); GROUP], [T::zero(); GROUP]);
            if let Some((_, e)) = groups.peek() {
                step(e, &mut d_next, &mut c_next);
            }
            for ((o, &d), &c) in o.iter_mut().zip(d.iter()).zip(c.iter()) {
                *o = a;
                a = T::madd::<FMA>(a, d, c);
            }
            (d, c) = (d_next, c_next);
        }
        bad == 0
    }
}
