//! The float types the batch kernels are compiled for, and what differs
//! between them: the transcendental functions, the table's piece width and
//! tolerance, the bit layout the table is indexed by.
//!
//! The kernels' loops are written once, generic over [`KernelFloat`]; each
//! float type's facts live in its impl below. A new float type (a SIMD lane
//! type, `f16`) needs an impl of `KernelFloat` and of [`BatchFloat`], and
//! nothing in the loops.

use super::table::{OttenTable, PIECE_BITS, SIDE};
use crate::fastmath::{
    cos32, cos64, exp32, exp64, ln32, ln64, one_minus_exp_over32, one_minus_exp_over64, poly32, poly64,
};

/// A float type the batch kernels are compiled for: `f64` and `f32`.
///
/// The batch API (`force_batch_into`, `batch_kernel`, `activation_batch_into`)
/// is implemented for every `BatchFloat`. The trait is sealed: its methods are
/// the kernels' own and not part of the crate's API.
pub trait BatchFloat: private::KernelFloat {}

impl BatchFloat for f64 {}
impl BatchFloat for f32 {}

pub(crate) use private::KernelFloat;

mod private {
    use super::*;

    /// What the batch loops need of their float type beyond
    /// [`num_traits::Float`]. Every method is `#[inline(always)]`, so that it
    /// is compiled inside the loop that calls it, and with that loop's target
    /// features (see [`run_kernel`](crate::batch::run_kernel)).
    pub trait KernelFloat: num_traits::Float + Default + core::fmt::Debug + Send + Sync + 'static {
        /// One piece of Otten's table: the coefficients of its polynomial,
        /// ascending (degree 5 in f64, 3 in f32).
        type Piece: Copy + core::fmt::Debug + Send + Sync;

        /// `x`, rounded to this type: for the loops' constants (folded at compile time).
        fn lit(x: f64) -> Self;
        /// The least positive value (the smallest subnormal): the shortest
        /// fascicle length the muscles accept.
        fn least_positive() -> Self;
        /// `a b + c`: fused where `FMA` (one instruction on FMA hardware), plain otherwise.
        #[inline(always)]
        fn madd<const FMA: bool>(a: Self, b: Self, c: Self) -> Self {
            if FMA { a.mul_add(b, c) } else { a * b + c }
        }
        /// e^x, branch-free ([`fastmath`](crate::fastmath)).
        fn vexp<const FMA: bool>(x: Self) -> Self;
        /// ln x for x > 0, branch-free.
        fn vln<const FMA: bool>(x: Self) -> Self;
        /// cos x for x in [0, π/2], branch-free.
        fn vcos<const FMA: bool>(x: Self) -> Self;
        /// (1 − e^(−z))/z for z in [0, 1/4], from its Taylor series.
        fn one_minus_exp_over<const FMA: bool>(z: Self) -> Self;
        /// A table piece's polynomial at its local coordinate `x`, by Horner's rule.
        fn piece_value<const FMA: bool>(x: Self, piece: &Self::Piece) -> Self;

        /// The exponent bias of the format.
        const BIAS: i32;
        /// `self` as an `f64`, exactly.
        fn widen(self) -> f64;
        /// Slot (before the side offset) and local coordinate x ∈ [−½, ½) of
        /// t ≥ t_min, from the bits of t: its exponent and the top
        /// `PIECE_BITS` bits of its mantissa.
        fn slot(t: Self, offset: usize) -> (usize, Self);
        /// Otten's curve (b, s, a) tabulated to this type's tolerance, or
        /// `None` where it does not tabulate.
        fn tabulate(skewness: Self, width: Self, roundness: Self) -> Option<OttenTable<Self>>;
        /// A table's coefficients as pieces, `None` if they are not
        /// 2 · [`SIDE`] pieces of this type's width.
        fn pieces(coefficients: &[Self]) -> Option<&[Self::Piece; 2 * SIDE]>;
    }
}

impl KernelFloat for f64 {
    type Piece = [f64; 6];
    const BIAS: i32 = 1023;

    #[inline(always)]
    fn lit(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn least_positive() -> f64 {
        f64::from_bits(1)
    }
    #[inline(always)]
    fn vexp<const FMA: bool>(x: f64) -> f64 {
        exp64::<FMA>(x)
    }
    #[inline(always)]
    fn vln<const FMA: bool>(x: f64) -> f64 {
        ln64::<FMA>(x)
    }
    #[inline(always)]
    fn vcos<const FMA: bool>(x: f64) -> f64 {
        cos64::<FMA>(x)
    }
    #[inline(always)]
    fn one_minus_exp_over<const FMA: bool>(z: f64) -> f64 {
        one_minus_exp_over64::<FMA>(z)
    }
    #[inline(always)]
    fn piece_value<const FMA: bool>(x: f64, piece: &[f64; 6]) -> f64 {
        poly64::<FMA, 6>(x, *piece)
    }
    #[inline(always)]
    fn widen(self) -> f64 {
        self
    }
    #[inline(always)]
    fn slot(t: f64, offset: usize) -> (usize, f64) {
        const SHIFT: u32 = 52 - PIECE_BITS;
        let bits = t.to_bits();
        let slot = ((bits >> SHIFT) as usize).wrapping_sub(offset) & (SIDE - 1);
        // The mantissa bits below the piece's, as the fraction of 1.0 + f ∈ [1, 2).
        let within = f64::from_bits(0x3FF0_0000_0000_0000 | ((bits & ((1 << SHIFT) - 1)) << PIECE_BITS));
        (slot, within - 1.5)
    }
    fn tabulate(skewness: f64, width: f64, roundness: f64) -> Option<OttenTable<f64>> {
        // Degree 5, checked to 2e-13 relative: the kernels' results then agree
        // with the formula's to 1e-12.
        OttenTable::new::<6>(skewness, width, roundness, 2e-13)
    }
    fn pieces(coefficients: &[f64]) -> Option<&[[f64; 6]; 2 * SIDE]> {
        let (pieces, rest) = coefficients.as_chunks::<6>();
        if rest.is_empty() { pieces.try_into().ok() } else { None }
    }
}

impl KernelFloat for f32 {
    type Piece = [f32; 4];
    const BIAS: i32 = 127;

    #[inline(always)]
    fn lit(x: f64) -> f32 {
        x as f32
    }
    #[inline(always)]
    fn least_positive() -> f32 {
        f32::from_bits(1)
    }
    #[inline(always)]
    fn vexp<const FMA: bool>(x: f32) -> f32 {
        exp32::<FMA>(x)
    }
    #[inline(always)]
    fn vln<const FMA: bool>(x: f32) -> f32 {
        ln32::<FMA>(x)
    }
    #[inline(always)]
    fn vcos<const FMA: bool>(x: f32) -> f32 {
        cos32::<FMA>(x)
    }
    #[inline(always)]
    fn one_minus_exp_over<const FMA: bool>(z: f32) -> f32 {
        one_minus_exp_over32::<FMA>(z)
    }
    #[inline(always)]
    fn piece_value<const FMA: bool>(x: f32, piece: &[f32; 4]) -> f32 {
        poly32::<FMA, 4>(x, *piece)
    }
    #[inline(always)]
    fn widen(self) -> f64 {
        self as f64
    }
    #[inline(always)]
    fn slot(t: f32, offset: usize) -> (usize, f32) {
        const SHIFT: u32 = 23 - PIECE_BITS;
        let bits = t.to_bits();
        let slot = ((bits >> SHIFT) as usize).wrapping_sub(offset) & (SIDE - 1);
        let within = f32::from_bits(0x3F80_0000 | ((bits & ((1 << SHIFT) - 1)) << PIECE_BITS));
        (slot, within - 1.5)
    }
    fn tabulate(skewness: f32, width: f32, roundness: f32) -> Option<OttenTable<f32>> {
        // Degree 3, checked to 1e-6 relative (f32 rounding is 6e-8).
        OttenTable::new::<4>(skewness.into(), width.into(), roundness.into(), 1e-6)
    }
    fn pieces(coefficients: &[f32]) -> Option<&[[f32; 4]; 2 * SIDE]> {
        let (pieces, rest) = coefficients.as_chunks::<4>();
        if rest.is_empty() { pieces.try_into().ok() } else { None }
    }
}
