//! The curves of OpenSim's `Millard2012EquilibriumMuscle` (Millard et al.
//! 2013): active and passive force-length, force-velocity (and its inverse)
//! and tendon force-length, each a chain of quintic Bézier corners built as
//! OpenSim 4.6's `SmoothSegmentedFunctionFactory` builds it from the curve's
//! parameters (defaults OpenSim's), extended linearly beyond its ends.
//!
//! The construction (crate-private `bezier`): each curve passes through
//! joints (x, y, dy/dx) placed from its parameters as below, joined by
//! corners of curviness 0.1 + 0.8 c. Values and first derivatives agree with
//! OpenSim's to about 10⁻¹⁴ (`tests/cross_validation.rs`): the Bézier
//! parameter is solved here to the last bit, OpenSim stops at |x(u) − x| ≤
//! 100 ε, a difference in y of at most 100 ε |dy/dx|.

use crate::bezier::{SegmentedCurve, scaled_curviness};
use crate::error::Result;
use crate::force_length::ForceLength;
use crate::force_velocity::{ForceVelocity, InvertibleForceVelocity};
use crate::num::lit;
use crate::series::{check_parameter, check_positive_parameter};
use crate::tendon::TendonCurve;
use num_traits::Float;

/// A parameter's check, with the rule in words as OpenSim states it.
fn require<T: Float>(name: &'static str, value: T, expected: &'static str, ok: bool) -> Result<()> {
    check_parameter(name, value, expected, |v| v.is_finite() && ok)
}

/// The parameters of [`MillardActiveForceLength`] (OpenSim's
/// `ActiveForceLengthCurve` properties; lengths normalised by l₀).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MillardActiveForceLengthParameters<T> {
    /// Where the ascending limb starts (`min_norm_active_fiber_length`, 0.4441).
    pub min_norm_active_fiber_length: T,
    /// Where the steep ascending limb meets the shallow one (`transition_norm_fiber_length`, 0.73).
    pub transition_norm_fiber_length: T,
    /// Where the descending limb ends (`max_norm_active_fiber_length`, 1.8123).
    pub max_norm_active_fiber_length: T,
    /// The slope of the shallow ascending limb (`shallow_ascending_slope`, 0.8616).
    pub shallow_ascending_slope: T,
    /// The curve's value outside its active range (`minimum_value`, 0.1).
    pub minimum_value: T,
}

impl<T: Float> Default for MillardActiveForceLengthParameters<T> {
    /// OpenSim 4.6's defaults.
    fn default() -> Self {
        Self {
            min_norm_active_fiber_length: lit(0.47 - 0.0259),
            transition_norm_fiber_length: lit(0.73),
            max_norm_active_fiber_length: lit(1.8123),
            shallow_ascending_slope: lit(0.8616),
            minimum_value: lit(0.1),
        }
    }
}

/// Millard's active force-length curve (OpenSim `ActiveForceLengthCurve`):
/// five corners of curviness 0.9 through, with x₀ = min, x₁ = transition,
/// x₃ = max length, y_low = the minimum value, k = the shallow slope,
/// δ = 0.05 and x_s = 1 − δ:
///
/// (x₀, y_low, 0), (x₀ + ½(x₁ − x₀), ½y₁, 1.25 y₁/(x₁ − x₀)),
/// (x₁ + ½(x_s − x₁), y₁ + ½(1 − y₁), k), (1, 1, 0),
/// (1 + δ + ½(x₃ − 1 − δ), ½, −1/(x₃ − 1 − 2δ)), (x₃, y_low, 0),
///
/// with y₁ = 1 − k (x_s − x₁); constant y_low outside [x₀, x₃].
///
/// **Domain and range:** any finite l̂; values in [y_low, 1] (y_low = 0.1 by
/// default), 1 only at l̂ = 1; C¹, as every quintic Bézier curve of OpenSim's.
///
/// # Example
/// ```
/// use musculotendon::{ForceLength, opensim::MillardActiveForceLength};
/// let fl = MillardActiveForceLength::<f64>::default();
/// assert!((fl.force(1.0) - 1.0).abs() < 1e-15);
/// assert_eq!(fl.force(0.2), 0.1); // the minimum value, below the active range
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MillardActiveForceLength<T> {
    parameters: MillardActiveForceLengthParameters<T>,
    pub(crate) curve: SegmentedCurve<T, 5>,
}

impl<T: Float> MillardActiveForceLength<T> {
    /// The curve of `parameters`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) where OpenSim's factory refuses them:
    /// unless 0 ≤ min, min + √ε < transition, transition + √ε < 1 and 1 + √ε
    /// < max; a minimum value below 0 or from 1; a shallow slope outside
    /// [0, (1 − minimum)/(1 − transition)); a value not finite.
    pub fn new(parameters: &MillardActiveForceLengthParameters<T>) -> Result<Self> {
        let p = *parameters;
        let (x0, x1, x2, x3) = (
            p.min_norm_active_fiber_length,
            p.transition_norm_fiber_length,
            T::one(),
            p.max_norm_active_fiber_length,
        );
        let gap = T::epsilon().sqrt();
        require("min_norm_active_fiber_length", x0, "≥ 0", x0 >= T::zero())?;
        require("transition_norm_fiber_length", x1, "in (min + √ε, 1 − √ε)", x1 > x0 + gap && x2 > x1 + gap)?;
        require(
            "max_norm_active_fiber_length",
            x3,
            "> 1 + √ε, and at most 10",
            x3 > x2 + gap && x3 <= lit(10.0),
        )?;
        let y_low = p.minimum_value;
        require("minimum_value", y_low, "in [0, 1)", y_low >= T::zero() && y_low < T::one())?;
        let k = p.shallow_ascending_slope;
        require(
            "shallow_ascending_slope",
            k,
            "in [0, (1 − minimum_value)/(1 − transition_norm_fiber_length))",
            k >= T::zero() && k < (T::one() - y_low) / (x2 - x1),
        )?;
        let half = lit::<T>(0.5);
        let delta = lit::<T>(0.05) * x2;
        let xs = x2 - delta;
        let y1 = T::one() - k * (xs - x1);
        let joint01 = [x0 + half * (x1 - x0), half * y1, lit::<T>(1.25) * y1 / (x1 - x0)];
        let joint1s = [x1 + half * (xs - x1), y1 + half * (T::one() - y1), k];
        let joint23 =
            [(x2 + delta) + half * (x3 - (x2 + delta)), half, -T::one() / ((x3 - delta) - (x2 + delta))];
        let points = [
            [x0, y_low, T::zero()],
            joint01,
            joint1s,
            [x2, T::one(), T::zero()],
            joint23,
            [x3, y_low, T::zero()],
        ];
        let c = scaled_curviness(T::one());
        let curve = SegmentedCurve::through("active force-length parameters", &points, &[c; 5])?;
        Ok(Self { parameters: p, curve })
    }

    /// The parameters.
    pub fn parameters(&self) -> &MillardActiveForceLengthParameters<T> {
        &self.parameters
    }

    /// dF̂/dl̂ at normalised length `normalized_length`.
    #[inline]
    pub fn derivative(&self, normalized_length: T) -> T {
        self.curve.value_and_derivative(normalized_length).1
    }

    /// (F̂, dF̂/dl̂) at once.
    #[inline]
    pub fn value_and_derivative(&self, normalized_length: T) -> (T, T) {
        self.curve.value_and_derivative(normalized_length)
    }
}

impl<T: Float> Default for MillardActiveForceLength<T> {
    /// OpenSim's default curve.
    fn default() -> Self {
        Self::new(&MillardActiveForceLengthParameters::default()).expect("OpenSim's defaults build")
    }
}

impl<T: Float> ForceLength<T> for MillardActiveForceLength<T> {
    #[inline]
    fn force(&self, normalized_length: T) -> T {
        self.curve.value(normalized_length)
    }
}

/// The shape of [`MillardFiberForceLength`] beyond its strains (OpenSim's
/// optional properties, which must be given all together or not at all).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MillardPassiveShape<T> {
    /// Slope at the end of the toe (`stiffness_at_low_force`; OpenSim computes 0.2).
    pub stiffness_at_low_force: T,
    /// Slope at one normalised force (`stiffness_at_one_norm_force`; OpenSim computes 2/(e₁ − e₀)).
    pub stiffness_at_one_norm_force: T,
    /// Curviness in [0, 1] (`curviness`; OpenSim computes 0.75).
    pub curviness: T,
}

/// The parameters of [`MillardFiberForceLength`] (OpenSim's `FiberForceLengthCurve`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MillardFiberForceLengthParameters<T> {
    /// Strain e₀ at which the passive force starts (`strain_at_zero_force`, 0).
    pub strain_at_zero_force: T,
    /// Strain e₁ at one normalised force (`strain_at_one_norm_force`, 0.7).
    pub strain_at_one_norm_force: T,
    /// The shape; `None` for OpenSim's (computed from the strains).
    pub shape: Option<MillardPassiveShape<T>>,
}

impl<T: Float> Default for MillardFiberForceLengthParameters<T> {
    /// OpenSim 4.6's defaults.
    fn default() -> Self {
        Self { strain_at_zero_force: T::zero(), strain_at_one_norm_force: lit(0.7), shape: None }
    }
}

/// Millard's passive fibre force-length curve (OpenSim `FiberForceLengthCurve`):
/// two corners through (1 + e₀, 0, 0), (x_low, k_low (x_low − x_foot), k_low)
/// and (1 + e₁, 1, k_iso), with Δ = min(0.1/k_iso, 0.1 (e₁ − e₀)), x_low =
/// 1 + e₀ + Δ and x_foot = 1 + e₀ + ½Δ; 0 below 1 + e₀, linear with slope k_iso
/// beyond 1 + e₁.
///
/// **Domain and range:** any finite l̂; values ≥ 0, non-decreasing, 0 up to
/// 1 + e₀ and 1 at 1 + e₁ (1.7 by default), unbounded beyond.
///
/// # Example
/// ```
/// use musculotendon::{ForceLength, opensim::MillardFiberForceLength};
/// let fp = MillardFiberForceLength::<f64>::default();
/// assert_eq!(fp.force(0.9), 0.0);
/// assert!((fp.force(1.7) - 1.0).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MillardFiberForceLength<T> {
    parameters: MillardFiberForceLengthParameters<T>,
    shape: MillardPassiveShape<T>,
    pub(crate) curve: SegmentedCurve<T, 2>,
}

impl<T: Float> MillardFiberForceLength<T> {
    /// The curve of `parameters`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) where OpenSim's factory refuses them: e₁ ≤
    /// e₀; k_iso ≤ 1/(e₁ − e₀); k_low outside (0, 1/(e₁ − e₀)); a curviness
    /// outside [0, 1]; strains outside (−1, 10); a value not finite.
    pub fn new(parameters: &MillardFiberForceLengthParameters<T>) -> Result<Self> {
        let p = *parameters;
        let (e0, e1) = (p.strain_at_zero_force, p.strain_at_one_norm_force);
        let ten = lit::<T>(10.0);
        require("strain_at_zero_force", e0, "in (−1, 10)", e0 > -T::one() && e0 < ten)?;
        require("strain_at_one_norm_force", e1, "> strain_at_zero_force, and below 10", e1 > e0 && e1 < ten)?;
        let span = e1 - e0;
        let shape = p.shape.unwrap_or(MillardPassiveShape {
            stiffness_at_low_force: lit(0.2),
            stiffness_at_one_norm_force: lit::<T>(2.0) / span,
            curviness: lit(0.75),
        });
        let (k_low, k_iso, curviness) =
            (shape.stiffness_at_low_force, shape.stiffness_at_one_norm_force, shape.curviness);
        require(
            "stiffness_at_one_norm_force",
            k_iso,
            "> 1/(e₁ − e₀), and at most 10⁶",
            k_iso > T::one() / span && k_iso <= lit(1e6),
        )?;
        require(
            "stiffness_at_low_force",
            k_low,
            "in (0, 1/(e₁ − e₀))",
            k_low > T::zero() && k_low < T::one() / span,
        )?;
        require("curviness", curviness, "in [0, 1]", curviness >= T::zero() && curviness <= T::one())?;
        let (x_zero, x_iso) = (T::one() + e0, T::one() + e1);
        let delta = (lit::<T>(0.1) / k_iso).min(lit::<T>(0.1) * (x_iso - x_zero));
        let x_low = x_zero + delta;
        let x_foot = x_zero + lit::<T>(0.5) * (x_low - x_zero);
        let points = [
            [x_zero, T::zero(), T::zero()],
            [x_low, k_low * (x_low - x_foot), k_low],
            [x_iso, T::one(), k_iso],
        ];
        let c = scaled_curviness(curviness);
        let curve = SegmentedCurve::through("passive force-length parameters", &points, &[c; 2])?;
        Ok(Self { parameters: p, shape, curve })
    }

    /// The parameters as given.
    pub fn parameters(&self) -> &MillardFiberForceLengthParameters<T> {
        &self.parameters
    }

    /// The shape in use (given, or OpenSim's computed one).
    pub fn shape(&self) -> &MillardPassiveShape<T> {
        &self.shape
    }

    /// dF̂/dl̂ at normalised length `normalized_length`.
    #[inline]
    pub fn derivative(&self, normalized_length: T) -> T {
        self.curve.value_and_derivative(normalized_length).1
    }

    /// (F̂, dF̂/dl̂) at once.
    #[inline]
    pub fn value_and_derivative(&self, normalized_length: T) -> (T, T) {
        self.curve.value_and_derivative(normalized_length)
    }
}

impl<T: Float> Default for MillardFiberForceLength<T> {
    /// OpenSim's default curve.
    fn default() -> Self {
        Self::new(&MillardFiberForceLengthParameters::default()).expect("OpenSim's defaults build")
    }
}

impl<T: Float> ForceLength<T> for MillardFiberForceLength<T> {
    #[inline]
    fn force(&self, normalized_length: T) -> T {
        self.curve.value(normalized_length)
    }
}

/// The parameters of [`MillardForceVelocity`] (OpenSim's `ForceVelocityCurve`
/// properties, and the muscle's `max_contraction_velocity`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MillardForceVelocityParameters<T> {
    /// Slope at −v_max (`concentric_slope_at_vmax`, 0).
    pub concentric_slope_at_vmax: T,
    /// Slope at −0.9 v_max (`concentric_slope_near_vmax`, 0.25).
    pub concentric_slope_near_vmax: T,
    /// Slope at zero velocity (`isometric_slope`, 5).
    pub isometric_slope: T,
    /// Slope at v_max (`eccentric_slope_at_vmax`, 0).
    pub eccentric_slope_at_vmax: T,
    /// Slope at 0.9 v_max (`eccentric_slope_near_vmax`, 0.15).
    pub eccentric_slope_near_vmax: T,
    /// The force at v_max (`max_eccentric_velocity_force_multiplier`, 1.4).
    pub max_eccentric_velocity_force_multiplier: T,
    /// Curviness of the concentric side (`concentric_curviness`, 0.6).
    pub concentric_curviness: T,
    /// Curviness of the eccentric side (`eccentric_curviness`, 0.9).
    pub eccentric_curviness: T,
    /// v_max in l₀/s (the muscle's `max_contraction_velocity`, 10).
    pub max_contraction_velocity: T,
}

impl<T: Float> Default for MillardForceVelocityParameters<T> {
    /// OpenSim 4.6's defaults.
    fn default() -> Self {
        Self {
            concentric_slope_at_vmax: T::zero(),
            concentric_slope_near_vmax: lit(0.25),
            isometric_slope: lit(5.0),
            eccentric_slope_at_vmax: T::zero(),
            eccentric_slope_near_vmax: lit(0.15),
            max_eccentric_velocity_force_multiplier: lit(1.4),
            concentric_curviness: lit(0.6),
            eccentric_curviness: lit(0.9),
            max_contraction_velocity: lit(10.0),
        }
    }
}

/// Millard's force-velocity curve (OpenSim `ForceVelocityCurve`), in OpenSim's
/// argument x = v̂ / v_max: four corners through (−1, 0, k_c), (−0.9, y_c,
/// k_nc), (0, 1, k_iso), (0.9, y_e, k_ne), (1, f_e, k_e), with y_c = 0.05 (k_nc +
/// k_c) and y_e = f_e − 0.05 (k_ne + k_e), the concentric two of the concentric
/// curviness, the eccentric two of the eccentric one; linear beyond ±1 with
/// the end slopes. [`force`](ForceVelocity::force) takes v̂ in l₀/s
/// (shortening negative) and divides by v_max.
///
/// **Domain and range:** any finite v̂; non-decreasing, 0 at −v_max, 1 at rest
/// and f_e (1.4 by default) at v_max; beyond ±v_max linear with the end slopes
/// (0 by default, so constant).
///
/// Its inverse ([`InvertibleForceVelocity::velocity_at`]) is the same curve
/// read from y to x (OpenSim's `ForceVelocityInverseCurve` is built from the
/// same control points with the axes swapped); it needs the end slopes
/// non-zero beyond the curve's range (NaN there otherwise).
///
/// # Example
/// ```
/// use musculotendon::{ForceVelocity, opensim::MillardForceVelocity};
/// let fv = MillardForceVelocity::<f64>::default();
/// assert!((fv.force(0.0) - 1.0).abs() < 1e-15);
/// assert!(fv.force(-10.0).abs() < 1e-15); // at −v_max
/// assert!((fv.force(10.0) - 1.4).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MillardForceVelocity<T> {
    parameters: MillardForceVelocityParameters<T>,
    inverse_max_velocity: T,
    pub(crate) curve: SegmentedCurve<T, 4>,
}

impl<T: Float> MillardForceVelocity<T> {
    /// The curve of `parameters`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) where OpenSim's factory refuses them: f_e ≤
    /// 1; k_c outside [0, 1); k_nc outside (k_c, 1]; k_iso ≤ 1; k_e outside [0,
    /// f_e − 1); k_ne outside [k_e, f_e − 1); a curviness outside [0, 1]; v_max
    /// not a positive normal float; f_e above 10 or k_iso above 10⁶; a value
    /// not finite.
    pub fn new(parameters: &MillardForceVelocityParameters<T>) -> Result<Self> {
        let p = *parameters;
        let (k_c, k_nc, k_iso) =
            (p.concentric_slope_at_vmax, p.concentric_slope_near_vmax, p.isometric_slope);
        let (k_e, k_ne, f_e) = (
            p.eccentric_slope_at_vmax,
            p.eccentric_slope_near_vmax,
            p.max_eccentric_velocity_force_multiplier,
        );
        require(
            "max_eccentric_velocity_force_multiplier",
            f_e,
            "in (1, 10]",
            f_e > T::one() && f_e <= lit(10.0),
        )?;
        require("concentric_slope_at_vmax", k_c, "in [0, 1)", k_c >= T::zero() && k_c < T::one())?;
        require(
            "concentric_slope_near_vmax",
            k_nc,
            "in (concentric_slope_at_vmax, 1]",
            k_nc > k_c && k_nc <= T::one(),
        )?;
        require("isometric_slope", k_iso, "in (1, 10⁶]", k_iso > T::one() && k_iso <= lit(1e6))?;
        let room = f_e - T::one();
        require(
            "eccentric_slope_at_vmax",
            k_e,
            "in [0, max_eccentric_velocity_force_multiplier − 1)",
            k_e >= T::zero() && k_e < room,
        )?;
        require(
            "eccentric_slope_near_vmax",
            k_ne,
            "in [eccentric_slope_at_vmax, max_eccentric_velocity_force_multiplier − 1)",
            k_ne >= k_e && k_ne < room,
        )?;
        for (name, c) in
            [("concentric_curviness", p.concentric_curviness), ("eccentric_curviness", p.eccentric_curviness)]
        {
            require(name, c, "in [0, 1]", c >= T::zero() && c <= T::one())?;
        }
        check_positive_parameter("max_contraction_velocity", p.max_contraction_velocity)?;
        let (half, near) = (lit::<T>(0.5), lit::<T>(0.9));
        let y_near_c = half * k_nc * (T::one() - near) + half * k_c * (T::one() - near);
        let y_near_e = f_e - half * k_ne * (T::one() - near) - half * k_e * (T::one() - near);
        let points = [
            [-T::one(), T::zero(), k_c],
            [-near, y_near_c, k_nc],
            [T::zero(), T::one(), k_iso],
            [near, y_near_e, k_ne],
            [T::one(), f_e, k_e],
        ];
        let (c_c, c_e) = (scaled_curviness(p.concentric_curviness), scaled_curviness(p.eccentric_curviness));
        let curve = SegmentedCurve::through("force-velocity parameters", &points, &[c_c, c_c, c_e, c_e])?;
        Ok(Self { parameters: p, inverse_max_velocity: T::one() / p.max_contraction_velocity, curve })
    }

    /// The parameters.
    pub fn parameters(&self) -> &MillardForceVelocityParameters<T> {
        &self.parameters
    }

    /// OpenSim's curve at its own argument x = v̂ / v_max (`ForceVelocityCurve::calcValue`).
    #[inline]
    pub fn multiplier(&self, normalized_velocity_over_vmax: T) -> T {
        self.curve.value(normalized_velocity_over_vmax)
    }

    /// The multiplier and its derivative d/dx at x = v̂ / v_max.
    #[inline]
    pub fn multiplier_and_derivative(&self, normalized_velocity_over_vmax: T) -> (T, T) {
        self.curve.value_and_derivative(normalized_velocity_over_vmax)
    }

    /// x = v̂ / v_max at which the multiplier is `force` (`ForceVelocityInverseCurve::calcValue`).
    #[inline]
    pub fn inverse_multiplier(&self, force: T) -> T {
        self.curve.inverse(force)
    }
}

impl<T: Float> Default for MillardForceVelocity<T> {
    /// OpenSim's default curve, v_max = 10 l₀/s.
    fn default() -> Self {
        Self::new(&MillardForceVelocityParameters::default()).expect("OpenSim's defaults build")
    }
}

impl<T: Float> ForceVelocity<T> for MillardForceVelocity<T> {
    #[inline]
    fn force(&self, normalized_velocity: T) -> T {
        self.curve.value(normalized_velocity * self.inverse_max_velocity)
    }
}

impl<T: Float> InvertibleForceVelocity<T> for MillardForceVelocity<T> {
    #[inline]
    fn velocity_at(&self, force: T) -> T {
        self.curve.inverse(force) * self.parameters.max_contraction_velocity
    }
}

/// The shape of [`MillardTendonCurve`] beyond its strain (OpenSim's optional
/// properties, given all together or not at all).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MillardTendonShape<T> {
    /// Slope at one normalised force (`stiffness_at_one_norm_force`; OpenSim computes 1.375/e_iso).
    pub stiffness_at_one_norm_force: T,
    /// Normalised force where the toe ends (`norm_force_at_toe_end`; OpenSim's 2/3).
    pub norm_force_at_toe_end: T,
    /// Curviness in [0, 1] (`curviness`; OpenSim's 0.5).
    pub curviness: T,
}

/// The parameters of [`MillardTendonCurve`] (OpenSim's `TendonForceLengthCurve`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MillardTendonParameters<T> {
    /// Strain at one normalised force (`strain_at_one_norm_force`, 0.049).
    pub strain_at_one_norm_force: T,
    /// The shape; `None` for OpenSim's (computed from the strain).
    pub shape: Option<MillardTendonShape<T>>,
}

impl<T: Float> Default for MillardTendonParameters<T> {
    /// OpenSim 4.6's defaults.
    fn default() -> Self {
        Self { strain_at_one_norm_force: lit(0.049), shape: None }
    }
}

/// Millard's tendon force-length curve (OpenSim `TendonForceLengthCurve`), in
/// the normalised length l̃ = l_t/l_s: two corners through (1, 0, 0), the toe's
/// control joint and (x_toe, f_toe, k_iso), with x_toe = 1 + e_iso − (1 −
/// f_toe)/k_iso, the foot x_f = 1 + (x_toe − 1)/10, the toe's midpoint x_m =
/// 1 + e_iso − (1 − ½f_toe)/k_iso with slope k_m = ½f_toe/(x_m − x_f), and the
/// control joint (x_f + ½(x_m − x_f), k_m · ½(x_m − x_f), k_m); 0 below slack,
/// linear with slope k_iso beyond the toe. [`MillardTendon`] puts it in SI.
///
/// **Domain and range:** any finite l̃; values ≥ 0, non-decreasing, 0 up to
/// slack (l̃ = 1) and 1 at l̃ = 1 + e_iso (1.049 by default), unbounded beyond.
///
/// # Example
/// ```
/// use musculotendon::{TendonCurve, opensim::MillardTendonCurve};
/// let curve = MillardTendonCurve::<f64>::default();
/// assert_eq!(curve.normalized_force(0.99), 0.0);
/// assert!((curve.normalized_force(1.049) - 1.0).abs() < 1e-14);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MillardTendonCurve<T> {
    parameters: MillardTendonParameters<T>,
    shape: MillardTendonShape<T>,
    pub(crate) curve: SegmentedCurve<T, 2>,
}

impl<T: Float> MillardTendonCurve<T> {
    /// The curve of `parameters`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) where OpenSim's factory refuses them: e_iso
    /// outside (0, 1]; f_toe outside (0, 1); k_iso ≤ 1/e_iso or above 10⁶; a
    /// curviness outside [0, 1]; a value not finite.
    pub fn new(parameters: &MillardTendonParameters<T>) -> Result<Self> {
        let p = *parameters;
        let e_iso = p.strain_at_one_norm_force;
        require("strain_at_one_norm_force", e_iso, "in (0, 1]", e_iso > T::zero() && e_iso <= T::one())?;
        let shape = p.shape.unwrap_or(MillardTendonShape {
            stiffness_at_one_norm_force: lit::<T>(1.375) / e_iso,
            norm_force_at_toe_end: lit(2.0 / 3.0),
            curviness: lit(0.5),
        });
        let (k_iso, f_toe, curviness) =
            (shape.stiffness_at_one_norm_force, shape.norm_force_at_toe_end, shape.curviness);
        require("norm_force_at_toe_end", f_toe, "in (0, 1)", f_toe > T::zero() && f_toe < T::one())?;
        require(
            "stiffness_at_one_norm_force",
            k_iso,
            "> 1/strain_at_one_norm_force, and at most 10⁶",
            k_iso > T::one() / e_iso && k_iso <= lit(1e6),
        )?;
        require("curviness", curviness, "in [0, 1]", curviness >= T::zero() && curviness <= T::one())?;
        let half = lit::<T>(0.5);
        let x_iso = T::one() + e_iso;
        let x_toe = (f_toe - T::one()) / k_iso + x_iso;
        let x_foot = T::one() + (x_toe - T::one()) / lit(10.0);
        let x_mid = (half * f_toe - T::one()) / k_iso + x_iso;
        let k_mid = half * f_toe / (x_mid - x_foot);
        let x_ctrl = x_foot + half * (x_mid - x_foot);
        let points = [
            [T::one(), T::zero(), T::zero()],
            [x_ctrl, k_mid * (x_ctrl - x_foot), k_mid],
            [x_toe, f_toe, k_iso],
        ];
        let c = scaled_curviness(curviness);
        let curve = SegmentedCurve::through("tendon force-length parameters", &points, &[c; 2])?;
        Ok(Self { parameters: p, shape, curve })
    }

    /// The parameters as given.
    pub fn parameters(&self) -> &MillardTendonParameters<T> {
        &self.parameters
    }

    /// The shape in use (given, or OpenSim's computed one).
    pub fn shape(&self) -> &MillardTendonShape<T> {
        &self.shape
    }
}

impl<T: Float> TendonCurve<T> for MillardTendonCurve<T> {
    /// `TendonForceLengthCurve::calcValue`.
    #[inline]
    fn normalized_force(&self, normalized_length: T) -> T {
        self.curve.value(normalized_length)
    }

    /// `TendonForceLengthCurve::calcDerivative`.
    #[inline]
    fn normalized_stiffness(&self, normalized_length: T) -> T {
        self.curve.value_and_derivative(normalized_length).1
    }

    #[inline]
    fn normalized_force_and_stiffness(&self, normalized_length: T) -> (T, T) {
        self.curve.value_and_derivative(normalized_length)
    }

    /// The curve read from force to length (1, the slack length, at 0; NaN below 0).
    #[inline]
    fn normalized_length_at_force(&self, normalized_force: T) -> T {
        if normalized_force < T::zero() { T::nan() } else { self.curve.inverse(normalized_force) }
    }
}

impl<T: Float> Default for MillardTendonCurve<T> {
    /// OpenSim's default curve.
    fn default() -> Self {
        Self::new(&MillardTendonParameters::default()).expect("OpenSim's defaults build")
    }
}

crate::tendon::scaled_tendon!(
    /// A tendon with Millard's curve, in SI: F_t = F_max f(l_t / l_s).
    ///
    /// # Example
    /// ```
    /// use musculotendon::{Tendon, opensim::{MillardTendon, MillardTendonCurve}};
    /// let tendon = MillardTendon::new(MillardTendonCurve::default(), 0.3f64, 1000.0)?; // curve, l_s (m), F_max (N)
    /// assert_eq!(tendon.force(0.3), 0.0);
    /// assert!((tendon.force(0.3 * 1.049) - 1000.0).abs() < 1e-10);
    /// assert!((tendon.length_at_force(1000.0) - 0.3 * 1.049).abs() < 1e-13);
    /// assert_eq!(MillardTendon::opensim(0.3, 1000.0)?, tendon);
    /// # Ok::<(), musculotendon::Error>(())
    /// ```
    MillardTendon,
    MillardTendonCurve
);

/// The smallest fibre damping OpenSim's `Millard2012EquilibriumMuscle` treats
/// as damped (`MIN_NONZERO_DAMPING_COEFFICIENT`); below it, the classic Hill
/// model without damping.
pub const MILLARD_MIN_DAMPING: f64 = 0.001;

/// `Millard2012EquilibriumMuscle`'s fibre as a fascicle force model:
///
/// F̂ = ã F̂_a(l̂) F̂_v(v̂) + F̂_p(l̂) + β v̂/v_max,
///
/// with Millard's curves, the fibre damping β (`fiber_damping`) and the
/// activation clamped to ã ∈ [a_min, 1] as OpenSim clamps it. With β = 0 it
/// is a [`OneElementMuscle`](crate::muscle::OneElementMuscle) of the same
/// curves (and the activation clamp).
///
/// [`opensim`](Self::opensim) and [`adjusted`](Self::adjusted) apply the
/// changes OpenSim 4.6 makes to the curves when it builds the muscle: damped
/// (β ≥ [`MILLARD_MIN_DAMPING`]), the active curve's minimum value becomes 0 and
/// the force-velocity curve's slopes at ±v_max become 0; classic (β below it),
/// the minimum value is raised to at least 0.1, the slopes at ±v_max to at
/// least half the slopes near them, and a_min must be at least 0.01.
///
/// # Example
/// ```
/// use musculotendon::muscle::{FascicleForce, MuscleParameters};
/// use musculotendon::opensim::MillardFiber;
/// let fiber = MillardFiber::opensim(MuscleParameters::from_optimal_fiber_length(1000.0f64, 0.1)?, 0.1)?;
/// // Isometric at l₀ and full activation: F_max (no passive force at l₀).
/// assert!((fiber.normalized_fascicle_force(1.0, 0.0, 1.0) - 1.0).abs() < 1e-15);
/// // Damping adds β v̂/v_max: 0.1 × 0.5 at half of v_max lengthening (a = 0 is clamped to 0.01).
/// let fv = fiber.force_velocity().multiplier(0.5);
/// assert!((fiber.normalized_fascicle_force(1.0, 5.0, 0.0) - (0.01 * fv + 0.05)).abs() < 1e-15);
/// # Ok::<(), musculotendon::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MillardFiber<T> {
    parameters: crate::muscle::MuscleParameters<T>,
    active_force_length: MillardActiveForceLength<T>,
    passive_force_length: MillardFiberForceLength<T>,
    force_velocity: MillardForceVelocity<T>,
    damping: T,
    minimum_activation: T,
}

impl<T: Float> MillardFiber<T> {
    /// The fibre of F_max and l₀ (`parameters`) with these curves, damping β
    /// and minimum activation a_min, as given (no adjustment).
    ///
    /// # Errors
    /// β outside [0, 10]; a_min outside [0, 1).
    pub fn new(
        parameters: crate::muscle::MuscleParameters<T>,
        active_force_length: MillardActiveForceLength<T>,
        passive_force_length: MillardFiberForceLength<T>,
        force_velocity: MillardForceVelocity<T>,
        damping: T,
        minimum_activation: T,
    ) -> Result<Self> {
        check_parameter("fiber_damping", damping, "in [0, 10]", |b| b >= T::zero() && b <= lit(10.0))?;
        check_parameter("minimum_activation", minimum_activation, "in [0, 1)", |a| {
            a >= T::zero() && a < T::one()
        })?;
        Ok(Self {
            parameters,
            active_force_length,
            passive_force_length,
            force_velocity,
            damping,
            minimum_activation,
        })
    }

    /// The fibre OpenSim builds from these curve parameters, damping β and
    /// minimum activation a_min (see the type's doc for the adjustments).
    ///
    /// # Errors
    /// As [`new`](Self::new) and the curves' constructors; a_min below 0.01
    /// without damping (OpenSim's condition: the classic model is singular at
    /// a = 0).
    pub fn adjusted(
        parameters: crate::muscle::MuscleParameters<T>,
        active_force_length: &MillardActiveForceLengthParameters<T>,
        passive_force_length: &MillardFiberForceLengthParameters<T>,
        force_velocity: &MillardForceVelocityParameters<T>,
        damping: T,
        minimum_activation: T,
    ) -> Result<Self> {
        let (mut active, mut velocity) = (*active_force_length, *force_velocity);
        if damping >= lit(MILLARD_MIN_DAMPING) {
            active.minimum_value = T::zero();
            velocity.concentric_slope_at_vmax = T::zero();
            velocity.eccentric_slope_at_vmax = T::zero();
        } else {
            check_parameter(
                "minimum_activation",
                minimum_activation,
                "at least 0.01 without fibre damping",
                |a| a >= lit(0.01),
            )?;
            active.minimum_value = active.minimum_value.max(lit(0.1));
            let half = lit::<T>(0.5);
            velocity.concentric_slope_at_vmax =
                velocity.concentric_slope_at_vmax.max(half * velocity.concentric_slope_near_vmax);
            velocity.eccentric_slope_at_vmax =
                velocity.eccentric_slope_at_vmax.max(half * velocity.eccentric_slope_near_vmax);
        }
        Self::new(
            parameters,
            MillardActiveForceLength::new(&active)?,
            MillardFiberForceLength::new(passive_force_length)?,
            MillardForceVelocity::new(&velocity)?,
            damping,
            minimum_activation,
        )
    }

    /// OpenSim's default curves with damping β (OpenSim's default 0.1) and
    /// a_min = 0.01, adjusted as OpenSim adjusts them.
    ///
    /// # Errors
    /// β outside [0, 10].
    pub fn opensim(parameters: crate::muscle::MuscleParameters<T>, damping: T) -> Result<Self> {
        Self::adjusted(
            parameters,
            &MillardActiveForceLengthParameters::default(),
            &MillardFiberForceLengthParameters::default(),
            &MillardForceVelocityParameters::default(),
            damping,
            lit(0.01),
        )
    }

    /// The active curve in use.
    pub fn active_force_length(&self) -> &MillardActiveForceLength<T> {
        &self.active_force_length
    }

    /// The passive curve.
    pub fn passive_force_length(&self) -> &MillardFiberForceLength<T> {
        &self.passive_force_length
    }

    /// The force-velocity curve in use.
    pub fn force_velocity(&self) -> &MillardForceVelocity<T> {
        &self.force_velocity
    }

    /// β.
    pub fn damping(&self) -> T {
        self.damping
    }

    /// a_min.
    pub fn minimum_activation(&self) -> T {
        self.minimum_activation
    }

    /// The normalised fibre velocity v̂ (l₀/s) at which the fibre at
    /// normalised length `normalized_length` and activation `activation`
    /// carries normalised fibre force `normalized_fiber_force` (OpenSim's
    /// `calcFiberVelocityInfo`): without damping the force-velocity curve's
    /// inverse at (F̂ − F̂_p)/(ã F̂_a); with damping the root of ã F̂_a F̂_v(x) +
    /// β x = F̂ − F̂_p, x = v̂/v_max, by the crate's bracketed root finder
    /// (OpenSim's Newton iteration stops at a force error of 10⁻¹⁰ F_max). NaN
    /// where no velocity carries the force (without damping, beyond the
    /// curve's range).
    pub fn velocity_carrying(&self, normalized_length: T, normalized_fiber_force: T, activation: T) -> T {
        let a = activation.max(self.minimum_activation).min(T::one());
        let (fal, _) = self.active_force_length.value_and_derivative(normalized_length);
        let target = normalized_fiber_force - self.passive_force_length.force(normalized_length);
        let v_max = self.force_velocity.parameters().max_contraction_velocity;
        if self.damping < lit(MILLARD_MIN_DAMPING) {
            return self.force_velocity.inverse_multiplier(target / (a * fal)) * v_max;
        }
        let beta = self.damping;
        let residual = |x: T| a * fal * self.force_velocity.multiplier(x) + beta * x - target;
        // OpenSim's start: the undamped velocity, within ±1.
        let start = self.force_velocity.inverse_multiplier(target / (a * fal)).max(-T::one()).min(T::one());
        let start = if start.is_finite() { start } else { T::zero() };
        let search = crate::roots::Search { step: lit(0.05), ..crate::roots::Search::new(start) };
        crate::roots::find_root(residual, &search, &crate::roots::SolverSettings::default(), |_, _, _| false)
            .map_or(T::nan(), |root| root.x * v_max)
    }
}

impl<T: Float> crate::muscle::Scaled<T> for MillardFiber<T> {
    #[inline]
    fn parameters(&self) -> &crate::muscle::MuscleParameters<T> {
        &self.parameters
    }
}

impl<T: Float> crate::muscle::FascicleForce<T> for MillardFiber<T> {
    #[inline]
    fn normalized_fascicle_force(&self, normalized_length: T, normalized_velocity: T, activation: T) -> T {
        let a = activation.max(self.minimum_activation).min(T::one());
        a * self.active_force_length.force(normalized_length) * self.force_velocity.force(normalized_velocity)
            + self.passive_force_length.force(normalized_length)
            + self.damping * normalized_velocity * self.force_velocity.inverse_max_velocity
    }

    fn force_parts(
        &self,
        normalized_length: T,
        normalized_velocity: T,
        activation: T,
    ) -> Option<crate::muscle::FiberForceParts<T>> {
        Some(crate::muscle::FiberForceParts {
            activation: activation.max(self.minimum_activation).min(T::one()),
            active_force_length_multiplier: self.active_force_length.force(normalized_length),
            force_velocity_multiplier: self.force_velocity.force(normalized_velocity),
            passive_force_multiplier: self.passive_force_length.force(normalized_length),
            damping: self.damping * normalized_velocity * self.force_velocity.inverse_max_velocity,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;
    use crate::tendon::Tendon;
    use approx::assert_relative_eq;

    /// The documented points of each default curve: the joints' values, and
    /// zero or constant beyond the ends.
    #[test]
    fn default_curves_pass_through_their_joints() {
        let fl = MillardActiveForceLength::<f64>::default();
        assert_relative_eq!(fl.force(1.0), 1.0, epsilon = 1e-15);
        assert_relative_eq!(fl.derivative(1.0), 0.0, epsilon = 1e-12);
        assert_eq!(fl.force(0.4441), 0.1);
        assert_relative_eq!(fl.force(1.8123), 0.1, epsilon = 1e-15);
        assert_eq!(fl.force(2.5), 0.1);
        // The shallow limb's joint: x = 0.73 + 0.5 (0.95 − 0.73), y = y₁ + ½(1 − y₁).
        let y1 = 1.0 - 0.8616 * (0.95 - 0.73);
        assert_relative_eq!(fl.force(0.73 + 0.5 * 0.22), y1 + 0.5 * (1.0 - y1), epsilon = 1e-15);
        let fp = MillardFiberForceLength::<f64>::default();
        assert_eq!(fp.force(1.0), 0.0);
        assert_relative_eq!(fp.force(1.7), 1.0, epsilon = 1e-15);
        assert_relative_eq!(fp.derivative(1.7), 2.0 / 0.7, max_relative = 1e-12);
        assert_relative_eq!(fp.force(1.8), 1.0 + 0.1 * 2.0 / 0.7, epsilon = 1e-14);
        let fv = MillardForceVelocity::<f64>::default();
        assert_relative_eq!(fv.multiplier(0.0), 1.0, epsilon = 1e-15);
        assert_relative_eq!(fv.multiplier_and_derivative(0.0).1, 5.0, max_relative = 1e-12);
        assert_relative_eq!(fv.multiplier(-0.9), 0.05 * 0.25, epsilon = 1e-15);
        assert_relative_eq!(fv.multiplier(0.9), 1.4 - 0.05 * 0.15, epsilon = 1e-15);
        assert_eq!(fv.multiplier(-1.5), 0.0);
        assert_eq!(fv.multiplier(1.5), 1.4);
        let tendon = MillardTendonCurve::<f64>::default();
        assert_eq!(tendon.normalized_force(0.9), 0.0);
        let k = 1.375 / 0.049;
        let x_toe = 1.049 - (1.0 / 3.0) / k;
        assert_relative_eq!(tendon.normalized_force(x_toe), 2.0 / 3.0, epsilon = 1e-15);
        assert_relative_eq!(tendon.normalized_force(1.06), 1.0 + k * 0.011, epsilon = 1e-13);
    }

    /// The inverses invert, and the derivatives are the curves' slopes.
    #[test]
    fn inverses_and_derivatives() {
        let fv = MillardForceVelocity::<f64>::default();
        // (Not near ±v_max, where the slopes vanish and the inverse is ill-conditioned.)
        for v in [-9.0, -5.0, -0.5, 0.0, 0.3, 4.0, 8.0] {
            assert_relative_eq!(fv.velocity_at(fv.force(v)), v, epsilon = 1e-12);
        }
        let tendon = MillardTendon::new(MillardTendonCurve::default(), 0.2, 500.0).unwrap();
        for l in [0.2, 0.201, 0.204, 0.208, 0.212] {
            assert_relative_eq!(tendon.length_at_force(tendon.force(l)), l, epsilon = 1e-14);
            let h = 1e-7;
            let numeric = (tendon.force(l + h) - tendon.force(l - h)) / (2.0 * h);
            assert_relative_eq!(tendon.stiffness(l), numeric, max_relative = 1e-5, epsilon = 1e-3);
        }
        assert!(tendon.length_at_force(-1.0).is_nan());
        let fl = MillardActiveForceLength::<f64>::default();
        for x in [0.5, 0.7, 0.9, 1.1, 1.5] {
            let h = 1e-7;
            let numeric = (fl.force(x + h) - fl.force(x - h)) / (2.0 * h);
            assert_relative_eq!(fl.derivative(x), numeric, max_relative = 1e-6, epsilon = 1e-8);
        }
    }

    /// OpenSim's conditions are errors naming the parameter.
    #[test]
    fn refused_parameters_are_named() {
        let bad = |p: MillardActiveForceLengthParameters<f64>| match MillardActiveForceLength::new(&p) {
            Err(Error::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        let d = MillardActiveForceLengthParameters::default();
        assert_eq!(
            bad(MillardActiveForceLengthParameters { transition_norm_fiber_length: 0.3, ..d }),
            "transition_norm_fiber_length"
        );
        assert_eq!(
            bad(MillardActiveForceLengthParameters { shallow_ascending_slope: 4.0, ..d }),
            "shallow_ascending_slope"
        );
        assert_eq!(
            bad(MillardActiveForceLengthParameters { max_norm_active_fiber_length: f64::NAN, ..d }),
            "max_norm_active_fiber_length"
        );
        let shape = MillardPassiveShape {
            stiffness_at_low_force: 0.2,
            stiffness_at_one_norm_force: 1.0,
            curviness: 0.5,
        };
        assert!(
            MillardFiberForceLength::new(&MillardFiberForceLengthParameters {
                shape: Some(shape),
                ..Default::default()
            })
            .is_err()
        );
        let p = MillardForceVelocityParameters {
            max_eccentric_velocity_force_multiplier: 1.0,
            ..Default::default()
        };
        assert!(MillardForceVelocity::<f64>::new(&p).is_err());
        assert!(
            MillardTendonCurve::<f64>::new(&MillardTendonParameters {
                strain_at_one_norm_force: 0.0,
                shape: None
            })
            .is_err()
        );
        assert!(MillardTendon::new(MillardTendonCurve::<f64>::default(), 300.0, 1000.0).is_err());
    }
}

crate::persist::serde_via_constructor!(
    MillardActiveForceLength { parameters: MillardActiveForceLengthParameters<T> },
    |s| Record { parameters: s.parameters },
    |r| MillardActiveForceLength::new(&r.parameters),
);

crate::persist::serde_via_constructor!(
    MillardFiberForceLength { parameters: MillardFiberForceLengthParameters<T> },
    |s| Record { parameters: s.parameters },
    |r| MillardFiberForceLength::new(&r.parameters),
);

crate::persist::serde_via_constructor!(
    MillardForceVelocity { parameters: MillardForceVelocityParameters<T> },
    |s| Record { parameters: s.parameters },
    |r| MillardForceVelocity::new(&r.parameters),
);

crate::persist::serde_via_constructor!(
    MillardTendonCurve { parameters: MillardTendonParameters<T> },
    |s| Record { parameters: s.parameters },
    |r| MillardTendonCurve::new(&r.parameters),
);

crate::persist::serde_via_constructor!(
    MillardFiber {
        parameters: crate::muscle::MuscleParameters<T>,
        active_force_length: MillardActiveForceLength<T>,
        passive_force_length: MillardFiberForceLength<T>,
        force_velocity: MillardForceVelocity<T>,
        damping: T,
        minimum_activation: T,
    },
    |s| Record {
        parameters: s.parameters,
        active_force_length: s.active_force_length,
        passive_force_length: s.passive_force_length,
        force_velocity: s.force_velocity,
        damping: s.damping,
        minimum_activation: s.minimum_activation,
    },
    |r| MillardFiber::new(
        r.parameters,
        r.active_force_length,
        r.passive_force_length,
        r.force_velocity,
        r.damping,
        r.minimum_activation,
    ),
);
