//! Soup → surface: weld, drop degenerate and duplicate faces, compact vertices.

use super::chunks::{chunked, try_chunked};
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
    try_chunked(soup.triangles.len(), |range| {
        let first = range.start;
        for (i, t) in soup
            .triangles
            .get(range)
            .unwrap_or_default()
            .iter()
            .enumerate()
        {
            for &v in t {
                let Some(p) = soup.positions.get(v as usize) else {
                    return Err(Error::invalid(format!(
                        "triangle {} uses vertex {v}, but there are only {count} vertices",
                        first + i
                    )));
                };
                let p = *p;
                if !p.is_finite() {
                    return Err(Error::invalid(format!(
                        "vertex {v} has a non-finite position"
                    )));
                }
                min = super::lower(min, p);
                max = super::upper(max, p);
            }
        }
        Ok(())
    })?;
    let mut laps = super::phase::Laps::start();
    let diagonal = (max - min).length();
    let mut welder = Welder::new(min, options.weld_tolerance * diagonal, count);
    let mut welded_id = vec![u32::MAX; count];
    let mut kept = Vec::with_capacity(soup.triangles.len());
    let mut dropped = 0;
    chunked(soup.triangles.len(), |range| {
        for t in soup.triangles.get(range).unwrap_or_default() {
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
    });
    laps.lap("weld");
    let before = kept.len();
    let mut kept = without_duplicates(kept, welder.positions.len());
    dropped += (before - kept.len()) as u32;
    if kept.is_empty() {
        return Err(Error::invalid("every triangle of the model has zero area"));
    }
    laps.lap("duplicates");
    // Compact: keep only vertices that kept faces use.
    let mut new_id = vec![u32::MAX; welder.positions.len()];
    let mut positions = Vec::with_capacity(welder.positions.len());
    chunked(kept.len(), |range| {
        for t in kept.get_mut(range).unwrap_or_default() {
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
    });
    Ok(Faces {
        positions,
        triangles: kept,
        dropped,
    })
}

/// The triangles less any repeat of an earlier one (the same three vertices, either
/// winding): a duplicate adds nothing the walk can use and would make its edges
/// look non-manifold. Sorting packed keys, not hashing: a 64-bit key when the ids
/// fit 21 bits each (2M vertices), else 128 bits.
fn without_duplicates(triangles: Vec<[u32; 3]>, vertices: usize) -> Vec<[u32; 3]> {
    let sorted = |t: &[u32; 3]| {
        let mut k = *t;
        k.sort_unstable();
        k
    };
    if vertices <= 1 << 21 {
        remove_repeats(triangles, |t| {
            let [a, b, c] = sorted(t).map(u64::from);
            (a << 42) | (b << 21) | c
        })
    } else {
        remove_repeats(triangles, |t| {
            let [a, b, c] = sorted(t).map(u128::from);
            (a << 64) | (b << 32) | c
        })
    }
}

/// Keeps the first triangle of each key. Sorts the keys once to find those that
/// repeat (usually none: then nothing else is done).
fn remove_repeats<K: Ord + Copy>(
    triangles: Vec<[u32; 3]>,
    key: impl Fn(&[u32; 3]) -> K,
) -> Vec<[u32; 3]> {
    let mut keys: Vec<K> = triangles.iter().map(&key).collect();
    keys.sort_unstable();
    let mut repeated: Vec<K> = keys
        .windows(2)
        .filter_map(|w| match *w {
            [a, b] if a == b => Some(a),
            _ => None,
        })
        .collect();
    if repeated.is_empty() {
        return triangles;
    }
    repeated.dedup();
    let mut taken = vec![false; repeated.len()];
    triangles
        .into_iter()
        .filter(|t| match repeated.binary_search(&key(t)) {
            Ok(i) => taken
                .get_mut(i)
                .is_some_and(|seen| !std::mem::replace(seen, true)),
            Err(_) => true,
        })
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
