//! SVG figures for the worked examples: a grid of panels, each a line/point chart or a heat map
//! with a colour bar, under a caption that says what is exact and what is synthetic.
//!
//! Written here rather than on plotters (the examples' former dependency): plotters' backends
//! take whole-pixel coordinates, so a smooth curve becomes a staircase, and its legends draw
//! every series as a solid line wherever they fall. This writer keeps sub-pixel coordinates,
//! draws each legend entry in its series' own style, places legends where no data is (inside a
//! free corner, else in headroom it adds above the data, else below the axes), wraps titles to
//! the canvas, and marks its elements (`class="data"`, `class="legend"`) so that
//! `tests/figures.rs` can check the layout from the file alone.

use std::fmt::Write as _;
use std::path::Path;

pub type PlotResult = Result<(), Box<dyn std::error::Error>>;

/// An sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Colour(pub u8, pub u8, pub u8);

impl Colour {
    fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

// Okabe & Ito's colour-blind-safe palette (and black and grey).
pub const BLACK: Colour = Colour(0, 0, 0);
pub const GREY: Colour = Colour(120, 120, 120);
pub const RED: Colour = Colour(213, 94, 0);
pub const BLUE: Colour = Colour(0, 114, 178);
pub const GREEN: Colour = Colour(0, 158, 115);
pub const ORANGE: Colour = Colour(230, 159, 0);
pub const PURPLE: Colour = Colour(204, 121, 167);
pub const SKY: Colour = Colour(86, 180, 233);

/// How a series' points are joined.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stroke {
    Solid,
    Dashed,
    Dotted,
    /// Points only (categories, published values).
    None,
}

/// The symbol drawn at each point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Marker {
    None,
    Circle,
    Square,
    Triangle,
    Diamond,
    Cross,
    Star,
    /// A large open circle, to ring another mark at the same place.
    Ring,
}

/// One series of a chart.
#[derive(Clone, Debug)]
pub struct Line {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub colour: Colour,
    pub stroke: Stroke,
    pub marker: Marker,
    /// Markers drawn as outlines (published values beside the crate's filled ones).
    pub hollow: bool,
    /// Half-widths of vertical error bars, one per point (empty: none).
    pub errors: Vec<f64>,
}

impl Line {
    /// A solid line.
    pub fn new(label: &str, points: Vec<(f64, f64)>, colour: Colour) -> Self {
        Self {
            label: label.to_string(),
            points,
            colour,
            stroke: Stroke::Solid,
            marker: Marker::None,
            hollow: false,
            errors: Vec::new(),
        }
    }

    /// Points with markers and no joining line (one per category, or published values).
    pub fn points(label: &str, points: Vec<(f64, f64)>, colour: Colour, marker: Marker) -> Self {
        Self { stroke: Stroke::None, marker, ..Self::new(label, points, colour) }
    }

    pub fn dashed(mut self) -> Self {
        self.stroke = Stroke::Dashed;
        self
    }

    pub fn dotted(mut self) -> Self {
        self.stroke = Stroke::Dotted;
        self
    }

    pub fn marker(mut self, marker: Marker) -> Self {
        self.marker = marker;
        self
    }

    pub fn hollow(mut self) -> Self {
        self.hollow = true;
        self
    }

    pub fn errors(mut self, errors: Vec<f64>) -> Self {
        self.errors = errors;
        self
    }
}

/// One chart: title, axis labels (with units), series, and optional axis settings.
#[derive(Clone, Debug)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub lines: Vec<Line>,
    /// Category names for a categorical x axis (points at x = 0, 1, …; `\n` breaks a name).
    pub categories: Vec<String>,
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// Explicit x ticks (e.g. every 90° of crank angle).
    pub x_ticks: Option<Vec<f64>>,
}

impl Panel {
    pub fn new(title: &str, x_label: &str, y_label: &str, lines: Vec<Line>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            lines,
            categories: Vec::new(),
            x_range: None,
            y_range: None,
            x_ticks: None,
        }
    }

    pub fn categories(mut self, names: Vec<String>) -> Self {
        self.categories = names;
        self
    }

    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }

    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }

    /// A crank-angle axis: 0 to 360° with a tick every 90°.
    pub fn crank_angle(mut self) -> Self {
        self.x_range = Some((0.0, 360.0));
        self.x_ticks = Some(vec![0.0, 90.0, 180.0, 270.0, 360.0]);
        self
    }
}

/// Which end of a heat map's scale is the good one: drawn bright in every panel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Better {
    Higher,
    Lower,
    /// Neither end (a sensitivity): higher values are brighter.
    Neither,
}

/// A point marked on a heat map (an optimum, the truth).
#[derive(Clone, Debug)]
pub struct Mark {
    pub label: String,
    pub x: f64,
    pub y: f64,
    pub marker: Marker,
}

/// A heat map of `values[i][j]` over x = `xs[i]`, y = `ys[j]`, with a colour bar.
#[derive(Clone, Debug)]
pub struct HeatMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// The colour bar's title, with units.
    pub bar_label: String,
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    pub values: Vec<Vec<f64>>,
    pub better: Better,
    /// Rows (indices into `ys`) drawn grey and left out of the colour scale, with the reason.
    pub masked_rows: Vec<usize>,
    pub masked_note: String,
    pub marks: Vec<Mark>,
}

/// A panel of a figure.
#[derive(Clone, Debug)]
pub enum Cell {
    Chart(Panel),
    Map(HeatMap),
}

const PANEL_WIDTH: f64 = 460.0;
const FONT: &str = "DejaVu Sans, Arial, Helvetica, sans-serif";
const CAPTION_SIZE: f64 = 14.0;
const TITLE_SIZE: f64 = 13.0;
const LABEL_SIZE: f64 = 12.0;
const TICK_SIZE: f64 = 11.0;
const LEGEND_SIZE: f64 = 11.0;
const PLOT_HEIGHT: f64 = 230.0;
const MARKER_RADIUS: f64 = 4.0;

/// Width of `text` in px at `size` px, from DejaVu Sans's advance widths (the font the SVGs ask
/// for first; Arial and Helvetica are narrower, so the estimate errs wide).
pub fn text_width(text: &str, size: f64) -> f64 {
    let em: f64 = text
        .chars()
        .map(|c| match c {
            'i' | 'j' | 'l' | '\'' | '|' | '!' => 0.28,
            ' ' | '.' | ',' | ':' | ';' => 0.32,
            '-' | '/' | '(' | ')' | '[' | ']' | 'f' => 0.39,
            'r' | 't' | 'I' | 'J' => 0.42,
            '²' | '°' | '·' => 0.5,
            's' | 'z' | 'c' => 0.55,
            'm' | '%' => 0.97,
            'w' | 'M' | 'W' => 0.99,
            '−' | '+' | '=' | '×' | '±' | '<' | '>' | '→' | '≤' | '≥' => 0.84,
            '0'..='9' => 0.64,
            'A'..='Z' => 0.75,
            'α' | 'β' | 'θ' | 'Δ' | 'Σ' | 'σ' => 0.66,
            _ => 0.63,
        })
        .sum();
    em * size
}

/// Breaks `text` at spaces into lines no wider than `width` px (a word longer than a line is
/// broken by characters).
pub fn wrap(text: &str, size: f64, width: f64) -> Vec<String> {
    let mut lines = Vec::new();
    for paragraph in text.split('\n') {
        let mut line = String::new();
        for word in paragraph.split(' ') {
            let candidate = if line.is_empty() { word.to_string() } else { format!("{line} {word}") };
            if text_width(&candidate, size) <= width || line.is_empty() && text_width(word, size) <= width {
                line = candidate;
                continue;
            }
            if !line.is_empty() {
                lines.push(std::mem::take(&mut line));
            }
            for c in word.chars() {
                let mut next = line.clone();
                next.push(c);
                if text_width(&next, size) > width && !line.is_empty() {
                    lines.push(std::mem::take(&mut line));
                    line.push(c);
                } else {
                    line = next;
                }
            }
        }
        lines.push(line);
    }
    lines
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// Ticks at 1, 2, 2.5 or 5 × 10^k inside [lo, hi], about five of them, and the decimals they need.
pub fn nice_ticks(lo: f64, hi: f64) -> (Vec<f64>, usize) {
    let span = (hi - lo).abs().max(1e-12);
    let raw = span / 5.0;
    let power = 10f64.powf(raw.log10().floor());
    let step_factor = [1.0, 2.0, 2.5, 5.0, 10.0].into_iter().find(|f| f * power >= raw).unwrap_or(10.0);
    let step = step_factor * power;
    // The fewest decimals that write the step exactly (2.5 needs one, 25 none).
    let decimals = (0..6).find(|&d| {
        let scaled = step * 10f64.powi(d as i32);
        (scaled - scaled.round()).abs() < 1e-6 * scaled.max(1.0)
    });
    let decimals = decimals.unwrap_or(6);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    let ticks = (first..=last).map(|k| k as f64 * step).collect();
    (ticks, decimals)
}

/// A tick label: `decimals` places, a true minus sign, no "−0".
pub fn tick_label(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    let negative_zero = text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.');
    if negative_zero { text.trim_start_matches('-').to_string() } else { text.replacen('-', "−", 1) }
}

/// The body of an SVG being written, and the counter that keeps its `id`s (clip paths,
/// gradients) unique.
struct Svg {
    body: String,
    next_id: usize,
}

impl Svg {
    fn text(&mut self, x: f64, y: f64, size: f64, anchor: &str, text: &str, extra: &str) {
        let _ = writeln!(
            self.body,
            r#"<text x="{x:.2}" y="{y:.2}" font-size="{size}" text-anchor="{anchor}"{extra}>{}</text>"#,
            escape(text)
        );
    }

    /// Text turned −90° about (x, y): it reads upwards, centred on y.
    fn vertical_text(&mut self, x: f64, y: f64, size: f64, text: &str) {
        let _ = writeln!(
            self.body,
            r#"<text x="{x:.2}" y="{y:.2}" font-size="{size}" text-anchor="middle" transform="rotate(-90 {x:.2} {y:.2})">{}</text>"#,
            escape(text)
        );
    }

    fn line(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), stroke: &str, width: f64, class: &str) {
        let _ = writeln!(
            self.body,
            r#"<line{class} x1="{x0:.2}" y1="{y0:.2}" x2="{x1:.2}" y2="{y1:.2}" stroke="{stroke}" stroke-width="{width}"/>"#
        );
    }

    fn marker(&mut self, x: f64, y: f64, marker: Marker, colour: Colour, hollow: bool, class: &str) {
        let r = MARKER_RADIUS;
        let d = match marker {
            Marker::None => return,
            Marker::Circle => format!("M {r} 0 A {r} {r} 0 1 1 {} 0 A {r} {r} 0 1 1 {r} 0 Z", -r),
            Marker::Ring => {
                let r = 2.4 * r;
                format!("M {r} 0 A {r} {r} 0 1 1 {} 0 A {r} {r} 0 1 1 {r} 0 Z", -r)
            }
            Marker::Square => format!("M {0} {0} H {1} V {1} H {0} Z", -0.9 * r, 0.9 * r),
            Marker::Triangle => format!("M 0 {} L {} {} L {} {} Z", -1.15 * r, r, 0.75 * r, -r, 0.75 * r),
            Marker::Diamond => format!("M 0 {0} L {1} 0 L 0 {1} L {0} 0 Z", -1.2 * r, 1.2 * r),
            Marker::Cross => format!("M {0} {0} L {1} {1} M {0} {1} L {1} {0}", -r, r),
            Marker::Star => {
                let mut d = String::new();
                for k in 0..10 {
                    let radius = if k % 2 == 0 { 1.5 * r } else { 0.65 * r };
                    let a = std::f64::consts::PI * (k as f64 / 5.0 - 0.5);
                    let _ = write!(
                        d,
                        "{} {:.2} {:.2} ",
                        if k == 0 { "M" } else { "L" },
                        radius * a.cos(),
                        radius * a.sin()
                    );
                }
                d + "Z"
            }
        };
        let fill = match marker {
            Marker::Cross | Marker::Ring => "none".to_string(),
            _ if hollow => "white".to_string(),
            _ => colour.hex(),
        };
        let _ = writeln!(
            self.body,
            r#"<path{class} transform="translate({x:.2} {y:.2})" d="{d}" fill="{fill}" stroke="{}" stroke-width="{}"/>"#,
            colour.hex(),
            if matches!(marker, Marker::Cross | Marker::Ring) { 2.0 } else { 1.3 }
        );
    }

    fn clip(&mut self, rect: Rect) -> String {
        self.next_id += 1;
        let id = format!("clip{}", self.next_id);
        let _ = writeln!(
            self.body,
            r#"<clipPath id="{id}"><rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}"/></clipPath>"#,
            rect.x, rect.y, rect.w, rect.h
        );
        id
    }
}

#[derive(Clone, Copy, Debug)]
struct Rect {
    x: f64,
    y: f64,
    w: f64,
    h: f64,
}

impl Rect {
    fn contains(&self, (x, y): (f64, f64), margin: f64) -> bool {
        x >= self.x - margin
            && x <= self.x + self.w + margin
            && y >= self.y - margin
            && y <= self.y + self.h + margin
    }

    /// Whether the segment a–b passes through the rectangle grown by `margin` (Liang–Barsky).
    fn crosses(&self, a: (f64, f64), b: (f64, f64), margin: f64) -> bool {
        let (x0, x1, y0, y1) =
            (self.x - margin, self.x + self.w + margin, self.y - margin, self.y + self.h + margin);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in [(-dx, a.0 - x0), (dx, x1 - a.0), (-dy, a.1 - y0), (dy, y1 - a.1)] {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }
}

/// Data-to-pixel mapping of a plot area.
#[derive(Clone, Copy, Debug)]
struct Frame {
    area: Rect,
    x: (f64, f64),
    y: (f64, f64),
}

impl Frame {
    /// The same frame in a panel placed at `origin`.
    fn shifted(mut self, origin: (f64, f64)) -> Self {
        self.area.x += origin.0;
        self.area.y += origin.1;
        self
    }

    fn px(&self, x: f64) -> f64 {
        self.area.x + (x - self.x.0) / (self.x.1 - self.x.0) * self.area.w
    }

    fn py(&self, y: f64) -> f64 {
        self.area.y + self.area.h - (y - self.y.0) / (self.y.1 - self.y.0) * self.area.h
    }

    /// The ends (top, bottom) in pixels of an error bar of half-width `e` about the pixel row `py`.
    fn error_bar(&self, py: f64, e: f64) -> (f64, f64) {
        let half = e / (self.y.1 - self.y.0) * self.area.h;
        (py - half, py + half)
    }
}

fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    (lo <= hi).then_some((lo, hi))
}

fn widen((lo, hi): (f64, f64), fraction: f64) -> (f64, f64) {
    if hi > lo {
        let pad = fraction * (hi - lo);
        (lo - pad, hi + pad)
    } else {
        let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - pad, hi + pad)
    }
}

/// The horizontal offset of series `k` of `n` on a categorical axis, so markers sit side by side.
fn dodge(k: usize, n: usize) -> f64 {
    if n < 2 { 0.0 } else { 0.5 * (k as f64 - 0.5 * (n - 1) as f64) / n as f64 }
}

/// A laid-out chart: everything needed to draw it in a cell of a given origin.
struct ChartLayout {
    title: Vec<String>,
    frame: Frame,
    x_ticks: (Vec<f64>, usize),
    y_ticks: (Vec<f64>, usize),
    x_label: Vec<String>,
    legend: Option<Rect>,
    legend_columns: usize,
    height: f64,
}

fn legend_entries(lines: &[Line]) -> Vec<&Line> {
    lines.iter().filter(|l| !l.label.is_empty()).collect()
}

fn legend_size(entries: &[&Line], columns: usize) -> (f64, f64) {
    let per_column = entries.len().div_ceil(columns.max(1));
    let text = entries.iter().map(|l| text_width(&l.label, LEGEND_SIZE)).fold(0.0, f64::max);
    let column_width = 30.0 + 6.0 + text + 10.0;
    (8.0 + column_width * columns as f64, 8.0 + 15.0 * per_column as f64)
}

/// The points of series `k` in pixels (dodged on a categorical axis).
fn pixel_points(panel: &Panel, frame: &Frame, k: usize) -> Vec<(f64, f64)> {
    let dodged: Vec<usize> =
        (0..panel.lines.len()).filter(|&i| panel.lines[i].stroke == Stroke::None).collect();
    let offset = if panel.categories.is_empty() {
        0.0
    } else {
        dodged.iter().position(|&i| i == k).map_or(0.0, |p| dodge(p, dodged.len()))
    };
    panel.lines[k].points.iter().map(|&(x, y)| (frame.px(x + offset), frame.py(y))).collect()
}

fn legend_is_free(panel: &Panel, frame: &Frame, rect: Rect) -> bool {
    for (k, line) in panel.lines.iter().enumerate() {
        let points = pixel_points(panel, frame, k);
        let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
        if points.iter().filter(|p| finite(p)).any(|&p| rect.contains(p, MARKER_RADIUS + 3.0)) {
            return false;
        }
        if line.stroke != Stroke::None
            && points.windows(2).any(|w| finite(&w[0]) && finite(&w[1]) && rect.crosses(w[0], w[1], 3.0))
        {
            return false;
        }
        for (p, &e) in points.iter().zip(&line.errors) {
            let (top, bottom) = frame.error_bar(p.1, e);
            if rect.crosses((p.0, top), (p.0, bottom), 3.0) {
                return false;
            }
        }
    }
    true
}

fn layout_chart(panel: &Panel, width: f64, own_legend: bool) -> ChartLayout {
    let title = wrap(&panel.title, TITLE_SIZE, width - 20.0);
    let x_range = if let Some(r) = panel.x_range {
        r
    } else if !panel.categories.is_empty() {
        (-0.5, panel.categories.len() as f64 - 0.5)
    } else {
        let r =
            finite_range(panel.lines.iter().flat_map(|l| l.points.iter().map(|p| p.0))).unwrap_or((0.0, 1.0));
        let points_only = panel.lines.iter().all(|l| l.stroke == Stroke::None);
        widen(r, if points_only { 0.05 } else { 0.0 })
    };
    let data_y = || {
        panel.lines.iter().flat_map(|l| {
            l.points.iter().enumerate().flat_map(move |(i, p)| {
                let e = l.errors.get(i).copied().unwrap_or(0.0);
                [p.1 - e, p.1 + e]
            })
        })
    };
    let mut y_range =
        panel.y_range.unwrap_or_else(|| widen(finite_range(data_y()).unwrap_or((0.0, 1.0)), 0.06));
    let x_ticks = if !panel.categories.is_empty() {
        ((0..panel.categories.len()).map(|i| i as f64).collect(), 0)
    } else if let Some(t) = &panel.x_ticks {
        (t.clone(), 0)
    } else {
        nice_ticks(x_range.0, x_range.1)
    };
    let x_label = wrap(&panel.x_label, LABEL_SIZE, width - 80.0);
    let tick_lines = if panel.categories.is_empty() {
        1
    } else {
        panel.categories.iter().map(|c| c.split('\n').count()).max().unwrap_or(1)
    };
    let top = 8.0 + 16.0 * title.len() as f64 + 6.0;
    let bottom_axis = 6.0 + 13.0 * tick_lines as f64 + 4.0 + 15.0 * x_label.len() as f64 + 6.0;
    let entries = if own_legend { legend_entries(&panel.lines) } else { Vec::new() };
    let frame_for = |y_range: (f64, f64)| {
        let y_ticks = nice_ticks(y_range.0, y_range.1);
        let tick_width =
            y_ticks.0.iter().map(|&t| text_width(&tick_label(t, y_ticks.1), TICK_SIZE)).fold(0.0, f64::max);
        let left = 10.0 + LABEL_SIZE + 8.0 + tick_width + 6.0;
        let area = Rect { x: left, y: top, w: width - left - 16.0, h: PLOT_HEIGHT };
        (Frame { area, x: x_range, y: y_range }, y_ticks)
    };
    let (mut frame, mut y_ticks) = frame_for(y_range);
    let mut legend = None;
    let mut legend_columns = 1;
    let mut below = 0.0;
    if !entries.is_empty() {
        let (w, h) = legend_size(&entries, 1);
        let a = frame.area;
        let corners = [
            Rect { x: a.x + a.w - w - 6.0, y: a.y + 6.0, w, h },
            Rect { x: a.x + 6.0, y: a.y + 6.0, w, h },
            Rect { x: a.x + a.w - w - 6.0, y: a.y + a.h - h - 6.0, w, h },
            Rect { x: a.x + 6.0, y: a.y + a.h - h - 6.0, w, h },
        ];
        legend = corners.into_iter().find(|r| r.w < a.w - 12.0 && legend_is_free(panel, &frame, *r));
        if legend.is_none() && h + 14.0 < 0.3 * PLOT_HEIGHT && w < a.w - 12.0 && panel.y_range.is_none() {
            // Headroom: raise the top of the y range so the top band (legend + margins) holds no data.
            let band = h + 14.0;
            let (lo, hi) = y_range;
            y_range = (lo, hi + (hi - lo) * band / (PLOT_HEIGHT - band));
            (frame, y_ticks) = frame_for(y_range);
            let a = frame.area;
            legend = Some(Rect { x: a.x + a.w - w - 6.0, y: a.y + 6.0, w, h });
        }
        if legend.is_none() {
            // Below the axes, in as many columns as fit.
            let a = frame.area;
            legend_columns =
                (1..=entries.len()).rev().find(|&c| legend_size(&entries, c).0 <= width - 20.0).unwrap_or(1);
            let (w, h) = legend_size(&entries, legend_columns);
            legend = Some(Rect { x: a.x + 0.5 * (a.w - w), y: a.y + a.h + bottom_axis, w, h });
            below = h + 8.0;
        }
    }
    ChartLayout {
        title,
        frame,
        x_ticks,
        y_ticks,
        x_label,
        legend,
        legend_columns,
        height: top + PLOT_HEIGHT + bottom_axis + below,
    }
}

fn stroke_attributes(stroke: Stroke) -> &'static str {
    match stroke {
        Stroke::Dashed => r#" stroke-dasharray="7 4""#,
        Stroke::Dotted => r#" stroke-dasharray="1.5 3" stroke-linecap="round""#,
        _ => "",
    }
}

fn draw_legend(svg: &mut Svg, rect: Rect, entries: &[&Line], columns: usize) {
    let _ = writeln!(svg.body, r#"<g class="legend">"#);
    let _ = writeln!(
        svg.body,
        r##"<rect class="legend" x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="white" fill-opacity="0.92" stroke="#b0b0b0" stroke-width="0.8"/>"##,
        rect.x, rect.y, rect.w, rect.h
    );
    let per_column = entries.len().div_ceil(columns.max(1));
    let column_width = (rect.w - 8.0) / columns.max(1) as f64;
    for (i, line) in entries.iter().enumerate() {
        let (col, row) = (i / per_column, i % per_column);
        let x = rect.x + 6.0 + col as f64 * column_width;
        let y = rect.y + 4.0 + 15.0 * row as f64 + 7.5;
        if line.stroke != Stroke::None {
            let _ = writeln!(
                svg.body,
                r#"<line x1="{:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="{}" stroke-width="1.8"{}/>"#,
                x,
                x + 28.0,
                line.colour.hex(),
                stroke_attributes(line.stroke)
            );
        }
        if !line.errors.is_empty() {
            svg.line((x + 14.0, y - 5.0), (x + 14.0, y + 5.0), &line.colour.hex(), 1.0, "");
        }
        svg.marker(x + 14.0, y, line.marker, line.colour, line.hollow, "");
        svg.text(x + 34.0, y + 4.0, LEGEND_SIZE, "start", &line.label, "");
    }
    let _ = writeln!(svg.body, "</g>");
}

fn draw_grid(svg: &mut Svg, frame: &Frame, y_ticks: &(Vec<f64>, usize)) {
    let a = frame.area;
    for &t in &y_ticks.0 {
        let y = frame.py(t);
        svg.line((a.x, y), (a.x + a.w, y), "#e8e8e8", 0.8, "");
    }
}

#[allow(clippy::too_many_arguments)]
fn draw_axis_labels(
    svg: &mut Svg,
    left: f64,
    frame: &Frame,
    x_ticks: &(Vec<f64>, usize),
    y_ticks: &(Vec<f64>, usize),
    categories: &[String],
    x_label: &[String],
    y_label: &str,
) {
    let a = frame.area;
    svg.line((a.x, a.y + a.h), (a.x + a.w, a.y + a.h), "#333333", 1.0, "");
    svg.line((a.x, a.y), (a.x, a.y + a.h), "#333333", 1.0, "");
    for &t in &y_ticks.0 {
        let y = frame.py(t);
        svg.line((a.x - 5.0, y), (a.x, y), "#333333", 1.0, "");
        svg.text(a.x - 7.0, y + 4.0, TICK_SIZE, "end", &tick_label(t, y_ticks.1), "");
    }
    let mut tick_lines = 1;
    for (i, &t) in x_ticks.0.iter().enumerate() {
        let x = frame.px(t);
        svg.line((x, a.y + a.h), (x, a.y + a.h + 5.0), "#333333", 1.0, "");
        let label = if categories.is_empty() { tick_label(t, x_ticks.1) } else { categories[i].clone() };
        let parts: Vec<&str> = label.split('\n').collect();
        tick_lines = tick_lines.max(parts.len());
        for (k, part) in parts.iter().enumerate() {
            svg.text(x, a.y + a.h + 17.0 + 13.0 * k as f64, TICK_SIZE, "middle", part, "");
        }
    }
    let label_top = a.y + a.h + 6.0 + 13.0 * tick_lines as f64 + 4.0;
    for (k, line) in x_label.iter().enumerate() {
        svg.text(a.x + 0.5 * a.w, label_top + 12.0 + 15.0 * k as f64, LABEL_SIZE, "middle", line, "");
    }
    // Rotated −90°, the glyphs rise towards −x from the baseline at x.
    svg.vertical_text(left + 10.0 + 0.8 * LABEL_SIZE, a.y + 0.5 * a.h, LABEL_SIZE, y_label);
}

/// A panel's title lines, bold and centred at the top of the panel.
fn draw_title(svg: &mut Svg, title: &[String], origin: (f64, f64)) {
    for (k, line) in title.iter().enumerate() {
        let y = origin.1 + 8.0 + TITLE_SIZE + 16.0 * k as f64;
        svg.text(origin.0 + PANEL_WIDTH / 2.0, y, TITLE_SIZE, "middle", line, r#" font-weight="bold""#);
    }
}

fn draw_chart(svg: &mut Svg, panel: &Panel, layout: &ChartLayout, origin: (f64, f64)) {
    let frame = layout.frame.shifted(origin);
    draw_title(svg, &layout.title, origin);
    draw_grid(svg, &frame, &layout.y_ticks);
    let clip = svg.clip(Rect {
        x: frame.area.x - 6.0,
        y: frame.area.y - 6.0,
        w: frame.area.w + 12.0,
        h: frame.area.h + 12.0,
    });
    let _ = writeln!(svg.body, r#"<g clip-path="url(#{clip})">"#);
    for (k, line) in panel.lines.iter().enumerate() {
        let points = pixel_points(panel, &frame, k);
        if line.stroke != Stroke::None {
            for run in points.split(|p| !(p.0.is_finite() && p.1.is_finite())) {
                if run.len() < 2 {
                    continue;
                }
                let mut coords = String::new();
                for p in run {
                    let _ = write!(coords, "{:.2},{:.2} ", p.0, p.1);
                }
                let _ = writeln!(
                    svg.body,
                    r#"<polyline class="data" fill="none" stroke="{}" stroke-width="1.8" stroke-linejoin="round"{} points="{}"/>"#,
                    line.colour.hex(),
                    stroke_attributes(line.stroke),
                    coords.trim_end()
                );
            }
        }
        for (p, &e) in points.iter().zip(&line.errors) {
            let (top, bottom) = frame.error_bar(p.1, e);
            svg.line((p.0, top), (p.0, bottom), &line.colour.hex(), 1.2, r#" class="data""#);
            svg.line((p.0 - 3.0, top), (p.0 + 3.0, top), &line.colour.hex(), 1.2, "");
            svg.line((p.0 - 3.0, bottom), (p.0 + 3.0, bottom), &line.colour.hex(), 1.2, "");
        }
        for &p in &points {
            if p.0.is_finite() && p.1.is_finite() {
                svg.marker(p.0, p.1, line.marker, line.colour, line.hollow, r#" class="data""#);
            }
        }
    }
    let _ = writeln!(svg.body, "</g>");
    draw_axis_labels(
        svg,
        origin.0,
        &frame,
        &layout.x_ticks,
        &layout.y_ticks,
        &panel.categories,
        &layout.x_label,
        &panel.y_label,
    );
    if let Some(mut rect) = layout.legend {
        rect.x += origin.0;
        rect.y += origin.1;
        draw_legend(svg, rect, &legend_entries(&panel.lines), layout.legend_columns);
    }
}

/// Viridis (perceptually uniform, colour-blind safe), from five of its stops.
fn viridis(t: f64) -> Colour {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let s = t * 4.0;
    let k = (s.floor() as usize).min(3);
    let f = s - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    Colour(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

const MASK: Colour = Colour(208, 208, 208);

fn cell_edges(centres: &[f64]) -> Vec<f64> {
    let n = centres.len();
    if n == 1 {
        return vec![centres[0] - 0.5, centres[0] + 0.5];
    }
    let mut edges = vec![centres[0] - 0.5 * (centres[1] - centres[0])];
    edges.extend(centres.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    edges.push(centres[n - 1] + 0.5 * (centres[n - 1] - centres[n - 2]));
    edges
}

/// A heat map's legend: its marks, and the grey of masked or undefined cells.
fn map_legend(map: &HeatMap) -> Vec<Line> {
    let mut lines: Vec<Line> =
        map.marks.iter().map(|m| Line::points(&m.label, Vec::new(), BLACK, m.marker).hollow()).collect();
    if !map.masked_rows.is_empty() || map.values.iter().flatten().any(|v| !v.is_finite()) {
        lines.push(Line::points(&map.masked_note, Vec::new(), MASK, Marker::Square));
    }
    lines
}

struct MapLayout {
    title: Vec<String>,
    frame: Frame,
    range: (f64, f64),
    x_ticks: (Vec<f64>, usize),
    y_ticks: (Vec<f64>, usize),
    bar_ticks: (Vec<f64>, usize),
    x_label: Vec<String>,
    legend: Option<(Rect, usize)>,
    legend_lines: Vec<Line>,
    height: f64,
}

fn layout_map(map: &HeatMap, width: f64, own_legend: bool) -> MapLayout {
    let title = wrap(&map.title, TITLE_SIZE, width - 20.0);
    let (xe, ye) = (cell_edges(&map.xs), cell_edges(&map.ys));
    let x_range = (xe[0], xe[xe.len() - 1]);
    let y_range = (ye[0], ye[ye.len() - 1]);
    let shown = map.values.iter().flat_map(|column| {
        column.iter().enumerate().filter(|(j, _)| !map.masked_rows.contains(j)).map(|(_, v)| *v)
    });
    let range = finite_range(shown)
        .map_or((0.0, 1.0), |(lo, hi)| if hi > lo { (lo, hi) } else { widen((lo, hi), 0.0) });
    let y_ticks = nice_ticks(y_range.0, y_range.1);
    let bar_ticks = nice_ticks(range.0, range.1);
    let width_of = |t: &(Vec<f64>, usize)| {
        t.0.iter().map(|&v| text_width(&tick_label(v, t.1), TICK_SIZE)).fold(0.0, f64::max)
    };
    let left = 10.0 + LABEL_SIZE + 8.0 + width_of(&y_ticks) + 6.0;
    let right = 14.0 + 14.0 + 7.0 + width_of(&bar_ticks) + 8.0 + LABEL_SIZE + 10.0;
    let top = 8.0 + 16.0 * title.len() as f64 + 6.0;
    let area = Rect { x: left, y: top, w: width - left - right, h: PLOT_HEIGHT };
    let frame = Frame { area, x: x_range, y: y_range };
    let x_ticks = nice_ticks(x_range.0, x_range.1);
    let x_label = wrap(&map.x_label, LABEL_SIZE, area.w + 40.0);
    let bottom_axis = 6.0 + 13.0 + 4.0 + 15.0 * x_label.len() as f64 + 6.0;
    let legend_lines = map_legend(map);
    let mut legend = None;
    let mut below = 0.0;
    if own_legend && !legend_lines.is_empty() {
        let entries: Vec<&Line> = legend_lines.iter().collect();
        let columns =
            (1..=entries.len()).rev().find(|&c| legend_size(&entries, c).0 <= width - 20.0).unwrap_or(1);
        let (w, h) = legend_size(&entries, columns);
        legend = Some((Rect { x: 0.5 * (width - w), y: top + PLOT_HEIGHT + bottom_axis, w, h }, columns));
        below = h + 8.0;
    }
    MapLayout {
        title,
        frame,
        range,
        x_ticks,
        y_ticks,
        bar_ticks,
        x_label,
        legend,
        legend_lines,
        height: top + PLOT_HEIGHT + bottom_axis + below,
    }
}

fn draw_map(svg: &mut Svg, map: &HeatMap, layout: &MapLayout, origin: (f64, f64)) {
    let frame = layout.frame.shifted(origin);
    let a = frame.area;
    draw_title(svg, &layout.title, origin);
    let (lo, hi) = layout.range;
    let shade = |v: f64| {
        let t = (v - lo) / (hi - lo);
        viridis(if map.better == Better::Lower { 1.0 - t } else { t })
    };
    let (xe, ye) = (cell_edges(&map.xs), cell_edges(&map.ys));
    for (i, column) in map.values.iter().enumerate() {
        for (j, &v) in column.iter().enumerate() {
            let masked = map.masked_rows.contains(&j) || !v.is_finite();
            let (x0, x1) = (frame.px(xe[i]), frame.px(xe[i + 1]));
            let (y0, y1) = (frame.py(ye[j + 1]), frame.py(ye[j]));
            let _ = writeln!(
                svg.body,
                r#"<rect class="{}" x="{x0:.2}" y="{y0:.2}" width="{:.2}" height="{:.2}" fill="{}" shape-rendering="crispEdges"/>"#,
                if masked { "cell masked" } else { "cell" },
                x1 - x0,
                y1 - y0,
                if masked { MASK.hex() } else { shade(v).hex() }
            );
        }
    }
    for mark in &map.marks {
        svg.marker(frame.px(mark.x), frame.py(mark.y), mark.marker, BLACK, true, r#" class="data""#);
    }
    // The colour bar: the value scale with the map's shading (bright = better).
    let bar = Rect { x: a.x + a.w + 14.0, y: a.y, w: 14.0, h: a.h };
    svg.next_id += 1;
    let gradient = format!("bar{}", svg.next_id);
    let _ = write!(svg.body, r#"<linearGradient id="{gradient}" x1="0" y1="1" x2="0" y2="0">"#);
    for k in 0..=16 {
        let f = k as f64 / 16.0;
        let _ =
            write!(svg.body, r#"<stop offset="{f:.4}" stop-color="{}"/>"#, shade(lo + (hi - lo) * f).hex());
    }
    let _ = writeln!(svg.body, "</linearGradient>");
    let _ = writeln!(
        svg.body,
        r#"<rect class="bar" x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="url(#{gradient})"/>"#,
        bar.x, bar.y, bar.w, bar.h
    );
    let _ = writeln!(
        svg.body,
        r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="none" stroke="#333333" stroke-width="0.8"/>"##,
        bar.x, bar.y, bar.w, bar.h
    );
    let mut tick_width: f64 = 0.0;
    for &t in &layout.bar_ticks.0 {
        let y = bar.y + bar.h * (1.0 - (t - lo) / (hi - lo));
        svg.line((bar.x + bar.w, y), (bar.x + bar.w + 4.0, y), "#333333", 1.0, "");
        let label = tick_label(t, layout.bar_ticks.1);
        tick_width = tick_width.max(text_width(&label, TICK_SIZE));
        svg.text(bar.x + bar.w + 6.0, y + 4.0, TICK_SIZE, "start", &label, "");
    }
    svg.vertical_text(
        bar.x + bar.w + 6.0 + tick_width + 8.0 + 0.8 * LABEL_SIZE,
        bar.y + 0.5 * bar.h,
        LABEL_SIZE,
        &map.bar_label,
    );
    draw_axis_labels(
        svg,
        origin.0,
        &frame,
        &layout.x_ticks,
        &layout.y_ticks,
        &[],
        &layout.x_label,
        &map.y_label,
    );
    if let Some((mut rect, columns)) = layout.legend {
        rect.x += origin.0;
        rect.y += origin.1;
        let entries: Vec<&Line> = layout.legend_lines.iter().collect();
        draw_legend(svg, rect, &entries, columns);
    }
}

enum Layout<'a> {
    Chart(&'a Panel, ChartLayout),
    Map(&'a HeatMap, MapLayout),
}

impl Layout<'_> {
    fn height(&self) -> f64 {
        match self {
            Layout::Chart(_, l) => l.height,
            Layout::Map(_, l) => l.height,
        }
    }
}

/// What makes two legend entries the same: label and drawn style.
fn same_entries(a: &[&Line], b: &[&Line]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(p, q)| {
            p.label == q.label
                && p.colour == q.colour
                && p.stroke == q.stroke
                && p.marker == q.marker
                && p.hollow == q.hollow
                && p.errors.is_empty() == q.errors.is_empty()
        })
}

/// Writes the cells in rows of `cols` under a wrapped caption. Where every cell has the same
/// legend, it is drawn once, under the caption.
pub fn figure(path: &Path, caption: &str, cols: usize, cells: &[Cell]) -> PlotResult {
    let cols = cols.clamp(1, cells.len().max(1));
    let width = PANEL_WIDTH * cols as f64;
    let caption_lines = wrap(caption, CAPTION_SIZE, width - 24.0);
    let mut top = 10.0 + 18.0 * caption_lines.len() as f64;
    let owned: Vec<Vec<Line>> = cells
        .iter()
        .map(|c| match c {
            Cell::Chart(p) => legend_entries(&p.lines).into_iter().cloned().collect(),
            Cell::Map(m) => map_legend(m),
        })
        .collect();
    let entries: Vec<Vec<&Line>> = owned.iter().map(|v| v.iter().collect()).collect();
    // Per kind (charts, maps): shared when at least two cells of the kind have the same legend.
    let is_map = |k: usize| matches!(cells[k], Cell::Map(_));
    let shared_kind = |map: bool| {
        let of_kind: Vec<usize> = (0..cells.len()).filter(|&k| is_map(k) == map).collect();
        of_kind.len() > 1
            && !entries[of_kind[0]].is_empty()
            && of_kind.iter().all(|&k| same_entries(&entries[k], &entries[of_kind[0]]))
    };
    let shared = [shared_kind(false), shared_kind(true)];
    let mut shared_legends = Vec::new();
    for map in [false, true] {
        if let (true, Some(first)) = (shared[map as usize], (0..cells.len()).find(|&k| is_map(k) == map)) {
            let e = &entries[first];
            let columns = (1..=e.len()).rev().find(|&c| legend_size(e, c).0 <= width - 24.0).unwrap_or(1);
            let (w, h) = legend_size(e, columns);
            shared_legends.push((first, Rect { x: 0.5 * (width - w), y: top, w, h }, columns));
            top += h + 6.0;
        }
    }
    let layouts: Vec<Layout> = cells
        .iter()
        .map(|c| match c {
            Cell::Chart(p) => Layout::Chart(p, layout_chart(p, PANEL_WIDTH, !shared[0])),
            Cell::Map(m) => Layout::Map(m, layout_map(m, PANEL_WIDTH, !shared[1])),
        })
        .collect();
    let row_heights: Vec<f64> =
        layouts.chunks(cols).map(|row| row.iter().map(Layout::height).fold(0.0, f64::max)).collect();
    let height = top + row_heights.iter().sum::<f64>() + 6.0;
    let mut svg = Svg { body: String::new(), next_id: 0 };
    for (k, line) in caption_lines.iter().enumerate() {
        svg.text(12.0, 8.0 + CAPTION_SIZE + 18.0 * k as f64, CAPTION_SIZE, "start", line, "");
    }
    for (first, rect, columns) in shared_legends {
        draw_legend(&mut svg, rect, &entries[first], columns);
    }
    let mut y = top;
    for (row, height) in layouts.chunks(cols).zip(&row_heights) {
        for (c, layout) in row.iter().enumerate() {
            let origin = (c as f64 * PANEL_WIDTH, y);
            match layout {
                Layout::Chart(p, l) => draw_chart(&mut svg, p, l, origin),
                Layout::Map(m, l) => draw_map(&mut svg, m, l, origin),
            }
        }
        y += height;
    }
    let file = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"{FONT}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n{}</svg>\n",
        svg.body
    );
    std::fs::write(path, file)?;
    Ok(())
}

/// Charts in rows of `cols`.
pub fn panels(path: &Path, caption: &str, cols: usize, panels: &[Panel]) -> PlotResult {
    let cells: Vec<Cell> = panels.iter().cloned().map(Cell::Chart).collect();
    figure(path, caption, cols, &cells)
}
