//! A parsed source and its mapping as a [`GeometrySpec`]: the points under
//! hpopt's names (in the source's frame, on the chosen side), the family's
//! elements, the wheel, the steering input and, when the source holds
//! them, the vehicle data; and the provenance a written geometry file
//! carries ([`crate::config::RawProvenance`]: the source file and the
//! mapping used, every string written through the TOML serialiser).

use super::mapping::ImportFamily;
use super::source::{Source, SourcePoint};
use crate::config::RawProvenance as Provenance;
use crate::conventions::Side;
use crate::geometry::{
    ArmSpec, AxisSpec, Axle, GeometrySpec, Mounting, RackSpec, RodSpec, Vehicle, WheelSpec,
};
use nalgebra::Vector3;

/// What the builder needs besides the source.
pub struct BuildInput<'a> {
    pub source: &'a Source,
    pub family: ImportFamily,
    pub family_how: &'a str,
    pub format_how: &'a str,
    pub points: &'a [(&'static str, Option<&'a SourcePoint>)],
    pub side: Side,
    pub mirror: bool,
    pub radius_mm: f64,
    pub camber_deg: f64,
    pub toe_deg: f64,
    pub map_note: String,
}

/// What `[provenance] written_by` says of a file hpopt imported.
pub const WRITTEN_BY: &str = "hpopt import";

/// Whether the file at `path` is a geometry `hpopt import` wrote (its
/// `[provenance]` table says so): such a file is hpopt's to replace.
pub fn written_by_import(path: &std::path::Path) -> bool {
    #[derive(serde::Deserialize)]
    struct Marked {
        provenance: Option<crate::config::RawProvenance>,
    }
    crate::config::read_text(path)
        .ok()
        .and_then(|t| toml::from_str::<Marked>(&t).ok())
        .and_then(|m| m.provenance)
        .is_some_and(|p| p.written_by == WRITTEN_BY)
}

/// The position of a source point on the chosen side.
pub fn placed(p: &SourcePoint, mirror: bool) -> Vector3<f64> {
    if mirror && p.symmetric {
        Vector3::new(p.position.x, -p.position.y, p.position.z)
    } else {
        p.position
    }
}

/// Whether the corner is a rear one (its tie rod is a toe link, no rack).
fn is_rear(b: &BuildInput) -> bool {
    b.source.vehicle.front == Some(false)
        || matches!(
            b.family,
            ImportFamily::MultiLink | ImportFamily::SemiTrailingArm | ImportFamily::ThreeLinkIrs
        )
}

fn arm(name: &str, p: &str, extra: &[&str], has: &dyn Fn(&str) -> bool) -> ArmSpec {
    ArmSpec {
        name: name.into(),
        pivots: [format!("{p}_front"), format!("{p}_rear")],
        outer: format!("{p}_outer"),
        points: extra
            .iter()
            .filter(|e| has(e))
            .map(|e| e.to_string())
            .collect(),
    }
}

fn link(name: &str, a: &str, k: &str) -> RodSpec {
    RodSpec {
        name: name.into(),
        chassis: a.into(),
        knuckle: k.into(),
    }
}

/// The vehicle data the source holds (wheelbase and centre-of-gravity
/// height both needed).
fn vehicle(b: &BuildInput) -> Option<Vehicle> {
    let v = b.source.vehicle;
    let (wb, h) = (v.wheelbase_mm?, v.cg_height_mm?);
    let rear = is_rear(b);
    let front = v.front.unwrap_or(!rear);
    let driven = match v.drive_front_share {
        Some(d) if front => d > 0.0,
        Some(d) => d < 1.0,
        None => false,
    };
    Some(Vehicle {
        wheelbase: wb,
        cg_height: h,
        axle: if front { Axle::Front } else { Axle::Rear },
        brake_front_share: v.brake_front_share.unwrap_or(0.6),
        brakes: Mounting::Outboard,
        drive: driven.then_some(Mounting::Inboard),
    })
}

/// The geometry spec of a mapped source.
pub fn geometry_spec(b: &BuildInput) -> GeometrySpec {
    let s = b.source;
    let stem = s
        .path
        .file_stem()
        .map(|x| x.to_string_lossy().into_owned())
        .unwrap_or_else(|| "imported".into());
    let has = |r: &str| b.points.iter().any(|(role, p)| *role == r && p.is_some());
    let rear = is_rear(b);
    let tie_rod = if rear { "toe link" } else { "tie rod" };
    let hinges = match b.family {
        ImportFamily::SemiTrailingArm => vec![crate::geometry::HingeSpec {
            name: "semi-trailing arm".into(),
            points: ["arm_inner".into(), "arm_outer".into()],
        }],
        _ => Vec::new(),
    };
    let (rods, arms, strut) = match b.family {
        ImportFamily::DoubleWishbone => (
            vec![link(tie_rod, "tierod_inner", "tierod_outer")],
            vec![
                arm("lower arm", "lca", &["lca_spring"], &has),
                arm("upper arm", "uca", &[], &has),
            ],
            None,
        ),
        ImportFamily::MacPherson => (
            vec![link(tie_rod, "tierod_inner", "tierod_outer")],
            vec![arm("lower arm", "lca", &[], &has)],
            Some(crate::geometry::StrutSpec {
                top: "strut_top".into(),
                bottom: "strut_bottom".into(),
            }),
        ),
        ImportFamily::MultiLink => (
            vec![
                link("lateral link", "lateral_inner", "lateral_outer"),
                link("trailing link", "trailing_inner", "trailing_outer"),
                link(tie_rod, "tierod_inner", "tierod_outer"),
            ],
            vec![arm("upper arm", "uca", &[], &has)],
            None,
        ),
        ImportFamily::FiveLink => (
            (1..=5)
                .map(|i| {
                    let name = if i == 4 {
                        "toe link".to_string()
                    } else {
                        format!("link {i}")
                    };
                    link(&name, &format!("A{i}"), &format!("B{i}"))
                })
                .collect(),
            Vec::new(),
            None,
        ),
        ImportFamily::SemiTrailingArm => (Vec::new(), Vec::new(), None),
        ImportFamily::ThreeLinkIrs => (
            vec![
                link("upper link", "ul_chassis", "ul_arm"),
                link("lower link", "ll_chassis", "ll_arm"),
            ],
            Vec::new(),
            None,
        ),
    };
    let ball_joints = match b.family {
        // Chrono's spherical joint of the trailing arm on the chassis.
        ImportFamily::ThreeLinkIrs => vec![crate::geometry::BallJointSpec {
            name: "trailing arm".into(),
            point: "ta_chassis".into(),
        }],
        _ => Vec::new(),
    };
    // A front axle steers by a rack; a rear one's tie rod is a toe link.
    let rack = (!rear && b.family != ImportFamily::FiveLink).then(|| RackSpec {
        direction: s.frame.left(),
        points: vec!["tierod_inner".into()],
    });
    GeometrySpec {
        name: format!("{stem} (imported)"),
        frame: s.frame,
        points: b
            .points
            .iter()
            .filter_map(|(role, p)| p.map(|p| (role.to_string(), placed(p, b.mirror))))
            .collect(),
        rods,
        arms,
        strut,
        hinges,
        ball_joints,
        rockers: Vec::new(),
        pushrods: Vec::new(),
        anti_roll_bar: None,
        driveshaft: None,
        heave_spring: None,
        rack,
        toe_link: None,
        c_factor: None,
        wheel: WheelSpec {
            centre: "wheel_centre".into(),
            axis: AxisSpec::Angles {
                camber_deg: b.camber_deg,
                toe_deg: b.toe_deg,
            },
            radius: b.radius_mm,
        },
        spring: None,
        steering_axis: None,
        vehicle: vehicle(b),
    }
}

/// The provenance of a mapped source.
pub fn provenance(b: &BuildInput) -> Provenance {
    let s = b.source;
    let mut notes = vec![
        format!("format {} ({})", s.format.name(), b.format_how),
        format!("family {} ({})", b.family.name(), b.family_how),
        format!(
            "lengths in {} (written in mm), frame {}, {} side{}",
            s.unit.name(),
            s.frame.name(),
            b.side.name(),
            if b.mirror {
                " (the source's left/right points mirrored)"
            } else {
                ""
            }
        ),
        format!("mapping: {}", b.map_note),
        "spring rates and loads are not in hard-point tables: add a [spring] table by hand"
            .to_string(),
    ];
    if s.vehicle.wheelbase_mm.is_some()
        && s.vehicle.cg_height_mm.is_some()
        && s.vehicle.brake_front_share.is_none()
    {
        notes.push(
            "vehicle.brake_front_share is not in the source: a typical 0.6 is assumed".into(),
        );
    }
    Provenance {
        written_by: WRITTEN_BY.into(),
        source: s.path.display().to_string(),
        format: s.format.name().into(),
        family: b.family.name().into(),
        notes,
        mapping: b
            .points
            .iter()
            .filter_map(|(role, p)| p.map(|p| format!("{role} <- '{}' (line {})", p.name, p.line)))
            .collect(),
    }
}

impl ImportFamily {
    /// The geometry family key it maps to (none for a multilink).
    pub fn family_key(self) -> Option<&'static str> {
        match self {
            ImportFamily::DoubleWishbone => Some("double_wishbone"),
            ImportFamily::MacPherson => Some("macpherson"),
            ImportFamily::FiveLink => Some("five_link"),
            ImportFamily::SemiTrailingArm => Some("semi_trailing_arm"),
            ImportFamily::MultiLink | ImportFamily::ThreeLinkIrs => None,
        }
    }
}
