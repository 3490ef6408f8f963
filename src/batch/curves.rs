//! The thesis's curves as the kernels evaluate them: constants hoisted out of
//! the loop, branch-free bodies, and the range checks the loops run on every
//! block.

use super::float::KernelFloat;
use super::table::{SIDE, TableFloat, TableView};
use crate::error::Result;
use crate::force_length::{OttenForceLength, QuadraticPassiveForceLength};
use crate::force_velocity::HillForceVelocity;
use crate::series::check_each;

/// Hoisted constants of the thesis's force-length curves: Otten's active
/// curve (Eq. 3-4) and the quadratic passive curve (Eq. 3-6).
#[derive(Clone, Copy)]
pub(super) struct ForceLengthKernel<T> {
    skewness: T,
    inv_width: T,
    roundness: T,
    c2: T,
    c1: T,
    c0: T,
    /// The longest fascicle length the muscle accepts, MAX_NORMALIZED_LENGTH · l_0, in m.
    pub(super) max_length: T,
}

impl<T: TableFloat> ForceLengthKernel<T> {
    pub(super) fn new(fl: &OttenForceLength<T>, fp: &QuadraticPassiveForceLength<T>, l0: T) -> Self {
        let (c2, c1, c0) = fp.coefficients();
        Self {
            skewness: fl.skewness(),
            inv_width: T::one() / fl.width(),
            roundness: fl.roundness(),
            c2,
            c1,
            c0,
            max_length: l0 * T::lit(crate::muscle::MAX_NORMALIZED_LENGTH),
        }
    }

    /// Otten's F̂_a at the normalised lengths `length · inv_l0`, into `out`,
    /// one pass per transcendental: each pass is a short, independent
    /// per-sample chain that pipelines, where one fused loop is latency-bound
    /// (its exp/ln chain is longer than the CPU's reorder window).
    #[inline(always)]
    pub(super) fn active<const FMA: bool>(&self, length: &[T], inv_l0: T, out: &mut [T]) {
        for (o, &l) in out.iter_mut().zip(length) {
            *o = self.skewness * T::vln::<FMA>(l * inv_l0);
        }
        for o in out.iter_mut() {
            // |u|, u = (l̂^b − 1)/s.
            *o = ((T::vexp::<FMA>(*o) - T::one()) * self.inv_width).abs();
        }
        for o in out.iter_mut() {
            // ln 0 is a large negative number, so u = 0 gives F̂_a = 1 below.
            *o = self.roundness * T::vln::<FMA>(*o);
        }
        for o in out.iter_mut() {
            *o = T::vexp::<FMA>(*o);
        }
        for o in out.iter_mut() {
            *o = T::vexp::<FMA>(-*o);
        }
    }

    /// Otten's F̂_a as [`active`](Self::active), read from `table`: one
    /// vectorised pass, then the formula for any sample outside the table's
    /// domain.
    #[inline(always)]
    pub(super) fn active_table<const FMA: bool>(
        &self,
        table: &TableView<'_, T>,
        length: &[T],
        inv_l0: T,
        out: &mut [T],
    ) {
        let inside = |l_hat: T| (l_hat > table.lower) & (l_hat < table.upper);
        let mut all_inside = true;
        for (o, &l) in out.iter_mut().zip(length) {
            let l_hat = l * inv_l0;
            all_inside &= inside(l_hat);
            let t = (l_hat - T::one()).abs().max(table.t_min);
            let (slot, x) = T::slot(t, table.offset);
            let slot = (slot + if l_hat < T::one() { SIDE } else { 0 }) & (2 * SIDE - 1);
            *o = T::piece_value::<FMA>(x, &table.pieces[slot]);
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

    /// Otten's F̂_a into `out`, from the table where there is one.
    #[inline(always)]
    pub(super) fn active_from<const FMA: bool>(
        &self,
        table: Option<&TableView<'_, T>>,
        length: &[T],
        inv_l0: T,
        out: &mut [T],
    ) {
        match table {
            Some(table) => self.active_table::<FMA>(table, length, inv_l0, out),
            None => self.active::<FMA>(length, inv_l0, out),
        }
    }

    /// The passive curve at normalised length `x`, branch-free.
    #[inline(always)]
    pub(super) fn passive(&self, x: T) -> T {
        let q = (self.c2 * x + self.c1) * x + self.c0;
        if x > T::one() { q.max(T::zero()) } else { T::zero() }
    }

    /// One state's kinematics in range: exactly what [`check_kinematics`](Self::check_kinematics)
    /// accepts (NaN fails every comparison; the least positive float is the
    /// shortest length).
    #[inline(always)]
    pub(super) fn state_ok(&self, length: T, velocity: T, pennation: T) -> bool {
        (length >= T::least_positive())
            & (length <= self.max_length)
            & (velocity.abs() <= T::max_value())
            & (pennation >= T::zero())
            & (pennation < T::lit(core::f64::consts::FRAC_PI_2))
    }

    /// The named checks of the kinematic series: the first non-finite or
    /// out-of-range sample, as an error.
    pub(super) fn check_kinematics(&self, length: &[T], velocity: &[T], pennation: &[T]) -> Result<()> {
        let half_pi = T::lit(core::f64::consts::FRAC_PI_2);
        check_each("fascicle_length", length, crate::muscle::FASCICLE_LENGTH_DOMAIN, |v| {
            v > T::zero() && v <= self.max_length
        })?;
        crate::series::check_finite("fascicle_velocity", velocity)?;
        check_each("pennation", pennation, "[0, π/2) rad", |v| v >= T::zero() && v < half_pi)
    }
}

/// Hoisted constants of a Hill force-velocity curve (Eq. 3-7, 3-8).
#[derive(Clone, Copy)]
pub(super) struct ForceVelocityKernel<T> {
    inv_v0: T,
    inv_alpha: T,
}

impl<T: TableFloat> ForceVelocityKernel<T> {
    pub(super) fn new(fv: &HillForceVelocity<T>) -> Self {
        Self { inv_v0: T::one() / fv.max_velocity(), inv_alpha: T::one() / fv.curvature() }
    }

    /// r = −v̂/v0 clamped to ±10¹⁵: beyond, the curve equals its limit (0
    /// shortening, the plateau lengthening) to 10⁻¹⁵, and with α ≥ 0.001
    /// the denominators stay below 10¹⁹, so the product of two (the
    /// two-element kernel's shared division) is finite even in f32.
    #[inline(always)]
    fn ratio(&self, v_hat: T) -> T {
        let limit = T::lit(1e15);
        (-v_hat * self.inv_v0).max(-limit).min(limit)
    }

    /// Eq. 3-7/3-8 at normalised velocity, branch-free: one division, whose
    /// denominator and final form are selected by the sign of v̂.
    #[inline(always)]
    pub(super) fn eval(&self, v_hat: T) -> T {
        let r = self.ratio(v_hat);
        let shortening = v_hat <= T::zero();
        let slope = if shortening { self.inv_alpha } else { T::lit(-7.56) * self.inv_alpha };
        let ratio = (T::one() - r) / (T::one() + r * slope);
        if shortening { ratio.max(T::zero()) } else { T::lit(1.5) - T::lit(0.5) * ratio }
    }

    /// The curve as numerator / denominator (the denominator > 0), so that two
    /// curves share one division. Shortening: max(1 − r, 0)/(1 + r/α) (the
    /// denominator is positive, so clamping the numerator clamps the ratio);
    /// lengthening: 1.5 − ½ (1 − r)/d = (1.5 d − ½ (1 − r))/d.
    #[inline(always)]
    pub(super) fn parts(&self, v_hat: T) -> (T, T) {
        let r = self.ratio(v_hat);
        let shortening = v_hat <= T::zero();
        let slope = if shortening { self.inv_alpha } else { T::lit(-7.56) * self.inv_alpha };
        let d = T::one() + r * slope;
        let n = if shortening {
            (T::one() - r).max(T::zero())
        } else {
            T::lit(1.5) * d - T::lit(0.5) * (T::one() - r)
        };
        (n, d)
    }
}

/// An activation in [0, 1] (NaN is not).
#[inline(always)]
pub(super) fn activation_ok<T: KernelFloat>(a: T) -> bool {
    (a >= T::zero()) & (a <= T::one())
}
