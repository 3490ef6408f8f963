//! CSV tables with a header row (ultrasound software's exports, spreadsheets,
//! the crate's own results), read into a [`Table`] and written from one, on
//! the `csv` crate.
//!
//! A header cell may carry its unit as `name [unit]` or `name (unit)`; units
//! [`to_si`](super::to_si) knows are converted (a `length [mm]` column is read
//! in m, labelled `length`, unit "m"), others kept as given. Lines starting
//! with the comment byte (default `#`) are skipped; an empty cell is NaN
//! (which [`Table::to_trial`] then names by line and column).

use super::{Table, format_error};
use crate::error::{Error, FormatFault, Result, TimeFault, WriteFault};
use std::path::Path;

/// Where a CSV's times come from.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum TimeBase {
    /// The column of this label (its unit, if given, converted to s; default "time").
    Column(String),
    /// No time column: row i is at `start + i / rate` s.
    Rate {
        /// Sampling rate, in Hz.
        rate: f64,
        /// Time of the first row, in s.
        start: f64,
    },
}

/// How [`read_csv`] reads a file.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CsvOptions {
    /// The cell delimiter (default `b','`; `b'\t'` or `b';'` for other exports).
    pub delimiter: u8,
    /// Lines starting with this byte are comments (default `Some(b'#')`).
    pub comment: Option<u8>,
    /// Where the times come from (default the column `time`).
    pub time: TimeBase,
}

impl Default for CsvOptions {
    fn default() -> Self {
        Self { delimiter: b',', comment: Some(b'#'), time: TimeBase::Column("time".to_owned()) }
    }
}

/// A header cell as a label and a unit: `length [mm]` → (`length`, `mm`).
fn label_and_unit(cell: &str) -> (String, String) {
    let cell = cell.trim();
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let Some((inner, at)) =
            cell.strip_suffix(close).and_then(|inner| Some((inner, inner.rfind(open)?)))
        {
            return (inner[..at].trim().to_owned(), inner[at + 1..].trim().to_owned());
        }
    }
    (cell.to_owned(), String::new())
}

/// Reads the CSV file at `path` as `options` say.
///
/// # Errors
/// [`Error::Io`] where the file cannot be read; [`Error::Format`] naming the
/// line: no header row, a row of another width than the header, a cell that
/// is not a number or is infinite, no time column of that label, a time
/// column whose unit is not a time, a time that is not finite (also one
/// computed from a rate), a sampling rate that is not a positive normal
/// float, more than [`MAX_COLUMNS`](super::MAX_COLUMNS) columns.
///
/// # Example
/// ```
/// use musculotendon::io::{self, CsvOptions};
/// let csv = "time [ms],fascicle length [mm],pennation [deg]\n0,55.0,20\n10,55.5,20.5\n";
/// let table = io::csv::parse_csv("us.csv", csv.as_bytes(), &CsvOptions::default())?;
/// assert_eq!(table.time(), [0.0, 0.01]);
/// assert!((table.column("fascicle length")?[1] - 0.0555).abs() < 1e-15);
/// assert_eq!(table.unit("pennation")?, "rad");
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn read_csv(path: impl AsRef<Path>, options: &CsvOptions) -> Result<Table> {
    let path = path.as_ref();
    let bytes = super::read_bytes(path)?;
    parse_csv(&path.display().to_string(), &bytes, options)
}

/// Parses CSV bytes (`file` names them in errors); as [`read_csv`].
///
/// # Errors
/// As [`read_csv`].
pub fn parse_csv(file: &str, bytes: &[u8], options: &CsvOptions) -> Result<Table> {
    let mut reader = ::csv::ReaderBuilder::new()
        .delimiter(options.delimiter)
        .comment(options.comment)
        .has_headers(false)
        .flexible(true)
        .from_reader(bytes);
    let csv_error = |e: ::csv::Error| {
        let line = e.position().map(|p| p.line() as usize);
        format_error(file, line, FormatFault::Csv { message: e.to_string() })
    };
    let mut records = reader.records();
    let header = records
        .next()
        .ok_or_else(|| format_error(file, None, FormatFault::Missing { part: "a header row".into() }))?
        .map_err(csv_error)?;
    let header_line = header.position().map_or(1, |p| p.line() as usize);
    super::check_columns(file, header_line, header.len())?;
    let cells: Vec<(String, String)> = header.iter().map(label_and_unit).collect();
    let time_index = match &options.time {
        TimeBase::Column(name) => {
            let i = cells.iter().position(|(l, _)| l == name).ok_or_else(|| {
                format_error(
                    file,
                    Some(header_line),
                    FormatFault::Missing { part: format!("the time column `{name}`") },
                )
            })?;
            Some(i)
        }
        TimeBase::Rate { rate, start } => {
            crate::series::check_positive_parameter("rate", *rate)?;
            crate::series::check_input("start", *start, "finite (s)", |_| true)?;
            None
        }
    };
    let time_scale = match time_index.map(|i| cells[i].1.as_str()) {
        None | Some("") => 1.0,
        Some(unit) => match super::to_si(unit) {
            Some(("s", f)) => f,
            _ => {
                return Err(format_error(
                    file,
                    Some(header_line),
                    FormatFault::Invalid {
                        field: "the time column's unit".into(),
                        value: unit.to_owned(),
                        expected: "must be a time (s, ms, min)",
                    },
                ));
            }
        },
    };
    let (labels, units): (Vec<String>, Vec<String>) =
        cells.iter().enumerate().filter(|(i, _)| Some(*i) != time_index).map(|(_, c)| c.clone()).unzip();
    let mut table =
        Table::new(labels, units).map_err(|e| format_error(file, Some(header_line), super::contents(e)))?;
    // Row i at start + i / rate where there is no time column.
    let rate_start = match options.time {
        TimeBase::Rate { rate, start } => (start, rate),
        TimeBase::Column(_) => (0.0, 1.0),
    };
    let mut row = vec![0.0; table.labels.len()];
    let mut rows = 0usize;
    for record in records {
        let record = record.map_err(csv_error)?;
        let line = record.position().map_or(0, |p| p.line() as usize);
        let at = |fault| format_error(file, Some(line), fault);
        if record.iter().all(|c| c.trim().is_empty()) {
            continue;
        }
        if record.len() != cells.len() {
            return Err(at(FormatFault::RowLength { found: record.len(), expected: cells.len() }));
        }
        let time = match time_index {
            Some(i) => super::time_cell(&record[i]).map_err(at)? * time_scale,
            None => rate_start.0 + rows as f64 / rate_start.1,
        };
        if !time.is_finite() {
            return Err(at(FormatFault::Time(TimeFault::NonFinite)));
        }
        let values = record.iter().enumerate().filter(|(i, _)| Some(*i) != time_index);
        for (slot, (i, text)) in row.iter_mut().zip(values) {
            let field = || format!("column `{}`", cells[i].0);
            *slot = super::number_cell(text, true, field, Some(time)).map_err(at)?;
        }
        table.push_row_at(time, &row, line).map_err(|e| at(super::contents(e)))?;
        rows += 1;
    }
    table.source.file = file.to_owned();
    for c in 0..table.labels.len() {
        table.convert_to_si(c);
    }
    Ok(table)
}

/// Writes `table` as CSV: a header row `time [s],label [unit],…` (a label
/// alone where it has no unit, or `label []` where the label alone would read
/// as a label and a unit, as `force (left)` would), then one row per time in
/// shortest round-trip digits. [`read_csv`] (with the default options) reads it
/// back to the same table, bit for bit: NaN as NaN, −0 as −0.
///
/// # Errors
/// [`Error::Io`] where the file cannot be written; [`Error::Unwritable`]
/// where the table holds what would not read back: a label with blanks
/// around it, a unit with blanks around it or holding `[` or `]`, a unit the
/// reader converts to SI (`mm`, `deg`: convert the column first), an
/// infinite value, a time that is not finite.
///
/// # Example
/// ```
/// use musculotendon::io::{self, CsvOptions, Table};
/// use musculotendon::lab::LabTrial;
/// let mut trial = LabTrial::new(0.0, 50.0, 2)?;
/// trial.add_channel("force", "N", vec![100.0, 150.0])?;
/// let table = Table::from_trial(&trial);
/// let path = std::env::temp_dir().join("musculotendon_doc_force.csv");
/// io::write_csv(&path, &table)?;
/// assert_eq!(io::read_csv(&path, &CsvOptions::default())?, table);
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn write_csv(path: impl AsRef<Path>, table: &Table) -> Result<()> {
    super::write_bytes(path.as_ref(), &csv_bytes(table)?)
}

/// The header cell of `label` with `unit`, as [`label_and_unit`] reads it back.
fn header_cell(label: &str, unit: &str) -> Result<String> {
    let refuse = |text: &str, why| {
        Err(super::unwritable(
            "CSV",
            format!("column `{label}`"),
            WriteFault::Text { text: text.to_owned(), why },
        ))
    };
    if label.trim() != label {
        return refuse(label, "has blanks around it, which the reader trims");
    }
    if unit.trim() != unit || unit.contains(['[', ']']) {
        return refuse(unit, "as a unit has blanks around it or holds `[` or `]`: it would not read back");
    }
    let cell = if !unit.is_empty() {
        format!("{label} [{unit}]")
    } else if label_and_unit(label).1.is_empty() {
        label.to_owned()
    } else {
        // `force (left)` alone would read as `force` in `left`: an empty unit says there is none.
        format!("{label} []")
    };
    if label_and_unit(&cell) != (label.to_owned(), unit.to_owned()) {
        return refuse(&cell, "would read back as another label and unit");
    }
    Ok(cell)
}

/// The bytes [`write_csv`] writes.
///
/// # Errors
/// As [`write_csv`], less the I/O.
pub fn csv_bytes(table: &Table) -> Result<Vec<u8>> {
    super::check_text_table("CSV", table)?;
    let io = |e: ::csv::Error| Error::Io {
        file: "(csv in memory)".to_owned(),
        fault: std::io::Error::from(e).into(),
    };
    let mut header = vec!["time [s]".to_owned()];
    for (l, u) in table.labels.iter().zip(&table.units) {
        header.push(header_cell(l, u)?);
    }
    let mut writer = ::csv::Writer::from_writer(Vec::new());
    writer.write_record(&header).map_err(io)?;
    for (i, t) in table.time.iter().enumerate() {
        let row =
            core::iter::once(super::decimal(*t)).chain(table.columns.iter().map(|c| super::decimal(c[i])));
        writer.write_record(row).map_err(io)?;
    }
    writer
        .into_inner()
        .map_err(|e| Error::Io { file: "(csv in memory)".to_owned(), fault: e.into_error().into() })
}
