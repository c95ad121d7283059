//! A foreign file's hard points once parsed: each point's name as written,
//! its position in mm in the file's frame, the line it is on and where its
//! three numbers are written (so a write-back changes only those bytes).

use crate::conventions::Frame;
use nalgebra::Vector3;
use std::ops::Range;
use std::path::PathBuf;

/// A length unit of a foreign file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    Mm,
    Cm,
    M,
    Inch,
}

impl Unit {
    /// The names accepted, for error messages.
    pub const NAMES: &'static str =
        "'mm' (millimeter), 'cm' (centimeter), 'm' (meter, metre) or 'inch' (in)";

    pub fn parse(s: &str) -> Option<Unit> {
        match s.trim().to_ascii_lowercase().as_str() {
            "mm" | "millimeter" | "millimeters" | "millimetre" | "millimetres" => Some(Unit::Mm),
            "cm" | "centimeter" | "centimeters" | "centimetre" | "centimetres" => Some(Unit::Cm),
            "m" | "meter" | "meters" | "metre" | "metres" => Some(Unit::M),
            "in" | "inch" | "inches" => Some(Unit::Inch),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Unit::Mm => "mm",
            Unit::Cm => "cm",
            Unit::M => "m",
            Unit::Inch => "inch",
        }
    }

    /// A number as written in this unit, in mm. Metric units shift the
    /// decimal point of the text (so 0.745 m is exactly 745 mm, and
    /// 7.45e-1 m too: the exponent is shifted); inches are multiplied by
    /// 25.4 (one rounding).
    pub fn to_mm(self, text: &str) -> Option<f64> {
        let t = text.trim();
        let shifted = |k: i32| -> Option<f64> {
            let (m, e) = match t.find(['e', 'E']) {
                Some(p) => (&t[..p], t[p + 1..].parse::<i32>().ok()?),
                None => (t, 0),
            };
            format!("{m}e{}", e.checked_add(k)?).parse().ok()
        };
        let v: f64 = match self {
            Unit::Mm => t.parse().ok()?,
            Unit::Cm => shifted(1)?,
            Unit::M => shifted(3)?,
            Unit::Inch => t.parse::<f64>().ok()? * 25.4,
        };
        v.is_finite().then_some(v)
    }

    /// A value in mm written in this unit with `decimals` decimals at least
    /// and as many more as keep it to 1e-6 mm, trailing zeros beyond
    /// `decimals` dropped.
    pub fn format_mm(self, mm: f64, decimals: usize) -> String {
        let (v, extra) = match self {
            Unit::Mm => (mm, 6),
            Unit::Cm => (mm / 10.0, 7),
            Unit::M => (mm / 1000.0, 9),
            Unit::Inch => (mm / 25.4, 8),
        };
        let d = decimals.max(extra);
        let mut s = crate::conventions::fixed(v, d);
        if d > decimals {
            while s.ends_with('0')
                && s.len() - s.find('.').map(|p| p + 1).unwrap_or(s.len()) > decimals
            {
                s.pop();
            }
            if s.ends_with('.') && decimals == 0 {
                s.pop();
            }
        }
        s
    }
}

/// Decimals written after the point of a number's text (0 without a point).
pub fn decimals_of(text: &str) -> usize {
    let t = text.trim();
    let mantissa = t.split(['e', 'E']).next().unwrap_or(t);
    mantissa
        .find('.')
        .map(|p| mantissa.len() - p - 1)
        .unwrap_or(0)
}

/// One hard point of a foreign file.
#[derive(Debug, Clone, PartialEq)]
pub struct SourcePoint {
    /// The name as written (without quotes); for Chrono "Body/Key".
    pub name: String,
    /// The name for matching: lower case, an `hpl_`/`hpr_`/`hps_` prefix dropped.
    pub key: String,
    /// mm, in the file's frame, for the side the file gives.
    pub position: Vector3<f64>,
    /// 1-based line of the point (of its key, for JSON).
    pub line: usize,
    /// Byte ranges of the three numbers in the text (Adams, CSV).
    pub spans: Option<[Range<usize>; 3]>,
    /// The numbers as written.
    pub tokens: [String; 3],
    /// A left/right point given for one side (Adams); mirrored for the
    /// other. A `single` point is not.
    pub symmetric: bool,
}

/// The file formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Adams,
    Chrono,
    Csv,
}

impl Format {
    pub const NAMES: &'static str = "adams, chrono or csv";

    pub fn parse(s: &str) -> Option<Format> {
        match s {
            "adams" => Some(Format::Adams),
            "chrono" => Some(Format::Chrono),
            "csv" => Some(Format::Csv),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Format::Adams => "adams",
            Format::Chrono => "chrono",
            Format::Csv => "csv",
        }
    }

    /// The format a file is in: by extension (`.sub`, `.tpl`, `.asy`,
    /// `.adm` → Adams; `.json` → Chrono; `.csv` → CSV), else by content
    /// (`[HARDPOINT]` or `[MDI_HEADER]` → Adams, a leading `{` → Chrono,
    /// otherwise CSV). The rule is printed with the result.
    pub fn infer(path: &std::path::Path, text: &str) -> (Format, &'static str) {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "sub" | "tpl" | "asy" | "adm" => (Format::Adams, "by its extension"),
            "json" => (Format::Chrono, "by its extension"),
            "csv" => (Format::Csv, "by its extension"),
            _ => {
                let upper = text.to_ascii_uppercase();
                if upper.contains("[HARDPOINT]") || upper.contains("[MDI_HEADER]") {
                    (Format::Adams, "by its [HARDPOINT] block")
                } else if text.trim_start().starts_with('{') {
                    (Format::Chrono, "by its JSON object")
                } else {
                    (
                        Format::Csv,
                        "as the remaining choice (no Adams block, no JSON object)",
                    )
                }
            }
        }
    }
}

/// Vehicle data a file may hold (Adams parameters).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct VehicleHints {
    pub wheelbase_mm: Option<f64>,
    pub cg_height_mm: Option<f64>,
    /// Front share of the braking force, 0..1.
    pub brake_front_share: Option<f64>,
    /// Front share of the drive, 0..1.
    pub drive_front_share: Option<f64>,
    /// "front" or "rear" (Adams' minor role).
    pub front: Option<bool>,
}

/// A parsed foreign file.
#[derive(Debug, Clone)]
pub struct Source {
    pub format: Format,
    pub path: PathBuf,
    pub text: String,
    pub points: Vec<SourcePoint>,
    pub unit: Unit,
    pub frame: Frame,
    pub camber_deg: Option<f64>,
    pub toe_deg: Option<f64>,
    pub radius_mm: Option<f64>,
    pub vehicle: VehicleHints,
    /// Chrono's `Template`.
    pub template: Option<String>,
}

impl Source {
    /// A source of plain points (no angles, radius, vehicle data or
    /// template): a CSV table's, or points given in code.
    pub fn of_points(
        format: Format,
        path: PathBuf,
        text: String,
        points: Vec<SourcePoint>,
        unit: Unit,
        frame: Frame,
    ) -> Source {
        Source {
            format,
            path,
            text,
            points,
            unit,
            frame,
            camber_deg: None,
            toe_deg: None,
            radius_mm: None,
            vehicle: VehicleHints::default(),
            template: None,
        }
    }

    /// The point whose key is `key`.
    pub fn find(&self, key: &str) -> Option<&SourcePoint> {
        self.points.iter().find(|p| p.key == key)
    }
}

/// The matching key of a source name.
pub fn key_of(name: &str) -> String {
    let l = name.trim().to_ascii_lowercase();
    for p in ["hpl_", "hpr_", "hps_"] {
        if let Some(rest) = l.strip_prefix(p) {
            return rest.to_string();
        }
    }
    l
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metric_units_convert_exactly_and_write_back() {
        assert_eq!(Unit::M.to_mm("0.745"), Some(745.0));
        assert_eq!(Unit::Cm.to_mm("-7.45"), Some(-74.5));
        assert_eq!(Unit::Inch.to_mm("1"), Some(25.4));
        assert_eq!(Unit::M.format_mm(745.0, 3), "0.745");
        assert_eq!(Unit::M.format_mm(745.1234567, 3), "0.745123457");
        assert_eq!(Unit::Mm.format_mm(690.0, 1), "690.0");
        assert_eq!(Unit::Mm.format_mm(694.151234, 3), "694.151234");
        assert_eq!(decimals_of("-12.500"), 3);
        assert_eq!(decimals_of("12"), 0);
        assert_eq!(key_of("HPL_LCA_Front"), "lca_front");
    }

    /// Issue 19 item 15: scientific notation in every unit.
    #[test]
    fn item_15_scientific_notation_converts_in_every_unit() {
        assert_eq!(Unit::M.to_mm("7.45e-1"), Some(745.0));
        assert_eq!(Unit::M.to_mm("2.0E-01"), Some(200.0));
        assert_eq!(Unit::Cm.to_mm("-7.45e0"), Some(-74.5));
        assert_eq!(Unit::Mm.to_mm("6.9e2"), Some(690.0));
        assert_eq!(Unit::M.to_mm("1e"), None);
        assert_eq!(Unit::M.to_mm("e3"), None);
        assert_eq!(Unit::M.to_mm("1e2147483647"), None);
        assert_eq!(Unit::M.to_mm("1e400"), None);
    }
}
