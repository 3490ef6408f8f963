//! Force-length relationships of the fascicle (thesis 3.2.1, Eq. 3-4 to 3-6; Figure 3-1 C).
//!
//! Both the active curve F̂_a(l_f) and the passive curve F̂_p(l_f) implement
//! [`ForceLength`]: a map from normalised fascicle length l̂ = l_f / l_0 to
//! force normalised by the maximum isometric force.

use crate::error::Result;
use crate::num::lit;
use crate::series::{check_parameter, check_positive_parameter};
use num_traits::Float;

/// A normalised force-length curve: force / F_max as a function of
/// `normalized_length` = l_f / l_0 (dimensionless, > 0).
///
/// Object-safe, so `Box<dyn ForceLength<f64>>` works where the curve is chosen
/// at run time.
///
/// # Implementing it
/// Only [`force`](Self::force) is required. A Gaussian active curve of width 0.45 (Thelen's
/// form), generic over the float like the crate's curves, and checked by the crate's
/// conformance checker:
/// ```
/// use musculotendon::ForceLength;
/// use num_traits::Float;
/// struct Gaussian;
/// impl<T: Float> ForceLength<T> for Gaussian {
///     fn force(&self, l: T) -> T {
///         let d = l - T::one();
///         (-(d * d) / T::from(0.45).unwrap()).exp()
///     }
/// }
/// assert_eq!(ForceLength::<f64>::force(&Gaussian, 1.0), 1.0);
/// musculotendon::testing::check_force_length::<f64, _>(&Gaussian, &Default::default())?;
/// musculotendon::testing::check_force_length::<f32, _>(&Gaussian, &Default::default())?;
/// # Ok::<(), musculotendon::testing::Nonconformance>(())
/// ```
pub trait ForceLength<T: Float> {
    /// Normalised force at `normalized_length` = l_f / l_0.
    fn force(&self, normalized_length: T) -> T;

    /// The curve's third-order Taylor expansion about `normalized_length`, for
    /// many evaluations very close to it (a geometry solver's later evaluations
    /// within one sample), or `None` (the default) where the curve offers none.
    /// Evaluating the expansion must agree with [`force`](Self::force) to
    /// rounding wherever [`LocalExpansion::value_at`] accepts the point.
    fn local_expansion(&self, normalized_length: T) -> Option<LocalExpansion<T>> {
        let _ = normalized_length;
        None
    }

    /// The curve's integral ∫ F̂ dl̂ from its least length (where a passive curve
    /// starts to carry force) to `normalized_length`, in closed form: the
    /// normalised elastic energy a passive curve stores (OpenSim's
    /// `calcPassiveForceMultiplierIntegral`); `None`, the default, where the
    /// curve offers none.
    fn integral(&self, normalized_length: T) -> Option<T> {
        let _ = normalized_length;
        None
    }
}

crate::forward::forward_to_pointee!(ForceLength {
    fn force(&self, normalized_length: T) -> T;
    fn local_expansion(&self, normalized_length: T) -> Option<LocalExpansion<T>>;
    fn integral(&self, normalized_length: T) -> Option<T>;
});

/// A curve's value and first three derivatives at a point (its third-order
/// Taylor expansion), with the radius within which the curve is smooth enough
/// for it: evaluations close to the centre then cost a few multiply-adds
/// instead of the curve's transcendentals.
///
/// [`value_at`](Self::value_at) accepts a point only inside the radius and
/// where the cubic term is below 1/16 of the float's epsilon relative to the
/// value, so that the neglected higher terms (each smaller by about the ratio of
/// the distance to the radius, at most 2⁻¹² for the crate's curves) are far
/// below rounding; elsewhere it returns `None` and the caller evaluates the
/// curve itself.
///
/// # Example
/// ```
/// use musculotendon::force_length::{ForceLength, OttenForceLength};
/// let fl = OttenForceLength::<f64>::thesis();
/// let e = fl.local_expansion(0.9).unwrap();
/// let near = e.value_at(0.9 + 1e-7).unwrap();
/// assert!((near - fl.force(0.9 + 1e-7)).abs() < 1e-16);
/// assert!(e.value_at(0.95).is_none()); // too far for the cubic to be negligible
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalExpansion<T> {
    centre: T,
    value: T,
    derivatives: [T; 3],
    radius: T,
}

impl<T: Float> LocalExpansion<T> {
    /// The expansion of a curve with `value` and first three `derivatives` at
    /// `centre`, usable within `radius` of it.
    pub fn new(centre: T, value: T, derivatives: [T; 3], radius: T) -> Self {
        Self { centre, value, derivatives, radius }
    }

    /// The centre of the expansion.
    pub fn centre(&self) -> T {
        self.centre
    }

    /// The curve's value at the centre.
    pub fn value(&self) -> T {
        self.value
    }

    /// The curve at `x` from the expansion, or `None` where `x` is outside the
    /// radius or the cubic term is not negligible (see the type's doc).
    #[inline]
    pub fn value_at(&self, x: T) -> Option<T> {
        let d = x - self.centre;
        let [d1, d2, d3] = self.derivatives;
        let cubic = d3 * d * d * d / lit(6.0);
        // Written so that NaN anywhere fails the tests.
        let near = d.abs() <= self.radius;
        let negligible = cubic.abs() <= T::epsilon() * lit(0.0625) * self.value.abs();
        (near && negligible).then(|| self.value + d * (d1 + d * (d2 * lit(0.5) + d * d3 / lit(6.0))))
    }
}

/// Otten's (1987) active force-length curve, thesis Eq. 3-4:
///
/// F̂_a(l̂) = exp(−|(l̂^b − 1) / s|^a)
///
/// with skewness `b` = 0.6, width `s` = 0.3 and roundness `a` = 2.3 by default.
/// (The printed Eq. 3-4 is garbled by the PDF conversion; this is Otten's form
/// with the printed digits, see `docs/equations.md`.) F̂_a(1) = 1 is the maximum.
///
/// **Domain and range:** any l̂ ≥ 0 (finite everywhere, the crate checks [0, 10]);
/// values in (0, 1], 1 only at l̂ = 1, about 10⁻⁷ at l̂ = 0. Parameters: b, s, a
/// positive and finite.
///
/// # Example
/// ```
/// use musculotendon::force_length::{ForceLength, OttenForceLength};
/// let fl = OttenForceLength::<f64>::default();
/// assert_eq!(fl.force(1.0), 1.0);
/// assert!((fl.force(0.5) - 0.263).abs() < 1e-3);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OttenForceLength<T> {
    skewness: T,
    width: T,
    roundness: T,
    inv_width: T,
}

impl<T: Float> OttenForceLength<T> {
    /// Builds the curve from skewness `b`, width `s` and roundness `a` (thesis names).
    ///
    /// # Errors
    /// Any parameter not finite or ≤ 0.
    pub fn new(skewness: T, width: T, roundness: T) -> Result<Self> {
        check_positive_parameter("skewness", skewness)?;
        check_positive_parameter("width", width)?;
        check_positive_parameter("roundness", roundness)?;
        Ok(Self { skewness, width, roundness, inv_width: T::one() / width })
    }

    /// The thesis's curve: b = 0.6, s = 0.3, a = 2.3 (Eq. 3-4).
    pub fn thesis() -> Self {
        let width = lit::<T>(0.3);
        Self { skewness: lit(0.6), width, roundness: lit(2.3), inv_width: T::one() / width }
    }

    /// Skewness `b`: the exponent on the normalised length.
    pub fn skewness(&self) -> T {
        self.skewness
    }

    /// Width `s`.
    pub fn width(&self) -> T {
        self.width
    }

    /// Roundness `a`: the outer exponent.
    pub fn roundness(&self) -> T {
        self.roundness
    }
}

impl<T: Float> Default for OttenForceLength<T> {
    fn default() -> Self {
        Self::thesis()
    }
}

impl<T: Float> ForceLength<T> for OttenForceLength<T> {
    #[inline]
    fn force(&self, normalized_length: T) -> T {
        // x^b as exp(b ln x): as accurate as powf here (|b ln x| is small) and faster.
        // At l̂ = 1 the base is 0, ln 0 = −∞ and exp(−∞) = 0, so F̂_a = exp(0) = 1 exactly.
        let x = (((self.skewness * normalized_length.ln()).exp() - T::one()) * self.inv_width).abs();
        (-(self.roundness * x.ln()).exp()).exp()
    }

    /// With u = l̂^b, y = |u − 1|/s, z = y^a and F = exp(−z): y′ = ±b u/(s l̂),
    /// y″ = y′ (b − 1)/l̂, y‴ = y″ (b − 2)/l̂; z′ = a z y′/y,
    /// z″ = a z [(a − 1)(y′/y)² + y″/y],
    /// z‴ = a z [(a − 1)(a − 2)(y′/y)³ + 3 (a − 1)(y′/y)(y″/y) + y‴/y];
    /// F′ = −z′ F, F″ = (z′² − z″) F, F‴ = (−z′³ + 3 z′ z″ − z‴) F. The curve
    /// is not three times differentiable at l̂ = 1 (for a < 3), so the radius is
    /// 2⁻¹² of the distance to 1 (and to 0, where ln l̂ is singular); `None` at
    /// l̂ = 1 and for l̂ ≤ 0.
    fn local_expansion(&self, normalized_length: T) -> Option<LocalExpansion<T>> {
        let x = normalized_length;
        let (a, b) = (self.roundness, self.skewness);
        let u = (b * x.ln()).exp();
        let w = u - T::one();
        if !(x > T::zero() && x.is_finite() && w != T::zero()) {
            return None;
        }
        // The same operations as `force`, so the centre's value is force(l̂) exactly.
        let y = (w * self.inv_width).abs();
        let z = (a * y.ln()).exp();
        let f = (-z).exp();
        let one = T::one();
        let (inv_x, inv_y) = (one / x, one / y);
        let y1 = (if w > T::zero() { b } else { -b }) * u * self.inv_width * inv_x;
        let y2 = y1 * (b - one) * inv_x;
        let y3 = y2 * (b - lit(2.0)) * inv_x;
        let (r1, q2, q3) = (y1 * inv_y, y2 * inv_y, y3 * inv_y);
        let z1 = a * z * r1;
        let z2 = a * z * ((a - one) * r1 * r1 + q2);
        let z3 =
            a * z * ((a - one) * (a - lit(2.0)) * r1 * r1 * r1 + lit::<T>(3.0) * (a - one) * r1 * q2 + q3);
        let derivatives = [-z1 * f, (z1 * z1 - z2) * f, (lit::<T>(3.0) * z1 * z2 - z1 * z1 * z1 - z3) * f];
        let radius = (x - one).abs().min(x) * lit(1.0 / 4096.0);
        Some(LocalExpansion::new(x, f, derivatives, radius))
    }
}

/// A Gaussian active force-length curve, F̂_a(l̂) = exp(−(l̂ − 1)² / γ).
///
/// Not used in the thesis; it is the form of Thelen (2003, γ = 0.45, the
/// [`thelen2003`](Self::thelen2003) preset) and shows that any curve is one
/// struct implementing [`ForceLength`]. F̂_a(1) = 1 is the maximum.
///
/// **Domain and range:** any finite l̂; values in (0, 1], 1 only at l̂ = 1.
/// Parameter: γ positive and finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussianForceLength<T> {
    shape_factor: T,
    inv_shape_factor: T,
}

impl<T: Float> GaussianForceLength<T> {
    /// Builds the curve from its shape factor γ (the variance-like width, > 0).
    ///
    /// # Errors
    /// γ not finite or ≤ 0.
    pub fn new(shape_factor: T) -> Result<Self> {
        check_positive_parameter("shape_factor", shape_factor)?;
        Ok(Self { shape_factor, inv_shape_factor: T::one() / shape_factor })
    }

    /// Thelen (2003): γ = 0.45.
    pub fn thelen2003() -> Self {
        let shape_factor = lit::<T>(0.45);
        Self { shape_factor, inv_shape_factor: T::one() / shape_factor }
    }

    /// The shape factor γ.
    pub fn shape_factor(&self) -> T {
        self.shape_factor
    }
}

impl<T: Float> ForceLength<T> for GaussianForceLength<T> {
    #[inline]
    fn force(&self, normalized_length: T) -> T {
        let d = normalized_length - T::one();
        (-(d * d) * self.inv_shape_factor).exp()
    }
}

/// Otten's curve (Eq. 3-4) read from a table: the same curve as
/// [`OttenForceLength`], for models that evaluate it many times (geometry
/// trials, sweeps), in f64 and f32.
///
/// Built once from a curve, the table holds piecewise polynomials (degree 5
/// in f64, 3 in f32) on a mesh that refines geometrically towards l̂ = 1,
/// where the curve is not smooth; every piece is checked against the formula
/// to 2e-13 relative (1e-6 in f32) when built. [`force`](ForceLength::force)
/// reads a piece in place of two logarithms and three exponentials (so inside
/// the table it offers no [`local_expansion`](ForceLength::local_expansion),
/// which would cost more than it saves). Outside the checked
/// [`domain`](Self::domain) (about
/// 0.28 < l̂ < 2 for the thesis's curve), and everywhere for a curve that
/// cannot be tabulated to the tolerance, it evaluates the formula. Building
/// takes a few milliseconds; clones share the table.
///
/// **Domain and range:** those of [`OttenForceLength`].
///
/// # Example
/// ```
/// use musculotendon::force_length::{ForceLength, OttenForceLength, TabulatedOtten};
/// let exact = OttenForceLength::<f64>::thesis();
/// let table = TabulatedOtten::new(exact);
/// for l in [0.5, 0.8, 0.999, 1.0, 1.2, 1.7, 2.5] {
///     assert!((table.force(l) - exact.force(l)).abs() <= 2e-13 * exact.force(l));
/// }
/// ```
#[derive(Clone)]
pub struct TabulatedOtten<T> {
    curve: OttenForceLength<T>,
    /// Built and read in f64 whatever `T` (for f32 more accurate than needed).
    table: Option<std::sync::Arc<crate::batch::table::OttenTable<f64>>>,
}

impl<T: core::fmt::Debug + Copy> core::fmt::Debug for TabulatedOtten<T> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("TabulatedOtten")
            .field("curve", &self.curve)
            .field("domain", &self.table.as_ref().map(|t| t.domain()))
            .finish()
    }
}

impl<T: Float> TabulatedOtten<T> {
    /// Tabulates `curve` (see the type's doc).
    pub fn new(curve: OttenForceLength<T>) -> Self {
        let f = crate::num::report;
        let table = crate::batch::table::OttenTable::<f64>::for_curve(
            f(curve.skewness()),
            f(curve.width()),
            f(curve.roundness()),
        );
        Self { curve, table: table.map(std::sync::Arc::new) }
    }

    /// The tabulated curve.
    pub fn curve(&self) -> &OttenForceLength<T> {
        &self.curve
    }

    /// The normalised lengths (l̂_lo, l̂_hi) within which the table replaces
    /// the formula; `None` if the curve could not be tabulated.
    pub fn domain(&self) -> Option<(T, T)> {
        self.table.as_ref().map(|t| {
            let (lo, hi) = t.domain();
            (lit(lo), lit(hi))
        })
    }
}

impl<T: Float> ForceLength<T> for TabulatedOtten<T> {
    #[inline]
    fn force(&self, normalized_length: T) -> T {
        match self.table.as_ref().and_then(|t| t.value(crate::num::report(normalized_length))) {
            Some(v) => lit(v),
            None => self.curve.force(normalized_length),
        }
    }

    /// `None` inside the table: reading a piece costs less than setting up
    /// an expansion saves (the geometry solvers then read the table at every
    /// evaluation); outside it, Otten's closed form.
    fn local_expansion(&self, normalized_length: T) -> Option<LocalExpansion<T>> {
        let inside = self.table.as_ref().is_some_and(|t| {
            let (lo, hi) = t.domain();
            let l = crate::num::report(normalized_length);
            l > lo && l < hi
        });
        if inside { None } else { self.curve.local_expansion(normalized_length) }
    }
}

/// The thesis's quadratic passive force-length curve, Eq. 3-5 and 3-6:
///
/// F̂_p(l̂) = 2.64 l̂² − 5.30 l̂ + 2.66 for l̂ > 1, and 0 for l̂ ≤ 1.
///
/// The printed quadratic has roots at l̂ = 1 and l̂ ≈ 1.0076 and dips to about
/// −4 × 10⁻⁵ between them; a passive element cannot push, so the curve is
/// clamped at 0 there. It is therefore 0 up to l̂ ≈ 1.0076 and strictly
/// increasing beyond. [`new`](Self::new) takes other coefficients with the same
/// rule (0 at and below l̂ = 1, clamped at 0 above).
///
/// **Domain and range:** any finite l̂; values ≥ 0, 0 up to l̂ ≈ 1.0076 and
/// unbounded beyond (quadratic).
///
/// # Example
/// ```
/// use musculotendon::force_length::{ForceLength, QuadraticPassiveForceLength};
/// let fp = QuadraticPassiveForceLength::<f64>::thesis();
/// assert_eq!(fp.force(0.9), 0.0);
/// assert!((fp.force(1.5) - 0.65).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadraticPassiveForceLength<T> {
    quadratic: T,
    linear: T,
    constant: T,
}

impl<T: Float> QuadraticPassiveForceLength<T> {
    /// Builds F̂_p(l̂) = max(0, c₂ l̂² + c₁ l̂ + c₀) for l̂ > 1, 0 otherwise.
    ///
    /// # Errors
    /// Coefficients beyond ±10⁶ (a curve that would reach 10⁶ F_max within
    /// one l₀ of optimum: a units slip, not a muscle), or c₂ < 0 (the curve
    /// must stiffen with stretch).
    pub fn new(quadratic: T, linear: T, constant: T) -> Result<Self> {
        let bound = lit::<T>(1e6);
        check_parameter("quadratic", quadratic, "in [0, 1e6]", |c| c >= T::zero() && c <= bound)?;
        check_parameter("linear", linear, "in [−1e6, 1e6]", |c| c.abs() <= bound)?;
        check_parameter("constant", constant, "in [−1e6, 1e6]", |c| c.abs() <= bound)?;
        Ok(Self { quadratic, linear, constant })
    }

    /// The thesis's coefficients 2.64, −5.30, 2.66 (Eq. 3-5).
    pub fn thesis() -> Self {
        Self { quadratic: lit(2.64), linear: lit(-5.30), constant: lit(2.66) }
    }

    /// The coefficients (c₂, c₁, c₀).
    pub fn coefficients(&self) -> (T, T, T) {
        (self.quadratic, self.linear, self.constant)
    }
}

impl<T: Float> Default for QuadraticPassiveForceLength<T> {
    fn default() -> Self {
        Self::thesis()
    }
}

impl<T: Float> ForceLength<T> for QuadraticPassiveForceLength<T> {
    #[inline]
    fn force(&self, normalized_length: T) -> T {
        let x = normalized_length;
        let q = (self.quadratic * x + self.linear) * x + self.constant;
        if x > T::one() { q.max(T::zero()) } else { T::zero() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;
    use approx::assert_relative_eq;

    #[test]
    fn otten_hand_values_eq_3_4() {
        let fl = OttenForceLength::<f64>::thesis();
        assert_relative_eq!(fl.force(1.0), 1.0);
        // 0.5^0.6 = 0.659754; (0.659754 − 1)/0.3 = −1.134153; |·|^2.3 = 1.335…; exp(−1.335…) = 0.2630…
        let expected_half = (-((1.0 - 0.5f64.powf(0.6)) / 0.3).powf(2.3)).exp();
        assert_relative_eq!(fl.force(0.5), expected_half, epsilon = 1e-15);
        assert_relative_eq!(fl.force(0.5), 0.263, epsilon = 5e-4);
        assert_relative_eq!(fl.force(1.5), 0.440, epsilon = 5e-4);
    }

    #[test]
    fn passive_hand_values_eq_3_5() {
        let fp = QuadraticPassiveForceLength::<f64>::thesis();
        assert_eq!(fp.force(1.0), 0.0);
        assert_eq!(fp.force(0.7), 0.0);
        // Inside the dip (between the roots 1 and ≈1.0076) the clamp gives 0.
        assert_eq!(fp.force(1.004), 0.0);
        assert_relative_eq!(fp.force(1.5), 2.64 * 2.25 - 5.30 * 1.5 + 2.66, epsilon = 1e-12);
        assert_relative_eq!(fp.force(1.5), 0.65, epsilon = 1e-12);
        assert_relative_eq!(fp.force(1.2), 2.64 * 1.44 - 5.30 * 1.2 + 2.66, epsilon = 1e-12);
    }

    #[test]
    fn gaussian_hand_values() {
        let g = GaussianForceLength::<f64>::thelen2003();
        assert_relative_eq!(g.force(1.0), 1.0);
        assert_relative_eq!(g.force(1.3), (-0.09f64 / 0.45).exp(), epsilon = 1e-15);
        assert_relative_eq!(g.force(0.7), g.force(1.3), epsilon = 1e-15);
    }

    #[test]
    fn constructors_reject_invalid_parameters() {
        assert!(matches!(
            OttenForceLength::new(0.0, 0.3, 2.3),
            Err(Error::InvalidParameter { name: "skewness", .. })
        ));
        assert!(matches!(
            OttenForceLength::new(0.6, -0.3, 2.3),
            Err(Error::InvalidParameter { name: "width", .. })
        ));
        assert!(matches!(
            OttenForceLength::new(0.6, 0.3, f64::NAN),
            Err(Error::InvalidParameter { name: "roundness", .. })
        ));
        assert!(matches!(GaussianForceLength::new(0.0f64), Err(Error::InvalidParameter { .. })));
        assert!(matches!(
            QuadraticPassiveForceLength::new(-1.0, 0.0, 0.0f64),
            Err(Error::InvalidParameter { name: "quadratic", .. })
        ));
        assert!(matches!(
            QuadraticPassiveForceLength::new(1.0, f64::INFINITY, 0.0),
            Err(Error::InvalidParameter { name: "linear", .. })
        ));
    }

    #[test]
    fn curves_are_object_safe() {
        let curves: Vec<Box<dyn ForceLength<f64>>> =
            vec![Box::new(OttenForceLength::thesis()), Box::new(GaussianForceLength::thelen2003())];
        for c in &curves {
            assert_relative_eq!(c.force(1.0), 1.0);
        }
    }
}

crate::persist::serde_via_constructor!(
    OttenForceLength { skewness: T, width: T, roundness: T },
    |s| Record { skewness: s.skewness, width: s.width, roundness: s.roundness },
    |r| OttenForceLength::new(r.skewness, r.width, r.roundness),
);

crate::persist::serde_via_constructor!(
    GaussianForceLength { shape_factor: T },
    |s| Record { shape_factor: s.shape_factor },
    |r| GaussianForceLength::new(r.shape_factor),
);

crate::persist::serde_via_constructor!(
    QuadraticPassiveForceLength { quadratic: T, linear: T, constant: T },
    |s| Record { quadratic: s.quadratic, linear: s.linear, constant: s.constant },
    |r| QuadraticPassiveForceLength::new(r.quadratic, r.linear, r.constant),
);
