//! The crate's one error type.
//!
//! Every function a user can feed bad input returns [`Result`]. Errors about a
//! series name the series and, where one sample is at fault, its index, so a
//! researcher can find the offending frame in their own data.

/// A value as an error message prints it: shortest round-trip digits, in
/// exponent form outside 10⁻⁴ … 10⁷ (so 1e300 is not printed in 301 digits).
struct Compact(f64);

impl core::fmt::Display for Compact {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let v = self.0;
        let magnitude = v.abs();
        if v == 0.0 || !v.is_finite() || (1e-4..1e7).contains(&magnitude) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

fn compact(v: &f64) -> Compact {
    Compact(*v)
}

/// "1 sample", "2 samples".
pub(crate) fn counted(n: &usize, one: &str, many: &str) -> String {
    format!("{n} {}", if *n == 1 { one } else { many })
}

/// "1 is", "2 are".
fn count_is(n: &usize) -> String {
    format!("{n} {}", if *n == 1 { "is" } else { "are" })
}

/// "a = 1.5, k = 0.2".
fn named_values(values: &[(String, f64)]) -> String {
    if values.is_empty() {
        return "none".to_owned();
    }
    values.iter().map(|(n, v)| format!("{n} = {}", compact(v))).collect::<Vec<_>>().join(", ")
}

/// " at time 1.02 s", or nothing.
fn at_time(time: &Option<f64>) -> String {
    time.map(|t| format!(" at time {} s", compact(&t))).unwrap_or_default()
}

/// ", line 12" after a file name, or nothing.
fn at_line(line: &Option<usize>) -> String {
    line.map(|l| format!(", line {l}")).unwrap_or_default()
}

/// Result alias used throughout the crate.
pub type Result<T> = core::result::Result<T, Error>;

/// Everything that can go wrong in `musculotendon`.
///
/// Values are reported as `f64` whatever the float type of the computation, so
/// the error type does not depend on it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A model parameter is outside its valid range (τ ≤ 0, β outside (0, 1],
    /// v0 ≤ 0, α ≤ 0, F_max ≤ 0, …).
    #[error("invalid parameter `{name}` = {value_}: must be {expected}", value_ = compact(.value))]
    InvalidParameter {
        /// Parameter name as it appears in the API.
        name: &'static str,
        /// The value that was passed.
        value: f64,
        /// The valid range, in words.
        expected: &'static str,
    },

    /// A single input value (not part of a series) is outside its valid range.
    #[error("invalid input `{name}` = {value_}: must be {expected}", value_ = compact(.value))]
    InvalidInput {
        /// Argument or field name as it appears in the API.
        name: &'static str,
        /// The value that was passed.
        value: f64,
        /// The valid range, in words.
        expected: &'static str,
    },

    /// A series holds no samples.
    #[error("series `{series}` is empty")]
    EmptySeries {
        /// Name of the series.
        series: &'static str,
    },

    /// A series is too short for the operation (e.g. a derivative needs two samples).
    #[error("series `{series}` has {found_}; at least {needed_} needed", found_ = counted(.found, "sample", "samples"), needed_ = count_is(.needed))]
    SeriesTooShort {
        /// Name of the series.
        series: &'static str,
        /// Samples needed.
        needed: usize,
        /// Samples found.
        found: usize,
    },

    /// Two series that must be sampled together have different lengths.
    #[error("series `{series}` has {found_} but `{reference}` has {expected}", found_ = counted(.found, "sample", "samples"))]
    LengthMismatch {
        /// Name of the series with the unexpected length.
        series: &'static str,
        /// Name of the series it is compared with.
        reference: &'static str,
        /// Length of `reference`.
        expected: usize,
        /// Length of `series`.
        found: usize,
    },

    /// A sample of a series is NaN or infinite.
    #[error("sample {index} of `{series}` is not finite ({value_})", value_ = compact(.value))]
    NonFinite {
        /// Name of the series.
        series: &'static str,
        /// Index of the offending sample.
        index: usize,
        /// Its value.
        value: f64,
    },

    /// A sample of a series is finite but outside the range the model accepts
    /// (a non-positive length, pennation outside [0, π/2), activation outside [0, 1]).
    #[error("sample {index} of `{series}` = {value_} is outside {expected}", value_ = compact(.value))]
    OutOfRange {
        /// Name of the series.
        series: &'static str,
        /// Index of the offending sample.
        index: usize,
        /// Its value.
        value: f64,
        /// The valid range, in words.
        expected: &'static str,
    },

    /// The sample interval is zero, negative, not finite, or so small (or
    /// large) that its reciprocal is not a normal float.
    #[error(
        "sample interval must be positive and finite, with a finite sample rate (2.2e-308 to 4.5e307 s in f64), got {value_} s", value_ = compact(.value))]
    InvalidTimeStep {
        /// The interval that was passed, in s.
        value: f64,
    },

    /// A series is constant (or constant to rounding) where the metric divides by
    /// its variance (Pearson's r, r²).
    #[error("series `{series}` has zero variance, so {metric} is undefined")]
    ZeroVariance {
        /// Name of the series.
        series: &'static str,
        /// The metric that could not be computed.
        metric: &'static str,
    },

    /// A series whose peak is used as a scale has a peak of zero (or below).
    #[error("series `{series}` has a non-positive peak ({value_}); it cannot be used as a scale", value_ = compact(.value))]
    NonPositivePeak {
        /// Name of the series.
        series: &'static str,
        /// The peak that was found.
        value: f64,
    },

    /// A caller-owned output buffer has the wrong length.
    #[error("output buffer `{buffer}` has {found_}; {expected_} needed", found_ = counted(.found, "element", "elements"), expected_ = count_is(.expected))]
    BufferLength {
        /// Name of the buffer argument.
        buffer: &'static str,
        /// Elements needed.
        expected: usize,
        /// Elements found.
        found: usize,
    },

    /// A geometry admits no valid state at a sample: the belly is shorter than
    /// the aponeurosis, cos β would exceed 1, pennation would reach π/2, or no
    /// fascicle length satisfies the model's constraint (Eq. 4-3, 4-7, 4-12).
    #[error("infeasible geometry at sample {sample}: {reason} (value {value_})", value_ = compact(.value))]
    InfeasibleGeometry {
        /// Index of the sample.
        sample: usize,
        /// What makes the state infeasible.
        reason: &'static str,
        /// The quantity that shows it (a length in m, or an angle in rad), as named in `reason`.
        value: f64,
    },

    /// The per-sample geometry solver bracketed a root but did not meet its
    /// tolerance within its iteration limit (or met it only at a discontinuity
    /// of the force model, leaving a large residual).
    #[error(
        "geometry solve at sample {sample} did not converge in {iterations} iterations \
         (residual {residual_}, fascicle length bracket [{lower_}, {upper_}] m)",
        residual_ = compact(.residual),
        lower_ = compact(.lower),
        upper_ = compact(.upper)
    )]
    SolverNoConvergence {
        /// Index of the sample.
        sample: usize,
        /// Iterations performed.
        iterations: usize,
        /// |residual| of Eq. 4-12 at the best iterate.
        residual: f64,
        /// Lower end of the final bracket, in m.
        lower: f64,
        /// Upper end of the final bracket, in m.
        upper: f64,
    },

    /// A musculotendon unit admits no state at a sample: no tendon force
    /// balances the fibre force at that musculotendon length (the unit is
    /// shorter than any feasible state, or the fibre would have to reach a
    /// pennation of π/2), or a component returned a non-finite value.
    /// Single-state calls report sample 0.
    #[error("infeasible musculotendon state at sample {sample}: {reason} (value {value_})", value_ = compact(.value))]
    InfeasibleMusculotendon {
        /// Index of the sample.
        sample: usize,
        /// What makes the state infeasible.
        reason: &'static str,
        /// The quantity that shows it, as named in `reason`.
        value: f64,
    },

    /// The equilibrium solve of a musculotendon unit (tendon force = fibre
    /// force along the tendon) bracketed a root but did not meet its tolerance
    /// within its iteration limit (or met it only at a discontinuity of a
    /// component, leaving a large residual). Single-state calls report sample 0.
    #[error(
        "musculotendon equilibrium at sample {sample} did not converge in {iterations} evaluations \
         (residual {residual_} F_max, normalised tendon force bracket [{lower_}, {upper_}])",
        residual_ = compact(.residual),
        lower_ = compact(.lower),
        upper_ = compact(.upper)
    )]
    MusculotendonNoConvergence {
        /// Index of the sample.
        sample: usize,
        /// Evaluations performed.
        iterations: usize,
        /// |tendon force − fibre force along the tendon| / F_max at the best iterate.
        residual: f64,
        /// Lower end of the final bracket (tendon force / F_max).
        lower: f64,
        /// Upper end of the final bracket (tendon force / F_max).
        upper: f64,
    },

    /// An adaptive integration could not go on: its step size fell below the
    /// float's resolution of the time (the system too stiff for an explicit
    /// method there, or its right-hand side undefined nearby), or it used up
    /// its step limit.
    #[error("adaptive integration stopped at t = {time_} s: {reason} (step {step_} s)", time_ = compact(.time), step_ = compact(.step))]
    IntegrationFailed {
        /// Time reached, in s.
        time: f64,
        /// The last step size tried, in s.
        step: f64,
        /// Why it stopped.
        reason: &'static str,
    },

    /// An error of one unit of a [`UnitSet`](crate::musculotendon::UnitSet),
    /// with the unit's index.
    #[error("unit {unit}: {source}")]
    Unit {
        /// Index of the unit in the set.
        unit: usize,
        /// What went wrong there.
        #[source]
        source: Box<Error>,
    },

    /// A series that must increase strictly (event times, crank angles) does not.
    #[error("series `{series}` does not increase at sample {index} ({value_} after {previous_})", value_ = compact(.value), previous_ = compact(.previous))]
    NotIncreasing {
        /// Name of the series.
        series: &'static str,
        /// Index of the first sample that is not greater than the one before.
        index: usize,
        /// Its value.
        value: f64,
        /// The value before it.
        previous: f64,
    },

    /// A fit has fewer usable points than it needs (after selecting the region it fits).
    #[error("{fit} needs at least {needed} points, found {found}")]
    TooFewPoints {
        /// The fit.
        fit: &'static str,
        /// Points needed.
        needed: usize,
        /// Points found.
        found: usize,
    },

    /// Three markers that should define a rigid frame are coincident or collinear.
    #[error("degenerate marker triad: {reason}")]
    DegenerateTriad {
        /// What is degenerate.
        reason: &'static str,
    },

    /// A result is not finite in the float type although every input was: the
    /// inputs are too large in magnitude for it (a difference or a ratio
    /// overflows), or too nearly degenerate (a slope of nearly zero divides).
    #[error(
        "{quantity} is not finite in the float type ({value_}): the inputs are too large in magnitude, or too nearly degenerate, for it", value_ = compact(.value))]
    NotRepresentable {
        /// The quantity that overflowed.
        quantity: &'static str,
        /// Its value (±∞ or NaN).
        value: f64,
    },

    /// The strict option of a plausibility report
    /// ([`Report::strict`](crate::plausibility::Report::strict)): a sample that
    /// looks like a units slip.
    #[error(
        "sample {index} of `{series}` = {value_} is implausible ({count_} of concern): expected {expected}",
        value_ = compact(.value),
        count_ = counted(.count, "sample", "samples")
    )]
    Implausible {
        /// The series or parameter.
        series: &'static str,
        /// The first sample of concern.
        index: usize,
        /// Its value.
        value: f64,
        /// The plausible range, in words.
        expected: &'static str,
        /// How many samples are of concern.
        count: usize,
    },

    /// A named channel (of a lab trial, a table, a C3D, a model's muscles or a
    /// MuscleAnalysis) is missing, duplicated, of the wrong length, or holds a bad sample.
    #[error("channel `{channel}`: {fault}")]
    Channel {
        /// The channel's name, as given.
        channel: String,
        /// What is wrong, as a cause a caller can match.
        fault: ChannelFault,
    },

    /// A calibration could not be set up or did not finish: bad bounds or
    /// priors, a model that failed or gave non-finite residuals (with the
    /// parameter values that caused it).
    #[error("calibration: {fault} (parameters: {parameters_})", parameters_ = named_values(.parameters))]
    Fit {
        /// What went wrong, as a cause a caller can match.
        fault: FitFault,
        /// The parameters by name, at the values concerned.
        parameters: Vec<(String, f64)>,
    },

    /// A file could not be opened, read or written ([`io`](crate::io)).
    #[error("{file}: {fault}")]
    Io {
        /// The file, as given.
        file: String,
        /// What the operating system reported, or the size limit.
        fault: IoFault,
    },

    /// A file's contents are not what its format requires: a truncated C3D,
    /// a header without `endheader`, a non-numeric cell, a missing column
    /// ([`io`](crate::io)).
    #[error("{file}{line_}: {fault}", line_ = at_line(.line))]
    Format {
        /// The file, as given (or the name a parser was handed).
        file: String,
        /// The text line at fault, counted from 1, where there is one.
        line: Option<usize>,
        /// What is wrong, with the column or byte offset where one is at fault.
        fault: FormatFault,
    },

    /// A file holds something the crate does not model: an OpenSim muscle
    /// type, or a property set to a value its component cannot take
    /// ([`io::osim`](crate::io::osim)).
    #[error("{file}: {item} is not supported: {fault}")]
    Unsupported {
        /// The file, as given.
        file: String,
        /// What is not supported (an object of the file, by name and type).
        item: String,
        /// Why, and what the crate supports instead.
        fault: UnsupportedFault,
    },

    /// A writer was given what its format cannot hold so that it reads back
    /// unchanged ([`io`](crate::io)): nothing is written.
    #[error("{format}: {item} cannot be written: {fault}")]
    Unwritable {
        /// The format ("CSV", "STO", "C3D").
        format: &'static str,
        /// What cannot be written: a column, a label, a marker, the table.
        item: String,
        /// Why, as a cause a caller can match.
        fault: WriteFault,
    },

    /// An iterative procedure did not reach its tolerance within its iteration limit.
    #[error("{procedure} did not converge in {iterations} iterations (residual {residual_})", residual_ = compact(.residual))]
    NoConvergence {
        /// What was being solved.
        procedure: &'static str,
        /// Iterations performed.
        iterations: usize,
        /// Residual at the last iterate.
        residual: f64,
    },
}

/// Why a file could not be opened, read or written ([`Error::Io`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IoFault {
    /// The operating system's error: its kind, and its message.
    #[error("{message}")]
    System {
        /// The kind of the `std::io::Error` (`NotFound`, `PermissionDenied`, …).
        kind: std::io::ErrorKind,
        /// Its message.
        message: String,
    },
    /// The path is not a regular file: a FIFO, a device, a socket or a
    /// directory, which a reader refuses before it reads (a FIFO would block, a
    /// device never end).
    #[error("{kind}, not a regular file: the readers read regular files only")]
    NotRegularFile {
        /// What it is, in words ("a FIFO (named pipe)", "a character device", "a directory").
        kind: &'static str,
    },
    /// The file is larger than a reader reads ([`io::MAX_FILE_BYTES`](crate::io), 1 GiB).
    #[error("{bytes} bytes, more than the {limit} a reader reads")]
    TooLarge {
        /// The file's size, bytes.
        bytes: u64,
        /// The limit, bytes.
        limit: u64,
    },
}

impl From<std::io::Error> for IoFault {
    fn from(e: std::io::Error) -> Self {
        Self::System { kind: e.kind(), message: e.to_string() }
    }
}

/// Why a writer refuses what it was given ([`Error::Unwritable`]): what the
/// format cannot hold, or would read back otherwise.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WriteFault {
    /// A text (a label, a unit, a name) the format's reader would read back otherwise.
    #[error("`{text}` {why}")]
    Text {
        /// The text.
        text: String,
        /// What the reader would make of it, and what the format needs.
        why: &'static str,
    },
    /// A unit the readers convert to SI: the values would come back scaled.
    #[error("the unit `{unit}` is read back as `{si}` (values × {factor}): convert the column to SI first")]
    NotSi {
        /// The unit given.
        unit: String,
        /// The SI unit a reader gives.
        si: &'static str,
        /// The factor a reader applies.
        factor: f64,
    },
    /// A value the format does not hold (an infinity; beyond f32 in a C3D; a
    /// marker with some coordinates missing and others not).
    #[error("sample {sample} ({value}) does not fit the format")]
    Value {
        /// The sample (row, frame), from 0.
        sample: usize,
        /// Its value.
        value: f64,
    },
    /// More of something than the format holds.
    #[error("{found} {what}, more than the format's {limit}")]
    TooMany {
        /// What ("markers", "analog channels", "frames", "bytes of parameters").
        what: &'static str,
        /// How many were given.
        found: usize,
        /// The most the format holds.
        limit: usize,
    },
    /// A time base the format does not hold.
    #[error("{value} {why}")]
    TimeBase {
        /// The rate (Hz) or time (s) at fault.
        value: f64,
        /// What the format needs.
        why: &'static str,
    },
}

/// What is wrong with a file's contents ([`Error::Format`]); the line, where there is
/// one, is the error's.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FormatFault {
    /// Byte `byte` of the file is not UTF-8 text.
    #[error("byte {byte} is not UTF-8 text")]
    NotText {
        /// The byte's offset in the file, from 0.
        byte: usize,
    },
    /// The file is not XML: the parser's message.
    #[error("not XML: {message}")]
    NotXml {
        /// The XML parser's message.
        message: String,
    },
    /// The file is not of the format at all; `evidence` says what shows it.
    #[error("not a {format} file ({evidence})")]
    NotFormat {
        /// The format expected ("C3D").
        format: &'static str,
        /// What shows it is not one.
        evidence: &'static str,
    },
    /// A part the format requires is absent: a header line or key, a column, an element.
    #[error("missing {part}")]
    Missing {
        /// The part, as named in the format.
        part: String,
    },
    /// A field's text is not a number.
    #[error("{field}: `{text}` is not a number")]
    NotANumber {
        /// The field: a column, a header key, an XML element.
        field: String,
        /// Its text.
        text: String,
    },
    /// A field holds a value the format (or the crate) does not allow.
    #[error("{field} is `{value}`: {expected}")]
    Invalid {
        /// The field, as named in the format (with its byte offset in a binary file).
        field: String,
        /// The value found.
        value: String,
        /// What it must be.
        expected: &'static str,
    },
    /// A row of `found` cells where the header names `expected`.
    #[error("{found} cells, where the header names {expected}")]
    RowLength {
        /// Cells in the row.
        found: usize,
        /// Cells the header names.
        expected: usize,
    },
    /// The header declares a count (of rows, columns, markers, frames) the file does not
    /// hold: a truncated file, or a header left from another.
    #[error("the header says {field}={declared}, the file has {found}")]
    Count {
        /// The header's key.
        field: &'static str,
        /// The value the header gives.
        declared: String,
        /// How many the file has.
        found: usize,
    },
    /// A binary file ends before a part it declares.
    #[error("truncated: {part} at byte {offset} needs {needed} bytes, the file has {length}")]
    Truncated {
        /// The part being read.
        part: String,
        /// Its byte offset.
        offset: usize,
        /// Its size, bytes.
        needed: usize,
        /// The file's size, bytes.
        length: usize,
    },
    /// A declared size larger than any file a reader reads.
    #[error("{what} is more than a file holds")]
    Oversized {
        /// The size, as declared.
        what: String,
    },
    /// A value that must be finite is not (NaN, as an empty cell reads, or infinite).
    #[error("{item} is not finite{time_}", time_ = at_time(.time))]
    NonFinite {
        /// The column or marker (and frame), as named.
        item: String,
        /// The time, s, where the file has one.
        time: Option<f64>,
    },
    /// The time column is not the uniform, increasing time base the call needs.
    #[error("{0}")]
    Time(TimeFault),
    /// Two files of one analysis disagree.
    #[error("its {what} are not those of the {reference} file")]
    Mismatch {
        /// What differs ("times", "muscles").
        what: &'static str,
        /// The file compared with.
        reference: &'static str,
    },
    /// The CSV parser's message.
    #[error("{message}")]
    Csv {
        /// The `csv` crate's message.
        message: String,
    },
    /// The table, trial or channel built from the contents is not valid: the crate's
    /// own error (two columns of one name, a channel of another length).
    #[error("{0}")]
    Contents(Box<Error>),
}

/// What is wrong with a file's time column ([`FormatFault::Time`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TimeFault {
    /// A time is not finite.
    #[error("the time is not finite")]
    NonFinite,
    /// The times do not increase from the first row to the last.
    #[error("the times do not increase from the first row to the last")]
    NotIncreasing,
    /// A time off the uniform grid between the first and last (a dropped or repeated frame).
    #[error("time {time_} s is off the uniform grid of the first and last times (a dropped or repeated frame?)", time_ = compact(.time))]
    OffGrid {
        /// The time, s.
        time: f64,
    },
    /// The header's rate is not the times'.
    #[error("the header's rate is {declared_} Hz, but the times step at {stepped_} Hz", declared_ = compact(.declared), stepped_ = compact(.stepped))]
    Rate {
        /// The header's rate, Hz.
        declared: f64,
        /// The rate of the times, Hz.
        stepped: f64,
    },
}

/// Why a file's object is not supported ([`Error::Unsupported`],
/// [`io::osim::MuscleModel::Unsupported`](crate::io)). Its texts are `Box<str>`, which keeps
/// [`Error`] small.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum UnsupportedFault {
    /// A muscle class the crate does not read; the classes it does.
    #[error("the crate reads {supported_}", supported_ = .supported.join(", "))]
    Class {
        /// The classes the crate reads.
        supported: Box<[Box<str>]>,
    },
    /// The muscle is of another class than the one asked for.
    #[error("it is a {class}, not a {wanted}")]
    NotClass {
        /// Its class.
        class: Box<str>,
        /// The class asked for.
        wanted: Box<str>,
    },
    /// A property set to a value the crate's component cannot take.
    #[error("{property} is {value} ({why})")]
    Property {
        /// The property.
        property: Box<str>,
        /// Its value, in words ("not 0", "true").
        value: Box<str>,
        /// Why the crate cannot take it.
        why: Box<str>,
    },
    /// Some but not all of a curve's three optional shape properties (OpenSim takes all three or none).
    #[error("{curve} gives some of {properties_} (OpenSim takes all three or none)", properties_ = .properties.join(", "))]
    PartialShape {
        /// The curve's element.
        curve: Box<str>,
        /// Its three shape properties.
        properties: Box<[Box<str>]>,
    },
    /// The file is in degrees, and the model does not say whether this coordinate is an angle.
    #[error(
        "the file is in degrees, and the model's joint `{joint}` does not say whether the coordinate is an angle (name the angle columns with Angles::Columns)"
    )]
    AngleUnknown {
        /// The coordinate's joint.
        joint: Box<str>,
    },
    /// The file is in degrees (`inDegrees=yes`), and nothing the reader was
    /// given says whether these columns are angles.
    #[error(
        "the file is in degrees, and nothing says whether {columns_} are angles (name the angle columns with Angles::Columns; Angles::Columns(&[]) for none)",
        columns_ = .columns.join(", ")
    )]
    AnglesUnclassified {
        /// The columns.
        columns: Box<[Box<str>]>,
    },
}

/// What is wrong with a named channel ([`Error::Channel`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ChannelFault {
    /// There is no channel of this name; `kind` says what was looked for ("channel", "column",
    /// "marker", "muscle", "moment-arm coordinate") and `available` lists the names there are.
    #[error("no such {kind} (there are: {available_})", available_ = .available.join(", "))]
    Missing {
        /// What was looked for.
        kind: &'static str,
        /// The names there are.
        available: Vec<String>,
    },
    /// The name is given twice, or is taken already.
    #[error("named twice")]
    Duplicate,
    /// `found` samples where `expected` are needed.
    #[error("{found_}, where {expected} are needed", found_ = counted(.found, "sample", "samples"))]
    Length {
        /// Samples given.
        found: usize,
        /// Samples needed.
        expected: usize,
    },
    /// Sample `sample` (from 0) is not finite.
    #[error("sample {sample} is not finite")]
    NonFinite {
        /// The sample, from 0.
        sample: usize,
    },
    /// Sample `sample` (a frame, from 0) is beyond what the format stores (a C3D's f32).
    #[error("sample {sample} does not fit the format's f32")]
    NotRepresentable {
        /// The sample, from 0.
        sample: usize,
    },
    /// A marker is missing from frame `frame` (from 0), and the gap policy does not fill it.
    #[error("marker missing from frame {frame} (from 0), a gap the policy does not fill")]
    Gap {
        /// The frame, from 0.
        frame: usize,
    },
}

/// What stopped a calibration or a least-squares fit ([`Error::Fit`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FitFault {
    /// A parameter's bounds or start are unusable; `expected` says what they must be.
    #[error("parameter `{name}`: {expected}")]
    Parameter {
        /// The parameter's name.
        name: String,
        /// What its bounds and start must be.
        expected: &'static str,
    },
    /// Two parameters share a name.
    #[error("parameter `{name}` is named twice")]
    DuplicateParameter {
        /// The name given twice.
        name: String,
    },
    /// A fit needs at least one parameter and one residual.
    #[error("{parameters_} and {residuals_}: at least one of each needed", parameters_ = counted(.parameters, "parameter", "parameters"), residuals_ = counted(.residuals, "residual", "residuals"))]
    Size {
        /// Parameters given.
        parameters: usize,
        /// Residuals given.
        residuals: usize,
    },
    /// A fit larger than the crate runs ([`calibration::MAX_PARAMETERS`](crate::calibration::MAX_PARAMETERS),
    /// [`MAX_JACOBIAN_ENTRIES`](crate::calibration::MAX_JACOBIAN_ENTRIES),
    /// [`MAX_STARTS`](crate::calibration::MAX_STARTS)): refused before anything is allocated.
    #[error("{found} {what}, more than the limit of {limit}")]
    TooLarge {
        /// What is counted ("parameters", "Jacobian entries (residuals × parameters)", "starts").
        what: &'static str,
        /// How many were asked for.
        found: usize,
        /// The limit.
        limit: usize,
    },
    /// A prior names no parameter, or has a value that is not finite or a sigma that is not
    /// positive.
    #[error(
        "prior on index {index}: an index below the parameter count, a finite value and sigma > 0 needed"
    )]
    Prior {
        /// The prior's parameter index.
        index: usize,
    },
    /// The fit settings are out of range.
    #[error(
        "settings: tolerance in (0, 1), max_evaluations ≥ 1, difference_step in (0, 0.1), identifiability_limit > 1"
    )]
    Settings,
    /// The model returned an error.
    #[error("the model failed: {0}")]
    Model(Box<Error>),
    /// The model wrote a residual that is not finite.
    #[error("residual {index} is not finite")]
    NonFiniteResidual {
        /// The residual, from 0.
        index: usize,
    },
    /// The optimiser stopped without meeting its tolerance.
    #[error("the optimiser stopped: {termination}")]
    Stopped {
        /// Its reason, as the optimiser gives it.
        termination: String,
    },
    /// At the solution, the model failed while its Jacobian was formed.
    #[error("at the solution: {0}")]
    Statistics(Box<FitFault>),
    /// The decomposition of the Jacobian at the solution failed.
    #[error("the Jacobian's decomposition failed: {0}")]
    Decomposition(Box<Error>),
    /// A calibration without trials, or with a trial without series.
    #[error("{0}")]
    Trials(TrialFault),
    /// No start of a multi-start calibration gave a fit, or none was asked for.
    #[error("no start gave a fit (at least one start is needed)")]
    NoStart,
}

/// What is wrong with the trials of a calibration ([`FitFault::Trials`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TrialFault {
    /// No trials were given.
    #[error("no trials")]
    None,
    /// A trial has no measured series.
    #[error("trial `{trial}` has no measured series")]
    NoSeries {
        /// The trial's name.
        trial: String,
    },
    /// A series is empty.
    #[error("trial `{trial}`: series `{series}` is empty")]
    EmptySeries {
        /// The trial's name.
        trial: String,
        /// The series' name.
        series: String,
    },
    /// A sample of a series is not finite.
    #[error("trial `{trial}`: sample {sample} of series `{series}` is not finite")]
    NonFinite {
        /// The trial's name.
        trial: String,
        /// The series' name.
        series: String,
        /// The sample, from 0.
        sample: usize,
    },
    /// A series' weight or scale is not positive and finite.
    #[error("trial `{trial}`: series `{series}` needs a weight and a scale > 0")]
    WeightOrScale {
        /// The trial's name.
        trial: String,
        /// The series' name.
        series: String,
    },
    /// The model predicted a series of another length than the measured one.
    #[error("trial `{trial}`: the model predicted {predicted_} of series `{series}`, measured {measured}", predicted_ = counted(.predicted, "sample", "samples"))]
    PredictionLength {
        /// The trial's name.
        trial: String,
        /// The series' name.
        series: String,
        /// Samples predicted.
        predicted: usize,
        /// Samples measured.
        measured: usize,
    },
    /// A cross-validation's training index is not a trial's.
    #[error("training index {index}: the calibration has {trials_}", trials_ = counted(.trials, "trial", "trials"))]
    TrainingIndex {
        /// The index given.
        index: usize,
        /// Trials there are.
        trials: usize,
    },
    /// A training index is given twice.
    #[error("training index {index} is given twice")]
    DuplicateTraining {
        /// The index given twice.
        index: usize,
    },
    /// A cross-validation needs at least one training and one held-out trial.
    #[error("{training} training and {held_out} held-out trials: at least one of each needed")]
    Split {
        /// Training trials.
        training: usize,
        /// Held-out trials.
        held_out: usize,
    },
}
