//! Edge–face adjacency and vertex → face / vertex → edge lists.

use super::chunks::{chunked, gathered, running_totals};
use super::{Edge, NO_FACE};

/// Compressed rows: the items of row i are `items[offsets[i]..offsets[i + 1]]`.
#[derive(Debug, Clone, Default)]
pub(crate) struct Csr {
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl Csr {
    /// Rows of items `0..count`: item i goes in each row `rows_of(i)` names, so every
    /// row lists its items in increasing order. Each row's item count is already at
    /// `offsets[row + 1]` (counted where the items were made, saving a pass over them).
    pub(super) fn counted<const K: usize>(
        mut offsets: Vec<u32>,
        count: usize,
        rows_of: impl Fn(usize) -> [u32; K],
    ) -> Csr {
        let total = running_totals(&mut offsets);
        let rows = offsets.len().saturating_sub(1);
        let mut items = vec![0u32; total as usize];
        // Each row's start is its fill cursor and ends as the row's end (no copy of
        // the offsets): shifted by one row, the ends are the starts again.
        chunked(count, |range| {
            for i in range {
                for row in rows_of(i) {
                    let Some(slot) = offsets
                        .get_mut(row as usize)
                        .filter(|_| (row as usize) < rows)
                    else {
                        continue;
                    };
                    if let Some(target) = items.get_mut(*slot as usize) {
                        *target = i as u32;
                    }
                    *slot += 1;
                }
            }
        });
        offsets.rotate_right(1);
        if let Some(first) = offsets.first_mut() {
            *first = 0;
        }
        Csr { offsets, items }
    }

    pub(crate) fn row(&self, row: u32) -> &[u32] {
        let i = row as usize;
        match (self.offsets.get(i), self.offsets.get(i + 1)) {
            (Some(&a), Some(&b)) => self.items.get(a as usize..b as usize).unwrap_or(&[]),
            _ => &[],
        }
    }
}

pub(crate) struct Adjacency {
    pub edges: Vec<Edge>,
    pub face_edges: Vec<[u32; 3]>,
    pub vertex_faces: Csr,
    /// The vertex touches a boundary or non-manifold edge.
    pub on_boundary: Vec<bool>,
    pub boundary_edges: u32,
    pub non_manifold_edges: u32,
}

/// The edge ids of each face's sides `[v0–v1, v1–v2, v2–v0]`, edges numbered in
/// order of first appearance. Hash-free: half-edges are bucketed by their lower
/// vertex (a counting sort) and each bucket is scanned for the upper one, so the
/// cost is the vertex degree, not a hash lookup per half-edge.
/// Each edge comes with the faces beside it (the first two, in face order) and
/// whether there are more, found in the same pass.
fn number_edges(vertex_count: usize, triangles: &[[u32; 3]]) -> Numbered {
    let sides = |t: [u32; 3]| {
        [0, 1, 2].map(|k| {
            let (a, b) = (super::corner(t, k), super::corner(t, k + 1));
            (a.min(b), a.max(b))
        })
    };
    let mut laps = super::phase::Laps::start();
    let mut offsets = vec![0u32; vertex_count + 1];
    // Each vertex's faces, counted here for its row.
    let mut face_rows = vec![0u32; vertex_count + 1];
    let count = |counts: &mut [u32], v: u32| {
        if let Some(o) = counts.get_mut(v as usize + 1) {
            *o += 1;
        }
    };
    chunked(triangles.len(), |range| {
        for &t in triangles.get(range).unwrap_or_default() {
            for (lo, _) in sides(t) {
                count(&mut offsets, lo);
            }
            for v in t {
                count(&mut face_rows, v);
            }
        }
    });
    let total = running_totals(&mut offsets);
    // Per vertex: its bucket's start and (growing) end side by side, one read for both.
    let mut buckets: Vec<(u32, u32)> = gathered(offsets.into_iter().map(|o| (o, o)));
    // Per bucket: the id of each distinct edge found so far (its upper vertex is in
    // `edges`, most often still in cache: 4 bytes a half-edge here, not 8).
    let mut uppers = vec![0u32; total as usize];
    let mut edges: Vec<Edge> = Vec::with_capacity(triangles.len() * 3 / 2 + 3);
    let mut ids = Vec::with_capacity(triangles.len());
    chunked(triangles.len(), |range| {
        let first = range.start;
        for (f, &t) in triangles.get(range).unwrap_or_default().iter().enumerate() {
            let f = (first + f) as u32;
            let ids_of = sides(t).map(|(lo, hi)| {
                let Some((start, end)) = buckets.get_mut(lo as usize) else {
                    return u32::MAX;
                };
                let bucket = uppers
                    .get(*start as usize..*end as usize)
                    .unwrap_or_default();
                let upper = |id: u32| edges.get(id as usize).map(|e| e.vertices[1]);
                match bucket.iter().find(|&&id| upper(id) == Some(hi)) {
                    Some(&id) => {
                        // A second face, or a third (or more): non-manifold, no faces
                        // kept (the walk treats it as boundary).
                        if let Some(edge) = edges.get_mut(id as usize) {
                            match edge.faces {
                                [NO_FACE, NO_FACE] => {}
                                [_, NO_FACE] => edge.faces[1] = f,
                                _ => edge.faces = [NO_FACE; 2],
                            }
                        }
                        id
                    }
                    None => {
                        let id = edges.len() as u32;
                        edges.push(Edge {
                            vertices: [lo, hi],
                            faces: [f, NO_FACE],
                        });
                        if let Some(slot) = uppers.get_mut(*end as usize) {
                            *slot = id;
                        }
                        *end += 1;
                        id
                    }
                }
            });
            ids.push(ids_of);
        }
    });
    laps.lap("  edges numbered");
    Numbered {
        edges,
        face_edges: ids,
        face_rows,
    }
}

struct Numbered {
    /// With the first two faces of each edge; none where it has more.
    edges: Vec<Edge>,
    face_edges: Vec<[u32; 3]>,
    /// Faces per vertex at `[v + 1]`, as `Csr::counted` takes them.
    face_rows: Vec<u32>,
}

/// `triangles` must hold distinct vertex ids below `vertex_count`.
pub(crate) fn build(vertex_count: usize, triangles: &[[u32; 3]]) -> Adjacency {
    let Numbered {
        mut edges,
        face_edges,
        face_rows: face_counts_by_vertex,
    } = number_edges(vertex_count, triangles);

    let mut laps = super::phase::Laps::start();
    let mut on_boundary = vec![false; vertex_count];
    let (mut boundary_edges, mut non_manifold_edges) = (0, 0);
    chunked(edges.len(), |range| {
        for edge in edges.get_mut(range).unwrap_or_default() {
            let two_faces = edge.faces[1] != NO_FACE;
            if edge.non_manifold() {
                non_manifold_edges += 1;
            } else if edge.faces[1] == NO_FACE {
                boundary_edges += 1;
            }
            if !two_faces {
                for v in edge.vertices {
                    if let Some(b) = on_boundary.get_mut(v as usize) {
                        *b = true;
                    }
                }
            }
        }
    });
    let face_rows = |f: usize| triangles.get(f).copied().unwrap_or([u32::MAX; 3]);
    laps.lap("  boundary");
    let vertex_faces = Csr::counted(face_counts_by_vertex, triangles.len(), face_rows);
    laps.lap("  vertex faces");
    Adjacency {
        vertex_faces,
        edges,
        face_edges,
        on_boundary,
        boundary_edges,
        non_manifold_edges,
    }
}

impl Csr {
    /// The raw rows, for `Surface::to_parts`.
    pub(crate) fn raw(&self) -> (&[u32], &[u32]) {
        (&self.offsets, &self.items)
    }

    /// Rows from raw parts: offsets start at 0, never decrease and end at the item
    /// count; every item is below `item_limit`. `what` names the rows in errors.
    pub(crate) fn from_raw(
        offsets: Vec<u32>,
        items: Vec<u32>,
        rows: usize,
        item_limit: u32,
        what: &str,
    ) -> crate::error::Result<Csr> {
        use crate::error::Error;
        if offsets.len() != rows + 1 {
            return Err(Error::invalid(format!(
                "surface parts: {what} has {} offsets for {rows} rows",
                offsets.len()
            )));
        }
        let ordered = offsets.first() == Some(&0)
            && offsets.windows(2).all(|w| matches!(w, [a, b] if a <= b))
            && offsets.last().map(|&l| l as usize) == Some(items.len());
        if !ordered {
            return Err(Error::invalid(format!(
                "surface parts: {what} offsets are not ordered from 0 to the item count"
            )));
        }
        if let Some(bad) = items.iter().find(|&&i| i >= item_limit) {
            return Err(Error::invalid(format!(
                "surface parts: {what} names {bad}, out of range (below {item_limit})"
            )));
        }
        Ok(Csr { offsets, items })
    }
}
