//! Reproduces the thesis's figures and tables: each writes an SVG and prints the
//! numbers behind it. Exact where the equations and published tables determine
//! the result; driven by the crate's synthetic lab (and labelled so) otherwise.
//!
//! Run all: `cargo run --release -p thesis-figures` (into `figures/`).
//! Another folder: `cargo run --release -p thesis-figures -- --out my_dir`.
//! Some only: `cargo run --release -p thesis-figures -- fig_2_14 table_4_1`.
//! Small sizes: `--quick`.
//!
//! A workspace member of its own, so that the README's first command builds the library
//! and this binary only (no test or bench dependency). The figure code is the crate's
//! `examples/figures/`, shared with the examples and `tests/figures.rs`.

#[path = "../../examples/figures/mod.rs"]
mod figures;

use std::path::PathBuf;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut out_dir = PathBuf::from("figures");
    let mut quick = false;
    let mut only = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--out" => out_dir = PathBuf::from(args.next().ok_or("--out needs a folder")?),
            "--quick" => quick = true,
            "--help" | "-h" => {
                println!(
                    "thesis_figures [--out FOLDER] [--quick] [--list] [FIGURE ...]\n\n\
                     Draws the thesis's figures and tables as SVG into FOLDER (default `figures`) and\n\
                     prints what each shows. --list names the figures; naming some draws only those;\n\
                     --quick draws them from fewer subjects, conditions and grid points (for tests)."
                );
                return Ok(());
            }
            "--list" => {
                for (name, _) in figures::ALL {
                    println!("{name}");
                }
                return Ok(());
            }
            name if figures::ALL.iter().any(|(n, _)| *n == name) => only.push(name.to_string()),
            other => return Err(format!("unknown argument `{other}` (figure names: see --list)").into()),
        }
    }
    let start = Instant::now();
    let options = figures::Options { out_dir: out_dir.clone(), quick };
    let reports = figures::run(&options, &only)?;
    for r in &reports {
        println!("== {} ({}): {}", r.name, r.title, r.file.display());
        for line in &r.lines {
            println!("   {line}");
        }
        println!();
    }
    println!(
        "Index ({} figures in {}, {:.1} s):",
        reports.len(),
        out_dir.display(),
        start.elapsed().as_secs_f64()
    );
    for r in &reports {
        println!("  {:<10} {}", r.name, r.file.display());
    }
    Ok(())
}
