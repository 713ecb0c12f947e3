//! At a vertex: take the steepest way down among the faces whose downhill
//! direction starts inside their corner, and the valley edges going down.

use super::descent::{in_wedge, is_sloped, move_slope, positive, FaceView};
use super::edge::carries_flow;
use super::face::cross_face;
use super::{Carrier, Move, Stop};
use crate::surface::tolerance::FLAT_SLOPE;
use crate::surface::{corner_index, from_corner, Surface, SurfacePoint};
use glam::DVec3;

#[derive(Clone, Copy)]
enum Way {
    Face { face: FaceView, corner: usize },
    Edge { edge: u32, to: u32 },
}

pub(super) fn leave_vertex(
    surface: &Surface,
    gravity: DVec3,
    v: u32,
    came_from: Option<Carrier>,
) -> Result<Move, Stop> {
    let p = surface.position(v);
    if let Some(stop) = at_a_minimum(surface, gravity, v, p) {
        return Err(stop);
    }
    let Offers {
        mut best,
        steepest,
        mut any_flat,
        mut any_sloped,
        unread,
    } = offers(surface, gravity, v, p, came_from);
    // The steepest edge is the way if it beats every face and is a valley; when it is
    // not a valley, a less steep edge still may be (every edge is looked at again).
    if let Some((rate, edge, to)) = steepest {
        if beats(&best, rate) {
            if carries_flow(surface, gravity, edge) {
                best = Some((rate, Way::Edge { edge, to }));
            } else {
                best = steepest_valley(surface, gravity, v, p, came_from, best);
            }
        }
    }
    if best.is_none() && unread {
        (any_flat, any_sloped) = slopes(surface, gravity, v);
    }
    let steepest_edge = steepest.map(|(rate, edge, to)| (rate, Way::Edge { edge, to }));
    let way = match (best, steepest_edge) {
        (Some((_, way)), _) => way,
        // The only ways down leave the mesh: the droplet drips off its border.
        _ if any_sloped && surface.is_boundary_vertex(v) => return Err(Stop::Boundary),
        (None, Some((_, way))) => way,
        (None, None) => return Err(no_way_down(surface, v, any_flat, any_sloped)),
    };
    take(surface, gravity, p, way)
}

/// What the faces round a vertex offer. Ways are ranked by descent per unit length
/// (cosine of the angle with gravity).
struct Offers {
    /// The steepest way over a face whose downhill direction starts in its corner.
    best: Option<(f64, Way)>,
    /// Steepest downhill edge of all (rate, edge, far end; ties to the lower id): the
    /// fallback when rounding matched no way. The edges are the faces' sides at `v`,
    /// each seen from both faces.
    steepest: Option<(f64, u32, u32)>,
    any_flat: bool,
    any_sloped: bool,
    /// Faces passed over unread: whether they are sloped is asked only if no way is found.
    unread: bool,
}

/// One pass over the faces at `v` (at `p`): their sides and, where a side goes down,
/// their downhill directions.
fn offers(
    surface: &Surface,
    gravity: DVec3,
    v: u32,
    p: DVec3,
    came_from: Option<Carrier>,
) -> Offers {
    let mut o = Offers {
        best: None,
        steepest: None,
        any_flat: false,
        any_sloped: false,
        unread: false,
    };
    for &face in surface.vertex_faces(v) {
        let triangle = surface.triangle(face);
        let corners = triangle.map(|q| surface.position(q));
        let Some(corner) = corner_index(triangle, v) else {
            continue;
        };
        let [_, a, b] = from_corner(corners, corner);
        let [along_a, along_b] = [a - p, b - p];
        let drops = [along_a.dot(gravity), along_b.dot(gravity)];
        // Neither side going down: no edge of this face leads down from `v`, and the
        // face's downhill direction cannot start in this corner (see `at_a_minimum`;
        // only an all but flat face or a sliver corner, whose sines cannot tell a
        // direction from its opposite, could pass the wedge test), so neither its
        // edges nor its dip are worked out.
        if !drops.into_iter().any(positive) {
            o.unread = true;
            continue;
        }
        let [_, a_id, b_id] = from_corner(triangle, corner);
        // Side k runs from corner k to k + 1: the sides at `v` are `corner` (to a) and
        // `corner` + 2 (from b).
        let [to_a, _, from_b] = from_corner(surface.face_edges(face), corner);
        let sides = [
            (to_a, a_id, along_a, drops[0]),
            (from_b, b_id, along_b, drops[1]),
        ];
        for (edge, to, along, drop) in sides {
            if came_from == Some(Carrier::Edge(edge)) {
                continue;
            }
            if let Some(rate) = edge_rate(along, drop) {
                if o.steepest
                    .is_none_or(|(r, e, _)| rate > r || (rate == r && edge < e))
                {
                    o.steepest = Some((rate, edge, to));
                }
            }
        }
        let view = FaceView::of(face, triangle, corners, gravity);
        if !is_sloped(view.rate) {
            o.any_flat = true;
            continue;
        }
        o.any_sloped = true;
        // A face no steeper than the best way so far cannot win: skip its wedge test.
        if came_from == Some(Carrier::Face(face)) || !beats(&o.best, view.rate) {
            continue;
        }
        if in_wedge(p, a, b, view.flow, view.rate) {
            o.best = Some((view.rate, Way::Face { face: view, corner }));
        }
    }
    o
}

/// The move from the vertex at `p` along `way`.
fn take(surface: &Surface, gravity: DVec3, p: DVec3, way: Way) -> Result<Move, Stop> {
    match way {
        Way::Face { face, corner } => {
            let mut bary = DVec3::ZERO;
            bary[corner] = 1.0;
            let exits = [0, 1, 2].map(|i| i == corner);
            cross_face(
                surface,
                gravity,
                &face,
                surface.corners(face.id),
                bary,
                exits,
            )
        }
        Way::Edge { edge, to } => {
            let position = surface.position(to);
            Ok(Move {
                carrier: Carrier::Edge(edge),
                slope: move_slope(gravity, p, position),
                end: SurfacePoint::Vertex(to),
                position,
            })
        }
    }
}

/// Whether any face at `v` is flat, and whether any is sloped.
fn slopes(surface: &Surface, gravity: DVec3, v: u32) -> (bool, bool) {
    let sloped = |&face: &u32| is_sloped(FaceView::read(surface, gravity, face).rate);
    let faces = surface.vertex_faces(v);
    (!faces.iter().all(sloped), faces.iter().any(sloped))
}

/// Does the way with this rate beat the best so far (strictly: the first found wins ties)?
fn beats(best: &Option<(f64, Way)>, rate: f64) -> bool {
    best.is_none_or(|(r, _)| rate > r)
}

/// Descent per unit length along an edge `along` from the vertex (`drop` = along · gravity),
/// when it goes down and is sloped. Not going down (or NaN): its rate is not worked out
/// (at a minimum no edge goes down, and a pole vertex has hundreds).
fn edge_rate(along: DVec3, drop: f64) -> Option<f64> {
    if !positive(drop) {
        return None;
    }
    let rate = drop / along.length();
    is_sloped(rate).then_some(rate)
}

/// `best`, or the steepest valley edge going down from `v` that beats it.
fn steepest_valley(
    surface: &Surface,
    gravity: DVec3,
    v: u32,
    p: DVec3,
    came_from: Option<Carrier>,
    mut best: Option<(f64, Way)>,
) -> Option<(f64, Way)> {
    for edge in surface.vertex_edges(v) {
        if came_from == Some(Carrier::Edge(edge)) {
            continue;
        }
        let [e0, e1] = surface.edge(edge).vertices;
        let to = if e0 == v { e1 } else { e0 };
        let along = surface.position(to) - p;
        let Some(rate) = edge_rate(along, along.dot(gravity)) else {
            continue;
        };
        // Whether it is a valley only matters if it would be the steepest way.
        if beats(&best, rate) && carries_flow(surface, gravity, edge) {
            best = Some((rate, Way::Edge { edge, to }));
        }
    }
    best
}

/// (2 × `FLAT_SLOPE`)²: a side rising faster than this (squared, per unit length squared)
/// leaves no doubt that its face is sloped.
const SURELY_SLOPED: f64 = 4.0 * FLAT_SLOPE * FLAT_SLOPE;

/// How the walk ends at a vertex none of whose neighbours is lower, or `None` when
/// one is. No way down starts there: no edge goes down, and a face's downhill
/// direction d = αe₁ + βe₂ (its sides e₁, e₂ not going down, d·g = rate² > 0) has
/// α or β negative, which puts it outside the corner by a sine of at least
/// rate·sin θ / 2 (θ the corner's angle): beyond `DIRECTION_SINE` unless the face is
/// all but flat or the corner a sliver. So each face is only asked whether it is
/// sloped, mostly from its sides alone: a pole, with hundreds of faces, costs a pass
/// over its corners instead of every face's wedge and every edge.
fn at_a_minimum(surface: &Surface, gravity: DVec3, v: u32, p: DVec3) -> Option<Stop> {
    let (mut any_flat, mut any_sloped) = (false, false);
    for &face in surface.vertex_faces(v) {
        let mut surely_sloped = false;
        for q in surface.corners(face) {
            let along = q - p;
            let drop = along.dot(gravity);
            if positive(drop) {
                return None;
            }
            // A side rising more than twice `FLAT_SLOPE` per unit length: the face's dip
            // is at least its sides' slopes (and rounding is far below the margin).
            surely_sloped |= drop * drop > SURELY_SLOPED * along.length_squared();
        }
        if surely_sloped || is_sloped(FaceView::read(surface, gravity, face).rate) {
            any_sloped = true;
        } else {
            any_flat = true;
        }
    }
    Some(no_way_down(surface, v, any_flat, any_sloped))
}

/// How the walk ends at vertex `v` when no way down leaves it: over the border if a
/// face is sloped and `v` is on it, else flat if a face is flat, else at a minimum.
fn no_way_down(surface: &Surface, v: u32, any_flat: bool, any_sloped: bool) -> Stop {
    if any_sloped && surface.is_boundary_vertex(v) {
        Stop::Boundary
    } else if any_flat {
        Stop::Flat
    } else {
        Stop::Minimum
    }
}
