//! The two-element force kernel (Eq. 3-2) and its batch API.

use super::BatchFloat;
use super::curves::{ForceLengthKernel, ForceVelocityKernel, activation_ok};
use super::table::TableFloat;
use super::table::TableView;
use super::{
    BLOCK, FeatureKernel, PreparedKernel, TwoElementBatch, prefetch_next, run_kernel, validate_shapes,
};
use crate::error::Result;
use crate::muscle::{Scaled, ThesisTwoElementMuscle};
use crate::series::check_unit_interval;

impl<T: BatchFloat> ThesisTwoElementMuscle<T> {
    /// Force along the line of action (Eq. 3-2), N, for every state of `batch`,
    /// written into `out`: the vectorised kernel for the thesis's two-element
    /// model, in `f64` or `f32`.
    ///
    /// # Errors
    /// As [`ThesisOneElementMuscle::force_batch_into`](crate::muscle::ThesisOneElementMuscle::force_batch_into),
    /// for both activations.
    pub fn force_batch_into(&self, batch: &TwoElementBatch<'_, T>, out: &mut [T]) -> Result<()> {
        self.force_batch_with(None, batch, out)
    }

    /// This muscle prepared for repeated batches: [`TwoElementKernel`].
    pub fn batch_kernel(&self) -> TwoElementKernel<T> {
        PreparedKernel::new(self.clone(), self.active_force_length())
    }

    fn force_batch_with(
        &self,
        table: Option<TableView<'_, T>>,
        batch: &TwoElementBatch<'_, T>,
        out: &mut [T],
    ) -> Result<()> {
        validate_shapes(
            [batch.fascicle_length, batch.fascicle_velocity, batch.pennation],
            &[("slow_activation", batch.slow_activation), ("fast_activation", batch.fast_activation)],
            out.len(),
        )?;
        let p = self.parameters();
        let n = out.len();
        let pass = TwoElementPass {
            fl: ForceLengthKernel::new(
                self.active_force_length(),
                self.passive_force_length(),
                p.normalizing_length(),
            ),
            table,
            slow: ForceVelocityKernel::new(self.slow_force_velocity()),
            fast: ForceVelocityKernel::new(self.fast_force_velocity()),
            fast_scale: self.fast_scale(),
            inv_l0: T::one() / p.normalizing_length(),
            f_max: p.max_isometric_force(),
            inputs: [
                &batch.fascicle_length[..n],
                &batch.fascicle_velocity[..n],
                &batch.pennation[..n],
                &batch.slow_activation[..n],
                &batch.fast_activation[..n],
            ],
        };
        // Checked block by block, then by name, as in the one-element kernel.
        if !run_kernel(TwoElementLoop::<T, true> { pass, out: &mut *out }) {
            let [l, v, b, a_s, a_f] = pass.inputs;
            pass.fl.check_kinematics(l, v, b)?;
            check_unit_interval("slow_activation", a_s)?;
            check_unit_interval("fast_activation", a_f)?;
            run_kernel(TwoElementLoop::<T, false> { pass, out });
        }
        Ok(())
    }
}

/// A thesis two-element muscle prepared for repeated batches (Eq. 3-2): as
/// [`OneElementKernel`](super::OneElementKernel), built by
/// [`ThesisTwoElementMuscle::batch_kernel`].
pub type TwoElementKernel<T> = PreparedKernel<ThesisTwoElementMuscle<T>, T>;

impl<T: BatchFloat> TwoElementKernel<T> {
    /// Force along the line of action (Eq. 3-2), N, for every state of
    /// `batch`, written into `out`; as
    /// [`ThesisTwoElementMuscle::force_batch_into`], with Otten's curve
    /// read from the kernel's table.
    ///
    /// # Errors
    /// As [`ThesisTwoElementMuscle::force_batch_into`].
    pub fn force_into(&self, batch: &TwoElementBatch<'_, T>, out: &mut [T]) -> Result<()> {
        self.muscle().force_batch_with(self.table_view(), batch, out)
    }
}

/// What the two-element loop reads, as [`OneElementPass`](super::one_element)
/// with the slow and fast curves and the fast element's scale c₁.
#[derive(Clone, Copy)]
struct TwoElementPass<'a, T: TableFloat> {
    fl: ForceLengthKernel<T>,
    table: Option<TableView<'a, T>>,
    slow: ForceVelocityKernel<T>,
    fast: ForceVelocityKernel<T>,
    fast_scale: T,
    inv_l0: T,
    f_max: T,
    inputs: [&'a [T]; 5],
}

/// The two-element force loop over one batch, into `out`; `CHECK` as in the
/// one-element loop.
struct TwoElementLoop<'a, 'o, T: TableFloat, const CHECK: bool> {
    pass: TwoElementPass<'a, T>,
    out: &'o mut [T],
}

impl<T: TableFloat, const CHECK: bool> FeatureKernel for TwoElementLoop<'_, '_, T, CHECK> {
    type Output = bool;

    #[inline(always)]
    fn run<const FMA: bool>(self) -> bool {
        // The constants by value, in locals: read through references, the compiler
        // cannot rule out that the stores to `out` change them, reloads them at every
        // sample and does not vectorise the loop.
        let TwoElementPass {
            fl,
            table,
            slow,
            fast,
            fast_scale: c1,
            inv_l0,
            f_max,
            inputs: [l, v, b, a_s, a_f],
        } = self.pass;
        let mut fa = [T::zero(); BLOCK];
        for ((((o, l), (v, b)), a_s), a_f) in self
            .out
            .chunks_mut(BLOCK)
            .zip(l.chunks(BLOCK))
            .zip(v.chunks(BLOCK).zip(b.chunks(BLOCK)))
            .zip(a_s.chunks(BLOCK))
            .zip(a_f.chunks(BLOCK))
        {
            prefetch_next([l, v, b, a_s, a_f]);
            let fa = &mut fa[..o.len()];
            fl.active_from::<FMA>(table.as_ref(), l, inv_l0, fa);
            // Indexed over slices cut to one length (the bounds checks fold away).
            let n = o.len();
            let (fa, l, v, b, a_s, a_f) = (&fa[..n], &l[..n], &v[..n], &b[..n], &a_s[..n], &a_f[..n]);
            for i in 0..n {
                let (l_hat, v_hat) = (l[i] * inv_l0, v[i] * inv_l0);
                // a_s n_s/d_s + c1 a_f n_f/d_f over one division.
                let ((n_s, d_s), (n_f, d_f)) = (slow.parts(v_hat), fast.parts(v_hat));
                let active = fa[i] * (a_s[i] * n_s * d_f + c1 * a_f[i] * n_f * d_s) / (d_s * d_f);
                o[i] = f_max * (active + fl.passive(l_hat)) * T::vcos::<FMA>(b[i]);
            }
            // Checked after the force, from L1, as in the one-element loop.
            if CHECK {
                let mut bad = 0u64;
                for i in 0..n {
                    let ok = fl.state_ok(l[i], v[i], b[i]) & activation_ok(a_s[i]) & activation_ok(a_f[i]);
                    bad |= u64::from(!ok);
                }
                if bad != 0 {
                    return false;
                }
            }
        }
        true
    }
}
