//! Drawings of the mechanism: front, side and top views at design, as SVG
//! (plotters), both axes of a view at the same scale (mm per pixel).
//!
//! Drawn: rods and the arms' rods (thicker), rockers (thick, their pivot
//! joined to their points; the hinge axis as a construction line) and
//! pushrods, an anti-roll bar (its arm thick, the bar to the centre plane
//! like the rack, its drop link like a rod), a half-shaft (like the strut),
//! the strut, the steering rack,
//! the knuckle (its joints joined to the wheel centre), the spring, the
//! wheel's outline (the rim circle of radius r in the wheel plane,
//! projected) and the road line through the contact point. Several designs
//! (baseline, optimum) are overlaid in their own colours; the joints the
//! later ones moved are circled and labelled with their move in mm.
//!
//! Front view (the frame's y and z): the construction of the front-view
//! instant centre (the arm lines extended; for a strut, the normal to the
//! strut through its top mount) and the line from the contact point through
//! the instant centre to the roll centre of the paper's Eq. (18) on the
//! centre plane. Side view (x, z): the physical steering axis extended to
//! the road, the side-view instant centre and the anti-geometry reaction
//! line (from the contact point, or the wheel centre for inboard brakes).
//! A centre at infinity is not drawn; its line is drawn along its
//! direction and the legend says so.

use super::error::ReportError;
use super::plots::{PlotError, COLOURS};
use crate::analysis::Posed;
use crate::geometry::{Geometry, Mounting, Role};
use crate::mechanism::Placement;
use crate::metrics::{Metric, MetricRow};
use nalgebra::{Vector2, Vector3};
use plotters::prelude::*;

/// SVG size of a view, px, and the legend panel's width.
const SIZE: (u32, u32) = (1000, 640);
const LEGEND_PX: u32 = 270;
/// Reach of a construction line toward a centre at infinity, mm.
const FAR_LINE_MM: f64 = 3000.0;

#[derive(Clone, Copy, PartialEq)]
enum Style {
    Link,
    Arm,
    Strut,
    Rack,
    Knuckle,
    Spring,
    Wheel,
    Road,
    Construction,
    Axis,
}

impl Style {
    fn width(self) -> u32 {
        match self {
            Style::Strut => 8,
            Style::Arm => 5,
            Style::Rack => 4,
            Style::Link | Style::Wheel | Style::Spring => 2,
            _ => 1,
        }
    }
    fn dashed(self) -> bool {
        matches!(self, Style::Spring | Style::Construction | Style::Axis)
    }
    /// The element kind's name in [`WireSegment::kind`].
    fn name(self) -> &'static str {
        match self {
            Style::Link => "link",
            Style::Arm => "arm",
            Style::Strut => "strut",
            Style::Rack => "rack",
            Style::Knuckle => "knuckle",
            Style::Spring => "spring",
            Style::Wheel => "wheel",
            Style::Road => "road",
            Style::Construction => "construction",
            Style::Axis => "axis",
        }
    }
}

/// One segment of the drawn mechanism, in the geometry's frame (mm), with
/// the kind of element it belongs to (`link`, `arm`, `strut`, `rack`,
/// `knuckle`, `spring`, `wheel`, `axis`): what the reports' views draw,
/// for a client that draws them itself (`hpopt serve`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WireSegment {
    pub a: [f64; 3],
    pub b: [f64; 3],
    pub kind: &'static str,
}

/// The segments every view of the reports draws of `posed` (the front and
/// side views' construction lines left out).
pub fn wireframe(posed: &Posed) -> Vec<WireSegment> {
    picture(posed)
        .segs
        .iter()
        .map(|s| WireSegment {
            a: [s.a.x, s.a.y, s.a.z],
            b: [s.b.x, s.b.y, s.b.z],
            kind: s.style.name(),
        })
        .collect()
}

/// Where the front (y across, z up), side (x, z) and top (x, y) views are
/// seen from in `frame`, as the reports' view titles say it.
pub fn viewpoints(frame: crate::conventions::Frame) -> [&'static str; 3] {
    [View::Front, View::Side, View::Top].map(|v| v.seen_from(frame))
}

/// A segment in 3-D, with its style.
struct Seg {
    a: Vector3<f64>,
    b: Vector3<f64>,
    style: Style,
}

/// A labelled point in 3-D.
struct Mark {
    p: Vector3<f64>,
    label: String,
}

/// Everything drawn of one design.
struct Picture {
    segs: Vec<Seg>,
    /// Segments only the front / side view shows (constructions).
    front: Vec<Seg>,
    side: Vec<Seg>,
    front_marks: Vec<Mark>,
    side_marks: Vec<Mark>,
    /// Points that bound the views (the mechanism and the wheel).
    extent: Vec<Vector3<f64>>,
    notes: Vec<String>,
    /// The frame of the coordinates (where each view is seen from).
    frame: crate::conventions::Frame,
}

fn seg(a: Vector3<f64>, b: Vector3<f64>, style: Style) -> Seg {
    Seg { a, b, style }
}

/// A line from `p` through `q`, extended `over` beyond q (or toward
/// `dir` for `FAR_LINE_MM` when q is at infinity).
fn ray(p: Vector3<f64>, q: Option<Vector3<f64>>, dir: Vector3<f64>) -> Seg {
    let b = match q {
        Some(q) => q + (q - p) * 0.05,
        None => p + dir.normalize() * FAR_LINE_MM,
    };
    seg(p, b, Style::Construction)
}

fn picture(posed: &Posed) -> Picture {
    let (geo, st, row) = (&posed.geometry, &posed.state, &posed.row);
    let pl = st.placement(geo);
    let ax = geo.axes();
    let w = pl.wheel_centre();
    let mut segs = mechanism_segments(geo, &pl, row);
    segs.extend(wheel_rim(
        geo,
        st.pose().direction(&geo.design().spin_axis),
        w,
    ));
    let n = Vector3::new(
        row[Metric::ContactPointX],
        row[Metric::ContactPointY],
        row[Metric::ContactPointZ],
    );
    let mut extent: Vec<Vector3<f64>> = segs.iter().flat_map(|s| [s.a, s.b]).collect();
    // The front view reaches the centre plane, where the roll centre is.
    let l = geo.frame().left();
    let rc = n - l * n.dot(&l) + ax.up * row[Metric::RollCentreHeight];
    extent.push(rc);
    let mut notes = Vec::new();
    let (front, front_marks) = front_view(geo, &pl, row, n, rc, &mut notes);
    // Side view.
    if let Some([lo, hi]) = geo.steering_axis() {
        let (p, q) = (pl.point(lo), pl.point(hi));
        let k = (q - p).normalize();
        let t_road = (n - p).dot(&ax.up) / k.dot(&ax.up);
        segs.push(seg(p + k * t_road, q + k * 40.0, Style::Axis));
    }
    let (side, side_marks) = side_view(geo, row, n, w, &mut notes);
    Picture {
        frame: geo.frame(),
        segs,
        front,
        side,
        front_marks,
        side_marks,
        extent,
        notes,
    }
}

/// The mechanism's lines at a pose: links and arms, the knuckle, the
/// strut, rockers, pushrods, the anti-roll bar, the heave spring, the
/// half-shaft, the rack and the spring.
fn mechanism_segments(geo: &Geometry, pl: &Placement<f64>, row: &MetricRow) -> Vec<Seg> {
    let mut segs = Vec::new();
    let arm_rods: Vec<usize> = geo.arms().iter().flat_map(|a| a.rods).collect();
    for (i, r) in geo.rods().iter().enumerate() {
        let style = if arm_rods.contains(&i) {
            Style::Arm
        } else {
            Style::Link
        };
        segs.push(seg(pl.point(r.chassis), pl.point(r.knuckle), style));
    }
    let w = pl.wheel_centre();
    for (i, p) in geo.points().iter().enumerate() {
        if p.role == Role::Knuckle && p.joint {
            segs.push(seg(
                w,
                pl.point(crate::geometry::PointId(i)),
                Style::Knuckle,
            ));
        }
    }
    if let Some(s) = geo.strut() {
        segs.push(seg(pl.point(s.bottom), pl.point(s.top), Style::Strut));
    }
    for r in geo.rockers() {
        // The rocker plate: its pivot to each of its points, and round them;
        // its hinge axis between its two axis points.
        let pivot = pl.point(r.axis[0]);
        let pts: Vec<Vector3<f64>> = r.points.iter().map(|p| pl.point(*p)).collect();
        for (k, p) in pts.iter().enumerate() {
            segs.push(seg(pivot, *p, Style::Arm));
            if k > 0 {
                segs.push(seg(pts[k - 1], *p, Style::Arm));
            }
        }
        segs.push(seg(pivot, pl.point(r.axis[1]), Style::Construction));
    }
    for p in geo
        .pushrods()
        .iter()
        .chain(geo.anti_roll_bar().map(|b| b.1))
    {
        segs.push(seg(pl.point(p.outer), pl.point(p.rocker), Style::Link));
    }
    if let (Some((lever, _, _)), Some(t)) = (geo.anti_roll_bar(), geo.t_bar()) {
        // A T-bar: its shaft (pitched with the lever), and the lever from
        // the shaft to this side's end.
        let on = |id: crate::geometry::PointId| lever_point(pl, lever.body, id);
        let (s0, s1) = (on(t.shaft[0]), on(t.shaft[1]));
        segs.push(seg(s0, s1, Style::Rack));
        segs.push(seg(
            pl.point(lever.axis[0]),
            pl.point(lever.axis[1]),
            Style::Construction,
        ));
        let b = (s1 - s0).normalize();
        for p in lever.points.iter().filter(|p| !t.shaft.contains(p)) {
            let q = pl.point(*p);
            segs.push(seg(s0 + b * b.dot(&(q - s0)), q, Style::Arm));
        }
    } else if let Some((arm, _, _)) = geo.anti_roll_bar() {
        // The bar's arm, and the bar along its axis to the centre plane.
        let bearing = pl.point(arm.axis[0]);
        for p in &arm.points {
            segs.push(seg(bearing, pl.point(*p), Style::Arm));
        }
        let l = geo.frame().left();
        segs.push(seg(bearing, bearing - l * bearing.dot(&l), Style::Rack));
    }
    if let Some(h) = geo.heave_spring() {
        // This corner's half of the third spring: to its middle, between
        // this rocker's point and the mirror image of the other.
        let p = pl.point(h.point);
        match h.seat {
            // A T-bar's: from its shaft to its seat.
            Some(seat) => segs.push(seg(p, pl.point(seat), Style::Spring)),
            None => {
                let mq = crate::conventions::mirror(&pl.point(h.other));
                segs.push(seg(p, (p + mq) * 0.5, Style::Spring));
            }
        }
    }
    if let Some(d) = geo.driveshaft() {
        segs.push(seg(pl.point(d.inboard), pl.point(d.outboard), Style::Strut));
    }
    if let Some(steer) = geo.rack() {
        for id in &steer.points {
            let p = pl.point(*id);
            // The rack bar toward the centre plane.
            let l = geo.frame().left();
            segs.push(seg(p, p - l * p.dot(&l), Style::Rack));
        }
    }
    if let Some(sp) = geo.spring() {
        let lower = Vector3::new(
            row[Metric::SpringPointX],
            row[Metric::SpringPointY],
            row[Metric::SpringPointZ],
        );
        if let Some(seat) = sp.seat() {
            segs.push(seg(lower, pl.point(seat), Style::Spring));
        }
    }
    segs
}

/// Where the point `id` (design position) is on body `body`'s pose.
fn lever_point(
    pl: &crate::mechanism::Placement<f64>,
    body: usize,
    id: crate::geometry::PointId,
) -> Vector3<f64> {
    pl.on_body(body, &pl.design.points[id.index()])
}

/// The wheel's rim: a circle of the wheel radius about the wheel centre
/// `w`, normal to the spin axis `a` at the pose.
fn wheel_rim(geo: &Geometry, a: Vector3<f64>, w: Vector3<f64>) -> Vec<Seg> {
    let ax = geo.axes();
    let r = geo.wheel().radius;
    let (e1, e2) = {
        let t = if a.dot(&ax.up).abs() < 0.9 {
            ax.up
        } else {
            ax.forward
        };
        let e1 = (t - a * a.dot(&t)).normalize();
        (e1, a.cross(&e1))
    };
    let rim: Vec<Vector3<f64>> = (0..=72)
        .map(|k| {
            let t = k as f64 * std::f64::consts::TAU / 72.0;
            w + (e1 * t.cos() + e2 * t.sin()) * r
        })
        .collect();
    (0..72)
        .map(|k| seg(rim[k], rim[k + 1], Style::Wheel))
        .collect()
}

/// The front view's constructions: the roll centre's line from the contact
/// point `n` to `rc`, the instant centre and the arms' lines to it.
fn front_view(
    geo: &Geometry,
    pl: &Placement<f64>,
    row: &MetricRow,
    n: Vector3<f64>,
    rc: Vector3<f64>,
    notes: &mut Vec<String>,
) -> (Vec<Seg>, Vec<Mark>) {
    let ax = geo.axes();
    let (mut front, mut front_marks) = (Vec::new(), Vec::new());
    let fvic = (!row[Metric::FvicY].is_nan()).then(|| {
        // The centre lies in the front-view plane through the contact point.
        let mut p = n;
        p[1] = row[Metric::FvicY];
        p[2] = row[Metric::FvicZ];
        p
    });
    let toward_rc = rc - n;
    front.push(ray(n, Some(rc), toward_rc));
    if let Some(ic) = fvic {
        if (ic - n).norm() > toward_rc.norm() {
            front.push(ray(n, Some(ic), ic - n));
        }
        front_marks.push(Mark {
            p: ic,
            label: "IC".into(),
        });
    } else {
        notes.push("front-view instant centre at infinity".into());
    }
    front_marks.push(Mark {
        p: rc,
        label: "RC".into(),
    });
    for arm in geo.arms() {
        let mid = (pl.point(arm.pivots[0]) + pl.point(arm.pivots[1])) * 0.5;
        let o = pl.point(arm.outer);
        front.push(match fvic {
            Some(ic) => seg(mid, ic, Style::Construction),
            None => ray(mid, None, o - mid),
        });
    }
    if let Some(s) = geo.strut() {
        let top = pl.point(s.top);
        let d = top - pl.point(s.bottom);
        // In the front view the instant centre lies on the strut's normal
        // through the top mount.
        let normal = ax.forward.cross(&d);
        front.push(match fvic {
            Some(ic) => seg(top, ic, Style::Construction),
            None => ray(top, None, -normal * normal.dot(&ax.outward).signum()),
        });
    }
    (front, front_marks)
}

/// The side view's constructions: the side-view instant centre and the
/// anti line from the brake's reaction point (the contact point `n` or
/// the wheel centre `w`) through it.
fn side_view(
    geo: &Geometry,
    row: &MetricRow,
    n: Vector3<f64>,
    w: Vector3<f64>,
    notes: &mut Vec<String>,
) -> (Vec<Seg>, Vec<Mark>) {
    let ax = geo.axes();
    let (mut side, mut side_marks) = (Vec::new(), Vec::new());
    let svic = (!row[Metric::SvicX].is_nan()).then(|| {
        let mut p = n;
        p[0] = row[Metric::SvicX];
        p[2] = row[Metric::SvicZ];
        p
    });
    match svic {
        Some(ic) => side_marks.push(Mark {
            p: ic,
            label: "SVIC".into(),
        }),
        None => notes.push("side-view instant centre at infinity".into()),
    }
    if let Some(v) = geo.vehicle() {
        let from = match v.brakes {
            Mounting::Outboard => n,
            Mounting::Inboard => w,
        };
        let slope = row[Metric::SvsaAngle].to_radians().tan();
        let dir = ax.forward + ax.up * slope;
        side.push(ray(from, svic, dir));
    }
    (side, side_marks)
}

/// `c` blended 40 % toward white.
fn lighter(c: RGBColor) -> RGBColor {
    let f = |v: u8| v + ((255 - v) as f64 * 0.4) as u8;
    RGBColor(f(c.0), f(c.1), f(c.2))
}

/// A view: which frame coordinates go across and up.
#[derive(Clone, Copy)]
enum View {
    Front,
    Side,
    Top,
}

impl View {
    fn project(self, p: &Vector3<f64>) -> Vector2<f64> {
        match self {
            View::Front => Vector2::new(p.y, p.z),
            View::Side => Vector2::new(p.x, p.z),
            View::Top => Vector2::new(p.x, p.y),
        }
    }
    /// The view's title with where it is seen from.
    fn title(self, frame: crate::conventions::Frame) -> String {
        let name = match self {
            View::Front => "Front",
            View::Side => "Side",
            View::Top => "Top",
        };
        format!("{name} view (design), {}", self.seen_from(frame))
    }
    /// Where the view is seen from: the picture's horizontal axis is the
    /// frame's y (front), x (side) or x (top), up is z (front, side) or y
    /// (top), so the viewpoint follows from the frame's forward and left.
    fn seen_from(self, frame: crate::conventions::Frame) -> &'static str {
        match self {
            View::Front if frame.left().y > 0.0 => "from ahead, looking rearward",
            View::Front => "from behind, looking forward",
            View::Side if frame.forward().x > 0.0 => "from the right, front to the right",
            View::Side => "from the left, front to the left",
            View::Top => "from above",
        }
    }
    fn file(self) -> &'static str {
        match self {
            View::Front => "front_view.svg",
            View::Side => "side_view.svg",
            View::Top => "top_view.svg",
        }
    }
    fn axes(self) -> (&'static str, &'static str) {
        match self {
            View::Front => ("y (mm)", "z (mm)"),
            View::Side => ("x (mm)", "z (mm)"),
            View::Top => ("x (mm)", "y (mm)"),
        }
    }
}

/// Ranges with the same mm per pixel on both axes for a plotting area of
/// `px` pixels, covering `lo..hi` (and centred on it).
pub fn equal_scale(lo: Vector2<f64>, hi: Vector2<f64>, px: (u32, u32)) -> ((f64, f64), (f64, f64)) {
    let span = (hi - lo).map(|s| s.max(1.0)) * 1.15;
    let (w, h) = (px.0.max(1) as f64, px.1.max(1) as f64);
    let scale = (span.x / w).max(span.y / h);
    let c = (lo + hi) * 0.5;
    let (hw, hh) = (scale * w * 0.5, scale * h * 0.5);
    ((c.x - hw, c.x + hw), (c.y - hh, c.y + hh))
}

/// Clips the segment a–b to the rectangle (Liang–Barsky); `None` if outside.
fn clip(
    a: Vector2<f64>,
    b: Vector2<f64>,
    x: (f64, f64),
    y: (f64, f64),
) -> Option<(Vector2<f64>, Vector2<f64>)> {
    let d = b - a;
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-d.x, a.x - x.0),
        (d.x, x.1 - a.x),
        (-d.y, a.y - y.0),
        (d.y, y.1 - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then(|| (a + d * t0, a + d * t1))
}

/// The move of every joint of `b` that is not where `a` has it: (name,
/// position in b, label).
fn moved(a: &Geometry, b: &Geometry) -> Vec<(Vector3<f64>, String)> {
    let mut out = Vec::new();
    for p in b.points() {
        let (Some(ib), Some(ia)) = (b.point_id(&p.name), a.point_id(&p.name)) else {
            continue;
        };
        let d = b.point(ib) - a.point(ia);
        if d.norm() > 1e-9 {
            let parts: Vec<String> = ["x", "y", "z"]
                .iter()
                .enumerate()
                .filter(|(k, _)| d[*k].abs() > 1e-9)
                .map(|(k, n)| format!("{n} {:+.2}", d[k]))
                .collect();
            out.push((b.point(ib), format!("{}: {} mm", p.name, parts.join(", "))));
        }
    }
    out
}

type Chart2<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The chart of a view on `area` with these ranges.
fn build<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, plotters::coord::Shift>,
    title: &str,
    x: (f64, f64),
    y: (f64, f64),
) -> Result<Chart2<'a, 'b>, DrawingAreaErrorKind<std::io::Error>> {
    ChartBuilder::on(area)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
}

fn draw_view(
    view: View,
    sets: &[(String, Picture)],
    moves: &[(Vector3<f64>, String)],
    joints: &[(Vector3<f64>, String)],
    packaging: &[PackagingMark],
) -> Result<String, PlotError> {
    let file = view.file();
    let e = |m: String| PlotError {
        file: file.to_string(),
        message: m,
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
        let (plot, side) = root.split_horizontally(SIZE.0 - LEGEND_PX);
        let pts: Vec<Vector2<f64>> = sets
            .iter()
            .flat_map(|(_, p)| p.extent.iter().map(|q| view.project(q)))
            .collect();
        let lo = pts
            .iter()
            .fold(Vector2::repeat(f64::INFINITY), |m, p| m.inf(p));
        let hi = pts
            .iter()
            .fold(Vector2::repeat(f64::NEG_INFINITY), |m, p| m.sup(p));
        let title = &match sets.first() {
            Some((_, p)) => view.title(p.frame),
            None => String::new(),
        };
        // The plotting area's size in pixels, measured on a scratch canvas.
        let px = {
            let mut scratch = String::new();
            let r = SVGBackend::with_string(&mut scratch, SIZE).into_drawing_area();
            let (p, _) = r.split_horizontally(SIZE.0 - LEGEND_PX);
            let c = build(&p, title, (0.0, 1.0), (0.0, 1.0)).map_err(|x| e(x.to_string()))?;
            let (xr, yr) = c.plotting_area().get_pixel_range();
            ((xr.end - xr.start) as u32, (yr.end - yr.start) as u32)
        };
        let (xr, yr) = equal_scale(lo, hi, px);
        let mut chart = build(&plot, title, xr, yr).map_err(|x| e(x.to_string()))?;
        let (xl, yl) = view.axes();
        chart
            .configure_mesh()
            .x_desc(xl)
            .y_desc(yl)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .light_line_style(RGBColor(240, 240, 240))
            .draw()
            .map_err(|x| e(x.to_string()))?;
        // Every drawn line in pixels, for the label placer to keep off.
        let mut drawn: Vec<PixelSeg> = Vec::new();
        let mut line = |a: &Vector3<f64>,
                        b: &Vector3<f64>,
                        colour: RGBColor,
                        style: Style|
         -> Result<(), PlotError> {
            let Some((p, q)) = clip(view.project(a), view.project(b), xr, yr) else {
                return Ok(());
            };
            drawn.push((
                chart.backend_coord(&(p.x, p.y)),
                chart.backend_coord(&(q.x, q.y)),
                style.width(),
            ));
            let st = colour.stroke_width(style.width());
            let pts = vec![(p.x, p.y), (q.x, q.y)];
            if style.dashed() {
                chart
                    .draw_series(DashedLineSeries::new(pts, 7, 5, st))
                    .map_err(|x| e(x.to_string()))?;
            } else {
                chart
                    .draw_series(LineSeries::new(pts, st))
                    .map_err(|x| e(x.to_string()))?;
            }
            Ok(())
        };
        let grey = RGBColor(120, 120, 120);
        // The road line (of the first design) across the view.
        if !matches!(view, View::Top) {
            if let Some((_, p)) = sets.first() {
                let z = p.extent.iter().fold(f64::INFINITY, |m, q| m.min(q.z));
                let (a, b) = match view {
                    View::Front => (Vector3::new(0.0, xr.0, z), Vector3::new(0.0, xr.1, z)),
                    _ => (Vector3::new(xr.0, 0.0, z), Vector3::new(xr.1, 0.0, z)),
                };
                line(&a, &b, grey, Style::Road)?;
            }
        }
        for (i, (_, p)) in sets.iter().enumerate() {
            let c = COLOURS[i % COLOURS.len()];
            for s in &p.segs {
                let colour = if s.style == Style::Knuckle || s.style == Style::Wheel {
                    lighter(c)
                } else {
                    c
                };
                line(&s.a, &s.b, colour, s.style)?;
            }
            let extra = match view {
                View::Front => &p.front,
                View::Side => &p.side,
                View::Top => &p.segs[..0],
            };
            for s in extra {
                line(&s.a, &s.b, c, s.style)?;
            }
        }
        // (point in pixels, text, font size, colour) of every label.
        let mut labels: Vec<Label> = Vec::new();
        // Packaging limits, each labelled at the far end of its first line.
        let vi = view.index();
        let mut packaged = Vec::new();
        for m in packaging {
            for (a, b) in &m.segs[vi] {
                line(a, b, PACKAGING, Style::Construction)?;
            }
            if let Some((_, b)) = m.segs[vi].first() {
                packaged.push((view.project(b), &m.label));
            }
        }
        // On the plot a short tag (P1, P2, …), the limit itself in the legend.
        for (i, (q, _)) in packaged.iter().enumerate() {
            if q.x >= xr.0 && q.x <= xr.1 && q.y >= yr.0 && q.y <= yr.1 {
                labels.push((
                    chart.backend_coord(&(q.x, q.y)),
                    format!("P{}", i + 1),
                    11,
                    PACKAGING,
                ));
            }
        }
        let off_view = draw_points(&mut chart, view, sets, moves, joints, (xr, yr), &mut labels)
            .map_err(|x| e(x.to_string()))?;
        let (fx, fy) = chart.plotting_area().get_pixel_range();
        let frame = (fx.start, fy.start, fx.end, fy.end);
        draw_labels(&root, &labels, frame, drawn).map_err(|x| e(x.to_string()))?;
        let scale = (xr.1 - xr.0) / px.0.max(1) as f64;
        let shown = Shown {
            moves: !moves.is_empty(),
            joints: !joints.is_empty(),
            packaged: packaged.iter().map(|(_, l)| l.as_str()).collect(),
            scale,
            off_view,
        };
        draw_legend(&side, view, sets, &shown).map_err(|x| e(x.to_string()))?;
        root.present().map_err(|x| e(x.to_string()))?;
    }
    Ok(svg)
}

/// A view's label: its point in pixels, text, font size and colour.
type Label = ((i32, i32), String, u32, RGBColor);

/// Draws each design's construction marks (IC, RC, SVIC: a cross; a mark
/// outside the view is not drawn but returned, with where it is), the
/// moved joints (a circle) and every joint (a dot), and collects their
/// labels.
fn draw_points(
    chart: &mut Chart2,
    view: View,
    sets: &[(String, Picture)],
    moves: &[(Vector3<f64>, String)],
    joints: &[(Vector3<f64>, String)],
    (xr, yr): ((f64, f64), (f64, f64)),
    labels: &mut Vec<Label>,
) -> Result<Vec<String>, DrawingAreaErrorKind<std::io::Error>> {
    let mut off_view = Vec::new();
    for (i, (label, p)) in sets.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        let marks = match view {
            View::Front => &p.front_marks,
            View::Side => &p.side_marks,
            View::Top => &p.side_marks[..0],
        };
        for m in marks {
            let q = view.project(&m.p);
            if q.x < xr.0 || q.x > xr.1 || q.y < yr.0 || q.y > yr.1 {
                let (a, b) = view.axes();
                let who = if sets.len() > 1 {
                    format!("{label}: ")
                } else {
                    String::new()
                };
                off_view.push(format!(
                    "  {who}{}: {} {:.0}, {} {:.0}",
                    m.label,
                    &a[..1],
                    q.x,
                    &b[..1],
                    q.y
                ));
                continue;
            }
            chart.draw_series(std::iter::once(
                EmptyElement::at((q.x, q.y)) + Cross::new((0, 0), 6, c.stroke_width(2)),
            ))?;
            labels.push((chart.backend_coord(&(q.x, q.y)), m.label.clone(), 14, c));
        }
    }
    let last = COLOURS[(sets.len().max(1) - 1) % COLOURS.len()];
    for (p, label) in moves {
        let q = view.project(p);
        chart.draw_series(std::iter::once(
            EmptyElement::at((q.x, q.y)) + Circle::new((0, 0), 7, last.stroke_width(2)),
        ))?;
        labels.push((chart.backend_coord(&(q.x, q.y)), label.clone(), 12, BLACK));
    }
    let dark = RGBColor(80, 80, 80);
    for (p, name) in joints {
        let q = view.project(p);
        if q.x < xr.0 || q.x > xr.1 || q.y < yr.0 || q.y > yr.1 {
            continue;
        }
        chart.draw_series(std::iter::once(Circle::new((q.x, q.y), 3, dark.filled())))?;
        labels.push((chart.backend_coord(&(q.x, q.y)), name.clone(), 11, dark));
    }
    Ok(off_view)
}

/// The drawing area of one view's picture or its legend.
type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// Draws every label (pixel point, text, font size, colour) where it
/// overlaps no other label and no marked point, covers as little of the
/// `drawn` lines as it can and stays inside `frame` ([`place_label`]); a
/// label moved off its first place gets a grey leader line to its point,
/// which the labels placed after it keep off too.
fn draw_labels(
    root: &Area,
    labels: &[Label],
    frame: (i32, i32, i32, i32),
    mut drawn: Vec<PixelSeg>,
) -> Result<(), DrawingAreaErrorKind<std::io::Error>> {
    let anchors: Vec<(i32, i32)> = labels.iter().map(|l| l.0).collect();
    let mut placed = Vec::new();
    for ((x, y), text, size, colour) in labels {
        let p = place_label((*x, *y), text, *size, frame, &anchors, &placed, &drawn);
        if p.leader {
            drawn.push(((*x, *y), p.leader_to, 1));
            root.draw(&PathElement::new(
                vec![(*x, *y), (p.leader_to.0, p.leader_to.1)],
                RGBColor(150, 150, 150).stroke_width(1),
            ))?;
        }
        root.draw(&Text::new(
            text.clone(),
            (p.rect.0, p.rect.1),
            ("sans-serif", *size).into_font().color(colour),
        ))?;
        placed.push(p.rect);
    }
    Ok(())
}

/// What a view's legend lists beyond its designs and the line key.
struct Shown<'a> {
    /// Moved joints are circled; joints are marked and named.
    moves: bool,
    joints: bool,
    /// The packaging limits, tagged P1, P2, … on the plot.
    packaged: Vec<&'a str>,
    /// mm per pixel, both axes.
    scale: f64,
    /// Marks outside the view, with where they are.
    off_view: Vec<String>,
}

/// Draws a view's legend: each design's colour, the line key, the marks
/// and limits shown, the scale and the notes; each entry wrapped to the
/// legend's width, 20 px a line.
fn draw_legend(
    side: &Area,
    view: View,
    sets: &[(String, Picture)],
    shown: &Shown,
) -> Result<(), DrawingAreaErrorKind<std::io::Error>> {
    let grey = RGBColor(120, 120, 120);
    let mut y = 36;
    let text = |s: &str, col: RGBColor, y: &mut i32| {
        for l in wrap(s, LEGEND_FONT, LEGEND_TEXT_WIDTH) {
            side.draw(&Text::new(
                l,
                (LEGEND_TEXT_X, *y - 7),
                ("sans-serif", LEGEND_FONT).into_font().color(&col),
            ))?;
            *y += 20;
        }
        Ok(())
    };
    for (i, (label, _)) in sets.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        side.draw(&PathElement::new(vec![(8, y), (32, y)], c.stroke_width(3)))?;
        text(label, BLACK, &mut y)?;
        y += 2;
    }
    for s in [
        "thick: arm, rocker, strut, rack",
        "thin: link, knuckle, wheel",
        "dashed: construction,",
        "  steering axis, spring",
        "grey: road",
    ] {
        text(s, BLACK, &mut y)?;
    }
    if shown.moves {
        text("○ moved joint (move in mm)", BLACK, &mut y)?;
    }
    if shown.joints {
        text("● joint (design), named", BLACK, &mut y)?;
    }
    if !shown.packaged.is_empty() {
        text("magenta dashed: packaging limit", PACKAGING, &mut y)?;
        for (i, label) in shown.packaged.iter().enumerate() {
            text(&format!("  P{}: {label}", i + 1), PACKAGING, &mut y)?;
        }
    }
    let construction: &[&str] = match view {
        View::Front => &["IC: front-view instant centre", "RC: roll centre (Eq. 18)"],
        View::Side => &[
            "SVIC: side-view instant centre",
            "dashed from the contact point:",
            "  anti-geometry reaction line",
        ],
        View::Top => &[],
    };
    for s in construction {
        text(s, BLACK, &mut y)?;
    }
    text(
        &format!("scale {:.2} mm/px, both axes", shown.scale),
        grey,
        &mut y,
    )?;
    let notes: Vec<&String> = match view {
        View::Front | View::Side => sets.iter().flat_map(|(_, p)| p.notes.iter()).collect(),
        View::Top => Vec::new(),
    };
    let off = (!shown.off_view.is_empty()).then_some("outside the view:");
    for n in notes
        .into_iter()
        .map(String::as_str)
        .chain(off)
        .chain(shown.off_view.iter().map(String::as_str))
    {
        text(n, grey, &mut y)?;
    }
    Ok(())
}

/// The legend's font size and where its text starts (pixels from the
/// legend's left edge; the swatch of a design's colour is left of it).
const LEGEND_FONT: u32 = 13;
const LEGEND_TEXT_X: i32 = 38;
/// The width a legend line may take, pixels (4 px short of the edge).
const LEGEND_TEXT_WIDTH: i32 = LEGEND_PX as i32 - LEGEND_TEXT_X - 4;

/// `text` broken at spaces into lines no wider than `width` px at `size`
/// ([`label_size`]); a word wider than a line is broken where it must.
/// Continuation lines are indented two spaces more than the first.
fn wrap(text: &str, size: u32, width: i32) -> Vec<String> {
    let lead = text.len() - text.trim_start().len();
    let indent = " ".repeat(lead + 2);
    let fits = |s: &str| label_size(s, size).0 <= width;
    let mut lines = Vec::new();
    let mut line = text[..lead].to_string();
    let mut empty = true; // nothing but indentation on the line yet
    for word in text[lead..].split(' ') {
        if !empty && !fits(&format!("{line} {word}")) {
            lines.push(std::mem::replace(&mut line, indent.clone()));
            empty = true;
        }
        if !empty {
            line.push(' ');
        }
        for c in word.chars() {
            if !fits(&format!("{line}{c}")) && !line.trim().is_empty() {
                lines.push(std::mem::replace(&mut line, indent.clone()));
            }
            line.push(c);
        }
        empty = false;
    }
    lines.push(line);
    lines
}

/// A label's place: its box (left, top, right, bottom, pixels) and whether
/// it needs a leader line to its point (and where that line ends).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Placed {
    rect: (i32, i32, i32, i32),
    leader: bool,
    leader_to: (i32, i32),
}

/// plotters writes a font of size s as an SVG `font-size` of s / 1.24.
const SVG_FONT_SCALE: f64 = 1.24;

/// The box a label of `text` at `size` px takes: 0.6 em per character of
/// the font the SVG is given (wide enough for DejaVu Sans, the widest
/// common sans-serif), one `size` and 2 px high. A box much wider than the
/// text would put a label left of its point far from it.
fn label_size(text: &str, size: u32) -> (i32, i32) {
    let em = f64::from(size) / SVG_FONT_SCALE;
    let w = (0.6 * em * text.chars().count() as f64).ceil() as i32;
    (w, size as i32 + 2)
}

fn overlaps(a: (i32, i32, i32, i32), b: (i32, i32, i32, i32)) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// A drawn line in pixels: its two ends and its stroke width.
type PixelSeg = ((i32, i32), (i32, i32), u32);

/// How much of `lines` runs through the box `r` (left, top, right,
/// bottom): the summed length of their parts inside it times their stroke
/// width, whole pixels. A label laid along a link covers more of it than
/// one a link crosses, and a thick arm more than a thin link.
fn covered(r: (i32, i32, i32, i32), lines: &[PixelSeg]) -> i64 {
    let f = |p: (i32, i32)| Vector2::new(f64::from(p.0), f64::from(p.1));
    let (x, y) = (
        (f64::from(r.0), f64::from(r.2)),
        (f64::from(r.1), f64::from(r.3)),
    );
    let ink: f64 = lines
        .iter()
        .filter_map(|(a, b, w)| clip(f(*a), f(*b), x, y).map(|s| (s, *w)))
        .map(|((p, q), w)| (q - p).norm() * f64::from(w))
        .sum();
    ink.round() as i64
}

/// Rings of places a label is tried at about its point, 10 px apart.
const RINGS: i32 = 8;

/// Places a label near its point `at`. The places tried, in order: below
/// right, above right, below left, above left, above, below, right and left
/// of the point, above and below ending at it and starting at it; then the
/// same twice, three times … [`RINGS`] times as far.
/// The place taken is the first that lies inside `frame`, overlaps no placed
/// label and no marked point (a 16 px square about each) and covers the
/// least of the drawn `lines` ([`covered`]); where no place is free, the
/// first inside the frame covering the least. The first place needs no leader line; any
/// other gets one.
fn place_label(
    at: (i32, i32),
    text: &str,
    size: u32,
    frame: (i32, i32, i32, i32),
    points: &[(i32, i32)],
    placed: &[(i32, i32, i32, i32)],
    lines: &[PixelSeg],
) -> Placed {
    let (w, h) = label_size(text, size);
    let mut candidates = Vec::new();
    for k in 1..=RINGS {
        let d = 10 * k;
        for (dx, dy) in [
            (d, 4),
            (d, -h - 4),
            (-w - d, 4),
            (-w - d, -h - 4),
            (-w / 2, -h - d),
            (-w / 2, d),
            (d + 4, -h / 2),
            (-w - d - 4, -h / 2),
            (-w + 8, -h - d),
            (-w + 8, d),
            (-8, -h - d),
            (-8, d),
        ] {
            candidates.push((at.0 + dx, at.1 + dy));
        }
    }
    let rect = |(x, y): (i32, i32)| (x, y, x + w, y + h);
    let inside = |r: (i32, i32, i32, i32)| {
        r.0 >= frame.0 && r.1 >= frame.1 && r.2 <= frame.2 && r.3 <= frame.3
    };
    let free = |r: (i32, i32, i32, i32)| {
        placed.iter().all(|p| !overlaps(r, *p))
            && points
                .iter()
                .all(|p| !overlaps(r, (p.0 - 8, p.1 - 8, p.0 + 8, p.1 + 8)))
    };
    // Lexicographic: outside the frame, not free, line covered, order.
    let chosen = candidates
        .iter()
        .enumerate()
        .min_by_key(|(i, c)| {
            let r = rect(**c);
            (!inside(r), !free(r), covered(r, lines), *i)
        })
        .map_or(0, |(i, _)| i);
    let r = rect(candidates[chosen]);
    // The leader ends at the box's nearest point.
    let to = (at.0.clamp(r.0, r.2), at.1.clamp(r.1, r.3));
    Placed {
        rect: r,
        leader: chosen != 0,
        leader_to: to,
    }
}

/// Half the length of a drawn packaging limit line, mm.
const PACKAGING_SPAN_MM: f64 = 60.0;
/// A drawn articulation cone's length: this fraction of its link.
const CONE_FRACTION: f64 = 0.5;
/// Chords of a drawn articulation cone's rim.
const CONE_RIM_CHORDS: usize = 32;
/// Packaging limits' colour (magenta, apart from the designs' colours).
const PACKAGING: RGBColor = RGBColor(200, 0, 160);

/// A study's packaging limit as the views draw it: the 3-D segments it
/// draws in the front, side and top views, and its label (the constraint's
/// name and limit, as the summaries write them).
#[derive(Debug, Clone, PartialEq)]
pub struct PackagingMark {
    pub label: String,
    /// Per view (front, side, top): segments (a, b), mm.
    pub segs: [Vec<(Vector3<f64>, Vector3<f64>)>; 3],
}

const VIEWS: [View; 3] = [View::Front, View::Side, View::Top];

impl View {
    /// Its place in [`VIEWS`] (and in a packaging mark's `segs`).
    fn index(self) -> usize {
        match self {
            View::Front => 0,
            View::Side => 1,
            View::Top => 2,
        }
    }

    /// The frame axes across and up, and the depth axis.
    fn axis_indices(self) -> (usize, usize, usize) {
        match self {
            View::Front => (1, 2, 0),
            View::Side => (0, 2, 1),
            View::Top => (0, 1, 2),
        }
    }
}

/// The packaging limits of `constraints` about `geo` (the design the
/// views draw last):
/// * a point's coordinate limit (`point`): a line at the limit through the
///   point, in the two views that show that axis;
/// * a plane limit (`plane`, n·(p − q) ≥ min or ≤ max): the trace of the
///   limit plane at the point's depth, in every view it is not face-on to;
/// * an articulation limit (`articulation`, ≤ max): the cone of half-angle
///   max about the stud axis at the joint, drawn by its axis, its rim (the
///   generators CONE_FRACTION of the link long) and its two outline
///   generators (those whose tangent plane contains the view direction:
///   exact in orthographic projection; none when the view looks into the
///   cone, whose outline is then the rim).
pub fn packaging_marks(
    constraints: &[crate::optimise::Constraint],
    geo: &Geometry,
) -> Vec<PackagingMark> {
    use crate::optimise::measures::{Articulation, PlaneDistance, PointCoordinate, StudyMetric};
    let mut out = Vec::new();
    let limits = |c: &crate::optimise::Constraint| {
        [(c.min, "≥"), (c.max, "≤")]
            .into_iter()
            .filter_map(|(v, op)| v.filter(|v| v.is_finite()).map(|v| (v, op)))
            .collect::<Vec<_>>()
    };
    for c in constraints {
        let name = c.metric.name();
        match &c.metric {
            StudyMetric::Point(PointCoordinate { coordinate, .. }) => {
                let p = geo.point(coordinate.point);
                let k = coordinate.axis.index();
                for (v, op) in limits(c) {
                    let segs = VIEWS.map(|view| {
                        let (i, j, _) = view.axis_indices();
                        let along = match (i == k, j == k) {
                            (true, _) => j,
                            (_, true) => i,
                            _ => return Vec::new(),
                        };
                        let mut a = p;
                        a[k] = v;
                        let mut b = a;
                        a[along] -= PACKAGING_SPAN_MM;
                        b[along] += PACKAGING_SPAN_MM;
                        vec![(a, b)]
                    });
                    out.push(PackagingMark {
                        label: format!("{name} {op} {} mm", crate::conventions::short(v)),
                        segs,
                    });
                }
            }
            StudyMetric::Plane(PlaneDistance {
                point,
                normal,
                through,
                ..
            }) => {
                let p = geo.point(*point);
                let n = Vector3::from(*normal);
                let q = Vector3::from(*through);
                for (v, op) in limits(c) {
                    // The limit plane: n·x = n·q + v (n is a unit vector).
                    let level = n.dot(&q) + v;
                    let segs = VIEWS.map(|view| {
                        let (i, j, k) = view.axis_indices();
                        let (ni, nj) = (n[i], n[j]);
                        let len = ni.hypot(nj);
                        if len < 1e-9 {
                            return Vec::new();
                        }
                        // In the view plane at the point's depth: ni·x + nj·y = c.
                        let c2 = level - n[k] * p[k];
                        let off = (ni * p[i] + nj * p[j] - c2) / len;
                        let mut foot = p;
                        foot[i] -= off * ni / len;
                        foot[j] -= off * nj / len;
                        let mut t = Vector3::zeros();
                        t[i] = -nj / len;
                        t[j] = ni / len;
                        vec![(foot - PACKAGING_SPAN_MM * t, foot + PACKAGING_SPAN_MM * t)]
                    });
                    out.push(PackagingMark {
                        label: format!("{name} {op} {} mm", crate::conventions::short(v)),
                        segs,
                    });
                }
            }
            StudyMetric::Articulation(Articulation {
                rod,
                knuckle_end,
                axis,
                ..
            }) => {
                let Some(r) = geo.rods().get(*rod) else {
                    continue;
                };
                let Some(max) = c.max.filter(|m| m.is_finite() && *m > 0.0 && *m < 90.0) else {
                    continue;
                };
                let (pa, pb) = (geo.point(r.chassis), geo.point(r.knuckle));
                let apex = if *knuckle_end { pb } else { pa };
                let a = Vector3::from(*axis);
                let Some(a) = a.try_normalize(1e-12) else {
                    continue;
                };
                let h = CONE_FRACTION * (pa - pb).norm();
                let alpha = max.to_radians();
                let segs = VIEWS.map(|view| {
                    let (_, _, k) = view.axis_indices();
                    let mut d = Vector3::zeros();
                    d[k] = 1.0;
                    let mut segs = vec![(apex, apex + h * a)];
                    // u: the view direction's part across the axis (any
                    // direction across it when the view looks along it).
                    let across = d - a * a.dot(&d);
                    let s = across.norm();
                    let u = if s < 1e-12 {
                        a.cross(&Vector3::new(a.z, a.x, a.y)).normalize()
                    } else {
                        across / s
                    };
                    let w = a.cross(&u);
                    let generator = |cos_phi: f64, sin_phi: f64| {
                        apex + h * (alpha.cos() * a + alpha.sin() * (cos_phi * u + sin_phi * w))
                    };
                    // The rim, where the generators end.
                    let rim: Vec<Vector3<f64>> = (0..=CONE_RIM_CHORDS)
                        .map(|i| {
                            let phi = std::f64::consts::TAU * i as f64 / CONE_RIM_CHORDS as f64;
                            generator(phi.cos(), phi.sin())
                        })
                        .collect();
                    segs.extend(rim.windows(2).map(|p| (p[0], p[1])));
                    // The outline generators; none when the view looks into
                    // the cone (its outline is then the rim).
                    if s >= 1e-12 {
                        let cos_phi = alpha.tan() * a.dot(&d) / s;
                        if cos_phi.abs() <= 1.0 {
                            let sin_phi = (1.0 - cos_phi * cos_phi).sqrt();
                            for sign in [1.0, -1.0] {
                                segs.push((apex, generator(cos_phi, sign * sin_phi)));
                            }
                        }
                    }
                    segs
                });
                out.push(PackagingMark {
                    label: format!("{name} ≤ {}°", crate::conventions::short(max)),
                    segs,
                });
            }
            _ => {}
        }
    }
    out
}

/// The three views of the designs (the first is the baseline; joints moved
/// by the last are marked): (file, SVG).
pub fn mechanism_views(
    sets: &[&Posed],
    packaging: &[PackagingMark],
) -> Result<Vec<(String, String)>, ReportError> {
    let pics: Vec<(String, Picture)> = sets.iter().map(|d| (d.label.clone(), picture(d))).collect();
    let moves = match sets {
        [first, .., last] => moved(&first.geometry, &last.geometry),
        _ => Vec::new(),
    };
    // Every joint of the last design, named (a moved one by its move).
    let joints: Vec<(Vector3<f64>, String)> = sets
        .last()
        .map(|d| {
            let g = &d.geometry;
            g.points()
                .iter()
                .filter(|p| p.joint)
                .filter(|p| {
                    !moves
                        .iter()
                        .any(|(_, m)| m.starts_with(&format!("{}: ", p.name)))
                })
                .filter_map(|p| g.point_id(&p.name).map(|id| (g.point(id), p.name.clone())))
                .collect()
        })
        .unwrap_or_default();
    // The three views are independent: drawn on threads, kept in order.
    crate::study::parallel::map_ordered(&VIEWS, |&v| {
        Ok((
            v.file().to_string(),
            draw_view(v, &pics, &moves, &joints, packaging)?,
        ))
    })
    .into_iter()
    .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both axes get the same mm per pixel, and the extent is covered.
    #[test]
    fn views_have_equal_scale_and_cover_the_mechanism() {
        const TOL: f64 = 1e-12;
        let (lo, hi) = (Vector2::new(-200.0, 50.0), Vector2::new(900.0, 400.0));
        for px in [(700, 560), (300, 900), (1000, 100)] {
            let ((x0, x1), (y0, y1)) = equal_scale(lo, hi, px);
            let sx = (x1 - x0) / px.0 as f64;
            let sy = (y1 - y0) / px.1 as f64;
            assert!((sx - sy).abs() <= TOL * sx, "{sx} vs {sy} mm/px");
            assert!(x0 <= lo.x && x1 >= hi.x && y0 <= lo.y && y1 >= hi.y);
        }
    }

    /// Labels never overlap each other or a marked point when there is
    /// room, stay inside the frame, and a moved label has a leader line.
    #[test]
    fn labels_are_placed_apart_inside_the_frame() {
        let frame = (0, 0, 600, 400);
        // Two joints 6 px apart (B1/B5 of the five-link) and a third.
        let points = [(300, 200), (304, 204), (310, 200)];
        let mut placed = Vec::new();
        let mut leaders = 0;
        for (k, p) in points.iter().enumerate() {
            let t = format!("tierod_{k}: x +10.00, y +10.00, z -8.88 mm");
            let l = place_label(*p, &t, 12, frame, &points, &placed, &[]);
            assert!(l.rect.0 >= 0 && l.rect.1 >= 0 && l.rect.2 <= 600 && l.rect.3 <= 400);
            for q in &placed {
                assert!(!overlaps(l.rect, *q), "{:?} overlaps {q:?}", l.rect);
            }
            for q in &points {
                assert!(!overlaps(l.rect, (q.0 - 8, q.1 - 8, q.0 + 8, q.1 + 8)));
            }
            leaders += usize::from(l.leader);
            placed.push(l.rect);
        }
        assert!(leaders >= 1, "at least one label moved off its first place");
        // At the frame's right edge the label goes to the left.
        let l = place_label((590, 200), "RC", 14, frame, &[(590, 200)], &[], &[]);
        assert!(l.rect.2 <= 590, "left of its point: {:?}", l.rect);
    }

    /// A label keeps off the drawn lines when a place nearby is clear of
    /// them: here lines run through the first places (right of the point,
    /// below it and above it), and the label goes where it crosses none,
    /// with a leader line. Where every place is crossed, it takes one that
    /// covers the least line, not one a link runs along.
    #[test]
    fn labels_keep_off_the_drawn_lines() {
        let frame = (0, 0, 600, 400);
        let at = (300, 200);
        let lines = [
            ((305, 150), (305, 250), 1), // just right of the point, vertical
            ((250, 185), (400, 185), 1), // above, horizontal
            ((250, 214), (400, 214), 3), // below, horizontal, thick
        ];
        let l = place_label(at, "upper_rear_chassis", 11, frame, &[at], &[], &lines);
        assert_eq!(covered(l.rect, &lines), 0, "{:?}", l.rect);
        assert!(l.leader);
        let first = place_label(at, "upper_rear_chassis", 11, frame, &[at], &[], &[]);
        assert!(
            covered(first.rect, &lines) > 0,
            "the first place is crossed"
        );
        // Without lines the first place (below right, no leader) is taken.
        let l0 = place_label(at, "upper_rear_chassis", 11, frame, &[at], &[], &[]);
        assert!(!l0.leader);
        assert_eq!((l0.rect.0, l0.rect.1), (at.0 + 10, at.1 + 4));
        // Upright lines every 6 px cross every place about alike; a place
        // a link runs along (y = 210, through the first place) covers more
        // and is not taken.
        let along = ((0, 210), (600, 210), 1);
        let dense: Vec<PixelSeg> = (0..100)
            .map(|i| ((i * 6 + 1, 0), (i * 6 + 1, 400), 1))
            .chain(std::iter::once(along))
            .collect();
        let g = place_label(at, "upper_rear_chassis", 11, frame, &[at], &[], &dense);
        assert!(covered(g.rect, &dense) > 0);
        assert_eq!(covered(g.rect, &[along]), 0, "{:?}", g.rect);
        assert!(
            covered(l0.rect, &[along]) > 0,
            "the link runs through the first place"
        );
    }

    /// Legend entries wrap at spaces to the legend's width, continuation
    /// lines indented, no character lost; a word wider than a line is
    /// broken; what fits stays one line.
    #[test]
    fn legend_entries_wrap_to_the_legend() {
        let width = LEGEND_TEXT_WIDTH;
        let title = "OptimumG generic Formula Student, front left, with a U-bar anti-roll bar";
        let lines = wrap(title, LEGEND_FONT, width);
        assert!(lines.len() >= 2, "{lines:?}");
        for l in &lines {
            assert!(label_size(l, LEGEND_FONT).0 <= width, "{l:?} is too wide");
        }
        assert!(lines[1..]
            .iter()
            .all(|l| l.starts_with("  ") && !l.starts_with("   ")));
        let words: Vec<&str> = lines.iter().flat_map(|l| l.split_whitespace()).collect();
        assert_eq!(words.join(" "), title);
        assert_eq!(
            wrap("  steering axis, spring", LEGEND_FONT, width),
            ["  steering axis, spring"]
        );
        let long = "x".repeat(100);
        let broken = wrap(&long, LEGEND_FONT, width);
        assert!(broken.len() >= 2);
        assert_eq!(broken.concat().replace(' ', ""), long);
        assert!(broken.iter().all(|l| label_size(l, LEGEND_FONT).0 <= width));
    }

    #[test]
    fn a_views_index_is_its_place_in_views() {
        for (i, v) in VIEWS.iter().enumerate() {
            assert_eq!(v.index(), i, "{}", v.file());
        }
    }

    #[test]
    fn segments_are_clipped_to_the_view() {
        const TOL: f64 = 1e-12;
        let (a, b) = (Vector2::new(-10.0, 0.5), Vector2::new(10.0, 0.5));
        let (p, q) = clip(a, b, (0.0, 1.0), (0.0, 1.0)).expect("crosses the view");
        assert!((p.x - 0.0).abs() <= TOL && (q.x - 1.0).abs() <= TOL);
        assert!(clip(a, b, (0.0, 1.0), (2.0, 3.0)).is_none());
    }

    /// The shipped packaging study's limits: each drawn line lies on its
    /// limit (the coordinate at its bound, the limit plane), in the views
    /// that show it; the cone's outline generators are at the limit angle
    /// to the stud axis with the view direction in their tangent plane.
    #[test]
    fn packaging_limits_are_drawn_where_they_are() {
        const TOL: f64 = 1e-9;
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/packaging.toml");
        let sf = crate::load::study(&path).expect("the shipped packaging study loads");
        let geo = &sf.study.geometry;
        let marks = packaging_marks(&sf.study.constraints, geo);
        let find = |start: &str| {
            marks
                .iter()
                .find(|m| m.label.starts_with(start))
                .unwrap_or_else(|| {
                    panic!(
                        "{start}: {:?}",
                        marks.iter().map(|m| &m.label).collect::<Vec<_>>()
                    )
                })
        };
        // B5.z ≥ 1061.326: a line at z = 1061.326 through B5 in the front
        // (along y) and side (along x) views; the top view has no z.
        let b5 = geo.point(geo.point_id("B5").expect("B5"));
        let m = find("point[B5.z] ≥ 1061.326 mm");
        assert!(m.segs[2].is_empty());
        for (v, along) in [(0, 1), (1, 0)] {
            let (a, b) = m.segs[v][0];
            assert_eq!((a.z, b.z), (1061.326, 1061.326));
            assert!((b[along] - a[along] - 2.0 * PACKAGING_SPAN_MM).abs() < TOL);
            assert!(((a[along] + b[along]) / 2.0 - b5[along]).abs() < TOL);
        }
        // A5 below z = 1058 (normal (0, 0, −1), min 0): the plane z = 1058,
        // edge-on in the front and side views, face-on (not drawn) from above.
        let m = find("plane[A5] ≥ 0.0 mm");
        assert!(m.segs[2].is_empty());
        for v in [0, 1] {
            for p in [m.segs[v][0].0, m.segs[v][0].1] {
                assert!((p.z - 1058.0).abs() < TOL, "{p:?}");
            }
        }
        // The articulation cone at the upper front link's knuckle end.
        let m = find("articulation[upper front, knuckle end] ≤ 17.0°");
        let Some(crate::optimise::Constraint {
            metric:
                crate::optimise::measures::StudyMetric::Articulation(
                    crate::optimise::measures::Articulation { rod, axis, .. },
                ),
            ..
        }) = sf.study.constraints.iter().find(|c| {
            matches!(
                c.metric,
                crate::optimise::measures::StudyMetric::Articulation { .. }
            )
        })
        else {
            panic!("an articulation limit")
        };
        let a = Vector3::from(*axis).normalize();
        let apex = geo.point(geo.rods()[*rod].knuckle);
        let alpha = 17.0_f64.to_radians();
        for (v, view) in VIEWS.iter().enumerate() {
            let (_, _, k) = view.axis_indices();
            let mut d = Vector3::zeros();
            d[k] = 1.0;
            let (p0, q0) = m.segs[v][0];
            assert_eq!(p0, apex);
            let h = (q0 - p0).norm();
            let on_cone = |q: &Vector3<f64>| {
                let g = q - apex;
                (g.norm() - h).abs() < 1e-9 * h && (g.normalize().dot(&a) - alpha.cos()).abs() < TOL
            };
            let mut generators = 0;
            for (p, q) in &m.segs[v][1..] {
                assert!(on_cone(q), "{v}: {q:?} on the cone's rim");
                if *p == apex {
                    generators += 1;
                    // The tangent plane along g (its normal ⟂ g, in the
                    // plane of a and g) contains the view direction.
                    let g = (q - p).normalize();
                    let n = (a - g * g.dot(&a)).normalize();
                    assert!(n.dot(&d).abs() < TOL, "{v}: an outline generator");
                } else {
                    assert!(on_cone(p), "{v}: a rim chord");
                }
            }
            assert_eq!(m.segs[v].len(), 1 + CONE_RIM_CHORDS + generators);
            // The side view (along y) looks into the cone about a stud axis
            // 10° off y: no outline generators; the others show two.
            assert_eq!(generators, if v == 1 { 0 } else { 2 }, "view {v}");
        }
        // The drawn views carry the limits' labels where they are drawn.
        let posed = Posed::design("optimum", geo).expect("poses");
        let views = mechanism_views(&[&posed], &marks).expect("drawn");
        // The texts of an SVG joined, the legend's wrapped lines rejoined.
        let texts = |svg: &str| -> String {
            let words: Vec<&str> = svg
                .split("<text")
                .skip(1)
                .filter_map(|t| t.split_once('>').and_then(|(_, r)| r.split_once("</text>")))
                .flat_map(|(t, _)| t.split_whitespace())
                .collect();
            words.join(" ")
        };
        for (file, svg) in &views {
            let svg = &texts(svg);
            assert!(
                svg.contains("articulation[upper front, knuckle end] ≤ 17.0°"),
                "{file}"
            );
            assert!(svg.contains("packaging limit"), "{file}: legend");
            assert_eq!(
                svg.contains("point[B5.z] ≥ 1061.326 mm"),
                file != "top_view.svg",
                "{file}"
            );
            assert_eq!(
                svg.contains("plane[A5] ≥ 0.0 mm"),
                file != "top_view.svg",
                "{file}"
            );
        }
        let (_, plain) = &mechanism_views(&[&posed], &[]).expect("drawn")[0];
        assert!(!plain.contains("packaging limit"));
    }
}
