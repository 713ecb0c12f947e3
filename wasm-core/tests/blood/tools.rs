//! The exercise's tools on the blood: suction and gauze take what lies within
//! their reach into the ledger, a cleared groove re-forms while its wound bleeds,
//! pressure scales a wound's rate while held, clips and cautery stop it for good,
//! a removed cut takes its blood with it; bad arguments are refused by name.

use super::meshes::bowl;
use super::{count, run_balanced, steady};
use bloodstream_core::error::ErrorKind;
use bloodstream_core::flow::{SourceFlow, ML_PER_MIN};
use bloodstream_core::load::TriangleSoup;
use bloodstream_core::stream::{Ball, Bleeding, Event, EventKind, SourceState, StreamOptions};
use bloodstream_core::surface::{Surface, SurfaceOptions};
use bloodstream_core::walk::Stop;
use glam::DVec3;

/// A 20 cm square plane falling toward +z at slope 0.5: a long straight groove.
fn slope() -> Surface {
    let n = 24u32;
    let mut positions = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let x = -0.1 + 0.2 * i as f64 / n as f64 + 0.001 * ((i * 7 + j * 3) % 5) as f64;
            let z = -0.1 + 0.2 * j as f64 / n as f64;
            positions.push(DVec3::new(x, -0.5 * z, z));
        }
    }
    let id = |i: u32, j: u32| j * (n + 1) + i;
    let mut triangles = Vec::new();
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
    Surface::new(&soup, &SurfaceOptions::default()).unwrap()
}

const CUT: DVec3 = DVec3::new(0.013, 0.04, -0.08);

/// Every stream's balls now, with their stream.
fn all_balls(b: &Bleeding) -> Vec<(u32, Ball)> {
    (0..b.source_count())
        .flat_map(|s| b.balls(s).unwrap().iter().map(move |&ball| (s, ball)))
        .collect()
}

fn balanced(b: &Bleeding) {
    let l = b.ledger();
    assert!(l.imbalance() < 1e-9, "{l:?}");
}

/// A groove 1.5 s long on the slope, every ball given to the caller.
fn groove(rate: f64) -> (Surface, Bleeding, u32) {
    let s = slope();
    let mut b = steady(rate);
    let id = b.add_source(&s, CUT).unwrap();
    run_balanced(&mut b, &s, 1.5, 1.0 / 60.0);
    b.take_all_new_balls();
    (s, b, id)
}

#[test]
fn suction_over_a_groove_takes_exactly_the_balls_within_its_radius_into_the_ledger() {
    let (s, mut b, id) = groove(6.0);
    let before = all_balls(&b);
    let middle = before[before.len() / 2].1.centre;
    let radius = 0.003;
    let inside: Vec<&(u32, Ball)> = before
        .iter()
        .filter(|(_, ball)| ball.centre.distance(middle) <= radius)
        .collect();
    let droplet = b.droplet(id).unwrap();
    assert!(
        droplet.position.distance(middle) > radius + 0.01,
        "the front is out of reach"
    );
    assert!(inside.len() >= 8, "{} balls inside", inside.len());
    let groove_before = b.ledger().groove;
    let removed = b.suction(&s, middle, radius, 1.0).unwrap();

    assert_eq!(removed.balls as usize, inside.len());
    let volume: f64 = inside.iter().map(|(_, ball)| ball.volume * 1e6).sum();
    assert!(
        (removed.groove - volume).abs() < 1e-12,
        "{removed:?} vs {volume}"
    );
    assert_eq!(
        (removed.total, removed.fronts, removed.pools),
        (removed.groove, 0.0, 0.0)
    );
    let ledger = b.ledger();
    assert!((ledger.suctioned - removed.total).abs() < 1e-12);
    assert!((groove_before - ledger.groove - removed.total).abs() < 1e-12);
    balanced(&b);
    // Exactly those balls come back, as they were given; none stays inside.
    let back = b.take_removed_balls();
    assert_eq!(back, inside.iter().map(|&&x| x).collect::<Vec<_>>());
    assert!(b.take_removed_balls().is_empty());
    let after = b.balls(id).unwrap();
    assert_eq!(after.len(), before.len() - inside.len());
    assert!(after
        .iter()
        .all(|ball| ball.centre.distance(middle) > radius));
    assert_eq!(
        b.ball_count(),
        before.len() - inside.len() + 1,
        "the re-forming stream's first ball"
    );
    let events = b.take_events();
    let suction = events
        .iter()
        .find(|e| e.kind == EventKind::Suction)
        .unwrap();
    assert_eq!(
        (suction.position, suction.radius),
        (middle.to_array(), Some(radius))
    );
    assert!((suction.volume - removed.total).abs() < 1e-12);
    // A suction takes from any stream: the page reads no stream and no wound, not 4294967295.
    let json = serde_json::to_value(suction).unwrap();
    assert_eq!(
        (&json["stream"], &json["source"]),
        (&serde_json::Value::Null, &serde_json::Value::Null)
    );
    let with_ids = Event {
        stream: 3,
        source: 1,
        ..*suction
    };
    let json = serde_json::to_value(with_ids).unwrap();
    assert_eq!((&json["stream"], &json["source"]), (&3.into(), &1.into()));
}

#[test]
fn suction_takes_no_more_than_its_volume_nearest_first() {
    let (s, mut b, _) = groove(6.0);
    let middle = all_balls(&b)[all_balls(&b).len() / 2].1.centre;
    let most = 2e-3; // mL
    let removed = b.suction(&s, middle, 0.01, most).unwrap();
    assert!(
        removed.total <= most + 1e-15 && removed.total > 0.5 * most,
        "{removed:?}"
    );
    let taken = b.take_removed_balls();
    let far = taken
        .iter()
        .map(|(_, x)| x.centre.distance(middle))
        .fold(0.0, f64::max);
    // Every ball left nearer than the farthest taken would not have fitted.
    let left_near: Vec<Ball> = b
        .balls(0)
        .unwrap()
        .iter()
        .copied()
        .filter(|x| x.centre.distance(middle) < far)
        .collect();
    let room = most - removed.total;
    assert!(
        left_near.iter().all(|x| x.volume * 1e6 > room),
        "{left_near:?}"
    );
    balanced(&b);
    assert!(b.suction(&s, middle, 0.01, 0.0).unwrap().groove == 0.0);
}

#[test]
fn balls_never_given_to_the_caller_are_not_reported_removed() {
    let s = slope();
    let mut b = steady(6.0);
    b.add_source(&s, CUT).unwrap();
    run_balanced(&mut b, &s, 1.0, 1.0 / 60.0);
    let middle = all_balls(&b)[all_balls(&b).len() / 2].1.centre;
    let removed = b.suction(&s, middle, 0.003, 1.0).unwrap();
    assert!(removed.balls > 0);
    assert!(b.take_removed_balls().is_empty());
    // And the caller is never given them later either.
    let given: usize = b.take_all_new_balls().iter().map(|(_, x)| x.len()).sum();
    assert_eq!(given, all_balls(&b).len());
}

#[test]
fn a_cleared_stretch_re_forms_from_its_upstream_end_and_joins_the_flow_below() {
    let (s, mut b, id) = groove(6.0);
    let before = all_balls(&b);
    let middle = before[before.len() / 2].1.centre;
    b.suction(&s, middle, 0.003, 1.0).unwrap();
    let gone = b.take_removed_balls();
    let events = b.take_events();
    let reform = events
        .iter()
        .find(|e| e.kind == EventKind::Reform)
        .expect("re-forms");
    let first_gone = gone
        .iter()
        .map(|(_, x)| x)
        .min_by(|a, c| a.arc.total_cmp(&c.arc))
        .unwrap();
    assert!(DVec3::from(reform.position).distance(first_gone.centre) < 1e-9);
    let travelled = b.droplet(id).unwrap().travelled;
    let events = run_balanced(&mut b, &s, 3.0, 1.0 / 60.0);
    balanced(&b);
    assert_eq!(count(&events, EventKind::Rejoin), 1);
    // The re-formed groove lies where the cleared one was, ball for ball.
    let refilled = b.balls(reform.stream).unwrap();
    for (_, lost) in &gone {
        let nearest = refilled
            .iter()
            .map(|x| x.centre.distance(lost.centre))
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < 1e-6,
            "ball at arc {} not re-laid ({nearest} m)",
            lost.arc
        );
        assert!(refilled.iter().any(|x| (x.arc - lost.arc).abs() < 1e-9));
    }
    assert!(refilled
        .iter()
        .all(|x| x.volume > 0.0 || x.arc == first_gone.arc));
    assert_eq!(b.droplet(reform.stream).unwrap().stop, Some(Stop::Dry));
    // The front below walked on, fed again.
    assert!(b.droplet(id).unwrap().travelled > travelled + 0.01);
    assert!(b.droplet(id).unwrap().volume > 0.0);
}

#[test]
fn a_clipped_source_lays_nothing_more_and_a_cauterized_one_leaves_its_mark() {
    let (s, mut b, id) = groove(6.0);
    let other = b.add_source(&s, DVec3::new(-0.05, 0.04, -0.08)).unwrap();
    run_balanced(&mut b, &s, 0.5, 1.0 / 60.0);
    b.clip(&s, id).unwrap();
    b.cauterize(&s, other).unwrap();
    let events = b.take_events();
    let wound = |k| events.iter().find(|e| e.kind == k).unwrap();
    let burn = wound(EventKind::Cautery);
    assert!(DVec3::from(burn.position).distance(b.balls(other).unwrap()[0].centre) < 1e-9);
    assert_eq!(wound(EventKind::Clip).stream, id);
    let bled = b.ledger().bled;
    // What is out runs on until spent, then nothing more is laid.
    let events = run_balanced(&mut b, &s, 20.0, 1.0 / 60.0);
    assert!(count(&events, EventKind::Stop) >= 2);
    assert_eq!(b.ledger().bled, bled);
    let balls = b.ball_count();
    b.take_all_new_balls();
    run_balanced(&mut b, &s, 10.0, 1.0 / 30.0);
    assert_eq!(b.ball_count(), balls);
    assert!(b.take_all_new_balls().is_empty());
    assert_eq!(b.ledger().bled, bled);
    let states: Vec<(SourceState, f64, u8)> = b
        .sources()
        .iter()
        .map(|w| (w.state, w.rate, w.grade))
        .collect();
    assert_eq!(
        states,
        [
            (SourceState::Clipped, 0.0, 0),
            (SourceState::Cauterized, 0.0, 0)
        ]
    );
    // A clipped wound's cleared groove stays clear; clipping again does nothing.
    let ball = b.balls(id).unwrap()[10].centre;
    b.suction(&s, ball, 0.002, 1.0).unwrap();
    b.clip(&s, id).unwrap();
    let events = b.take_events();
    assert_eq!(
        count(&events, EventKind::Reform) + count(&events, EventKind::Clip),
        0
    );
}

/// Steps `b` to `t` in frames of 1/60 s.
fn run_to(b: &mut Bleeding, s: &Surface, t: f64) {
    while b.time() < t - 1e-9 {
        b.step(s, (t - b.time()).min(1.0 / 60.0)).unwrap();
        balanced(b);
    }
}

#[test]
fn pressure_scales_a_sources_rate_while_held_and_it_resumes_when_released() {
    // One wound on the slope (its front moves), one in a bowl (it pools and rests).
    for (s, at) in [
        (slope(), CUT),
        (bowl(20.0, 0.05, 40), DVec3::new(0.03, 1.0, 0.01)),
    ] {
        let (mut free, mut pressed) = (steady(6.0), steady(6.0));
        let id = free.add_source(&s, at).unwrap();
        pressed.add_source(&s, at).unwrap();
        let bled = |b: &mut Bleeding, s: &Surface, t: f64| {
            run_to(b, s, t);
            b.ledger().bled
        };
        let (a1, p1) = (bled(&mut free, &s, 2.0), bled(&mut pressed, &s, 2.0));
        pressed.press(&s, id, 0.25).unwrap();
        assert_eq!(pressed.sources()[0].pressed, Some(0.25));
        assert!((pressed.sources()[0].rate - 1.5).abs() < 1e-9);
        let (a2, p2) = (bled(&mut free, &s, 5.0), bled(&mut pressed, &s, 5.0));
        pressed.release(&s, id).unwrap();
        let (a3, p3) = (bled(&mut free, &s, 8.0), bled(&mut pressed, &s, 8.0));
        assert!((p1 - a1).abs() < 1e-12);
        assert!(
            ((p2 - p1) - 0.25 * (a2 - a1)).abs() < 1e-9 * a2,
            "{} vs {}",
            p2 - p1,
            a2 - a1
        );
        assert!(((p3 - p2) - (a3 - a2)).abs() < 1e-9 * a3);
        assert!((a2 - a1 - 6.0 * 3.0 / 60.0).abs() < 1e-9);
        let kinds: Vec<EventKind> = pressed
            .take_events()
            .iter()
            .map(|e| e.kind)
            .filter(|k| matches!(k, EventKind::Pressure | EventKind::Release))
            .collect();
        assert_eq!(kinds, [EventKind::Pressure, EventKind::Release]);
        // Releasing a wound that is not pressed does nothing.
        pressed.release(&s, id).unwrap();
        assert!(pressed.take_events().is_empty());
    }
}

#[test]
fn gauze_soaks_up_to_its_capacity_from_a_pool() {
    let s = bowl(20.0, 0.05, 40);
    let mut b = steady(30.0);
    let id = b.add_source(&s, DVec3::new(0.03, 1.0, 0.01)).unwrap();
    run_balanced(&mut b, &s, 20.0, 1.0 / 30.0);
    assert_eq!(b.droplet(id).unwrap().stop, Some(Stop::Minimum));
    let pool = b.pool(id).unwrap().unwrap();
    assert!(pool.volume > 1.0, "{pool:?}");
    let at = b.droplet(id).unwrap().position;
    let soaked = b.blot(&s, at, 0.01, 0.5).unwrap();
    assert!((soaked.total - 0.5).abs() < 1e-12, "{soaked:?}");
    assert!(soaked.pools > 0.0);
    let ledger = b.ledger();
    assert!((ledger.blotted - 0.5).abs() < 1e-12 && ledger.suctioned == 0.0);
    balanced(&b);
    // Bleeding on, the pool fills again and the ledger keeps balancing.
    run_balanced(&mut b, &s, 5.0, 1.0 / 30.0);
    balanced(&b);
    let big = b.blot(&s, at, 0.05, 1e6).unwrap();
    let after = b.ledger();
    assert!(after.pools.abs() < 1e-12 && big.pools > 0.0, "{after:?}");
    balanced(&b);
}

#[test]
fn removing_a_cut_takes_its_blood_and_gives_back_its_balls() {
    let (s, mut b, id) = groove(6.0);
    let other = b.add_source(&s, DVec3::new(-0.05, 0.04, -0.08)).unwrap();
    run_balanced(&mut b, &s, 1.0, 1.0 / 60.0);
    b.take_all_new_balls();
    let mine = b.balls(id).unwrap().len();
    let theirs = b.balls(other).unwrap().to_vec();
    let before = b.ledger();
    let removed = b.remove_source(&s, id).unwrap();
    assert_eq!(removed.balls as usize, mine);
    let back = b.take_removed_balls();
    assert_eq!(back.len(), mine);
    assert!(back.iter().all(|(stream, _)| *stream == id));
    let after = b.ledger();
    assert!((after.removed - removed.total).abs() < 1e-12);
    assert!((before.on_tissue - after.on_tissue - removed.total).abs() < 1e-12);
    balanced(&b);
    assert_eq!(b.balls(other).unwrap(), &theirs[..]);
    assert_eq!(b.sources()[0].state, SourceState::Removed);
    run_balanced(&mut b, &s, 2.0, 1.0 / 60.0);
    assert!(b.balls(id).unwrap().is_empty());
    for e in [
        b.remove_source(&s, id).unwrap_err(),
        b.press(&s, id, 0.5).unwrap_err(),
        b.clip(&s, id).unwrap_err(),
    ] {
        assert_eq!(e.kind, ErrorKind::Argument);
        assert!(e.message.contains("removed"), "{}", e.message);
    }
    assert_eq!(
        b.source_at(DVec3::from(b.sources()[0].position), 0.01)
            .unwrap(),
        None
    );
    assert_eq!(
        b.source_at(DVec3::from(b.sources()[1].position), 0.01)
            .unwrap(),
        Some(other)
    );
}

#[test]
fn bad_tool_arguments_are_refused_by_name() {
    let (s, mut b, id) = groove(6.0);
    let p = DVec3::new(0.0, 0.0, 0.0);
    let nan = f64::NAN;
    let cases = [
        (
            b.suction(&s, DVec3::new(nan, 0.0, 0.0), 0.01, 1.0)
                .map(|_| ()),
            "suction position",
        ),
        (b.suction(&s, p, 0.0, 1.0).map(|_| ()), "suction radius"),
        (b.suction(&s, p, nan, 1.0).map(|_| ()), "suction radius"),
        (b.suction(&s, p, 0.01, -1.0).map(|_| ()), "suction volume"),
        (
            b.blot(&s, p, f64::INFINITY, 1.0).map(|_| ()),
            "gauze radius",
        ),
        (b.blot(&s, p, 0.01, nan).map(|_| ()), "gauze volume"),
        (b.press(&s, id, 1.5), "pressure factor"),
        (b.press(&s, id, -0.1), "pressure factor"),
        (b.press(&s, id, nan), "pressure factor"),
        (b.press(&s, 99, 0.5), "no bleeding source 99"),
        (b.release(&s, 99), "no bleeding source 99"),
        (b.clip(&s, 99), "no bleeding source 99"),
        (b.cauterize(&s, 99), "no bleeding source 99"),
        (b.remove_source(&s, 99).map(|_| ()), "no bleeding source 99"),
        (b.source_at(p, -1.0).map(|_| ()), "radius"),
    ];
    for (result, name) in &cases {
        let e = result.as_ref().unwrap_err();
        assert_eq!(e.kind, ErrorKind::Argument, "{name}");
        assert!(e.message.contains(name), "{name}: {}", e.message);
    }
    assert_eq!(cases.len(), 15);
    // Nothing changed.
    assert_eq!(
        b.ledger().suctioned + b.ledger().blotted + b.ledger().removed,
        0.0
    );
    assert_eq!(b.sources()[0].state, SourceState::Open);
}

#[test]
fn the_ledger_balances_through_every_tool_at_every_step() {
    let s = bowl(20.0, 0.05, 40);
    let mut b = steady(20.0);
    let ids = [
        b.add_source(&s, DVec3::new(0.03, 1.0, 0.01)).unwrap(),
        b.add_source(&s, DVec3::new(-0.035, 1.0, -0.02)).unwrap(),
    ];
    let dt = 1.0 / 60.0;
    let mut events = Vec::new();
    for k in 0..1200usize {
        // Down the first wound's rivulet, from its cut to its pool.
        let track = b.balls(ids[0]).unwrap();
        let along = k.saturating_sub(120) * track.len() / 240;
        let front = b.droplet(ids[0]).unwrap().position;
        let at = track.get(along).map_or(front, |x| x.centre);
        match k {
            120..=360 => {
                b.suction(&s, at, 0.004, 3.0 * dt).unwrap();
            }
            400 => b.press(&s, ids[1], 0.3).unwrap(),
            500..=560 => {
                b.blot(&s, DVec3::new(0.0, 0.0, 0.0), 0.02, 0.05).unwrap();
            }
            600 => b.release(&s, ids[1]).unwrap(),
            700 => b.clip(&s, ids[0]).unwrap(),
            900 => {
                b.remove_source(&s, ids[1]).unwrap();
            }
            _ => {}
        }
        balanced(&b);
        b.step(&s, dt).unwrap();
        balanced(&b);
        b.take_all_new_balls();
        b.take_removed_balls();
        events.extend(b.take_events());
    }
    let l = b.ledger();
    assert!(
        l.suctioned > 0.1 && l.blotted > 0.01 && l.removed > 0.0,
        "{l:?}"
    );
    for kind in [
        EventKind::Suction,
        EventKind::Gauze,
        EventKind::Pressure,
        EventKind::Release,
        EventKind::Clip,
        EventKind::Remove,
    ] {
        assert!(count(&events, kind) > 0, "{kind:?}");
    }
}

/// A renderer's copy of the groove: what it was given, less what it was told was taken.
#[derive(Default)]
struct Mirror(std::collections::HashMap<(u32, [u32; 3]), usize>);

impl Mirror {
    fn key(stream: u32, ball: &Ball) -> (u32, [u32; 3]) {
        (stream, ball.centre.as_vec3().to_array().map(f32::to_bits))
    }
    fn add(&mut self, stream: u32, ball: &Ball) {
        *self.0.entry(Self::key(stream, ball)).or_default() += 1;
    }
    fn take(&mut self, stream: u32, ball: &Ball) {
        let n = self
            .0
            .get_mut(&Self::key(stream, ball))
            .expect("a taken ball was given");
        *n -= 1;
        if *n == 0 {
            self.0.remove(&Self::key(stream, ball));
        }
    }
}

#[test]
fn random_tool_use_keeps_the_ledger_and_a_renderers_copy_of_the_groove_exact() {
    use super::common::Rng;
    use super::meshes::sphere;
    let meshes = [bowl(20.0, 0.05, 30), sphere(0.05, DVec3::ZERO, 16, 24)];
    let (mut checked, mut seen) = (0, std::collections::HashSet::new());
    for seed in 0..12u64 {
        let s = &meshes[seed as usize % 2];
        let mut rng = Rng(seed);
        let mut b = steady(rng.range(2.0, 40.0));
        let mut mirror = Mirror::default();
        let mut ids = Vec::new();
        let dt = 1.0 / 30.0;
        for k in 0..600 {
            let here =
                |rng: &mut Rng| DVec3::new(rng.range(-0.05, 0.05), 0.1, rng.range(-0.05, 0.05));
            let some = |rng: &mut Rng, ids: &Vec<u32>| {
                ids.get((rng.unit() * ids.len() as f64) as usize).copied()
            };
            match (rng.unit() * 40.0) as u32 {
                0 if ids.len() < 4 => ids.push(b.add_source(s, here(&mut rng)).unwrap()),
                1..=8 if k > 60 => {
                    // Over a ball of the groove, if there is one.
                    let balls = all_balls(&b);
                    let at = balls
                        .get((rng.unit() * balls.len() as f64) as usize)
                        .map_or(DVec3::ZERO, |(_, x)| x.centre);
                    b.suction(s, at, rng.range(0.001, 0.01), rng.range(0.0, 0.2))
                        .unwrap();
                }
                9 => {
                    b.blot(
                        s,
                        here(&mut rng),
                        rng.range(0.005, 0.03),
                        rng.range(0.0, 2.0),
                    )
                    .unwrap();
                }
                10 | 11 => {
                    if let Some(id) = some(&mut rng, &ids) {
                        let f = rng.unit();
                        // A removed wound refuses every tool, by name.
                        if let Err(e) = b.press(s, id, f) {
                            assert!(e.message.contains("removed"), "{e}");
                        }
                    }
                }
                12 | 13 => {
                    if let Some(id) = some(&mut rng, &ids) {
                        let _ = b.release(s, id);
                    }
                }
                14 => {
                    if let Some(id) = some(&mut rng, &ids) {
                        let _ = b.clip(s, id);
                    }
                }
                15 => {
                    if let Some(id) = some(&mut rng, &ids) {
                        let _ = b.remove_source(s, id);
                    }
                }
                16 if rng.unit() < 0.1 => {
                    b.set_gravity(s, rng.direction() - DVec3::Y * 2.0).unwrap()
                }
                _ => {}
            }
            balanced(&b);
            b.step(s, dt).unwrap();
            balanced(&b);
            for (stream, ball) in b.take_removed_balls() {
                mirror.take(stream, &ball);
            }
            for (stream, balls) in b.take_all_new_balls() {
                for ball in balls {
                    mirror.add(stream, ball);
                }
            }
            seen.extend(b.take_events().iter().map(|e| e.kind));
        }
        // The copy holds exactly the balls the core holds.
        let mut now = Mirror::default();
        for (stream, ball) in all_balls(&b) {
            now.add(stream, &ball);
        }
        assert_eq!(mirror.0, now.0, "seed {seed}");
        let held: usize = all_balls(&b).len();
        assert_eq!(b.ball_count(), held, "seed {seed}");
        checked += 1;
    }
    assert_eq!(checked, 12);
    for kind in [
        EventKind::Suction,
        EventKind::Gauze,
        EventKind::Pressure,
        EventKind::Release,
        EventKind::Clip,
        EventKind::Remove,
        EventKind::Reform,
        EventKind::Rejoin,
        EventKind::Drip,
        EventKind::Pool,
    ] {
        assert!(seen.contains(&kind), "{kind:?} never happened: {seen:?}");
    }
}

#[test]
fn a_pool_drained_after_it_spilled_fills_again_before_it_spills_on() {
    let s = bowl(2.0, 0.05, 40);
    let mut b = Bleeding::new(StreamOptions {
        gravity: DVec3::new(0.06, -1.0, 0.02),
        flow: SourceFlow {
            rate: 600.0 * ML_PER_MIN,
            clot_half_life: f64::INFINITY,
            ..SourceFlow::default()
        },
        ..StreamOptions::default()
    })
    .unwrap();
    let id = b.add_source(&s, DVec3::new(-0.03, 1.0, 0.0)).unwrap();
    let events = run_balanced(&mut b, &s, 10.0, 1.0 / 30.0);
    let spill = events
        .iter()
        .find(|e| e.kind == EventKind::Spill)
        .expect("it spills")
        .stream;
    let full = b.pool(id).unwrap().unwrap();
    assert!(full.full);
    let at = b.droplet(id).unwrap().position;
    let soaked = b.blot(&s, at, 0.001, full.volume / 2.0).unwrap();
    assert!(
        (soaked.pools - full.volume / 2.0).abs() < 1e-9,
        "{soaked:?}"
    );
    b.take_events();
    // The wound fills its pool again: nothing spills until it is full.
    let below = b.ledger().fronts;
    let refill = 0.8 * (full.volume / 2.0) / 10.0; // s, at 10 mL/s
    let events = run_balanced(&mut b, &s, refill, 1.0 / 120.0);
    assert_eq!(count(&events, EventKind::Spill), 0, "{:?}", b.pool(id));
    assert!(b.ledger().fronts <= below + 1e-12);
    let pool = b.pool(id).unwrap().unwrap();
    assert!(pool.volume > 0.7 * full.volume && !pool.full, "{pool:?}");
    let events = run_balanced(&mut b, &s, 1.0, 1.0 / 30.0);
    let again = events
        .iter()
        .find(|e| e.kind == EventKind::Spill)
        .expect("spills again");
    assert_eq!(
        again.stream, spill,
        "into the stream it spilled into before"
    );
    balanced(&b);
}
