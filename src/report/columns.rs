//! The sweep column schema: header (with unit), description, accessor.
//! The header is the public name of a metric everywhere (CSV, sensitivity
//! files, plots).

use crate::metrics::StepMetrics;

/// One column of the sweep table.
#[derive(Clone, Copy)]
pub struct Column {
    /// CSV header, unit as suffix.
    pub header: &'static str,
    /// Human label with unit, for plots and summaries.
    pub label: &'static str,
    pub get: fn(&StepMetrics) -> f64,
}

impl std::fmt::Debug for Column {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Column({})", self.header)
    }
}

/// Every column of `sweep.csv`, in order.
pub const SWEEP_COLUMNS: &[Column] = &[
    Column {
        header: "travel_mm",
        label: "wheel travel (mm, bump +)",
        get: |m| m.travel,
    },
    Column {
        header: "wheel_centre_x_mm",
        label: "wheel centre x (mm)",
        get: |m| m.wheel_centre.x,
    },
    Column {
        header: "wheel_centre_y_mm",
        label: "wheel centre y (mm)",
        get: |m| m.wheel_centre.y,
    },
    Column {
        header: "wheel_centre_z_mm",
        label: "wheel centre z (mm)",
        get: |m| m.wheel_centre.z,
    },
    Column {
        header: "contact_point_x_mm",
        label: "contact point x (mm)",
        get: |m| m.contact_point.x,
    },
    Column {
        header: "contact_point_y_mm",
        label: "contact point y (mm)",
        get: |m| m.contact_point.y,
    },
    Column {
        header: "contact_point_z_mm",
        label: "contact point z (mm)",
        get: |m| m.contact_point.z,
    },
    Column {
        header: "half_track_change_mm",
        label: "half-track change (mm, + outboard)",
        get: |m| m.half_track_change,
    },
    Column {
        header: "camber_deg",
        label: "camber (deg, + top out)",
        get: |m| m.camber_deg,
    },
    Column {
        header: "camber_eq13_deg",
        label: "camber, paper Eq. 13 (deg)",
        get: |m| m.camber_eq13_deg,
    },
    Column {
        header: "toe_deg",
        label: "toe (deg, + toe-in)",
        get: |m| m.toe_deg,
    },
    Column {
        header: "roll_centre_height_mm",
        label: "roll-centre height above N (mm)",
        get: |m| m.roll_centre_height,
    },
    Column {
        header: "spring_point_x_mm",
        label: "spring point C x (mm)",
        get: |m| m.spring_point.x,
    },
    Column {
        header: "spring_point_y_mm",
        label: "spring point C y (mm)",
        get: |m| m.spring_point.y,
    },
    Column {
        header: "spring_point_z_mm",
        label: "spring point C z (mm)",
        get: |m| m.spring_point.z,
    },
    Column {
        header: "spring_length_mm",
        label: "spring length (mm)",
        get: |m| m.spring_length,
    },
    Column {
        header: "motion_ratio",
        label: "motion ratio (-)",
        get: |m| m.motion_ratio,
    },
    Column {
        header: "camber_gain_deg_per_mm",
        label: "camber gain (deg/mm)",
        get: |m| m.camber_gain_deg_per_mm,
    },
    Column {
        header: "bump_steer_deg_per_mm",
        label: "bump steer (deg/mm, + toe-in)",
        get: |m| m.bump_steer_deg_per_mm,
    },
    Column {
        header: "link_length_error_mm",
        label: "largest link-length error (mm)",
        get: |m| m.link_length_error,
    },
];

/// The column with this header.
pub fn column(header: &str) -> Option<&'static Column> {
    SWEEP_COLUMNS.iter().find(|c| c.header == header)
}

/// Unit suffixes a metric may be named without (`camber` for `camber_deg`).
const UNIT_SUFFIXES: [&str; 3] = ["_deg_per_mm", "_deg", "_mm"];

/// Whether a column is a kinematic parameter with a meaningful derivative
/// (not the travel itself, not the solver's link error).
pub fn is_parameter(c: &Column) -> bool {
    c.header != "travel_mm" && c.header != "link_length_error_mm"
}

/// Resolves a parameter by its CSV header or by its header without the unit
/// suffix; the error lists the valid names.
pub fn parameter(name: &str) -> Result<&'static Column, String> {
    SWEEP_COLUMNS
        .iter()
        .filter(|c| is_parameter(c))
        .find(|c| c.header == name || UNIT_SUFFIXES.iter().any(|s| c.header.strip_suffix(s) == Some(name)))
        .ok_or_else(|| {
            let valid: Vec<&str> = SWEEP_COLUMNS.iter().filter(|c| is_parameter(c)).map(|c| c.header).collect();
            format!("unknown metric `{name}`; valid: {} (the unit suffix may be left off, e.g. `camber`)", valid.join(", "))
        })
}
