//! Welding vertices by position: seams of exported models (UV/normal splits,
//! flat shading) duplicate vertices, and without welding the droplet would
//! stop at every seam. A hash grid keeps it O(n).

use super::fasthash::FastMap;
use glam::DVec3;

/// Grid cell of a point. Cells are `CELL_TOLERANCES` tolerances wide, so the
/// weld partners of a point lie in the one or two cells per axis that its
/// tolerance interval touches (about two cells in all, not 27). `as` saturates,
/// so huge ratios are safe.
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

const CELL_TOLERANCES: f64 = 8.0;

/// Marks the end of a cell's chain of vertices.
const END: u32 = u32::MAX;

pub(crate) struct Welder {
    origin: DVec3,
    tolerance: f64,
    cell_size: f64,
    /// Each cell's most recent vertex; `next` chains to the earlier ones (flat
    /// lists instead of a vector per cell).
    heads: FastMap<Key, u32>,
    next: Vec<u32>,
    /// Representative position of each welded vertex (its first occurrence).
    pub(crate) positions: Vec<DVec3>,
}

impl Welder {
    /// `tolerance` ≤ 0 (or NaN) welds only identical positions. `capacity`: the
    /// expected number of vertices.
    pub(crate) fn new(origin: DVec3, tolerance: f64, capacity: usize) -> Self {
        let tolerance = if tolerance > 0.0 && tolerance.is_finite() {
            tolerance
        } else {
            0.0
        };
        Self {
            origin,
            tolerance,
            cell_size: tolerance * CELL_TOLERANCES,
            heads: FastMap::with_capacity_and_hasher(capacity, Default::default()),
            next: Vec::with_capacity(capacity),
            positions: Vec::with_capacity(capacity),
        }
    }

    /// The welded id of `p`: an existing vertex within the tolerance, or a new one.
    pub(crate) fn insert(&mut self, p: DVec3) -> u32 {
        if let Some(found) = self.find(p) {
            return found;
        }
        let id = self.positions.len() as u32;
        self.positions.push(p);
        let head = self.heads.entry(Key(self.cell(p))).or_insert(END);
        self.next.push(*head);
        *head = id;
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

    /// The vertices of one cell, most recent first.
    fn chain(&self, cell: Cell) -> impl Iterator<Item = u32> + '_ {
        let mut at = self.heads.get(&Key(cell)).copied().unwrap_or(END);
        std::iter::from_fn(move || {
            let id = at;
            (id != END).then(|| {
                at = self.next.get(id as usize).copied().unwrap_or(END);
                id
            })
        })
    }

    fn find(&self, p: DVec3) -> Option<u32> {
        if self.tolerance == 0.0 {
            // The earliest vertex at exactly this position (the chain's last).
            return self.chain(self.cell(p)).last();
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
                    for id in self.chain([x, y, z]) {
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
