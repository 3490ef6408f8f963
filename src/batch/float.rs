//! The float types the batch kernels are compiled for, and what differs
//! between them: the transcendental functions and the format's layout (the
//! table's piece width, tolerance and indexing are the table's, in `table.rs`).
//!
//! The kernels' loops are written once, generic over [`KernelFloat`]; each
//! float type's facts live in its impl below. A new float type (a SIMD lane
//! type, `f16`) needs an impl of `KernelFloat`, of `TableFloat` and of
//! `BatchFloat`, and nothing in the loops.

use crate::fastmath::{cos32, cos64, exp32, exp64, ln32, ln64, one_minus_exp_over32, one_minus_exp_over64};

pub(crate) use private::KernelFloat;

mod private {
    /// What the batch loops need of their float type beyond
    /// [`num_traits::Float`]. Every method is `#[inline(always)]`, so that it
    /// is compiled inside the loop that calls it, and with that loop's target
    /// features (see [`run_kernel`](crate::batch::run_kernel)).
    pub trait KernelFloat: num_traits::Float + Default + core::fmt::Debug + Send + Sync + 'static {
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

        /// The exponent bias of the format.
        const BIAS: i32;
        /// `self` as an `f64`, exactly.
        fn widen(self) -> f64;
    }
}

impl KernelFloat for f64 {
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
    fn widen(self) -> f64 {
        self
    }
}

impl KernelFloat for f32 {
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
    fn widen(self) -> f64 {
        self as f64
    }
}
