//! Force-velocity relationship of the fascicle (thesis 3.2.1, Eq. 3-7 and 3-8; Figure 3-1 D).
//!
//! Velocity is normalised to the fascicle's normalising length l_0 (l_0/s,
//! equivalent to strain rate). Shortening is negative, lengthening positive.

use crate::error::Result;
use crate::num::lit;
use crate::series::check_positive_parameter;
use num_traits::Float;

/// A normalised force-velocity curve: force / isometric force as a function of
/// `normalized_velocity` = v_f / l_0 (in l_0 per second; shortening negative).
///
/// Object-safe.
///
/// # Implementing it
/// A curve must give 1 at v̂ = 0 and not decrease with velocity. A linear one, zero at
/// 10 l_0/s of shortening and flat at 1.5 when lengthening:
/// ```
/// use musculotendon::ForceVelocity;
/// struct Linear;
/// impl ForceVelocity<f64> for Linear {
///     fn force(&self, v: f64) -> f64 { (1.0 + v / 10.0).clamp(0.0, 1.5) }
/// }
/// assert_eq!(Linear.force(-5.0), 0.5);
/// musculotendon::testing::check_force_velocity(&Linear, &Default::default())?;
/// # Ok::<(), musculotendon::testing::Nonconformance>(())
/// ```
pub trait ForceVelocity<T: Float> {
    /// Normalised force at `normalized_velocity` (l_0/s, shortening < 0).
    fn force(&self, normalized_velocity: T) -> T;
}

crate::forward::forward_to_pointee!(ForceVelocity {
    fn force(&self, normalized_velocity: T) -> T;
});

/// A force-velocity curve that can be inverted: the velocity at which it
/// gives a force. The explicit (state-space) form of a musculotendon unit needs
/// it (De Groote et al. 2016, formulation 1), where the fibre velocity follows
/// from the tendon force.
///
/// Object-safe.
pub trait InvertibleForceVelocity<T: Float>: ForceVelocity<T> {
    /// The normalised velocity (l_0/s, shortening < 0) at which the curve gives
    /// normalised force `force`; NaN where no velocity does.
    fn velocity_at(&self, force: T) -> T;
}

crate::forward::forward_to_pointee!(InvertibleForceVelocity {
    fn velocity_at(&self, force: T) -> T;
});

/// Hill's hyperbola with an eccentric branch, thesis Eq. 3-7 and 3-8.
///
/// The thesis gives the maximum intrinsic speed v0 as a positive number but
/// "implements it as a negative value". With r = v̂ / (−v0):
///
/// - shortening, v̂ ≤ 0 (Eq. 3-7): F̂_v = (1 − r) / (1 + r/α), floored at 0
///   for v̂ < −v0 (faster than v0 the fascicle produces no force; the raw
///   hyperbola would go negative);
/// - lengthening, v̂ > 0 (Eq. 3-8): F̂_v = 1.5 − 0.5 (1 − r) / (1 − 7.56 r/α),
///   rising from 1 towards the plateau 1.5 − 0.5 α/7.56.
///
/// F̂_v(0) = 1 from both sides, F̂_v(−v0) = 0.
///
/// **Domain and range:** any finite v̂ (l_0/s); values in [0, 1.5 − 0.5 α/7.56):
/// 0 at and below −v0, 1 at rest, non-decreasing. Parameters: v0 a positive normal
/// float, α in [0.001, 10].
///
/// # Example
/// ```
/// use musculotendon::force_velocity::{ForceVelocity, HillForceVelocity};
/// let fv = HillForceVelocity::<f64>::one_element(); // v0 = 7.5 l0/s, α = 0.235
/// assert_eq!(fv.force(0.0), 1.0);
/// assert!(fv.force(-7.5).abs() < 1e-15);
/// assert!(fv.force(1.0) > 1.0 && fv.force(1.0) < fv.eccentric_plateau());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HillForceVelocity<T> {
    max_velocity: T,
    curvature: T,
    inv_max_velocity: T,
    inv_curvature: T,
}

/// The eccentric branch's constants, as printed in Eq. 3-8.
const ECCENTRIC_ASYMPTOTE: f64 = 1.5;
const ECCENTRIC_SCALE: f64 = 0.5;
const ECCENTRIC_SLOPE: f64 = 7.56;

impl<T: Float> HillForceVelocity<T> {
    /// Builds the curve from the maximum intrinsic speed `max_velocity` = v0
    /// (positive, in l_0/s) and the curvature α.
    ///
    /// # Errors
    /// v0 not a positive normal float (with a normal reciprocal); α outside
    /// [0.001, 10] (the thesis's are 0.18 to 0.26; beyond about 22.7 the
    /// eccentric plateau 1.5 − 0.5 α/7.56 would be negative, and below 0.001
    /// the hyperbola is a step).
    pub fn new(max_velocity: T, curvature: T) -> Result<Self> {
        check_positive_parameter("max_velocity", max_velocity)?;
        crate::series::check_parameter("curvature", curvature, "in [0.001, 10]", |a| {
            a >= lit(0.001) && a <= lit(10.0)
        })?;
        Ok(Self::unchecked(max_velocity, curvature))
    }

    fn unchecked(max_velocity: T, curvature: T) -> Self {
        Self {
            max_velocity,
            curvature,
            inv_max_velocity: T::one() / max_velocity,
            inv_curvature: T::one() / curvature,
        }
    }

    /// Slow fibres: v0 = 5 l_0/s, α = 0.18 (thesis 3.2.1).
    pub fn slow() -> Self {
        Self::unchecked(lit(5.0), lit(0.18))
    }

    /// Fast fibres: v0 = 10 l_0/s, α = 0.29 (thesis 3.2.1).
    pub fn fast() -> Self {
        Self::unchecked(lit(10.0), lit(0.29))
    }

    /// The homogeneous one-element model: v0 = 7.5 l_0/s, α = 0.235, the means
    /// of slow and fast (equal slow/fast cross-sectional areas, thesis 3.2.1).
    pub fn one_element() -> Self {
        Self::unchecked(lit(7.5), lit(0.235))
    }

    /// Maximum intrinsic speed v0 (positive), in l_0/s.
    pub fn max_velocity(&self) -> T {
        self.max_velocity
    }

    /// Curvature α.
    pub fn curvature(&self) -> T {
        self.curvature
    }

    /// The limit of the eccentric branch as v̂ → ∞: 1.5 − 0.5 α / 7.56.
    pub fn eccentric_plateau(&self) -> T {
        lit::<T>(ECCENTRIC_ASYMPTOTE) - lit::<T>(ECCENTRIC_SCALE) * self.curvature / lit(ECCENTRIC_SLOPE)
    }
}

impl<T: Float> ForceVelocity<T> for HillForceVelocity<T> {
    #[inline]
    fn force(&self, normalized_velocity: T) -> T {
        let r = -normalized_velocity * self.inv_max_velocity;
        if normalized_velocity <= T::zero() {
            // Faster than v0 (r ≥ 1) the floor: also where r overflows.
            if r >= T::one() {
                return T::zero();
            }
            ((T::one() - r) / (T::one() + r * self.inv_curvature)).max(T::zero())
        } else {
            let slope = lit::<T>(ECCENTRIC_SLOPE);
            // (1 − r)/(1 − 7.56 r/α), divided through by r where |r| > 1 so
            // that a huge (or overflowed) r gives the plateau, not ∞/∞.
            let ratio = if r < -T::one() {
                let q = r.recip();
                (q - T::one()) / (q - slope * self.inv_curvature)
            } else {
                (T::one() - r) / (T::one() - slope * r * self.inv_curvature)
            };
            lit::<T>(ECCENTRIC_ASYMPTOTE) - lit::<T>(ECCENTRIC_SCALE) * ratio
        }
    }
}

impl<T: Float> InvertibleForceVelocity<T> for HillForceVelocity<T> {
    /// Eq. 3-7 and 3-8 solved for r = v̂/(−v0): r = (1 − F)/(1 + F/α) for
    /// 0 < F ≤ 1; with q = (1.5 − F)/0.5, r = (1 − q)/(1 − 7.56 q/α) for
    /// 1 < F < 1.5 − 0.5 α/7.56. NaN for F ≤ 0 (the curve is 0 for every
    /// v̂ ≤ −v0) and at or above the eccentric plateau.
    #[inline]
    fn velocity_at(&self, force: T) -> T {
        let r = if force > T::zero() && force <= T::one() {
            (T::one() - force) / (T::one() + force * self.inv_curvature)
        } else if force > T::one() && force < self.eccentric_plateau() {
            let q = (lit::<T>(ECCENTRIC_ASYMPTOTE) - force) / lit(ECCENTRIC_SCALE);
            (T::one() - q) / (T::one() - lit::<T>(ECCENTRIC_SLOPE) * q * self.inv_curvature)
        } else {
            return T::nan();
        };
        -r * self.max_velocity
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;
    use approx::assert_relative_eq;

    #[test]
    fn presets_match_thesis_3_2_1() {
        let s = HillForceVelocity::<f64>::slow();
        let f = HillForceVelocity::<f64>::fast();
        let o = HillForceVelocity::<f64>::one_element();
        assert_eq!((s.max_velocity(), s.curvature()), (5.0, 0.18));
        assert_eq!((f.max_velocity(), f.curvature()), (10.0, 0.29));
        assert_eq!((o.max_velocity(), o.curvature()), (7.5, 0.235));
        // The one-element values are the slow/fast means.
        assert_relative_eq!(o.max_velocity(), 0.5 * (s.max_velocity() + f.max_velocity()));
        assert_relative_eq!(o.curvature(), 0.5 * (s.curvature() + f.curvature()), epsilon = 1e-15);
    }

    #[test]
    fn concentric_hand_value_eq_3_7() {
        // v̂ = −2.5, v0 = 7.5, α = 0.235: r = 1/3; F = (2/3)/(1 + (1/3)/0.235) = 0.27566…
        let fv = HillForceVelocity::<f64>::one_element();
        let r = 1.0 / 3.0;
        assert_relative_eq!(fv.force(-2.5), (1.0 - r) / (1.0 + r / 0.235), epsilon = 1e-15);
        assert_relative_eq!(fv.force(-2.5), 0.275_660, epsilon = 1e-6);
    }

    #[test]
    fn eccentric_hand_value_eq_3_8() {
        // v̂ = +1, v0 = 10, α = 0.29: r = −0.1; F = 1.5 − 0.5 · 1.1/(1 + 0.756/0.29) = 1.34751…
        let fv = HillForceVelocity::<f64>::fast();
        let expected = 1.5 - 0.5 * 1.1 / (1.0 + 7.56 * 0.1 / 0.29);
        assert_relative_eq!(fv.force(1.0), expected, epsilon = 1e-15);
        assert_relative_eq!(fv.force(1.0), 1.347_514, epsilon = 1e-6);
    }

    #[test]
    fn limits() {
        let fv = HillForceVelocity::<f64>::slow();
        assert_eq!(fv.force(0.0), 1.0);
        assert_relative_eq!(fv.force(-1e-12), 1.0, epsilon = 1e-10);
        assert_relative_eq!(fv.force(1e-12), 1.0, epsilon = 1e-10);
        assert_eq!(fv.force(-5.0), 0.0);
        assert_eq!(fv.force(-50.0), 0.0);
        assert_relative_eq!(fv.force(1e9), fv.eccentric_plateau(), epsilon = 1e-7);
        assert_relative_eq!(fv.eccentric_plateau(), 1.5 - 0.5 * 0.18 / 7.56, epsilon = 1e-15);
    }

    /// The inverse undoes Eq. 3-7 and 3-8 on both branches, and is NaN where the curve is flat or out of range.
    #[test]
    fn inverse_of_eq_3_7_and_3_8() {
        for fv in
            [HillForceVelocity::<f64>::slow(), HillForceVelocity::fast(), HillForceVelocity::one_element()]
        {
            for v in [-4.9, -2.5, -0.3, -1e-6, 0.0, 1e-6, 0.4, 3.0, 40.0] {
                if v < -fv.max_velocity() {
                    continue;
                }
                assert_relative_eq!(fv.velocity_at(fv.force(v)), v, epsilon = 1e-9, max_relative = 1e-9);
            }
            assert!(fv.velocity_at(0.0).is_nan() && fv.velocity_at(-0.1).is_nan());
            assert!(fv.velocity_at(fv.eccentric_plateau()).is_nan());
        }
    }

    #[test]
    fn constructor_rejects_invalid_parameters() {
        assert!(matches!(
            HillForceVelocity::new(0.0, 0.2),
            Err(Error::InvalidParameter { name: "max_velocity", .. })
        ));
        assert!(matches!(
            HillForceVelocity::new(-5.0, 0.2),
            Err(Error::InvalidParameter { name: "max_velocity", .. })
        ));
        assert!(matches!(
            HillForceVelocity::new(5.0, 0.0),
            Err(Error::InvalidParameter { name: "curvature", .. })
        ));
        assert!(matches!(
            HillForceVelocity::new(5.0, f64::NAN),
            Err(Error::InvalidParameter { name: "curvature", .. })
        ));
    }
}

crate::persist::serde_via_constructor!(
    HillForceVelocity { max_velocity: T, curvature: T },
    |s| Record { max_velocity: s.max_velocity, curvature: s.curvature },
    |r| HillForceVelocity::new(r.max_velocity, r.curvature),
);
