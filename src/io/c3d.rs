//! C3D files (C3D.org's format): marker trajectories and analog channels
//! (EMG, force plates) with their rates, labels, units and scale factors,
//! read from files of any of the three processor types (Intel, DEC, MIPS) in
//! integer or float format, and written (Intel, float) so that ezc3d and
//! OpenSim read them back.
//!
//! What is read: the header; every parameter group and parameter (kept as
//! [`C3d::parameters`], so force-plate geometry `FORCE_PLATFORM:*` and
//! anything else is at hand); `POINT:USED`, `SCALE`, `RATE`, `FRAMES`,
//! `DATA_START`, `UNITS`, `LABELS` (and `LABELS2`, …); `ANALOG:USED`, `RATE`,
//! `SCALE`, `OFFSET`, `GEN_SCALE`, `FORMAT`, `UNITS`, `LABELS` (and
//! `LABELS2`, …). Markers become [`Markers`] in m (a negative residual is a
//! missing sample, NaN); analog channels a [`LabTrial`] at the analog rate,
//! each value (raw − offset) × scale × general scale, in SI where the unit is
//! one [`to_si`](super::to_si) knows (mV → V, N·mm → N·m). As ezc3d, the
//! reader takes a signed file's `ANALOG:OFFSET` by its magnitude, and reads
//! `SCALE2`, `OFFSET2`, … for files of more than 255 channels.
//!
//! Why not the `c3dio` crate: version 0.8.0 aborts the process (an
//! allocation of 86 GB) on a file whose header has a few mutated bytes, which
//! no caller can catch; this reader bounds every allocation by the file's
//! size and reports such a file as an [`Error::Format`].

use super::{Markers, format_error};
use crate::error::{Error, FormatFault, Result, WriteFault};
use crate::lab::LabTrial;
use std::collections::{HashMap, HashSet};
use std::path::Path;

/// The most markers, or analog channels, a C3D file is read with (65 535,
/// what the header's 16-bit words hold): a `USED` of more is an
/// [`Error::Format`] before anything is allocated.
pub const MAX_C3D_CHANNELS: usize = 65_535;

/// The most bytes of data a parameter [`write_c3d`] writes holds (its entry
/// is found through a signed 16-bit offset): a text parameter of more, such
/// as 255 labels of 255 characters, is refused.
const MAX_PARAMETER_DATA: usize = 32_000;

/// The value of a C3D parameter.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ParameterValue {
    /// A character array, as strings (trailing blanks trimmed).
    Text(Vec<String>),
    /// Bytes.
    Bytes(Vec<u8>),
    /// 16-bit integers.
    Integers(Vec<i16>),
    /// 32-bit floats.
    Floats(Vec<f32>),
}

/// A C3D parameter: `GROUP:NAME`, its dimensions and value.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Parameter {
    /// Its group's name (upper case, as in the file).
    pub group: String,
    /// Its name.
    pub name: String,
    /// Its dimensions, as the file gives them (a character array's first is the string width).
    pub dimensions: Vec<usize>,
    /// Its value.
    pub value: ParameterValue,
}

impl Parameter {
    /// The value as floats (integers and bytes converted), if numeric.
    pub fn numbers(&self) -> Option<Vec<f64>> {
        match &self.value {
            ParameterValue::Floats(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            ParameterValue::Integers(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            ParameterValue::Bytes(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            ParameterValue::Text(_) => None,
        }
    }
}

/// A C3D file read.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct C3d {
    /// The markers, in m at the point rate (NaN where a sample is missing).
    pub markers: Markers,
    /// The analog channels at the analog rate (`None` where the file has none),
    /// scaled to their units; time 0 at the first frame, as the markers.
    pub analog: Option<LabTrial<f64>>,
    /// Every parameter of the file, in file order.
    pub parameters: Vec<Parameter>,
}

impl C3d {
    /// The parameter `group:name` (case-insensitive), if the file has it.
    pub fn parameter(&self, group: &str, name: &str) -> Option<&Parameter> {
        self.parameters
            .iter()
            .find(|p| p.group.eq_ignore_ascii_case(group) && p.name.eq_ignore_ascii_case(name))
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Processor {
    Intel,
    Dec,
    Mips,
}

struct Reader<'a> {
    file: &'a str,
    bytes: &'a [u8],
    processor: Processor,
}

impl Reader<'_> {
    fn bytes_at(&self, at: usize, n: usize, what: &str) -> Result<&[u8]> {
        at.checked_add(n).and_then(|end| self.bytes.get(at..end)).ok_or_else(|| {
            let length = self.bytes.len();
            format_error(
                self.file,
                None,
                FormatFault::Truncated { part: what.into(), offset: at, needed: n, length },
            )
        })
    }

    fn i16(&self, b: &[u8]) -> i16 {
        let pair = [b[0], b[1]];
        if self.processor == Processor::Mips { i16::from_be_bytes(pair) } else { i16::from_le_bytes(pair) }
    }

    fn f32(&self, b: &[u8]) -> f32 {
        match self.processor {
            Processor::Intel => f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
            Processor::Mips => f32::from_be_bytes([b[0], b[1], b[2], b[3]]),
            // DEC (VAX F): the 16-bit words swapped give an IEEE float four times the value.
            Processor::Dec => f32::from_le_bytes([b[2], b[3], b[0], b[1]]) / 4.0,
        }
    }
}

/// Reads the C3D file at `path`.
///
/// # Errors
/// [`Error::Io`] where the file cannot be read; [`Error::Format`] naming the
/// byte offset or parameter: not a C3D (no 0x50 key), an unknown processor
/// type, a parameter section or data section that runs past the end of the
/// file, markers or channels of more than the file holds, a point unit that
/// is not a length, rates that are not positive, an analog rate that is not
/// a whole multiple of the point rate, a non-finite analog sample.
///
/// # Example
/// ```
/// let c3d = musculotendon::io::read_c3d(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/io/float.c3d"))?;
/// assert_eq!(c3d.markers.labels, ["HEEL", "TOE"]);
/// assert_eq!(c3d.markers.rate, 100.0);
/// let emg = c3d.analog.as_ref().expect("two EMG channels");
/// assert_eq!((emg.sampling_rate(), emg.unit("EMG_LG")?), (1000.0, "V")); // mV in the file
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn read_c3d(path: impl AsRef<Path>) -> Result<C3d> {
    let path = path.as_ref();
    let bytes = super::read_bytes(path)?;
    parse_c3d(&path.display().to_string(), &bytes)
}

/// Parses the bytes of a C3D file (`file` names it in errors); as [`read_c3d`].
///
/// # Errors
/// As [`read_c3d`].
pub fn parse_c3d(file: &str, bytes: &[u8]) -> Result<C3d> {
    let fail = |fault: FormatFault| format_error(file, None, fault);
    let invalid =
        |field: String, value: String, expected| fail(FormatFault::Invalid { field, value, expected });
    if bytes.len() < 512 || bytes[1] != 0x50 {
        return Err(fail(FormatFault::NotFormat {
            format: "C3D",
            evidence: "no 0x50 key in the header's second byte",
        }));
    }
    let parameter_start = (usize::from(bytes[0]).max(1) - 1) * 512;
    let probe = Reader { file, bytes, processor: Processor::Intel };
    let section = probe.bytes_at(parameter_start, 4, "the parameter section's header")?;
    let processor = match section[3] {
        84 => Processor::Intel,
        85 => Processor::Dec,
        86 => Processor::Mips,
        p => {
            return Err(invalid(
                format!("the processor type (byte {})", parameter_start + 3),
                p.to_string(),
                "must be 84 (Intel), 85 (DEC) or 86 (MIPS)",
            ));
        }
    };
    let r = Reader { file, bytes, processor };
    let parameters = read_parameters(&r, parameter_start, usize::from(section[2]).max(1) * 512)?;
    // Each parameter by group and name (the first of a name, as a linear search finds it).
    let mut by_name: HashMap<(&str, &str), &Parameter> = HashMap::with_capacity(parameters.len());
    for p in &parameters {
        by_name.entry((p.group.as_str(), p.name.as_str())).or_insert(p);
    }
    let find = |group: &str, name: &str| by_name.get(&(group, name)).copied();
    let number = |group: &str, name: &str| {
        find(group, name).and_then(Parameter::numbers).and_then(|v| v.first().copied())
    };
    let text = |group: &str, name: &str| match find(group, name).map(|p| &p.value) {
        Some(ParameterValue::Text(t)) => t.clone(),
        _ => Vec::new(),
    };
    let header_word = |k: usize| r.i16(&bytes[2 * k..2 * k + 2]);
    let header_float = |k: usize| r.f32(&bytes[2 * k..2 * k + 4]);
    // Counts stored as 16-bit words are unsigned (files of more than 32767 frames).
    let unsigned = |v: f64| if v < 0.0 { v + 65536.0 } else { v };

    // A count is a whole number of at most MAX_C3D_CHANNELS, checked before anything is allocated.
    let count = |field: &str, v: f64| -> Result<usize> {
        let v = unsigned(v);
        if v.is_finite() && v >= 0.0 && v <= MAX_C3D_CHANNELS as f64 && v.fract() == 0.0 {
            Ok(v as usize)
        } else {
            Err(invalid(field.into(), v.to_string(), "must be a whole number from 0 to 65535"))
        }
    };
    let points = count("POINT:USED", number("POINT", "USED").unwrap_or(f64::from(header_word(1))))?;
    let scale = number("POINT", "SCALE").unwrap_or(f64::from(header_float(6)));
    let rate = number("POINT", "RATE").unwrap_or(f64::from(header_float(10)));
    let first_frame = unsigned(f64::from(header_word(3))) as usize;
    let last_frame = unsigned(f64::from(header_word(4))) as usize;
    let frames = match number("POINT", "FRAMES") {
        Some(f) => unsigned(f) as usize,
        None => (last_frame + 1).saturating_sub(first_frame.max(1)),
    };
    if !(rate.is_finite() && rate > 0.0) {
        return Err(invalid("POINT:RATE".into(), rate.to_string(), "must be positive (Hz)"));
    }
    let analog_used = number("ANALOG", "USED").map_or(Ok(0), |v| count("ANALOG:USED", v))?;
    let total = unsigned(f64::from(header_word(2))) as usize;
    let analog_per_frame = match (total.checked_div(analog_used), number("ANALOG", "RATE").map(|a| a / rate))
    {
        (None, _) => 0,
        (Some(_), Some(k)) if k.is_finite() && k >= 1.0 && (k - k.round()).abs() < 1e-6 => k.round() as usize,
        (Some(_), Some(k)) => {
            return Err(invalid(
                "ANALOG:RATE / POINT:RATE".into(),
                k.to_string(),
                "must be a whole number (analog samples per frame)",
            ));
        }
        (Some(per_frame), None) => per_frame,
    };
    let integer = scale > 0.0;
    let word = if integer { 2 } else { 4 };
    let data_start_block = number("POINT", "DATA_START").map_or(f64::from(header_word(8)), unsigned) as usize;
    let data_start = data_start_block.max(1).saturating_sub(1).saturating_mul(512);
    let frame_bytes = analog_used
        .checked_mul(analog_per_frame)
        .and_then(|a| a.checked_add(points.checked_mul(4)?))
        .and_then(|n| n.checked_mul(word))
        .filter(|&n| n <= super::MAX_FILE_BYTES as usize)
        .ok_or_else(|| {
            fail(FormatFault::Oversized { what: format!("{analog_per_frame} analog samples per frame") })
        })?;
    // Without markers or analog channels a frame holds nothing: nothing is read or kept per frame.
    let frames = if frame_bytes == 0 { 0 } else { frames };
    let needed = frames.checked_mul(frame_bytes).filter(|&n| n <= super::MAX_FILE_BYTES as usize);
    let needed = needed.ok_or_else(|| {
        fail(FormatFault::Oversized { what: format!("{frames} frames of {frame_bytes} bytes") })
    })?;
    let data = r.bytes_at(
        data_start,
        needed,
        &format!("{frames} frames of {points} markers and {analog_used} analog channels"),
    )?;

    let unit = text("POINT", "UNITS").first().cloned().unwrap_or_else(|| "mm".to_owned());
    let to_m = match super::to_si(&unit) {
        Some(("m", f)) => f,
        _ => return Err(invalid("POINT:UNITS".into(), unit, "must be mm, cm or m")),
    };
    let value = |b: &[u8]| if integer { f64::from(r.i16(b)) } else { f64::from(r.f32(b)) };
    let point_scale = if integer { scale } else { 1.0 };
    let mut positions = vec![Vec::with_capacity(frames); points];
    let mut analog_raw = vec![Vec::with_capacity(frames * analog_per_frame); analog_used];
    for frame in data.chunks_exact(frame_bytes.max(1)).take(frames) {
        for (m, p) in positions.iter_mut().enumerate() {
            let at = 4 * m * word;
            let residual = value(&frame[at + 3 * word..at + 4 * word]);
            let xyz = if residual < 0.0 {
                [f64::NAN; 3]
            } else {
                [0, 1, 2].map(|a| value(&frame[at + a * word..at + (a + 1) * word]) * point_scale * to_m)
            };
            if xyz.iter().any(|v| v.is_infinite()) || (residual >= 0.0 && xyz.iter().any(|v| v.is_nan())) {
                let item = format!("marker {} at frame {} (present)", m + 1, p.len());
                return Err(fail(FormatFault::NonFinite { item, time: None }));
            }
            p.push(xyz);
        }
        let analog_at = 4 * points * word;
        for k in 0..analog_per_frame {
            for (c, channel) in analog_raw.iter_mut().enumerate() {
                let at = analog_at + (k * analog_used + c) * word;
                channel.push(value(&frame[at..at + word]));
            }
        }
    }
    let labels = |group: &str, prefix: &str, n: usize| {
        let mut all = text(group, "LABELS");
        for k in 2.. {
            let more = text(group, &format!("LABELS{k}"));
            if more.is_empty() || all.len() >= n {
                break;
            }
            all.extend(more);
        }
        all.resize_with(n, String::new);
        all.iter()
            .enumerate()
            .map(|(i, l)| if l.is_empty() { format!("{prefix}{}", i + 1) } else { l.clone() })
            .collect::<Vec<_>>()
    };
    let start_time = first_frame.saturating_sub(1) as f64 / rate;
    let markers = Markers { labels: labels("POINT", "point", points), rate, start_time, positions };
    let analog = if analog_used == 0 {
        None
    } else {
        let continued = |name: &str| {
            let mut all = find("ANALOG", name).and_then(Parameter::numbers).unwrap_or_default();
            for k in 2.. {
                match find("ANALOG", &format!("{name}{k}")).and_then(Parameter::numbers) {
                    Some(more) if all.len() < analog_used => all.extend(more),
                    _ => break,
                }
            }
            all
        };
        let scales = continued("SCALE");
        let offsets = continued("OFFSET");
        let general = number("ANALOG", "GEN_SCALE").unwrap_or(1.0);
        let unsigned_format =
            text("ANALOG", "FORMAT").first().is_some_and(|f| f.eq_ignore_ascii_case("UNSIGNED"));
        let units = text("ANALOG", "UNITS");
        let names = labels("ANALOG", "channel", analog_used);
        let mut trial = LabTrial::new(start_time, rate * analog_per_frame as f64, frames * analog_per_frame)?;
        let mut unique = UniqueNames::default();
        for (c, raw) in analog_raw.into_iter().enumerate() {
            let s = scales.get(c).copied().unwrap_or(1.0);
            // A signed file's offset is taken as its magnitude, as ezc3d does (a negative
            // offset is a 16-bit value written as signed); an unsigned file's as unsigned.
            let o = offsets.get(c).copied().unwrap_or(0.0);
            let o = if unsigned_format { unsigned(o) } else { o.abs() };
            let (unit, to_si) = match units.get(c).map(String::as_str) {
                Some(u) => super::to_si(u).map_or((u.to_owned(), 1.0), |(si, f)| (si.to_owned(), f)),
                None => (String::new(), 1.0),
            };
            let values: Vec<f64> = raw
                .into_iter()
                .map(|v| {
                    let v = if unsigned_format && integer && v < 0.0 { v + 65536.0 } else { v };
                    (v - o) * s * general * to_si
                })
                .collect();
            let name = unique.name(&names[c]);
            trial.add_channel(&name, &unit, values).map_err(|e| fail(super::contents(e)))?;
        }
        Some(trial)
    };
    Ok(C3d { markers, analog, parameters })
}

/// Channel names made unique: `name`, or `name_2`, `name_3`, … where one of
/// that name is taken already (C3D labels need not be unique). Hashed, with
/// the next suffix kept per name: linear in the channels, however many share a label.
#[derive(Default)]
struct UniqueNames {
    taken: HashSet<String>,
    next_suffix: HashMap<String, usize>,
}

impl UniqueNames {
    fn name(&mut self, name: &str) -> String {
        if self.taken.insert(name.to_owned()) {
            return name.to_owned();
        }
        let k = self.next_suffix.entry(name.to_owned()).or_insert(2);
        loop {
            let candidate = format!("{name}_{k}");
            *k += 1;
            if self.taken.insert(candidate.clone()) {
                return candidate;
            }
        }
    }
}

/// Reads the parameter section at `start` (`length` bytes as its header says).
fn read_parameters(r: &Reader<'_>, start: usize, length: usize) -> Result<Vec<Parameter>> {
    let end = start.saturating_add(length).min(r.bytes.len());
    // Group ids as i16: a group's id byte is −id, and −(−128) does not fit an i8.
    let mut groups: HashMap<i16, String> = HashMap::new();
    let mut pending: Vec<(i16, String, Vec<usize>, ParameterValue)> = Vec::new();
    let mut at = start + 4;
    // Each entry takes at least 5 bytes: the count bounds the loop whatever the offsets say.
    for _ in 0..length / 5 + 1 {
        if at + 2 > end {
            break;
        }
        let name_length = usize::from((r.bytes[at] as i8).unsigned_abs());
        if name_length == 0 {
            break;
        }
        let id = i16::from(r.bytes[at + 1] as i8);
        let name_bytes = r.bytes_at(at + 2, name_length, "a parameter name")?;
        let name = String::from_utf8_lossy(name_bytes).trim().to_ascii_uppercase();
        let offset_at = at + 2 + name_length;
        let offset = r.i16(r.bytes_at(offset_at, 2, "a parameter offset")?);
        let body = offset_at + 2;
        if id < 0 {
            // (The first group of an id names it, as a search in file order found it.)
            groups.entry(-id).or_insert(name);
        } else if id > 0 {
            let head = r.bytes_at(body, 2, "a parameter's type")?;
            let kind = head[0] as i8;
            let dims_count = usize::from(head[1]);
            let dims: Vec<usize> = r
                .bytes_at(body + 2, dims_count, "a parameter's dimensions")?
                .iter()
                .map(|&d| usize::from(d))
                .collect();
            let count = dims.iter().try_fold(1usize, |n, &d| n.checked_mul(d)).unwrap_or(usize::MAX);
            let data_at = body + 2 + dims_count;
            let size = match kind {
                -1 | 1 => 1,
                2 => 2,
                4 => 4,
                k => {
                    return Err(format_error(
                        r.file,
                        None,
                        FormatFault::Invalid {
                            field: format!("parameter {name}'s type (byte {at})"),
                            value: k.to_string(),
                            expected: "must be -1, 1, 2 or 4",
                        },
                    ));
                }
            };
            let data =
                r.bytes_at(data_at, count.saturating_mul(size), &format!("parameter {name}'s data"))?;
            let value = match kind {
                -1 => {
                    let width = dims.first().copied().unwrap_or(1).max(1);
                    let strings = if dims.len() <= 1 {
                        vec![String::from_utf8_lossy(data).trim_end().to_owned()]
                    } else {
                        data.chunks(width)
                            .map(|c| {
                                String::from_utf8_lossy(c).trim_end().trim_matches('\0').trim().to_owned()
                            })
                            .collect()
                    };
                    ParameterValue::Text(strings)
                }
                1 => ParameterValue::Bytes(data.to_vec()),
                2 => ParameterValue::Integers(data.chunks_exact(2).map(|b| r.i16(b)).collect()),
                _ => ParameterValue::Floats(data.chunks_exact(4).map(|b| r.f32(b)).collect()),
            };
            pending.push((id, name, dims, value));
        }
        if offset <= 0 {
            break;
        }
        at = offset_at + offset as usize;
    }
    Ok(pending
        .into_iter()
        .map(|(id, name, dimensions, value)| {
            let group = groups.get(&id).map_or_else(|| format!("GROUP{id}"), Clone::clone);
            Parameter { group, name, dimensions, value }
        })
        .collect())
}

/// Writes `markers` (and `analog`, if given) as a C3D file: Intel processor,
/// float format, markers in mm (`POINT:UNITS` "mm"), analog channels with
/// scale 1, offset 0 and their units, the start time as the header's first
/// frame, as ezc3d and OpenSim read them.
///
/// [`read_c3d`] reads the file back to the same markers and channels: labels,
/// units and missing samples exactly, positions and analog values as the
/// nearest f32 (positions in mm), the rates as the nearest f32 and the start
/// time as its whole number of frames over that rate.
///
/// # Errors
/// [`Error::Io`] where the file cannot be written; [`Error::Unwritable`]
/// naming what a C3D cannot hold: more than 255 markers or analog channels, a
/// last frame past 65 535 or more than 65 535 analog samples per frame; a
/// label that is empty, not printable ASCII, longer than 255 bytes or with
/// blanks around it (or a unit so); a text parameter of more than 32 000 bytes
/// (the widest label × the labels) or parameters of more than 255 blocks; a
/// unit the reader converts to SI (`mV`: convert the channel first); a
/// value beyond f32, or a marker sample with some coordinates missing and
/// others not; a rate that is not a positive normal f32, a start time that is
/// not a whole number of frames from 0, or analog channels that start at
/// another time than the markers; [`Error::InvalidInput`] for an analog rate
/// that is not a whole multiple of the marker rate or an analog trial of
/// another length than frames × that multiple; [`Error::LengthMismatch`] or
/// [`Error::Channel`] for trajectories that are not one per label, all of one length.
///
/// # Example
/// ```
/// use musculotendon::io::{self, Markers};
/// let markers = Markers {
///     labels: vec!["HEEL".into()], rate: 100.0, start_time: 0.0,
///     positions: vec![vec![[0.1, 0.2, 0.3], [0.11, 0.2, 0.3]]],
/// };
/// let path = std::env::temp_dir().join("musculotendon_doc.c3d");
/// io::write_c3d(&path, &markers, None)?;
/// let back = io::read_c3d(&path)?;
/// assert!((back.markers.marker("HEEL")?[1][0] - 0.11).abs() < 1e-7); // f32 in the file
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn write_c3d(path: impl AsRef<Path>, markers: &Markers, analog: Option<&LabTrial<f64>>) -> Result<()> {
    super::write_bytes(path.as_ref(), &c3d_bytes(markers, analog)?)
}

fn invalid(name: &'static str, value: f64, expected: &'static str) -> Error {
    Error::InvalidInput { name, value, expected }
}

/// The bytes [`write_c3d`] writes.
///
/// # Errors
/// As [`write_c3d`], less the I/O.
pub fn c3d_bytes(markers: &Markers, analog: Option<&LabTrial<f64>>) -> Result<Vec<u8>> {
    let refuse = |item: String, fault: WriteFault| Err(super::unwritable("C3D", item, fault));
    let time_base = |value: f64, why| refuse("the time base".into(), WriteFault::TimeBase { value, why });
    if !(markers.rate.is_finite() && markers.rate > 0.0 && (markers.rate as f32).is_normal()) {
        return time_base(markers.rate, "Hz is not a marker rate a C3D holds (a positive normal f32)");
    }
    let frames = markers.frames();
    if markers.labels.len() != markers.positions.len() {
        return Err(Error::LengthMismatch {
            series: "positions",
            reference: "labels",
            expected: markers.labels.len(),
            found: markers.positions.len(),
        });
    }
    if let Some(m) = markers.positions.iter().position(|p| p.len() != frames) {
        return Err(Error::Channel {
            channel: markers.labels[m].clone(),
            fault: crate::error::ChannelFault::Length { found: markers.positions[m].len(), expected: frames },
        });
    }
    // The start time as a first frame (a 16-bit word, from 1): a whole number of frames from 0.
    let start_frames = markers.start_time * markers.rate;
    let first_frame = start_frames.round() + 1.0;
    if !(start_frames.is_finite()
        && (start_frames - start_frames.round()).abs() <= 1e-6
        && (1.0..=65_535.0).contains(&first_frame))
    {
        return time_base(
            markers.start_time,
            "s is not a start time a C3D holds (a whole number of frames from 0 to 65534)",
        );
    }
    let first_frame = first_frame as usize;
    let last_frame = first_frame + frames.max(1) - 1;
    if markers.labels.len() > 255 {
        return refuse(
            "the markers".into(),
            WriteFault::TooMany { what: "markers", found: markers.labels.len(), limit: 255 },
        );
    }
    if last_frame > 65_535 {
        return refuse(
            "the markers".into(),
            WriteFault::TooMany {
                what: "as last frame (start frame + frames)",
                found: last_frame,
                limit: 65_535,
            },
        );
    }
    let channels = analog.map_or(&[][..], LabTrial::channels);
    let per_frame = match analog {
        None => 0,
        Some(a) => {
            let k = a.sampling_rate() / markers.rate;
            if !(k >= 1.0 && (k - k.round()).abs() < 1e-9) || a.len() != frames * k.round() as usize {
                return Err(invalid(
                    "analog",
                    a.sampling_rate(),
                    "a trial at a whole multiple k of the marker rate, of frames × k samples",
                ));
            }
            let start = a.time_at(0);
            if (start - markers.start_time).abs() > 1e-9 * markers.start_time.abs().max(1.0) {
                return time_base(
                    start,
                    "s starts the analog channels, not the markers' start time: a C3D holds one",
                );
            }
            k.round() as usize
        }
    };
    if channels.len() > 255 {
        return refuse(
            "the analog channels".into(),
            WriteFault::TooMany { what: "analog channels", found: channels.len(), limit: 255 },
        );
    }
    if channels.len() * per_frame > 65_535 {
        return refuse(
            "the analog channels".into(),
            WriteFault::TooMany {
                what: "analog samples per frame",
                found: channels.len() * per_frame,
                limit: 65_535,
            },
        );
    }
    // Texts the reader reads back as they are: printable ASCII, at most 255 bytes, no blanks
    // around them (the reader trims), labels not empty (the reader names an empty one).
    let text_ok =
        |t: &str| t.len() <= 255 && t.bytes().all(|b| b == b' ' || b.is_ascii_graphic()) && t.trim() == t;
    let text_fault = |t: &str, why| WriteFault::Text { text: t.to_owned(), why };
    const LABEL: &str = "must be 1 to 255 bytes of printable ASCII without blanks around it";
    const UNIT: &str = "as a unit must be at most 255 bytes of printable ASCII without blanks around it";
    for l in &markers.labels {
        if l.is_empty() || !text_ok(l) {
            return refuse(format!("marker `{l}`"), text_fault(l, LABEL));
        }
    }
    for c in channels {
        if c.name.is_empty() || !text_ok(&c.name) {
            return refuse(format!("analog channel `{}`", c.name), text_fault(&c.name, LABEL));
        }
        if !text_ok(&c.unit) {
            return refuse(format!("analog channel `{}`", c.name), text_fault(&c.unit, UNIT));
        }
        super::check_si_unit("C3D", &c.name, &c.unit)?;
    }
    // The file holds f32: every value must be one (markers in mm), and a marker
    // sample is present (all three coordinates) or missing (all three NaN).
    let fits = |v: f64| v.is_nan() || (v.abs() as f32).is_finite();
    for (label, p) in markers.labels.iter().zip(&markers.positions) {
        let bad = p.iter().position(|xyz| {
            let missing = xyz.iter().filter(|v| v.is_nan()).count();
            (missing != 0 && missing != 3) || xyz.iter().any(|&v| !fits(v * 1e3))
        });
        if let Some(f) = bad {
            // The coordinate beyond f32, else (a partial sample) the one present.
            let value = p[f]
                .iter()
                .copied()
                .find(|v| !fits(*v * 1e3))
                .or_else(|| p[f].iter().copied().find(|v| v.is_finite()))
                .unwrap_or(f64::NAN);
            return refuse(format!("marker `{label}`"), WriteFault::Value { sample: f, value });
        }
    }
    for c in channels {
        if let Some(i) = c.values.iter().position(|&v| !fits(v)) {
            return refuse(
                format!("analog channel `{}`", c.name),
                WriteFault::Value { sample: i, value: c.values[i] },
            );
        }
    }
    let mut params = Vec::new();
    let i16s = |v: &[i16]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    let f32s = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    let group = |out: &mut Vec<u8>, id: u8, name: &str| {
        out.extend([name.len() as u8, (-(id as i8)) as u8]);
        out.extend(name.as_bytes());
        out.extend(3i16.to_le_bytes());
        out.push(0);
    };
    let parameter = |out: &mut Vec<u8>, id: u8, name: &str, kind: i8, dims: &[usize], data: &[u8]| {
        out.extend([name.len() as u8, id]);
        out.extend(name.as_bytes());
        out.extend(((5 + dims.len() + data.len()) as i16).to_le_bytes());
        out.extend([kind as u8, dims.len() as u8]);
        out.extend(dims.iter().map(|&d| d as u8));
        out.extend(data);
        out.push(0);
    };
    // A parameter's entry is found through a 16-bit offset: its data must fit in one.
    let mut oversized: Option<(String, usize)> = None;
    let mut strings = |out: &mut Vec<u8>, id: u8, name: &str, values: &[&str]| {
        let width = values.iter().map(|v| v.len()).max().unwrap_or(0).max(1);
        let data: Vec<u8> = values.iter().flat_map(|v| format!("{v:<width$}").into_bytes()).collect();
        if data.len() > MAX_PARAMETER_DATA && oversized.is_none() {
            oversized = Some((name.to_owned(), data.len()));
        }
        parameter(out, id, name, -1, &[width, values.len()], &data);
    };
    group(&mut params, 1, "POINT");
    parameter(&mut params, 1, "USED", 2, &[], &i16s(&[markers.labels.len() as i16]));
    parameter(&mut params, 1, "SCALE", 4, &[], &f32s(&[-0.1]));
    parameter(&mut params, 1, "RATE", 4, &[], &f32s(&[markers.rate as f32]));
    parameter(&mut params, 1, "FRAMES", 2, &[], &i16s(&[frames as u16 as i16]));
    let data_start_at = params.len();
    parameter(&mut params, 1, "DATA_START", 2, &[], &i16s(&[0]));
    strings(&mut params, 1, "UNITS", &["mm"]);
    strings(&mut params, 1, "LABELS", &markers.labels.iter().map(String::as_str).collect::<Vec<_>>());
    strings(&mut params, 1, "DESCRIPTIONS", &vec![""; markers.labels.len()]);
    group(&mut params, 2, "ANALOG");
    parameter(&mut params, 2, "USED", 2, &[], &i16s(&[channels.len() as i16]));
    parameter(&mut params, 2, "RATE", 4, &[], &f32s(&[(markers.rate * per_frame as f64) as f32]));
    parameter(&mut params, 2, "GEN_SCALE", 4, &[], &f32s(&[1.0]));
    parameter(&mut params, 2, "SCALE", 4, &[channels.len()], &f32s(&vec![1.0; channels.len()]));
    parameter(&mut params, 2, "OFFSET", 2, &[channels.len()], &i16s(&vec![0; channels.len()]));
    strings(&mut params, 2, "UNITS", &channels.iter().map(|c| c.unit.as_str()).collect::<Vec<_>>());
    strings(&mut params, 2, "LABELS", &channels.iter().map(|c| c.name.as_str()).collect::<Vec<_>>());
    strings(&mut params, 2, "DESCRIPTIONS", &vec![""; channels.len()]);
    strings(&mut params, 2, "FORMAT", &["SIGNED"]);
    parameter(&mut params, 2, "BITS", 2, &[], &i16s(&[16]));
    if let Some((name, bytes)) = oversized {
        return refuse(
            format!("parameter {name}"),
            WriteFault::TooMany {
                what: "bytes (the widest text × their count)",
                found: bytes,
                limit: MAX_PARAMETER_DATA,
            },
        );
    }
    let blocks = (4 + params.len()).div_ceil(512);
    if blocks > 255 {
        return refuse(
            "the parameters".into(),
            WriteFault::TooMany { what: "bytes of parameters", found: 4 + params.len(), limit: 255 * 512 },
        );
    }
    let data_start = 2 + blocks;
    // DATA_START's value is the entry's last three bytes but the description length.
    let value_at = data_start_at + 2 + "DATA_START".len() + 2 + 2;
    params[value_at..value_at + 2].copy_from_slice(&(data_start as i16).to_le_bytes());

    let mut out = vec![0u8; 512];
    out[0] = 2;
    out[1] = 0x50;
    out[2..4].copy_from_slice(&(markers.labels.len() as i16).to_le_bytes());
    out[4..6].copy_from_slice(&((channels.len() * per_frame) as u16).to_le_bytes());
    out[6..8].copy_from_slice(&(first_frame as u16).to_le_bytes());
    out[8..10].copy_from_slice(&(last_frame as u16).to_le_bytes());
    out[12..16].copy_from_slice(&(-0.1f32).to_le_bytes());
    out[16..18].copy_from_slice(&(data_start as i16).to_le_bytes());
    out[18..20].copy_from_slice(&(per_frame as i16).to_le_bytes());
    out[20..24].copy_from_slice(&(markers.rate as f32).to_le_bytes());
    out.extend([1, 0x50, blocks as u8, 84]);
    out.extend(&params);
    out.resize(512 * (1 + blocks), 0);
    for f in 0..frames {
        for p in &markers.positions {
            let [x, y, z] = p[f];
            let present = x.is_finite() && y.is_finite() && z.is_finite();
            let values = if present { [x * 1e3, y * 1e3, z * 1e3, 0.0] } else { [0.0, 0.0, 0.0, -1.0] };
            out.extend(values.iter().flat_map(|&v| (v as f32).to_le_bytes()));
        }
        for k in 0..per_frame {
            for c in channels {
                out.extend((c.values[f * per_frame + k] as f32).to_le_bytes());
            }
        }
    }
    let padded = out.len().div_ceil(512) * 512;
    out.resize(padded, 0);
    Ok(out)
}
