//! Geometry the properties measure with, written independently of the crate's own.

use bloodstream_core::surface::{Surface, SurfacePoint};
use bloodstream_core::walk::{Carrier, Track};
use glam::DVec3;

/// Lengths are judged relative to the model: this fraction of its diagonal.
pub const ON_SURFACE: f64 = 1e-9;
/// A height may rise by at most this fraction of the diagonal (rounding only).
pub const RISE: f64 = 1e-12;

/// Height along gravity: lower is further along it. Any nonzero finite gravity
/// (scaled first, so that 1e-300 or 1e300 normalise).
pub fn height(gravity: DVec3, p: DVec3) -> f64 {
    let unit = (gravity / gravity.abs().max_element()).normalize();
    -p.dot(unit)
}

/// Distance from `p` to segment a–b.
pub fn to_segment(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 {
        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + ab * t)
}

/// Distance from `p` to triangle abc: to its plane when `p` projects inside,
/// else to the nearest side (works for slivers and degenerate triangles too).
pub fn to_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let sides = to_segment(p, a, b)
        .min(to_segment(p, b, c))
        .min(to_segment(p, c, a));
    let n = (b - a).cross(c - a);
    let Some(unit) = n.try_normalize() else {
        return sides;
    };
    let q = p - unit * (p - a).dot(unit);
    let inside = [(a, b), (b, c), (c, a)]
        .iter()
        .all(|&(u, v)| (v - u).cross(q - u).dot(n) >= 0.0);
    if inside {
        p.distance(q).min(sides)
    } else {
        sides
    }
}

/// How far `p` is from the surface, by the crate's closest-point query.
pub fn off_surface(surface: &Surface, p: DVec3) -> f64 {
    p.distance(surface.point_position(&surface.closest_point(p)))
}

/// The same by brute force over every face (to tell a bad query from a bad point).
pub fn off_surface_brute(surface: &Surface, p: DVec3) -> f64 {
    (0..surface.face_count())
        .map(|f| {
            let [a, b, c] = surface.corners(f);
            to_triangle(p, a, b, c)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Distance from `p` to the face or edge a segment runs on.
pub fn off_carrier(surface: &Surface, carrier: Carrier, p: DVec3) -> f64 {
    match carrier {
        Carrier::Face(f) => {
            let [a, b, c] = surface.corners(f);
            to_triangle(p, a, b, c)
        }
        Carrier::Edge(e) => {
            let [a, b] = surface.edge(e).vertices.map(|v| surface.position(v));
            to_segment(p, a, b)
        }
    }
}

/// Does surface point `point` belong to the closed face or edge `carrier`?
pub fn on_carrier(surface: &Surface, carrier: Carrier, point: &SurfacePoint) -> bool {
    match (carrier, *point) {
        (Carrier::Face(f), SurfacePoint::Face { face, .. }) => face == f,
        (Carrier::Face(f), SurfacePoint::Edge { edge, .. }) => {
            surface.face_edges(f).contains(&edge)
        }
        (Carrier::Face(f), SurfacePoint::Vertex(v)) => surface.triangle(f).contains(&v),
        (Carrier::Edge(e), SurfacePoint::Edge { edge, .. }) => edge == e,
        (Carrier::Edge(e), SurfacePoint::Vertex(v)) => surface.edge(e).vertices.contains(&v),
        (Carrier::Edge(_), SurfacePoint::Face { .. }) => false,
    }
}

pub fn point_is_finite(point: &SurfacePoint) -> bool {
    match *point {
        SurfacePoint::Vertex(_) => true,
        SurfacePoint::Edge { t, .. } => t.is_finite(),
        SurfacePoint::Face { bary, .. } => bary.is_finite(),
    }
}

/// The track as points: its start, then every segment end.
pub fn points(track: &Track) -> Vec<DVec3> {
    std::iter::once(track.start)
        .chain(track.segments.iter().map(|s| s.to))
        .collect()
}

pub fn length(track: &Track) -> f64 {
    track.segments.iter().map(|s| s.length()).sum()
}
