//! Chrono::Vehicle suspension JSON (`"Template": "DoubleWishbone" |
//! "MacPhersonStrut" | "MultiLink" | …`): metres, ISO 8855 frame (x
//! forward, y left, z up), the left side.
//!
//! Every member of a body object whose key starts with `Location` and whose
//! value is three numbers is a hard point named `"<Body>/<Key>"`, e.g.
//! `Upper Control Arm/Location Chassis Front`; the wheel centre is
//! `Spindle/COM`. `"Camber Angle (deg)"` and `"Toe Angle (deg)"` set the
//! wheel's orientation (lateral spin axis without them). Chrono's
//! `Spindle/Radius` is the spindle's drawing radius, not the wheel's: the
//! wheel radius comes from `--radius`.
//!
//! Chrono's JSON dialect allows `//` line comments (its vehicle data files
//! use them): they are blanked before parsing, byte for byte, so every line
//! and column stays where the file has it. A written-back file is plain
//! JSON (the comments are not kept).
//!
//! Lines: serde_json reports the line of a syntax error; a point's line is
//! where its key is written.

use super::error::ImportError;
use super::source::{key_of, Format, Source, SourcePoint, Unit, VehicleHints};
use crate::conventions::Frame;
use nalgebra::Vector3;
use serde_json::Value;
use std::path::Path;

/// The 1-based line of the first `"key"` after byte `from`, and the byte
/// after it.
fn line_of(text: &str, key: &str, from: usize) -> Option<(usize, usize)> {
    let needle = format!("\"{key}\"");
    let at = text[from..].find(&needle)? + from;
    Some((text[..at].matches('\n').count() + 1, at + needle.len()))
}

/// Any JSON value, refused when an object holds a key twice (a JSON
/// reader keeps the last silently; CSV and Adams refuse duplicates too).
struct NoDuplicateKeys;

impl<'de> serde::Deserialize<'de> for NoDuplicateKeys {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(NoDuplicateKeysVisitor)
    }
}

struct NoDuplicateKeysVisitor;

impl<'de> serde::de::Visitor<'de> for NoDuplicateKeysVisitor {
    type Value = NoDuplicateKeys;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E>(self, _: bool) -> Result<NoDuplicateKeys, E> {
        Ok(NoDuplicateKeys)
    }
    fn visit_i64<E>(self, _: i64) -> Result<NoDuplicateKeys, E> {
        Ok(NoDuplicateKeys)
    }
    fn visit_u64<E>(self, _: u64) -> Result<NoDuplicateKeys, E> {
        Ok(NoDuplicateKeys)
    }
    fn visit_f64<E>(self, _: f64) -> Result<NoDuplicateKeys, E> {
        Ok(NoDuplicateKeys)
    }
    fn visit_str<E>(self, _: &str) -> Result<NoDuplicateKeys, E> {
        Ok(NoDuplicateKeys)
    }
    fn visit_unit<E>(self) -> Result<NoDuplicateKeys, E> {
        Ok(NoDuplicateKeys)
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(
        self,
        mut a: A,
    ) -> Result<NoDuplicateKeys, A::Error> {
        while a.next_element::<NoDuplicateKeys>()?.is_some() {}
        Ok(NoDuplicateKeys)
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(
        self,
        mut a: A,
    ) -> Result<NoDuplicateKeys, A::Error> {
        let mut seen = std::collections::HashSet::new();
        while let Some(k) = a.next_key::<String>()? {
            if !seen.insert(k.clone()) {
                return Err(serde::de::Error::custom(format!(
                    "the key \"{}\" appears twice in one object; keep one",
                    crate::conventions::clip(&k)
                )));
            }
            a.next_value::<NoDuplicateKeys>()?;
        }
        Ok(NoDuplicateKeys)
    }
}

/// `text` with every `//` comment outside a string replaced by spaces up to
/// its line's end (Chrono's JSON dialect); lines and columns unchanged.
pub fn without_comments(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let (mut in_string, mut escaped, mut comment) = (false, false, false);
    for (i, &b) in bytes.iter().enumerate() {
        if comment {
            if b == b'\n' || b == b'\r' {
                comment = false;
                out.push(b);
            } else {
                // Blank a multi-byte character byte by byte: still valid UTF-8.
                out.push(b' ');
            }
            continue;
        }
        if in_string {
            if escaped {
                escaped = false;
            } else if b == b'\\' {
                escaped = true;
            } else if b == b'"' {
                in_string = false;
            }
        } else if b == b'"' {
            in_string = true;
        } else if b == b'/' && bytes.get(i + 1) == Some(&b'/') {
            comment = true;
            out.push(b' ');
            continue;
        }
        out.push(b);
    }
    // Only ASCII bytes were replaced, each by an ASCII space.
    String::from_utf8(out).unwrap_or_else(|_| text.to_string())
}

/// `text` as JSON of type `T`, a syntax error reported at its line.
fn json_of<T: serde::de::DeserializeOwned>(path: &Path, text: &str) -> Result<T, ImportError> {
    serde_json::from_str(text).map_err(|e| {
        ImportError::line(
            path,
            e.line(),
            format!("not valid JSON: {e}; expected a Chrono suspension object"),
        )
    })
}

/// Parses a Chrono suspension JSON file.
pub fn parse(path: &Path, text: &str) -> Result<Source, ImportError> {
    let text = &without_comments(text);
    json_of::<NoDuplicateKeys>(path, text)?;
    let doc: Value = json_of(path, text)?;
    let obj = doc.as_object().ok_or_else(|| {
        ImportError::line(path, 1, "expected a JSON object (a Chrono suspension file)")
    })?;
    let template = obj
        .get("Template")
        .and_then(Value::as_str)
        .map(str::to_string);
    let mut points = Vec::new();
    for (body, v) in obj {
        let Some(members) = v.as_object() else {
            continue;
        };
        let body_at = line_of(text, body, 0).map(|x| x.1).unwrap_or(0);
        for (key, val) in members {
            let is_point = key.starts_with("Location") || (body == "Spindle" && key == "COM");
            if !is_point {
                continue;
            }
            let line = line_of(text, key, body_at).map(|x| x.0).unwrap_or(1);
            let bad = |m: String| ImportError::line(path, line, m);
            let arr = val.as_array().filter(|a| a.len() == 3).ok_or_else(|| {
                bad(format!(
                    "\"{body}\" / \"{key}\": expected three numbers [x, y, z] in metres, found {}",
                    crate::conventions::clip(&val.to_string())
                ))
            })?;
            let mut xyz = [0.0; 3];
            let mut texts: [String; 3] = Default::default();
            for k in 0..3 {
                let n = arr[k].as_f64().ok_or_else(|| {
                    bad(format!(
                        "\"{body}\" / \"{key}\": coordinate {k} is `{}`, expected a number",
                        arr[k]
                    ))
                })?;
                texts[k] = format!("{n}");
                xyz[k] = Unit::M.to_mm(&texts[k]).ok_or_else(|| {
                    bad(format!(
                        "\"{body}\" / \"{key}\": coordinate {k} is not finite"
                    ))
                })?;
            }
            let name = format!("{body}/{key}");
            points.push(SourcePoint {
                key: key_of(&name),
                name,
                position: Vector3::new(xyz[0], xyz[1], xyz[2]),
                line,
                spans: None,
                tokens: texts,
                symmetric: true,
            });
        }
    }
    let angle = |k: &str| -> Result<Option<f64>, ImportError> {
        match obj.get(k) {
            None => Ok(None),
            Some(v) => v.as_f64().map(Some).ok_or_else(|| {
                ImportError::line(
                    path,
                    line_of(text, k, 0).map(|x| x.0).unwrap_or(1),
                    format!("\"{k}\": expected a number of degrees, found {v}"),
                )
            }),
        }
    };
    Ok(Source {
        format: Format::Chrono,
        path: path.to_path_buf(),
        text: text.to_string(),
        points,
        unit: Unit::M,
        frame: Frame::Iso8855,
        camber_deg: angle("Camber Angle (deg)")?,
        toe_deg: angle("Toe Angle (deg)")?,
        radius_mm: None,
        vehicle: VehicleHints::default(),
        template,
    })
}

/// The JSON text of `source` with the points `moved` (source name, new
/// position in mm) replaced; every other member and the key order kept.
pub fn write_back(
    source: &Source,
    moved: &[(String, Vector3<f64>)],
) -> Result<String, ImportError> {
    let mut doc: Value = serde_json::from_str(&without_comments(&source.text))
        .map_err(|e| ImportError::line(&source.path, e.line(), format!("not valid JSON: {e}")))?;
    for (name, p) in moved {
        let (body, key) = name.split_once('/').ok_or_else(|| {
            ImportError::file(&source.path, format!("internal: `{name}` is not Body/Key"))
        })?;
        let slot = doc
            .get_mut(body)
            .and_then(|b| b.get_mut(key))
            .ok_or_else(|| {
                ImportError::file(
                    &source.path,
                    format!("\"{body}\" / \"{key}\" is not in the file"),
                )
            })?;
        let m = |v: f64| -> Value {
            // Six decimals in mm is nine in metres; the shortest f64 of that.
            let t = format!("{}e-3", crate::conventions::fixed(v, 6));
            serde_json::Number::from_f64(t.parse().unwrap_or(v / 1000.0))
                .map(Value::Number)
                .unwrap_or(Value::Null)
        };
        *slot = Value::Array(vec![m(p.x), m(p.y), m(p.z)]);
    }
    serde_json::to_string_pretty(&doc)
        .map(|s| s + "\n")
        .map_err(|e| ImportError::file(&source.path, format!("cannot write JSON: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Comments are blanked to the line's end, strings (with `//` and
    /// escaped quotes inside) are kept, every byte offset stays put.
    #[test]
    fn comments_are_blanked_in_place() {
        let text = "{\n  // a comment é\n  \"a\": \"x//y \\\" // z\", // tail\n  \"b\": 1 //\n}\n";
        let out = without_comments(text);
        assert_eq!(out.len(), text.len());
        assert_eq!(out.lines().count(), text.lines().count());
        let v: Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["a"], "x//y \" // z");
        assert_eq!(v["b"], 1);
        assert!(!out.contains("comment") && !out.contains("tail"));
        // A syntax error after a comment is reported on its own line.
        let bad = "{\n// c\n\"a\": ,\n}";
        let e = parse(Path::new("f.json"), bad).unwrap_err().to_string();
        assert!(e.contains("line 3"), "{e}");
    }
}

/// A control arm's `"Bushing Data"` as Chrono gives it (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct ChronoBushing {
    /// The Chrono body (`"Lower Control Arm"`).
    pub body: String,
    /// Its line in the file.
    pub line: usize,
    /// `"Stiffness Linear"`, N/m: every translation.
    pub linear: f64,
    /// `"Stiffness Rotational"`, N·m/rad: the rotations about x and y.
    pub rotational: f64,
    /// `"DOF"` / `"Stiffness Rotational"`, N·m/rad: the rotation about z,
    /// the hinge's own (Chrono replaces a revolute joint by the bushing:
    /// the DOF value is the stiffness of the motion the joint allowed).
    pub dof_rotational: f64,
}

/// Every body's `"Bushing Data"` of a Chrono suspension file (damping
/// values are not read: K&C is quasi-static).
pub fn bushing_data(path: &Path, text: &str) -> Result<Vec<ChronoBushing>, ImportError> {
    let text = &without_comments(text);
    let doc: Value = json_of(path, text)?;
    let mut out = Vec::new();
    let Some(obj) = doc.as_object() else {
        return Err(ImportError::line(
            path,
            1,
            "expected a JSON object (a Chrono suspension file)",
        ));
    };
    for (body, v) in obj {
        let Some(data) = v.get("Bushing Data") else {
            continue;
        };
        let body_at = line_of(text, body, 0).map(|x| x.1).unwrap_or(0);
        let line = line_of(text, "Bushing Data", body_at)
            .map(|x| x.0)
            .unwrap_or(1);
        let num = |v: Option<&Value>, key: &str| -> Result<f64, ImportError> {
            let n = v.and_then(Value::as_f64).ok_or_else(|| {
                ImportError::line(
                    path,
                    line,
                    format!(
                        "\"{body}\" / \"Bushing Data\" / {key}: expected a number, found {}",
                        v.map(|x| x.to_string()).unwrap_or_else(|| "nothing".into())
                    ),
                )
            })?;
            if !(n.is_finite() && n >= 0.0) {
                return Err(ImportError::line(path, line, format!("\"{body}\" / \"Bushing Data\" / {key} = {n}: expected a finite stiffness ≥ 0")));
            }
            Ok(n)
        };
        out.push(ChronoBushing {
            body: body.clone(),
            line,
            linear: num(data.get("Stiffness Linear"), "\"Stiffness Linear\"")?,
            rotational: num(data.get("Stiffness Rotational"), "\"Stiffness Rotational\"")?,
            dof_rotational: num(
                data.get("DOF").and_then(|d| d.get("Stiffness Rotational")),
                "\"DOF\" / \"Stiffness Rotational\"",
            )?,
        });
    }
    Ok(out)
}
