//! Muscle geometry: how pennation follows from the fascicle's state (thesis 1.4, chapter 4).
//!
//! The foundation provides the trait and fixed pennation; the muscle trial
//! functions also accept measured pennation directly, as the thesis's chapter 3
//! models are driven by ultrasound-measured pennation angles.
//! The thesis's 1D, 2D and 3D models (Eq. 4-1 to 4-12) build on this trait.

use crate::error::Result;
use crate::num::half_pi;
use crate::series::{check_buffer, check_nonempty, check_parameter, check_positive_lengths};
use num_traits::Float;

/// Pennation as a function of fascicle length.
///
/// Angles in rad, in [0, π/2); lengths in m. Object-safe.
pub trait Geometry<T: Float> {
    /// Pennation angle β (rad) at fascicle length `fascicle_length` (m).
    ///
    /// # Errors
    /// [`Error::InfeasibleGeometry`](crate::Error::InfeasibleGeometry) where the
    /// geometry admits no state at this length.
    fn pennation(&self, fascicle_length: T) -> Result<T>;
}

impl<T: Float, G: Geometry<T> + ?Sized> Geometry<T> for &G {
    #[inline]
    fn pennation(&self, fascicle_length: T) -> Result<T> {
        (**self).pennation(fascicle_length)
    }
}

impl<T: Float, G: Geometry<T> + ?Sized> Geometry<T> for Box<G> {
    #[inline]
    fn pennation(&self, fascicle_length: T) -> Result<T> {
        (**self).pennation(fascicle_length)
    }
}

/// A constant pennation angle, whatever the fascicle length: the simplest
/// Hill-model assumption (β = 0 gives a parallel-fibred muscle).
///
/// # Example
/// ```
/// use musculotendon::geometry::{FixedPennation, Geometry};
/// let g = FixedPennation::new(0.3f64)?;
/// assert_eq!(g.pennation(0.05)?, 0.3);
/// # Ok::<(), musculotendon::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedPennation<T> {
    angle: T,
}

impl<T: Float> FixedPennation<T> {
    /// A fixed pennation angle, in rad.
    ///
    /// # Errors
    /// `angle` outside [0, π/2) or not finite.
    pub fn new(angle: T) -> Result<Self> {
        check_parameter("angle", angle, "in [0, π/2) rad", |a| a >= T::zero() && a < half_pi())?;
        Ok(Self { angle })
    }

    /// The angle, in rad.
    pub fn angle(&self) -> T {
        self.angle
    }
}

impl<T: Float> Geometry<T> for FixedPennation<T> {
    #[inline]
    fn pennation(&self, _fascicle_length: T) -> Result<T> {
        Ok(self.angle)
    }
}

/// Fills `out` with the pennation a geometry gives for each fascicle length,
/// to drive a muscle from fascicle length alone.
///
/// # Errors
/// Empty series, non-positive or non-finite lengths (by index), a wrongly sized
/// `out`, and the geometry's own errors.
pub fn pennation_series_into<T: Float, G: Geometry<T> + ?Sized>(
    geometry: &G,
    fascicle_length: &[T],
    out: &mut [T],
) -> Result<()> {
    check_nonempty("fascicle_length", fascicle_length)?;
    check_positive_lengths("fascicle_length", fascicle_length)?;
    check_buffer("out", out, fascicle_length.len())?;
    for (o, &l) in out.iter_mut().zip(fascicle_length) {
        *o = geometry.pennation(l)?;
    }
    Ok(())
}

/// As [`pennation_series_into`], returning a new vector.
///
/// # Errors
/// As [`pennation_series_into`].
pub fn pennation_series<T: Float, G: Geometry<T> + ?Sized>(
    geometry: &G,
    fascicle_length: &[T],
) -> Result<Vec<T>> {
    let mut out = vec![T::zero(); fascicle_length.len()];
    pennation_series_into(geometry, fascicle_length, &mut out)?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;

    #[test]
    fn fixed_pennation_validates_and_fills_series() {
        assert!(matches!(FixedPennation::new(-0.1f64), Err(Error::InvalidParameter { name: "angle", .. })));
        assert!(matches!(
            FixedPennation::new(std::f64::consts::FRAC_PI_2),
            Err(Error::InvalidParameter { .. })
        ));
        let g: Box<dyn Geometry<f64>> = Box::new(FixedPennation::new(0.25).unwrap());
        assert_eq!(pennation_series(&g, &[0.05, 0.06]).unwrap(), vec![0.25, 0.25]);
        assert!(matches!(pennation_series(&g, &[0.05, 0.0]), Err(Error::OutOfRange { index: 1, .. })));
    }
}
