//! A mesh placed by glTF node transforms walks in world space: loading it under
//! rotated, scaled, nested nodes gives the transformed track of the bare mesh.

use super::*;
use crate::common::load_by_path;
use glam::DMat4;
use serde_json::json;

/// A GLB holding `soup` as one mesh under a parent node (rotation, scale) and a child (translation).
fn glb_under_nodes(soup: &TriangleSoup, rotation: DQuat, scale: f64, shift: DVec3) -> Vec<u8> {
    let mut bin: Vec<u8> = soup
        .positions
        .iter()
        .flat_map(|p| p.as_vec3().to_array())
        .flat_map(f32::to_le_bytes)
        .collect();
    let positions_len = bin.len();
    bin.extend(
        soup.triangles
            .iter()
            .flatten()
            .flat_map(|i| i.to_le_bytes()),
    );
    let doc = json!({
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [
            {"rotation": rotation.as_quat().to_array(), "scale": [scale, scale, scale], "children": [1]},
            {"translation": shift.to_array(), "mesh": 0}
        ],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "buffers": [{"byteLength": bin.len()}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": positions_len},
            {"buffer": 0, "byteOffset": positions_len, "byteLength": bin.len() - positions_len}
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": soup.positions.len(), "type": "VEC3"},
            {"bufferView": 1, "componentType": 5125, "count": soup.triangles.len() * 3, "type": "SCALAR"}
        ]
    });
    glb(doc.to_string().into_bytes(), bin)
}

fn glb(mut json: Vec<u8>, mut bin: Vec<u8>) -> Vec<u8> {
    json.resize(json.len().next_multiple_of(4), b' ');
    bin.resize(bin.len().next_multiple_of(4), 0);
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    for word in [0x4654_6C67, 2, total as u32, json.len() as u32, 0x4E4F_534A] {
        out.extend(u32::to_le_bytes(word));
    }
    out.extend(json);
    out.extend(u32::to_le_bytes(bin.len() as u32));
    out.extend(u32::to_le_bytes(0x004E_4942));
    out.extend(bin);
    out
}

#[test]
fn paraboloid_under_rotated_scaled_nodes_gives_the_transformed_track() {
    let original = paraboloid(40, 23);
    let rotation = DQuat::from_axis_angle(DVec3::new(-0.3, 1.0, 0.8).normalize(), 0.9);
    let (scale, shift) = (0.05, DVec3::new(0.4, -1.0, 2.0));
    let bytes = glb_under_nodes(&original, rotation, scale, shift);
    let placed = surface(&load_by_path(&bytes, |_| None).expect("the GLB loads"));
    // Parent (rotation, scale) applied after the child's translation.
    let world = DMat4::from_scale_rotation_translation(DVec3::splat(scale), rotation, DVec3::ZERO)
        * DMat4::from_translation(shift);
    let map = |p: DVec3| world.transform_point3(p);
    let bare = surface(&original);
    let gravity = rotation * DOWN;
    for (x, z) in [(0.7, -0.2), (-0.4, 0.5)] {
        let local = trace(&bare, start_above(&bare, x, z), &options(DOWN));
        let start = placed.closest_point(map(bare.point_position(&start_above(&bare, x, z))));
        let moved = trace(&placed, start, &options(gravity));
        check_track(&placed, &moved, gravity);
        assert_eq!(local.stop, moved.stop);
        for p in points(&local) {
            let d = distance_to_polyline(map(p), &points(&moved));
            assert!(
                d < 1e-5 * placed.scale(),
                "node-placed track is {d} off the transformed one at {p}"
            );
        }
    }
}
