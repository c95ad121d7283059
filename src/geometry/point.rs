//! The named hard points of a model and the role each plays.

use crate::mechanism::Role;

/// One named hard point.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HardPoint {
    pub name: String,
    pub role: Role,
    /// A joint of an element (rod end, strut end, arm pivot or outer joint,
    /// hinge pivot, rack point): the default set of coordinates for
    /// sensitivities.
    pub joint: bool,
    /// Whether it can be a design variable (the wheel's axis point, which
    /// only sets the static camber and toe, and unused points cannot).
    pub movable: bool,
}
