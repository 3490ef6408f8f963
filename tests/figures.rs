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

    // Figure 2-5 / 2.2.3: the triceps surae are 91 % of the plantarflexors' isometric capacity
    // (OpenSim's Rajagopal model scaled to Table 2-1 with Handsfield's volumes).
    let share = find("fig_2_5").value("triceps_surae_share").unwrap();
    assert!((share - 0.91).abs() < 0.02, "triceps surae share {share}");
    // Figure 2-4 / Table 2-3: peak MG moment arm during cycling 4.6 ± 0.12 cm in the thesis's
    // scaled models; the Rajagopal model's are shorter, within 0.5 cm.
    let mg = find("fig_2_4").value("peak_mg_cm").unwrap();
    assert!((4.1..=5.1).contains(&mg), "peak MG moment arm {mg} cm");
    // Figure 2-6: the two-segment fit recovers the stiffness the inverse-dynamics force sees
    // (k at the MTJ × c_e × the moment-arm error) to 10 % (the tracking drift and the
    // tibialis anterior's co-contraction bias it).
    let f26 = find("fig_2_6");
    let truth = f26.value("apparent_stiffness").unwrap();
    assert!(((f26.value("linear_stiffness").unwrap() - truth) / truth).abs() < 0.10);
    // Figure 2-7: peak AT strain grows with load and lies in the thesis's high-load range (4–7.3 %).
    let strain = |l: usize| find("fig_2_7").value(&format!("peak_strain_{l}")).unwrap();
    assert!((1..4).all(|l| strain(l) > strain(l - 1)));
    assert!((4.0..=7.3).contains(&strain(3)), "high-load peak strain {}", strain(3));
    // Figure 2-10: SOL's share of the triceps surae's intensity rises with load; at the high
    // load the three are similar (2.3).
    let share = |m: &str, l: usize| find("fig_2_10").value(&format!("share_{m}_{l}")).unwrap();
    assert!(share("sol", 3) > share("sol", 0) + 0.05);
    assert!(["mg", "lg", "sol"].iter().all(|m| (share(m, 3) - 1.0 / 3.0).abs() < 0.06));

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

/// One layout fault of a figure file.
fn layout_faults(svg: &str) -> Vec<String> {
    use figures::plot::text_width;
    let doc = match roxmltree::Document::parse(svg) {
        Ok(d) => d,
        Err(e) => return vec![format!("not XML: {e}")],
    };
    let root = doc.root_element();
    let number = |n: roxmltree::Node, a: &str| n.attribute(a).and_then(|v| v.parse::<f64>().ok());
    let (width, height) = (number(root, "width").unwrap_or(0.0), number(root, "height").unwrap_or(0.0));
    let mut faults = Vec::new();
    // Text: at least 8 px, and its box (advance widths, ascent 0.8 em, descent 0.25 em) inside the canvas.
    for t in doc.descendants().filter(|n| n.has_tag_name("text")) {
        let content: String = t.children().filter_map(|n| n.text()).collect();
        let size = number(t, "font-size").unwrap_or(0.0);
        if size < 8.0 {
            faults.push(format!("text `{content}` is {size} px"));
        }
        let (x, y) = (number(t, "x").unwrap_or(f64::NAN), number(t, "y").unwrap_or(f64::NAN));
        let w = text_width(&content, size);
        let (start, end) = match t.attribute("text-anchor") {
            Some("middle") => (-0.5 * w, 0.5 * w),
            Some("end") => (-w, 0.0),
            _ => (0.0, w),
        };
        let rotated = t.attribute("transform").is_some_and(|r| r.starts_with("rotate(-90"));
        let (x0, x1, y0, y1) = if rotated {
            (x - 0.8 * size, x + 0.25 * size, y - end, y - start)
        } else {
            (x + start, x + end, y - 0.8 * size, y + 0.25 * size)
        };
        if !(x0 >= 0.0 && x1 <= width && y0 >= 0.0 && y1 <= height) {
            faults.push(format!(
                "text `{content}` spans x {x0:.1}..{x1:.1}, y {y0:.1}..{y1:.1} outside the {width}×{height} canvas"
            ));
        }
    }
    // Plotted points: polyline vertices and marker centres.
    let mut points = Vec::new();
    let mut segments = Vec::new();
    for n in doc.descendants().filter(|n| n.attribute("class") == Some("data")) {
        if n.has_tag_name("polyline") {
            let vertices: Vec<(f64, f64)> = n
                .attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .filter_map(|p| p.split_once(','))
                .filter_map(|(a, b)| Some((a.parse().ok()?, b.parse().ok()?)))
                .collect();
            segments.extend(vertices.windows(2).map(|w| (w[0], w[1])));
            points.extend(vertices);
        } else if let Some(t) = n.attribute("transform").and_then(|t| t.strip_prefix("translate(")) {
            let mut it = t.trim_end_matches(')').split_whitespace().filter_map(|v| v.parse::<f64>().ok());
            if let (Some(a), Some(b)) = (it.next(), it.next()) {
                points.push((a, b));
            }
        }
    }
    // Legends: no plotted point inside a legend box, no plotted line through one.
    for r in doc.descendants().filter(|n| n.has_tag_name("rect") && n.attribute("class") == Some("legend")) {
        let (x, y) = (number(r, "x").unwrap_or(0.0), number(r, "y").unwrap_or(0.0));
        let (w, h) = (number(r, "width").unwrap_or(0.0), number(r, "height").unwrap_or(0.0));
        let inside = |(px, py): (f64, f64)| px > x && px < x + w && py > y && py < y + h;
        if let Some(p) = points.iter().find(|p| inside(**p)) {
            faults.push(format!("legend box at ({x:.0}, {y:.0}) covers the point ({:.1}, {:.1})", p.0, p.1));
        }
        // A segment crosses the box if a point along it (every 0.5 px) is inside.
        let crossing = segments.iter().find(|(a, b)| {
            let steps = ((b.0 - a.0).hypot(b.1 - a.1) / 0.5).ceil().max(1.0) as usize;
            (0..=steps).any(|k| {
                let f = k as f64 / steps as f64;
                inside((a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1)))
            })
        });
        if let Some((a, b)) = crossing {
            faults.push(format!(
                "legend box at ({x:.0}, {y:.0}) is crossed by the line ({:.1}, {:.1})-({:.1}, {:.1})",
                a.0, a.1, b.0, b.1
            ));
        }
    }
    faults
}

#[test]
fn every_figure_keeps_its_text_on_the_canvas_readable_and_its_legends_off_the_data() {
    for quick in [true, false] {
        let out_dir =
            std::env::temp_dir().join(format!("musculotendon-figure-layout-{}-{quick}", std::process::id()));
        // The full-size run draws the same layouts from more data; the cheap figures only.
        let only: Vec<String> = if quick {
            Vec::new()
        } else {
            ["fig_1_3", "table_3_3", "fig_2_3", "fig_2_14", "table_4_1"].map(String::from).to_vec()
        };
        let reports = figures::run(&figures::Options { out_dir: out_dir.clone(), quick }, &only)
            .expect("figure pipeline");
        for r in &reports {
            let svg = std::fs::read_to_string(&r.file).unwrap();
            let faults = layout_faults(&svg);
            assert!(faults.is_empty(), "{}:\n  {}", r.file.display(), faults.join("\n  "));
        }
        let _ = std::fs::remove_dir_all(out_dir);
    }
}

#[test]
fn the_layout_check_finds_each_fault_it_names() {
    let svg = |body: &str| {
        format!(r#"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="100">{body}</svg>"#)
    };
    assert!(layout_faults(&svg(r#"<text x="10" y="50" font-size="11">fits</text>"#)).is_empty());
    // Running off the right edge (a title too long for its canvas).
    let faults = layout_faults(&svg(
        r#"<text x="10" y="50" font-size="14">a title far too long for a 200 px canvas</text>"#,
    ));
    assert!(faults.len() == 1 && faults[0].contains("outside"), "{faults:?}");
    // Above the top, and a rotated label past the bottom.
    assert_eq!(layout_faults(&svg(r#"<text x="10" y="5" font-size="11">top</text>"#)).len(), 1);
    assert_eq!(
        layout_faults(&svg(
            r#"<text x="20" y="90" font-size="11" text-anchor="middle" transform="rotate(-90 20 90)">a long y label</text>"#
        ))
        .len(),
        1
    );
    // Too small to read.
    let faults = layout_faults(&svg(r#"<text x="10" y="50" font-size="1.6">0.5</text>"#));
    assert!(faults.len() == 1 && faults[0].contains("1.6 px"), "{faults:?}");
    // A legend on a marker, and on a line that passes through it with no vertex inside.
    let legend = r#"<rect class="legend" x="50" y="20" width="60" height="30"/>"#;
    let marker = r#"<path class="data" transform="translate(70 30)" d="M 0 0"/>"#;
    assert_eq!(layout_faults(&svg(&format!("{legend}{marker}"))).len(), 1);
    let line = r#"<polyline class="data" points="0,35 190,35"/>"#;
    let faults = layout_faults(&svg(&format!("{legend}{line}")));
    assert!(faults.len() == 1 && faults[0].contains("crossed"), "{faults:?}");
    let clear = r#"<polyline class="data" points="0,80 190,80"/>"#;
    assert!(layout_faults(&svg(&format!("{legend}{clear}"))).is_empty());
}

/// The synthetic lab behaves like the thesis's experiment: the crate's scores of the
/// thesis's models land near the thesis's (Table 3-4, Figure 4-8), with the thesis's
/// trends. The bands are what the lab is tuned to; `docs/figures.md` lists both sides.
#[test]
fn the_synthetic_lab_scores_the_thesis_models_as_the_thesis_does() {
    use musculotendon::thesis::{CHAPTER_4_CONDITIONS, TABLE_3_4};
    let out_dir = std::env::temp_dir().join(format!("musculotendon-figure-ranges-{}", std::process::id()));
    let reports =
        figures::run(&figures::Options { out_dir: out_dir.clone(), quick: false }, &["table_3_4".into()])
            .expect("Table 3-4");
    let t34 = &reports[0];
    let score = |muscle: &str, what: &str, ci: usize| t34.value(&format!("{muscle}_{what}_{ci}")).unwrap();
    let mean = |muscle: &str, what: &str| (0..8).map(|ci| score(muscle, what, ci)).sum::<f64>() / 8.0;
    let published_mean = |m: usize, k: usize| {
        TABLE_3_4.iter().map(|row| if m == 0 { row.lg[k] } else { row.mg[k] }).sum::<f64>() / 8.0
    };
    for (m, muscle) in ["lg", "mg"].into_iter().enumerate() {
        for (k, what) in ["r2_one", "r2_two", "rmse_one", "rmse_two"].into_iter().enumerate() {
            // Each condition within 0.3 of the thesis's r² and within 7 % F_max of its RMSE;
            // the means over conditions within 0.1 and 3.5 % F_max.
            let (per_condition, overall) = if k < 2 { (0.3, 0.1) } else { (7.0, 3.5) };
            for (ci, row) in TABLE_3_4.iter().enumerate() {
                let thesis = if m == 0 { row.lg[k] } else { row.mg[k] };
                let ours = score(muscle, what, ci);
                assert!(
                    (ours - thesis).abs() <= per_condition,
                    "{muscle} {what} condition {ci}: {ours:.2} vs {thesis:.2}"
                );
            }
            let (ours, thesis) = (mean(muscle, what), published_mean(m, k));
            assert!((ours - thesis).abs() <= overall, "{muscle} {what} mean: {ours:.2} vs {thesis:.2}");
        }
        // The thesis's trends: fits worsen from 80 r.p.m. to 140 r.p.m., and the two
        // models score alike (within 0.1 of r² on average).
        assert!(score(muscle, "r2_one", 7) < score(muscle, "r2_one", 2) - 0.1, "{muscle}: cadence trend");
        assert!((mean(muscle, "r2_two") - mean(muscle, "r2_one")).abs() < 0.1, "{muscle}: one vs two");
    }
    // The MG is fitted better than the LG (3.3).
    assert!(mean("mg", "r2_one") > mean("lg", "r2_one"));

    // Figure 3-7 and 3.3: the EMG-derived slow activation falls with cadence and rises with
    // load, the fast rises with both, and the total rises with both (80 r.p.m. at 14 N m
    // against 140 r.p.m. at 13 N m and 80 r.p.m. at 44 N m).
    let reports =
        figures::run(&figures::Options { out_dir: out_dir.clone(), quick: false }, &["fig_3_7".into()])
            .expect("Figure 3-7");
    let activation =
        |muscle: &str, what: &str, ci: usize| reports[0].value(&format!("{muscle}_{what}_{ci}")).unwrap();
    for muscle in ["lg", "mg"] {
        let (low, fast, heavy) = (1, 7, 4);
        assert!(
            activation(muscle, "slow", fast) < activation(muscle, "slow", low),
            "{muscle}: slow with cadence"
        );
        assert!(
            activation(muscle, "slow", heavy) > activation(muscle, "slow", low),
            "{muscle}: slow with load"
        );
        for what in ["fast", "total"] {
            assert!(
                activation(muscle, what, fast) > activation(muscle, what, low),
                "{muscle}: {what} with cadence"
            );
            assert!(
                activation(muscle, what, heavy) > activation(muscle, what, low),
                "{muscle}: {what} with load"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&out_dir);

    // Figure 2-13 and the 91 ± 10 % criterion (thesis: 9, 4 and 1 of 10 subjects).
    let reports =
        figures::run(&figures::Options { out_dir: out_dir.clone(), quick: false }, &["fig_2_13".into()])
            .expect("Figure 2-13");
    let within = |m: usize| reports[0].value(&format!("within_{m}")).unwrap();
    assert!(
        within(0) >= 8.0 && (2.0..=6.0).contains(&within(1)) && within(2) <= 2.0,
        "{:?}",
        reports[0].lines
    );
    let _ = std::fs::remove_dir_all(&out_dir);

    // Figure 4-8: r² of pennation about 0.72 and of fascicle length about 0.65, fascicle-length
    // RMSE 10–14 % l0, and the three models alike.
    let scores = figures::chapter4::figure_4_8(10, &CHAPTER_4_CONDITIONS).expect("Figure 4-8");
    for (s, (name, _, _)) in scores.iter().zip(figures::chapter4::FIGURE_4_8_MODELS) {
        assert!((s.pennation_r_squared - 0.72).abs() <= 0.1, "{name} r² β {}", s.pennation_r_squared);
        assert!(
            (s.fascicle_length_r_squared - 0.65).abs() <= 0.1,
            "{name} r² l_f {}",
            s.fascicle_length_r_squared
        );
        let rmse = 100.0 * s.fascicle_length_rmse;
        assert!((9.0..=15.0).contains(&rmse), "{name} RMSE l_f {rmse} % l0");
        // Pennation RMSE 3.3° in the thesis: the models start from one digitised frame.
        let rmse_beta = s.pennation_rmse.to_degrees();
        assert!((2.8..=3.8).contains(&rmse_beta), "{name} RMSE β {rmse_beta}°");
    }
    let spread = |f: fn(&musculotendon::geometry::TrialScore<f64>) -> f64| {
        let v: Vec<f64> = scores.iter().map(f).collect();
        v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min)
    };
    assert!(spread(|s| s.pennation_r_squared) < 0.1 && spread(|s| s.fascicle_length_r_squared) < 0.1);
}
