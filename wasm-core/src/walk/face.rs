//! Inside a face: follow the face's downhill direction to where it leaves the
//! triangle, in barycentric coordinates (no line–line intersections).

use super::descent::{is_sloped, FaceView};
use super::{Carrier, Move};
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
    let rates = scaled_rates(corners, face);
    cross_face_at(surface, gravity, face, corners, rates, bary, exits)
}

/// `cross_face` with the face's `scaled_rates` worked out already.
pub(super) fn cross_face_at(
    surface: &Surface,
    gravity: DVec3,
    face: &FaceView,
    corners: [DVec3; 3],
    rate: DVec3,
    bary: DVec3,
    exits: [bool; 3],
) -> Result<Move, Stop> {
    if !is_sloped(face.rate) {
        return Err(Stop::Flat);
    }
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

/// How fast each barycentric coordinate changes along a face's `flow`, times the
/// face's doubled area |n| (n = e₁ × e₂; the scale cancels in `bary + rate · t`, so
/// no division is needed). With m = n̂ × flow (n̂ the unit normal, zero for a
/// degenerate face: then nothing changes and no exit is found), `flow · (e₂ × n) / |n|`
/// = `e₂ · m` and `flow · (n × e₁) / |n|` = `−e₁ · m`.
pub(super) fn scaled_rates([a, b, c]: [DVec3; 3], face: &FaceView) -> DVec3 {
    let m = face.normal.cross(face.flow);
    let (r1, r2) = ((c - a).dot(m), -(b - a).dot(m));
    DVec3::new(-r1 - r2, r1, r2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::triangle::barycentric_gradients;

    /// `scaled_rates` is each barycentric coordinate's gradient dotted with the face's
    /// flow, times the face's doubled area: for faces of any shape, size and tilt, and
    /// any gravity (a wrong sign, axis or scale fails it).
    #[test]
    fn scaled_rates_are_the_gradients_along_the_flow_times_the_doubled_area() {
        let mut next = crate::test_numbers::centred(11);
        let mut checked = 0;
        for round in 0..600 {
            let size = [1e-3, 1.0, 1e3][round % 3];
            let corners = [0; 3].map(|_| DVec3::new(next(), next(), next()) * size);
            let Some(gravity) = DVec3::new(next(), next(), next()).try_normalize() else {
                continue;
            };
            let face = FaceView::of(0, [0, 1, 2], corners, gravity);
            let [a, b, c] = corners;
            let doubled_area = (b - a).cross(c - a).length();
            let expected = barycentric_gradients(a, b, c).map(|g| g.dot(face.flow) * doubled_area);
            let got = scaled_rates(corners, &face).to_array();
            for (k, (got, expected)) in got.into_iter().zip(expected).enumerate() {
                let tolerance = 1e-9 * (expected.abs() + size);
                assert!(
                    (got - expected).abs() <= tolerance,
                    "round {round}, corner {k}: {got} against {expected}"
                );
            }
            checked += 1;
        }
        assert!(checked > 500, "only {checked} faces checked");
    }
}
