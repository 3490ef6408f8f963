//! The crate's one singular value decomposition (crate-private): nalgebra's,
//! screened, scaled and bounded.
//!
//! nalgebra's `svd` iterates without a cap: a matrix holding a NaN, or
//! entries spanning 10⁻³²⁴ to 10³⁰⁸, never converges and the call never
//! returns. Here every entry is checked finite first, the matrix is scaled
//! by a power of two to a largest entry in [½, 1) (exact, and no sum of
//! squares inside the decomposition can overflow or underflow to zero), and
//! the QR sweeps are capped; a decomposition that does not converge within
//! the cap is an [`Error::NoConvergence`] naming the procedure.

use crate::error::{Error, Result};
use crate::num::power_of_two_scale;
use nalgebra::{DMatrix, DVector, SVD};

/// Sweeps allowed per singular value. Golub–Kahan–Reinsch converges in about
/// two per value on well-scaled matrices; thirty is far beyond what a finite,
/// scaled matrix needs, and bounds the time of one that never converges.
const SWEEPS_PER_VALUE: usize = 30;

/// An SVD of a scaled matrix: `svd` decomposes `scale · matrix`.
pub(crate) struct ScaledSvd {
    pub svd: SVD<f64, nalgebra::Dyn, nalgebra::Dyn>,
    /// The power of two the matrix was multiplied by.
    pub scale: f64,
}

impl ScaledSvd {
    /// The largest and smallest singular values of the scaled matrix.
    pub fn extremes(&self) -> (f64, f64) {
        (self.svd.singular_values.max(), self.svd.singular_values.min())
    }
}

/// The SVD of `matrix` (every entry finite: checked), scaled and bounded (the module doc).
///
/// # Errors
/// [`Error::InvalidInput`] naming `procedure` for a non-finite entry;
/// [`Error::NoConvergence`] where the decomposition does not converge.
pub(crate) fn svd(
    matrix: DMatrix<f64>,
    compute_u: bool,
    compute_v: bool,
    procedure: &'static str,
) -> Result<ScaledSvd> {
    let mut largest = 0.0f64;
    for &x in matrix.iter() {
        if !x.is_finite() {
            return Err(Error::InvalidInput { name: procedure, value: x, expected: "finite matrix entries" });
        }
        largest = largest.max(x.abs());
    }
    let scale = power_of_two_scale(largest);
    let values = matrix.nrows().min(matrix.ncols()).max(1);
    let cap = SWEEPS_PER_VALUE.saturating_mul(values);
    let scaled = matrix * scale;
    // Unordered first: nalgebra's ordering panics on a NaN singular value
    // (which an extremely ill-scaled matrix can leave), so check, then order.
    match SVD::try_new_unordered(scaled, compute_u, compute_v, f64::EPSILON, cap) {
        Some(mut svd) if svd.singular_values.iter().all(|s| s.is_finite()) => {
            svd.sort_by_singular_values();
            Ok(ScaledSvd { svd, scale })
        }
        _ => Err(Error::NoConvergence { procedure, iterations: cap, residual: f64::NAN }),
    }
}

/// The least-squares solution of `matrix · x = rhs` by [`svd`], singular
/// values below `relative_cutoff` × the largest treated as zero. The right
/// side is scaled by a power of two of its own, so neither it nor the
/// solution's intermediate products overflow where the solution itself is
/// finite.
///
/// # Errors
/// As [`svd`]; [`Error::InvalidInput`] naming `procedure` for a non-finite
/// right side, or a solution that overflows.
pub(crate) fn least_squares(
    decomposition: &ScaledSvd,
    rhs: &DVector<f64>,
    relative_cutoff: f64,
    procedure: &'static str,
) -> Result<DVector<f64>> {
    let mut largest = 0.0f64;
    for &x in rhs.iter() {
        if !x.is_finite() {
            return Err(Error::InvalidInput {
                name: procedure,
                value: x,
                expected: "a finite right-hand side",
            });
        }
        largest = largest.max(x.abs());
    }
    let rhs_scale = power_of_two_scale(largest);
    let cutoff = relative_cutoff * decomposition.extremes().0;
    let x = decomposition.svd.solve(&(rhs * rhs_scale), cutoff).map_err(|_| Error::NoConvergence {
        procedure,
        iterations: 0,
        residual: f64::NAN,
    })?;
    // (s A) x' = t b  ⇒  x = x' s / t, the two factors applied apart so that
    // neither overflows where x does not.
    let x = x * decomposition.scale / rhs_scale;
    match x.iter().find(|v| !v.is_finite()) {
        None => Ok(x),
        Some(&v) => Err(Error::InvalidInput {
            name: procedure,
            value: v,
            expected: "data whose least-squares solution is finite (smaller values, or a better-conditioned design)",
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// A line fit at 1e-150 and 1e150 gives the coefficients of the unscaled one, scaled.
    #[test]
    fn least_squares_is_scale_free() {
        let x = [0.0, 1.0, 2.0, 3.0];
        let y = [1.0, 3.1, 4.9, 7.0];
        let solve = |s: f64| {
            let a = DMatrix::from_fn(4, 2, |i, j| if j == 0 { x[i] * s } else { s });
            let b = DVector::from_iterator(4, y.iter().map(|v| v * s));
            least_squares(&svd(a, true, true, "test").unwrap(), &b, 1e-14, "test").unwrap()
        };
        let one = solve(1.0);
        for s in [1e-150, 1e150, 1e300] {
            let scaled = solve(s);
            assert_relative_eq!(scaled[0], one[0], max_relative = 1e-13);
            assert_relative_eq!(scaled[1], one[1], max_relative = 1e-13);
        }
    }

    /// Entries spanning the whole range of f64 (the case that made nalgebra's SVD spin) return.
    #[test]
    fn a_matrix_spanning_every_magnitude_decomposes() {
        let a = DMatrix::from_row_slice(3, 3, &[5e-324, 1e308, 1.0, 1e-300, 2.0, 1e200, 3.0, 1e-100, 1e308]);
        assert!(svd(a, true, true, "test").is_ok());
        let nan = DMatrix::from_row_slice(2, 2, &[1.0, f64::NAN, 0.0, 1.0]);
        assert!(matches!(svd(nan, true, true, "test"), Err(Error::InvalidInput { .. })));
    }
}
