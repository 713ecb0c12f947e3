//! Soup → surface: weld, drop degenerate and duplicate faces, compact vertices.

use super::tolerance::DEGENERATE_SINE;
use super::weld::Welder;
use super::SurfaceOptions;
use crate::error::{Error, Result};
use crate::load::TriangleSoup;
use glam::DVec3;

/// Welded, compacted faces: only vertices used by kept faces, numbered in
/// order of first use (so an indexed mesh and its split copy number alike).
pub(crate) struct Faces {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    pub dropped: u32,
}

pub(crate) fn weld_and_clean(soup: &TriangleSoup, options: &SurfaceOptions) -> Result<Faces> {
    if soup.triangles.is_empty() {
        return Err(Error::invalid("the model has no triangles"));
    }
    let count = soup.positions.len();
    let mut min = DVec3::INFINITY;
    let mut max = DVec3::NEG_INFINITY;
    for (f, t) in soup.triangles.iter().enumerate() {
        for &v in t {
            let Some(p) = soup.positions.get(v as usize) else {
                return Err(Error::invalid(format!(
                    "triangle {f} uses vertex {v}, but there are only {count} vertices"
                )));
            };
            let p = *p;
            if !p.is_finite() {
                return Err(Error::invalid(format!(
                    "vertex {v} has a non-finite position"
                )));
            }
            min = min.min(p);
            max = max.max(p);
        }
    }
    let mut laps = super::phase::Laps::start();
    let diagonal = (max - min).length();
    let mut welder = Welder::new(min, options.weld_tolerance * diagonal, count);
    let mut welded_id = vec![u32::MAX; count];
    let mut kept = Vec::with_capacity(soup.triangles.len());
    let mut dropped = 0;
    for t in &soup.triangles {
        let ids = t.map(|v| {
            let mut spare = u32::MAX;
            let slot = welded_id.get_mut(v as usize).unwrap_or(&mut spare);
            if *slot == u32::MAX {
                let p = soup.positions.get(v as usize).copied().unwrap_or_default();
                *slot = welder.insert(p);
            }
            *slot
        });
        let corners = ids.map(|v| {
            welder
                .positions
                .get(v as usize)
                .copied()
                .unwrap_or(DVec3::ZERO)
        });
        let [a, b, c] = ids;
        if is_degenerate(corners) || a == b || b == c || c == a {
            dropped += 1;
            continue;
        }
        kept.push(ids);
    }
    laps.lap("weld");
    let before = kept.len();
    let mut kept = without_duplicates(kept);
    dropped += (before - kept.len()) as u32;
    if kept.is_empty() {
        return Err(Error::invalid("every triangle of the model has zero area"));
    }
    laps.lap("duplicates");
    // Compact: keep only vertices that kept faces use.
    let mut new_id = vec![u32::MAX; welder.positions.len()];
    let mut positions = Vec::new();
    for t in kept.iter_mut() {
        for v in t.iter_mut() {
            let Some(slot) = new_id.get_mut(*v as usize) else {
                continue;
            };
            if *slot == u32::MAX {
                *slot = positions.len() as u32;
                positions.push(
                    welder
                        .positions
                        .get(*v as usize)
                        .copied()
                        .unwrap_or_default(),
                );
            }
            *v = *slot;
        }
    }
    Ok(Faces {
        positions,
        triangles: kept,
        dropped,
    })
}

/// The triangles less any repeat of an earlier one (the same three vertices, either
/// winding): a duplicate adds nothing the walk can use and would make its edges
/// look non-manifold. Sorting packed keys, not hashing: one pass of a sort.
fn without_duplicates(triangles: Vec<[u32; 3]>) -> Vec<[u32; 3]> {
    let mut keys: Vec<u128> = triangles
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let mut k = *t;
            k.sort_unstable();
            let [a, b, c] = k.map(u128::from);
            (a << 96) | (b << 64) | (c << 32) | i as u128
        })
        .collect();
    keys.sort_unstable();
    let mut keep = vec![false; triangles.len()];
    let mut previous = None;
    for key in keys {
        let vertices = key >> 32;
        if previous != Some(vertices) {
            // The first of a run has the smallest index: the earliest copy stays.
            if let Some(k) = keep.get_mut((key & 0xFFFF_FFFF) as usize) {
                *k = true;
            }
            previous = Some(vertices);
        }
    }
    triangles
        .into_iter()
        .zip(keep)
        .filter_map(|(t, k)| k.then_some(t))
        .collect()
}

fn is_degenerate([a, b, c]: [DVec3; 3]) -> bool {
    let longest = (b - a)
        .length_squared()
        .max((c - b).length_squared())
        .max((a - c).length_squared());
    let twice_area = (b - a).cross(c - a).length();
    // NaN counts as degenerate.
    twice_area.is_nan() || twice_area <= DEGENERATE_SINE * longest
}
