//! STL reader: binary (80-byte header, u32 count, 50 bytes a facet) and ASCII.
//!
//! Written by hand rather than with stl_io: real binary headers often start with
//! "solid" or "COLOR=", and ASCII files vary in case and layout more than stl_io allows.

use super::{LoadStats, TriangleSoup};
use crate::error::{Error, Result};
use glam::Vec3;
use std::collections::HashMap;

const HEADER: usize = 84;
const FACET: usize = 50;

/// The size a binary STL with this header's triangle count must have.
pub(super) fn binary_size(bytes: &[u8]) -> Option<u64> {
    let count = u32_at(bytes, 80)?;
    Some(HEADER as u64 + FACET as u64 * u64::from(count))
}

pub(super) fn load(bytes: &[u8]) -> Result<TriangleSoup> {
    if binary_size(bytes) == Some(bytes.len() as u64) {
        load_binary(bytes)
    } else {
        load_ascii(bytes)
    }
}

fn load_binary(bytes: &[u8]) -> Result<TriangleSoup> {
    let body = bytes.get(HEADER..).unwrap_or_default();
    let mut soup = Soup::default();
    for facet in body.chunks_exact(FACET) {
        // Skip the 12-byte normal; the 2 attribute bytes at the end are ignored too.
        let corners = [12, 24, 36].map(|at| vec3_at(facet, at).unwrap_or(Vec3::NAN));
        soup.push(corners);
    }
    Ok(soup.finish())
}

fn load_ascii(bytes: &[u8]) -> Result<TriangleSoup> {
    let mut soup = Soup::default();
    let mut facet: Vec<Vec3> = Vec::new();
    let mut facet_line = 0;
    for (n, line) in bytes.split(|&b| b == b'\n').enumerate() {
        let line_no = n + 1;
        let mut tokens = line
            .split(|b| b.is_ascii_whitespace())
            .filter(|t| !t.is_empty());
        let Some(keyword) = tokens.next() else {
            continue;
        };
        let keyword = keyword.to_ascii_lowercase();
        match keyword.as_slice() {
            b"vertex" => {
                let mut xyz = [0.0f32; 3];
                for c in &mut xyz {
                    *c = tokens.next().and_then(parse_f32).ok_or_else(|| {
                        Error::format(format!(
                            "ASCII STL line {line_no}: expected three numbers after \"vertex\""
                        ))
                    })?;
                }
                if facet.is_empty() {
                    facet_line = line_no;
                }
                facet.push(Vec3::from_array(xyz));
            }
            b"facet" | b"endloop" | b"endfacet" | b"endsolid" | b"solid" => {
                flush(&mut soup, &mut facet, facet_line)?;
            }
            _ => {}
        }
    }
    if !facet.is_empty() {
        return Err(Error::format(format!(
            "ASCII STL ends inside the facet that starts on line {facet_line} (is the file truncated?)"
        )));
    }
    Ok(soup.finish())
}

/// Ends a facet: three corners make a triangle, more are fanned (some exporters write quads).
fn flush(soup: &mut Soup, facet: &mut Vec<Vec3>, line: usize) -> Result<()> {
    match facet.as_slice() {
        [] => {}
        [first, rest @ ..] if rest.len() >= 2 => {
            for pair in rest.windows(2) {
                if let [b, c] = pair {
                    soup.push([*first, *b, *c]);
                }
            }
        }
        short => {
            return Err(Error::format(format!(
                "ASCII STL facet starting on line {line} has only {} vertices",
                short.len()
            )))
        }
    }
    facet.clear();
    Ok(())
}

/// Collects triangles, sharing bit-identical corners (real welding happens later).
#[derive(Default)]
struct Soup {
    positions: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    index: HashMap<[u32; 3], u32>,
}

impl Soup {
    fn push(&mut self, corners: [Vec3; 3]) {
        let tri = corners.map(|p| {
            let next = self.positions.len() as u32;
            let i = *self
                .index
                .entry(p.to_array().map(f32::to_bits))
                .or_insert(next);
            if i == next {
                self.positions.push(p);
            }
            i
        });
        self.triangles.push(tri);
    }

    fn finish(self) -> TriangleSoup {
        TriangleSoup {
            positions: self.positions,
            triangles: self.triangles,
            stats: LoadStats {
                primitives: 1,
                skipped_primitives: 0,
            },
        }
    }
}

fn parse_f32(token: &[u8]) -> Option<f32> {
    std::str::from_utf8(token).ok()?.parse().ok()
}

fn u32_at(bytes: &[u8], at: usize) -> Option<u32> {
    let b: [u8; 4] = bytes.get(at..at + 4)?.try_into().ok()?;
    Some(u32::from_le_bytes(b))
}

fn vec3_at(bytes: &[u8], at: usize) -> Option<Vec3> {
    let f = |k: usize| u32_at(bytes, at + 4 * k).map(f32::from_bits);
    Some(Vec3::new(f(0)?, f(1)?, f(2)?))
}
