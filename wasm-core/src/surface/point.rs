//! Surface points: where they are, their normal, the closest one to a
//! position, and their canonical (snapped) form.

use super::tolerance::SNAP_BARY;
use super::{triangle, Surface, SurfacePoint};
use glam::DVec3;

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
        let centroid = SurfacePoint::Face {
            face: 0,
            bary: DVec3::splat(1.0 / 3.0),
        };
        let p = self.within_reach(p);
        let Some(hit) = self.bvh.closest(p, &self.positions) else {
            return centroid;
        };
        self.snap(SurfacePoint::Face {
            face: hit.face,
            bary: hit.bary,
        })
        .unwrap_or(centroid)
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
    /// How the barycentric coordinates of a point in `face` change per unit
    /// move along `direction` (its component in the face plane).
    pub fn barycentric_direction(&self, face: u32, direction: DVec3) -> DVec3 {
        let [a, b, c] = self.corners(face);
        let [g0, g1, g2] = triangle::barycentric_gradients(a, b, c);
        DVec3::new(direction.dot(g0), direction.dot(g1), direction.dot(g2))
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
                        let tri = tri();
                        // One near zero, at corner i: the edge opposite it, [v(i+1)–v(i+2)].
                        let i = small.iter().position(|&s| s).unwrap_or(0);
                        let edge = super::corner(self.face_edges(face), i + 1);
                        let [e0, e1] = self.edge(edge).vertices;
                        let weight =
                            |v: u32| tri.iter().position(|&c| c == v).map_or(0.0, |k| bary[k]);
                        let (w0, w1) = (weight(e0), weight(e1));
                        let t = if w0 + w1 > 0.0 { w1 / (w0 + w1) } else { 0.5 };
                        SurfacePoint::Edge { edge, t }
                    }
                }
            }
        })
    }
}
