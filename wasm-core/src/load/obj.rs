//! OBJ reader: `v` and `f` lines only (positions are all the walk needs).
//!
//! Written by hand rather than with tobj: tobj also resolves texture/normal
//! indices, which can reject (or, in debug builds, overflow on) files whose
//! positions are fine. Materials are never read.

use super::{LoadStats, TriangleSoup};
use crate::error::{Error, Result};
use glam::Vec3;
use std::borrow::Cow;

/// True when some line is a vertex or a face (`v x y z` / `f a b c`).
pub(super) fn has_obj_lines(bytes: &[u8]) -> bool {
    bytes.split(|&b| b == b'\n').any(|line| {
        let line = line.trim_ascii_start();
        matches!(line, [b'v' | b'f', b' ' | b'\t', ..])
    })
}

pub(super) fn load(bytes: &[u8]) -> Result<TriangleSoup> {
    let mut vertices: Vec<Vec3> = Vec::new();
    // Corners as file vertex indices (0-based); checked once all `v` lines are known.
    let mut corners: Vec<u32> = Vec::new();
    let mut face: Vec<u32> = Vec::new();
    let mut highest: Option<(u32, usize)> = None;
    let mut groups = 0u32;
    let mut group_has_faces = false;

    for (n, line) in logical_lines(bytes) {
        let line = line.split(|&b| b == b'#').next().unwrap_or_default();
        let mut tokens = line
            .split(|b| b.is_ascii_whitespace())
            .filter(|t| !t.is_empty());
        match tokens.next() {
            Some(b"v") => {
                let mut xyz = [0.0f32; 3];
                for c in &mut xyz {
                    *c = tokens.next().and_then(parse_f32).ok_or_else(|| {
                        Error::format(format!("OBJ line {n}: a vertex needs three numbers"))
                    })?;
                }
                vertices.push(Vec3::from_array(xyz));
            }
            Some(b"f") => {
                face.clear();
                for token in tokens {
                    let v = vertex_index(token, vertices.len(), n)?;
                    if highest.is_none_or(|(h, _)| v > h) {
                        highest = Some((v, n));
                    }
                    face.push(v);
                }
                // A polygon becomes a fan around its first corner; fewer than 3 corners is a line.
                if let [first, rest @ ..] = face.as_slice() {
                    for pair in rest.windows(2) {
                        corners.extend([*first, pair[0], pair[1]]);
                        group_has_faces = true;
                    }
                }
            }
            Some(b"g" | b"o") => {
                groups += u32::from(group_has_faces);
                group_has_faces = false;
            }
            _ => {}
        }
    }
    groups += u32::from(group_has_faces);

    if let Some((v, line)) = highest {
        if v as usize >= vertices.len() {
            return Err(Error::invalid(format!(
                "OBJ line {line}: face uses vertex {}, but the file has only {} vertices",
                u64::from(v) + 1,
                vertices.len()
            )));
        }
    }
    Ok(compact(&vertices, &corners, groups))
}

/// Keeps only the vertices faces use (OBJ files often carry unreferenced ones).
fn compact(vertices: &[Vec3], corners: &[u32], groups: u32) -> TriangleSoup {
    let mut remap = vec![u32::MAX; vertices.len()];
    let mut positions = Vec::new();
    for &c in corners {
        if let Some(slot) = remap.get_mut(c as usize) {
            if *slot == u32::MAX {
                *slot = positions.len() as u32;
                positions.push(vertices.get(c as usize).copied().unwrap_or(Vec3::NAN));
            }
        }
    }
    let index = |c: u32| remap.get(c as usize).copied().unwrap_or(u32::MAX);
    let triangles = corners
        .chunks_exact(3)
        .map(|t| [index(t[0]), index(t[1]), index(t[2])])
        .collect();
    TriangleSoup {
        positions,
        triangles,
        stats: LoadStats {
            primitives: groups,
            skipped_primitives: 0,
        },
    }
}

/// `a`, `a/b`, `a//c` or `a/b/c`: 1-based, or negative = relative to the last vertex so far.
fn vertex_index(token: &[u8], defined: usize, line: usize) -> Result<u32> {
    let first = token.split(|&b| b == b'/').next().unwrap_or_default();
    let bad = || {
        Error::format(format!(
            "OBJ line {line}: bad face vertex \"{}\"",
            lossy(token)
        ))
    };
    let i: i64 = std::str::from_utf8(first)
        .ok()
        .and_then(|s| s.parse().ok())
        .ok_or_else(bad)?;
    let absolute = match i {
        0 => return Err(bad()),
        i if i > 0 => i - 1,
        i => defined as i64 + i,
    };
    if absolute < 0 {
        return Err(Error::invalid(format!(
            "OBJ line {line}: relative vertex {i} reaches before the first vertex"
        )));
    }
    u32::try_from(absolute).map_err(|_| bad())
}

/// Lines without CR, joined where a line ends in `\` (OBJ continuation), with 1-based numbers.
fn logical_lines(bytes: &[u8]) -> impl Iterator<Item = (usize, Cow<'_, [u8]>)> + '_ {
    fn strip(l: &[u8]) -> &[u8] {
        l.strip_suffix(b"\r").unwrap_or(l)
    }
    let mut raw = bytes.split(|&b| b == b'\n').enumerate();
    std::iter::from_fn(move || {
        let (n, first) = raw.next()?;
        let mut line = Cow::Borrowed(strip(first));
        while line.last() == Some(&b'\\') {
            let joined = line.to_mut();
            joined.pop();
            match raw.next() {
                Some((_, next)) => joined.extend_from_slice(strip(next)),
                None => break,
            }
        }
        Some((n + 1, line))
    })
}

fn parse_f32(token: &[u8]) -> Option<f32> {
    std::str::from_utf8(token).ok()?.parse().ok()
}

fn lossy(token: &[u8]) -> String {
    String::from_utf8_lossy(token).into_owned()
}
