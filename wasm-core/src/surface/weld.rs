//! Welding vertices by position: seams of exported models (UV/normal splits,
//! flat shading) duplicate vertices, and without welding the droplet would
//! stop at every seam. A hash grid keeps it O(n).

use glam::DVec3;
use std::collections::HashMap;

/// Grid cell of a point; cells are `tolerance` wide, so a weld partner lies in
/// one of the 27 cells around a point. `as` saturates, so huge ratios are safe.
type Cell = [i64; 3];

pub(crate) struct Welder {
    origin: DVec3,
    tolerance: f64,
    grid: HashMap<Cell, Vec<u32>>,
    /// Representative position of each welded vertex (its first occurrence).
    pub(crate) positions: Vec<DVec3>,
}

impl Welder {
    /// `tolerance` ≤ 0 (or NaN) welds only identical positions.
    pub(crate) fn new(origin: DVec3, tolerance: f64) -> Self {
        let tolerance = if tolerance > 0.0 && tolerance.is_finite() {
            tolerance
        } else {
            0.0
        };
        Self {
            origin,
            tolerance,
            grid: HashMap::new(),
            positions: Vec::new(),
        }
    }

    /// The welded id of `p`: an existing vertex within the tolerance, or a new one.
    pub(crate) fn insert(&mut self, p: DVec3) -> u32 {
        let cell = self.cell(p);
        if let Some(found) = self.find(p, cell) {
            return found;
        }
        let id = self.positions.len() as u32;
        self.positions.push(p);
        self.grid.entry(cell).or_default().push(id);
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
        let q = (p - self.origin) / self.tolerance;
        [q.x.floor() as i64, q.y.floor() as i64, q.z.floor() as i64]
    }

    fn find(&self, p: DVec3, cell: Cell) -> Option<u32> {
        if self.tolerance == 0.0 {
            return self.grid.get(&cell).and_then(|ids| ids.first().copied());
        }
        let limit = self.tolerance * self.tolerance;
        let mut best: Option<(f64, u32)> = None;
        for dx in -1..=1i64 {
            for dy in -1..=1i64 {
                for dz in -1..=1i64 {
                    let key = [
                        cell[0].saturating_add(dx),
                        cell[1].saturating_add(dy),
                        cell[2].saturating_add(dz),
                    ];
                    for &id in self.grid.get(&key).map(Vec::as_slice).unwrap_or(&[]) {
                        let q = self
                            .positions
                            .get(id as usize)
                            .copied()
                            .unwrap_or(DVec3::NAN);
                        let d = p.distance_squared(q);
                        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
                            best = Some((d, id));
                        }
                    }
                }
            }
        }
        best.map(|(_, id)| id)
    }
}
