//! A labelled lab trial: named channels with units on one uniform time base,
//! from a time column (checked uniform) or a sampling rate; trimming by time,
//! resampling to another rate (linear or cubic), and the crank cycles of an
//! angle channel. It hands out the slices the rest of the crate takes.
//!
//! # Example
//! ```
//! use musculotendon::lab::{Interpolation, LabTrial};
//! let time: Vec<f64> = (0..101).map(|i| i as f64 * 0.01).collect();
//! let mut trial = LabTrial::from_time(&time, 1e-6)?;
//! trial.add_channel("fascicle_length", "m", time.iter().map(|t| 0.05 + 0.005 * t).collect())?;
//! let at_50_hz = trial.resample(50.0, Interpolation::Linear)?.trim(0.2, 0.8)?;
//! assert_eq!(at_50_hz.channel("fascicle_length")?.len(), 31);
//! # Ok::<(), musculotendon::Error>(())
//! ```

use crate::error::{ChannelFault, Error, Result};
use crate::num::lit;
use crate::series::{CubicSpline, check_finite, check_min_len};
use num_traits::Float;
use std::collections::HashMap;

/// One named series of a trial.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Channel<T> {
    /// The channel's name (a marker coordinate, an EMG, a fascicle length).
    pub name: String,
    /// Its unit, as a label ("m", "rad", "V", "N").
    pub unit: String,
    /// Its samples, one per sample of the trial's time base.
    pub values: Vec<T>,
}

/// How [`LabTrial::resample`] reads between samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Interpolation {
    /// Straight lines between samples.
    Linear,
    /// The clamped cubic spline through the samples (C², O(Δt⁴) for smooth
    /// data): the crate's spline, as the adaptive integrator reads its inputs.
    Cubic,
}

/// Named channels on one uniform time base.
#[derive(Clone)]
pub struct LabTrial<T> {
    start_time: T,
    sampling_rate: T,
    samples: usize,
    channels: Vec<Channel<T>>,
    /// Each channel's index by name (a name is found, and a duplicate refused, in constant time).
    index: HashMap<String, usize>,
}

impl<T: core::fmt::Debug> core::fmt::Debug for LabTrial<T> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("LabTrial")
            .field("start_time", &self.start_time)
            .field("sampling_rate", &self.sampling_rate)
            .field("samples", &self.samples)
            .field("channels", &self.channels)
            .finish()
    }
}

/// Trials are equal where their time bases and channels are.
impl<T: PartialEq> PartialEq for LabTrial<T> {
    fn eq(&self, other: &Self) -> bool {
        self.start_time == other.start_time
            && self.sampling_rate == other.sampling_rate
            && self.samples == other.samples
            && self.channels == other.channels
    }
}

fn channel_error(name: &str, fault: ChannelFault) -> Error {
    Error::Channel { channel: name.to_owned(), fault }
}

impl<T: Float> LabTrial<T> {
    /// An empty trial of `samples` samples at `sampling_rate` Hz from `start_time` s.
    ///
    /// # Errors
    /// A sampling rate that is not a positive normal float; a start time not
    /// finite; more than [`MAX_SAMPLES`](crate::series::MAX_SAMPLES) samples.
    pub fn new(start_time: T, sampling_rate: T, samples: usize) -> Result<Self> {
        crate::series::check_positive_parameter("sampling_rate", sampling_rate)?;
        crate::series::check_input("start_time", start_time, "finite (s)", |_| true)?;
        crate::series::check_count("samples", samples, 0, "at most MAX_SAMPLES (2^28)")?;
        Ok(Self { start_time, sampling_rate, samples, channels: Vec::new(), index: HashMap::new() })
    }

    /// The time base of a time column (s): its first time and mean interval,
    /// every time within `tolerance` × the interval of t₀ + i Δt.
    ///
    /// # Errors
    /// Fewer than 2 times; a time not finite or not increasing; a time off the
    /// uniform grid by more than the tolerance ([`Error::OutOfRange`] naming
    /// the sample); a tolerance outside (0, 0.5).
    pub fn from_time(time: &[T], tolerance: T) -> Result<Self> {
        check_min_len("time", time, 2)?;
        check_finite("time", time)?;
        crate::series::check_parameter("tolerance", tolerance, "in (0, 0.5) of the sample interval", |t| {
            t > T::zero() && t < lit(0.5)
        })?;
        let n = time.len();
        let dt = (time[n - 1] - time[0]) / lit((n - 1) as f64);
        crate::series::check_input("time", dt, "increasing (a positive mean interval)", |d| d > T::zero())?;
        let limit = tolerance * dt;
        if let Some(i) = (0..n).find(|&i| (time[i] - (time[0] + dt * lit(i as f64))).abs() > limit) {
            return Err(Error::OutOfRange {
                series: "time",
                index: i,
                value: crate::num::report(time[i]),
                expected: "on the uniform grid t₀ + i Δt within the tolerance (a dropped or repeated frame?)",
            });
        }
        Self::new(time[0], T::one() / dt, n)
    }

    /// Adds channel `name` (unit `unit`) with one finite sample per sample of the trial.
    ///
    /// # Errors
    /// [`Error::Channel`]: a name already used, a length other than the
    /// trial's, a non-finite sample (named).
    pub fn add_channel(&mut self, name: &str, unit: &str, values: Vec<T>) -> Result<()> {
        if self.index.contains_key(name) {
            return Err(channel_error(name, ChannelFault::Duplicate));
        }
        if values.len() != self.samples {
            return Err(channel_error(
                name,
                ChannelFault::Length { found: values.len(), expected: self.samples },
            ));
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(channel_error(name, ChannelFault::NonFinite { sample: i }));
        }
        self.push_checked(Channel { name: name.to_owned(), unit: unit.to_owned(), values });
        Ok(())
    }

    /// Appends a channel already checked (a unique name, the trial's length, finite samples).
    fn push_checked(&mut self, channel: Channel<T>) {
        self.index.insert(channel.name.clone(), self.channels.len());
        self.channels.push(channel);
    }

    /// The samples of channel `name`.
    ///
    /// # Errors
    /// [`Error::Channel`] where there is none of that name (the error lists those there are).
    pub fn channel(&self, name: &str) -> Result<&[T]> {
        self.find(name).map(|c| c.values.as_slice())
    }

    /// The unit of channel `name`.
    ///
    /// # Errors
    /// As [`channel`](Self::channel).
    pub fn unit(&self, name: &str) -> Result<&str> {
        self.find(name).map(|c| c.unit.as_str())
    }

    fn find(&self, name: &str) -> Result<&Channel<T>> {
        self.index.get(name).map(|&i| &self.channels[i]).ok_or_else(|| {
            let available = self.channels.iter().map(|c| c.name.clone()).collect();
            channel_error(name, ChannelFault::Missing { kind: "channel", available })
        })
    }

    /// The channels, in the order added.
    pub fn channels(&self) -> &[Channel<T>] {
        &self.channels
    }

    /// Samples per channel.
    pub fn len(&self) -> usize {
        self.samples
    }

    /// Whether the trial holds no samples.
    pub fn is_empty(&self) -> bool {
        self.samples == 0
    }

    /// The sampling rate, in Hz.
    pub fn sampling_rate(&self) -> T {
        self.sampling_rate
    }

    /// The sample interval, in s (what the crate's trial functions take).
    pub fn sample_interval(&self) -> T {
        T::one() / self.sampling_rate
    }

    /// The time of sample `i`, in s.
    pub fn time_at(&self, i: usize) -> T {
        self.start_time + lit::<T>(i as f64) / self.sampling_rate
    }

    /// The times of the samples, in s.
    pub fn time(&self) -> Vec<T> {
        (0..self.samples).map(|i| self.time_at(i)).collect()
    }

    /// The samples from the first at or after `from` to the last at or before `to` (s).
    ///
    /// # Errors
    /// `from` or `to` not finite, `to` before `from`, or no sample between them.
    pub fn trim(&self, from: T, to: T) -> Result<Self> {
        crate::series::check_input("from", from, "finite (s)", |_| true)?;
        crate::series::check_input("to", to, "finite (s), not before from", |t| t >= from)?;
        let position = |t: T| (t - self.start_time) * self.sampling_rate;
        // (Within a millionth of a sample of a sample time counts as on it.)
        let slack = lit::<T>(1e-6);
        let first = (position(from) - slack).ceil().max(T::zero()).to_usize().unwrap_or(usize::MAX);
        let last = (position(to) + slack).floor().to_f64().unwrap_or(-1.0);
        if last < 0.0 || first >= self.samples || (last as usize) < first {
            return Err(Error::InvalidInput {
                name: "to",
                value: crate::num::report(to),
                expected: "a time range holding at least one sample of the trial",
            });
        }
        let last = (last as usize).min(self.samples - 1);
        let mut out = Self::new(self.time_at(first), self.sampling_rate, last - first + 1)?;
        for c in &self.channels {
            // (The samples were checked when the channel was added: the slice is kept as it is.)
            out.push_checked(Channel {
                name: c.name.clone(),
                unit: c.unit.clone(),
                values: c.values[first..=last].to_vec(),
            });
        }
        Ok(out)
    }

    /// Every channel at `sampling_rate` Hz over the trial's span (from its
    /// start, as many samples as fit), read between samples by `interpolation`.
    ///
    /// # Errors
    /// A sampling rate that is not a positive normal float; a trial of fewer
    /// than 2 samples; more than [`MAX_SAMPLES`](crate::series::MAX_SAMPLES) samples.
    pub fn resample(&self, sampling_rate: T, interpolation: Interpolation) -> Result<Self> {
        crate::series::check_positive_parameter("sampling_rate", sampling_rate)?;
        if self.samples < 2 {
            return Err(Error::SeriesTooShort { series: "trial", needed: 2, found: self.samples });
        }
        let span = lit::<T>((self.samples - 1) as f64) / self.sampling_rate;
        let count = (span * sampling_rate * (T::one() + lit::<T>(1e-12))).floor() + T::one();
        let count =
            count.to_usize().filter(|&c| c <= crate::series::MAX_SAMPLES).ok_or(Error::InvalidParameter {
                name: "sampling_rate",
                value: crate::num::report(sampling_rate),
                expected: "a rate giving at most MAX_SAMPLES (2^28) samples over the trial",
            })?;
        let mut out = Self::new(self.start_time, sampling_rate, count)?;
        let dt = self.sample_interval();
        let times: Vec<T> = (0..count).map(|k| lit::<T>(k as f64) / sampling_rate).collect();
        for c in &self.channels {
            let values = match interpolation {
                Interpolation::Linear => times
                    .iter()
                    .map(|&t| {
                        let position = t / dt;
                        let i = position.to_usize().unwrap_or(0).min(self.samples - 2);
                        let b = (position - lit(i as f64)).min(T::one());
                        c.values[i] + b * (c.values[i + 1] - c.values[i])
                    })
                    .collect(),
                Interpolation::Cubic => {
                    let spline = CubicSpline::new(&c.values, dt);
                    times.iter().map(|&t| spline.at(t).0).collect()
                }
            };
            out.add_channel(&c.name, &c.unit, values)?;
        }
        Ok(out)
    }

    /// The trial in another float type (an f64 trial read from a file for an
    /// f32 model): every time and sample converted to the nearest `U`.
    ///
    /// # Errors
    /// [`Error::Channel`] naming the channel and sample of a value beyond
    /// `U`'s range; a rate or start time that `U` cannot hold.
    ///
    /// # Example
    /// ```
    /// use musculotendon::lab::LabTrial;
    /// let mut trial = LabTrial::new(0.0f64, 100.0, 2)?;
    /// trial.add_channel("force", "N", vec![10.0, 1e300])?;
    /// assert!(trial.convert::<f32>().is_err()); // 1e300 N is beyond f32
    /// # Ok::<(), musculotendon::Error>(())
    /// ```
    pub fn convert<U: Float>(&self) -> Result<LabTrial<U>> {
        let to = |name: &'static str, v: T| -> Result<U> {
            U::from(v).filter(|u| u.is_finite()).ok_or(Error::InvalidInput {
                name,
                value: crate::num::report(v),
                expected: "representable in the target float type",
            })
        };
        let mut out = LabTrial::new(
            to("start_time", self.start_time)?,
            to("sampling_rate", self.sampling_rate)?,
            self.samples,
        )?;
        for c in &self.channels {
            let values: Vec<U> = c.values.iter().map(|&v| U::from(v).unwrap_or_else(U::infinity)).collect();
            out.add_channel(&c.name, &c.unit, values)?;
        }
        Ok(out)
    }

    /// The complete crank cycles of angle channel `name` (unwrapped,
    /// increasing crank angles in rad): [`cycle::split_cycles`](crate::cycle::split_cycles).
    ///
    /// # Errors
    /// As [`channel`](Self::channel) and [`cycle::split_cycles`](crate::cycle::split_cycles).
    pub fn cycles(&self, name: &str) -> Result<Vec<crate::cycle::CycleSpan>>
    where
        T: num_traits::FloatConst,
    {
        crate::cycle::split_cycles(self.channel(name)?)
    }
}

crate::persist::serde_via_constructor!(
    LabTrial { start_time: T, sampling_rate: T, samples: usize, channels: Vec<Channel<T>> },
    |s| Record {
        start_time: s.start_time,
        sampling_rate: s.sampling_rate,
        samples: s.samples,
        channels: s.channels.clone(),
    },
    |r| {
        let mut trial = LabTrial::new(r.start_time, r.sampling_rate, r.samples)?;
        for c in r.channels {
            trial.add_channel(&c.name, &c.unit, c.values)?;
        }
        Ok(trial)
    },
);
