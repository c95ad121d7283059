//! Why a set of bodies and joints does not make a mechanism: every message
//! names the body and the joints involved.

/// A mechanism that cannot be assembled or does not move as a corner must.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MechanismError {
    #[error("{joint} joins chassis points only; a joint must carry a moving body")]
    NoBody { joint: String },
    #[error("\"{body}\" needs exactly {needed} constraint equations (a rod counts 1, a strut 2, a ball joint 3, a hinge 5); found {found}: {detail}")]
    ConstraintCount {
        body: String,
        needed: usize,
        found: usize,
        detail: String,
    },
    #[error("the constraints are redundant at design: their Jacobian has rank {rank} of {needed}, so \"{body}\" is not located; the elements involved: {elements}")]
    Redundant {
        body: String,
        rank: usize,
        needed: usize,
        elements: String,
    },
    #[error("the wheel centre cannot move vertically at design: the constraints lock bump travel (a dead point of the linkage)")]
    LockedInBump,
    #[error("\"{body}\" is at a dead point at design: its constraints do not locate it (their Jacobian is singular)")]
    DeadPoint { body: String },
    #[error("the mechanism has {found} moving bodies; at most {max} are supported (the knuckle and {} more)", max - 1)]
    TooManyBodies { found: usize, max: usize },
}
