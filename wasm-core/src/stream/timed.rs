//! A whole walk timed by the speed law, at once: what `bloodstream trace` prints.

use super::check_gravity;
use crate::error::{Error, Result};
use crate::speed::SpeedLaw;
use crate::surface::Surface;
use crate::walk::{Keep, Segment, Stop, WalkOptions};
use glam::DVec3;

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
    let mut cut_duration = None;
    let track = crate::walk::trace_with(surface, surface.closest_point(at), walk, |segment| {
        let start = clock.time;
        let keep = clock.keep(law, segment, max_time);
        if matches!(keep, Keep::Part(..)) {
            cut_duration = Some(max_time - start);
        }
        keep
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
    let last = track.segments.len().saturating_sub(1);
    for (i, segment) in track.segments.iter().enumerate() {
        let length = segment.length();
        let mut duration = clock.advance(law, segment.slope, length);
        // The segment cut at max_time took exactly the time left (inverting the
        // law there loses precision when the droplet nearly stops).
        if let (true, Stop::MaxTime, Some(d)) = (i == last, track.stop, cut_duration) {
            duration = d;
        }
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
