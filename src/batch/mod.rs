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

//!
//! # Layout
//! Each kernel's loop is written once, generic over the float type
//! ([`BatchFloat`]: what differs between f64 and f32, from the transcendental
//! functions to the table's piece width, lives in its impl in `float.rs`), in
//! a file of its own (`one_element.rs`, `two_element.rs`, `activation.rs`),
//! over the curves' hoisted constants (`curves.rs`). A loop is a
//! `FeatureKernel`, compiled portable and with AVX2+FMA (or AVX-512) and
//! chosen at run time by `run_kernel`.

mod activation;
mod curves;
mod float;
mod one_element;
pub(crate) mod table;
mod two_element;

/// A float type the batch kernels are compiled for: `f64` and `f32`.
///
/// The batch API (`force_batch_into`, `batch_kernel`, `activation_batch_into`)
/// is implemented for every `BatchFloat`. The trait is sealed: its methods are
/// the kernels' own (the float's transcendental functions and layout,
/// `float.rs`; its table's pieces, `table.rs`) and not part of the crate's API.
pub trait BatchFloat: float::KernelFloat + table::TableFloat {}

impl BatchFloat for f64 {}
impl BatchFloat for f32 {}
pub use one_element::OneElementKernel;
pub use two_element::TwoElementKernel;

use crate::error::{Error, Result};
use crate::series::check_same_len;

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

/// A thesis muscle prepared for repeated batches: the muscle and its table of
/// Otten's curve (Eq. 3-4). Named [`OneElementKernel`] and [`TwoElementKernel`]
/// for the two muscles, which add `force_into`.
#[derive(Debug, Clone)]
pub struct PreparedKernel<M, T> {
    muscle: M,
    table: Option<table::OttenTable<T>>,
}

impl<M, T: BatchFloat> PreparedKernel<M, T> {
    /// `muscle` with the table of its active curve `fl`.
    fn new(muscle: M, fl: &crate::force_length::OttenForceLength<T>) -> Self {
        let table = table::OttenTable::for_curve(fl.skewness(), fl.width(), fl.roundness());
        Self { muscle, table }
    }

    /// The muscle the kernel evaluates.
    pub fn muscle(&self) -> &M {
        &self.muscle
    }

    /// The normalised lengths (l̂_lo, l̂_hi) within which the table replaces
    /// Otten's formula; `None` if the curve could not be tabulated to the
    /// tolerance.
    pub fn table_domain(&self) -> Option<(T, T)> {
        self.table.as_ref().map(table::OttenTable::domain)
    }

    /// The kernels' view of the table.
    fn table_view(&self) -> Option<table::TableView<'_, T>> {
        self.table.as_ref().and_then(table::OttenTable::view)
    }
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
