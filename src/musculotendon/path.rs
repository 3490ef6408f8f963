//! Musculotendon paths as polynomials of the joint coordinates: the MTU length
//! l(q) and the moment arms r_i(q) = −∂l/∂q_i, from one polynomial, so the two
//! are consistent by construction (virtual work: a moment arm is the change of
//! path length with the coordinate).
//!
//! This is how OpenSim's `PolynomialPathFitter` and `FunctionBasedPath`, CEINMS
//! and the muscle-redundancy solvers replace a wrapping path by a fast
//! surrogate: sample the model's path over the coordinates' range, fit, and
//! evaluate the polynomial in the hot loop. The thesis's chapter 2 scales a
//! musculoskeletal model (Arnold et al. 2010) to each subject to get the
//! triceps surae's moment arms and MTU lengths during cycling (2.2.2, Figure
//! 2-4, Table 2-3); [`crate::synthetic`] carries such polynomials fitted to
//! OpenSim's Rajagopal et al. (2016) model, which is built on it.
//!
//! Moment arms follow OpenSim's sign: r_i = −∂l/∂q_i, so a muscle that
//! lengthens as q_i grows has a negative moment arm about it (the
//! plantarflexors about OpenSim's `ankle_angle_r`, dorsiflexion positive).

use crate::error::{Error, Result};
use crate::num::lit;
use crate::series::{check_input, check_nonempty, check_same_len, finite_result};
use num_traits::Float;

/// The highest total degree a [`PolynomialPath`] may have.
pub const MAX_PATH_DEGREE: usize = 8;
/// The most work [`PolynomialPath::fit`] takes on, as samples × terms² (2³³,
/// about 8.6 × 10⁹; the design's decomposition costs a small multiple of it
/// in floating-point operations, seconds on one core): 924 terms (6
/// coordinates, degree 6) fit from up to 10 000 samples; the largest shape,
/// 3003 terms, is refused at any sample count that determines it.
pub const MAX_PATH_FIT_WORK: f64 = 8_589_934_592.0;

/// The most coordinates a [`PolynomialPath`] may depend on.
pub const MAX_PATH_COORDINATES: usize = 6;

/// A musculotendon length as a polynomial in `N` coordinates (rad, or m for a
/// translational coordinate), of total degree at most
/// [`MAX_PATH_DEGREE`], with the coordinates' range it holds for:
///
/// l(q) = Σ_k c_k Π_i q_i^{e_k,i},  r_i(q) = −∂l/∂q_i,
///
/// monomials in graded lexicographic order: by total degree, then by the
/// exponent of the first coordinate descending, then the second, … For two
/// coordinates and degree 2: 1, q₀, q₁, q₀², q₀q₁, q₁².
///
/// Evaluation ([`length`](Self::length), [`moment_arms`](Self::moment_arms))
/// neither checks nor allocates; [`evaluate_trial`](Self::evaluate_trial)
/// validates a whole trial of coordinates against the range.
///
/// # Example
/// ```
/// use musculotendon::musculotendon::PolynomialPath;
/// // A path that shortens by 4 cm per radian of q₀ (a 4 cm moment arm) and is 0.4 m at q = 0.
/// let q: Vec<[f64; 1]> = (0..=20).map(|i| [-0.5 + 0.05 * i as f64]).collect();
/// let lengths: Vec<f64> = q.iter().map(|q| 0.4 - 0.04 * q[0]).collect();
/// let path = PolynomialPath::fit(2, &q, &lengths)?;
/// assert!((path.length(&[0.1]) - 0.396).abs() < 1e-12);
/// assert!((path.moment_arms(&[0.1])[0] - 0.04).abs() < 1e-12);
/// # Ok::<(), musculotendon::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(
        try_from = "PathData<T>",
        into = "PathData<T>",
        bound(serialize = "T: Float + serde::Serialize", deserialize = "T: Float + serde::Deserialize<'de>")
    )
)]
pub struct PolynomialPath<T, const N: usize> {
    degree: usize,
    exponents: Vec<[u8; N]>,
    coefficients: Vec<T>,
    bounds: Vec<[T; 2]>,
}

/// What a [`PolynomialPath`] serialises as; deserialising goes through
/// [`PolynomialPath::new`], so a file cannot make an invalid path.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
struct PathData<T> {
    degree: usize,
    coefficients: Vec<T>,
    bounds: Vec<[T; 2]>,
}

#[cfg(feature = "serde")]
impl<T: Float, const N: usize> From<PolynomialPath<T, N>> for PathData<T> {
    fn from(p: PolynomialPath<T, N>) -> Self {
        Self { degree: p.degree, coefficients: p.coefficients, bounds: p.bounds }
    }
}

#[cfg(feature = "serde")]
impl<T: Float, const N: usize> TryFrom<PathData<T>> for PolynomialPath<T, N> {
    type Error = Error;
    fn try_from(d: PathData<T>) -> Result<Self> {
        let bounds = <[[T; 2]; N]>::try_from(d.bounds.as_slice()).map_err(|_| Error::BufferLength {
            buffer: "bounds",
            expected: N,
            found: d.bounds.len(),
        })?;
        Self::new(d.degree, d.coefficients, bounds)
    }
}

/// Exponents of the monomials of total degree ≤ `degree` in `N` coordinates,
/// in graded lexicographic order.
fn monomials<const N: usize>(degree: usize) -> Vec<[u8; N]> {
    let mut out = Vec::new();
    for total in 0..=degree {
        // Lexicographically descending tuples summing to `total`.
        let mut tuple = [0u8; N];
        fill(&mut tuple, 0, total, &mut out);
    }
    out
}

fn fill<const N: usize>(tuple: &mut [u8; N], at: usize, left: usize, out: &mut Vec<[u8; N]>) {
    if at + 1 == N {
        tuple[at] = left as u8;
        out.push(*tuple);
        return;
    }
    for e in (0..=left).rev() {
        tuple[at] = e as u8;
        fill(tuple, at + 1, left - e, out);
    }
}

/// The number of coefficients of a polynomial of total degree `degree` in `n`
/// coordinates: C(n + degree, degree).
pub fn path_terms(coordinates: usize, degree: usize) -> usize {
    (1..=coordinates).fold(1usize, |acc, i| acc * (degree + i) / i)
}

impl<T: Float, const N: usize> PolynomialPath<T, N> {
    fn check_shape(degree: usize) -> Result<()> {
        check_input("N (coordinates)", N as f64, "1 to MAX_PATH_COORDINATES (6)", |n| {
            (1.0..=MAX_PATH_COORDINATES as f64).contains(&n)
        })?;
        check_input("degree", degree as f64, "0 to MAX_PATH_DEGREE (8)", |d| d <= MAX_PATH_DEGREE as f64)
    }

    fn check_bounds(bounds: &[[T; 2]; N]) -> Result<()> {
        for b in bounds {
            check_input("bounds (lower)", b[0], "finite", |_| true)?;
            check_input("bounds (upper)", b[1], "finite and above the lower bound", |u| u > b[0])?;
        }
        Ok(())
    }

    /// The path of total degree `degree` with `coefficients` (m per unit of
    /// each monomial, in the order of [`exponents`](Self::exponents)), valid
    /// for coordinates within `bounds` (`[lower, upper]` per coordinate).
    ///
    /// # Errors
    /// `N` outside 1..=[`MAX_PATH_COORDINATES`], `degree` above
    /// [`MAX_PATH_DEGREE`]; a coefficient count other than
    /// [`path_terms`]`(N, degree)`; a non-finite coefficient; a bound not
    /// finite or an upper bound not above its lower.
    pub fn new(degree: usize, coefficients: Vec<T>, bounds: [[T; 2]; N]) -> Result<Self> {
        Self::check_shape(degree)?;
        let terms = path_terms(N, degree);
        if coefficients.len() != terms {
            return Err(Error::BufferLength {
                buffer: "coefficients",
                expected: terms,
                found: coefficients.len(),
            });
        }
        crate::series::check_finite("coefficients", &coefficients)?;
        Self::check_bounds(&bounds)?;
        Ok(Self { degree, exponents: monomials::<N>(degree), coefficients, bounds: bounds.to_vec() })
    }

    /// The least-squares path of total degree `degree` through sampled
    /// `coordinates` and MTU `lengths` (m), e.g. an OpenSim model's path
    /// sampled over its coordinates' range (OpenSim's `PolynomialPathFitter`
    /// does the same). The bounds are the samples' range per coordinate.
    ///
    /// The fit runs in f64 on coordinates centred and scaled to [−1, 1] (a
    /// well-conditioned design), then is expanded back to the raw
    /// coordinates.
    ///
    /// # Errors
    /// As [`new`](Self::new) for `N` and `degree`; empty or mismatched
    /// series; a non-finite sample (named); fewer samples than coefficients;
    /// a coordinate that does not vary, or samples that do not determine every
    /// coefficient (a rank-deficient design); lengths outside (0, 10] m;
    /// samples × terms² above [`MAX_PATH_FIT_WORK`].
    pub fn fit(degree: usize, coordinates: &[[T; N]], lengths: &[T]) -> Result<Self> {
        Self::check_shape(degree)?;
        check_nonempty("coordinates", coordinates)?;
        check_same_len("lengths", lengths, "coordinates", coordinates)?;
        crate::series::check_body_lengths("lengths", lengths)?;
        for i in 0..N {
            crate::series::check_each_of("coordinates", coordinates, |q| q[i], "finite", |_| true)?;
        }
        let exponents = monomials::<N>(degree);
        let terms = exponents.len();
        crate::series::check_min_len("coordinates", coordinates, terms)?;
        // The decomposition costs O(samples × terms²): bounded before the design is built.
        let work = (coordinates.len() as f64) * (terms as f64) * (terms as f64);
        if work > MAX_PATH_FIT_WORK {
            return Err(Error::InvalidInput {
                name: "coordinates",
                value: work,
                expected: "samples × terms² at most MAX_PATH_FIT_WORK (2^33): fewer samples, or a lower degree",
            });
        }
        // Centre and scale each coordinate to [−1, 1].
        let mut bounds = [[T::zero(); 2]; N];
        let mut centre = [0.0f64; N];
        let mut half = [0.0f64; N];
        for i in 0..N {
            let lo = coordinates.iter().fold(T::infinity(), |m, q| m.min(q[i]));
            let hi = coordinates.iter().fold(T::neg_infinity(), |m, q| m.max(q[i]));
            if hi <= lo {
                return Err(Error::ZeroVariance {
                    series: "coordinates",
                    metric: "a path fit (a coordinate does not vary)",
                });
            }
            bounds[i] = [lo, hi];
            let (lo, hi) = (lo.to_f64().unwrap_or(f64::NAN), hi.to_f64().unwrap_or(f64::NAN));
            centre[i] = 0.5 * (lo + hi);
            half[i] = 0.5 * (hi - lo);
        }
        let scaled = |q: &[T; N], i: usize| (q[i].to_f64().unwrap_or(f64::NAN) - centre[i]) / half[i];
        let design = nalgebra::DMatrix::from_fn(coordinates.len(), terms, |row, k| {
            (0..N).fold(1.0, |p, i| p * scaled(&coordinates[row], i).powi(i32::from(exponents[k][i])))
        });
        let rhs = nalgebra::DVector::from_iterator(
            lengths.len(),
            lengths.iter().map(|l| l.to_f64().unwrap_or(f64::NAN)),
        );
        let decomposition = crate::linalg::svd(design, true, true, "path fit design")?;
        let (largest, smallest) = decomposition.extremes();
        if smallest <= 1e-10 * largest {
            return Err(Error::InvalidInput {
                name: "coordinates",
                value: smallest / largest,
                expected: "samples that determine every coefficient (a design of full rank; spread the samples over the range)",
            });
        }
        let scaled_coefficients = crate::linalg::least_squares(&decomposition, &rhs, 0.0, "path fit")?;
        // Expand Π ((q_i − m_i)/h_i)^{e_i} into monomials of q.
        let mut raw = vec![0.0f64; terms];
        for (k, e) in exponents.iter().enumerate() {
            let c = scaled_coefficients[k];
            if c == 0.0 {
                continue;
            }
            // Every monomial of q with exponents f ≤ e (componentwise).
            for (j, f) in exponents.iter().enumerate() {
                if (0..N).any(|i| f[i] > e[i]) {
                    continue;
                }
                let mut term = c;
                for i in 0..N {
                    let (ei, fi) = (i32::from(e[i]), i32::from(f[i]));
                    term *= binomial(ei, fi) * (-centre[i]).powi(ei - fi) / half[i].powi(ei);
                }
                raw[j] += term;
            }
        }
        let coefficients = raw
            .into_iter()
            .map(|c| finite_result("a path coefficient", lit::<T>(c)))
            .collect::<Result<Vec<T>>>()?;
        Ok(Self { degree, exponents, coefficients, bounds: bounds.to_vec() })
    }

    /// Total degree.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// Exponents of each monomial, in the coefficients' order.
    pub fn exponents(&self) -> &[[u8; N]] {
        &self.exponents
    }

    /// Coefficients, m per unit of each monomial.
    pub fn coefficients(&self) -> &[T] {
        &self.coefficients
    }

    /// `[lower, upper]` of each coordinate: the range the path holds for.
    pub fn bounds(&self) -> [[T; 2]; N] {
        let mut out = [[T::zero(); 2]; N];
        out.copy_from_slice(&self.bounds);
        out
    }

    /// Whether every coordinate of `q` is within [`bounds`](Self::bounds).
    pub fn contains(&self, q: &[T; N]) -> bool {
        q.iter().zip(&self.bounds).all(|(&v, b)| v >= b[0] && v <= b[1])
    }

    /// Powers q_i^0 … q_i^degree of each coordinate.
    fn powers(&self, q: &[T; N]) -> [[T; MAX_PATH_DEGREE + 1]; N] {
        let mut p = [[T::one(); MAX_PATH_DEGREE + 1]; N];
        for i in 0..N {
            for e in 1..=self.degree {
                p[i][e] = p[i][e - 1] * q[i];
            }
        }
        p
    }

    /// MTU length l(q), m (unchecked: `q` within [`bounds`](Self::bounds) is
    /// the caller's to ensure; [`evaluate_trial`](Self::evaluate_trial) checks).
    pub fn length(&self, q: &[T; N]) -> T {
        self.length_and_moment_arms(q).0
    }

    /// Moment arms r_i(q) = −∂l/∂q_i, m (per rad), OpenSim's sign (unchecked, as
    /// [`length`](Self::length)).
    pub fn moment_arms(&self, q: &[T; N]) -> [T; N] {
        self.length_and_moment_arms(q).1
    }

    /// Length and moment arms in one pass (unchecked, as [`length`](Self::length)).
    pub fn length_and_moment_arms(&self, q: &[T; N]) -> (T, [T; N]) {
        let p = self.powers(q);
        let mut length = T::zero();
        let mut arms = [T::zero(); N];
        for (e, &c) in self.exponents.iter().zip(&self.coefficients) {
            let mut term = c;
            for i in 0..N {
                term = term * p[i][usize::from(e[i])];
            }
            length = length + term;
            for (d, arm) in arms.iter_mut().enumerate() {
                let ed = usize::from(e[d]);
                if ed == 0 {
                    continue;
                }
                let mut partial = c * lit::<T>(ed as f64) * p[d][ed - 1];
                for i in (0..N).filter(|&i| i != d) {
                    partial = partial * p[i][usize::from(e[i])];
                }
                *arm = *arm - partial;
            }
        }
        (length, arms)
    }

    /// Lengths and moment arms over a trial of coordinates, each sample checked
    /// finite and within [`bounds`](Self::bounds) (the first offender named).
    ///
    /// # Errors
    /// An empty trial; a non-finite coordinate or one outside the bounds
    /// ([`Error::OutOfRange`] naming the sample); a length that evaluates
    /// outside (0, 10] m.
    pub fn evaluate_trial(&self, coordinates: &[[T; N]]) -> Result<(Vec<T>, Vec<[T; N]>)> {
        check_nonempty("coordinates", coordinates)?;
        for (i, b) in self.bounds.iter().enumerate() {
            crate::series::check_each_of(
                "coordinates",
                coordinates,
                |q| q[i],
                "within the path's bounds (PolynomialPath::bounds)",
                |v| v >= b[0] && v <= b[1],
            )?;
        }
        let (lengths, arms): (Vec<T>, Vec<[T; N]>) =
            coordinates.iter().map(|q| self.length_and_moment_arms(q)).unzip();
        crate::series::check_body_lengths("path lengths", &lengths)?;
        Ok((lengths, arms))
    }
}

/// C(n, k) as f64 (small n).
fn binomial(n: i32, k: i32) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * f64::from(n - i) / f64::from(i + 1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    #[test]
    fn monomials_are_graded_lexicographic() {
        assert_eq!(monomials::<2>(2), vec![[0, 0], [1, 0], [0, 1], [2, 0], [1, 1], [0, 2]]);
        assert_eq!(monomials::<3>(1), vec![[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]);
        for n in 1..=4 {
            for d in 0..=5 {
                let count = match n {
                    1 => monomials::<1>(d).len(),
                    2 => monomials::<2>(d).len(),
                    3 => monomials::<3>(d).len(),
                    _ => monomials::<4>(d).len(),
                };
                assert_eq!(count, path_terms(n, d), "n {n} d {d}");
            }
        }
    }

    /// l = 0.3 + 0.02 q₀ − 0.05 q₁ + 0.01 q₀ q₁ (hand-written): the fit recovers it and
    /// r = (−0.02 − 0.01 q₁, 0.05 − 0.01 q₀).
    #[test]
    fn fit_recovers_a_polynomial_and_its_moment_arms() {
        let mut q = Vec::new();
        for i in 0..7 {
            for j in 0..7 {
                q.push([-0.6 + 0.2 * i as f64, 0.1 * j as f64]);
            }
        }
        let l: Vec<f64> = q.iter().map(|q| 0.3 + 0.02 * q[0] - 0.05 * q[1] + 0.01 * q[0] * q[1]).collect();
        let path = PolynomialPath::fit(3, &q, &l).unwrap();
        let expected = [0.3, 0.02, -0.05, 0.0, 0.01, 0.0, 0.0, 0.0, 0.0, 0.0];
        for (c, e) in path.coefficients().iter().zip(expected) {
            assert_relative_eq!(*c, e, epsilon = 1e-12);
        }
        let (length, arms) = path.length_and_moment_arms(&[0.2, 0.3]);
        assert_relative_eq!(length, 0.3 + 0.004 - 0.015 + 0.0006, epsilon = 1e-12);
        assert_relative_eq!(arms[0], -0.02 - 0.003, epsilon = 1e-12);
        assert_relative_eq!(arms[1], 0.05 - 0.002, epsilon = 1e-12);
        let bounds = path.bounds();
        for (b, e) in bounds.iter().flatten().zip([-0.6, 0.6, 0.0, 0.6]) {
            assert_relative_eq!(*b, e, epsilon = 1e-12);
        }
    }

    #[test]
    fn f32_paths_agree_with_f64() {
        let q64: Vec<[f64; 1]> = (0..30).map(|i| [-1.0 + i as f64 / 15.0]).collect();
        let l64: Vec<f64> = q64.iter().map(|q| 0.45 + 0.04 * q[0].sin()).collect();
        let q32: Vec<[f32; 1]> = q64.iter().map(|q| [q[0] as f32]).collect();
        let l32: Vec<f32> = l64.iter().map(|&l| l as f32).collect();
        let a = PolynomialPath::fit(5, &q64, &l64).unwrap();
        let b = PolynomialPath::fit(5, &q32, &l32).unwrap();
        for x in [-0.9f64, 0.0, 0.7] {
            assert_relative_eq!(a.length(&[x]), f64::from(b.length(&[x as f32])), epsilon = 1e-6);
            assert_relative_eq!(
                a.moment_arms(&[x])[0],
                f64::from(b.moment_arms(&[x as f32])[0]),
                epsilon = 1e-5
            );
            assert_relative_eq!(a.moment_arms(&[x])[0], -0.04 * x.cos(), epsilon = 1e-4);
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        let q: Vec<[f64; 2]> = (0..20).map(|i| [0.1 * i as f64, 0.5]).collect();
        let l = vec![0.3; 20];
        // q₁ never varies.
        assert!(matches!(PolynomialPath::fit(2, &q, &l), Err(Error::ZeroVariance { .. })));
        // Too few samples for degree 4 in two coordinates (15 terms).
        let few: Vec<[f64; 2]> = (0..10).map(|i| [0.1 * i as f64, 0.05 * (i * i) as f64]).collect();
        assert!(matches!(PolynomialPath::fit(4, &few, &[0.3; 10]), Err(Error::SeriesTooShort { .. })));
        // Samples on a line q₁ = 2 q₀ cannot separate q₀ from q₁.
        let line: Vec<[f64; 2]> = (0..20).map(|i| [0.1 * i as f64, 0.2 * i as f64]).collect();
        assert!(matches!(
            PolynomialPath::fit(1, &line, &l),
            Err(Error::InvalidInput { name: "coordinates", .. })
        ));
        let mut nan = q.clone();
        nan[3][0] = f64::NAN;
        assert!(matches!(PolynomialPath::fit(1, &nan, &l), Err(Error::NonFinite { index: 3, .. })));
        assert!(matches!(PolynomialPath::fit(1, &q, &[0.3; 19]), Err(Error::LengthMismatch { .. })));
        assert!(PolynomialPath::fit(9, &q, &l).is_err());
        assert!(PolynomialPath::<f64, 0>::new(1, vec![], []).is_err());
        assert!(PolynomialPath::<f64, 1>::new(1, vec![0.3], [[0.0, 1.0]]).is_err());
        assert!(PolynomialPath::<f64, 1>::new(1, vec![0.3, f64::NAN], [[0.0, 1.0]]).is_err());
        assert!(PolynomialPath::<f64, 1>::new(1, vec![0.3, 0.1], [[1.0, 0.0]]).is_err());
        let path = PolynomialPath::<f64, 1>::new(1, vec![0.3, 0.1], [[-1.0, 1.0]]).unwrap();
        assert!(matches!(path.evaluate_trial(&[[0.0], [1.5]]), Err(Error::OutOfRange { index: 1, .. })));
        assert!(matches!(path.evaluate_trial(&[[f64::NAN]]), Err(Error::NonFinite { index: 0, .. })));
        let (l, r) = path.evaluate_trial(&[[0.5]]).unwrap();
        assert_relative_eq!(l[0], 0.35, epsilon = 1e-15);
        assert_relative_eq!(r[0][0], -0.1, epsilon = 1e-15);
    }

    proptest! {
        /// The moment arms are minus the length's derivative: a central difference of
        /// l agrees with r to the difference's truncation error, for random polynomials.
        #[test]
        fn moment_arms_are_the_lengths_negative_derivative(
            c in proptest::collection::vec(-0.05f64..0.05, 15),
            q0 in -1.0f64..1.0, q1 in -1.0f64..1.0,
        ) {
            let mut coefficients = c;
            coefficients[0] = 0.4;
            let path = PolynomialPath::<f64, 2>::new(4, coefficients, [[-1.5, 1.5], [-1.5, 1.5]]).unwrap();
            let h = 1e-5;
            let arms = path.moment_arms(&[q0, q1]);
            let d0 = (path.length(&[q0 + h, q1]) - path.length(&[q0 - h, q1])) / (2.0 * h);
            let d1 = (path.length(&[q0, q1 + h]) - path.length(&[q0, q1 - h])) / (2.0 * h);
            prop_assert!((arms[0] + d0).abs() < 1e-8, "{} vs {}", arms[0], -d0);
            prop_assert!((arms[1] + d1).abs() < 1e-8, "{} vs {}", arms[1], -d1);
        }

        /// A one-coordinate path is the two-coordinate path that ignores its second
        /// coordinate (reduction): fitting data that do not depend on q₁ gives the same
        /// lengths and a zero second moment arm.
        #[test]
        fn a_path_that_ignores_a_coordinate_reduces(a in -0.05f64..0.05, b in -0.02f64..0.02, x in -0.9f64..0.9, y in 0.0f64..1.0) {
            let one: Vec<[f64; 1]> = (0..15).map(|i| [-1.0 + i as f64 / 7.0]).collect();
            let two: Vec<[f64; 2]> = (0..15).flat_map(|i| (0..4).map(move |j| [-1.0 + i as f64 / 7.0, j as f64 / 3.0])).collect();
            let f = |q: f64| 0.4 + a * q + b * q * q * q;
            let p1 = PolynomialPath::fit(3, &one, &one.iter().map(|q| f(q[0])).collect::<Vec<_>>()).unwrap();
            let p2 = PolynomialPath::fit(3, &two, &two.iter().map(|q| f(q[0])).collect::<Vec<_>>()).unwrap();
            prop_assert!((p1.length(&[x]) - p2.length(&[x, y])).abs() < 1e-12);
            prop_assert!((p1.moment_arms(&[x])[0] - p2.moment_arms(&[x, y])[0]).abs() < 1e-11);
            prop_assert!(p2.moment_arms(&[x, y])[1].abs() < 1e-11);
        }
    }
}
