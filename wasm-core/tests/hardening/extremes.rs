//! Defect 8: extreme magnitudes give the same answers as ordinary ones.

use super::common::{blob, load_by_path, surface, Rng};
use super::gltf::{f32_bytes, glb};
use bloodstream_core::load::{from_arrays, load, no_files, LoadLimits};
use bloodstream_core::surface::{Surface, SurfaceOptions};
use bloodstream_core::walk::{trace, WalkOptions};
use glam::DVec3;
use serde_json::json;

#[test]
fn huge_and_tiny_gravity_walk_like_unit_gravity() {
    let s = surface(&blob(3, 0.1, &mut Rng(5)));
    let start = s.closest_point(DVec3::new(0.3, 0.9, 0.2));
    let unit = trace(&s, start, &WalkOptions::default());
    assert!(unit.segments.len() > 3);
    let mut checked = 0;
    for scale in [1e200, 1e-200, 1e300, 1e-300] {
        let options = WalkOptions {
            gravity: DVec3::new(0.0, -scale, 0.0),
            ..WalkOptions::default()
        };
        let track = trace(&s, start, &options);
        assert_eq!(
            (track.stop, &track.segments),
            (unit.stop, &unit.segments),
            "{scale}"
        );
        checked += 1;
    }
    assert_eq!(checked, 4);
}

#[test]
fn far_query_points_find_the_nearest_side_not_face_zero() {
    let s = surface(&blob(3, 0.0, &mut Rng(6)));
    let mut checked = 0;
    for direction in [
        DVec3::X,
        DVec3::NEG_Y,
        DVec3::new(1.0, 1.0, -1.0).normalize(),
    ] {
        let near = s.point_position(&s.closest_point(direction * 1e3));
        for distance in [1e155, 1e200, 1e300] {
            let far = s.point_position(&s.closest_point(direction * distance));
            assert!(
                far.distance(near) < 1e-3,
                "{direction} × {distance}: {far} vs {near}"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 9);
}

/// A 10 cm bump (0.1 × 0.1 m, 5 cm high) with local coordinates near 0.
fn bump() -> (Vec<f32>, Vec<u32>) {
    let n = 8;
    let mut positions = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, z) = (
                i as f32 / n as f32 * 0.1 - 0.05,
                j as f32 / n as f32 * 0.1 - 0.05,
            );
            positions.extend([x, 0.05 - 8.0 * (x * x + z * z), z]);
        }
    }
    let id = |i: u32, j: u32| j * (n + 1) + i;
    let indices = (0..n)
        .flat_map(|j| (0..n).map(move |i| (i, j)))
        .flat_map(|(i, j)| {
            [
                id(i, j),
                id(i, j + 1),
                id(i + 1, j),
                id(i + 1, j),
                id(i, j + 1),
                id(i + 1, j + 1),
            ]
        })
        .collect();
    (positions, indices)
}

#[test]
fn a_model_placed_1e6_m_away_by_its_node_keeps_its_shape() {
    let (positions, indices) = bump();
    let mut bin = f32_bytes(&positions);
    let at = bin.len();
    bin.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
    let doc = |translation: [f64; 3]| {
        json!({
            "bufferViews": [
                { "buffer": 0, "byteLength": at },
                { "buffer": 0, "byteOffset": at, "byteLength": indices.len() * 4 }
            ],
            "accessors": [
                { "bufferView": 0, "componentType": 5126, "count": positions.len() / 3, "type": "VEC3" },
                { "bufferView": 1, "componentType": 5125, "count": indices.len(), "type": "SCALAR" }
            ],
            "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 }, "indices": 1 }] }],
            "nodes": [{ "mesh": 0, "translation": translation }],
            "scenes": [{ "nodes": [0] }]
        })
    };
    let offset = DVec3::new(1e6, 2e6, -1e6);
    let home = surface(&load_by_path(&glb(doc([0.0; 3]), &bin), |_| None).unwrap());
    let far_soup = load(
        &glb(doc(offset.to_array()), &bin),
        &no_files,
        &LoadLimits::default(),
    )
    .unwrap();
    let far = surface(&far_soup);
    assert!(far.info().warnings.is_empty(), "{:?}", far.info().warnings);
    let start = DVec3::new(0.031, 0.2, 0.017);
    let a = trace(&home, home.closest_point(start), &WalkOptions::default());
    let b = trace(
        &far,
        far.closest_point(start + offset),
        &WalkOptions::default(),
    );
    assert_eq!(a.segments.len(), b.segments.len());
    for (x, y) in a.segments.iter().zip(&b.segments) {
        assert!(
            (y.to - offset).distance(x.to) < 1e-9,
            "{} vs {}",
            y.to - offset,
            x.to
        );
    }
}

#[test]
fn coordinates_stored_coarsely_far_from_the_origin_are_warned_about() {
    let (mut positions, indices) = bump();
    let near = Surface::new(
        &from_arrays(&positions, &indices).unwrap(),
        &SurfaceOptions::default(),
    );
    assert!(near.unwrap().info().warnings.is_empty());
    for p in positions.chunks_exact_mut(3) {
        p[0] += 1e5; // f32 spacing at 1e5 is 7.8 mm, coarse for a 10 cm bump
    }
    let far = Surface::new(
        &from_arrays(&positions, &indices).unwrap(),
        &SurfaceOptions::default(),
    );
    let warnings = far.map(|s| s.info().warnings.clone()).unwrap_or_default();
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].contains("precision lost"), "{warnings:?}");
}

#[test]
fn corpus_organs_get_the_unit_a_person_would_say_they_have() {
    use bloodstream_core::units::{Unit, UnitChoice};
    let corpus = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/corpus/organs/");
    let organs = [
        ("openhelp/Liver.stl", Unit::Mm),
        ("openhelp/Heart.stl", Unit::Mm),
        ("openhelp/Kidney_left.stl", Unit::Mm),
        ("openhelp/Stomach.stl", Unit::Mm),
        ("sofa/share/mesh/liver-smooth.obj", Unit::Cm),
        ("sofa/share/mesh/liver.obj", Unit::Cm),
    ];
    for (path, unit) in organs {
        let bytes = std::fs::read(format!("{corpus}{path}")).expect("corpus organ");
        let soup = load_by_path(&bytes, |_| None).unwrap();
        let options = SurfaceOptions {
            units: UnitChoice::Auto,
            ..SurfaceOptions::default()
        };
        let s = Surface::new(&soup, &options).unwrap();
        let info = s.info();
        assert_eq!((info.units, info.units_guessed), (unit, true), "{path}");
        let [min, max] = [info.bbox.min, info.bbox.max].map(DVec3::from);
        let size = (max - min).length();
        assert!((0.02..=0.4).contains(&size), "{path}: {size} m across");
    }
}
