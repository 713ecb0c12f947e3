//! A whole walk timed by the speed law, at once: what `bloodstream trace` prints.

use super::check_gravity;
use crate::error::{Error, Result};
use crate::speed::SpeedLaw;
use crate::surface::Surface;
use crate::walk::{Keep, Segment, Stop, WalkOptions};
use glam::DVec3;
use std::cell::Cell;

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

/// A timed walk whose points and speeds went to a sink: the rest of a `TimedTrack`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimedEnds {
    pub start: DVec3,
    pub length: f64,
    pub time: f64,
    pub stop: Stop,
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
    // The start goes first; it is known once the walk is done.
    let (mut points, mut speeds) = (vec![DVec3::ZERO], Vec::new());
    let ends = timed_walk(surface, at, walk, law, max_time, |point, speed| {
        points.push(point);
        speeds.push(speed);
    })?;
    if let Some(first) = points.first_mut() {
        *first = ends.start;
    }
    Ok(TimedTrack {
        start: ends.start,
        points,
        speeds,
        length: ends.length,
        time: ends.time,
        stop: ends.stop,
        steps: ends.steps,
    })
}

/// `timed_trace`, handing the end point and mean speed of each segment to `sink` as
/// the walk goes (nothing collected). The speed law runs once per segment: the time
/// `keep` found for a whole segment is its duration; only a cut one is timed again.
pub fn timed_walk(
    surface: &Surface,
    at: DVec3,
    walk: &WalkOptions,
    law: &SpeedLaw,
    max_time: f64,
    mut sink: impl FnMut(DVec3, f64),
) -> Result<TimedEnds> {
    check_gravity(walk.gravity)?;
    if !at.is_finite() {
        return Err(Error::argument(format!(
            "trace start must be finite, got {at:?}"
        )));
    }
    // Shared by the two closures: the clock after the last segment `keep` saw, the
    // clock before it, and that segment's duration.
    let clock = Cell::new(Clock::default());
    let before = Cell::new(Clock::default());
    let duration = Cell::new(0.0);
    let cut_duration = Cell::new(None);
    // The length `keep` measured: a segment kept whole reaches `timed` unchanged.
    let kept_length = Cell::new(0.0);
    let (mut length, mut time) = (0.0, 0.0);
    let keep = |segment: &Segment| {
        let mut c = clock.get();
        before.set(c);
        let length = segment.length();
        kept_length.set(length);
        let (keep, d) = c.keep(law, segment.slope, length, max_time);
        if matches!(keep, Keep::Part(..)) {
            cut_duration.set(Some(max_time - before.get().time));
        }
        clock.set(c);
        duration.set(d);
        keep
    };
    let timed = |segment: &Segment, cut: Option<Stop>| {
        let l = match cut {
            None => kept_length.get(),
            Some(_) => segment.length(),
        };
        let d = match cut {
            None => duration.get(),
            Some(stop) => {
                let d = before.get().step(law, segment.slope, l);
                // The segment cut at max_time took exactly the time left (inverting the
                // law there loses precision when the droplet nearly stops).
                match (stop, cut_duration.get()) {
                    (Stop::MaxTime, Some(left)) => left,
                    _ => d,
                }
            }
        };
        let speed = if d > 0.0 {
            l / d
        } else {
            law.terminal(segment.slope)
        };
        length += l;
        time += d;
        sink(segment.to, speed);
    };
    let ends = crate::walk::trace_into(surface, surface.closest_point(at), walk, keep, timed);
    Ok(TimedEnds {
        start: ends.start,
        length,
        time,
        stop: ends.stop,
        steps: ends.steps,
    })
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
    fn step(&mut self, law: &SpeedLaw, slope: f64, length: f64) -> f64 {
        let terminal = law.terminal(slope);
        let duration = law
            .time_to_cover(self.speed, terminal, length)
            .unwrap_or(f64::INFINITY);
        self.speed = law.speed_after(self.speed, terminal, duration);
        self.time += duration;
        duration
    }

    /// All of a segment (of this slope and length), or the part covered before
    /// `max_time`; and the time all of it takes.
    fn keep(&mut self, law: &SpeedLaw, slope: f64, length: f64, max_time: f64) -> (Keep, f64) {
        let (start, entry) = (self.time, self.speed);
        let duration = self.step(law, slope, length);
        if self.time <= max_time {
            return (Keep::Whole, duration);
        }
        let terminal = law.terminal(slope);
        let covered = law.distance_after(entry, terminal, max_time - start);
        let fraction = if length > 0.0 { covered / length } else { 0.0 };
        (
            Keep::Part(fraction.clamp(0.0, 1.0), Stop::MaxTime),
            duration,
        )
    }
}
