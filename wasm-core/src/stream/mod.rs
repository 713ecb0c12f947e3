//! Bleeding over time. Wounds (sources) bleed a volume that clots away and may
//! pulse; the blood runs as streams: a front droplet that walks at the paper's
//! speed and lays the groove behind it as balls, each holding the volume of the
//! thin-film section there. A stopped front fills a pool that spills at its rim,
//! or hangs from an overhang or edge until drops let go, fall, and land (a new
//! stream), on the floor, or nowhere. Every volume is accounted for: `ledger`.
//!
//! Only what moves costs a step: moving fronts and falling drops. A wound whose
//! front has stopped is visited again only when its pool can spill or its drop
//! let go (a wake-up time), so a thousand old cuts cost nothing per frame.

mod drops;
mod front;
mod ledger;
mod options;
mod pool;
mod reform;
mod timed;
mod tools;

pub use drops::{FallingDrop, Floor, Landing};
pub use ledger::{Event, EventKind, Ledger, NONE as NO_ID};
pub use options::{check_gravity, StreamLimits, StreamOptions};
pub use pool::PoolShape;
pub use timed::{timed_trace, timed_walk, TimedEnds, TimedTrack};
pub use tools::{Removed, SourceInfo, SourceState, Tool};

use crate::error::{Error, Result};
use crate::film::{detach_volume, Section};
use crate::flow::SourceFlow;
use crate::surface::{Surface, SurfacePoint};
use crate::walk::{unit_direction, Stop};
use front::{Front, Pace};
use glam::DVec3;
use ledger::ml;
use pool::Pool;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// One groove ball: centre on the surface, the smooth normal there, the groove's
/// section and the volume it holds, and when it was laid (for its age).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ball {
    pub centre: DVec3,
    pub normal: DVec3,
    pub width: f64,
    pub depth: f64,
    /// m³.
    pub volume: f64,
    /// Simulation time it was laid, seconds.
    pub born: f64,
    /// Where along its path it lies: meters from the start of the stream whose
    /// track it is on (a re-forming stream's balls count along the track it re-lays).
    pub arc: f64,
}

impl Ball {
    fn new(
        centre: DVec3,
        normal: DVec3,
        section: Section,
        volume: f64,
        born: f64,
        arc: f64,
    ) -> Ball {
        Ball {
            centre,
            normal,
            width: section.width,
            depth: section.depth,
            volume,
            born,
            arc,
        }
    }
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
    /// m³ in the front droplet (a hanging drop's, once it hangs).
    pub volume: f64,
}

/// A wound.
#[derive(Debug, Clone)]
struct Source {
    flow: SourceFlow,
    /// Simulation time of the cut.
    born: f64,
    /// Volume bled up to `settled` (m³), and that time.
    bled: f64,
    settled: f64,
    /// Its first stream, and the one its blood goes to now (the first, or a
    /// spill downstream).
    first: u32,
    sink: u32,
    clotted: bool,
    /// The surface point of the cut (where a clip or burn goes).
    at: DVec3,
    /// Open, clipped, cauterized or removed.
    state: SourceState,
    /// Pressure held on it: its rate is scaled by this while held.
    pressed: Option<f64>,
    /// The stream re-laying a cleared stretch of its groove, which its blood
    /// feeds first (`reform`), and the cleared stretches waiting for one.
    reform: Option<u32>,
    gaps: Vec<reform::Gap>,
    /// Counts its wake-up changes: a queued wake-up of an older count is stale.
    wake: u32,
}

impl Source {
    /// What its rate is scaled by now: 0 once stopped, the pressure while pressed.
    fn factor(&self) -> f64 {
        match self.state {
            SourceState::Open => self.pressed.unwrap_or(1.0),
            _ => 0.0,
        }
    }

    /// Volume it bleeds from `settled` to `t`, and the new totals. The factor is
    /// constant in between: whatever changes it settles first.
    fn bleed_until(&mut self, t: f64) -> f64 {
        let t = t.max(self.settled);
        let (a, b) = (self.settled - self.born, t - self.born);
        let v = self.factor() * (self.flow.bled_by(b) - self.flow.bled_by(a)).max(0.0);
        self.bled += v;
        self.settled = t;
        v
    }

    /// The stream its blood goes to first: the re-forming one, or its sink.
    fn feeds(&self) -> u32 {
        self.reform.unwrap_or(self.sink)
    }
}

/// A stream: a front, and where its blood gathers once the front stops.
#[derive(Debug, Clone)]
struct Stream {
    front: Front,
    source: u32,
    pool: Option<Pool>,
    /// m³ hanging from an overhang or edge at the stopped front.
    hanging: f64,
    /// The stream its full pool spills into.
    spill: Option<u32>,
    /// Carries its wound's flow (the first stream, spills, re-forming streams),
    /// unlike a landed drop's: a cleared stretch of it re-forms while the wound bleeds.
    fed_path: bool,
    /// The stream whose track it lies on (itself, or the one a re-forming stream
    /// re-lays), and that track's place downstream of the cut (0: the first).
    base: u32,
    rank: u32,
}

/// Any number of wounds on one surface. The surface is passed to each call
/// instead of held, so the caller decides who owns it.
#[derive(Debug, Clone)]
pub struct Bleeding {
    options: StreamOptions,
    time: f64,
    sources: Vec<Source>,
    streams: Vec<Stream>,
    drops: Vec<FallingDrop>,
    /// Balls held by all streams together (what `limits.max_balls` caps).
    balls: usize,
    /// Streams whose front still moves.
    moving: Vec<u32>,
    /// Streams with balls not yet taken.
    pending: Vec<u32>,
    /// Wounds whose blood rests (a pool, a hanging drop), by when it next acts.
    waking: BinaryHeap<Reverse<(Time, u32, u32)>>,
    on_floor: f64,
    lost: f64,
    /// m³ taken by suction, by gauze, and with removed cuts.
    suctioned: f64,
    blotted: f64,
    removed: f64,
    /// Balls taken away that the caller had been given, for `take_removed_balls`.
    removed_balls: Vec<(u32, Ball)>,
    events: Vec<Event>,
}

/// A time that orders (never NaN).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Time(f64);
impl Eq for Time {}
impl Ord for Time {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}
impl PartialOrd for Time {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Bleeding {
    pub fn new(options: StreamOptions) -> Result<Self> {
        options.validate()?;
        Ok(Self {
            options,
            time: 0.0,
            sources: Vec::new(),
            streams: Vec::new(),
            drops: Vec::new(),
            balls: 0,
            moving: Vec::new(),
            pending: Vec::new(),
            waking: BinaryHeap::new(),
            on_floor: 0.0,
            lost: 0.0,
            suctioned: 0.0,
            blotted: 0.0,
            removed: 0.0,
            removed_balls: Vec::new(),
            events: Vec::new(),
        })
    }

    pub fn options(&self) -> &StreamOptions {
        &self.options
    }

    /// Simulation time, seconds since the bleeding was made (or cleared).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Streams (every wound's first, spills and landings): the ids balls and droplets use.
    pub fn source_count(&self) -> u32 {
        self.streams.len() as u32
    }

    pub fn wound_count(&self) -> u32 {
        self.sources.len() as u32
    }

    fn down(&self) -> DVec3 {
        unit_direction(self.options.gravity).unwrap_or(DVec3::NEG_Y)
    }

    /// Starts a bleed at the surface point closest to `at` with the default flow;
    /// returns the id of its stream.
    pub fn add_source(&mut self, surface: &Surface, at: DVec3) -> Result<u32> {
        let flow = self.options.flow;
        self.add_source_with(surface, at, flow)
    }

    pub fn add_source_with(
        &mut self,
        surface: &Surface,
        at: DVec3,
        flow: SourceFlow,
    ) -> Result<u32> {
        if !at.is_finite() {
            return Err(Error::argument(format!(
                "bleed position must be finite, got {at:?}"
            )));
        }
        flow.validate()?;
        self.check_room(1)?;
        let source = self.sources.len() as u32;
        let point = surface.closest_point(at);
        let stream = self.start_stream(surface, point, source, 0.0);
        if let Some(s) = self.streams.get_mut(stream as usize) {
            s.fed_path = true;
        }
        self.sources.push(Source {
            flow,
            born: self.time,
            bled: 0.0,
            settled: self.time,
            first: stream,
            sink: stream,
            clotted: false,
            at: surface.point_position(&point),
            state: SourceState::Open,
            pressed: None,
            reform: None,
            gaps: Vec::new(),
            wake: 0,
        });
        self.event(EventKind::Cut, stream, 0.0, None);
        Ok(stream)
    }

    fn start_stream(
        &mut self,
        surface: &Surface,
        at: SurfacePoint,
        source: u32,
        volume: f64,
    ) -> u32 {
        let mut front = Front::new(surface, at, self.options.gravity, &self.options, self.time);
        front.volume = volume;
        let id = self.streams.len() as u32;
        self.streams.push(Stream {
            front,
            source,
            pool: None,
            hanging: 0.0,
            spill: None,
            fed_path: false,
            base: id,
            rank: 0,
        });
        self.balls += 1;
        self.moving.push(id);
        self.pending.push(id);
        id
    }

    /// New gravity (the organ turned): fronts still moving turn, and every
    /// stopped front, pool and hanging drop runs again from where it is with its
    /// volume (one still at a minimum stops at once and pools again, re-levelled).
    pub fn set_gravity(&mut self, surface: &Surface, gravity: DVec3) -> Result<()> {
        check_gravity(gravity)?;
        let unit = |g| unit_direction(g).unwrap_or(DVec3::NEG_Y);
        if unit(gravity).dot(unit(self.options.gravity)) > 1.0 - 1e-12 {
            return Ok(());
        }
        self.settle_all();
        self.options.gravity = gravity;
        let max_steps = self.options.max_steps;
        for id in 0..self.streams.len() as u32 {
            let Some(stream) = self.streams.get_mut(id as usize) else {
                continue;
            };
            let resting = stream.front.stop;
            if resting == Some(Stop::Dry) {
                continue;
            }
            let held =
                stream.pool.take().map_or(0.0, |p| p.volume) + std::mem::take(&mut stream.hanging);
            stream.front.volume += held;
            stream.front.rewalk(surface, gravity, max_steps);
            stream.spill = None;
            if resting.is_some() {
                self.moving.push(id);
                if held > 0.0 {
                    self.event(EventKind::Drain, id, held, None);
                }
            }
        }
        // Every wound feeds its first stream again; resting ones wake as they stop.
        // Cleared stretches no longer lie on the paths blood takes: none re-forms.
        self.waking.clear();
        for source in &mut self.sources {
            source.sink = source.first;
            source.gaps.clear();
            if let Some(r) = source.reform.take() {
                if let Some(stream) = self.streams.get_mut(r as usize) {
                    stream.front.until = f64::INFINITY;
                }
            }
        }
        Ok(())
    }

    /// Advances everything by `dt` seconds.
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
        let end = self.time + dt;
        self.feed_moving(end);
        let stopped = self.advance_fronts(surface, dt);
        self.time = end;
        self.rest_stopped(surface, &stopped);
        self.rejoin_reformed(surface);
        self.wake_until(surface, end);
        self.fly_drops(surface, end);
        self.mark_clots();
        Ok(())
    }

    /// Wounds whose blood reaches a moving front pour this step's volume into it
    /// (found from the moving fronts: resting wounds are not visited).
    fn feed_moving(&mut self, end: f64) {
        for &id in &self.moving {
            let Some(stream) = self.streams.get_mut(id as usize) else {
                continue;
            };
            let Some(source) = self.sources.get_mut(stream.source as usize) else {
                continue;
            };
            if source.feeds() == id {
                stream.front.volume += source.bleed_until(end);
            }
        }
    }

    /// Moves every moving front by `dt`; the streams that stopped.
    fn advance_fronts(&mut self, surface: &Surface, dt: f64) -> Vec<u32> {
        let down = self.down();
        let (streams, pending, sources) = (&mut self.streams, &mut self.pending, &self.sources);
        let options = &self.options;
        let (time, mut laid) = (self.time, 0);
        let mut stopped = Vec::new();
        self.moving.retain(|&id| {
            let Some(stream) = streams.get_mut(id as usize) else {
                return false;
            };
            let source = sources.get(stream.source as usize);
            let pace = Pace {
                options,
                flow: source.map_or(0.0, |s| s.factor() * s.flow.rate_at(time - s.born)),
                time,
                down,
                fed: source.is_some_and(|s| s.state == SourceState::Open && s.feeds() == id),
            };
            let front = &mut stream.front;
            let before = front.balls.len();
            front.advance(surface, &pace, dt);
            laid += front.balls.len() - before;
            if !front.queued && front.balls.len() > front.sent {
                front.queued = true;
                pending.push(id);
            }
            if front.stop.is_some() {
                stopped.push(id);
            }
            front.stop.is_none()
        });
        self.balls += laid;
        // A re-forming stream that stops early rejoins instead (`rejoin_reformed`).
        stopped.retain(|&id| !self.is_reforming(id));
        for &id in &stopped {
            let stop = self.streams.get(id as usize).and_then(|s| s.front.stop);
            self.event(EventKind::Stop, id, 0.0, stop);
            self.begin_rest(surface, id);
        }
        stopped
    }

    /// A front that just stopped: a pool at a minimum or flat, a hanging drop at an
    /// overhang or edge; its wound's blood gathers there from now on.
    fn begin_rest(&mut self, surface: &Surface, id: u32) {
        let down = self.down();
        let Some(stream) = self.streams.get_mut(id as usize) else {
            return;
        };
        let volume = std::mem::take(&mut stream.front.volume);
        match stream.front.stop {
            Some(Stop::Boundary | Stop::Overhang) => stream.hanging += volume,
            Some(Stop::Dry) => stream.front.volume = volume,
            _ => {
                let point = surface.closest_point(stream.front.here().0);
                if stream.pool.is_none() {
                    stream.pool = Pool::new(surface, point, down);
                }
                match stream.pool.as_mut() {
                    Some(pool) => {
                        pool.volume += volume;
                        let held = pool.volume;
                        self.event(EventKind::Pool, id, held, None);
                    }
                    // The water side faces down here: it hangs and drips instead.
                    None => {
                        stream.front.stop = Some(Stop::Overhang);
                        stream.hanging += volume;
                    }
                }
            }
        }
        self.settle_stream(surface, id);
    }

    /// Wounds whose blood reached a front that stopped this step: from now on it
    /// rests there, and they wake when it next acts.
    fn rest_stopped(&mut self, surface: &Surface, stopped: &[u32]) {
        for &id in stopped {
            let source = self.streams.get(id as usize).map(|s| s.source);
            let fed = source
                .and_then(|s| self.sources.get(s as usize))
                .is_some_and(|s| s.sink == id);
            if let (Some(source), true) = (source, fed) {
                self.schedule(surface, source);
            }
        }
    }

    /// Puts a wound whose sink rests in the wake-up queue at the time its sink
    /// next acts (its pool fills, its drop lets go), bringing its volume up to now.
    fn schedule(&mut self, surface: &Surface, source: u32) {
        let now = self.time;
        let Some(s) = self.sources.get_mut(source as usize) else {
            return;
        };
        let poured = s.bleed_until(now);
        let sink = s.sink;
        self.pour(sink, poured);
        self.settle_stream(surface, sink);
        let room = self.room(sink);
        let Some(s) = self.sources.get(source as usize) else {
            return;
        };
        if s.reform.is_some() {
            return;
        }
        if let Some(when) = next_time(s, room, now) {
            self.waking.push(Reverse((Time(when), source, s.wake)));
        }
    }

    /// Volume that arrives at a resting stream.
    fn pour(&mut self, id: u32, volume: f64) {
        let Some(stream) = self.streams.get_mut(id as usize) else {
            return;
        };
        match (&mut stream.pool, stream.front.stop) {
            (Some(pool), _) => pool.volume += volume,
            (None, Some(Stop::Boundary | Stop::Overhang)) => stream.hanging += volume,
            (None, _) => stream.front.volume += volume,
        }
    }

    /// Room before a resting stream next acts: its pool's, or its hanging drop's.
    fn room(&self, id: u32) -> f64 {
        let Some(stream) = self.streams.get(id as usize) else {
            return f64::INFINITY;
        };
        match &stream.pool {
            Some(pool) if pool.is_full() => 0.0,
            Some(pool) => (pool.capacity - pool.volume).max(0.0),
            None if stream
                .front
                .stop
                .is_some_and(|s| matches!(s, Stop::Boundary | Stop::Overhang)) =>
            {
                let v = self.detach_volume(stream);
                if stream.hanging >= v * (1.0 - 1e-9) {
                    0.0
                } else {
                    v - stream.hanging
                }
            }
            None => f64::INFINITY,
        }
    }

    fn detach_volume(&self, stream: &Stream) -> f64 {
        let pull = match stream.front.stop {
            Some(Stop::Overhang) => stream.front.here().1.dot(self.down()).max(0.2),
            _ => 1.0,
        };
        detach_volume(pull, self.options.contact_angle, self.options.detach_bond)
    }

    /// Overflow of a resting stream: a full pool spills into a stream from its rim,
    /// a heavy hanging drop lets go. Repeats while there is enough.
    fn settle_stream(&mut self, surface: &Surface, id: u32) {
        for _ in 0..1000 {
            let Some(stream) = self.streams.get(id as usize) else {
                return;
            };
            if let Some(pool) = &stream.pool {
                // Full to within rounding spills: waiting for the last ulp could take
                // for ever once the wound has clotted.
                if pool.is_full() {
                    self.spill(surface, id);
                }
                return;
            }
            if !matches!(stream.front.stop, Some(Stop::Boundary | Stop::Overhang)) {
                return;
            }
            let v = self.detach_volume(stream);
            // Within rounding of the detach volume counts: the wake-up time was
            // found for exactly this volume.
            if stream.hanging < v * (1.0 - 1e-9) {
                return;
            }
            self.release_drop(id, v.min(stream.hanging));
        }
    }

    fn release_drop(&mut self, id: u32, volume: f64) {
        let down = self.down();
        let time = self.time;
        let Some(stream) = self.streams.get_mut(id as usize) else {
            return;
        };
        stream.hanging -= volume;
        let radius = (3.0 * volume / (4.0 * std::f64::consts::PI)).cbrt();
        let origin = stream.front.here().0 + down * radius;
        self.drops.push(FallingDrop::new(
            origin,
            time,
            DVec3::ZERO,
            volume,
            stream.source,
        ));
        self.event(EventKind::Drip, id, volume, None);
    }

    fn spill(&mut self, surface: &Surface, id: u32) {
        let Some(stream) = self.streams.get_mut(id as usize) else {
            return;
        };
        let Some(pool) = stream.pool.as_mut() else {
            return;
        };
        let excess = (pool.volume - pool.capacity).max(0.0);
        let (Some(at), source) = (pool.spill, stream.source) else {
            // A sealed component filled to its top: it holds what comes.
            pool.capacity = f64::INFINITY;
            return;
        };
        pool.volume = pool.volume.min(pool.capacity);
        let downstream = match stream.spill {
            Some(d) => d,
            None => {
                let d = self.start_stream(surface, at, source, 0.0);
                if let Some(stream) = self.streams.get_mut(id as usize) {
                    stream.spill = Some(d);
                }
                d
            }
        };
        if let Some(d) = self.streams.get_mut(downstream as usize) {
            d.front.volume += excess;
            d.fed_path = true;
        }
        let rank = self.streams.get(id as usize).map_or(0, |s| s.rank);
        if let Some(d) = self.streams.get_mut(downstream as usize) {
            if d.base == downstream {
                d.rank = rank + 1;
            }
        }
        self.revive(downstream);
        if let Some(s) = self.sources.get_mut(source as usize) {
            if s.sink == id {
                s.sink = downstream;
            }
        }
        self.event(EventKind::Spill, downstream, excess, None);
    }

    /// Wakes resting wounds due by `end`, at their own times, in order.
    fn wake_until(&mut self, surface: &Surface, end: f64) {
        // Each wake-up moves its wound at least `MIN_WAKE` on, so this ends; the
        // cap only guards against a wound whose every wake-up acts at once.
        for _ in 0..MAX_WAKES_PER_STEP {
            let Some(&Reverse((Time(when), source, wake))) = self.waking.peek() else {
                break;
            };
            if when > end {
                break;
            }
            self.waking.pop();
            if self
                .sources
                .get(source as usize)
                .is_none_or(|s| s.wake != wake)
            {
                continue;
            }
            // Acts at its own time within the step (events say when).
            let end = self.time;
            self.time = when;
            self.schedule(surface, source);
            self.time = end;
        }
    }

    /// Brings every resting wound's volume up to now (before gravity turns).
    fn settle_all(&mut self) {
        let now = self.time;
        for i in 0..self.sources.len() {
            let Some(s) = self.sources.get_mut(i) else {
                continue;
            };
            let v = s.bleed_until(now);
            let sink = s.sink;
            self.pour(sink, v);
        }
    }

    fn fly_drops(&mut self, surface: &Surface, end: f64) {
        let down = self.down();
        let floor = self.options.floor;
        let mut landed = Vec::new();
        self.drops
            .retain_mut(|drop| match drop.fly(surface, down, floor.as_ref(), end) {
                Some(landing) => {
                    landed.push((*drop, landing));
                    false
                }
                None => true,
            });
        for (drop, landing) in landed {
            self.land(surface, drop, landing);
        }
    }

    fn land(&mut self, surface: &Surface, drop: FallingDrop, landing: Landing) {
        match landing {
            Landing::Organ {
                point,
                position,
                time,
            } => {
                let id = self.start_stream(surface, point, drop.source, drop.volume);
                self.record(
                    time,
                    EventKind::Land,
                    id,
                    drop.source,
                    position,
                    drop.volume,
                );
            }
            Landing::Floor { position, time } => {
                self.on_floor += drop.volume;
                self.record(
                    time,
                    EventKind::Floor,
                    NO_ID,
                    drop.source,
                    position,
                    drop.volume,
                );
            }
            Landing::Lost { position, time } => {
                self.lost += drop.volume;
                self.record(
                    time,
                    EventKind::Lost,
                    NO_ID,
                    drop.source,
                    position,
                    drop.volume,
                );
            }
        }
    }

    fn mark_clots(&mut self) {
        let time = self.time;
        let mut clotted = Vec::new();
        for (i, s) in self.sources.iter_mut().enumerate() {
            if !s.clotted
                && s.state == SourceState::Open
                && s.flow.rate > 0.0
                && s.flow.rate_at(time - s.born) < 0.05 * s.flow.rate
            {
                // A pulsing wound dips every beat; only the clotting envelope counts.
                let envelope = s.flow.rate
                    * (-(std::f64::consts::LN_2 / s.flow.clot_half_life) * (time - s.born)).exp();
                if envelope < 0.05 * s.flow.rate {
                    s.clotted = true;
                    clotted.push(i as u32);
                }
            }
        }
        for source in clotted {
            let stream = self.sources.get(source as usize).map_or(0, |s| s.sink);
            self.event(EventKind::Clot, stream, 0.0, None);
        }
    }

    /// An upper bound on the balls a step of `dt` lays: no front is faster than
    /// c1 (or its current speed), and a ball is laid every `ball_spacing`.
    fn most_balls_in(&self, dt: f64) -> f64 {
        let o = &self.options;
        let fronts = self
            .moving
            .iter()
            .filter_map(|&id| self.streams.get(id as usize));
        let moving: f64 = fronts
            .map(|s| (s.front.speed.max(o.speed.c1) * dt / o.ball_spacing).ceil() + 1.0)
            .sum();
        // Drops that land start streams: one ball each.
        moving + self.drops.len() as f64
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

    /// An event about a stream, where its front is now.
    fn event(&mut self, kind: EventKind, stream: u32, volume: f64, stop: Option<Stop>) {
        let of = self.streams.get(stream as usize);
        let (source, at) = of.map_or((0, DVec3::ZERO), |s| (s.source, s.front.here().0));
        self.record(self.time, kind, stream, source, at, volume);
        if let Some(last) = self.events.last_mut() {
            last.stop = stop;
        }
    }

    /// An event at a given time and place (a landing within the step).
    fn record(
        &mut self,
        time: f64,
        kind: EventKind,
        stream: u32,
        source: u32,
        at: DVec3,
        volume: f64,
    ) {
        self.events.push(Event {
            time,
            kind,
            stream,
            source,
            position: at.to_array(),
            volume: ml(volume),
            stop: None,
            radius: None,
            factor: None,
        });
    }

    /// Events since the last call, in order.
    pub fn take_events(&mut self) -> Vec<Event> {
        std::mem::take(&mut self.events)
    }

    /// Where all the blood is now, in mL. Resting wounds are brought up to now
    /// in a copy: asking changes nothing.
    pub fn ledger(&self) -> Ledger {
        let mut l = Ledger::default();
        for s in &self.sources {
            let unsettled = self.unsettled(s);
            l.bled += s.bled + unsettled;
            let sink = self.streams.get(s.sink as usize);
            match sink.map(|st| (st.pool.is_some(), st.front.stop)) {
                Some((true, _)) => l.pools += unsettled,
                Some((false, Some(Stop::Boundary | Stop::Overhang))) => l.hanging += unsettled,
                _ => l.fronts += unsettled,
            }
        }
        for st in &self.streams {
            l.groove += st.front.groove;
            l.fronts += st.front.volume;
            l.pools += st.pool.as_ref().map_or(0.0, |p| p.volume);
            l.hanging += st.hanging;
        }
        l.in_flight = self.drops.iter().map(|d| d.volume).sum();
        l.on_floor = self.on_floor;
        l.lost = self.lost;
        l.suctioned = self.suctioned;
        l.blotted = self.blotted;
        l.removed = self.removed;
        l.on_tissue = l.groove + l.fronts + l.pools + l.hanging;
        let to_ml = |v: &mut f64| *v = ml(*v);
        for v in [
            &mut l.bled,
            &mut l.groove,
            &mut l.fronts,
            &mut l.pools,
            &mut l.hanging,
            &mut l.on_tissue,
            &mut l.in_flight,
            &mut l.on_floor,
            &mut l.lost,
            &mut l.suctioned,
            &mut l.blotted,
            &mut l.removed,
        ] {
            to_ml(v);
        }
        l
    }

    /// The pool of a stream, if its front stopped in one.
    pub fn pool(&self, stream: u32) -> Result<Option<PoolShape>> {
        let s = self.stream(stream)?;
        let arriving = self
            .sources
            .iter()
            .filter(|w| w.sink == stream)
            .map(|w| self.unsettled(w))
            .sum::<f64>();
        Ok(s.pool.as_ref().map(|p| p.shape(p.volume + arriving)))
    }

    /// What a resting wound has bled since it was last brought up to date.
    fn unsettled(&self, s: &Source) -> f64 {
        s.factor()
            * (s.flow.bled_by(self.time - s.born) - s.flow.bled_by(s.settled - s.born)).max(0.0)
    }

    /// Drops in flight: position, velocity and volume (m³) now.
    pub fn falling_drops(&self) -> Vec<(DVec3, DVec3, f64)> {
        let g = self.down() * crate::film::GRAVITY;
        self.drops
            .iter()
            .map(|d| {
                let t = self.time - d.released;
                (d.position_after(t, g), d.velocity_after(t, g), d.volume)
            })
            .collect()
    }

    /// Balls laid since the last call for this stream (the groove is static: none is sent twice).
    pub fn take_new_balls(&mut self, stream: u32) -> Result<&[Ball]> {
        let front = &mut self.stream_mut(stream)?.front;
        let start = front.sent;
        front.sent = front.balls.len();
        Ok(front.balls.get(start..).unwrap_or_default())
    }

    /// Every stream's balls laid since they were last taken, in one pass over
    /// only the streams that have some: `(stream, balls)` pairs.
    pub fn take_all_new_balls(&mut self) -> Vec<(u32, &[Ball])> {
        let mut ids = std::mem::take(&mut self.pending);
        ids.sort_unstable();
        let mut taken = Vec::with_capacity(ids.len());
        for &id in &ids {
            if let Some(stream) = self.streams.get_mut(id as usize) {
                let front = &mut stream.front;
                taken.push((id, front.sent));
                front.sent = front.balls.len();
                front.queued = false;
            }
        }
        taken
            .into_iter()
            .filter_map(|(id, start)| {
                let balls = self.streams.get(id as usize)?.front.balls.get(start..)?;
                (!balls.is_empty()).then_some((id, balls))
            })
            .collect()
    }

    /// The whole track laid so far.
    pub fn balls(&self, stream: u32) -> Result<&[Ball]> {
        Ok(&self.stream(stream)?.front.balls)
    }

    pub fn droplet(&self, stream: u32) -> Result<Droplet> {
        let s = self.stream(stream)?;
        let (position, normal) = s.front.here();
        let moving = s.front.stop.is_none();
        let direction = s
            .front
            .progress
            .map(|p| p.direction())
            .unwrap_or(DVec3::ZERO);
        let speed = if moving { s.front.speed } else { 0.0 };
        Ok(Droplet {
            position,
            velocity: direction * speed,
            speed,
            normal,
            radius: self.options.droplet_radius,
            travelled: s.front.travelled,
            stop: s.front.stop,
            volume: if s.hanging > 0.0 {
                s.hanging
            } else {
                s.front.volume
            },
        })
    }

    /// Removes every wound, stream, drop and event; time starts again at 0.
    pub fn clear(&mut self) {
        self.time = 0.0;
        self.sources.clear();
        self.streams.clear();
        self.drops.clear();
        self.balls = 0;
        self.moving.clear();
        self.pending.clear();
        self.waking.clear();
        self.on_floor = 0.0;
        self.lost = 0.0;
        self.suctioned = 0.0;
        self.blotted = 0.0;
        self.removed = 0.0;
        self.removed_balls.clear();
        self.events.clear();
    }

    /// Balls held by all streams together.
    pub fn ball_count(&self) -> usize {
        self.balls
    }

    fn stream(&self, id: u32) -> Result<&Stream> {
        self.streams
            .get(id as usize)
            .ok_or_else(|| unknown_stream(id, self.streams.len()))
    }

    fn stream_mut(&mut self, id: u32) -> Result<&mut Stream> {
        let count = self.streams.len();
        self.streams
            .get_mut(id as usize)
            .ok_or_else(|| unknown_stream(id, count))
    }
}

/// When the wound will have bled `room` more after `now` (bisection on its
/// monotone bled volume), or never (it clots before it gets there).
fn next_time(source: &Source, room: f64, now: f64) -> Option<f64> {
    let factor = source.factor();
    if !room.is_finite() || factor <= 0.0 {
        return None;
    }
    let bled = |t: f64| source.flow.bled_by(t - source.born);
    let target = bled(now) + room / factor;
    // A clotting wound bleeds a finite total: it may never get there.
    if source.flow.clot_half_life.is_finite() && bled(now + 1e12) < target {
        return None;
    }
    if room <= 0.0 {
        return Some(later(now, MIN_WAKE));
    }
    let mut high = later(now, 1e-3);
    for _ in 0..200 {
        if bled(high) >= target {
            break;
        }
        high = now + (high - now) * 2.0;
        if high - now > 1e9 {
            return None;
        }
    }
    let mut low = now;
    // To a microsecond (wake-up times need no more), or as close as f64 gets
    // after a very long simulated time: at most 80 halvings either way.
    for _ in 0..80 {
        if high - low <= 1e-6 {
            break;
        }
        let mid = 0.5 * (low + high);
        if bled(mid) < target {
            low = mid;
        } else {
            high = mid;
        }
    }
    Some(high.max(later(now, MIN_WAKE)))
}

/// `now + gap`, and at least one part in 10¹² later: far out in simulated time a
/// microsecond is below f64's resolution and would not move the clock.
fn later(now: f64, gap: f64) -> f64 {
    now + gap.max(now.abs() * 1e-12)
}

/// Wake-ups of one resting wound are at least this far apart, seconds.
const MIN_WAKE: f64 = 1e-6;
const MAX_WAKES_PER_STEP: usize = 1 << 20;

fn unknown_stream(id: u32, count: usize) -> Error {
    Error::argument(format!("no bleeding source {id} (there are {count})"))
}
