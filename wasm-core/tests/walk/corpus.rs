//! Tracks on the real models of the corpus: from random points, on any
//! gravity, they terminate, stay on the surface and never go uphill.

use super::*;
use crate::common::load_by_path;
use bloodstream_core::surface::SurfaceOptions;
use std::path::Path;

const CORPUS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/corpus");

const MODELS: &[&str] = &[
    "organs/sofa/share/mesh/liver.obj",
    "organs/sofa/share/mesh/liver2.obj",
    "organs/sofa/share/mesh/liver-smooth.obj",
    "organs/sofa/examples/Demos/Dentistry/data/mesh/skull_and_teeth_coarse.obj",
    "organs/openhelp/Heart.stl",
    "organs/openhelp/Kidney_left.stl",
    "organs/openhelp/Liver.stl",
    "organs/openhelp/Stomach.stl",
    "khronos/Duck/glTF-Binary/Duck.glb",
    "khronos/Suzanne/glTF/Suzanne.gltf",
];

fn load_surface(relative: &str) -> Option<Surface> {
    let path = Path::new(CORPUS).join(relative);
    let Ok(bytes) = std::fs::read(&path) else {
        eprintln!("skipping {relative}: not in the corpus");
        return None;
    };
    let folder = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let resolver = move |uri: &str| std::fs::read(folder.join(uri)).ok();
    let soup = load_by_path(&bytes, resolver).unwrap_or_else(|e| panic!("{relative}: {e}"));
    Some(
        Surface::new(&soup, &SurfaceOptions::default())
            .unwrap_or_else(|e| panic!("{relative}: {e}")),
    )
}

#[test]
fn corpus_tracks_terminate_stay_on_the_surface_and_never_go_uphill() {
    let mut rng = Rng(40);
    for model in MODELS {
        let Some(s) = load_surface(model) else {
            continue;
        };
        let info = s.info();
        let (min, max) = (DVec3::from(info.bbox.min), DVec3::from(info.bbox.max));
        for k in 0..30 {
            let gravity = if k % 2 == 0 { DOWN } else { rng.direction() };
            let q = min + (max - min) * DVec3::new(rng.unit(), rng.unit(), rng.unit());
            let track = trace(&s, s.closest_point(q), &options(gravity));
            check_track(&s, &track, gravity);
        }
    }
}

#[test]
fn corpus_seams_weld_into_closed_organ_surfaces() {
    // STL stores every triangle with its own vertices and the Duck splits at UV
    // seams: only welding makes these closed (no boundary for the walk to stop at).
    let closed = [
        MODELS[0], MODELS[1], MODELS[2], MODELS[4], MODELS[5], MODELS[6], MODELS[7], MODELS[8],
    ];
    for model in closed {
        let Some(s) = load_surface(model) else {
            continue;
        };
        let info = s.info();
        assert_eq!(
            (info.boundary_edges, info.non_manifold_edges),
            (0, 0),
            "{model}"
        );
        let mut rng = Rng(41);
        for _ in 0..20 {
            let track = trace(
                &s,
                s.closest_point(rng.direction() * s.scale()),
                &options(DOWN),
            );
            assert_eq!(
                track.stop,
                Stop::Minimum,
                "{model}: a closed surface has no edge to drip off"
            );
        }
    }
}
