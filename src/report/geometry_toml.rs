//! Writes a geometry back in the geometry-file format (full precision), so
//! an optimised or relocated corner can be swept, studied or imported.

use crate::geometry::{Geometry, WheelAxis};
use nalgebra::Vector3;
use std::fmt::Write;

fn v(p: &Vector3<f64>) -> String {
    format!("[{:?}, {:?}, {:?}]", p.x, p.y, p.z)
}

fn quoted(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// The TOML text of `geo` with the sweep `travel`/`steps`; `comment` heads the file.
pub fn geometry_toml(geo: &Geometry, travel: (f64, f64), steps: usize, comment: &str) -> String {
    let mut s = String::new();
    for line in comment.lines() {
        let _ = writeln!(s, "# {line}");
    }
    let _ = writeln!(
        s,
        "\n[suspension]\nname = {}\nframe = \"{}\"\n",
        quoted(&geo.name),
        geo.frame
    );
    let _ = writeln!(s, "[wheel]\ncentre = {}", v(&geo.wheel_centre));
    match geo.wheel_axis {
        WheelAxis::Point(p) => {
            let _ = writeln!(s, "axis_point = {}", v(&p));
        }
        WheelAxis::Angles {
            camber_deg,
            toe_deg,
        } => {
            let _ = writeln!(s, "camber_deg = {camber_deg:?}\ntoe_deg = {toe_deg:?}");
        }
    }
    let _ = writeln!(s, "radius = {:?}\n", geo.radius);
    for i in 0..crate::geometry::LINKS {
        let _ = writeln!(
            s,
            "[[links]]\nname = {}\nchassis = {}\nknuckle = {}\n",
            quoted(&geo.link_names[i]),
            v(&geo.chassis[i]),
            v(&geo.knuckle[i])
        );
    }
    let sp = &geo.spring;
    let _ = writeln!(
        s,
        "[spring]\nlink = {}\nat = {:?}\nbody = {}\nrate = {:?}\ncorner_load = {:?}\n",
        sp.link + 1,
        sp.at,
        v(&sp.body),
        sp.rate,
        sp.corner_load
    );
    let _ = writeln!(
        s,
        "[sweep]\ntravel = [{:?}, {:?}]\nsteps = {steps}",
        travel.0, travel.1
    );
    s
}
