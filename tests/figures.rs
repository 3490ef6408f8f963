//! The worked-figure pipeline at a small size: every figure file is written and
//! non-empty, and the numbers that must match the thesis do.

#[path = "../examples/figures/mod.rs"]
mod figures;

use approx::assert_relative_eq;

#[test]
fn every_figure_is_written_and_the_exact_numbers_match_the_thesis() {
    let out_dir = std::env::temp_dir().join(format!("musculotendon-figures-{}", std::process::id()));
    let options = figures::Options { out_dir: out_dir.clone(), quick: true };
    let reports = figures::run(&options, &[]).expect("figure pipeline");
    assert_eq!(reports.len(), figures::ALL.len());
    for r in &reports {
        let meta = std::fs::metadata(&r.file).unwrap_or_else(|e| panic!("{} missing: {e}", r.file.display()));
        assert!(meta.len() > 1000, "{} is too small", r.file.display());
        let text = std::fs::read_to_string(&r.file).unwrap();
        assert!(text.starts_with("<svg"), "{} is not SVG", r.file.display());
        assert!(!r.lines.is_empty(), "{} printed nothing", r.name);
    }
    let find = |name: &str| reports.iter().find(|r| r.name == name).unwrap();

    // Table 2-1: AT length (linear) = 1.0103 × slack, within the table's 0.1 mm rounding.
    assert!(find("fig_2_3").value("max_linear_length_difference_mm").unwrap() <= 0.05 + 1e-9);

    // Table 4-1: the small-strain rows n = −0.2, 0, 0.5, 1.
    let t41 = find("table_4_1");
    for n in ["-0.2", "0", "0.5", "1"] {
        for what in ["width", "thickness"] {
            let ours = t41.value(&format!("small_strain_{what}_{n}")).unwrap();
            let published = t41.value(&format!("published_{what}_{n}")).unwrap();
            assert_relative_eq!(ours, published, epsilon = 1e-9);
        }
    }

    // Section 2.4: +151 N, −199 N, −32 N (to within 1 N; the thesis truncates 199.6).
    let f214 = find("fig_2_14");
    for (key, quoted) in [
        ("section_2_4_minus_0_47", 151.0),
        ("section_2_4_plus_0_62", -199.0),
        ("section_2_4_plus_0_10", -32.0),
    ] {
        assert!((f214.value(key).unwrap() - quoted).abs() < 1.0, "{key}");
    }
    // A longer slack delays the force onset (Figure 2-14 A: about +30° for +1 %).
    let shift = f214.value("onset_shift_plus_1_percent_deg").unwrap();
    assert!(shift > 10.0 && shift < 40.0, "onset shift {shift}°");

    // Equation checks carried by the curve figure and the activation table.
    let f13 = find("fig_1_3");
    assert_relative_eq!(f13.value("otten_0_5").unwrap(), 0.263, epsilon = 5e-4);
    assert_relative_eq!(f13.value("passive_1_5").unwrap(), 0.65, epsilon = 1e-12);
    let t33 = find("table_3_3");
    for (key, tau) in [("rise_ms_fast", 25.0), ("rise_ms_slow", 45.0), ("rise_ms_tota", 35.0)] {
        assert!((t33.value(key).unwrap() - tau).abs() <= 0.5, "{key}");
    }
    let _ = std::fs::remove_dir_all(out_dir);
}
