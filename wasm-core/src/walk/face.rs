//! Inside a face: follow the face's downhill direction to where it leaves the
//! triangle, in barycentric coordinates (no line–line intersections).

use super::descent::{is_sloped, FaceView};
use super::{Carrier, Move};
use crate::surface::triangle::barycentric_gradients;
use crate::surface::Surface;
use crate::walk::Stop;
use glam::DVec3;

/// Moves from `bary` in `face` (whose corners are `corners`) along its downhill
/// direction to the boundary.
/// `exits[i]` allows leaving where coordinate i reaches 0 (over the edge
/// opposite corner i); the entry edge, or the edges at the start vertex, are
/// excluded so that a start on the boundary cannot "exit" where it stands.
pub(super) fn cross_face(
    surface: &Surface,
    gravity: DVec3,
    face: &FaceView,
    corners: [DVec3; 3],
    bary: DVec3,
    exits: [bool; 3],
) -> Result<Move, Stop> {
    if !is_sloped(face.rate) {
        return Err(Stop::Flat);
    }
    let rate = DVec3::from(
        barycentric_gradients(corners[0], corners[1], corners[2]).map(|g| face.flow.dot(g)),
    );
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
    let (end, position) = surface
        .snap_exit(face.id, face.triangle, corners, end, i)
        .ok_or(Stop::Flat)?;
    Ok(Move {
        carrier: Carrier::Face(face.id),
        slope: face.slope(gravity),
        end,
        position,
    })
}
