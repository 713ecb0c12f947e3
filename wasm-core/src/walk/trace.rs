//! A whole walk at once, cut at a length limit.

use super::{Carrier, Segment, Step, Stop, Track, WalkOptions, Walker};
use crate::surface::{Surface, SurfacePoint};
use glam::DVec3;

pub fn trace(surface: &Surface, start: SurfacePoint, options: &WalkOptions) -> Track {
    trace_with(surface, start, options, |_| Keep::Whole)
}

/// What a caller keeps of the next segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Keep {
    Whole,
    /// The first `fraction` of it, then the walk ends with this stop.
    Part(f64, Stop),
}

/// A walk cut at `options.max_length` and wherever `keep` says. `steps` counts
/// the moves up to the cut, not the whole walk.
pub fn trace_with(
    surface: &Surface,
    start: SurfacePoint,
    options: &WalkOptions,
    keep: impl FnMut(&Segment) -> Keep,
) -> Track {
    let mut segments = Vec::new();
    let end = trace_into(surface, start, options, keep, |segment, _| {
        segments.push(*segment)
    });
    Track {
        start: end.start,
        segments,
        stop: end.stop,
        steps: end.steps,
    }
}

/// How a streamed walk began and ended (its segments went to the sink).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ends {
    pub start: DVec3,
    pub stop: Stop,
    pub steps: u32,
}

/// `trace_with`, handing each kept segment to `sink` as it comes instead of collecting
/// them (no vector per walk). `sink` gets `None` for a segment kept whole, and the
/// stop for the last one when it was cut (by `keep` or by the length limit).
pub fn trace_into(
    surface: &Surface,
    start: SurfacePoint,
    options: &WalkOptions,
    mut keep: impl FnMut(&Segment) -> Keep,
    mut sink: impl FnMut(&Segment, Option<Stop>),
) -> Ends {
    let mut walker = Walker::new(surface, start, options.gravity, options.max_steps);
    let start = surface.point_position(&walker.point());
    // NaN means no limit; a limit of 0 or less ends the walk before it starts.
    let max_length = if options.max_length.is_nan() {
        f64::INFINITY
    } else {
        options.max_length
    };
    let mut length = 0.0;
    let stop = loop {
        if length >= max_length {
            break Stop::MaxLength;
        }
        let segment = match walker.next(surface) {
            Step::Stop(stop) => break stop,
            Step::Move(segment) => segment,
        };
        let l = segment.length();
        let by_length = (length + l > max_length).then(|| (max_length - length) / l);
        let cut_at = match (keep(&segment), by_length) {
            (Keep::Part(f, stop), Some(g)) if f <= g => Some((f, stop)),
            (_, Some(g)) => Some((g, Stop::MaxLength)),
            (Keep::Part(f, stop), None) => Some((f, stop)),
            (Keep::Whole, None) => None,
        };
        if let Some((fraction, stop)) = cut_at {
            sink(&cut(surface, &segment, fraction), Some(stop));
            break stop;
        }
        length += l;
        sink(&segment, None);
    };
    Ends {
        start,
        stop,
        steps: walker.steps(),
    }
}

/// The first `fraction` of a segment, ending on its carrier.
fn cut(surface: &Surface, segment: &Segment, fraction: f64) -> Segment {
    let to = segment.from.lerp(segment.to, fraction.clamp(0.0, 1.0));
    let end = match segment.carrier {
        Carrier::Face(face) => SurfacePoint::Face {
            face,
            bary: surface.barycentric(face, to),
        },
        Carrier::Edge(edge) => {
            let [a, b] = surface.edge(edge).vertices.map(|v| surface.position(v));
            let t = (to - a).dot(b - a) / (b - a).length_squared();
            SurfacePoint::Edge {
                edge,
                t: t.clamp(0.0, 1.0),
            }
        }
    };
    // `to` is exact (the length adds up); `end` is the surface point there.
    let end = surface.snap(end).unwrap_or(segment.end);
    Segment {
        to,
        end,
        ..*segment
    }
}
