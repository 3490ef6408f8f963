//! Small SVG plotting helpers over plotters: line charts in a grid of panels and heat maps.

use plotters::prelude::*;
use std::path::Path;

pub type PlotResult = Result<(), Box<dyn std::error::Error>>;

/// One line of a chart.
pub struct Line {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub colour: RGBColor,
    pub dashed: bool,
}

impl Line {
    pub fn new(label: &str, points: Vec<(f64, f64)>, colour: RGBColor) -> Self {
        Self { label: label.to_string(), points, colour, dashed: false }
    }

    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
}

/// One panel: title, axis labels and lines.
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub lines: Vec<Line>,
}

pub const BLACK_: RGBColor = RGBColor(0, 0, 0);
pub const GREY: RGBColor = RGBColor(130, 130, 130);
pub const RED_: RGBColor = RGBColor(200, 30, 30);
pub const BLUE_: RGBColor = RGBColor(30, 80, 200);
pub const GREEN_: RGBColor = RGBColor(20, 140, 60);
pub const ORANGE: RGBColor = RGBColor(230, 130, 0);
pub const PURPLE: RGBColor = RGBColor(120, 50, 160);

fn bounds(lines: &[Line]) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) =
        (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for l in lines {
        for &(x, y) in &l.points {
            if x.is_finite() && y.is_finite() {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
    }
    if x0.is_nan() || x1.is_nan() || x0 >= x1 {
        x1 = x0 + 1.0;
    }
    if y0.is_nan() || y1.is_nan() || y0 >= y1 {
        y1 = y0 + 1.0;
    }
    let pad = 0.05 * (y1 - y0);
    ((x0, x1), (y0 - pad, y1 + pad))
}

/// Panels laid out in `rows` × `cols`, with an overall caption (which says what is synthetic).
pub fn panels(path: &Path, caption: &str, rows: usize, cols: usize, panels: &[Panel]) -> PlotResult {
    let width = 460 * cols as u32;
    let height = 340 * rows as u32 + 40;
    let root = SVGBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, body) = root.split_vertically(40);
    top.draw(&Text::new(caption.to_string(), (10, 12), ("sans-serif", 15).into_font()))?;
    let areas = body.split_evenly((rows, cols));
    for (area, panel) in areas.iter().zip(panels) {
        let ((x0, x1), (y0, y1)) = bounds(&panel.lines);
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 14))
            .margin(8)
            .x_label_area_size(32)
            .y_label_area_size(52)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(&panel.x_label)
            .y_desc(&panel.y_label)
            .light_line_style(WHITE)
            .draw()?;
        for line in &panel.lines {
            let style = ShapeStyle::from(&line.colour).stroke_width(2);
            let colour = line.colour;
            if line.dashed {
                chart
                    .draw_series(DashedLineSeries::new(line.points.iter().copied(), 6, 4, style))?
                    .label(&line.label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour));
            } else {
                chart
                    .draw_series(LineSeries::new(line.points.iter().copied(), style))?
                    .label(&line.label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour));
            }
        }
        if panel.lines.iter().any(|l| !l.label.is_empty()) {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 11))
                .draw()?;
        }
    }
    root.present()?;
    Ok(())
}

/// A heat map of `values[i][j]` over x = `xs[i]`, y = `ys[j]`, with a colour bar.
pub struct HeatMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    pub values: Vec<Vec<f64>>,
}

fn colour(t: f64) -> RGBColor {
    // Dark blue → light yellow.
    let t = t.clamp(0.0, 1.0);
    RGBColor((20.0 + 230.0 * t) as u8, (30.0 + 200.0 * t) as u8, (110.0 + 60.0 * (1.0 - t)) as u8)
}

/// Heat maps in a grid.
pub fn heat_maps(path: &Path, caption: &str, rows: usize, cols: usize, maps: &[HeatMap]) -> PlotResult {
    let width = 460 * cols as u32;
    let height = 360 * rows as u32 + 40;
    let root = SVGBackend::new(path, (width, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, body) = root.split_vertically(40);
    top.draw(&Text::new(caption.to_string(), (10, 12), ("sans-serif", 15).into_font()))?;
    for (area, map) in body.split_evenly((rows, cols)).iter().zip(maps) {
        let (lo, hi) = map
            .values
            .iter()
            .flatten()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        let span = if hi > lo { hi - lo } else { 1.0 };
        let step = |v: &[f64], i: usize| {
            if v.len() < 2 {
                1.0
            } else if i + 1 < v.len() {
                v[i + 1] - v[i]
            } else {
                v[i] - v[i - 1]
            }
        };
        let (x0, x1) = (
            map.xs[0] - 0.5 * step(&map.xs, 0),
            map.xs[map.xs.len() - 1] + 0.5 * step(&map.xs, map.xs.len() - 1),
        );
        let (y0, y1) = (
            map.ys[0] - 0.5 * step(&map.ys, 0),
            map.ys[map.ys.len() - 1] + 0.5 * step(&map.ys, map.ys.len() - 1),
        );
        let (plot_area, bar_area) = area.split_horizontally(area.dim_in_pixel().0 - 70);
        let mut chart = ChartBuilder::on(&plot_area)
            .caption(format!("{} [{:.3}, {:.3}]", map.title, lo, hi), ("sans-serif", 13))
            .margin(8)
            .x_label_area_size(32)
            .y_label_area_size(48)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart.configure_mesh().x_desc(&map.x_label).y_desc(&map.y_label).disable_mesh().draw()?;
        for (i, &x) in map.xs.iter().enumerate() {
            for (j, &y) in map.ys.iter().enumerate() {
                let (dx, dy) = (0.5 * step(&map.xs, i), 0.5 * step(&map.ys, j));
                let v = map.values[i][j];
                // Undefined cells (NaN, e.g. an r² of a constant prediction) are grey.
                let c = if v.is_finite() { colour((v - lo) / span) } else { RGBColor(200, 200, 200) };
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(x - dx, y - dy), (x + dx, y + dy)],
                    c.filled(),
                )))?;
            }
        }
        // Colour bar.
        let mut bar = ChartBuilder::on(&bar_area)
            .margin(8)
            .margin_top(30)
            .y_label_area_size(40)
            .build_cartesian_2d(0.0..1.0, lo..lo + span)?;
        bar.configure_mesh().disable_x_axis().disable_mesh().y_labels(5).draw()?;
        for k in 0..50 {
            let (a, b) = (lo + span * k as f64 / 50.0, lo + span * (k + 1) as f64 / 50.0);
            bar.draw_series(std::iter::once(Rectangle::new(
                [(0.0, a), (1.0, b)],
                colour(k as f64 / 49.0).filled(),
            )))?;
        }
    }
    root.present()?;
    Ok(())
}
