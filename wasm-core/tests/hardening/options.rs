//! Defects 6 and 7: options are never silently replaced, and `trace` honours
//! every option it takes.

use super::assert_error;
use super::common::{soup, surface};
use bloodstream_core::error::ErrorKind;
use bloodstream_core::options::JsOptions;
use bloodstream_core::speed::{SpeedLaw, SpeedModel};
use bloodstream_core::stream::timed_trace;
use bloodstream_core::walk::{Stop, WalkOptions};
use glam::DVec3;

#[test]
fn null_options_are_errors_naming_the_option() {
    // JSON.stringify turns NaN and Infinity into null.
    for name in ["c1", "c2", "ballRadius", "maxSteps", "drag", "ballSpacing"] {
        let json = format!(r#"{{"{name}": null}}"#);
        let e = assert_error(JsOptions::parse(&json), ErrorKind::Argument, name);
        assert!(e.message.contains("not a finite value"), "{}", e.message);
    }
    let gravity = JsOptions::parse(r#"{"gravity": [0, null, 0]}"#);
    assert_error(gravity, ErrorKind::Argument, "gravity");
    assert_error(JsOptions::parse(r#"{"c3": 1}"#), ErrorKind::Argument, "c3");
    assert_error(
        JsOptions::parse(r#"{"maxSteps": 1.5}"#),
        ErrorKind::Argument,
        "",
    );
    assert_error(
        JsOptions::parse(r#"{"maxSteps": -1}"#),
        ErrorKind::Argument,
        "",
    );
    assert_error(
        JsOptions::parse("[1]"),
        ErrorKind::Argument,
        "must be an object",
    );
}

#[test]
fn options_an_object_does_not_use_are_errors() {
    for name in ["maxLength", "maxTime"] {
        let options = JsOptions::parse(&format!(r#"{{"{name}": 1}}"#)).unwrap();
        assert_error(options.stream(), ErrorKind::Argument, name);
    }
    for name in [
        "ballRadius",
        "ballSpacing",
        "dropletRadius",
        "maxBalls",
        "maxBallsPerStep",
    ] {
        let options = JsOptions::parse(&format!(r#"{{"{name}": 1}}"#)).unwrap();
        let e = assert_error(options.walk(), ErrorKind::Argument, name);
        assert!(e.message.contains("not used by trace"), "{}", e.message);
    }
    let shared =
        JsOptions::parse(r#"{"c1": 0.05, "maxSteps": 10, "gravity": [0, -2, 0]}"#).unwrap();
    assert!(shared.stream().is_ok() && shared.walk().is_ok());
}

#[test]
fn speed_constants_that_would_give_infinite_times_are_refused() {
    let refused = [
        (0.0, 0.8),
        (1e-12, 0.8),
        (1e6, 0.8),
        (0.04, 1e6),
        (0.04, -1.0),
    ];
    for (c1, c2) in refused {
        let law = SpeedLaw::new(c1, c2, SpeedModel::ClosedForm, 8.0);
        assert_error(
            law,
            ErrorKind::Argument,
            if c2 == 0.8 { "c1" } else { "c2" },
        );
    }
    assert_error(
        SpeedLaw::new(0.04, 0.8, SpeedModel::Inertial, 1e9),
        ErrorKind::Argument,
        "drag",
    );
}

/// A 45° plane, 2 m long downhill (+z): slope k = 1 everywhere.
fn long_plane() -> bloodstream_core::surface::Surface {
    let p = |x: f64, z: f64| DVec3::new(x, -z, z);
    surface(&soup(
        &[p(-1.0, -1.0), p(1.0, -1.0), p(1.0, 1.0), p(-1.0, 1.0)],
        &[[0, 2, 1], [0, 3, 2]],
    ))
}

#[test]
fn trace_time_follows_the_inertial_model_from_rest() {
    let s = long_plane();
    let walk = WalkOptions::default();
    let closed = SpeedLaw::default();
    let inertial = SpeedLaw {
        model: SpeedModel::Inertial,
        drag: 2.0,
        ..closed
    };
    let start = DVec3::new(0.0, 0.5, -0.5);
    let a = timed_trace(&s, start, &walk, &closed, f64::INFINITY).unwrap();
    let b = timed_trace(&s, start, &walk, &inertial, f64::INFINITY).unwrap();
    assert_eq!(a.points, b.points, "the model changes time, not the path");
    let (v, length) = (closed.terminal(1.0), a.length);
    assert!((a.time - length / v).abs() < 1e-9 * a.time);
    // From rest: length = v t - v (1 - e^(-drag t)) / drag, so t = L/v + 1/drag nearly.
    let t = b.time;
    let covered = v * t - v * (1.0 - (-2.0 * t).exp()) / 2.0;
    assert!(
        (covered - length).abs() < 1e-9,
        "covered {covered} of {length}"
    );
    assert!((t - (length / v + 0.5)).abs() < 1e-3, "t {t}");
}

#[test]
fn max_time_cuts_the_steps_too() {
    let s = long_plane();
    let (walk, law) = (WalkOptions::default(), SpeedLaw::default());
    let start = DVec3::new(0.0, 0.9, -0.9);
    let full = timed_trace(&s, start, &walk, &law, f64::INFINITY).unwrap();
    let cut = timed_trace(&s, start, &walk, &law, full.time / 10.0).unwrap();
    assert_eq!(cut.stop, Stop::MaxTime);
    assert!((cut.time - full.time / 10.0).abs() < 1e-9);
    assert!(full.steps >= 2, "the full walk crosses the diagonal");
    assert!(
        cut.steps < full.steps,
        "{} of {} steps",
        cut.steps,
        full.steps
    );
    assert_eq!(cut.steps as usize, cut.points.len() - 1);
}
