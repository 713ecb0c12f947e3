//! A stopped front's pool: the volume it holds in the basin around it
//! (`crate::basin`: priority-flood fill-and-spill on the mesh), and where it
//! spills once full.

use crate::basin::{Basin, Side, SpillKind};
use crate::surface::{Surface, SurfacePoint};
use glam::DVec3;

#[derive(Debug, Clone)]
pub(super) struct Pool {
    /// Flooded once, up to its spill level; answers any volume.
    basin: Basin,
    /// m³ it holds.
    pub volume: f64,
    /// What the basin holds up to its spill level, m³.
    pub capacity: f64,
    /// Where a front carrying the overflow starts (below the rim, outside the basin).
    pub spill: Option<SurfacePoint>,
}

/// What a renderer draws of a pool.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
#[serde(rename_all = "camelCase")]
pub struct PoolShape {
    /// The flat surface's height along −gravity, meters.
    pub level: f64,
    pub depth: f64,
    /// Wetted area, m².
    pub area: f64,
    /// Volume, mL.
    pub volume: f64,
    pub full: bool,
}

impl Pool {
    /// The pool of the basin at `point`, or None where nothing can pool (the
    /// water side faces down there: it hangs instead).
    pub fn new(surface: &Surface, point: SurfacePoint, down: DVec3) -> Option<Pool> {
        let basin = Basin::new(surface, point, down, Side::Front).ok()?;
        if basin.spill().kind == SpillKind::Overhang {
            return None;
        }
        let spill = match basin.spill().kind {
            SpillKind::Sealed => None,
            _ => Some(basin.spill().start),
        };
        Some(Pool {
            volume: 0.0,
            capacity: basin.capacity(),
            spill,
            basin,
        })
    }

    /// Full, to within rounding.
    pub fn is_full(&self) -> bool {
        self.volume >= self.capacity * (1.0 - 1e-9)
    }

    /// Its shape holding `volume` (its own, plus what has arrived unsettled).
    pub fn shape(&self, volume: f64) -> PoolShape {
        let pool = self.basin.pool(volume.min(self.capacity));
        PoolShape {
            level: pool.level,
            depth: pool.depth,
            area: pool.area,
            volume: super::ledger::ml(volume),
            full: volume >= self.capacity * (1.0 - 1e-9),
        }
    }
}
