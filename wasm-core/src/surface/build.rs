//! Soup → surface: weld, drop degenerate and duplicate faces, compact vertices.

use super::adjacency::Csr;
use super::chunks::{chunked, try_chunked};
use super::tolerance::DEGENERATE_SINE;
use super::weld::Welder;
use super::SurfaceOptions;
use crate::error::{Error, Result};
use crate::load::TriangleSoup;
use crate::parallel::{self, touched, Beside};
use glam::DVec3;

/// Welded, compacted faces: only vertices used by kept faces, numbered in
/// order of first use (so an indexed mesh and its split copy number alike).
pub(crate) struct Faces {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    pub dropped: u32,
    /// The weld's copy of the points, done with: storage for the vertex normals
    /// (natively, memory the process already holds: a fresh 4 KiB page costs a
    /// fault of some microseconds at first touch).
    pub spare: Vec<DVec3>,
}

pub(crate) fn weld_and_clean(soup: &TriangleSoup, options: &SurfaceOptions) -> Result<Faces> {
    if soup.triangles.is_empty() {
        return Err(Error::invalid("the model has no triangles"));
    }
    reserve_memory(soup.triangles.len());
    let (count, faces) = (soup.positions.len(), soup.triangles.len());
    // The storage of the weld and of its faces, touched beside the first use and
    // the grid (natively; at most a point or a face per item).
    let storage = || Storage {
        welds: (touched(count, DVec3::ZERO), touched(count, 0)),
        kept: touched(faces, [0; 3]),
        lowest: touched(count + 1, 0),
    };
    let worth = parallel::worth_a_thread(faces);
    parallel::beside(worth, storage, |storage| weld(soup, options, storage))
}

/// `weld_and_clean` itself, its storage made `beside`.
fn weld(
    soup: &TriangleSoup,
    options: &SurfaceOptions,
    storage: Beside<'_, '_, Storage>,
) -> Result<Faces> {
    let count = soup.positions.len();
    let mut min = DVec3::INFINITY;
    let mut max = DVec3::NEG_INFINITY;
    let mut laps = super::phase::Laps::start();
    // The soup vertices in order of first use by a triangle: the order they weld in.
    // Checked, and boxed, at first use: the first bad corner is the one reported.
    let mut welded_id = vec![u32::MAX; count];
    let mut used: Vec<DVec3> = Vec::with_capacity(count);
    let mut used_ids: Vec<u32> = Vec::with_capacity(count);
    try_chunked(soup.triangles.len(), |range| {
        let first = range.start;
        let triangles = soup.triangles.get(range).unwrap_or_default();
        for (i, t) in triangles.iter().enumerate() {
            for &v in t {
                let Some(slot) = welded_id.get_mut(v as usize) else {
                    return Err(Error::invalid(format!(
                        "triangle {} uses vertex {v}, but there are only {count} vertices",
                        first + i
                    )));
                };
                if *slot != u32::MAX {
                    continue;
                }
                let p = soup.positions.get(v as usize).copied().unwrap_or_default();
                if !p.is_finite() {
                    return Err(Error::invalid(format!(
                        "vertex {v} has a non-finite position"
                    )));
                }
                *slot = 0;
                min = super::lower(min, p);
                max = super::upper(max, p);
                used.push(p);
                used_ids.push(v);
            }
        }
        Ok(())
    })?;
    laps.lap("first use");
    let diagonal = (max - min).length();
    let mut welder = Welder::new(&used, [min, max], options.weld_tolerance * diagonal);
    laps.lap("weld grid");
    let Storage {
        welds,
        mut kept,
        mut lowest,
    } = storage.join();
    welder.store_in(welds);
    match welder.packed() {
        true => weld_all::<true>(&mut welder, &used_ids, &mut welded_id),
        false => weld_all::<false>(&mut welder, &used_ids, &mut welded_id),
    }
    laps.lap("weld insert");
    let mut dropped = 0;
    // Kept faces by their lowest vertex, at `[v + 1]`, for `without_duplicates`.
    lowest.resize(welder.positions.len() + 1, 0);
    chunked(soup.triangles.len(), |range| {
        for t in soup.triangles.get(range).unwrap_or_default() {
            let ids = t.map(|v| welded_id.get(v as usize).copied().unwrap_or(0));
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
            if let Some(count) = lowest.get_mut(a.min(b).min(c) as usize + 1) {
                *count += 1;
            }
        }
    });
    laps.lap("weld faces");
    let before = kept.len();
    let mut kept = without_duplicates(kept, lowest);
    dropped += (before - kept.len()) as u32;
    if kept.is_empty() {
        return Err(Error::invalid("every triangle of the model has zero area"));
    }
    laps.lap("duplicates");
    if dropped == 0 {
        // Every face kept: the welded ids are already in order of first use.
        return Ok(Faces {
            positions: welder.positions,
            triangles: kept,
            dropped,
            spare: used,
        });
    }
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
        spare: used,
    })
}

/// What `weld_and_clean` fills, made beside it.
struct Storage {
    welds: (Vec<DVec3>, Vec<u32>),
    kept: Vec<[u32; 3]>,
    lowest: Vec<u32>,
}

/// Welds the used points in order, noting each one's welded id at its soup id.
fn weld_all<const PACKED: bool>(welder: &mut Welder, used_ids: &[u32], welded_id: &mut [u32]) {
    chunked(used_ids.len(), |range| {
        for i in range {
            let id = welder.insert_as::<PACKED>(i);
            if let Some(slot) = used_ids.get(i).and_then(|&v| welded_id.get_mut(v as usize)) {
                *slot = id;
            }
        }
    });
}

/// WASM memory a load of a model needs at its peak, per triangle, at least
/// (measured on large models: file, soup and surface together; 126 MiB for the
/// 1M-triangle organ, at the adjacency, grown without this reservation).
#[cfg(target_arch = "wasm32")]
const LOAD_BYTES_PER_TRIANGLE: usize = 136;

/// Grows WASM memory once for a whole load of `triangles`: to what its peak needs in
/// all, unless it holds that already. The block, freed at once, stays with the
/// allocator for the load's vectors. Else memory grows dozens of times, each grow
/// costing milliseconds in V8 (and a garbage collection for the external memory).
/// Native allocators need no such help.
pub(crate) fn reserve_memory(triangles: usize) {
    #[cfg(target_arch = "wasm32")]
    {
        let held = core::arch::wasm32::memory_size(0).saturating_mul(1 << 16);
        let bytes = triangles.saturating_mul(LOAD_BYTES_PER_TRIANGLE);
        if bytes > held {
            drop(std::hint::black_box(Vec::<u8>::with_capacity(bytes - held)));
        }
    }
    #[cfg(not(target_arch = "wasm32"))]
    let _ = triangles;
}

/// The triangles less any repeat of an earlier one (the same three vertices, either
/// winding): a duplicate adds nothing the walk can use and would make its edges
/// look non-manifold. Hash-free: a counting sort groups the faces by their lowest
/// vertex, and only each (small) group is compared by the other two. `offsets`
/// holds, at `[v + 1]`, how many of the triangles have `v` as their lowest vertex
/// (counted as the triangles were made).
fn without_duplicates(triangles: Vec<[u32; 3]>, offsets: Vec<u32>) -> Vec<[u32; 3]> {
    let vertices = offsets.len().saturating_sub(1);
    let sorted = |t: &[u32; 3]| {
        let mut k = *t;
        k.sort_unstable();
        k
    };
    // The two upper vertices of a face, packed: its key within its group.
    let key = |f: u32| {
        let [_, b, c] = sorted(triangles.get(f as usize).unwrap_or(&[0; 3]));
        (u64::from(b) << 32) | u64::from(c)
    };
    // Each group's faces, in face order (4 bytes a face: the keys are read again
    // from the faces, only for groups of two or more).
    let lowest = |f: usize| [triangles.get(f).map_or(u32::MAX, |t| sorted(t)[0])];
    let groups = Csr::counted(offsets, triangles.len(), lowest);
    let mut repeats = Vec::new();
    let mut large: Vec<(u64, u32)> = Vec::new();
    chunked(vertices, |range| {
        for v in range {
            match groups.row(v as u32) {
                [] | [_] => {}
                &[f, g] => {
                    if key(f) == key(g) {
                        repeats.push(g);
                    }
                }
                group => repeats_of(group, key, &mut large, &mut repeats),
            }
        }
    });
    if repeats.is_empty() {
        return triangles;
    }
    let mut repeated = vec![false; triangles.len()];
    for f in repeats {
        if let Some(r) = repeated.get_mut(f as usize) {
            *r = true;
        }
    }
    triangles
        .into_iter()
        .zip(repeated)
        .filter_map(|(t, r)| (!r).then_some(t))
        .collect()
}

/// The faces of a group (in face order) that repeat the key of an earlier one,
/// pushed to `repeats`. Small groups compare each face with the earlier ones;
/// larger ones sort (key, face) pairs in `scratch`.
fn repeats_of(
    group: &[u32],
    key: impl Fn(u32) -> u64,
    scratch: &mut Vec<(u64, u32)>,
    repeats: &mut Vec<u32>,
) {
    if group.len() <= 8 {
        let mut keys = [0u64; 8];
        for (j, &f) in group.iter().enumerate() {
            let k = key(f);
            if keys.get(..j).is_some_and(|earlier| earlier.contains(&k)) {
                repeats.push(f);
            }
            if let Some(slot) = keys.get_mut(j) {
                *slot = k;
            }
        }
        return;
    }
    scratch.clear();
    scratch.extend(group.iter().map(|&f| (key(f), f)));
    // By key, then face: the first of each key is the earliest face.
    scratch.sort_unstable();
    for pair in scratch.windows(2) {
        if let &[(k0, _), (k1, later)] = pair {
            if k0 == k1 {
                repeats.push(later);
            }
        }
    }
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
