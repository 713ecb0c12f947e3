//! Inside a face: follow the face's downhill direction to where it leaves the
//! triangle, in barycentric coordinates (no line–line intersections).

use super::descent::{face_flow, face_slope, is_sloped};
use super::{Carrier, Move};
use crate::surface::{Surface, SurfacePoint};
use crate::walk::Stop;
use glam::DVec3;

/// Moves from `bary` in `face` along its downhill direction to the boundary.
/// `exits[i]` allows leaving where coordinate i reaches 0 (over the edge
/// opposite corner i); the entry edge, or the edges at the start vertex, are
/// excluded so that a start on the boundary cannot "exit" where it stands.
pub(super) fn cross_face(
    surface: &Surface,
    gravity: DVec3,
    face: u32,
    bary: DVec3,
    exits: [bool; 3],
) -> Result<Move, Stop> {
    let flow = face_flow(surface, gravity, face);
    if !is_sloped(flow.length()) {
        return Err(Stop::Flat);
    }
    let rate = surface.barycentric_direction(face, flow);
    let mut exit: Option<(usize, f64)> = None;
    let (rates, barys) = (rate.to_array(), bary.to_array());
    for (i, ((&open, &r), &b)) in exits.iter().zip(&rates).zip(&barys).enumerate() {
        if open && r < 0.0 {
            let t = b.max(0.0) / -r;
            if exit.is_none_or(|(_, best)| t < best) {
                exit = Some((i, t));
            }
        }
    }
    // No allowed exit ahead: only possible for a direction rounding made parallel.
    let Some((i, t)) = exit else {
        return Err(Stop::Flat);
    };
    let mut end = bary + rate * t;
    end[i] = 0.0;
    let end = surface
        .snap(SurfacePoint::Face { face, bary: end })
        .ok_or(Stop::Flat)?;
    Ok(Move {
        carrier: Carrier::Face(face),
        slope: face_slope(surface, gravity, face),
        end,
    })
}

/// Barycentric coordinates in `face` of a point on its boundary or inside it.
pub(super) fn bary_in_face(surface: &Surface, face: u32, point: &SurfacePoint) -> Option<DVec3> {
    let tri = surface.triangle(face);
    let corner = |v: u32| tri.iter().position(|&c| c == v);
    let mut bary = DVec3::ZERO;
    match *point {
        SurfacePoint::Vertex(v) => bary[corner(v)?] = 1.0,
        SurfacePoint::Edge { edge, t } => {
            let [a, b] = surface.edge(edge).vertices;
            bary[corner(a)?] = 1.0 - t;
            bary[corner(b)?] = t;
        }
        SurfacePoint::Face { face: f, bary: b } => {
            if f != face {
                return None;
            }
            bary = b;
        }
    }
    Some(bary)
}
