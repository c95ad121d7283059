//! Where every hard point is, and how fast it moves, for given body poses.
//!
//! * chassis points are fixed; points on the steering input (a rack) sit
//!   at A0 + s·d (s the input, d its direction) and move at ṡ·d;
//! * a point fixed to free body b sits at c_b + R_b·(p0 − r0_b) and moves
//!   at v_b + ω_b × (p − c_b);
//! * a point P0 of an arm (pivot P_1, unit axis u) turns with the arm:
//!   with r0, r the components of the outer joint's offset from P_1
//!   perpendicular to u at design and now, cos θ = r0·r/(|r0||r|),
//!   sin θ = u·(r0 × r)/(|r0||r|), P = P_1 + Rot(u, θ)·(P0 − P_1)
//!   (Rodrigues), and it moves at θ̇·u × (P − P_1) with
//!   θ̇ = u·(r × v_O)/|r|², v_O the outer joint's velocity.
//!
//! Generic over the scalar, so the same placement gives values and exact
//! derivatives.

use super::{Design, Mechanism, PointId, Pose, Role, Side, Twist};
use crate::math::{cross, dot, mul3, Real};
use nalgebra::Vector3;

/// Body poses with what is needed to place points: the mechanism, its
/// design (design positions, possibly carrying derivatives) and the
/// steering input's value.
#[derive(Clone, Copy)]
pub struct Placement<'a, S: Real> {
    pub mech: &'a Mechanism,
    pub design: &'a Design<S>,
    /// One pose per free body (at least up to the highest body placed).
    pub poses: &'a [Pose<S>],
    /// The steering input (rack travel), mm.
    pub rack: S,
}

/// A point resolved once per design for the hot path: what carries it and
/// its design data (for a free body, its offset p0 − r0 from the body's
/// reference point, so placing it is the arithmetic of [`Pose::point`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum End<S> {
    /// A chassis point; `input`: it moves with the steering input in
    /// velocity (a toe link's chassis point for the virtual axis).
    Chassis { p: Vector3<S>, input: bool },
    /// A rack point: p0 + s·d.
    Rack { p: Vector3<S> },
    /// Fixed to free body `b`, at p0 − r0_b.
    Body { b: usize, rel: Vector3<S> },
    /// A point of arm `k` (design position p0).
    Arm { k: usize, p: Vector3<S> },
}

impl<S: Real> End<S> {
    /// Resolves point `id` of `mech` with design positions `points`.
    pub fn of(
        mech: &Mechanism,
        id: PointId,
        points: &[Vector3<S>],
        origins: &[Vector3<f64>],
    ) -> End<S> {
        let i = id.index();
        let p = points[i];
        match mech.roles[i] {
            Role::Knuckle => End::Body {
                b: 0,
                rel: p - origins[0].map(S::cst),
            },
            Role::Part(b) => End::Body {
                b,
                rel: p - origins[b].map(S::cst),
            },
            Role::Arm(k) => End::Arm { k, p },
            Role::Rack => End::Rack { p },
            Role::Body | Role::Unused => End::Chassis {
                p,
                input: mech.on_input[i],
            },
        }
    }

    /// The free body that carries the point directly, if one does.
    pub fn body(&self) -> Option<usize> {
        match self {
            End::Body { b, .. } => Some(*b),
            _ => None,
        }
    }
}

/// The twists of the free bodies per unit of one input, with that input's
/// rate for the steering input.
#[derive(Clone, Copy)]
pub struct Motion<'a, S: Real> {
    pub twists: &'a [Twist<S>],
    /// ṡ: the steering input's rate (1 for the steering twist, 0 for bump).
    pub rack_rate: f64,
    /// ż: the travel's rate (1 for the bump twist, 0 for steering).
    pub travel_rate: f64,
}

impl<S: Real> Placement<'_, S> {
    /// The point with design position `p0` fixed to free body `b`.
    #[inline(always)]
    pub fn on_body(&self, b: usize, p0: &Vector3<S>) -> Vector3<S> {
        self.poses[b].point(&self.design.origins[b], p0)
    }

    /// A point and, when it is fixed to free body `body`, its offset
    /// R·(p0 − r0) from the body's reference point (the arithmetic of
    /// [`Pose::point`], so p = c + offset exactly).
    #[inline(always)]
    pub fn point_rel(&self, id: PointId, body: usize) -> (Vector3<S>, Option<Vector3<S>>) {
        if self.mech.roles[id.index()].free_body() == Some(body) {
            let pose = &self.poses[body];
            let rel = mul3(
                &pose.rot,
                &(self.design.points[id.index()] - self.design.origins[body].map(S::cst)),
            );
            (pose.centre + rel, Some(rel))
        } else {
            (self.point(id), None)
        }
    }

    /// The design position `p0` carried by one side of a joint, with its
    /// offset from body `body`'s reference point when that side is `body`.
    #[inline(always)]
    pub fn on_side_rel(
        &self,
        side: Side,
        p0: &Vector3<S>,
        body: usize,
    ) -> (Vector3<S>, Option<Vector3<S>>) {
        match side {
            Side::Body(b) if b == body => {
                let pose = &self.poses[b];
                let rel = mul3(&pose.rot, &(p0 - self.design.origins[b].map(S::cst)));
                (pose.centre + rel, Some(rel))
            }
            _ => (self.on_side(side, p0), None),
        }
    }

    /// The design position `p0` carried by one side of a joint.
    #[inline(always)]
    pub fn on_side(&self, side: Side, p0: &Vector3<S>) -> Vector3<S> {
        match side {
            Side::Chassis => *p0,
            Side::Body(b) => self.on_body(b, p0),
        }
    }

    /// The velocity of the point at `p` carried by one side.
    #[inline(always)]
    pub fn side_velocity(&self, side: Side, p: &Vector3<S>, m: &Motion<S>) -> Vector3<S> {
        match side {
            Side::Chassis => Vector3::zeros(),
            Side::Body(b) => m.twists[b].velocity_of(p, &self.poses[b].centre),
        }
    }

    /// A resolved point: its position and, when it is fixed to `body`, its
    /// offset from the body's reference point.
    #[inline(always)]
    pub fn end(&self, e: &End<S>, body: usize) -> (Vector3<S>, Option<Vector3<S>>) {
        match e {
            End::Chassis { p, .. } => (*p, None),
            End::Rack { p } => (self.rack_point(p), None),
            End::Body { b, rel } => {
                let pose = &self.poses[*b];
                let r = mul3(&pose.rot, rel);
                (pose.centre + r, (*b == body).then_some(r))
            }
            End::Arm { k, p } => (self.arm_point_outlined(*k, p), None),
        }
    }

    /// A resolved point's position and velocity for the motion `m`.
    #[inline(always)]
    pub fn end_and_velocity(&self, e: &End<S>, m: &Motion<S>) -> (Vector3<S>, Vector3<S>) {
        match e {
            End::Chassis { p, input } => (*p, self.input_rate(*input, m.rack_rate)),
            End::Rack { p } => (self.rack_point(p), self.input_rate(true, m.rack_rate)),
            End::Body { b, rel } => {
                let pose = &self.poses[*b];
                let q = pose.centre + mul3(&pose.rot, rel);
                (q, m.twists[*b].velocity_of(&q, &pose.centre))
            }
            End::Arm { k, p } => self.arm_point_and_velocity(*k, p, m),
        }
    }

    /// ∂(position)/∂s of a resolved point: the input's direction for a
    /// point it carries.
    #[inline(always)]
    pub fn end_input(&self, e: &End<S>) -> Vector3<S> {
        match e {
            End::Chassis { input: true, .. } | End::Rack { .. } => self.input_rate(true, 1.0),
            _ => Vector3::zeros(),
        }
    }

    #[inline(always)]
    fn rack_point(&self, p: &Vector3<S>) -> Vector3<S> {
        match &self.mech.steering {
            Some(st) => p + st.direction.map(S::cst) * self.rack,
            None => *p,
        }
    }

    #[inline(always)]
    fn input_rate(&self, carried: bool, rack_rate: f64) -> Vector3<S> {
        match &self.mech.steering {
            Some(st) if carried && rack_rate != 0.0 => st.direction.map(|d| S::cst(d * rack_rate)),
            _ => Vector3::zeros(),
        }
    }

    /// The current position of any point.
    #[inline(always)]
    pub fn point(&self, id: PointId) -> Vector3<S> {
        let i = id.index();
        let p0 = self.design.points[i];
        match self.mech.roles[i] {
            Role::Knuckle => self.on_body(0, &p0),
            Role::Part(b) => self.on_body(b, &p0),
            Role::Arm(k) => self.arm_point_outlined(k, &p0),
            Role::Rack => match &self.mech.steering {
                Some(st) => p0 + st.direction.map(S::cst) * self.rack,
                None => p0,
            },
            Role::Body | Role::Unused => p0,
        }
    }

    /// The wheel centre (the knuckle's reference point).
    #[inline(always)]
    pub fn wheel_centre(&self) -> Vector3<S> {
        self.on_body(0, &self.design.points[self.mech.wheel.centre.index()])
    }

    /// The velocity of point `id` for the twists and input rate `m`.
    #[inline]
    pub fn velocity(&self, id: PointId, m: &Motion<S>) -> Vector3<S> {
        let i = id.index();
        match self.mech.roles[i] {
            Role::Knuckle => self.body_velocity(0, id, m),
            Role::Part(b) => self.body_velocity(b, id, m),
            Role::Arm(k) => self.arm_point_and_velocity(k, &self.design.points[i], m).1,
            Role::Rack | Role::Body => self.input_velocity(id, m.rack_rate),
            Role::Unused => Vector3::zeros(),
        }
    }

    fn body_velocity(&self, b: usize, id: PointId, m: &Motion<S>) -> Vector3<S> {
        let p = self.on_body(b, &self.design.points[id.index()]);
        m.twists[b].velocity_of(&p, &self.poses[b].centre)
    }

    /// ṡ·d for a point the steering input carries (in velocity: a toe
    /// link's chassis point too), 0 otherwise.
    #[inline(always)]
    pub fn input_velocity(&self, id: PointId, rack_rate: f64) -> Vector3<S> {
        match &self.mech.steering {
            Some(st) if rack_rate != 0.0 && self.mech.on_input[id.index()] => {
                st.direction.map(|d| S::cst(d * rack_rate))
            }
            _ => Vector3::zeros(),
        }
    }

    /// Position and velocity of any point.
    pub fn point_and_velocity(&self, id: PointId, m: &Motion<S>) -> (Vector3<S>, Vector3<S>) {
        match self.mech.roles[id.index()] {
            Role::Arm(k) => self.arm_point_and_velocity(k, &self.design.points[id.index()], m),
            _ => (self.point(id), self.velocity(id, m)),
        }
    }

    /// The arm's rotation (cos θ, sin θ) from design and the outer joint's
    /// current radial offset r and position.
    fn arm_angle(&self, k: usize) -> (S, S, Vector3<S>, Vector3<S>) {
        let arm = &self.mech.arms[k];
        let ax = &self.design.arms[k];
        let o0 = self.design.points[arm.outer.index()];
        let o = self.point(arm.outer);
        let radial = |p: Vector3<S>| {
            let d = p - ax.pivot;
            d - ax.axis * dot(&ax.axis, &d)
        };
        let (r0, r) = (radial(o0), radial(o));
        let n = (dot(&r0, &r0) * dot(&r, &r)).sqrt();
        (dot(&r0, &r) / n, dot(&ax.axis, &cross(&r0, &r)) / n, r, o)
    }

    fn rotate(&self, k: usize, c: S, s: S, p0: &Vector3<S>) -> Vector3<S> {
        let ax = &self.design.arms[k];
        let v = p0 - ax.pivot;
        let u = ax.axis;
        let one = S::cst(1.0);
        ax.pivot + v * c + cross(&u, &v) * s + u * (dot(&u, &v) * (one - c))
    }

    #[inline(never)]
    fn arm_point_outlined(&self, k: usize, p0: &Vector3<S>) -> Vector3<S> {
        self.arm_point(k, p0)
    }

    /// The current position of a point of arm `k` with design position `p0`.
    pub fn arm_point(&self, k: usize, p0: &Vector3<S>) -> Vector3<S> {
        let (c, s, _, _) = self.arm_angle(k);
        self.rotate(k, c, s, p0)
    }

    /// The position and velocity of a point of arm `k` with design position
    /// `p0` (the arm's angle found once).
    pub fn arm_point_and_velocity(
        &self,
        k: usize,
        p0: &Vector3<S>,
        m: &Motion<S>,
    ) -> (Vector3<S>, Vector3<S>) {
        let ax = &self.design.arms[k];
        let (c, s, r, _) = self.arm_angle(k);
        let p = self.rotate(k, c, s, p0);
        let v_o = self.velocity(self.mech.arms[k].outer, m);
        let rate = dot(&ax.axis, &cross(&r, &v_o)) / dot(&r, &r);
        (p, cross(&ax.axis, &(p - ax.pivot)) * rate)
    }

    /// The pose of arm `k`: its rotation (as a matrix) about its pivot axis.
    pub fn arm_rotation(&self, k: usize) -> nalgebra::Matrix3<S> {
        let (c, s, _, _) = self.arm_angle(k);
        let u = self.design.arms[k].axis;
        let one = S::cst(1.0);
        let mut m = nalgebra::Matrix3::<S>::zeros();
        for i in 0..3 {
            for j in 0..3 {
                let delta = if i == j { one } else { S::cst(0.0) };
                let cross_ij = match (i, j) {
                    (0, 1) => -u.z,
                    (0, 2) => u.y,
                    (1, 0) => u.z,
                    (1, 2) => -u.x,
                    (2, 0) => -u.y,
                    (2, 1) => u.x,
                    _ => S::cst(0.0),
                };
                m[(i, j)] = delta * c + cross_ij * s + u[i] * u[j] * (one - c);
            }
        }
        m
    }
}
