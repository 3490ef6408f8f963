//! OpenSim's curves as components: the De Groote et al. (2016) muscle
//! (`DeGrooteFregly2016Muscle`: force-length, passive, force-velocity and
//! tendon curves, and its activation dynamics), the first-order activation
//! dynamics of Thelen (2003) (`MuscleFirstOrderActivationDynamicModel`),
//! `Millard2012EquilibriumMuscle`'s quintic Bézier curves and its damped or
//! classic fibre ([`MillardActiveForceLength`], [`MillardFiberForceLength`],
//! [`MillardForceVelocity`], [`MillardTendon`], [`MillardFiber`]), and
//! `Thelen2003Muscle`'s curves and fibre ([`ThelenPassiveForceLength`],
//! [`ThelenTendon`], [`ThelenForceVelocity`], [`ThelenFiber`]), and OpenSim's
//! one-argument `Function`s (`SimmSpline`, `PiecewiseLinearFunction`,
//! `Constant`: [`OpenSimFunction`], the curves of `RigidTendonMuscle`). The units that
//! reproduce the three muscles are [`MusculotendonUnit::de_groote`](crate::musculotendon::MusculotendonUnit::de_groote),
//! [`thelen2003`](crate::musculotendon::MusculotendonUnit::thelen2003) and
//! [`millard2012`](crate::musculotendon::MusculotendonUnit::millard2012).
//!
//! They implement the crate's traits, so they drop into [`OneElementMuscle`](crate::muscle::OneElementMuscle)
//! and every trial function in place of the thesis's curves. Each one evaluates
//! OpenSim 4.6's expression with its constants and default parameters; the
//! tests in `tests/cross_validation.rs` compare them with values written by
//! OpenSim itself (`tests/data/generate_references.py`, see `docs/validation.md`)
//! and agree to 10⁻¹² relative (Millard's Bézier curves and the fibre
//! velocities OpenSim solves for: to the bound OpenSim's own solver
//! tolerances set, `docs/validation.md`).
//!
//! Conventions are the crate's: lengths normalised by the optimal fibre length
//! l₀ (OpenSim's "normalized fiber length"), velocities in l₀/s with shortening
//! negative. OpenSim's own force-velocity argument is the velocity divided by
//! `max_contraction_velocity` (v/(v_max l₀), in [−1, 1]); [`DeGrooteForceVelocity`]
//! takes v̂ in l₀/s and divides by its v_max (10 l₀/s by default, OpenSim's default).
//!
//! The pennation model of OpenSim's muscles, `MuscleFixedWidthPennationModel`
//! (sin β = l₀ sin β₀ / l_f), is the thesis's constant-thickness model:
//! [`constant_thickness_pennation`](crate::geometry::constant_thickness_pennation)
//! and [`ConstantThickness`](crate::geometry::ConstantThickness) with thickness
//! t = l₀ sin β₀. OpenSim clamps the angle at its `maximum_pennation_angle`
//! for fibres shorter than t / sin β_max; this crate reports the angle as is
//! and rejects a fibre no longer than the thickness, and a unit built from an
//! `.osim` ([`OpenSimUnit`](crate::musculotendon::OpenSimUnit)) clamps its
//! fibre at OpenSim's minimum fibre length, as OpenSim does.
//!
//! # Example
//! ```
//! use musculotendon::prelude::*;
//! use musculotendon::opensim::{DeGrooteActiveForceLength, DeGrooteForceVelocity, DeGrootePassiveForceLength};
//! let params = MuscleParameters::from_optimal_fiber_length(1179.0, 0.055)?; // F_max (N), l_opt (m)
//! let muscle = OneElementMuscle::new(
//!     params,
//!     DeGrooteActiveForceLength::default(),
//!     DeGrootePassiveForceLength::default(),
//!     DeGrooteForceVelocity::default(),
//! );
//! // Isometric at l₀, full activation, no pennation: F_max times (1 + passive at l₀).
//! let f = muscle.force(&OneElementState {
//!     fascicle_length: 0.055, fascicle_velocity: 0.0, pennation: 0.0, activation: 1.0,
//! })?;
//! let passive = DeGrootePassiveForceLength::<f64>::default().force(1.0);
//! assert!((f.along_tendon - 1179.0 * (1.0 + passive)).abs() < 1e-9);
//! # Ok::<(), musculotendon::Error>(())
//! ```

mod function;
mod millard;
mod thelen;
pub use function::{FunctionKind, OpenSimFunction};
pub use millard::{
    MILLARD_MIN_DAMPING, MillardActiveForceLength, MillardActiveForceLengthParameters, MillardFiber,
    MillardFiberForceLength, MillardFiberForceLengthParameters, MillardForceVelocity,
    MillardForceVelocityParameters, MillardPassiveShape, MillardTendon, MillardTendonCurve,
    MillardTendonParameters, MillardTendonShape,
};
pub use thelen::{
    ThelenFiber, ThelenForceVelocity, ThelenPassiveForceLength, ThelenTendon, ThelenTendonCurve,
};

use crate::activation::{Activation, ActivationDynamics, Excitation};
use crate::error::Result;
use crate::force_length::{ForceLength, LocalExpansion};
use crate::force_velocity::{ForceVelocity, InvertibleForceVelocity};
use crate::num::lit;
use crate::series::{check_parameter, check_positive_parameter};
use crate::tendon::TendonCurve;
use num_traits::Float;

// De Groote et al. (2016) constants as OpenSim 4.6 defines them
// (DeGrooteFregly2016Muscle.h): b11 adjusted so that f(1) = 1, d1 and d4 so
// that the force-velocity curve passes through (−1, 0) and (0, 1).
const B: [[f64; 4]; 3] = [
    [0.8150671134243542, 1.055033428970575, 0.162384573599574, 0.063303448465465],
    [0.433004984392647, 0.716775413397760, -0.029947116970696, 0.200356847296188],
    [0.1, 1.0, 0.353553390593274, 0.0],
];
const K_PE: f64 = 4.0;
const MIN_NORM_FIBER_LENGTH: f64 = 0.2;
const C1: f64 = 0.2;
const C2: f64 = 1.0;
const C3: f64 = 0.2;
const D1: f64 = -0.3211346127989808;
const D2: f64 = -8.149;
const D3: f64 = -0.374;
const D4: f64 = 0.8825327733249912;

/// De Groote et al.'s (2016) active force-length curve, the sum of three
/// Gaussian-like terms (OpenSim `DeGrooteFregly2016Muscle::calcActiveForceLengthMultiplier`):
///
/// f(l̂) = Σᵢ b₁ᵢ exp(−½ (x − b₂ᵢ)² / (b₃ᵢ + b₄ᵢ x)²),  x = (l̂ − 1)/w + 1
///
/// with OpenSim's constants and width scale w (`active_force_width_scale`,
/// 1 by default; larger is wider). f(1) = 1 to rounding (1 + 2·10⁻¹⁶); the
/// curve's maximum is slightly off l₀, 1.00107 at l̂ ≈ 1 + 0.0133 w.
///
/// **Domain and range:** any finite l̃; positive, 1 at l̃ = 1 and tending to 0 away
/// from it. Parameter: the width scale w, finite and ≥ 1 (OpenSim's bound).
///
/// # Example
/// ```
/// use musculotendon::{ForceLength, opensim::DeGrooteActiveForceLength};
/// let fl = DeGrooteActiveForceLength::<f64>::default();
/// assert!((fl.force(1.0) - 1.0).abs() < 1e-15);
/// assert!(fl.force(0.5) < 0.2 && fl.force(1.5) < 0.3);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeGrooteActiveForceLength<T> {
    width_scale: T,
}

impl<T: Float> DeGrooteActiveForceLength<T> {
    /// The curve widened by `width_scale` w ≥ 1 (OpenSim's bound).
    ///
    /// # Errors
    /// w not finite or < 1.
    pub fn new(width_scale: T) -> Result<Self> {
        check_parameter("width_scale", width_scale, "finite and ≥ 1", |w| w >= T::one())?;
        Ok(Self { width_scale })
    }

    /// The width scale w.
    pub fn width_scale(&self) -> T {
        self.width_scale
    }
}

impl<T: Float> Default for DeGrooteActiveForceLength<T> {
    /// OpenSim's default, w = 1.
    fn default() -> Self {
        Self { width_scale: T::one() }
    }
}

impl<T: Float> ForceLength<T> for DeGrooteActiveForceLength<T> {
    #[inline]
    fn force(&self, normalized_length: T) -> T {
        // OpenSim's order of operations, so that the values agree to rounding.
        let x = (normalized_length - T::one()) / self.width_scale + T::one();
        let half = lit::<T>(-0.5);
        let mut sum = T::zero();
        for [b1, b2, b3, b4] in B {
            let d = x - lit(b2);
            let w = lit::<T>(b3) + lit::<T>(b4) * x;
            sum = sum + lit::<T>(b1) * (half * (d * d) / (w * w)).exp();
        }
        sum
    }

    /// Each term b₁ exp(h), h = −g²/2, g = (x − b₂)/(b₃ + b₄ x), has
    /// g′ = (b₃ + b₂ b₄)/w², g″ = −2 b₄ g′/w, g‴ = 6 b₄² g′/w² (w = b₃ + b₄ x),
    /// h′ = −g g′, h″ = −(g′² + g g″), h‴ = −(3 g′ g″ + g g‴), and derivatives
    /// h′ t, (h′² + h″) t, (h′³ + 3 h′ h″ + h‴) t; dx/dl̂ = 1/w_s. The radius is
    /// 2⁻¹² of the smallest |w| (each term's width, and the distance to its pole),
    /// in l̂.
    fn local_expansion(&self, normalized_length: T) -> Option<LocalExpansion<T>> {
        let value = self.force(normalized_length);
        let x = (normalized_length - T::one()) / self.width_scale + T::one();
        if !value.is_finite() || !x.is_finite() {
            return None;
        }
        let (two, three) = (lit::<T>(2.0), lit::<T>(3.0));
        let mut derivatives = [T::zero(); 3];
        let mut smallest_width = T::infinity();
        for [b1, b2, b3, b4] in B {
            let (b2, b3, b4) = (lit::<T>(b2), lit::<T>(b3), lit::<T>(b4));
            let w = b3 + b4 * x;
            if w == T::zero() {
                return None;
            }
            smallest_width = smallest_width.min(w.abs());
            let inv_w = T::one() / w;
            let g = (x - b2) * inv_w;
            let g1 = (b3 + b2 * b4) * inv_w * inv_w;
            let g2 = -two * b4 * g1 * inv_w;
            let g3 = lit::<T>(6.0) * b4 * b4 * g1 * inv_w * inv_w;
            let (h1, h2, h3) = (-g * g1, -(g1 * g1 + g * g2), -(three * g1 * g2 + g * g3));
            let t = lit::<T>(b1) * (-(g * g) / two).exp();
            derivatives[0] = derivatives[0] + h1 * t;
            derivatives[1] = derivatives[1] + (h1 * h1 + h2) * t;
            derivatives[2] = derivatives[2] + (h1 * h1 * h1 + three * h1 * h2 + h3) * t;
        }
        let s = T::one() / self.width_scale;
        let [d1, d2, d3] = derivatives;
        let derivatives = [d1 * s, d2 * s * s, d3 * s * s * s];
        let radius = smallest_width * self.width_scale * lit(1.0 / 4096.0);
        Some(LocalExpansion::new(normalized_length, value, derivatives, radius))
    }
}

/// De Groote et al.'s (2016) passive force-length curve as OpenSim modifies it
/// (`calcPassiveForceMultiplier`): an exponential through 0 at l̂ = 0.2 and 1 at
/// l̂ = 1 + e₀,
///
/// f(l̂) = (exp(k (l̂ − 1)/e₀) − exp(k (0.2 − 1)/e₀)) / (exp(k) − exp(k (0.2 − 1)/e₀)),  k = 4,
///
/// with e₀ = `passive_fiber_strain_at_one_norm_force` (0.6 by default). Unlike
/// the thesis's curve it is positive at l₀ (f(1) ≈ 0.018) and negative below 0.2.
///
/// **Domain and range:** any finite l̃ up to where the exponential overflows (far
/// beyond the crate's checked [0, 10]); slightly negative below l̃ = 1, as OpenSim's
/// curve, 1 at l̃ = 1 + e₀. Parameter: e₀ in [0.01, 10].
///
/// # Example
/// ```
/// use musculotendon::{ForceLength, opensim::DeGrootePassiveForceLength};
/// let fp = DeGrootePassiveForceLength::<f64>::default();
/// assert!(fp.force(0.2).abs() < 1e-15);
/// assert!((fp.force(1.6) - 1.0).abs() < 1e-14);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeGrootePassiveForceLength<T> {
    strain_at_one_norm_force: T,
    offset: T,
    denominator: T,
}

impl<T: Float> DeGrootePassiveForceLength<T> {
    /// The curve reaching one normalised force at strain e₀ (> 0).
    ///
    /// # Errors
    /// e₀ outside [0.01, 10] (OpenSim's default is 0.6; at e₀ = 0.01 the curve
    /// is finite up to l̂ ≈ 2.8, at 0.6 up to about 107).
    pub fn new(strain_at_one_norm_force: T) -> Result<Self> {
        check_parameter("strain_at_one_norm_force", strain_at_one_norm_force, "in [0.01, 10]", |e| {
            e >= lit(0.01) && e <= lit(10.0)
        })?;
        let k = lit::<T>(K_PE);
        let offset = (k * (lit::<T>(MIN_NORM_FIBER_LENGTH) - T::one()) / strain_at_one_norm_force).exp();
        Ok(Self { strain_at_one_norm_force, offset, denominator: k.exp() - offset })
    }

    /// The strain e₀ at one normalised force.
    pub fn strain_at_one_norm_force(&self) -> T {
        self.strain_at_one_norm_force
    }
}

impl<T: Float> Default for DeGrootePassiveForceLength<T> {
    /// OpenSim's default, e₀ = 0.6.
    fn default() -> Self {
        let e0 = lit::<T>(0.6);
        let k = lit::<T>(K_PE);
        let offset = (k * (lit::<T>(MIN_NORM_FIBER_LENGTH) - T::one()) / e0).exp();
        Self { strain_at_one_norm_force: e0, offset, denominator: k.exp() - offset }
    }
}

impl<T: Float> ForceLength<T> for DeGrootePassiveForceLength<T> {
    #[inline]
    fn force(&self, normalized_length: T) -> T {
        let k = lit::<T>(K_PE);
        ((k * (normalized_length - T::one()) / self.strain_at_one_norm_force).exp() - self.offset)
            / self.denominator
    }

    /// `calcPassiveForceMultiplierIntegral`: ∫ from OpenSim's least length 0.2
    /// (where the curve is 0), [(e₀/k)(e^{k(l̂−1)/e₀} − c) − c (l̂ − 0.2)] / (e^k − c)
    /// with c the curve's offset.
    fn integral(&self, normalized_length: T) -> Option<T> {
        let k = lit::<T>(K_PE);
        let e0 = self.strain_at_one_norm_force;
        let grown = (k * (normalized_length - T::one()) / e0).exp();
        let least = lit::<T>(MIN_NORM_FIBER_LENGTH);
        Some((e0 / k * (grown - self.offset) - self.offset * (normalized_length - least)) / self.denominator)
    }
}

/// De Groote et al.'s (2016) force-velocity curve (`calcForceVelocityMultiplier`):
///
/// f(v) = d₁ ln(d₂ v + d₃ + √((d₂ v + d₃)² + 1)) + d₄,  v = v̂ / v_max ∈ [−1, 1]
///
/// with OpenSim's constants, so that f(−1) = 0 and f(0) = 1; f(1) ≈ 1.79.
/// v̂ is in l₀/s (shortening negative) and v_max = `max_contraction_velocity`,
/// 10 l₀/s by default. Beyond ±v_max the curve is OpenSim's, extrapolated
/// (negative below −v_max): OpenSim leaves that domain to the user too.
///
/// **Domain and range:** every non-NaN v̂ (finite everywhere); 0 at −v_max, 1 at
/// rest, about 1.79 at +v_max, non-decreasing, and negative below −v_max (OpenSim's
/// formula, extrapolated). Parameter: v_max a positive normal float.
///
/// # Example
/// ```
/// use musculotendon::{ForceVelocity, opensim::DeGrooteForceVelocity};
/// let fv = DeGrooteForceVelocity::<f64>::default();
/// assert!((fv.force(0.0) - 1.0).abs() < 1e-15);
/// assert!(fv.force(-10.0).abs() < 1e-15); // at −v_max
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeGrooteForceVelocity<T> {
    max_contraction_velocity: T,
}

impl<T: Float> DeGrooteForceVelocity<T> {
    /// The curve for a maximum contraction velocity v_max (l₀/s, > 0).
    ///
    /// # Errors
    /// v_max not a positive normal float.
    pub fn new(max_contraction_velocity: T) -> Result<Self> {
        check_positive_parameter("max_contraction_velocity", max_contraction_velocity)?;
        Ok(Self { max_contraction_velocity })
    }

    /// v_max, in l₀/s.
    pub fn max_contraction_velocity(&self) -> T {
        self.max_contraction_velocity
    }

    /// OpenSim's `calcForceVelocityMultiplier`: the multiplier at OpenSim's
    /// normalised velocity v/(l₀ v_max) (the same for every v_max), where
    /// [`force`](ForceVelocity::force) takes the crate's v/l₀. A method, as
    /// [`MillardForceVelocity::multiplier`] is, so that the argument's convention
    /// is the name's.
    ///
    /// Within |t| ≤ 9, t = d₂ v/v_max + d₃ (the working range |v| ≤ v_max is
    /// |t| ≤ 8.53), this is OpenSim's formula d₁ ln(t + √(t² + 1)) + d₄ term
    /// for term. Beyond, that formula cancels on the lengthening side
    /// (t → −∞: t + √(t² + 1) → 0; 7e-13 off at t = −64, −∞ from t ≈ −1e8)
    /// and overflows on both (t² from |t| ≈ 1.3e154), so the same asinh is
    /// taken in its stable form (`Float::asinh`; the two differ by 4e-15 at
    /// the switch): finite for every velocity but NaN (beyond ±10³⁰ v_max the
    /// velocity is taken as ±10³⁰ v_max).
    #[inline]
    pub fn multiplier(&self, velocity_over_vmax: T) -> T {
        // (Clamped to ±1e30, where the asinh is within 1e-30 of its limit
        // slope, so that no product overflows: finite for any non-NaN input.)
        let bound = lit::<T>(1e30);
        let t = lit::<T>(D2) * velocity_over_vmax.max(-bound).min(bound) + lit::<T>(D3);
        let asinh = if t.abs() <= lit(9.0) { (t + (t * t + T::one()).sqrt()).ln() } else { t.asinh() };
        lit::<T>(D1) * asinh + lit::<T>(D4)
    }

    /// OpenSim's `calcForceVelocityInverseCurve`: the velocity v/(l₀ v_max) at
    /// which the multiplier is `multiplier`, (sinh((f − d₄)/d₁) − d₃)/d₂.
    #[inline]
    pub fn inverse_multiplier(&self, multiplier: T) -> T {
        ((T::one() / lit::<T>(D1) * (multiplier - lit::<T>(D4))).sinh() - lit::<T>(D3)) / lit::<T>(D2)
    }
}

impl<T: Float> Default for DeGrooteForceVelocity<T> {
    /// OpenSim's default, v_max = 10 l₀/s.
    fn default() -> Self {
        Self { max_contraction_velocity: lit(10.0) }
    }
}

impl<T: Float> ForceVelocity<T> for DeGrooteForceVelocity<T> {
    #[inline]
    fn force(&self, normalized_velocity: T) -> T {
        self.multiplier(normalized_velocity / self.max_contraction_velocity)
    }
}

impl<T: Float> InvertibleForceVelocity<T> for DeGrooteForceVelocity<T> {
    /// `calcForceVelocityInverseCurve` times v_max: defined for every force
    /// (the curve is a scaled asinh), and steep beyond its working range.
    #[inline]
    fn velocity_at(&self, force: T) -> T {
        self.inverse_multiplier(force) * self.max_contraction_velocity
    }
}

/// De Groote et al.'s (2016) normalised tendon force-length curve as OpenSim 4.6 defines it
/// (`calcTendonForceMultiplier`):
///
/// F̃ = c₁ exp(k_T (l̃ − c₂)) − c₃,  l̃ = l_t / l_s,  k_T = ln((1 + c₃)/c₁) / e_T
///
/// with c₁ = c₃ = 0.2, c₂ = 1, and e_T = `tendon_strain_at_one_norm_force` (OpenSim's
/// default 0.049, [`Default`]): zero at the slack length, 1 at strain e_T. Below the slack
/// length it is OpenSim's curve unchanged, slightly negative (tending to −0.2), not zero.
/// [`DeGrooteTendon`] puts it in SI.
///
/// **Domain and range:** l̃ up to about 1 + 390 e_T (then the exponential overflows);
/// 0 at l̃ = 1, 1 at 1 + e_T, tending to −0.2 below slack, increasing. Parameter:
/// e_T in [10⁻⁴, 1].
///
/// # Example
/// ```
/// use musculotendon::{opensim::DeGrooteTendonCurve, tendon::TendonCurve};
/// let curve = DeGrooteTendonCurve::<f64>::default(); // e_T = 0.049
/// assert!(curve.normalized_force(1.0).abs() < 1e-15);
/// assert!((curve.normalized_force(1.049) - 1.0).abs() < 1e-14);
/// assert!((curve.normalized_length_at_force(1.0) - 1.049).abs() < 1e-14);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeGrooteTendonCurve<T> {
    strain_at_one_norm_force: T,
    k_t: T,
}

impl<T: Float> DeGrooteTendonCurve<T> {
    /// The curve with strain e_T at one normalised force (`tendon_strain_at_one_norm_force`).
    ///
    /// # Errors
    /// e_T outside [10⁻⁴, 1]. The force is finite up to a strain of about 390 e_T (19 at
    /// the default 0.049; the exponential overflows beyond).
    pub fn new(strain_at_one_norm_force: T) -> Result<Self> {
        check_parameter("strain_at_one_norm_force", strain_at_one_norm_force, "in [1e-4, 1]", |e| {
            e >= lit(1e-4) && e <= T::one()
        })?;
        Ok(Self::with_strain(strain_at_one_norm_force))
    }

    /// The curve of a strain already checked.
    fn with_strain(strain_at_one_norm_force: T) -> Self {
        let k_t = ((T::one() + lit(C3)) / lit(C1)).ln() / (T::one() + strain_at_one_norm_force - lit(C2));
        Self { strain_at_one_norm_force, k_t }
    }

    /// Strain e_T at one normalised force.
    pub fn strain_at_one_norm_force(&self) -> T {
        self.strain_at_one_norm_force
    }
}

impl<T: Float> Default for DeGrooteTendonCurve<T> {
    /// OpenSim's default, e_T = 0.049.
    fn default() -> Self {
        Self::with_strain(lit(0.049))
    }
}

impl<T: Float> TendonCurve<T> for DeGrooteTendonCurve<T> {
    #[inline]
    fn normalized_force(&self, normalized_length: T) -> T {
        lit::<T>(C1) * (self.k_t * (normalized_length - lit(C2))).exp() - lit(C3)
    }

    /// `calcTendonForceMultiplierDerivative`.
    #[inline]
    fn normalized_stiffness(&self, normalized_length: T) -> T {
        lit::<T>(C1) * self.k_t * (self.k_t * (normalized_length - lit(C2))).exp()
    }

    /// `calcTendonForceLengthInverseCurve`; NaN at or below −0.2.
    #[inline]
    fn normalized_length_at_force(&self, normalized_force: T) -> T {
        (T::one() / lit::<T>(C1) * (normalized_force + lit(C3))).ln() / self.k_t + lit(C2)
    }

    /// `calcTendonForceMultiplierIntegral`: ∫ from the slack length (where the
    /// curve is 0), (c₁/k_T)(e^{k_T(l̃−c₂)} − 1) − c₃ (l̃ − 1).
    fn normalized_energy(&self, normalized_length: T) -> Option<T> {
        let c1 = lit::<T>(C1);
        let grown = (self.k_t * (normalized_length - lit(C2))).exp() - T::one();
        Some(c1 / self.k_t * grown - lit::<T>(C3) * (normalized_length - T::one()))
    }
}

crate::tendon::scaled_tendon!(
    /// The De Groote tendon in SI, F_t = F_max F̃(l_t / l_s), with the curve of
    /// [`DeGrooteTendonCurve`]; its inverse is OpenSim's closed form (NaN at or below
    /// −0.2 F_max).
    ///
    /// # Example
    /// ```
    /// use musculotendon::{Tendon, opensim::{DeGrooteTendon, DeGrooteTendonCurve}};
    /// // OpenSim's curve (e_T = 0.049), l_s = 0.30 m, F_max = 5000 N.
    /// let tendon = DeGrooteTendon::<f64>::opensim(0.30, 5000.0)?;
    /// assert!(tendon.force(0.30).abs() < 1e-9);
    /// assert!((tendon.force(0.30 * 1.049) - 5000.0).abs() < 1e-8);
    /// // Another strain at F_max: the curve says which number is which.
    /// let stiffer = DeGrooteTendon::new(DeGrooteTendonCurve::<f64>::new(0.033)?, 0.30, 5000.0)?;
    /// assert!((stiffer.length_at_force(5000.0) - 0.30 * 1.033).abs() < 1e-12);
    /// # Ok::<(), musculotendon::Error>(())
    /// ```
    ///
    /// Three bare floats, where a swapped slack length (0.3) and strain (0.049) would both
    /// pass the checks, do not build one:
    /// ```compile_fail,E0061
    /// use musculotendon::opensim::DeGrooteTendon;
    /// let tendon = DeGrooteTendon::<f64>::new(0.049, 5000.0, 0.30);
    /// ```
    DeGrooteTendon,
    DeGrooteTendonCurve
);

/// OpenSim's first-order activation dynamics (`MuscleFirstOrderActivationDynamicModel`,
/// the form of Thelen 2003 after Winters 1995):
///
/// da/dt = (u − ã) / τ,  τ = τ_a (0.5 + 1.5 ã) if u > ã, else τ_d / (0.5 + 1.5 ã),
///
/// with ã the activation clamped to [a_min, 1]. As in OpenSim 4.6 the excitation
/// u is not clamped in [`derivative`](ActivationDynamics::derivative).
/// Defaults are OpenSim's: τ_a = 10 ms, τ_d = 40 ms, a_min = 0.01;
/// [`thelen2003`](Self::thelen2003) gives `Thelen2003Muscle`'s 15 ms and 50 ms.
///
/// [`step`](ActivationDynamics::step) integrates the same equation over one
/// step with τ frozen at its start-of-step value (exact for a frozen τ, so it
/// never overshoots), from ã towards u clamped to [a_min, 1], as OpenSim's
/// controllers bound excitations. OpenSim's integrators step the equation with
/// τ updated continuously; the two agree to O(Δt²) per step.
///
/// # Example
/// ```
/// use musculotendon::{Activation, ActivationDynamics, Excitation, opensim::FirstOrderActivation};
/// let dynamics = FirstOrderActivation::<f64>::default();
/// // a = 0.3, u = 0.8: τ = 0.01 (0.5 + 0.45) s.
/// assert!((dynamics.derivative(Activation(0.3), Excitation(0.8)) - 0.5 / 0.0095).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstOrderActivation<T> {
    activation_time_constant: T,
    deactivation_time_constant: T,
    minimum_activation: T,
}

impl<T: Float> FirstOrderActivation<T> {
    /// From τ_a and τ_d (s, > 0) and the minimum activation a_min ∈ [0, 1).
    ///
    /// # Errors
    /// A time constant outside [10⁻⁴, 10] s ([`TIME_CONSTANT_RANGE`](crate::series::TIME_CONSTANT_RANGE)); a_min outside [0, 1).
    pub fn new(
        activation_time_constant: T,
        deactivation_time_constant: T,
        minimum_activation: T,
    ) -> Result<Self> {
        crate::series::check_time_constant("activation_time_constant", activation_time_constant)?;
        crate::series::check_time_constant("deactivation_time_constant", deactivation_time_constant)?;
        check_parameter("minimum_activation", minimum_activation, "in [0, 1)", |a| {
            a >= T::zero() && a < T::one()
        })?;
        Ok(Self { activation_time_constant, deactivation_time_constant, minimum_activation })
    }

    /// `Thelen2003Muscle`'s defaults: τ_a = 15 ms, τ_d = 50 ms, a_min = 0.01.
    pub fn thelen2003() -> Self {
        Self {
            activation_time_constant: lit(0.015),
            deactivation_time_constant: lit(0.05),
            minimum_activation: lit(0.01),
        }
    }

    /// τ_a, in s.
    pub fn activation_time_constant(&self) -> T {
        self.activation_time_constant
    }

    /// τ_d, in s.
    pub fn deactivation_time_constant(&self) -> T {
        self.deactivation_time_constant
    }

    /// a_min.
    pub fn minimum_activation(&self) -> T {
        self.minimum_activation
    }

    #[inline]
    fn clamp(&self, value: T) -> T {
        // OpenSim's clamp: NaN passes through.
        if value < self.minimum_activation {
            self.minimum_activation
        } else if value > T::one() {
            T::one()
        } else {
            value
        }
    }

    #[inline]
    fn time_constant(&self, clamped: T, excitation: T) -> T {
        let factor = lit::<T>(0.5) + lit::<T>(1.5) * clamped;
        if excitation > clamped {
            self.activation_time_constant * factor
        } else {
            self.deactivation_time_constant / factor
        }
    }
}

impl<T: Float> Default for FirstOrderActivation<T> {
    /// OpenSim's defaults: τ_a = 10 ms, τ_d = 40 ms, a_min = 0.01.
    fn default() -> Self {
        Self {
            activation_time_constant: lit(0.01),
            deactivation_time_constant: lit(0.04),
            minimum_activation: lit(0.01),
        }
    }
}

impl<T: Float> ActivationDynamics<T> for FirstOrderActivation<T> {
    #[inline]
    fn derivative(&self, Activation(activation): Activation<T>, Excitation(excitation): Excitation<T>) -> T {
        let a = self.clamp(activation);
        (excitation - a) / self.time_constant(a, excitation)
    }

    #[inline]
    fn step(
        &self,
        Activation(activation): Activation<T>,
        Excitation(excitation): Excitation<T>,
        dt: T,
    ) -> Activation<T> {
        let a = self.clamp(activation);
        let u = self.clamp(excitation);
        let tau = self.time_constant(a, u);
        Activation(u + (a - u) * (-dt / tau).exp())
    }
}

/// The activation dynamics of OpenSim's `DeGrooteFregly2016Muscle` (De Groote
/// et al. 2016, after Raasch et al. 1997), a smooth blend of activation and
/// deactivation rates:
///
/// da/dt = [(f + ½)/(τ_a z) + (½ − f) z/τ_d] (u − a),  z = 0.5 + 1.5 a,  f = ½ tanh(b (u − a))
///
/// with OpenSim's defaults τ_a = 15 ms, τ_d = 60 ms and smoothing b = 0.1
/// (`activation_dynamics_smoothing`; larger b switches more sharply). As in
/// OpenSim, neither a nor u is clamped.
///
/// [`step`](ActivationDynamics::step) integrates the equation over one step
/// with the rate frozen at its start-of-step value (exact for a frozen rate, so
/// it never overshoots u); OpenSim's integrators update it continuously.
///
/// # Example
/// ```
/// use musculotendon::{Activation, ActivationDynamics, Excitation, opensim::DeGrooteActivation};
/// let dynamics = DeGrooteActivation::<f64>::default();
/// assert_eq!(dynamics.derivative(Activation(0.4), Excitation(0.4)), 0.0);
/// assert!(dynamics.derivative(Activation(0.3), Excitation(0.8)) > 0.0 && dynamics.derivative(Activation(0.3), Excitation(0.1)) < 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeGrooteActivation<T> {
    activation_time_constant: T,
    deactivation_time_constant: T,
    smoothing: T,
}

impl<T: Float> DeGrooteActivation<T> {
    /// From τ_a and τ_d (s, > 0) and the smoothing b (≥ 0).
    ///
    /// # Errors
    /// A time constant outside [10⁻⁴, 10] s ([`TIME_CONSTANT_RANGE`](crate::series::TIME_CONSTANT_RANGE)); b negative or not finite.
    pub fn new(activation_time_constant: T, deactivation_time_constant: T, smoothing: T) -> Result<Self> {
        crate::series::check_time_constant("activation_time_constant", activation_time_constant)?;
        crate::series::check_time_constant("deactivation_time_constant", deactivation_time_constant)?;
        check_parameter("smoothing", smoothing, "finite and ≥ 0", |b| b >= T::zero())?;
        Ok(Self { activation_time_constant, deactivation_time_constant, smoothing })
    }

    /// τ_a, in s.
    pub fn activation_time_constant(&self) -> T {
        self.activation_time_constant
    }

    /// τ_d, in s.
    pub fn deactivation_time_constant(&self) -> T {
        self.deactivation_time_constant
    }

    /// The smoothing b of the tanh switch.
    pub fn smoothing(&self) -> T {
        self.smoothing
    }

    /// The rate (1/s) multiplying u − a.
    #[inline]
    fn rate(&self, activation: T, excitation: T) -> T {
        let half = lit::<T>(0.5);
        let z = half + lit::<T>(1.5) * activation;
        let act = T::one() / (self.activation_time_constant * z);
        let deact = z / self.deactivation_time_constant;
        let f = half * (self.smoothing * (excitation - activation)).tanh();
        act * (f + half) + deact * (-f + half)
    }
}

impl<T: Float> Default for DeGrooteActivation<T> {
    /// OpenSim's defaults: τ_a = 15 ms, τ_d = 60 ms, b = 0.1.
    fn default() -> Self {
        Self {
            activation_time_constant: lit(0.015),
            deactivation_time_constant: lit(0.06),
            smoothing: lit(0.1),
        }
    }
}

impl<T: Float> ActivationDynamics<T> for DeGrooteActivation<T> {
    #[inline]
    fn derivative(&self, Activation(activation): Activation<T>, Excitation(excitation): Excitation<T>) -> T {
        self.rate(activation, excitation) * (excitation - activation)
    }

    #[inline]
    fn step(
        &self,
        Activation(activation): Activation<T>,
        Excitation(excitation): Excitation<T>,
        dt: T,
    ) -> Activation<T> {
        let rate = self.rate(activation, excitation);
        Activation(excitation + (activation - excitation) * (-rate * dt).exp())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn key_points_of_the_de_groote_curves() {
        // The points OpenSim's constants were solved for.
        let fl = DeGrooteActiveForceLength::<f64>::default();
        assert_relative_eq!(fl.force(1.0), 1.0, epsilon = 1e-15);
        let fv = DeGrooteForceVelocity::<f64>::default();
        assert_relative_eq!(fv.force(0.0), 1.0, epsilon = 1e-15);
        assert_relative_eq!(fv.force(-10.0), 0.0, epsilon = 1e-15);
        // The inverse undoes the curve.
        for v in [-0.9, -0.3, 0.0, 0.4, 0.95] {
            let fv = DeGrooteForceVelocity::<f64>::default();
            let f = fv.multiplier(v);
            assert_relative_eq!(fv.inverse_multiplier(f), v, epsilon = 1e-13);
        }
        let tendon = DeGrooteTendonCurve::<f64>::default();
        assert_relative_eq!(tendon.normalized_force(1.0), 0.0, epsilon = 1e-16);
        assert_relative_eq!(tendon.normalized_force(1.049), 1.0, epsilon = 1e-14);
        assert_relative_eq!(
            tendon.normalized_length_at_force(0.5),
            1.0 + 0.049 * (3.5f64).ln() / 6f64.ln(),
            epsilon = 1e-14
        );
    }

    #[test]
    fn width_scale_stretches_the_active_curve_about_one() {
        let narrow = DeGrooteActiveForceLength::<f64>::default();
        let wide = DeGrooteActiveForceLength::new(2.0).unwrap();
        for l in [0.5, 0.8, 1.2, 1.4] {
            assert_relative_eq!(wide.force(1.0 + 2.0 * (l - 1.0)), narrow.force(l), max_relative = 1e-14);
        }
        assert!(DeGrooteActiveForceLength::new(0.9f64).is_err());
        assert!(DeGrooteActiveForceLength::new(f64::NAN).is_err());
    }

    #[test]
    fn first_order_activation_step_tends_to_the_excitation() {
        let d = FirstOrderActivation::<f64>::thelen2003();
        let mut a = 0.01;
        for _ in 0..2000 {
            a = d.step(Activation(a), Excitation(0.7), 1e-3).0;
        }
        assert_relative_eq!(a, 0.7, epsilon = 1e-12);
        // One small step agrees with the derivative to first order.
        let da = d.step(Activation(0.3), Excitation(0.8), 1e-6).0 - 0.3;
        assert_relative_eq!(da / 1e-6, d.derivative(Activation(0.3), Excitation(0.8)), max_relative = 1e-4);
        assert!(FirstOrderActivation::new(0.01f64, 0.04, 1.0).is_err());
        assert!(FirstOrderActivation::new(0.0f64, 0.04, 0.0).is_err());
    }
}

crate::persist::serde_via_constructor!(
    DeGrooteActiveForceLength { width_scale: T },
    |s| Record { width_scale: s.width_scale },
    |r| DeGrooteActiveForceLength::new(r.width_scale),
);

crate::persist::serde_via_constructor!(
    DeGrootePassiveForceLength { strain_at_one_norm_force: T },
    |s| Record { strain_at_one_norm_force: s.strain_at_one_norm_force },
    |r| DeGrootePassiveForceLength::new(r.strain_at_one_norm_force),
);

crate::persist::serde_via_constructor!(
    DeGrooteForceVelocity { max_contraction_velocity: T },
    |s| Record { max_contraction_velocity: s.max_contraction_velocity },
    |r| DeGrooteForceVelocity::new(r.max_contraction_velocity),
);

crate::persist::serde_via_constructor!(
    DeGrooteTendonCurve { strain_at_one_norm_force: T },
    |s| Record { strain_at_one_norm_force: s.strain_at_one_norm_force },
    |r| DeGrooteTendonCurve::new(r.strain_at_one_norm_force),
);

crate::persist::serde_via_constructor!(
    FirstOrderActivation {
        activation_time_constant: T,
        deactivation_time_constant: T,
        minimum_activation: T
    },
    |s| Record {
        activation_time_constant: s.activation_time_constant,
        deactivation_time_constant: s.deactivation_time_constant,
        minimum_activation: s.minimum_activation,
    },
    |r| FirstOrderActivation::new(
        r.activation_time_constant,
        r.deactivation_time_constant,
        r.minimum_activation
    ),
);

crate::persist::serde_via_constructor!(
    DeGrooteActivation { activation_time_constant: T, deactivation_time_constant: T, smoothing: T },
    |s| Record {
        activation_time_constant: s.activation_time_constant,
        deactivation_time_constant: s.deactivation_time_constant,
        smoothing: s.smoothing,
    },
    |r| DeGrooteActivation::new(r.activation_time_constant, r.deactivation_time_constant, r.smoothing),
);
