//! The tangent (forward-mode derivative) of every kinematic parameter at
//! one solved step, for one direction: a hard-point coordinate or travel.
//! See the module docs of [`crate::sensitivity`] for the maths; the
//! per-parameter formulas are the derivatives of those in
//! [`crate::metrics`].

use crate::conventions::DEG_PER_RAD;
use crate::geometry::{Coordinate, Geometry, PointId, LINKS};
use crate::kinematics::twist::Twist;
use crate::kinematics::KinematicState;
use crate::metrics::wheel::angle_changes;
use crate::metrics::StepMetrics;
use nalgebra::{Vector3, Vector6};

/// A hard-point coordinate moved directly (design position of A_i or B_i).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Direct {
    None,
    Chassis(usize, usize),
    Knuckle(usize, usize),
}

impl Direct {
    /// The direct term of a link-joint coordinate; `None` for B0.
    pub fn of(c: Coordinate) -> Option<Direct> {
        match c.point {
            PointId::A(i) => Some(Direct::Chassis(i, c.axis.index())),
            PointId::B(i) => Some(Direct::Knuckle(i, c.axis.index())),
            PointId::B0 => None,
        }
    }
}

/// The derivatives at one step in one direction: every parameter (in the
/// units of [`StepMetrics`], per mm of the direction) and the twist.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tangent {
    pub metrics: StepMetrics,
    pub twist: Twist,
}

fn unit(k: usize) -> Vector3<f64> {
    let mut u = Vector3::zeros();
    u[k] = 1.0;
    u
}

/// Everything at one solved step that the tangents of every direction
/// share, computed once per step.
#[derive(Debug, Clone, Copy)]
pub struct StepBasis<'a> {
    geo: &'a Geometry,
    st: &'a KinematicState,
    /// Link unit vectors ê_i, lengths |e_i|, design units ê_i,0 and joint velocities v_Bi.
    eh: [Vector3<f64>; LINKS],
    len: [f64; LINKS],
    eh0: [Vector3<f64>; LINKS],
    v_b: [Vector3<f64>; LINKS],
    /// Spin axis and its rate.
    a: Vector3<f64>,
    a_dot: Vector3<f64>,
    /// Contact point: the disc's downward direction u, |u|, û.
    un: f64,
    uh: Vector3<f64>,
    s13: f64,
    /// Knuckle-fixed contact point and its velocity.
    nk: Vector3<f64>,
    v_n: Vector3<f64>,
    /// Spring point C, spring unit vector, length, velocity of C.
    ush: Vector3<f64>,
    l: f64,
    v_c: Vector3<f64>,
}

impl<'a> StepBasis<'a> {
    pub fn new(geo: &'a Geometry, st: &'a KinematicState) -> StepBasis<'a> {
        let c = st.pose.centre;
        let (v, w) = (st.twist.linear, st.twist.angular);
        let mut eh = [Vector3::zeros(); LINKS];
        let mut len = [0.0; LINKS];
        let mut eh0 = [Vector3::zeros(); LINKS];
        let mut v_b = [Vector3::zeros(); LINKS];
        for j in 0..LINKS {
            let e = st.points[j] - geo.chassis[j];
            len[j] = e.norm();
            eh[j] = e / len[j];
            eh0[j] = (geo.knuckle[j] - geo.chassis[j]) / geo.link_lengths[j];
            v_b[j] = v + w.cross(&(st.points[j] - c));
        }
        let ax = &geo.axes;
        let a = st.pose.direction(&geo.spin_axis);
        let u = -ax.up + a * a.dot(&ax.up);
        let un = u.norm();
        let uh = u / un;
        let n = c + uh * geo.radius;
        let nk = st.pose.point(&geo.wheel_centre, &geo.contact_design);
        let s = geo.spring.link;
        let cpt = geo.chassis[s] + (st.points[s] - geo.chassis[s]) * geo.spring.at;
        let us = cpt - geo.spring.body;
        let l = us.norm();
        StepBasis {
            geo,
            st,
            eh,
            len,
            eh0,
            v_b,
            a,
            a_dot: w.cross(&a),
            un,
            uh,
            s13: (c - n).dot(&ax.outward) / geo.radius,
            nk,
            v_n: v + w.cross(&(nk - c)),
            ush: us / l,
            l,
            v_c: v_b[s] * geo.spring.at,
        }
    }

    /// The pose change (δc, δθ) per unit of coordinate `direct`: −φ·J⁻¹e_i.
    pub fn pose_change(&self, direct: Direct) -> Vector6<f64> {
        let (i, phi) = match direct {
            Direct::None => return Vector6::zeros(),
            Direct::Chassis(i, k) => (i, -self.eh[i][k] + self.eh0[i][k]),
            Direct::Knuckle(i, k) => (i, self.st.pose.rot.tr_mul(&self.eh[i])[k] - self.eh0[i][k]),
        };
        let mut rhs = Vector6::zeros();
        rhs[i] = -phi;
        self.st.lu.solve(&rhs)
    }

    /// Derivatives of every parameter for the state change `dpose`
    /// (δc, δθ), the direct hard-point term `direct`, and d(travel) `dtravel`.
    pub fn tangent(&self, dpose: &Vector6<f64>, direct: Direct, dtravel: f64) -> Tangent {
        let (geo, st) = (self.geo, self.st);
        let c = st.pose.centre;
        let dc = Vector3::new(dpose[0], dpose[1], dpose[2]);
        let dth = Vector3::new(dpose[3], dpose[4], dpose[5]);
        let w = st.twist.angular;
        let moved = |p: &Vector3<f64>| dc + dth.cross(&(p - c));

        // Joint changes and the twist derivative.
        let mut d_b = [Vector3::zeros(); LINKS];
        let mut d_a = [Vector3::zeros(); LINKS];
        let mut djt = Vector6::zeros();
        for j in 0..LINKS {
            d_b[j] = moved(&st.points[j]);
            match direct {
                Direct::Knuckle(i, k) if i == j => d_b[j] += st.pose.rot.column(k),
                Direct::Chassis(i, k) if i == j => d_a[j] = unit(k),
                _ => {}
            }
            let eh = self.eh[j];
            let de = d_b[j] - d_a[j];
            let deh = (de - eh * eh.dot(&de)) / self.len[j];
            djt[j] = deh.dot(&self.v_b[j]) + eh.dot(&w.cross(&(d_b[j] - dc)));
        }
        let dtw = Twist::from_vector(&st.lu.solve(&(-djt)));
        let (dv, dw) = (dtw.linear, dtw.angular);
        let ax = &geo.axes;

        // Spin axis, camber, toe and their rates.
        let (a, a_dot) = (self.a, self.a_dot);
        let da = dth.cross(&a);
        let (d_camber, d_toe) = angle_changes(ax, &a, &da);
        let da_dot = dw.cross(&a) + w.cross(&da);
        let az = a.dot(&ax.up);
        let f = 1.0 / (1.0 - az * az).sqrt();
        let d_camber_rate =
            -da_dot.dot(&ax.up) * f - a_dot.dot(&ax.up) * az * da.dot(&ax.up) * f * f * f;
        let (af, ao) = (a.dot(&ax.forward), a.dot(&ax.outward));
        let (adf, ado) = (a_dot.dot(&ax.forward), a_dot.dot(&ax.outward));
        let (daf, dao) = (da.dot(&ax.forward), da.dot(&ax.outward));
        let num = adf * ao - af * ado;
        let den = af * af + ao * ao;
        let dnum =
            da_dot.dot(&ax.forward) * ao + adf * dao - daf * ado - af * da_dot.dot(&ax.outward);
        let dden = 2.0 * (af * daf + ao * dao);
        let d_toe_rate = (dnum * den - num * dden) / (den * den);

        // Contact point (lowest point of the disc) and Eq. (13) camber.
        let uh = self.uh;
        let du = a * da.dot(&ax.up) + da * az;
        let d_n = dc + (du - uh * uh.dot(&du)) * (geo.radius / self.un);
        let d_camber13 =
            ((dc - d_n).dot(&ax.outward) / geo.radius) / (1.0 - self.s13 * self.s13).sqrt();

        // Roll centre, Eq. (18), with N fixed to the knuckle.
        let nk = self.nk;
        let d_nk = moved(&nk);
        let v_n = self.v_n;
        let dv_n = dv + dw.cross(&(nk - c)) + w.cross(&(d_nk - dc));
        let lat = geo.frame.left();
        let (vy, vz, ny) = (v_n.dot(&lat), v_n.dot(&ax.up), nk.dot(&lat));
        let d_rch = (dv_n.dot(&lat) * ny + vy * d_nk.dot(&lat)) / vz
            - vy * ny * dv_n.dot(&ax.up) / (vz * vz);

        // Spring point, length, motion ratio.
        let s = geo.spring.link;
        let at = geo.spring.at;
        let d_c = d_a[s] + (d_b[s] - d_a[s]) * at;
        let ush = self.ush;
        let dv_c = (dv + dw.cross(&(st.points[s] - c)) + w.cross(&(d_b[s] - dc))) * at;
        let d_ush = (d_c - ush * ush.dot(&d_c)) / self.l;
        let d_mr = -(d_ush.dot(&self.v_c) + ush.dot(&dv_c));

        Tangent {
            metrics: StepMetrics {
                travel: dtravel,
                wheel_centre: dc,
                contact_point: d_n,
                half_track_change: d_n.dot(&ax.outward),
                camber_deg: d_camber * DEG_PER_RAD,
                camber_eq13_deg: d_camber13 * DEG_PER_RAD,
                toe_deg: d_toe * DEG_PER_RAD,
                roll_centre_height: d_rch,
                spring_point: d_c,
                spring_length: ush.dot(&d_c),
                motion_ratio: d_mr,
                camber_gain_deg_per_mm: d_camber_rate * DEG_PER_RAD,
                bump_steer_deg_per_mm: d_toe_rate * DEG_PER_RAD,
                link_length_error: 0.0,
            },
            twist: dtw,
        }
    }

    /// Derivatives of every parameter per unit of coordinate `direct`.
    pub fn coordinate(&self, direct: Direct) -> Tangent {
        self.tangent(&self.pose_change(direct), direct, 0.0)
    }

    /// Derivatives of every parameter per unit of travel (dx = τ).
    pub fn travel(&self) -> Tangent {
        self.tangent(&self.st.twist.to_vector(), Direct::None, 1.0)
    }
}

/// Derivatives of every parameter at `st` per unit of coordinate `direct`.
pub fn coordinate_tangent(geo: &Geometry, st: &KinematicState, direct: Direct) -> Tangent {
    StepBasis::new(geo, st).coordinate(direct)
}

/// Derivatives of every parameter at `st` per unit of travel (dx = τ).
pub fn travel_tangent(geo: &Geometry, st: &KinematicState) -> Tangent {
    StepBasis::new(geo, st).travel()
}
