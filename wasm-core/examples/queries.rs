//! Closest points and ray casts alone, as tests/bench/load.figures.ts asks them, for
//! profiling the BVH (`perf record`) and comparing builds: one JSON line, with a digest
//! of every answer (old and new builds must print the same digests).
//!
//!   cargo run --release --example queries -- MODEL.glb [ROUNDS [ANSWERS_OUT]]
//!
//! For ray casts alone (profiling): RAYS_ONLY=1 skips the closest points; RAYS=N
//! casts N rays (20,000), POINTS=N asks N closest points near the surface (20,000),
//! each round REPEAT times over (200 repeated stay in cache: the compute alone);
//! RAYS_OUT=FILE writes the rays as f64 (origin, direction) for a WASM run alongside.

use bloodstream_core::load::{self, no_files, LoadLimits};
use bloodstream_core::surface::{Surface, SurfaceOptions, SurfacePoint};
use glam::DVec3;

mod common;
use common::{generator, points_near};

/// A count from the environment variable `name`, or `default` when unset or not a number.
fn count_from_env(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// Folds an answer into a digest (FNV-1a over its bits).
fn digest(hash: &mut u64, values: &[u64]) {
    for v in values {
        *hash = (*hash ^ v).wrapping_mul(0x100_0000_01b3);
    }
}

fn point_bits(p: &SurfacePoint) -> Vec<u64> {
    match *p {
        SurfacePoint::Vertex(v) => vec![0, u64::from(v)],
        SurfacePoint::Edge { edge, t } => vec![1, u64::from(edge), t.to_bits()],
        SurfacePoint::Face { face, bary } => {
            vec![
                2,
                u64::from(face),
                bary.x.to_bits(),
                bary.y.to_bits(),
                bary.z.to_bits(),
            ]
        }
    }
}

/// Best-of-`rounds` queries per second of `run` over `count` queries, and its
/// digest. Wall time, as `bench.rs` times queries: a batch of 2,000 takes a few ms,
/// and the CPU clock counts in 4 ms ticks (A/B differences under ~5 % were lost).
fn timed(rounds: usize, count: usize, mut run: impl FnMut() -> u64) -> (f64, u64) {
    let (mut best, mut hash) = (f64::INFINITY, 0);
    for _ in 0..rounds {
        let (answers, spent) = common::timed(&mut run);
        hash = answers;
        best = best.min(spent.wall);
    }
    (count as f64 / best, hash)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(1).ok_or("usage: queries MODEL [ROUNDS]")?;
    let rounds: usize = args.get(2).map_or(Ok(5), |s| s.parse())?;
    let soup = load::load(&std::fs::read(path)?, &no_files, &LoadLimits::default())?;
    let surface = Surface::new(&soup, &SurfaceOptions::default())?;
    let info = surface.info();
    let (min, max) = (DVec3::from(info.bbox.min), DVec3::from(info.bbox.max));
    // As one batch each, as the WASM figures ask them (`closestPoints`, `rayCasts`).
    let closest = |points: &[DVec3]| {
        let mut hash = 0xcbf2_9ce4_8422_2325;
        for point in surface.closest_points(points) {
            digest(&mut hash, &point_bits(&point));
        }
        hash
    };
    let near = points_near(
        &soup,
        info.meters_per_unit,
        count_from_env("POINTS", 20_000),
        0.02 * surface.scale(),
        5,
    );
    let only_rays = std::env::var_os("RAYS_ONLY").is_some();
    let repeat = count_from_env("REPEAT", 1);
    let skip = if only_rays { 0 } else { rounds };
    let (near_qps, near_hash) = timed(skip, near.len() * repeat, || {
        for _ in 1..repeat {
            std::hint::black_box(closest(&near));
        }
        closest(&near)
    });
    let mut next = generator(11);
    let inside: Vec<DVec3> = (0..2_000)
        .map(|_| min + (max - min) * DVec3::new(next(), next(), next()))
        .collect();
    let (box_qps, box_hash) = timed(skip, inside.len(), || closest(&inside));
    let centre = (min + max) * 0.5;
    let ray_count = count_from_env("RAYS", 20_000);
    let rays: Vec<(DVec3, DVec3)> = points_near(&soup, info.meters_per_unit, ray_count, 0.0, 9)
        .into_iter()
        .map(|target| {
            let origin = target + (target - centre).normalize_or_zero() * surface.scale();
            (origin, target - origin)
        })
        .collect();
    if let Some(path) = std::env::var_os("RAYS_OUT") {
        let bytes: Vec<u8> = rays
            .iter()
            .flat_map(|(o, d)| [o.to_array(), d.to_array()])
            .flatten()
            .flat_map(f64::to_le_bytes)
            .collect();
        std::fs::write(path, bytes)?;
    }
    let (ray_qps, ray_hash) = timed(rounds, rays.len() * repeat, || {
        for _ in 1..repeat {
            std::hint::black_box(surface.ray_casts(&rays, f64::INFINITY));
        }
        let mut hash = 0xcbf2_9ce4_8422_2325;
        for hit in surface
            .ray_casts(&rays, f64::INFINITY)
            .into_iter()
            .flatten()
        {
            digest(&mut hash, &point_bits(&hit.point));
            digest(&mut hash, &[hit.distance.to_bits()]);
        }
        hash
    });
    // With a third argument: every near answer, one line each (point, position,
    // distance to the query), to compare two builds answer by answer.
    if let Some(path) = args.get(3) {
        let lines: Vec<String> = near
            .iter()
            .map(|&p| {
                let point = surface.closest_point(p);
                let q = surface.point_position(&point);
                format!("{point:?} {} {} {} {}", q.x, q.y, q.z, p.distance(q))
            })
            .collect();
        std::fs::write(path, lines.join("\n"))?;
    }
    // A rate that is not finite (a run timed at 0 s) is null, not `inf` (not JSON).
    let rate = |qps: f64| {
        if qps.is_finite() {
            format!("{qps:.0}")
        } else {
            "null".into()
        }
    };
    let (near_qps, box_qps, ray_qps) = (rate(near_qps), rate(box_qps), rate(ray_qps));
    println!(
        "{{\"closestQps\":{near_qps},\"closestInBoxQps\":{box_qps},\"raycastQps\":{ray_qps},\
         \"digests\":\"{near_hash:016x} {box_hash:016x} {ray_hash:016x}\"}}"
    );
    Ok(())
}
