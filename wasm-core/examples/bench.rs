//! Native figures for `npm run bench`: load, walk, closest point and ray casts on one
//! model, printed as one JSON line (and the tracks, flat, to a file for the WASM check).
//!
//!   cargo run --release --example bench -- MODEL.glb TRACES [OUT_DIR]
//!
//! With `--walk-only` for OUT_DIR, it loads once and prints only the walk's time; with
//! `--load-only`, only the load's (one cold load); with `--queries-only`, only the
//! closest points' and ray casts' rates.
//! With OUT_DIR, writes starts.f64 (the xyz of every start) and tracks.f64 (the flat
//! tracks, as `traceMany` returns them), closest.f64 (the closest-point queries, xyz) and
//! rays.f64 (each picking ray's origin and direction), little-endian f64, for the WASM
//! and MeshBVH figures to ask the same.

use bloodstream_core::load::{self, no_files, LoadLimits, TriangleSoup};
use bloodstream_core::options::JsOptions;
use bloodstream_core::surface::{Surface, SurfaceOptions};
use bloodstream_core::traces::{flat_traces, walk_order};
use glam::DVec3;
use std::time::Instant;

mod common;
use common::points_near;

const ROUNDS: usize = 3;
const WALK_ROUNDS: usize = 2;
/// Closest points and ray casts a batch, as tests/bench/load.figures.ts asks them (of
/// these very points: it reads the files written here).
const QUERIES: usize = 2_000;
/// Rounds of each batch, as the WASM figures time theirs.
const QUERY_ROUNDS: usize = 15;
/// Third argument: load once and time the walk only (one JSON line, no files).
const WALK_ONLY: &str = "--walk-only";
/// Third argument: load once (a cold load: the first in this process) and stop.
const LOAD_ONLY: &str = "--load-only";
/// Third argument: load once and time the closest points and ray casts only.
const QUERIES_ONLY: &str = "--queries-only";

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .ok_or("usage: bench MODEL TRACES [TRACKS_OUT]")?;
    let traces: usize = args.get(2).map_or(Ok(2000), |s| s.parse())?;
    let bytes = std::fs::read(path)?;
    let walk_only = args.get(3).is_some_and(|a| a == WALK_ONLY);
    let load_only = args.get(3).is_some_and(|a| a == LOAD_ONLY);
    let queries_only = args.get(3).is_some_and(|a| a == QUERIES_ONLY);

    // Best of ROUNDS: the machine is shared, the least disturbed round is the figure.
    let (mut parse_ms, mut build_ms, mut surface) = (f64::INFINITY, f64::INFINITY, None);
    let mut loaded = TriangleSoup::default();
    for _ in 0..if walk_only || load_only || queries_only {
        1
    } else {
        ROUNDS
    } {
        let t = Instant::now();
        let soup = load::load(&bytes, &no_files, &LoadLimits::default())?;
        parse_ms = parse_ms.min(ms(t));
        let t = Instant::now();
        let built = Surface::new(&soup, &SurfaceOptions::default())?;
        build_ms = build_ms.min(ms(t));
        surface = Some(built);
        loaded = soup;
    }
    let surface = surface.ok_or("no rounds")?;
    let info = surface.info();
    if queries_only {
        // For tests/bench/load.figures.ts to alternate with the WASM queries.
        let (closest_qps, ray_qps, sink) = Queries::new(&surface, &loaded).rates(&surface);
        println!(
            "{{\"closestQps\":{closest_qps:.0},\"raycastQps\":{ray_qps:.0},\"sink\":{sink:.3}}}"
        );
        return Ok(());
    }
    if load_only {
        // For tests/bench/load.figures.ts to alternate with the WASM and three.js cold loads.
        println!(
            "{{\"triangles\":{},\"parseMs\":{parse_ms:.1},\"buildMs\":{build_ms:.1},\"nativeMs\":{:.1}}}",
            info.triangles,
            parse_ms + build_ms
        );
        return Ok(());
    }

    // The issue's walk starts from random points on the mesh: a random point of a random face.
    let meters = info.meters_per_unit;
    let starts: Vec<f64> = points_near(&loaded, meters, traces, 0.0, 7)
        .into_iter()
        .flat_map(|p| p.to_array())
        .collect();
    let options = JsOptions::parse("{}")?;
    let traced = timed_traces(&surface, &starts, &options)?;
    let (walk_s, flat) = (traced.wall_s, traced.flat);
    let crossings = crossings(&flat);
    if walk_only {
        // The walk alone, for tests/bench/walk.figures.ts to alternate with the WASM walk.
        println!(
            "{{\"crossings\":{crossings},\"walkMs\":{:.1},\"walkCpuMs\":{:.1}}}",
            walk_s * 1e3,
            traced.cpu_s * 1e3
        );
        return Ok(());
    }
    // The same starts walked with gravity across the sphere's axis (its meridians and
    // poles no longer lead every walk): what a crossing costs apart from that layout.
    let across = JsOptions::parse(r#"{"gravity":[-1,0,0]}"#)?;
    let sideways = timed_traces(&surface, &starts, &across)?;
    let sideways_per_s = crate::crossings(&sideways.flat) as f64 / sideways.cpu_s;
    // The closest points alone (the same starts, the same order as the traces walk
    // them): what of the traces' time is finding where to start, not walking.
    let start_points: Vec<DVec3> = starts
        .chunks_exact(3)
        .map(|c| DVec3::new(c[0], c[1], c[2]))
        .collect();
    let order = walk_order(&start_points, options.walk()?.gravity);
    let (mut closest_s, mut sink) = (f64::INFINITY, 0.0);
    for _ in 0..WALK_ROUNDS {
        let t = Instant::now();
        for p in order.iter().filter_map(|&i| start_points.get(i)) {
            sink += surface.point_position(&surface.closest_point(*p)).x;
        }
        closest_s = closest_s.min(ms(t) / 1e3);
    }

    if let Some(dir) = args.get(3) {
        std::fs::write(format!("{dir}/starts.f64"), f64_bytes(&starts))?;
        std::fs::write(format!("{dir}/tracks.f64"), f64_bytes(&flat))?;
        // The queries' inputs only: their rates are `--queries-only`'s, taking turns with ours.
        let queries = Queries::new(&surface, &loaded);
        let near: Vec<f64> = queries.points.iter().flat_map(|p| p.to_array()).collect();
        std::fs::write(format!("{dir}/closest.f64"), f64_bytes(&near))?;
        let cast: Vec<f64> = queries
            .rays
            .iter()
            .flat_map(|(o, d)| [o.to_array(), d.to_array()])
            .flatten()
            .collect();
        std::fs::write(format!("{dir}/rays.f64"), f64_bytes(&cast))?;
    }
    println!(
        "{{\"triangles\":{},\"parseMs\":{parse_ms:.1},\"buildMs\":{build_ms:.1},\"nativeMs\":{:.1},\
         \"traces\":{traces},\"crossings\":{crossings},\"nativeCrossingsPerSec\":{:.0},\
         \"nativeClosestMs\":{:.1},\"nativeWalkOnlyCrossingsPerSec\":{:.0},\
         \"nativeSidewaysCrossingsPerSec\":{sideways_per_s:.0},\
         \"sink\":{sink:.3}}}",
        info.triangles,
        parse_ms + build_ms,
        crossings as f64 / walk_s,
        closest_s * 1e3,
        crossings as f64 / (walk_s - closest_s).max(f64::MIN_POSITIVE),
    );
    Ok(())
}

/// The queries tests/bench/load.figures.ts asks, ours in WASM and MeshBVH's, of these same
/// points (the full run writes them beside the starts): closest points near the surface (a
/// random point of a random face, moved by up to ±2% of the model size per axis), picking
/// rays from one model size outside toward a random point of a random face.
struct Queries {
    points: Vec<DVec3>,
    rays: Vec<(DVec3, DVec3)>,
}

impl Queries {
    fn new(surface: &Surface, loaded: &TriangleSoup) -> Queries {
        let info = surface.info();
        let meters = info.meters_per_unit;
        let points = points_near(loaded, meters, QUERIES, 0.02 * surface.scale(), 5);
        let centre = (DVec3::from(info.bbox.min) + DVec3::from(info.bbox.max)) * 0.5;
        let rays = points_near(loaded, meters, QUERIES, 0.0, 9)
            .into_iter()
            .map(|target| {
                let origin = target + (target - centre).normalize_or_zero() * surface.scale();
                (origin, target - origin)
            })
            .collect();
        Queries { points, rays }
    }

    /// Closest points and ray casts a second, each timed as one batch, as the WASM figures
    /// ask them (`closestPoints` without normals, `rayCasts`), best of as many rounds; and
    /// a sum folded from every answer, so that none is optimized away.
    fn rates(&self, surface: &Surface) -> (f64, f64, f64) {
        let mut sink = 0.0;
        let closest_s = best_seconds(|| {
            for at in surface.closest_positions(&self.points) {
                sink += at.x;
            }
        });
        let ray_s = best_seconds(|| {
            for hit in surface
                .ray_casts(&self.rays, f64::INFINITY)
                .into_iter()
                .flatten()
            {
                sink += hit.distance;
            }
        });
        (QUERIES as f64 / closest_s, QUERIES as f64 / ray_s, sink)
    }
}

/// Little-endian f64s, as tests/bench/core-fixture.ts `f64File` reads them.
fn f64_bytes(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// The least disturbed of `QUERY_ROUNDS` runs of `run` (seconds, wall time: a batch takes
/// a few ms, finer than the CPU clock's ticks), after one untimed run.
fn best_seconds(mut run: impl FnMut()) -> f64 {
    run();
    (0..QUERY_ROUNDS).fold(f64::INFINITY, |best, _| {
        let t = Instant::now();
        run();
        best.min(t.elapsed().as_secs_f64())
    })
}

/// How long the traces of `starts` took, best of `WALK_ROUNDS` (seconds), and the tracks.
struct TimedTraces {
    wall_s: f64,
    /// This thread's CPU time (what walk.figures.ts compares: the machine is shared).
    cpu_s: f64,
    flat: Vec<f64>,
}

fn timed_traces(
    surface: &Surface,
    starts: &[f64],
    options: &JsOptions,
) -> Result<TimedTraces, Box<dyn std::error::Error>> {
    let (walk, law, max_time) = (options.walk()?, options.speed()?, options.max_time()?);
    let (mut wall_s, mut cpu_s, mut flat) = (f64::INFINITY, f64::INFINITY, Vec::new());
    for _ in 0..WALK_ROUNDS {
        let (traced, spent) = common::timed(|| flat_traces(surface, starts, &walk, &law, max_time));
        flat = traced?;
        cpu_s = cpu_s.min(spent.cpu);
        wall_s = wall_s.min(spent.wall);
    }
    Ok(TimedTraces {
        wall_s,
        cpu_s,
        flat,
    })
}

/// Sum of the steps (face/edge crossings) of every track in a flat trace array.
fn crossings(flat: &[f64]) -> u64 {
    let (mut total, mut i) = (0u64, 0usize);
    while let Some(&points) = flat.get(i) {
        total += flat.get(i + 2).copied().unwrap_or(0.0) as u64;
        let points = points as usize;
        i += bloodstream_core::traces::TRACK_HEADER + 3 * points + points.saturating_sub(1);
    }
    total
}
