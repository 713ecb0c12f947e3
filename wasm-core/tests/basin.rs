//! Pools that fill and spill (`basin`): levels against analytic bowls and an
//! independent exact-on-the-mesh computation, spills over the lowest rim point
//! of tilted bowls and craters, flats, boundaries, closed meshes, extreme
//! volumes, and re-levelling when gravity turns.

#[path = "common/mod.rs"]
mod common;

use bloodstream_core::basin::{fill, relevel, Basin, Pool, Relevel, Side, SpillKind};
use bloodstream_core::error::ErrorKind;
use bloodstream_core::surface::{Surface, SurfacePoint};
use bloodstream_core::walk::{trace, WalkOptions};
use common::{blob, disc, grid, surface, Rng};
use glam::DVec3;
use std::f64::consts::PI;

const DOWN: DVec3 = DVec3::new(0.0, -9.81, 0.0);

fn vertex(point: SurfacePoint) -> u32 {
    match point {
        SurfacePoint::Vertex(v) => v,
        other => panic!("expected a vertex, got {other:?}"),
    }
}

/// The vertex nearest `p`.
fn nearest(surface: &Surface, p: DVec3) -> u32 {
    (0..surface.vertex_count())
        .min_by(|&a, &b| {
            let (da, db) = (
                surface.position(a).distance(p),
                surface.position(b).distance(p),
            );
            da.total_cmp(&db)
        })
        .unwrap()
}

/// The lowest vertex under `gravity` among those where `keep` holds.
fn lowest(surface: &Surface, gravity: DVec3, keep: impl Fn(DVec3) -> bool) -> u32 {
    let up = -gravity.normalize();
    (0..surface.vertex_count())
        .filter(|&v| keep(surface.position(v)))
        .min_by(|&a, &b| (surface.position(a).dot(up)).total_cmp(&surface.position(b).dot(up)))
        .unwrap()
}

/// The water side `Side::Auto` picks at `pit`: +1 for the faces' front.
fn auto_sign(surface: &Surface, pit: u32, up: DVec3) -> f64 {
    let facing: f64 = surface
        .vertex_faces(pit)
        .iter()
        .map(|&f| {
            let [a, b, c] = surface.corners(f);
            (b - a).cross(c - a).dot(up)
        })
        .sum();
    if facing < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// Independent exact volume and wetted area below `level` around `pit`: the
/// connected part of {height < level} found by a search over edges, each of
/// its faces clipped at the level (Sutherland–Hodgman), the clipped polygon
/// fanned into triangles, and the water column over each summed.
fn brute_force(surface: &Surface, pit: u32, up: DVec3, level: f64, sign: f64) -> (f64, f64) {
    let h = |p: DVec3| p.dot(up);
    let n = surface.vertex_count() as usize;
    let mut seen = vec![false; n];
    seen[pit as usize] = true;
    let mut stack = vec![pit];
    let mut faces = std::collections::BTreeSet::new();
    while let Some(v) = stack.pop() {
        faces.extend(surface.vertex_faces(v).iter().copied());
        for e in surface.vertex_edges(v) {
            let [a, b] = surface.edge(e).vertices;
            let o = if a == v { b } else { a };
            // (Just below: a full pool's level is its rim vertex's height, up to rounding.)
            if !seen[o as usize] && h(surface.position(o)) < level - 1e-12 * surface.scale() {
                seen[o as usize] = true;
                stack.push(o);
            }
        }
    }
    let (mut volume, mut area) = (0.0, 0.0);
    for f in faces {
        let corners = surface.corners(f);
        let mut polygon = Vec::new();
        for i in 0..3 {
            let (p, q) = (corners[i], corners[(i + 1) % 3]);
            let (dp, dq) = (h(p) - level, h(q) - level);
            if dp <= 0.0 {
                polygon.push(p);
            }
            if (dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0) {
                polygon.push(p + (q - p) * (dp / (dp - dq)));
            }
        }
        for i in 1..polygon.len().saturating_sub(1) {
            let (a, b, c) = (polygon[0], polygon[i], polygon[i + 1]);
            let cross = (b - a).cross(c - a);
            let mean = (h(a) + h(b) + h(c)) / 3.0;
            volume += sign * 0.5 * cross.dot(up) * (level - mean);
            area += 0.5 * cross.length();
        }
    }
    (volume, area)
}

/// Checks a pool against the brute force at its level.
fn check_exact(surface: &Surface, pool: &Pool, sign: f64) {
    let pit = vertex(pool.pit);
    let (volume, area) = brute_force(surface, pit, pool.up, pool.level, sign);
    let tolerance = 1e-9 * pool.volume.max(1e-300);
    assert!(
        (volume - pool.volume).abs() <= tolerance,
        "exact volume {volume:e} vs pool {:e}",
        pool.volume
    );
    assert!(
        (area - pool.area).abs() <= 1e-9 * area.max(1e-12),
        "exact area {area} vs pool {}",
        pool.area
    );
}

fn check_finite(pool: &Pool, volume: f64) {
    let values = [
        pool.level,
        pool.depth,
        pool.area,
        pool.top_area,
        pool.volume,
        pool.excess,
    ];
    assert!(values.iter().all(|x| x.is_finite()), "{pool:?}");
    assert!(pool.depth >= 0.0 && pool.area >= 0.0 && pool.volume >= 0.0 && pool.excess >= 0.0);
    let expected = if volume.is_nan() {
        0.0
    } else {
        volume.clamp(0.0, f64::MAX)
    };
    let sum = pool.volume + pool.excess;
    assert!(
        (sum - expected).abs() <= 1e-12 * expected,
        "held {} + excess {} != {expected}",
        pool.volume,
        pool.excess
    );
    assert_eq!(pool.is_full(), pool.spill.is_some());
    if let Some(spill) = pool.spill {
        assert!(spill.level.is_finite() && spill.position.is_finite());
        assert!((spill.level - pool.level).abs() <= 1e-12 * (1.0 + pool.level.abs()));
    } else {
        assert_eq!(pool.excess, 0.0);
    }
}

/// y = a r² on the unit disc (rim at height a), its lowest vertex moved to the origin.
fn paraboloid(n: u32, a: f64, rng: &mut Rng) -> (Surface, u32) {
    let mut s = disc(n, 0.3, rng, |x, z| a * (x * x + z * z));
    let centre = (0..s.positions.len())
        .min_by(|&i, &j| s.positions[i].length().total_cmp(&s.positions[j].length()))
        .unwrap();
    s.positions[centre] = DVec3::ZERO;
    let surface = surface(&s);
    let pit = nearest(&surface, DVec3::ZERO);
    (surface, pit)
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn paraboloid_level_matches_the_filled_volume() {
    let a = 1.0;
    let (surface, pit) = paraboloid(64, a, &mut Rng(1));
    let basin = Basin::new(&surface, SurfacePoint::Vertex(pit), DOWN, Side::Auto).unwrap();
    for volume in [0.01, 0.05, 0.3, 0.8, 1.4] {
        let pool = fill(
            &surface,
            SurfacePoint::Vertex(pit),
            DOWN,
            volume,
            Side::Auto,
        )
        .unwrap();
        check_finite(&pool, volume);
        assert!(!pool.is_full());
        assert_eq!(pool.pit, SurfacePoint::Vertex(pit));
        // Analytic: V(h) = π h² / (2a); wetted area π/(6a²)((1+4ah)^{3/2} − 1); free surface π h/a.
        let h = (2.0 * a * volume / PI).sqrt();
        let wetted = PI / (6.0 * a * a) * ((1.0 + 4.0 * a * h).powf(1.5) - 1.0);
        println!(
            "paraboloid V={volume}: level {:.6} analytic {h:.6} ({:.3e}); area {:.5} analytic {wetted:.5}",
            pool.level,
            relative(pool.level, h),
            pool.area
        );
        assert!(
            relative(pool.level, h) < 0.01,
            "level {} vs {h}",
            pool.level
        );
        assert!(relative(pool.depth, h) < 0.01);
        assert!(relative(pool.area, wetted) < 0.01);
        assert!(relative(pool.top_area, PI * h / a) < 0.02);
        assert_eq!(pool.volume, volume);
        check_exact(&surface, &pool, -1.0);
        // The precomputed basin answers the same pool.
        let again = basin.pool(volume);
        assert!((again.level - pool.level).abs() <= 1e-12);
        assert_eq!(again.faces, pool.faces);
        assert!(pool
            .vertices
            .iter()
            .all(|&v| surface.position(v).y <= pool.level));
        assert!((basin.volume_below(pool.level) - volume).abs() <= 1e-12 * volume);
    }
}

#[test]
fn upright_paraboloid_fills_to_its_rim() {
    let a = 0.5;
    let (surface, pit) = paraboloid(64, a, &mut Rng(2));
    let basin = Basin::new(&surface, SurfacePoint::Vertex(pit), DOWN, Side::Auto).unwrap();
    let spill = *basin.spill();
    assert_eq!(spill.kind, SpillKind::Boundary);
    // Every rim vertex lies at height a: the spill level is exact.
    assert!(
        (spill.level - a).abs() < 1e-12,
        "spill level {}",
        spill.level
    );
    let capacity = PI * a / 2.0;
    println!(
        "upright bowl capacity {} analytic {capacity}",
        basin.capacity()
    );
    assert!(relative(basin.capacity(), capacity) < 0.01);
    let pool = fill(&surface, SurfacePoint::Vertex(pit), DOWN, 10.0, Side::Auto).unwrap();
    check_finite(&pool, 10.0);
    assert!(pool.is_full());
    assert_eq!(pool.volume, basin.capacity());
    assert!((pool.excess - (10.0 - basin.capacity())).abs() < 1e-12);
    check_exact(&surface, &pool, -1.0);
}

#[test]
fn tilted_paraboloid_spills_at_its_lowest_rim_point() {
    let a = 0.5;
    let (surface, _) = paraboloid(64, a, &mut Rng(3));
    for degrees in [5.0_f64, 10.0, 15.0] {
        let theta = degrees.to_radians();
        // Gravity tilted toward +x: up = (−sin θ, cos θ, 0), lowest rim point at (1, a, 0).
        let gravity = DVec3::new(theta.sin(), -theta.cos(), 0.0);
        let up = -gravity;
        let pit = lowest(&surface, gravity, |_| true);
        let pool = fill(
            &surface,
            SurfacePoint::Vertex(pit),
            gravity,
            100.0,
            Side::Auto,
        )
        .unwrap();
        check_finite(&pool, 100.0);
        let spill = pool.spill.unwrap();
        assert_eq!(spill.kind, SpillKind::Boundary);
        assert!(
            spill.position.distance(DVec3::new(1.0, a, 0.0)) < 1e-12,
            "spills at {}",
            spill.position
        );
        assert!((spill.level - (a * theta.cos() - theta.sin())).abs() < 1e-12);
        // The flat level is tangent to the rim at its lowest point: the cut is a
        // disc of radius R = 1 − tan θ/(2a) and holds π a R⁴ / 2.
        let radius = 1.0 - theta.tan() / (2.0 * a);
        let capacity = PI * a * radius.powi(4) / 2.0;
        println!(
            "tilted {degrees}°: capacity {} analytic {capacity} ({:.2e})",
            pool.volume,
            relative(pool.volume, capacity)
        );
        assert!(relative(pool.volume, capacity) < 0.01);
        assert!((pool.excess - (100.0 - pool.volume)).abs() < 1e-9);
        check_exact(&surface, &pool, auto_sign(&surface, pit, up));
    }
}

/// f(r) = r² − r⁴/(2 R0²): a crater whose ridge (r = R0) falls away outside.
fn crater(r0: f64) -> impl Fn(f64, f64) -> f64 {
    move |x, z| {
        let r2 = x * x + z * z;
        r2 - r2 * r2 / (2.0 * r0 * r0)
    }
}

#[test]
fn crater_spills_over_its_lowest_saddle() {
    let r0 = 0.6;
    let f = crater(r0);
    let mesh = grid(96, 0.3, &mut Rng(4), |_, _| false, &f);
    let surface = surface(&mesh);
    let theta = 5.0_f64.to_radians();
    let gravity = DVec3::new(theta.sin(), -theta.cos(), 0.0) * 9.81;
    let up = -gravity.normalize();
    // Along z = 0 the height is g(x) = −x sin θ + f(x) cos θ; the saddle is its
    // local maximum on the ridge's low side: f'(x) = tan θ with f'' < 0.
    let slope = |x: f64| 2.0 * x - 2.0 * x.powi(3) / (r0 * r0) - theta.tan();
    let (mut lo, mut hi) = (r0 / 3.0_f64.sqrt(), r0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if slope(mid) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let saddle_x = 0.5 * (lo + hi);
    let saddle = DVec3::new(saddle_x, f(saddle_x, 0.0), 0.0);
    let saddle_level = saddle.dot(up);
    let pit = lowest(&surface, gravity, |p| p.x * p.x + p.z * p.z < 0.09);
    let pool = fill(
        &surface,
        SurfacePoint::Vertex(pit),
        gravity,
        5.0,
        Side::Auto,
    )
    .unwrap();
    check_finite(&pool, 5.0);
    let spill = pool.spill.unwrap();
    println!(
        "crater: spill level {:.5} analytic {saddle_level:.5}; at {:.4} analytic {saddle:.4}",
        spill.level, spill.position
    );
    assert_eq!(spill.kind, SpillKind::Outlet);
    assert!((spill.level - saddle_level).abs() < 2e-3);
    assert!(spill.position.distance(saddle) < 0.06, "{}", spill.position);
    // The front carrying the excess starts below the level, outside the basin,
    // and never walks back into it.
    let start = vertex(spill.start);
    assert!(surface.position(start).dot(up) < spill.level);
    assert!(!pool.vertices.contains(&start));
    let track = trace(
        &surface,
        spill.start,
        &WalkOptions {
            gravity,
            ..Default::default()
        },
    );
    assert!(track.segments.iter().all(|s| s.to.dot(up) < spill.level));
    check_exact(&surface, &pool, auto_sign(&surface, pit, up));
    // Half of it: not full, same basin.
    let half = fill(
        &surface,
        SurfacePoint::Vertex(pit),
        gravity,
        0.5 * pool.volume,
        Side::Auto,
    )
    .unwrap();
    assert!(!half.is_full() && half.level < spill.level);
    check_exact(&surface, &half, auto_sign(&surface, pit, up));
}

/// y = k·max(0, r − r0): a flat disc of radius r0 inside a cone.
fn flat_bowl(r0: f64, k: f64, rng: &mut Rng) -> Surface {
    surface(&disc(64, 0.0, rng, move |x, z| {
        k * ((x * x + z * z).sqrt() - r0).max(0.0)
    }))
}

#[test]
fn flat_bottomed_bowl_fills_from_any_point_of_its_flat() {
    let (r0, k) = (0.4, 1.0);
    let surface = flat_bowl(r0, k, &mut Rng(5));
    let centre = nearest(&surface, DVec3::ZERO);
    assert_eq!(surface.position(centre), DVec3::ZERO);
    let flat = |v: u32| surface.position(v).y == 0.0;
    let edge = (0..surface.edge_count())
        .find(|&e| {
            surface.edge(e).vertices.iter().all(|&v| flat(v))
                && surface.position(surface.edge(e).vertices[0]).length() > 0.2
        })
        .unwrap();
    let face = (0..surface.face_count())
        .find(|&f| {
            surface.triangle(f).iter().all(|&v| flat(v)) && surface.corners(f)[0].length() > 0.2
        })
        .unwrap();
    let starts = [
        SurfacePoint::Vertex(centre),
        SurfacePoint::Edge { edge, t: 0.5 },
        SurfacePoint::Face {
            face,
            bary: DVec3::splat(1.0 / 3.0),
        },
    ];
    // V(h) = π r0² h + π r0 h²/k + π h³/(3k²).
    let analytic = |h: f64| PI * r0 * r0 * h + PI * r0 * h * h / k + PI * h.powi(3) / (3.0 * k * k);
    for h in [0.02, 0.1, 0.3] {
        let volume = analytic(h);
        let pools: Vec<Pool> = starts
            .iter()
            .map(|&s| fill(&surface, s, DOWN, volume, Side::Auto).unwrap())
            .collect();
        println!("flat bowl h={h}: level {:.5}", pools[0].level);
        assert!(
            relative(pools[0].level, h) < 0.02,
            "{} vs {h}",
            pools[0].level
        );
        for pool in &pools {
            check_finite(pool, volume);
            assert!((pool.level - pools[0].level).abs() < 1e-12);
            check_exact(&surface, pool, -1.0);
        }
    }
    // A film far thinner than the mesh: it covers the flat, level = V / flat area.
    let flat_area: f64 = (0..surface.face_count())
        .filter(|&f| surface.triangle(f).iter().all(|&v| flat(v)))
        .map(|f| {
            let [a, b, c] = surface.corners(f);
            0.5 * (b - a).cross(c - a).length()
        })
        .sum();
    let film = fill(&surface, starts[1], DOWN, 1e-9, Side::Auto).unwrap();
    assert!(
        relative(film.level, 1e-9 / flat_area) < 1e-3,
        "{}",
        film.level
    );
    assert!(film.area >= flat_area * (1.0 - 1e-9));
    // No volume: zero depth at the pit, nothing wetted.
    for start in starts {
        let empty = fill(&surface, start, DOWN, 0.0, Side::Auto).unwrap();
        check_finite(&empty, 0.0);
        assert_eq!(
            (empty.level, empty.depth, empty.area, empty.volume),
            (0.0, 0.0, 0.0, 0.0)
        );
        assert!(!empty.is_full() && empty.faces.is_empty());
    }
}

#[test]
fn terrace_on_a_slope_holds_nothing_and_drains() {
    // Flat for |x| ≤ 0.2, rising to −x, falling to +x.
    let mesh = grid(
        20,
        0.0,
        &mut Rng(6),
        |_, _| false,
        |x, _| -0.3 * (x - x.clamp(-0.2, 0.2)),
    );
    let surface = surface(&mesh);
    let centre = nearest(&surface, DVec3::ZERO);
    for volume in [0.0, 1e-3] {
        let pool = fill(
            &surface,
            SurfacePoint::Vertex(centre),
            DOWN,
            volume,
            Side::Auto,
        )
        .unwrap();
        check_finite(&pool, volume);
        let spill = pool.spill.unwrap();
        assert_eq!(spill.kind, SpillKind::Outlet);
        assert_eq!((pool.volume, pool.excess), (0.0, volume));
        assert!((spill.position.x - 0.2).abs() < 1e-12 && spill.position.y.abs() < 1e-12);
        assert!(surface.position(vertex(spill.start)).y < 0.0);
        match relevel(
            &surface,
            SurfacePoint::Vertex(centre),
            DOWN,
            volume,
            Side::Auto,
        )
        .unwrap()
        {
            Relevel::Drains {
                volume: v,
                spill: s,
            } => {
                assert_eq!(v, volume);
                assert_eq!(s, spill);
            }
            other => panic!("a terrace drains: {other:?}"),
        }
    }
}

#[test]
fn pools_reaching_a_boundary_spill_there() {
    // A half-pipe y = x²: its flat valley runs out to the open ends z = ±1.
    let pipe = surface(&grid(20, 0.0, &mut Rng(7), |_, _| false, |x, _| x * x));
    let centre = nearest(&pipe, DVec3::ZERO);
    let pool = fill(&pipe, SurfacePoint::Vertex(centre), DOWN, 1e-4, Side::Auto).unwrap();
    check_finite(&pool, 1e-4);
    let spill = pool.spill.unwrap();
    assert_eq!(spill.kind, SpillKind::Boundary);
    assert_eq!((pool.volume, pool.level), (0.0, 0.0));
    assert!(spill.position.x.abs() < 1e-12 && (spill.position.z.abs() - 1.0).abs() < 1e-12);
    // Tilted along the valley, its lowest point is a boundary vertex: nothing pools.
    let sloped = surface(&grid(
        20,
        0.0,
        &mut Rng(8),
        |_, _| false,
        |x, z| x * x - 0.1 * z,
    ));
    let end = nearest(&sloped, DVec3::new(0.0, -0.1, 1.0));
    assert!(sloped.is_boundary_vertex(end));
    let pool = fill(&sloped, SurfacePoint::Vertex(end), DOWN, 1e-4, Side::Auto).unwrap();
    check_finite(&pool, 1e-4);
    let spill = pool.spill.unwrap();
    assert_eq!(
        (spill.kind, spill.point),
        (SpillKind::Boundary, SurfacePoint::Vertex(end))
    );
    assert_eq!(pool.excess, 1e-4);
    assert!(matches!(
        relevel(&sloped, SurfacePoint::Vertex(end), DOWN, 1e-4, Side::Auto).unwrap(),
        Relevel::Drains { .. }
    ));
}

#[test]
fn zero_and_huge_volumes() {
    let (surface, pit) = paraboloid(32, 1.0, &mut Rng(9));
    let start = SurfacePoint::Vertex(pit);
    let empty = fill(&surface, start, DOWN, 0.0, Side::Auto).unwrap();
    check_finite(&empty, 0.0);
    assert!(!empty.is_full());
    assert_eq!(
        (empty.level, empty.depth, empty.area, empty.volume),
        (0.0, 0.0, 0.0, 0.0)
    );
    assert!(empty.faces.is_empty());
    assert_eq!(empty.vertices, vec![pit]);
    let capacity = Basin::new(&surface, start, DOWN, Side::Auto)
        .unwrap()
        .capacity();
    for volume in [
        1e-300,
        1e-20,
        1e-6,
        capacity,
        1e30,
        f64::MAX,
        f64::INFINITY,
        f64::NAN,
        -1.0,
        f64::NEG_INFINITY,
    ] {
        let pool = fill(&surface, start, DOWN, volume, Side::Auto).unwrap();
        check_finite(&pool, volume);
        if volume >= capacity {
            assert!(pool.is_full() && pool.volume == capacity);
        } else if volume > 0.0 {
            assert!(!pool.is_full() && pool.depth > 0.0 && pool.volume == volume);
        } else {
            assert_eq!((pool.volume, pool.depth, pool.excess), (0.0, 0.0, 0.0));
        }
    }
    let tiny = fill(&surface, start, DOWN, 1e-20, Side::Auto).unwrap();
    check_exact(&surface, &tiny, -1.0);
}

/// The volume enclosed by a closed, outward mesh.
fn enclosed(surface: &Surface) -> f64 {
    (0..surface.face_count())
        .map(|f| {
            let [a, b, c] = surface.corners(f);
            a.dot(b.cross(c)) / 6.0
        })
        .sum()
}

#[test]
fn closed_blob_bottom_hangs_or_fills_like_a_cup() {
    let surface = surface(&blob(8, 0.0, &mut Rng(10)));
    let bottom = nearest(&surface, DVec3::NEG_Y);
    let top = nearest(&surface, DVec3::Y);
    let start = SurfacePoint::Vertex(bottom);
    // Outward normals, water on the outside: the bottom is an overhang.
    let hanging = fill(&surface, start, DOWN, 1e-3, Side::Front).unwrap();
    check_finite(&hanging, 1e-3);
    let spill = hanging.spill.unwrap();
    assert_eq!((spill.kind, spill.point), (SpillKind::Overhang, start));
    assert_eq!(hanging.excess, 1e-3);
    assert!(matches!(
        relevel(&surface, start, DOWN, 1e-3, Side::Front).unwrap(),
        Relevel::Drains { spill: s, .. } if s.kind == SpillKind::Overhang
    ));
    // The top is no minimum.
    assert!(matches!(
        relevel(&surface, SurfacePoint::Vertex(top), DOWN, 1e-3, Side::Front).unwrap(),
        Relevel::Drains { spill: s, .. } if s.kind == SpillKind::Outlet
    ));
    // Water on the side facing up at the pit (the inside): a cup. Half of the
    // enclosed volume fills the lower half exactly (the mesh is symmetric).
    let inside = enclosed(&surface);
    let half = fill(&surface, start, DOWN, 0.5 * inside, Side::Auto).unwrap();
    check_finite(&half, 0.5 * inside);
    println!("blob: half volume level {:e}", half.level);
    assert!(!half.is_full() && half.level.abs() < 1e-9);
    check_exact(&surface, &half, -1.0);
    assert_eq!(
        fill(&surface, start, DOWN, 0.5 * inside, Side::Back).unwrap(),
        half
    );
    // More than it holds: full to the top, sealed.
    let full = fill(&surface, start, DOWN, 2.0 * inside, Side::Auto).unwrap();
    check_finite(&full, 2.0 * inside);
    let spill = full.spill.unwrap();
    assert_eq!(
        (spill.kind, spill.point),
        (SpillKind::Sealed, SurfacePoint::Vertex(top))
    );
    assert!(
        relative(full.volume, inside) < 1e-9,
        "{} vs {inside}",
        full.volume
    );
    assert_eq!(full.vertices.len(), surface.vertex_count() as usize);
}

#[test]
fn turning_the_bowl_drains_or_relevels_its_pool() {
    let a = 1.0;
    let (surface, pit) = paraboloid(64, a, &mut Rng(11));
    let start = SurfacePoint::Vertex(pit);
    let volume = 0.3;
    let pool = fill(&surface, start, DOWN, volume, Side::Auto).unwrap();
    assert!(!pool.is_full());
    // Turned by 90° or upside down, the pit is no longer a minimum: it drains.
    for gravity in [DVec3::NEG_X, DVec3::Z * 3.0, DVec3::Y] {
        match relevel(&surface, pool.pit, gravity, volume, Side::Auto).unwrap() {
            Relevel::Drains { volume: v, spill } => {
                assert_eq!(v, volume);
                assert_eq!(spill.point, start);
                let up = -gravity.normalize();
                assert!(surface.position(vertex(spill.start)).dot(up) < 0.0);
            }
            other => panic!("turned by {gravity}: {other:?}"),
        }
    }
    // Tilted by 1°, the pit still holds: the pool re-levels, its volume kept.
    let theta = 1.0_f64.to_radians();
    let gravity = DVec3::new(theta.sin(), -theta.cos(), 0.0);
    let Relevel::Pool(tilted) = relevel(&surface, pool.pit, gravity, volume, Side::Auto).unwrap()
    else {
        panic!("a 1° tilt keeps the pool");
    };
    check_finite(&tilted, volume);
    assert_eq!(tilted.volume, volume);
    check_exact(&surface, &tilted, -1.0);
    // Analytic: the tilted cut y = x tan θ + c holds π a R⁴/2 with
    // R² = (c + tan²θ/(4a))/a, and level = c cos θ.
    let radius2 = (2.0 * volume / (PI * a)).sqrt();
    let level = theta.cos() * (a * radius2 - theta.tan().powi(2) / (4.0 * a));
    println!("tilted pool level {} analytic {level}", tilted.level);
    assert!(relative(tilted.level, level) < 0.01);
    // Only gravity's direction matters.
    for scale in [1e-6, 1e6] {
        let Relevel::Pool(scaled) =
            relevel(&surface, pool.pit, gravity * scale, volume, Side::Auto).unwrap()
        else {
            panic!("scaled gravity");
        };
        assert!((scaled.level - tilted.level).abs() < 1e-12);
    }
}

#[test]
fn random_pools_match_the_exact_mesh_volume() {
    let mut rng = Rng(12);
    let meshes = [
        surface(&blob(6, 0.15, &mut rng)),
        surface(&grid(
            40,
            0.3,
            &mut rng,
            |_, _| false,
            |x, z| 0.2 * (3.0 * x).sin() * (2.0 * z).cos() + 0.1 * (x * x + z * z),
        )),
    ];
    let mut checked = 0;
    for surface in &meshes {
        for _ in 0..60 {
            let gravity = rng.direction() * rng.range(0.1, 10.0);
            let up = -gravity.normalize();
            // Mostly where a front stops (a minimum or a flat, maybe on an edge or
            // face), sometimes any vertex.
            let any = SurfacePoint::Vertex((rng.unit() * surface.vertex_count() as f64) as u32);
            let start = if rng.unit() < 0.8 {
                let options = WalkOptions {
                    gravity,
                    ..Default::default()
                };
                let track = trace(surface, any, &options);
                track.segments.last().map_or(any, |s| s.end)
            } else {
                any
            };
            let volume = 10f64.powf(rng.range(-9.0, 0.0));
            let side = [Side::Auto, Side::Front, Side::Back][(rng.unit() * 3.0) as usize];
            let pool = fill(surface, start, gravity, volume, side).unwrap();
            check_finite(&pool, volume);
            let pit = vertex(pool.pit);
            let above = 1e-12 * surface.scale();
            assert!(pool
                .vertices
                .iter()
                .all(|&v| surface.position(v).dot(up) <= pool.level + above));
            if pool.volume > 0.0 {
                let sign = match side {
                    Side::Auto => auto_sign(surface, pit, up),
                    Side::Front => 1.0,
                    Side::Back => -1.0,
                };
                check_exact(surface, &pool, sign);
                checked += 1;
            }
            let basin = Basin::new(surface, start, gravity, side).unwrap();
            let again = basin.pool(volume);
            assert!((again.level - pool.level).abs() <= 1e-9 * surface.scale());
            assert_eq!(again.is_full(), pool.is_full());
        }
    }
    println!("{checked} of 120 random pools held water");
    assert!(checked > 30, "only {checked} pools held water");
}

#[test]
fn bad_arguments_are_errors() {
    let (surface, pit) = paraboloid(8, 1.0, &mut Rng(13));
    let start = SurfacePoint::Vertex(pit);
    for gravity in [DVec3::ZERO, DVec3::NAN, DVec3::new(f64::INFINITY, 0.0, 0.0)] {
        let error = fill(&surface, start, gravity, 1.0, Side::Auto).unwrap_err();
        assert_eq!(error.kind, ErrorKind::Argument);
    }
    let error = fill(
        &surface,
        SurfacePoint::Vertex(u32::MAX),
        DOWN,
        1.0,
        Side::Auto,
    )
    .unwrap_err();
    assert_eq!(error.kind, ErrorKind::Argument);
    assert!(Basin::new(
        &surface,
        SurfacePoint::Edge {
            edge: 0,
            t: f64::NAN
        },
        DOWN,
        Side::Auto
    )
    .is_err());
    assert!(relevel(&surface, start, DVec3::ZERO, 1.0, Side::Auto).is_err());
    // Tiny and huge gravity magnitudes are fine.
    for gravity in [DOWN * 1e-300, DOWN * 1e300] {
        let pool = fill(&surface, start, gravity, 0.1, Side::Auto).unwrap();
        check_finite(&pool, 0.1);
    }
}

#[test]
fn two_pools_spilling_into_each_other_merge() {
    // Two wells (x ≈ ±0.5) over a saddle at x = 0, y ≈ 0.25; the outer rim
    // is lowest at the open edges z = ±1 (y ≈ 0.5).
    let height = |x: f64, z: f64| 4.0 * (x * x - 0.25).powi(2) + 0.5 * z * z + 0.05 * x;
    let surface = surface(&grid(40, 0.3, &mut Rng(14), |i, _| i == 20, height));
    let left = lowest(&surface, DOWN, |p| p.x < 0.0);
    let right = lowest(&surface, DOWN, |p| p.x > 0.0);
    let [a, b] = [left, right]
        .map(|pit| Basin::new(&surface, SurfacePoint::Vertex(pit), DOWN, Side::Auto).unwrap());
    let (sa, sb) = (*a.spill(), *b.spill());
    assert_eq!((sa.kind, sb.kind), (SpillKind::Outlet, SpillKind::Outlet));
    // The same rim point, each spilling into the other.
    assert_eq!(sa.point, sb.point);
    assert!(sa.position.x.abs() < 1e-12 && (sa.level - 0.25).abs() < 0.02);
    assert!(surface.position(vertex(sa.start)).x > 0.0);
    assert!(surface.position(vertex(sb.start)).x < 0.0);
    let starts = [SurfacePoint::Vertex(left), SurfacePoint::Vertex(right)];
    let merged = Basin::merged(&surface, &starts, DOWN, Side::Auto).unwrap();
    assert_eq!(merged.pit(), SurfacePoint::Vertex(left));
    assert_eq!(merged.spill().kind, SpillKind::Boundary);
    assert!((merged.spill().position.z.abs() - 1.0).abs() < 1e-12);
    let both = a.capacity() + b.capacity();
    assert!(merged.capacity() > both);
    // Both full to the rim: one level at the rim.
    let at_rim = merged.pool(both);
    assert!(
        (at_rim.level - sa.level).abs() < 1e-9,
        "{} vs {}",
        at_rim.level,
        sa.level
    );
    // Above it, one pool over both wells.
    let volume = 0.5 * (both + merged.capacity());
    let pool = merged.pool(volume);
    check_finite(&pool, volume);
    assert!(!pool.is_full() && pool.level > sa.level);
    assert!(pool.vertices.contains(&left) && pool.vertices.contains(&right));
    check_exact(&surface, &pool, auto_sign(&surface, left, DVec3::Y));
    assert!(Basin::merged(&surface, &[], DOWN, Side::Auto).is_err());
}
