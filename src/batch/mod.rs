//! Batch evaluation of the thesis's models over structure-of-arrays inputs, for
//! parameter sweeps, Monte-Carlo analyses and calibrations (`f64` and `f32`).
//!
//! Each batch function validates its inputs once (lengths, finiteness, ranges,
//! naming the first offending sample) and runs branch-free loops with the
//! [`fastmath`](crate::fastmath) exp/ln/cos, which the compiler vectorises; it
//! does not allocate. The force kernels check the ranges in the same pass over
//! memory that computes the force, as a vectorised OR of flags over blocks of
//! 256 states; only where a block fails do the named checks run, so on error
//! the contents of `out` are unspecified. [`OneElementKernel`] and
//! [`TwoElementKernel`] add a precomputed table of Otten's curve for repeated
//! batches of one muscle. The results agree with the scalar
//! API ([`OneElementMuscle::force`](crate::muscle::OneElementMuscle::force) and
//! friends) to 1e-12 relative in f64 and 1e-5 in f32 (`tests/batch.rs`, 1 M
//! random states), over the scalar API's whole domain: fascicle lengths from
//! the least positive float to 5 l_0, any finite velocity (beyond
//! |v̂| = 10¹⁵ v0 the force-velocity curve is at its limit, to 10⁻¹⁵),
//! pennation up to π/2 − 1 ulp, where cos β ≈ 6e-17 and the agreement is
//! absolute, within 1e-12 F_max (`tests/batch.rs`, the edges of the domain;
//! the hostile-input harness over random states).
//!
//! The kernels are for the thesis's components (Otten active curve, quadratic
//! passive curve, Hill force-velocity, Zajac activation): other components use
//! the generic, per-sample trial API.

pub(crate) mod table;

use crate::muscle::Scaled;
use table::{OttenTable, SIDE, TableFloat, TableView};

use crate::activation::ZajacActivation;
use crate::error::{Error, Result};
use crate::fastmath::{
    ONE_MINUS_EXP_OVER_MAX, cos32, cos64, exp32, exp64, ln32, ln64, one_minus_exp_over32,
    one_minus_exp_over64, poly32, poly64,
};
use crate::muscle::{ThesisOneElementMuscle, ThesisTwoElementMuscle};
use crate::series::{check_buffer, check_each, check_input, check_same_len, check_sample_interval};

/// Single states of a one-element muscle as structure of arrays (SI; shortening negative).
#[derive(Debug, Clone, Copy)]
pub struct OneElementBatch<'a, T> {
    /// Fascicle length, m.
    pub fascicle_length: &'a [T],
    /// Fascicle velocity, m/s.
    pub fascicle_velocity: &'a [T],
    /// Pennation, rad, in [0, π/2).
    pub pennation: &'a [T],
    /// Activation in [0, 1].
    pub activation: &'a [T],
}

/// Single states of a two-element muscle as structure of arrays (SI; shortening negative).
#[derive(Debug, Clone, Copy)]
pub struct TwoElementBatch<'a, T> {
    /// Fascicle length, m.
    pub fascicle_length: &'a [T],
    /// Fascicle velocity, m/s.
    pub fascicle_velocity: &'a [T],
    /// Pennation, rad, in [0, π/2).
    pub pennation: &'a [T],
    /// Slow activation in [0, 1].
    pub slow_activation: &'a [T],
    /// Fast activation in [0, 1].
    pub fast_activation: &'a [T],
}

macro_rules! batch_impl {
    ($t:ident, $exp:ident, $ln:ident, $cos:ident, $phi:ident, $poly:ident, $c:literal, $one:ident, $two:ident, $act:ident) => {
        impl ThesisOneElementMuscle<$t> {
            /// Force along the line of action (Eq. 3-1), N, for every state of `batch`,
            /// written into `out`: the vectorised kernel for the thesis's one-element model.
            ///
            /// # Errors
            /// Series of unequal length (or `out` of another length); a length ≤ 0, a
            /// pennation outside [0, π/2), an activation outside [0, 1] or any
            /// non-finite value, named by series and index. On error the contents
            /// of `out` are unspecified.
            pub fn force_batch_into(&self, batch: &OneElementBatch<'_, $t>, out: &mut [$t]) -> Result<()> {
                self.force_batch_with(None, batch, out)
            }

            /// This muscle prepared for repeated batches: [`OneElementKernel`].
            pub fn batch_kernel(&self) -> OneElementKernel<$t> {
                let table = Kernel::<$t>::table(self.active_force_length());
                OneElementKernel { muscle: self.clone(), table }
            }

            fn force_batch_with(
                &self,
                table: Option<TableView<'_, $t, $c>>,
                batch: &OneElementBatch<'_, $t>,
                out: &mut [$t],
            ) -> Result<()> {
                validate_shapes(
                    [batch.fascicle_length, batch.fascicle_velocity, batch.pennation],
                    &[("activation", batch.activation)],
                    out.len(),
                )?;
                let p = self.parameters();
                let (inv_l0, f_max) = (1.0 / p.normalizing_length(), p.max_isometric_force());
                let k = Kernel::<$t>::new(
                    self.active_force_length(),
                    self.passive_force_length(),
                    p.normalizing_length(),
                );
                let fv = FvKernel::<$t>::new(self.force_velocity());
                let n = out.len();
                let inputs = [
                    &batch.fascicle_length[..n],
                    &batch.fascicle_velocity[..n],
                    &batch.pennation[..n],
                    &batch.activation[..n],
                ];
                // Each block's ranges are checked right after its force pass (from L1: one
                // pass over memory), and the kernel stops at the first bad block; the named
                // checks then find the offender. They accept exactly what the block checks
                // accept, so the unchecked rerun below is only a guard against the two ever
                // drifting apart: it can finish `out` but never skip an error.
                let checked = dispatch!(
                    $one::<true>(&k, table, &fv, inv_l0, f_max, inputs, out),
                    <$t as Loops>::one::<false, true>(&k, table, &fv, inv_l0, f_max, inputs, out)
                );
                if !checked {
                    <$t as Validate>::kinematics(inputs[0], k.max_length, inputs[1], inputs[2])?;
                    <$t as Validate>::activation("activation", inputs[3])?;
                    dispatch!(
                        $one::<false>(&k, table, &fv, inv_l0, f_max, inputs, out),
                        <$t as Loops>::one::<false, false>(&k, table, &fv, inv_l0, f_max, inputs, out)
                    );
                }
                Ok(())
            }
        }

        impl OneElementKernel<$t> {
            /// Force along the line of action (Eq. 3-1), N, for every state of
            /// `batch`, written into `out`; as
            /// [`ThesisOneElementMuscle::force_batch_into`], with Otten's curve
            /// read from the kernel's table.
            ///
            /// # Errors
            /// As [`ThesisOneElementMuscle::force_batch_into`].
            pub fn force_into(&self, batch: &OneElementBatch<'_, $t>, out: &mut [$t]) -> Result<()> {
                self.muscle.force_batch_with(self.table.as_ref().and_then(|t| t.view::<$c>()), batch, out)
            }

            /// The muscle the kernel evaluates.
            pub fn muscle(&self) -> &ThesisOneElementMuscle<$t> {
                &self.muscle
            }

            /// The normalised lengths (l̂_lo, l̂_hi) within which the table
            /// replaces Otten's formula; `None` if the curve could not be
            /// tabulated to the tolerance.
            pub fn table_domain(&self) -> Option<($t, $t)> {
                self.table.as_ref().map(|t| t.domain())
            }
        }

        impl Loops for $t {
            type View<'a> = TableView<'a, $t, $c>;

            #[inline(always)]
            fn activation<const FMA: bool, const SERIES: bool>(
                (beta, inv_tau, dt): ($t, $t, $t),
                initial: $t,
                excitation: &[$t],
                out: &mut [$t],
            ) -> bool {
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
                let k = inv_tau * dt;
                let mut bad = 0u64;
                let mut step = |e: &[$t], d: &mut [$t; GROUP], c: &mut [$t; GROUP]| {
                    for ((d, c), &e) in d.iter_mut().zip(c.iter_mut()).zip(e) {
                        bad |= u64::from(!activation_ok(e));
                        let rate = beta + (1.0 - beta) * e;
                        if SERIES {
                            let z = rate * k;
                            let phi = $phi::<FMA>(z);
                            *d = 1.0 - z * phi;
                            *c = e * k * phi;
                        } else {
                            *d = $exp::<FMA>(-rate * inv_tau * dt);
                            *c = e / rate * (1.0 - *d);
                        }
                    }
                };
                let mut a = initial;
                let mut groups = out.chunks_mut(GROUP).zip(excitation.chunks(GROUP)).peekable();
                let (mut d, mut c) = ([0.0 as $t; GROUP], [0.0 as $t; GROUP]);
                if let Some((_, e)) = groups.peek() {
                    step(e, &mut d, &mut c);
                }
                while let Some((o, _)) = groups.next() {
                    let (mut d_next, mut c_next) = ([0.0 as $t; GROUP], [0.0 as $t; GROUP]);
                    if let Some((_, e)) = groups.peek() {
                        step(e, &mut d_next, &mut c_next);
                    }
                    for ((o, &d), &c) in o.iter_mut().zip(d.iter()).zip(c.iter()) {
                        *o = a;
                        a = if FMA { a.mul_add(d, c) } else { a * d + c };
                    }
                    (d, c) = (d_next, c_next);
                }
                bad == 0
            }

            #[inline(always)]
            fn one<const FMA: bool, const CHECK: bool>(
                k: &Kernel<$t>,
                table: Option<TableView<'_, $t, $c>>,
                fv: &FvKernel<$t>,
                inv_l0: $t,
                f_max: $t,
                [l, v, b, a]: [&[$t]; 4],
                out: &mut [$t],
            ) -> bool {
                // Blocks of BLOCK samples, one transcendental per pass: each pass is a short,
                // independent per-sample chain that pipelines, where one fused loop is
                // latency-bound (its exp/ln chain is longer than the CPU's reorder window).
                let mut fa = [0.0 as $t; BLOCK];
                for (((o, l), (v, b)), a) in out
                    .chunks_mut(BLOCK)
                    .zip(l.chunks(BLOCK))
                    .zip(v.chunks(BLOCK).zip(b.chunks(BLOCK)))
                    .zip(a.chunks(BLOCK))
                {
                    prefetch_next([l, v, b, a]);
                    let fa = &mut fa[..o.len()];
                    match &table {
                        Some(table) => k.active_table::<FMA>(table, l, inv_l0, fa),
                        None => k.active::<FMA>(l, inv_l0, fa),
                    }
                    for (((o, &fa), (&l, &v)), (&b, &a)) in
                        o.iter_mut().zip(fa.iter()).zip(l.iter().zip(v)).zip(b.iter().zip(a))
                    {
                        let l_hat = l * inv_l0;
                        *o = f_max * (a * fa * fv.eval(v * inv_l0) + k.passive(l_hat)) * $cos::<FMA>(b);
                    }
                    // The block's ranges, checked right after the pass that loaded it (from
                    // L1, not memory): an OR of 64-bit flags, which vectorises. In the force
                    // loop itself the checks kept the two-element loop from vectorising.
                    let mut bad = 0u64;
                    if CHECK {
                        for (((&l, &v), &b), &a) in l.iter().zip(v).zip(b).zip(a) {
                            let ok = <$t as Validate>::kinematic_state_ok(l, k.max_length, v, b)
                                & activation_ok(a);
                            bad |= u64::from(!ok);
                        }
                    }
                    if bad != 0 {
                        return false;
                    }
                }
                true
            }

            #[inline(always)]
            fn two<const FMA: bool, const CHECK: bool>(
                k: &Kernel<$t>,
                table: Option<TableView<'_, $t, $c>>,
                fv: [&FvKernel<$t>; 2],
                c1: $t,
                inv_l0: $t,
                f_max: $t,
                [l, v, b, a_s, a_f]: [&[$t]; 5],
                out: &mut [$t],
            ) -> bool {
                // The curves' constants by value: read through the references, the
                // compiler cannot rule out that the stores to `out` change them, reloads
                // them at every sample and does not vectorise the loop.
                let [slow, fast] = [*fv[0], *fv[1]];
                let mut fa = [0.0 as $t; BLOCK];
                for ((((o, l), (v, b)), a_s), a_f) in out
                    .chunks_mut(BLOCK)
                    .zip(l.chunks(BLOCK))
                    .zip(v.chunks(BLOCK).zip(b.chunks(BLOCK)))
                    .zip(a_s.chunks(BLOCK))
                    .zip(a_f.chunks(BLOCK))
                {
                    prefetch_next([l, v, b, a_s, a_f]);
                    let fa = &mut fa[..o.len()];
                    match &table {
                        Some(table) => k.active_table::<FMA>(table, l, inv_l0, fa),
                        None => k.active::<FMA>(l, inv_l0, fa),
                    }
                    let mut bad = 0u64;
                    // Indexed over slices cut to one length (the bounds checks fold away).
                    let n = o.len();
                    let (fa, l, v, b, a_s, a_f) = (&fa[..n], &l[..n], &v[..n], &b[..n], &a_s[..n], &a_f[..n]);
                    for i in 0..n {
                        let (o, fa, l, v, b, a_s, a_f) = (&mut o[i], fa[i], l[i], v[i], b[i], a_s[i], a_f[i]);
                        let (l_hat, v_hat) = (l * inv_l0, v * inv_l0);
                        // a_s n_s/d_s + c1 a_f n_f/d_f over one division.
                        let ((n_s, d_s), (n_f, d_f)) = (slow.parts(v_hat), fast.parts(v_hat));
                        let active = fa * (a_s * n_s * d_f + c1 * a_f * n_f * d_s) / (d_s * d_f);
                        *o = f_max * (active + k.passive(l_hat)) * $cos::<FMA>(b);
                    }
                    // Checked after the force, from L1, as in `one`.
                    if CHECK {
                        for i in 0..n {
                            let ok = <$t as Validate>::kinematic_state_ok(l[i], k.max_length, v[i], b[i])
                                & activation_ok(a_s[i])
                                & activation_ok(a_f[i]);
                            bad |= u64::from(!ok);
                        }
                    }
                    if bad != 0 {
                        return false;
                    }
                }
                true
            }
        }

        /// The activation loops compiled with AVX2 and FMA enabled (elsewhere than
        /// x86_64, the portable loops); returns whether every excitation was in [0, 1].
        ///
        /// # Safety
        /// On x86_64 the CPU must support AVX2 and FMA.
        #[cfg_attr(target_arch = "x86_64", target_feature(enable = "avx2,fma"))]
        unsafe fn $act(constants: ($t, $t, $t), initial: $t, excitation: &[$t], out: &mut [$t]) -> bool {
            if series_applies(constants) {
                <$t as Loops>::activation::<true, true>(constants, initial, excitation, out)
            } else {
                <$t as Loops>::activation::<true, false>(constants, initial, excitation, out)
            }
        }

        /// The one-element loop compiled with AVX2 and FMA enabled (elsewhere than
        /// x86_64, the portable loop); `CHECK` as in `Loops::one`.
        ///
        /// # Safety
        /// On x86_64 the CPU must support AVX2 and FMA.
        #[cfg_attr(target_arch = "x86_64", target_feature(enable = "avx2,fma"))]
        unsafe fn $one<const CHECK: bool>(
            k: &Kernel<$t>,
            table: Option<TableView<'_, $t, $c>>,
            fv: &FvKernel<$t>,
            inv_l0: $t,
            f_max: $t,
            inputs: [&[$t]; 4],
            out: &mut [$t],
        ) -> bool {
            <$t as Loops>::one::<true, CHECK>(k, table, fv, inv_l0, f_max, inputs, out)
        }

        /// The two-element loop, compiled as the one-element loop is.
        ///
        /// # Safety
        /// On x86_64 the CPU must support AVX2 and FMA.
        #[allow(clippy::too_many_arguments)]
        #[cfg_attr(target_arch = "x86_64", target_feature(enable = "avx2,fma"))]
        unsafe fn $two<const CHECK: bool>(
            k: &Kernel<$t>,
            table: Option<TableView<'_, $t, $c>>,
            fv: [&FvKernel<$t>; 2],
            c1: $t,
            inv_l0: $t,
            f_max: $t,
            inputs: [&[$t]; 5],
            out: &mut [$t],
        ) -> bool {
            <$t as Loops>::two::<true, CHECK>(k, table, fv, c1, inv_l0, f_max, inputs, out)
        }

        impl ThesisTwoElementMuscle<$t> {
            /// Force along the line of action (Eq. 3-2), N, for every state of `batch`,
            /// written into `out`: the vectorised kernel for the thesis's two-element model.
            ///
            /// # Errors
            /// As [`ThesisOneElementMuscle::force_batch_into`], for both activations.
            pub fn force_batch_into(&self, batch: &TwoElementBatch<'_, $t>, out: &mut [$t]) -> Result<()> {
                self.force_batch_with(None, batch, out)
            }

            /// This muscle prepared for repeated batches: [`TwoElementKernel`].
            pub fn batch_kernel(&self) -> TwoElementKernel<$t> {
                let table = Kernel::<$t>::table(self.active_force_length());
                TwoElementKernel { muscle: self.clone(), table }
            }

            fn force_batch_with(
                &self,
                table: Option<TableView<'_, $t, $c>>,
                batch: &TwoElementBatch<'_, $t>,
                out: &mut [$t],
            ) -> Result<()> {
                validate_shapes(
                    [batch.fascicle_length, batch.fascicle_velocity, batch.pennation],
                    &[("slow_activation", batch.slow_activation), ("fast_activation", batch.fast_activation)],
                    out.len(),
                )?;
                let p = self.parameters();
                let (inv_l0, f_max, c1) =
                    (1.0 / p.normalizing_length(), p.max_isometric_force(), self.fast_scale());
                let k = Kernel::<$t>::new(
                    self.active_force_length(),
                    self.passive_force_length(),
                    p.normalizing_length(),
                );
                let (slow, fast) = (
                    FvKernel::<$t>::new(self.slow_force_velocity()),
                    FvKernel::<$t>::new(self.fast_force_velocity()),
                );
                let n = out.len();
                let inputs = [
                    &batch.fascicle_length[..n],
                    &batch.fascicle_velocity[..n],
                    &batch.pennation[..n],
                    &batch.slow_activation[..n],
                    &batch.fast_activation[..n],
                ];
                let fv = [&slow, &fast];
                // As in the one-element kernel.
                let checked = dispatch!(
                    $two::<true>(&k, table, fv, c1, inv_l0, f_max, inputs, out),
                    <$t as Loops>::two::<false, true>(&k, table, fv, c1, inv_l0, f_max, inputs, out)
                );
                if !checked {
                    <$t as Validate>::kinematics(inputs[0], k.max_length, inputs[1], inputs[2])?;
                    <$t as Validate>::activation("slow_activation", inputs[3])?;
                    <$t as Validate>::activation("fast_activation", inputs[4])?;
                    dispatch!(
                        $two::<false>(&k, table, fv, c1, inv_l0, f_max, inputs, out),
                        <$t as Loops>::two::<false, false>(&k, table, fv, c1, inv_l0, f_max, inputs, out)
                    );
                }
                Ok(())
            }
        }

        impl TwoElementKernel<$t> {
            /// Force along the line of action (Eq. 3-2), N, for every state of
            /// `batch`, written into `out`; as
            /// [`ThesisTwoElementMuscle::force_batch_into`], with Otten's curve
            /// read from the kernel's table.
            ///
            /// # Errors
            /// As [`ThesisTwoElementMuscle::force_batch_into`].
            pub fn force_into(&self, batch: &TwoElementBatch<'_, $t>, out: &mut [$t]) -> Result<()> {
                self.muscle.force_batch_with(self.table.as_ref().and_then(|t| t.view::<$c>()), batch, out)
            }

            /// The muscle the kernel evaluates.
            pub fn muscle(&self) -> &ThesisTwoElementMuscle<$t> {
                &self.muscle
            }

            /// As [`OneElementKernel::table_domain`].
            pub fn table_domain(&self) -> Option<($t, $t)> {
                self.table.as_ref().map(|t| t.domain())
            }
        }

        impl ZajacActivation<$t> {
            /// The portable activation loops, as `$act`.
            fn portable_activation(
                constants: ($t, $t, $t),
                initial: $t,
                excitation: &[$t],
                out: &mut [$t],
            ) -> bool {
                if series_applies(constants) {
                    <$t as Loops>::activation::<false, true>(constants, initial, excitation, out)
                } else {
                    <$t as Loops>::activation::<false, false>(constants, initial, excitation, out)
                }
            }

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
                excitation: &[$t],
                sample_interval: $t,
                initial_activation: $t,
                out: &mut [$t],
            ) -> Result<()> {
                check_sample_interval(sample_interval)?;
                crate::series::check_nonempty("excitation", excitation)?;
                check_buffer("out", out, excitation.len())?;
                check_input("initial_activation", initial_activation, "in [0, 1]", |a| {
                    (0.0..=1.0).contains(&a)
                })?;
                let constants = (self.deactivation_ratio(), 1.0 / self.time_constant(), sample_interval);
                // The excitations' range is checked in the pass that computes the steps;
                // where it fails, the named check finds the offender.
                let checked = dispatch!(
                    $act(constants, initial_activation, excitation, out),
                    Self::portable_activation(constants, initial_activation, excitation, out)
                );
                if !checked {
                    check_each("excitation", excitation, "[0, 1]", |v| (0.0..=1.0).contains(&v))?;
                }
                Ok(())
            }
        }

        impl Kernel<$t> {
            fn new(
                fl: &crate::force_length::OttenForceLength<$t>,
                fp: &crate::force_length::QuadraticPassiveForceLength<$t>,
                l0: $t,
            ) -> Self {
                let (c2, c1, c0) = fp.coefficients();
                Self {
                    skewness: fl.skewness(),
                    inv_width: 1.0 / fl.width(),
                    roundness: fl.roundness(),
                    c2,
                    c1,
                    c0,
                    max_length: l0 * crate::muscle::MAX_NORMALIZED_LENGTH as $t,
                }
            }

            /// Otten's F̂_a at the normalised lengths `length · inv_l0`, into `out`,
            /// in one pass per transcendental (see `Loops::one`).
            #[inline(always)]
            fn active<const FMA: bool>(&self, length: &[$t], inv_l0: $t, out: &mut [$t]) {
                for (o, &l) in out.iter_mut().zip(length) {
                    *o = self.skewness * $ln::<FMA>(l * inv_l0);
                }
                for o in out.iter_mut() {
                    // |u|, u = (l̂^b − 1)/s.
                    *o = (($exp::<FMA>(*o) - 1.0) * self.inv_width).abs();
                }
                for o in out.iter_mut() {
                    // ln 0 is a large negative number, so u = 0 gives F̂_a = 1 below.
                    *o = self.roundness * $ln::<FMA>(*o);
                }
                for o in out.iter_mut() {
                    *o = $exp::<FMA>(*o);
                }
                for o in out.iter_mut() {
                    *o = $exp::<FMA>(-*o);
                }
            }

            /// The prepared kernels' table of Otten's curve, to the float's tolerance.
            fn table(fl: &crate::force_length::OttenForceLength<$t>) -> Option<OttenTable<$t>> {
                OttenTable::for_curve(fl.skewness(), fl.width(), fl.roundness())
            }

            /// Otten's F̂_a as [`active`](Self::active), read from `table` (see
            /// `table`): one vectorised pass, then the formula for any sample
            /// outside the table's domain.
            #[inline(always)]
            fn active_table<const FMA: bool>(
                &self,
                table: &TableView<'_, $t, $c>,
                length: &[$t],
                inv_l0: $t,
                out: &mut [$t],
            ) {
                let inside = |l_hat: $t| (l_hat > table.lower) & (l_hat < table.upper);
                let mut all_inside = true;
                for (o, &l) in out.iter_mut().zip(length) {
                    let l_hat = l * inv_l0;
                    all_inside &= inside(l_hat);
                    let t = (l_hat - 1.0).abs().max(table.t_min);
                    let (slot, x) = <$t as TableFloat>::piece(t, table.offset);
                    let slot = (slot + if l_hat < 1.0 { SIDE } else { 0 }) & (2 * SIDE - 1);
                    *o = $poly::<FMA, $c>(x, table.coefficients[slot]);
                }
                if !all_inside {
                    // The formula (the staged passes of `active`) for each sample outside.
                    for (o, l) in out.chunks_mut(1).zip(length.chunks(1)) {
                        if !inside(l[0] * inv_l0) {
                            self.active::<FMA>(l, inv_l0, o);
                        }
                    }
                }
            }

            /// The passive curve at normalised length `x`, branch-free.
            #[inline(always)]
            fn passive(&self, x: $t) -> $t {
                let q = (self.c2 * x + self.c1) * x + self.c0;
                if x > 1.0 { q.max(0.0) } else { 0.0 }
            }
        }

        impl FvKernel<$t> {
            /// r = −v̂/v0 clamped to ±10¹⁵: beyond, the curve equals its limit (0
            /// shortening, the plateau lengthening) to 10⁻¹⁵, and with α ≥ 0.001
            /// the denominators stay below 10¹⁹, so the product of two (the
            /// two-element kernel's shared division) is finite even in f32.
            #[inline(always)]
            fn clamp_r(r: $t) -> $t {
                r.max(-1e15).min(1e15)
            }

            fn new(fv: &crate::force_velocity::HillForceVelocity<$t>) -> Self {
                Self { inv_v0: 1.0 / fv.max_velocity(), inv_alpha: 1.0 / fv.curvature() }
            }

            /// Eq. 3-7/3-8 at normalised velocity, branch-free: one division, whose
            /// denominator and final form are selected by the sign of v̂.
            #[inline(always)]
            fn eval(&self, v_hat: $t) -> $t {
                let r = Self::clamp_r(-v_hat * self.inv_v0);
                let shortening = v_hat <= 0.0;
                let slope = if shortening { self.inv_alpha } else { -7.56 * self.inv_alpha };
                let ratio = (1.0 - r) / (1.0 + r * slope);
                if shortening { ratio.max(0.0) } else { 1.5 - 0.5 * ratio }
            }

            /// The curve as numerator / denominator (the denominator > 0), so that two
            /// curves share one division. Shortening: max(1 − r, 0)/(1 + r/α) (the
            /// denominator is positive, so clamping the numerator clamps the ratio);
            /// lengthening: 1.5 − ½ (1 − r)/d = (1.5 d − ½ (1 − r))/d.
            #[inline(always)]
            fn parts(&self, v_hat: $t) -> ($t, $t) {
                let r = Self::clamp_r(-v_hat * self.inv_v0);
                let shortening = v_hat <= 0.0;
                let slope = if shortening { self.inv_alpha } else { -7.56 * self.inv_alpha };
                let d = 1.0 + r * slope;
                let n = if shortening { (1.0 - r).max(0.0) } else { 1.5 * d - 0.5 * (1.0 - r) };
                (n, d)
            }
        }

        impl Validate for $t {
            #[inline(always)]
            fn kinematic_state_ok(length: $t, max_length: $t, velocity: $t, pennation: $t) -> bool {
                // Exactly what the named checks accept: NaN fails every comparison, and the
                // smallest subnormal is the least positive length.
                let half_pi = core::f64::consts::FRAC_PI_2 as $t;
                (length >= <$t>::from_bits(1))
                    & (length <= max_length)
                    & (velocity.abs() <= <$t>::MAX)
                    & (pennation >= 0.0)
                    & (pennation < half_pi)
            }

            fn kinematics(length: &[$t], max_length: $t, velocity: &[$t], pennation: &[$t]) -> Result<()> {
                let half_pi = core::f64::consts::FRAC_PI_2 as $t;
                check_each("fascicle_length", length, crate::muscle::FASCICLE_LENGTH_DOMAIN, |v| {
                    v > 0.0 && v <= max_length
                })?;
                crate::series::check_finite("fascicle_velocity", velocity)?;
                check_each("pennation", pennation, "[0, π/2) rad", |v| v >= 0.0 && v < half_pi)
            }

            fn activation(name: &'static str, activation: &[$t]) -> Result<()> {
                check_each(name, activation, "[0, 1]", |v| (0.0..=1.0).contains(&v))
            }
        }
    };
}

/// The kernel loops, generic over fused multiply-add.
trait Loops: Sized {
    /// `SERIES`: Δt/τ ≤ [`ONE_MINUS_EXP_OVER_MAX`], so the step may use the series.
    /// Returns whether every excitation was in [0, 1] (else `out` is unfinished).
    fn activation<const FMA: bool, const SERIES: bool>(
        constants: (Self, Self, Self),
        initial: Self,
        excitation: &[Self],
        out: &mut [Self],
    ) -> bool;
    /// The table view of this float type.
    type View<'a>: Copy;
    /// With `CHECK`, each block's ranges are checked first, and `false` is
    /// returned (the output unfinished) at the first block with a bad sample.
    fn one<const FMA: bool, const CHECK: bool>(
        k: &Kernel<Self>,
        table: Option<Self::View<'_>>,
        fv: &FvKernel<Self>,
        inv_l0: Self,
        f_max: Self,
        inputs: [&[Self]; 4],
        out: &mut [Self],
    ) -> bool;
    #[allow(clippy::too_many_arguments)]
    fn two<const FMA: bool, const CHECK: bool>(
        k: &Kernel<Self>,
        table: Option<Self::View<'_>>,
        fv: [&FvKernel<Self>; 2],
        c1: Self,
        inv_l0: Self,
        f_max: Self,
        inputs: [&[Self]; 5],
        out: &mut [Self],
    ) -> bool;
}

/// Runs the AVX2+FMA build of a loop where the CPU has both, the portable build otherwise.
macro_rules! dispatch {
    ($avx:expr, $portable:expr) => {{
        if has_avx2_fma() {
            // SAFETY: on x86_64 the function only requires AVX2 and FMA, which the CPU was
            // just checked to have; elsewhere it has no target features.
            unsafe { $avx }
        } else {
            $portable
        }
    }};
}

/// A loop written once and compiled twice: portable (`FUSED` false: plain
/// multiplies and adds) and, where the CPU has AVX2 and FMA, with those
/// features (`FUSED` true: the loop may use `mul_add`, then one instruction).
/// Its `run` must be `#[inline(always)]`, so that it is compiled inside the
/// feature-enabled wrapper. Used by [`signal`](crate::signal)'s filter cascade.
pub(crate) trait FeatureKernel {
    /// What the loop returns.
    type Output;
    /// The loop.
    fn run<const FUSED: bool>(self) -> Self::Output;
}

/// Runs `kernel`'s AVX2+FMA build where the CPU has both, its portable build otherwise.
pub(crate) fn run_kernel<K: FeatureKernel>(kernel: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn fused<K: FeatureKernel>(kernel: K) -> K::Output {
        kernel.run::<true>()
    }
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2,fma")]
    unsafe fn fused_512<K: FeatureKernel>(kernel: K) -> K::Output {
        kernel.run::<true>()
    }
    #[cfg(target_arch = "x86_64")]
    if has_avx2_fma() {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: `fused_512` only requires AVX-512F, AVX2 and FMA, which the CPU was just checked to have.
            return unsafe { fused_512(kernel) };
        }
        // SAFETY: `fused` only requires AVX2 and FMA, which the CPU was just checked to have.
        return unsafe { fused(kernel) };
    }
    kernel.run::<false>()
}

/// Whether the CPU runs the kernels' AVX2+FMA builds.
fn has_avx2_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Whether Δt/τ (the largest z of the exact step, as β ≤ 1) is small enough for
/// the series form of the activation step.
fn series_applies<T: Into<f64>>((_, inv_tau, dt): (T, T, T)) -> bool {
    inv_tau.into() * dt.into() <= ONE_MINUS_EXP_OVER_MAX
}

/// Asks the CPU to load the blocks that follow `blocks` (as long, in their
/// series) into L1 while this one is computed: the hardware prefetcher alone
/// does not keep four or five input streams ahead of the kernels.
#[inline(always)]
fn prefetch_next<T, const N: usize>(blocks: [&[T]; N]) {
    #[cfg(target_arch = "x86_64")]
    for block in blocks {
        let next = block.as_ptr().wrapping_add(block.len()).cast::<i8>();
        for line in (0..core::mem::size_of_val(block)).step_by(64) {
            // SAFETY: a prefetch is a hint without architectural effect; it never faults,
            // whatever the address (past the end of the series too), and reads nothing into Rust.
            unsafe {
                core::arch::x86_64::_mm_prefetch::<{ core::arch::x86_64::_MM_HINT_T0 }>(
                    next.wrapping_add(line),
                )
            };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = blocks;
}

/// Samples per block of the staged kernels (a few KiB of stack, in L1).
const BLOCK: usize = 256;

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
/// in f64, 256 KiB in f32, of which a trial touches a few KiB); it saves about
/// 14 ns per sample, so it pays from a few 10⁵ samples evaluated with one set
/// of curve parameters. For a sweep over the curve's parameters, call
/// `force_batch_into`.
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
#[derive(Debug, Clone)]
pub struct OneElementKernel<T> {
    muscle: ThesisOneElementMuscle<T>,
    table: Option<OttenTable<T>>,
}

/// A thesis two-element muscle prepared for repeated batches (Eq. 3-2): as
/// [`OneElementKernel`], built by [`ThesisTwoElementMuscle::batch_kernel`].
#[derive(Debug, Clone)]
pub struct TwoElementKernel<T> {
    muscle: ThesisTwoElementMuscle<T>,
    table: Option<OttenTable<T>>,
}

/// Hoisted constants of the thesis's force-length curves.
struct Kernel<T> {
    skewness: T,
    inv_width: T,
    roundness: T,
    c2: T,
    c1: T,
    c0: T,
    /// The longest fascicle length the muscle accepts, MAX_NORMALIZED_LENGTH · l_0, in m.
    max_length: T,
}

/// Hoisted constants of a Hill force-velocity curve.
#[derive(Clone, Copy)]
struct FvKernel<T> {
    inv_v0: T,
    inv_alpha: T,
}

trait Validate: Sized {
    /// One state's kinematics in range (exactly what the named checks accept)?
    fn kinematic_state_ok(length: Self, max_length: Self, velocity: Self, pennation: Self) -> bool;
    /// The named checks: the first non-finite or out-of-range sample, as an error.
    fn kinematics(length: &[Self], max_length: Self, velocity: &[Self], pennation: &[Self]) -> Result<()>;
    fn activation(name: &'static str, activation: &[Self]) -> Result<()>;
}

/// An activation in [0, 1] (NaN is not).
#[inline(always)]
fn activation_ok<T: PartialOrd + From<u8>>(a: T) -> bool {
    (a >= T::from(0)) & (a <= T::from(1))
}

/// The series' lengths: non-empty, equal, and `out` as long. Their values are
/// checked by the kernels block by block (`Validate`).
fn validate_shapes<T>(
    [length, velocity, pennation]: [&[T]; 3],
    activations: &[(&'static str, &[T])],
    n: usize,
) -> Result<()> {
    crate::series::check_nonempty("fascicle_length", length)?;
    if length.len() != n {
        return Err(Error::BufferLength { buffer: "out", expected: length.len(), found: n });
    }
    check_same_len("fascicle_velocity", velocity, "fascicle_length", length)?;
    check_same_len("pennation", pennation, "fascicle_length", length)?;
    for &(name, activation) in activations {
        check_same_len(name, activation, "fascicle_length", length)?;
    }
    Ok(())
}

batch_impl!(
    f64,
    exp64,
    ln64,
    cos64,
    one_minus_exp_over64,
    poly64,
    6,
    one_element_avx2_f64,
    two_element_avx2_f64,
    activation_avx2_f64
);
batch_impl!(
    f32,
    exp32,
    ln32,
    cos32,
    one_minus_exp_over32,
    poly32,
    4,
    one_element_avx2_f32,
    two_element_avx2_f32,
    activation_avx2_f32
);
