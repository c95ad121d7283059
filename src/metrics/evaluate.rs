//! Evaluation of the catalogue at one solved step, generic over the scalar:
//! `f64` gives the values, [`crate::math::Dual`] their exact derivatives.

use super::catalogue::{Group, Groups, Metric, COUNT};
use super::partner::Partner;
use super::{anti, instant_centre, rocker, roll, roll_centre, spring, steering_axis, wheel};
use crate::conventions::{CornerAxes, DEG_PER_RAD};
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
    /// The axle's other corner at this step when the geometry file gives
    /// it (`[axle] other`); `None`: the corner's mirror image.
    pub partner: Option<&'a Partner>,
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
            partner: None,
        }
    }
}

impl<'a, S: Real> StepInput<'a, S> {
    /// The same step of an axle whose other corner is `partner`.
    pub fn with_partner(self, partner: Option<&'a Partner>) -> StepInput<'a, S> {
        StepInput { partner, ..self }
    }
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

/// Evaluates the metrics of `groups` into `out` (others untouched): the
/// inputs and wheel angles from the spin axis alone, then, if any other
/// group is asked, each group from one shared step context.
pub fn evaluate<S: Real>(inp: &StepInput<S>, groups: Groups, out: &mut [S; COUNT]) {
    let out = &mut Out(out);
    let geo = inp.geo;
    let ax = geo.axes();
    let a = inp.pose().direction(&inp.design.spin_axis);
    if groups.has(Group::Input) {
        out.set(Metric::Travel, inp.travel);
        if geo.rack().is_some() {
            out.set(Metric::Rack, inp.rack);
        }
    }
    if groups.has(Group::WheelAngles) {
        out.set(Metric::Camber, deg(wheel::camber(ax, &a)));
        let toe = wheel::toe(ax, &a);
        out.set(Metric::Toe, deg(toe));
        out.set(
            Metric::SteerAngle,
            deg(toe * -ax.outward.dot(&geo.frame().left())),
        );
    }
    // What only the spin axis and the inputs need is done: the rest needs
    // the contact point (and most of it the twists).
    const AXIS_ONLY: u32 = Group::Input.bit() | Group::WheelAngles.bit() | Group::Solver.bit();
    if groups.0 & !AXIS_ONLY != 0 {
        Step::new(inp, groups).evaluate(groups, out);
    }
    if groups.has(Group::Solver) {
        out.set(Metric::LinkLengthError, S::cst(inp.error));
    }
}

/// Degrees of an angle in radians.
fn deg<S: Real>(x: S) -> S {
    x * DEG_PER_RAD
}

/// The row being written.
struct Out<'a, S>(&'a mut [S; COUNT]);

impl<S> Out<'_, S> {
    fn set(&mut self, m: Metric, v: S) {
        self.0[m.index()] = v;
    }
}

/// What the groups of one step share: the placed bodies, the wheel
/// (centre, spin axis, contact point) and its rates per mm of travel.
#[derive(Clone, Copy)]
struct Step<'a, S: Real> {
    inp: &'a StepInput<'a, S>,
    geo: &'a Geometry,
    ax: &'a CornerAxes,
    pl: Placement<'a, S>,
    bump: &'a Twist<S>,
    motion: Motion<'a, S>,
    /// The knuckle's reference point and the wheel centre, mm.
    c: Vector3<S>,
    w: Vector3<S>,
    /// The spin axis (unit).
    a: Vector3<S>,
    /// The wheel's radius, mm.
    r: f64,
    /// The contact point (the wheel's lowest point), mm.
    n: Vector3<S>,
    /// The corner's forward, outward and up axes.
    f: Vector3<S>,
    o: Vector3<S>,
    up: Vector3<S>,
    /// The spin axis's rate per mm of travel.
    a_dot: Vector3<S>,
    /// Camber and toe per mm of travel, rad (NaN when no group needs them).
    dc: S,
    dt: S,
}

impl<'a, S: Real> Step<'a, S> {
    fn new(inp: &'a StepInput<'a, S>, groups: Groups) -> Step<'a, S> {
        let geo = inp.geo;
        let ax = geo.axes();
        let pl = Placement {
            mech: geo.mechanism(),
            design: inp.design,
            poses: inp.poses,
            rack: inp.rack,
        };
        let bump = inp.bump();
        let a = inp.pose().direction(&inp.design.spin_axis);
        let w = pl.wheel_centre();
        let r = geo.wheel().radius;
        let a_dot = cross(&bump.angular, &a);
        let (dc, dt) = if groups.has(Group::WheelRates) || groups.has(Group::Roll) {
            wheel::angle_changes(ax, &a, &a_dot)
        } else {
            (S::cst(f64::NAN), S::cst(f64::NAN))
        };
        Step {
            inp,
            geo,
            ax,
            pl,
            bump,
            motion: inp.bump_motion(),
            c: inp.pose().centre,
            w,
            a,
            r,
            n: wheel::lowest_point(&w, &a, &ax.up, r),
            f: ax.forward.map(S::cst),
            o: ax.outward.map(S::cst),
            up: ax.up.map(S::cst),
            a_dot,
            dc,
            dt,
        }
    }

    /// Every group of `groups` beyond the inputs and wheel angles.
    fn evaluate(&self, groups: Groups, out: &mut Out<S>) {
        if groups.has(Group::Wheel) {
            self.wheel(out);
        }
        if groups.has(Group::WheelRates) {
            out.set(Metric::CamberGain, deg(self.dc));
            out.set(Metric::BumpSteer, deg(self.dt));
        }
        if groups.has(Group::Roll) {
            self.roll(out);
        }
        if groups.has(Group::RollCentre) {
            self.roll_centre(out);
        }
        let strut = if groups.has(Group::Strut) || groups.has(Group::Spring) {
            self.strut()
        } else {
            None
        };
        if groups.has(Group::Strut) {
            if let Some((_, length, _)) = strut {
                out.set(Metric::StrutLength, length);
            }
        }
        let wheel_rate = if groups.has(Group::Spring) || groups.has(Group::AntiRollBar) {
            self.spring(groups, strut, out)
        } else {
            None
        };
        if groups.has(Group::Driveline) {
            self.driveline(out);
        }
        if groups.has(Group::HeaveSpring) {
            self.heave_spring(out);
        }
        if groups.has(Group::AntiRollBar) {
            self.anti_roll_bar(wheel_rate, out);
        }
        if groups.has(Group::Rocker) {
            self.rocker(out);
        }
        let tyre = if groups.has(Group::SteeringAxis) || groups.has(Group::VirtualAxis) {
            steering_axis::tyre_axes(self.ax, &self.a)
        } else {
            (Vector3::zeros(), Vector3::zeros())
        };
        if groups.has(Group::SteeringAxis) {
            self.steering_axis(&tyre, out);
        }
        if groups.has(Group::VirtualAxis) {
            self.virtual_axis(&tyre, out);
        }
        let v_n = self.bump.velocity_of(&self.n, &self.c);
        if groups.has(Group::InstantCentre) {
            self.instant_centres(v_n, out);
        }
        if groups.has(Group::Anti) {
            self.anti(v_n, out);
        }
    }

    /// The wheel centre, contact point, half-track change, Eq. 13 camber, knuckle pitch, front-view camber.
    fn wheel(&self, out: &mut Out<S>) {
        let Step {
            inp,
            ax,
            w,
            a,
            r,
            n,
            o,
            up,
            ..
        } = *self;
        out.set(Metric::WheelCentreX, w.x);
        out.set(Metric::WheelCentreY, w.y);
        out.set(Metric::WheelCentreZ, w.z);
        out.set(Metric::ContactPointX, n.x);
        out.set(Metric::ContactPointY, n.y);
        out.set(Metric::ContactPointZ, n.z);
        out.set(Metric::HalfTrackChange, dot(&(n - inp.design.contact), &o));
        let s13 = (dot(&(w - n), &o) / r).clamp(-1.0, 1.0);
        out.set(Metric::CamberEq13, deg(s13.asin()));
        out.set(
            Metric::KnucklePitch,
            deg(wheel::knuckle_pitch(ax, inp.pose(), &inp.design.spin_axis)),
        );
        out.set(
            Metric::CamberFrontView,
            deg(-(dot(&a, &up).atan2(dot(&a, &o)))),
        );
    }

    /// This wheel and its rates per mm of travel, as the roll of an axle needs them.
    // Kept out of line (as `pair`): only an axle of two given corners reads
    // it, and inlined it slows the common evaluation.
    #[inline(never)]
    fn motion(&self) -> roll::WheelMotion<S> {
        let Step {
            ax,
            bump,
            c,
            w,
            a,
            r,
            n,
            a_dot,
            dt,
            ..
        } = *self;
        roll::WheelMotion {
            contact: n,
            contact_rate: wheel::lowest_point_rate(
                &bump.velocity_of(&w, &c),
                &a,
                &a_dot,
                &ax.up,
                r,
            ),
            spin: a,
            spin_rate: a_dot,
            toe_rate: dt,
        }
    }

    /// The roll of the axle of this wheel and the given other corner's
    /// (`None` for the mirror image).
    #[inline(never)]
    fn pair(&self) -> Option<roll::PairRoll<S>> {
        let p = self.inp.partner?;
        Some(roll::pair_coefficients(
            self.geo,
            &self.motion(),
            &p.wheel.constant(),
        ))
    }

    /// Camber and steer per degree of body roll.
    fn roll(&self, out: &mut Out<S>) {
        if self.inp.partner.is_some() {
            return self.pair_roll(out);
        }
        let Step {
            ax,
            bump,
            c,
            w,
            a,
            r,
            n,
            a_dot,
            dc,
            dt,
            ..
        } = *self;
        let n_dot = wheel::lowest_point_rate(&bump.velocity_of(&w, &c), &a, &a_dot, &ax.up, r);
        let (camber, steer) = roll::coefficients(ax, &a, (dc, dt), &n, &n_dot);
        out.set(Metric::RollCamber, camber);
        out.set(Metric::RollSteer, steer);
    }

    /// [`Step::roll`] of an axle of two given corners.
    #[inline(never)]
    fn pair_roll(&self, out: &mut Out<S>) {
        if let Some(p) = self.pair() {
            out.set(Metric::RollCamber, p.camber);
            out.set(Metric::RollSteer, p.steer);
        }
    }

    /// The roll centre's height (Eq. 18).
    fn roll_centre(&self, out: &mut Out<S>) {
        let Step {
            inp,
            geo,
            ax,
            pl,
            bump,
            c,
            ..
        } = *self;
        let nk = pl.on_body(0, &inp.design.contact);
        let v_n = bump.velocity_of(&nk, &c);
        out.set(
            Metric::RollCentreHeight,
            roll_centre::height(&geo.frame().left(), &ax.up, &nk, &v_n),
        );
    }

    /// The strut's bottom point, its length and the length's rate.
    fn strut(&self) -> Option<(Vector3<S>, S, S)> {
        let Step {
            inp,
            geo,
            pl,
            bump,
            c,
            ..
        } = *self;
        geo.strut().and_then(|s| {
            let JointDesign::PointOnLine(sa) = &inp.design.joints[s.joint] else {
                return None;
            };
            let d = inp.pose().direction(&sa.axis);
            let b = pl.on_body(0, &inp.design.points[s.bottom.index()]);
            let t = inp.design.points[s.top.index()];
            let length = dot(&d, &(t - b));
            let rate =
                dot(&cross(&bump.angular, &d), &(t - b)) - dot(&d, &bump.velocity_of(&b, &c));
            Some((b, length, rate))
        })
    }

    /// The spring (coil-over): its point, length, ratios and wheel rate;
    /// returns the wheel rate (an anti-roll bar's share needs it).
    fn spring(
        &self,
        groups: Groups,
        strut: Option<(Vector3<S>, S, S)>,
        out: &mut Out<S>,
    ) -> Option<S> {
        let Step {
            inp,
            geo,
            pl,
            motion,
            ..
        } = *self;
        let sp = geo.spring()?;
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
        let wheel_rate = sp.rate.map(|k| ratio * ratio * k);
        // Without the spring's group only the wheel rate was wanted (an
        // anti-roll bar's share).
        if groups.has(Group::Spring) {
            out.set(Metric::SpringPointX, point.x);
            out.set(Metric::SpringPointY, point.y);
            out.set(Metric::SpringPointZ, point.z);
            out.set(Metric::SpringLength, length);
            out.set(Metric::MotionRatio, ratio);
            out.set(Metric::InstallationRatio, ratio);
            let defined = |v: S| {
                if v.re().is_finite() {
                    v
                } else {
                    S::cst(f64::NAN)
                }
            };
            out.set(
                Metric::MotionRatioInstantaneous,
                defined(S::cst(1.0) / ratio),
            );
            out.set(
                Metric::MotionRatioSecant,
                defined(spring::secant_motion_ratio(
                    inp.travel,
                    length0 - length,
                    ratio,
                )),
            );
            if let Some(rate) = sp.rate {
                out.set(Metric::WheelRate, ratio * ratio * rate);
            }
        }
        wheel_rate
    }

    /// The half-shaft's length, plunge and joint angles.
    fn driveline(&self, out: &mut Out<S>) {
        let Step {
            inp, geo, pl, a, ..
        } = *self;
        if let Some(d) = geo.driveshaft() {
            let (p, q) = (pl.point(d.inboard), pl.point(d.outboard));
            let shaft = q - p;
            let length = norm(&shaft);
            let length0 = norm(
                &(inp.design.points[d.outboard.index()] - inp.design.points[d.inboard.index()]),
            );
            out.set(Metric::HalfShaftLength, length);
            out.set(Metric::HalfShaftPlunge, length - length0);
            let angle = |u: &Vector3<S>| norm(&cross(&shaft, u)).atan2(dot(&shaft, u));
            out.set(
                Metric::InboardJointAngle,
                deg(angle(&d.inboard_axis.map(S::cst))),
            );
            out.set(Metric::OutboardJointAngle, deg(angle(&a)));
        }
    }

    /// The heave (third) spring's length, ratios and wheel rate.
    // Out of line: the less common elements keep the common evaluation small.
    #[inline(never)]
    fn heave_spring(&self, out: &mut Out<S>) {
        let Step {
            geo, pl, motion, ..
        } = *self;
        if let Some(h) = geo.heave_spring() {
            let (p, v_p) = pl.point_and_velocity(h.point, &motion);
            let v = match h.seat {
                Some(seat) => {
                    let (q, _) = pl.point_and_velocity(seat, &motion);
                    super::heave_spring::to_seat(&p, &v_p, &q, h.rate)
                }
                None => match self.inp.partner.and_then(|o| o.heave_end) {
                    // The given other corner's end.
                    Some((q, v_q)) => super::heave_spring::between(
                        &p,
                        &v_p,
                        &q.map(S::cst),
                        &v_q.map(S::cst),
                        h.rate,
                    ),
                    None => {
                        let (q, v_q) = pl.point_and_velocity(h.other, &motion);
                        super::heave_spring::values(&p, &v_p, &q, &v_q, h.rate)
                    }
                },
            };
            out.set(Metric::HeaveSpringLength, v.length);
            out.set(Metric::HeaveSpringHeaveRatio, v.heave_ratio);
            out.set(Metric::HeaveSpringRollRatio, v.roll_ratio);
            if let Some(k) = v.wheel_rate {
                out.set(Metric::HeaveSpringWheelRate, k);
            }
        }
    }

    /// The anti-roll bar's arm angle, twist, roll stiffness and share.
    // Out of line: the less common elements keep the common evaluation small.
    #[inline(never)]
    fn anti_roll_bar(&self, wheel_rate: Option<S>, out: &mut Out<S>) {
        let Step {
            inp,
            geo,
            ax,
            bump,
            c,
            w,
            a,
            r,
            n,
            o,
            up,
            a_dot,
            pl,
            motion,
            ..
        } = *self;
        if let Some((arm, link, rate)) = geo.anti_roll_bar() {
            let ang = rocker::angle(inp, arm);
            out.set(Metric::ArbArmAngle, deg(ang));
            let pair = self.pair();
            let partner_arm = self.inp.partner.and_then(|p| p.arb_arm_spin);
            let twist =
                match (geo.t_bar(), partner_arm) {
                    (Some(t), _) => deg(t.twist_rate(&pl, &motion, arm, link)),
                    // A U-bar with the given other corner: this arm's turn about
                    // the bar's line less the other arm's, the other wheel at the
                    // opposite travel.
                    (None, Some(other)) => deg(rocker::angle_rate(inp, arm)
                        + rocker::turn_about(inp, arm, &other.map(S::cst))),
                    // A U-bar: this arm's angle less the mirror image's.
                    (None, None) => deg(rocker::angle_rate(inp, arm)) * S::cst(2.0),
                };
            out.set(Metric::ArbRollTwist, twist);
            if let Some(k) = rate {
                // Travel per radian of roll at this heave position, ds/dφ:
                // the pair's, or for the mirror image y/z' ([`roll`]'s
                // opposite travel: y the contact point's distance from the
                // centre plane, z' its rise per mm).
                let per_rad = match &pair {
                    Some(p) => p.travel_per_rad,
                    None => {
                        let n_dot = wheel::lowest_point_rate(
                            &bump.velocity_of(&w, &c),
                            &a,
                            &a_dot,
                            &ax.up,
                            r,
                        );
                        dot(&n, &o) / dot(&n_dot, &up)
                    }
                };
                // d twist / d roll, deg/deg.
                let per_roll = twist * per_rad / S::cst(DEG_PER_RAD);
                let bar = per_roll * per_roll * S::cst(k);
                out.set(Metric::ArbRollStiffness, bar);
                if let Some(kw) = wheel_rate {
                    // Both springs, each wheel at ±s: (k_w + k_w,other)·(ds/dφ)²
                    // N·mm/rad², as N·m/deg (the mirror's k_w is this one's).
                    let both = match self.inp.partner {
                        Some(p) => kw + S::cst(p.wheel_rate.unwrap_or(f64::NAN)),
                        None => kw * S::cst(2.0),
                    };
                    let springs = both * per_rad * per_rad * S::cst(1.0 / DEG_PER_RAD / 1000.0);
                    out.set(Metric::ArbRollShare, bar / (bar + springs) * S::cst(100.0));
                }
            }
        }
    }

    /// The first rocker's angle and its pushrod's angle to its arm.
    fn rocker(&self, out: &mut Out<S>) {
        let Step {
            inp, geo, ax, pl, ..
        } = *self;
        if let Some(r) = geo.rockers().first() {
            out.set(Metric::RockerAngle, deg(rocker::angle(inp, r)));
        }
        if let Some(p) = geo.pushrods().first() {
            if let Some(k) = p.arm {
                out.set(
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

    /// Caster, kingpin inclination, trail, offsets and scrub of the steering axis.
    fn steering_axis(&self, tyre: &(Vector3<S>, Vector3<S>), out: &mut Out<S>) {
        let Step {
            geo, ax, pl, w, n, ..
        } = *self;
        if let Some([lo, hi]) = geo.steering_axis() {
            let (p, q) = (pl.point(lo), pl.point(hi));
            let k = q - p;
            let m = steering_axis::measures(ax, &p, &(k / norm(&k)), &n, &w, tyre);
            out.set(Metric::Caster, deg(m.caster));
            out.set(Metric::KingpinInclination, deg(m.inclination));
            out.set(Metric::MechanicalTrail, m.trail);
            out.set(Metric::SteeringAxisOffset, m.offset);
            out.set(Metric::ScrubRadius, m.scrub);
            out.set(Metric::KingpinOffset, m.kingpin_offset);
        }
    }

    /// The same of the instantaneous screw axis of steering, its pitch, the steer rate and ratio.
    fn virtual_axis(&self, tyre: &(Vector3<S>, Vector3<S>), out: &mut Out<S>) {
        let Step {
            inp,
            geo,
            ax,
            c,
            w,
            a,
            n,
            ..
        } = *self;
        let screw = inp
            .steer()
            .and_then(|t| steering_axis::screw_axis(&c, &t.linear, &t.angular));
        let nan = S::cst(f64::NAN);
        let (m, pitch) = match screw {
            // A mirror reverses a screw's hand: the pitch is taken for a
            // toe-out rotation so that it reads the same on both sides.
            Some((p, k, pitch)) => (
                Some(steering_axis::measures(ax, &p, &k, &n, &w, tyre)),
                pitch * ax.outward.dot(&geo.frame().left()),
            ),
            None => (None, nan),
        };
        out.set(
            Metric::VirtualCaster,
            m.map(|m| deg(m.caster)).unwrap_or(nan),
        );
        out.set(
            Metric::VirtualKingpinInclination,
            m.map(|m| deg(m.inclination)).unwrap_or(nan),
        );
        out.set(
            Metric::VirtualMechanicalTrail,
            m.map(|m| m.trail).unwrap_or(nan),
        );
        out.set(
            Metric::VirtualSteeringAxisOffset,
            m.map(|m| m.offset).unwrap_or(nan),
        );
        out.set(
            Metric::VirtualScrubRadius,
            m.map(|m| m.scrub).unwrap_or(nan),
        );
        out.set(
            Metric::VirtualKingpinOffset,
            m.map(|m| m.kingpin_offset).unwrap_or(nan),
        );
        out.set(Metric::VirtualScrewPitch, pitch);
        if geo.rack().is_some() {
            let rate = match inp.steer() {
                Some(t) => {
                    let (_, dt) = wheel::angle_changes(ax, &a, &cross(&t.angular, &a));
                    deg(dt * -ax.outward.dot(&geo.frame().left()))
                }
                None => nan,
            };
            out.set(Metric::SteerRate, rate);
            if let Some(c) = geo.c_factor() {
                out.set(Metric::SteeringRatio, S::cst(360.0 / c) / rate.abs());
            }
        }
    }

    /// The front- and side-view instant centres and swing arms.
    fn instant_centres(&self, v_n: Vector3<S>, out: &mut Out<S>) {
        let Step {
            geo,
            ax,
            bump,
            n,
            f,
            o,
            ..
        } = *self;
        let nan = S::cst(f64::NAN);
        let w_ = bump.angular;
        match instant_centre::instant_centre(&ax.forward, &n, &v_n, &w_) {
            Some(ic) => {
                out.set(Metric::FvicY, ic.y);
                out.set(Metric::FvicZ, ic.z);
                out.set(Metric::FvsaLength, dot(&(n - ic), &o));
            }
            None => {
                out.set(Metric::FvicY, nan);
                out.set(Metric::FvicZ, nan);
                out.set(Metric::FvsaLength, nan);
            }
        }
        match instant_centre::instant_centre(&geo.frame().left(), &n, &v_n, &w_) {
            Some(ic) => {
                out.set(Metric::SvicX, ic.x);
                out.set(Metric::SvicZ, ic.z);
                out.set(Metric::SvsaLength, dot(&(ic - n), &f));
            }
            None => {
                out.set(Metric::SvicX, nan);
                out.set(Metric::SvicZ, nan);
                out.set(Metric::SvsaLength, nan);
            }
        }
        out.set(
            Metric::SvsaAngle,
            deg(instant_centre::side_slope(&ax.forward, &ax.up, &v_n).atan()),
        );
    }

    /// Anti-dive, anti-lift and anti-squat.
    fn anti(&self, v_n: Vector3<S>, out: &mut Out<S>) {
        let Step {
            geo,
            ax,
            bump,
            c,
            w,
            ..
        } = *self;
        if let Some(v) = geo.vehicle() {
            let at = |m: Mounting| match m {
                Mounting::Outboard => v_n,
                Mounting::Inboard => bump.velocity_of(&w, &c),
            };
            let pct =
                |share: f64, m: Mounting| anti::percent(v, share, &ax.forward, &ax.up, &at(m));
            match v.axle {
                Axle::Front => {
                    out.set(Metric::AntiDive, pct(v.brake_front_share, v.brakes));
                    if let Some(d) = v.drive {
                        out.set(Metric::AntiLift, pct(1.0, d));
                    }
                }
                Axle::Rear => {
                    out.set(Metric::AntiLift, pct(1.0 - v.brake_front_share, v.brakes));
                    if let Some(d) = v.drive {
                        out.set(Metric::AntiSquat, pct(1.0, d));
                    }
                }
            }
        }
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
    evaluate_groups_with(geo, states, None, groups, out)
}

/// As [`evaluate_groups`], the axle's other corner at each state given by
/// `partners` (one per state; `None`: the corner's mirror image).
pub fn evaluate_groups_with(
    geo: &Geometry,
    states: &[KinematicState],
    partners: Option<&[Partner]>,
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
    for (k, (st, row)) in states.iter().zip(out.iter_mut()).enumerate() {
        row.0 = [f64::NAN; COUNT];
        let partner = partners.map(|p| &p[k]);
        evaluate(
            &StepInput::of_state(geo, st).with_partner(partner),
            groups,
            &mut row.0,
        );
        for &i in &unavailable[..n] {
            row.0[i] = f64::NAN;
        }
    }
}

/// Every available metric of a solved state.
pub fn evaluate_state(geo: &Geometry, st: &KinematicState) -> MetricRow {
    evaluate_state_with(geo, st, None)
}

/// As [`evaluate_state`], the axle's other corner at this state `partner`.
pub fn evaluate_state_with(
    geo: &Geometry,
    st: &KinematicState,
    partner: Option<&Partner>,
) -> MetricRow {
    let mut out = MetricRow::nan();
    evaluate(
        &StepInput::of_state(geo, st).with_partner(partner),
        Groups::ALL,
        &mut out.0,
    );
    out
}

/// Evaluates every state into `out` (resized; no allocation once `out` has
/// the capacity).
pub fn evaluate_all(geo: &Geometry, states: &[KinematicState], out: &mut Vec<MetricRow>) {
    evaluate_all_with(geo, states, None, out)
}

/// As [`evaluate_all`], the axle's other corner at each state given by
/// `partners` (one per state; `None`: the corner's mirror image).
pub fn evaluate_all_with(
    geo: &Geometry,
    states: &[KinematicState],
    partners: Option<&[Partner]>,
    out: &mut Vec<MetricRow>,
) {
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
    for (k, (st, row)) in states.iter().zip(out.iter_mut()).enumerate() {
        let partner = partners.map(|p| &p[k]);
        evaluate(
            &StepInput::of_state(geo, st).with_partner(partner),
            Groups::ALL,
            &mut row.0,
        );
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
