//! A T-bar anti-roll bar on the Formula Student front's rockers
//! (`configs/fsae_front_tbar.toml`, the bar invented): a lever across the
//! car on a vertical shaft that hangs from a lateral pivot. The lever's
//! pitch against an independent solve of the lever alone; the twist and
//! roll stiffness against an independent solve of the whole lever, both
//! drop links and both rockers of the rolled axle (`hpopt roll`'s
//! sweep); no twist in heave by the same solve; the twist against the hand
//! calculation from the U-bar on the same drop link; mirror invariance; the
//! bad inputs refused by name.

mod common;

use hpopt::geometry::Geometry;
use hpopt::kinematics::{NewtonSettings, SweepSpec};
use hpopt::metrics::roll;
use hpopt::metrics::Metric;
use nalgebra::{Matrix2, Rotation3, Unit, Vector2, Vector3};

/// The lever alone against the mechanism's lever, deg.
const ANGLE_TOL_DEG: f64 = 1e-7;
/// The lever's twist in heave by the independent solve, deg (its Newton
/// iteration stops at 1e-13 mm).
const HEAVE_TWIST_TOL_DEG: f64 = 1e-9;
/// Central differences of the rolled axle over ±0.01°: truncation ~1e-8
/// relative.
const ROLL_REL_TOL: f64 = 1e-6;
/// The hand calculation at design is the same arithmetic to rounding.
const HAND_REL_TOL: f64 = 1e-12;
/// The mirror image's solve agrees to rounding.
const MIRROR_REL_TOL: f64 = 1e-9;
/// Committed figures, to their printed digits.
const PRINTED: f64 = 1e-4;
/// The committed CSV's 9 decimals; the same numbers through hpopt kc's
/// summary.json (the same arithmetic in another order).
const FILE_TOL: f64 = 1e-9;

const RATE_NM_PER_DEG: f64 = 130.0;

fn geometry() -> Geometry {
    common::load("fsae_front_tbar.toml").geometry
}

/// The T-bar as its own mechanism: the pivot axis e through P₀, the shaft
/// b through S₀ (both fixed to the lever), this side's lever end Q₀ and
/// the drop link's length.
struct Lever {
    p0: Vector3<f64>,
    e: Unit<Vector3<f64>>,
    s0: Vector3<f64>,
    b: Unit<Vector3<f64>>,
    q0: Vector3<f64>,
    length: f64,
}

impl Lever {
    fn of(g: &Geometry) -> Lever {
        let p = |n: &str| g.point(g.point_id(n).expect(n));
        Lever {
            p0: p("tbar_pivot"),
            e: Unit::new_normalize(p("tbar_pivot_axis") - p("tbar_pivot")),
            s0: p("tbar_pivot"),
            b: Unit::new_normalize(p("tbar_hub") - p("tbar_pivot")),
            q0: p("tbar_end"),
            length: (p("tbar_end") - p("rocker_arb")).norm(),
        }
    }

    /// A lever end (design position `q0`) with the lever pitched θ about
    /// the pivot and turned ψ about the shaft (rad): the shaft pitches with
    /// the lever.
    fn end(&self, q0: &Vector3<f64>, theta: f64, psi: f64) -> Vector3<f64> {
        let pitch = Rotation3::from_axis_angle(&self.e, theta);
        let turn = Rotation3::from_axis_angle(&self.b, psi);
        self.p0 + pitch * (self.s0 - self.p0 + turn * (q0 - self.s0))
    }

    /// (θ, ψ), rad, with this side's drop link from `left` and the other
    /// side's (the mirror image's lever end) from `right`: Newton on the
    /// two link lengths, Jacobian by central differences.
    fn solve(&self, left: &Vector3<f64>, right: &Vector3<f64>) -> (f64, f64) {
        let q1 = hpopt::conventions::mirror(&self.q0);
        let r = |x: &Vector2<f64>| {
            Vector2::new(
                (self.end(&self.q0, x[0], x[1]) - left).norm() - self.length,
                (self.end(&q1, x[0], x[1]) - right).norm() - self.length,
            )
        };
        let mut x = Vector2::zeros();
        for _ in 0..50 {
            let f = r(&x);
            if f.amax() < 1e-13 {
                return (x[0], x[1]);
            }
            let h = 1e-7;
            let mut j = Matrix2::zeros();
            for k in 0..2 {
                let mut dx = Vector2::zeros();
                dx[k] = h;
                j.set_column(k, &((r(&(x + dx)) - r(&(x - dx))) / (2.0 * h)));
            }
            x -= j.lu().solve(&f).expect("a regular lever");
        }
        panic!("the lever solve did not converge");
    }
}

/// The drop link's rocker end at `travel` (mm).
fn link_end(g: &Geometry, travel: f64) -> Vector3<f64> {
    let spec = SweepSpec {
        min: travel,
        max: travel,
        steps: 1,
    };
    let (ws, _) = common::sweep(g, &spec);
    let (_, link, _) = g.anti_roll_bar().expect("a bar");
    ws.states[0].placement(g).point(link.outer)
}

#[test]
fn the_lever_pitches_as_an_independent_solve_of_the_lever_alone_and_does_not_twist_in_heave() {
    let g = geometry();
    let (lever, link, rate) = g.anti_roll_bar().expect("a bar");
    assert_eq!(rate, Some(RATE_NM_PER_DEG));
    assert!(g.t_bar().is_some(), "a T-bar");
    assert_eq!(g.rockers().len(), 1, "the lever is not a rocker");
    let t = Lever::of(&g);
    let spec = SweepSpec {
        min: -30.0,
        max: 30.0,
        steps: 13,
    };
    let (ws, rows) = common::sweep(&g, &spec);
    for (st, row) in ws.states.iter().zip(&rows) {
        let end = st.placement(&g).point(link.outer);
        // The lever alone: one link, pitch only.
        let f = |th: f64| (t.end(&t.q0, th, 0.0) - end).norm() - t.length;
        let theta = common::bisect(f, -0.5, 0.5);
        let want = lever.sense * theta.to_degrees();
        assert!(
            (row[Metric::ArbArmAngle] - want).abs() < ANGLE_TOL_DEG,
            "at {:+}: {} against {want}",
            st.travel,
            row[Metric::ArbArmAngle]
        );
        // Both links in heave (the other rocker the mirror image at the
        // same travel): the same pitch and no twist.
        let (th2, psi) = t.solve(&end, &hpopt::conventions::mirror(&end));
        assert!(psi.to_degrees().abs() < HEAVE_TWIST_TOL_DEG, "twist {psi}");
        assert!((th2 - theta).abs().to_degrees() < ANGLE_TOL_DEG);
    }
    // The lever swings both ways over the sweep.
    assert!(rows[12][Metric::ArbArmAngle] > 1.0 && rows[0][Metric::ArbArmAngle] < -1.0);
}

#[test]
fn the_twist_and_the_roll_stiffness_are_those_of_the_rolled_axle() {
    let g = geometry();
    assert_eq!(g.side(), hpopt::conventions::Side::Left);
    let t = Lever::of(&g);
    let hd = 0.01;
    let steps = roll::sweep(
        &g,
        &SweepSpec {
            min: -hd,
            max: hd,
            steps: 3,
        },
        &NewtonSettings::default(),
    )
    .expect("rolls");
    // This corner is the left one; the right rocker is its mirror image at
    // the right wheel's travel.
    let psi = |s: &roll::RollStep| {
        let left = link_end(&g, s.left_travel);
        let right = hpopt::conventions::mirror(&link_end(&g, s.right_travel));
        t.solve(&left, &right).1.to_degrees()
    };
    let (lo, hi) = (&steps[0], &steps[2]);
    let d_twist = (psi(hi) - psi(lo)) / (hi.roll_deg - lo.roll_deg);
    let design = common::at(&g, 0.0);
    let got = design[Metric::ArbRollStiffness];
    let want = RATE_NM_PER_DEG * d_twist * d_twist;
    assert!(
        (got - want).abs() <= ROLL_REL_TOL * want,
        "{got} against {want}"
    );
    // The twist per mm of this wheel's travel, + as its bump turns the
    // lever (the sense about the shaft as the file gives it).
    let sense = g.t_bar().expect("a T-bar").sense;
    let per_mm = sense * (psi(hi) - psi(lo)) / (hi.left_travel - lo.left_travel);
    let twist = design[Metric::ArbRollTwist];
    assert!(twist > 0.0);
    assert!(
        (twist - per_mm).abs() <= ROLL_REL_TOL * twist,
        "{twist} against {per_mm}"
    );
    // Committed figures: 0.1118 deg/mm, 136.4 N·m/deg.
    assert!((twist - 0.111791414).abs() < PRINTED);
    assert!((got - 136.40604).abs() < PRINTED, "{got}");
}

#[test]
fn at_design_the_twist_is_the_hand_calculation_from_the_u_bar_on_the_same_drop_link() {
    // Both bars take the same fore-aft drop link from the same rocker
    // point. At design the U-bar's arm hangs 150 mm below its lateral axis
    // and the T-bar's lever end lies 193.71 mm to the side of its vertical
    // shaft, each at right angles to the link: the link's end moving ẋ per
    // mm turns the U-bar's arm ẋ/150 (its twist twice that) and the lever
    // ẋ/193.71 rad.
    let t = common::at(&geometry(), 0.0);
    let u = common::at(&common::load("fsae_front_arb.toml").geometry, 0.0);
    let ratio = 150.0 / (2.0 * 193.71);
    let (tw, uw) = (t[Metric::ArbRollTwist], u[Metric::ArbRollTwist]);
    assert!((tw - ratio * uw).abs() <= HAND_REL_TOL * tw, "{tw} {uw}");
    // The roll stiffness: rate × (twist × ds/dφ)², the same ds/dφ.
    let (tk, uk) = (t[Metric::ArbRollStiffness], u[Metric::ArbRollStiffness]);
    let want = uk / 20.0 * ratio * ratio * RATE_NM_PER_DEG;
    assert!((tk - want).abs() <= HAND_REL_TOL * tk, "{tk} {want}");
    // The share: the same springs, whose roll stiffness the U-bar's share
    // gives, K_springs = K_U·(100/share_U − 1).
    let springs = uk * (100.0 / u[Metric::ArbRollShare] - 1.0);
    let share = 100.0 * tk / (tk + springs);
    let got = t[Metric::ArbRollShare];
    assert!((got - share).abs() <= HAND_REL_TOL * share, "{got} {share}");
    assert!((got - 30.78355).abs() < PRINTED, "{got}");
}

#[test]
fn the_t_bar_reads_alike_on_the_mirror_image() {
    let g = geometry();
    let m = g.mirrored().expect("mirror");
    assert_eq!(m.t_bar().map(|t| t.sense), g.t_bar().map(|t| -t.sense));
    let spec = SweepSpec {
        min: -25.0,
        max: 25.0,
        steps: 11,
    };
    common::check_mirror_reads_alike(
        &g,
        &spec,
        &[
            Metric::ArbArmAngle,
            Metric::ArbRollTwist,
            Metric::ArbRollStiffness,
            Metric::ArbRollShare,
        ],
        MIRROR_REL_TOL,
    );
}

#[test]
fn a_t_bar_the_file_gets_wrong_is_refused_by_name() {
    let cases: [(&str, &str, &[&str]); 8] = [
        (
            "tbar_pivot_axis = [-130.0, 50.0, 281.36]",
            "tbar_pivot_axis = [-130.0, 50.0, 290.0]",
            &["anti_roll_bar.axis", "lateral"],
        ),
        (
            "tbar_hub = [-130.0, 0.0, 81.36]",
            "tbar_hub = [-130.0, 5.0, 81.36]",
            &["anti_roll_bar.shaft[1]", "tbar_hub", "centre plane"],
        ),
        (
            "tbar_end = [-130.0, 193.71, 81.36]",
            "tbar_end = [-130.0, 0.0, 81.36]",
            &["anti_roll_bar.arm", "one drop link"],
        ),
        (
            // The link straight up from its rocker point, along the shaft.
            "tbar_end = [-130.0, 193.71, 81.36]",
            "tbar_end = [-50.0, 193.71, 181.36]",
            &["anti_roll_bar.link", "dead point"],
        ),
        (
            "kind = \"t_bar\"",
            "kind = \"z_bar\"",
            &["anti_roll_bar.kind", "z_bar", "t_bar"],
        ),
        (
            "kind = \"t_bar\"",
            "",
            &["anti_roll_bar.shaft", "kind = \"t_bar\""],
        ),
        (
            "shaft = [\"tbar_pivot\", \"tbar_hub\"]",
            "shaft = [\"tbar_hub\"]",
            &["anti_roll_bar.shaft", "two points"],
        ),
        (
            "shaft = [\"tbar_pivot\", \"tbar_hub\"]",
            "shaft = [\"tbar_hub\", \"tbar_hub\"]",
            &["anti_roll_bar.shaft", "coincide"],
        ),
    ];
    for (from, to, want) in cases {
        let text = common::edited_of("fsae_front_tbar.toml", from, to);
        let err = common::parse(&text).expect_err(to).to_string();
        for w in want {
            assert!(err.contains(w), "{to}: `{err}` lacks `{w}`");
        }
    }
    // A U-bar's file with no shaft is told what a T-bar needs.
    let text = common::edited_of(
        "fsae_front_tbar.toml",
        "shaft = [\"tbar_pivot\", \"tbar_hub\"]",
        "",
    );
    let err = common::parse(&text).expect_err("no shaft").to_string();
    assert!(err.contains("anti_roll_bar.shaft") && err.contains("needs its shaft"));
    // The command exits 2 naming the file and the key.
    let dir = tempfile::tempdir().expect("temp dir");
    let text = common::edited_of(
        "fsae_front_tbar.toml",
        "tbar_hub = [-130.0, 0.0, 81.36]",
        "tbar_hub = [-130.0, 5.0, 81.36]",
    );
    std::fs::write(dir.path().join("t.toml"), text).expect("written");
    common::refused(
        dir.path(),
        &["sweep", "t.toml", "--out", "out"],
        &["t.toml", "anti_roll_bar.shaft[1]"],
    );
    assert!(!dir.path().join("out").exists());
    // Written and read back, the bar is the same T-bar.
    let f = common::load("fsae_front_tbar.toml");
    let back = common::round_trip(&f, &["[anti_roll_bar]", "kind = \"t_bar\"", "shaft = ["]);
    assert_eq!(back.geometry.t_bar(), f.geometry.t_bar());
    assert_eq!(
        common::at(&back.geometry, 0.0)[Metric::ArbRollStiffness],
        common::at(&f.geometry, 0.0)[Metric::ArbRollStiffness]
    );
}

#[test]
fn the_committed_sweep_is_the_librarys() {
    // results/fsae_front_tbar_sweep/ (results/regenerate.sh): the bar's
    // columns as the library computes them, to the file's 9 decimals.
    let g = geometry();
    let spec = SweepSpec {
        min: -30.0,
        max: 30.0,
        steps: 61,
    };
    let (_, rows) = common::sweep(&g, &spec);
    let (h, file) =
        common::read_csv(&common::repo().join("results/fsae_front_tbar_sweep/sweep.csv"));
    assert_eq!(file.len(), rows.len());
    for metric in [
        Metric::Travel,
        Metric::ArbArmAngle,
        Metric::ArbRollTwist,
        Metric::ArbRollStiffness,
        Metric::ArbRollShare,
    ] {
        let col = common::column(&h, &file, metric.info().header);
        for (v, r) in col.iter().zip(&rows) {
            assert!(
                (v - r[metric]).abs() <= FILE_TOL * r[metric].abs().max(1.0),
                "{metric:?}"
            );
        }
    }
}

#[test]
fn in_k_and_c_the_t_bar_adds_its_roll_stiffness_to_the_springs_roll_rate() {
    // configs/fsae_kc.toml on the T-bar corner: the roll rate (wheel free)
    // is the springs' (the committed K&C of the same corner without a
    // bar) plus the bar's kinematic roll stiffness at design; a T-bar does
    // not twist in heave, so the wheel and ride rates are the same.
    let dir = tempfile::tempdir().expect("temp dir");
    let text = common::text("fsae_kc.toml").replace(
        "geometry = \"fsae_front.toml\"",
        &format!(
            "geometry = {:?}",
            common::config_path("fsae_front_tbar.toml")
                .to_str()
                .unwrap()
        ),
    );
    std::fs::write(dir.path().join("kc.toml"), text).expect("written");
    let o = common::hpopt(dir.path(), &["kc", "kc.toml", "--out", "out"]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let got = common::read_json(&dir.path().join("out/summary.json"));
    let base = common::read_json(&common::repo().join("results/fsae_kc/summary.json"));
    let free = |s: &serde_json::Value, key: &str| s["compliances"][0][key].as_f64().expect(key);
    let bar = common::at(&geometry(), 0.0)[Metric::ArbRollStiffness];
    let want = free(&base, "roll_rate") + bar;
    assert!(
        (free(&got, "roll_rate") - want).abs() <= FILE_TOL * want,
        "{} against {want}",
        free(&got, "roll_rate")
    );
    for key in ["wheel_rate", "ride_rate", "lateral_toe", "lateral_camber"] {
        assert!(
            (free(&got, key) - free(&base, key)).abs() <= FILE_TOL * free(&base, key).abs(),
            "{key}"
        );
    }
}

/// The T-bar corner with a third spring on the shaft: from the lever's hub
/// (on the shaft, 200 mm below the pivot) forward to a seat on the body.
const THIRD_SPRING: &str =
    "\n[heave_spring]\npoint = \"tbar_hub\"\nbody = \"heave_seat\"\nrate = 40.0\n";
/// The invented seat: 180 mm ahead of the hub, 30 mm higher.
const SEAT: [f64; 3] = [50.0, 0.0, 111.36];
/// The spring's length and ratios against the independent lever, mm or -.
const SPRING_TOL: f64 = 1e-7;
/// Central differences of lengths at 1e-3 mm of travel.
const FD_TOL: f64 = 1e-6;

fn with_third_spring(extra: &str) -> String {
    let text = common::text("fsae_front_tbar.toml").replace(
        "[points]\n",
        &format!(
            "[points]\nheave_seat = [{}, {}, {}]\n",
            SEAT[0], SEAT[1], SEAT[2]
        ),
    );
    assert!(text.contains("heave_seat"), "the seat is added");
    format!("{text}{extra}")
}

#[test]
fn a_third_spring_on_the_t_bar_follows_the_levers_pitch_in_heave_and_not_in_roll() {
    let g = common::parse(&with_third_spring(THIRD_SPRING))
        .expect("the third spring reads")
        .geometry;
    let h = g.heave_spring().expect("a heave spring");
    assert!(h.seat.is_some());
    let t = Lever::of(&g);
    let hub0 = g.point(g.point_id("tbar_hub").expect("hub"));
    let seat = Vector3::from(SEAT);
    // The independent spring length at travel s in heave: the lever's pitch
    // by bisection on this side's drop link, the hub pitched with it.
    let length = |s: f64| {
        let end = link_end(&g, s);
        let f = |th: f64| (t.end(&t.q0, th, 0.0) - end).norm() - t.length;
        let th = common::bisect(f, -0.5, 0.5);
        (t.end(&hub0, th, 0.0) - seat).norm()
    };
    let spec = SweepSpec {
        min: -25.0,
        max: 25.0,
        steps: 11,
    };
    let (_, rows) = common::sweep(&g, &spec);
    for (j, row) in rows.iter().enumerate() {
        let s = spec.value(j);
        let l = length(s);
        assert!(
            (row[Metric::HeaveSpringLength] - l).abs() < SPRING_TOL,
            "at {s:+}: {} against {l}",
            row[Metric::HeaveSpringLength]
        );
        let h_mm = 1e-3;
        let ratio = -(length(s + h_mm) - length(s - h_mm)) / (2.0 * h_mm);
        assert!(
            (row[Metric::HeaveSpringHeaveRatio] - ratio).abs() < FD_TOL,
            "at {s:+}: heave ratio {} against {ratio}",
            row[Metric::HeaveSpringHeaveRatio]
        );
        assert!(
            (row[Metric::HeaveSpringWheelRate] - 40.0 * ratio * ratio / 2.0).abs() < 1e-5,
            "at {s:+}: wheel rate {}",
            row[Metric::HeaveSpringWheelRate]
        );
        // In roll about this heave position (this wheel +δ, the other −δ):
        // both links solve the lever's pitch and turn; the hub does not
        // move to first order.
        let rolled = |d: f64| {
            let (th, psi) = t.solve(
                &link_end(&g, s + d),
                &hpopt::conventions::mirror(&link_end(&g, s - d)),
            );
            (t.end(&hub0, th, psi) - seat).norm()
        };
        let roll_ratio = -(rolled(h_mm) - rolled(-h_mm)) / (2.0 * h_mm);
        assert!(
            roll_ratio.abs() < FD_TOL && row[Metric::HeaveSpringRollRatio] == 0.0,
            "at {s:+}: roll ratio {roll_ratio}"
        );
    }
    // The spring works: it shortens in bump.
    assert!(rows[10][Metric::HeaveSpringHeaveRatio].abs() > 0.1);
    // It reads back from the file hpopt writes.
    let f = common::parse(&with_third_spring(THIRD_SPRING)).expect("reads");
    let back = common::round_trip(&f, &["[heave_spring]", "body = \"heave_seat\""]);
    assert_eq!(back.geometry.heave_spring(), g.heave_spring());
}

#[test]
fn the_third_springs_study_gradients_are_exact() {
    use hpopt::optimise::{Problem, StudyProblem};
    let dir = tempfile::tempdir().expect("temp dir");
    let gp = dir.path().join("tbar.toml");
    std::fs::write(&gp, with_third_spring(THIRD_SPRING)).expect("written");
    let body = "[sweep]\ntravel = [-25.0, 25.0]\nsteps = 11\n[objective]\nmetric = \"heave_spring_heave_ratio\"\nmeasure = \"rms\"\n[[variables]]\npoint = \"tbar_hub.z\"\nbounds = [-10.0, 10.0]\n[[variables]]\npoint = \"heave_seat.x\"\nbounds = [-10.0, 10.0]\n[[variables]]\npoint = \"rocker_arb.y\"\nbounds = [-5.0, 5.0]\n[[constraints]]\nmetric = \"heave_spring_length\"\nmax = 1e6\n[[constraints]]\nmetric = \"heave_spring_wheel_rate\"\nmax = 1e6\n[[constraints]]\nmetric = \"heave_spring_length_range\"\nmax = 1e6\n";
    let p = common::study_on(dir.path(), "third", gp.to_str().expect("utf-8"), body);
    let sf = hpopt::config::load_study(&p).expect("a valid study");
    let pr = StudyProblem::new(&sf.study).expect("assembles");
    let x = sf.study.baseline();
    let e = pr.evaluate(&x).expect("solves");
    let h = 1e-4;
    for k in 0..x.len() {
        let (mut up, mut dn) = (x.clone(), x.clone());
        up[k] += h;
        dn[k] -= h;
        let (u, d) = (
            pr.evaluate(&up).expect("solves"),
            pr.evaluate(&dn).expect("solves"),
        );
        let pairs = std::iter::once((&e.objective, u.objective.value, d.objective.value)).chain(
            e.constraints
                .iter()
                .zip(u.constraints.iter().zip(&d.constraints))
                .map(|(c, (a, b))| (c, a.value, b.value)),
        );
        for (f, (v, a, b)) in pairs.enumerate() {
            let fd = (a - b) / (2.0 * h);
            assert!(
                (v.gradient[k] - fd).abs() <= 1e-5 * fd.abs() + 1e-7,
                "function {f}, variable {k}: exact {}, central difference {fd}",
                v.gradient[k]
            );
        }
    }
}

#[test]
fn a_third_spring_the_file_gets_wrong_is_refused_by_name() {
    let cases: [(&str, &[&str]); 4] = [
        (
            "\n[heave_spring]\npoint = \"tbar_end\"\nbody = \"heave_seat\"\n",
            &["heave_spring.point", "tbar_end", "tbar_hub"],
        ),
        (
            "\n[heave_spring]\npoint = \"tbar_pivot\"\nbody = \"heave_seat\"\n",
            &["heave_spring.point", "tbar_pivot", "off the pivot axis"],
        ),
        (
            "\n[heave_spring]\npoint = \"tbar_hub\"\nother = \"rocker_arb\"\nbody = \"heave_seat\"\n",
            &["heave_spring.other", "rocker_arb"],
        ),
        (
            "\n[heave_spring]\npoint = \"tbar_hub\"\nbody = \"lower_upright\"\n",
            &["heave_spring.body", "lower_upright", "body (chassis) point"],
        ),
    ];
    for (extra, needles) in cases {
        let e = common::parse(&with_third_spring(extra))
            .expect_err("refused")
            .to_string();
        for n in needles {
            assert!(e.contains(n), "`{n}` not in {e}");
        }
    }
    // A seat on a geometry without a T-bar.
    let arb = common::text("fsae_front_arb.toml");
    let u = arb.replacen(
        "point = \"rocker_heave\"",
        "point = \"rocker_heave\"\nbody = \"spring_chassis\"",
        1,
    );
    assert_ne!(u, arb, "the seat is added");
    let e = common::parse(&u).expect_err("refused").to_string();
    assert!(
        e.contains("heave_spring.body") && e.contains("t_bar"),
        "{e}"
    );
}
