//! The geometry of going downhill: heights, a face's downhill direction,
//! slopes, and which side of an edge or corner a direction points to.

use crate::surface::tolerance::{DIRECTION_SINE, FLAT_SLOPE, SLOPE_CAP};
use crate::surface::{corner_index, triangle, Edge, Surface};
use glam::DVec3;

/// Height along gravity (`gravity` is unit): lower is further along it.
pub(super) fn height(gravity: DVec3, p: DVec3) -> f64 {
    -p.dot(gravity)
}

/// What one step reads of a face, read once: each rule used to read the normal and
/// the corners again and project gravity again (the same numbers, computed twice).
#[derive(Debug, Clone, Copy)]
pub(super) struct FaceView {
    pub id: u32,
    pub triangle: [u32; 3],
    pub normal: DVec3,
    /// Gravity projected onto the face plane: the face's downhill direction. Its
    /// length (`rate`) is the sine of the face's dip, the descent per unit length
    /// along it. Independent of the face's winding.
    pub flow: DVec3,
    pub rate: f64,
}

impl FaceView {
    pub fn read(surface: &Surface, gravity: DVec3, face: u32) -> Self {
        Self::read_with_corners(surface, gravity, face).0
    }

    /// `read`, and the face's corners (what crossing it needs as well).
    #[inline(always)]
    pub fn read_with_corners(surface: &Surface, gravity: DVec3, face: u32) -> (Self, [DVec3; 3]) {
        let triangle = surface.triangle(face);
        let corners = triangle.map(|v| surface.position(v));
        (Self::of(face, triangle, corners, gravity), corners)
    }

    /// The view of face `id` from its vertices and their positions, read already.
    pub fn of(id: u32, triangle: [u32; 3], corners: [DVec3; 3], gravity: DVec3) -> Self {
        let normal = triangle::unit_normal(corners);
        let flow = gravity - normal * gravity.dot(normal);
        FaceView {
            id,
            triangle,
            normal,
            flow,
            rate: flow.length(),
        }
    }

    /// Starts reading, all at once, the edges crossing this face may leave by (its
    /// corners were read with it). On a large mesh each is a cache miss; issued
    /// together they overlap instead of waiting in turn (the walk spent most of its
    /// time waiting for them). Changes nothing else.
    pub fn warm(&self, surface: &Surface) {
        let edges = surface.face_edges(self.id);
        std::hint::black_box(edges.map(|e| surface.edge(e).faces));
    }

    /// k = tan(dip), capped at `SLOPE_CAP` (vertical faces).
    pub fn slope(&self, gravity: DVec3) -> f64 {
        capped_ratio(self.rate, gravity.dot(self.normal).abs())
    }

    /// The corner not on the edge with these vertices.
    pub fn opposite_corner(&self, edge: &Edge) -> Option<usize> {
        self.triangle
            .iter()
            .position(|v| !edge.vertices.contains(v))
    }

    /// Which corner vertex `v` is.
    pub fn corner_of(&self, v: u32) -> Option<usize> {
        corner_index(self.triangle, v)
    }
}

/// k = vertical drop / horizontal run of the straight move a → b, capped.
pub(super) fn move_slope(gravity: DVec3, a: DVec3, b: DVec3) -> f64 {
    let u = b - a;
    let drop = u.dot(gravity);
    capped_ratio(drop.abs(), (u - gravity * drop).length())
}

/// Sine of a dip (or descent rate) clearly above horizontal; false for NaN.
pub(super) fn is_sloped(rate: f64) -> bool {
    rate > FLAT_SLOPE
}

/// Positive and not NaN.
pub(super) fn positive(x: f64) -> bool {
    x > 0.0
}

fn capped_ratio(rise: f64, run: f64) -> f64 {
    if !positive(rise) {
        0.0
    } else if rise >= SLOPE_CAP * run {
        SLOPE_CAP
    } else {
        rise / run
    }
}

/// Where a face's downhill direction points, seen from one of its edges.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Side {
    /// Away from the edge, into the face.
    Into,
    /// Parallel to the edge (within `DIRECTION_SINE`).
    Along,
    /// Towards the edge: the flow leaves the face over it.
    Out,
}

/// `flow` (in the plane of the face, of length `length`: the face's `rate`) relative
/// to edge a–b, whose face has its third corner at `o`.
pub(super) fn side(flow: DVec3, length: f64, a: DVec3, b: DVec3, o: DVec3) -> Side {
    if !positive(length) {
        return Side::Along;
    }
    // Towards `o`, square to the edge; the sine is compared squared (no square roots
    // where only the side is asked).
    let (along, to_o) = (b - a, o - a);
    let inward = to_o - along * (to_o.dot(along) / along.length_squared());
    let toward = flow.dot(inward);
    let limit = DIRECTION_SINE * DIRECTION_SINE * length * length * inward.length_squared();
    // False for NaN: then it runs along.
    let clear_of_the_edge = toward * toward > limit;
    if !clear_of_the_edge {
        Side::Along
    } else if toward > 0.0 {
        Side::Into
    } else {
        Side::Out
    }
}

/// Does `direction` (of length `length`: a face's `rate`), started at corner `v` of
/// triangle v-a-b, run inside the corner's wedge (on its sides within
/// `DIRECTION_SINE`)? Winding-independent.
pub(super) fn in_wedge(v: DVec3, a: DVec3, b: DVec3, direction: DVec3, length: f64) -> bool {
    let (e1, e2) = (a - v, b - v);
    let n = e1.cross(e2);
    let scale = length * n.length();
    if !positive(scale) {
        return false;
    }
    let past_first = e1.cross(direction).dot(n) / (scale * e1.length());
    // Outside past the first side: the second is not worked out (at a minimum every
    // face of the vertex is tested, and about half end here).
    if past_first < -DIRECTION_SINE || past_first.is_nan() {
        return false;
    }
    let before_second = direction.cross(e2).dot(n) / (scale * e2.length());
    before_second >= -DIRECTION_SINE
}
