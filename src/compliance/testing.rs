//! Checks every element kind's own test runs: rows, reactions and
//! wrenches against central differences on two bodies in turned poses.

use super::data::Values;
use super::placed::{BodyPose, Placed, Wrenches};
use super::rotation::log;
use super::Part;
use crate::math::Dual;
use nalgebra::{Rotation3, Vector3};

const N: usize = 12;

/// A knuckle and an arm, each turned and moved from design, and a point
/// table: 0 a ball joint, 1 a chassis point, 2 a knuckle point, 3 an arm
/// point, 4 and 5 the arm's pivots, 6 the wheel centre, 7 a spring seat.
pub fn two_bodies() -> (Vec<Vector3<f64>>, Vec<BodyPose>, Values) {
    let origins = vec![
        Vector3::new(-40.0, 910.0, -26.0),
        Vector3::new(-10.0, 500.0, -40.0),
    ];
    let turn = |o: Vector3<f64>, dc: [f64; 3], w: [f64; 3]| {
        let rot = Rotation3::from_scaled_axis(Vector3::from(w)).into_inner();
        BodyPose {
            centre: o + Vector3::from(dc),
            rot,
            theta: log(&rot),
        }
    };
    let poses = vec![
        turn(origins[0], [3.0, -2.0, 40.0], [0.02, -0.03, 0.05]),
        turn(origins[1], [0.5, 1.0, 20.0], [-0.04, 0.01, 0.03]),
    ];
    let points = [
        [-36.0, 787.0, -118.0],
        [-250.0, 448.0, 54.0],
        [-176.0, 821.0, -16.0],
        [97.0, 543.0, -47.0],
        [223.0, 307.0, 0.0],
        [-223.0, 307.0, 0.0],
        [-40.0, 910.0, -26.0],
        [104.0, 510.0, 197.0],
    ]
    .map(Vector3::from)
    .to_vec();
    let data = Values {
        points,
        rates: Vec::new(),
        preloads: Vec::new(),
    };
    (origins, poses, data)
}

/// The poses with body `k` moved exactly by (δc, exp(φ)).
fn moved(poses: &[BodyPose], k: usize, d: &[f64; 6]) -> Vec<BodyPose> {
    let mut out = poses.to_vec();
    let r = Rotation3::from_scaled_axis(Vector3::new(d[3], d[4], d[5])).into_inner() * poses[k].rot;
    out[k] = BodyPose {
        centre: poses[k].centre + Vector3::new(d[0], d[1], d[2]),
        rot: r,
        theta: log(&r),
    };
    out
}

type Eval = (Vec<f64>, [[f64; 6]; 2]);

fn eval(
    part: &Part,
    origins: &[Vector3<f64>],
    poses: &[BodyPose],
    data: &Values,
    lam: &[f64],
) -> Eval {
    let pl = Placed::<f64>::new(origins, poses, &[0.0; N]);
    let mut w = Wrenches::zero();
    let mut rows = vec![0.0; part.rows()];
    part.add(&pl, data, lam, &mut w, &mut rows);
    (rows, [w.w[0], w.w[1]])
}

/// Rows and wrenches as duals: their derivatives along the 12 increments.
fn tangent(
    part: &Part,
    origins: &[Vector3<f64>],
    poses: &[BodyPose],
    data: &Values,
    lam: &[f64],
) -> (Vec<[f64; N]>, Vec<[f64; N]>) {
    let dq: Vec<Dual<N>> = (0..N).map(|k| Dual::variable(0.0, k)).collect();
    let pl = Placed::<Dual<N>>::new(origins, poses, &dq);
    let mut w = Wrenches::zero();
    let lam: Vec<Dual<N>> = lam.iter().map(|&l| Dual::new(l, [0.0; N])).collect();
    let mut rows = vec![Dual::new(0.0, [0.0; N]); part.rows()];
    part.add(&pl, data, &lam, &mut w, &mut rows);
    let ws = (0..2)
        .flat_map(|b| (0..6).map(move |i| (b, i)))
        .map(|(b, i)| w.w[b][i].eps)
        .collect();
    (rows.iter().map(|r| r.eps).collect(), ws)
}

/// Central differences of `f` along increment lane `j` (h = 1e-6 mm or rad).
fn central<T>(
    poses: &[BodyPose],
    j: usize,
    f: impl Fn(&[BodyPose]) -> T,
    sub: impl Fn(&T, &T) -> Vec<f64>,
) -> Vec<f64> {
    let h = 1e-6;
    let mut d = [0.0; 6];
    d[j % 6] = h;
    let plus = f(&moved(poses, j / 6, &d));
    d[j % 6] = -h;
    let minus = f(&moved(poses, j / 6, &d));
    sub(&plus, &minus).iter().map(|v| v / (2.0 * h)).collect()
}

fn close(a: f64, b: f64, scale: f64, what: &str) {
    // Central differences with h = 1e-6 on lever arms of ~1e3 mm: the
    // truncation is O(h²·|f'''|) ≈ 1e-9 relative; rounding 1e-16·|f|/h.
    assert!(
        (a - b).abs() <= 1e-6 * scale,
        "{what}: {a} vs {b} (scale {scale})"
    );
}

/// A rigid joint: its rows' derivatives match differences, and its
/// reaction wrenches are (∂c/∂q)ᵀλ.
#[allow(clippy::needless_range_loop)] // lane j indexes rows and wrenches alike
pub fn check_rigid(part: &Part, origins: &[Vector3<f64>], poses: &[BodyPose], data: &Values) {
    let lam: Vec<f64> = (0..part.rows()).map(|i| 100.0 + 37.0 * i as f64).collect();
    let (jac, _) = tangent(part, origins, poses, data, &lam);
    for j in 0..N {
        let fd = central(
            poses,
            j,
            |p| eval(part, origins, p, data, &lam).0,
            |a, b| a.iter().zip(b).map(|(x, y)| x - y).collect(),
        );
        for (r, v) in fd.iter().enumerate() {
            close(
                jac[r][j],
                *v,
                1e3,
                &format!("{} row {r} lane {j}", part.name()),
            );
        }
    }
    let (_, w) = eval(part, origins, poses, data, &lam);
    for j in 0..N {
        let jt_lam: f64 = (0..part.rows()).map(|r| jac[r][j] * lam[r]).sum();
        let got = w[j / 6][j % 6];
        assert!(
            (got - jt_lam).abs() < 1e-9 * (1.0 + jt_lam.abs()),
            "{} reaction lane {j}: {got} vs {jt_lam}",
            part.name()
        );
    }
    assert!(
        jac.iter().any(|r| r.iter().any(|v| v.abs() > 0.1)),
        "rows depend on the poses"
    );
}

/// A compliant element: its wrench is −∂E/∂q, and its dual tangent matches
/// differences of the wrench.
pub fn check_compliant(part: &Part, origins: &[Vector3<f64>], poses: &[BodyPose], data: &Values) {
    let energy = |p: &[BodyPose]| part.energy(&Placed::<f64>::new(origins, p, &[0.0; N]), data);
    let (_, w) = eval(part, origins, poses, data, &[]);
    let (_, tan) = tangent(part, origins, poses, data, &[]);
    let scale = w.iter().flatten().fold(1.0f64, |m, v| m.max(v.abs()));
    for j in 0..N {
        let de = central(poses, j, energy, |a, b| vec![a - b]);
        close(
            -de[0],
            w[j / 6][j % 6],
            scale,
            &format!("{} wrench lane {j}", part.name()),
        );
        let dw = central(
            poses,
            j,
            |p| eval(part, origins, p, data, &[]).1,
            |a, b| (0..N).map(|i| a[i / 6][i % 6] - b[i / 6][i % 6]).collect(),
        );
        let tscale = tan.iter().flatten().fold(1.0f64, |m, v| m.max(v.abs()));
        for i in 0..N {
            close(
                tan[i][j],
                dw[i],
                tscale,
                &format!("{} tangent ({i}, {j})", part.name()),
            );
        }
    }
    assert!(scale > 1.0, "the element loads the bodies in this pose");
}
