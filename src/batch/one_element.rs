//! The one-element force kernel (Eq. 3-1) and its batch API.

use super::BatchFloat;
use super::curves::{ForceLengthKernel, ForceVelocityKernel, activation_ok};
use super::table::TableFloat;
use super::table::TableView;
use super::{
    BLOCK, FeatureKernel, OneElementBatch, PreparedKernel, prefetch_next, run_kernel, validate_shapes,
};
use crate::error::Result;
use crate::muscle::{Scaled, ThesisOneElementMuscle};
use crate::series::check_unit_interval;

impl<T: BatchFloat> ThesisOneElementMuscle<T> {
    /// Force along the line of action (Eq. 3-1), N, for every state of `batch`,
    /// written into `out`: the vectorised kernel for the thesis's one-element
    /// model, in `f64` or `f32`.
    ///
    /// # Errors
    /// Series of unequal length (or `out` of another length); a length ≤ 0, a
    /// pennation outside [0, π/2), an activation outside [0, 1] or any
    /// non-finite value, named by series and index. On error the contents
    /// of `out` are unspecified.
    pub fn force_batch_into(&self, batch: &OneElementBatch<'_, T>, out: &mut [T]) -> Result<()> {
        self.force_batch_with(None, batch, out)
    }

    /// This muscle prepared for repeated batches: [`OneElementKernel`].
    pub fn batch_kernel(&self) -> OneElementKernel<T> {
        PreparedKernel::new(self.clone(), self.active_force_length())
    }

    fn force_batch_with(
        &self,
        table: Option<TableView<'_, T>>,
        batch: &OneElementBatch<'_, T>,
        out: &mut [T],
    ) -> Result<()> {
        validate_shapes(
            [batch.fascicle_length, batch.fascicle_velocity, batch.pennation],
            &[("activation", batch.activation)],
            out.len(),
        )?;
        let p = self.parameters();
        let n = out.len();
        let pass = OneElementPass {
            fl: ForceLengthKernel::new(
                self.active_force_length(),
                self.passive_force_length(),
                p.normalizing_length(),
            ),
            table,
            fv: ForceVelocityKernel::new(self.force_velocity()),
            inv_l0: T::one() / p.normalizing_length(),
            f_max: p.max_isometric_force(),
            inputs: [
                &batch.fascicle_length[..n],
                &batch.fascicle_velocity[..n],
                &batch.pennation[..n],
                &batch.activation[..n],
            ],
        };
        // Each block's ranges are checked right after its force pass (from L1: one
        // pass over memory), and the kernel stops at the first bad block; the named
        // checks then find the offender. They accept exactly what the block checks
        // accept, so the unchecked rerun below is only a guard against the two ever
        // drifting apart: it can finish `out` but never skip an error.
        if !run_kernel(OneElementLoop::<T, true> { pass, out: &mut *out }) {
            let [l, v, b, a] = pass.inputs;
            pass.fl.check_kinematics(l, v, b)?;
            check_unit_interval("activation", a)?;
            run_kernel(OneElementLoop::<T, false> { pass, out });
        }
        Ok(())
    }
}

/// A thesis one-element muscle prepared for repeated batches (Eq. 3-1).
///
/// [`ThesisOneElementMuscle::batch_kernel`] tabulates Otten's active
/// force-length curve (Eq. 3-4) once, as piecewise polynomials on a mesh that
/// refines geometrically towards l̂ = 1 (where the curve is not smooth), each
/// piece checked against the formula to 2e-13 relative (1e-6 in f32; at half the tolerance on 17 points per piece).
/// [`force_into`](Self::force_into) then reads the curve from the table in
/// place of its two logarithms and three exponentials; states outside the
/// table's [`domain`](Self::table_domain) (for the thesis's curve about
/// 0.28 < l̂ < 2) use the formula, sample by sample. The forces agree with the scalar API to
/// 1e-12 relative (1e-5 in f32), as those of
/// [`force_batch_into`](ThesisOneElementMuscle::force_batch_into) do.
///
/// Building a kernel fits and checks about 2 800 pieces (about 5 ms; 384 KiB
/// in f64, 256 KiB in f32, of which a trial touches a few KiB). In f64 it
/// saves about a third of `force_batch_into`'s time (docs/performance.md), so
/// it pays from a few 10⁶ samples evaluated with one set of curve parameters.
/// In f32 the formula is cheap and the table is read by gathers, which some
/// CPUs run slowly: there the kernel may not be faster, so time both. For a
/// sweep over the curve's parameters, call `force_batch_into`.
///
/// # Example
/// ```
/// use musculotendon::batch::OneElementBatch;
/// use musculotendon::muscle::{MuscleParameters, OneElementMuscle};
/// let muscle = OneElementMuscle::thesis(MuscleParameters::from_fascicle_slack_length(1179.0_f64, 0.055)?);
/// let kernel = muscle.batch_kernel();
/// let (length, velocity) = ([0.05, 0.055, 0.06], [-0.1, 0.0, 0.1]);
/// let (pennation, activation) = ([0.3, 0.3, 0.3], [1.0, 0.5, 0.0]);
/// let batch = OneElementBatch {
///     fascicle_length: &length,
///     fascicle_velocity: &velocity,
///     pennation: &pennation,
///     activation: &activation,
/// };
/// let (mut tabled, mut direct) = ([0.0; 3], [0.0; 3]);
/// kernel.force_into(&batch, &mut tabled)?;
/// muscle.force_batch_into(&batch, &mut direct)?;
/// for (a, b) in tabled.iter().zip(&direct) {
///     assert!((a - b).abs() <= 1e-12 * b.abs());
/// }
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub type OneElementKernel<T> = PreparedKernel<ThesisOneElementMuscle<T>, T>;

impl<T: BatchFloat> OneElementKernel<T> {
    /// Force along the line of action (Eq. 3-1), N, for every state of
    /// `batch`, written into `out`; as
    /// [`ThesisOneElementMuscle::force_batch_into`], with Otten's curve
    /// read from the kernel's table.
    ///
    /// # Errors
    /// As [`ThesisOneElementMuscle::force_batch_into`].
    pub fn force_into(&self, batch: &OneElementBatch<'_, T>, out: &mut [T]) -> Result<()> {
        self.muscle().force_batch_with(self.table_view(), batch, out)
    }
}

/// What the one-element loop reads: the curves' constants, the table, the
/// scales and the input series (cut to the output's length).
#[derive(Clone, Copy)]
struct OneElementPass<'a, T: TableFloat> {
    fl: ForceLengthKernel<T>,
    table: Option<TableView<'a, T>>,
    fv: ForceVelocityKernel<T>,
    inv_l0: T,
    f_max: T,
    inputs: [&'a [T]; 4],
}

/// The one-element force loop over one batch, into `out`. With `CHECK`, each
/// block's ranges are checked after its force pass, and the loop returns
/// `false` (the output unfinished) at the first block with a bad sample.
struct OneElementLoop<'a, 'o, T: TableFloat, const CHECK: bool> {
    pass: OneElementPass<'a, T>,
    out: &'o mut [T],
}

impl<T: TableFloat, const CHECK: bool> FeatureKernel for OneElementLoop<'_, '_, T, CHECK> {
    type Output = bool;

    #[inline(always)]
    fn run<const FMA: bool>(self) -> bool {
        let OneElementPass { fl, table, fv, inv_l0, f_max, inputs: [l, v, b, a] } = self.pass;
        // Blocks of BLOCK samples, one transcendental per pass (`ForceLengthKernel::active`).
        let mut fa = [T::zero(); BLOCK];
        for (((o, l), (v, b)), a) in self
            .out
            .chunks_mut(BLOCK)
            .zip(l.chunks(BLOCK))
            .zip(v.chunks(BLOCK).zip(b.chunks(BLOCK)))
            .zip(a.chunks(BLOCK))
        {
            prefetch_next([l, v, b, a]);
            let fa = &mut fa[..o.len()];
            fl.active_from::<FMA>(table.as_ref(), l, inv_l0, fa);
            for (((o, &fa), (&l, &v)), (&b, &a)) in
                o.iter_mut().zip(fa.iter()).zip(l.iter().zip(v)).zip(b.iter().zip(a))
            {
                let l_hat = l * inv_l0;
                *o = f_max * (a * fa * fv.eval(v * inv_l0) + fl.passive(l_hat)) * T::vcos::<FMA>(b);
            }
            // The block's ranges, checked right after the pass that loaded it (from
            // L1, not memory): an OR of 64-bit flags, which vectorises. In the force
            // loop itself the checks kept the two-element loop from vectorising.
            if CHECK {
                let mut bad = 0u64;
                for (((&l, &v), &b), &a) in l.iter().zip(v).zip(b).zip(a) {
                    bad |= u64::from(!(fl.state_ok(l, v, b) & activation_ok(a)));
                }
                if bad != 0 {
                    return false;
                }
            }
        }
        true
    }
}
