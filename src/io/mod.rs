//! Lab files in and out: C3D, OpenSim's `.sto`/`.mot`/`.trc`/`.osim` and
//! MuscleAnalysis outputs, and CSV (the `io` cargo feature, on by default).
//!
//! Every reader gives SI values with their units: lengths in m (a C3D's or
//! TRC's mm, a CSV's `[mm]` column converted), angles in rad (a `.mot`
//! written `inDegrees=yes` converted for the columns that are angles), forces
//! in N, times in s. Tables of samples come as a [`Table`] (a time column and
//! labelled columns, as the file gives them, uniform or not) that
//! [`Table::to_trial`] turns into a [`LabTrial`] after checking that the time
//! base is uniform; markers come as [`Markers`].
//!
//! Every reader has a twin that parses bytes or text already in memory
//! (`parse_*`), and no reader panics on any input: a truncated or corrupt
//! file, a wrong header, a non-numeric cell, a missing column, an unsupported
//! muscle type is an [`Error::Format`] or [`Error::Unsupported`] naming the
//! file and, for text, the line (fuzzed in `tests/io_fuzz.rs`). What each
//! reader supports and rejects is in `docs/lab-data.md`.
//!
//! | format | read | write | module |
//! |---|---|---|---|
//! | OpenSim `.sto`, `.mot` (Storage and `TimeSeriesTable` headers) | [`read_sto`] | [`write_sto`] | [`sto`] |
//! | OpenSim `.trc` markers | [`read_trc`] | — | [`trc`] |
//! | C3D markers and analog channels (Intel, DEC, MIPS; integer and float) | [`read_c3d`] | [`write_c3d`] | [`c3d`] |
//! | OpenSim `.osim` muscles | [`read_osim`] | — | [`osim`] |
//! | MuscleAnalysis `*_Length.sto`, `*_MomentArm_*.sto` | [`MuscleAnalysis::read`] | — | [`muscle_analysis`] |
//! | CSV with a header row | [`read_csv`] | [`write_csv`] | [`csv`](mod@csv) |
//!
//! # Example
//! ```
//! use musculotendon::io::{self, Angles};
//! let text = "name\nversion=1\ninDegrees=yes\nendheader\ntime\tknee\tpelvis_tx\n0\t90\t0.1\n0.01\t45\t0.2\n";
//! let storage = io::sto::parse_sto("ik.mot", text, Angles::Columns(&["knee"]))?;
//! let trial = storage.table.to_trial(1e-6)?;
//! assert!((trial.channel("knee")?[0] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
//! assert_eq!(trial.unit("knee")?, "rad");
//! # Ok::<(), musculotendon::Error>(())
//! ```

pub mod c3d;
pub mod csv;
pub mod muscle_analysis;
pub mod osim;
pub mod sto;
pub mod trc;

pub use c3d::{C3d, read_c3d, write_c3d};
pub use csv::{CsvOptions, TimeBase, read_csv, write_csv};
pub use muscle_analysis::MuscleAnalysis;
pub use osim::{OsimModel, OsimMuscle, read_osim};
pub use sto::{Angles, Storage, read_sto, write_sto};
pub use trc::read_trc;

use crate::error::{Error, FormatFault, IoFault, Result, TimeFault};
use crate::lab::LabTrial;
use num_traits::Float;
use std::path::Path;

/// The largest file a reader reads (1 GiB): larger is an [`Error::Io`], not
/// an allocation that fails.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// The bytes of file `path`, at most [`MAX_FILE_BYTES`].
pub(crate) fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    let file = path.display().to_string();
    let io = |e: std::io::Error| Error::Io { file: file.clone(), fault: e.into() };
    let size = std::fs::metadata(path).map_err(io)?.len();
    if size > MAX_FILE_BYTES {
        return Err(Error::Io { file, fault: IoFault::TooLarge { bytes: size, limit: MAX_FILE_BYTES } });
    }
    std::fs::read(path).map_err(io)
}

/// The text of file `path` (UTF-8; a byte that is not is an [`Error::Format`] naming its line).
pub(crate) fn read_text(path: &Path) -> Result<String> {
    let bytes = read_bytes(path)?;
    text_of(&path.display().to_string(), bytes)
}

/// `bytes` as UTF-8 text, or the line of the first byte that is not.
pub(crate) fn text_of(file: &str, bytes: Vec<u8>) -> Result<String> {
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line = e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        format_error(file, Some(line), FormatFault::NotText { byte: at })
    })
}

/// Writes `bytes` to `path`.
pub(crate) fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    std::fs::write(path, bytes).map_err(|e| Error::Io { file: path.display().to_string(), fault: e.into() })
}

/// An [`Error::Format`] of `file` at `line`.
pub(crate) fn format_error(file: &str, line: Option<usize>, fault: FormatFault) -> Error {
    Error::Format { file: file.to_owned(), line, fault }
}

/// A [`FormatFault::Contents`]: the crate's own error about what a file's contents built.
pub(crate) fn contents(e: Error) -> FormatFault {
    FormatFault::Contents(Box::new(e))
}

/// A cell of a text table as a number: a decimal or exponent float, `nan`,
/// `inf` (any case), or an empty cell where the format allows one (as NaN).
pub(crate) fn parse_cell(text: &str, empty_is_nan: bool) -> Option<f64> {
    let t = text.trim();
    if t.is_empty() {
        return empty_is_nan.then_some(f64::NAN);
    }
    if let Ok(v) = t.parse::<f64>() {
        return Some(v);
    }
    // OpenSim and MSVC print NaN as "nan", "-nan", "NaN", "-nan(ind)" or "1.#QNAN".
    let lower = t.to_ascii_lowercase();
    let unsigned = lower.trim_start_matches(['-', '+']);
    if unsigned == "nan"
        || unsigned.starts_with("nan(")
        || lower.ends_with(".#qnan")
        || lower.ends_with(".#ind")
    {
        return Some(f64::NAN);
    }
    None
}

/// A unit label as SI: the SI label and the factor that converts a value in
/// `unit` into it (mm → m × 10⁻³, deg → rad × π/180, ms → s, kN → N, N·mm →
/// N·m, mV → V, …). `None` for a unit the table does not know, which a
/// reader then keeps as given.
pub fn to_si(unit: &str) -> Option<(&'static str, f64)> {
    let deg = core::f64::consts::PI / 180.0;
    Some(match unit.trim() {
        "m" => ("m", 1.0),
        "mm" => ("m", 1e-3),
        "cm" => ("m", 1e-2),
        "rad" => ("rad", 1.0),
        "deg" | "degrees" | "°" => ("rad", deg),
        "s" => ("s", 1.0),
        "ms" => ("s", 1e-3),
        "m/s" => ("m/s", 1.0),
        "mm/s" => ("m/s", 1e-3),
        "rad/s" => ("rad/s", 1.0),
        "deg/s" | "°/s" => ("rad/s", deg),
        "N" => ("N", 1.0),
        "kN" => ("N", 1e3),
        "N·m" | "Nm" | "N.m" | "N*m" => ("N·m", 1.0),
        "N·mm" | "Nmm" | "N.mm" | "N*mm" => ("N·m", 1e-3),
        "V" => ("V", 1.0),
        "mV" => ("V", 1e-3),
        "µV" | "uV" | "μV" => ("V", 1e-6),
        "Hz" => ("Hz", 1.0),
        "Pa" => ("Pa", 1.0),
        "MPa" => ("Pa", 1e6),
        _ => return None,
    })
}

/// The cells of a line of a delimited text table: split at tabs where the
/// line has one (OpenSim's delimiter; cells may then be empty), else at runs
/// of spaces; each cell trimmed, a trailing `\r` dropped.
pub(crate) fn cells(line: &str) -> Vec<&str> {
    let line = line.strip_suffix('\r').unwrap_or(line);
    if line.contains('\t') {
        line.split('\t').map(str::trim).collect()
    } else {
        line.split_whitespace().collect()
    }
}

/// The rows of a text table from line index `start` of `lines` (0-based
/// index; lines are named from 1 in errors): blank lines skipped, column
/// `time_cell` the time, the `width` cells after it the values (cells past
/// them must be empty; an empty value is NaN where `empty_is_nan`).
pub(crate) fn parse_rows(
    file: &str,
    lines: &[&str],
    start: usize,
    time_cell: usize,
    table: Table,
    empty_is_nan: bool,
) -> Result<Table> {
    let mut table = table;
    let width = table.labels.len();
    let mut row = vec![0.0; width];
    let mut line_numbers = Vec::new();
    for (k, line) in lines.iter().enumerate().skip(start) {
        let line_no = k + 1;
        let c = cells(line);
        if c.iter().all(|c| c.is_empty()) {
            continue;
        }
        let values = c.get(time_cell + 1..).unwrap_or(&[]);
        // The cells up to the last non-empty one (a trailing tab leaves an empty cell).
        let found = values.iter().rposition(|v| !v.is_empty()).map_or(0, |i| i + 1);
        if c.len() <= time_cell || found > width || (!empty_is_nan && found < width) {
            return Err(format_error(file, Some(line_no), FormatFault::RowLength { found, expected: width }));
        }
        let time = parse_cell(c[time_cell], false).ok_or_else(|| {
            format_error(
                file,
                Some(line_no),
                FormatFault::NotANumber { field: "the time".into(), text: c[time_cell].to_owned() },
            )
        })?;
        for (j, slot) in row.iter_mut().enumerate() {
            let text = values.get(j).copied().unwrap_or("");
            *slot = parse_cell(text, empty_is_nan).ok_or_else(|| {
                format_error(
                    file,
                    Some(line_no),
                    FormatFault::NotANumber {
                        field: format!("column `{}`", table.labels[j]),
                        text: text.to_owned(),
                    },
                )
            })?;
        }
        table.push_row(time, &row).map_err(|e| format_error(file, Some(line_no), contents(e)))?;
        line_numbers.push(line_no);
    }
    Ok(table.with_source(file, line_numbers))
}

/// Where a table's rows came from, so a bad row is named by its line.
#[derive(Debug, Clone)]
struct Source {
    file: String,
    /// The line (from 1) of each row.
    lines: Vec<usize>,
}

/// A table of samples as a file gives them: a time column (s) and labelled
/// columns with their units, one row per time.
///
/// The times need not be uniform (OpenSim's forward simulations write
/// adaptive steps); [`to_trial`](Self::to_trial) checks that they are before
/// it hands out a [`LabTrial`].
#[derive(Debug, Clone)]
pub struct Table {
    /// The column labels, the time column excluded.
    pub labels: Vec<String>,
    /// The columns' units, SI where the reader converted them ("" where the file gives none).
    pub units: Vec<String>,
    /// The times, in s.
    pub time: Vec<f64>,
    /// The columns, one per label, one value per time (NaN where a file leaves a cell empty).
    pub columns: Vec<Vec<f64>>,
    source: Source,
}

/// Tables are equal where their labels, units, times and columns are (wherever they were read from).
impl PartialEq for Table {
    fn eq(&self, other: &Self) -> bool {
        self.labels == other.labels
            && self.units == other.units
            && self.time == other.time
            && self.columns == other.columns
    }
}

impl Table {
    /// A table of `labels` with `units`; rows are added with [`push_row`](Self::push_row).
    ///
    /// # Errors
    /// Labels and units of different lengths; a label used twice.
    pub fn new(labels: Vec<String>, units: Vec<String>) -> Result<Self> {
        if units.len() != labels.len() {
            return Err(Error::LengthMismatch {
                series: "units",
                reference: "labels",
                expected: labels.len(),
                found: units.len(),
            });
        }
        if let Some(i) = (1..labels.len()).find(|&i| labels[..i].contains(&labels[i])) {
            return Err(Error::Channel {
                channel: labels[i].clone(),
                fault: crate::error::ChannelFault::Duplicate,
            });
        }
        let columns = vec![Vec::new(); labels.len()];
        Ok(Self {
            labels,
            units,
            time: Vec::new(),
            columns,
            source: Source { file: String::new(), lines: Vec::new() },
        })
    }

    /// Appends a row: its time (s) and one value per column.
    ///
    /// # Errors
    /// A row of another width than the labels; more than
    /// [`MAX_SAMPLES`](crate::series::MAX_SAMPLES) rows.
    pub fn push_row(&mut self, time: f64, values: &[f64]) -> Result<()> {
        if values.len() != self.labels.len() {
            return Err(Error::LengthMismatch {
                series: "values",
                reference: "labels",
                expected: self.labels.len(),
                found: values.len(),
            });
        }
        crate::series::check_count("rows", self.time.len() + 1, 0, "at most MAX_SAMPLES (2^28)")?;
        self.time.push(time);
        for (c, &v) in self.columns.iter_mut().zip(values) {
            c.push(v);
        }
        let line = self.source.lines.last().map_or(1, |l| l + 1);
        self.source.lines.push(line);
        Ok(())
    }

    /// The table of every channel of `trial`, with their units.
    pub fn from_trial<T: Float>(trial: &LabTrial<T>) -> Self {
        let channels = trial.channels();
        Self {
            labels: channels.iter().map(|c| c.name.clone()).collect(),
            units: channels.iter().map(|c| c.unit.clone()).collect(),
            time: (0..trial.len()).map(|i| crate::num::report(trial.time_at(i))).collect(),
            columns: channels
                .iter()
                .map(|c| c.values.iter().map(|&v| crate::num::report(v)).collect())
                .collect(),
            source: Source { file: String::new(), lines: (1..=trial.len()).collect() },
        }
    }

    /// Rows.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether the table has no rows.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// The column labelled `label`.
    ///
    /// # Errors
    /// [`Error::Channel`] where there is none (the error lists those there are).
    pub fn column(&self, label: &str) -> Result<&[f64]> {
        self.index(label).map(|i| self.columns[i].as_slice())
    }

    /// The unit of column `label`.
    ///
    /// # Errors
    /// As [`column`](Self::column).
    pub fn unit(&self, label: &str) -> Result<&str> {
        self.index(label).map(|i| self.units[i].as_str())
    }

    fn index(&self, label: &str) -> Result<usize> {
        self.labels.iter().position(|l| l == label).ok_or_else(|| Error::Channel {
            channel: label.to_owned(),
            fault: crate::error::ChannelFault::Missing { kind: "column", available: self.labels.clone() },
        })
    }

    /// The file line of row `row` (from 1), for errors.
    fn line_of(&self, row: usize) -> Option<usize> {
        self.source.lines.get(row).copied()
    }

    fn file(&self) -> &str {
        &self.source.file
    }

    /// The table as a [`LabTrial`]: the times checked uniform within
    /// `tolerance` × the sample interval, every cell finite.
    ///
    /// # Errors
    /// [`Error::Format`] naming the file and line of a time off the uniform
    /// grid (a dropped or repeated frame), a time that does not increase or a
    /// cell that is empty or not finite (and its column); fewer than 2 rows;
    /// a tolerance outside (0, 0.5).
    pub fn to_trial(&self, tolerance: f64) -> Result<LabTrial<f64>> {
        let mut trial = self.time_base(tolerance)?;
        for (c, label) in self.labels.iter().enumerate() {
            let values = &self.columns[c];
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return Err(format_error(
                    self.file(),
                    self.line_of(i),
                    FormatFault::NonFinite { item: format!("column `{label}`"), time: Some(self.time[i]) },
                ));
            }
            trial.add_channel(label, &self.units[c], values.clone())?;
        }
        Ok(trial)
    }

    /// The table resampled at `rate` (Hz) onto a uniform time base from its
    /// first time to its last, every column through OpenSim's `SimmSpline` of
    /// its samples ([`OpenSimFunction`](crate::opensim::OpenSimFunction)): what
    /// a table of non-uniform times (an OpenSim forward simulation's states,
    /// which [`to_trial`](Self::to_trial) refuses) becomes a trial by, said out
    /// loud, with the [`Resampling`] reported.
    ///
    /// # Errors
    /// A rate not finite or ≤ 0, or one that would make more than 64 samples
    /// per row read (and at least 2 rows), or rows closer than 10⁻⁷ s
    /// ([`Error::InvalidInput`]); a time that does not increase or a cell that
    /// is not finite ([`Error::Format`] naming the file and line).
    pub fn resample(&self, rate: f64) -> Result<(LabTrial<f64>, Resampling)> {
        crate::series::check_input("rate", rate, "finite and > 0 Hz", |r| r > 0.0)?;
        crate::series::check_min_len("time", &self.time, 2)?;
        if let Some(i) = self.time.iter().position(|t| !t.is_finite()) {
            return Err(format_error(self.file(), self.line_of(i), FormatFault::Time(TimeFault::NonFinite)));
        }
        if let Some(i) = self.time.windows(2).position(|w| w[1] <= w[0]) {
            return Err(format_error(
                self.file(),
                self.line_of(i + 1),
                FormatFault::Time(TimeFault::NotIncreasing),
            ));
        }
        // OpenSim's SimmSpline widens intervals below 10⁻⁷ s: it would not pass through such rows.
        if let Some(i) = self.time.windows(2).position(|w| w[1] - w[0] < 1e-7) {
            return Err(Error::InvalidInput {
                name: "time",
                value: self.time[i + 1] - self.time[i],
                expected: "rows at least 1e-7 s apart (a SimmSpline through closer ones is not exact): drop the repeated row",
            });
        }
        let (first, last) = (self.time[0], self.time[self.time.len() - 1]);
        // Bounded by what is there: at most 64 samples per row read.
        let limit = 64.0 * self.time.len() as f64;
        let span = (last - first) * rate;
        if !(span.is_finite() && span + 1.0 <= limit) {
            return Err(Error::InvalidInput {
                name: "rate",
                value: rate,
                expected: "at most 64 resampled samples per row of the table",
            });
        }
        let samples = (span * (1.0 + 1e-12)).floor() as usize + 1;
        let mut trial = LabTrial::new(first, rate, samples)?;
        let dt = 1.0 / rate;
        for (c, label) in self.labels.iter().enumerate() {
            let values = &self.columns[c];
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return Err(format_error(
                    self.file(),
                    self.line_of(i),
                    FormatFault::NonFinite { item: format!("column `{label}`"), time: Some(self.time[i]) },
                ));
            }
            let spline = crate::opensim::OpenSimFunction::simm_spline(self.time.clone(), values.clone())?;
            let resampled = (0..samples).map(|k| spline.value(first + dt * k as f64)).collect();
            trial.add_channel(label, &self.units[c], resampled)?;
        }
        let intervals = self.time.windows(2).map(|w| w[1] - w[0]);
        let smallest_interval = intervals.clone().fold(f64::INFINITY, f64::min);
        let largest_interval = intervals.fold(0.0, f64::max);
        Ok((trial, Resampling { rows: self.len(), samples, rate, smallest_interval, largest_interval }))
    }

    /// The uniform time base of the table's times (a trial without channels), as [`to_trial`](Self::to_trial).
    fn time_base(&self, tolerance: f64) -> Result<LabTrial<f64>> {
        LabTrial::from_time(&self.time, tolerance).map_err(|e| match e {
            Error::OutOfRange { index, value, .. } => format_error(
                self.file(),
                self.line_of(index),
                FormatFault::Time(TimeFault::OffGrid { time: value }),
            ),
            Error::NonFinite { index, .. } => {
                format_error(self.file(), self.line_of(index), FormatFault::Time(TimeFault::NonFinite))
            }
            Error::InvalidInput { name: "time", .. } => {
                format_error(self.file(), None, FormatFault::Time(TimeFault::NotIncreasing))
            }
            other => other,
        })
    }

    fn with_source(mut self, file: &str, lines: Vec<usize>) -> Self {
        self.source = Source { file: file.to_owned(), lines };
        self
    }

    /// Converts the column at `c` from `unit` to SI where [`to_si`] knows it.
    fn convert_to_si(&mut self, c: usize) {
        if let Some((si, factor)) = to_si(&self.units[c]) {
            if factor != 1.0 {
                self.columns[c].iter_mut().for_each(|v| *v *= factor);
            }
            self.units[c] = si.to_owned();
        }
    }
}

/// What [`Table::resample`] did: from how many rows at which intervals to how
/// many samples at which rate.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Resampling {
    /// Rows of the table.
    pub rows: usize,
    /// Samples of the trial.
    pub samples: usize,
    /// The trial's rate, in Hz.
    pub rate: f64,
    /// The table's shortest interval between rows, in s.
    pub smallest_interval: f64,
    /// The table's longest interval between rows, in s.
    pub largest_interval: f64,
}

/// A table is stored as its labels, units, times and columns, and read back
/// through [`Table::new`] and [`Table::push_row`] (labels unique, every column
/// as long as the times).
#[cfg(feature = "serde")]
impl serde::Serialize for Table {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> core::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut s = serializer.serialize_struct("Table", 4)?;
        s.serialize_field("labels", &self.labels)?;
        s.serialize_field("units", &self.units)?;
        s.serialize_field("time", &self.time)?;
        s.serialize_field("columns", &self.columns)?;
        s.end()
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for Table {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> core::result::Result<Self, D::Error> {
        #[derive(serde::Deserialize)]
        #[serde(rename = "Table", deny_unknown_fields)]
        struct Record {
            labels: Vec<String>,
            units: Vec<String>,
            time: Vec<f64>,
            columns: Vec<Vec<f64>>,
        }
        let r = Record::deserialize(deserializer)?;
        let build = move || -> Result<Table> {
            let mut table = Table::new(r.labels, r.units)?;
            if r.columns.len() != table.labels.len() {
                return Err(Error::LengthMismatch {
                    series: "columns",
                    reference: "labels",
                    expected: table.labels.len(),
                    found: r.columns.len(),
                });
            }
            if let Some(c) = r.columns.iter().position(|c| c.len() != r.time.len()) {
                return Err(Error::Channel {
                    channel: table.labels[c].clone(),
                    fault: crate::error::ChannelFault::Length {
                        found: r.columns[c].len(),
                        expected: r.time.len(),
                    },
                });
            }
            let mut row = vec![0.0; table.labels.len()];
            for (i, &t) in r.time.iter().enumerate() {
                for (slot, c) in row.iter_mut().zip(&r.columns) {
                    *slot = c[i];
                }
                table.push_row(t, &row)?;
            }
            Ok(table)
        };
        build().map_err(serde::de::Error::custom)
    }
}

/// How [`Markers::to_trial`] treats a missing marker sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Gaps {
    /// A missing sample is an error naming the marker and the frame.
    Reject,
    /// Gaps of at most `max_frames` consecutive frames between two present
    /// samples are filled by straight lines (as Vicon's and Qualisys's
    /// gap fill does); a longer gap, or one at either end, is an error.
    Linear {
        /// The longest gap filled, in frames.
        max_frames: usize,
    },
}

/// Marker trajectories: positions in m at a uniform rate, NaN where a marker
/// is missing (a C3D's negative residual, a TRC's empty cell).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Markers {
    /// The marker labels.
    pub labels: Vec<String>,
    /// The frame rate, in Hz.
    pub rate: f64,
    /// The time of the first frame, in s.
    pub start_time: f64,
    /// Per marker, per frame: x, y, z in m (NaN where missing).
    pub positions: Vec<Vec<[f64; 3]>>,
}

impl Markers {
    /// Frames.
    pub fn frames(&self) -> usize {
        self.positions.first().map_or(0, Vec::len)
    }

    /// The trajectory of marker `label`.
    ///
    /// # Errors
    /// [`Error::Channel`] where there is none.
    pub fn marker(&self, label: &str) -> Result<&[[f64; 3]]> {
        self.labels
            .iter()
            .position(|l| l == label)
            .and_then(|i| self.positions.get(i))
            .map(Vec::as_slice)
            .ok_or_else(|| Error::Channel {
                channel: label.to_owned(),
                fault: crate::error::ChannelFault::Missing { kind: "marker", available: self.labels.clone() },
            })
    }

    /// The markers as a [`LabTrial`]: channels `LABEL.x`, `LABEL.y`,
    /// `LABEL.z` in m, gaps treated as `gaps` says.
    ///
    /// # Errors
    /// [`Error::Channel`] naming the marker and frame of a gap `gaps` does not
    /// fill; a rate that is not a positive normal float.
    pub fn to_trial(&self, gaps: Gaps) -> Result<LabTrial<f64>> {
        let mut trial = LabTrial::new(self.start_time, self.rate, self.frames())?;
        for (label, positions) in self.labels.iter().zip(&self.positions) {
            for (axis, name) in ["x", "y", "z"].iter().enumerate() {
                let mut values: Vec<f64> = positions.iter().map(|p| p[axis]).collect();
                fill_gaps(&mut values, gaps).map_err(|frame| Error::Channel {
                    channel: label.clone(),
                    fault: crate::error::ChannelFault::Gap { frame },
                })?;
                trial.add_channel(&format!("{label}.{name}"), "m", values)?;
            }
        }
        Ok(trial)
    }
}

/// Fills the NaN runs of `values` as `gaps` says; `Err(first frame)` of a run it does not fill.
fn fill_gaps(values: &mut [f64], gaps: Gaps) -> core::result::Result<(), usize> {
    let mut i = 0;
    while i < values.len() {
        if values[i].is_finite() {
            i += 1;
            continue;
        }
        let start = i;
        while i < values.len() && !values[i].is_finite() {
            i += 1;
        }
        let fillable = match gaps {
            Gaps::Reject => false,
            Gaps::Linear { max_frames } => start > 0 && i < values.len() && i - start <= max_frames,
        };
        if !fillable {
            return Err(start);
        }
        let (a, b) = (values[start - 1], values[i]);
        let span = (i - start + 1) as f64;
        for (k, v) in values[start..i].iter_mut().enumerate() {
            *v = a + (b - a) * ((k + 1) as f64 / span);
        }
    }
    Ok(())
}

/// Shortest round-trip decimal of `v` (what the writers print).
pub(crate) fn decimal(v: f64) -> String {
    if v.is_nan() { "NaN".to_owned() } else { format!("{v}") }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn gaps_fill_linearly_within_the_limit_and_name_the_frame_beyond_it() {
        let mut v = [1.0, f64::NAN, f64::NAN, 4.0, 5.0];
        fill_gaps(&mut v, Gaps::Linear { max_frames: 2 }).unwrap();
        assert_relative_eq!(v[1], 2.0, max_relative = 1e-15);
        assert_relative_eq!(v[2], 3.0, max_relative = 1e-15);
        let mut v = [1.0, f64::NAN, f64::NAN, 4.0];
        assert_eq!(fill_gaps(&mut v, Gaps::Linear { max_frames: 1 }), Err(1));
        let mut v = [f64::NAN, 1.0];
        assert_eq!(fill_gaps(&mut v, Gaps::Linear { max_frames: 5 }), Err(0));
        let mut v = [1.0, f64::NAN];
        assert_eq!(fill_gaps(&mut v, Gaps::Reject), Err(1));
    }

    #[test]
    fn units_convert_to_si() {
        assert_eq!(to_si("mm"), Some(("m", 1e-3)));
        assert_eq!(to_si("Nmm"), Some(("N·m", 1e-3)));
        assert_relative_eq!(to_si("deg").unwrap().1 * 180.0, core::f64::consts::PI, max_relative = 1e-15);
        assert_eq!(to_si("furlong"), None);
    }

    #[test]
    fn cells_parse_as_opensim_and_msvc_print_them() {
        assert_eq!(parse_cell(" 1.5e-3 ", false), Some(1.5e-3));
        assert!(parse_cell("-nan(ind)", false).unwrap().is_nan());
        assert!(parse_cell("1.#QNAN", false).unwrap().is_nan());
        assert!(parse_cell("", true).unwrap().is_nan());
        assert_eq!(parse_cell("", false), None);
        assert_eq!(parse_cell("1,5", false), None);
        assert_eq!(parse_cell("banana", false), None);
    }
}
