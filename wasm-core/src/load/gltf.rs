//! glTF 2.0 reader (.glb and .gltf): every triangle primitive of the default
//! scene, in world space, once per node that uses its mesh.

use super::accessor::Buffers;
use super::gltf_json::{Node, Probe, Root};
use super::{Resolver, TriangleSoup};
use crate::error::{Error, Result};
use glam::{Mat4, Quat, Vec3};

const GLB_JSON: u32 = 0x4E4F_534A;
const GLB_BIN: u32 = 0x004E_4942;
const TRIANGLES: u32 = 4;
const TRIANGLE_STRIP: u32 = 5;
/// Instancing can multiply a small file's geometry; stop well before memory runs out.
const MAX_ELEMENTS: usize = 1 << 26;

pub(super) fn load(bytes: &[u8], resolver: Resolver) -> Result<TriangleSoup> {
    let (json, bin) = if bytes.starts_with(b"glTF") {
        split_glb(bytes)?
    } else {
        (bytes, None)
    };
    let json = trim_json(json);
    let probe: Probe = serde_json::from_slice(json)
        .map_err(|e| Error::format(format!("glTF JSON is not valid: {e}")))?;
    check_version(&probe)?;
    check_extensions(&probe.extensions_required)?;
    let doc: Root = serde_json::from_slice(json)
        .map_err(|e| Error::format(format!("glTF JSON is malformed: {e}")))?;

    let mut buffers = Buffers::new(&doc, bin, resolver);
    let mut soup = TriangleSoup::default();
    for (mesh, world) in instances(&doc)? {
        add_mesh(&doc, &mut buffers, mesh, world, &mut soup)?;
    }
    Ok(soup)
}

/// The JSON chunk and the first BIN chunk of a GLB container.
fn split_glb(bytes: &[u8]) -> Result<(&[u8], Option<&[u8]>)> {
    let (Some(version), Some(length)) = (u32_at(bytes, 4), u32_at(bytes, 8)) else {
        return Err(Error::format(format!(
            "GLB file is truncated: {} bytes, shorter than its 12-byte header",
            bytes.len()
        )));
    };
    match version {
        2 => {}
        1 => {
            return Err(Error::unsupported(
                "GLB version 1 (glTF 1.0) is not supported; re-export the model as glTF 2.0",
            ))
        }
        v => {
            return Err(Error::unsupported(format!(
                "GLB version {v} is not supported"
            )))
        }
    }
    let length = length as usize;
    if length > bytes.len() {
        return Err(Error::format(format!(
            "GLB file is truncated: its header says {length} bytes, the file has {}",
            bytes.len()
        )));
    }
    // Bytes past the declared length are ignored, as other viewers do.
    let body = bytes.get(12..length).unwrap_or_default();
    let (mut json, mut bin) = (None, None);
    let mut at = 0usize;
    let mut k = 0;
    while at < body.len() {
        let (Some(len), Some(kind)) = (u32_at(body, at), u32_at(body, at + 4)) else {
            return Err(Error::format(format!(
                "GLB chunk {k} is cut off (is the file truncated?)"
            )));
        };
        let start = at + 8;
        let end = start.checked_add(len as usize).filter(|&e| e <= body.len());
        let Some(data) = end.and_then(|e| body.get(start..e)) else {
            return Err(Error::format(format!(
                "GLB chunk {k} claims {len} bytes but only {} remain (is the file truncated?)",
                body.len() - start.min(body.len())
            )));
        };
        match (k, kind) {
            (0, GLB_JSON) => json = Some(data),
            (0, _) => return Err(Error::format("GLB file does not start with a JSON chunk")),
            (_, GLB_BIN) if bin.is_none() => bin = Some(data),
            _ => {} // unknown chunk types must be ignored
        }
        at = start + data.len();
        k += 1;
    }
    let json = json.ok_or_else(|| Error::format("GLB file has no JSON chunk"))?;
    Ok((json, bin))
}

/// Drops a BOM and the NUL/space padding GLB writers put after the JSON.
fn trim_json(json: &[u8]) -> &[u8] {
    let json = json.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(json);
    let end = json
        .iter()
        .rposition(|&b| b != 0 && !b.is_ascii_whitespace())
        .map_or(0, |i| i + 1);
    json.get(..end).unwrap_or(json)
}

fn check_version(probe: &Probe) -> Result<()> {
    let Some(asset) = &probe.asset else {
        return Err(Error::format(
            "this JSON file is not a glTF model (it has no \"asset\")",
        ));
    };
    let Some(version) = asset.version.as_ref().and_then(|v| v.as_str()) else {
        return Err(Error::format("glTF asset has no version"));
    };
    match version.split('.').next() {
        Some("2") => Ok(()),
        Some("1" | "0") => Err(Error::unsupported(format!(
            "glTF {version} is not supported; re-export the model as glTF 2.0"
        ))),
        _ => Err(Error::unsupported(format!(
            "glTF version \"{version}\" is not supported"
        ))),
    }
}

fn check_extensions(required: &[String]) -> Result<()> {
    let blocking: Vec<&str> = required
        .iter()
        .map(String::as_str)
        .filter(|e| !harmless(e))
        .collect();
    match blocking.as_slice() {
        [] => Ok(()),
        [one] => Err(Error::unsupported(format!(
            "model requires extension {one}, which bloodstream cannot decode"
        ))),
        many => Err(Error::unsupported(format!(
            "model requires extensions {}, which bloodstream cannot decode",
            many.join(", ")
        ))),
    }
}

/// Extensions that change nothing about positions and triangles (or that we decode).
fn harmless(ext: &str) -> bool {
    ext == "KHR_mesh_quantization"
        || ext.starts_with("KHR_materials_")
        || ext.starts_with("KHR_texture_")
        || matches!(
            ext,
            "KHR_lights_punctual" | "EXT_texture_webp" | "EXT_texture_avif" | "MSFT_texture_dds"
        )
}

/// (mesh, world matrix) for every node with a mesh in the default scene.
fn instances(doc: &Root) -> Result<Vec<(usize, Mat4)>> {
    let roots: Vec<usize> = match (doc.scene, doc.scenes.first()) {
        (Some(s), _) => {
            let scene = doc.scenes.get(s);
            scene
                .ok_or_else(|| Error::invalid(format!("glTF scene {s} does not exist")))?
                .nodes
                .clone()
        }
        (None, Some(first)) => first.nodes.clone(),
        // No scenes and no nodes: show each mesh once rather than nothing.
        (None, None) if doc.nodes.is_empty() => {
            return Ok((0..doc.meshes.len()).map(|m| (m, Mat4::IDENTITY)).collect())
        }
        (None, None) => {
            let mut is_child = vec![false; doc.nodes.len()];
            for c in doc.nodes.iter().flat_map(|n| &n.children) {
                if let Some(flag) = is_child.get_mut(*c) {
                    *flag = true;
                }
            }
            (0..doc.nodes.len()).filter(|&n| !is_child[n]).collect()
        }
    };
    let mut seen = vec![false; doc.nodes.len()];
    let mut stack: Vec<(usize, Mat4)> = roots.iter().rev().map(|&r| (r, Mat4::IDENTITY)).collect();
    let mut out = Vec::new();
    while let Some((n, parent)) = stack.pop() {
        let node = doc.nodes.get(n);
        let node = node.ok_or_else(|| Error::invalid(format!("glTF node {n} does not exist")))?;
        // glTF nodes form trees; a node reached twice (bad file or a cycle) is used once.
        if seen.get_mut(n).is_none_or(|s| std::mem::replace(s, true)) {
            continue;
        }
        let world = parent * local_transform(n, node)?;
        if let Some(mesh) = node.mesh {
            out.push((mesh, world));
        }
        stack.extend(node.children.iter().rev().map(|&c| (c, world)));
    }
    Ok(out)
}

fn local_transform(index: usize, node: &Node) -> Result<Mat4> {
    let m = match node.matrix {
        Some(cols) => Mat4::from_cols_array(&cols),
        None => {
            let [x, y, z, w] = node.rotation.unwrap_or([0.0, 0.0, 0.0, 1.0]);
            let q = Quat::from_xyzw(x, y, z, w);
            let q = if q.length_squared() > 0.0 {
                q.normalize()
            } else {
                Quat::IDENTITY
            };
            Mat4::from_scale_rotation_translation(
                Vec3::from(node.scale.unwrap_or([1.0; 3])),
                q,
                Vec3::from(node.translation.unwrap_or([0.0; 3])),
            )
        }
    };
    if !m.is_finite() {
        return Err(Error::invalid(format!(
            "glTF node {index} has a transform that is not finite"
        )));
    }
    Ok(m)
}

/// Appends mesh `m`'s triangle primitives, transformed by `world`.
fn add_mesh(
    doc: &Root,
    buffers: &mut Buffers,
    m: usize,
    world: Mat4,
    soup: &mut TriangleSoup,
) -> Result<()> {
    let mesh = doc.meshes.get(m);
    let mesh = mesh.ok_or_else(|| Error::invalid(format!("glTF mesh {m} does not exist")))?;
    // A mirroring transform turns faces inside out; swapping two corners keeps them outward.
    let flip = world.determinant() < 0.0;
    for (p, prim) in mesh.primitives.iter().enumerate() {
        let what = || format!("glTF mesh {m} primitive {p}");
        let mode = prim.mode.unwrap_or(TRIANGLES);
        match mode {
            0..=3 => {
                soup.stats.skipped_primitives += 1;
                continue;
            }
            4..=6 => {}
            _ => {
                return Err(Error::invalid(format!(
                    "{} has unknown mode {mode}",
                    what()
                )))
            }
        }
        let position = prim.attributes.position;
        let position =
            position.ok_or_else(|| Error::invalid(format!("{} has no POSITION", what())))?;
        let positions = buffers.positions(position)?;
        let base = soup.positions.len();
        if base + positions.len() > MAX_ELEMENTS {
            return Err(too_large());
        }
        let order = match prim.indices {
            Some(i) => buffers.indices(i)?,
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
            TRIANGLES => {
                let tris = order.chunks_exact(3).map(|t| corners([t[0], t[1], t[2]]));
                soup.triangles.extend(tris);
            }
            // Odd strip triangles swap their last two corners so winding stays consistent.
            TRIANGLE_STRIP => {
                let tris = order.windows(3).enumerate().map(|(i, w)| {
                    corners(if i % 2 == 0 {
                        [w[0], w[1], w[2]]
                    } else {
                        [w[0], w[2], w[1]]
                    })
                });
                soup.triangles.extend(tris);
            }
            _ => {
                if let Some((&first, rest)) = order.split_first() {
                    soup.triangles
                        .extend(rest.windows(2).map(|w| corners([w[0], w[1], first])));
                }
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

fn u32_at(bytes: &[u8], at: usize) -> Option<u32> {
    let b: [u8; 4] = bytes.get(at..at.checked_add(4)?)?.try_into().ok()?;
    Some(u32::from_le_bytes(b))
}
