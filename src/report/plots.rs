//! SVG plots (plotters, SVG backend only: text is written as SVG `<text>`,
//! no system font library is needed). Every plot names its axes with units
//! and labels each series in a legend.

use plotters::prelude::*;

/// Plot size in pixels.
const SIZE: (u32, u32) = (800, 520);

/// One line of a chart.
pub struct Series<'a> {
    pub label: String,
    pub x: &'a [f64],
    pub y: &'a [f64],
}

const COLOURS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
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

fn err(e: impl std::fmt::Display) -> String {
    format!("plot: {e}")
}

/// A line chart of several series; returns the SVG text.
pub fn line_chart(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (x0, x1) = extent(series.iter().flat_map(|s| s.x.iter().copied()));
        let (y0, y1) = extent(series.iter().flat_map(|s| s.y.iter().copied()));
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(48)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(err)?;
        for (i, s) in series.iter().enumerate() {
            let c = COLOURS[i % COLOURS.len()];
            chart
                .draw_series(LineSeries::new(
                    s.x.iter().zip(s.y).map(|(a, b)| (*a, *b)),
                    c.stroke_width(2),
                ))
                .map_err(err)?
                .label(s.label.clone())
                .legend(move |(x, y)| Rectangle::new([(x, y - 2), (x + 20, y + 2)], c.filled()));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// A bar chart of labelled values (one series); returns the SVG text.
pub fn bar_chart(
    title: &str,
    y_label: &str,
    labels: &[String],
    values: &[f64],
    series_label: &str,
) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (mut y0, y1) = extent(values.iter().copied().chain([0.0]));
        if values.iter().all(|v| *v >= 0.0) {
            y0 = 0.0;
        }
        let n = labels.len().max(1);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(60)
            .y_label_area_size(80)
            .build_cartesian_2d(-0.5..(n as f64 - 0.5), y0..y1)
            .map_err(err)?;
        let names = labels.to_vec();
        chart
            .configure_mesh()
            .x_desc("hard-point coordinate")
            .y_desc(y_label)
            .x_labels(n)
            .x_label_formatter(&|v| {
                let i = v.round();
                if (v - i).abs() < 1e-6 && i >= 0.0 {
                    names.get(i as usize).cloned().unwrap_or_default()
                } else {
                    String::new()
                }
            })
            .draw()
            .map_err(err)?;
        let c = COLOURS[0];
        chart
            .draw_series(values.iter().enumerate().map(|(i, v)| {
                Rectangle::new([(i as f64 - 0.4, 0.0), (i as f64 + 0.4, *v)], c.filled())
            }))
            .map_err(err)?
            .label(series_label)
            .legend(move |(x, y)| Rectangle::new([(x, y - 4), (x + 12, y + 4)], c.filled()));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// The curve plots of a comparison (or a single sweep when `rows_b` is
/// empty): (file name, SVG).
pub fn curve_plots(
    rows_a: &[crate::metrics::StepMetrics],
    label_a: &str,
    rows_b: &[crate::metrics::StepMetrics],
    label_b: &str,
) -> Result<Vec<(String, String)>, String> {
    use super::columns::column;
    let travel_a: Vec<f64> = rows_a.iter().map(|m| m.travel).collect();
    let travel_b: Vec<f64> = rows_b.iter().map(|m| m.travel).collect();
    let mut out = Vec::new();
    for (file, header, title) in PLOTTED {
        let col = column(header).ok_or_else(|| format!("plot: no column {header}"))?;
        let ya: Vec<f64> = rows_a.iter().map(col.get).collect();
        let yb: Vec<f64> = rows_b.iter().map(col.get).collect();
        let mut series = vec![Series {
            label: label_a.to_string(),
            x: &travel_a,
            y: &ya,
        }];
        if !rows_b.is_empty() {
            series.push(Series {
                label: label_b.to_string(),
                x: &travel_b,
                y: &yb,
            });
        }
        out.push((
            file.to_string(),
            line_chart(title, "wheel travel (mm, bump +)", col.label, &series)?,
        ));
    }
    Ok(out)
}

/// The plotted curves: (file, sweep column, title).
pub const PLOTTED: [(&str, &str, &str); 6] = [
    ("camber.svg", "camber_deg", "Camber against wheel travel"),
    ("toe.svg", "toe_deg", "Toe against wheel travel"),
    (
        "roll_centre.svg",
        "roll_centre_height_mm",
        "Roll-centre height against wheel travel",
    ),
    (
        "motion_ratio.svg",
        "motion_ratio",
        "Motion ratio against wheel travel",
    ),
    (
        "wheel_centre_lateral.svg",
        "wheel_centre_y_mm",
        "Wheel-centre lateral path",
    ),
    (
        "contact_point_lateral.svg",
        "contact_point_y_mm",
        "Contact-point lateral path",
    ),
];
