//! The thesis's figures and tables, reproduced (exactly where the equations and
//! published tables determine them, on the synthetic lab otherwise). Shared by
//! the `thesis_figures` binary (the `thesis-figures` workspace member), the examples that draw, and the `figures` integration test.

#![allow(dead_code)]

pub mod chapter1_2;
pub mod chapter2;
pub mod chapter3;
pub mod chapter4;
pub mod plot;

use std::error::Error;
use std::path::PathBuf;

/// Where and how big.
pub struct Options {
    /// Output folder for the SVG files.
    pub out_dir: PathBuf,
    /// Small sizes (fewer subjects, conditions and grid points) for tests.
    pub quick: bool,
}

/// What a figure produced: its file, the numbers behind it (printed), and named
/// values that tests check.
pub struct Report {
    pub name: &'static str,
    pub title: String,
    pub file: PathBuf,
    pub lines: Vec<String>,
    pub values: Vec<(String, f64)>,
}

impl Report {
    pub fn value(&self, key: &str) -> Option<f64> {
        self.values.iter().find(|(k, _)| k == key).map(|(_, v)| *v)
    }
}

pub type FigureResult = Result<Report, Box<dyn Error>>;

/// The thesis's treatment of digitised ultrasound series (3.2.3, 4.2.2): a
/// 2-harmonic Fourier series over crank angle, sampled back on the grid.
pub fn fourier_smooth(crank_angle: &[f64], values: &[f64]) -> musculotendon::Result<Vec<f64>> {
    use musculotendon::cycle::{FourierSeries, THESIS_HARMONICS};
    let fit = FourierSeries::fit(crank_angle, values, THESIS_HARMONICS)?;
    Ok(crank_angle.iter().map(|&a| fit.evaluate(a)).collect())
}

/// A synthetic trial with its measured fascicle length and pennation replaced by
/// their 2-harmonic Fourier fits, as the thesis drove its models.
pub fn smoothed(
    mut trial: musculotendon::synthetic::SyntheticTrial,
) -> musculotendon::Result<musculotendon::synthetic::SyntheticTrial> {
    trial.measured_fascicle_length = fourier_smooth(&trial.crank_angle, &trial.measured_fascicle_length)?;
    trial.measured_pennation = fourier_smooth(&trial.crank_angle, &trial.measured_pennation)?;
    Ok(trial)
}

/// Mean and standard error over subjects (`cycle::cycle_statistics` of one-sample
/// series); the SE is 0 for a single value.
pub fn mean_se(values: &[f64]) -> musculotendon::Result<(f64, f64)> {
    let columns: Vec<Vec<f64>> = values.iter().map(|v| vec![*v]).collect();
    let stats = musculotendon::cycle::cycle_statistics(&columns)?;
    Ok((stats.mean[0], stats.standard_error.map_or(0.0, |se| se[0])))
}

/// Every figure, in thesis order: (name, function).
/// A figure: it writes its SVG into the options' folder and reports.
pub type Figure = fn(&Options) -> FigureResult;

pub const ALL: [(&str, Figure); 29] = [
    ("fig_1_3", chapter1_2::fig_1_3),
    ("table_3_3", chapter1_2::table_3_3),
    ("fig_2_2", chapter2::fig_2_2),
    ("fig_2_3", chapter1_2::fig_2_3),
    ("fig_2_4", chapter2::fig_2_4),
    ("fig_2_5", chapter2::fig_2_5),
    ("fig_2_6", chapter2::fig_2_6),
    ("fig_2_7", chapter2::fig_2_7),
    ("fig_2_8", chapter2::fig_2_8),
    ("fig_2_9", chapter1_2::fig_2_9),
    ("fig_2_10", chapter2::fig_2_10),
    ("fig_2_11", chapter1_2::fig_2_11),
    ("fig_2_12", chapter1_2::fig_2_12),
    ("fig_2_13", chapter1_2::fig_2_13),
    ("fig_2_14", chapter1_2::fig_2_14),
    ("fig_2_15", chapter1_2::fig_2_15),
    ("fig_3_2", chapter3::fig_3_2),
    ("fig_3_4", chapter3::fig_3_4),
    ("fig_3_5", chapter3::fig_3_5),
    ("table_3_4", chapter3::table_3_4),
    ("fig_3_7", chapter3::fig_3_7),
    ("fig_3_8", chapter3::fig_3_8),
    ("fig_4_3", chapter4::fig_4_3),
    ("fig_4_4", chapter4::fig_4_4),
    ("fig_4_5", chapter4::fig_4_5),
    ("fig_4_6", chapter4::fig_4_6),
    ("fig_4_7", chapter4::fig_4_7),
    ("fig_4_9", chapter4::fig_4_9),
    ("table_4_1", chapter4::table_4_1),
];

/// Runs the figures whose names are in `only` (all when empty).
pub fn run(options: &Options, only: &[String]) -> Result<Vec<Report>, Box<dyn Error>> {
    std::fs::create_dir_all(&options.out_dir)?;
    let mut reports = Vec::new();
    for (name, figure) in ALL {
        if only.is_empty() || only.iter().any(|o| o == name) {
            reports.push(figure(options)?);
        }
    }
    Ok(reports)
}
