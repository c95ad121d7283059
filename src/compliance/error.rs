//! Why a compliant model cannot be built or solved.

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ComplianceError {
    /// A layout or element K&C does not model yet.
    #[error("K&C does not model {0} yet (it models arms on bushings or hinges, rods and a spring on a point)")]
    Unsupported(String),
    /// Bad compliance data (the message names the element and the value).
    #[error("{0}")]
    Input(String),
    /// The design cannot stand under the corner load.
    #[error("the design cannot stand under its corner load: {0}")]
    CannotStand(String),
    /// The tangent is singular (a free motion no element holds).
    #[error("no equilibrium: a motion no element holds (singular tangent) in the {0}")]
    Singular(String),
    /// Newton did not converge: the load takes the corner out of reach.
    #[error(
        "no equilibrium found in 50 Newton steps (the load may take the corner out of reach): {0}"
    )]
    NoEquilibrium(String),
}
