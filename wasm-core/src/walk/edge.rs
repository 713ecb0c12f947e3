//! On an edge: enter the steepest face beside it whose downhill direction
//! points away from the edge; else flow along the edge (a valley or crease),
//! or drip off if the flow crosses an edge with no face across it.

use super::descent::{face_flow, is_sloped, move_slope, opposite_corner, side, Side};
use super::face::{bary_in_face, cross_face};
use super::{Carrier, Move, Stop};
use crate::surface::{corner as corner_of, Surface, SurfacePoint, NO_FACE};
use glam::DVec3;

pub(super) fn leave_edge(
    surface: &Surface,
    gravity: DVec3,
    edge_id: u32,
    t: f64,
    came_from: Option<Carrier>,
) -> Result<Move, Stop> {
    let edge = *surface.edge(edge_id);
    let [a, b] = edge.vertices.map(|v| surface.position(v));
    let mut best: Option<(f64, u32, usize)> = None;
    let mut flows_over = false;
    for f in edge.faces {
        if f == NO_FACE {
            continue;
        }
        let flow = face_flow(surface, gravity, f);
        let rate = flow.length();
        let Some(corner) = opposite_corner(surface, f, &edge) else {
            continue;
        };
        if !is_sloped(rate) {
            continue;
        }
        let o = surface.position(corner_of(surface.triangle(f), corner));
        match side(flow, a, b, o) {
            // Never straight back into the face we just left (no ping-pong).
            Side::Into
                if came_from != Some(Carrier::Face(f)) && best.is_none_or(|(r, _, _)| rate > r) =>
            {
                best = Some((rate, f, corner));
            }
            Side::Out => flows_over = true,
            _ => {}
        }
    }
    if let Some((_, face, corner)) = best {
        let point = SurfacePoint::Edge { edge: edge_id, t };
        let bary = bary_in_face(surface, face, &point).ok_or(Stop::Boundary)?;
        let exits = [0, 1, 2].map(|i| i != corner);
        return cross_face(surface, gravity, face, bary, exits);
    }
    // An edge with no face across it is the mesh boundary: flow over it drips off.
    let missing = edge.faces.contains(&NO_FACE);
    if missing && (flows_over || edge.faces == [NO_FACE; 2]) {
        return Err(Stop::Boundary);
    }
    let along = b - a;
    let rate = along.dot(gravity) / along.length();
    if !is_sloped(rate.abs()) {
        return Err(Stop::Flat);
    }
    let (from, to, end) = if rate > 0.0 {
        (a, b, edge.vertices[1])
    } else {
        (b, a, edge.vertices[0])
    };
    Ok(Move {
        carrier: Carrier::Edge(edge_id),
        slope: move_slope(gravity, from, to),
        end: SurfacePoint::Vertex(end),
    })
}

/// Can a droplet flow along this edge? Yes for a valley (no face beside it
/// leads away from it) and for a boundary edge whose face runs along it.
pub(super) fn carries_flow(surface: &Surface, gravity: DVec3, edge_id: u32) -> bool {
    let edge = *surface.edge(edge_id);
    if edge.non_manifold || edge.faces == [NO_FACE; 2] {
        return false;
    }
    let missing = edge.faces.contains(&NO_FACE);
    let [a, b] = edge.vertices.map(|v| surface.position(v));
    edge.faces.iter().filter(|&&f| f != NO_FACE).all(|&f| {
        let flow = face_flow(surface, gravity, f);
        if !is_sloped(flow.length()) {
            return true;
        }
        let Some(corner) = opposite_corner(surface, f, &edge) else {
            return false;
        };
        let o = surface.position(corner_of(surface.triangle(f), corner));
        match side(flow, a, b, o) {
            Side::Into => false,
            Side::Out => !missing,
            Side::Along => true,
        }
    })
}
