//! Where the track goes on analytic surfaces, and why it stops there.

use super::*;

#[test]
fn tilted_plane_track_is_straight_along_projected_gravity() {
    let (a, b) = (0.375, 0.25);
    let mut rng = Rng(10);
    let plane = exact_heights(
        common::grid(24, 0.35, &mut rng, |_, _| false, |_, _| 0.0),
        |x, z| a * x + b * z,
    );
    let s = surface(&plane);
    let normal = DVec3::new(-a, 1.0, -b).normalize();
    let along = (DOWN - normal * DOWN.dot(normal)).normalize();
    let tan_dip = (a * a + b * b).sqrt();
    for (x, z) in [(0.6, 0.7), (0.1, 0.9), (-0.3, 0.2), (0.85, -0.4)] {
        let track = trace(&s, start_above(&s, x, z), &options(DOWN));
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::Boundary);
        assert!(track.segments.len() > 5, "crosses many faces");
        for p in points(&track) {
            let off = (p - track.start) - along * (p - track.start).dot(along);
            assert!(
                off.length() < 1e-9 * s.scale(),
                "point {p} is {} off the line",
                off.length()
            );
        }
        for seg in &track.segments {
            assert!(
                (seg.slope - tan_dip).abs() < 1e-9,
                "slope {} vs tan(dip) {tan_dip}",
                seg.slope
            );
        }
        let end = end_of(&track);
        assert!(
            end.x.abs().max(end.z.abs()) > 1.0 - 1e-6,
            "ends on the plane's edge, at {end}"
        );
    }
}

#[test]
fn paraboloid_track_runs_radially_to_the_bottom() {
    let n = 60;
    let s = surface(&paraboloid(n, 11));
    let cell = 2.0 / n as f64;
    for k in 0..8 {
        let angle = 0.35 + k as f64 * std::f64::consts::TAU / 8.0;
        let track = trace(
            &s,
            start_above(&s, 0.9 * angle.cos(), 0.9 * angle.sin()),
            &options(DOWN),
        );
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::Minimum);
        let start_angle = track.start.z.atan2(track.start.x);
        let mut worst: f64 = 0.0;
        for p in points(&track) {
            let r = p.x.hypot(p.z);
            if r > 0.25 {
                let turn = (p.z.atan2(p.x) - start_angle + std::f64::consts::PI)
                    .rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI;
                worst = worst.max(turn.abs());
            }
        }
        assert!(
            worst < 0.05,
            "track from angle {angle:.2} turned {worst:.3} rad around the axis"
        );
        let end = end_of(&track);
        assert!(
            end.x.hypot(end.z) < 2.0 * cell,
            "ends {} from the apex",
            end.x.hypot(end.z)
        );
    }
}

#[test]
fn valley_droplet_reaches_the_crease_then_follows_it_downhill() {
    let n = 20;
    let mut rng = Rng(12);
    // y = 0.5|x| + 0.25 z: two flanks meeting at the crease x = 0, falling towards −z.
    let flanks = common::grid(n, 0.3, &mut rng, |i, _| i == n / 2, |_, _| 0.0);
    let s = surface(&exact_heights(flanks, |x, z| 0.5 * x.abs() + 0.25 * z));
    let track = trace(&s, start_above(&s, 0.6, 0.5), &options(DOWN));
    check_track(&s, &track, DOWN);
    let first_edge = track
        .segments
        .iter()
        .position(|seg| matches!(seg.carrier, Carrier::Edge(_)))
        .expect("flows along the crease");
    // On the flank: straight towards the crease along the flank's gradient (−0.5, −0.25).
    let reach = track.segments[first_edge].from;
    assert!(
        reach.x.abs() < 1e-9 && (reach.z - 0.2).abs() < 0.02,
        "reaches the crease at {reach}"
    );
    for seg in &track.segments[first_edge..] {
        assert!(
            matches!(seg.carrier, Carrier::Edge(_)),
            "stays on the crease"
        );
        assert!(seg.to.x.abs() < 1e-9 && seg.to.z < seg.from.z);
        assert!((seg.slope - 0.25).abs() < 1e-6, "edge slope {}", seg.slope);
    }
    assert!((end_of(&track).z + 1.0).abs() < 1e-9);
    assert_eq!(track.stop, Stop::Boundary, "runs off the end of the crease");
}

#[test]
fn droplet_on_a_ridge_enters_the_steeper_side() {
    let n = 20;
    let mut rng = Rng(13);
    let roof = common::grid(n, 0.3, &mut rng, |i, _| i == n / 2, |_, _| 0.0);
    let s = surface(&exact_heights(
        roof,
        |x, z| if x > 0.0 { -0.5 * x } else { 0.75 * x } + 0.125 * z,
    ));
    let ridge = (0..s.edge_count())
        .find(|&e| s.edge(e).vertices.iter().all(|&v| s.position(v).x == 0.0))
        .expect("ridge edge");
    let track = trace(
        &s,
        SurfacePoint::Edge {
            edge: ridge,
            t: 0.5,
        },
        &options(DOWN),
    );
    check_track(&s, &track, DOWN);
    assert!(matches!(track.segments[0].carrier, Carrier::Face(_)));
    assert!(
        track.segments[0].to.x < 0.0,
        "goes down the steeper (x < 0) side"
    );
    assert_eq!(track.stop, Stop::Boundary);
}

#[test]
fn flat_bottomed_bowl_ends_flat_on_the_bottom() {
    let s = surface(&common::disc(40, 0.3, &mut Rng(14), |x, z| {
        (x * x + z * z - 0.16).max(0.0)
    }));
    for k in 0..6 {
        let angle = 0.2 + k as f64;
        let track = trace(
            &s,
            start_above(&s, 0.9 * angle.cos(), 0.9 * angle.sin()),
            &options(DOWN),
        );
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::Flat);
        let end = end_of(&track);
        assert!(
            end.y.abs() < 1e-9 && end.x.hypot(end.z) < 0.45,
            "ends on the bottom, at {end}"
        );
    }
}

#[test]
fn terraces_walk_ends_flat_and_never_goes_up() {
    // Along x: flat steps of 4 cells between slopes of 4 cells; breaks on grid lines.
    let n = 40;
    let step = |x: f64| {
        let u = (x + 1.0) * n as f64 / 2.0; // grid units, 0..n
        let (block, within) = ((u / 8.0).floor(), u.rem_euclid(8.0));
        block * 0.2 + (within - 4.0).max(0.0) * 0.05
    };
    let mut rng = Rng(15);
    let mut terraces = common::grid(n, 0.0, &mut rng, |_, _| false, |x, _| step(x));
    for p in terraces.positions.iter_mut() {
        if p.z.abs() < 0.99 {
            p.z += rng.range(-0.01, 0.01); // irregular, still exact in height
        }
    }
    let s = surface(&terraces);
    for _ in 0..40 {
        let start = start_above(&s, rng.range(-0.95, 0.95), rng.range(-0.95, 0.95));
        let track = trace(&s, start, &options(DOWN));
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::Flat, "from {}", track.start);
    }
}

#[test]
fn pit_vertex_is_a_minimum_and_every_way_in_ends_there() {
    let s = fan(7, |k| 0.5 + 0.1 * (k % 2) as f64, false);
    let at_pit = trace(&s, SurfacePoint::Vertex(0), &options(DOWN));
    assert_eq!((at_pit.stop, at_pit.segments.len()), (Stop::Minimum, 0));
    for f in 0..7 {
        let track = trace(
            &s,
            SurfacePoint::Face {
                face: f,
                bary: DVec3::new(0.1, 0.5, 0.4),
            },
            &options(DOWN),
        );
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::Minimum);
        assert_eq!(
            track.segments.last().map(|seg| seg.end),
            Some(SurfacePoint::Vertex(0))
        );
    }
}

#[test]
fn droplet_on_a_peak_vertex_goes_down_the_steepest_face() {
    // A pyramid whose apex leans towards +x: the +x face (slope 1/0.7) is the
    // steepest, its downhill direction runs inside its corner, straight to x = 1.
    let v = |x, y, z| DVec3::new(x, y, z);
    let positions = [
        v(0.3, 1.0, 0.0),
        v(1.0, 0.0, -1.0),
        v(1.0, 0.0, 1.0),
        v(-1.0, 0.0, 1.0),
        v(-1.0, 0.0, -1.0),
    ];
    let s = surface(&soup(
        &positions,
        &[[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]],
    ));
    let track = trace(&s, SurfacePoint::Vertex(0), &options(DOWN));
    check_track(&s, &track, DOWN);
    assert_eq!(track.segments.len(), 1);
    let first = track.segments[0];
    assert_eq!(first.carrier, Carrier::Face(0));
    assert!((first.slope - 1.0 / 0.7).abs() < 1e-6);
    assert!(
        first.to.distance(v(1.0, 0.0, 0.0)) < 1e-7,
        "straight down the face, to {}",
        first.to
    );
    assert_eq!(track.stop, Stop::Boundary);
}

#[test]
fn vertical_wall_has_a_finite_capped_slope() {
    let v = |x, y| DVec3::new(x, y, 0.0);
    let s = surface(&soup(
        &[v(0.0, 0.0), v(1.0, 0.0), v(1.0, 1.0), v(0.0, 1.0)],
        &[[0, 1, 2], [0, 2, 3]],
    ));
    let track = trace(&s, s.closest_point(v(0.3, 0.8)), &options(DOWN));
    check_track(&s, &track, DOWN);
    assert_eq!(track.stop, Stop::Boundary);
    assert!(track.segments.iter().all(|seg| seg.slope == 1e6));
    assert!((end_of(&track) - v(0.3, 0.0)).length() < 1e-9);
}

#[test]
fn flow_exactly_along_grid_lines_runs_straight_down_them() {
    // A regular grid tilted along z only: downhill runs exactly along the grid
    // lines x = const, through vertices and along edges (every test on a side).
    let s = surface(&exact_heights(
        common::grid(16, 0.0, &mut Rng(30), |_, _| false, |_, _| 0.0),
        |_, z| 0.5 * z,
    ));
    let line = (0..s.vertex_count())
        .find(|&v| s.position(v).distance(DVec3::new(0.25, 0.375, 0.75)) < 1e-12)
        .expect("grid vertex");
    let edge = s.vertex_edges(line).find(|&e| {
        let [a, b] = s.edge(e).vertices.map(|v| s.position(v));
        a.x == 0.25 && b.x == 0.25
    });
    let on_edge = SurfacePoint::Edge {
        edge: edge.expect("grid line edge"),
        t: 0.5,
    };
    for start in [SurfacePoint::Vertex(line), on_edge] {
        let track = trace(&s, start, &options(DOWN));
        check_track(&s, &track, DOWN);
        assert_eq!(track.stop, Stop::Boundary);
        for p in points(&track) {
            assert!((p.x - 0.25).abs() < 1e-12, "left the grid line at {p}");
        }
        assert!((end_of(&track).z + 1.0).abs() < 1e-12);
        assert!(track
            .segments
            .iter()
            .all(|seg| (seg.slope - 0.5).abs() < 1e-12));
    }
}

/// A fan of `n` faces around a vertex at the origin, its rim at height `rim(k)`;
/// `open` leaves the last face out (the vertex is then on the boundary).
fn fan(n: u32, rim: impl Fn(u32) -> f64, open: bool) -> Surface {
    let mut positions = vec![DVec3::ZERO];
    let mut triangles = Vec::new();
    for k in 0..n {
        let a = k as f64 * std::f64::consts::TAU / n as f64;
        positions.push(DVec3::new(a.cos(), rim(k), a.sin()));
        if !(open && k == n - 1) {
            triangles.push([0, 1 + k, 1 + (k + 1) % n]);
        }
    }
    surface(&soup(&positions, &triangles))
}

#[test]
fn a_vertex_with_no_lower_neighbour_ends_the_walk_as_its_faces_say() {
    let stop_at_centre = |s: &Surface| trace(s, SurfacePoint::Vertex(0), &options(DOWN));
    // A pole: hundreds of faces, every one rising from it.
    let pole = stop_at_centre(&fan(708, |k| 0.01 + 0.001 * (k % 3) as f64, false));
    assert_eq!((pole.stop, pole.segments.len()), (Stop::Minimum, 0));
    // Two rim vertices level with the centre: the face between them is flat.
    let level = |k: u32| if k < 2 { 0.0 } else { 0.5 };
    assert_eq!(stop_at_centre(&fan(7, level, false)).stop, Stop::Flat);
    // On the border, with sloped faces: the droplet drips off.
    assert_eq!(stop_at_centre(&fan(7, |_| 0.5, true)).stop, Stop::Boundary);
    // Barely rising (a slope of 1e-8, above `FLAT_SLOPE`): still a minimum, not flat.
    assert_eq!(stop_at_centre(&fan(7, |_| 1e-8, false)).stop, Stop::Minimum);
    // One rim vertex lower: the way down is found, past the minimum test.
    let dipped = stop_at_centre(&fan(7, |k| if k == 3 { -0.5 } else { 0.5 }, false));
    assert_ne!(dipped.segments.len(), 0);
}

/// On the border, the steepest edge down is the open fan's last side, and its one face
/// sheds its flow over it (off the mesh): not a valley. The walk takes the valley below the
/// vertex instead, a gentler edge (the case where every edge is looked at again).
#[test]
fn a_border_vertex_whose_steepest_edge_sheds_its_flow_takes_the_valley() {
    // Rim 2 is a valley between higher rims 1 and 3; rim 5 is lower still, on the border.
    let rims = [0.3, 0.3, -0.5, 0.3, 0.5, -1.0];
    let s = fan(6, |k| rims[k as usize], true);
    let track = trace(&s, SurfacePoint::Vertex(0), &options(DOWN));
    check_track(&s, &track, DOWN);
    let first = track.segments.first().expect("a move down");
    assert!(
        matches!(first.carrier, Carrier::Edge(_)),
        "along an edge: {first:?}"
    );
    // Vertex 1 + k is rim k: down the valley to rim 2, not the border's steeper side to rim 5.
    assert_eq!(first.end, SurfacePoint::Vertex(3));
}

#[test]
fn horizontal_crease_stops_the_droplet_as_flat() {
    let n = 20;
    let trough = common::grid(n, 0.3, &mut Rng(31), |i, _| i == n / 2, |_, _| 0.0);
    let s = surface(&exact_heights(trough, |x, _| 0.5 * x.abs()));
    let track = trace(&s, start_above(&s, 0.6, 0.3), &options(DOWN));
    check_track(&s, &track, DOWN);
    assert_eq!(track.stop, Stop::Flat);
    let end = end_of(&track);
    assert!(
        end.x.abs() < 1e-12 && (end.z - 0.3).abs() < 1e-12,
        "stops where it meets the crease: {end}"
    );
}
