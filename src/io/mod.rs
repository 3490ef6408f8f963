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
//! (`parse_*`), and no reader panics, hangs or takes memory beyond its bound on
//! any input: a truncated or corrupt file, a header that lies about its
//! counts, a non-numeric or infinite cell, a missing column, an unsupported
//! muscle type is an [`Error::Format`] or [`Error::Unsupported`] naming the
//! file and, for text, the line (fuzzed in `tests/io_fuzz.rs` and
//! `tests/hostile.rs`). Readers read regular files only, at most
//! [`MAX_FILE_BYTES`]; a text reader at most [`MAX_COLUMNS`] columns; peak
//! memory is at most 8 × the file's size + 16 MiB beyond the file's bytes.
//! Every writer writes what its reader reads back unchanged, or refuses
//! with [`Error::Unwritable`] naming what the format cannot hold. What each
//! reader supports and rejects is in `docs/lab-data.md`, the limits in
//! `docs/reliability.md`.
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

use crate::error::{Error, FormatFault, IoFault, Result, TimeFault, WriteFault};
use crate::lab::LabTrial;
use num_traits::Float;
use std::collections::HashMap;
use std::path::Path;

/// The largest file a reader reads (1 GiB): larger is an [`Error::Io`], not
/// an allocation that fails.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// The bytes of file `path`, at most [`MAX_FILE_BYTES`]: a regular file only
/// (a FIFO, a device such as `/dev/zero`, a socket or a directory is an
/// [`IoFault::NotRegularFile`], checked before the file is opened, so that a
/// FIFO without a writer cannot block the call, and again on the opened
/// handle), and the limit applied to the bytes actually read, whatever the
/// metadata said.
pub(crate) fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    use std::io::Read;
    let file = path.display().to_string();
    let io = |e: std::io::Error| Error::Io { file: file.clone(), fault: e.into() };
    let regular = |metadata: &std::fs::Metadata| -> Result<()> {
        let kind = metadata.file_type();
        if kind.is_file() {
            return Ok(());
        }
        let kind = if kind.is_dir() { "a directory" } else { special_kind(&kind) };
        Err(Error::Io { file: file.clone(), fault: IoFault::NotRegularFile { kind } })
    };
    regular(&std::fs::metadata(path).map_err(io)?)?;
    let handle = std::fs::File::open(path).map_err(io)?;
    let metadata = handle.metadata().map_err(io)?;
    regular(&metadata)?;
    let too_large = |bytes: u64| Error::Io {
        file: file.clone(),
        fault: IoFault::TooLarge { bytes, limit: MAX_FILE_BYTES },
    };
    if metadata.len() > MAX_FILE_BYTES {
        return Err(too_large(metadata.len()));
    }
    // The size the metadata gave as a capacity hint only (a file may grow while read).
    let mut bytes = Vec::with_capacity(metadata.len() as usize);
    handle.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// What a file that is neither regular nor a directory is, in words.
fn special_kind(kind: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if kind.is_char_device() {
            return "a character device";
        }
        if kind.is_block_device() {
            return "a block device";
        }
        if kind.is_socket() {
            return "a socket";
        }
    }
    let _ = kind;
    "not a regular file"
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

/// A cell of a text table as a number: a decimal or exponent float, `nan`
/// (any case, and the spellings OpenSim and MSVC print), or an empty cell
/// where the format allows one (as NaN). An infinity (`inf`, or a decimal
/// beyond the float's range such as `1e999`) is parsed as one: [`number_cell`]
/// refuses it.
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

/// A value cell of a text table, as every text reader reads one: a finite
/// number, or NaN (a missing sample: `nan`, or an empty cell where
/// `empty_is_nan`); an infinity is [`FormatFault::NonFinite`] and any other
/// text [`FormatFault::NotANumber`], both naming `field` (and the row's `time`).
pub(crate) fn number_cell(
    text: &str,
    empty_is_nan: bool,
    field: impl FnOnce() -> String,
    time: Option<f64>,
) -> core::result::Result<f64, FormatFault> {
    match parse_cell(text, empty_is_nan) {
        Some(v) if v.is_infinite() => Err(FormatFault::NonFinite { item: field(), time }),
        Some(v) => Ok(v),
        None => Err(FormatFault::NotANumber { field: field(), text: text.trim().to_owned() }),
    }
}

/// A time cell of a text table: a finite number ([`FormatFault::Time`] for a
/// NaN or an infinity, [`FormatFault::NotANumber`] for other text).
pub(crate) fn time_cell(text: &str) -> core::result::Result<f64, FormatFault> {
    match parse_cell(text, false) {
        Some(t) if t.is_finite() => Ok(t),
        Some(_) => Err(FormatFault::Time(TimeFault::NonFinite)),
        None => Err(FormatFault::NotANumber { field: "the time".into(), text: text.trim().to_owned() }),
    }
}

/// The most columns a text reader reads (2²⁰): a header of more is an
/// [`Error::Format`] before a label is stored.
pub const MAX_COLUMNS: usize = 1 << 20;

/// The most `key=value` lines a `.sto` header keeps (2¹⁶): more is an
/// [`Error::Format`] (OpenSim's headers hold a few dozen).
pub const MAX_HEADER_ENTRIES: usize = 1 << 16;

/// Refuses a header of more than [`MAX_COLUMNS`] cells (`cells` counted before they are stored).
pub(crate) fn check_columns(file: &str, line: usize, cells: usize) -> Result<()> {
    if cells > MAX_COLUMNS {
        return Err(format_error(
            file,
            Some(line),
            FormatFault::Oversized { what: format!("a header of {cells} columns (at most {MAX_COLUMNS})") },
        ));
    }
    Ok(())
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

/// How many cells [`cells`] splits `line` into, counted without storing them.
pub(crate) fn cell_count(line: &str) -> usize {
    let line = line.strip_suffix('\r').unwrap_or(line);
    if line.contains('\t') { line.split('\t').count() } else { line.split_whitespace().count() }
}

/// The lines of `text`, each with its number (from 1), one at a time (a
/// reader never holds a list of every line).
pub(crate) fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines().enumerate().map(|(k, l)| (k + 1, l))
}

/// The rows of a text table from `lines` (numbered from 1, as errors name
/// them): blank lines skipped, column `time_column` the time, the `width` cells
/// after it the values (cells past them must be empty; an empty value is NaN
/// where `empty_is_nan`). Every cell as [`number_cell`] reads it.
pub(crate) fn parse_rows<'t>(
    file: &str,
    lines: impl Iterator<Item = (usize, &'t str)>,
    time_column: usize,
    table: Table,
    empty_is_nan: bool,
) -> Result<Table> {
    let mut table = table;
    let width = table.labels.len();
    let mut row = vec![0.0; width];
    for (line_no, line) in lines {
        let at = |fault| format_error(file, Some(line_no), fault);
        let c = cells(line);
        if c.iter().all(|c| c.is_empty()) {
            continue;
        }
        let values = c.get(time_column + 1..).unwrap_or(&[]);
        // The cells up to the last non-empty one (a trailing tab leaves an empty cell).
        let found = values.iter().rposition(|v| !v.is_empty()).map_or(0, |i| i + 1);
        if c.len() <= time_column || found > width || (!empty_is_nan && found < width) {
            return Err(at(FormatFault::RowLength { found, expected: width }));
        }
        let time = time_cell(c[time_column]).map_err(at)?;
        for (j, slot) in row.iter_mut().enumerate() {
            let text = values.get(j).copied().unwrap_or("");
            let field = || format!("column `{}`", table.labels[j]);
            *slot = number_cell(text, empty_is_nan, field, Some(time)).map_err(at)?;
        }
        table.push_row_at(time, &row, line_no).map_err(|e| at(contents(e)))?;
    }
    table.source.file = file.to_owned();
    Ok(table)
}

/// Where a table's rows came from, so a bad row is named by its line.
#[derive(Debug, Clone, Default)]
struct Source {
    file: String,
    /// The line (from 1) of each row (u32: a file a reader reads has fewer than 2³² lines).
    lines: Vec<u32>,
}

/// A table of samples as a file gives them: a time column (s) and labelled
/// columns with their units, one row per time.
///
/// The times need not be uniform (OpenSim's forward simulations write
/// adaptive steps); [`to_trial`](Self::to_trial) checks that they are before
/// it hands out a [`LabTrial`]. A table is consistent by construction: its
/// labels are unique, there is one unit per label and every column holds one
/// value per time ([`new`](Self::new) and [`push_row`](Self::push_row), or
/// [`from_columns`](Self::from_columns), check it; the fields are read
/// through [`labels`](Self::labels), [`units`](Self::units),
/// [`time`](Self::time) and [`columns`](Self::columns)).
#[derive(Debug, Clone)]
pub struct Table {
    labels: Vec<String>,
    units: Vec<String>,
    time: Vec<f64>,
    columns: Vec<Vec<f64>>,
    /// Each label's column.
    index: HashMap<String, usize>,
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
    /// Labels and units of different lengths; a label used twice (found by
    /// hashing: linear in the labels).
    pub fn new(labels: Vec<String>, units: Vec<String>) -> Result<Self> {
        if units.len() != labels.len() {
            return Err(Error::LengthMismatch {
                series: "units",
                reference: "labels",
                expected: labels.len(),
                found: units.len(),
            });
        }
        let mut index = HashMap::with_capacity(labels.len());
        for (i, label) in labels.iter().enumerate() {
            if index.insert(label.clone(), i).is_some() {
                return Err(Error::Channel {
                    channel: label.clone(),
                    fault: crate::error::ChannelFault::Duplicate,
                });
            }
        }
        let columns = vec![Vec::new(); labels.len()];
        Ok(Self { labels, units, time: Vec::new(), columns, index, source: Source::default() })
    }

    /// A table of whole columns: `labels` with `units`, the times (s) and one
    /// column per label of one value per time.
    ///
    /// # Errors
    /// As [`new`](Self::new); a column count other than the labels'
    /// ([`Error::LengthMismatch`]); a column of another length than the
    /// times ([`Error::Channel`] naming it); more than
    /// [`MAX_SAMPLES`](crate::series::MAX_SAMPLES) rows.
    ///
    /// # Example
    /// ```
    /// use musculotendon::io::Table;
    /// let table = Table::from_columns(
    ///     vec!["mg".into()], vec!["N".into()], vec![0.0, 0.01], vec![vec![10.0, 12.0]],
    /// )?;
    /// assert_eq!(table.column("mg")?, &[10.0, 12.0]);
    /// assert!(Table::from_columns(vec!["mg".into()], vec!["N".into()], vec![0.0], vec![vec![]]).is_err());
    /// # Ok::<(), musculotendon::Error>(())
    /// ```
    pub fn from_columns(
        labels: Vec<String>,
        units: Vec<String>,
        time: Vec<f64>,
        columns: Vec<Vec<f64>>,
    ) -> Result<Self> {
        let mut table = Self::new(labels, units)?;
        if columns.len() != table.labels.len() {
            return Err(Error::LengthMismatch {
                series: "columns",
                reference: "labels",
                expected: table.labels.len(),
                found: columns.len(),
            });
        }
        if let Some(c) = columns.iter().position(|c| c.len() != time.len()) {
            return Err(Error::Channel {
                channel: table.labels[c].clone(),
                fault: crate::error::ChannelFault::Length { found: columns[c].len(), expected: time.len() },
            });
        }
        crate::series::check_count("rows", time.len(), 0, "at most MAX_SAMPLES (2^28)")?;
        table.source.lines = (1..=time.len() as u32).collect();
        table.time = time;
        table.columns = columns;
        Ok(table)
    }

    /// Appends a row: its time (s) and one value per column.
    ///
    /// # Errors
    /// A row of another width than the labels; more than
    /// [`MAX_SAMPLES`](crate::series::MAX_SAMPLES) rows.
    pub fn push_row(&mut self, time: f64, values: &[f64]) -> Result<()> {
        let line = self.source.lines.last().map_or(1, |&l| l as usize + 1);
        self.push_row_at(time, values, line)
    }

    /// [`push_row`](Self::push_row) from file line `line`.
    fn push_row_at(&mut self, time: f64, values: &[f64], line: usize) -> Result<()> {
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
        self.source.lines.push(u32::try_from(line).unwrap_or(u32::MAX));
        Ok(())
    }

    /// The table of every channel of `trial`, with their units.
    pub fn from_trial<T: Float>(trial: &LabTrial<T>) -> Self {
        let channels = trial.channels();
        let labels: Vec<String> = channels.iter().map(|c| c.name.clone()).collect();
        let index = labels.iter().enumerate().map(|(i, l)| (l.clone(), i)).collect();
        Self {
            labels,
            units: channels.iter().map(|c| c.unit.clone()).collect(),
            time: (0..trial.len()).map(|i| crate::num::report(trial.time_at(i))).collect(),
            columns: channels
                .iter()
                .map(|c| c.values.iter().map(|&v| crate::num::report(v)).collect())
                .collect(),
            index,
            source: Source { file: String::new(), lines: (1..=trial.len() as u32).collect() },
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

    /// The column labels (the time column excluded), in order.
    pub fn labels(&self) -> &[String] {
        &self.labels
    }

    /// The columns' units, one per label: SI where the reader converted them
    /// ("" where the file gives none).
    pub fn units(&self) -> &[String] {
        &self.units
    }

    /// The times, in s, one per row.
    pub fn time(&self) -> &[f64] {
        &self.time
    }

    /// The columns, one per label, one value per time (NaN where a file leaves a cell empty).
    pub fn columns(&self) -> &[Vec<f64>] {
        &self.columns
    }

    /// The table's parts: labels, units, times and columns.
    pub fn into_parts(self) -> (Vec<String>, Vec<String>, Vec<f64>, Vec<Vec<f64>>) {
        (self.labels, self.units, self.time, self.columns)
    }

    /// The column labelled `label`.
    ///
    /// # Errors
    /// [`Error::Channel`] where there is none (the error lists those there are).
    pub fn column(&self, label: &str) -> Result<&[f64]> {
        self.index(label).map(|i| self.columns[i].as_slice())
    }

    /// The values of column `label`, to change in place (the table keeps its shape).
    ///
    /// # Errors
    /// As [`column`](Self::column).
    pub fn column_mut(&mut self, label: &str) -> Result<&mut [f64]> {
        let i = self.index(label)?;
        Ok(self.columns[i].as_mut_slice())
    }

    /// The unit of column `label`.
    ///
    /// # Errors
    /// As [`column`](Self::column).
    pub fn unit(&self, label: &str) -> Result<&str> {
        self.index(label).map(|i| self.units[i].as_str())
    }

    /// Sets the unit of column `label` (its values are left as they are).
    ///
    /// # Errors
    /// As [`column`](Self::column).
    pub fn set_unit(&mut self, label: &str, unit: &str) -> Result<()> {
        let i = self.index(label)?;
        unit.clone_into(&mut self.units[i]);
        Ok(())
    }

    fn index(&self, label: &str) -> Result<usize> {
        self.index.get(label).copied().ok_or_else(|| Error::Channel {
            channel: label.to_owned(),
            fault: crate::error::ChannelFault::Missing { kind: "column", available: self.labels.clone() },
        })
    }

    /// The file line of row `row` (from 1), for errors.
    fn line_of(&self, row: usize) -> Option<usize> {
        self.source.lines.get(row).map(|&l| l as usize)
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
/// through [`Table::from_columns`] (labels unique, every column as long as the times).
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
        let build = move || Table::from_columns(r.labels, r.units, r.time, r.columns);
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

/// An [`Error::Unwritable`] of `format` about `item`.
pub(crate) fn unwritable(format: &'static str, item: impl Into<String>, fault: WriteFault) -> Error {
    Error::Unwritable { format, item: item.into(), fault }
}

/// Refuses a unit the readers would convert on reading (a non-SI unit
/// [`to_si`] knows, such as `mm` or `deg`, or an SI unit in another spelling,
/// such as `Nm`): the writers write what reads back unchanged.
pub(crate) fn check_si_unit(format: &'static str, label: &str, unit: &str) -> Result<()> {
    match to_si(unit) {
        Some((si, factor)) if si != unit || factor != 1.0 => Err(unwritable(
            format,
            format!("column `{label}`"),
            WriteFault::NotSi { unit: unit.to_owned(), si, factor },
        )),
        _ => Ok(()),
    }
}

/// Refuses what a text writer cannot write so that it reads back: a unit a
/// reader converts, an infinite value (NaN, a missing sample, is written as
/// such) or a time that is not finite.
pub(crate) fn check_text_table(format: &'static str, table: &Table) -> Result<()> {
    for (label, unit) in table.labels.iter().zip(&table.units) {
        check_si_unit(format, label, unit)?;
    }
    if let Some(i) = table.time.iter().position(|t| !t.is_finite()) {
        let why = "s is not a finite time (the readers refuse it)";
        return Err(unwritable(
            format,
            format!("row {i}"),
            WriteFault::TimeBase { value: table.time[i], why },
        ));
    }
    for (label, column) in table.labels.iter().zip(&table.columns) {
        if let Some(i) = column.iter().position(|v| v.is_infinite()) {
            let fault = WriteFault::Value { sample: i, value: column[i] };
            return Err(unwritable(format, format!("column `{label}`"), fault));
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
