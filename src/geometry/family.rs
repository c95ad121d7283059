//! The suspension family, inferred from the elements (a file may state it,
//! and it is then checked).
//!
//! * `five_link`: five rods with five distinct knuckle joints (the paper's
//!   layout, its Fig. 1);
//! * `double_wishbone`: two A-arms (two pairs of rods sharing an outer
//!   joint) and a tie rod;
//! * `macpherson`: a strut, a lower A-arm and a tie rod;
//! * `trailing_arm`: the knuckle on one hinge whose axis is lateral in the
//!   plan view (within [`TRAILING_AXIS_DEG`]);
//! * `semi_trailing_arm`: the knuckle on one hinge inclined in the plan view;
//! * `multilink`: any other arrangement of five constraint equations.

use nalgebra::Vector3;

/// Largest plan-view angle between a hinge axis and the lateral axis of a
/// trailing arm, degrees.
pub const TRAILING_AXIS_DEG: f64 = 1.0;

/// The suspension family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    FiveLink,
    DoubleWishbone,
    MacPherson,
    TrailingArm,
    SemiTrailingArm,
    Multilink,
}

impl Family {
    pub const ALL: [Family; 6] = [
        Family::FiveLink,
        Family::DoubleWishbone,
        Family::MacPherson,
        Family::TrailingArm,
        Family::SemiTrailingArm,
        Family::Multilink,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Family::FiveLink => "five_link",
            Family::DoubleWishbone => "double_wishbone",
            Family::MacPherson => "macpherson",
            Family::TrailingArm => "trailing_arm",
            Family::SemiTrailingArm => "semi_trailing_arm",
            Family::Multilink => "multilink",
        }
    }

    /// What each family is, for messages.
    pub const HELP: &'static str = "five_link: five rods with distinct knuckle joints; double_wishbone: two arms and a tie rod; macpherson: a strut; trailing_arm / semi_trailing_arm: the knuckle on one hinge, its axis lateral / inclined in the plan view; multilink: any other five equations";

    /// Infers the family: `rods` knuckle joints of the rods, whether there
    /// is a strut, the hinge axes, and the frame's forward and up vectors.
    pub fn infer(
        rod_knuckles: &[usize],
        strut: bool,
        hinges: &[Vector3<f64>],
        forward: &Vector3<f64>,
        up: &Vector3<f64>,
    ) -> Family {
        let shared = shared_joints(rod_knuckles).len();
        if strut {
            Family::MacPherson
        } else if hinges.len() == 1 && rod_knuckles.is_empty() {
            let a = hinges[0] - up * hinges[0].dot(up);
            let along = (a.dot(forward) / a.norm()).abs();
            if along <= TRAILING_AXIS_DEG.to_radians().sin() {
                Family::TrailingArm
            } else {
                Family::SemiTrailingArm
            }
        } else if hinges.is_empty() && rod_knuckles.len() == 5 && shared == 0 {
            Family::FiveLink
        } else if hinges.is_empty() && rod_knuckles.len() == 5 && shared == 2 {
            Family::DoubleWishbone
        } else {
            Family::Multilink
        }
    }
}

/// The knuckle joints two or more rods share, in index order.
pub fn shared_joints(rod_knuckles: &[usize]) -> Vec<usize> {
    let mut v = rod_knuckles.to_vec();
    v.sort();
    let mut out: Vec<usize> = Vec::new();
    for w in v.windows(2) {
        if w[0] == w[1] && !out.contains(&w[0]) {
            out.push(w[0]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hinge axis along y is a trailing arm; turned 20° in plan view (or
    /// more than 1°) it is semi-trailing; its rise in elevation does not count.
    #[test]
    fn hinge_axes_are_told_apart_in_the_plan_view() {
        let (f, up) = (Vector3::x(), Vector3::z());
        let t = |a: Vector3<f64>| Family::infer(&[], false, &[a], &f, &up);
        assert_eq!(t(Vector3::new(0.0, 1.0, 0.0)), Family::TrailingArm);
        assert_eq!(t(Vector3::new(0.0, 1.0, 0.3)), Family::TrailingArm);
        assert_eq!(t(Vector3::new(0.01, 1.0, 0.0)), Family::TrailingArm);
        assert_eq!(t(Vector3::new(0.02, 1.0, 0.0)), Family::SemiTrailingArm);
        assert_eq!(
            t(Vector3::new(
                20f64.to_radians().sin(),
                20f64.to_radians().cos(),
                0.0
            )),
            Family::SemiTrailingArm
        );
        assert_eq!(
            Family::infer(&[1, 2, 3, 4, 5], false, &[], &f, &up),
            Family::FiveLink
        );
        assert_eq!(
            Family::infer(&[1, 1, 2, 2, 3], false, &[], &f, &up),
            Family::DoubleWishbone
        );
        assert_eq!(
            Family::infer(&[1, 1, 2], true, &[], &f, &up),
            Family::MacPherson
        );
    }
}
