//! Evaluation of the catalogue at one solved step, generic over the scalar:
//! `f64` gives the values, [`crate::math::Dual`] their exact derivatives.

use super::catalogue::{Group, Groups, Metric, COUNT};
use super::{anti, instant_centre, rocker, roll, roll_centre, spring, steering_axis, wheel};
use crate::conventions::DEG_PER_RAD;
use crate::geometry::{Axle, Design, Geometry, Mounting, SpringMount};
use crate::kinematics::KinematicState;
use crate::math::{cross, dot, norm, Real};
use crate::mechanism::{JointDesign, Motion, Placement, Pose, Twist};
use nalgebra::Vector3;
use std::ops::Index;

/// Every metric of one step (NaN where not available or at infinity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricRow(pub [f64; COUNT]);

impl MetricRow {
    pub fn nan() -> MetricRow {
        MetricRow([f64::NAN; COUNT])
    }
    pub fn get(&self, m: Metric) -> f64 {
        self.0[m.index()]
    }
}

impl Index<Metric> for MetricRow {
    type Output = f64;
    fn index(&self, m: Metric) -> &f64 {
        &self.0[m.index()]
    }
}

/// What the metrics need of a solved step.
#[derive(Clone, Copy)]
pub struct StepInput<'a, S: Real> {
    pub geo: &'a Geometry,
    pub design: &'a Design<S>,
    pub travel: S,
    pub rack: S,
    /// Every free body's pose (the knuckle first).
    pub poses: &'a [Pose<S>],
    /// Every body's twist per mm of travel.
    pub bumps: &'a [Twist<S>],
    /// Every body's twist per mm of steering input (height held).
    pub steers: Option<&'a [Twist<S>]>,
    /// The solve's largest constraint error, mm.
    pub error: f64,
}

impl<'a> StepInput<'a, f64> {
    /// The values of a solved state.
    pub fn of_state(geo: &'a Geometry, st: &'a KinematicState) -> StepInput<'a, f64> {
        let n = st.body_count();
        StepInput {
            geo,
            design: geo.design(),
            travel: st.travel,
            rack: st.rack,
            poses: &st.poses[..n],
            bumps: &st.bumps[..n],
            steers: st.steer().map(|_| &st.steers[..n]),
            error: st.error,
        }
    }
}

impl<S: Real> StepInput<'_, S> {
    /// The knuckle's pose.
    pub fn pose(&self) -> &Pose<S> {
        &self.poses[0]
    }
    /// The knuckle's bump twist.
    pub fn bump(&self) -> &Twist<S> {
        &self.bumps[0]
    }
    /// The knuckle's steering twist.
    pub fn steer(&self) -> Option<&Twist<S>> {
        self.steers.map(|s| &s[0])
    }
    /// The bump motion (every body's twist per mm of travel).
    pub fn bump_motion(&self) -> Motion<'_, S> {
        Motion {
            twists: self.bumps,
            rack_rate: 0.0,
            travel_rate: 1.0,
        }
    }
}

/// Evaluates the metrics of `groups` into `out` (others untouched).
pub fn evaluate<S: Real>(inp: &StepInput<S>, groups: Groups, out: &mut [S; COUNT]) {
    let geo = inp.geo;
    let ax = geo.axes();
    let pl = Placement {
        mech: geo.mechanism(),
        design: inp.design,
        poses: inp.poses,
        rack: inp.rack,
    };
    let bump = inp.bump();
    let motion = inp.bump_motion();
    let deg = |x: S| x * DEG_PER_RAD;
    let c = inp.pose().centre;
    let w = pl.wheel_centre();
    let a = inp.pose().direction(&inp.design.spin_axis);
    let r = geo.wheel().radius;
    let mut set = |m: Metric, v: S| out[m.index()] = v;
    if groups.has(Group::Input) {
        set(Metric::Travel, inp.travel);
        if geo.rack().is_some() {
            set(Metric::Rack, inp.rack);
        }
    }
    if groups.has(Group::WheelAngles) {
        set(Metric::Camber, deg(wheel::camber(ax, &a)));
        let toe = wheel::toe(ax, &a);
        set(Metric::Toe, deg(toe));
        set(
            Metric::SteerAngle,
            deg(toe * -ax.outward.dot(&geo.frame().left())),
        );
    }
    // What only the spin axis and the inputs need is done: the rest needs
    // the contact point (and most of it the twists).
    const AXIS_ONLY: u32 = Group::Input.bit() | Group::WheelAngles.bit() | Group::Solver.bit();
    if groups.0 & !AXIS_ONLY == 0 {
        if groups.has(Group::Solver) {
            set(Metric::LinkLengthError, S::cst(inp.error));
        }
        return;
    }
    let n = wheel::lowest_point(&w, &a, &ax.up, r);
    let (f, o, up) = (
        ax.forward.map(S::cst),
        ax.outward.map(S::cst),
        ax.up.map(S::cst),
    );
    // Camber and toe rates (camber gain, bump steer, roll coefficients).
    let a_dot = cross(&bump.angular, &a);
    let (dc, dt) = if groups.has(Group::WheelRates) || groups.has(Group::Roll) {
        wheel::angle_changes(ax, &a, &a_dot)
    } else {
        (S::cst(f64::NAN), S::cst(f64::NAN))
    };
    if groups.has(Group::Wheel) {
        set(Metric::WheelCentreX, w.x);
        set(Metric::WheelCentreY, w.y);
        set(Metric::WheelCentreZ, w.z);
        set(Metric::ContactPointX, n.x);
        set(Metric::ContactPointY, n.y);
        set(Metric::ContactPointZ, n.z);
        set(Metric::HalfTrackChange, dot(&(n - inp.design.contact), &o));
        let s13 = (dot(&(w - n), &o) / r).clamp(-1.0, 1.0);
        set(Metric::CamberEq13, deg(s13.asin()));
        set(
            Metric::KnucklePitch,
            deg(wheel::knuckle_pitch(ax, inp.pose(), &inp.design.spin_axis)),
        );
        set(
            Metric::CamberFrontView,
            deg(-(dot(&a, &up).atan2(dot(&a, &o)))),
        );
    }
    if groups.has(Group::WheelRates) {
        set(Metric::CamberGain, deg(dc));
        set(Metric::BumpSteer, deg(dt));
    }
    if groups.has(Group::Roll) {
        let n_dot = wheel::lowest_point_rate(&bump.velocity_of(&w, &c), &a, &a_dot, &ax.up, r);
        let (camber, steer) = roll::coefficients(ax, &a, (dc, dt), &n, &n_dot);
        set(Metric::RollCamber, camber);
        set(Metric::RollSteer, steer);
    }
    if groups.has(Group::RollCentre) {
        let nk = pl.on_body(0, &inp.design.contact);
        let v_n = bump.velocity_of(&nk, &c);
        set(
            Metric::RollCentreHeight,
            roll_centre::height(&geo.frame().left(), &ax.up, &nk, &v_n),
        );
    }
    let wants_strut = groups.has(Group::Strut) || groups.has(Group::Spring);
    let strut = geo.strut().filter(|_| wants_strut).and_then(|s| {
        let JointDesign::PointOnLine(sa) = &inp.design.joints[s.joint] else {
            return None;
        };
        let d = inp.pose().direction(&sa.axis);
        let b = pl.on_body(0, &inp.design.points[s.bottom.index()]);
        let t = inp.design.points[s.top.index()];
        let length = dot(&d, &(t - b));
        let rate = dot(&cross(&bump.angular, &d), &(t - b)) - dot(&d, &bump.velocity_of(&b, &c));
        Some((b, length, rate))
    });
    if groups.has(Group::Strut) {
        if let Some((_, length, _)) = strut {
            set(Metric::StrutLength, length);
        }
    }
    let mut wheel_rate = None;
    if groups.has(Group::Spring) || groups.has(Group::AntiRollBar) {
        if let Some(sp) = geo.spring() {
            let dp = |id: crate::geometry::PointId| inp.design.points[id.index()];
            // (C, L, installation ratio, design length L₀)
            let (point, length, ratio, length0) = match sp.mount {
                SpringMount::Link { rod, at, seat } => {
                    let rd = &geo.rods()[rod];
                    let (a0, v_a) = pl.point_and_velocity(rd.chassis, &motion);
                    let (b, v_b) = pl.point_and_velocity(rd.knuckle, &motion);
                    let cpt = a0 + (b - a0) * S::cst(at);
                    let v_c = v_a + (v_b - v_a) * S::cst(at);
                    let seat = dp(seat);
                    let (l, mr) = spring::length_and_ratio(&cpt, &v_c, &seat);
                    let c0 = dp(rd.chassis) + (dp(rd.knuckle) - dp(rd.chassis)) * S::cst(at);
                    (cpt, l, mr, norm(&(c0 - seat)))
                }
                SpringMount::Point { point, seat } => {
                    let (cpt, v_c) = pl.point_and_velocity(point, &motion);
                    let seat = dp(seat);
                    let (l, mr) = spring::length_and_ratio(&cpt, &v_c, &seat);
                    (cpt, l, mr, norm(&(dp(point) - seat)))
                }
                SpringMount::Strut { length_offset } => match (strut, geo.strut()) {
                    (Some((b, length, rate)), Some(s)) => {
                        let l0 = norm(&(dp(s.top) - dp(s.bottom)));
                        (b, length + length_offset, -rate, l0 + length_offset)
                    }
                    _ => {
                        let nan = S::cst(f64::NAN);
                        (Vector3::new(nan, nan, nan), nan, nan, nan)
                    }
                },
            };
            wheel_rate = sp.rate.map(|k| ratio * ratio * k);
            // Without the spring's group only the wheel rate was wanted (an
            // anti-roll bar's share).
            if groups.has(Group::Spring) {
                set(Metric::SpringPointX, point.x);
                set(Metric::SpringPointY, point.y);
                set(Metric::SpringPointZ, point.z);
                set(Metric::SpringLength, length);
                set(Metric::MotionRatio, ratio);
                set(Metric::InstallationRatio, ratio);
                let defined = |v: S| {
                    if v.re().is_finite() {
                        v
                    } else {
                        S::cst(f64::NAN)
                    }
                };
                set(
                    Metric::MotionRatioInstantaneous,
                    defined(S::cst(1.0) / ratio),
                );
                set(
                    Metric::MotionRatioSecant,
                    defined(spring::secant_motion_ratio(
                        inp.travel,
                        length0 - length,
                        ratio,
                    )),
                );
                if let Some(rate) = sp.rate {
                    set(Metric::WheelRate, ratio * ratio * rate);
                }
            }
        }
    }
    if groups.has(Group::Driveline) {
        if let Some(d) = geo.driveshaft() {
            let (p, q) = (pl.point(d.inboard), pl.point(d.outboard));
            let shaft = q - p;
            let length = norm(&shaft);
            let length0 = norm(
                &(inp.design.points[d.outboard.index()] - inp.design.points[d.inboard.index()]),
            );
            set(Metric::HalfShaftLength, length);
            set(Metric::HalfShaftPlunge, length - length0);
            let angle = |u: &Vector3<S>| norm(&cross(&shaft, u)).atan2(dot(&shaft, u));
            set(
                Metric::InboardJointAngle,
                deg(angle(&d.inboard_axis.map(S::cst))),
            );
            set(Metric::OutboardJointAngle, deg(angle(&a)));
        }
    }
    if groups.has(Group::HeaveSpring) {
        if let Some(h) = geo.heave_spring() {
            let (p, v_p) = pl.point_and_velocity(h.point, &motion);
            let (q, v_q) = pl.point_and_velocity(h.other, &motion);
            let v = super::heave_spring::values(&p, &v_p, &q, &v_q, h.rate);
            set(Metric::HeaveSpringLength, v.length);
            set(Metric::HeaveSpringHeaveRatio, v.heave_ratio);
            set(Metric::HeaveSpringRollRatio, v.roll_ratio);
            if let Some(k) = v.wheel_rate {
                set(Metric::HeaveSpringWheelRate, k);
            }
        }
    }
    if groups.has(Group::AntiRollBar) {
        if let Some((arm, _, rate)) = geo.anti_roll_bar() {
            let ang = rocker::angle(inp, arm);
            set(Metric::ArbArmAngle, deg(ang));
            let twist = deg(rocker::angle_rate(inp, arm)) * S::cst(2.0);
            set(Metric::ArbRollTwist, twist);
            if let Some(k) = rate {
                // Travel per radian of roll at this heave position, ds/dφ =
                // y/z' ([`roll`]'s opposite travel: y the contact point's
                // distance from the centre plane, z' its rise per mm).
                let n_dot =
                    wheel::lowest_point_rate(&bump.velocity_of(&w, &c), &a, &a_dot, &ax.up, r);
                let per_rad = dot(&n, &o) / dot(&n_dot, &up);
                // d twist / d roll, deg/deg.
                let per_roll = twist * per_rad / S::cst(DEG_PER_RAD);
                let bar = per_roll * per_roll * S::cst(k);
                set(Metric::ArbRollStiffness, bar);
                if let Some(kw) = wheel_rate {
                    // Both springs: 2·k_w·(ds/dφ)² N·mm/rad², as N·m/deg.
                    let springs = kw * per_rad * per_rad * S::cst(2.0 / DEG_PER_RAD / 1000.0);
                    set(Metric::ArbRollShare, bar / (bar + springs) * S::cst(100.0));
                }
            }
        }
    }
    if groups.has(Group::Rocker) {
        if let Some(r) = geo.rockers().first() {
            set(Metric::RockerAngle, deg(rocker::angle(inp, r)));
        }
        if let Some(p) = geo.pushrods().first() {
            if let Some(k) = p.arm {
                set(
                    Metric::PushrodArmAngle,
                    deg(rocker::rod_arm_angle(
                        &pl,
                        p,
                        &geo.mechanism().arms[k],
                        &ax.up,
                    )),
                );
            }
        }
    }
    let tyre = if groups.has(Group::SteeringAxis) || groups.has(Group::VirtualAxis) {
        steering_axis::tyre_axes(ax, &a)
    } else {
        (Vector3::zeros(), Vector3::zeros())
    };
    if groups.has(Group::SteeringAxis) {
        if let Some([lo, hi]) = geo.steering_axis() {
            let (p, q) = (pl.point(lo), pl.point(hi));
            let k = q - p;
            let m = steering_axis::measures(ax, &p, &(k / norm(&k)), &n, &w, &tyre);
            set(Metric::Caster, deg(m.caster));
            set(Metric::KingpinInclination, deg(m.inclination));
            set(Metric::MechanicalTrail, m.trail);
            set(Metric::SteeringAxisOffset, m.offset);
            set(Metric::ScrubRadius, m.scrub);
            set(Metric::KingpinOffset, m.kingpin_offset);
        }
    }
    if groups.has(Group::VirtualAxis) {
        let screw = inp
            .steer()
            .and_then(|t| steering_axis::screw_axis(&c, &t.linear, &t.angular));
        let nan = S::cst(f64::NAN);
        let (m, pitch) = match screw {
            // A mirror reverses a screw's hand: the pitch is taken for a
            // toe-out rotation so that it reads the same on both sides.
            Some((p, k, pitch)) => (
                Some(steering_axis::measures(ax, &p, &k, &n, &w, &tyre)),
                pitch * ax.outward.dot(&geo.frame().left()),
            ),
            None => (None, nan),
        };
        set(
            Metric::VirtualCaster,
            m.map(|m| deg(m.caster)).unwrap_or(nan),
        );
        set(
            Metric::VirtualKingpinInclination,
            m.map(|m| deg(m.inclination)).unwrap_or(nan),
        );
        set(
            Metric::VirtualMechanicalTrail,
            m.map(|m| m.trail).unwrap_or(nan),
        );
        set(
            Metric::VirtualSteeringAxisOffset,
            m.map(|m| m.offset).unwrap_or(nan),
        );
        set(
            Metric::VirtualScrubRadius,
            m.map(|m| m.scrub).unwrap_or(nan),
        );
        set(
            Metric::VirtualKingpinOffset,
            m.map(|m| m.kingpin_offset).unwrap_or(nan),
        );
        set(Metric::VirtualScrewPitch, pitch);
        if geo.rack().is_some() {
            let rate = match inp.steer() {
                Some(t) => {
                    let (_, dt) = wheel::angle_changes(ax, &a, &cross(&t.angular, &a));
                    deg(dt * -ax.outward.dot(&geo.frame().left()))
                }
                None => nan,
            };
            set(Metric::SteerRate, rate);
            if let Some(c) = geo.c_factor() {
                set(Metric::SteeringRatio, S::cst(360.0 / c) / rate.abs());
            }
        }
    }
    let v_n = bump.velocity_of(&n, &c);
    if groups.has(Group::InstantCentre) {
        let nan = S::cst(f64::NAN);
        let w_ = bump.angular;
        match instant_centre::instant_centre(&ax.forward, &n, &v_n, &w_) {
            Some(ic) => {
                set(Metric::FvicY, ic.y);
                set(Metric::FvicZ, ic.z);
                set(Metric::FvsaLength, dot(&(n - ic), &o));
            }
            None => {
                set(Metric::FvicY, nan);
                set(Metric::FvicZ, nan);
                set(Metric::FvsaLength, nan);
            }
        }
        match instant_centre::instant_centre(&geo.frame().left(), &n, &v_n, &w_) {
            Some(ic) => {
                set(Metric::SvicX, ic.x);
                set(Metric::SvicZ, ic.z);
                set(Metric::SvsaLength, dot(&(ic - n), &f));
            }
            None => {
                set(Metric::SvicX, nan);
                set(Metric::SvicZ, nan);
                set(Metric::SvsaLength, nan);
            }
        }
        set(
            Metric::SvsaAngle,
            deg(instant_centre::side_slope(&ax.forward, &ax.up, &v_n).atan()),
        );
    }
    if groups.has(Group::Anti) {
        if let Some(v) = geo.vehicle() {
            let at = |m: Mounting| match m {
                Mounting::Outboard => v_n,
                Mounting::Inboard => bump.velocity_of(&w, &c),
            };
            let pct =
                |share: f64, m: Mounting| anti::percent(v, share, &ax.forward, &ax.up, &at(m));
            match v.axle {
                Axle::Front => {
                    set(Metric::AntiDive, pct(v.brake_front_share, v.brakes));
                    if let Some(d) = v.drive {
                        set(Metric::AntiLift, pct(1.0, d));
                    }
                }
                Axle::Rear => {
                    set(Metric::AntiLift, pct(1.0 - v.brake_front_share, v.brakes));
                    if let Some(d) = v.drive {
                        set(Metric::AntiSquat, pct(1.0, d));
                    }
                }
            }
        }
    }
    if groups.has(Group::Solver) {
        set(Metric::LinkLengthError, S::cst(inp.error));
    }
}

/// Evaluates the metrics of `groups` at every state into `out` (resized;
/// no allocation once `out` has the capacity); the others are NaN.
pub fn evaluate_groups(
    geo: &Geometry,
    states: &[KinematicState],
    groups: Groups,
    out: &mut Vec<MetricRow>,
) {
    // Rows are filled with NaN, then `evaluate` writes the groups asked
    // for; a metric of those groups the geometry does not make available
    // is set back to NaN.
    let mut unavailable = [0usize; COUNT];
    let mut n = 0;
    for m in Metric::ALL {
        if groups.has(m.info().group) && !m.available(geo) {
            unavailable[n] = m.index();
            n += 1;
        }
    }
    out.resize(states.len(), MetricRow::nan());
    for (st, row) in states.iter().zip(out.iter_mut()) {
        row.0 = [f64::NAN; COUNT];
        evaluate(&StepInput::of_state(geo, st), groups, &mut row.0);
        for &i in &unavailable[..n] {
            row.0[i] = f64::NAN;
        }
    }
}

/// Every available metric of a solved state.
pub fn evaluate_state(geo: &Geometry, st: &KinematicState) -> MetricRow {
    let mut out = MetricRow::nan();
    evaluate(&StepInput::of_state(geo, st), Groups::ALL, &mut out.0);
    out
}

/// Evaluates every state into `out` (resized; no allocation once `out` has
/// the capacity).
pub fn evaluate_all(geo: &Geometry, states: &[KinematicState], out: &mut Vec<MetricRow>) {
    // Rows are overwritten in place: every metric the geometry makes
    // available is written by `evaluate`, the others are set to NaN here.
    let mut unavailable = [0usize; COUNT];
    let mut n = 0;
    for m in Metric::ALL {
        if !m.available(geo) {
            unavailable[n] = m.index();
            n += 1;
        }
    }
    out.resize(states.len(), MetricRow::nan());
    for (st, row) in states.iter().zip(out.iter_mut()) {
        evaluate(&StepInput::of_state(geo, st), Groups::ALL, &mut row.0);
        for &i in &unavailable[..n] {
            row.0[i] = f64::NAN;
        }
    }
}

/// Solves the exact bump sweep and evaluates every step: the convenience form.
pub fn sweep_metrics(
    geo: &Geometry,
    spec: &crate::kinematics::SweepSpec,
    s: &crate::kinematics::NewtonSettings,
) -> Result<Vec<MetricRow>, crate::kinematics::SolveError> {
    let mut ws = crate::kinematics::SweepWorkspace::new();
    ws.solve(geo, spec, s)?;
    let mut out = Vec::with_capacity(spec.steps);
    evaluate_all(geo, &ws.states, &mut out);
    Ok(out)
}

/// The wheel centre's outward displacement from design at a row, mm.
pub fn outward_of(geo: &Geometry, row: &MetricRow) -> f64 {
    let w = Vector3::new(
        row[Metric::WheelCentreX],
        row[Metric::WheelCentreY],
        row[Metric::WheelCentreZ],
    );
    (w - geo.wheel_centre()).dot(&geo.axes().outward)
}
