//! Small glTF and GLB files built in the test.

use serde_json::{json, Value};

pub fn f32_bytes(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

pub fn u32_bytes(values: &[u32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// A GLB of `doc` (asset and the BIN buffer filled in) with `bin` as its binary chunk.
pub fn glb(mut doc: Value, bin: &[u8]) -> Vec<u8> {
    doc["asset"] = json!({ "version": "2.0" });
    doc["buffers"] = json!([{ "byteLength": bin.len() }]);
    let mut json = serde_json::to_vec(&doc).unwrap();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let mut bin = bin.to_vec();
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = b"glTF".to_vec();
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((json.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(json);
    out.extend((bin.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(bin);
    out
}

/// A .gltf whose one buffer is the external file `uri` of `byte_length` bytes.
pub fn gltf_with_external(uri: &str, byte_length: usize) -> Vec<u8> {
    let doc = json!({
        "asset": { "version": "2.0" },
        "buffers": [{ "uri": uri, "byteLength": byte_length }],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": 36 },
            { "buffer": 0, "byteOffset": 36, "byteLength": 12 }
        ],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3" },
            { "bufferView": 1, "componentType": 5125, "count": 3, "type": "SCALAR" }
        ],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 }, "indices": 1 }] }],
        "nodes": [{ "mesh": 0 }],
        "scenes": [{ "nodes": [0] }]
    });
    serde_json::to_vec(&doc).unwrap()
}

/// The buffer `gltf_with_external` describes: one triangle and its indices.
pub fn triangle_buffer() -> Vec<u8> {
    let mut bin = f32_bytes(&[0.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.1]);
    bin.extend(u32_bytes(&[0, 1, 2]));
    bin
}
