//! Frames, sides, sign rules and units: every convention of hpopt lives here.
//!
//! * Units: millimetres, newtons, degrees in every file and report; radians
//!   only inside computations.
//! * Frames: `iso8855` (x forward, y left, z up) and `adams` (x rearward,
//!   y right, z up). Both are right-handed and share z, so one is the other
//!   turned 180° about z: a geometry written in either describes the same
//!   mechanism. Every value hpopt reports is in the geometry's own frame.
//! * Side: a corner is a left corner when its wheel centre lies on the
//!   frame's left (y > 0 in `iso8855`, y < 0 in `adams`). The *outward*
//!   unit vector `o` points away from the vehicle centreline on that side.
//! * Travel: positive in bump (jounce), the wheel centre moving up relative
//!   to the body, measured from design.
//! * Camber: positive when the top of the wheel leans outboard. With `a` the
//!   outward unit spin axis, camber = −asin(a·z).
//! * Toe: positive toe-in (the front of the wheel points to the centreline).
//!   With `f` the forward unit vector, toe = atan2(a·f, a·o).
//! * Ride-height change: positive when the body sits higher.

use nalgebra::Vector3;
use std::fmt;

/// The mirror image in the vehicle's centre plane, y → −y (the same plane
/// in both frames: y is lateral in `iso8855` and `adams`): the axle's other
/// corner, the far end of a heave spring.
#[inline]
pub fn mirror<S: crate::math::Real>(v: &Vector3<S>) -> Vector3<S> {
    Vector3::new(v.x, -v.y, v.z)
}

/// Millimetres per metre is not needed: everything is in mm. Degrees per radian.
pub const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

/// The coordinate frame a geometry is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Frame {
    /// x forward, y left, z up.
    #[serde(rename = "iso8855")]
    Iso8855,
    /// x rearward, y right, z up (Adams/Car global coordinates).
    #[serde(rename = "adams")]
    Adams,
}

impl Frame {
    /// The names accepted in files, for error messages.
    pub const NAMES: &'static str = "\"adams\" or \"iso8855\"";

    /// Parses a frame name as written in a geometry file.
    pub fn parse(name: &str) -> Option<Frame> {
        match name {
            "iso8855" => Some(Frame::Iso8855),
            "adams" => Some(Frame::Adams),
            _ => None,
        }
    }

    /// The file name of the frame.
    pub fn name(self) -> &'static str {
        match self {
            Frame::Iso8855 => "iso8855",
            Frame::Adams => "adams",
        }
    }

    /// Unit vector pointing forward (direction of travel), in this frame.
    pub fn forward(self) -> Vector3<f64> {
        match self {
            Frame::Iso8855 => Vector3::x(),
            Frame::Adams => -Vector3::x(),
        }
    }

    /// Unit vector pointing to the vehicle's left, in this frame.
    pub fn left(self) -> Vector3<f64> {
        match self {
            Frame::Iso8855 => Vector3::y(),
            Frame::Adams => -Vector3::y(),
        }
    }

    /// Unit vector pointing up (the same in both frames).
    pub fn up(self) -> Vector3<f64> {
        Vector3::z()
    }

    /// Expresses a point given in `self` in the frame `to`.
    pub fn convert(self, to: Frame, p: Vector3<f64>) -> Vector3<f64> {
        if self == to {
            p
        } else {
            // 180° about z, its own inverse.
            Vector3::new(-p.x, -p.y, p.z)
        }
    }
}

impl fmt::Display for Frame {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Which side of the vehicle a corner is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    Left,
    Right,
}

impl Side {
    /// The side of a wheel centre at `p` in `frame`; `None` on the centreline.
    pub fn of_point(frame: Frame, p: &Vector3<f64>) -> Option<Side> {
        let l = p.dot(&frame.left());
        if l > 0.0 {
            Some(Side::Left)
        } else if l < 0.0 {
            Some(Side::Right)
        } else {
            None
        }
    }

    /// Unit vector pointing outboard on this side, in `frame`.
    pub fn outward(self, frame: Frame) -> Vector3<f64> {
        match self {
            Side::Left => frame.left(),
            Side::Right => -frame.left(),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}

/// The frame-dependent unit vectors of one corner: forward `f`, outward `o`,
/// up `z`. Every angle in [`crate::metrics`] is computed from these.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerAxes {
    pub forward: Vector3<f64>,
    pub outward: Vector3<f64>,
    pub up: Vector3<f64>,
}

impl CornerAxes {
    pub fn new(frame: Frame, side: Side) -> CornerAxes {
        CornerAxes {
            forward: frame.forward(),
            outward: side.outward(frame),
            up: frame.up(),
        }
    }

    /// Camber in radians of the outward unit spin axis `a` (+ top outboard).
    pub fn camber(&self, a: &Vector3<f64>) -> f64 {
        -a.dot(&self.up).clamp(-1.0, 1.0).asin()
    }

    /// Toe in radians of the outward unit spin axis `a` (+ toe-in).
    pub fn toe(&self, a: &Vector3<f64>) -> f64 {
        a.dot(&self.forward).atan2(a.dot(&self.outward))
    }

    /// The outward unit spin axis of a wheel with the given camber and toe
    /// (radians): the inverse of [`CornerAxes::camber`] and [`CornerAxes::toe`].
    pub fn spin_axis(&self, camber: f64, toe: f64) -> Vector3<f64> {
        let ground = self.outward * toe.cos() + self.forward * toe.sin();
        ground * camber.cos() - self.up * camber.sin()
    }
}

/// Longest user-supplied text echoed in a message, in characters.
pub const MAX_ECHO_CHARS: usize = 80;

/// A user-supplied text cut for echoing in an error message.
pub fn clip(s: &str) -> String {
    if s.chars().count() <= MAX_ECHO_CHARS {
        s.to_string()
    } else {
        let head: String = s.chars().take(MAX_ECHO_CHARS).collect();
        format!("{head}… ({} characters)", s.chars().count())
    }
}

/// A number as short as it reads back exactly (`1e308`, not 309 digits):
/// the form of every number echoed in a message.
pub fn short(v: f64) -> String {
    format!("{v:?}")
}

/// A number with `decimals` decimals, never written as −0 (`-0.000` is
/// `0.000`): the one number format of every file hpopt writes.
pub fn fixed(v: f64, decimals: usize) -> String {
    let mut s = String::with_capacity(24);
    push_fixed(&mut s, v, decimals);
    s
}

/// [`fixed`], appended to `out`: the same characters, without an
/// allocation of its own.
///
/// Fast path, exact by construction: for `decimals ≤ 15` and `|v|·10^d <
/// 2^52`, `m = v·10^d` is computed with one rounding (relative 2⁻⁵³, so
/// within half an ulp of the exact product). Whenever `m`'s fraction is
/// more than two ulps away from ½ (four times that error) the exact
/// product rounds to the same integer as `m`, and that integer's digits are the correctly rounded
/// decimal Rust's formatter gives. Every other value (near a tie, huge,
/// non-finite) goes through the formatter itself.
pub fn push_fixed(out: &mut String, v: f64, decimals: usize) {
    use std::fmt::Write;
    const POW10: [f64; 16] = [
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
    ];
    const LIMIT: f64 = 4_503_599_627_370_496.0; // 2^52
    if decimals < POW10.len() && v.is_finite() {
        let m = v.abs() * POW10[decimals];
        if m < LIMIT {
            let floor = m.floor();
            let frac = m - floor; // exact: m and floor share an exponent range
            let ulp = f64::EPSILON * m.max(1.0);
            if (frac - 0.5).abs() > 2.0 * ulp {
                let q = if frac > 0.5 { floor + 1.0 } else { floor } as u64;
                if q != 0 && v < 0.0 {
                    out.push('-');
                }
                let scale = POW10[decimals] as u64;
                let _ = write!(out, "{}", q / scale);
                if decimals > 0 {
                    let _ = write!(out, ".{:0decimals$}", q % scale);
                }
                return;
            }
        }
    }
    let start = out.len();
    let _ = write!(out, "{v:.decimals$}");
    let s = &out[start..];
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        out.remove(start);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The mirror negates y only, bit for bit, and is its own inverse; a
    /// point on the centre plane is its own image.
    #[test]
    fn the_mirror_negates_y_and_undoes_itself() {
        let v = Vector3::new(1.25, -780.5, 310.0);
        let m = mirror(&v);
        assert_eq!((m.x, m.y, m.z), (1.25, 780.5, 310.0));
        assert_eq!(mirror(&m), v);
        let c = Vector3::new(3.0, 0.0, -2.0);
        assert_eq!(mirror(&c), c);
    }

    /// The fast path of `fixed` gives exactly the formatter's characters:
    /// random values over 40 decades, every decimal count, exact ties
    /// (k/2^n), values a hair from a tie, integers, signs and −0.
    #[test]
    fn fixed_equals_the_formatter() {
        fn reference(v: f64, d: usize) -> String {
            let s = format!("{v:.d$}");
            if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
                s[1..].to_string()
            } else {
                s
            }
        }
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut values = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.5,
            2.5,
            0.125,
            -0.125,
            1e15,
            4.5e15,
            1e300,
            f64::MIN_POSITIVE,
        ];
        for _ in 0..200_000 {
            let r = next();
            let mantissa = (r >> 11) as f64 / (1u64 << 53) as f64;
            let exponent = (r % 40) as i32 - 20;
            let sign = if r & 1 == 0 { 1.0 } else { -1.0 };
            values.push(sign * mantissa * 10f64.powi(exponent));
            // A tie of binary fractions and its two neighbours.
            let tie = (next() % 100_000) as f64 / 2f64.powi((next() % 12) as i32 + 1);
            values.extend([
                tie,
                f64::from_bits(tie.to_bits() + 1),
                f64::from_bits(tie.to_bits().saturating_sub(1)),
            ]);
        }
        for v in values {
            for d in 0..18 {
                assert_eq!(fixed(v, d), reference(v, d), "value {v:e}, {d} decimals");
            }
        }
    }

    /// Round trip of angles through a spin axis; 1e-12 rad is rounding.
    #[test]
    fn spin_axis_round_trip() {
        const TOL: f64 = 1e-12;
        for frame in [Frame::Adams, Frame::Iso8855] {
            for side in [Side::Left, Side::Right] {
                let ax = CornerAxes::new(frame, side);
                let a = ax.spin_axis(-0.025, 0.003);
                assert!((ax.camber(&a) + 0.025).abs() < TOL);
                assert!((ax.toe(&a) - 0.003).abs() < TOL);
            }
        }
    }

    #[test]
    fn frame_conversion_is_an_involution() {
        let p = Vector3::new(1.0, -2.0, 3.0);
        let q = Frame::Adams.convert(Frame::Iso8855, p);
        assert_eq!(q, Vector3::new(-1.0, 2.0, 3.0));
        assert_eq!(Frame::Iso8855.convert(Frame::Adams, q), p);
    }
}
