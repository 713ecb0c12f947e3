//! A built surface as flat arrays and back: a worker builds the surface, sends
//! its parts, and the page adopts them with a copy and a check, not a rebuild.
//!
//! `floats`: positions (3 per vertex), vertex normals (3 per vertex), BVH boxes
//! (min xyz, max xyz per node).
//! `ints`: a header (`HEADER` values: magic, vertices, faces, edges, vertex-face
//! items, BVH nodes, BVH order), triangles (3 per face), edges (v0, v1, face0,
//! face1; a non-manifold edge has no faces), face edges (3 per face), vertex-face
//! offsets + items, on-boundary 0/1 per vertex, BVH links (first, count per
//! node), BVH face order.

use super::adjacency::Csr;
use super::bvh::{Bvh, Node};
use super::{Edge, Surface, SurfaceInfo, NO_FACE};
use crate::error::{Error, Result};
use glam::DVec3;

/// "BLS2": marks the layout above (BLS1 also had face normals and vertex edges, now
/// worked out where they are read, and a non-manifold flag per edge).
const MAGIC: u32 = 0x424c_5332;
const HEADER: usize = 7;

/// The parts of a surface (see the module's note for the layout).
pub struct SurfaceParts {
    pub floats: Vec<f64>,
    pub ints: Vec<u32>,
    pub info: SurfaceInfo,
}

impl Surface {
    /// The built arrays, flat, for `from_parts` elsewhere (another WASM instance).
    pub fn to_parts(&self) -> SurfaceParts {
        let (vf_offsets, vf_items) = self.vertex_faces.raw();
        let (nodes, order) = self.bvh.raw();
        let counts = [
            MAGIC,
            self.positions.len() as u32,
            self.triangles.len() as u32,
            self.edges.len() as u32,
            vf_items.len() as u32,
            nodes.len() as u32,
            order.len() as u32,
        ];
        let mut floats = Vec::with_capacity(6 * self.positions.len() + 6 * nodes.len());
        let xyz = |v: &[DVec3], out: &mut Vec<f64>| v.iter().for_each(|p| out.extend(p.to_array()));
        xyz(&self.positions, &mut floats);
        xyz(&self.vertex_normals, &mut floats);
        for n in &nodes {
            floats.extend(n.min().to_array());
            floats.extend(n.max().to_array());
        }
        let mut ints = counts.to_vec();
        ints.extend(self.triangles.iter().flatten());
        for e in &self.edges {
            ints.extend(e.vertices);
            ints.extend(e.faces);
        }
        ints.extend(self.face_edges.iter().flatten());
        for part in [vf_offsets, vf_items] {
            ints.extend_from_slice(part);
        }
        ints.extend(self.on_boundary.iter().map(|&b| u32::from(b)));
        for n in nodes {
            ints.extend([n.first, n.count]);
        }
        ints.extend_from_slice(order);
        SurfaceParts {
            floats,
            ints,
            info: self.info.clone(),
        }
    }

    /// A surface from `to_parts`' arrays, checked so that no id points outside
    /// its array, no number is non-finite and every query ends; anything else is
    /// an "invalid" error naming the part. `Adoption` does the same in steps.
    pub fn from_parts(parts: SurfaceParts) -> Result<Surface> {
        let mut adoption = Adoption::new(parts)?;
        while !adoption.step()? {}
        adoption.finish()
    }
}

/// Parts adopted one part per `step` (none takes long, so a page can breathe between).
pub struct Adoption {
    counts: [usize; HEADER - 1],
    floats: Vec<f64>,
    ints: Vec<u32>,
    info: SurfaceInfo,
    float_at: usize,
    int_at: usize,
    stage: usize,
    positions: Vec<DVec3>,
    vertex_normals: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    edges: Vec<Edge>,
    face_edges: Vec<[u32; 3]>,
    vertex_faces: Csr,
    /// The offsets, then the items, of the vertex rows being adopted (checked once whole).
    row_offsets: Vec<u32>,
    row_items: Vec<u32>,
    on_boundary: Vec<bool>,
    /// The BVH's boxes, then its links and order, being adopted.
    bvh_floats: Vec<f64>,
    bvh_ints: Vec<u32>,
    bvh: Option<Bvh>,
}

/// What `Adoption::step` does, in order (each part in runs).
const STAGES: usize = 10;
/// Values adopted per step at most: every part is cut into runs of about this many,
/// so a step stays short on a slow page (a whole part of a million-face organ took
/// up to 70 ms on a busy machine).
const RUN: usize = 1 << 18;

impl Adoption {
    /// Checks the header and the arrays' lengths (cheap); the parts are checked step by step.
    pub fn new(parts: SurfaceParts) -> Result<Adoption> {
        let SurfaceParts { floats, ints, info } = parts;
        let header = ints
            .get(..HEADER)
            .ok_or_else(|| Error::invalid("surface parts: short header"))?;
        let [magic, counts @ ..] = <[u32; HEADER]>::try_from(header)
            .map_err(|_| Error::invalid("surface parts: short header"))?;
        if magic != MAGIC {
            return Err(Error::invalid(
                "surface parts: not surface parts (wrong magic number)",
            ));
        }
        let counts = counts.map(|c| c as usize);
        let [v, f, _, _, n, _] = counts;
        if info.vertices as usize != v || info.triangles as usize != f {
            return Err(Error::invalid(
                "surface parts: the info's counts differ from the arrays'",
            ));
        }
        // In u64: hostile counts must not wrap around to a match on wasm32.
        let expected_floats = [(v, 6), (n, 6)]
            .iter()
            .map(|&(c, per)| c as u64 * per)
            .sum::<u64>();
        if floats.len() as u64 != expected_floats {
            return Err(Error::invalid(format!(
                "surface parts: {} floats, expected {expected_floats}",
                floats.len()
            )));
        }
        // The face count is vouched for by the integers: 6 a face (triangles, face edges).
        let faces = if f as u64 * 6 <= ints.len() as u64 {
            f
        } else {
            0
        };
        Ok(Adoption {
            counts,
            floats,
            ints,
            info,
            float_at: 0,
            int_at: HEADER,
            stage: 0,
            // Filled run by run; sized at once where the array lengths vouch for the size.
            positions: Vec::with_capacity(v),
            vertex_normals: Vec::with_capacity(v),
            triangles: Vec::with_capacity(faces),
            edges: Vec::new(),
            face_edges: Vec::with_capacity(faces),
            vertex_faces: Csr::default(),
            row_offsets: Vec::new(),
            row_items: Vec::new(),
            on_boundary: Vec::new(),
            bvh_floats: Vec::with_capacity(6 * n),
            bvh_ints: Vec::new(),
            bvh: None,
        })
    }

    /// The fraction of the steps done.
    pub fn fraction(&self) -> f64 {
        self.stage as f64 / STAGES as f64
    }

    /// Adopts the next run (whole triples, all finite) of a part of `len` floats;
    /// true once it is whole.
    fn float_part(&mut self, part: FloatPart, len: usize, what: &str) -> Result<bool> {
        let into = match part {
            FloatPart::Positions => &mut self.positions,
            FloatPart::VertexNormals => &mut self.vertex_normals,
        };
        let done = 3 * into.len();
        let count = (len.saturating_sub(done)).min(RUN - RUN % 3);
        let run = run(&self.floats, &mut self.float_at, count, "float", what)?;
        if let Some(i) = run.iter().position(|x| !x.is_finite()) {
            return Err(Error::invalid(format!(
                "surface parts: {what} value {} is not finite",
                done + i
            )));
        }
        into.extend(vectors(run));
        Ok(3 * into.len() >= len)
    }

    /// Adopts the next run of a part of `len` integers in triples, each below
    /// `limit`; true once it is whole.
    fn triple_part(
        &mut self,
        part: TriplePart,
        len: usize,
        limit: u32,
        what: &str,
    ) -> Result<bool> {
        let into = match part {
            TriplePart::Triangles => &mut self.triangles,
            TriplePart::FaceEdges => &mut self.face_edges,
        };
        let done = 3 * into.len();
        let run = int_run(&self.ints, &mut self.int_at, [done, len, 3], limit, what)?;
        into.extend(triples(run));
        Ok(3 * into.len() >= len)
    }

    /// The next run of per-vertex rows (`rows + 1` offsets, then `len` items below
    /// `limit`), staged; the rows once whole and checked, else None.
    fn rows_run(
        &mut self,
        rows: usize,
        len: usize,
        limit: u32,
        [offsets, items]: [&str; 2],
    ) -> Result<Option<Csr>> {
        let (ints, at) = (&self.ints, &mut self.int_at);
        if self.row_offsets.len() < rows + 1 {
            let done = self.row_offsets.len();
            let run = int_run(ints, at, [done, rows + 1, 1], u32::MAX, offsets)?;
            self.row_offsets.extend_from_slice(run);
            return Ok(None);
        }
        let done = self.row_items.len();
        let run = int_run(ints, at, [done, len, 1], u32::MAX, items)?;
        self.row_items.extend_from_slice(run);
        if self.row_items.len() < len {
            return Ok(None);
        }
        let (o, i) = (
            std::mem::take(&mut self.row_offsets),
            std::mem::take(&mut self.row_items),
        );
        Csr::from_raw(o, i, rows, limit, items).map(Some)
    }

    /// Adopts the next run of the current part; true when every part is in.
    pub fn step(&mut self) -> Result<bool> {
        let [v, f, e, vf, n, o] = self.counts;
        let [vs, fs, es] = [v, f, e].map(|c| c as u32);
        let whole = match self.stage {
            0 => self.float_part(FloatPart::Positions, 3 * v, "positions")?,
            1 => self.float_part(FloatPart::VertexNormals, 3 * v, "vertex normals")?,
            2 => self.triple_part(TriplePart::Triangles, 3 * f, vs, "triangles")?,
            3 => {
                let first = self.edges.len();
                let count = (e - first).min(RUN / 4);
                let raw = run(&self.ints, &mut self.int_at, 4 * count, "integer", "edges")?;
                self.edges.extend(edges(raw, first, vs, fs)?);
                self.edges.len() >= e
            }
            4 => self.triple_part(TriplePart::FaceEdges, 3 * f, es, "face edges")?,
            5 => {
                let names = ["vertex-face offsets", "vertex faces"];
                let rows = self.rows_run(v, vf, fs, names)?;
                rows.map(|rows| self.vertex_faces = rows).is_some()
            }
            6 => {
                let done = self.on_boundary.len();
                let what = "boundary flags";
                let flags = int_run(&self.ints, &mut self.int_at, [done, v, 1], 2, what)?;
                self.on_boundary.extend(flags.iter().map(|&b| b == 1));
                self.on_boundary.len() >= v
            }
            7 => {
                // The BVH's boxes, links and order, staged run by run: checked as a whole next.
                if self.bvh_floats.len() < 6 * n {
                    let count = (6 * n - self.bvh_floats.len()).min(RUN - RUN % 6);
                    let boxes = run(
                        &self.floats,
                        &mut self.float_at,
                        count,
                        "float",
                        "BVH boxes",
                    )?;
                    self.bvh_floats.extend_from_slice(boxes);
                    false
                } else {
                    let done = self.bvh_ints.len();
                    let (what, end) = if done < 2 * n {
                        ("BVH links", 2 * n)
                    } else {
                        ("BVH order", 2 * n + o)
                    };
                    let count = (end - done).min(RUN);
                    let ints = run(&self.ints, &mut self.int_at, count, "integer", what)?;
                    self.bvh_ints.extend_from_slice(ints);
                    self.bvh_ints.len() >= 2 * n + o
                }
            }
            8 => {
                let (links, order) = self.bvh_ints.split_at(2 * n);
                let nodes = nodes(&self.bvh_floats, links);
                self.bvh = Some(Bvh::from_raw(nodes, order.to_vec(), &self.triangles)?);
                (self.bvh_floats, self.bvh_ints) = (Vec::new(), Vec::new());
                let left = self.ints.len() - self.int_at;
                if left > 0 {
                    return Err(Error::invalid(format!(
                        "surface parts: {left} values left over in the integer array"
                    )));
                }
                true
            }
            // The leaves' frames, measured here (they are not in the parts), in runs.
            _ => match self.bvh.as_mut() {
                Some(bvh) => bvh.frame_leaves(&self.positions, RUN / 64),
                None => true,
            },
        };
        if whole {
            self.stage += 1;
        }
        Ok(self.stage >= STAGES)
    }

    /// The surface, once `step` has returned true.
    pub fn finish(self) -> Result<Surface> {
        let Some(bvh) = self.bvh.filter(Bvh::framed) else {
            return Err(Error::invalid("surface parts: adoption not finished"));
        };
        let [min, max] = [self.info.bbox.min, self.info.bbox.max].map(DVec3::from_array);
        Ok(Surface {
            positions: self.positions,
            triangles: self.triangles,
            vertex_normals: self.vertex_normals,
            edges: self.edges,
            face_edges: self.face_edges,
            vertex_faces: self.vertex_faces,
            on_boundary: self.on_boundary,
            bvh,
            scale: (max - min).length(),
            info: self.info,
        })
    }
}

/// The float parts, adopted run by run into a vector of points each.
#[derive(Clone, Copy)]
enum FloatPart {
    Positions,
    VertexNormals,
}

/// The integer parts adopted run by run into a vector of triples each.
#[derive(Clone, Copy)]
enum TriplePart {
    Triangles,
    FaceEdges,
}

/// The next run of a part of `len` integers from `*at` (in whole groups of `unit`,
/// `done` of them taken), each below `limit`.
fn int_run<'a>(
    all: &'a [u32],
    at: &mut usize,
    [done, len, unit]: [usize; 3],
    limit: u32,
    what: &str,
) -> Result<&'a [u32]> {
    let count = (len.saturating_sub(done)).min(RUN - RUN % unit);
    let run = run(all, at, count, "integer", what)?;
    match run.iter().position(|&x| x >= limit) {
        None => Ok(run),
        Some(i) => Err(Error::invalid(format!(
            "surface parts: {what} value {} is out of range (below {limit})",
            done + i
        ))),
    }
}

/// The next `count` values of `all` from `*at`, naming the part that is cut short.
fn run<'a, T>(
    all: &'a [T],
    at: &mut usize,
    count: usize,
    kind: &str,
    what: &str,
) -> Result<&'a [T]> {
    let found = all.get(*at..*at + count).ok_or_else(|| {
        Error::invalid(format!(
            "surface parts: the {kind} array ends inside the {what}"
        ))
    })?;
    *at += count;
    Ok(found)
}

/// Edges `first..` from their raw values.
fn edges(raw: &[u32], first: usize, vertices: u32, faces: u32) -> Result<Vec<Edge>> {
    let face_ok = |x: u32| x < faces || x == NO_FACE;
    raw.chunks_exact(4)
        .enumerate()
        .map(|(i, c)| match *c {
            [a, b, f0, f1] if a < vertices && b < vertices && face_ok(f0) && face_ok(f1) => {
                Ok(Edge {
                    vertices: [a, b],
                    faces: [f0, f1],
                })
            }
            _ => Err(Error::invalid(format!(
                "surface parts: edge {} names a vertex or face out of range",
                first + i
            ))),
        })
        .collect()
}

fn nodes(boxes: &[f64], links: &[u32]) -> Vec<Node> {
    boxes
        .chunks_exact(6)
        .zip(links.chunks_exact(2))
        .map(|(b, l)| match (b, l) {
            (&[x0, y0, z0, x1, y1, z1], &[first, count]) => {
                Node::new(DVec3::new(x0, y0, z0), DVec3::new(x1, y1, z1), first, count)
            }
            _ => Node::BLANK,
        })
        .collect()
}

fn vectors(flat: &[f64]) -> Vec<DVec3> {
    flat.chunks_exact(3)
        .map(|c| match *c {
            [x, y, z] => DVec3::new(x, y, z),
            _ => DVec3::ZERO,
        })
        .collect()
}

fn triples(flat: &[u32]) -> Vec<[u32; 3]> {
    flat.chunks_exact(3)
        .map(|c| match *c {
            [a, b, c] => [a, b, c],
            _ => [0; 3],
        })
        .collect()
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)]
mod tests {
    use super::*;
    use crate::load::from_arrays;
    use crate::surface::SurfaceOptions;

    /// A bumpy grid: enough faces for a BVH of several levels, with a boundary.
    fn grid(n: u32) -> Surface {
        let mut positions = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                let (x, z) = (i as f32 / n as f32, j as f32 / n as f32);
                positions.extend([x, 0.1 * (7.0 * x).sin() * (5.0 * z).cos(), z]);
            }
        }
        let mut indices = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let a = j * (n + 1) + i;
                indices.extend([a, a + n + 1, a + 1, a + 1, a + n + 1, a + n + 2]);
            }
        }
        let soup = from_arrays(&positions, &indices).unwrap();
        Surface::new(&soup, &SurfaceOptions::default()).unwrap()
    }

    #[test]
    fn parts_round_trip_to_an_equal_surface() {
        let built = grid(12);
        let adopted = Surface::from_parts(built.to_parts()).unwrap();
        let (a, b) = (built.to_parts(), adopted.to_parts());
        assert_eq!(a.floats, b.floats);
        assert_eq!(a.ints, b.ints);
        assert_eq!(a.info, b.info);
        assert_eq!(adopted.scale(), built.scale());
        let p = DVec3::new(0.31, 0.5, 0.77);
        assert_eq!(adopted.closest_point(p), built.closest_point(p));
    }

    #[test]
    fn a_large_part_is_adopted_in_runs_of_at_most_run_values() {
        let built = grid(300); // 180,000 faces: the triangles alone are 540,000 integers
        let parts = built.to_parts();
        let mut adoption = Adoption::new(built.to_parts()).unwrap();
        let (mut steps, mut longest) = (0, 0);
        loop {
            let (floats, ints) = (adoption.float_at, adoption.int_at);
            let done = adoption.step().unwrap();
            steps += 1;
            longest = longest.max(adoption.float_at - floats + adoption.int_at - ints);
            if done {
                break;
            }
        }
        assert!(longest <= RUN, "a step took {longest} values");
        let values = parts.floats.len() + parts.ints.len() - HEADER;
        assert!(steps >= values.div_ceil(RUN), "{steps} steps");
        let adopted = adoption.finish().unwrap().to_parts();
        assert_eq!((adopted.floats, adopted.ints), (parts.floats, parts.ints));
    }

    fn refused(edit: impl FnOnce(&mut SurfaceParts)) -> String {
        let mut parts = grid(6).to_parts();
        edit(&mut parts);
        let error = Surface::from_parts(parts)
            .err()
            .expect("corrupted parts were adopted");
        assert_eq!(error.kind, crate::error::ErrorKind::Invalid);
        error.message
    }

    #[test]
    fn corrupted_parts_are_refused_naming_the_part() {
        let faces = grid(6).face_count() as usize;
        let triangle = HEADER; // the first triangle's first corner
        assert!(refused(|p| p.ints[triangle] = 1_000_000).contains("triangles"));
        assert!(refused(|p| p.ints[0] ^= 1).contains("magic"));
        assert!(refused(|p| p.floats[4] = f64::NAN).contains("positions value 4 is not finite"));
        assert!(refused(|p| {
            p.ints.pop();
        })
        .contains("BVH order"));
        assert!(refused(|p| p.ints.push(0)).contains("left over"));
        assert!(refused(|p| p.info.triangles += 1).contains("counts"));
        // The root's first child pointing at the root itself: a query would never end.
        let links = links_from_end(faces);
        assert!(refused(|p| {
            let at = p.ints.len() - links;
            p.ints[at] = 0;
        })
        .contains("BVH node 0"));
    }

    /// Where the BVH links start, counted from the end of the ints: 2 per node + the order.
    fn links_from_end(faces: usize) -> usize {
        let parts = grid(6).to_parts();
        2 * parts.ints[5] as usize + faces
    }
}
