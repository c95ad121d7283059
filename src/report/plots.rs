//! SVG plots (plotters, SVG backend only: text is written as SVG `<text>`,
//! no system font library is needed). Every plot names its axes with units,
//! keeps its legend beside the plotting area (never over a curve), marks
//! the design point and draws constraint limits as dashed lines.

use super::format::fixed;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Plot size in pixels: plotting area and legend panel.
const SIZE: (u32, u32) = (900, 520);
const LEGEND_PX: u32 = 190;

/// One line of a chart.
pub struct Series<'a> {
    /// The legend's text; empty: no entry of its own (the second of a
    /// pair that shares its first's colour and entry).
    pub label: String,
    pub x: &'a [f64],
    pub y: &'a [f64],
    /// Index into [`COLOURS`]; `None`: the series' own position.
    pub colour: Option<usize>,
    /// A dot at every point as well as the line (a front of discrete
    /// optima, not a continuous curve).
    pub dots: bool,
}

/// A marked point: the design point of a curve (`legend: false`, one
/// shared legend entry), or a named point with its own legend entry.
pub struct Marker {
    pub label: String,
    pub x: f64,
    pub y: f64,
    pub legend: bool,
}

/// A horizontal limit: across the whole travel when it holds at every
/// step (a baseline, a curve's `_max`/`_min` constraint), or a short mark
/// at travel 0 when it holds at design only.
pub struct Limit {
    pub label: String,
    pub y: f64,
    pub span: Span,
}

/// Where a [`Limit`] applies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Span {
    /// At every step: a dashed line across the plot.
    Travel,
    /// At design (travel 0) only: a short solid mark there.
    Design,
}

/// The fraction of the x range a design-only limit's mark covers.
pub const DESIGN_MARK: f64 = 0.08;

/// A number for a legend or a label: at most 4 decimals, trailing zeros
/// dropped (`3.2182292589` → `3.2182`, `80.0` → `80`), never `-0`.
pub fn legend_number(v: f64) -> String {
    let s = crate::conventions::fixed(v, 4);
    if s.contains('.') {
        let t = s.trim_end_matches('0').trim_end_matches('.');
        if t == "-0" {
            "0".to_string()
        } else {
            t.to_string()
        }
    } else {
        s
    }
}

/// A line chart.
pub struct Chart<'a> {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series<'a>>,
    pub markers: Vec<Marker>,
    pub limits: Vec<Limit>,
}

/// Why a plot could not be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot draw {file}: {message}")]
pub struct PlotError {
    pub file: String,
    pub message: String,
}

pub const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

fn extent(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        lo.abs().max(1.0) * 0.05
    };
    (lo - pad, hi + pad)
}

/// Tick labels with as many decimals as the tick spacing needs, never `-0`.
fn tick_formatter(lo: f64, hi: f64) -> impl Fn(&f64) -> String {
    let step = (hi - lo) / 10.0;
    let decimals = if step > 0.0 && step.is_finite() {
        (-(step.log10().floor()) as i64 + 1).clamp(0, 9) as usize
    } else {
        2
    };
    move |v: &f64| fixed(*v, decimals)
}

fn err(file: &str) -> impl Fn(String) -> PlotError + '_ {
    move |message| PlotError {
        file: file.to_string(),
        message,
    }
}

/// Draws a legend (colour swatch and label per entry) into `area`.
fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[(String, RGBColor, bool)],
) -> Result<(), String> {
    for (i, (label, c, dashed)) in entries.iter().enumerate() {
        let y = 40 + 24 * i as i32;
        if *dashed {
            for k in 0..3 {
                area.draw(&PathElement::new(
                    vec![(8 + 8 * k, y), (13 + 8 * k, y)],
                    c.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?;
            }
        } else {
            area.draw(&PathElement::new(vec![(8, y), (32, y)], c.stroke_width(3)))
                .map_err(|e| e.to_string())?;
        }
        area.draw(&Text::new(label.clone(), (38, y - 7), ("sans-serif", 14)))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// A line chart; returns the SVG text. `file` names it in errors.
pub fn line_chart(file: &str, c: &Chart) -> Result<String, PlotError> {
    let e = err(file);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
        let (plot, side) = root.split_horizontally(SIZE.0 - LEGEND_PX);
        let (x0, x1) = extent(c.series.iter().flat_map(|s| s.x.iter().copied()));
        let (y0, y1) = extent(
            c.series
                .iter()
                .flat_map(|s| s.y.iter().copied())
                .chain(c.limits.iter().map(|l| l.y)),
        );
        let mut chart = ChartBuilder::on(&plot)
            .caption(&c.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(84)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|x| e(x.to_string()))?;
        let (fx, fy) = (tick_formatter(x0, x1), tick_formatter(y0, y1));
        chart
            .configure_mesh()
            .x_desc(c.x_label.as_str())
            .y_desc(c.y_label.as_str())
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|x| e(x.to_string()))?;
        let mut entries = Vec::new();
        for (i, s) in c.series.iter().enumerate() {
            let col = COLOURS[s.colour.unwrap_or(i) % COLOURS.len()];
            chart
                .draw_series(LineSeries::new(
                    s.x.iter()
                        .zip(s.y)
                        .filter(|(_, y)| y.is_finite())
                        .map(|(a, b)| (*a, *b)),
                    col.stroke_width(2),
                ))
                .map_err(|x| e(x.to_string()))?;
            if s.dots {
                chart
                    .draw_series(
                        s.x.iter()
                            .zip(s.y)
                            .filter(|(_, y)| y.is_finite())
                            .map(|(a, b)| Circle::new((*a, *b), 3, col.filled())),
                    )
                    .map_err(|x| e(x.to_string()))?;
            }
            if !s.label.is_empty() {
                entries.push((s.label.clone(), col, false));
            }
        }
        for l in &c.limits {
            let grey = RGBColor(90, 90, 90);
            match l.span {
                Span::Travel => {
                    chart
                        .draw_series(DashedLineSeries::new(
                            vec![(x0, l.y), (x1, l.y)],
                            6,
                            4,
                            grey.stroke_width(1),
                        ))
                        .map_err(|x| e(x.to_string()))?;
                    entries.push((l.label.clone(), grey, true));
                }
                Span::Design => {
                    let half = DESIGN_MARK / 2.0 * (x1 - x0);
                    chart
                        .draw_series(LineSeries::new(
                            vec![(-half, l.y), (half, l.y)],
                            grey.stroke_width(3),
                        ))
                        .map_err(|x| e(x.to_string()))?;
                    entries.push((l.label.clone(), grey, false));
                }
            }
        }
        for (i, m) in c.markers.iter().enumerate() {
            // Design points take their curve's colour; named points the next free ones.
            let k = if m.legend { c.series.len() + i } else { i };
            let col = COLOURS[k % COLOURS.len()];
            chart
                .draw_series(std::iter::once(Circle::new((m.x, m.y), 5, col.filled())))
                .map_err(|x| e(x.to_string()))?;
            if m.legend {
                entries.push((format!("● {}", m.label), col, false));
            }
        }
        if c.markers.iter().any(|m| !m.legend) {
            entries.push(("● design point".to_string(), RGBColor(0, 0, 0), false));
        }
        legend(&side, &entries).map_err(&e)?;
        root.present().map_err(|x| e(x.to_string()))?;
    }
    Ok(svg)
}

/// The width in pixels a text of `size` px takes: 0.6 em per character,
/// generous for sans-serif (the SVG's reader picks the font).
pub fn text_width(text: &str, size: u32) -> u32 {
    (0.6 * size as f64 * text.chars().count() as f64).ceil() as u32
}

/// The height of a bar chart's label area: the longest rotated tick label
/// at 12 px and the axis title below it.
fn label_area_height(labels: &[String]) -> u32 {
    let longest = labels.iter().map(|l| text_width(l, 12)).max().unwrap_or(0);
    16 + longest + 30
}

/// A bar chart of labelled values (one series); returns the SVG text.
pub fn bar_chart(
    file: &str,
    title: &str,
    x_label: &str,
    y_label: &str,
    labels: &[String],
    values: &[f64],
) -> Result<String, PlotError> {
    let e = err(file);
    let mut svg = String::new();
    {
        let height = 450 + label_area_height(labels);
        let root = SVGBackend::with_string(&mut svg, (SIZE.0, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
        let (mut y0, y1) = extent(values.iter().copied().chain([0.0]));
        if values.iter().all(|v| *v >= 0.0) {
            y0 = 0.0;
        }
        let n = labels.len().max(1);
        // The rotated tick labels hang below the axis, starting at it: the
        // label area holds the longest (about 7.5 px per character at
        // 12 px) and the axis title below it.
        let label_area = label_area_height(labels);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(label_area)
            .y_label_area_size(84)
            .build_cartesian_2d(-0.5..(n as f64 - 0.5), y0..y1)
            .map_err(|x| e(x.to_string()))?;
        let names = labels.to_vec();
        let fy = tick_formatter(y0, y1);
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .x_labels(n)
            .y_label_formatter(&fy)
            // The tick labels are drawn below, each hanging from its bar.
            .x_label_formatter(&|_| String::new())
            .axis_desc_style(("sans-serif", 14))
            .draw()
            .map_err(|x| e(x.to_string()))?;
        let c = COLOURS[0];
        chart
            .draw_series(values.iter().enumerate().map(|(i, v)| {
                Rectangle::new([(i as f64 - 0.4, 0.0), (i as f64 + 0.4, *v)], c.filled())
            }))
            .map_err(|x| e(x.to_string()))?;
        // Each label turned a quarter, starting just below the axis and
        // reading downwards, centred on its bar.
        let style = ("sans-serif", 12)
            .into_font()
            .transform(FontTransform::Rotate90)
            .into_text_style(&root)
            .pos(Pos::new(HPos::Left, VPos::Center));
        for (i, name) in names.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(i as f64, y0));
            root.draw(&Text::new(name.clone(), (px, py + 10), style.clone()))
                .map_err(|x| e(x.to_string()))?;
        }
        root.present().map_err(|x| e(x.to_string()))?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Legend numbers: at most 4 decimals, rounded (not cut), no trailing
    /// zeros, no `-0`.
    #[test]
    fn legend_numbers_are_rounded_and_trimmed() {
        for (v, s) in [
            (3.2182292589171477, "3.2182"),
            (80.0, "80"),
            (110.5, "110.5"),
            (-1.23456, "-1.2346"),
            (-0.00001, "0"),
            (0.99999, "1"),
            (1e6, "1000000"),
        ] {
            assert_eq!(legend_number(v), s, "{v}");
        }
    }
}
