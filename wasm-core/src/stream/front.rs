//! A stream's front droplet: it walks at the speed law, carries the blood that
//! reaches it, and pays for every groove ball it lays out of that volume.

use super::{Ball, StreamOptions};
use crate::film::{Section, WidthModel};
use crate::surface::{Surface, SurfacePoint};
use crate::walk::{Carrier, Segment, Step, Stop, Walker};
use glam::DVec3;

/// Below this the front's volume counts as spent (m³: a thousandth of a µL).
pub const DRY: f64 = 1e-12;

/// The move in progress and how far along it the droplet is.
#[derive(Debug, Clone, Copy)]
pub(super) struct Progress {
    pub segment: Segment,
    start_normal: DVec3,
    end_normal: DVec3,
    pub along: f64,
}

impl Progress {
    fn left(&self) -> f64 {
        (self.segment.length() - self.along).max(0.0)
    }
    pub fn direction(&self) -> DVec3 {
        (self.segment.to - self.segment.from).normalize_or_zero()
    }
    /// Centre and normal `along` the move.
    pub fn at(&self, along: f64) -> (DVec3, DVec3) {
        let length = self.segment.length();
        let s = if length > 0.0 {
            (along / length).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let centre = self.segment.from.lerp(self.segment.to, s);
        let normal = self
            .start_normal
            .lerp(self.end_normal, s)
            .normalize_or_zero();
        (centre, normal)
    }
}

/// What a step asks of a front besides its walk.
pub(super) struct Pace<'a> {
    pub options: &'a StreamOptions,
    /// The flow that feeds it now, m³/s (sets the groove's section).
    pub flow: f64,
    /// Simulation time at the start of the step, seconds.
    pub time: f64,
    /// Unit gravity.
    pub down: DVec3,
    /// Fronts with no wound behind them stop once their blood is spent.
    pub fed: bool,
}

#[derive(Debug, Clone)]
pub(super) struct Front {
    pub walker: Walker,
    pub progress: Option<Progress>,
    /// Where the droplet is when no move is in progress: centre, normal.
    pub rest: (DVec3, DVec3),
    pub speed: f64,
    pub travelled: f64,
    pub stop: Option<Stop>,
    pub balls: Vec<Ball>,
    pub sent: usize,
    /// Listed in `Bleeding::pending` (at most once, so that list stays bounded).
    pub queued: bool,
    /// Blood in the front droplet, m³.
    pub volume: f64,
    /// Blood held by the groove it laid, m³.
    pub groove: f64,
    /// Arc of its start on the track it lies on (0, or where a re-forming
    /// stream starts re-laying), and the distance it stops after (a re-forming
    /// stream's stretch; infinite otherwise).
    pub offset: f64,
    pub until: f64,
    /// Box around every ball centre it laid (taken balls included): a tool whose
    /// reach misses it skips the track.
    pub bounds: [DVec3; 2],
}

impl Front {
    pub fn new(
        surface: &Surface,
        start: SurfacePoint,
        gravity: DVec3,
        options: &StreamOptions,
        born: f64,
    ) -> Front {
        let centre = surface.point_position(&start);
        let normal = surface.point_normal(&start);
        let section = Section::fixed(options.ball_radius, options.contact_angle);
        Front {
            walker: Walker::new(surface, start, gravity, options.max_steps),
            progress: None,
            rest: (centre, normal),
            speed: 0.0,
            travelled: 0.0,
            stop: None,
            balls: vec![Ball::new(
                centre,
                normal,
                section.with_area(0.0),
                0.0,
                born,
                0.0,
            )],
            sent: 0,
            queued: true,
            volume: 0.0,
            groove: 0.0,
            offset: 0.0,
            until: f64::INFINITY,
            bounds: [centre, centre],
        }
    }

    /// Might a ball of this track lie within `radius` of `c`?
    pub fn may_reach(&self, c: DVec3, radius: f64) -> bool {
        let [lo, hi] = self.bounds;
        c.clamp(lo, hi).distance_squared(c) <= radius * radius
    }

    /// Walks again from `start`, a point on its own track upstream of where it
    /// is (a re-forming stream whose fresh groove was cleared again): its track
    /// counts from there, at arc `offset`.
    pub fn restart(
        &mut self,
        surface: &Surface,
        start: SurfacePoint,
        gravity: DVec3,
        max_steps: u32,
        offset: f64,
    ) {
        self.walker = Walker::new(surface, start, gravity, max_steps);
        self.rest = (surface.point_position(&start), surface.point_normal(&start));
        self.progress = None;
        self.stop = None;
        self.speed = 0.0;
        self.travelled = 0.0;
        self.offset = offset;
    }

    /// Has walked as far as it may (a re-forming stream at the end of its stretch).
    pub fn reached(&self) -> bool {
        self.until - self.travelled <= 1e-12
    }

    /// Centre and normal of the droplet now.
    pub fn here(&self) -> (DVec3, DVec3) {
        self.progress.map(|p| p.at(p.along)).unwrap_or(self.rest)
    }

    /// Walks again from where it is under `gravity` (the organ turned).
    pub fn rewalk(&mut self, surface: &Surface, gravity: DVec3, max_steps: u32) {
        let here = self.here();
        let point = surface.closest_point(here.0);
        self.walker = Walker::new(surface, point, gravity, max_steps);
        self.rest = here;
        self.progress = None;
        self.stop = None;
    }

    pub fn advance(&mut self, surface: &Surface, pace: &Pace, mut dt: f64) {
        let law = &pace.options.speed;
        let start = dt;
        while dt > 0.0 && self.stop.is_none() && !self.reached() {
            if !pace.fed && self.volume <= DRY {
                self.stop = Some(Stop::Dry);
                return;
            }
            let Some(mut progress) = self.progress.or_else(|| self.next_move(surface, pace.down))
            else {
                return;
            };
            let terminal = law.terminal(progress.segment.slope);
            let left = progress.left().min(self.until - self.travelled);
            let (moved, took) = match law.time_to_cover(self.speed, terminal, left) {
                Some(t) if t <= dt => (left, t),
                _ => (law.distance_after(self.speed, terminal, dt).min(left), dt),
            };
            self.speed = law.speed_after(self.speed, terminal, took);
            progress.along += moved;
            self.lay_balls(&progress, moved, pace, pace.time + (start - dt) + took);
            dt -= took;
            self.progress = (progress.left() > 0.0).then_some(progress);
            if self.progress.is_none() {
                self.rest = progress.at(progress.segment.length());
            }
        }
    }

    fn next_move(&mut self, surface: &Surface, down: DVec3) -> Option<Progress> {
        match self.walker.next(surface) {
            Step::Move(segment) if hangs(surface, &segment, down) => {
                self.stop = Some(Stop::Overhang);
                None
            }
            Step::Move(segment) => {
                let progress = Progress {
                    segment,
                    start_normal: self.rest.1,
                    end_normal: surface.point_normal(&segment.end),
                    along: 0.0,
                };
                self.progress = Some(progress);
                Some(progress)
            }
            Step::Stop(stop) => {
                self.stop = Some(stop);
                None
            }
        }
    }

    /// Balls sit at every multiple of the spacing along the travelled length; each
    /// takes the groove's section times the spacing out of the front's volume.
    fn lay_balls(&mut self, progress: &Progress, moved: f64, pace: &Pace, now: f64) {
        let o = pace.options;
        let spacing = o.ball_spacing;
        let before = self.travelled;
        self.travelled += moved;
        let segment_start = before - (progress.along - moved);
        let section = match o.width_model {
            WidthModel::ThinFilm => {
                Section::thin_film(pace.flow, progress.segment.slope, o.contact_angle)
            }
            WidthModel::Fixed => Section::fixed(o.ball_radius, o.contact_angle),
        };
        let mut next = ((before / spacing).floor() + 1.0) * spacing;
        while next <= self.travelled {
            let volume = (section.area() * spacing).min(self.volume.max(0.0));
            self.volume -= volume;
            self.groove += volume;
            let (centre, normal) = progress.at(next - segment_start);
            // The paper's balls keep their radius; a thin film shrinks with what it holds.
            let shape = match o.width_model {
                WidthModel::ThinFilm => section.with_area(volume / spacing),
                WidthModel::Fixed => section,
            };
            let arc = self.offset + next;
            let [lo, hi] = self.bounds;
            self.bounds = [lo.min(centre), hi.max(centre)];
            self.balls
                .push(Ball::new(centre, normal, shape, volume, now, arc));
            next += spacing;
        }
    }
}

/// The move runs under a face that faces down (beyond `HANG` of gravity): blood
/// hangs there instead of running along the underside.
fn hangs(surface: &Surface, segment: &Segment, down: DVec3) -> bool {
    let facing = |face: u32| surface.face_normal(face).dot(down);
    match segment.carrier {
        Carrier::Face(face) => facing(face) > HANG,
        Carrier::Edge(edge) => {
            let faces = surface.edge(edge).faces;
            let mut valid = faces
                .iter()
                .filter(|&&f| f != crate::surface::NO_FACE)
                .peekable();
            valid.peek().is_some() && valid.all(|&f| facing(f) > HANG)
        }
    }
}

/// cos of the angle between a face's normal and gravity past which blood hangs:
/// 0.2 is an underside tilted more than about 12° past vertical.
pub const HANG: f64 = 0.2;
