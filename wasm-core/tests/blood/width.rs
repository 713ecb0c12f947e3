//! The rivulet is as wide as its flow: thin-film flow on the slope it runs down.

use super::common::{soup, surface};
use bloodstream_core::film::{Section, WidthModel};
use bloodstream_core::flow::{SourceFlow, ML_PER_MIN};
use bloodstream_core::stream::{Bleeding, StreamOptions};
use glam::DVec3;

/// Mean width of the balls laid after the first centimetre, on a 45° plane.
fn groove_width(rate: f64, model: WidthModel) -> f64 {
    let p = |x: f64, z: f64| DVec3::new(x, -z, z);
    let s = surface(&soup(
        &[p(-0.1, -0.1), p(0.1, -0.1), p(0.1, 0.1), p(-0.1, 0.1)],
        &[[0, 2, 1], [0, 3, 2]],
    ));
    let options = StreamOptions {
        width_model: model,
        flow: SourceFlow {
            rate: rate * ML_PER_MIN,
            clot_half_life: f64::INFINITY,
            ..SourceFlow::default()
        },
        ..StreamOptions::default()
    };
    let mut b = Bleeding::new(options).unwrap();
    b.add_source(&s, p(0.0, -0.09)).unwrap();
    for _ in 0..240 {
        b.step(&s, 1.0 / 60.0).unwrap();
    }
    let balls = b.balls(0).unwrap();
    let laid: Vec<f64> = balls.iter().skip(20).map(|ball| ball.width).collect();
    assert!(laid.len() > 50, "{} balls", laid.len());
    laid.iter().sum::<f64>() / laid.len() as f64
}

#[test]
fn doubling_the_bleed_rate_widens_the_rivulet_by_the_thin_film_factor() {
    let (one, two) = (
        groove_width(2.0, WidthModel::ThinFilm),
        groove_width(4.0, WidthModel::ThinFilm),
    );
    assert!((two / one - 2f64.powf(0.25)).abs() < 1e-9, "{two} / {one}");
    let expected = Section::thin_film(2.0 * ML_PER_MIN, 1.0, 40f64.to_radians()).width;
    assert!((one - expected).abs() < 1e-12, "{one} vs {expected}");
}

#[test]
fn the_fixed_model_keeps_the_papers_ball_radius() {
    let (one, two) = (
        groove_width(2.0, WidthModel::Fixed),
        groove_width(4.0, WidthModel::Fixed),
    );
    assert_eq!(one, two);
    assert!((one - 2.0 * StreamOptions::default().ball_radius).abs() < 1e-12);
}
