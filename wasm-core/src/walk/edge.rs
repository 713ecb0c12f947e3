//! On an edge: enter the steepest face beside it whose downhill direction
//! points away from the edge; else flow along the edge (a valley or crease),
//! or drip off if the flow crosses an edge with no face across it.

use super::descent::{is_sloped, move_slope, side, FaceView, Side};
use super::face::{cross_face_at, scaled_rates};
use super::{Carrier, Move, Stop};
use crate::surface::tolerance::DIRECTION_SINE;
use crate::surface::{corner as corner_of, Edge, Surface, SurfacePoint, NO_FACE};
use glam::DVec3;

pub(super) fn leave_edge(
    surface: &Surface,
    gravity: DVec3,
    edge_id: u32,
    t: f64,
    came_from: Option<Carrier>,
) -> Result<Move, Stop> {
    let edge = *surface.edge(edge_id);
    let ends = edge.vertices.map(|v| surface.position(v));
    // Only on the mesh boundary does flow leaving over the edge matter (it drips off).
    let missing = edge.faces.contains(&NO_FACE);
    // Inside the mesh, out of one face of the edge: the other is the only way on (the
    // face just left is never entered again), so nothing is ranked. Most crossings.
    if let (Some(Carrier::Face(left)), false) = (came_from, missing) {
        if let Some(next) = the_other(&edge, left) {
            let (face, corners) = FaceView::read_with_corners(surface, gravity, next);
            face.warm(surface);
            let rates = scaled_rates(corners, &face);
            return match flows_into(&face, rates, &edge, ends) {
                Some(corner) => enter(surface, gravity, (&face, corners, rates), &edge, t, corner),
                None => along(gravity, edge_id, &edge, ends),
            };
        }
    }
    let mut best: Option<(FaceView, usize)> = None;
    let mut flows_over = false;
    for f in edge.faces {
        if f == NO_FACE {
            continue;
        }
        // The face just left is never entered again: off the boundary, nothing of it
        // matters (its reads and its dip were the most repeated work of the walk).
        let left = came_from == Some(Carrier::Face(f));
        if left && !missing {
            continue;
        }
        let face = FaceView::read(surface, gravity, f);
        if !left {
            face.warm(surface);
        }
        let Some(corner) = face.opposite_corner(&edge) else {
            continue;
        };
        if !is_sloped(face.rate) {
            continue;
        }
        // Never straight back into the face we just left (no ping-pong).
        let candidate = !left && best.is_none_or(|(best, _)| face.rate > best.rate);
        if !(candidate || missing) {
            continue;
        }
        let o = surface.position(corner_of(face.triangle, corner));
        let [a, b] = ends;
        match side(face.flow, face.rate, a, b, o) {
            Side::Into if candidate => best = Some((face, corner)),
            Side::Out => flows_over = true,
            _ => {}
        }
    }
    if let Some((face, corner)) = best {
        let corners = surface.corners(face.id);
        let rates = scaled_rates(corners, &face);
        return enter(surface, gravity, (&face, corners, rates), &edge, t, corner);
    }
    // An edge with no face across it is the mesh boundary: flow over it drips off.
    if missing && (flows_over || edge.faces == [NO_FACE; 2]) {
        return Err(Stop::Boundary);
    }
    along(gravity, edge_id, &edge, ends)
}

/// The face of `edge` other than `face`, if `face` is one of its two.
fn the_other(edge: &Edge, face: u32) -> Option<u32> {
    match edge.faces {
        [f, other] | [other, f] if f == face => Some(other),
        _ => None,
    }
}

/// The corner opposite `edge` of `face` when the face's flow runs into it from the
/// edge: `side`'s `Into`, told from the corner's scaled rate (`rates`), which is the
/// flow's component square to the edge times the edge's length (no division).
fn flows_into(face: &FaceView, rates: DVec3, edge: &Edge, [a, b]: [DVec3; 2]) -> Option<usize> {
    let corner = face.opposite_corner(edge)?;
    if !is_sloped(face.rate) {
        return None;
    }
    let rate = corner_of(rates.to_array(), corner);
    let limit = DIRECTION_SINE * DIRECTION_SINE * face.rate * face.rate * a.distance_squared(b);
    (rate > 0.0 && rate * rate > limit).then_some(corner)
}

/// Into `face` (its view, corners and rates) from the point at `t` on `edge` (its
/// corner opposite the edge is `corner`).
fn enter(
    surface: &Surface,
    gravity: DVec3,
    (face, corners, rates): (&FaceView, [DVec3; 3], DVec3),
    edge: &Edge,
    t: f64,
    corner: usize,
) -> Result<Move, Stop> {
    // The edge point in the face's barycentric coordinates.
    let mut bary = DVec3::ZERO;
    for (v, weight) in edge.vertices.into_iter().zip([1.0 - t, t]) {
        let at = face.corner_of(v).ok_or(Stop::Boundary)?;
        bary[at] = weight;
    }
    let exits = [0, 1, 2].map(|i| i != corner);
    cross_face_at(surface, gravity, face, corners, rates, bary, exits)
}

/// Down the edge itself (a valley or crease), to its lower end.
fn along(gravity: DVec3, edge_id: u32, edge: &Edge, [a, b]: [DVec3; 2]) -> Result<Move, Stop> {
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
        position: to,
    })
}

/// Can a droplet flow along this edge? Yes for a valley (no face beside it
/// leads away from it) and for a boundary edge whose face runs along it.
pub(super) fn carries_flow(surface: &Surface, gravity: DVec3, edge_id: u32) -> bool {
    let edge = *surface.edge(edge_id);
    if edge.non_manifold() {
        return false;
    }
    let missing = edge.faces.contains(&NO_FACE);
    let [a, b] = edge.vertices.map(|v| surface.position(v));
    edge.faces.iter().filter(|&&f| f != NO_FACE).all(|&f| {
        let face = FaceView::read(surface, gravity, f);
        if !is_sloped(face.rate) {
            return true;
        }
        let Some(corner) = face.opposite_corner(&edge) else {
            return false;
        };
        let o = surface.position(corner_of(face.triangle, corner));
        match side(face.flow, face.rate, a, b, o) {
            Side::Into => false,
            Side::Out => !missing,
            Side::Along => true,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `flows_into` (from the entered corner's scaled rate) is `side`'s `Into` (from the
    /// inward direction): on random faces and gravities, and on flows at sines of 1e-7,
    /// 2e-9, 5e-10 and 1e-11 from the edge's direction (clear of it, just clear of it,
    /// along it within `DIRECTION_SINE`), into and out of the face.
    #[test]
    fn flows_into_is_sides_into_told_from_the_entered_corners_rate() {
        let mut next = crate::test_numbers::centred(5);
        let edge = Edge {
            vertices: [0, 1],
            faces: [0, 1],
        };
        let (mut into, mut not_into) = (0, 0);
        for round in 0..5000 {
            let size = [1e-3, 1.0, 1e3][round % 3];
            let corners = [0; 3].map(|_| DVec3::new(next(), next(), next()) * size);
            let [a, b, o] = corners;
            let normal = (b - a).cross(o - a);
            let (Some(along), Some(up)) = ((b - a).try_normalize(), normal.try_normalize()) else {
                continue;
            };
            let inward = up.cross(along);
            let gravity = match round % 5 {
                0 => DVec3::new(next(), next(), next()),
                // Nearly along the edge, a little into or out of the face: clear of it,
                // just clear (twice `DIRECTION_SINE`), just along it (half) and along it.
                k => {
                    let sine = [1e-7, 2e-9, 5e-10, 1e-11][k - 1] * next().signum();
                    along * next().signum() + inward * sine + up * next()
                }
            };
            let face = FaceView::of(0, [0, 1, 2], corners, gravity);
            let expected =
                is_sloped(face.rate) && side(face.flow, face.rate, a, b, o) == Side::Into;
            let got = flows_into(&face, scaled_rates(corners, &face), &edge, [a, b]);
            assert_eq!(got.is_some(), expected, "round {round}: {face:?}");
            if let Some(corner) = got {
                assert_eq!(corner, 2, "round {round}: the corner opposite the edge");
            }
            if expected {
                into += 1;
            } else {
                not_into += 1;
            }
        }
        assert!(into > 500 && not_into > 500, "into {into}, not {not_into}");
    }
}
