//! Property tests (proptest) of the walk and the stream on random meshes:
//! perturbed height fields, noisy closed and open blobs, meshes with slivers,
//! zero-area triangles, duplicate vertices, fins and T-junctions, random soups,
//! and gravities random, axis-aligned, near-axis and near-horizontal to a face.
//!
//! The runs are reproducible: a fixed seed unless `PROPTEST_RNG_SEED` is set
//! (set it to any number to explore), and `PROPTEST_CASES` overrides the case
//! counts. Failures are not persisted to files; a minimised failure that shows
//! a library bug is kept below as an ignored `#[test]` with its exact input.

mod properties {
    pub mod checks;
    pub mod meshes;
}

use bloodstream_core::error::ErrorKind;
use bloodstream_core::speed::{SpeedLaw, SpeedModel};
use bloodstream_core::stream::{timed_trace, Ball, Bleeding, Droplet, StreamLimits, StreamOptions};
use bloodstream_core::surface::{Surface, SurfacePoint};
use bloodstream_core::walk::{trace, Step, Stop, Track, WalkOptions, Walker};
use glam::DVec3;
use properties::checks::{self, height, ON_SURFACE, RISE};
use properties::meshes::{any_mesh, any_start, clean_mesh, gravity, start, GravitySpec, MeshSpec};
use proptest::collection::vec;
use proptest::prelude::*;
use proptest::test_runner::{RngSeed, TestCaseError};

/// `cases` unless `PROPTEST_CASES` says otherwise; a fixed seed unless `PROPTEST_RNG_SEED` does.
fn config(cases: u32) -> ProptestConfig {
    let base = ProptestConfig::default();
    let set = |name: &str| std::env::var_os(name).is_some();
    ProptestConfig {
        cases: if set("PROPTEST_CASES") {
            base.cases
        } else {
            cases
        },
        rng_seed: if set("PROPTEST_RNG_SEED") {
            base.rng_seed
        } else {
            RngSeed::Fixed(0xB100_D5EE)
        },
        max_shrink_iters: if set("PROPTEST_MAX_SHRINK_ITERS") {
            base.max_shrink_iters
        } else {
            2048
        },
        // A failure in debug mode shrinks for at most a minute.
        max_shrink_time: if set("PROPTEST_MAX_SHRINK_TIME") {
            base.max_shrink_time
        } else {
            60_000
        },
        failure_persistence: None,
        ..base
    }
}

/// The surface of a spec, or the case is skipped (the crate refuses fully degenerate meshes).
fn build(spec: &MeshSpec) -> Result<Surface, TestCaseError> {
    spec.mesh()
        .surface()
        .ok_or_else(|| TestCaseError::reject("the crate refuses this mesh"))
}

fn walk(surface: &Surface, start: SurfacePoint, gravity: DVec3, cap: u32, length: f64) -> Track {
    let options = WalkOptions {
        gravity,
        max_steps: cap,
        max_length: length,
    };
    trace(surface, start, &options)
}

/// Step caps: tiny ones, moderate ones and the default.
fn cap() -> impl Strategy<Value = u32> {
    prop_oneof![0u32..=4, 5u32..200, Just(WalkOptions::default().max_steps)]
}

/// Length limits as fractions of the model size (∞ and NaN: none; 0 or less: none walked).
fn length_limit() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => Just(f64::INFINITY),
        1 => Just(f64::NAN),
        1 => Just(0.0),
        1 => Just(-1.0),
        3 => 0.0..2.0f64,
    ]
}

fn relative_limit(limit: f64, scale: f64) -> f64 {
    if limit.is_finite() && limit > 0.0 {
        limit * scale
    } else {
        limit
    }
}

fn track_is_finite(track: &Track) -> Result<(), TestCaseError> {
    prop_assert!(track.start.is_finite(), "start {}", track.start);
    for (i, s) in track.segments.iter().enumerate() {
        prop_assert!(
            s.from.is_finite() && s.to.is_finite(),
            "segment {i}: {} → {}",
            s.from,
            s.to
        );
        prop_assert!(
            s.slope.is_finite() && (0.0..=1e6).contains(&s.slope),
            "segment {i} slope {}",
            s.slope
        );
        prop_assert!(
            checks::point_is_finite(&s.end),
            "segment {i} end {:?}",
            s.end
        );
    }
    Ok(())
}

/// `p` is on the surface within `ON_SURFACE` × scale. The crate's closest-point
/// query answers first; where it disagrees, brute force over every face decides
/// (a safety net: `closest_point_finds_a_point_on_a_sliver_triangle`).
fn on_surface(surface: &Surface, p: DVec3, what: &str) -> Result<(), TestCaseError> {
    let tolerance = ON_SURFACE * surface.scale();
    if checks::off_surface(surface, p) <= tolerance {
        return Ok(());
    }
    let off = checks::off_surface_brute(surface, p);
    prop_assert!(
        off <= tolerance,
        "{what} {p} is {off:e} off the surface (tolerance {tolerance:e}, scale {})",
        surface.scale()
    );
    Ok(())
}

proptest! {
    #![proptest_config(config(128))]

    /// Property 1: every walk stops, by `max_steps` at the latest, and a capped
    /// walk is the full walk cut short.
    #[test]
    fn every_walk_ends_within_its_cap(
        spec in any_mesh(),
        gravity in gravity(),
        starts in vec(any_start(), 1..4),
        caps in vec(cap(), 1..4),
        limit in length_limit(),
    ) {
        let surface = build(&spec)?;
        let g = gravity.resolve(&surface);
        let limit = relative_limit(limit, surface.scale());
        for start in &starts {
            let point = start.resolve(&surface);
            let valid = surface.contains(&point);
            let full = walk(&surface, point, g, 100_000, f64::INFINITY);
            prop_assert!(full.stop != Stop::MaxSteps, "no stop in {} steps", full.steps);
            prop_assert!(full.segments.len() <= full.steps as usize);
            if !valid {
                prop_assert_eq!((full.stop, full.segments.len()), (Stop::Boundary, 0));
            }
            for &cap in &caps {
                let capped = walk(&surface, point, g, cap, f64::INFINITY);
                prop_assert!(capped.steps <= cap, "{} steps past cap {cap}", capped.steps);
                prop_assert!(capped.segments.len() <= capped.steps as usize);
                if capped.stop == Stop::MaxSteps {
                    prop_assert_eq!(capped.steps, cap);
                }
                if valid && cap <= full.steps {
                    // Cut short: the moves emitted so far are the full walk's first ones.
                    prop_assert_eq!(capped.stop, Stop::MaxSteps);
                    prop_assert_eq!(&capped.segments[..], &full.segments[..capped.segments.len()]);
                } else {
                    // Not `capped == full`: an invalid start stops at once.
                    prop_assert_eq!(
                        (capped.stop, &capped.segments, capped.steps),
                        (full.stop, &full.segments, full.steps)
                    );
                }
                let cut = walk(&surface, point, g, cap, limit);
                prop_assert!(cut.steps <= cap);
                if limit <= 0.0 && valid {
                    prop_assert_eq!((cut.stop, cut.segments.len()), (Stop::MaxLength, 0));
                }
                if limit.is_finite() {
                    let tolerance = 1e-12 * surface.scale();
                    prop_assert!(checks::length(&cut) <= limit.max(0.0) + tolerance);
                }
                // The walker, one move at a time: a stop within cap + 1 calls, then the same stop.
                let mut walker = Walker::new(&surface, point, g, cap);
                let mut stop = None;
                for _ in 0..=cap as usize + 1 {
                    if let Step::Stop(s) = walker.next(&surface) {
                        stop = Some(s);
                        break;
                    }
                }
                prop_assert!(stop.is_some(), "no stop after {} calls", cap as usize + 2);
                for _ in 0..3 {
                    prop_assert_eq!(walker.next(&surface), Step::Stop(stop.unwrap()));
                }
                prop_assert!(walker.steps() <= cap);
            }
        }
    }

    /// Property 2: the droplet never climbs (height = position · −gravity).
    #[test]
    fn height_never_rises_along_a_track(
        spec in any_mesh(),
        gravity in gravity(),
        starts in vec(start(), 1..5),
        limit in length_limit(),
    ) {
        let surface = build(&spec)?;
        let g = gravity.resolve(&surface);
        let limit = relative_limit(limit, surface.scale());
        let rise = RISE * surface.scale();
        for start in &starts {
            let track = walk(&surface, start.resolve(&surface), g, 100_000, limit);
            let mut at = track.start;
            for (i, s) in track.segments.iter().enumerate() {
                prop_assert!(s.from.distance(at) <= rise, "segment {i} starts away from the last end");
                let (from, to) = (height(g, s.from), height(g, s.to));
                prop_assert!(to <= from + rise, "segment {i} climbs: {from} → {to}");
                at = s.to;
            }
            let heights: Vec<f64> = checks::points(&track).iter().map(|&p| height(g, p)).collect();
            for w in heights.windows(2) {
                prop_assert!(w[1] <= w[0] + rise, "the track climbs: {heights:?}");
            }
        }
    }

    /// Property 3: every track point is on the surface.
    #[test]
    fn every_track_point_lies_on_the_surface(
        spec in any_mesh(),
        gravity in gravity(),
        starts in vec(start(), 1..5),
        limit in length_limit(),
    ) {
        let surface = build(&spec)?;
        let g = gravity.resolve(&surface);
        let limit = relative_limit(limit, surface.scale());
        let tolerance = ON_SURFACE * surface.scale();
        for start in &starts {
            let track = walk(&surface, start.resolve(&surface), g, 100_000, limit);
            on_surface(&surface, track.start, "start")?;
            for (i, s) in track.segments.iter().enumerate() {
                on_surface(&surface, s.to, &format!("end of segment {i}"))?;
                on_surface(&surface, (s.from + s.to) / 2.0, &format!("middle of segment {i}"))?;
                let end = surface.point_position(&s.end);
                prop_assert!(
                    end.distance(s.to) <= tolerance,
                    "segment {i}: its end point {:?} is at {end}, not {}", s.end, s.to
                );
            }
        }
    }

    /// Property 4: each segment runs on one face or one edge, from the last
    /// point to the next (hops merged into a move are at most 1e-9 × scale).
    #[test]
    fn consecutive_points_share_a_face_or_an_edge(
        spec in any_mesh(),
        gravity in gravity(),
        starts in vec(start(), 1..5),
        limit in length_limit(),
    ) {
        let surface = build(&spec)?;
        let g = gravity.resolve(&surface);
        let limit = relative_limit(limit, surface.scale());
        let tolerance = 2.0 * ON_SURFACE * surface.scale();
        for start in &starts {
            let track = walk(&surface, start.resolve(&surface), g, 100_000, limit);
            for (i, s) in track.segments.iter().enumerate() {
                let carrier = s.carrier;
                let id_ok = match carrier {
                    bloodstream_core::walk::Carrier::Face(f) => f < surface.face_count(),
                    bloodstream_core::walk::Carrier::Edge(e) => e < surface.edge_count(),
                };
                prop_assert!(id_ok, "segment {i} carrier {carrier:?} out of range");
                prop_assert!(
                    checks::on_carrier(&surface, carrier, &s.end),
                    "segment {i} on {carrier:?} ends at {:?}, not on it", s.end
                );
                for (what, p) in [("start", s.from), ("middle", (s.from + s.to) / 2.0), ("end", s.to)] {
                    let off = checks::off_carrier(&surface, carrier, p);
                    prop_assert!(
                        off <= tolerance,
                        "segment {i}: its {what} {p} is {off:e} off its carrier {carrier:?} \
                         (tolerance {tolerance:e})"
                    );
                }
            }
        }
    }

    /// Property 5: no NaN or infinity in tracks, timed tracks, droplets or balls,
    /// whatever the gravity (zero, NaN, tiny, huge) and start (even off the surface).
    #[test]
    fn nothing_is_nan(
        spec in any_mesh(),
        gravity in prop_oneof![
            4 => gravity().prop_map(Some),
            1 => Just(None),
        ],
        odd in prop_oneof![
            Just(DVec3::ZERO),
            Just(DVec3::NAN),
            Just(DVec3::new(0.0, f64::INFINITY, 0.0)),
            Just(DVec3::new(1e-200, -1e-200, 0.0)),
            Just(DVec3::new(1e200, -1e300, 3e250)),
            Just(DVec3::splat(f64::MIN_POSITIVE)),
        ],
        starts in vec(any_start(), 1..4),
        law in extreme_law(),
        dts in vec(dt(), 1..6),
    ) {
        let surface = build(&spec)?;
        let g = gravity.map_or(odd, |g| g.resolve(&surface));
        for start in &starts {
            let point = start.resolve(&surface);
            let track = walk(&surface, point, g, 10_000, f64::INFINITY);
            track_is_finite(&track)?;
            if !surface.contains(&point) {
                prop_assert!(track.segments.is_empty());
            }
            let at = surface.point_position(&start.resolve(&surface));
            if let Ok(timed) = timed_trace(&surface, at, &WalkOptions { gravity: g, ..Default::default() }, &law, 1e3) {
                prop_assert!(timed.start.is_finite() && timed.points.iter().all(|p| p.is_finite()));
                prop_assert!(timed.speeds.iter().all(|v| v.is_finite() && *v >= 0.0), "{:?}", timed.speeds);
                prop_assert!(timed.length.is_finite() && timed.time.is_finite(), "{timed:?}");
            } else {
                prop_assert!(bloodstream_core::stream::check_gravity(g).is_err() || !at.is_finite());
            }
        }
        let options = StreamOptions {
            speed: law,
            gravity: if bloodstream_core::stream::check_gravity(g).is_ok() { g } else { DVec3::NEG_Y },
            max_steps: 2_000,
            ..StreamOptions::with_ball_radius(0.02 * surface.scale())
        };
        let mut bleeding = Bleeding::new(options).expect("valid stream options");
        for start in &starts {
            let at = surface.point_position(&start.resolve(&surface));
            let added = bleeding.add_source(&surface, at);
            prop_assert_eq!(added.is_ok(), at.is_finite());
        }
        for &dt in &dts {
            if let Err(e) = bleeding.step(&surface, dt) {
                prop_assert_eq!(e.kind, ErrorKind::Limit, "{}", e.message);
            }
            let _ = bleeding.set_gravity(&surface, g);
            for source in 0..bleeding.source_count() {
                droplet_is_finite(&bleeding.droplet(source).expect("source exists"))?;
                for ball in bleeding.balls(source).expect("source exists") {
                    ball_is_finite(ball)?;
                }
            }
        }
    }
}

// The stream.

/// Speed laws at the ends of their documented ranges.
fn extreme_law() -> impl Strategy<Value = SpeedLaw> {
    (
        prop_oneof![Just(1e-9), Just(1000.0), 1e-3..1.0f64],
        prop_oneof![Just(0.0), Just(100.0), 0.0..3.0f64],
        prop_oneof![Just(SpeedModel::ClosedForm), Just(SpeedModel::Inertial)],
        prop_oneof![Just(1e-6), Just(1e6), 0.1..100.0f64],
    )
        .prop_map(|(c1, c2, model, drag)| SpeedLaw::new(c1, c2, model, drag).expect("valid law"))
}

/// Speed laws scaled to the model: c1 crosses it in 0.3 to 100 seconds.
fn speed_law() -> impl Strategy<Value = (f64, f64, SpeedModel, f64)> {
    (
        -2.0..0.5f64,
        prop_oneof![Just(0.0), 0.0..3.0f64],
        prop_oneof![Just(SpeedModel::ClosedForm), Just(SpeedModel::Inertial)],
        (-2.0..3.0f64).prop_map(|e| 10f64.powf(e)),
    )
}

fn make_law((c1, c2, model, drag): (f64, f64, SpeedModel, f64), scale: f64) -> SpeedLaw {
    let c1 = (10f64.powf(c1) * scale).clamp(1e-9, 1000.0);
    SpeedLaw::new(c1, c2, model, drag).expect("valid law")
}

/// Frame times: zero, the smallest, frames, seconds, and very long ones.
fn dt() -> impl Strategy<Value = f64> {
    prop_oneof![
        2 => Just(0.0),
        1 => Just(f64::MIN_POSITIVE),
        1 => 1e-9..1e-3f64,
        3 => Just(1.0 / 60.0),
        3 => 0.0..1.0f64,
        1 => 1.0..100.0f64,
        1 => Just(1e4),
    ]
}

/// The default limits, or small ones that steps and sources run into.
fn limits() -> impl Strategy<Value = StreamLimits> {
    prop_oneof![
        3 => Just(StreamLimits::default()),
        1 => (1u32..2_000, 1u32..20_000).prop_map(|(max_balls_per_step, max_balls)| {
            StreamLimits {
                max_balls_per_step,
                max_balls,
            }
        }),
    ]
}

fn droplet_is_finite(d: &Droplet) -> Result<(), TestCaseError> {
    prop_assert!(
        d.position.is_finite() && d.velocity.is_finite() && d.normal.is_finite(),
        "{d:?}"
    );
    prop_assert!(d.speed.is_finite() && d.speed >= 0.0, "{d:?}");
    prop_assert!(d.travelled.is_finite(), "{d:?}");
    prop_assert!(d.radius.is_finite() && d.radius > 0.0, "{d:?}");
    prop_assert!(d.normal.length() <= 1.0 + 1e-9, "{d:?}");
    Ok(())
}

fn ball_is_finite(b: &Ball) -> Result<(), TestCaseError> {
    prop_assert!(b.centre.is_finite() && b.normal.is_finite(), "{b:?}");
    prop_assert!(b.normal.length() <= 1.0 + 1e-9, "{b:?}");
    Ok(())
}

#[derive(Debug, Clone, Copy)]
enum Op {
    Step(f64),
    Gravity(GravitySpec),
    AddSource([f64; 3]),
    /// A negative, NaN or infinite dt: refused, nothing changes.
    BadStep(usize),
    /// A zero, NaN or infinite gravity: refused, nothing changes.
    BadGravity(usize),
    /// Take the new balls with `take_all_new_balls` (else source by source).
    TakeAll,
}

const BAD_DT: [f64; 5] = [-1e-9, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
const BAD_GRAVITY: [DVec3; 4] = [
    DVec3::ZERO,
    DVec3::new(f64::NAN, -1.0, 0.0),
    DVec3::new(0.0, f64::NEG_INFINITY, 0.0),
    DVec3::new(f64::INFINITY, f64::NEG_INFINITY, 0.0),
];

fn op() -> impl Strategy<Value = Op> {
    let unit = || [0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64];
    prop_oneof![
        8 => dt().prop_map(Op::Step),
        2 => gravity().prop_map(Op::Gravity),
        1 => unit().prop_map(Op::AddSource),
        1 => (0..BAD_DT.len()).prop_map(Op::BadStep),
        1 => (0..BAD_GRAVITY.len()).prop_map(Op::BadGravity),
        1 => Just(Op::TakeAll),
    ]
}

fn bbox_point(surface: &Surface, u: [f64; 3]) -> DVec3 {
    let bbox = surface.info().bbox;
    let (min, max) = (DVec3::from_array(bbox.min), DVec3::from_array(bbox.max));
    min + (max - min) * (DVec3::from_array(u) * 1.4 - 0.2)
}

/// What the checker remembers of a source between operations.
struct Seen {
    /// Height of the furthest point of the track so far, under the current gravity.
    height: f64,
    /// How far the next move may start above it (or the next ball from the last):
    /// after a gravity change, fronts re-walk from the closest point to where
    /// they are, snapped to an edge or vertex within `SNAP_BARY` (1e-9) of a face.
    slack: f64,
    last_ball: Option<DVec3>,
    travelled: f64,
    balls: usize,
}

fn snapshot(bleeding: &Bleeding) -> (Vec<(Droplet, usize)>, usize) {
    let sources = (0..bleeding.source_count())
        .map(|s| {
            (
                bleeding.droplet(s).expect("source exists"),
                bleeding.balls(s).expect("source exists").len(),
            )
        })
        .collect();
    (sources, bleeding.ball_count())
}

/// More than the balls one `step(dt)` can lay: every moving front runs at most
/// max(speed, c1) and lays a ball every spacing.
fn most_balls(bleeding: &Bleeding, dt: f64) -> f64 {
    let o = bleeding.options();
    (0..bleeding.source_count())
        .filter_map(|s| bleeding.droplet(s).ok())
        .filter(|d| d.stop.is_none())
        .map(|d| d.speed.max(o.speed.c1) * dt / o.ball_spacing + 2.0)
        .sum()
}

/// Takes the new balls of every source (one by one, or all at once) and checks
/// them and the droplets.
/// Streams started since last seen (new cuts, pools spilling, drops landing),
/// remembered from where each starts.
fn track_new_streams(bleeding: &Bleeding, seen: &mut Vec<Seen>) {
    for id in seen.len() as u32..bleeding.source_count() {
        let d = bleeding.droplet(id).expect("stream exists");
        seen.push(Seen {
            height: height(bleeding.options().gravity, d.position),
            slack: 0.0,
            last_ball: None,
            travelled: 0.0,
            balls: 0,
        });
    }
}

fn check_stream(
    surface: &Surface,
    bleeding: &mut Bleeding,
    seen: &mut Vec<Seen>,
    all_at_once: bool,
) -> Result<(), TestCaseError> {
    track_new_streams(bleeding, seen);
    let g = bleeding.options().gravity;
    let spacing = bleeding.options().ball_spacing;
    let law = bleeding.options().speed;
    let back = 0.0;
    let _ = law;
    let rise = RISE * surface.scale();
    let gap = spacing * (1.0 + 1e-9) + ON_SURFACE * surface.scale();
    let mut taken: Vec<Vec<Ball>> = vec![Vec::new(); seen.len()];
    if all_at_once {
        let all = bleeding.take_all_new_balls();
        let ids: Vec<u32> = all.iter().map(|(id, _)| *id).collect();
        prop_assert!(ids.windows(2).all(|w| w[0] < w[1]), "ids {ids:?}");
        for (id, balls) in all {
            prop_assert!(!balls.is_empty(), "source {id} listed with no balls");
            let slot = taken.get_mut(id as usize);
            prop_assert!(slot.is_some(), "unknown source {id}");
            if let Some(slot) = slot {
                *slot = balls.to_vec();
            }
        }
    } else {
        for (id, slot) in taken.iter_mut().enumerate() {
            *slot = bleeding
                .take_new_balls(id as u32)
                .expect("source exists")
                .to_vec();
        }
    }
    let mut total = 0;
    for ((id, seen), new) in seen.iter_mut().enumerate().zip(taken) {
        let id = id as u32;
        for ball in &new {
            ball_is_finite(ball)?;
            on_surface(surface, ball.centre, &format!("ball of source {id}"))?;
            let h = height(g, ball.centre);
            prop_assert!(
                h <= seen.height + rise + seen.slack,
                "source {id}: a ball climbs {} → {h}",
                seen.height
            );
            seen.height = h;
            if let Some(last) = seen.last_ball {
                let d = last.distance(ball.centre);
                prop_assert!(
                    d <= gap + seen.slack,
                    "source {id}: balls {d:e} apart (spacing {spacing:e})"
                );
            }
            seen.last_ball = Some(ball.centre);
        }
        seen.balls += new.len();
        prop_assert_eq!(seen.balls, bleeding.balls(id).expect("source exists").len());
        total += seen.balls;
        let d = bleeding.droplet(id).expect("source exists");
        droplet_is_finite(&d)?;
        on_surface(surface, d.position, &format!("droplet of source {id}"))?;
        let h = height(g, d.position);
        prop_assert!(
            h <= seen.height + rise + seen.slack,
            "source {id}: the droplet climbs {} → {h}",
            seen.height
        );
        seen.height = h;
        prop_assert!(
            d.travelled >= seen.travelled - back,
            "source {id}: travelled went back, {} → {}",
            seen.travelled,
            d.travelled
        );
        if d.travelled > seen.travelled {
            seen.slack = 0.0;
        }
        seen.travelled = d.travelled;
        if d.stop.is_some() {
            prop_assert_eq!(d.speed, 0.0);
        }
    }
    prop_assert_eq!(total, bleeding.ball_count());
    Ok(())
}

proptest! {
    #![proptest_config(config(64))]

    /// Property 6: bleeding from a few sources through random frame times and
    /// gravity changes. `step` fails on valid input only with a `Limit` error
    /// that its documented bound justifies, and then changes nothing; bad input
    /// is refused and changes nothing; no NaN; every ball and droplet is on the
    /// surface; balls are at most a spacing apart; no droplet climbs.
    #[test]
    fn bleeding_stays_on_the_surface_and_never_rises(
        spec in any_mesh(),
        first in gravity(),
        sources in vec([0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64], 1..4),
        ops in vec(op(), 1..25),
        law in speed_law(),
        radius in (-2.0..-1.0f64).prop_map(|e| 10f64.powf(e)),
        spacing in 0.05..=1.0f64 / 3.0,
        max_steps in prop_oneof![Just(100_000u32), 1u32..200],
        limits in limits(),
    ) {
        let surface = build(&spec)?;
        let radius = radius * surface.scale();
        let options = StreamOptions {
            speed: make_law(law, surface.scale()),
            gravity: first.resolve(&surface),
            ball_spacing: spacing * radius,
            max_steps,
            limits,
            ..StreamOptions::with_ball_radius(radius)
        };
        let mut bleeding = Bleeding::new(options).expect("valid stream options");
        let mut seen = Vec::new();
        let add = |bleeding: &mut Bleeding, seen: &mut Vec<Seen>, u: [f64; 3]| -> Result<(), TestCaseError> {
            let held = bleeding.ball_count();
            let id = match bleeding.add_source(&surface, bbox_point(&surface, u)) {
                Ok(id) => id,
                Err(e) => {
                    prop_assert_eq!(e.kind, ErrorKind::Limit, "{}", e.message);
                    prop_assert!(held + 1 > limits.max_balls as usize, "{}", e.message);
                    return Ok(());
                }
            };
            prop_assert!(id as usize >= seen.len(), "stream ids are new");
            track_new_streams(bleeding, seen);
            Ok(())
        };
        for &u in &sources {
            add(&mut bleeding, &mut seen, u)?;
        }
        check_stream(&surface, &mut bleeding, &mut seen, false)?;
        for op in &ops {
            match *op {
                Op::Step(dt) => {
                    let before = snapshot(&bleeding);
                    if let Err(e) = bleeding.step(&surface, dt) {
                        prop_assert_eq!(e.kind, ErrorKind::Limit, "step({}): {}", dt, e.message);
                        let room = limits
                            .max_balls_per_step
                            .min(limits.max_balls.saturating_sub(before.1 as u32));
                        let most = most_balls(&bleeding, dt);
                        prop_assert!(
                            most > f64::from(room),
                            "step({dt}) refused, though at most {most} balls fit in {room}: {}",
                            e.message
                        );
                        prop_assert_eq!(snapshot(&bleeding), before);
                    }
                }
                Op::Gravity(spec) => {
                    let g = spec.resolve(&surface);
                    let before = bleeding.options().gravity;
                    let result = bleeding.set_gravity(&surface, g);
                    prop_assert!(result.is_ok(), "set_gravity({g}) failed: {result:?}");
                    let after = bleeding.options().gravity;
                    if after != before {
                        for (id, seen) in seen.iter_mut().enumerate() {
                            let d = bleeding.droplet(id as u32).expect("source exists");
                            seen.height = height(after, d.position);
                            // Moving fronts restart at the closest point to where they are:
                            // that far (on slivers more than it should be: see the ignored
                            // closest-point test), plus the snap.
                            let restart = surface.point_position(&surface.closest_point(d.position));
                            seen.slack = ON_SURFACE * surface.scale() + d.position.distance(restart);
                        }
                    }
                }
                Op::AddSource(u) => add(&mut bleeding, &mut seen, u)?,
                Op::BadStep(i) => {
                    let before = snapshot(&bleeding);
                    prop_assert!(bleeding.step(&surface, BAD_DT[i]).is_err());
                    prop_assert_eq!(snapshot(&bleeding), before);
                }
                Op::BadGravity(i) => {
                    let before = (snapshot(&bleeding), bleeding.options().gravity);
                    prop_assert!(bleeding.set_gravity(&surface, BAD_GRAVITY[i]).is_err());
                    prop_assert_eq!((snapshot(&bleeding), bleeding.options().gravity), before);
                }
                Op::TakeAll => {}
            }
            let all_at_once = matches!(op, Op::TakeAll);
            check_stream(&surface, &mut bleeding, &mut seen, all_at_once)?;
        }
    }
}

proptest! {
    #![proptest_config(config(64))]

    /// What properties 3 and 6 lean on: on well-shaped meshes (no slivers) the
    /// crate's closest point is as close as the nearest face found by brute force.
    #[test]
    fn closest_point_is_the_closest_on_well_shaped_meshes(
        spec in clean_mesh(),
        queries in vec([0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64], 1..16),
    ) {
        let surface = build(&spec)?;
        let tolerance = ON_SURFACE * surface.scale();
        for &u in &queries {
            let p = bbox_point(&surface, u);
            let found = checks::off_surface(&surface, p);
            let best = checks::off_surface_brute(&surface, p);
            prop_assert!(
                (found - best).abs() <= tolerance,
                "closest point to {p} is {found:e} away, the nearest face {best:e}"
            );
        }
    }
}

// Bugs the properties found, minimised. Each test states what should hold.

/// Found by `every_track_point_lies_on_the_surface` (a track started on the edge
/// of a sliver that a `Collinear` flaw made). `Surface::closest_point` of a point
/// lying on a thin but kept triangle (smallest angle ~2e-8 rad, far above the
/// `DEGENERATE_SINE` cut of 1e-10) answers a point 6% of the model size away:
/// the closest-point-on-triangle routine loses all precision on slivers (its
/// error grows like 1e-16 / height²). `closest_point` places new sources and
/// the restart after `set_gravity`, so a droplet on such a face can jump: in
/// `bleeding_stays_on_the_surface_and_never_rises` (a random soup of 30 points,
/// scale 366) a front jumped 1.1e-5 uphill at a gravity change; that property
/// now allows exactly the jump the closest point explains.
#[test]
fn closest_point_finds_a_point_on_a_sliver_triangle() {
    let positions = [0.0, 0.0, 0.0, 0.5, 1e-8, 0.0, 1.0, 0.0, 0.0];
    let soup = bloodstream_core::load::from_arrays(&positions, &[0, 1, 2]).expect("one triangle");
    let surface = Surface::new(&soup, &Default::default()).expect("the sliver is kept");
    assert_eq!(surface.face_count(), 1);
    // On edge 0–1 of the triangle, at t = 0.275 (exactly on the surface).
    let p = DVec3::new(0.1375, 2.75e-9, 0.0);
    assert!(checks::off_surface_brute(&surface, p) < 1e-15);
    let q = surface.point_position(&surface.closest_point(p));
    // A bleed started there starts where the query says.
    let mut bleeding = Bleeding::new(StreamOptions::default()).expect("default options");
    bleeding.add_source(&surface, p).expect("a source");
    let bleed = bleeding.droplet(0).expect("source 0").position;
    let tolerance = 1e-9 * surface.scale();
    assert!(
        p.distance(q) <= tolerance && p.distance(bleed) <= tolerance,
        "closest point {q} is {:e} from {p}, the bleed starts at {bleed}",
        p.distance(q)
    );
}

/// Found by `nothing_is_nan`. A walk from a surface point with a NaN coordinate
/// stops at once as `Boundary` (as documented), but its track's `start` is
/// (NaN, NaN, NaN); a start id out of range gives a finite start (0, 0, 0).
/// Only reachable through the Rust API (the bindings and CLI start from
/// `closest_point` of a finite position).
#[test]
fn a_walk_from_a_nan_point_has_a_finite_start() {
    let positions = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0];
    let soup = bloodstream_core::load::from_arrays(&positions, &[0, 1, 2]).expect("one triangle");
    let surface = Surface::new(&soup, &Default::default()).expect("a triangle");
    for start in [
        SurfacePoint::Face {
            face: 0,
            bary: DVec3::new(f64::NAN, 0.5, 0.5),
        },
        SurfacePoint::Edge {
            edge: 0,
            t: f64::INFINITY,
        },
    ] {
        let track = trace(&surface, start, &WalkOptions::default());
        assert_eq!((track.stop, track.segments.len()), (Stop::Boundary, 0));
        assert!(
            track.start.is_finite(),
            "start {} from {start:?}",
            track.start
        );
    }
}

/// Found by `bleeding_stays_on_the_surface_and_never_rises` (a step of 1e-9 s).
/// The inertial law's `distance_after(v0, terminal, t) = terminal·t +
/// (v0 − terminal)(1 − e^(−drag·t))/drag` cancels catastrophically for small
/// drag·t: from rest, with the default constants, 1e-12 s gives −2.3e-19 m
/// (true value terminal·drag·t²/2 = 1.6e-25 m), so a droplet steps back and its
/// `travelled` goes negative. `exp_m1` would keep it exact.
#[test]
fn inertial_distance_after_a_tiny_time_is_not_negative() {
    let law = SpeedLaw {
        model: SpeedModel::Inertial,
        ..SpeedLaw::default()
    };
    let d = law.distance_after(0.0, 0.04, 1e-12);
    assert!(d >= 0.0, "distance_after(0, 0.04, 1e-12) = {d:e}");
    // The same through the stream: a vertical triangle, a step of 1e-12 s.
    let positions = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    let soup = bloodstream_core::load::from_arrays(&positions, &[0, 1, 2]).expect("one triangle");
    let surface = Surface::new(&soup, &Default::default()).expect("a triangle");
    let options = StreamOptions {
        speed: law,
        ..StreamOptions::default()
    };
    let mut bleeding = Bleeding::new(options).expect("valid options");
    bleeding
        .add_source(&surface, DVec3::new(0.25, 0.5, 0.0))
        .expect("a source");
    bleeding.step(&surface, 1e-12).expect("valid dt");
    let travelled = bleeding.droplet(0).expect("source 0").travelled;
    assert!(travelled >= 0.0, "travelled {travelled:e}");
}

/// Found by `nothing_is_nan` (a random soup; this is a four-face version). A
/// droplet runs fast down a steep face onto a nearly flat one, where, with the
/// documented extremes c2 = 100 and drag = 1e6, its terminal speed is ~1e-40
/// m/s. Cut at `max_time`, the last piece is re-timed from its rounded length,
/// and the law never covers the rounding excess: `time` is infinite and the last
/// speed 0, though `SpeedLaw::new` promises every time finite. (Starting at
/// x = 0.3 instead, the rounding goes the other way: stop `MaxTime` at 1 s with
/// `time` = 0.0025 s.)
#[test]
fn timed_trace_time_is_finite_at_a_max_time_cut() {
    let positions = [
        0.0, 1.0, 0.0, 1.0, 1.0, 0.0, // top edge
        0.0, 0.0, 0.01, 1.0, 0.0, 0.01, // crease: the face above is nearly vertical
        0.0, -0.01, 1.0, 1.0, -0.01, 1.0, // the face below dips 1 in 100
    ];
    let indices = [0, 2, 1, 1, 2, 3, 2, 4, 3, 3, 4, 5];
    let soup = bloodstream_core::load::from_arrays(&positions, &indices).expect("four faces");
    let surface = Surface::new(&soup, &Default::default()).expect("a fold");
    let law = SpeedLaw::new(1000.0, 100.0, SpeedModel::Inertial, 1e6).expect("in range");
    let at = DVec3::new(0.01, 0.9, 0.001);
    let timed = timed_trace(&surface, at, &WalkOptions::default(), &law, 1.0).expect("valid");
    assert_eq!(timed.stop, Stop::MaxTime);
    assert!(
        timed.time.is_finite() && timed.time <= 1.0 + 1e-9,
        "time {} (max_time 1), speeds {:?}",
        timed.time,
        timed.speeds
    );
    assert!(
        timed.speeds.iter().all(|&v| v > 0.0),
        "speeds {:?}",
        timed.speeds
    );
}
