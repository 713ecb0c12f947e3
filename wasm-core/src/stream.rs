//! Bleeding over time: front droplets that walk at the speed law and lay the
//! groove behind them as the paper's list of balls. Only the fronts are dynamic.

use crate::error::{Error, Result};
use crate::speed::SpeedLaw;
use crate::surface::Surface;
use crate::walk::{unit_direction, Keep, Segment, Step, Stop, WalkOptions, Walker};
use glam::DVec3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StreamOptions {
    pub speed: SpeedLaw,
    /// Gravity for new sources (model space of the surface).
    pub gravity: DVec3,
    /// Groove ball radius, meters.
    pub ball_radius: f64,
    /// Distance between consecutive balls; at most `ball_radius / 3` for a smooth groove.
    pub ball_spacing: f64,
    /// The front droplet is larger than the groove balls (paper §1.3).
    pub droplet_radius: f64,
    pub max_steps: u32,
    pub limits: StreamLimits,
}

/// Sizes the options and the caller's steps control, checked before allocating.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StreamLimits {
    /// Balls one `step` may lay across all sources (default 100,000).
    pub max_balls_per_step: u32,
    /// Balls held in total across all sources (default 2,000,000: about 96 MB).
    pub max_balls: u32,
}

impl Default for StreamLimits {
    fn default() -> Self {
        Self {
            max_balls_per_step: 100_000,
            max_balls: 2_000_000,
        }
    }
}

/// Default front droplet radius, in groove ball radii.
const DROPLET_SCALE: f64 = 1.6;

impl Default for StreamOptions {
    fn default() -> Self {
        Self::with_ball_radius(0.002)
    }
}

impl StreamOptions {
    /// Defaults for balls of `ball_radius`: spacing r/4, front droplet 1.6 r.
    pub fn with_ball_radius(ball_radius: f64) -> Self {
        Self {
            speed: SpeedLaw::default(),
            gravity: WalkOptions::default().gravity,
            ball_radius,
            ball_spacing: ball_radius / 4.0,
            droplet_radius: ball_radius * DROPLET_SCALE,
            max_steps: WalkOptions::default().max_steps,
            limits: StreamLimits::default(),
        }
    }

    pub fn validate(&self) -> Result<()> {
        if !(self.ball_radius.is_finite() && self.ball_radius > 0.0) {
            return Err(Error::argument(format!(
                "ballRadius must be positive, got {}",
                self.ball_radius
            )));
        }
        if !(self.ball_spacing > 0.0 && self.ball_spacing <= self.ball_radius / 3.0 + 1e-12) {
            return Err(Error::argument(format!(
                "ballSpacing must be in (0, ballRadius/3 = {}], got {}",
                self.ball_radius / 3.0,
                self.ball_spacing
            )));
        }
        if self.limits.max_balls_per_step == 0 || self.limits.max_balls == 0 {
            return Err(Error::argument(
                "maxBallsPerStep and maxBalls must be at least 1",
            ));
        }
        if !(self.droplet_radius.is_finite() && self.droplet_radius > 0.0) {
            return Err(Error::argument(format!(
                "dropletRadius must be positive, got {}",
                self.droplet_radius
            )));
        }
        check_gravity(self.gravity)
    }
}

pub fn check_gravity(g: DVec3) -> Result<()> {
    if unit_direction(g).is_none() {
        return Err(Error::argument(format!(
            "gravity must be a nonzero finite vector, got {g:?}"
        )));
    }
    Ok(())
}

/// One groove ball: centre on the surface and the smooth surface normal there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ball {
    pub centre: DVec3,
    pub normal: DVec3,
}

/// What the renderer needs of a front droplet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Droplet {
    pub position: DVec3,
    pub velocity: DVec3,
    pub speed: f64,
    pub normal: DVec3,
    pub radius: f64,
    pub travelled: f64,
    pub stop: Option<Stop>,
}

/// The move in progress and how far along it the droplet is.
#[derive(Debug, Clone, Copy)]
struct Progress {
    segment: Segment,
    start_normal: DVec3,
    end_normal: DVec3,
    along: f64,
}

impl Progress {
    fn left(&self) -> f64 {
        (self.segment.length() - self.along).max(0.0)
    }
    fn direction(&self) -> DVec3 {
        (self.segment.to - self.segment.from).normalize_or_zero()
    }
    fn at(&self, along: f64) -> Ball {
        let length = self.segment.length();
        let s = if length > 0.0 {
            (along / length).clamp(0.0, 1.0)
        } else {
            1.0
        };
        Ball {
            centre: self.segment.from.lerp(self.segment.to, s),
            normal: self
                .start_normal
                .lerp(self.end_normal, s)
                .normalize_or_zero(),
        }
    }
}

/// One injury: its walk, its front droplet and the track it has laid.
#[derive(Debug, Clone)]
struct Source {
    walker: Walker,
    progress: Option<Progress>,
    /// Where the droplet is when no move is in progress.
    rest: Ball,
    speed: f64,
    travelled: f64,
    stop: Option<Stop>,
    balls: Vec<Ball>,
    sent: usize,
    /// Listed in `Bleeding::pending` (at most once, so that list stays bounded).
    queued: bool,
}

/// Any number of sources on one surface. The surface is passed to each call
/// instead of held, so the caller decides who owns it.
#[derive(Debug, Clone)]
pub struct Bleeding {
    options: StreamOptions,
    sources: Vec<Source>,
    /// Balls held by all sources together (what `limits.max_balls` caps).
    balls: usize,
    /// Sources whose front still moves: a step costs what they cost, however
    /// many have stopped.
    moving: Vec<u32>,
    /// Sources with balls not yet taken.
    pending: Vec<u32>,
}

impl Bleeding {
    pub fn new(options: StreamOptions) -> Result<Self> {
        options.validate()?;
        Ok(Self {
            options,
            sources: Vec::new(),
            balls: 0,
            moving: Vec::new(),
            pending: Vec::new(),
        })
    }

    pub fn options(&self) -> &StreamOptions {
        &self.options
    }

    pub fn source_count(&self) -> u32 {
        self.sources.len() as u32
    }

    /// Starts a bleed at the surface point closest to `at`; returns its id.
    pub fn add_source(&mut self, surface: &Surface, at: DVec3) -> Result<u32> {
        if !at.is_finite() {
            return Err(Error::argument(format!(
                "bleed position must be finite, got {at:?}"
            )));
        }
        self.check_room(1)?;
        let start = surface.closest_point(at);
        let rest = Ball {
            centre: surface.point_position(&start),
            normal: surface.point_normal(&start),
        };
        self.sources.push(Source {
            walker: Walker::new(surface, start, self.options.gravity, self.options.max_steps),
            progress: None,
            rest,
            speed: 0.0,
            travelled: 0.0,
            stop: None,
            balls: vec![rest],
            sent: 0,
            queued: true,
        });
        self.balls += 1;
        let id = self.sources.len() as u32 - 1;
        self.moving.push(id);
        self.pending.push(id);
        Ok(id)
    }

    /// New gravity for new sources and for fronts still moving (they re-walk from where they are).
    pub fn set_gravity(&mut self, surface: &Surface, gravity: DVec3) -> Result<()> {
        check_gravity(gravity)?;
        let unit = |g| unit_direction(g).unwrap_or(DVec3::NEG_Y);
        if unit(gravity).dot(unit(self.options.gravity)) > 1.0 - 1e-12 {
            return Ok(());
        }
        self.options.gravity = gravity;
        for source in self.sources.iter_mut().filter(|s| s.stop.is_none()) {
            let here = source.droplet_ball();
            let point = surface.closest_point(here.centre);
            source.walker = Walker::new(surface, point, gravity, self.options.max_steps);
            source.rest = here;
            source.progress = None;
        }
        Ok(())
    }

    /// Advances every front by `dt` seconds; any split of the same time gives the same track.
    pub fn step(&mut self, surface: &Surface, dt: f64) -> Result<()> {
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(Error::argument(format!(
                "dt must be a finite time >= 0, got {dt}"
            )));
        }
        let most = self.most_balls_in(dt);
        let limit = self.options.limits.max_balls_per_step;
        if most > f64::from(limit) {
            return Err(Error::limit(format!(
                "a step of {dt} s could lay up to {most:.0} balls, more than maxBallsPerStep \
                 ({limit}); step in smaller dt, or use a larger ballSpacing"
            )));
        }
        self.check_room(most as usize)?;
        let options = &self.options;
        let (sources, pending) = (&mut self.sources, &mut self.pending);
        let mut laid = 0;
        self.moving.retain(|&id| {
            let Some(source) = sources.get_mut(id as usize) else {
                return false;
            };
            let before = source.balls.len();
            source.advance(surface, options, dt);
            laid += source.balls.len() - before;
            if !source.queued && source.balls.len() > source.sent {
                source.queued = true;
                pending.push(id);
            }
            source.stop.is_none()
        });
        self.balls += laid;
        Ok(())
    }

    /// An upper bound on the balls a step of `dt` lays: no front is faster than
    /// c1 (or its current speed), and a ball is laid every `ball_spacing`.
    fn most_balls_in(&self, dt: f64) -> f64 {
        let o = &self.options;
        self.moving
            .iter()
            .filter_map(|&id| self.sources.get(id as usize))
            .map(|s| (s.speed.max(o.speed.c1) * dt / o.ball_spacing).ceil() + 1.0)
            .sum()
    }

    /// Refuses to grow past `limits.max_balls`.
    fn check_room(&self, more: usize) -> Result<()> {
        let limit = self.options.limits.max_balls;
        if self.balls.saturating_add(more) > limit as usize {
            return Err(Error::limit(format!(
                "the bleeding holds {} balls and could need {more} more, past maxBalls ({limit}); \
                 clear it or raise maxBalls",
                self.balls
            )));
        }
        Ok(())
    }

    /// Balls laid since the last call for this source (the groove is static: none is sent twice).
    pub fn take_new_balls(&mut self, source: u32) -> Result<&[Ball]> {
        let source = self.source_mut(source)?;
        let start = source.sent;
        source.sent = source.balls.len();
        Ok(source.balls.get(start..).unwrap_or_default())
    }

    /// Every source's balls laid since they were last taken, in one pass over
    /// only the sources that have some: `(source, balls)` pairs.
    pub fn take_all_new_balls(&mut self) -> Vec<(u32, &[Ball])> {
        let mut ids = std::mem::take(&mut self.pending);
        ids.sort_unstable();
        let mut taken = Vec::with_capacity(ids.len());
        for &id in &ids {
            if let Some(source) = self.sources.get_mut(id as usize) {
                let start = source.sent;
                source.sent = source.balls.len();
                source.queued = false;
                taken.push((id, start));
            }
        }
        taken
            .into_iter()
            .filter_map(|(id, start)| {
                let balls = self.sources.get(id as usize)?.balls.get(start..)?;
                (!balls.is_empty()).then_some((id, balls))
            })
            .collect()
    }

    /// The whole track laid so far.
    pub fn balls(&self, source: u32) -> Result<&[Ball]> {
        Ok(&self.source(source)?.balls)
    }

    pub fn droplet(&self, source: u32) -> Result<Droplet> {
        let source = self.source(source)?;
        let here = source.droplet_ball();
        let moving = source.stop.is_none();
        let direction = source
            .progress
            .map(|p| p.direction())
            .unwrap_or(DVec3::ZERO);
        let speed = if moving { source.speed } else { 0.0 };
        Ok(Droplet {
            position: here.centre,
            velocity: direction * speed,
            speed,
            normal: here.normal,
            radius: self.options.droplet_radius,
            travelled: source.travelled,
            stop: source.stop,
        })
    }

    pub fn clear(&mut self) {
        self.sources.clear();
        self.balls = 0;
        self.moving.clear();
        self.pending.clear();
    }

    /// Balls held by all sources together.
    pub fn ball_count(&self) -> usize {
        self.balls
    }

    fn source(&self, id: u32) -> Result<&Source> {
        self.sources
            .get(id as usize)
            .ok_or_else(|| unknown_source(id, self.sources.len()))
    }

    fn source_mut(&mut self, id: u32) -> Result<&mut Source> {
        let count = self.sources.len();
        self.sources
            .get_mut(id as usize)
            .ok_or_else(|| unknown_source(id, count))
    }
}

fn unknown_source(id: u32, count: usize) -> Error {
    Error::argument(format!("no bleeding source {id} (there are {count})"))
}

impl Source {
    fn droplet_ball(&self) -> Ball {
        self.progress.map(|p| p.at(p.along)).unwrap_or(self.rest)
    }

    fn advance(&mut self, surface: &Surface, options: &StreamOptions, mut dt: f64) {
        let law = &options.speed;
        while dt > 0.0 && self.stop.is_none() {
            let Some(mut progress) = self.progress.or_else(|| self.next_move(surface)) else {
                return;
            };
            let terminal = law.terminal(progress.segment.slope);
            let left = progress.left();
            let (moved, took) = match law.time_to_cover(self.speed, terminal, left) {
                Some(t) if t <= dt => (left, t),
                _ => (law.distance_after(self.speed, terminal, dt).min(left), dt),
            };
            self.speed = law.speed_after(self.speed, terminal, took);
            progress.along += moved;
            self.lay_balls(&progress, moved, options.ball_spacing);
            dt -= took;
            self.progress = (progress.left() > 0.0).then_some(progress);
            if self.progress.is_none() {
                self.rest = progress.at(progress.segment.length());
            }
        }
    }

    fn next_move(&mut self, surface: &Surface) -> Option<Progress> {
        match self.walker.next(surface) {
            Step::Move(segment) => {
                let progress = Progress {
                    segment,
                    start_normal: self.rest.normal,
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

    /// Balls sit at every multiple of `spacing` along the travelled length.
    fn lay_balls(&mut self, progress: &Progress, moved: f64, spacing: f64) {
        let before = self.travelled;
        self.travelled += moved;
        let segment_start = before - (progress.along - moved);
        let mut next = ((before / spacing).floor() + 1.0) * spacing;
        while next <= self.travelled {
            self.balls.push(progress.at(next - segment_start));
            next += spacing;
        }
    }
}

/// A whole walk with the speed law applied: what `bloodstream trace` prints.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedTrack {
    pub start: DVec3,
    pub points: Vec<DVec3>,
    /// Mean speed on each segment, m/s (the terminal speed in the closed form;
    /// the inertial droplet starts at rest and relaxes toward it).
    pub speeds: Vec<f64>,
    pub length: f64,
    /// Sum of segment length / speed, seconds.
    pub time: f64,
    pub stop: Stop,
    /// Moves of the walk up to where it stopped (a `max_time` cut included).
    pub steps: u32,
}

/// Walks from the surface point closest to `at` at the speed law's pace, from
/// rest, stopping early past `max_time` seconds.
pub fn timed_trace(
    surface: &Surface,
    at: DVec3,
    walk: &WalkOptions,
    law: &SpeedLaw,
    max_time: f64,
) -> Result<TimedTrack> {
    check_gravity(walk.gravity)?;
    if !at.is_finite() {
        return Err(Error::argument(format!(
            "trace start must be finite, got {at:?}"
        )));
    }
    let mut clock = Clock::default();
    let track = crate::walk::trace_with(surface, surface.closest_point(at), walk, |segment| {
        clock.keep(law, segment, max_time)
    });
    let mut timed = TimedTrack {
        start: track.start,
        points: vec![track.start],
        speeds: Vec::new(),
        length: 0.0,
        time: 0.0,
        stop: track.stop,
        steps: track.steps,
    };
    let mut clock = Clock::default();
    for segment in &track.segments {
        let length = segment.length();
        let duration = clock.advance(law, segment.slope, length);
        let speed = if duration > 0.0 {
            length / duration
        } else {
            law.terminal(segment.slope)
        };
        timed.push(segment.to, speed, duration);
    }
    Ok(timed)
}

/// Time and speed along a walk, segment by segment.
#[derive(Debug, Default, Clone, Copy)]
struct Clock {
    time: f64,
    speed: f64,
}

impl Clock {
    /// Seconds to cover `length` at `slope`, entering at the current speed.
    /// Infinite when the law never gets there.
    fn advance(&mut self, law: &SpeedLaw, slope: f64, length: f64) -> f64 {
        let terminal = law.terminal(slope);
        let duration = law
            .time_to_cover(self.speed, terminal, length)
            .unwrap_or(f64::INFINITY);
        self.speed = law.speed_after(self.speed, terminal, duration);
        self.time += duration;
        duration
    }

    /// All of `segment`, or the part covered before `max_time`.
    fn keep(&mut self, law: &SpeedLaw, segment: &Segment, max_time: f64) -> Keep {
        let (start, entry) = (self.time, self.speed);
        let length = segment.length();
        self.advance(law, segment.slope, length);
        if self.time <= max_time {
            return Keep::Whole;
        }
        let terminal = law.terminal(segment.slope);
        let covered = law.distance_after(entry, terminal, max_time - start);
        let fraction = if length > 0.0 { covered / length } else { 0.0 };
        Keep::Part(fraction.clamp(0.0, 1.0), Stop::MaxTime)
    }
}

impl TimedTrack {
    fn push(&mut self, point: DVec3, speed: f64, duration: f64) {
        let from = self.points.last().copied().unwrap_or(self.start);
        self.length += (point - from).length();
        self.time += duration;
        self.points.push(point);
        self.speeds.push(speed);
    }
}
