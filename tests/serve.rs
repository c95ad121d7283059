//! `hpopt serve`'s API in-process (the router driven without a socket):
//! the numbers are the library's, the gradient its finite differences,
//! every bad request a clear refusal, other origins and hosts refused,
//! Save only through the atomic writer.
#![cfg(feature = "serve")]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use axum::body::Body;
use axum::http::{header, Request, StatusCode};
use hpopt::serve::{router, Allowed, Design, EvaluateRequest, Session};
use http_body_util::BodyExt;
use tower::ServiceExt;

const HOST: &str = "127.0.0.1:8642";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn session(config: &str, out: &Path) -> Session {
    Session::open(&root().join(config), out).expect("shipped config opens")
}

fn allowed() -> Allowed {
    Allowed::for_address(HOST.parse().unwrap())
}

/// Sends one request to a fresh router of `config`; (status, JSON or text).
async fn send(config: &str, out: &Path, req: Request<Body>) -> (StatusCode, String) {
    let app = router(session(config, out), allowed(), false);
    let r = app.oneshot(req).await.unwrap();
    let status = r.status();
    let bytes = r.into_body().collect().await.unwrap().to_bytes();
    (status, String::from_utf8(bytes.to_vec()).unwrap())
}

fn post(path: &str, body: &str) -> Request<Body> {
    Request::post(path)
        .header(header::HOST, HOST)
        .header(header::ORIGIN, format!("http://{HOST}"))
        .header(header::CONTENT_TYPE, "application/json")
        .body(Body::from(body.to_string()))
        .unwrap()
}

fn get(path: &str) -> Request<Body> {
    Request::get(path)
        .header(header::HOST, HOST)
        .body(Body::empty())
        .unwrap()
}

fn moved_a5(dz: f64) -> BTreeMap<String, [f64; 3]> {
    let mut p = BTreeMap::new();
    p.insert("A5".to_string(), [4313.0, -428.0, 1054.5 + dz]);
    p
}

fn error_of(body: &str) -> String {
    let v: serde_json::Value = serde_json::from_str(body).unwrap();
    v["error"].as_str().unwrap().to_string()
}

#[test]
fn evaluate_gives_the_library_sweep_of_the_moved_geometry_bit_for_bit() {
    let s = session("configs/min_camber.toml", Path::new("/nonexistent"));
    let points = moved_a5(5.0);
    let e = s
        .evaluate(&EvaluateRequest {
            points: points.clone(),
            metrics: vec!["camber_deg".into(), "toe".into()],
            target: 0,
            rack: false,
        })
        .unwrap();
    // The library's own sweep of the same moved geometry.
    let file = hpopt::load::geometry(&root().join("configs/five_link.toml")).unwrap();
    let a5 = file.geometry.parse_coordinate("A5.z").unwrap();
    let g = file.geometry.with_coordinates(&[(a5, 1059.5)]).unwrap();
    let moved = hpopt::config::GeometryFile {
        geometry: g,
        ..file
    };
    let rows = hpopt::analysis::sweep::bump_rows(
        &moved,
        None,
        hpopt::metrics::Groups::of(&hpopt::analysis::sweep::sweep_columns(&moved.geometry)),
    )
    .unwrap();
    use hpopt::metrics::Metric;
    assert_eq!(e.travel.len(), 201);
    assert_eq!(
        e.curves.len(),
        2,
        "exactly the asked metrics: {:?}",
        e.curves.keys()
    );
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(e.travel[i].to_bits(), r[Metric::Travel].to_bits());
        assert_eq!(
            e.curves["camber_deg"][i].to_bits(),
            r[Metric::Camber].to_bits(),
            "step {i}"
        );
        assert_eq!(
            e.curves["toe_deg"][i].to_bits(),
            r[Metric::Toe].to_bits(),
            "step {i}"
        );
    }
    assert_eq!(e.points["A5"], [4313.0, -428.0, 1059.5]);
    assert_eq!(
        e.points["B5"],
        s.model()
            .points
            .iter()
            .find(|p| p.name == "B5")
            .unwrap()
            .xyz
    );
    // The drawing: every rod of the five-link, the wheel, the strut-less spring.
    let links = e.wire.iter().filter(|w| w.kind == "link").count();
    assert_eq!(links, 5);
    assert!(e.wire.iter().any(|w| w.kind == "wheel"));
}

#[test]
fn the_target_gradient_is_its_finite_difference() {
    // The study's objective (camber RMS over 41 steps) against its 12
    // variables, central differences of ±1e-4 mm, rel 1e-5 (the FD's
    // truncation and rounding at this step).
    let s = session("configs/min_camber.toml", Path::new("/nonexistent"));
    let base = s.moved(&moved_a5(2.0)).unwrap();
    let t = s.target(&base, 0).unwrap();
    assert!(t.name.contains("min_camber"), "{}", t.name);
    let h = 1e-4;
    let mut checked = 0;
    for (name, g) in &t.gradient {
        for (axis, gk) in g.iter().enumerate() {
            if *gk == 0.0 {
                continue;
            }
            let at = |d: f64| {
                let mut p = moved_a5(2.0);
                let id = base.point_id(name).unwrap();
                let v = base.point(id);
                let mut xyz = [v.x, v.y, v.z];
                xyz[axis] += d;
                p.insert(name.clone(), xyz);
                s.target(&s.moved(&p).unwrap(), 0).unwrap().value
            };
            let fd = (at(h) - at(-h)) / (2.0 * h);
            assert!(
                (fd - gk).abs() <= 1e-5 * gk.abs().max(1e-3),
                "{name}.{axis}: exact {gk}, FD {fd}"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 12, "every variable of min_camber has a gradient");
    // A geometry's target: camber RMS over its own sweep, every movable
    // coordinate (the five-link's 30 joint coordinates and the spring's).
    let g = session("configs/five_link.toml", Path::new("/nonexistent"));
    let t = g.target(&g.base().geometry, 0).unwrap();
    assert!(t.name.starts_with("camber RMS"));
    assert_eq!(t.gradient.len(), 12);
    assert!(t.gradient["A5"][2] != 0.0);
    // A study offers both: its objective first, then the geometry's camber
    // RMS — the very numbers the geometry alone gives.
    assert_eq!(s.model().targets.len(), 2);
    let t1 = s.target(&s.base().geometry, 1).unwrap();
    assert_eq!(t1.value.to_bits(), t.value.to_bits());
    assert_eq!(t1.gradient, t.gradient);
    let err = s.target(&base, 2).unwrap_err().to_string();
    assert!(
        err.contains("target: 2 is not a target") && err.contains("1 = camber RMS"),
        "{err}"
    );
}

#[tokio::test]
async fn the_page_and_the_model_are_served() {
    let out = Path::new("/nonexistent");
    let (st, body) = send("configs/min_camber.toml", out, get("/")).await;
    assert_eq!(st, StatusCode::OK);
    assert!(body.contains("<title>hpopt serve</title>"));
    assert!(
        !body.contains("http://") || body.contains("http://www.w3.org/2000/svg"),
        "no network asset"
    );
    let (st, body) = send("configs/min_camber.toml", out, get("/api/model")).await;
    assert_eq!(st, StatusCode::OK);
    let m: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(m["family"], "five_link");
    assert_eq!(m["study"], "min_camber");
    assert_eq!(m["points"].as_array().unwrap().len(), 12);
    assert_eq!(m["sweep"], serde_json::json!([-100.0, 100.0, 201.0]));
    // The five-link is in the Adams frame (x rearward, y right): its front
    // view (y across, z up) is seen from behind, its side view from the left.
    assert_eq!(m["frame"], "adams");
    assert_eq!(
        m["viewpoints"],
        serde_json::json!([
            "from behind, looking forward",
            "from the left, front to the left",
            "from above"
        ])
    );
    // In ISO 8855 (x forward, y left) the same views are seen from ahead
    // and from the right.
    let (_, body) = send("configs/double_wishbone.toml", out, get("/api/model")).await;
    let m: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(m["frame"], "iso8855");
    assert_eq!(
        m["viewpoints"],
        serde_json::json!([
            "from ahead, looking rearward",
            "from the right, front to the right",
            "from above"
        ])
    );
}

#[tokio::test]
async fn other_origins_and_hosts_are_refused() {
    let out = Path::new("/nonexistent");
    let mut r = post("/api/save", r#"{"points": {}}"#);
    r.headers_mut()
        .insert(header::ORIGIN, "http://evil.example".parse().unwrap());
    let (st, body) = send("configs/min_camber.toml", out, r).await;
    assert_eq!(st, StatusCode::FORBIDDEN);
    assert!(error_of(&body).contains("another origin"), "{body}");
    // DNS rebinding: a name that resolved to 127.0.0.1.
    let mut r = get("/api/model");
    r.headers_mut()
        .insert(header::HOST, "rebound.example:8642".parse().unwrap());
    let (st, body) = send("configs/min_camber.toml", out, r).await;
    assert_eq!(st, StatusCode::FORBIDDEN);
    assert!(error_of(&body).contains("Host header"), "{body}");
    // The page itself too.
    let mut r = get("/");
    r.headers_mut()
        .insert(header::HOST, "rebound.example:8642".parse().unwrap());
    assert_eq!(
        send("configs/min_camber.toml", out, r).await.0,
        StatusCode::FORBIDDEN
    );
}

#[tokio::test]
async fn bad_requests_get_the_message_a_file_would() {
    let out = Path::new("/nonexistent");
    let cfg = "configs/min_camber.toml";
    let cases: [(&str, &str, StatusCode, &str); 7] = [
        (
            "/api/evaluate",
            r#"{"points": {"Q9": [0, 0, 0]}, "metrics": ["camber"]}"#,
            StatusCode::BAD_REQUEST,
            "no point \"Q9\"",
        ),
        (
            "/api/evaluate",
            r#"{"points": {}, "metrics": ["camber_gain_typo"]}"#,
            StatusCode::BAD_REQUEST,
            "camber_gain_typo",
        ),
        (
            "/api/evaluate",
            r#"{"points": {}, "metrics": ["caster"]}"#,
            StatusCode::BAD_REQUEST,
            "steering axis",
        ),
        (
            "/api/evaluate",
            r#"{"points": {"A5": [4313, -428, 1e308]}, "metrics": ["camber"]}"#,
            StatusCode::BAD_REQUEST,
            "A5",
        ),
        (
            "/api/evaluate",
            r#"{"points": {}, "metrics": ["camber"], "steps": 5}"#,
            StatusCode::BAD_REQUEST,
            "unknown field `steps`",
        ),
        (
            "/api/evaluate",
            r#"{"points": {"A5": [1, 2]}, "metrics": []}"#,
            StatusCode::BAD_REQUEST,
            "the request body",
        ),
        (
            "/api/evaluate",
            r#"{"points": {"A5": [4313, -428, 1500]}, "metrics": ["camber"]}"#,
            StatusCode::UNPROCESSABLE_ENTITY,
            "",
        ),
    ];
    for (path, body, want, says) in cases {
        let (st, text) = send(cfg, out, post(path, body)).await;
        assert_eq!(st, want, "{body}: {text}");
        assert!(error_of(&text).contains(says), "{body}: {text}");
    }
    // Bounded: a body over the limit.
    let big = format!(
        r#"{{"points": {{}}, "metrics": ["{}"]}}"#,
        "x".repeat(hpopt::serve::MAX_BODY_BYTES)
    );
    assert_eq!(
        send(cfg, out, post("/api/evaluate", &big)).await.0,
        StatusCode::PAYLOAD_TOO_LARGE
    );
    let many =
        serde_json::json!({"points": {}, "metrics": vec!["camber"; hpopt::serve::MAX_METRICS + 1]});
    let (st, text) = send(cfg, out, post("/api/evaluate", &many.to_string())).await;
    assert_eq!(st, StatusCode::BAD_REQUEST);
    assert!(error_of(&text).contains("at most 64"), "{text}");
    // Optimise needs a study.
    let (st, text) = send(
        "configs/five_link.toml",
        out,
        post("/api/optimise", r#"{"points": {}}"#),
    )
    .await;
    assert_eq!(st, StatusCode::BAD_REQUEST);
    assert!(error_of(&text).contains("not a study"), "{text}");
}

#[tokio::test]
async fn optimise_from_the_baseline_gives_the_committed_optimum() {
    let (st, text) = send(
        "configs/a5_b5_relocation.toml",
        Path::new("/nonexistent"),
        post("/api/optimise", r#"{"points": {}}"#),
    )
    .await;
    assert_eq!(st, StatusCode::OK, "{text}");
    let r: serde_json::Value = serde_json::from_str(&text).unwrap();
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root().join("results/a5_b5_relocation/summary.json")).unwrap(),
    )
    .unwrap();
    // The same f64s as `hpopt run` (JSON prints them round-trip exact).
    assert_eq!(r["optimum"]["objective"], summary["objective"]["optimum"]);
    assert_eq!(r["baseline_objective"], summary["objective"]["baseline"]);
    assert_eq!(r["status"], summary["status"]);
    assert_eq!(
        r["optimum"]["points"]["A5"][2],
        summary["variables"][0]["optimum"]
    );
    assert_eq!(
        r["optimum"]["points"]["B5"][2],
        summary["variables"][1]["optimum"]
    );
    // The iterates descend and end at the optimum's objective or above it.
    let it = r["iterates"].as_array().unwrap();
    assert!(it.len() >= 2, "{} iterates", it.len());
    let f: Vec<f64> = it
        .iter()
        .map(|i| i["objective"].as_f64().unwrap())
        .collect();
    assert!(f.windows(2).all(|w| w[1] < w[0]), "{f:?}");
    assert_eq!(f[0], summary["objective"]["baseline"].as_f64().unwrap());
    assert!(*f.last().unwrap() >= summary["objective"]["optimum"].as_f64().unwrap() - 1e-12);

    // From a moved start the run starts there: A5 already at its upper bound
    // of the moved study is not the committed optimum any more.
    let s = session("configs/a5_b5_relocation.toml", Path::new("/nonexistent"));
    let o = s
        .optimise(&Design {
            points: moved_a5(3.0),
        })
        .unwrap();
    assert_eq!(
        o.variables[0].1, 1057.5,
        "the study starts from the page's design"
    );
    assert!(o.optimum.objective < o.baseline_objective);
}

#[tokio::test]
async fn save_writes_through_the_atomic_writer_and_never_over_a_users_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("designs");
    let body = serde_json::json!({"points": {"A5": [4313.0, -428.0, 1059.5]}}).to_string();
    let (st, text) = send("configs/min_camber.toml", &out, post("/api/save", &body)).await;
    assert_eq!(st, StatusCode::OK, "{text}");
    let g = hpopt::load::geometry(&out.join("geometry.toml")).unwrap();
    assert_eq!(
        g.geometry
            .coordinate(g.geometry.parse_coordinate("A5.z").unwrap()),
        1059.5
    );
    // The saved study runs on the saved design.
    let sf = hpopt::load::study(&out.join("study.toml")).unwrap();
    assert_eq!(sf.study.name, "min_camber");
    assert_eq!(sf.study.variables.len(), 12);
    assert_eq!(sf.study.variables[8].baseline, 1059.5);
    assert!(out.join(hpopt::report::MARKER).exists());
    // Saving again replaces hpopt's own folder.
    let body2 = serde_json::json!({"points": {"A5": [4313.0, -428.0, 1058.0]}}).to_string();
    assert_eq!(
        send("configs/min_camber.toml", &out, post("/api/save", &body2))
            .await
            .0,
        StatusCode::OK
    );
    let g = hpopt::load::geometry(&out.join("geometry.toml")).unwrap();
    assert_eq!(
        g.geometry
            .coordinate(g.geometry.parse_coordinate("A5.z").unwrap()),
        1058.0
    );
    // A folder the user wrote is refused and kept.
    let mine = tmp.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), "mine").unwrap();
    let (st, text) = send("configs/min_camber.toml", &mine, post("/api/save", &body)).await;
    assert_eq!(st, StatusCode::BAD_REQUEST, "{text}");
    assert!(error_of(&text).contains("not written by hpopt"), "{text}");
    assert_eq!(
        std::fs::read_to_string(mine.join("notes.txt")).unwrap(),
        "mine"
    );
    assert!(!mine.join("geometry.toml").exists());
    // The config's own folder holds the inputs: refused.
    let (st, text) = send(
        "configs/min_camber.toml",
        &root().join("configs"),
        post("/api/save", &body),
    )
    .await;
    assert_eq!(st, StatusCode::BAD_REQUEST, "{text}");
}

/// `hpopt serve` as a process: prints its address, answers on a real
/// socket, refuses a foreign Origin there too; a bad config is exit 2.
#[test]
fn the_binary_serves_on_loopback_and_refuses_bad_configs() {
    use std::io::{BufRead, Read, Write};
    use std::process::{Command, Stdio};
    let bin = env!("CARGO_BIN_EXE_hpopt");
    let bad = Command::new(bin)
        .args(["serve", "configs/no_such_file.toml", "--port", "0"])
        .current_dir(root())
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("no_such_file.toml"), "{err}");

    let tmp = tempfile::tempdir().unwrap();
    let mut child = Command::new(bin)
        .args(["serve", "configs/min_camber.toml", "--port", "0", "--out"])
        .arg(tmp.path().join("out"))
        .current_dir(root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    std::io::BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let url = line
        .split_whitespace()
        .find(|w| w.starts_with("http://127.0.0.1:"))
        .unwrap_or_else(|| panic!("no address in {line:?}"))
        .to_string();
    let host = url
        .trim_start_matches("http://")
        .trim_end_matches('/')
        .to_string();
    let ask = |extra: &str| {
        let mut s = std::net::TcpStream::connect(&host).unwrap();
        write!(
            s,
            "GET /api/model HTTP/1.1\r\nHost: {host}\r\n{extra}Connection: close\r\n\r\n"
        )
        .unwrap();
        let mut text = String::new();
        s.read_to_string(&mut text).unwrap();
        text
    };
    let ok = ask("");
    assert!(ok.starts_with("HTTP/1.1 200"), "{ok}");
    assert!(ok.contains("\"study\":\"min_camber\""));
    let refused = ask("Origin: http://evil.example\r\n");
    assert!(refused.starts_with("HTTP/1.1 403"), "{refused}");
    let _ = child.kill();
    let _ = child.wait();
}

#[test]
fn curves_against_rack_travel_are_the_librarys_steering_sweep() {
    let s = session("configs/double_wishbone.toml", Path::new("/nonexistent"));
    assert!(s.model().rack.is_some());
    let e = s
        .evaluate(&EvaluateRequest {
            points: BTreeMap::new(),
            metrics: vec!["toe_deg".into(), "caster".into()],
            target: 0,
            rack: true,
        })
        .unwrap();
    let file = hpopt::load::geometry(&root().join("configs/double_wishbone.toml")).unwrap();
    let rows = hpopt::analysis::sweep::steer_rows(&file, &file.rack.unwrap()).unwrap();
    use hpopt::metrics::Metric;
    let rack = e.rack.as_ref().unwrap();
    let rc = e.rack_curves.as_ref().unwrap();
    assert_eq!(rack.len(), rows.len());
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(rack[i].to_bits(), r[Metric::Rack].to_bits());
        assert_eq!(
            rc["toe_deg"][i].to_bits(),
            r[Metric::Toe].to_bits(),
            "step {i}"
        );
        assert_eq!(
            rc["caster_deg"][i].to_bits(),
            r[Metric::Caster].to_bits(),
            "step {i}"
        );
    }
    // Toe moves with the rack: the curve is not flat.
    let (lo, hi) = rc["toe_deg"]
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
    assert!(
        hi - lo > 1.0,
        "toe over the rack travel spans {} deg",
        hi - lo
    );
    // A file without a steering sweep says what to add.
    let five = session("configs/five_link.toml", Path::new("/nonexistent"));
    let err = five
        .evaluate(&EvaluateRequest {
            points: BTreeMap::new(),
            metrics: vec!["toe_deg".into()],
            target: 0,
            rack: true,
        })
        .unwrap_err();
    assert!(err.to_string().contains("[sweep] rack"), "{err}");
}
