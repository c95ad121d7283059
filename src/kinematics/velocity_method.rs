//! The paper's velocity-vector method (Sec. 3, Eqs. 3–11), kept for
//! comparison with the exact solve. Five-link layouts only: five rods with
//! five distinct knuckle joints B_1..B_5.
//!
//! For each link i, with e_i = B_i − A_i and r_i = B_i − B0 (the paper's
//! e_AiBi and r_B0Bi), four equations (Eqs. 5–8 rearranged):
//!
//! ```text
//! e_i·v_Bi = 0
//! v_Bi,x − v_B0,x − r_i,z ω_y + r_i,y ω_z = 0
//! v_Bi,y − v_B0,y + r_i,z ω_x − r_i,x ω_z = 0
//! v_Bi,z − ω_x r_i,y + ω_y r_i,x = v_B0,z
//! ```
//!
//! 20 equations \[A\]{q} = {f} (Eq. 9) in the 20 unknowns
//! q = (v_B1, …, v_B5, v_B0,x, v_B0,y, ω), the input v_B0,z = 1 per mm of
//! travel. Every point of the knuckle is then moved by its own velocity
//! times the step (Eqs. 10–11, Euler's method), the joints independently:
//! nothing holds the link lengths, which drift in proportion to the step
//! (the paper's Fig. 10). \[A\] is linear in (e_i, r_i), which makes its
//! derivative with respect to a hard point (the paper's Eq. 22) a matrix of
//! ±1 entries; see [`assemble_derivative`].
//!
//! A sweep stops (an error, not a result) when any link has drifted by more
//! than [`MAX_DRIFT_MM`]: beyond that the integrated points no longer
//! describe the mechanism. The number of Euler steps is bounded by
//! [`MAX_EULER_STEPS`].

use crate::geometry::{Axis, Family, Geometry, PointId, Role, SpringMount};

/// The five links of a five-link corner.
pub const LINKS: usize = 5;
use nalgebra::{SMatrix, SVector, Vector3};

/// Number of unknowns (and equations) of the paper's Eq. (9).
pub const UNKNOWNS: usize = 20;
pub type Matrix20 = SMatrix<f64, UNKNOWNS, UNKNOWNS>;
pub type Vector20 = SVector<f64, UNKNOWNS>;

/// Index of v_B0,x in q; v_B0,y follows, then ω.
pub const V_B0X: usize = 15;
pub const V_B0Y: usize = 16;
pub const OMEGA: usize = 17;

/// Largest link-length drift a velocity-method sweep may reach, mm.
pub const MAX_DRIFT_MM: f64 = 1.0;
/// Largest number of Euler steps of one velocity-method sweep.
pub const MAX_EULER_STEPS: f64 = 2e6;

/// Length of the virtual inboard axis point used when the spin axis was
/// given by angles, mm (any length gives the same axis).
const AXIS_ARM_MM: f64 = 100.0;

/// Why the velocity method cannot run or stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VelocityError {
    #[error("the paper's velocity method (Eq. 9) is for five-link layouts (five rods with five distinct knuckle joints); this geometry is a {0}")]
    NotFiveLink(&'static str),
    #[error("the paper's velocity method meets a singular [A] (Eq. 9) at travel {travel:+.3} mm")]
    Singular { travel: f64 },
    #[error("the paper's velocity method has drifted off the mechanism at travel {travel:+.3} mm: link {link} is {drift:+.3e} mm off its length (more than the {MAX_DRIFT_MM} mm a kinematic result allows); use a smaller `sweep.step_mm` or a smaller travel range")]
    Drift {
        travel: f64,
        link: usize,
        drift: f64,
    },
    #[error("`sweep.step_mm` = {step}: the velocity method would take {steps:.0} Euler steps (at most {MAX_EULER_STEPS:e}); use a larger step")]
    TooManySteps { step: f64, steps: f64 },
}

/// The integrated points of the velocity method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityPoints {
    pub travel: f64,
    pub knuckle: [Vector3<f64>; LINKS],
    pub centre: Vector3<f64>,
    /// A point on the spin axis, inboard of the centre.
    pub axis_point: Vector3<f64>,
    /// The contact point N moved with the knuckle.
    pub contact_fixed: Vector3<f64>,
    /// A knuckle point carrying the spring (for a spring on a knuckle point).
    pub spring_point: Vector3<f64>,
}

/// Link i's chassis and knuckle point ids (five-link only).
fn ends(geo: &Geometry, i: usize) -> (PointId, PointId) {
    let r = &geo.rods()[i];
    (r.chassis, r.knuckle)
}

impl VelocityPoints {
    pub fn design(geo: &Geometry) -> VelocityPoints {
        let spring_point = match geo.spring().map(|s| s.mount) {
            Some(SpringMount::Point { point, .. }) => geo.point(point),
            _ => geo.wheel_centre(),
        };
        VelocityPoints {
            travel: 0.0,
            knuckle: std::array::from_fn(|i| geo.point(ends(geo, i).1)),
            centre: geo.wheel_centre(),
            axis_point: geo.wheel_centre() - geo.spin_axis() * AXIS_ARM_MM,
            contact_fixed: geo.contact_design(),
            spring_point,
        }
    }

    /// Signed length change of each link from design, mm.
    pub fn drift(&self, geo: &Geometry) -> [f64; LINKS] {
        std::array::from_fn(|i| {
            (self.knuckle[i] - geo.point(ends(geo, i).0)).norm() - geo.rod_length(i)
        })
    }
}

/// Refuses layouts other than the five-link.
pub fn check_layout(geo: &Geometry) -> Result<(), VelocityError> {
    if geo.family() != Family::FiveLink {
        return Err(VelocityError::NotFiveLink(geo.family().name()));
    }
    Ok(())
}

/// Writes the (e, r)-dependent entries of link `i`'s four rows.
fn fill_geometric(a: &mut Matrix20, i: usize, e: &Vector3<f64>, r: &Vector3<f64>) {
    let row = 4 * i;
    for k in 0..3 {
        a[(row, 3 * i + k)] = e[k];
    }
    a[(row + 1, OMEGA + 1)] = -r.z;
    a[(row + 1, OMEGA + 2)] = r.y;
    a[(row + 2, OMEGA)] = r.z;
    a[(row + 2, OMEGA + 2)] = -r.x;
    a[(row + 3, OMEGA)] = -r.y;
    a[(row + 3, OMEGA + 1)] = r.x;
}

/// Assembles \[A\] of Eq. (9) at the given knuckle points, and {f} for
/// v_B0,z = 1.
pub fn assemble(
    geo: &Geometry,
    knuckle: &[Vector3<f64>; LINKS],
    centre: &Vector3<f64>,
) -> (Matrix20, Vector20) {
    let mut a = Matrix20::zeros();
    let mut f = Vector20::zeros();
    for i in 0..LINKS {
        let row = 4 * i;
        fill_geometric(
            &mut a,
            i,
            &(knuckle[i] - geo.point(ends(geo, i).0)),
            &(knuckle[i] - centre),
        );
        a[(row + 1, 3 * i)] = 1.0;
        a[(row + 1, V_B0X)] = -1.0;
        a[(row + 2, 3 * i + 1)] = 1.0;
        a[(row + 2, V_B0Y)] = -1.0;
        a[(row + 3, 3 * i + 2)] = 1.0;
        f[row + 3] = 1.0;
    }
    (a, f)
}

/// ∂\[A\]/∂s for one coordinate s of a link joint (the wheel centre is
/// fixed): moving A_i changes e_i by −1 in that axis; moving B_i changes
/// e_i and r_i by +1.
pub fn assemble_derivative(geo: &Geometry, point: PointId, axis: Axis) -> Matrix20 {
    let mut d = Matrix20::zeros();
    let mut unit = Vector3::zeros();
    unit[axis.index()] = 1.0;
    for i in 0..LINKS {
        let (a, b) = ends(geo, i);
        if a == point {
            fill_geometric(&mut d, i, &(-unit), &Vector3::zeros());
        } else if b == point {
            fill_geometric(&mut d, i, &unit, &unit);
        }
    }
    d
}

/// Velocities of the knuckle per unit travel: the solution q of Eq. (9).
pub fn velocities(geo: &Geometry, p: &VelocityPoints) -> Option<Vector20> {
    let (a, f) = assemble(geo, &p.knuckle, &p.centre);
    a.lu().solve(&f)
}

/// v_B0 and ω of a solution q.
pub fn centre_twist(q: &Vector20) -> (Vector3<f64>, Vector3<f64>) {
    (
        Vector3::new(q[V_B0X], q[V_B0Y], 1.0),
        Vector3::new(q[OMEGA], q[OMEGA + 1], q[OMEGA + 2]),
    )
}

/// One Euler step of Eqs. (10–11) by `h` mm of travel.
pub fn euler_step(geo: &Geometry, p: &mut VelocityPoints, h: f64) -> Result<(), VelocityError> {
    let q = velocities(geo, p).ok_or(VelocityError::Singular { travel: p.travel })?;
    let (v0, w) = centre_twist(&q);
    for i in 0..LINKS {
        p.knuckle[i] += Vector3::new(q[3 * i], q[3 * i + 1], q[3 * i + 2]) * h;
    }
    let c = p.centre;
    p.axis_point += (v0 + w.cross(&(p.axis_point - c))) * h;
    p.contact_fixed += (v0 + w.cross(&(p.contact_fixed - c))) * h;
    p.spring_point += (v0 + w.cross(&(p.spring_point - c))) * h;
    p.centre += v0 * h;
    p.travel += h;
    Ok(())
}

/// One recorded step of a velocity-method sweep: the points, the paper's
/// velocities there, the drift.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityStep {
    pub points: VelocityPoints,
    pub q: Vector20,
    /// Signed length change of each link from design, mm.
    pub drift: [f64; LINKS],
}

/// Sweeps the travels of `spec` by Euler steps of `step_mm`, outward from
/// design in both directions (the last step before a recorded travel is
/// shortened to land on it).
pub fn sweep(
    geo: &Geometry,
    spec: &super::SweepSpec,
    step_mm: f64,
) -> Result<Vec<VelocityStep>, VelocityError> {
    check_layout(geo)?;
    let steps = (spec.max.max(0.0) + (-spec.min).max(0.0)) / step_mm;
    if !(steps <= MAX_EULER_STEPS) {
        return Err(VelocityError::TooManySteps {
            step: step_mm,
            steps,
        });
    }
    let mut out = vec![None; spec.steps];
    let split = (0..spec.steps)
        .find(|&j| spec.value(j) >= 0.0)
        .unwrap_or(spec.steps);
    let up: Vec<usize> = (split..spec.steps).collect();
    let down: Vec<usize> = (0..split).rev().collect();
    for (order, dir) in [(up, 1.0), (down, -1.0)] {
        let mut p = VelocityPoints::design(geo);
        for j in order {
            let target = spec.value(j);
            while (target - p.travel) * dir > 1e-12 {
                let h = dir * step_mm.min((target - p.travel).abs());
                euler_step(geo, &mut p, h)?;
                let drift = p.drift(geo);
                if let Some((link, d)) = drift
                    .iter()
                    .enumerate()
                    .find(|(_, d)| !(d.abs() <= MAX_DRIFT_MM))
                {
                    return Err(VelocityError::Drift {
                        travel: p.travel,
                        link: link + 1,
                        drift: *d,
                    });
                }
            }
            p.travel = target;
            let q = velocities(geo, &p).ok_or(VelocityError::Singular { travel: p.travel })?;
            out[j] = Some(VelocityStep {
                points: p,
                q,
                drift: p.drift(geo),
            });
        }
    }
    Ok(out.into_iter().flatten().collect())
}

/// Whether point `id` is a knuckle point of link i (its B_i).
pub fn knuckle_link(geo: &Geometry, id: PointId) -> Option<usize> {
    (0..LINKS).find(|&i| ends(geo, i).1 == id && geo.points()[id.index()].role == Role::Knuckle)
}
