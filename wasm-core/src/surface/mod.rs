//! Surface: a welded, connected triangle mesh the droplet can walk on.
//!
//! Built from a `TriangleSoup`: vertices welded by position (seams), zero-area
//! triangles dropped, edge–face adjacency, vertex normals and a spatial index
//! for closest-point queries. Positions are f64 so the walk's predicates are stable.

mod adjacency;
mod batch;
pub(crate) use batch::in_coherent_order;
mod build;
pub(crate) use build::reserve_memory;
mod bvh;
mod chunks;
pub(crate) use chunks::{chunked, first_bad, gathered};
mod fasthash;
mod parts;
pub use parts::{Adoption, SurfaceParts};
mod phase;
pub(crate) use phase::Laps;
mod point;
mod radix;
mod ray;
pub mod tolerance;
pub(crate) mod triangle;
mod weld;

use crate::error::Result;
use crate::load::TriangleSoup;
use crate::units::{Unit, UnitChoice};
use adjacency::Csr;
use bvh::Bvh;
use glam::DVec3;
pub use ray::RayHit;

/// Marks "no face on this side" in `Edge::faces`.
pub const NO_FACE: u32 = u32::MAX;

/// A point on the surface, tagged by where it lies: the walk dispatches on this.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SurfacePoint {
    Vertex(u32),
    /// On edge `edge` at parameter `t` ∈ (0, 1) from `vertices[0]` to `vertices[1]`.
    Edge {
        edge: u32,
        t: f64,
    },
    /// Inside face `face`, barycentric coordinates over its three corners.
    Face {
        face: u32,
        bary: DVec3,
    },
}

/// An undirected edge and the faces beside it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    pub vertices: [u32; 2],
    /// Up to two faces; `NO_FACE` where there is none. Non-manifold edges keep
    /// `NO_FACE` on both sides for the walk (it treats them as boundary); every
    /// other edge has a face.
    pub faces: [u32; 2],
}

impl Edge {
    /// More than two faces share this edge (16 bytes an edge: no flag of its own).
    pub fn non_manifold(&self) -> bool {
        self.faces == [NO_FACE; 2]
    }
}

#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BoundingBox {
    pub min: [f64; 3],
    pub max: [f64; 3],
}

/// What `bloodstream info` prints (after welding).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct SurfaceInfo {
    pub triangles: u32,
    pub vertices: u32,
    pub boundary_edges: u32,
    pub non_manifold_edges: u32,
    /// Triangles dropped: zero area after welding, or a duplicate of another.
    pub degenerate_triangles: u32,
    pub skipped_primitives: u32,
    /// In meters, like everything of the surface.
    pub bbox: BoundingBox,
    /// The model's unit (given, or guessed when asked for "auto").
    pub units: Unit,
    pub units_guessed: bool,
    /// Meters per model unit: the model was scaled by this to meters.
    pub meters_per_unit: f64,
    /// Things that load but may not be what the file meant (precision lost).
    pub warnings: Vec<String>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceOptions {
    /// Weld distance as a fraction of the bounding-box diagonal.
    pub weld_tolerance: f64,
    /// The model's unit; the surface is in meters.
    pub units: UnitChoice,
}

impl Default for SurfaceOptions {
    fn default() -> Self {
        Self {
            weld_tolerance: 1e-6,
            units: UnitChoice::Meters,
        }
    }
}

/// Corner `i` (mod 3) of a triangle's three values: corner arithmetic without indexing.
pub fn corner<T: Copy>(values: [T; 3], i: usize) -> T {
    let [a, b, c] = values;
    match i % 3 {
        0 => a,
        1 => b,
        _ => c,
    }
}

/// Which corner of `triangle` vertex `v` is, if any.
pub fn corner_index(triangle: [u32; 3], v: u32) -> Option<usize> {
    triangle.iter().position(|&c| c == v)
}

/// A triangle's three values starting at corner `i` (mod 3), in order: one choice
/// where `corner` would make three.
pub fn from_corner<T: Copy>(values: [T; 3], i: usize) -> [T; 3] {
    let [a, b, c] = values;
    match i % 3 {
        0 => [a, b, c],
        1 => [b, c, a],
        _ => [c, a, b],
    }
}

/// Componentwise minimum of finite vectors by scalar comparisons (`DVec3::min`
/// is a libm call per component in WASM, and a mask `select` is slower there
/// than these, which compile to plain selects).
pub(crate) fn lower(a: DVec3, b: DVec3) -> DVec3 {
    let pick = |x: f64, y: f64| if x < y { x } else { y };
    DVec3::new(pick(a.x, b.x), pick(a.y, b.y), pick(a.z, b.z))
}

/// Componentwise maximum of finite vectors, as `lower`.
pub(crate) fn upper(a: DVec3, b: DVec3) -> DVec3 {
    let pick = |x: f64, y: f64| if x > y { x } else { y };
    DVec3::new(pick(a.x, b.x), pick(a.y, b.y), pick(a.z, b.z))
}

/// The bounding box of some points, as (min, max).
fn bounds(points: &[DVec3]) -> (DVec3, DVec3) {
    let (mut min, mut max) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    chunks::chunked(points.len(), |range| {
        for p in points.get(range).unwrap_or_default() {
            min = lower(min, *p);
            max = upper(max, *p);
        }
    });
    (min, max)
}

/// Coordinates stored coarser than this fraction of the model size lose its shape.
const PRECISION_WARNING: f64 = 1e-4;

/// Area-weighted vertex normals, summed in `spare` (memory the weld is done with).
fn vertex_normals(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    adjacency: &adjacency::Adjacency,
    spare: Vec<DVec3>,
) -> Vec<DVec3> {
    let corners =
        |t: &[u32; 3]| t.map(|v| positions.get(v as usize).copied().unwrap_or(DVec3::ZERO));
    let mut vertex_sums = spare;
    vertex_sums.clear();
    vertex_sums.resize(positions.len(), DVec3::ZERO);
    chunks::chunked(triangles.len(), |range| {
        for t in triangles.get(range).unwrap_or_default() {
            let [a, b, c] = corners(t);
            // Unnormalised cross product: its length is twice the area (the weight).
            let n = (b - a).cross(c - a);
            for &v in t {
                if let Some(sum) = vertex_sums.get_mut(v as usize) {
                    *sum += n;
                }
            }
        }
    });
    // Inconsistent winding can cancel a vertex's sum; fall back to any face normal
    // (looked up only then: a random read per vertex otherwise). Normalized in place.
    let mut vertex_normals = vertex_sums;
    chunks::chunked(vertex_normals.len(), |range| {
        let first = range.start;
        let sums = vertex_normals.get_mut(range).unwrap_or_default().iter_mut();
        for (i, sum) in sums.enumerate() {
            *sum = sum.try_normalize().unwrap_or_else(|| {
                let faces = adjacency.vertex_faces.row((first + i) as u32);
                let fallback = faces.first().and_then(|&f| triangles.get(f as usize));
                fallback.map_or(DVec3::Y, |t| triangle::unit_normal(corners(t)))
            });
        }
    });
    vertex_normals
}

/// A warning when the file's own number format spaced coordinates coarsely
/// relative to the model (32-bit floats far from the origin).
fn precision_warning(stored_precision: f64, size: f64) -> Option<String> {
    (stored_precision > PRECISION_WARNING * size).then(|| {
        format!(
            "precision lost: the file stores coordinates {stored_precision:.3e} m apart at their \
             largest, coarse for a model {size:.3e} m across (it lies far from its origin in \
             32-bit floats); re-export it centred"
        )
    })
}

/// Returned by `edge` for an id that is not an edge of this surface.
const NO_EDGE: Edge = Edge {
    vertices: [0, 0],
    faces: [NO_FACE; 2],
};

/// Accessors never panic: an id that is out of range gives a zero vector, an
/// empty list or `NO_EDGE`. Check ids with `contains` where they come from users.
pub struct Surface {
    positions: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    vertex_normals: Vec<DVec3>,
    edges: Vec<Edge>,
    face_edges: Vec<[u32; 3]>,
    vertex_faces: Csr,
    on_boundary: Vec<bool>,
    bvh: Bvh,
    info: SurfaceInfo,
    scale: f64,
}

impl Surface {
    pub fn new(soup: &TriangleSoup, options: &SurfaceOptions) -> Result<Surface> {
        let faces = build::weld_and_clean(soup, options)?;
        Self::from_faces(
            faces,
            soup.stats.skipped_primitives,
            soup.stored_precision,
            options,
        )
    }

    /// `new`, the soup dropped once welded: the rest of the build reuses its memory
    /// (fresh WASM memory costs a page fault per 4 KiB at first touch).
    pub fn from_soup(soup: TriangleSoup, options: &SurfaceOptions) -> Result<Surface> {
        let faces = build::weld_and_clean(&soup, options)?;
        let (skipped, stored_precision) = (soup.stats.skipped_primitives, soup.stored_precision);
        drop(soup);
        Self::from_faces(faces, skipped, stored_precision, options)
    }

    fn from_faces(
        faces: build::Faces,
        skipped_primitives: u32,
        stored_precision: f64,
        options: &SurfaceOptions,
    ) -> Result<Surface> {
        let mut laps = phase::Laps::start();
        let (mut positions, triangles) = (faces.positions, faces.triangles);
        let (mut min, mut max) = bounds(&positions);
        let (unit, guessed) = options.units.resolve((max - min).length());
        let meters = unit.meters();
        if meters != 1.0 {
            positions.iter_mut().for_each(|p| *p *= meters);
            (min, max) = bounds(&positions);
        }
        // The BVH beside the adjacency and normals (natively on two threads). In WASM
        // the BVH first: its build's scratch fits in what the weld freed (a lower peak:
        // 200 -> 175 MB of WASM memory on the 1M-triangle organ, each 4 KiB a page
        // fault at first touch).
        let spare = faces.spare;
        let (bvh, (adjacency, vertex_normals)) = crate::parallel::both(
            crate::parallel::worth_a_thread(triangles.len()),
            || Bvh::build(&positions, &triangles, (min, max)),
            || {
                let adjacency = adjacency::build(positions.len(), &triangles);
                let normals = vertex_normals(&positions, &triangles, &adjacency, spare);
                (adjacency, normals)
            },
        );
        laps.lap("bvh, adjacency, normals");
        let info = SurfaceInfo {
            triangles: triangles.len() as u32,
            vertices: positions.len() as u32,
            boundary_edges: adjacency.boundary_edges,
            non_manifold_edges: adjacency.non_manifold_edges,
            degenerate_triangles: faces.dropped,
            skipped_primitives,
            bbox: BoundingBox {
                min: min.to_array(),
                max: max.to_array(),
            },
            units: unit,
            units_guessed: guessed,
            meters_per_unit: meters,
            warnings: precision_warning(stored_precision * meters, (max - min).length())
                .into_iter()
                .collect(),
        };
        laps.lap("info");
        Ok(Surface {
            bvh,
            scale: (max - min).length(),
            positions,
            triangles,
            vertex_normals,
            edges: adjacency.edges,
            face_edges: adjacency.face_edges,
            vertex_faces: adjacency.vertex_faces,
            on_boundary: adjacency.on_boundary,
            info,
        })
    }
    pub fn info(&self) -> &SurfaceInfo {
        &self.info
    }
    pub fn vertex_count(&self) -> u32 {
        self.positions.len() as u32
    }
    pub fn face_count(&self) -> u32 {
        self.triangles.len() as u32
    }
    pub fn edge_count(&self) -> u32 {
        self.edges.len() as u32
    }
    /// Model size: the bounding-box diagonal. Tolerances are relative to it.
    pub fn scale(&self) -> f64 {
        self.scale
    }
    pub fn position(&self, vertex: u32) -> DVec3 {
        self.positions
            .get(vertex as usize)
            .copied()
            .unwrap_or(DVec3::ZERO)
    }
    /// The three welded vertex ids of a face, counter-clockwise as loaded.
    pub fn triangle(&self, face: u32) -> [u32; 3] {
        self.triangles.get(face as usize).copied().unwrap_or([0; 3])
    }
    /// The three corner positions of a face.
    pub fn corners(&self, face: u32) -> [DVec3; 3] {
        self.triangle(face).map(|v| self.position(v))
    }
    /// Unit normal of a face (worked out from its corners, not stored: 24 bytes a
    /// face less to fault in at load, and the walk reads the corners anyway).
    pub fn face_normal(&self, face: u32) -> DVec3 {
        triangle::unit_normal(self.corners(face))
    }
    /// Unit, area-weighted normal at a vertex.
    pub fn vertex_normal(&self, vertex: u32) -> DVec3 {
        self.vertex_normals
            .get(vertex as usize)
            .copied()
            .unwrap_or(DVec3::ZERO)
    }
    pub fn edge(&self, edge: u32) -> &Edge {
        self.edges.get(edge as usize).unwrap_or(&NO_EDGE)
    }
    /// Edge ids of a face: `[v0–v1, v1–v2, v2–v0]`.
    pub fn face_edges(&self, face: u32) -> [u32; 3] {
        self.face_edges
            .get(face as usize)
            .copied()
            .unwrap_or([u32::MAX; 3])
    }
    pub fn vertex_faces(&self, vertex: u32) -> &[u32] {
        self.vertex_faces.row(vertex)
    }
    /// The edges at a vertex, in increasing id: the sides at the vertex of its
    /// faces, each edge from the first face beside it (the face it was numbered
    /// from). Worked out, not stored: 28 bytes a vertex less to build and fault in,
    /// for lists only a walk at a vertex reads. A non-manifold edge (no faces kept)
    /// comes once from each of its faces.
    pub fn vertex_edges(&self, vertex: u32) -> impl Iterator<Item = u32> + '_ {
        let sides_at = move |&face: &u32| {
            let (corners, edges) = (self.triangle(face), self.face_edges(face));
            // Side k runs from corner k to k + 1: corner k is on sides k and k + 2,
            // listed in side order (the order the edges were numbered in).
            let sides = match corner_index(corners, vertex) {
                Some(0) => [0, 2],
                Some(1) => [0, 1],
                Some(2) => [1, 2],
                _ => return [None; 2],
            };
            sides.map(|side| {
                let edge = corner(edges, side);
                let first = self.edges.get(edge as usize)?.faces[0];
                (first == face || first == NO_FACE).then_some(edge)
            })
        };
        self.vertex_faces(vertex)
            .iter()
            .flat_map(sides_at)
            .flatten()
    }
    /// The vertex lies on a boundary or non-manifold edge.
    pub fn is_boundary_vertex(&self, vertex: u32) -> bool {
        self.on_boundary
            .get(vertex as usize)
            .copied()
            .unwrap_or(false)
    }
}
