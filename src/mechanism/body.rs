//! Bodies and what each hard point rides on.
//!
//! * The chassis (ground) is fixed: the frame of every coordinate.
//! * A *free body* has six degrees of freedom: its pose is the position c
//!   of its reference point (design position r0) and its rotation R from
//!   design, so a point with design position p0 sits at c + R·(p0 − r0).
//!   Body 0 is the knuckle (wheel carrier); others are rockers, bars,
//!   trailing members. Their poses are the unknowns of the position solve.
//! * An *arm* (an A-arm on two chassis pivots whose outer joint is a ball
//!   joint on a free body) is a follower: the two rods from its pivots to
//!   its outer joint locate that joint exactly as the arm's hinge does, so
//!   the arm adds no unknown; its pose is the rotation about its pivot axis
//!   that carries the outer joint from design to where it is (see
//!   [`super::placement`]).
//! * The steering input ([`Steering`]): a set of chassis points translating
//!   together along a direction by the input s (a rack: a prismatic joint
//!   driven by the rack travel).

use super::PointId;
use nalgebra::Vector3;

/// The most free bodies a mechanism may have (the knuckle and three more:
/// a rocker, an anti-roll-bar arm, a spare), so that a solved state is a
/// fixed-size value.
pub const MAX_BODIES: usize = 4;

/// What a hard point is attached to; it decides how the point moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Fixed to the chassis (the vehicle body): link inner joints, strut
    /// top mount, spring seat, hinge pivots.
    Body,
    /// A chassis point carried by the steering rack: it translates by the
    /// rack travel along the rack direction.
    Rack,
    /// Fixed to the knuckle (free body 0): link outer joints, strut bottom,
    /// wheel centre.
    Knuckle,
    /// Fixed to free body `b` ≥ 1 (a rocker, a bar).
    Part(usize),
    /// Fixed to arm `k` (an A-arm), turning with it about its pivot axis.
    Arm(usize),
    /// Declared in `[points]` but used by no element: not part of the mechanism.
    Unused,
}

impl Role {
    pub fn name(self) -> &'static str {
        match self {
            Role::Body => "body",
            Role::Rack => "rack",
            Role::Knuckle => "knuckle",
            Role::Part(_) => "moving part",
            Role::Arm(_) => "arm",
            Role::Unused => "unused",
        }
    }

    /// The free body the point is fixed to, if it is fixed to one.
    #[inline(always)]
    pub fn free_body(self) -> Option<usize> {
        match self {
            Role::Knuckle => Some(0),
            Role::Part(b) => Some(b),
            _ => None,
        }
    }

    /// The role of a point fixed to free body `b`.
    pub fn of_body(b: usize) -> Role {
        if b == 0 {
            Role::Knuckle
        } else {
            Role::Part(b)
        }
    }
}

/// One side of a joint that joins two bodies at a hard point: the chassis
/// or a free body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    Chassis,
    Body(usize),
}

impl Side {
    /// The free body, if the side is one.
    #[inline(always)]
    pub fn free_body(self) -> Option<usize> {
        match self {
            Side::Chassis => None,
            Side::Body(b) => Some(b),
        }
    }
}

/// A free body.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Body {
    pub name: String,
    /// The point whose design position is the pose's reference r0.
    pub reference: PointId,
}

/// An A-arm: two chassis pivots and an outer ball joint on a free body.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Arm {
    pub name: String,
    pub pivots: [PointId; 2],
    pub outer: PointId,
    /// Points fixed to the arm body.
    pub points: Vec<PointId>,
    /// Its two rods (indices into the rod table, which are also the
    /// indices of their distance joints).
    pub rods: [usize; 2],
}

/// Where the steering input comes from.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SteeringKind {
    /// A steering rack: sweepable (`[sweep] rack`).
    Rack,
    /// No rack: a lateral motion of the chassis point of this rod (the toe
    /// link), used only to find the virtual steering axis.
    ToeLink { rod: usize },
}

/// The steering input: chassis points moving together along `direction`
/// (their positions move with the input only for a rack; a toe link's
/// point moves in velocity only, the input staying 0).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Steering {
    pub kind: SteeringKind,
    pub points: Vec<PointId>,
    /// Unit vector in the geometry's frame; + input moves the points along it.
    pub direction: Vector3<f64>,
}

impl Steering {
    /// Whether the steering input is a rack (sweepable).
    pub fn is_rack(&self) -> bool {
        self.kind == SteeringKind::Rack
    }
}
