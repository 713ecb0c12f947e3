//! Surface points: where they are, their normal, the closest one to a
//! position, and their canonical (snapped) form.

use super::tolerance::SNAP_BARY;
use super::{corner, triangle, Surface, SurfacePoint};
use glam::DVec3;

/// What a closest-point query without an answer (a non-finite point) gives: the
/// centroid of face 0.
const NO_CLOSEST_POINT: SurfacePoint = SurfacePoint::Face {
    face: 0,
    bary: DVec3::splat(1.0 / 3.0),
};

impl Surface {
    /// World position of a surface point.
    pub fn point_position(&self, point: &SurfacePoint) -> DVec3 {
        match *point {
            SurfacePoint::Vertex(v) => self.position(v),
            SurfacePoint::Edge { edge, t } => {
                let [a, b] = self.edge(edge).vertices.map(|v| self.position(v));
                a.lerp(b, t)
            }
            SurfacePoint::Face { face, bary } => {
                let [a, b, c] = self.corners(face);
                a * bary.x + b * bary.y + c * bary.z
            }
        }
    }
    /// Interpolated unit vertex normal at a surface point (smooth, for drawing).
    pub fn point_normal(&self, point: &SurfacePoint) -> DVec3 {
        let (sum, face) = match *point {
            SurfacePoint::Vertex(v) => return self.vertex_normal(v),
            SurfacePoint::Edge { edge, t } => {
                let e = self.edge(edge);
                let [a, b] = e.vertices.map(|v| self.vertex_normal(v));
                let face = self
                    .vertex_faces(e.vertices[0])
                    .first()
                    .copied()
                    .unwrap_or(0);
                (a.lerp(b, t), face)
            }
            SurfacePoint::Face { face, bary } => {
                let [a, b, c] = self.triangle(face).map(|v| self.vertex_normal(v));
                (a * bary.x + b * bary.y + c * bary.z, face)
            }
        };
        sum.try_normalize()
            .unwrap_or_else(|| self.face_normal(face))
    }
    /// The surface point closest to `p` (spatial index, not a linear scan).
    /// Lands on an `Edge` or `Vertex` when it is (within `SNAP_BARY`) on one.
    /// A non-finite `p` gives the centroid of face 0.
    pub fn closest_point(&self, p: DVec3) -> SurfacePoint {
        let p = self.within_reach(p);
        let Some(hit) = self.bvh.closest(p, &self.positions) else {
            return NO_CLOSEST_POINT;
        };
        self.snap(SurfacePoint::Face {
            face: hit.face,
            bary: hit.bary,
        })
        .unwrap_or(NO_CLOSEST_POINT)
    }
    /// Where the surface point closest to `p` is: `closest_point`'s position, as
    /// the search found it (before snapping to an edge or vertex within `SNAP_BARY`,
    /// so it may differ in the last bits), without reading the face again. A
    /// non-finite `p` gives the centroid of face 0.
    pub fn closest_position(&self, p: DVec3) -> DVec3 {
        match self.bvh.closest(self.within_reach(p), &self.positions) {
            Some(hit) => hit.point,
            None => self.point_position(&NO_CLOSEST_POINT),
        }
    }
    /// A point far beyond the model (squared distances would overflow) moved
    /// toward it, to 1e6 model sizes away along the same direction: from there
    /// the closest point is the same to within 1e-6 of the model's size.
    fn within_reach(&self, p: DVec3) -> DVec3 {
        let [min, max] = [self.info.bbox.min, self.info.bbox.max].map(DVec3::from);
        let centre = 0.5 * (min + max);
        let reach = 1e6 * self.scale.max(f64::MIN_POSITIVE);
        let offset = p - centre;
        let largest = offset.abs().max_element();
        if largest <= reach {
            return p;
        }
        centre + (offset / largest).normalize_or_zero() * reach
    }
    /// Barycentric coordinates of `p` projected onto the plane of `face` (unclamped).
    pub fn barycentric(&self, face: u32, p: DVec3) -> DVec3 {
        let [a, b, c] = self.corners(face);
        triangle::barycentric(p, a, b, c)
    }
    /// Is `point` a valid point of this surface (ids in range, finite coordinates)?
    pub fn contains(&self, point: &SurfacePoint) -> bool {
        match *point {
            SurfacePoint::Vertex(v) => v < self.vertex_count(),
            SurfacePoint::Edge { edge, t } => edge < self.edge_count() && t.is_finite(),
            SurfacePoint::Face { face, bary } => face < self.face_count() && bary.is_finite(),
        }
    }
    /// The canonical form of a point: clamped onto its face or edge, and moved
    /// to the edge or vertex it lies on (within `SNAP_BARY`). `None` if the
    /// point is not on this surface.
    pub fn snap(&self, point: SurfacePoint) -> Option<SurfacePoint> {
        if !self.contains(&point) {
            return None;
        }
        Some(match point {
            SurfacePoint::Vertex(_) => point,
            SurfacePoint::Edge { edge, t } => {
                let [a, b] = self.edge(edge).vertices;
                if t <= SNAP_BARY {
                    SurfacePoint::Vertex(a)
                } else if t >= 1.0 - SNAP_BARY {
                    SurfacePoint::Vertex(b)
                } else {
                    point
                }
            }
            SurfacePoint::Face { face, bary } => {
                let bary = triangle::clamp_barycentric(bary);
                let small = bary.to_array().map(|b| b <= SNAP_BARY);
                // Read only where needed: most points stay in their face, and on a
                // large model the triangle is a cache miss (a sixth of a ray cast).
                let tri = || self.triangle(face);
                match small {
                    [false, false, false] => SurfacePoint::Face { face, bary },
                    // Two (or three, impossible after clamping) near zero: the remaining corner.
                    [true, true, _] => SurfacePoint::Vertex(tri()[2]),
                    [true, _, true] => SurfacePoint::Vertex(tri()[1]),
                    [_, true, true] => SurfacePoint::Vertex(tri()[0]),
                    _ => {
                        // One near zero, at corner i: the edge opposite it.
                        let i = small.iter().position(|&s| s).unwrap_or(0);
                        self.on_side(face, tri(), bary, i).0
                    }
                }
            }
        })
    }

    /// Where a point of `face` (corners `triangle`, clamped `bary`) that leaves it over
    /// the side opposite corner `i` (`bary[i]` = 0) is, snapped as `snap` snaps it, and
    /// the index of the corner each end of that edge is (the edge's vertices[0], [1]).
    fn on_side(
        &self,
        face: u32,
        triangle: [u32; 3],
        bary: DVec3,
        i: usize,
    ) -> (SurfacePoint, [Option<usize>; 2]) {
        // The edge opposite corner i is side i + 1, [v(i+1)–v(i+2)].
        let edge = corner(self.face_edges(face), i + 1);
        let ends = self
            .edge(edge)
            .vertices
            .map(|v| super::corner_index(triangle, v));
        let weight = |at: Option<usize>| at.map_or(0.0, |k| bary[k]);
        let (w0, w1) = (weight(ends[0]), weight(ends[1]));
        let t = if w0 + w1 > 0.0 { w1 / (w0 + w1) } else { 0.5 };
        (SurfacePoint::Edge { edge, t }, ends)
    }

    /// `snap` of a point of `face` whose coordinate `i` is 0 (a walk's exit over the
    /// side opposite corner i), with its position from the face's `corners`: the same
    /// point and position as `snap` and `point_position` give, without their general cases.
    pub(crate) fn snap_exit(
        &self,
        face: u32,
        triangle: [u32; 3],
        corners: [DVec3; 3],
        bary: DVec3,
        i: usize,
    ) -> Option<(SurfacePoint, DVec3)> {
        if !(bary.is_finite() && face < self.face_count()) {
            return None;
        }
        let bary = triangle::clamp_barycentric(bary);
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        // Coordinate i is 0; a second near zero leaves the third corner.
        let at_corner = |c: usize| {
            (
                SurfacePoint::Vertex(corner(triangle, c)),
                corner(corners, c),
            )
        };
        if bary[j] <= SNAP_BARY {
            return Some(at_corner(k));
        }
        if bary[k] <= SNAP_BARY {
            return Some(at_corner(j));
        }
        let (point, ends) = self.on_side(face, triangle, bary, i);
        let position = match (point, ends) {
            (SurfacePoint::Edge { t, .. }, [Some(a), Some(b)]) => {
                corner(corners, a).lerp(corner(corners, b), t)
            }
            _ => self.point_position(&point),
        };
        Some((point, position))
    }
}
