//! Welding vertices by position: seams of exported models (UV/normal splits,
//! flat shading) duplicate vertices, and without welding the droplet would
//! stop at every seam.
//!
//! Greedy, in the order the points are given: each joins the nearest earlier
//! welded vertex within the tolerance (ties to the earlier), or becomes one. The
//! candidates come from a grid of cells `CELL_TOLERANCES` tolerances wide: a
//! point's partners lie in the cells its tolerance box touches (one in most
//! cases, at most two per axis). The occupied cells are found by sorting the
//! points' packed cell keys once (radix sort: sequential passes, not a hash
//! lookup per point); a hash map remains for exact welding and for grids too
//! large to pack.

use super::fasthash::FastMap;
use super::radix;
use glam::DVec3;

/// Grid cell of a point; `as` saturates, so huge ratios are safe.
type Cell = [i64; 3];

/// A cell as a hash key: its three words, hashed without a length prefix.
#[derive(PartialEq, Eq)]
struct Key(Cell);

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
    cell_size: f64,
    cells: Cells,
    /// Chains each welded vertex to the earlier one of its cell (flat lists
    /// instead of a vector per cell).
    next: Vec<u32>,
    /// Representative position of each welded vertex (its first occurrence).
    pub(crate) positions: Vec<DVec3>,
}

impl<'a> Welder<'a> {
    /// Welds `points` (finite, none below `origin`), inserted in their order by
    /// `insert`. `tolerance` ≤ 0 (or NaN) welds only identical positions.
    pub(crate) fn new(points: &'a [DVec3], origin: DVec3, tolerance: f64) -> Self {
        let tolerance = if tolerance > 0.0 && tolerance.is_finite() {
            tolerance
        } else {
            0.0
        };
        let mut welder = Self {
            points,
            origin,
            tolerance,
            cell_size: tolerance * CELL_TOLERANCES,
            cells: Cells::Hashed(FastMap::default()),
            next: Vec::with_capacity(points.len()),
            positions: Vec::with_capacity(points.len()),
        };
        welder.cells = match welder.packed_cells() {
            Some(cells) => cells,
            None => Cells::Hashed(FastMap::with_capacity_and_hasher(
                points.len(),
                Default::default(),
            )),
        };
        welder
    }

    /// The packed grid, when there is a tolerance and every cell a point's
    /// tolerance box can touch packs into `AXIS_BITS` per axis.
    fn packed_cells(&self) -> Option<Cells> {
        if self.tolerance == 0.0 {
            return None;
        }
        // As few bits per axis as the occupied cells need: fewer radix passes.
        let largest = self
            .points
            .iter()
            .fold(0, |m, &p| self.cell(p).iter().fold(m, |m, &c| m.max(c)));
        let width = (64 - largest.max(1).unsigned_abs().leading_zeros()).min(AXIS_BITS);
        let mut pairs = Vec::with_capacity(self.points.len());
        for (i, &p) in self.points.iter().enumerate() {
            pairs.push((pack(self.cell(p), width)?, i as u32));
        }
        radix::sort_by_key(&mut pairs, 3 * width);
        let mut keys: Vec<u64> = Vec::new();
        let mut rank = vec![0u32; self.points.len()];
        for &(key, i) in &pairs {
            if keys.last() != Some(&key) {
                keys.push(key);
            }
            if let Some(r) = rank.get_mut(i as usize) {
                *r = keys.len() as u32 - 1;
            }
        }
        let heads = vec![END; keys.len()];
        Some(Cells::Packed {
            keys,
            rank,
            heads,
            width,
        })
    }

    /// The welded id of point `i`: an existing vertex within the tolerance, or a new one.
    pub(crate) fn insert(&mut self, i: usize) -> u32 {
        let p = self.points.get(i).copied().unwrap_or_default();
        if let Some(found) = self.find(p, i) {
            return found;
        }
        let id = self.positions.len() as u32;
        self.positions.push(p);
        let cell = self.cell(p);
        let head = match &mut self.cells {
            Cells::Packed { rank, heads, .. } => rank
                .get(i)
                .and_then(|&r| heads.get_mut(r as usize))
                .map(|h| std::mem::replace(h, id)),
            Cells::Hashed(map) => Some(std::mem::replace(map.entry(Key(cell)).or_insert(END), id)),
        };
        self.next.push(head.unwrap_or(END));
        id
    }

    fn cell(&self, p: DVec3) -> Cell {
        if self.tolerance == 0.0 {
            // Exact mode: the cell is the position itself (bit pattern).
            return [
                p.x.to_bits() as i64,
                p.y.to_bits() as i64,
                p.z.to_bits() as i64,
            ];
        }
        let q = (p - self.origin) / self.cell_size;
        [q.x.floor() as i64, q.y.floor() as i64, q.z.floor() as i64]
    }

    /// The most recent vertex of a cell (`own`: the cell of point `i`).
    fn head(&self, cell: Cell, own: Option<usize>) -> u32 {
        match &self.cells {
            Cells::Packed {
                keys,
                rank,
                heads,
                width,
            } => {
                let r = match own {
                    Some(i) => rank.get(i).map(|&r| r as usize),
                    None => pack(cell, *width).and_then(|key| keys.binary_search(&key).ok()),
                };
                r.and_then(|r| heads.get(r)).copied().unwrap_or(END)
            }
            Cells::Hashed(map) => map.get(&Key(cell)).copied().unwrap_or(END),
        }
    }

    /// The vertices of one cell, most recent first.
    fn chain(&self, cell: Cell, own: Option<usize>) -> impl Iterator<Item = u32> + '_ {
        let mut at = self.head(cell, own);
        std::iter::from_fn(move || {
            let id = at;
            (id != END).then(|| {
                at = self.next.get(id as usize).copied().unwrap_or(END);
                id
            })
        })
    }

    fn find(&self, p: DVec3, i: usize) -> Option<u32> {
        let own = self.cell(p);
        if self.tolerance == 0.0 {
            // The earliest vertex at exactly this position (the chain's last).
            return self.chain(own, Some(i)).last();
        }
        let [lo, hi] = [-self.tolerance, self.tolerance].map(|d| self.cell(p + DVec3::splat(d)));
        let limit = self.tolerance * self.tolerance;
        let mut best: Option<(f64, u32)> = None;
        // Two cells per axis at most (a third only if rounding misplaces a bound).
        let upto = |axis: usize| {
            let (l, h) = (super::corner(lo, axis), super::corner(hi, axis));
            l..=h.min(l.saturating_add(2))
        };
        for x in upto(0) {
            for y in upto(1) {
                for z in upto(2) {
                    let cell = [x, y, z];
                    let mine = (cell == own).then_some(i);
                    for id in self.chain(cell, mine) {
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
                    }
                }
            }
        }
        best.map(|(_, id)| id)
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
