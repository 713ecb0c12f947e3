//! The weld against its definition (a brute-force weld), on spread and crowded points.

use super::{rank_near, Cells, Welder};
use glam::DVec3;

/// The weld by its definition: each point joins the nearest earlier welded
/// vertex within the tolerance (ties to the earlier), else it is a new one.
fn brute_force(points: &[DVec3], tolerance: f64) -> Vec<u32> {
    let mut welded: Vec<DVec3> = Vec::new();
    let mut ids = Vec::new();
    for &p in points {
        let mut best: Option<(f64, u32)> = None;
        for (id, &q) in welded.iter().enumerate() {
            let d = p.distance_squared(q);
            if d <= tolerance * tolerance && best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, id as u32));
            }
        }
        ids.push(best.map_or_else(
            || {
                welded.push(p);
                welded.len() as u32 - 1
            },
            |(_, id)| id,
        ));
    }
    ids
}

/// Points around `centre` within `radius`, each repeated nearby (within about
/// a tolerance) now and then, as seams of a model are.
fn cloud(count: usize, centre: DVec3, radius: f64, tolerance: f64) -> Vec<DVec3> {
    let mut numbers = crate::test_numbers::Lcg(11);
    let mut next = || numbers.unit() * 2.0 - 1.0;
    let mut points: Vec<DVec3> = Vec::new();
    while points.len() < count {
        let p = centre + DVec3::new(next(), next(), next()) * radius;
        points.push(p);
        if next() > 0.4 {
            points.push(p + DVec3::new(next(), next(), next()) * tolerance * 0.8);
        }
    }
    points
}

fn weld(points: &[DVec3], tolerance: f64) -> (Vec<u32>, Option<u32>) {
    let (mut min, mut max) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for &p in points {
        (min, max) = (min.min(p), max.max(p));
    }
    let mut welder = Welder::new(points, [min, max], tolerance);
    let ids = (0..points.len()).map(|i| welder.insert(i)).collect();
    let width = match &welder.cells {
        Cells::Packed { width, .. } => Some(*width),
        Cells::Hashed(_) => None,
    };
    (ids, width)
}

#[test]
fn coarse_and_fine_grids_weld_as_the_definition_says() {
    let tolerance = 1e-6;
    // Spread points: the coarse grid (11 bits per axis).
    let spread = cloud(3000, DVec3::ZERO, 1.0, tolerance);
    let (ids, width) = weld(&spread, tolerance);
    assert_eq!(width, Some(super::COARSE_BITS));
    assert_eq!(ids, brute_force(&spread, tolerance));
    // Some points did weld (ids are numbered in order: the largest + 1 is the count).
    assert!(ids
        .iter()
        .max()
        .is_some_and(|&m| m as usize + 1 < spread.len()));
    // Crowded: all but one point in a ball 20 tolerances wide, far from the
    // other: one coarse cell would hold them all, so the fine grid is used.
    let mut crowded = cloud(3000, DVec3::splat(0.5), 10.0 * tolerance, tolerance);
    crowded.push(DVec3::splat(-1.0));
    let (ids, width) = weld(&crowded, tolerance);
    assert!(width.is_some_and(|w| w > super::COARSE_BITS), "{width:?}");
    assert_eq!(ids, brute_force(&crowded, tolerance));
}

#[test]
fn rank_near_finds_what_a_binary_search_finds_from_any_start() {
    let keys: Vec<u64> = (0..300u64).map(|i| i * i / 7 + 3 * i).collect();
    for from in 0..keys.len() {
        for key in 0..keys.last().map_or(0, |&k| k + 3) {
            assert_eq!(rank_near(&keys, from, key), keys.binary_search(&key).ok());
        }
    }
}
