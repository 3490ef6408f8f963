//! A piecewise-polynomial table of Otten's active force-length curve (Eq. 3-4)
//! for the prepared batch kernels and [`TabulatedOtten`](crate::force_length::TabulatedOtten).
//!
//! The curve F̂_a(l̂) = exp(−|(l̂^b − 1)/s|^a) has a power singularity at l̂ = 1
//! (|l̂ − 1|^a, not smooth for non-integer a) and is smooth elsewhere. The table
//! is therefore laid out in t = |l̂ − 1| on a geometric mesh: every binary
//! octave [2^e, 2^(e+1)) of t, from the first e at which F̂_a(1 ± 2^e) is 1 to
//! the tolerance, is cut into 64 equal pieces, on each side of l̂ = 1 (below
//! that octave t is raised to its start, which changes F̂_a by less than the
//! tolerance). On such a piece the singularity lies at least 64 piece widths
//! away whatever the octave, so one polynomial degree suffices everywhere: a
//! Chebyshev interpolant of degree 5 (f64) or 3 (f32) in the piece's local
//! coordinate. A sample's piece is read off the bits of t (its exponent and
//! the top six bits of its mantissa) and the local coordinate off the
//! remaining mantissa bits, so a lookup is a few integer operations, six
//! coefficients (48 bytes) and a Horner chain.
//!
//! Every piece is checked against the curve when the table is built, to half
//! the tolerance at 17 points other than the interpolation nodes (room for the
//! error between them); each side's table ends where the first
//! piece misses the tolerance (in practice near l̂ = 0, where l̂^b is singular,
//! and at large l̂, where F̂_a falls towards underflow). Samples outside the
//! checked domain, and every sample of a curve that needs more than 64 octaves
//! before F̂_a(1 ± t) is 1 (roundness below about 0.85), take the formula.

/// The lowest octave exponent a table may start at.
const MIN_EXPONENT: i32 = -63;
/// log2 of the pieces per octave (the top six mantissa bits of t).
pub(crate) const PIECE_BITS: u32 = 6;
const PIECES_PER_OCTAVE: usize = 1 << PIECE_BITS;
/// Slots per side of l̂ = 1 (64 octaves; a power of two, so an index is masked, not checked).
pub(crate) const SIDE: usize = 4096;

use super::float::KernelFloat;
use crate::fastmath::{poly32, poly64};

/// What the table needs of its float type beyond [`KernelFloat`]: the piece
/// width, the bit layout a piece is found by, and the tolerance it is built to.
/// `pub` in the crate-private module: the sealed `BatchFloat` names it.
pub trait TableFloat: KernelFloat {
    /// One piece of Otten's table: the coefficients of its polynomial,
    /// ascending (degree 5 in f64, 3 in f32).
    type Piece: Copy + core::fmt::Debug + Send + Sync;
    /// A piece's polynomial at its local coordinate `x`, by Horner's rule.
    fn piece_value<const FMA: bool>(x: Self, piece: &Self::Piece) -> Self;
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

impl TableFloat for f64 {
    type Piece = [f64; 6];
    #[inline(always)]
    fn piece_value<const FMA: bool>(x: f64, piece: &[f64; 6]) -> f64 {
        poly64::<FMA, 6>(x, *piece)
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

impl TableFloat for f32 {
    type Piece = [f32; 4];
    #[inline(always)]
    fn piece_value<const FMA: bool>(x: f32, piece: &[f32; 4]) -> f32 {
        poly32::<FMA, 4>(x, *piece)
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

/// The curve's exact value in f64, from its three parameters.
fn otten(l_hat: f64, skewness: f64, width: f64, roundness: f64) -> f64 {
    let x = ((l_hat.powf(skewness) - 1.0) / width).abs();
    (-x.powf(roundness)).exp()
}

/// Monomial coefficients (ascending, in the local coordinate x ∈ [−½, ½]) of
/// the Chebyshev interpolant of `f` of degree `C − 1` on that interval.
fn interpolate<const C: usize>(f: impl Fn(f64) -> f64) -> [f64; C] {
    let n = C as f64;
    let values: [f64; C] =
        core::array::from_fn(|i| f(0.5 * (core::f64::consts::PI * (i as f64 + 0.5) / n).cos()));
    // Chebyshev coefficients c_k of Σ c_k T_k(2x).
    let cheb: [f64; C] = core::array::from_fn(|k| {
        let s: f64 = values
            .iter()
            .enumerate()
            .map(|(i, v)| v * (core::f64::consts::PI * k as f64 * (i as f64 + 0.5) / n).cos())
            .sum();
        s * if k == 0 { 1.0 / n } else { 2.0 / n }
    });
    // T_k(y) in monomials of y by T_{k+1} = 2y T_k − T_{k−1}, then y = 2x.
    let mut chebyshev = [[0.0; C]; C];
    for k in 0..C {
        chebyshev[k] = match k {
            0 => core::array::from_fn(|j| if j == 0 { 1.0 } else { 0.0 }),
            1 => core::array::from_fn(|j| if j == 1 { 1.0 } else { 0.0 }),
            _ => core::array::from_fn(|j| {
                (if j > 0 { 2.0 * chebyshev[k - 1][j - 1] } else { 0.0 }) - chebyshev[k - 2][j]
            }),
        };
    }
    let mut mono = [0.0; C];
    for (c, t_k) in cheb.iter().zip(&chebyshev) {
        for (m, t) in mono.iter_mut().zip(t_k) {
            *m += c * t;
        }
    }
    let mut scale = 1.0;
    for m in &mut mono {
        *m *= scale;
        scale *= 2.0;
    }
    mono
}

/// The table for one curve, in the kernel's float type `T`: `C` coefficients
/// per piece, C = 6 for f64 and 4 for f32.
#[derive(Debug, Clone)]
// `pub` in a crate-private module: the sealed `TableFloat` names it, and nothing outside the crate can.
pub struct OttenTable<T> {
    /// Pieces' coefficients, `C` per slot; the long side in slots [0, SIDE),
    /// the short side in [SIDE, 2 SIDE).
    coefficients: Box<[T]>,
    /// Coefficients per piece.
    stride: usize,
    /// The checked domain: the table applies for `lower < l̂ < upper`.
    pub(crate) lower: T,
    pub(crate) upper: T,
    /// The start of the first octave, 2^e: smaller t are raised to it.
    pub(crate) t_min: T,
    /// The bits of t shifted right by the float's mantissa width less
    /// PIECE_BITS, less this offset, are the piece's slot on its side.
    pub(crate) offset: usize,
}

/// A table as the kernels read it: statically sized, so a masked slot needs no bounds check.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TableView<'a, T: TableFloat> {
    pub(crate) pieces: &'a [T::Piece; 2 * SIDE],
    pub(crate) lower: T,
    pub(crate) upper: T,
    pub(crate) t_min: T,
    pub(crate) offset: usize,
}

impl<T: Copy> OttenTable<T> {
    /// The normalised lengths (lower, upper) between which the table applies.
    pub(crate) fn domain(&self) -> (T, T) {
        (self.lower, self.upper)
    }
}

impl<T: TableFloat> OttenTable<T> {
    /// The curve's table to its float's tolerance: degree 5 in f64, 3 in f32
    /// (as the batch kernels use them).
    pub(crate) fn for_curve(skewness: T, width: T, roundness: T) -> Option<Self> {
        T::tabulate(skewness, width, roundness)
    }

    /// The piece holding `l_hat` (inside the domain): its coefficients and the
    /// local coordinate.
    #[inline]
    fn locate(&self, l_hat: T) -> Option<(&[T], T)> {
        if !(l_hat > self.lower && l_hat < self.upper) {
            return None;
        }
        let d = l_hat - T::one();
        let t = d.abs().max(self.t_min);
        let (slot, x) = T::slot(t, self.offset);
        let short = d < T::zero();
        let slot = slot + if short { SIDE } else { 0 };
        let c = self.coefficients.get(slot * self.stride..(slot + 1) * self.stride)?;
        Some((c, x))
    }

    /// F̂_a(l̂) from the table, or `None` outside its domain.
    #[inline]
    pub(crate) fn value(&self, l_hat: T) -> Option<T> {
        let (c, x) = self.locate(l_hat)?;
        if let Ok(&[c0, c1, c2, c3, c4, c5]) = <&[T; 6]>::try_from(c) {
            // Degree 5 by Estrin's scheme: a scalar caller (a geometry solver) waits
            // on this value, and the scheme's dependency chain is half Horner's.
            let x2 = x * x;
            return Some((c0 + c1 * x) + x2 * ((c2 + c3 * x) + x2 * (c4 + c5 * x)));
        }
        Some(c.iter().rev().fold(T::zero(), |p, &c| p * x + c))
    }

    /// The kernels' view of the table.
    pub(crate) fn view(&self) -> Option<TableView<'_, T>> {
        Some(TableView {
            pieces: T::pieces(&self.coefficients)?,
            lower: self.lower,
            upper: self.upper,
            t_min: self.t_min,
            offset: self.offset,
        })
    }

    /// Fits and checks the table of the curve (b, s, a), `C` coefficients per
    /// piece; `None` where even the first piece on a side misses `tolerance`
    /// (relative to F̂_a), so the kernel always takes its transcendental path.
    pub(crate) fn new<const C: usize>(
        skewness: f64,
        width: f64,
        roundness: f64,
        tolerance: f64,
    ) -> Option<Self> {
        let exact = |l: f64| otten(l, skewness, width, roundness);
        // The first octave: where F̂_a(1 ± t) is 1 to a quarter of the tolerance
        // (F̂_a is monotone in t on each side, so smaller t are closer still).
        let flat = |e: i32| {
            let t = 2f64.powi(e);
            (1.0 - exact(1.0 + t)).abs() <= 0.25 * tolerance
                && (1.0 - exact(1.0 - t)).abs() <= 0.25 * tolerance
        };
        let first = (MIN_EXPONENT..=-2).rev().find(|&e| flat(e))?;
        let octaves = |last: i32| (first..last).map(|e| 2f64.powi(e));
        let mut coefficients = vec![T::default(); C * 2 * SIDE].into_boxed_slice();
        let mut limits = [0.0f64; 2];
        // Long side t < 2 (l̂ < 3), short side t < 1 (l̂ > 0).
        for (side, (last, sign)) in [(1, 1.0), (0, -1.0)].into_iter().enumerate() {
            let mut reach = 0.0;
            'pieces: for (octave, base) in octaves(last).enumerate() {
                for j in 0..PIECES_PER_OCTAVE {
                    let width = base / PIECES_PER_OCTAVE as f64;
                    let t_of = |x: f64| base + width * (j as f64 + 0.5 + x);
                    let f = |x: f64| exact(1.0 + sign * t_of(x));
                    let c = interpolate::<C>(f);
                    let stored: [T; C] = core::array::from_fn(|i| T::lit(c[i]));
                    // Checked between and beyond the nodes, with the stored coefficients.
                    let fits = (0..=16).all(|i| {
                        let x = -0.5 + i as f64 / 16.0;
                        let p = stored.iter().rev().fold(0.0, |p, &c| p * x + c.widen());
                        let v = f(x);
                        // Half the tolerance at the check points leaves room for the error between them.
                        v > 0.0 && ((p - v) / v).abs() <= 0.5 * tolerance
                    });
                    if !fits {
                        break 'pieces;
                    }
                    let slot = side * SIDE + octave * PIECES_PER_OCTAVE + j;
                    coefficients[C * slot..C * (slot + 1)].copy_from_slice(&stored);
                    reach = t_of(0.5);
                }
            }
            if reach == 0.0 {
                return None;
            }
            limits[side] = reach;
        }
        Some(Self {
            coefficients,
            stride: C,
            lower: T::lit(1.0 - limits[1]),
            upper: T::lit(1.0 + limits[0]),
            t_min: T::lit(2f64.powi(first)),
            offset: ((T::BIAS + first) as usize) << PIECE_BITS,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_reproduces_polynomials() {
        // A cubic is reproduced by a degree-7 interpolant, to rounding.
        let f = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x * x;
        let c = interpolate::<8>(f);
        for i in 0..=100 {
            let x = -0.5 + i as f64 / 100.0;
            let p = c.iter().rev().fold(0.0, |p, c| p * x + c);
            assert!((p - f(x)).abs() < 4e-15, "{x}: {p} {}", f(x));
        }
        let c = interpolate::<4>(f);
        assert!((c[0] - 1.0).abs() < 4e-15 && (c[1] + 2.0).abs() < 4e-15 && c[2].abs() < 4e-15, "{c:?}");
        assert!((c[3] - 0.5).abs() < 3e-14, "{c:?}");
    }

    #[test]
    fn lookup_finds_the_piece_and_coordinate() {
        let t = OttenTable::<f64>::new::<6>(0.6, 0.3, 2.3, 2e-13).expect("the thesis curve tabulates");
        // t = 2^first (1 + (j + ½ + x)/P): slot P (e − first) + j, coordinate x.
        let first = (t.t_min.log2()) as i32;
        let per = PIECES_PER_OCTAVE;
        for (e, j, x) in [(first, 0, -0.5), (first + 3, 17, 0.25), (-1, per - 1, 0.49), (0, 5, 0.0)] {
            let v = 2f64.powi(e) * (1.0 + (j as f64 + 0.5 + x) / per as f64);
            let (slot, local) = f64::slot(v, t.offset);
            assert_eq!(slot, per * (e - first) as usize + j, "{e} {j}");
            assert!((local - x).abs() < 1e-12, "{local} {x}");
            let (slot32, local32) = f32::slot(v as f32, ((127 + first) as usize) << PIECE_BITS);
            assert_eq!(slot32, slot);
            assert!((local32 as f64 - x).abs() < 1e-5);
        }
    }

    #[test]
    fn thesis_table_spans_the_physiological_range() {
        let t = OttenTable::<f64>::new::<6>(0.6, 0.3, 2.3, 2e-13).expect("the thesis curve tabulates");
        assert!(t.lower < 0.3 && t.upper >= 2.0, "{} {}", t.lower, t.upper);
        // (2^e · b/s)^a ≤ 2.5e-14 first at e = −21.
        assert_eq!(t.t_min.log2(), -21.0);
        let t32 = OttenTable::<f32>::new::<4>(0.6, 0.3, 2.3, 1e-6).expect("the thesis curve tabulates");
        assert!(t32.lower < 0.3 && t32.upper > 2.2, "{} {}", t32.lower, t32.upper);
    }
}
