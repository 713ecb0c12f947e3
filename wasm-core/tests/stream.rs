//! Bleeding over time: frame-rate independence, ball spacing, the static groove,
//! the speed law along the track, several sources, gravity changes, bad input.

use bloodstream_core::load::TriangleSoup;
use bloodstream_core::speed::{SpeedLaw, SpeedModel};
use bloodstream_core::stream::{timed_trace, Bleeding, Droplet, StreamOptions};
use bloodstream_core::surface::{Surface, SurfaceOptions};
use bloodstream_core::walk::{Stop, WalkOptions};
use glam::DVec3;

const SLOPE: f64 = 0.5;

/// A 20 cm square plane falling toward +z with slope `SLOPE`, jittered so no
/// grid line is aligned with the flow.
fn tilted_plane(n: u32) -> Surface {
    let mut positions = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let jitter = |a: u32, b: u32| {
                if a == 0 || a == n {
                    0.0
                } else {
                    0.3 * ((a * 7 + b * 13) % 10) as f64 / 10.0 - 0.15
                }
            };
            let x = -0.1 + 0.2 * (i as f64 + jitter(i, j)) / n as f64;
            let z = -0.1 + 0.2 * (j as f64 + jitter(j, i)) / n as f64;
            positions.push(DVec3::new(x, -SLOPE * z, z));
        }
    }
    let mut triangles = Vec::new();
    let id = |i: u32, j: u32| j * (n + 1) + i;
    for j in 0..n {
        for i in 0..n {
            triangles.push([id(i, j), id(i, j + 1), id(i + 1, j)]);
            triangles.push([id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)]);
        }
    }
    let soup = TriangleSoup {
        positions,
        triangles,
        ..Default::default()
    };
    Surface::new(&soup, &SurfaceOptions::default()).expect("plane builds")
}

const START: DVec3 = DVec3::new(0.013, 0.04, -0.08);

fn bleeding(options: StreamOptions) -> Bleeding {
    Bleeding::new(options).expect("valid options")
}

/// The front after 60 steps of 1/60 s, and after one step of 1 s.
fn sixty_frames_and_one(options: StreamOptions) -> (Droplet, Droplet) {
    let surface = tilted_plane(24);
    let (mut fine, mut coarse) = (bleeding(options), bleeding(options));
    fine.add_source(&surface, START).unwrap();
    coarse.add_source(&surface, START).unwrap();
    for _ in 0..60 {
        fine.step(&surface, 1.0 / 60.0).unwrap();
    }
    coarse.step(&surface, 1.0).unwrap();
    (fine.droplet(0).unwrap(), coarse.droplet(0).unwrap())
}

#[test]
fn sixty_small_steps_and_one_big_step_agree_within_a_ball_spacing() {
    let options = StreamOptions::default();
    let (a, b) = sixty_frames_and_one(options);
    assert!(
        (a.position - b.position).length() < options.ball_spacing,
        "{a:?} vs {b:?}"
    );
    assert!((a.travelled - b.travelled).abs() < options.ball_spacing);
}

#[test]
fn inertial_model_is_frame_rate_independent_too() {
    let speed = SpeedLaw {
        model: SpeedModel::Inertial,
        ..SpeedLaw::default()
    };
    let options = StreamOptions {
        speed,
        ..StreamOptions::default()
    };
    let (a, b) = sixty_frames_and_one(options);
    assert!(
        (a.travelled - b.travelled).abs() < 1e-9,
        "{} vs {}",
        a.travelled,
        b.travelled
    );
}

#[test]
fn droplet_runs_at_the_closed_form_speed_of_the_plane() {
    let surface = tilted_plane(24);
    let options = StreamOptions::default();
    let mut b = bleeding(options);
    b.add_source(&surface, START).unwrap();
    b.step(&surface, 1.5).unwrap();
    let d = b.droplet(0).unwrap();
    let expected = options.speed.terminal(SLOPE);
    assert!(d.stop.is_none(), "still on the plane after 1.5 s: {d:?}");
    assert!(
        (d.travelled - expected * 1.5).abs() < 1e-9,
        "{} vs {}",
        d.travelled,
        expected * 1.5
    );
    assert!((d.speed - expected).abs() < 1e-12);
    let down_slope = DVec3::new(0.0, -SLOPE, 1.0).normalize();
    assert!(
        (d.velocity.normalize() - down_slope).length() < 1e-6,
        "velocity {:?}",
        d.velocity
    );
}

#[test]
fn inertial_droplet_starts_slower_than_the_closed_form_one() {
    let surface = tilted_plane(24);
    let closed = StreamOptions::default();
    let inertial = StreamOptions {
        speed: SpeedLaw {
            model: SpeedModel::Inertial,
            ..closed.speed
        },
        ..closed
    };
    let (mut a, mut b) = (bleeding(closed), bleeding(inertial));
    a.add_source(&surface, START).unwrap();
    b.add_source(&surface, START).unwrap();
    a.step(&surface, 0.2).unwrap();
    b.step(&surface, 0.2).unwrap();
    assert!(b.droplet(0).unwrap().travelled < a.droplet(0).unwrap().travelled);
}

#[test]
fn groove_balls_are_spaced_at_most_radius_over_three_and_lie_on_the_track() {
    let surface = tilted_plane(24);
    let options = StreamOptions {
        ball_radius: 0.003,
        ball_spacing: 0.001,
        ..StreamOptions::default()
    };
    let mut b = bleeding(options);
    b.add_source(&surface, START).unwrap();
    b.step(&surface, 2.0).unwrap();
    let balls = b.balls(0).unwrap();
    assert!(balls.len() > 20, "only {} balls", balls.len());
    for pair in balls.windows(2) {
        let gap = (pair[1].centre - pair[0].centre).length();
        assert!(gap <= options.ball_radius / 3.0 + 1e-9, "gap {gap}");
        assert!(
            gap > 0.5 * options.ball_spacing,
            "balls bunch up: gap {gap}"
        );
    }
    let up = DVec3::new(0.0, 1.0, SLOPE).normalize();
    for ball in balls {
        let off_plane = (ball.centre - START.with_y(-SLOPE * START.z)).dot(up);
        assert!(off_plane.abs() < 1e-6, "ball off the plane by {off_plane}");
        assert!(
            (ball.normal.dot(up)).abs() > 1.0 - 1e-6,
            "normal {:?}",
            ball.normal
        );
    }
}

#[test]
fn new_balls_are_sent_once_and_together_make_the_whole_track() {
    let surface = tilted_plane(16);
    let mut b = bleeding(StreamOptions::default());
    b.add_source(&surface, START).unwrap();
    let mut sent = Vec::new();
    for _ in 0..30 {
        b.step(&surface, 0.05).unwrap();
        sent.extend_from_slice(b.take_new_balls(0).unwrap());
    }
    assert!(
        b.take_new_balls(0).unwrap().is_empty(),
        "nothing new without a step"
    );
    assert_eq!(sent.as_slice(), b.balls(0).unwrap());
}

#[test]
fn sources_bleed_independently() {
    let surface = tilted_plane(24);
    let options = StreamOptions::default();
    let other = DVec3::new(-0.05, 0.0, -0.02);
    let mut both = bleeding(options);
    both.add_source(&surface, START).unwrap();
    both.add_source(&surface, other).unwrap();
    let mut alone = bleeding(options);
    alone.add_source(&surface, other).unwrap();
    for _ in 0..20 {
        both.step(&surface, 0.05).unwrap();
        alone.step(&surface, 0.05).unwrap();
    }
    assert_eq!(both.source_count(), 2);
    assert_eq!(both.droplet(1).unwrap(), alone.droplet(0).unwrap());
    assert_ne!(
        both.droplet(0).unwrap().position,
        both.droplet(1).unwrap().position
    );
}

#[test]
fn a_front_that_reaches_the_edge_of_the_plane_stops_at_the_boundary() {
    let surface = tilted_plane(12);
    let mut b = bleeding(StreamOptions::default());
    b.add_source(&surface, START).unwrap();
    b.step(&surface, 60.0).unwrap();
    let d = b.droplet(0).unwrap();
    assert_eq!(d.stop, Some(Stop::Boundary));
    assert_eq!(d.speed, 0.0);
    assert!(
        (d.position.z - 0.1).abs() < 1e-6,
        "ends at the low edge: {:?}",
        d.position
    );
}

#[test]
fn turning_gravity_turns_a_moving_front_but_not_the_groove_laid() {
    let surface = tilted_plane(24);
    let mut b = bleeding(StreamOptions::default());
    b.add_source(&surface, START).unwrap();
    b.step(&surface, 0.5).unwrap();
    let laid = b.balls(0).unwrap().to_vec();
    // Tip gravity toward +x: the plane's downhill direction gains an x component.
    b.set_gravity(&surface, DVec3::new(0.8, -1.0, 0.0)).unwrap();
    b.step(&surface, 0.5).unwrap();
    assert_eq!(&b.balls(0).unwrap()[..laid.len()], laid.as_slice());
    let v = b.droplet(0).unwrap().velocity;
    assert!(
        v.x > 0.3 * v.length(),
        "front should now run toward +x: {v:?}"
    );
}

#[test]
fn timed_trace_time_is_length_over_speed_and_max_time_cuts_it() {
    let surface = tilted_plane(24);
    let law = SpeedLaw::default();
    let walk = WalkOptions::default();
    let full = timed_trace(&surface, START, &walk, &law, f64::INFINITY).unwrap();
    assert_eq!(full.stop, Stop::Boundary);
    assert!((full.time - full.length / law.terminal(SLOPE)).abs() < 1e-9);
    assert!(full
        .speeds
        .iter()
        .all(|&v| (v - law.terminal(SLOPE)).abs() < 1e-9));
    let cut = timed_trace(&surface, START, &walk, &law, full.time / 2.0).unwrap();
    assert_eq!(cut.stop, Stop::MaxTime);
    assert!((cut.time - full.time / 2.0).abs() < 1e-9);
    assert!((cut.length - full.length / 2.0).abs() < 1e-9);
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let surface = tilted_plane(4);
    let mut b = bleeding(StreamOptions::default());
    assert!(b
        .droplet(0)
        .unwrap_err()
        .message
        .contains("no bleeding source 0"));
    assert!(b
        .add_source(&surface, DVec3::new(f64::NAN, 0.0, 0.0))
        .is_err());
    assert!(b.step(&surface, -1.0).is_err());
    assert!(b.step(&surface, f64::INFINITY).is_err());
    assert!(b.set_gravity(&surface, DVec3::ZERO).is_err());
    let spaced_out = StreamOptions {
        ball_radius: 0.003,
        ball_spacing: 0.002,
        ..StreamOptions::default()
    };
    assert!(Bleeding::new(spaced_out)
        .unwrap_err()
        .message
        .contains("ballSpacing"));
    b.add_source(&surface, START).unwrap();
    b.step(&surface, 0.1).unwrap();
    assert!(b.droplet(0).is_ok(), "still usable after errors");
}
