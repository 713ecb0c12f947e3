//! OBJ reader on tobj: faces of every object/group, positions only.
//! Materials are never read.

use super::gltf_mesh::triple;
use super::TriangleSoup;
use crate::error::{Error, Result};
use glam::DVec3;
use std::collections::HashMap;
use std::io::Cursor;
use tobj::{LoadError, LoadOptions};

/// True when some line is a vertex or a face (`v x y z` / `f a b c`).
pub(super) fn has_obj_lines(bytes: &[u8]) -> bool {
    lines(bytes).any(|line| {
        let line = line.trim_ascii_start();
        matches!(line, [b'v' | b'f', b' ' | b'\t', ..])
    })
}

pub(super) fn load(bytes: &[u8]) -> Result<TriangleSoup> {
    // Not `single_index`: that would split a vertex per texture/normal index.
    let options = LoadOptions {
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..LoadOptions::default()
    };
    let (text, skipped) = positions_only(bytes);
    let mut cursor = Cursor::new(text.as_slice());
    let loaded = tobj::load_obj_buf(&mut cursor, &options, |_| Err(LoadError::OpenFileFailed));
    let models = match loaded {
        Ok((models, _materials)) => models,
        Err(e) => return Err(obj_error(e, &text, cursor.position())),
    };
    let mut soup = TriangleSoup::default();
    soup.stats.skipped_primitives = skipped;
    // tobj numbers each object's (used) vertices on its own, though objects share the
    // file's vertices; share them again by exact position, as stl_io does for STL.
    let mut shared: HashMap<[u64; 3], u32> = HashMap::new();
    for mesh in models
        .iter()
        .map(|m| &m.mesh)
        .filter(|m| !m.indices.is_empty())
    {
        let ids: Vec<u32> = mesh
            .positions
            .chunks_exact(3)
            .map(|p| {
                let next = soup.positions.len() as u32;
                let p = triple(p).unwrap_or_default();
                let key = p.map(f64::to_bits);
                let id = *shared.entry(key).or_insert(next);
                if id == next {
                    soup.positions.push(DVec3::from(p));
                }
                id
            })
            .collect();
        // tobj's indices are in range; a miss would be caught by `validate`.
        let id = |v: u32| ids.get(v as usize).copied().unwrap_or(u32::MAX);
        let tris = mesh
            .indices
            .chunks_exact(3)
            .filter_map(triple)
            .map(|t| t.map(id));
        soup.triangles.extend(tris);
        soup.stats.primitives += 1;
    }
    Ok(soup)
}

/// What tobj is given, one line per line of the file (CR, LF or CRLF ends, so
/// error line numbers match): comments cut off; `vt`, `vn` lines blanked; `v`
/// lines cut to x y z (some files put a colour on some vertices, which tobj then
/// refuses); `l` and `p` lines blanked and counted (tobj reads a three-vertex
/// line as a face). tobj resolves texture and normal indices and rejects bad
/// ones (or, in debug builds, overflows on absurd relative ones), though only
/// positions matter here; with no `vt`/`vn` data it skips them. It also takes a
/// `# comment` after a face for face data.
fn positions_only(bytes: &[u8]) -> (Vec<u8>, u32) {
    let mut out = Vec::with_capacity(bytes.len() + 1);
    let mut skipped = 0;
    for line in lines(bytes) {
        let line = line.split(|&b| b == b'#').next().unwrap_or_default();
        let mut words = line
            .split(u8::is_ascii_whitespace)
            .filter(|w| !w.is_empty());
        match words.next() {
            Some(b"vt" | b"vn") => {}
            Some(b"l" | b"p") => skipped += 1,
            Some(b"v") => {
                out.push(b'v');
                for word in words.take(3) {
                    out.push(b' ');
                    out.extend_from_slice(word);
                }
            }
            _ => out.extend_from_slice(line),
        }
        out.push(b'\n');
    }
    (out, skipped)
}

/// Lines ended by LF, CRLF or a lone CR (old Mac files).
fn lines(bytes: &[u8]) -> impl Iterator<Item = &[u8]> {
    let mut rest = bytes;
    std::iter::from_fn(move || {
        if rest.is_empty() {
            return None;
        }
        let end = rest.iter().position(|&b| b == b'\n' || b == b'\r');
        let (line, next) = match end {
            Some(i) => {
                let crlf = rest.get(i..i + 2) == Some(b"\r\n");
                let (line, end) = rest.split_at(i);
                (
                    line,
                    end.get(if crlf { 2 } else { 1 }..).unwrap_or_default(),
                )
            }
            None => (rest, &[][..]),
        };
        rest = next;
        Some(line)
    })
}

/// tobj's error in words, with the line it stopped on where that is the culprit.
fn obj_error(e: LoadError, text: &[u8], read_to: u64) -> Error {
    // tobj reads a line and parses it before the next; `read_to` is that line's end.
    let end = (read_to as usize).saturating_sub(1).min(text.len());
    let before = text.get(..end).unwrap_or_default();
    let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
    match e {
        LoadError::FaceParseError => Error::format(format!(
            "OBJ line {line}: bad face vertex (face indices must be whole numbers)"
        )),
        LoadError::ReadError => Error::format(format!("OBJ line {line} is not UTF-8 text")),
        LoadError::PositionParseError
        | LoadError::ScalingByZeroError
        | LoadError::ColorParseError => Error::format(format!("OBJ line {line}: {e}")),
        // Found when a group ends, not on the face's line.
        LoadError::FaceVertexOutOfBounds => Error::invalid(
            "OBJ face uses a vertex that does not exist (an index past the last vertex, \
             or a relative index before the first vertex)",
        ),
        _ => Error::format(format!("OBJ file could not be read: {e}")),
    }
}
