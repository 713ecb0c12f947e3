//! glTF mesh instances → world-space triangles appended to the soup.

use super::accessor;
use super::buffers::Buffers;
use super::{check_size, LoadLimits, TriangleSoup};
use crate::error::{Error, Result};
use crate::surface::{chunked, first_bad, gathered};
use glam::{DMat4, Vec3};
use gltf::json::validation::Checked::Valid;
use gltf::mesh::{Mode, Semantic};
use std::collections::HashMap;
use std::rc::Rc;

/// Reads primitives for any number of instances. An accessor is decoded once,
/// however many primitives and instances share it, and each primitive copies
/// only the vertices its triangles use.
pub(super) struct Meshes<'b, 'a> {
    buffers: &'b mut Buffers<'a>,
    limits: &'b LoadLimits,
    positions: HashMap<usize, Rc<Vec<Vec3>>>,
    indices: HashMap<usize, Rc<Vec<u32>>>,
}

impl<'b, 'a> Meshes<'b, 'a> {
    pub fn new(buffers: &'b mut Buffers<'a>, limits: &'b LoadLimits) -> Self {
        Self {
            buffers,
            limits,
            positions: HashMap::new(),
            indices: HashMap::new(),
        }
    }

    /// Appends `mesh`'s triangle primitives, transformed by `world`.
    pub fn add(&mut self, mesh: &gltf::Mesh, world: DMat4, soup: &mut TriangleSoup) -> Result<()> {
        let m = mesh.index();
        let doc = self.buffers.doc;
        let json = doc.as_json().meshes.get(m);
        let json = json.ok_or_else(|| Error::invalid(format!("glTF mesh {m} does not exist")))?;
        for (p, prim) in json.primitives.iter().enumerate() {
            let what = || format!("glTF mesh {m} primitive {p}");
            // gltf's `Primitive::mode` unwraps; an unknown mode number is an error here instead.
            let Valid(mode) = prim.mode else {
                return Err(Error::invalid(format!("{} has an unknown mode", what())));
            };
            if matches!(
                mode,
                Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip
            ) {
                soup.stats.skipped_primitives += 1;
                continue;
            }
            let position = prim.attributes.get(&Valid(Semantic::Positions));
            let position =
                position.ok_or_else(|| Error::invalid(format!("{} has no POSITION", what())))?;
            let mut laps = crate::surface::Laps::start();
            let positions = self.positions(position.value())?;
            laps.lap("  positions");
            // A list's triangles straight from the file where they can be read so.
            let direct = match (mode, prim.indices) {
                (Mode::Triangles, Some(i)) => accessor::index_triples(self.buffers, i.value())?,
                _ => None,
            };
            let listed = direct.and_then(|triples| used_by(triples, positions.len()));
            laps.lap("  indices");
            let (triangles, used) = match listed {
                Some(listed) => listed,
                None => self.triangles_of(prim, mode, &positions, what)?,
            };
            check_size(soup.triangles.len() + triangles.len(), self.limits)?;
            append(soup, &positions, triangles, &used, world);
            laps.lap("  append");
            soup.stats.primitives += 1;
        }
        Ok(())
    }

    /// A primitive's triangles and the vertices they use (sorted), by way of its
    /// index list (gltf's reader, cached per accessor), checked against `positions`.
    fn triangles_of(
        &mut self,
        prim: &gltf::json::mesh::Primitive,
        mode: Mode,
        positions: &[Vec3],
        what: impl Fn() -> String,
    ) -> Result<(Vec<[u32; 3]>, Vec<u32>)> {
        let order = match prim.indices {
            Some(i) => self.indices(i.value())?,
            None => Rc::new((0..positions.len() as u32).collect()),
        };
        if let Some((_, bad)) = first_bad(&order, |v| v as usize >= positions.len()) {
            return Err(Error::invalid(format!(
                "{}: index {bad} out of range (primitive has {} vertices)",
                what(),
                positions.len()
            )));
        }
        let triangles = triangles(mode, &order);
        let used = used_vertices(positions.len(), &triangles);
        Ok((triangles, used))
    }

    fn positions(&mut self, accessor: usize) -> Result<Rc<Vec<Vec3>>> {
        if let Some(cached) = self.positions.get(&accessor) {
            return Ok(cached.clone());
        }
        let read = Rc::new(accessor::positions(self.buffers, accessor)?);
        self.positions.insert(accessor, read.clone());
        Ok(read)
    }

    fn indices(&mut self, accessor: usize) -> Result<Rc<Vec<u32>>> {
        if let Some(cached) = self.indices.get(&accessor) {
            return Ok(cached.clone());
        }
        let read = Rc::new(accessor::indices(self.buffers, accessor)?);
        self.indices.insert(accessor, read.clone());
        Ok(read)
    }
}

/// The primitive's triangles as corner triples into its POSITION accessor.
/// Odd strip triangles swap their last two corners so winding stays consistent.
fn triangles(mode: Mode, order: &[u32]) -> Vec<[u32; 3]> {
    match mode {
        Mode::TriangleStrip => order
            .windows(3)
            .enumerate()
            .filter_map(|(i, w)| match *w {
                [a, b, c] if i % 2 == 0 => Some([a, b, c]),
                [a, b, c] => Some([a, c, b]),
                _ => None,
            })
            .collect(),
        Mode::TriangleFan => match order.split_first() {
            Some((&first, rest)) => rest
                .windows(2)
                .filter_map(|w| match *w {
                    [a, b] => Some([a, b, first]),
                    _ => None,
                })
                .collect(),
            None => Vec::new(),
        },
        _ => gathered(order.chunks_exact(3).filter_map(triple)),
    }
}

/// Triangles with the vertices they use (sorted), in one pass, when every index is
/// below `vertices` and the accessor is not much larger than the primitive (else
/// `None`: `Meshes::triangles_of` checks and collects them the long way).
fn used_by(triangles: Vec<[u32; 3]>, vertices: usize) -> Option<(Vec<[u32; 3]>, Vec<u32>)> {
    if vertices > 8 * triangles.len() + 1024 {
        return None;
    }
    let mut flags = vec![false; vertices];
    let mut in_range = true;
    chunked(triangles.len(), |range| {
        for &v in triangles.get(range).unwrap_or_default().iter().flatten() {
            match flags.get_mut(v as usize) {
                Some(flag) => *flag = true,
                None => in_range = false,
            }
        }
    });
    let ids = flags.iter().enumerate().filter(|(_, &u)| u);
    in_range.then(|| (triangles, gathered(ids.map(|(v, _)| v as u32))))
}

/// A chunk of three as an array.
pub(super) fn triple<T: Copy>(chunk: &[T]) -> Option<[T; 3]> {
    chunk.try_into().ok()
}

/// Copies the vertices `triangles` use (in accessor order, so a primitive that
/// uses them all keeps its numbering) in world space, and the triangles
/// renumbered to them. A mirroring transform turns faces inside out; swapping
/// two corners keeps them outward.
/// `used`: the vertex ids `triangles` use, sorted (`used_vertices`).
fn append(
    soup: &mut TriangleSoup,
    positions: &[Vec3],
    triangles: Vec<[u32; 3]>,
    used: &[u32],
    world: DMat4,
) {
    let flip = world.determinant() < 0.0;
    let scale = [world.x_axis, world.y_axis, world.z_axis]
        .map(|axis| axis.truncate().length())
        .into_iter()
        .fold(0.0, f64::max);
    let base = soup.positions.len() as u32;
    // Every vertex used: the ids stay (the sorted used ids are 0, 1, 2, ...).
    let identity = used.len() == positions.len();
    soup.positions.reserve(used.len());
    // The spacing grows with the largest coordinate (below f32::MAX, whose spacing
    // counts as 0), so one spacing of the largest of all is the points' largest
    // spacing; a scale that is not finite keeps the spacing of each point.
    let mut top = -1.0f32;
    let exact = scale.is_finite();
    let mut add = |local: Vec3| {
        if exact {
            let largest = super::largest_magnitude(local.to_array());
            if largest < f32::MAX && largest > top {
                top = largest;
            }
        } else {
            let spacing = super::f32_spacing(local.to_array(), scale);
            if spacing > soup.stored_precision {
                soup.stored_precision = spacing;
            }
        }
        soup.positions
            .push(world.transform_point3(local.as_dvec3()));
    };
    chunked(used.len(), |range| match identity {
        true => positions
            .get(range)
            .unwrap_or_default()
            .iter()
            .for_each(|&p| add(p)),
        false => {
            for &v in used.get(range).unwrap_or_default() {
                add(positions.get(v as usize).copied().unwrap_or_default());
            }
        }
    });
    if top >= 0.0 {
        let spacing = super::f32_spacing([top, 0.0, 0.0], scale);
        if spacing > soup.stored_precision {
            soup.stored_precision = spacing;
        }
    }
    // Accessor id → soup id: a table when the accessor is not much larger than the
    // primitive (one lookup per corner), else a search in the sorted used ids.
    let small = positions.len() <= 8 * triangles.len() + 1024;
    let table: Option<Vec<u32>> = (small && !identity).then(|| {
        let mut table = vec![0u32; positions.len()];
        chunked(used.len(), |range| {
            let first = range.start;
            for (i, &v) in used.get(range).unwrap_or_default().iter().enumerate() {
                if let Some(slot) = table.get_mut(v as usize) {
                    *slot = (first + i) as u32;
                }
            }
        });
        table
    });
    let new_id = |v: u32| {
        base + match &table {
            _ if identity => v,
            Some(table) => table.get(v as usize).copied().unwrap_or_default(),
            None => used.binary_search(&v).unwrap_or_default() as u32,
        }
    };
    let renumbered = |t: &[u32; 3]| {
        let [a, b, c] = t.map(new_id);
        if flip {
            [a, c, b]
        } else {
            [a, b, c]
        }
    };
    if soup.triangles.is_empty() {
        // The first primitive's triangles become the soup's, renumbered in place.
        let mut triangles = triangles;
        if !identity || base != 0 || flip {
            chunked(triangles.len(), |range| {
                for t in triangles.get_mut(range).unwrap_or_default() {
                    *t = renumbered(t);
                }
            });
        }
        soup.triangles = triangles;
        return;
    }
    soup.triangles.reserve(triangles.len());
    chunked(triangles.len(), |range| {
        let part = triangles.get(range).unwrap_or_default();
        soup.triangles.extend(part.iter().map(renumbered));
    });
}

/// The vertex ids `triangles` use, sorted: by a table when the accessor is not
/// much larger than the primitive, by sorting when a few triangles use a huge one.
fn used_vertices(vertices: usize, triangles: &[[u32; 3]]) -> Vec<u32> {
    if vertices <= 8 * triangles.len() + 1024 {
        let mut used = vec![false; vertices];
        chunked(triangles.len(), |range| {
            for &v in triangles.get(range).unwrap_or_default().iter().flatten() {
                if let Some(flag) = used.get_mut(v as usize) {
                    *flag = true;
                }
            }
        });
        let ids = used.iter().enumerate().filter(|(_, &u)| u);
        return gathered(ids.map(|(v, _)| v as u32));
    }
    let mut used: Vec<u32> = triangles.iter().flatten().copied().collect();
    used.sort_unstable();
    used.dedup();
    used
}
