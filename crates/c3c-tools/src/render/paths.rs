//! SVG path text: numbers, rings, polylines, the halfway point of a polyline, height colours.

use super::*;

/// Distance between two points (the kernel's).
pub(super) fn dist(a: Point, b: Point) -> f64 {
    c3c_geometry::Vec2::dist(a, b)
}

/// The point halfway along a polyline.
pub(super) fn halfway(pts: &[Point]) -> Point {
    let total: f64 = pts.windows(2).map(|w| dist(w[0], w[1])).sum();
    let mut left = total / 2.0;
    for w in pts.windows(2) {
        let l = dist(w[0], w[1]);
        if l >= left && l > 0.0 {
            let t = left / l;
            return [
                w[0][0] + t * (w[1][0] - w[0][0]),
                w[0][1] + t * (w[1][1] - w[0][1]),
            ];
        }
        left -= l;
    }
    pts.last().copied().unwrap_or([0.0, 0.0])
}

// ------------------------------------------------------------------------------ drawing

/// A number for SVG attributes: at most 4 decimals, no trailing zeros.
pub(super) fn n(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    match s {
        "-0" | "" => "0".into(),
        _ => s.into(),
    }
}

pub(super) fn ring_path(points: &[Point], out: &mut String) {
    for (k, p) in points.iter().enumerate() {
        let _ = write!(
            out,
            "{}{} {} ",
            if k == 0 { "M" } else { "L" },
            n(p[0]),
            n(p[1])
        );
    }
    if !points.is_empty() {
        out.push_str("Z ");
    }
}

/// An open polyline as SVG path data (`M x y L x y ...`).
pub(super) fn polyline_path(points: &[Point]) -> String {
    let mut d = String::new();
    for (i, p) in points.iter().enumerate() {
        let _ = write!(
            d,
            "{}{} {} ",
            if i == 0 { "M" } else { "L" },
            n(p[0]),
            n(p[1])
        );
    }
    d.trim_end().to_string()
}

pub(super) fn poly_path(points: &[Point]) -> String {
    let mut d = String::new();
    ring_path(points, &mut d);
    d.trim_end().to_string()
}

/// Interpolated colour of a height: light sand (lowest) to slate blue (highest).
pub(super) fn height_color(z: f64, zmin: f64, zmax: f64) -> String {
    const STOPS: [[f64; 3]; 5] = [
        [243.0, 240.0, 231.0],
        [221.0, 230.0, 200.0],
        [163.0, 201.0, 178.0],
        [108.0, 155.0, 170.0],
        [74.0, 101.0, 138.0],
    ];
    let t = if zmax - zmin > 1e-12 {
        ((z - zmin) / (zmax - zmin)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (STOPS.len() - 1) as f64;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - k as f64;
    let c: Vec<u8> = (0..3)
        .map(|i| (STOPS[k][i] + f * (STOPS[k + 1][i] - STOPS[k][i])).round() as u8)
        .collect();
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}
