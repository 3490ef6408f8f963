//! OpenSim's `.sto` and `.mot` files: read (both the Storage header of
//! OpenSim 3 and the analyses, and the `TimeSeriesTable` header of OpenSim 4)
//! and written as OpenSim 4.6 reads them back.
//!
//! A header is every line up to one that is `endheader` (blanks around it
//! allowed): `key=value` lines are kept as [`Storage::header`], a first line
//! without `=` is the name, other lines are description. Then a row of column
//! labels, the first `time`, and rows of numbers, split at tabs (or at
//! spaces where a line has no tab). `nRows` and `nColumns`, where the header
//! gives them, must match the rows and columns read (a truncated file is an
//! error, not a shorter trial). With `inDegrees=yes` the columns that are
//! angles (as [`Angles`] says) are converted to rad.

use super::osim::{Coordinate, CoordinateKind};
use super::{OsimModel, Table, format_error, parse_rows};
use crate::error::{Error, FormatFault, Result, UnsupportedFault, WriteFault};
use std::path::Path;

/// The header key under which the crate writes and reads the columns' units.
const UNITS_KEY: &str = "columnUnits";

/// Which columns of a `.sto`/`.mot` are angles (converted from degrees where
/// the header says `inDegrees=yes`, given the unit "rad" or "rad/s").
///
/// OpenSim writes `inDegrees=yes` for a whole file, translations included,
/// and leaves the reader to know which columns are angles. The crate never
/// guesses: in a file in degrees, every column is either named an angle or
/// known not to be one, else the read is refused
/// ([`UnsupportedFault::AnglesUnclassified`] naming the columns).
#[derive(Debug, Clone, Copy)]
pub enum Angles<'a> {
    /// No column is an angle (lengths, moment arms, forces: MuscleAnalysis
    /// outputs). A file that says `inDegrees=yes` is refused: it holds angles
    /// (say which with `Columns`, or `Columns(&[])` for none).
    None,
    /// Exactly the columns of these labels are angles (each must be in the
    /// file); every other column is left as the file gives it.
    Columns(&'a [&'a str]),
    /// The rotational coordinates of `model` ([`Angles::Coordinates`] of its coordinates).
    Model(&'a OsimModel),
    /// The rotational ones of these coordinates: columns named as a
    /// coordinate (an inverse-kinematics `.mot`) or `/…/<coordinate>/value`
    /// and `/…/<coordinate>/speed` (a states file). In a file in degrees, a
    /// column that is none of the coordinates (nor one's value or speed), or
    /// is one whose kind the model does not say, is refused: name the angle
    /// columns with [`Angles::Columns`] instead.
    Coordinates(&'a [Coordinate]),
}

/// A `.sto` or `.mot` file read.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Storage {
    /// The name line of a Storage header (`None` for an OpenSim 4 header).
    pub name: Option<String>,
    /// The header's `key=value` lines, in order (`inDegrees`, `nRows`, a
    /// `TimeSeriesTable`'s metadata).
    pub header: Vec<(String, String)>,
    /// Whether the file said `inDegrees=yes` (its angle columns are now in rad all the same).
    pub in_degrees: bool,
    /// The samples: angles in rad, other columns as the file gives them.
    pub table: Table,
}

impl Storage {
    /// The value of header key `key`, if the header has it.
    pub fn header_value(&self, key: &str) -> Option<&str> {
        header_value(&self.header, key)
    }
}

fn header_value<'h>(header: &'h [(String, String)], key: &str) -> Option<&'h str> {
    header.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

/// Reads the `.sto` or `.mot` file at `path`.
///
/// # Errors
/// [`Error::Io`] where the file cannot be read; [`Error::Format`] naming the
/// line: no `endheader`, no `time` column first, a row of the wrong width, a
/// cell that is not a number or is infinite, a time that is not finite,
/// `nRows`/`nColumns` that do not match the file, more than
/// [`MAX_COLUMNS`](super::MAX_COLUMNS) columns or
/// [`MAX_HEADER_ENTRIES`](super::MAX_HEADER_ENTRIES) header entries,
/// an `inDegrees` that is neither `yes` nor `no`; [`Error::Channel`] for an
/// angle column of [`Angles::Columns`] the file does not have.
///
/// # Example
/// ```
/// use musculotendon::io::{self, Angles};
/// let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/io/");
/// let model = io::read_osim(format!("{dir}leg.osim"))?;
/// let motion = io::read_sto(format!("{dir}motion.mot"), Angles::Model(&model))?;
/// let knee = motion.table.column("knee_angle")?; // rad: the file is in degrees
/// assert!((knee[0] + 20f64.to_radians()).abs() < 1e-12);
/// assert_eq!(motion.table.unit("slide_tx")?, ""); // a translation, left in m
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn read_sto(path: impl AsRef<Path>, angles: Angles<'_>) -> Result<Storage> {
    let path = path.as_ref();
    let text = super::read_text(path)?;
    parse_sto(&path.display().to_string(), &text, angles)
}

/// Parses the text of a `.sto` or `.mot` file (`file` names it in errors); as [`read_sto`].
///
/// # Errors
/// As [`read_sto`].
pub fn parse_sto(file: &str, text: &str, angles: Angles<'_>) -> Result<Storage> {
    // One pass over the lines, none of them stored: the header's `key=value`
    // entries (at most MAX_HEADER_ENTRIES), then the labels, then the rows.
    let mut lines = super::numbered_lines(text);
    let mut name = None;
    let mut header = Vec::new();
    let mut units_line = None;
    let mut end = None;
    for (line_no, raw) in lines.by_ref() {
        let line = raw.trim();
        if line == "endheader" {
            end = Some(line_no);
            break;
        }
        // The units the crate's writer keeps, read from the raw line: an empty
        // unit at either end is a tab the header's trim would drop.
        if units_line.is_none() {
            units_line = raw.trim_start().strip_prefix(UNITS_KEY).and_then(|r| r.strip_prefix('='));
        }
        match line.split_once('=') {
            Some((key, value)) if !key.trim().is_empty() && !value.trim().is_empty() => {
                if header.len() == super::MAX_HEADER_ENTRIES {
                    let what =
                        format!("a header of more than {} `key=value` lines", super::MAX_HEADER_ENTRIES);
                    return Err(format_error(file, Some(line_no), FormatFault::Oversized { what }));
                }
                header.push((key.trim().to_owned(), value.trim().to_owned()))
            }
            _ if line_no == 1 && !line.is_empty() => name = Some(line.to_owned()),
            _ => {}
        }
    }
    let end = end.ok_or_else(|| {
        format_error(
            file,
            None,
            FormatFault::Missing { part: "the `endheader` line that ends the header".into() },
        )
    })?;
    let value = |key: &str| header_value(&header, key);
    let in_degrees = match value("inDegrees").map(|v| v.to_ascii_lowercase()) {
        None => false,
        Some(v) if v == "yes" => true,
        Some(v) if v == "no" => false,
        Some(v) => {
            let fault =
                FormatFault::Invalid { field: "inDegrees".into(), value: v, expected: "must be yes or no" };
            return Err(format_error(file, None, fault));
        }
    };
    let (labels_line, labels_text) = lines.by_ref().find(|(_, l)| !l.trim().is_empty()).ok_or_else(|| {
        format_error(
            file,
            Some(end + 1),
            FormatFault::Missing { part: "column labels after `endheader`".into() },
        )
    })?;
    super::check_columns(file, labels_line, super::cell_count(labels_text))?;
    let mut labels: Vec<String> =
        super::cells(labels_text).into_iter().filter(|c| !c.is_empty()).map(str::to_owned).collect();
    if !labels.first().is_some_and(|l| l.eq_ignore_ascii_case("time")) {
        return Err(format_error(
            file,
            Some(labels_line),
            FormatFault::Invalid {
                field: "the first column".into(),
                value: labels.first().cloned().unwrap_or_default(),
                expected: "must be `time`",
            },
        ));
    }
    labels.remove(0);
    let units = vec![String::new(); labels.len()];
    let table =
        Table::new(labels, units).map_err(|e| format_error(file, Some(labels_line), super::contents(e)))?;
    let mut table = parse_rows(file, lines, 0, table, false)?;
    let count = |key: &'static str, found: usize| -> Result<()> {
        match value(key) {
            Some(v) if v.parse::<usize>().ok() != Some(found) => Err(format_error(
                file,
                None,
                FormatFault::Count { field: key, declared: v.to_owned(), found },
            )),
            _ => Ok(()),
        }
    };
    count("nRows", table.len())?;
    count("nColumns", table.labels.len() + 1)?;
    // The units the crate's writer keeps (one per column, tab-separated); a
    // list of another length is the file's error.
    if let Some(units) = units_line {
        let given: Vec<&str> = units.trim_end_matches('\r').split('\t').map(str::trim).collect();
        if given.len() != table.labels.len() {
            return Err(format_error(
                file,
                None,
                FormatFault::Count {
                    field: UNITS_KEY,
                    declared: given.len().to_string(),
                    found: table.labels.len(),
                },
            ));
        }
        for (unit, given) in table.units.iter_mut().zip(given) {
            given.clone_into(unit);
        }
        for c in 0..table.labels.len() {
            table.convert_to_si(c);
        }
    }
    // A column whose unit the file declares is what it says (converted to SI
    // above): neither classified nor converted again.
    let declared: Vec<bool> = table.units.iter().map(|u| !u.is_empty()).collect();
    mark_angles(&mut table, angles, in_degrees, &declared)?;
    Ok(Storage { name, header, in_degrees, table })
}

/// What a column is, by a model's coordinates.
enum Column<'c> {
    /// An angle, of this unit ("rad", or "rad/s" for a states file's speed).
    Angle(&'static str),
    /// A translation.
    NotAngle,
    /// A coordinate whose kind the model does not say: its joint.
    KindUnknown(&'c str),
    /// None of the coordinates, nor one's value or speed.
    Unknown,
}

fn classify<'c>(coordinates: &'c [Coordinate], label: &str) -> Column<'c> {
    let kind = |name: &str| coordinates.iter().find(|k| k.name == name);
    let mut parts = label.rsplit('/');
    let found = match (kind(label), parts.next(), parts.next().and_then(kind)) {
        (Some(k), _, _) => Some((k, "rad")),
        (None, Some("value"), Some(k)) => Some((k, "rad")),
        (None, Some("speed"), Some(k)) => Some((k, "rad/s")),
        _ => None,
    };
    match found {
        None => Column::Unknown,
        Some((k, unit)) => match k.kind {
            CoordinateKind::Rotational => Column::Angle(unit),
            CoordinateKind::Translational => Column::NotAngle,
            CoordinateKind::Unknown => Column::KindUnknown(&k.joint),
        },
    }
}

/// Gives the angle columns the unit rad (rad/s for a states file's speeds),
/// converting them from degrees where the file is in degrees; in a file in
/// degrees, refuses any column it cannot tell is an angle or not. Columns
/// whose unit the file declares (`declared`) are left as they are.
fn mark_angles(table: &mut Table, angles: Angles<'_>, in_degrees: bool, declared: &[bool]) -> Result<()> {
    let refuse = |table: &Table, item: String, fault: UnsupportedFault| Error::Unsupported {
        file: table.file().to_owned(),
        item,
        fault,
    };
    let mut units: Vec<Option<&'static str>> = vec![None; table.labels.len()];
    match angles {
        Angles::None if in_degrees && declared.contains(&false) => {
            let columns = table
                .labels
                .iter()
                .zip(declared)
                .filter(|(_, d)| !**d)
                .map(|(l, _)| Box::from(l.as_str()))
                .collect();
            return Err(refuse(
                table,
                "the columns".into(),
                UnsupportedFault::AnglesUnclassified { columns },
            ));
        }
        Angles::None => {}
        Angles::Columns(columns) => {
            for c in columns {
                units[table.index(c)?] = Some("rad");
            }
        }
        Angles::Model(model) => {
            return mark_angles(table, Angles::Coordinates(&model.coordinates), in_degrees, declared);
        }
        Angles::Coordinates(coordinates) => {
            let mut unclassified = Vec::new();
            for (c, label) in table.labels.iter().enumerate() {
                match classify(coordinates, label) {
                    Column::Angle(unit) => units[c] = Some(unit),
                    Column::NotAngle => {}
                    Column::Unknown => unclassified.push(Box::from(label.as_str())),
                    Column::KindUnknown(joint) if in_degrees => {
                        let fault = UnsupportedFault::AngleUnknown { joint: joint.into() };
                        return Err(refuse(table, format!("column `{label}`"), fault));
                    }
                    Column::KindUnknown(_) => {}
                }
            }
            if in_degrees && !unclassified.is_empty() {
                let fault = UnsupportedFault::AnglesUnclassified { columns: unclassified.into() };
                return Err(refuse(table, "the columns".into(), fault));
            }
        }
    }
    for (c, unit) in units.into_iter().enumerate() {
        if let (Some(unit), false) = (unit, declared[c]) {
            table.units[c] =
                if in_degrees { if unit == "rad" { "deg" } else { "deg/s" } } else { unit }.to_owned();
            table.convert_to_si(c);
        }
    }
    Ok(())
}

/// Writes `table` as a `.sto` file named `name` (a Storage header with
/// `version=1`, `nRows`, `nColumns`, `inDegrees=no` and the columns' units as
/// `columnUnits=` followed by one unit per column, tab-separated; then
/// tab-separated rows, every value in shortest round-trip digits), as OpenSim
/// 4.6's STOFileAdapter and Storage read it (OpenSim keeps `columnUnits` as the
/// table's metadata, `getTableMetaDataAsString("columnUnits")`; [`read_sto`]
/// gives the columns their units back). Angles are written as they are in the
/// table, in rad.
///
/// [`read_sto`] reads the file back to the same table, bit for bit (NaN as
/// NaN, −0 as −0), with its units.
///
/// # Errors
/// [`Error::Io`] where the file cannot be written; [`Error::Unwritable`]
/// where the table holds what would not read back: a name or label that is
/// empty, holds a tab or line break or has blanks around it, a name holding
/// `=` or `endheader`, a label `time`, a unit holding a tab or line break or
/// with blanks around it, a unit the reader converts to SI (`mm`, `deg`:
/// convert the column first), an infinite value, a time that is not finite.
///
/// # Example
/// ```
/// use musculotendon::io::{self, Angles, Table};
/// use musculotendon::lab::LabTrial;
/// let mut trial = LabTrial::new(0.0, 100.0, 3)?;
/// trial.add_channel("mg", "N", vec![10.0, 12.5, 15.0])?;
/// let path = std::env::temp_dir().join("musculotendon_doc_forces.sto");
/// io::write_sto(&path, "tendon_forces", &Table::from_trial(&trial))?;
/// let back = io::read_sto(&path, Angles::None)?;
/// assert_eq!(back.table.column("mg")?, &[10.0, 12.5, 15.0]);
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn write_sto(path: impl AsRef<Path>, name: &str, table: &Table) -> Result<()> {
    super::write_bytes(path.as_ref(), sto_text(name, table)?.as_bytes())
}

/// The text [`write_sto`] writes.
///
/// # Errors
/// As [`write_sto`], less the I/O.
pub fn sto_text(name: &str, table: &Table) -> Result<String> {
    let refuse = |item: String, text: &str, why| {
        Err(super::unwritable("STO", item, WriteFault::Text { text: text.to_owned(), why }))
    };
    if !plain_text(name) || name.contains('=') || name == "endheader" {
        return refuse(
            "the name".into(),
            name,
            "must be a non-empty text without tabs, line breaks, `=` or surrounding blanks, not `endheader` (the reader would take it for a header line)",
        );
    }
    for l in &table.labels {
        if !plain_text(l) {
            return refuse(
                format!("column `{l}`"),
                l,
                "must be a non-empty text without tabs, line breaks or surrounding blanks",
            );
        }
        if l.eq_ignore_ascii_case("time") {
            return refuse(format!("column `{l}`"), l, "is the time column's label, written first");
        }
    }
    for (l, u) in table.labels.iter().zip(&table.units) {
        if u.contains(['\n', '\r', '\t']) || u.trim() != u {
            return refuse(
                format!("column `{l}`"),
                u,
                "as a unit holds a tab or line break, or blanks around it, which the reader trims",
            );
        }
    }
    super::check_text_table("STO", table)?;
    let mut out = String::with_capacity(64 + table.len() * (table.labels.len() + 1) * 12);
    out.push_str(&format!(
        "{name}\nversion=1\nnRows={}\nnColumns={}\ninDegrees=no\n",
        table.len(),
        table.labels.len() + 1,
    ));
    if table.units.iter().any(|u| !u.is_empty()) {
        out.push_str(&format!("{UNITS_KEY}={}\n", table.units.join("\t")));
    }
    out.push_str("endheader\ntime");
    for l in &table.labels {
        out.push('\t');
        out.push_str(l);
    }
    out.push('\n');
    for (i, t) in table.time.iter().enumerate() {
        out.push_str(&super::decimal(*t));
        for c in &table.columns {
            out.push('\t');
            out.push_str(&super::decimal(c[i]));
        }
        out.push('\n');
    }
    Ok(out)
}

/// Whether `text` reads back as itself in a tab-separated line: not empty, no tab or line break, no blanks around it.
fn plain_text(text: &str) -> bool {
    !text.is_empty() && !text.contains(['\n', '\r', '\t']) && text.trim() == text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_truncated_file_is_named_by_its_header_counts() {
        let text = "x\nversion=1\nnRows=3\nnColumns=2\nendheader\ntime\ta\n0\t1\n0.1\t2\n";
        let e = parse_sto("f.sto", text, Angles::None).unwrap_err();
        assert!(e.to_string().contains("nRows=3") && e.to_string().starts_with("f.sto"), "{e}");
    }

    #[test]
    fn a_bad_cell_is_named_by_line_and_column() {
        let text = "endheader\ntime\ta\tb\n0\t1\t2\n0.1\t2\tx\n";
        let e = parse_sto("f.sto", text, Angles::None).unwrap_err();
        assert_eq!(
            e,
            Error::Format {
                file: "f.sto".into(),
                line: Some(4),
                fault: FormatFault::NotANumber { field: "column `b`".into(), text: "x".into() }
            }
        );
    }
}
