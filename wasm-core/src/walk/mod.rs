//! The walk (paper §1.1, made exact): steepest descent of the front droplet
//! over faces, along valley edges and through vertices, until it can go no lower.

mod descent;
mod edge;
mod face;
mod trace;
mod vertex;

pub use trace::{trace, trace_into, trace_with, Ends, Keep};

use crate::surface::tolerance::{MAX_HOPS, MAX_HOP_LENGTH, MIN_DROP};
use crate::surface::{Surface, SurfacePoint};
use descent::height;
use glam::DVec3;

/// Why a walk ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stop {
    Minimum,
    Flat,
    Boundary,
    MaxSteps,
    MaxLength,
    MaxTime,
    /// Blood only: the front reached a face that faces down and hangs there.
    Overhang,
    /// Blood only: a front with no wound behind it spent its volume.
    Dry,
}

/// What a straight piece of the track runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Carrier {
    Face(u32),
    Edge(u32),
}

/// One straight move, from one face/edge change to the next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub from: DVec3,
    pub to: DVec3,
    pub carrier: Carrier,
    /// k = tan of the angle the move descends below horizontal (face dip, or edge slope),
    /// capped at `tolerance::SLOPE_CAP` (1e6) for vertical moves so it stays finite.
    pub slope: f64,
    /// Where the move ends, as a surface point.
    pub end: SurfacePoint,
}

impl Segment {
    pub fn length(&self) -> f64 {
        (self.to - self.from).length()
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    Move(Segment),
    Stop(Stop),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkOptions {
    /// World gravity; only its direction matters for the walk.
    pub gravity: DVec3,
    /// Hard cap on moves: every walk terminates.
    pub max_steps: u32,
    /// Stop after this much track length (meters).
    pub max_length: f64,
}

impl Default for WalkOptions {
    fn default() -> Self {
        Self {
            gravity: DVec3::new(0.0, -1.0, 0.0),
            max_steps: 100_000,
            max_length: f64::INFINITY,
        }
    }
}

/// The direction of `v` as a unit vector, for any nonzero finite `v` (scaled
/// first, so magnitudes near f64's limits neither overflow nor underflow).
pub fn unit_direction(v: DVec3) -> Option<DVec3> {
    let largest = v.abs().max_element();
    if !(largest.is_finite() && largest > 0.0) {
        return None;
    }
    (v / largest).try_normalize()
}

/// An incremental walk: `next` gives one move at a time, so a droplet can walk
/// lazily as it travels. Holds no borrow of the surface (pass the same one to `next`).
///
/// Moves too small to lower the droplet (hops, e.g. around a vertex) are not
/// emitted: they are merged into the next real move, so every `Segment` lowers
/// the droplet by more than `MIN_DROP` × scale and starts where the last ended.
#[derive(Debug, Clone)]
pub struct Walker {
    gravity: DVec3,
    point: SurfacePoint,
    /// Where `point` is (kept, not found again from the surface).
    position: DVec3,
    came_from: Option<Carrier>,
    max_steps: u32,
    steps: u32,
    stop: Option<Stop>,
    /// End of the last emitted move (or the start): where the next segment begins.
    anchor: SurfacePoint,
    anchor_position: DVec3,
    anchor_height: f64,
    hops: u32,
    hop_length: f64,
    min_drop: f64,
    max_hop_length: f64,
}

/// One move as a rule decides it (before the walker checks it went down).
#[derive(Debug, Clone, Copy)]
struct Move {
    carrier: Carrier,
    slope: f64,
    end: SurfacePoint,
    /// Where `end` is (`Surface::point_position` of it, known to the rule already).
    position: DVec3,
}

impl Walker {
    /// A start that is not on `surface` stops at once as `Boundary` (off the mesh);
    /// a zero or non-finite gravity stops at once as `Flat` (nothing is downhill).
    pub fn new(surface: &Surface, start: SurfacePoint, gravity: DVec3, max_steps: u32) -> Self {
        let snapped = surface.snap(start);
        // Off the surface (a bad id, NaN coordinates): stop at once, from a point
        // that has a position.
        let point = snapped.unwrap_or(SurfacePoint::Vertex(0));
        let unit = unit_direction(gravity);
        let stop = match (snapped, unit) {
            (None, _) => Some(Stop::Boundary),
            (_, None) => Some(Stop::Flat),
            _ => None,
        };
        let gravity = unit.unwrap_or(DVec3::NEG_Y);
        let position = surface.point_position(&point);
        Walker {
            gravity,
            point,
            position,
            came_from: None,
            max_steps,
            steps: 0,
            stop,
            anchor: point,
            anchor_position: position,
            anchor_height: height(gravity, position),
            hops: 0,
            hop_length: 0.0,
            min_drop: MIN_DROP * surface.scale(),
            max_hop_length: MAX_HOP_LENGTH * surface.scale(),
        }
    }

    /// The next move, or why the walk ended (then every later call returns that stop).
    pub fn next(&mut self, surface: &Surface) -> Step {
        loop {
            if let Some(stop) = self.stop {
                return Step::Stop(stop);
            }
            if self.steps >= self.max_steps {
                self.finish(Stop::MaxSteps);
                continue;
            }
            let decided = match self.point {
                SurfacePoint::Face { face, bary } => {
                    let (face, corners) =
                        descent::FaceView::read_with_corners(surface, self.gravity, face);
                    face::cross_face(surface, self.gravity, &face, corners, bary, [true; 3])
                }
                SurfacePoint::Edge { edge, t } => {
                    edge::leave_edge(surface, self.gravity, edge, t, self.came_from)
                }
                SurfacePoint::Vertex(v) => {
                    vertex::leave_vertex(surface, self.gravity, v, self.came_from)
                }
            };
            let step = match decided {
                Ok(step) => step,
                Err(stop) => {
                    self.finish(stop);
                    continue;
                }
            };
            self.steps += 1;
            let before = self.position;
            let after = step.position;
            self.point = step.end;
            self.position = after;
            self.came_from = Some(step.carrier);
            let h = height(self.gravity, after);
            if h < self.anchor_height - self.min_drop {
                let segment = Segment {
                    from: self.anchor_position,
                    to: after,
                    carrier: step.carrier,
                    slope: step.slope,
                    end: step.end,
                };
                self.anchor = step.end;
                self.anchor_position = after;
                self.anchor_height = h;
                self.hops = 0;
                self.hop_length = 0.0;
                return Step::Move(segment);
            }
            self.hops += 1;
            self.hop_length += before.distance(after);
            if self.hops > MAX_HOPS
                || self.hop_length > self.max_hop_length
                || self.hop_length.is_nan()
            {
                self.finish(Stop::Flat);
            }
        }
    }

    /// Ends the walk where the last emitted move ended (hops since are undone).
    fn finish(&mut self, stop: Stop) {
        self.stop = Some(stop);
        self.point = self.anchor;
        self.position = self.anchor_position;
    }

    /// Where the droplet is: the end of the last move (or the start).
    pub fn point(&self) -> SurfacePoint {
        self.point
    }
    /// Moves decided so far, hops included (what `max_steps` caps).
    pub fn steps(&self) -> u32 {
        self.steps
    }
    /// Unit gravity the walk descends along.
    pub fn gravity(&self) -> DVec3 {
        self.gravity
    }
}

/// A whole walk at once.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    pub start: DVec3,
    pub segments: Vec<Segment>,
    pub stop: Stop,
    pub steps: u32,
}
