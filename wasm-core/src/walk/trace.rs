//! A whole walk at once, cut at a length limit.

use super::{Carrier, Segment, Step, Stop, Track, WalkOptions, Walker};
use crate::surface::{Surface, SurfacePoint};

pub fn trace(surface: &Surface, start: SurfacePoint, options: &WalkOptions) -> Track {
    let mut walker = Walker::new(surface, start, options.gravity, options.max_steps);
    let start = surface.point_position(&walker.point());
    // NaN means no limit; a limit of 0 or less ends the walk before it starts.
    let max_length = if options.max_length.is_nan() {
        f64::INFINITY
    } else {
        options.max_length
    };
    let mut segments = Vec::new();
    let mut length = 0.0;
    let stop = loop {
        if length >= max_length {
            break Stop::MaxLength;
        }
        match walker.next(surface) {
            Step::Stop(stop) => break stop,
            Step::Move(segment) => {
                let l = segment.length();
                if length + l > max_length {
                    segments.push(cut(surface, &segment, (max_length - length) / l));
                    break Stop::MaxLength;
                }
                length += l;
                segments.push(segment);
            }
        }
    };
    Track {
        start,
        segments,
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
