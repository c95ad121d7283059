//! Why a set of hard points and elements does not make a corner. Every
//! message names the element (by its file key where there is one) and the
//! value, and says what would be valid.

/// Largest |coordinate| accepted, mm: 100 m, far beyond any vehicle.
pub const MAX_COORDINATE_MM: f64 = 1e5;
/// Smallest distance between two points that must differ, mm.
pub(crate) const MIN_DISTANCE_MM: f64 = 1e-6;

/// Whether every coordinate of `p` is finite and within ±[`MAX_COORDINATE_MM`].
pub(crate) fn in_range(p: &nalgebra::Vector3<f64>) -> bool {
    p.iter()
        .all(|v| v.is_finite() && v.abs() <= MAX_COORDINATE_MM)
}

/// A point as the array an error message carries.
pub(crate) fn arr(p: &nalgebra::Vector3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z]
}

/// Smallest wheel radius accepted, mm (a kart's wheel is ~130 mm), besides
/// exactly 0 (a tyre of zero diameter: the contact point is the wheel
/// centre, as OptimumKinematics' case studies draw it).
pub const MIN_RADIUS_MM: f64 = 50.0;
/// Largest wheel radius accepted, mm.
pub const MAX_RADIUS_MM: f64 = 2000.0;
/// The wheelbase accepted, mm: a kart's to a long truck's.
pub const WHEELBASE_RANGE_MM: (f64, f64) = (500.0, 20_000.0);
/// The centre-of-gravity height accepted, mm.
pub const CG_HEIGHT_RANGE_MM: (f64, f64) = (50.0, 5_000.0);
/// The rack travel per pinion turn accepted, mm (a quick kart's rack to a
/// truck's slow box).
pub const C_FACTOR_RANGE_MM: (f64, f64) = (5.0, 500.0);
/// Largest anti-roll-bar torsional rate accepted, N·m/deg (a truck's bar
/// is ~100).
pub const MAX_BAR_RATE_NM_PER_DEG: f64 = 1e5;
/// A T-bar's shaft points lie within this of the centre plane, mm.
pub const CENTRE_PLANE_TOL_MM: f64 = 1e-6;
/// A T-bar's pivot axis is lateral to within this, rad.
pub const LATERAL_TOL_RAD: f64 = 1e-6;
/// A drop link is at a dead point on its T-bar's lever when its leverage
/// about the shaft, |b·((Q − S₀) × d)| / (|Q − S₀|·|d|), is below this.
pub const T_BAR_DEAD_POINT: f64 = 1e-6;
/// Largest spring rate accepted, N/mm.
pub const MAX_RATE_N_PER_MM: f64 = 1e6;
/// Largest corner load accepted, N.
pub const MAX_LOAD_N: f64 = 1e7;
/// Largest static camber or toe accepted, degrees.
pub const MAX_STATIC_ANGLE_DEG: f64 = 45.0;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    #[error("point `{name}` is defined twice; each point name may appear once")]
    DuplicatePoint { name: String },
    #[error("`{key}` = \"{name}\": no such point; valid: {valid}")]
    UnknownPoint {
        key: String,
        name: String,
        valid: String,
    },
    #[error("`{key}` = {value:?}: every coordinate must be a finite number within ±{MAX_COORDINATE_MM:e} mm")]
    CoordinateRange { key: String, value: [f64; 3] },
    #[error("point `{name}` is used as {first} and as {second}; a point belongs to one body (chassis, rack, knuckle, one arm or one moving part)")]
    RoleConflict {
        name: String,
        first: String,
        second: String,
    },
    #[error("the knuckle needs exactly 5 constraint equations (each rod counts 1, a strut 2, a hinge 5); found {found}: {detail}")]
    ConstraintCount { found: usize, detail: String },
    #[error(transparent)]
    Mechanism(#[from] crate::mechanism::MechanismError),
    #[error("`{key}` ({hinge}): the two axis points coincide at {point:?}; a hinge axis needs two distinct points")]
    HingeDegenerate {
        key: String,
        hinge: String,
        point: [f64; 3],
    },
    #[error("`{key}` = \"{name}\" ({rod}): the wheel end of a pushrod is a {role} point; it must be a knuckle point or a point of an arm (listed in its `points`)")]
    PushrodOuter {
        key: String,
        name: String,
        rod: String,
        role: &'static str,
    },
    #[error("`{key}` = \"{name}\" ({rod}): not a point of a rocker; list it in the `points` of one of [[rockers]]")]
    PushrodRocker {
        key: String,
        name: String,
        rod: String,
    },
    #[error("rocker \"{rocker}\" is turned by {found} pushrod(s); a rocker on its hinge needs exactly one pushrod or pullrod ([[pushrods]] with `rocker` = one of its points)")]
    RockerDrive { rocker: String, found: usize },
    #[error("at most {max} [[rockers]] (with the knuckle, {bodies} moving bodies); found {found}")]
    TooManyRockers {
        found: usize,
        max: usize,
        bodies: usize,
    },
    #[error(
        "`{key}` ({element}): its two ends coincide at {point:?}; a rod needs two distinct joints"
    )]
    CoincidentJoints {
        key: String,
        element: String,
        point: [f64; 3],
    },
    #[error("`{key}` ({arm}): the two pivots coincide at {point:?}; an arm's pivot axis needs two distinct points")]
    ArmPivotsCoincide {
        key: String,
        arm: String,
        point: [f64; 3],
    },
    #[error("`{key}` ({arm}): the outer joint lies on the pivot axis; the arm cannot locate it")]
    ArmOuterOnAxis { key: String, arm: String },
    #[error("`strut`: the bottom point `{bottom}` coincides with the top mount `{top}`; the strut axis needs two distinct points")]
    StrutDegenerate { top: String, bottom: String },
    #[error("`rack.direction` = {value:?}: expected a finite, non-zero direction vector (it is normalised)")]
    RackDirection { value: [f64; 3] },
    #[error("`rack.points`: `{name}` is not the chassis end of any link; the rack carries links' inner joints")]
    RackPointUnused { name: String },
    #[error("`rack.points` is empty; name the body points that ride on the rack (the tie rods' inner joints)")]
    RackEmpty,
    #[error("`wheel.centre` lies on the vehicle centreline (lateral coordinate 0); the side follows from its sign, so it must be non-zero")]
    WheelOnCentreline,
    #[error(
        "`wheel.radius` = {0:?}: the wheel radius must be a finite number in [{MIN_RADIUS_MM}, {MAX_RADIUS_MM}] mm, or 0 for a tyre of zero diameter (the contact point at the wheel centre)"
    )]
    BadRadius(f64),
    #[error("`wheel.axis_point` coincides with `wheel.centre`; it must be a second, distinct point on the spin axis")]
    DegenerateAxis,
    #[error(
        "`wheel.axis` = {0:?}: expected a finite, non-zero direction [x, y, z] of the spin axis"
    )]
    AxisDirection([f64; 3]),
    #[error("`wheel`: camber_deg = {camber_deg:?}, toe_deg = {toe_deg:?}: static angles must be finite and within ±{MAX_STATIC_ANGLE_DEG} deg")]
    StaticAngles { camber_deg: f64, toe_deg: f64 },
    #[error("the wheel spin axis is vertical; camber and toe are undefined")]
    VerticalAxis,
    #[error("`spring.link` = {0}: must be a link number 1..{1}")]
    SpringLink(usize, usize),
    #[error("`spring.at` = {0:?}: must be a fraction in [0, 1] from the chassis point to the knuckle point")]
    SpringAt(f64),
    #[error("`spring.point` = \"{name}\": the spring's lower end must be a point of an arm (`[[arms]] points`) or of the knuckle, not a {role} point")]
    SpringPoint { name: String, role: String },
    #[error("`spring`: the spring sits on the strut, but the geometry has no `[strut]`")]
    SpringWithoutStrut,
    #[error("`spring.body`: the body seat coincides with the spring's lower end; the spring needs a non-zero length")]
    SpringLength,
    #[error("`spring.body` is required (the fixed body seat), except for a spring on the strut")]
    SpringBody,
    #[error("`spring.rate` = {0:?}: must be a finite number in (0, {MAX_RATE_N_PER_MM:e}] N/mm")]
    SpringRate(f64),
    #[error("`spring.corner_load` = {0:?}: must be a finite number in (0, {MAX_LOAD_N:e}] N")]
    CornerLoad(f64),
    #[error("`spring.length_offset` = {0:?}: must be a finite number within ±10000 mm")]
    LengthOffset(f64),
    #[error("`vehicle.{key}` = {value:?}: {expected}")]
    Vehicle {
        key: &'static str,
        value: f64,
        expected: &'static str,
    },
    #[error("`steering_axis.points`: the two points `{0}` and `{1}` coincide; the axis needs two distinct points")]
    SteeringAxisDegenerate(String, String),
    #[error("`steering.c_factor` = {0:?}: the rack's travel per steering-wheel turn must be a finite number in [{lo}, {hi}] mm", lo = C_FACTOR_RANGE_MM.0, hi = C_FACTOR_RANGE_MM.1)]
    CFactor(f64),
    #[error(
        "`driveshaft.inboard_axis` = {0:?}: expected a direction [x, y, z] (finite, not zero)"
    )]
    DriveshaftAxis([f64; 3]),
    #[error("`heave_spring.{key}` = \"{name}\": the heave spring's ends are rocker points (`[[rockers]] points`), not a {role} point")]
    HeaveSpringPoint {
        key: &'static str,
        name: String,
        role: String,
    },
    #[error("`anti_roll_bar.axis`: a T-bar's pivot axis runs along {0:?}; it must be lateral (both points at the same x and z, the lever pitching fore-aft) so that the two sides' drop links move the one lever alike")]
    TBarPivot([f64; 3]),
    #[error("`{key}` = \"{name}\" at {point:?}: a T-bar's shaft lies in the car's centre plane (lateral coordinate 0, to {CENTRE_PLANE_TOL_MM:e} mm); move the point there")]
    TBarOffCentre {
        key: String,
        name: String,
        point: [f64; 3],
    },
    #[error("`anti_roll_bar.arm` at {0:?}: a T-bar's lever end lies on the centre plane, where the other side's end would meet it (a bar with one drop link); put this side's end off the centre plane")]
    TBarOneLink([f64; 3]),
    #[error("`anti_roll_bar.link`: the T-bar's drop link from {link:?} to its lever end {end:?} cannot turn the lever about its shaft (it lies in a plane through the shaft: a dead point); move either end")]
    TBarDeadPoint { link: [f64; 3], end: [f64; 3] },
    #[error("`heave_spring`: its two ends meet at {0:?} (a point on the centre plane mirrored onto itself); the spring needs a non-zero length across the car")]
    HeaveSpringLength([f64; 3]),
    #[error("`heave_spring.{key}` = \"{name}\": {why}")]
    HeaveSpringSeat {
        key: &'static str,
        name: String,
        why: String,
    },
    #[error(
        "`heave_spring.rate` = {0:?}: must be a finite number in (0, {MAX_RATE_N_PER_MM:e}] N/mm"
    )]
    HeaveSpringRate(f64),
    #[error("`anti_roll_bar.rate` = {0:?}: the bar's torsional rate must be a finite number in (0, {MAX_BAR_RATE_NM_PER_DEG:e}] N·m/deg")]
    BarRate(f64),
    #[error("`steering.c_factor` = {0:?}: a c-factor needs a [rack] (the steering-wheel angle is the rack's travel per turn)")]
    CFactorWithoutRack(f64),
    #[error("`steering.toe_link` = \"{0}\": no link of that name; valid: {1}")]
    ToeLink(String, String),
    #[error("coordinate `{name}`: {why}")]
    NotMovable { name: String, why: String },
}
