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
use glam::DVec3;

pub use gltf::{external_buffers, ExternalBuffer};
pub use uri::external_path;

/// Triangles in world space, not yet welded. Indices point into `positions`,
/// which are f64 so that node transforms far from the origin keep their precision.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleSoup {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    pub stats: LoadStats,
    /// The coarsest spacing, in world meters, of the coordinates as the file
    /// stores them (32-bit floats far from their origin are coarse); 0 if exact.
    pub stored_precision: f64,
}

/// The spacing of 32-bit floats around the largest coordinate of `v`, times `scale`.
pub(crate) fn f32_spacing(v: [f32; 3], scale: f64) -> f64 {
    let largest = largest_magnitude(v);
    let spacing = f64::from(f32::from_bits(largest.to_bits().saturating_add(1)) - largest);
    if spacing.is_finite() {
        spacing * scale
    } else {
        0.0
    }
}

/// The largest magnitude of `v`'s coordinates (NaN skipped). Comparisons, not
/// f32::max: that is a libm call in WASM.
pub(crate) fn largest_magnitude(v: [f32; 3]) -> f32 {
    v.into_iter()
        .fold(0.0f32, |m, c| if c.abs() > m { c.abs() } else { m })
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

/// An external glTF buffer the loader asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BufferRequest<'a> {
    /// Relative to the model's folder, decoded once, checked by `external_path`:
    /// never absolute, never with `..`, never another scheme.
    pub path: &'a str,
    /// The buffer's declared size: a resolver reads no more than this.
    pub byte_length: u64,
}

/// Supplies an external buffer's bytes: `Ok(None)` when there is no such file,
/// `Err(cause)` when it exists but may not or cannot be read.
pub type Resolver<'a> = &'a dyn Fn(BufferRequest) -> std::result::Result<Option<Vec<u8>>, String>;

/// A resolver for bytes that come alone (a `.glb`, STL, OBJ): no external files.
pub fn no_files(_: BufferRequest) -> std::result::Result<Option<Vec<u8>>, String> {
    Ok(None)
}

/// Sizes a file controls, checked before anything that large is allocated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LoadLimits {
    /// Triangles once every mesh instance is placed (default 4,194,304).
    pub max_triangles: usize,
}

impl Default for LoadLimits {
    fn default() -> Self {
        Self {
            max_triangles: 1 << 22,
        }
    }
}

/// Reads any supported model. `resolver` is asked for external glTF buffers.
pub fn load(bytes: &[u8], resolver: Resolver, limits: &LoadLimits) -> Result<TriangleSoup> {
    let mut laps = crate::surface::Laps::start();
    let format = detect_format(bytes)?;
    let soup = match format {
        Format::Glb | Format::GltfJson => gltf::load(bytes, resolver, limits)?,
        Format::StlBinary | Format::StlAscii => stl::load(bytes)?,
        Format::Obj => obj::load(bytes)?,
    };
    laps.lap("read");
    check_size(soup.triangles.len(), limits)?;
    // The glTF reader checks each primitive's indices and renumbers them into the
    // soup's vertices: they need no second look.
    let indexed = matches!(format, Format::Glb | Format::GltfJson);
    let soup = validate(soup, !indexed);
    laps.lap("validate");
    soup
}

/// Refuses a model past `limits.max_triangles`, naming the option that raises it.
pub fn check_size(triangles: usize, limits: &LoadLimits) -> Result<()> {
    if triangles > limits.max_triangles {
        return Err(Error::limit(format!(
            "model has more than {} triangles (maxTriangles) once instanced; \
             raise maxTriangles to load it",
            limits.max_triangles
        )));
    }
    Ok(())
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
        positions: positions
            .chunks_exact(3)
            .filter_map(gltf_mesh::triple)
            .map(|p: [f32; 3]| DVec3::from(p.map(f64::from)))
            .collect(),
        triangles: indices
            .chunks_exact(3)
            .filter_map(gltf_mesh::triple)
            .collect(),
        stats: LoadStats {
            primitives: 1,
            skipped_primitives: 0,
        },
        stored_precision: stored_precision(positions.chunks_exact(3), 1.0),
    };
    validate(soup, true)
}

/// The coarsest f32 spacing among xyz triples, times `scale`.
pub(crate) fn stored_precision<'p>(triples: impl Iterator<Item = &'p [f32]>, scale: f64) -> f64 {
    triples
        .filter_map(|p| p.try_into().ok())
        .map(|p: [f32; 3]| f32_spacing(p, scale))
        .fold(0.0, f64::max)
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
    if stl::is_binary(bytes) {
        return Ok(Format::StlBinary);
    }
    let looks_text = is_text(bytes);
    if looks_text && starts_with_ignore_case(text, b"solid") {
        let head = bytes.get(..1 << 16).unwrap_or(bytes);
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

/// The checks every format shares: triangles exist, indices in range (unless the
/// reader has made sure: `check_indices` false), positions finite.
fn validate(soup: TriangleSoup, check_indices: bool) -> Result<TriangleSoup> {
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
    if let Some((i, p)) = crate::surface::first_bad(&soup.positions, |p| !p.is_finite()) {
        let what = if p.is_nan() { "NaN" } else { "infinite" };
        return Err(Error::invalid(format!(
            "position {i} is not finite ({what})"
        )));
    }
    if !check_indices {
        return Ok(soup);
    }
    let n = soup.positions.len();
    let out = |v: u32| v as usize >= n;
    let bad_triangle = crate::surface::first_bad(&soup.triangles, |t| t.into_iter().any(out));
    if let Some(bad) = bad_triangle.and_then(|(_, t)| t.into_iter().find(|&v| out(v))) {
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
    bytes.get(start..).unwrap_or_default()
}

/// Text files have no control bytes other than tab/CR/LF/FF (checked on the first 4 KiB).
pub(super) fn is_text(bytes: &[u8]) -> bool {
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
