//! The paper's velocity-vector method (Sec. 3, Eqs. 3–11), kept for
//! comparison with the exact solve.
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
//! 20 equations [A]{q} = {f} (Eq. 9) in the 20 unknowns
//! q = (v_B1, …, v_B5, v_B0,x, v_B0,y, ω), the input v_B0,z = 1 per mm of
//! travel. Every point of the knuckle is then moved by its own velocity
//! times the step (Eqs. 10–11, Euler's method), the joints independently:
//! nothing holds the link lengths, which drift in proportion to the step
//! (the paper's Fig. 10). [A] is linear in (e_i, r_i), which makes its
//! derivative with respect to a hard point (the paper's Eq. 22) a matrix of
//! ±1 entries; see [`assemble_derivative`].

use crate::geometry::{Axis, Geometry, PointId, LINKS};
use crate::metrics::{evaluate_parts, KnuckleParts, StepMetrics};
use nalgebra::{SMatrix, SVector, Vector3};

/// Number of unknowns (and equations) of the paper's Eq. (9).
pub const UNKNOWNS: usize = 20;
pub type Matrix20 = SMatrix<f64, UNKNOWNS, UNKNOWNS>;
pub type Vector20 = SVector<f64, UNKNOWNS>;

/// Index of v_B0,x in q; v_B0,y follows, then ω.
pub const V_B0X: usize = 15;
pub const V_B0Y: usize = 16;
pub const OMEGA: usize = 17;

/// Length of the virtual inboard axis point used when the spin axis was
/// given by angles, mm (any length gives the same axis).
const AXIS_ARM_MM: f64 = 100.0;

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
}

impl VelocityPoints {
    pub fn design(geo: &Geometry) -> VelocityPoints {
        VelocityPoints {
            travel: 0.0,
            knuckle: geo.knuckle,
            centre: geo.wheel_centre,
            axis_point: geo.wheel_centre - geo.spin_axis * AXIS_ARM_MM,
            contact_fixed: geo.contact_design,
        }
    }

    /// Signed length change of each link from design, mm.
    pub fn drift(&self, geo: &Geometry) -> [f64; LINKS] {
        std::array::from_fn(|i| (self.knuckle[i] - geo.chassis[i]).norm() - geo.link_lengths[i])
    }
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

/// Assembles [A] of Eq. (9) at the given knuckle points, and {f} for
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
            &(knuckle[i] - geo.chassis[i]),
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

/// ∂[A]/∂s for one hard-point coordinate s of A1..A5 or B1..B5 (B0 fixed):
/// moving A_i changes e_i by −1 in that axis; moving B_i changes e_i and r_i
/// by +1.
pub fn assemble_derivative(point: PointId, axis: Axis) -> Matrix20 {
    let mut d = Matrix20::zeros();
    let mut unit = Vector3::zeros();
    unit[axis.index()] = 1.0;
    match point {
        PointId::A(i) => fill_geometric(&mut d, i, &(-unit), &Vector3::zeros()),
        PointId::B(i) => fill_geometric(&mut d, i, &unit, &unit),
        PointId::B0 => {}
    }
    d
}

/// Velocities of the knuckle per unit travel: the solution q of Eq. (9).
pub fn velocities(geo: &Geometry, p: &VelocityPoints) -> Option<Vector20> {
    let (a, f) = assemble(geo, &p.knuckle, &p.centre);
    a.lu().solve(&f)
}

/// Why the velocity method stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the paper's velocity method meets a singular [A] (Eq. 9) at travel {travel:+.3} mm")]
pub struct SingularSystem {
    pub travel: f64,
}

/// One Euler step of Eqs. (10–11) by `h` mm of travel.
pub fn euler_step(geo: &Geometry, p: &mut VelocityPoints, h: f64) -> Result<(), SingularSystem> {
    let q = velocities(geo, p).ok_or(SingularSystem { travel: p.travel })?;
    let v0 = Vector3::new(q[V_B0X], q[V_B0Y], 1.0);
    let w = Vector3::new(q[OMEGA], q[OMEGA + 1], q[OMEGA + 2]);
    for i in 0..LINKS {
        p.knuckle[i] += Vector3::new(q[3 * i], q[3 * i + 1], q[3 * i + 2]) * h;
    }
    let c = p.centre;
    p.axis_point += (v0 + w.cross(&(p.axis_point - c))) * h;
    p.contact_fixed += (v0 + w.cross(&(p.contact_fixed - c))) * h;
    p.centre += v0 * h;
    p.travel += h;
    Ok(())
}

/// The kinematic parameters of the velocity method's points, with the
/// velocities of Eq. (9) at those points.
pub fn metrics(geo: &Geometry, p: &VelocityPoints) -> Result<StepMetrics, SingularSystem> {
    let q = velocities(geo, p).ok_or(SingularSystem { travel: p.travel })?;
    let v0 = Vector3::new(q[V_B0X], q[V_B0Y], 1.0);
    let w = Vector3::new(q[OMEGA], q[OMEGA + 1], q[OMEGA + 2]);
    let s = geo.spring.link;
    let drift = p.drift(geo);
    let parts = KnuckleParts {
        travel: p.travel,
        centre: p.centre,
        spin_axis: (p.centre - p.axis_point).normalize(),
        contact_fixed: p.contact_fixed,
        contact_fixed_velocity: v0 + w.cross(&(p.contact_fixed - p.centre)),
        spring_joint: p.knuckle[s],
        spring_joint_velocity: Vector3::new(q[3 * s], q[3 * s + 1], q[3 * s + 2]),
        angular_velocity: w,
        link_error: drift.iter().fold(0.0, |m, d| m.max(d.abs())),
    };
    Ok(evaluate_parts(geo, &parts))
}

/// One recorded step of a velocity-method sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityStep {
    pub metrics: StepMetrics,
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
) -> Result<Vec<VelocityStep>, SingularSystem> {
    let mut out = vec![None; spec.steps];
    let split = (0..spec.steps)
        .find(|&j| spec.travel(j) >= 0.0)
        .unwrap_or(spec.steps);
    let up: Vec<usize> = (split..spec.steps).collect();
    let down: Vec<usize> = (0..split).rev().collect();
    for (order, dir) in [(up, 1.0), (down, -1.0)] {
        let mut p = VelocityPoints::design(geo);
        for j in order {
            let target = spec.travel(j);
            while (target - p.travel) * dir > 1e-12 {
                let h = dir * step_mm.min((target - p.travel).abs());
                euler_step(geo, &mut p, h)?;
            }
            p.travel = target;
            out[j] = Some(VelocityStep {
                metrics: metrics(geo, &p)?,
                drift: p.drift(geo),
            });
        }
    }
    Ok(out.into_iter().flatten().collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::load_geometry;

    /// At design the paper's 20×20 system gives the same twist as the
    /// exact 6×6 one (both are the same velocity relations); 1e-10 is rounding.
    #[test]
    fn design_velocities_equal_the_exact_twist() {
        let f = load_geometry(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/configs/five_link.toml"
        )))
        .expect("the reference geometry loads");
        let g = &f.geometry;
        let q = velocities(g, &VelocityPoints::design(g)).expect("[A] is regular at design");
        let st = crate::kinematics::KinematicState::design(g, &Default::default())
            .expect("the design assembles");
        assert!((q[V_B0X] - st.twist.linear.x).abs() < 1e-10);
        assert!((q[V_B0Y] - st.twist.linear.y).abs() < 1e-10);
        for k in 0..3 {
            assert!((q[OMEGA + k] - st.twist.angular[k]).abs() < 1e-12);
        }
        let v_b1 = st.twist.velocity_of(&g.knuckle[0], &g.wheel_centre);
        assert!((Vector3::new(q[0], q[1], q[2]) - v_b1).norm() < 1e-10);
    }
}
