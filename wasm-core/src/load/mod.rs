//! Loading: model bytes → a world-space triangle soup.
//!
//! glTF (.glb/.gltf, read with the gltf crate), STL (binary and ASCII, stl_io)
//! and OBJ (tobj) all end up as the same `TriangleSoup`, checked the same way
//! (finite positions, indices in range).

mod accessor;
mod buffers;
mod gltf;
mod gltf_mesh;
mod gltf_scene;
mod obj;
mod stl;
mod uri;

use crate::error::{Error, Result};
use glam::Vec3;

/// Triangles in world space, not yet welded. Indices point into `positions`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleSoup {
    pub positions: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    pub stats: LoadStats,
}

/// What loading saw and skipped, for `info` and for users who wonder where faces went.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "camelCase")]
pub struct LoadStats {
    /// Triangle primitives (glTF) or objects/groups (OBJ) read.
    pub primitives: u32,
    /// POINTS / LINES / LINE_LOOP / LINE_STRIP primitives skipped.
    pub skipped_primitives: u32,
}

/// Which reader a file needs, guessed from its bytes (never from its name alone).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Glb,
    GltfJson,
    StlBinary,
    StlAscii,
    Obj,
}

/// Supplies the bytes of an external buffer (`"uri": "Box0.bin"`) named in a `.gltf`.
pub type Resolver<'a> = &'a dyn Fn(&str) -> Option<Vec<u8>>;

/// Reads any supported model. `resolver` is asked for external glTF buffers.
pub fn load(bytes: &[u8], resolver: Resolver) -> Result<TriangleSoup> {
    let soup = match detect_format(bytes)? {
        Format::Glb | Format::GltfJson => gltf::load(bytes, resolver)?,
        Format::StlBinary | Format::StlAscii => stl::load(bytes)?,
        Format::Obj => obj::load(bytes)?,
    };
    validate(soup)
}

/// A soup from flat arrays (any three.js geometry): xyz triples and index triples.
pub fn from_arrays(positions: &[f32], indices: &[u32]) -> Result<TriangleSoup> {
    if !positions.len().is_multiple_of(3) {
        return Err(Error::argument(format!(
            "positions length {} is not a multiple of 3",
            positions.len()
        )));
    }
    if !indices.len().is_multiple_of(3) {
        return Err(Error::argument(format!(
            "indices length {} is not a multiple of 3",
            indices.len()
        )));
    }
    let soup = TriangleSoup {
        positions: positions.chunks_exact(3).map(Vec3::from_slice).collect(),
        triangles: indices
            .chunks_exact(3)
            .map(|t| [t[0], t[1], t[2]])
            .collect(),
        stats: LoadStats {
            primitives: 1,
            skipped_primitives: 0,
        },
    };
    validate(soup)
}

/// Guesses the format from magic bytes and content.
pub fn detect_format(bytes: &[u8]) -> Result<Format> {
    if bytes.is_empty() {
        return Err(Error::format("the file is empty"));
    }
    if bytes.starts_with(b"glTF") {
        return Ok(Format::Glb);
    }
    let text = skip_bom_and_space(bytes);
    if text.first() == Some(&b'{') {
        return Ok(Format::GltfJson);
    }
    // The size rule comes before any text check: binary headers may start with "solid".
    if stl::binary_size(bytes) == Some(bytes.len() as u64) {
        return Ok(Format::StlBinary);
    }
    let looks_text = is_text(bytes);
    if looks_text && starts_with_ignore_case(text, b"solid") {
        let head = &bytes[..bytes.len().min(1 << 16)];
        if contains_ignore_case(head, b"facet") || contains_ignore_case(bytes, b"endsolid") {
            return Ok(Format::StlAscii);
        }
    }
    if looks_text && obj::has_obj_lines(bytes) {
        return Ok(Format::Obj);
    }
    let mut message = String::from("not a glTF, STL or OBJ file");
    match stl::binary_size(bytes) {
        Some(expected) if !looks_text => message.push_str(&format!(
            " (if it is a binary STL, it is truncated or damaged: its header promises {expected} bytes, the file has {})",
            bytes.len()
        )),
        _ => message.push_str(" (expected .glb, .gltf, .stl or .obj content)"),
    }
    Err(Error::format(message))
}

/// The checks every format shares: triangles exist, indices in range, positions finite.
fn validate(soup: TriangleSoup) -> Result<TriangleSoup> {
    if soup.triangles.is_empty() {
        let mut message = String::from("model has no triangles");
        let skipped = soup.stats.skipped_primitives;
        if skipped > 0 {
            message.push_str(&format!(
                " (only points or lines: {skipped} primitive{} skipped)",
                if skipped == 1 { "" } else { "s" }
            ));
        }
        return Err(Error::invalid(message));
    }
    if let Some((i, p)) = soup
        .positions
        .iter()
        .enumerate()
        .find(|(_, p)| !p.is_finite())
    {
        let what = if p.is_nan() { "NaN" } else { "infinite" };
        return Err(Error::invalid(format!(
            "position {i} is not finite ({what})"
        )));
    }
    let n = soup.positions.len();
    if let Some(&bad) = soup.triangles.iter().flatten().find(|&&v| v as usize >= n) {
        return Err(Error::invalid(format!(
            "index {bad} out of range (model has {n} vertices)"
        )));
    }
    Ok(soup)
}

fn skip_bom_and_space(bytes: &[u8]) -> &[u8] {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let start = bytes
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(bytes.len());
    &bytes[start..]
}

/// Text files have no control bytes other than tab/CR/LF/FF (checked on the first 4 KiB).
fn is_text(bytes: &[u8]) -> bool {
    bytes
        .iter()
        .take(4096)
        .all(|&b| b >= 0x20 || matches!(b, b'\t' | b'\n' | b'\r' | 0x0C))
}

fn starts_with_ignore_case(bytes: &[u8], prefix: &[u8]) -> bool {
    bytes
        .get(..prefix.len())
        .is_some_and(|head| head.eq_ignore_ascii_case(prefix))
}

fn contains_ignore_case(bytes: &[u8], needle: &[u8]) -> bool {
    bytes
        .windows(needle.len())
        .any(|w| w.eq_ignore_ascii_case(needle))
}
