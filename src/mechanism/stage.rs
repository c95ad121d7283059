//! Stages: the position solve body by body.
//!
//! A joint's rows depend on the poses of the bodies it joins; it belongs to
//! the stage of the latest of them (bodies are numbered in the order the
//! model declares them, the knuckle first). Each stage is then a square
//! system of six rows in its own body's six unknowns, given the earlier
//! bodies: the knuckle's five constraint equations and the wheel-centre
//! height (the driving input, [`super::height`]); a rocker's hinge (five)
//! and the pushrod from the knuckle or an arm (one). The Jacobian of the
//! whole mechanism is block lower-triangular in this order, so the stages
//! are solved, and their twists and sensitivities found, one after the
//! other with 6×6 factors (`Lu6`, crate-internal); the right-hand side of a later
//! stage carries the earlier bodies' motion through the joints' rates.
//!
//! At design each stage's constraint rows must be independent (else the
//! left null vectors of their Jacobian name the joints that are redundant)
//! and the stage's six rows regular (the knuckle: its height row is not a
//! combination of the constraints, or bump travel is locked).

use super::joint::Linear;
use super::lu::Rows6;
use super::{
    height, Design, Lu6, Mechanism, MechanismError, Motion, Placement, Pose, Twist, MAX_BODIES,
};
use crate::math::Real;
use nalgebra::{DMatrix, Vector6};

/// Rows of one stage.
pub const STAGE_ROWS: usize = 6;
/// Relative singular-value threshold for rank: far above rounding (1e-16),
/// far below any real mechanism's conditioning.
const RANK_TOL: f64 = 1e-9;
/// Moment columns are scaled by this (1/mm) so every column is O(1).
const MOMENT_SCALE: f64 = 1e-3;

/// The rows one body's stage solves.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Stage {
    /// The free body whose pose the stage finds.
    pub body: usize,
    /// Its joints, in row order, with the row each starts at.
    pub joints: Vec<(usize, usize)>,
    /// Whether the last row is the wheel-centre height (the knuckle's stage).
    pub driven: bool,
}

/// Residual, Jacobian rows and steering partials of a stage at a pose.
#[derive(Debug, Clone, Copy)]
pub struct StageRows {
    pub value: [f64; STAGE_ROWS],
    pub jac: Rows6,
    pub ds: [f64; STAGE_ROWS],
}

impl Default for StageRows {
    fn default() -> Self {
        StageRows {
            value: [0.0; STAGE_ROWS],
            jac: [[0.0; 6]; 6],
            ds: [0.0; STAGE_ROWS],
        }
    }
}

impl Stage {
    /// The number of constraint rows (without the driving row).
    pub fn constraint_rows(&self) -> usize {
        if self.driven {
            STAGE_ROWS - 1
        } else {
            STAGE_ROWS
        }
    }
}

/// Assigns every joint to its stage and checks each stage's row count.
pub fn build(mech: &Mechanism) -> Result<Vec<Stage>, MechanismError> {
    let arm_body = |k: usize| mech.roles[mech.arms[k].outer.index()].free_body();
    let mut stages: Vec<Stage> = (0..mech.bodies.len())
        .map(|b| Stage {
            body: b,
            joints: Vec::new(),
            driven: b == 0,
        })
        .collect();
    let mut rows = vec![0usize; mech.bodies.len()];
    for (j, joint) in mech.joints.iter().enumerate() {
        let body =
            joint
                .stage_body(&mech.roles, &arm_body)
                .ok_or_else(|| MechanismError::NoBody {
                    joint: joint.describe(),
                })?;
        stages[body].joints.push((j, rows[body]));
        rows[body] += joint.rows();
    }
    for (b, st) in stages.iter().enumerate() {
        if rows[b] != st.constraint_rows() {
            let detail = st
                .joints
                .iter()
                .map(|(j, _)| {
                    let joint = &mech.joints[*j];
                    format!("{} ({})", joint.describe(), joint.rows())
                })
                .collect::<Vec<_>>()
                .join(", ");
            return Err(MechanismError::ConstraintCount {
                body: mech.bodies[b].name.clone(),
                needed: st.constraint_rows(),
                found: rows[b],
                detail: if detail.is_empty() {
                    "none".into()
                } else {
                    detail
                },
            });
        }
    }
    Ok(stages)
}

impl Mechanism {
    /// Residual of stage `k`'s rows at `poses` (the stage body's and every
    /// earlier one's), generic over the scalar.
    #[inline]
    pub fn stage_residual<S: Real>(
        &self,
        k: usize,
        design: &Design<S>,
        poses: &[Pose<S>],
        rack: S,
        travel: S,
        out: &mut [S; STAGE_ROWS],
    ) {
        let st = &self.stages[k];
        let pl = Placement {
            mech: self,
            design,
            poses,
            rack,
        };
        for &(j, at) in &st.joints {
            let joint = &self.joints[j];
            joint.residual(&design.joints[j], &pl, &mut out[at..at + joint.rows()]);
        }
        if st.driven {
            out[STAGE_ROWS - 1] = height::residual(&pl, travel);
        }
    }

    /// The motion rates Φ̇ of stage `k`'s rows for the motion `m`.
    #[inline]
    pub fn stage_rates<S: Real>(
        &self,
        k: usize,
        design: &Design<S>,
        poses: &[Pose<S>],
        rack: S,
        m: &Motion<S>,
        out: &mut [S; STAGE_ROWS],
    ) {
        let st = &self.stages[k];
        let pl = Placement {
            mech: self,
            design,
            poses,
            rack,
        };
        for &(j, at) in &st.joints {
            let joint = &self.joints[j];
            joint.rates(&design.joints[j], &pl, m, &mut out[at..at + joint.rows()]);
        }
        if st.driven {
            out[STAGE_ROWS - 1] = height::rate(&pl, m);
        }
    }

    /// Residual, Jacobian rows (for the stage's body) and ∂Φ/∂s of stage `k`.
    #[inline]
    pub fn linearise_stage(
        &self,
        k: usize,
        design: &Design<f64>,
        poses: &[Pose<f64>],
        rack: f64,
        travel: f64,
        out: &mut StageRows,
    ) {
        self.linearise_stage_with(k, design, poses, rack, travel, out, true)
    }

    /// As [`Mechanism::linearise_stage`]; with `rows` false only the
    /// residual (a chord step's), by the same arithmetic.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn linearise_stage_with(
        &self,
        k: usize,
        design: &Design<f64>,
        poses: &[Pose<f64>],
        rack: f64,
        travel: f64,
        out: &mut StageRows,
        rows: bool,
    ) {
        let st = &self.stages[k];
        let pl = Placement {
            mech: self,
            design,
            poses,
            rack,
        };
        let pose = &poses[st.body];
        let shift = self.steering.as_ref().map(|s| s.direction * rack);
        if !rows && design.kernel_stage[k] {
            // The residual of prepared rods alone (the same arithmetic).
            for r in &design.stage_rods[k] {
                if let Some(kr) = &r.kernel {
                    let (_, e) = kr.span(pose, shift);
                    out.value[r.row] = e.norm() - kr.length;
                }
            }
            if st.driven {
                out.value[STAGE_ROWS - 1] = height::residual(&pl, travel);
            }
            return;
        }
        for r in &design.stage_rods[k] {
            let at = r.row;
            let Some(kr) = &r.kernel else {
                let (value, row, ds) = r.design.linearise(&pl, st.body, rows);
                out.value[at] = value;
                if rows {
                    out.jac[at] = row;
                    out.ds[at] = ds;
                }
                continue;
            };
            // The arithmetic of `DistanceDesign::linearise` for this case.
            let (rel, e) = kr.span(pose, shift);
            let length = e.norm();
            out.value[at] = length - kr.length;
            if rows {
                let u = e / length;
                let m = rel.cross(&u);
                out.jac[at] = [u.x, u.y, u.z, m.x, m.y, m.z];
                out.ds[at] = match (&self.steering, kr.input) {
                    (Some(st), true) => -u.dot(&st.direction),
                    _ => 0.0,
                };
            }
        }
        for &(j, at) in &st.joints {
            let joint = &self.joints[j];
            if matches!(joint, super::Joint::Distance(_)) {
                continue;
            }
            let n = joint.rows();
            joint.linearise(
                &design.joints[j],
                &pl,
                st.body,
                Linear {
                    value: &mut out.value[at..at + n],
                    jac: &mut out.jac[at..at + n],
                    ds: &mut out.ds[at..at + n],
                    rows,
                },
            );
        }
        if st.driven {
            let (v, row) = height::linearise(&pl, travel);
            out.value[STAGE_ROWS - 1] = v;
            out.jac[STAGE_ROWS - 1] = row;
            out.ds[STAGE_ROWS - 1] = 0.0;
        }
    }

    /// The element behind row `row` of stage `k`, for messages.
    pub fn row_name(&self, k: usize, row: usize) -> String {
        let st = &self.stages[k];
        for &(j, at) in &st.joints {
            if row >= at && row < at + self.joints[j].rows() {
                return self.joints[j].describe();
            }
        }
        if st.driven {
            "the wheel-centre height".to_string()
        } else {
            format!("body \"{}\"", self.bodies[st.body].name)
        }
    }

    /// The mobility check at design: every stage's constraints independent
    /// and its rows regular.
    pub fn check_mobility(&self, design: &Design<f64>) -> Result<(), MechanismError> {
        let poses: Vec<Pose<f64>> = design.origins.iter().map(|o| Pose::design(*o)).collect();
        let mut rows = StageRows::default();
        for (k, st) in self.stages.iter().enumerate() {
            self.linearise_stage(k, design, &poses, 0.0, 0.0, &mut rows);
            let m = st.constraint_rows();
            let scaled = |r: usize, c: usize| {
                let v = rows.jac[r][c];
                if c < 3 {
                    v
                } else {
                    v * MOMENT_SCALE
                }
            };
            let j = DMatrix::from_fn(m, 6, scaled);
            let svd = j.clone().svd(true, false);
            let smax = svd.singular_values.max();
            let rank = svd
                .singular_values
                .iter()
                .filter(|s| **s > RANK_TOL * smax)
                .count();
            if rank < m {
                let mut involved = vec![false; m];
                if let Some(u) = &svd.u {
                    // Left null vectors: the columns of U (m × m, as m ≤ 6)
                    // for the vanishing singular values.
                    for (c, s) in svd.singular_values.iter().enumerate() {
                        if *s <= RANK_TOL * smax {
                            for (r, flag) in involved.iter_mut().enumerate() {
                                if u[(r, c)].abs() > 1e-6 {
                                    *flag = true;
                                }
                            }
                        }
                    }
                }
                let mut names: Vec<String> = (0..m)
                    .filter(|r| involved[*r])
                    .map(|r| self.row_name(k, r))
                    .collect();
                names.dedup();
                return Err(MechanismError::Redundant {
                    body: self.bodies[st.body].name.clone(),
                    rank,
                    needed: m,
                    elements: names.join(", "),
                });
            }
            let full = DMatrix::from_fn(6, 6, scaled);
            let s6 = full.svd(false, false).singular_values;
            if s6.min() <= RANK_TOL * s6.max() {
                return Err(if st.driven {
                    MechanismError::LockedInBump
                } else {
                    MechanismError::DeadPoint {
                        body: self.bodies[st.body].name.clone(),
                    }
                });
            }
        }
        Ok(())
    }

    /// Every body's twist per mm of travel at design (rack held), stage by
    /// stage as the sweep finds them; for facts a model derives once from
    /// its design motion (a rocker's sense of turning in bump).
    pub fn design_bump_twists(
        &self,
        design: &Design<f64>,
    ) -> Result<[Twist<f64>; MAX_BODIES], MechanismError> {
        let poses: Vec<Pose<f64>> = design.origins.iter().map(|o| Pose::design(*o)).collect();
        let mut twists = [Twist::zero(); MAX_BODIES];
        let mut rows = StageRows::default();
        let e6 = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        for k in 0..self.stages.len() {
            self.linearise_stage(k, design, &poses, 0.0, 0.0, &mut rows);
            let lu = Lu6::factor(&rows.jac).map_err(|_| MechanismError::DeadPoint {
                body: self.bodies[k].name.clone(),
            })?;
            let rhs = if k == 0 {
                e6
            } else {
                twist_rhs(
                    self,
                    k,
                    design,
                    &poses,
                    0.0,
                    &Motion {
                        twists: &twists,
                        rack_rate: 0.0,
                        travel_rate: 1.0,
                    },
                )
            };
            twists[k] = Twist::from_vector(&lu.solve(&rhs));
        }
        Ok(twists)
    }
}

/// The stage's right-hand side for a twist: −Φ̇ with this stage's body
/// held (its twist zero) and the earlier bodies moving as `twists` says.
pub fn twist_rhs(
    mech: &Mechanism,
    k: usize,
    design: &Design<f64>,
    poses: &[Pose<f64>],
    rack: f64,
    m: &Motion<f64>,
) -> Vector6<f64> {
    let mut out = [0.0; STAGE_ROWS];
    mech.stage_rates(k, design, poses, rack, m, &mut out);
    -Vector6::from(out)
}
