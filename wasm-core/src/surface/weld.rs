//! Welding vertices by position: seams of exported models (UV/normal splits,
//! flat shading) duplicate vertices, and without welding the droplet would
//! stop at every seam.
//!
//! Greedy, in the order the points are given: each joins the nearest earlier
//! welded vertex within the tolerance (ties to the earlier), or becomes one. The
//! candidates come from a grid of cells at least `CELL_TOLERANCES` tolerances
//! wide (2^11 across the model when that is wider and the points do not crowd):
//! a point's partners lie in the cells its tolerance box touches (one in most
//! cases, at most two per axis). The occupied cells are found by sorting the
//! points' packed cell keys once (radix sort: sequential passes, not a hash
//! lookup per point); a hash map remains for exact welding and for grids too
//! large to pack.

use super::chunks::chunked;
use super::fasthash::FastMap;
use super::radix;
use glam::DVec3;

/// Grid cell of a point; `as` saturates, so huge ratios are safe.
type Cell = [i64; 3];

/// Cells compared word by word: `==` on arrays is a `bcmp` call in WASM, a byte loop.
fn same([a0, a1, a2]: Cell, [b0, b1, b2]: Cell) -> bool {
    a0 == b0 && a1 == b1 && a2 == b2
}

/// A cell as a hash key: its three words, hashed without a length prefix.
struct Key(Cell);

impl PartialEq for Key {
    fn eq(&self, other: &Self) -> bool {
        same(self.0, other.0)
    }
}

impl Eq for Key {}

impl std::hash::Hash for Key {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        let [x, y, z] = self.0;
        state.write_i64(x);
        state.write_i64(y);
        state.write_i64(z);
    }
}

/// Wide cells: a point's tolerance box stays inside its own cell on every axis
/// for (30/32)³ ≈ 82% of points. The result does not depend on the width.
const CELL_TOLERANCES: f64 = 32.0;

/// Bits per axis of the coarse grid tried first: three radix passes of 11 bits.
/// Its cells are still at least `CELL_TOLERANCES` wide (else the fine grid is used).
const COARSE_BITS: u32 = 11;

/// The coarse grid is used unless its cells' squared point counts sum past this
/// many per point (a model whose points cluster in a few coarse cells).
const CROWDING: u64 = 16;

/// Bits per axis of a packed cell key, at most.
const AXIS_BITS: u32 = 21;

/// Marks the end of a cell's chain of vertices.
const END: u32 = u32::MAX;

/// Where each cell's most recent welded vertex is found.
enum Cells {
    /// Sorted packed keys of the occupied cells, each point's cell rank, and the
    /// head of each rank's chain.
    Packed {
        keys: Vec<u64>,
        rank: Vec<u32>,
        heads: Vec<u32>,
        width: u32,
    },
    Hashed(FastMap<Key, u32>),
}

pub(crate) struct Welder<'a> {
    points: &'a [DVec3],
    origin: DVec3,
    tolerance: f64,
    /// Cells per unit length: a multiplication per axis, not a division.
    inverse: f64,
    cells: Cells,
    /// Chains each welded vertex to the earlier one of its cell (flat lists
    /// instead of a vector per cell).
    next: Vec<u32>,
    /// Representative position of each welded vertex (its first occurrence).
    pub(crate) positions: Vec<DVec3>,
}

impl<'a> Welder<'a> {
    /// Welds `points` (finite, inside the box from `origin` to `top`), inserted in
    /// their order by `insert`. `tolerance` ≤ 0 (or NaN) welds only identical positions.
    pub(crate) fn new(points: &'a [DVec3], [origin, top]: [DVec3; 2], tolerance: f64) -> Self {
        let tolerance = if tolerance > 0.0 && tolerance.is_finite() {
            tolerance
        } else {
            0.0
        };
        let fine = 1.0 / (tolerance * CELL_TOLERANCES);
        let mut welder = Self {
            points,
            origin,
            tolerance,
            inverse: fine,
            cells: Cells::Hashed(FastMap::default()),
            // Storage from `store_in`, or grown as points weld.
            next: Vec::new(),
            positions: Vec::new(),
        };
        // Coarse cells first (fewer radix passes, fewer points near a cell's side),
        // unless they crowd: then the fine ones, and the hash map past those.
        let extent = top - origin;
        let largest = extent.x.max(extent.y).max(extent.z);
        let coarse = f64::from((1u32 << COARSE_BITS) - 1) / largest;
        let mut cells = None;
        if tolerance > 0.0 && coarse < fine {
            welder.inverse = coarse;
            cells = welder.packed_cells(top, true);
        }
        if cells.is_none() {
            welder.inverse = fine;
            cells = welder.packed_cells(top, false);
        }
        welder.cells = match cells {
            Some(cells) => cells,
            None => Cells::Hashed(FastMap::with_capacity_and_hasher(
                points.len(),
                Default::default(),
            )),
        };
        welder
    }

    /// The packed grid, when there is a tolerance and every cell a point's
    /// tolerance box can touch packs into `AXIS_BITS` per axis. `guarded`: none
    /// too, when the cells crowd (the weld's work grows with the square of a
    /// cell's points).
    fn packed_cells(&self, top: DVec3, guarded: bool) -> Option<Cells> {
        if self.tolerance == 0.0 {
            return None;
        }
        // As few bits per axis as the occupied cells need: fewer radix passes.
        // Cells grow with the coordinates, so the box's top corner has the largest.
        let largest = self.cell(top).into_iter().fold(0, i64::max);
        let width = (64 - largest.max(1).unsigned_abs().leading_zeros()).min(AXIS_BITS);
        // Each point's key and index in one word where they fit (half the bytes
        // for the sort to move), else as a pair.
        let index_bits = 64 - (self.points.len() as u64).leading_zeros();
        let ranked = if 3 * width + index_bits <= 64 {
            let mask = (1u64 << index_bits) - 1;
            let mut words = self.keys(width, |key, i| (key << index_bits) | i as u64)?;
            radix::sort_by(&mut words, |w| w >> index_bits, 3 * width);
            self.ranks(&words, |w| (w >> index_bits, (w & mask) as usize))
        } else {
            let mut pairs = self.keys(width, |key, i| (key, i as u32))?;
            radix::sort_by(&mut pairs, |p| p.0, 3 * width);
            self.ranks(&pairs, |(key, i)| (key, i as usize))
        };
        let (keys, rank, crowding) = ranked;
        if guarded && crowding > CROWDING * self.points.len() as u64 {
            return None;
        }
        let heads = vec![END; keys.len()];
        Some(Cells::Packed {
            keys,
            rank,
            heads,
            width,
        })
    }

    /// Every point's packed cell key, made into an item with its index by `item`;
    /// `None` when one does not pack.
    fn keys<T>(&self, width: u32, item: impl Fn(u64, usize) -> T) -> Option<Vec<T>> {
        let mut items = Vec::with_capacity(self.points.len());
        let mut packs = true;
        chunked(self.points.len(), |range| {
            let first = range.start;
            let points = self.points.get(range).unwrap_or_default();
            for (i, &p) in points.iter().enumerate() {
                match pack(self.cell(p), width) {
                    Some(key) => items.push(item(key, first + i)),
                    None => packs = false,
                }
            }
        });
        packs.then_some(items)
    }

    /// From items sorted by cell (`split` gives an item's key and point): the
    /// distinct keys, each point's rank among them, and the sum over cells of
    /// (points in the cell)², counted as each point joins its run.
    fn ranks<T: Copy>(
        &self,
        sorted: &[T],
        split: impl Fn(T) -> (u64, usize),
    ) -> (Vec<u64>, Vec<u32>, u64) {
        // At most a key per point: reserved once (untouched capacity costs nothing).
        let mut keys: Vec<u64> = Vec::with_capacity(sorted.len());
        let mut rank = vec![0u32; self.points.len()];
        let (mut run, mut crowding) = (0u64, 0u64);
        // The current key and its rank, kept in locals rather than read back from `keys`.
        let (mut last, mut current) = (None, 0u32);
        chunked(sorted.len(), |range| {
            for &item in sorted.get(range).unwrap_or_default() {
                let (key, i) = split(item);
                if last != Some(key) {
                    current = keys.len() as u32;
                    keys.push(key);
                    last = Some(key);
                    run = 0;
                }
                crowding += 2 * run + 1;
                run += 1;
                if let Some(r) = rank.get_mut(i) {
                    *r = current;
                }
            }
        });
        (keys, rank, crowding)
    }

    /// Welds into `positions` and `next` (empty, before the first insert): room for
    /// every point spares the inserts' growth, pages touched in advance their faults.
    pub(crate) fn store_in(&mut self, (positions, next): (Vec<DVec3>, Vec<u32>)) {
        if self.positions.is_empty() && positions.is_empty() && next.is_empty() {
            (self.positions, self.next) = (positions, next);
        }
    }

    /// The cells are the packed grid: `insert_as::<true>` is the insert to use.
    pub(crate) fn packed(&self) -> bool {
        matches!(self.cells, Cells::Packed { .. })
    }

    /// `insert_as` for whichever cells there are.
    #[cfg(test)]
    pub(crate) fn insert(&mut self, i: usize) -> u32 {
        match self.packed() {
            true => self.insert_as::<true>(i),
            false => self.insert_as::<false>(i),
        }
    }

    /// The welded id of point `i`: an existing vertex within the tolerance, or a new
    /// one. `PACKED` says which cells there are (`packed`): the insert loop for the
    /// packed grid then holds no hash-map code, so V8 optimizes it sooner (a large
    /// function runs longer in baseline code while it compiles).
    // Inlined into the insert loop: in WASM a call per point and cell shows in profiles.
    #[inline(always)]
    pub(crate) fn insert_as<const PACKED: bool>(&mut self, i: usize) -> u32 {
        let p = self.points.get(i).copied().unwrap_or_default();
        if let Some(found) = self.find::<PACKED>(p, i) {
            return found;
        }
        let id = self.positions.len() as u32;
        self.positions.push(p);
        let head = match &mut self.cells {
            Cells::Packed { rank, heads, .. } if PACKED => rank
                .get(i)
                .and_then(|&r| heads.get_mut(r as usize))
                .map(|h| std::mem::replace(h, id)),
            Cells::Hashed(map) if !PACKED => {
                let cell = Self::cell_of(self.tolerance, self.origin, self.inverse, p);
                Some(std::mem::replace(map.entry(Key(cell)).or_insert(END), id))
            }
            _ => None,
        };
        self.next.push(head.unwrap_or(END));
        id
    }

    #[inline(always)]
    fn cell(&self, p: DVec3) -> Cell {
        Self::cell_of(self.tolerance, self.origin, self.inverse, p)
    }

    fn cell_of(tolerance: f64, origin: DVec3, inverse: f64, p: DVec3) -> Cell {
        if tolerance == 0.0 {
            // Exact mode: the cell is the position itself (bit pattern).
            return [
                p.x.to_bits() as i64,
                p.y.to_bits() as i64,
                p.z.to_bits() as i64,
            ];
        }
        let q = (p - origin) * inverse;
        [floor(q.x), floor(q.y), floor(q.z)]
    }

    /// The most recent vertex of a cell: `own` when it is the cell of point `i`,
    /// else a neighbour of that cell (searched for near point `i`'s own rank).
    #[inline(always)]
    fn head<const PACKED: bool>(&self, cell: Cell, i: usize, own: bool) -> u32 {
        match &self.cells {
            Cells::Packed {
                keys,
                rank,
                heads,
                width,
            } if PACKED => {
                let from = rank.get(i).map(|&r| r as usize);
                let r = match own {
                    true => from,
                    false => pack(cell, *width).and_then(|key| rank_near(keys, from?, key)),
                };
                r.and_then(|r| heads.get(r)).copied().unwrap_or(END)
            }
            Cells::Hashed(map) if !PACKED => map.get(&Key(cell)).copied().unwrap_or(END),
            _ => END,
        }
    }

    /// The vertices of one cell, most recent first.
    #[inline(always)]
    fn chain<const PACKED: bool>(
        &self,
        cell: Cell,
        i: usize,
        own: bool,
    ) -> impl Iterator<Item = u32> + '_ {
        let mut at = self.head::<PACKED>(cell, i, own);
        std::iter::from_fn(move || {
            let id = at;
            (id != END).then(|| {
                at = self.next.get(id as usize).copied().unwrap_or(END);
                id
            })
        })
    }

    #[inline(always)]
    fn find<const PACKED: bool>(&self, p: DVec3, i: usize) -> Option<u32> {
        if self.tolerance == 0.0 {
            // The earliest vertex at exactly this position (the chain's last).
            return self.chain::<PACKED>(self.cell(p), i, true).last();
        }
        let [lo, hi] = [-self.tolerance, self.tolerance].map(|d| self.cell(p + DVec3::splat(d)));
        let limit = self.tolerance * self.tolerance;
        let mut best: Option<(f64, u32)> = None;
        let mut consider = |id: u32| {
            let q = self
                .positions
                .get(id as usize)
                .copied()
                .unwrap_or(DVec3::NAN);
            let d = p.distance_squared(q);
            // Ties go to the earlier vertex, as a scan in id order would.
            let better = best.is_none_or(|(bd, bid)| d < bd || (d == bd && id < bid));
            if d <= limit && better {
                best = Some((d, id));
            }
        };
        if same(lo, hi) {
            // The tolerance box lies in the point's own cell (most points): between
            // its corners' cells, the point's is that one too (no floors for it).
            self.chain::<PACKED>(lo, i, true).for_each(&mut consider);
            return best.map(|(_, id)| id);
        }
        let own = self.cell(p);
        // Two cells per axis at most (a third only if rounding misplaces a bound).
        let upto = |axis: usize| {
            let (l, h) = (super::corner(lo, axis), super::corner(hi, axis));
            l..=h.min(l.saturating_add(2))
        };
        for x in upto(0) {
            for y in upto(1) {
                for z in upto(2) {
                    let cell = [x, y, z];
                    self.chain::<PACKED>(cell, i, same(cell, own))
                        .for_each(&mut consider);
                }
            }
        }
        best.map(|(_, id)| id)
    }
}

/// Where `key` is in the sorted `keys`, searched outward from rank `from`: a
/// neighbouring cell's key is usually close to its own (a galloping search, not
/// a binary search over all the cells with its cache misses).
fn rank_near(keys: &[u64], from: usize, key: u64) -> Option<usize> {
    let here = *keys.get(from)?;
    if key == here {
        return Some(from);
    }
    let (lo, hi) = if key > here {
        let mut step = 1;
        while keys.get(from + step).is_some_and(|&k| k < key) {
            step *= 2;
        }
        (from + step / 2 + 1, (from + step + 1).min(keys.len()))
    } else {
        let mut step = 1;
        while from >= step && keys.get(from - step).is_some_and(|&k| k > key) {
            step *= 2;
        }
        (from.saturating_sub(step), from - step / 2)
    };
    let found = keys.get(lo..hi)?.binary_search(&key).ok()?;
    Some(lo + found)
}

/// `x.floor() as i64` (saturating, NaN → 0) without a libm call: `floor` is one
/// on x86-64 without SSE4.1, and the weld takes a dozen per point.
fn floor(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x {
        t.saturating_sub(1)
    } else {
        t
    }
}

/// A cell as `width` bits per axis, or `None` outside that range.
fn pack(cell: Cell, width: u32) -> Option<u64> {
    let mut key = 0u64;
    for c in cell {
        if !(0..1 << width).contains(&c) {
            return None;
        }
        key = (key << width) | c as u64;
    }
    Some(key)
}

#[cfg(test)]
mod tests;
