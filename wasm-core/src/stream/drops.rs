//! Drops that have let go of the tissue: ballistic flight under gravity, ray-cast
//! against the organ (and the floor, when there is one) chord by chord at fixed
//! times after the drop let go, so any split of the same time lands it alike.

use crate::film::GRAVITY;
use crate::surface::{Surface, SurfacePoint};
use glam::DVec3;

/// Chords of the flight path are this long in time, seconds.
pub const KNOT: f64 = 1.0 / 240.0;

/// A drop that falls further than this many model sizes below the model, with
/// nothing under it, is lost.
const LOST_AFTER_SIZES: f64 = 4.0;

/// A plane blood can land on: a point on it and its upward normal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Floor {
    pub point: DVec3,
    pub normal: DVec3,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FallingDrop {
    /// Where it let go, and when (simulation time).
    pub origin: DVec3,
    pub released: f64,
    pub velocity: DVec3,
    /// m³.
    pub volume: f64,
    /// The wound it came from.
    pub source: u32,
    /// Chords already cast.
    knots: u32,
}

/// Where a drop ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Landing {
    Organ {
        point: SurfacePoint,
        position: DVec3,
        time: f64,
    },
    Floor {
        position: DVec3,
        time: f64,
    },
    Lost {
        position: DVec3,
        time: f64,
    },
}

impl FallingDrop {
    pub fn new(origin: DVec3, released: f64, velocity: DVec3, volume: f64, source: u32) -> Self {
        Self {
            origin,
            released,
            velocity,
            volume,
            source,
            knots: 0,
        }
    }

    /// Where it is `t` seconds after it let go, under gravity `g` (m/s²).
    pub fn position_after(&self, t: f64, g: DVec3) -> DVec3 {
        self.origin + self.velocity * t + 0.5 * g * t * t
    }

    pub fn velocity_after(&self, t: f64, g: DVec3) -> DVec3 {
        self.velocity + g * t
    }

    /// Flies until simulation time `now`; where it landed if it did.
    pub fn fly(
        &mut self,
        surface: &Surface,
        down: DVec3,
        floor: Option<&Floor>,
        now: f64,
    ) -> Option<Landing> {
        let g = down * GRAVITY;
        let lowest = lowest_height(surface, down) - LOST_AFTER_SIZES * surface.scale().max(1e-3);
        loop {
            let (t0, t1) = (self.knots as f64 * KNOT, (self.knots + 1) as f64 * KNOT);
            if self.released + t1 > now {
                return None;
            }
            let (a, b) = (self.position_after(t0, g), self.position_after(t1, g));
            let time = |s: f64| self.released + t0 + s * KNOT;
            let organ = surface.ray_cast(a, b - a, 1.0);
            let plane = floor.and_then(|f| plane_hit(f, a, b));
            match (organ, plane) {
                (Some(hit), p) if p.is_none_or(|s| hit.distance <= s) => {
                    let (point, position) = (hit.point, hit.position);
                    return Some(Landing::Organ {
                        point,
                        position,
                        time: time(hit.distance),
                    });
                }
                (_, Some(s)) => {
                    return Some(Landing::Floor {
                        position: a.lerp(b, s),
                        time: time(s),
                    })
                }
                _ => {}
            }
            if b.dot(-down) < lowest {
                return Some(Landing::Lost {
                    position: b,
                    time: time(1.0),
                });
            }
            self.knots += 1;
        }
    }
}

/// The lowest height (along −down) of the model: its bounding box's lowest corner.
fn lowest_height(surface: &Surface, down: DVec3) -> f64 {
    let [min, max] = [surface.info().bbox.min, surface.info().bbox.max].map(DVec3::from);
    let corners = (0..8).map(|k| {
        DVec3::new(
            if k & 1 == 0 { min.x } else { max.x },
            if k & 2 == 0 { min.y } else { max.y },
            if k & 4 == 0 { min.z } else { max.z },
        )
    });
    corners.map(|c| c.dot(-down)).fold(f64::INFINITY, f64::min)
}

/// Where along a→b (0..=1) the segment crosses the floor going down through it.
fn plane_hit(floor: &Floor, a: DVec3, b: DVec3) -> Option<f64> {
    let (da, db) = (
        (a - floor.point).dot(floor.normal),
        (b - floor.point).dot(floor.normal),
    );
    (da >= 0.0 && db < 0.0).then(|| da / (da - db))
}
