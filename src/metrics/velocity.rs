//! The kinematic parameters of the paper's velocity method (Eq. 9–11): the
//! integrated points are not a rigid pose, so the parameters are taken from
//! them directly, with the velocities of Eq. (9) at those points, by the
//! same formulas as the exact solve's (see [`super::wheel`],
//! [`super::roll_centre`], [`super::spring`]). Parameters the paper's method
//! does not give are NaN (not written).

use super::catalogue::{Metric, COUNT};
use super::evaluate::MetricRow;
use super::{roll_centre, spring, wheel};
use crate::conventions::DEG_PER_RAD;
use crate::geometry::{Geometry, SpringMount};
use crate::kinematics::velocity_method::{centre_twist, knuckle_link, VelocityStep};
use nalgebra::Vector3;

/// The parameters of one velocity-method step.
pub fn evaluate(geo: &Geometry, s: &VelocityStep) -> MetricRow {
    let mut out = [f64::NAN; COUNT];
    let p = &s.points;
    let ax = geo.axes();
    let (v0, w) = centre_twist(&s.q);
    let a = (p.centre - p.axis_point).normalize();
    let n = wheel::lowest_point(&p.centre, &a, &ax.up, geo.wheel().radius);
    let mut set = |m: Metric, v: f64| out[m.index()] = v;
    set(Metric::Travel, p.travel);
    set(Metric::WheelCentreX, p.centre.x);
    set(Metric::WheelCentreY, p.centre.y);
    set(Metric::WheelCentreZ, p.centre.z);
    set(Metric::ContactPointX, n.x);
    set(Metric::ContactPointY, n.y);
    set(Metric::ContactPointZ, n.z);
    set(
        Metric::HalfTrackChange,
        (n - geo.contact_design()).dot(&ax.outward),
    );
    set(Metric::Camber, wheel::camber(ax, &a) * DEG_PER_RAD);
    let s13 = ((p.centre - n).dot(&ax.outward) / geo.wheel().radius).clamp(-1.0, 1.0);
    set(Metric::CamberEq13, s13.asin() * DEG_PER_RAD);
    set(Metric::Toe, wheel::toe(ax, &a) * DEG_PER_RAD);
    let v_n = v0 + w.cross(&(p.contact_fixed - p.centre));
    set(
        Metric::RollCentreHeight,
        roll_centre::height(&geo.frame().left(), &ax.up, &p.contact_fixed, &v_n),
    );
    if let Some(sp) = geo.spring() {
        let seat = sp.seat().map(|b| geo.point(b));
        let lower = match sp.mount {
            SpringMount::Link { rod, at, .. } => {
                let r = &geo.rods()[rod];
                knuckle_link(geo, r.knuckle).map(|i| {
                    let a0 = geo.point(r.chassis);
                    let v_b = Vector3::new(s.q[3 * i], s.q[3 * i + 1], s.q[3 * i + 2]);
                    (a0 + (p.knuckle[i] - a0) * at, v_b * at)
                })
            }
            SpringMount::Point { .. } => {
                Some((p.spring_point, v0 + w.cross(&(p.spring_point - p.centre))))
            }
            SpringMount::Strut { .. } => None,
        };
        if let (Some((c, v_c)), Some(seat)) = (lower, seat) {
            let (l, mr) = spring::length_and_ratio(&c, &v_c, &seat);
            set(Metric::SpringPointX, c.x);
            set(Metric::SpringPointY, c.y);
            set(Metric::SpringPointZ, c.z);
            set(Metric::SpringLength, l);
            set(Metric::MotionRatio, mr);
            if let Some(rate) = sp.rate {
                set(Metric::WheelRate, mr * mr * rate);
            }
        }
    }
    let (dc, dt) = wheel::angle_changes(ax, &a, &w.cross(&a));
    set(Metric::CamberGain, dc * DEG_PER_RAD);
    set(Metric::BumpSteer, dt * DEG_PER_RAD);
    set(
        Metric::LinkLengthError,
        s.drift.iter().fold(0.0, |m: f64, d| m.max(d.abs())),
    );
    MetricRow(out)
}

/// The metrics the velocity method gives, in column order.
pub const METRICS: [Metric; 19] = [
    Metric::Travel,
    Metric::WheelCentreX,
    Metric::WheelCentreY,
    Metric::WheelCentreZ,
    Metric::ContactPointX,
    Metric::ContactPointY,
    Metric::ContactPointZ,
    Metric::HalfTrackChange,
    Metric::Camber,
    Metric::CamberEq13,
    Metric::Toe,
    Metric::RollCentreHeight,
    Metric::SpringPointX,
    Metric::SpringPointY,
    Metric::SpringPointZ,
    Metric::SpringLength,
    Metric::MotionRatio,
    Metric::CamberGain,
    Metric::BumpSteer,
];
