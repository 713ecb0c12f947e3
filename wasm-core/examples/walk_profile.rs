//! Where the bench walk's time goes: closest points, the bare walk, and the timed
//! traces, each timed on its own, and how the moves split between faces, edges and
//! vertices.
//!
//!   cargo run --release --example walk_profile -- MODEL.glb [TRACES] [same]
//!
//! `WALK_OPTIONS` (JSON, as `traceMany` takes it) changes the walk, e.g. `{"gravity":[-1,0,0]}`:
//! on the bench sphere, gravity along −y runs down the meridians (edges: many vertex
//! crossings) into the south pole, a vertex of 708 faces that every walk ends at and tests
//! whole; sideways gravity shows what a crossing costs without them.
//!
//! Times are CPU times of this thread, best of 3 (the machine is shared). The digest
//! is over every number of the tracks (bits): old and new builds must print the same.

use bloodstream_core::load::{self, no_files, LoadLimits, TriangleSoup};
use bloodstream_core::options::JsOptions;
use bloodstream_core::surface::{Surface, SurfaceOptions, SurfacePoint};
use bloodstream_core::traces::{flat_traces, walk_order};
use bloodstream_core::walk::{Step, Walker};
use glam::DVec3;

mod common;

/// The bench's starts (examples/bench.rs: the same points), or with `same`, all of them
/// at the first one (everything in cache: the compute alone).
fn bench_starts(soup: &TriangleSoup, meters: f64, count: usize, same: bool) -> Vec<f64> {
    let points = common::points_near(soup, meters, count, 0.0, 7);
    let first = points.first().copied().unwrap_or_default();
    let chosen = points.iter().map(|&p| if same { first } else { p });
    chosen.flat_map(|p| p.to_array()).collect()
}

/// Best of three CPU times of `run`.
fn best_of_3(mut run: impl FnMut()) -> f64 {
    (0..3)
        .map(|_| common::timed(&mut run).1.cpu)
        .fold(f64::INFINITY, f64::min)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(1).ok_or("usage: walk_profile MODEL [TRACES]")?;
    let traces: usize = args.get(2).map_or(Ok(2000), |s| s.parse())?;
    let bytes = std::fs::read(path)?;
    let soup = load::load(&bytes, &no_files, &LoadLimits::default())?;
    let surface = Surface::new(&soup, &SurfaceOptions::default())?;
    let same = args.get(3).is_some_and(|a| a == "same");
    let starts = bench_starts(&soup, surface.info().meters_per_unit, traces, same);
    let options = JsOptions::parse(&std::env::var("WALK_OPTIONS").unwrap_or_else(|_| "{}".into()))?;
    let (walk, law, max_time) = (options.walk()?, options.speed()?, options.max_time()?);
    let at: Vec<DVec3> = starts
        .chunks_exact(3)
        .map(|c| DVec3::new(c[0], c[1], c[2]))
        .collect();

    // In the order the timed traces walk them (`walk_order`), so that the bare walk and
    // the traces find the same faces in cache and differ by the timing alone.
    let order = walk_order(&at, walk.gravity);
    let mut points = Vec::new();
    let closest_s = best_of_3(|| {
        points = order
            .iter()
            .filter_map(|&i| at.get(i))
            .map(|&p| surface.closest_point(p))
            .collect::<Vec<SurfacePoint>>()
    });

    let (mut steps, mut moves) = (0u64, 0u64);
    let mut kinds = [0u64; 3];
    let walk_s = best_of_3(|| {
        (steps, moves, kinds) = (0, 0, [0; 3]);
        for &p in &points {
            let mut walker = Walker::new(&surface, p, walk.gravity, walk.max_steps);
            loop {
                match walker.next(&surface) {
                    Step::Stop(_) => break,
                    Step::Move(segment) => {
                        moves += 1;
                        kinds[match segment.end {
                            SurfacePoint::Face { .. } => 0,
                            SurfacePoint::Edge { .. } => 1,
                            SurfacePoint::Vertex(_) => 2,
                        }] += 1;
                    }
                }
            }
            steps += u64::from(walker.steps());
        }
    });

    let mut flat = Vec::new();
    let flat_s = best_of_3(|| {
        flat = flat_traces(&surface, &starts, &walk, &law, max_time).unwrap_or_default()
    });

    // FNV-1a over the bits of every number of the tracks.
    let digest = flat.iter().fold(0xcbf2_9ce4_8422_2325u64, |hash, v| {
        (hash ^ v.to_bits()).wrapping_mul(0x100_0000_01b3)
    });
    println!(
        "closest {:.1} ms ({:.0} µs each) | bare walk {:.1} ms, {steps} steps, {moves} moves \
         (end on face/edge/vertex {kinds:?}), {:.2} M steps/s | flat_traces {:.1} ms ({} f64), \
         {:.2} M steps/s incl. closest, {:.0} ns a step | tracks digest {digest:016x}",
        closest_s * 1e3,
        closest_s * 1e6 / traces as f64,
        walk_s * 1e3,
        steps as f64 / walk_s / 1e6,
        flat_s * 1e3,
        flat.len(),
        steps as f64 / flat_s / 1e6,
        flat_s * 1e9 / steps as f64,
    );
    Ok(())
}
