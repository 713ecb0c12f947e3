//! Edge–face adjacency and vertex → face / vertex → edge lists.

use super::{Edge, NO_FACE};
use std::collections::HashMap;

/// Compressed rows: the items of row i are `items[offsets[i]..offsets[i + 1]]`.
#[derive(Debug, Clone, Default)]
pub(crate) struct Csr {
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl Csr {
    /// Rows from (row, item) pairs, items kept in the order given.
    fn from_pairs(rows: usize, pairs: &[(u32, u32)]) -> Csr {
        let mut offsets = vec![0u32; rows + 1];
        for &(row, _) in pairs {
            if let Some(o) = offsets.get_mut(row as usize + 1) {
                *o += 1;
            }
        }
        let mut total = 0;
        for o in offsets.iter_mut() {
            total += *o;
            *o = total;
        }
        let mut fill = offsets.clone();
        let mut items = vec![0u32; pairs.len()];
        for &(row, item) in pairs {
            if let Some(slot) = fill.get_mut(row as usize) {
                if let Some(target) = items.get_mut(*slot as usize) {
                    *target = item;
                }
                *slot += 1;
            }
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
    pub vertex_edges: Csr,
    /// The vertex touches a boundary or non-manifold edge.
    pub on_boundary: Vec<bool>,
    pub boundary_edges: u32,
    pub non_manifold_edges: u32,
}

/// `triangles` must hold distinct vertex ids below `vertex_count`.
pub(crate) fn build(vertex_count: usize, triangles: &[[u32; 3]]) -> Adjacency {
    let mut ids: HashMap<(u32, u32), u32> = HashMap::with_capacity(triangles.len() * 2);
    let mut edges: Vec<Edge> = Vec::new();
    let mut face_counts: Vec<u32> = Vec::new();
    let mut face_edges = Vec::with_capacity(triangles.len());
    for (f, t) in triangles.iter().enumerate() {
        let f = f as u32;
        let mut fe = [0u32; 3];
        for (k, slot) in fe.iter_mut().enumerate() {
            let (a, b) = (super::corner(*t, k), super::corner(*t, k + 1));
            let key = (a.min(b), a.max(b));
            let id = *ids.entry(key).or_insert_with(|| {
                edges.push(Edge {
                    vertices: [key.0, key.1],
                    faces: [NO_FACE; 2],
                    non_manifold: false,
                });
                face_counts.push(0);
                edges.len() as u32 - 1
            });
            if let (Some(edge), Some(count)) =
                (edges.get_mut(id as usize), face_counts.get_mut(id as usize))
            {
                if let Some(side) = edge.faces.get_mut(*count as usize) {
                    *side = f;
                }
                *count += 1;
            }
            *slot = id;
        }
        face_edges.push(fe);
    }

    let mut on_boundary = vec![false; vertex_count];
    let (mut boundary_edges, mut non_manifold_edges) = (0, 0);
    for (edge, &count) in edges.iter_mut().zip(&face_counts) {
        if count > 2 {
            // The walk treats a non-manifold edge as boundary.
            edge.faces = [NO_FACE; 2];
            edge.non_manifold = true;
            non_manifold_edges += 1;
        } else if count == 1 {
            boundary_edges += 1;
        }
        if count != 2 {
            for v in edge.vertices {
                if let Some(b) = on_boundary.get_mut(v as usize) {
                    *b = true;
                }
            }
        }
    }

    let face_pairs: Vec<(u32, u32)> = triangles
        .iter()
        .enumerate()
        .flat_map(|(f, t)| t.iter().map(move |&v| (v, f as u32)))
        .collect();
    let edge_pairs: Vec<(u32, u32)> = edges
        .iter()
        .enumerate()
        .flat_map(|(e, edge)| edge.vertices.iter().map(move |&v| (v, e as u32)))
        .collect();
    Adjacency {
        vertex_faces: Csr::from_pairs(vertex_count, &face_pairs),
        vertex_edges: Csr::from_pairs(vertex_count, &edge_pairs),
        edges,
        face_edges,
        on_boundary,
        boundary_edges,
        non_manifold_edges,
    }
}
