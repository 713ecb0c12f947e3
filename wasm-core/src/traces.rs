//! Many timed traces at once, flat: what crosses the JS boundary as one Float64Array
//! (no JSON per point), and what the native bench compares it with.

use crate::bindings::stop_code;
use crate::error::{Error, Result};
use crate::speed::SpeedLaw;
use crate::stream::timed_walk;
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
    let mut at = Vec::with_capacity(starts.len() / 3);
    for (i, xyz) in starts.chunks_exact(3).enumerate() {
        let p = match *xyz {
            [x, y, z] => DVec3::new(x, y, z),
            _ => continue,
        };
        if !p.is_finite() {
            return Err(Error::argument(format!(
                "start {i} must be finite, got ({}, {}, {})",
                p.x, p.y, p.z
            )));
        }
        at.push(p);
    }
    // Tracks go into one buffer as they are walked (in walk order, each written once,
    // its points straight from the walk), then are copied out in the callers' order.
    let mut walked = Vec::new();
    let mut placed = vec![0..0; at.len()];
    let mut speeds = Vec::new();
    for i in walk_order(surface, &at) {
        let (Some(&p), Some(slot)) = (at.get(i), placed.get_mut(i)) else {
            continue;
        };
        let begin = walked.len();
        // Header and start, filled in when the walk is done.
        walked.resize(begin + TRACK_HEADER + 3, 0.0);
        speeds.clear();
        let ends = timed_walk(surface, p, walk, law, max_time, |point, speed| {
            walked.extend(point.to_array());
            speeds.push(speed);
        })?;
        walked.extend_from_slice(&speeds);
        let header = [
            (speeds.len() + 1) as f64,
            stop_code(Some(ends.stop)),
            f64::from(ends.steps),
            ends.length,
            ends.time,
            ends.start.x,
            ends.start.y,
            ends.start.z,
        ];
        if let Some(head) = walked.get_mut(begin..begin + header.len()) {
            head.copy_from_slice(&header);
        }
        *slot = begin..walked.len();
    }
    let mut flat = Vec::with_capacity(walked.len());
    for range in placed {
        flat.extend_from_slice(walked.get(range).unwrap_or_default());
    }
    Ok(flat)
}

/// The order `flat_traces` walks its starts in: along a space-filling curve, so that
/// one walk finds in cache the faces the walk before it read (on a large mesh each
/// step is otherwise a run of cache misses). Tracks are written in the callers' order.
pub fn walk_order(surface: &Surface, starts: &[DVec3]) -> Vec<usize> {
    let mut keyed: Vec<(u64, usize)> = starts
        .iter()
        .enumerate()
        .map(|(i, &p)| (morton_key(surface, p), i))
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

/// Position along a Z-order curve through the model's bounding box (21 bits an axis).
fn morton_key(surface: &Surface, p: DVec3) -> u64 {
    let bbox = &surface.info().bbox;
    let (min, max) = (DVec3::from(bbox.min), DVec3::from(bbox.max));
    let size = (max - min).max(DVec3::splat(f64::MIN_POSITIVE));
    let cell = ((p - min) / size).clamp(DVec3::ZERO, DVec3::ONE) * 2_097_151.0;
    let spread = |x: f64| {
        // Bits of x (0..2^21) moved to every third place.
        let mut v = x as u64 & 0x1f_ffff;
        v = (v | v << 32) & 0x1f_0000_0000_ffff;
        v = (v | v << 16) & 0x1f_0000_ff00_00ff;
        v = (v | v << 8) & 0x100f_00f0_0f00_f00f;
        v = (v | v << 4) & 0x10c3_0c30_c30c_30c3;
        (v | v << 2) & 0x1249_2492_4924_9249
    };
    spread(cell.x) | spread(cell.y) << 1 | spread(cell.z) << 2
}
