//! Wavelets in frequency space (thesis Eq. 3-9) and von Tscharner's (2000) bank.

use crate::error::Result;
use crate::num::lit;
use crate::series::{check_parameter, check_positive_parameter};
use num_traits::Float;

/// A wavelet defined in frequency space by Eq. 3-9:
///
/// ψ(f) = (f / f_c)^(f_c s) · exp((1 − f / f_c) · f_c s)
///
/// with centre frequency f_c (Hz) and scale s (1/Hz, the shape parameter; the
/// product f_c s sets the bandwidth). ψ peaks at 1 at f = f_c and is 0 at f = 0.
///
/// # Example
/// ```
/// use musculotendon::emg::Wavelet;
/// let w = Wavelet::new(92.0f64, 0.3)?;
/// assert!((w.response(92.0) - 1.0).abs() < 1e-15);
/// assert!(w.response(60.0) < 1.0 && w.response(130.0) < 1.0);
/// # Ok::<(), musculotendon::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wavelet<T> {
    centre_frequency: T,
    scale: T,
}

impl<T: Float> Wavelet<T> {
    /// A wavelet with centre frequency f_c (Hz) and scale s.
    ///
    /// # Errors
    /// Either parameter not finite or ≤ 0; a mode f_c s (the exponent of Eq.
    /// 3-9) beyond the float's range.
    pub fn new(centre_frequency: T, scale: T) -> Result<Self> {
        check_positive_parameter("centre_frequency", centre_frequency)?;
        check_positive_parameter("scale", scale)?;
        crate::series::check_parameter(
            "scale",
            scale,
            "a scale whose product with the centre frequency (the mode f_c s) is finite",
            |s| (centre_frequency * s).is_finite(),
        )?;
        Ok(Self { centre_frequency, scale })
    }

    /// f_c, in Hz.
    pub fn centre_frequency(&self) -> T {
        self.centre_frequency
    }

    /// s.
    pub fn scale(&self) -> T {
        self.scale
    }

    /// ψ(f), Eq. 3-9, for f ≥ 0 Hz: in [0, 1], 1 at f = f_c; 0 for f ≤ 0 and
    /// where f / f_c overflows (the limit as f → ∞); NaN for a NaN frequency.
    #[inline]
    pub fn response(&self, frequency: T) -> T {
        if frequency <= T::zero() {
            return T::zero();
        }
        let ratio = frequency / self.centre_frequency;
        if ratio.is_infinite() {
            return T::zero();
        }
        let mode = self.centre_frequency * self.scale;
        // ln ψ = m (ln r + 1 − r) ≤ 0, written in logs so high modes do not overflow.
        (mode * (ratio.ln() + T::one() - ratio)).exp()
    }
}

/// The parameters of von Tscharner's (2000) bank: centre frequencies
/// f_c,k = (q + k)^r / scale for k = 0 … count − 1, and every wavelet's Eq. 3-9
/// shape parameter equal to the bank's scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveletBank<T> {
    count: usize,
    scale: T,
    offset: T,
    exponent: T,
}

impl<T: Float> WaveletBank<T> {
    /// The thesis's bank (3.2.4): 11 wavelets, scale = 0.3, q = 1.45, r = 1.959,
    /// centre frequencies from 6.9 to 395 Hz, covering 10–450 Hz.
    pub fn von_tscharner() -> Self {
        Self { count: 11, scale: lit(0.3), offset: lit(1.45), exponent: lit(1.959) }
    }

    /// A bank of `count` wavelets with the given scale, q and r.
    ///
    /// # Errors
    /// `count` outside [1, 1024] (the thesis's bank has 11); a parameter not
    /// a positive normal float (q may be 0); a highest centre frequency that is
    /// not a finite positive number (a positive normal float).
    pub fn new(count: usize, scale: T, offset: T, exponent: T) -> Result<Self> {
        if !(1..=1024).contains(&count) {
            return Err(crate::Error::InvalidParameter {
                name: "count",
                value: count as f64,
                expected: "in [1, 1024]",
            });
        }
        check_positive_parameter("scale", scale)?;
        check_parameter("offset", offset, "finite and ≥ 0", |q| q >= T::zero())?;
        check_positive_parameter("exponent", exponent)?;
        let bank = Self { count, scale, offset, exponent };
        check_parameter(
            "the highest centre frequency ((q + count − 1)^r / scale)",
            bank.centre_frequency(count - 1),
            "a finite frequency > 0 Hz",
            crate::series::positive_normal,
        )?;
        Ok(bank)
    }

    /// Number of wavelets.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether the bank is empty (never, by construction).
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// f_c,k = (q + k)^r / scale, in Hz.
    pub fn centre_frequency(&self, k: usize) -> T {
        (self.offset + lit(k as f64)).powf(self.exponent) / self.scale
    }

    /// The bank's wavelets, in order of centre frequency.
    pub fn wavelets(&self) -> Vec<Wavelet<T>> {
        (0..self.count)
            .map(|k| Wavelet { centre_frequency: self.centre_frequency(k), scale: self.scale })
            .collect()
    }
}

/// A muscle's optimised slow (low-frequency) and fast (high-frequency) wavelets
/// (3.2.4, Table 3-2).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: num_traits::Float + serde::Serialize",
        deserialize = "T: num_traits::Float + serde::Deserialize<'de>"
    ))
)]
pub struct OptimizedWavelets<T> {
    /// The low-frequency wavelet, for slow motor units.
    pub low: Wavelet<T>,
    /// The high-frequency wavelet, for fast motor units.
    pub high: Wavelet<T>,
}

impl<T: Float> OptimizedWavelets<T> {
    /// Lateral gastrocnemius, Table 3-2: low 72.87 Hz / 0.085, high 156.69 Hz / 0.078.
    pub fn lateral_gastrocnemius() -> Self {
        Self {
            low: Wavelet { centre_frequency: lit(72.87), scale: lit(0.085) },
            high: Wavelet { centre_frequency: lit(156.69), scale: lit(0.078) },
        }
    }

    /// Medial gastrocnemius, Table 3-2: low 62.32 Hz / 0.078, high 146.95 Hz / 0.051.
    pub fn medial_gastrocnemius() -> Self {
        Self {
            low: Wavelet { centre_frequency: lit(62.32), scale: lit(0.078) },
            high: Wavelet { centre_frequency: lit(146.95), scale: lit(0.051) },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;
    use approx::assert_relative_eq;

    #[test]
    fn eq_3_9_by_hand() {
        // f_c = 100 Hz, s = 0.05 (m = 5), f = 50 Hz: 0.5^5 · e^(0.5 · 5) = 0.03125 · 12.1825 = 0.380703…
        let w = Wavelet::new(100.0f64, 0.05).unwrap();
        assert_relative_eq!(w.response(50.0), 0.5f64.powi(5) * 2.5f64.exp(), epsilon = 1e-14);
        assert_relative_eq!(w.response(100.0), 1.0, epsilon = 1e-15);
        assert_eq!(w.response(0.0), 0.0);
        assert!(matches!(
            Wavelet::new(0.0f64, 0.1),
            Err(Error::InvalidParameter { name: "centre_frequency", .. })
        ));
    }

    #[test]
    fn von_tscharner_centre_frequencies() {
        let bank = WaveletBank::<f64>::von_tscharner();
        assert_eq!(bank.len(), 11);
        for k in 0..11 {
            assert_relative_eq!(
                bank.centre_frequency(k),
                (1.45 + k as f64).powf(1.959) / 0.3,
                epsilon = 1e-12
            );
        }
        assert_relative_eq!(bank.centre_frequency(0), 6.90, epsilon = 0.01);
        assert_relative_eq!(bank.centre_frequency(10), 395.4, epsilon = 0.1);
        assert!(bank.wavelets().iter().all(|w| w.scale() == 0.3));
    }

    #[test]
    fn table_3_2_presets() {
        let lg = OptimizedWavelets::<f64>::lateral_gastrocnemius();
        let mg = OptimizedWavelets::<f64>::medial_gastrocnemius();
        assert_eq!((lg.low.centre_frequency(), lg.low.scale()), (72.87, 0.085));
        assert_eq!((lg.high.centre_frequency(), lg.high.scale()), (156.69, 0.078));
        assert_eq!((mg.low.centre_frequency(), mg.low.scale()), (62.32, 0.078));
        assert_eq!((mg.high.centre_frequency(), mg.high.scale()), (146.95, 0.051));
    }
}

crate::persist::serde_via_constructor!(
    Wavelet { centre_frequency: T, scale: T },
    |s| Record { centre_frequency: s.centre_frequency, scale: s.scale },
    |r| Wavelet::new(r.centre_frequency, r.scale),
);

crate::persist::serde_via_constructor!(
    WaveletBank { count: usize, scale: T, offset: T, exponent: T },
    |s| Record { count: s.count, scale: s.scale, offset: s.offset, exponent: s.exponent },
    |r| WaveletBank::new(r.count, r.scale, r.offset, r.exponent),
);
