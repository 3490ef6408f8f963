//! Signal conditioning for lab data: zero-lag Butterworth filters of any
//! order (low-, high-, band-pass and band-stop, as second-order sections),
//! the notch, full-wave rectification and the linear envelope, each as
//! scipy.signal computes it (`butter(…, output="sos")`, `sosfilt`,
//! `sosfiltfilt` with its odd padding, `iirnotch`), checked against scipy in
//! `tests/signal.rs` to 10⁻¹⁰ relative.
//!
//! A filter is designed once ([`Sos::butterworth`], [`Sos::notch`]) for a
//! sampling rate and applied to any number of series: [`Sos::filter`] runs it
//! forward (causal, with its lag), [`Sos::filtfilt`] forward and backward
//! (zero lag, the order doubled), as biomechanics filters kinematics and EMG
//! envelopes.
//!
//! # Example
//! ```
//! use musculotendon::signal::{Band, Sos};
//! // A 4th-order 6 Hz low-pass for 100 Hz kinematics, zero lag.
//! let lowpass = Sos::butterworth(4, Band::LowPass(6.0), 100.0)?;
//! let noisy: Vec<f64> = (0..200).map(|i| (i as f64 * 0.05).sin() + 0.01 * (i as f64 * 2.9).sin()).collect();
//! let smooth = lowpass.filtfilt(&noisy)?;
//! assert_eq!(smooth.len(), noisy.len());
//! # Ok::<(), musculotendon::Error>(())
//! ```

use crate::error::{Error, Result};
use crate::num::lit;
use crate::series::{check_finite, check_parameter};
use num_traits::Float;
use rustfft::num_complex::Complex;

/// The pass band of a Butterworth filter, in Hz.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Band<T> {
    /// Passes below the cut-off.
    LowPass(T),
    /// Passes above the cut-off.
    HighPass(T),
    /// Passes between the two cut-offs (low, high).
    BandPass(T, T),
    /// Stops between the two cut-offs (low, high).
    BandStop(T, T),
}

/// The most sections a designed filter may have (a Butterworth of order 64,
/// or a band filter of order 32 per edge): beyond, the design's poles crowd
/// the unit circle and the sections lose precision.
pub const MAX_SECTIONS: usize = 32;

/// An IIR filter as a cascade of second-order sections, each
/// [b₀, b₁, b₂, 1, a₁, a₂] (scipy's `sos` rows with a₀ = 1).
///
/// Each section runs in direct form II transposed. On x86-64 CPUs with AVX2
/// and FMA (and AVX-512 where present) the recurrences use fused
/// multiply-adds, one rounding fewer per step: results then differ from a
/// CPU without FMA in the last bits (they agree with scipy to 1e-10 either
/// way), and on one machine every entry point gives the same bits.
#[derive(Debug, Clone, PartialEq)]
pub struct Sos<T> {
    sections: Vec<[T; 6]>,
}

/// The analogue prototype's poles, (−exp(iπm/2N), m = −N+1, −N+3, …, N−1;
/// scipy's `buttap`).
fn butterworth_poles<T: Float>(order: usize) -> Vec<Complex<T>> {
    let n = lit::<T>(order as f64);
    (0..order)
        .map(|k| {
            let m = lit::<T>(2.0 * k as f64 + 1.0) - n;
            let angle = lit::<T>(core::f64::consts::PI) * m / (lit::<T>(2.0) * n);
            Complex::new(-angle.cos(), -angle.sin())
        })
        .collect()
}

fn product<T: Float>(values: impl Iterator<Item = Complex<T>>) -> Complex<T> {
    values.fold(Complex::new(T::one(), T::zero()), |a, b| a * b)
}

impl<T: Float> Sos<T> {
    /// The sections, [b₀, b₁, b₂, 1, a₁, a₂] each.
    pub fn sections(&self) -> &[[T; 6]] {
        &self.sections
    }

    /// A digital Butterworth filter of order `order` for `band` (cut-offs in
    /// Hz) at `sampling_rate` (Hz), designed as scipy's `butter(order, Wn,
    /// btype, output="sos", fs=sampling_rate)`: the analogue prototype,
    /// prewarped cut-offs, the low-pass-to-band transform, the bilinear
    /// transform, and sections of conjugate pole pairs (a first-order section
    /// for the real pole of an odd order). A band filter has 2 × order poles.
    ///
    /// # Errors
    /// An order of 0 or more sections than [`MAX_SECTIONS`]; a sampling rate
    /// that is not a positive normal float; a cut-off not in (0, Nyquist),
    /// or band edges not increasing.
    pub fn butterworth(order: usize, band: Band<T>, sampling_rate: T) -> Result<Self> {
        crate::series::check_positive_parameter("sampling_rate", sampling_rate)?;
        let nyquist = sampling_rate / lit(2.0);
        let cut = |name: &'static str, f: T| {
            check_parameter(name, f, "in (0, sampling_rate / 2) Hz", |f| f > T::zero() && f < nyquist)
        };
        let (edges, two_sided) = match band {
            Band::LowPass(f) | Band::HighPass(f) => {
                cut("cutoff", f)?;
                ([f, f], false)
            }
            Band::BandPass(lo, hi) | Band::BandStop(lo, hi) => {
                cut("low_cutoff", lo)?;
                cut("high_cutoff", hi)?;
                check_parameter("high_cutoff", hi, "above low_cutoff", |h| h > lo)?;
                ([lo, hi], true)
            }
        };
        let sections = if two_sided { order } else { order.div_ceil(2) };
        if order == 0 || sections > MAX_SECTIONS {
            return Err(Error::InvalidParameter {
                name: "order",
                value: order as f64,
                expected: "at least 1, and at most MAX_SECTIONS second-order sections",
            });
        }
        // scipy works in the normalised frequency Wn = f / Nyquist with fs = 2:
        // the prewarped analogue edges 4 tan(π Wn / 2).
        let fs2 = lit::<T>(4.0);
        let warp = |f: T| fs2 * (lit::<T>(core::f64::consts::FRAC_PI_2) * f / nyquist).tan();
        let prototype = butterworth_poles::<T>(order);
        let zero = Complex::new(T::zero(), T::zero());
        let (zeros, poles, gain) = match band {
            Band::LowPass(_) => {
                let wo = warp(edges[0]);
                (Vec::new(), prototype.iter().map(|p| p * wo).collect::<Vec<_>>(), wo.powi(order as i32))
            }
            Band::HighPass(_) => {
                let wo = warp(edges[0]);
                let poles: Vec<_> = prototype.iter().map(|p| Complex::new(wo, T::zero()) / p).collect();
                let gain = (Complex::new(T::one(), T::zero()) / product(prototype.iter().map(|p| -p))).re;
                (vec![zero; order], poles, gain)
            }
            Band::BandPass(..) | Band::BandStop(..) => {
                let (w1, w2) = (warp(edges[0]), warp(edges[1]));
                let (bw, wo) = (w2 - w1, (w1 * w2).sqrt());
                let half = bw / lit(2.0);
                let stop = matches!(band, Band::BandStop(..));
                let centre: Vec<Complex<T>> = prototype
                    .iter()
                    .map(|p| if stop { Complex::new(half, T::zero()) / p } else { p * half })
                    .collect();
                let mut poles = Vec::with_capacity(2 * order);
                let wo2 = Complex::new(wo * wo, T::zero());
                poles.extend(centre.iter().map(|c| c + (c * c - wo2).sqrt()));
                poles.extend(centre.iter().map(|c| c - (c * c - wo2).sqrt()));
                if stop {
                    let mut zeros = vec![Complex::new(T::zero(), wo); order];
                    zeros.extend(vec![Complex::new(T::zero(), -wo); order]);
                    let gain = (Complex::new(T::one(), T::zero()) / product(prototype.iter().map(|p| -p))).re;
                    (zeros, poles, gain)
                } else {
                    (vec![zero; order], poles, bw.powi(order as i32))
                }
            }
        };
        // The bilinear transform at fs = 2: s → (4 + s)/(4 − s); zeros at −1
        // for the poles without a finite zero.
        let four = Complex::new(fs2, T::zero());
        let gain =
            gain * (product(zeros.iter().map(|z| four - z)) / product(poles.iter().map(|p| four - p))).re;
        let mut z_d: Vec<Complex<T>> = zeros.iter().map(|z| (four + z) / (four - z)).collect();
        z_d.resize(poles.len(), Complex::new(-T::one(), T::zero()));
        let p_d: Vec<Complex<T>> = poles.iter().map(|p| (four + p) / (four - p)).collect();
        Ok(Self { sections: sections_of(&z_d, &p_d, gain) })
    }

    /// scipy's `iirnotch(f0, Q, fs)`: a second-order notch at `frequency` (Hz)
    /// with quality factor `quality` (the −3 dB width is f₀/Q).
    ///
    /// # Errors
    /// A frequency not in (0, Nyquist); a quality factor that is not a
    /// positive normal float; a sampling rate that is not one.
    pub fn notch(frequency: T, quality: T, sampling_rate: T) -> Result<Self> {
        crate::series::check_positive_parameter("sampling_rate", sampling_rate)?;
        crate::series::check_positive_parameter("quality", quality)?;
        let nyquist = sampling_rate / lit(2.0);
        check_parameter("frequency", frequency, "in (0, sampling_rate / 2) Hz", |f| {
            f > T::zero() && f < nyquist
        })?;
        let pi = lit::<T>(core::f64::consts::PI);
        let w0 = frequency / nyquist;
        let bw = w0 / quality * pi;
        let w0 = w0 * pi;
        // The −3 dB gain 1/√2 makes β = tan(bw/2).
        let gain = T::one() / (T::one() + (bw / lit(2.0)).tan());
        let c = lit::<T>(2.0) * w0.cos();
        Ok(Self {
            sections: vec![[gain, -c * gain, gain, T::one(), -c * gain, lit::<T>(2.0) * gain - T::one()]],
        })
    }

    /// The filter run forward over `signal` from rest (scipy's `sosfilt`,
    /// direct form II transposed): causal, with the filter's phase lag.
    ///
    /// # Errors
    /// A non-finite sample (by index); a result beyond the float's range
    /// ([`Error::NotRepresentable`]).
    pub fn filter(&self, signal: &[T]) -> Result<Vec<T>> {
        check_finite("signal", signal)?;
        // In the signal scaled by a power of two (exact: the filter is linear).
        let scale = crate::num::power_of_two_scale(crate::num::max_abs(signal));
        let mut out: Vec<[T; 1]> = signal.iter().map(|&x| [x * scale]).collect();
        let mut state = vec![[[T::zero()]; 2]; self.sections.len()];
        self.run_lanes(out.iter_mut(), &mut state);
        unscale(out.into_iter().map(|[y]| y).collect(), scale)
    }

    /// The filter run forward and backward (scipy's `sosfiltfilt` with its
    /// defaults): the signal extended at each end by its odd reflection about
    /// the end sample (3 × (2 × sections + 1) samples, less one per section
    /// of first order), each pass started at the steady state of its first
    /// sample (`sosfilt_zi`), the extension dropped. Zero phase; the
    /// magnitude response squared.
    ///
    /// # Errors
    /// A non-finite sample (by index); a signal no longer than the padding; a
    /// result beyond the float's range ([`Error::NotRepresentable`]).
    pub fn filtfilt(&self, signal: &[T]) -> Result<Vec<T>> {
        let largest = self.check_filtfilt("signal", signal)?;
        let mut out = Vec::new();
        let [result] = self.filtfilt_lanes([signal], [largest], [&mut out]);
        result.map(|()| out)
    }

    /// [`filtfilt`](Self::filtfilt) of several channels (e.g. the EMG of a
    /// trial's muscles), each result as that function gives it, bit for bit;
    /// channels of equal length are filtered four at a time, their
    /// recurrences side by side.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming the index of the first channel
    /// [`filtfilt`](Self::filtfilt) would reject (a non-finite sample, too
    /// short for the padding) or whose result is beyond the float's range.
    #[must_use = "returns a newly allocated output; `filtfilt_channels_into` fills a buffer you reuse"]
    pub fn filtfilt_channels(&self, channels: &[&[T]]) -> Result<Vec<Vec<T>>> {
        let mut out = vec![Vec::new(); channels.len()];
        self.filtfilt_channels_into(channels, &mut out)?;
        Ok(out)
    }

    /// [`filtfilt_channels`](Self::filtfilt_channels) into caller-owned
    /// vectors, one per channel (each cleared and refilled, its allocation
    /// reused: filtering trial after trial allocates nothing once the vectors
    /// are large enough). On an error the vectors' contents are unspecified.
    ///
    /// # Errors
    /// As [`filtfilt_channels`](Self::filtfilt_channels);
    /// [`Error::BufferLength`] where `out` does not hold one vector per channel.
    ///
    /// # Example
    /// ```
    /// use musculotendon::signal::{Band, Sos};
    /// let band = Sos::butterworth(4, Band::BandPass(20.0, 450.0), 2000.0)?;
    /// let emg: Vec<Vec<f64>> = (0..3).map(|c| (0..4000).map(|i| ((i * (c + 3)) as f64 * 0.31).sin()).collect()).collect();
    /// let channels: Vec<&[f64]> = emg.iter().map(Vec::as_slice).collect();
    /// let mut filtered = vec![Vec::new(); 3];
    /// for _trial in 0..2 {
    ///     band.filtfilt_channels_into(&channels, &mut filtered)?;
    /// }
    /// assert_eq!(filtered[1], band.filtfilt(&emg[1])?);
    /// # Ok::<(), musculotendon::Error>(())
    /// ```
    pub fn filtfilt_channels_into(&self, channels: &[&[T]], out: &mut [Vec<T>]) -> Result<()> {
        crate::series::check_buffer("out", out, channels.len())?;
        // Groups of eight channels of one length, then of four; the rest one by one.
        let mut pending: Vec<usize> = (0..channels.len()).collect();
        while !pending.is_empty() {
            let first = pending[0];
            let same: Vec<usize> =
                pending.iter().copied().filter(|&c| channels[c].len() == channels[first].len()).collect();
            let group: Vec<usize> = same.iter().copied().take(if same.len() >= 8 { 8 } else { 4 }).collect();
            pending.retain(|c| !group.contains(c));
            let mut largest = Vec::with_capacity(group.len());
            for &c in &group {
                largest.push(self.check_filtfilt("channel", channels[c]).map_err(|_| channel_error(c))?);
            }
            // The group's buffers, lent to the lanes and returned before any error is.
            let mut buffers: Vec<Vec<T>> = group.iter().map(|&c| core::mem::take(&mut out[c])).collect();
            let results: Vec<Result<()>> = match group.len() {
                8 => self.lanes_into::<8>(channels, &group, &largest, &mut buffers),
                4 => self.lanes_into::<4>(channels, &group, &largest, &mut buffers),
                _ => group
                    .iter()
                    .zip(&largest)
                    .zip(buffers.iter_mut())
                    .map(|((&c, &m), b)| {
                        let [r] = self.filtfilt_lanes::<1>([channels[c]], [m], [b]);
                        r
                    })
                    .collect(),
            };
            for (&c, buffer) in group.iter().zip(buffers) {
                out[c] = buffer;
            }
            for (result, &c) in results.into_iter().zip(&group) {
                result.map_err(|_| channel_error(c))?;
            }
        }
        Ok(())
    }

    /// [`filtfilt_lanes`](Self::filtfilt_lanes) of the `L` channels `group` into `buffers`.
    fn lanes_into<const L: usize>(
        &self,
        channels: &[&[T]],
        group: &[usize],
        largest: &[T],
        buffers: &mut [Vec<T>],
    ) -> Vec<Result<()>> {
        let signals: [&[T]; L] = core::array::from_fn(|l| channels[group[l]]);
        let largest: [T; L] = core::array::from_fn(|l| largest[l]);
        match <&mut [Vec<T>; L]>::try_from(buffers) {
            Ok(outs) => self.filtfilt_lanes(signals, largest, outs.each_mut()).into(),
            // (The groups are of L channels, with a buffer each: not reached.)
            Err(_) => {
                vec![Err(Error::BufferLength { buffer: "out", expected: L, found: group.len() }); group.len()]
            }
        }
    }

    /// The padding [`filtfilt`](Self::filtfilt) extends a signal by at each
    /// end: 3 × (2 × sections + 1), less one per section of first order.
    fn padding(&self) -> usize {
        let first_order = self
            .sections
            .iter()
            .filter(|s| s[2] == T::zero())
            .count()
            .min(self.sections.iter().filter(|s| s[5] == T::zero()).count());
        3 * (2 * self.sections.len() + 1 - first_order)
    }

    /// A signal [`filtfilt`](Self::filtfilt) takes: finite, longer than the
    /// padding. Its largest magnitude, found in the same pass.
    fn check_filtfilt(&self, series: &'static str, signal: &[T]) -> Result<T> {
        let Some(largest) = crate::num::finite_max_abs(signal) else {
            check_finite(series, signal)?;
            return Err(Error::NonFinite { series, index: 0, value: f64::NAN });
        };
        let (n, pad) = (signal.len(), self.padding());
        if n <= pad {
            return Err(Error::SeriesTooShort { series, found: n, needed: pad + 1 });
        }
        Ok(largest)
    }

    /// The forward and backward passes over `L` checked signals of one
    /// length, side by side: each scaled by a power of two (exact: the filter
    /// is linear; with room for the odd extension's 2 x₀ − x), extended at
    /// each end by its odd reflection, each pass started at its steady state;
    /// the signals' samples of the result, unscaled.
    ///
    /// The signals' samples go through the cascade interleaved, a block of
    /// 256 samples at a time (gathered from the signals or the results,
    /// filtered, scattered back), so the working set stays in the caches; the
    /// reflections at the ends are short and interleaved whole. The backward
    /// pass stops at the first sample: what it would give over the left
    /// reflection is dropped anyway.
    fn filtfilt_lanes<const L: usize>(
        &self,
        signals: [&[T]; L],
        largest: [T; L],
        mut out: [&mut Vec<T>; L],
    ) -> [Result<()>; L] {
        const BLOCK: usize = 256;
        let (n, pad) = (signals[0].len(), self.padding());
        let two = lit::<T>(2.0);
        // Signals of moderate magnitude are filtered as they are (scaling by a
        // power of two would give the same bits); others scaled near 1.
        let (small, large) = (T::min_positive_value().sqrt(), T::max_value().sqrt());
        let scales: [T; L] = core::array::from_fn(|l| {
            let m = largest[l];
            if m >= small && m <= large { T::one() } else { crate::num::power_of_two_scale(m) / lit(4.0) }
        });
        let x = |l: usize, k: usize| signals[l][k] * scales[l];
        let left: Vec<[T; L]> =
            (1..=pad).rev().map(|i| core::array::from_fn(|l| two * x(l, 0) - x(l, i))).collect();
        let mut right: Vec<[T; L]> =
            (1..=pad).map(|i| core::array::from_fn(|l| two * x(l, n - 1) - x(l, n - 1 - i))).collect();
        let zi = self.steady_state();
        let starts = |first: &[T; L]| -> Vec<[[T; L]; 2]> {
            zi.iter()
                .map(|z| {
                    [core::array::from_fn(|l| z[0] * first[l]), core::array::from_fn(|l| z[1] * first[l])]
                })
                .collect()
        };
        for o in out.iter_mut() {
            o.clear();
            o.reserve(n);
        }
        let mut block = [[T::zero(); L]; BLOCK];

        // Forward: the left reflection, the signals block by block into `out`, the right reflection.
        let mut state = starts(&left[0]);
        let mut left = left;
        self.run_lanes(left.iter_mut(), &mut state);
        for from in (0..n).step_by(BLOCK) {
            let m = BLOCK.min(n - from);
            for l in 0..L {
                let source = &signals[l][from..from + m];
                if scales[l] == T::one() {
                    for (lane, &v) in block[..m].iter_mut().zip(source) {
                        lane[l] = v;
                    }
                } else {
                    for (lane, &v) in block[..m].iter_mut().zip(source) {
                        lane[l] = v * scales[l];
                    }
                }
            }
            self.run_lanes(block[..m].iter_mut(), &mut state);
            for (l, out) in out.iter_mut().enumerate() {
                out.extend(block[..m].iter().map(|lane| lane[l]));
            }
        }
        self.run_lanes(right.iter_mut(), &mut state);

        // Backward: from the end of the right reflection, then `out` block by block from its end.
        let mut state = starts(&right[pad - 1]);
        self.run_lanes(right.iter_mut().rev(), &mut state);
        for to in (0..n).rev().step_by(BLOCK).map(|last| last + 1) {
            let m = BLOCK.min(to);
            let from = to - m;
            // The block holds the samples in the order the backward pass meets them.
            for (l, out) in out.iter().enumerate() {
                for (lane, &v) in block[..m].iter_mut().zip(out[from..to].iter().rev()) {
                    lane[l] = v;
                }
            }
            self.run_lanes(block[..m].iter_mut(), &mut state);
            for (l, out) in out.iter_mut().enumerate() {
                for (o, lane) in out[from..to].iter_mut().rev().zip(&block[..m]) {
                    *o = lane[l];
                }
            }
        }
        let mut scales = scales.into_iter();
        out.map(|o| unscale_in_place(o, scales.next().unwrap_or_else(T::one)))
    }

    /// The cascade over `L` interleaved signals in place (direct form II
    /// transposed). Sample by sample through every section: each section's
    /// recurrence is a dependent chain, and this order lets the processor run
    /// the sections' (and lanes') chains side by side, where section after
    /// section over the whole series runs one chain at a time. For up to 8
    /// sections the states live in a fixed-size local array the compiler
    /// keeps in registers (a store and reload per sample would lengthen every
    /// chain).
    fn run_lanes<'a, const L: usize>(
        &self,
        data: impl Iterator<Item = &'a mut [T; L]>,
        state: &mut [[[T; L]; 2]],
    ) where
        T: 'a,
    {
        macro_rules! fixed {
            ($($n:literal)*) => {
                match self.sections.len() {
                    $($n => return crate::batch::run_kernel(Cascade::<T, _, $n, L> { sections: &self.sections, data, state }),)*
                    _ => {}
                }
            };
        }
        fixed!(1 2 3 4 5 6 7 8);
        for x in data {
            let mut v = *x;
            for (&[b0, b1, b2, _, a1, a2], z) in self.sections.iter().zip(state.iter_mut()) {
                for l in 0..L {
                    let y = b0 * v[l] + z[0][l];
                    z[0][l] = b1 * v[l] - a1 * y + z[1][l];
                    z[1][l] = b2 * v[l] - a2 * y;
                    v[l] = y;
                }
            }
            *x = v;
        }
    }

    /// Each section's state at rest under a unit step (scipy's `sosfilt_zi`):
    /// section k's `lfilter_zi` scaled by the DC gain of the sections before it.
    fn steady_state(&self) -> Vec<[T; 2]> {
        let mut scale = T::one();
        self.sections
            .iter()
            .map(|&[b0, b1, b2, _, a1, a2]| {
                // (I − Aᵀ) z = b[1:] − a[1:] b₀ with the companion matrix of a.
                let (r0, r1) = (b1 - a1 * b0, b2 - a2 * b0);
                let det = (T::one() + a1) + a2;
                let z0 = (r0 + r1) / det;
                let z1 = r1 - a2 * z0;
                let zi = [scale * z0, scale * z1];
                scale = scale * (b0 + b1 + b2) / (T::one() + a1 + a2);
                zi
            })
            .collect()
    }
}

/// The cascade of `N` sections over `L` interleaved signals, states in a
/// fixed-size local array the compiler keeps in registers (a store and
/// reload per sample would lengthen every chain); compiled portable and, on
/// CPUs with AVX2 and FMA, with fused multiply-adds ([`crate::batch::run_kernel`]).
struct Cascade<'s, T, I, const N: usize, const L: usize> {
    sections: &'s [[T; 6]],
    data: I,
    state: &'s mut [[[T; L]; 2]],
}

impl<'a, T: Float + 'a, I: Iterator<Item = &'a mut [T; L]>, const N: usize, const L: usize>
    crate::batch::FeatureKernel for Cascade<'_, T, I, N, L>
{
    type Output = ();

    #[inline(always)]
    fn run<const FUSED: bool>(self) {
        let mut coefficients = [[T::zero(); 6]; N];
        coefficients.copy_from_slice(&self.sections[..N]);
        let mut z = [[[T::zero(); L]; 2]; N];
        z.copy_from_slice(&self.state[..N]);
        for x in self.data {
            let mut v = *x;
            for k in 0..N {
                let [b0, b1, b2, _, a1, a2] = coefficients[k];
                for l in 0..L {
                    if FUSED {
                        let y = b0.mul_add(v[l], z[k][0][l]);
                        z[k][0][l] = (-a1).mul_add(y, b1.mul_add(v[l], z[k][1][l]));
                        z[k][1][l] = (-a2).mul_add(y, b2 * v[l]);
                        v[l] = y;
                    } else {
                        let y = b0 * v[l] + z[k][0][l];
                        z[k][0][l] = b1 * v[l] - a1 * y + z[k][1][l];
                        z[k][1][l] = b2 * v[l] - a2 * y;
                        v[l] = y;
                    }
                }
            }
            *x = v;
        }
        self.state[..N].copy_from_slice(&z);
    }
}

/// The error of channel `index` of a multi-channel call.
fn channel_error(index: usize) -> Error {
    Error::InvalidInput {
        name: "channels",
        value: index as f64,
        expected: "channels of finite samples, each longer than the filter's padding (the value is the index of the first that is not: filtfilt it alone for the sample)",
    }
}

/// A filtered series computed in a signal scaled by `scale`, unscaled: an
/// error where it does not fit the float's range.
fn unscale<T: Float>(mut out: Vec<T>, scale: T) -> Result<Vec<T>> {
    unscale_in_place(&mut out, scale)?;
    Ok(out)
}

/// [`unscale`] in place.
fn unscale_in_place<T: Float>(out: &mut [T], scale: T) -> Result<()> {
    if scale == T::one() {
        // (An unscaled signal needs only the check.)
        if crate::num::all_finite(out) {
            return Ok(());
        }
    }
    // (The scale is a power of two: multiplying by its reciprocal, exact even
    // where subnormal, rounds as dividing does; where the reciprocal overflows, divide.)
    let inverse = T::one() / scale;
    let mut finite = true;
    if inverse.is_finite() {
        for y in out.iter_mut() {
            *y = *y * inverse;
            finite &= y.is_finite();
        }
    } else {
        for y in out.iter_mut() {
            *y = *y / scale;
            finite &= y.is_finite();
        }
    }
    if !finite {
        let bad = out.iter().copied().find(|y| !y.is_finite()).unwrap_or_else(T::nan);
        crate::series::finite_result("the filtered signal (beyond the float's range)", bad)?;
    }
    Ok(())
}

/// Second-order sections from digital zeros, poles and gain: conjugate pole
/// pairs (and the real poles two by two, or one with a zero at the origin),
/// each with the two zeros nearest to it; the gain in the first section.
fn sections_of<T: Float>(zeros: &[Complex<T>], poles: &[Complex<T>], gain: T) -> Vec<[T; 6]> {
    // Upper-half-plane poles stand for their pairs; real poles alone.
    let tiny = lit::<T>(1e-12);
    let mut pairs: Vec<Complex<T>> = Vec::new();
    let mut reals: Vec<T> = Vec::new();
    for p in poles {
        if p.im.abs() <= tiny * p.norm().max(T::one()) {
            reals.push(p.re);
        } else if p.im > T::zero() {
            pairs.push(*p);
        }
    }
    let mut zeros: Vec<Complex<T>> = zeros.to_vec();
    let mut sections = Vec::new();
    for p in &pairs {
        let [c1, c2] = take_zero_pair(&mut zeros, *p);
        sections.push([T::one(), c1, c2, T::one(), -lit::<T>(2.0) * p.re, p.norm_sqr()]);
    }
    let mut i = 0;
    while i < reals.len() {
        if i + 1 < reals.len() {
            let (p1, p2) = (reals[i], reals[i + 1]);
            let [c1, c2] = take_zero_pair(&mut zeros, Complex::new(p1, T::zero()));
            sections.push([T::one(), c1, c2, T::one(), -(p1 + p2), p1 * p2]);
            i += 2;
        } else {
            // One real pole: a first-order section with one real zero.
            let p = reals[i];
            let z = if zeros.is_empty() { T::zero() } else { zeros.swap_remove(0).re };
            sections.push([T::one(), -z, T::zero(), T::one(), -p, T::zero()]);
            i += 1;
        }
    }
    if let Some(first) = sections.first_mut() {
        for b in first.iter_mut().take(3) {
            *b = *b * gain;
        }
    }
    sections
}

/// The zero of `zeros` nearest to `near`, with its conjugate (or another real
/// zero), removed and returned as the coefficients (c₁, c₂) of z² + c₁ z + c₂.
fn take_zero_pair<T: Float>(zeros: &mut Vec<Complex<T>>, near: Complex<T>) -> [T; 2] {
    let tiny = lit::<T>(1e-12);
    if zeros.is_empty() {
        return [T::zero(), T::zero()];
    }
    let distance = |z: &Complex<T>| (z - near).norm();
    let nearest = (0..zeros.len())
        .min_by(|&a, &b| {
            distance(&zeros[a]).partial_cmp(&distance(&zeros[b])).unwrap_or(core::cmp::Ordering::Equal)
        })
        .unwrap_or(0);
    let z = zeros.swap_remove(nearest);
    let partner = if z.im.abs() > tiny {
        zeros.iter().position(|w| (w - z.conj()).norm() <= tiny * z.norm().max(T::one()))
    } else {
        zeros.iter().position(|w| w.im.abs() <= tiny)
    };
    let w = partner.map(|i| zeros.swap_remove(i)).unwrap_or(Complex::new(T::zero(), T::zero()));
    // (z − z₁)(z − z₂) = z² − (z₁ + z₂) z + z₁ z₂
    [-(z + w).re, (z * w).re]
}

/// Full-wave rectification |x| of a (band-passed, mean-free) EMG signal.
///
/// # Errors
/// A non-finite sample (by index).
pub fn rectify<T: Float>(signal: &[T]) -> Result<Vec<T>> {
    check_finite("signal", signal)?;
    Ok(signal.iter().map(|x| x.abs()).collect())
}

/// The linear envelope of an EMG signal: full-wave rectified, then low-passed
/// forward and backward by a Butterworth filter of order `order` at `cutoff`
/// Hz (the classical route: band-pass the raw EMG first, e.g. 20–450 Hz).
///
/// # Errors
/// As [`rectify`], [`Sos::butterworth`] and [`Sos::filtfilt`].
pub fn linear_envelope<T: Float>(signal: &[T], sampling_rate: T, cutoff: T, order: usize) -> Result<Vec<T>> {
    let lowpass = Sos::butterworth(order, Band::LowPass(cutoff), sampling_rate)?;
    lowpass.filtfilt(&rectify(signal)?)
}

/// The longest Savitzky–Golay window [`SavitzkyGolay::new`] accepts.
pub const MAX_SAVITZKY_GOLAY_WINDOW: usize = 1001;

/// A Savitzky–Golay smoother or differentiator (scipy's `savgol_filter` with
/// its default `mode="interp"`): each sample is the value, or a derivative,
/// at that sample of the least-squares polynomial of order `polynomial_order`
/// over the `window` samples centred on it; within half a window of either
/// end, of the polynomial fitted to the first or last window. The weights are
/// computed once, by the crate's bounded SVD (`linalg`), and a filtered
/// sample is a weighted sum.
///
/// # Example
/// ```
/// use musculotendon::signal::SavitzkyGolay;
/// // The first derivative of a quadratic sampled at 100 Hz is exact (order 2).
/// let sg = SavitzkyGolay::new(7, 2, 1, 0.01)?;
/// let x: Vec<f64> = (0..50).map(|i| { let t = i as f64 * 0.01; 3.0 * t * t - t }).collect();
/// let v = sg.apply(&x)?;
/// assert!(v.iter().enumerate().all(|(i, v)| (v - (6.0 * i as f64 * 0.01 - 1.0)).abs() < 1e-9));
/// # Ok::<(), musculotendon::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SavitzkyGolay<T> {
    window: usize,
    /// Weights of the centred fit, over the window.
    interior: Vec<T>,
    /// Weights for the first and last half windows, over the first and last windows.
    start: Vec<Vec<T>>,
    end: Vec<Vec<T>>,
}

impl<T: Float> SavitzkyGolay<T> {
    /// The filter of odd window length `window` (samples), polynomial order
    /// `polynomial_order`, derivative `derivative` (0: smoothing), for samples
    /// `sample_interval` (s) apart (a derivative is per second).
    ///
    /// # Errors
    /// A window even, shorter than polynomial order + 1 or longer than
    /// [`MAX_SAVITZKY_GOLAY_WINDOW`]; a derivative above the polynomial order
    /// (it would be 0); a sample interval that is not a positive normal float.
    pub fn new(
        window: usize,
        polynomial_order: usize,
        derivative: usize,
        sample_interval: T,
    ) -> Result<Self> {
        crate::series::check_sample_interval(sample_interval)?;
        if window.is_multiple_of(2) || window <= polynomial_order || window > MAX_SAVITZKY_GOLAY_WINDOW {
            return Err(Error::InvalidParameter {
                name: "window",
                value: window as f64,
                expected: "odd, above the polynomial order, and at most 1001 samples",
            });
        }
        if derivative > polynomial_order {
            return Err(Error::InvalidParameter {
                name: "derivative",
                value: derivative as f64,
                expected: "at most the polynomial order (above it the derivative is 0)",
            });
        }
        let half = (window / 2) as f64;
        // The design V[j][k] = u_jᵏ at u_j = (j − half)/half, centred and
        // scaled to [−1, 1] (well conditioned), its pseudo-inverse column by column.
        let design = nalgebra::DMatrix::from_fn(window, polynomial_order + 1, |j, k| {
            ((j as f64 - half) / half).powi(k as i32)
        });
        let svd = crate::linalg::svd(design, true, true, "Savitzky-Golay design")?;
        let mut pinv = nalgebra::DMatrix::<f64>::zeros(polynomial_order + 1, window);
        for j in 0..window {
            let mut e = nalgebra::DVector::<f64>::zeros(window);
            e[j] = 1.0;
            let column = crate::linalg::least_squares(&svd, &e, 1e-13, "Savitzky-Golay design")?;
            pinv.set_column(j, &column);
        }
        // The derivative-th derivative of Σ c_k uᵏ at u = τ/half, per
        // (sample interval × half)^derivative.
        let h = sample_interval.to_f64().unwrap_or(f64::NAN);
        let factor = 1.0 / (h * half).powi(derivative as i32);
        let weights_at = |tau: f64| -> Vec<T> {
            (0..window)
                .map(|j| {
                    let w: f64 = (derivative..=polynomial_order)
                        .map(|k| {
                            let falling: f64 = (0..derivative).map(|m| (k - m) as f64).product();
                            pinv[(k, j)] * falling * (tau / half).powi((k - derivative) as i32)
                        })
                        .sum();
                    lit(w * factor)
                })
                .collect()
        };
        let interior = weights_at(0.0);
        let start = (0..window / 2).map(|i| weights_at(i as f64 - half)).collect();
        let end = (0..window / 2).map(|i| weights_at(i as f64 + 1.0)).collect();
        let filter = Self { window, interior, start, end };
        if filter.interior.iter().chain(filter.start.iter().flatten()).all(|w| w.is_finite()) {
            Ok(filter)
        } else {
            Err(Error::NotRepresentable {
                quantity: "Savitzky-Golay weights (sample interval too small?)",
                value: h,
            })
        }
    }

    /// The window length, in samples.
    pub fn window(&self) -> usize {
        self.window
    }

    /// The filtered (smoothed or differentiated) signal, as long as `signal`.
    ///
    /// # Errors
    /// A signal shorter than the window; a non-finite sample (by index); a
    /// result beyond the float's range.
    pub fn apply(&self, signal: &[T]) -> Result<Vec<T>> {
        let (n, w, half) = (signal.len(), self.window, self.window / 2);
        crate::series::check_min_len("signal", signal, w)?;
        check_finite("signal", signal)?;
        let scale = crate::num::power_of_two_scale(crate::num::max_abs(signal));
        let x: Vec<T> = signal.iter().map(|&v| v * scale).collect();
        let dot = |weights: &[T], from: usize| {
            weights.iter().zip(&x[from..from + w]).fold(T::zero(), |a, (&c, &v)| a + c * v)
        };
        let mut out = Vec::with_capacity(n);
        out.extend(self.start.iter().map(|weights| dot(weights, 0)));
        out.extend((half..n - half).map(|i| dot(&self.interior, i - half)));
        out.extend(self.end.iter().map(|weights| dot(weights, n - w)));
        unscale(out, scale)
    }
}

/// The time derivative of an open (non-cyclic) trial after a zero-lag
/// Butterworth low-pass of order `order` at `cutoff` Hz: [`Sos::filtfilt`],
/// then [`series::derivative`](crate::series::derivative) with open ends (a
/// second-order difference at the ends). What a fascicle velocity from raw
/// ultrasound lengths needs: differentiating unfiltered lengths amplifies
/// their noise by 2π f per frequency f.
///
/// # Errors
/// As [`Sos::butterworth`] and [`Sos::filtfilt`]; a derivative beyond the
/// float's range.
pub fn filtered_derivative<T: Float>(
    signal: &[T],
    sampling_rate: T,
    cutoff: T,
    order: usize,
) -> Result<Vec<T>> {
    let smooth = Sos::butterworth(order, Band::LowPass(cutoff), sampling_rate)?.filtfilt(signal)?;
    crate::series::derivative(&smooth, T::one() / sampling_rate, crate::series::Boundary::Open)
}

/// Winter's residual analysis (Winter 2009, Biomechanics and Motor Control of
/// Human Movement, 4th ed., §3.4.4.3), the residual at each cut-off and the
/// cut-off it chooses.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ResidualAnalysis<T> {
    /// The cut-offs tried, in Hz (increasing).
    pub cutoffs: Vec<T>,
    /// R(f_c) = √(mean (x − x̂)²), x̂ the signal low-passed at f_c (a
    /// second-order Butterworth run forward and backward, as Winter's).
    pub residuals: Vec<T>,
    /// The intercept at f_c = 0 of the line fitted to the residuals of the
    /// upper cut-offs (the noise's RMS, where the noise is white).
    pub noise_rms: T,
    /// The cut-off where the residual falls to the intercept, interpolated
    /// between the two cut-offs around it: Winter's choice.
    pub cutoff: T,
}

/// Winter's residual analysis of `signal` sampled at `sampling_rate` Hz over
/// `steps` cut-offs equally spaced from `sampling_rate`/`steps`/4 up to 0.4 ×
/// the sampling rate; the line is fitted to the residuals of the cut-offs
/// above `noise_from` Hz (where only noise is left: Winter takes the upper
/// part of the spectrum).
///
/// # Errors
/// Fewer than 8 or more than 1000 steps; `noise_from` not inside the range
/// tried, or leaving fewer than 3 cut-offs above it; the signal's errors as
/// in [`Sos::filtfilt`]; no cut-off whose residual falls to the intercept.
///
/// # Example
/// ```
/// use musculotendon::signal::residual_analysis;
/// // A 2 Hz movement at 100 Hz with small high-frequency noise.
/// let x: Vec<f64> = (0..500)
///     .map(|i| (i as f64 * 0.02 * std::f64::consts::TAU).sin() + 0.01 * ((i * 7919 % 101) as f64 / 50.0 - 1.0))
///     .collect();
/// let analysis = residual_analysis(&x, 100.0, 40, 20.0)?;
/// assert!(analysis.cutoff > 2.0 && analysis.cutoff < 20.0);
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn residual_analysis<T: Float>(
    signal: &[T],
    sampling_rate: T,
    steps: usize,
    noise_from: T,
) -> Result<ResidualAnalysis<T>> {
    crate::series::check_positive_parameter("sampling_rate", sampling_rate)?;
    if !(8..=1000).contains(&steps) {
        return Err(Error::InvalidParameter {
            name: "steps",
            value: steps as f64,
            expected: "8 to 1000 cut-offs",
        });
    }
    let top = lit::<T>(0.4) * sampling_rate;
    let step = top / lit(steps as f64);
    let cutoffs: Vec<T> = (0..steps).map(|k| step * (lit::<T>(k as f64) + lit(0.25))).collect();
    let above: Vec<usize> = (0..steps).filter(|&k| cutoffs[k] >= noise_from).collect();
    check_parameter("noise_from", noise_from, "inside the cut-offs tried, with 3 or more above it", |_| {
        above.len() >= 3 && noise_from > T::zero()
    })?;
    check_finite("signal", signal)?;
    // In the signal scaled by a power of two (exact; the residuals scale with it).
    let signal_scale = crate::num::power_of_two_scale(crate::num::max_abs(signal));
    let scaled: Vec<T> = signal.iter().map(|&v| v * signal_scale).collect();
    let n = lit::<T>(signal.len() as f64);
    let mut residuals = Vec::with_capacity(steps);
    for &fc in &cutoffs {
        let smooth = Sos::butterworth(2, Band::LowPass(fc), sampling_rate)?.filtfilt(&scaled)?;
        // In the differences scaled by a power of two, so that squares neither overflow nor vanish.
        let d: Vec<T> = scaled.iter().zip(&smooth).map(|(a, b)| *a - *b).collect();
        let scale = crate::num::power_of_two_scale(crate::num::max_abs(&d));
        let ss = d.iter().fold(T::zero(), |s, v| s + (*v * scale) * (*v * scale));
        residuals.push((ss / n).sqrt() / scale);
    }
    // The line through the upper residuals (ordinary least squares in f_c).
    let m = lit::<T>(above.len() as f64);
    let mean_f = above.iter().fold(T::zero(), |s, &k| s + cutoffs[k]) / m;
    let mean_r = above.iter().fold(T::zero(), |s, &k| s + residuals[k]) / m;
    let (sxy, sxx) = above.iter().fold((T::zero(), T::zero()), |(sxy, sxx), &k| {
        let (df, dr) = (cutoffs[k] - mean_f, residuals[k] - mean_r);
        (sxy + df * dr, sxx + df * df)
    });
    let slope = sxy / sxx;
    let noise_rms = mean_r - slope * mean_f;
    // The first cut-off whose residual is at or below the intercept.
    let cutoff = (1..steps)
        .find(|&k| residuals[k] <= noise_rms && residuals[k - 1] > noise_rms)
        .map(|k| {
            let (r0, r1) = (residuals[k - 1], residuals[k]);
            cutoffs[k - 1] + (cutoffs[k] - cutoffs[k - 1]) * (r0 - noise_rms) / (r0 - r1)
        })
        .filter(|c| c.is_finite())
        .ok_or(Error::InvalidInput {
            name: "signal",
            value: crate::num::report(noise_rms / signal_scale),
            expected: "a residual that falls to the noise line's intercept (the value) at some cut-off: more steps, or a lower noise_from",
        })?;
    let unscaled =
        |v: T| crate::series::finite_result("a residual (beyond the float's range)", v / signal_scale);
    let residuals = residuals.into_iter().map(unscaled).collect::<Result<Vec<T>>>()?;
    Ok(ResidualAnalysis { cutoffs, residuals, noise_rms: unscaled(noise_rms)?, cutoff })
}
