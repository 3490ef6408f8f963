//! OpenSim's `.trc` marker files (as OpenSim's TRCFileAdapter and Motion
//! Analysis's software write them), read into [`Markers`] in m.
//!
//! Lines: `PathFileType`; the keys `DataRate … Units …`; their values; the
//! labels row `Frame#  Time  M1 … M2 …`; the `X1 Y1 Z1 …` row; then one row
//! per frame: frame number, time, x, y, z of each marker. A missing marker is
//! an empty cell or `nan` (NaN in [`Markers`]). `Units` mm, cm or m are
//! converted to m; the times must be uniform (within 1 % of the interval,
//! TRC writers round them) and agree with `DataRate`.

use super::{Markers, Table, format_error, parse_rows};
use crate::error::{FormatFault, Result, TimeFault};
use std::path::Path;

/// Reads the `.trc` file at `path`.
///
/// # Errors
/// [`Error::Io`](crate::Error::Io) where the file cannot be read;
/// [`Error::Format`](crate::Error::Format) naming the line: a header of fewer
/// than five lines, no `DataRate`, `NumMarkers` or `Units` (or a unit other
/// than mm, cm, m), marker labels that do not match `NumMarkers`, a row of
/// the wrong width, a cell that is not a number or is infinite, more than
/// [`MAX_COLUMNS`](super::MAX_COLUMNS) cells in a header line, times that are not uniform
/// or do not match `DataRate`, `NumFrames` other than the rows read.
///
/// # Example
/// ```
/// let markers = musculotendon::io::read_trc(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/io/markers.trc"))?;
/// assert_eq!(markers.labels, ["HEEL", "TOE"]);
/// let heel = markers.marker("HEEL")?[1]; // 110, 50, 19 mm in the file
/// assert!((heel[0] - 0.110).abs() < 1e-15 && (heel[2] - 0.019).abs() < 1e-15);
/// assert!(markers.marker("TOE")?[5][0].is_nan()); // missing there
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn read_trc(path: impl AsRef<Path>) -> Result<Markers> {
    let path = path.as_ref();
    let text = super::read_text(path)?;
    parse_trc(&path.display().to_string(), &text)
}

/// Parses the text of a `.trc` file (`file` names it in errors); as [`read_trc`].
///
/// # Errors
/// As [`read_trc`].
pub fn parse_trc(file: &str, text: &str) -> Result<Markers> {
    let mut lines = super::numbered_lines(text);
    let header: Vec<&str> = lines.by_ref().take(5).map(|(_, l)| l).collect();
    if header.len() < 5 {
        return Err(format_error(
            file,
            None,
            FormatFault::Missing { part: "header lines: a TRC file has five".into() },
        ));
    }
    for (k, line) in header.iter().enumerate().skip(1).take(3) {
        super::check_columns(file, k + 1, super::cell_count(line))?;
    }
    let keys = super::cells(header[1]);
    let values = super::cells(header[2]);
    let value = |key: &str| keys.iter().position(|k| *k == key).and_then(|i| values.get(i).copied());
    let number = |key: &str| -> Result<f64> {
        let missing =
            || format_error(file, Some(2), FormatFault::Missing { part: format!("`{key}` in the header") });
        let v = value(key).ok_or_else(missing)?;
        super::parse_cell(v, false).filter(|x| x.is_finite() && *x > 0.0).ok_or_else(|| {
            let fault = FormatFault::Invalid {
                field: key.into(),
                value: v.into(),
                expected: "must be a positive number",
            };
            format_error(file, Some(3), fault)
        })
    };
    let rate = number("DataRate")?;
    let count = number("NumMarkers")?;
    let unit = value("Units").ok_or_else(|| {
        format_error(file, Some(2), FormatFault::Missing { part: "`Units` in the header".into() })
    })?;
    let scale = match super::to_si(unit) {
        Some(("m", factor)) => factor,
        _ => {
            let fault = FormatFault::Invalid {
                field: "Units".into(),
                value: unit.into(),
                expected: "must be mm, cm or m",
            };
            return Err(format_error(file, Some(3), fault));
        }
    };
    let labels: Vec<String> =
        super::cells(header[3]).into_iter().skip(2).filter(|c| !c.is_empty()).map(str::to_owned).collect();
    if labels.len() as f64 != count {
        return Err(format_error(
            file,
            Some(4),
            FormatFault::Count { field: "NumMarkers", declared: count.to_string(), found: labels.len() },
        ));
    }
    let columns: Vec<String> =
        labels.iter().flat_map(|l| ["x", "y", "z"].map(|a| format!("{l}.{a}"))).collect();
    let units = vec!["m".to_owned(); columns.len()];
    let table = Table::new(columns, units).map_err(|e| format_error(file, Some(4), super::contents(e)))?;
    let table = parse_rows(file, lines, 1, table, true)?;
    if let Some(frames) =
        value("NumFrames").and_then(|v| v.parse::<usize>().ok()).filter(|&f| f != table.len())
    {
        return Err(format_error(
            file,
            None,
            FormatFault::Count { field: "NumFrames", declared: frames.to_string(), found: table.len() },
        ));
    }
    if table.len() > 1 {
        let stepped = table.time_base(0.01)?.sampling_rate();
        if ((stepped - rate) / rate).abs() > 1e-3 {
            return Err(format_error(
                file,
                Some(3),
                FormatFault::Time(TimeFault::Rate { declared: rate, stepped }),
            ));
        }
    }
    let positions = (0..labels.len())
        .map(|m| (0..table.len()).map(|i| [0, 1, 2].map(|a| table.columns[3 * m + a][i] * scale)).collect())
        .collect();
    Ok(Markers { labels, rate, start_time: table.time.first().copied().unwrap_or(0.0), positions })
}
