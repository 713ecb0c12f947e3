//! A cleared stretch of groove re-forms while its wound bleeds. Suction or gauze
//! that takes groove balls off a wound's path (its first stream, its spills, or
//! a stream re-forming one of those) leaves a gap; the wound's blood then runs
//! into a new front that starts at the gap's upstream end and walks the same
//! descent, re-laying the groove, until it has covered the gap. There it joins
//! the flow below (the stream the wound fed before: a front, a pool, a hanging
//! drop), which ran on what it carried meanwhile. A wound re-forms one stretch
//! at a time, the most upstream first; a stretch cleared again while it re-forms
//! restarts or extends it. A clipped, cauterized or removed wound leaves its
//! cleared groove clear, and so does a landed drop's stream (no flow feeds it).

use super::{Ball, Bleeding, EventKind, SourceState};
use crate::surface::Surface;
use crate::walk::Stop;
use glam::DVec3;

/// A re-forming stream walks this far past the last cleared ball (meters), so
/// that rounding in its travelled length still lays that ball.
const SLACK: f64 = 1e-9;

/// A cleared stretch of the track of stream `base`: arcs `from..=to` (meters
/// along it), starting at `start`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Gap {
    pub base: u32,
    pub from: f64,
    pub to: f64,
    pub start: DVec3,
}

impl Gap {
    pub fn of(base: u32, ball: &Ball) -> Gap {
        Gap {
            base,
            from: ball.arc,
            to: ball.arc,
            start: ball.centre,
        }
    }

    /// Grows to hold `other` too.
    pub fn merge(&mut self, other: &Gap) {
        if other.from < self.from {
            self.from = other.from;
            self.start = other.start;
        }
        self.to = self.to.max(other.to);
    }
}

impl Bleeding {
    /// The stream is re-forming a stretch for its wound now.
    pub(super) fn is_reforming(&self, id: u32) -> bool {
        self.streams
            .get(id as usize)
            .and_then(|s| self.sources.get(s.source as usize))
            .is_some_and(|w| w.reform == Some(id))
    }

    /// A stretch of wound `w`'s path was cleared: it re-forms (or waits for the
    /// stretch re-forming now).
    pub(super) fn cleared(&mut self, surface: &Surface, w: u32, gap: Gap) {
        let (gravity, max_steps) = (self.options.gravity, self.options.max_steps);
        let Some(source) = self.sources.get(w as usize) else {
            return;
        };
        if source.state != SourceState::Open {
            return;
        }
        let reform = source.reform;
        if let Some(stream) = reform.and_then(|r| self.streams.get_mut(r as usize)) {
            if stream.base == gap.base {
                let front = &mut stream.front;
                let end = (front.offset + front.until - SLACK).max(gap.to);
                if gap.from < front.offset + front.travelled - SLACK {
                    let start = surface.closest_point(gap.start);
                    front.restart(surface, start, gravity, max_steps, gap.from);
                }
                front.until = end - front.offset + SLACK;
                return;
            }
        }
        let Some(source) = self.sources.get_mut(w as usize) else {
            return;
        };
        match source.gaps.iter_mut().find(|g| g.base == gap.base) {
            Some(g) => g.merge(&gap),
            None => source.gaps.push(gap),
        }
        if reform.is_none() {
            self.start_reform(surface, w);
        }
    }

    /// Starts re-forming wound `w`'s most upstream cleared stretch, if it has one.
    pub(super) fn start_reform(&mut self, surface: &Surface, w: u32) {
        let Some(source) = self.sources.get(w as usize) else {
            return;
        };
        if source.reform.is_some() || source.state != SourceState::Open {
            return;
        }
        let rank = |g: &Gap| {
            self.streams
                .get(g.base as usize)
                .map_or(u32::MAX, |b| b.rank)
        };
        let first = source
            .gaps
            .iter()
            .enumerate()
            .min_by(|(_, a), (_, b)| {
                (rank(a), a.from)
                    .partial_cmp(&(rank(b), b.from))
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .map(|(i, g)| (i, *g, rank(g)));
        let Some((i, gap, rank)) = first else {
            return;
        };
        if let Some(source) = self.sources.get_mut(w as usize) {
            source.gaps.swap_remove(i);
        }
        // At the ball limit the stretch stays clear.
        if self.check_room(1).is_err() {
            return;
        }
        self.settle_wound(surface, w);
        let id = self.start_stream(surface, surface.closest_point(gap.start), w, 0.0);
        if let Some(stream) = self.streams.get_mut(id as usize) {
            stream.fed_path = true;
            stream.base = gap.base;
            stream.rank = rank;
            stream.front.offset = gap.from;
            stream.front.until = gap.to - gap.from + SLACK;
            if let Some(ball) = stream.front.balls.first_mut() {
                ball.arc = gap.from;
            }
        }
        if let Some(source) = self.sources.get_mut(w as usize) {
            source.reform = Some(id);
            source.wake = source.wake.wrapping_add(1);
        }
        self.event(EventKind::Reform, id, 0.0, None);
    }

    /// Re-forming streams that covered their stretch (or stopped short of it)
    /// join the flow below.
    pub(super) fn rejoin_reformed(&mut self, surface: &Surface) {
        for w in 0..self.sources.len() as u32 {
            let Some(r) = self.sources.get(w as usize).and_then(|s| s.reform) else {
                continue;
            };
            let done = self
                .streams
                .get(r as usize)
                .is_none_or(|s| s.front.stop.is_some() || s.front.reached());
            if done {
                self.rejoin(surface, w, r);
            }
        }
    }

    fn rejoin(&mut self, surface: &Surface, w: u32, r: u32) {
        let mut volume = 0.0;
        if let Some(stream) = self.streams.get_mut(r as usize) {
            volume = std::mem::take(&mut stream.front.volume);
            stream.front.stop.get_or_insert(Stop::Dry);
        }
        self.moving.retain(|&m| m != r);
        let Some(source) = self.sources.get_mut(w as usize) else {
            return;
        };
        source.reform = None;
        source.wake = source.wake.wrapping_add(1);
        let sink = source.sink;
        self.pour(sink, volume);
        self.revive(sink);
        self.event(EventKind::Rejoin, r, volume, None);
        if self
            .streams
            .get(sink as usize)
            .is_some_and(|s| s.front.stop.is_some())
        {
            self.schedule(surface, w);
        }
        self.start_reform(surface, w);
    }

    /// A front that stopped because its blood was spent walks on when blood reaches it.
    pub(super) fn revive(&mut self, id: u32) {
        let Some(stream) = self.streams.get_mut(id as usize) else {
            return;
        };
        if stream.front.stop == Some(Stop::Dry) && !stream.front.reached() {
            stream.front.stop = None;
            if !self.moving.contains(&id) {
                self.moving.push(id);
            }
        }
    }

    /// Brings wound `w`'s blood up to now, where it goes (a resting pool may spill).
    pub(super) fn settle_wound(&mut self, surface: &Surface, w: u32) {
        let now = self.time;
        let Some(source) = self.sources.get_mut(w as usize) else {
            return;
        };
        let volume = source.bleed_until(now);
        let feed = source.feeds();
        self.pour(feed, volume);
        self.settle_stream(surface, feed);
    }

    /// Wound `w`'s rate or its resting blood changed: its queued wake-up is stale.
    pub(super) fn reschedule(&mut self, surface: &Surface, w: u32) {
        let Some(source) = self.sources.get_mut(w as usize) else {
            return;
        };
        source.wake = source.wake.wrapping_add(1);
        let feed = source.feeds();
        if self
            .streams
            .get(feed as usize)
            .is_some_and(|s| s.front.stop.is_some())
        {
            self.schedule(surface, w);
        }
    }
}
