//! Defect 9: as lenient as the common readers where they agree, strict where
//! the data would be wrong.

use super::assert_error;
use super::gltf::{f32_bytes, glb, u32_bytes};
use bloodstream_core::error::ErrorKind;
use bloodstream_core::load::{load, no_files, LoadLimits, TriangleSoup};
use serde_json::json;

fn read(bytes: &[u8]) -> bloodstream_core::Result<TriangleSoup> {
    load(bytes, &no_files, &LoadLimits::default())
}

const TWO: [[f32; 9]; 2] = [
    [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0],
    [1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0],
];

fn binary_stl(count: u32, triangles: &[[f32; 9]]) -> Vec<u8> {
    let mut bytes = b"solid exported".to_vec();
    bytes.resize(80, b' ');
    bytes.extend(count.to_le_bytes());
    for t in triangles {
        bytes.extend(f32_bytes(&[0.0, 0.0, 1.0]));
        bytes.extend(f32_bytes(t));
        bytes.extend([0, 0]);
    }
    bytes
}

#[test]
fn binary_stl_with_trailing_bytes_or_a_zero_count_loads() {
    let exact = read(&binary_stl(2, &TWO)).unwrap();
    assert_eq!(exact.triangles.len(), 2);
    let mut trailing = binary_stl(2, &TWO);
    trailing.extend([0u8; 37]);
    assert_eq!(
        read(&trailing).unwrap(),
        exact,
        "trailing bytes are ignored"
    );
    let zero = binary_stl(0, &TWO);
    assert_eq!(
        read(&zero).unwrap(),
        exact,
        "the facets after the header count"
    );
    let mut short = binary_stl(3, &TWO);
    short.truncate(short.len() - 1);
    assert_error(read(&short), ErrorKind::Format, "truncated");
}

#[test]
fn obj_with_cr_line_ends_or_some_coloured_vertices_loads() {
    let lf = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
    let expected = read(lf.as_bytes()).unwrap();
    assert_eq!(expected.triangles.len(), 2);
    let cr = lf.replace('\n', "\r");
    assert_eq!(read(cr.as_bytes()).unwrap(), expected, "CR-only line ends");
    let crlf = lf.replace('\n', "\r\n");
    assert_eq!(read(crlf.as_bytes()).unwrap(), expected, "CRLF line ends");
    let coloured = lf.replacen("v 1 0 0", "v 1 0 0 0.8 0.1 0.1", 1);
    assert_eq!(
        read(coloured.as_bytes()).unwrap(),
        expected,
        "colour on one vertex"
    );
}

#[test]
fn obj_line_elements_are_lines_not_faces() {
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nl 2 4 3\nl 1 4\n";
    let soup = read(obj.as_bytes()).unwrap();
    assert_eq!(soup.triangles.len(), 1);
    assert_eq!(soup.stats.skipped_primitives, 2);
    let only_lines = "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n";
    assert_error(
        read(only_lines.as_bytes()),
        ErrorKind::Invalid,
        "no triangles",
    );
}

#[test]
fn sparse_index_past_the_accessor_is_an_error() {
    let mut bin = f32_bytes(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let at = bin.len();
    bin.extend(u32_bytes(&[7]));
    bin.extend(f32_bytes(&[5.0, 5.0, 5.0]));
    let doc = json!({
        "bufferViews": [
            { "buffer": 0, "byteLength": at },
            { "buffer": 0, "byteOffset": at, "byteLength": 4 },
            { "buffer": 0, "byteOffset": at + 4, "byteLength": 12 }
        ],
        "accessors": [{
            "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
            "sparse": { "count": 1,
                "indices": { "bufferView": 1, "componentType": 5125 },
                "values": { "bufferView": 2 } }
        }],
        "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 } }] }],
        "nodes": [{ "mesh": 0 }],
        "scenes": [{ "nodes": [0] }]
    });
    assert_error(
        read(&glb(doc, &bin)),
        ErrorKind::Invalid,
        "sparse index 7, out of range",
    );
}
