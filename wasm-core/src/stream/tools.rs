//! The surgeon's tools on the blood. Suction and gauze take what lies within a
//! radius, nearest first, up to a volume (suction: its rate times the frame;
//! gauze: what it can still soak up); pressure scales a wound's rate while held;
//! a clip or cautery stops a wound for good; a cut can be removed with all its
//! blood. What leaves the tissue goes to the ledger's `suctioned`, `blotted` or
//! `removed`, so it balances at every step, and every action is an event.
//!
//! Tools name a wound by any of its streams' ids (what `add_source` returned,
//! or a spill's): they act on the wound that stream's blood came from.

use super::ledger::ml;
use super::reform::Gap;
use super::{Ball, Bleeding, EventKind, NO_ID};
use crate::error::{Error, Result};
use crate::flow::vibe_grade;
use crate::surface::Surface;
use crate::walk::Stop;
use glam::DVec3;

/// Whether a wound still bleeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SourceState {
    Open,
    Clipped,
    Cauterized,
    Removed,
}

/// What takes blood away within a radius.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tool {
    Suction,
    Gauze,
}

/// What a suction, a gauze or a removed cut took, mL; `balls`: groove balls.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Removed {
    pub total: f64,
    pub groove: f64,
    pub fronts: f64,
    pub pools: f64,
    pub hanging: f64,
    pub in_flight: f64,
    pub balls: u32,
}

impl Removed {
    /// m³ added up, in mL.
    fn in_ml(self) -> Removed {
        Removed {
            total: ml(self.groove + self.fronts + self.pools + self.hanging + self.in_flight),
            groove: ml(self.groove),
            fronts: ml(self.fronts),
            pools: ml(self.pools),
            hanging: ml(self.hanging),
            in_flight: ml(self.in_flight),
            balls: self.balls,
        }
    }
}

/// A wound as a panel shows it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "camelCase")]
pub struct SourceInfo {
    /// Its first stream's id (what `add_source` returned).
    pub id: u32,
    /// Where it was cut.
    pub position: [f64; 3],
    pub state: SourceState,
    /// The pressure's factor while pressed.
    pub pressed: Option<f64>,
    /// mL/min now, pressure and clotting included (a pulsing bleed's mean over a beat).
    pub rate: f64,
    /// VIBe grade of that rate (`flow::vibe_grade`).
    pub grade: u8,
    /// mL bled since the cut.
    pub bled: f64,
    pub clotted: bool,
}

/// Something within reach of a tool.
#[derive(Debug, Clone, Copy)]
enum Spot {
    Ball(u32, usize),
    Front(u32),
    Hanging(u32),
    Pool(u32),
    Drop(usize),
}

/// Radius of a drop of `volume` m³.
fn drop_radius(volume: f64) -> f64 {
    (3.0 * volume.max(0.0) / (4.0 * std::f64::consts::PI)).cbrt()
}

fn check_reach(centre: DVec3, radius: f64, most_ml: f64, what: &str) -> Result<()> {
    if !centre.is_finite() {
        return Err(Error::argument(format!(
            "{what} position must be finite, got {centre:?}"
        )));
    }
    if !(radius.is_finite() && radius > 0.0) {
        return Err(Error::argument(format!(
            "{what} radius must be a positive length (m), got {radius}"
        )));
    }
    if !(most_ml.is_finite() && most_ml >= 0.0) {
        return Err(Error::argument(format!(
            "{what} volume must be finite mL >= 0, got {most_ml}"
        )));
    }
    Ok(())
}

impl Bleeding {
    /// Suction at `centre`: takes up to `most_ml` of the blood within `radius`
    /// (groove balls whose centres are inside, pools, front and hanging drops
    /// and falling drops that reach inside), nearest first. A groove ball is
    /// taken whole or not at all.
    pub fn suction(
        &mut self,
        surface: &Surface,
        centre: DVec3,
        radius: f64,
        most_ml: f64,
    ) -> Result<Removed> {
        check_reach(centre, radius, most_ml, "suction")?;
        Ok(self.take(surface, Tool::Suction, centre, radius, most_ml * 1e-6))
    }

    /// Gauze pressed at `centre`: soaks up to `capacity_ml` (what it can still
    /// hold) of the blood within `radius`, as suction does.
    pub fn blot(
        &mut self,
        surface: &Surface,
        centre: DVec3,
        radius: f64,
        capacity_ml: f64,
    ) -> Result<Removed> {
        check_reach(centre, radius, capacity_ml, "gauze")?;
        Ok(self.take(surface, Tool::Gauze, centre, radius, capacity_ml * 1e-6))
    }

    fn take(&mut self, surface: &Surface, tool: Tool, c: DVec3, r: f64, most: f64) -> Removed {
        // Resting wounds' blood so far lies in their pools and drops.
        self.settle_all();
        let mut spots = self.spots_within(c, r);
        spots.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (mut left, mut out) = (most, Removed::default());
        let (mut balls, mut touched) = (Vec::new(), Vec::new());
        for (_, spot, volume) in spots {
            if let Spot::Ball(stream, i) = spot {
                if volume <= left {
                    left -= volume;
                    out.groove += volume;
                    balls.push((stream, i));
                }
                continue;
            }
            let v = volume.min(left);
            if v <= 0.0 {
                continue;
            }
            left -= v;
            self.take_from(spot, v, &mut out, &mut touched);
        }
        self.drops.retain(|d| d.volume > 0.0);
        let gaps = self.remove_balls(balls);
        out.balls = gaps.1;
        let total = out.groove + out.fronts + out.pools + out.hanging + out.in_flight;
        match tool {
            Tool::Suction => self.suctioned += total,
            Tool::Gauze => self.blotted += total,
        }
        for stream in touched {
            if let Some(w) = self.streams.get(stream as usize).map(|s| s.source) {
                self.refill_first(stream, w);
                self.reschedule(surface, w);
            }
        }
        for (w, gap) in gaps.0 {
            self.cleared(surface, w, gap);
        }
        let kind = match tool {
            Tool::Suction => EventKind::Suction,
            Tool::Gauze => EventKind::Gauze,
        };
        self.record(self.time, kind, NO_ID, NO_ID, c, total);
        if let Some(last) = self.events.last_mut() {
            last.radius = Some(r);
        }
        out.in_ml()
    }

    /// Everything within reach: (distance, what, volume m³).
    fn spots_within(&self, c: DVec3, r: f64) -> Vec<(f64, Spot, f64)> {
        let mut out = Vec::new();
        let droplet = self.options.droplet_radius;
        for (id, stream) in self.streams.iter().enumerate() {
            let id = id as u32;
            let balls = match stream.front.may_reach(c, r) {
                true => stream.front.balls.as_slice(),
                false => &[],
            };
            for (i, ball) in balls.iter().enumerate() {
                let d = ball.centre.distance(c);
                if d <= r {
                    out.push((d, Spot::Ball(id, i), ball.volume));
                }
            }
            let d = stream.front.here().0.distance(c);
            if stream.front.volume > 0.0 && d <= r + droplet {
                out.push((d, Spot::Front(id), stream.front.volume));
            }
            if stream.hanging > 0.0 && d <= r + drop_radius(stream.hanging) {
                out.push((d, Spot::Hanging(id), stream.hanging));
            }
            if let Some(pool) = stream.pool.as_ref().filter(|p| p.volume > 0.0) {
                let reach = (pool.shape(pool.volume).area / std::f64::consts::PI).sqrt();
                if d <= r + reach {
                    out.push((d, Spot::Pool(id), pool.volume));
                }
            }
        }
        let g = self.down() * crate::film::GRAVITY;
        for (i, drop) in self.drops.iter().enumerate() {
            let d = drop
                .position_after(self.time - drop.released, g)
                .distance(c);
            if d <= r + drop_radius(drop.volume) {
                out.push((d, Spot::Drop(i), drop.volume));
            }
        }
        out
    }

    /// A pool drained below full on wound `w`'s way to where its blood goes now
    /// (it filled and spilled on): the wound's blood fills it again first, and
    /// the streams below run on what they carry until it spills again.
    fn refill_first(&mut self, pool: u32, w: u32) {
        let Some(source) = self.sources.get(w as usize) else {
            return;
        };
        let (sink, mut at) = (source.sink, source.first);
        let full = |b: &Self, id: u32| {
            b.streams
                .get(id as usize)
                .and_then(|s| s.pool.as_ref())
                .is_none_or(|p| p.is_full())
        };
        if sink == pool || full(self, pool) {
            return;
        }
        for _ in 0..self.streams.len() {
            if at == sink {
                return;
            }
            if at == pool {
                if let Some(source) = self.sources.get_mut(w as usize) {
                    source.sink = pool;
                }
                return;
            }
            match self.streams.get(at as usize).and_then(|s| s.spill) {
                Some(next) => at = next,
                None => return,
            }
        }
    }

    /// Takes `v` m³ of a pool, drop or front.
    fn take_from(&mut self, spot: Spot, v: f64, out: &mut Removed, touched: &mut Vec<u32>) {
        let less = |x: &mut f64| *x = if v >= *x { 0.0 } else { *x - v };
        match spot {
            Spot::Front(id) => {
                if let Some(s) = self.streams.get_mut(id as usize) {
                    less(&mut s.front.volume);
                    out.fronts += v;
                }
            }
            Spot::Hanging(id) => {
                if let Some(s) = self.streams.get_mut(id as usize) {
                    less(&mut s.hanging);
                    out.hanging += v;
                    touched.push(id);
                }
            }
            Spot::Pool(id) => {
                if let Some(pool) = self
                    .streams
                    .get_mut(id as usize)
                    .and_then(|s| s.pool.as_mut())
                {
                    less(&mut pool.volume);
                    out.pools += v;
                    touched.push(id);
                }
            }
            Spot::Drop(i) => {
                if let Some(drop) = self.drops.get_mut(i) {
                    less(&mut drop.volume);
                    out.in_flight += v;
                }
            }
            Spot::Ball(..) => {}
        }
    }

    /// Takes these balls off their tracks; those the caller was given go to
    /// `removed_balls`. The cleared stretches of wounds' paths, and the count.
    fn remove_balls(&mut self, mut taken: Vec<(u32, usize)>) -> (Vec<(u32, Gap)>, u32) {
        taken.sort_unstable();
        let (mut gaps, mut count) = (Vec::new(), 0u32);
        for chunk in taken.chunk_by(|a, b| a.0 == b.0) {
            let Some(&(id, _)) = chunk.first() else {
                continue;
            };
            let Some(stream) = self.streams.get_mut(id as usize) else {
                continue;
            };
            let mut gone = vec![false; stream.front.balls.len()];
            for &(_, i) in chunk {
                if let Some(g) = gone.get_mut(i) {
                    *g = true;
                }
            }
            let front = &mut stream.front;
            let (sent, mut still_sent) = (front.sent, 0);
            let mut gap: Option<Gap> = None;
            let mut kept =
                Vec::with_capacity(front.balls.len() - chunk.len().min(front.balls.len()));
            for (i, (ball, gone)) in front.balls.drain(..).zip(gone).enumerate() {
                if !gone {
                    still_sent += usize::from(i < sent);
                    kept.push(ball);
                    continue;
                }
                front.groove -= ball.volume;
                count += 1;
                let here = Gap::of(stream.base, &ball);
                match gap.as_mut() {
                    Some(g) => g.merge(&here),
                    None => gap = Some(here),
                }
                if i < sent {
                    self.removed_balls.push((id, ball));
                }
            }
            front.groove = front.groove.max(0.0);
            front.balls = kept;
            front.sent = still_sent;
            if let (Some(gap), true) = (gap, stream.fed_path) {
                gaps.push((stream.source, gap));
            }
        }
        self.balls = self.balls.saturating_sub(count as usize);
        (gaps, count)
    }

    /// Balls taken away (suction, gauze, a removed cut) that `take_new_balls` or
    /// `take_all_new_balls` had given, since the last call: `(stream, ball)`,
    /// each exactly as it was given.
    pub fn take_removed_balls(&mut self) -> Vec<(u32, Ball)> {
        std::mem::take(&mut self.removed_balls)
    }

    /// The wound a stream's blood comes from, refusing an unknown or removed one.
    fn wound_of(&self, id: u32) -> Result<u32> {
        let w = self.stream(id)?.source;
        match self.sources.get(w as usize).map(|s| s.state) {
            Some(SourceState::Removed) => {
                Err(Error::argument(format!("bleeding source {id} was removed")))
            }
            Some(_) => Ok(w),
            None => Err(Error::argument(format!("no bleeding source {id}"))),
        }
    }

    /// Pressure on the wound of stream `id`: it bleeds `factor` (0 to 1) of its
    /// rate until released. Pressing again sets the new factor.
    pub fn press(&mut self, surface: &Surface, id: u32, factor: f64) -> Result<()> {
        if !(factor.is_finite() && (0.0..=1.0).contains(&factor)) {
            return Err(Error::argument(format!(
                "pressure factor must be in [0, 1] (the share of its rate a pressed wound \
                 still bleeds), got {factor}"
            )));
        }
        let w = self.wound_of(id)?;
        self.settle_wound(surface, w);
        if let Some(s) = self.sources.get_mut(w as usize) {
            s.pressed = Some(factor);
        }
        self.reschedule(surface, w);
        self.tool_event(EventKind::Pressure, w, 0.0);
        if let Some(last) = self.events.last_mut() {
            last.factor = Some(factor);
        }
        Ok(())
    }

    /// Lets go of the pressure: the wound bleeds at its own rate again (a wound
    /// not pressed is left as it is).
    pub fn release(&mut self, surface: &Surface, id: u32) -> Result<()> {
        let w = self.wound_of(id)?;
        if self
            .sources
            .get(w as usize)
            .is_none_or(|s| s.pressed.is_none())
        {
            return Ok(());
        }
        self.settle_wound(surface, w);
        if let Some(s) = self.sources.get_mut(w as usize) {
            s.pressed = None;
        }
        self.reschedule(surface, w);
        self.tool_event(EventKind::Release, w, 0.0);
        Ok(())
    }

    /// Clips the wound of stream `id`: it bleeds no more (blood already out runs on).
    pub fn clip(&mut self, surface: &Surface, id: u32) -> Result<()> {
        self.stop_for_good(surface, id, SourceState::Clipped, EventKind::Clip)
    }

    /// Burns the wound of stream `id` shut: as a clip; the event's position is
    /// the burn mark's.
    pub fn cauterize(&mut self, surface: &Surface, id: u32) -> Result<()> {
        self.stop_for_good(surface, id, SourceState::Cauterized, EventKind::Cautery)
    }

    fn stop_for_good(
        &mut self,
        surface: &Surface,
        id: u32,
        state: SourceState,
        kind: EventKind,
    ) -> Result<()> {
        let w = self.wound_of(id)?;
        if self
            .sources
            .get(w as usize)
            .is_some_and(|s| s.state != SourceState::Open)
        {
            return Ok(());
        }
        self.settle_wound(surface, w);
        if let Some(s) = self.sources.get_mut(w as usize) {
            s.state = state;
            s.gaps.clear();
        }
        self.reschedule(surface, w);
        self.tool_event(kind, w, 0.0);
        Ok(())
    }

    /// Removes the wound of stream `id` (undo a cut) with all its blood on the
    /// tissue and in the air; what reached the floor or was lost stays there.
    pub fn remove_source(&mut self, surface: &Surface, id: u32) -> Result<Removed> {
        let w = self.wound_of(id)?;
        self.settle_wound(surface, w);
        if let Some(s) = self.sources.get_mut(w as usize) {
            s.state = SourceState::Removed;
            s.pressed = None;
            s.reform = None;
            s.gaps.clear();
            s.wake = s.wake.wrapping_add(1);
        }
        let mut out = Removed::default();
        let mut count = 0usize;
        for (id, stream) in self.streams.iter_mut().enumerate() {
            if stream.source != w {
                continue;
            }
            let front = &mut stream.front;
            out.groove += std::mem::take(&mut front.groove);
            out.fronts += std::mem::take(&mut front.volume);
            out.pools += stream.pool.take().map_or(0.0, |p| p.volume);
            out.hanging += std::mem::take(&mut stream.hanging);
            count += front.balls.len();
            let sent = front.sent.min(front.balls.len());
            self.removed_balls
                .extend(front.balls.drain(..sent).map(|b| (id as u32, b)));
            front.balls.clear();
            front.sent = 0;
            front.stop = Some(Stop::Dry);
            stream.spill = None;
            stream.fed_path = false;
        }
        let streams = &self.streams;
        self.moving
            .retain(|&m| streams.get(m as usize).is_some_and(|s| s.source != w));
        self.drops.retain(|d| {
            let mine = d.source == w;
            if mine {
                out.in_flight += d.volume;
            }
            !mine
        });
        self.balls = self.balls.saturating_sub(count);
        out.balls = count as u32;
        let total = out.groove + out.fronts + out.pools + out.hanging + out.in_flight;
        self.removed += total;
        self.tool_event(EventKind::Remove, w, total);
        Ok(out.in_ml())
    }

    /// An event about wound `w`, at its cut.
    fn tool_event(&mut self, kind: EventKind, w: u32, volume: f64) {
        if let Some(s) = self.sources.get(w as usize) {
            let (first, at) = (s.first, s.at);
            self.record(self.time, kind, first, w, at, volume);
        }
    }

    /// Every wound as a panel shows it, in the order they were cut.
    pub fn sources(&self) -> Vec<SourceInfo> {
        self.sources
            .iter()
            .map(|s| {
                let rate =
                    s.factor() * s.flow.mean_rate_at(self.time - s.born) / crate::flow::ML_PER_MIN;
                SourceInfo {
                    id: s.first,
                    position: s.at.to_array(),
                    state: s.state,
                    pressed: s.pressed,
                    rate,
                    grade: vibe_grade(rate),
                    bled: ml(s.bled + self.unsettled(s)),
                    clotted: s.clotted,
                }
            })
            .collect()
    }

    /// The wound whose cut is nearest `at` within `radius` (not a removed one):
    /// its first stream's id.
    pub fn source_at(&self, at: DVec3, radius: f64) -> Result<Option<u32>> {
        if !(at.is_finite() && radius.is_finite() && radius >= 0.0) {
            return Err(Error::argument(format!(
                "sourceAt needs a finite point and a radius >= 0, got {at:?} and {radius}"
            )));
        }
        let near = self
            .sources
            .iter()
            .filter(|s| s.state != SourceState::Removed)
            .map(|s| (s.at.distance(at), s.first))
            .filter(|&(d, _)| d <= radius)
            .min_by(|a, b| a.0.total_cmp(&b.0));
        Ok(near.map(|(_, id)| id))
    }
}
