//! OpenSim MuscleAnalysis outputs: the musculotendon lengths that drive the
//! crate's musculotendon units, and the moment arms that sum their forces
//! into joint moments (M = Σ F_i r_i).

use super::{Angles, Table, read_sto};
use crate::error::{Error, FormatFault, Result};
use std::path::{Path, PathBuf};

/// The MuscleAnalysis results of one run: `<prefix>_MuscleAnalysis_Length.sto`
/// and every `<prefix>_MuscleAnalysis_MomentArm_<coordinate>.sto` beside it.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MuscleAnalysis {
    /// Musculotendon lengths, one column per muscle, in m.
    pub lengths: Table,
    /// Per coordinate (by name, sorted), the moment arms of every muscle about it, in m.
    pub moment_arms: Vec<(String, Table)>,
}

impl MuscleAnalysis {
    /// Reads the results in `directory` whose names start with `prefix`
    /// (the AnalyzeTool's name, e.g. `subject01` for
    /// `subject01_MuscleAnalysis_Length.sto`).
    ///
    /// # Errors
    /// [`Error::Io`] where the directory or a file cannot be read (the
    /// lengths file must exist; moment-arm files may not); as
    /// [`read_sto`] for each file; [`Error::Format`] where a moment-arm file's
    /// times or muscles are not the lengths file's.
    ///
    /// # Example
    /// ```
    /// use musculotendon::io::MuscleAnalysis;
    /// let analysis = MuscleAnalysis::read(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/io"), "leg")?;
    /// assert_eq!(analysis.lengths.labels(), ["mg", "lg", "sol", "ta"]);
    /// assert_eq!(analysis.lengths.unit("mg")?, "m");
    /// let ankle = analysis.moment_arms("ankle_angle")?;
    /// assert!(ankle.column("sol")?[0] < 0.0); // a plantar flexor
    /// # Ok::<(), musculotendon::Error>(())
    /// ```
    pub fn read(directory: impl AsRef<Path>, prefix: &str) -> Result<Self> {
        let directory = directory.as_ref();
        let stem = format!("{prefix}_MuscleAnalysis_");
        let mut lengths = read_sto(directory.join(format!("{stem}Length.sto")), Angles::None)?.table;
        lengths.units.iter_mut().for_each(|u| *u = "m".to_owned());
        let entries = std::fs::read_dir(directory)
            .map_err(|e| Error::Io { file: directory.display().to_string(), fault: e.into() })?;
        let mut files: Vec<(String, PathBuf)> = entries
            .filter_map(|e| e.ok())
            .filter_map(|e| {
                let name = e.file_name().to_str()?.to_owned();
                let coordinate =
                    name.strip_prefix(&format!("{stem}MomentArm_"))?.strip_suffix(".sto")?.to_owned();
                Some((coordinate, e.path()))
            })
            .collect();
        files.sort();
        let mut moment_arms = Vec::with_capacity(files.len());
        for (coordinate, path) in files {
            let mut table = read_sto(&path, Angles::None)?.table;
            let file = path.display().to_string();
            if table.time != lengths.time {
                let fault = FormatFault::Mismatch { what: "times", reference: "lengths" };
                return Err(super::format_error(&file, None, fault));
            }
            if table.labels != lengths.labels {
                let fault = FormatFault::Mismatch { what: "muscles", reference: "lengths" };
                return Err(super::format_error(&file, None, fault));
            }
            table.units.iter_mut().for_each(|u| *u = "m".to_owned());
            moment_arms.push((coordinate, table));
        }
        Ok(Self { lengths, moment_arms })
    }

    /// The moment arms about `coordinate`.
    ///
    /// # Errors
    /// [`Error::Channel`] where there is no file for it (the error lists the coordinates there are).
    pub fn moment_arms(&self, coordinate: &str) -> Result<&Table> {
        self.moment_arms.iter().find(|(c, _)| c == coordinate).map(|(_, t)| t).ok_or_else(|| Error::Channel {
            channel: coordinate.to_owned(),
            fault: crate::error::ChannelFault::Missing {
                kind: "moment-arm coordinate",
                available: self.moment_arms.iter().map(|(c, _)| c.clone()).collect(),
            },
        })
    }

    /// The joint moment about `coordinate` (N·m, or N for a translational
    /// coordinate) of the muscle forces `forces` (muscle name, tendon force in
    /// N per sample of the analysis): M(t) = Σ F_i(t) r_i(t).
    ///
    /// # Errors
    /// As [`moment_arms`](Self::moment_arms); [`Error::Channel`] for a muscle
    /// the analysis does not have, or named twice; a force series of another
    /// length than the analysis, or not finite (named by muscle and sample).
    pub fn joint_moment(&self, coordinate: &str, forces: &[(&str, &[f64])]) -> Result<Vec<f64>> {
        let arms = self.moment_arms(coordinate)?;
        let mut moment = vec![0.0; arms.len()];
        for (k, (muscle, force)) in forces.iter().enumerate() {
            if forces[..k].iter().any(|(m, _)| m == muscle) {
                return Err(Error::Channel {
                    channel: (*muscle).to_owned(),
                    fault: crate::error::ChannelFault::Duplicate,
                });
            }
            let r = arms.column(muscle)?;
            if force.len() != r.len() {
                return Err(Error::Channel {
                    channel: (*muscle).to_owned(),
                    fault: crate::error::ChannelFault::Length { found: force.len(), expected: r.len() },
                });
            }
            if let Some(i) = force.iter().position(|f| !f.is_finite()) {
                return Err(Error::Channel {
                    channel: (*muscle).to_owned(),
                    fault: crate::error::ChannelFault::NonFinite { sample: i },
                });
            }
            for ((m, f), r) in moment.iter_mut().zip(force.iter()).zip(r) {
                *m += f * r;
            }
        }
        Ok(moment)
    }
}
