//! Many timed traces at once, flat: what crosses the JS boundary as one Float64Array
//! (no JSON per point), and what the native bench compares it with.

use crate::bindings::stop_code;
use crate::error::{Error, Result};
use crate::speed::SpeedLaw;
use crate::stream::timed_walk;
use crate::surface::Surface;
use crate::walk::{unit_direction, WalkOptions};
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
    Ok(traces(surface, starts, walk, law, max_time)?.concat())
}

/// `flat_traces`, each track in a vector of its own (in the callers' order): the
/// binding copies them straight into one JS array, so WASM memory never holds the
/// flat whole twice (nor grows a 40 MB buffer by copying it).
pub fn traces(
    surface: &Surface,
    starts: &[f64],
    walk: &WalkOptions,
    law: &SpeedLaw,
    max_time: f64,
) -> Result<Vec<Vec<f64>>> {
    let at = start_points(starts)?;
    let mut tracks = vec![Vec::new(); at.len()];
    let (mut points, mut speeds) = (Vec::new(), Vec::new());
    for i in walk_order(&at, walk.gravity) {
        let (Some(&p), Some(track)) = (at.get(i), tracks.get_mut(i)) else {
            continue;
        };
        points.clear();
        speeds.clear();
        let ends = timed_walk(surface, p, walk, law, max_time, |point, speed| {
            points.extend(point.to_array());
            speeds.push(speed);
        })?;
        let header = [
            (speeds.len() + 1) as f64,
            stop_code(Some(ends.stop)),
            f64::from(ends.steps),
            ends.length,
            ends.time,
        ];
        // Written once, at its final size (the walk's points went to reused scratch).
        track.reserve_exact(TRACK_HEADER + 3 + points.len() + speeds.len());
        track.extend_from_slice(&header);
        track.extend(ends.start.to_array());
        track.extend_from_slice(&points);
        track.extend_from_slice(&speeds);
    }
    Ok(tracks)
}

/// The xyz triples of `starts`, each checked finite.
fn start_points(starts: &[f64]) -> Result<Vec<DVec3>> {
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
    Ok(at)
}

/// The order `traces` (and so `flat_traces`) walks its starts in: along a
/// space-filling curve through their positions seen from above (projected along
/// `gravity`), so that one walk finds in cache the faces the walk before it read (on
/// a large mesh each step is otherwise a run of cache misses). Seen from above, a start
/// below another on the same slope comes next to it: the upper walk runs down through
/// where the lower one starts, and descents that meet share the rest. The curve is
/// Hilbert's: unlike a Z-order it never jumps, so neighbours on it are neighbours on
/// the surface. Tracks are written in the callers' order.
pub fn walk_order(starts: &[DVec3], gravity: DVec3) -> Vec<usize> {
    let down = unit_direction(gravity).unwrap_or(DVec3::NEG_Y);
    let (across, along) = down.any_orthonormal_pair();
    let seen = |p: &DVec3| (p.dot(across), p.dot(along));
    let (mut min, mut max) = (
        (f64::INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for (x, y) in starts.iter().map(seen) {
        min = (min.0.min(x), min.1.min(y));
        max = (max.0.max(x), max.1.max(y));
    }
    let cell = |v: f64, lo: f64, hi: f64| {
        let size = hi - lo;
        if size > 0.0 {
            (((v - lo) / size).clamp(0.0, 1.0) * f64::from(u32::MAX)) as u32
        } else {
            0
        }
    };
    let mut keyed: Vec<(u64, usize)> = starts
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let (x, y) = seen(p);
            (hilbert(cell(x, min.0, max.0), cell(y, min.1, max.1)), i)
        })
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

/// Where cell (x, y) of a 2^32 × 2^32 grid lies along Hilbert's curve through it.
fn hilbert(mut x: u32, mut y: u32) -> u64 {
    let mut d = 0u64;
    let mut s = 1u32 << 31;
    while s > 0 {
        let (rx, ry) = (x & s != 0, y & s != 0);
        d += u64::from(s) * u64::from(s) * u64::from((3 * u32::from(rx)) ^ u32::from(ry));
        // Each quadrant's curve is the whole one turned: turn the point with it.
        if !ry {
            if rx {
                (x, y) = (!x, !y);
            }
            (x, y) = (y, x);
        }
        s >>= 1;
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walk_order_is_a_permutation_that_keeps_starts_above_one_another_together() {
        // Five columns of starts, interleaved: each column shares x and z, at 4 heights.
        let starts: Vec<DVec3> = (0..20)
            .map(|i| DVec3::new(f64::from(i % 5) * 3.0, f64::from(i / 5), f64::from(i % 5)))
            .collect();
        let order = walk_order(&starts, DVec3::new(0.0, -9.81, 0.0));
        let mut seen = order.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..20).collect::<Vec<_>>());
        // Seen from above a column is one point: its starts come one after another.
        let columns: Vec<usize> = order.iter().map(|i| i % 5).collect();
        for run in columns.chunks(4) {
            assert!(
                run.iter().all(|&c| c == run[0]),
                "columns split: {columns:?}"
            );
        }
    }

    #[test]
    fn hilbert_visits_every_cell_of_a_small_grid_once_each_step_to_a_neighbour() {
        // The top 2 bits of each coordinate: a 4 × 4 grid of cells, whose curve
        // positions are the top 4 bits of the key.
        let mut by_place: Vec<(u64, (i64, i64))> = (0..16u32)
            .map(|i| {
                let (x, y) = (i % 4, i / 4);
                (
                    hilbert(x << 30, y << 30) >> 60,
                    (i64::from(x), i64::from(y)),
                )
            })
            .collect();
        by_place.sort_unstable();
        let places: Vec<u64> = by_place.iter().map(|&(d, _)| d).collect();
        assert_eq!(places, (0..16).collect::<Vec<u64>>());
        for pair in by_place.windows(2) {
            let [(_, (ax, ay)), (_, (bx, by))] = [pair[0], pair[1]];
            assert_eq!((ax - bx).abs() + (ay - by).abs(), 1, "jump in {by_place:?}");
        }
    }
}
