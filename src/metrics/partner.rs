//! The axle's other corner when a geometry file gives it (`[axle] other`)
//! instead of taking the corner's mirror image: what the catalogue's axle
//! metrics (roll camber and roll steer, the U-bar's twist and roll
//! stiffness, the heave spring across the axle) need of that corner's
//! solve at the same step.
//!
//! The other corner is solved by its own geometry at the same travel (and
//! rack displacement) as this one. Its values enter the evaluation as
//! constants: an optimisation or a sensitivity moves this corner only.

use super::evaluate::StepInput;
use super::roll::WheelMotion;
use super::{evaluate, Groups, Metric, COUNT};
use crate::geometry::Geometry;
use crate::kinematics::{KinematicState, NewtonSettings, SolveError, SweepSpec, SweepWorkspace};
use crate::mechanism::Placement;
use nalgebra::Vector3;

/// The other corner at one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Partner {
    /// Its wheel and the wheel's rates per mm of its own travel.
    pub wheel: WheelMotion<f64>,
    /// Its U-bar arm's angular velocity per mm of its own travel, rad/mm
    /// (the other end of this corner's bar, on the same hinge line).
    pub arb_arm_spin: Option<Vector3<f64>>,
    /// Its wheel rate from its spring, N/mm.
    pub wheel_rate: Option<f64>,
    /// Its heave spring's `other` point (the end on its rocker of the
    /// spring across the axle) and that point's velocity per mm of its
    /// own travel.
    pub heave_end: Option<(Vector3<f64>, Vector3<f64>)>,
}

impl Partner {
    /// The other corner `geo` at its solved state `st`.
    pub fn of_state(geo: &Geometry, st: &KinematicState) -> Partner {
        let inp = StepInput::of_state(geo, st);
        let arb_arm_spin = match (geo.anti_roll_bar(), geo.t_bar()) {
            (Some((arm, _, _)), None) => Some(st.bumps[arm.body].angular),
            _ => None,
        };
        let wheel_rate = geo.spring().and_then(|sp| sp.rate).and_then(|_| {
            let mut out = [f64::NAN; COUNT];
            evaluate(&inp, Groups::of(&[Metric::WheelRate]), &mut out);
            let k = out[Metric::WheelRate.index()];
            k.is_finite().then_some(k)
        });
        let heave_end = geo.heave_spring().filter(|h| h.seat.is_none()).map(|h| {
            let pl = Placement {
                mech: geo.mechanism(),
                design: geo.design(),
                poses: inp.poses,
                rack: inp.rack,
            };
            pl.point_and_velocity(h.other, &inp.bump_motion())
        });
        Partner {
            wheel: WheelMotion::of_state(geo, st),
            arb_arm_spin,
            wheel_rate,
            heave_end,
        }
    }
}

/// The other corner over a bump sweep and at design: what a study or a
/// sensitivity of this corner's sweep reads of it (solved once: the
/// variables move this corner only).
#[derive(Debug, Clone, PartialEq)]
pub struct PartnerSweep {
    /// At each step of the sweep.
    pub steps: Vec<Partner>,
    /// At design.
    pub design: Partner,
}

impl PartnerSweep {
    /// `other` solved over `sweep` and at design.
    pub fn solve(
        other: &Geometry,
        sweep: &SweepSpec,
        settings: &NewtonSettings,
    ) -> Result<PartnerSweep, SolveError> {
        let mut ws = SweepWorkspace::new();
        ws.solve(other, sweep, settings)?;
        let design = KinematicState::design(other, settings)?;
        Ok(PartnerSweep {
            steps: ws
                .states
                .iter()
                .map(|st| Partner::of_state(other, st))
                .collect(),
            design: Partner::of_state(other, &design),
        })
    }
}
