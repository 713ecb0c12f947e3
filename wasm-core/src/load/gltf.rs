//! glTF 2.0 reader (.glb and .gltf) on the gltf crate: every triangle primitive
//! of the default scene, in world space, once per node that uses its mesh.
//!
//! The document is not put through gltf's validation: that rejects files other
//! viewers show (a POSITION without min/max) and itself indexes unchecked. The
//! parts we use are checked where they are used (gltf_scene, accessor).

use super::buffers::Buffers;
use super::{gltf_mesh, gltf_scene, LoadLimits, Resolver, TriangleSoup};
use crate::error::{Error, Result};
use glam::DMat4;
use gltf::binary::{ChunkType, Error as GlbError};
use gltf::json::validation::Checked::Valid;
use gltf::json::Root;
use gltf::mesh::Semantic;
use serde_json::Value;
use std::borrow::Cow;

pub(super) fn load(bytes: &[u8], resolver: Resolver, limits: &LoadLimits) -> Result<TriangleSoup> {
    let (json, bin) = if bytes.starts_with(b"glTF") {
        split_glb(bytes)?
    } else {
        (Cow::Borrowed(bytes), None)
    };
    let root = parse_json(trim_json(&json))?;
    check_extensions(root.extensions_required.iter().map(String::as_str))?;
    let doc = gltf::Document::from_json_without_validation(root);

    let mut buffers = Buffers::new(&doc, bin.as_deref(), resolver);
    let mut meshes = gltf_mesh::Meshes::new(&mut buffers, limits);
    let mut soup = TriangleSoup::default();
    let instances = gltf_scene::instances(&doc)?;
    if let Some(bin) = bin.as_deref() {
        let triangles = declared_triangles(&doc, &instances, bin.len());
        crate::surface::reserve_memory(triangles.min(limits.max_triangles));
    }
    for (mesh, world) in instances {
        meshes.add(&mesh, world, &mut soup)?;
    }
    Ok(soup)
}

/// The triangles the instances' primitives declare (index or vertex counts / 3), to
/// reserve memory before they are read: counts no BIN chunk of `bin_len` bytes could
/// hold are left out (they fail when read).
fn declared_triangles(
    doc: &gltf::Document,
    instances: &[(gltf::Mesh, DMat4)],
    bin_len: usize,
) -> usize {
    let accessors = &doc.as_json().accessors;
    let count = |a: usize| {
        let n = accessors.get(a).map_or(0, |a| a.count.0);
        usize::try_from(n)
            .ok()
            .filter(|&n| n <= bin_len)
            .unwrap_or(0)
    };
    let position = Valid(Semantic::Positions);
    let primitive = |p: &gltf::json::mesh::Primitive| match p.indices {
        Some(i) => count(i.value()),
        None => p.attributes.get(&position).map_or(0, |a| count(a.value())),
    };
    let meshes = &doc.as_json().meshes;
    let mesh = |m: &gltf::Mesh| {
        let primitives = meshes.get(m.index()).map(|m| m.primitives.iter());
        primitives
            .into_iter()
            .flatten()
            .map(|p| primitive(p) / 3)
            .fold(0, usize::saturating_add)
    };
    instances
        .iter()
        .map(|(m, _)| mesh(m))
        .fold(0, usize::saturating_add)
}

/// An external buffer file a glTF names, for hosts that fetch files first.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "camelCase")]
pub struct ExternalBuffer {
    /// As written in the file.
    pub uri: String,
    /// Decoded and checked (`uri::external_path`): what the resolver is asked for.
    pub path: String,
    pub byte_length: u64,
}

/// The external buffer files of a .gltf/.glb (none for other formats, or for
/// JSON the loader will refuse anyway); an error for a URI that may not be read.
pub fn external_buffers(bytes: &[u8]) -> Result<Vec<ExternalBuffer>> {
    let json = match super::detect_format(bytes) {
        Ok(super::Format::Glb) => split_glb(bytes)?.0,
        Ok(super::Format::GltfJson) => Cow::Borrowed(bytes),
        _ => return Ok(Vec::new()),
    };
    let Ok(value) = serde_json::from_slice::<Value>(trim_json(&json)) else {
        return Ok(Vec::new());
    };
    let buffers = value.get("buffers").and_then(Value::as_array);
    let mut out = Vec::new();
    for (i, buffer) in buffers.into_iter().flatten().enumerate() {
        let Some(uri) = buffer.get("uri").and_then(Value::as_str) else {
            continue;
        };
        if uri.starts_with("data:") {
            continue;
        }
        let path = super::uri::external_path(uri).map_err(|why| {
            Error::invalid(format!(
                "glTF buffer {i} has the URI \"{uri}\", which is not read: {why}"
            ))
        })?;
        let byte_length = buffer.get("byteLength").and_then(Value::as_u64);
        let byte_length = byte_length
            .ok_or_else(|| Error::invalid(format!("glTF buffer {i} has no valid byteLength")))?;
        out.push(ExternalBuffer {
            uri: uri.to_string(),
            path,
            byte_length,
        });
    }
    Ok(out)
}

type Chunk<'a> = Cow<'a, [u8]>;

/// The JSON and BIN chunks of a GLB file, with gltf's errors in words.
fn split_glb(bytes: &[u8]) -> Result<(Chunk<'_>, Option<Chunk<'_>>)> {
    let Some(declared) = bytes.get(8..12).and_then(|b| b.try_into().ok()) else {
        return Err(Error::format(format!(
            "GLB file is truncated: {} bytes, shorter than its 12-byte header",
            bytes.len()
        )));
    };
    let declared = u32::from_le_bytes(declared) as usize;
    // gltf subtracts the header size from the declared length unchecked.
    if declared < 12 {
        return Err(Error::format(format!(
            "GLB header declares a length of {declared} bytes, less than the header itself"
        )));
    }
    // Bytes past the declared length are ignored, as other viewers do.
    let glb =
        gltf::Glb::from_slice(bytes.get(..declared).unwrap_or(bytes)).map_err(|e| match e {
            gltf::Error::Binary(e) => glb_error(e, declared, bytes.len()),
            other => Error::format(format!("GLB file is malformed: {other}")),
        })?;
    Ok((glb.json, glb.bin))
}

fn glb_error(e: GlbError, declared: usize, len: usize) -> Error {
    let chunk = |ty| match ty {
        ChunkType::Json => "0 (JSON)",
        ChunkType::Bin => "1 (BIN)",
    };
    match e {
        GlbError::Version(1) => Error::unsupported(
            "GLB version 1 (glTF 1.0) is not supported; re-export the model as glTF 2.0",
        ),
        GlbError::Version(v) => Error::unsupported(format!("GLB version {v} is not supported")),
        GlbError::Length { .. } => Error::format(format!(
            "GLB file is truncated: its header says {declared} bytes, the file has {len}"
        )),
        GlbError::ChunkLength {
            ty,
            length,
            length_read,
        } => Error::format(format!(
            "GLB chunk {} claims {length} bytes but only {length_read} remain (is the file truncated?)",
            chunk(ty)
        )),
        GlbError::ChunkType(ChunkType::Bin) => {
            Error::format("GLB file does not start with a JSON chunk")
        }
        GlbError::UnknownChunkType(ty) => Error::format(format!(
            "GLB file has a chunk of unknown type {:?} where JSON or BIN belongs",
            String::from_utf8_lossy(&ty)
        )),
        GlbError::Io(_) => Error::format("GLB chunk header is cut off (is the file truncated?)"),
        other => Error::format(format!("GLB file is malformed: {other}")),
    }
}

/// Drops a BOM and the NUL/space padding GLB writers put after the JSON.
fn trim_json(json: &[u8]) -> &[u8] {
    let json = json.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(json);
    let end = json
        .iter()
        .rposition(|&b| b != 0 && !b.is_ascii_whitespace())
        .map_or(0, |i| i + 1);
    json.get(..end).unwrap_or_default()
}

/// The document; when gltf-json cannot read it, says why (not JSON, not glTF,
/// glTF 1.0, a required extension, or a malformed 2.0 document).
fn parse_json(json: &[u8]) -> Result<Root> {
    let e = match gltf::json::deserialize::from_slice::<Root>(json) {
        Ok(root) => return check_version(&root.asset.version).map(|()| root),
        Err(e) => e,
    };
    let value: Value = serde_json::from_slice(json)
        .map_err(|e| Error::format(format!("glTF JSON is not valid: {e}")))?;
    let Some(asset) = value.get("asset") else {
        return Err(Error::format(
            "this JSON file is not a glTF model (it has no \"asset\")",
        ));
    };
    let Some(version) = asset.get("version").and_then(Value::as_str) else {
        return Err(Error::format("glTF asset has no version"));
    };
    check_version(version)?;
    if let Some(Value::Array(required)) = value.get("extensionsRequired") {
        check_extensions(required.iter().filter_map(Value::as_str))?;
    }
    Err(Error::format(format!("glTF JSON is malformed: {e}")))
}

fn check_version(version: &str) -> Result<()> {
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

fn check_extensions<'s>(required: impl Iterator<Item = &'s str>) -> Result<()> {
    let blocking: Vec<&str> = required.filter(|e| !harmless(e)).collect();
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
