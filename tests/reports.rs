//! Plots and reports: every SVG parses as XML, carries its axis labels and
//! legend, and its series are the CSV's data; report.html references only
//! files that exist and shows the joint table's numbers; the bound study
//! gives the same results on 1 and 2 threads.

mod common;

use std::path::Path;

/// plotters places points on whole pixels (truncated, up to 1 px off); the
/// affine map is fitted through two such points, so a checked point may be
/// up to about 2 px from the fitted position, far below the spacing a wrong
/// series would show.
const PIXEL_TOL: f64 = 2.0;

/// A bar label's anchor against its bar's centre: both are whole pixels
/// from the same coordinate, so at most one rounding apart.
const BAR_CENTRE_TOL_PX: f64 = 1.0;

/// A design-only limit's mark is 8 % of the plot's travel axis, which is
/// padded beyond the swept travel: at least 8 % of the sweep, at most this
/// many times that.
const MARK_PADDING_MAX: f64 = 1.5;

struct Svg {
    texts: Vec<String>,
    /// Polylines with their points (pixels).
    lines: Vec<Vec<(f64, f64)>>,
    circles: usize,
}

fn parse_svg(path: &Path) -> Svg {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let doc = roxmltree::Document::parse(&text)
        .unwrap_or_else(|e| panic!("{} is not XML: {e}", path.display()));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let texts = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    let lines = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| {
            n.attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').expect("x,y");
                    (x.parse().expect("x"), y.parse().expect("y"))
                })
                .collect()
        })
        .collect();
    let circles = doc
        .descendants()
        .filter(|n| n.has_tag_name("circle"))
        .count();
    Svg {
        texts,
        lines,
        circles,
    }
}

/// Checks that `pixels` is an affine image of `data` (each axis separately).
fn affine_image(pixels: &[(f64, f64)], data: &[(f64, f64)]) {
    assert_eq!(pixels.len(), data.len(), "one plotted point per CSV row");
    for axis in 0..2 {
        let get = |p: &(f64, f64)| if axis == 0 { p.0 } else { p.1 };
        let (i, j) = (0..data.len())
            .flat_map(|i| (0..data.len()).map(move |j| (i, j)))
            .max_by(|a, b| {
                (get(&data[a.0]) - get(&data[a.1]))
                    .abs()
                    .total_cmp(&(get(&data[b.0]) - get(&data[b.1])).abs())
            })
            .expect("points");
        let scale = (get(&pixels[j]) - get(&pixels[i])) / (get(&data[j]) - get(&data[i]));
        for (p, d) in pixels.iter().zip(data) {
            let predicted = get(&pixels[i]) + scale * (get(d) - get(&data[i]));
            assert!(
                (predicted - get(p)).abs() <= PIXEL_TOL,
                "axis {axis}: pixel {} vs {predicted}",
                get(p)
            );
        }
    }
}

fn run_min_camber(dir: &Path) -> std::path::PathBuf {
    let cfg = common::config_path("min_camber.toml");
    let out = common::hpopt(dir, &["run", cfg.to_str().expect("utf8"), "--out", "res"]);
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    dir.join("res")
}

#[test]
fn item_26_comparison_plots_have_two_series_axis_labels_design_points_limits_and_the_csv_data() {
    let dir = tempfile::tempdir().expect("temp dir");
    let res = run_min_camber(dir.path());
    let (h, rows) = common::read_csv(&res.join("curves.csv"));
    for (file, header, ylabel) in [
        ("camber.svg", "camber_deg", "camber (deg, + top out)"),
        ("toe.svg", "toe_deg", "toe (deg, + toe-in)"),
        (
            "roll_centre.svg",
            "roll_centre_height_mm",
            "roll-centre height above N (mm)",
        ),
        (
            "motion_ratio.svg",
            "motion_ratio",
            "motion ratio, paper Sec. 4.4 (spring per wheel travel, -)",
        ),
        (
            "half_track_change.svg",
            "half_track_change_mm",
            "half-track change (mm, + outboard)",
        ),
        (
            "bump_steer.svg",
            "bump_steer_deg_per_mm",
            "bump steer (deg/mm, + toe-in)",
        ),
        (
            "camber_gain.svg",
            "camber_gain_deg_per_mm",
            "camber gain (deg/mm)",
        ),
    ] {
        let svg = parse_svg(&res.join(file));
        for label in [
            "wheel travel (mm, bump +)",
            ylabel,
            "baseline",
            "optimum",
            "● design point",
        ] {
            assert!(
                svg.texts.iter().any(|t| t == label),
                "{file}: no text `{label}` in {:?}",
                svg.texts
            );
        }
        assert!(
            !svg.texts.iter().any(|t| t.starts_with("-0")
                && t.trim_start_matches('-')
                    .chars()
                    .all(|c| c == '0' || c == '.')),
            "{file}: a -0 tick: {:?}",
            svg.texts
        );
        assert_eq!(svg.circles, 2, "{file}: the design point of each curve");
        let series: Vec<&Vec<(f64, f64)>> =
            svg.lines.iter().filter(|l| l.len() == rows.len()).collect();
        assert_eq!(series.len(), 2, "{file}: baseline and optimum");
        for (s, prefix) in series.iter().zip(["baseline_", "optimum_"]) {
            let x = common::column(&h, &rows, "travel_mm");
            let y = common::column(&h, &rows, &format!("{prefix}{header}"));
            affine_image(s, &x.into_iter().zip(y).collect::<Vec<_>>());
        }
    }
    // The roll-centre constraint holds at design only: its limits are
    // short marks at travel 0 (8 % of the plot's travel axis wide, which
    // is padded beyond the swept travel: at least 8 % of the sweep, at most
    // 1.5 times that), at heights 80 and 110 mm, labelled with rounded
    // numbers.
    let rc = parse_svg(&res.join("roll_centre.svg"));
    assert!(
        rc.texts.iter().any(|t| t == "min 80 (at design)")
            && rc.texts.iter().any(|t| t == "max 110 (at design)"),
        "{:?}",
        rc.texts
    );
    let x = common::column(&h, &rows, "travel_mm");
    let y = common::column(&h, &rows, "baseline_roll_centre_height_mm");
    let base = rc
        .lines
        .iter()
        .find(|l| l.len() == rows.len())
        .expect("the baseline curve");
    let (first, last) = (0, rows.len() - 1);
    let (i, j) = (0..rows.len())
        .flat_map(|i| (0..rows.len()).map(move |j| (i, j)))
        .max_by(|a, b| (y[a.0] - y[a.1]).abs().total_cmp(&(y[b.0] - y[b.1]).abs()))
        .expect("rows");
    let px_x = |v: f64| {
        base[first].0 + (v - x[first]) * (base[last].0 - base[first].0) / (x[last] - x[first])
    };
    let px_y = |v: f64| base[i].1 + (v - y[i]) * (base[j].1 - base[i].1) / (y[j] - y[i]);
    let half = 0.04 * (x[last] - x[first]);
    for limit in [80.0, 110.0] {
        let mark = rc
            .lines
            .iter()
            .find(|l| {
                l.len() == 2
                    && (l[0].1 - px_y(limit)).abs() <= PIXEL_TOL
                    && (l[1].1 - l[0].1).abs() < 0.5
            })
            .unwrap_or_else(|| {
                panic!(
                    "no mark at {limit} mm (pixel {}) in {:?}",
                    px_y(limit),
                    rc.lines.iter().filter(|l| l.len() == 2).collect::<Vec<_>>()
                )
            });
        assert!(
            ((mark[0].0 + mark[1].0) / 2.0 - px_x(0.0)).abs() <= PIXEL_TOL
                && (mark[1].0 - mark[0].0).abs() >= px_x(half) - px_x(-half) - PIXEL_TOL
                && (mark[1].0 - mark[0].0).abs() <= MARK_PADDING_MAX * (px_x(half) - px_x(-half)),
            "the mark at {limit} mm is centred on travel 0 and about ±{half} mm wide: {mark:?}, expected pixels {} to {}",
            px_x(-half),
            px_x(half)
        );
    }
    // The wheel-centre lateral plot shows the outboard change, not raw y.
    let wc = parse_svg(&res.join("wheel_centre_lateral.svg"));
    assert!(wc
        .texts
        .iter()
        .any(|t| t == "wheel-centre lateral change (mm, + outboard)"));
}

#[test]
fn report_html_references_only_existing_files_and_shows_every_table() {
    let dir = tempfile::tempdir().expect("temp dir");
    let res = run_min_camber(dir.path());
    let html = std::fs::read_to_string(res.join("report.html")).expect("report");
    let mut refs = 0;
    for attr in ["src=\"", "href=\""] {
        for part in html.split(attr).skip(1) {
            let target = part.split('"').next().expect("quoted");
            assert!(!target.contains("://"), "no network reference: {target}");
            assert!(
                res.join(target).exists(),
                "report.html references missing {target}"
            );
            refs += 1;
        }
    }
    assert!(refs >= 12, "plots and files are linked ({refs})");
    assert!(
        html.contains("optimum_geometry.toml"),
        "links the optimum geometry"
    );
    let (_, joints) = common::read_csv_loose(&res.join("joints.csv"));
    for row in joints {
        for cell in row {
            assert!(
                html.contains(&format!("<td>{cell}</td>")),
                "joint table cell {cell} missing"
            );
        }
    }
    assert!(html.contains("converged") && html.contains("camber_rms"));
    assert!(html.contains("✔ satisfied"), "constraints are marked");
    assert!(
        html.contains("in 41 steps"),
        "the sweep the RMS was taken over"
    );
}

#[test]
fn item_25_sweep_and_sensitivity_write_plots_and_reports_with_whole_bar_labels() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cfg = common::reference_path();
    let out = common::hpopt(
        dir.path(),
        &[
            "sweep",
            cfg.to_str().expect("utf8"),
            "--out",
            "sw",
            "--compare",
        ],
    );
    assert_eq!(out.status.code(), Some(0));
    let (h, rows) = common::read_csv(&dir.path().join("sw/sweep.csv"));
    let svg = parse_svg(&dir.path().join("sw/camber.svg"));
    let series: Vec<_> = svg.lines.iter().filter(|l| l.len() == rows.len()).collect();
    assert_eq!(series.len(), 1);
    let (t, c) = (
        common::column(&h, &rows, "travel_mm"),
        common::column(&h, &rows, "camber_deg"),
    );
    affine_image(series[0], &t.into_iter().zip(c).collect::<Vec<_>>());
    let fig10 = parse_svg(&dir.path().join("sw/fig10_link_drift.svg"));
    assert!(fig10.texts.iter().any(|t| t == "Euler step 0.01 mm"));
    assert!(dir.path().join("sw/report.html").exists());
    let out = common::hpopt(
        dir.path(),
        &[
            "sensitivity",
            cfg.to_str().expect("utf8"),
            "--out",
            "se",
            "--metric",
            "camber",
        ],
    );
    assert_eq!(out.status.code(), Some(0));
    let ranking = dir.path().join("se/sensitivity_ranking.svg");
    let (_, rows) = common::read_csv_loose(&dir.path().join("se/sensitivity_ranking.csv"));
    let names: Vec<String> = rows.iter().take(10).map(|r| r[1].clone()).collect();
    assert_eq!(bar_labels_are_whole(&ranking, &names), 10);
    let bars = parse_svg(&ranking);
    for label in ["hard-point coordinate", "A5.z", "B5.z"] {
        assert!(
            bars.texts.iter().any(|t| t == label),
            "bar chart has no `{label}`: {:?}",
            bars.texts
        );
    }
}

#[test]
fn the_bound_study_is_the_same_on_1_and_2_threads_and_reports_its_tradeoff() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cfg = common::config_path("bound_study.toml");
    for t in ["1", "2"] {
        let out = common::hpopt(
            dir.path(),
            &[
                "study",
                cfg.to_str().expect("utf8"),
                "--threads",
                t,
                "--out",
                &format!("t{t}"),
            ],
        );
        assert!(
            out.status.code() == Some(0) || out.status.code() == Some(1),
            "{}",
            common::stderr(&out)
        );
    }
    for f in ["cases.csv", "tradeoff.csv", "subsets_ranked.csv"] {
        assert_eq!(
            std::fs::read(dir.path().join("t1").join(f)).expect("t1"),
            std::fs::read(dir.path().join("t2").join(f)).expect("t2"),
            "{f} differs between 1 and 2 threads"
        );
    }
    let (h, rows) = common::read_csv_loose(&dir.path().join("t1/cases.csv"));
    assert_eq!(rows.len(), 20 + 6 + 15, "20 boxes, 6 singles, 15 pairs");
    let (_, trade) = common::read_csv_loose(&dir.path().join("t1/tradeoff.csv"));
    // More freedom never hurts: the optimum falls (weakly) with the box.
    let opt: Vec<f64> = trade
        .iter()
        .map(|r| r[1].parse().expect("number"))
        .collect();
    for w in opt.windows(2) {
        assert!(w[1] <= w[0] + 1e-6, "trade-off not monotone: {opt:?}");
    }
    let svg = parse_svg(&dir.path().join("t1/tradeoff.svg"));
    let series: Vec<_> = svg
        .lines
        .iter()
        .filter(|l| l.len() == trade.len())
        .collect();
    assert_eq!(series.len(), 1);
    affine_image(
        series[0],
        &trade
            .iter()
            .map(|r| (r[0].parse().expect("x"), r[1].parse().expect("y")))
            .collect::<Vec<_>>(),
    );
    assert!(h.contains(&"ride_height_change_mm".to_string()));
    let (_, ranked) = common::read_csv_loose(&dir.path().join("t1/subsets_ranked.csv"));
    let names: Vec<String> = ranked.iter().map(|r| r[1].clone()).collect();
    assert_eq!(
        bar_labels_are_whole(&dir.path().join("t1/subsets.svg"), &names),
        21
    );
    let subsets = parse_svg(&dir.path().join("t1/subsets.svg"));
    assert!(subsets
        .texts
        .iter()
        .any(|t| t == "subset of coordinates moved"));
    assert!(
        subsets.texts.iter().any(|t| t.contains("best 21 of 21")),
        "{:?}",
        subsets.texts
    );
    let html = std::fs::read_to_string(dir.path().join("t1/report.html")).expect("report");
    assert!(html.contains("tradeoff.svg") && html.contains("Subsets ranked"));
}

/// Every bar label of a bar chart is whole and readable: a text turned a
/// quarter (`rotate(90, x, y)`, anchored at its start) hanging below the
/// lowest bar edge (the axis), centred on its bar within a pixel, ending
/// (0.6 em per character, a generous width for sans-serif) above the axis
/// title, and the title inside the picture. Returns how many were checked.
fn bar_labels_are_whole(path: &Path, labels: &[String]) -> usize {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let doc = roxmltree::Document::parse(&text).expect("XML");
    let svg = doc.root_element();
    let height: f64 = svg
        .attribute("height")
        .and_then(|h| h.parse().ok())
        .expect("height");
    let num = |n: &roxmltree::Node, a: &str| -> f64 {
        n.attribute(a)
            .and_then(|v| v.parse().ok())
            .unwrap_or(f64::NAN)
    };
    let bars: Vec<(f64, f64)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("fill") == Some("#1F77B4"))
        .map(|n| {
            (
                num(&n, "x") + num(&n, "width") / 2.0,
                num(&n, "y") + num(&n, "height"),
            )
        })
        .collect();
    let axis = bars.iter().map(|b| b.1).fold(f64::MIN, f64::max);
    let texts: Vec<roxmltree::Node> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .collect();
    let title_y = texts
        .iter()
        .filter(|n| n.attribute("transform").is_none() && num(n, "y") > axis)
        .map(|n| num(n, "y"))
        .fold(f64::NAN, f64::max);
    assert!(
        title_y.is_finite() && title_y <= height,
        "{}: the axis title at {title_y} px in a picture {height} px high",
        path.display()
    );
    let mut checked = 0;
    for (k, label) in labels.iter().enumerate() {
        let n = texts
            .iter()
            .find(|n| n.text().map(str::trim) == Some(label.as_str()))
            .unwrap_or_else(|| panic!("{}: no label `{label}`", path.display()));
        let (x, y, size) = (num(n, "x"), num(n, "y"), num(n, "font-size"));
        assert_eq!(
            n.attribute("transform"),
            Some(format!("rotate(90, {x}, {y})").as_str()),
            "{label}"
        );
        assert_eq!(n.attribute("text-anchor"), Some("start"), "{label}");
        assert!(
            (x - bars[k].0).abs() <= BAR_CENTRE_TOL_PX,
            "{label}: at x {x}, its bar's centre {}",
            bars[k].0
        );
        let end = y + 0.6 * size * label.chars().count() as f64;
        assert!(
            y > axis && end < title_y,
            "{label}: from {y} to {end} px; axis {axis}, title {title_y}"
        );
        checked += 1;
    }
    checked
}

/// Numeric tick labels of an SVG with their anchor positions.
fn ticks(path: &Path) -> Vec<(f64, f64, f64)> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let doc = roxmltree::Document::parse(&text).expect("XML");
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| {
            let v: f64 = n.text()?.trim().parse().ok()?;
            Some((
                v,
                n.attribute("x")?.parse().ok()?,
                n.attribute("y")?.parse().ok()?,
            ))
        })
        .collect()
}

/// Pixels per unit of the labels sharing one anchor coordinate (`along`
/// 0: the x-axis labels, same y; 1: the y-axis labels, same x).
fn pixels_per_unit(t: &[(f64, f64, f64)], along: usize) -> f64 {
    let key = |p: &(f64, f64, f64)| if along == 0 { p.2 } else { p.1 };
    let pos = |p: &(f64, f64, f64)| if along == 0 { p.1 } else { p.2 };
    // The most common anchor is the axis.
    let axis = t
        .iter()
        .map(key)
        .max_by_key(|k| t.iter().filter(|p| (key(p) - k).abs() < 0.5).count())
        .expect("labels");
    let on: Vec<_> = t.iter().filter(|p| (key(p) - axis).abs() < 0.5).collect();
    let (a, b) = (
        on.first().expect("two labels"),
        on.last().expect("two labels"),
    );
    ((pos(b) - pos(a)) / (b.0 - a.0)).abs()
}

#[test]
fn mechanism_views_are_to_equal_scale_and_label_the_moved_joints() {
    // Tick labels are placed to whole pixels over ~600 px.
    const SCALE_REL_TOL: f64 = 0.01;
    let dir = tempfile::tempdir().expect("temp dir");
    let study = common::config_path("dw_min_camber.toml");
    let out = common::hpopt(
        dir.path(),
        &["run", study.to_str().expect("utf8"), "--out", "run"],
    );
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    let mp = common::config_path("macpherson.toml");
    let mp = mp.to_str().expect("utf8");
    for (cmd, o) in [
        ("sweep", "sweep"),
        ("roll", "roll"),
        ("sensitivity", "sens"),
    ] {
        let out = common::hpopt(dir.path(), &[cmd, mp, "--out", o]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{cmd}: {}",
            common::stderr(&out)
        );
    }
    for folder in ["run", "sweep", "roll", "sens"] {
        for view in ["front_view.svg", "side_view.svg", "top_view.svg"] {
            let p = dir.path().join(folder).join(view);
            let t = ticks(&p);
            let (sx, sy) = (pixels_per_unit(&t, 0), pixels_per_unit(&t, 1));
            assert!(
                (sx - sy).abs() <= SCALE_REL_TOL * sx,
                "{folder}/{view}: {sx} px/mm across, {sy} px/mm up"
            );
            let html = std::fs::read_to_string(dir.path().join(folder).join("report.html"))
                .expect("report");
            assert!(html.contains(view), "{folder}/report.html shows {view}");
        }
    }
    let front = parse_svg(&dir.path().join("run/front_view.svg"));
    for joint in ["uca_front", "uca_rear", "uca_outer"] {
        assert!(
            front
                .texts
                .iter()
                .any(|t| t.starts_with(&format!("{joint}: ")) && t.ends_with(" mm")),
            "the move of {joint} is labelled: {:?}",
            front.texts
        );
    }
    assert!(front
        .texts
        .iter()
        .any(|t| t == "uca_front: x -10.00, y -10.00, z +10.00 mm"));
    // Every other joint is marked and named (issue 19 item 24).
    let geo = hpopt::config::load_geometry(&common::config_path("double_wishbone.toml"))
        .expect("geometry")
        .geometry;
    let moved = ["uca_front", "uca_rear", "uca_outer"];
    let mut named = 0;
    for p in geo
        .points()
        .iter()
        .filter(|p| p.joint && !moved.contains(&p.name.as_str()))
    {
        assert!(
            front.texts.contains(&p.name),
            "joint {} is named in the front view: {:?}",
            p.name,
            front.texts
        );
        named += 1;
    }
    assert!(named >= 5, "{named} joints named");
    assert!(front.texts.iter().any(|t| t == "● joint (design), named"));
    // Baseline and optimum in the legend, the construction named.
    for s in ["baseline", "optimum", "RC: roll centre (Eq. 18)"] {
        assert!(
            front.texts.iter().any(|t| t == s),
            "{s} in {:?}",
            front.texts
        );
    }
    let side = parse_svg(&dir.path().join("run/side_view.svg"));
    assert!(side
        .texts
        .iter()
        .any(|t| t.contains("anti-geometry reaction line")));
}

/// The tolerance envelope (issue 19 item 27): each pair of bounds in one
/// colour with one legend entry, the MC pair in another, and the camber
/// spec (nominal ± 0.25°, at design) drawn as two marks at travel 0,
/// symmetric about the nominal (the linear ±3σ curves are exactly
/// symmetric: their pixel midpoint is the zero line), labelled with the
/// absolute limits rounded to 4 decimals.
#[test]
fn item_27_tolerance_envelopes_pair_their_colours_and_draw_the_specs() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cfg = common::config_path("five_link.toml");
    let tol = common::config_path("tolerances.toml");
    let out = common::hpopt(
        dir.path(),
        &[
            "tolerance",
            cfg.to_str().expect("utf8"),
            "--tolerances",
            tol.to_str().expect("utf8"),
            "--out",
            "tol",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("tol/summary.json")).expect("summary"),
    )
    .expect("JSON");
    let spec = summary["specs"]
        .as_array()
        .expect("specs")
        .iter()
        .find(|s| s["metric"] == "camber")
        .expect("the camber spec");
    let nominal = spec["nominal"].as_f64().expect("nominal");
    let path = dir.path().join("tol/envelope_camber.svg");
    let text = std::fs::read_to_string(&path).expect("envelope");
    let doc = roxmltree::Document::parse(&text).expect("XML");
    let texts: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(str::trim))
        .collect();
    let round4 = |v: f64| {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    };
    for label in [
        "linear ±3σ".to_string(),
        "MC 0.135 % / 99.865 %".to_string(),
        "MC mean".to_string(),
        format!("spec min {} deg", round4(nominal - 0.25)),
        format!("spec max {} deg", round4(nominal + 0.25)),
    ] {
        assert!(texts.contains(&label.as_str()), "no `{label}` in {texts:?}");
    }
    let steps = summary["steps"].as_u64().expect("steps") as usize;
    let lines: Vec<(String, Vec<(f64, f64)>)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| {
            let pts = n
                .attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').expect("x,y");
                    (x.parse().expect("x"), y.parse().expect("y"))
                })
                .collect();
            (n.attribute("stroke").unwrap_or("").to_string(), pts)
        })
        .collect();
    let curves: Vec<&(String, Vec<(f64, f64)>)> =
        lines.iter().filter(|(_, p)| p.len() == steps).collect();
    assert_eq!(curves.len(), 5, "linear ±3σ, MC quantiles, MC mean");
    assert_eq!(curves[0].0, curves[1].0, "one colour for linear ±3σ");
    assert_eq!(curves[2].0, curves[3].0, "one colour for the MC pair");
    assert_ne!(curves[0].0, curves[2].0, "the pairs differ");
    assert_ne!(curves[4].0, curves[0].0);
    assert_ne!(curves[4].0, curves[2].0);
    // The zero line in pixels, and the marks about it at travel 0 (the
    // middle step of the symmetric sweep; the legend's swatches are not).
    let mid = steps / 2;
    let zero = (curves[0].1[mid].1 + curves[1].1[mid].1) / 2.0;
    let marks: Vec<&Vec<(f64, f64)>> = lines
        .iter()
        .filter(|(c, p)| {
            *c == "#5A5A5A"
                && p.len() == 2
                && (p[0].1 - p[1].1).abs() < 0.5
                && ((p[0].0 + p[1].0) / 2.0 - curves[0].1[mid].0).abs() <= PIXEL_TOL
        })
        .map(|(_, p)| p)
        .collect();
    assert_eq!(marks.len(), 2, "{lines:?}");
    let (a, b) = (marks[0][0].1 - zero, marks[1][0].1 - zero);
    // Pixels are whole: the two rounded positions are up to PIXEL_TOL apart.
    assert!(
        a * b < 0.0 && (a + b).abs() <= PIXEL_TOL,
        "marks {a} and {b} px about zero"
    );
}

/// The bump × rack grid is plotted (issue 19 item 27): bump steer against
/// travel at five rack positions (ends, quarters, middle), each curve the
/// grid.csv rows at its rack.
#[test]
fn item_27_the_grid_is_plotted_as_bump_steer_at_five_rack_positions() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cfg = common::config_path("double_wishbone.toml");
    let out = common::hpopt(
        dir.path(),
        &["sweep", cfg.to_str().expect("utf8"), "--out", "dw"],
    );
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    let (h, rows) = common::read_csv(&dir.path().join("dw/grid.csv"));
    let rack = common::column(&h, &rows, "rack_mm");
    let travel = common::column(&h, &rows, "travel_mm");
    let steer = common::column(&h, &rows, "bump_steer_deg_per_mm");
    let mut racks = rack.clone();
    racks.sort_by(f64::total_cmp);
    racks.dedup();
    let n = racks.len() - 1;
    let shown = [
        racks[0],
        racks[n / 4],
        racks[n / 2],
        racks[3 * n / 4],
        racks[n],
    ];
    let svg = parse_svg(&dir.path().join("dw/grid_bump_steer.svg"));
    let per_rack = rows.len() / racks.len();
    let curves: Vec<&Vec<(f64, f64)>> = svg.lines.iter().filter(|l| l.len() == per_rack).collect();
    assert_eq!(curves.len(), 5, "five curves of {per_rack} points");
    for (curve, s) in curves.iter().zip(shown) {
        let label = format!("rack {} mm", s.round());
        assert!(
            svg.texts.contains(&label),
            "no `{label}` in {:?}",
            svg.texts
        );
        let data: Vec<(f64, f64)> = (0..rows.len())
            .filter(|&i| rack[i] == s)
            .map(|i| (travel[i], steer[i]))
            .collect();
        affine_image(curve, &data);
    }
    let html = std::fs::read_to_string(dir.path().join("dw/report.html")).expect("report");
    assert!(html.contains("grid_bump_steer.svg"));
}

/// The roll-centre migration names its points (issue 19 item 27): the
/// design position (roll 0) and both ends of the roll sweep with their
/// roll angles, at the written roll centre's y and height.
#[test]
fn item_27_the_roll_centre_migration_marks_design_and_both_roll_angles() {
    let dir = tempfile::tempdir().expect("temp dir");
    let cfg = common::config_path("five_link.toml");
    let out = common::hpopt(
        dir.path(),
        &["roll", cfg.to_str().expect("utf8"), "--out", "r"],
    );
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    let svg = parse_svg(&dir.path().join("r/roll_centre_migration.svg"));
    for label in ["● design, roll 0°", "● roll -3°", "● roll +3°"] {
        assert!(
            svg.texts.iter().any(|t| t == label),
            "no `{label}` in {:?}",
            svg.texts
        );
    }
    assert_eq!(svg.circles, 3);
}

/// plotters writes a font of size s as an SVG `font-size` of s / 1.24; the
/// placer's label box is 0.6 em of that per character, size + 2 px high.
const SVG_FONT_SCALE: f64 = 1.24;
/// A label may have a link (an arm, strut, rack or link: stroke width ≥ 2)
/// cross it, not run along it: the length of links inside its box at most
/// this fraction of its width. (Before the placer kept off the lines the
/// shipped views reached 2.85; after it 0.48.)
const LINK_ALONG_LABEL_MAX: f64 = 0.5;

/// A text of a view: its box as the placer sizes it, and its string.
struct Placed {
    rect: (f64, f64, f64, f64),
    text: String,
}

/// A drawn line's two ends, pixels.
type Segment = ((f64, f64), (f64, f64));

/// The labels (texts anchored at their start) and the drawn lines of at
/// least `min_width` px of an SVG, leader lines (grey 150) and the grid
/// (light grey, black axes) left out.
fn labels_and_links(path: &Path, min_width: f64) -> (Vec<Placed>, Vec<Segment>) {
    let text = std::fs::read_to_string(path).expect("svg");
    let doc = roxmltree::Document::parse(&text).expect("xml");
    let num = |n: &roxmltree::Node, a: &str| -> f64 {
        n.attribute(a)
            .and_then(|v| v.parse().ok())
            .unwrap_or(f64::NAN)
    };
    let labels = doc
        .descendants()
        .filter(|n| n.has_tag_name("text") && n.attribute("text-anchor") == Some("start"))
        .map(|n| {
            let fs = num(&n, "font-size");
            let t = n.text().unwrap_or("").trim().to_string();
            let (x, y) = (num(&n, "x"), num(&n, "y"));
            let w = (0.6 * fs * t.chars().count() as f64).ceil();
            let h = (fs * SVG_FONT_SCALE).round() + 2.0;
            Placed {
                rect: (x, y, x + w, y + h),
                text: t,
            }
        })
        .collect();
    let mut links = Vec::new();
    for n in doc.descendants().filter(|n| n.has_tag_name("polyline")) {
        let stroke = n.attribute("stroke").unwrap_or("").to_ascii_uppercase();
        if num(&n, "stroke-width") < min_width
            || ["#969696", "#000000", "#F0F0F0"].contains(&stroke.as_str())
        {
            continue;
        }
        let pts: Vec<(f64, f64)> = n
            .attribute("points")
            .unwrap_or("")
            .split_whitespace()
            .filter_map(|p| p.split_once(','))
            .map(|(x, y)| (x.parse().expect("x"), y.parse().expect("y")))
            .collect();
        links.extend(pts.windows(2).map(|w| (w[0], w[1])));
    }
    (labels, links)
}

/// The length of the segment a–b inside the box r (Liang–Barsky).
fn length_inside(a: (f64, f64), b: (f64, f64), r: (f64, f64, f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-dx, a.0 - r.0),
        (dx, r.2 - a.0),
        (-dy, a.1 - r.1),
        (dy, r.3 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return 0.0;
            }
        } else if p < 0.0 {
            t0 = t0.max(q / p);
        } else {
            t1 = t1.min(q / p);
        }
    }
    if t0 <= t1 {
        (t1 - t0) * dx.hypot(dy)
    } else {
        0.0
    }
}

/// Issue 19 item 24: in the crowded views (the Formula Student corner with
/// its rocker, pushrod and anti-roll bar; the bump-steer optimum's two
/// moved tie-rod joints) every label on the plot is inside the plot, no two
/// labels overlap, no link runs along a label, and every legend line ends
/// inside the picture (long entries wrap).
#[test]
fn item_24_labels_stay_apart_off_the_links_and_inside_the_picture() {
    // The plot is the picture less the 270 px legend; the picture is 1000 px.
    const PLOT_RIGHT: f64 = 730.0;
    const PICTURE: (f64, f64) = (1000.0, 640.0);
    let dir = tempfile::tempdir().expect("temp dir");
    for (cmd, cfg, out) in [
        ("sweep", "fsae_front_arb.toml", "arb"),
        ("run", "dw_bump_steer.toml", "bump"),
    ] {
        let c = common::config_path(cfg);
        let o = common::hpopt(dir.path(), &[cmd, c.to_str().expect("utf8"), "--out", out]);
        assert_eq!(o.status.code(), Some(0), "{cfg}: {}", common::stderr(&o));
        for view in ["front_view.svg", "side_view.svg", "top_view.svg"] {
            let path = dir.path().join(out).join(view);
            let (labels, links) = labels_and_links(&path, 2.0);
            let (plot, legend): (Vec<&Placed>, Vec<&Placed>) =
                labels.iter().partition(|l| l.rect.0 < PLOT_RIGHT);
            assert!(plot.len() >= 6, "{out}/{view}: {} labels", plot.len());
            for (i, a) in plot.iter().enumerate() {
                let r = a.rect;
                assert!(
                    r.0 >= 0.0 && r.1 >= 0.0 && r.2 <= PLOT_RIGHT && r.3 <= PICTURE.1,
                    "{out}/{view}: {:?} at {r:?} leaves the plot",
                    a.text
                );
                for b in &plot[i + 1..] {
                    let s = b.rect;
                    let apart = r.2 <= s.0 || s.2 <= r.0 || r.3 <= s.1 || s.3 <= r.1;
                    assert!(apart, "{out}/{view}: {:?} overlaps {:?}", a.text, b.text);
                }
                let along: f64 = links.iter().map(|(p, q)| length_inside(*p, *q, r)).sum();
                assert!(
                    along <= LINK_ALONG_LABEL_MAX * (r.2 - r.0),
                    "{out}/{view}: {along:.0} px of links inside {:?} ({:.0} px wide)",
                    a.text,
                    r.2 - r.0
                );
            }
            assert!(legend.len() >= 8, "{out}/{view}: legend");
            for l in &legend {
                assert!(
                    l.rect.2 <= PICTURE.0,
                    "{out}/{view}: legend {:?} runs past",
                    l.text
                );
            }
        }
    }
}
