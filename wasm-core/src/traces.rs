//! Many timed traces at once, flat: what crosses the JS boundary as one Float64Array
//! (no JSON per point), and what the native bench compares it with.

use crate::bindings::stop_code;
use crate::error::{Error, Result};
use crate::speed::SpeedLaw;
use crate::stream::timed_trace;
use crate::surface::Surface;
use crate::walk::WalkOptions;
use glam::DVec3;

/// Numbers before each track's points: point count, stop code, steps, length, time.
pub const TRACK_HEADER: usize = 5;

/// Traces from each xyz triple of `starts`. Per track: `TRACK_HEADER` numbers,
/// then xyz of every point (the start first), then the speed of every segment.
pub fn flat_traces(
    surface: &Surface,
    starts: &[f64],
    walk: &WalkOptions,
    law: &SpeedLaw,
    max_time: f64,
) -> Result<Vec<f64>> {
    if !starts.len().is_multiple_of(3) {
        return Err(Error::argument(format!(
            "starts length {} is not a multiple of 3",
            starts.len()
        )));
    }
    let mut out = Vec::with_capacity(starts.len() / 3 * 64);
    for (i, xyz) in starts.chunks_exact(3).enumerate() {
        let at = match *xyz {
            [x, y, z] => DVec3::new(x, y, z),
            _ => continue,
        };
        if !at.is_finite() {
            return Err(Error::argument(format!(
                "start {i} must be finite, got ({}, {}, {})",
                at.x, at.y, at.z
            )));
        }
        let track = timed_trace(surface, at, walk, law, max_time)?;
        out.extend([
            track.points.len() as f64,
            stop_code(Some(track.stop)),
            f64::from(track.steps),
            track.length,
            track.time,
        ]);
        out.extend(track.points.iter().flat_map(|p| p.to_array()));
        out.extend(&track.speeds);
    }
    Ok(out)
}
