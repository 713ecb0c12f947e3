//! Loading tests on the real corpus (shared/corpus) and on small models built here.

use bloodstream_core::error::ErrorKind;
use bloodstream_core::load::{
    detect_format, from_arrays, BufferRequest, Format, LoadLimits, TriangleSoup,
};
use bloodstream_core::Error;
use glam::DVec3 as Vec3;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

const CORPUS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/corpus");

fn corpus_path(rel: &str) -> PathBuf {
    Path::new(CORPUS).join(rel)
}

fn read_corpus(rel: &str) -> Vec<u8> {
    let path = corpus_path(rel);
    std::fs::read(&path).unwrap_or_else(|e| {
        panic!(
            "corpus file {} is missing ({e}); the test corpus must be at shared/corpus (see SOURCES.md)",
            path.display()
        )
    })
}

/// Loads a corpus file; external buffers are read from the file's own folder.
fn load_corpus(rel: &str) -> Result<TriangleSoup, Error> {
    let bytes = read_corpus(rel);
    let dir = corpus_path(rel)
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    load(&bytes, &move |uri: &str| std::fs::read(dir.join(uri)).ok())
}

fn ok(rel: &str) -> TriangleSoup {
    load_corpus(rel)
        .unwrap_or_else(|e| panic!("{rel} should load, got {:?}: {}", e.kind, e.message))
}

fn err(rel: &str) -> Error {
    match load_corpus(rel) {
        Ok(s) => panic!("{rel} should fail, loaded {} triangles", s.triangles.len()),
        Err(e) => e,
    }
}

fn no_files(_: &str) -> Option<Vec<u8>> {
    None
}

/// The library's loader with default limits and a resolver by path.
fn load(bytes: &[u8], resolver: &dyn Fn(&str) -> Option<Vec<u8>>) -> Result<TriangleSoup, Error> {
    let by_path = |request: BufferRequest| Ok(resolver(request.path));
    bloodstream_core::load::load(bytes, &by_path, &LoadLimits::default())
}

fn load_bytes(bytes: &[u8]) -> Result<TriangleSoup, Error> {
    load(bytes, &no_files)
}

fn assert_err(result: Result<TriangleSoup, Error>, kind: ErrorKind, needle: &str) {
    match result {
        Ok(s) => panic!(
            "expected {kind:?} error containing {needle:?}, loaded {} triangles",
            s.triangles.len()
        ),
        Err(e) => {
            assert_eq!(e.kind, kind, "wrong kind for message {:?}", e.message);
            assert!(
                e.message.contains(needle),
                "message {:?} lacks {needle:?}",
                e.message
            );
        }
    }
}

/// Corner positions of every triangle, in order.
fn corners(s: &TriangleSoup) -> Vec<[Vec3; 3]> {
    s.triangles
        .iter()
        .map(|t| t.map(|i| s.positions[i as usize]))
        .collect()
}

fn normal([a, b, c]: [Vec3; 3]) -> Vec3 {
    (b - a).cross(c - a)
}

fn bbox(s: &TriangleSoup) -> (Vec3, Vec3) {
    let min = s
        .positions
        .iter()
        .fold(Vec3::splat(f64::INFINITY), |m, &p| m.min(p));
    let max = s
        .positions
        .iter()
        .fold(Vec3::splat(f64::NEG_INFINITY), |m, &p| m.max(p));
    (min, max)
}

fn assert_near(a: Vec3, b: Vec3, tol: f64) {
    assert!(
        (a - b).abs().max_element() <= tol,
        "{a} is not within {tol} of {b}"
    );
}

/// Box-like models: 12 triangles on the ±0.5 cube, every face pointing outward.
fn assert_unit_box(s: &TriangleSoup) {
    assert_eq!(s.triangles.len(), 12);
    for p in &s.positions {
        assert_near(p.abs(), Vec3::splat(0.5), 1e-6);
    }
    for tri in corners(s) {
        let centroid = (tri[0] + tri[1] + tri[2]) / 3.0;
        assert!(normal(tri).dot(centroid) > 0.0, "inward face {tri:?}");
    }
}

// ---------- building small glTF files in the test ----------

fn base64(bytes: &[u8]) -> String {
    const ABC: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ABC[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

fn f32_bytes(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

fn u16_bytes(values: &[u16]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// A .gltf with one data: URI buffer; `doc` supplies everything but asset and buffers.
fn gltf_with_buffer(buffer: &[u8], mut doc: Value) -> Vec<u8> {
    doc["asset"] = json!({ "version": "2.0" });
    doc["buffers"] = json!([{
        "uri": format!("data:application/octet-stream;base64,{}", base64(buffer)),
        "byteLength": buffer.len()
    }]);
    serde_json::to_vec(&doc).unwrap()
}

/// One triangle (float positions, then u16 indices) under the given nodes.
fn triangle_gltf(positions: &[f32], indices: &[u16], nodes: Value, scene: Value) -> Vec<u8> {
    let mut buffer = f32_bytes(positions);
    let pos_len = buffer.len();
    buffer.extend(u16_bytes(indices));
    gltf_with_buffer(
        &buffer,
        json!({
            "scenes": [{ "nodes": scene }],
            "nodes": nodes,
            "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 }, "indices": 1 }] }],
            "bufferViews": [
                { "buffer": 0, "byteOffset": 0, "byteLength": pos_len },
                { "buffer": 0, "byteOffset": pos_len, "byteLength": indices.len() * 2 }
            ],
            "accessors": [
                { "bufferView": 0, "componentType": 5126, "count": positions.len() / 3, "type": "VEC3" },
                { "bufferView": 1, "componentType": 5123, "count": indices.len(), "type": "SCALAR" }
            ]
        }),
    )
}

const TRI: [f32; 9] = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0];

// ---------- glTF from the corpus ----------

/// The one-triangle glTF as JSON, for a test to break one field of.
fn triangle_doc() -> Value {
    serde_json::from_slice(&triangle_gltf(
        &TRI,
        &[0, 1, 2],
        json!([{ "mesh": 0 }]),
        json!([0]),
    ))
    .unwrap()
}

fn load_doc(doc: &Value) -> Result<TriangleSoup, Error> {
    load_bytes(&serde_json::to_vec(doc).unwrap())
}

#[test]
fn box_glb_gltf_and_embedded_give_identical_world_triangles() {
    let variants = [
        "khronos/Box/glTF-Binary/Box.glb",
        "khronos/Box/glTF/Box.gltf",
        "khronos/Box/glTF-Embedded/Box.gltf",
        "cesium-3d-tiles-tools/Box.glb",
    ];
    let soups: Vec<_> = variants.iter().map(|v| ok(v)).collect();
    assert_unit_box(&soups[0]);
    for (v, s) in variants.iter().zip(&soups) {
        assert_eq!(corners(s), corners(&soups[0]), "{v} differs from Box.glb");
        assert_eq!(s.stats.primitives, 1);
    }
}

#[test]
fn box_root_matrix_is_applied() {
    // Box.gltf's root matrix maps local (x, y, z) to (x, z, -y); the first index is vertex 0.
    let s = ok("khronos/Box/glTF/Box.gltf");
    let bin = read_corpus("khronos/Box/glTF/Box0.bin");
    // POSITION is accessor 2: buffer view 1 (offset 0) + 288.
    let at = 288;
    let local: Vec<f32> = (0..3)
        .map(|k| f32::from_le_bytes(bin[at + 4 * k..at + 4 * k + 4].try_into().unwrap()))
        .collect();
    assert_eq!(
        s.positions[0],
        Vec3::new(local[0].into(), local[2].into(), (-local[1]).into())
    );
}

#[test]
fn external_buffer_missing_from_resolver_is_unsupported_naming_the_file() {
    let bytes = read_corpus("khronos/Box/glTF/Box.gltf");
    assert_err(load_bytes(&bytes), ErrorKind::Unsupported, "Box0.bin");
}

#[test]
fn box_interleaved_with_byte_stride_24_reads_like_box() {
    let variants = [
        "khronos/BoxInterleaved/glTF/BoxInterleaved.gltf",
        "khronos/BoxInterleaved/glTF-Binary/BoxInterleaved.glb",
        "khronos/BoxInterleaved/glTF-Embedded/BoxInterleaved.gltf",
    ];
    let first = ok(variants[0]);
    assert_unit_box(&first);
    for v in variants {
        assert_eq!(corners(&ok(v)), corners(&first), "{v}");
    }
}

#[test]
fn sparse_accessor_values_replace_base_positions() {
    for v in [
        "khronos/SimpleSparseAccessor/glTF/SimpleSparseAccessor.gltf",
        "khronos/SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf",
    ] {
        let s = ok(v);
        assert_eq!(s.triangles.len(), 12, "{v}");
        assert_eq!(s.positions.len(), 14, "{v}");
        // Base grid vertex 8 is (1, 1, 0); the sparse values move 8, 10, 12.
        assert_eq!(s.positions[8], Vec3::new(1.0, 2.0, 0.0), "{v}");
        assert_eq!(s.positions[10], Vec3::new(3.0, 3.0, 0.0), "{v}");
        assert_eq!(s.positions[12], Vec3::new(5.0, 4.0, 0.0), "{v}");
        assert_eq!(s.positions[9], Vec3::new(2.0, 1.0, 0.0), "{v}");
    }
}

#[test]
fn mesh_used_by_two_nodes_appears_twice_translated() {
    for v in [
        "khronos/SimpleMeshes/glTF/SimpleMeshes.gltf",
        "khronos/SimpleMeshes/glTF-Embedded/SimpleMeshes.gltf",
    ] {
        let s = ok(v);
        let tris = corners(&s);
        assert_eq!(tris.len(), 2, "{v}");
        assert_eq!(s.stats.primitives, 2);
        assert_eq!(tris[1], tris[0].map(|p| p + Vec3::X), "{v}");
    }
}

#[test]
fn duck_root_scale_gives_known_world_bbox() {
    // Duck's root matrix scales by 0.01; its POSITION accessor declares the local bbox.
    let local_min = Vec3::new(-69.2985, 9.929_37, -61.3282);
    let local_max = Vec3::new(96.1799, 163.97, 53.9252);
    for v in [
        "khronos/Duck/glTF/Duck.gltf",
        "khronos/Duck/glTF-Binary/Duck.glb",
        "khronos/Duck/glTF-Embedded/Duck.gltf",
    ] {
        let s = ok(v);
        assert_eq!(s.triangles.len(), 4212, "{v}");
        let (min, max) = bbox(&s);
        assert_near(min, local_min * 0.01, 1e-4);
        assert_near(max, local_max * 0.01, 1e-4);
    }
}

/// The GLB's JSON chunk, for expectations computed from the file's own declarations.
fn glb_json(bytes: &[u8]) -> Value {
    let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    serde_json::from_slice(&bytes[20..20 + len]).unwrap()
}

#[test]
fn milk_truck_nested_nodes_instance_the_wheels_twice() {
    let rel = "khronos/CesiumMilkTruck/glTF-Binary/CesiumMilkTruck.glb";
    let doc = glb_json(&read_corpus(rel));
    let mesh_tris = |m: usize| -> usize {
        let prims = doc["meshes"][m]["primitives"].as_array().unwrap();
        prims
            .iter()
            .map(|p| {
                doc["accessors"][p["indices"].as_u64().unwrap() as usize]["count"]
                    .as_u64()
                    .unwrap() as usize
                    / 3
            })
            .sum()
    };
    let s = ok(rel);
    // Node 0 has mesh 0; mesh 1 (wheels) hangs under two translated parents.
    assert_eq!(s.triangles.len(), mesh_tris(0) + 2 * mesh_tris(1));
    let (min, max) = bbox(&s);
    assert!(
        min.x < -2.0 && max.x > 2.0,
        "truck spans both axles: {min} {max}"
    );
}

#[test]
fn skinned_and_animated_models_load_in_rest_pose() {
    for (v, tris) in [
        ("khronos/RiggedSimple/glTF-Binary/RiggedSimple.glb", 188),
        ("khronos/RiggedFigure/glTF-Binary/RiggedFigure.glb", 256),
        (
            "khronos/AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb",
            12,
        ),
        ("khronos/BoxAnimated/glTF-Binary/BoxAnimated.glb", 254),
        ("khronos/Cameras/glTF-Embedded/Cameras.gltf", 2),
        ("khronos/Suzanne/glTF/Suzanne.gltf", 3936),
        (
            "khronos/TextureCoordinateTest/glTF-Embedded/TextureCoordinateTest.gltf",
            10,
        ),
        ("khronos/Triangle/glTF/Triangle.gltf", 1),
        (
            "khronos/TriangleWithoutIndices/glTF/TriangleWithoutIndices.gltf",
            1,
        ),
        (
            "khronos/TriangleWithoutIndices/glTF-Embedded/TriangleWithoutIndices.gltf",
            1,
        ),
    ] {
        assert_eq!(ok(v).triangles.len(), tris, "{v}");
    }
}

// ---------- primitive modes and index types ----------

fn mode_file(n: u32) -> String {
    format!("asset-generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_{n:02}.gltf")
}

#[test]
fn points_and_lines_only_models_have_no_triangles() {
    for n in [0, 1, 2, 3, 7, 8, 9, 10] {
        let e = err(&mode_file(n));
        assert_eq!(e.kind, ErrorKind::Invalid, "{n}: {}", e.message);
        assert!(e.message.contains("no triangles"), "{n}: {}", e.message);
        assert!(
            e.message.contains("1 primitive skipped"),
            "{n}: {}",
            e.message
        );
    }
}

#[test]
fn line_primitive_next_to_triangles_is_skipped_and_counted() {
    let mut buffer = f32_bytes(&TRI);
    buffer.extend(u16_bytes(&[0, 1, 2]));
    let bytes = gltf_with_buffer(
        &buffer,
        json!({
            "nodes": [{ "mesh": 0 }],
            "meshes": [{ "primitives": [
                { "attributes": { "POSITION": 0 }, "mode": 1 },
                { "attributes": { "POSITION": 0 }, "indices": 1 },
                { "attributes": { "POSITION": 0 }, "mode": 0 }
            ] }],
            "bufferViews": [
                { "buffer": 0, "byteOffset": 0, "byteLength": 36 },
                { "buffer": 0, "byteOffset": 36, "byteLength": 6 }
            ],
            "accessors": [
                { "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3" },
                { "bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR" }
            ]
        }),
    );
    let s = load_bytes(&bytes).unwrap();
    assert_eq!(s.triangles.len(), 1);
    assert_eq!(s.stats.primitives, 1);
    assert_eq!(s.stats.skipped_primitives, 2);
}

#[test]
fn strips_fans_and_triangles_give_two_front_facing_triangles() {
    // Every model is the same unit square facing +Z (glTF-Asset-Generator README).
    for n in [4, 5, 6, 11, 12, 13, 14, 15] {
        let s = ok(&mode_file(n));
        let tris = corners(&s);
        assert_eq!(tris.len(), 2, "mode file {n}");
        let area: f64 = tris.iter().map(|&t| normal(t).z / 2.0).sum();
        for &t in &tris {
            assert!(normal(t).z > 0.0, "mode file {n}: back-facing {t:?}");
        }
        assert!((area - 1.0).abs() < 1e-6, "mode file {n}: area {area}");
    }
}

#[test]
fn u8_u16_u32_indices_give_the_same_triangles() {
    let u32s = ok(&mode_file(13));
    assert_eq!(u32s.triangles, vec![[1, 0, 3], [1, 3, 2]]);
    assert_eq!(corners(&ok(&mode_file(14))), corners(&u32s), "u8");
    assert_eq!(corners(&ok(&mode_file(15))), corners(&u32s), "u16");
}

// ---------- models that must be refused ----------

#[test]
fn draco_and_meshopt_are_refused_naming_the_extension() {
    let e = err("cesium-3d-tiles-tools/BoxDraco.glb");
    assert_eq!(e.kind, ErrorKind::Unsupported);
    assert!(
        e.message.contains("KHR_draco_mesh_compression"),
        "{}",
        e.message
    );
    let e = err("cesium-3d-tiles-tools/BoxMeshopt.glb");
    assert_eq!(e.kind, ErrorKind::Unsupported);
    assert!(
        e.message.contains("EXT_meshopt_compression"),
        "{}",
        e.message
    );
    assert!(
        !e.message.contains("KHR_mesh_quantization"),
        "{}",
        e.message
    );
}

#[test]
fn gltf1_glb_is_refused_clearly() {
    for v in [
        "cesium-3d-tiles-tools/glTF1GlbWithoutBin.glb",
        "cesium-3d-tiles-tools/glTF1GlbWith5BytesBin.glb",
    ] {
        let e = err(v);
        assert_eq!(e.kind, ErrorKind::Unsupported, "{v}");
        assert!(
            e.message
                .contains("GLB version 1 (glTF 1.0) is not supported"),
            "{}",
            e.message
        );
    }
}

#[test]
fn gltf1_json_is_refused_clearly() {
    let bytes = br#"{"asset": {"version": "1.0"}, "meshes": {"m": {}}}"#;
    assert_err(
        load_bytes(bytes),
        ErrorKind::Unsupported,
        "glTF 1.0 is not supported",
    );
}

#[test]
fn glb_without_meshes_has_no_triangles() {
    for v in [
        "cesium-3d-tiles-tools/glTF2GlbWithoutBin.glb",
        "cesium-3d-tiles-tools/glTF2GlbWith5BytesBin.glb",
    ] {
        let e = err(v);
        assert_eq!(e.kind, ErrorKind::Invalid, "{v}");
        assert!(
            e.message.contains("model has no triangles"),
            "{}",
            e.message
        );
    }
}

#[test]
fn truncated_glb_is_a_format_error() {
    let full = read_corpus("khronos/Box/glTF-Binary/Box.glb");
    for cut in [1, 4, 11, 12, 19, 20, 100, full.len() / 2, full.len() - 1] {
        let e = load_bytes(&full[..cut]).expect_err("truncated GLB must not load");
        assert_eq!(e.kind, ErrorKind::Format, "cut at {cut}: {}", e.message);
    }
    let e = load_bytes(&full[..full.len() - 1]).unwrap_err();
    assert!(e.message.contains("truncated"), "{}", e.message);
}

#[test]
fn glb_with_bad_chunk_length_is_a_format_error() {
    let mut bytes = read_corpus("khronos/Box/glTF-Binary/Box.glb");
    bytes[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
    assert_err(load_bytes(&bytes), ErrorKind::Format, "GLB chunk 0");
}

#[test]
fn garbage_and_empty_bytes_are_not_a_model() {
    assert_err(load_bytes(b""), ErrorKind::Format, "empty");
    assert_err(
        load_bytes(b"hello world"),
        ErrorKind::Format,
        "not a glTF, STL or OBJ file",
    );
    let noise: Vec<u8> = (0..5000u32)
        .map(|i| (i.wrapping_mul(2654435761) >> 13) as u8)
        .collect();
    assert_err(
        load_bytes(&noise),
        ErrorKind::Format,
        "not a glTF, STL or OBJ file",
    );
    assert_err(load_bytes(b"{ not json"), ErrorKind::Format, "glTF JSON");
    assert_err(
        load_bytes(br#"{"name": "x"}"#),
        ErrorKind::Format,
        "not a glTF model",
    );
}

// ---------- handmade glTF ----------

#[test]
fn nested_matrix_and_trs_nodes_compose_to_world_positions() {
    let s = 0.5f32.sqrt();
    let nodes = json!([
        // Scale 2 then translate (10, 0, 0), as a column-major matrix.
        { "children": [1], "matrix": [2,0,0,0, 0,2,0,0, 0,0,2,0, 10,0,0,1] },
        // 90° about Z, then translate (0, 1, 0).
        { "children": [2], "rotation": [0, 0, s, s], "translation": [0, 1, 0] },
        { "mesh": 0, "translation": [0, 0, 3] }
    ]);
    let soup = load_bytes(&triangle_gltf(&TRI, &[0, 1, 2], nodes, json!([0]))).unwrap();
    let expected = [
        Vec3::new(10.0, 4.0, 6.0),
        Vec3::new(8.0, 2.0, 6.0),
        Vec3::new(10.0, 2.0, 6.0),
    ];
    for (p, e) in corners(&soup)[0].iter().zip(expected) {
        assert_near(*p, e, 1e-5);
    }
}

#[test]
fn mirroring_node_flips_winding_so_faces_stay_outward() {
    let nodes = json!([{ "mesh": 0 }, { "mesh": 0, "scale": [-1, 1, 1] }]);
    let soup = load_bytes(&triangle_gltf(&TRI, &[0, 1, 2], nodes, json!([0, 1]))).unwrap();
    let tris = corners(&soup);
    assert_eq!(tris.len(), 2);
    assert!(normal(tris[0]).z > 0.0);
    assert!(normal(tris[1]).z > 0.0, "mirrored copy turned inside out");
    assert_near(tris[1][0], Vec3::new(-1.0, 0.0, 0.0), 0.0);
}

#[test]
fn scene_property_selects_the_default_scene() {
    let nodes = json!([{ "mesh": 0 }, { "mesh": 0, "translation": [5, 0, 0] }]);
    let mut doc: Value =
        serde_json::from_slice(&triangle_gltf(&TRI, &[0, 1, 2], nodes, json!([0]))).unwrap();
    doc["scenes"] = json!([{ "nodes": [0] }, { "nodes": [1] }]);
    doc["scene"] = json!(1);
    let soup = load_doc(&doc).unwrap();
    assert_eq!(soup.triangles.len(), 1);
    assert_eq!(soup.positions[0], Vec3::new(6.0, 0.0, 0.0));
}

#[test]
fn node_cycle_does_not_hang() {
    let nodes = json!([{ "mesh": 0, "children": [1] }, { "children": [0] }]);
    let soup = load_bytes(&triangle_gltf(&TRI, &[0, 1, 2], nodes, json!([0]))).unwrap();
    assert_eq!(soup.triangles.len(), 1);
}

#[test]
fn gltf_index_out_of_range_is_reported() {
    let bytes = triangle_gltf(&TRI, &[0, 1, 812], json!([{ "mesh": 0 }]), json!([0]));
    assert_err(
        load_bytes(&bytes),
        ErrorKind::Invalid,
        "index 812 out of range (primitive has 3 vertices)",
    );
}

#[test]
fn gltf_nan_position_is_reported() {
    let mut positions = TRI;
    positions[4] = f32::NAN;
    let bytes = triangle_gltf(&positions, &[0, 1, 2], json!([{ "mesh": 0 }]), json!([0]));
    assert_err(
        load_bytes(&bytes),
        ErrorKind::Invalid,
        "position 1 is not finite (NaN)",
    );
}

#[test]
fn gltf_accessor_past_its_buffer_view_is_reported() {
    let mut doc = triangle_doc();
    doc["accessors"][0]["count"] = json!(4);
    assert_err(
        load_doc(&doc),
        ErrorKind::Invalid,
        "glTF accessor 0 reads past the end of buffer view 0",
    );
    doc["accessors"][0]["count"] = json!(3);
    doc["bufferViews"][1]["byteLength"] = json!(1000);
    assert_err(
        load_doc(&doc),
        ErrorKind::Invalid,
        "glTF buffer view 1 reads past the end of buffer 0",
    );
}

#[test]
fn quantized_short_normalized_positions_decode() {
    // KHR_mesh_quantization: SHORT normalized VEC3, padded to an 8-byte stride, node scale 4.
    let shorts: [[i16; 4]; 3] = [[32767, 0, 0, 0], [0, -32767, 0, 0], [0, 0, -32768, 0]];
    let mut buffer: Vec<u8> = shorts
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    buffer.extend(u16_bytes(&[0, 1, 2]));
    let bytes = gltf_with_buffer(
        &buffer,
        json!({
            "extensionsUsed": ["KHR_mesh_quantization"],
            "extensionsRequired": ["KHR_mesh_quantization"],
            "nodes": [{ "mesh": 0, "scale": [4, 4, 4] }],
            "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 }, "indices": 1 }] }],
            "bufferViews": [
                { "buffer": 0, "byteOffset": 0, "byteLength": 24, "byteStride": 8 },
                { "buffer": 0, "byteOffset": 24, "byteLength": 6 }
            ],
            "accessors": [
                { "bufferView": 0, "componentType": 5122, "normalized": true, "count": 3, "type": "VEC3" },
                { "bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR" }
            ]
        }),
    );
    let s = load_bytes(&bytes).unwrap();
    assert_eq!(
        s.positions,
        vec![
            Vec3::new(4.0, 0.0, 0.0),
            Vec3::new(0.0, -4.0, 0.0),
            Vec3::new(0.0, 0.0, -4.0)
        ]
    );
}

#[test]
fn quantized_unsigned_byte_positions_are_integers_when_not_normalized() {
    let buffer: Vec<u8> = vec![1, 2, 3, 0, 200, 0, 0, 0, 0, 0, 255, 0];
    let bytes = gltf_with_buffer(
        &buffer,
        json!({
            "extensionsRequired": ["KHR_mesh_quantization"],
            "nodes": [{ "mesh": 0 }],
            "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 } }] }],
            "bufferViews": [{ "buffer": 0, "byteLength": 12, "byteStride": 4 }],
            "accessors": [{ "bufferView": 0, "componentType": 5121, "count": 3, "type": "VEC3" }]
        }),
    );
    let s = load_bytes(&bytes).unwrap();
    assert_eq!(
        s.positions,
        vec![
            Vec3::new(1.0, 2.0, 3.0),
            Vec3::new(200.0, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 255.0)
        ]
    );
}

#[test]
fn sparse_accessor_without_buffer_view_starts_from_zeros() {
    // Sparse indices must strictly increase (glTF 2.0 §3.6.2.3); gltf's reader relies on it.
    let sparse = |indices: [u16; 2], values: [f32; 6]| {
        let mut buffer = u16_bytes(&indices);
        buffer.extend(f32_bytes(&values));
        gltf_with_buffer(
            &buffer,
            json!({
                "nodes": [{ "mesh": 0 }],
                "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 } }] }],
                "bufferViews": [
                    { "buffer": 0, "byteOffset": 0, "byteLength": 4 },
                    { "buffer": 0, "byteOffset": 4, "byteLength": 24 }
                ],
                "accessors": [{
                    "componentType": 5126, "count": 3, "type": "VEC3",
                    "sparse": { "count": 2,
                        "indices": { "bufferView": 0, "componentType": 5123 },
                        "values": { "bufferView": 1 } }
                }]
            }),
        )
    };
    let s = load_bytes(&sparse([0, 2], [1.0, 0.0, 0.0, 7.0, 8.0, 9.0])).unwrap();
    assert_eq!(
        s.positions,
        vec![Vec3::X, Vec3::ZERO, Vec3::new(7.0, 8.0, 9.0)]
    );
    assert_err(
        load_bytes(&sparse([2, 0], [7.0, 8.0, 9.0, 1.0, 0.0, 0.0])),
        ErrorKind::Invalid,
        "glTF accessor 0's sparse indices do not strictly increase",
    );
}

#[test]
fn unknown_required_extension_is_refused_but_harmless_ones_load() {
    let mut doc = triangle_doc();
    doc["extensionsRequired"] = json!([
        "KHR_materials_unlit",
        "KHR_texture_transform",
        "KHR_lights_punctual"
    ]);
    assert!(load_doc(&doc).is_ok());
    doc["extensionsRequired"] = json!(["KHR_texture_basisu", "EXT_mesh_gpu_instancing"]);
    assert_err(
        load_doc(&doc),
        ErrorKind::Unsupported,
        "model requires extension EXT_mesh_gpu_instancing, which bloodstream cannot decode",
    );
}

#[test]
fn percent_encoded_external_uri_is_decoded_for_the_resolver() {
    let embedded = triangle_gltf(&TRI, &[0, 1, 2], json!([{ "mesh": 0 }]), json!([0]));
    let mut doc: Value = serde_json::from_slice(&embedded).unwrap();
    doc["buffers"][0]["uri"] = json!("my%20model.bin");
    let external = serde_json::to_vec(&doc).unwrap();
    assert_err(
        load_bytes(&external),
        ErrorKind::Unsupported,
        "\"my model.bin\"",
    );
    let mut buffer = f32_bytes(&TRI);
    buffer.extend(u16_bytes(&[0, 1, 2]));
    let resolver = |name: &str| (name == "my model.bin").then(|| buffer.clone());
    assert_eq!(
        load(&external, &resolver).unwrap(),
        load_bytes(&embedded).unwrap()
    );
}

// ---------- STL ----------

#[test]
fn openhelp_binary_stl_organs_with_color_header_load() {
    for (name, tris, verts) in [
        ("Liver", 30726, 15365),
        ("Heart", 19086, 9543),
        ("Stomach", 9724, 4864),
        ("Kidney_left", 6570, 3287),
    ] {
        let rel = format!("organs/openhelp/{name}.stl");
        let bytes = read_corpus(&rel);
        assert!(bytes.starts_with(b"COLOR="), "{rel} header");
        assert_eq!(detect_format(&bytes).unwrap(), Format::StlBinary, "{rel}");
        let s = ok(&rel);
        assert_eq!(s.triangles.len(), tris, "{rel}");
        // Bit-identical corners are shared, which matches the corpus's welded counts.
        assert_eq!(s.positions.len(), verts, "{rel}");
    }
    let (min, max) = bbox(&ok("organs/openhelp/Liver.stl"));
    assert_near(min, Vec3::new(-130.1, -22.2, 39.1), 0.06);
    assert_near(max, Vec3::new(51.4, 168.4, 212.1), 0.06);
}

fn binary_stl(header: &[u8], triangles: &[[f32; 9]]) -> Vec<u8> {
    let mut bytes = header.to_vec();
    bytes.resize(80, b' ');
    bytes.extend((triangles.len() as u32).to_le_bytes());
    for t in triangles {
        bytes.extend(f32_bytes(&[0.0, 0.0, 1.0]));
        bytes.extend(f32_bytes(t));
        bytes.extend([0, 0]);
    }
    bytes
}

#[test]
fn binary_stl_with_solid_header_is_read_as_binary() {
    let bytes = binary_stl(
        b"solid made by a CAD tool",
        &[TRI, [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]],
    );
    assert_eq!(detect_format(&bytes).unwrap(), Format::StlBinary);
    let s = load_bytes(&bytes).unwrap();
    assert_eq!(s.triangles.len(), 2);
    assert_eq!(s.positions.len(), 4, "shared corners are merged");
    assert_eq!(corners(&s)[0], [Vec3::X, Vec3::Y, Vec3::ZERO]);
}

#[test]
fn truncated_binary_stl_is_a_format_error() {
    let bytes = read_corpus("organs/openhelp/Kidney_left.stl");
    let e = load_bytes(&bytes[..bytes.len() - 7]).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Format);
    assert!(e.message.contains("binary STL"), "{}", e.message);
}

#[test]
fn ascii_stl_made_in_test_loads() {
    let text = "solid test\r\n  facet normal 0 0 1\r\n    outer loop\r\n      vertex 1 0 0\r\n      \
                vertex 0 1 0\r\n      vertex 0 0 0\r\n    endloop\r\n  endfacet\r\n\
                FACET NORMAL 0 0 1\n OUTER LOOP\n VERTEX 1.5e0 0 0\n VERTEX 1 1 0\n VERTEX 0 1 0\n ENDLOOP\n ENDFACET\n\
                endsolid test\n";
    assert_eq!(detect_format(text.as_bytes()).unwrap(), Format::StlAscii);
    let s = load_bytes(text.as_bytes()).unwrap();
    assert_eq!(s.triangles.len(), 2);
    assert_eq!(
        corners(&s)[1],
        [Vec3::new(1.5, 0.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::Y]
    );
}

#[test]
fn ascii_stl_with_several_solids_reads_them_all() {
    let solid = |name: &str, x: f32| {
        format!(
            "solid {name}\nfacet normal 0 0 1\nouter loop\nvertex {x} 0 0\nvertex 0 1 0\n\
             vertex 0 0 0\nendloop\nendfacet\nendsolid {name}\n"
        )
    };
    let text = format!("{}{}", solid("a", 1.0), solid("b", 2.0)).replace("solid a", "solid");
    let s = load_bytes(text.as_bytes()).unwrap();
    assert_eq!(s.triangles.len(), 2);
    assert_eq!(corners(&s)[1][0], Vec3::new(2.0, 0.0, 0.0));
}

#[test]
fn ascii_stl_errors_name_the_facet() {
    // stl_io's messages carry no line numbers; the facet number says where.
    let bad = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 1 0\nvertex 0 1 0\nvertex 0 0 0\nendloop\nendfacet\nendsolid\n";
    assert_err(load_bytes(bad.as_bytes()), ErrorKind::Format, "facet 1");
    let good = "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 0\nendloop\nendfacet\n";
    let second = bad.replacen("solid x\n", &format!("solid x\n{good}"), 1);
    assert_err(load_bytes(second.as_bytes()), ErrorKind::Format, "facet 2");
    let cut = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 0 1 0\n";
    assert_err(load_bytes(cut.as_bytes()), ErrorKind::Format, "truncated");
    assert_err(
        load_bytes(b"solid empty\nendsolid empty\n"),
        ErrorKind::Invalid,
        "no triangles",
    );
}

// ---------- OBJ ----------

#[test]
fn sofa_obj_organs_load_with_their_face_counts() {
    for (rel, tris, min, max) in [
        (
            "organs/sofa/share/mesh/liver.obj",
            274,
            [-4.68, 0.22, -1.69],
            [1.80, 5.16, 2.73],
        ),
        (
            "organs/sofa/share/mesh/liver2.obj",
            2336,
            [-1.47, -1.10, 14.39],
            [0.68, 0.07, 15.71],
        ),
        (
            "organs/sofa/share/mesh/liver-smooth.obj",
            4384,
            [-4.66, 0.26, -1.67],
            [1.73, 5.17, 2.74],
        ),
        (
            "organs/sofa/examples/Demos/Dentistry/data/mesh/skull_and_teeth_coarse.obj",
            9427,
            [-3.00, -5.93, -4.17],
            [3.18, 2.43, 4.49],
        ),
    ] {
        assert_eq!(
            detect_format(&read_corpus(rel)).unwrap(),
            Format::Obj,
            "{rel}"
        );
        let s = ok(rel);
        assert_eq!(s.triangles.len(), tris, "{rel}");
        let (lo, hi) = bbox(&s);
        assert_near(lo, Vec3::from(min), 0.006);
        assert_near(hi, Vec3::from(max), 0.006);
    }
}

#[test]
fn obj_crlf_liver_keeps_only_referenced_vertices() {
    let bytes = read_corpus("organs/sofa/share/mesh/liver.obj");
    assert!(
        bytes.windows(2).any(|w| w == b"\r\n"),
        "liver.obj should have CRLF line endings"
    );
    let s = ok("organs/sofa/share/mesh/liver.obj");
    assert_eq!(s.positions.len(), 139, "181 vertices, 42 unreferenced");
}

#[test]
fn obj_skull_groups_are_concatenated() {
    let s = ok("organs/sofa/examples/Demos/Dentistry/data/mesh/skull_and_teeth_coarse.obj");
    // 35 `g` lines, but the first group holds only vertices.
    assert_eq!(s.stats.primitives, 34);
    assert_eq!(s.positions.len(), 4775);
}

#[test]
fn obj_polygons_slashes_and_relative_indices() {
    let text = "# quad and a triangle\r\nv 0 0 0\nv 1 0 0\nv  1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n\
                o quad\nf 1/1/1 2/1/1 3/1/1 4/1/1\ng tri\nf  -4//1  -3//1   -1//1 # relative\nl 1 2\nf 1 2\n";
    assert_eq!(detect_format(text.as_bytes()).unwrap(), Format::Obj);
    let s = load_bytes(text.as_bytes()).unwrap();
    assert_eq!(s.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 1, 3]]);
    assert_eq!(s.stats.primitives, 2);
}

#[test]
fn obj_bad_faces_are_reported() {
    // tobj checks face indices when a group ends, so these name no line.
    assert_err(
        load_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"),
        ErrorKind::Invalid,
        "face uses a vertex that does not exist",
    );
    assert_err(
        load_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -7\n"),
        ErrorKind::Invalid,
        "before the first vertex",
    );
    assert_err(
        load_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"),
        ErrorKind::Format,
        "bad face vertex",
    );
    assert_err(
        load_bytes(b"v 0 0 0\nv 1 nope 0\n"),
        ErrorKind::Format,
        "line 2",
    );
    // Texture indices far out of range must not matter (only positions are read).
    let s = load_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/-999999/1 2/-1 3/99999999999\n")
        .unwrap();
    assert_eq!(s.triangles.len(), 1);
    assert_err(
        load_bytes(b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"),
        ErrorKind::Invalid,
        "position 1 is not finite (NaN)",
    );
}

// ---------- detect_format, from_arrays ----------

#[test]
fn detect_format_uses_content_not_names() {
    assert_eq!(
        detect_format(&read_corpus("khronos/Box/glTF-Binary/Box.glb")).unwrap(),
        Format::Glb
    );
    assert_eq!(
        detect_format(&read_corpus("khronos/Box/glTF/Box.gltf")).unwrap(),
        Format::GltfJson
    );
    assert_eq!(
        detect_format(b"\xEF\xBB\xBF  \n{\"asset\":{}}").unwrap(),
        Format::GltfJson
    );
    assert_eq!(
        detect_format(b"solid x\nendsolid x\n").unwrap(),
        Format::StlAscii
    );
    assert_eq!(detect_format(b"# comment\nv 1 2 3\n").unwrap(), Format::Obj);
    let e = detect_format(&read_corpus("khronos/Duck/glTF/DuckCM.png")).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Format);
    assert!(
        e.message.starts_with("not a glTF, STL or OBJ file"),
        "{}",
        e.message
    );
}

#[test]
fn from_arrays_validates_like_files() {
    let s = from_arrays(&TRI, &[0, 1, 2]).unwrap();
    assert_eq!(s.positions.len(), 3);
    assert_err(
        from_arrays(&TRI[..8], &[0, 1, 2]),
        ErrorKind::Argument,
        "multiple of 3",
    );
    assert_err(
        from_arrays(&TRI, &[0, 1]),
        ErrorKind::Argument,
        "multiple of 3",
    );
    assert_err(
        from_arrays(&TRI, &[0, 1, 812]),
        ErrorKind::Invalid,
        "index 812 out of range (model has 3 vertices)",
    );
    assert_err(
        from_arrays(&TRI, &[]),
        ErrorKind::Invalid,
        "model has no triangles",
    );
    let mut inf = TRI;
    inf[8] = f32::INFINITY;
    assert_err(
        from_arrays(&inf, &[0, 1, 2]),
        ErrorKind::Invalid,
        "position 2 is not finite (infinite)",
    );
}

// ---------- robustness ----------

fn corpus_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let entries = std::fs::read_dir(dir).unwrap_or_else(|e| {
        panic!(
            "cannot list corpus folder {} ({e}); see shared/corpus/SOURCES.md",
            dir.display()
        )
    });
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            corpus_files(&path, out);
        } else {
            out.push(path);
        }
    }
}

#[test]
fn truncated_or_flipped_corpus_files_never_panic() {
    let mut files = Vec::new();
    corpus_files(Path::new(CORPUS), &mut files);
    files.sort();
    assert!(
        files.len() > 100,
        "corpus looks incomplete: {} files",
        files.len()
    );
    let mut panics = Vec::new();
    for path in &files {
        let full = std::fs::read(path).unwrap();
        let dir = path.parent().unwrap().to_path_buf();
        let len = full.len();
        let mut variants: Vec<(String, Vec<u8>)> =
            [0, 1, 11, 12, 20, 84, len / 2, len.saturating_sub(1)]
                .into_iter()
                .filter(|&cut| cut <= len)
                .map(|cut| (format!("cut at {cut}"), full[..cut].to_vec()))
                .collect();
        for at in [
            0,
            4,
            8,
            12,
            16,
            20,
            80,
            len / 3,
            len / 2,
            len.saturating_sub(2),
        ] {
            if at < len {
                let mut flipped = full.clone();
                flipped[at] ^= 0xA5;
                variants.push((format!("byte {at} flipped"), flipped));
            }
        }
        for (what, bytes) in variants {
            let dir = dir.clone();
            // External buffers come back cut in half, so accessors overrun them too.
            let resolver = move |uri: &str| {
                std::fs::read(dir.join(uri))
                    .ok()
                    .map(|b| b[..b.len() / 2].to_vec())
            };
            let result = std::panic::catch_unwind(|| {
                let _ = load(&bytes, &resolver);
                let _ = load(&bytes, &no_files);
            });
            if result.is_err() {
                panics.push(format!("{} ({what})", path.display()));
            }
        }
    }
    assert!(panics.is_empty(), "load panicked on: {panics:#?}");
}
