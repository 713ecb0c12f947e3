//! One glTF mesh instance → world-space triangles appended to the soup.

use super::accessor;
use super::buffers::Buffers;
use super::TriangleSoup;
use crate::error::{Error, Result};
use glam::Mat4;
use gltf::json::validation::Checked::Valid;
use gltf::mesh::{Mode, Semantic};

/// Instancing can multiply a small file's geometry; stop well before memory runs out.
const MAX_ELEMENTS: usize = 1 << 25;

/// Appends `mesh`'s triangle primitives, transformed by `world`.
pub(super) fn add(
    buffers: &mut Buffers,
    mesh: &gltf::Mesh,
    world: Mat4,
    soup: &mut TriangleSoup,
) -> Result<()> {
    let m = mesh.index();
    let json = &buffers.doc.as_json().meshes[m];
    // A mirroring transform turns faces inside out; swapping two corners keeps them outward.
    let flip = world.determinant() < 0.0;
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
        let positions = accessor::positions(buffers, position.value())?;
        let base = soup.positions.len();
        if base + positions.len() > MAX_ELEMENTS {
            return Err(too_large());
        }
        let order = match prim.indices {
            Some(i) => accessor::indices(buffers, i.value())?,
            None => (0..positions.len() as u32).collect(),
        };
        if let Some(&bad) = order.iter().find(|&&v| v as usize >= positions.len()) {
            return Err(Error::invalid(format!(
                "{}: index {bad} out of range (primitive has {} vertices)",
                what(),
                positions.len()
            )));
        }
        if soup.triangles.len() + order.len() > MAX_ELEMENTS {
            return Err(too_large());
        }
        soup.positions
            .extend(positions.iter().map(|&v| world.transform_point3(v)));
        let base = base as u32;
        let corners = |t: [u32; 3]| {
            let [a, b, c] = t.map(|v| v + base);
            if flip {
                [a, c, b]
            } else {
                [a, b, c]
            }
        };
        match mode {
            // Odd strip triangles swap their last two corners so winding stays consistent.
            Mode::TriangleStrip => {
                let tris = order.windows(3).enumerate().map(|(i, w)| {
                    corners(if i % 2 == 0 {
                        [w[0], w[1], w[2]]
                    } else {
                        [w[0], w[2], w[1]]
                    })
                });
                soup.triangles.extend(tris);
            }
            Mode::TriangleFan => {
                if let Some((&first, rest)) = order.split_first() {
                    soup.triangles
                        .extend(rest.windows(2).map(|w| corners([w[0], w[1], first])));
                }
            }
            _ => {
                let tris = order.chunks_exact(3).map(|t| corners([t[0], t[1], t[2]]));
                soup.triangles.extend(tris);
            }
        }
        soup.stats.primitives += 1;
    }
    Ok(())
}

fn too_large() -> Error {
    Error::unsupported(format!(
        "model has more than {MAX_ELEMENTS} vertices or triangles once instanced; bloodstream cannot load it"
    ))
}
