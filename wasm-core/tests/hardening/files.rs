//! Defects 1 and 5: external buffer URIs stay inside the model's folder, are
//! decoded exactly once, and the resolver learns how many bytes to read.

use super::assert_error;
use super::gltf::{gltf_with_external, triangle_buffer};
use bloodstream_core::error::ErrorKind;
use bloodstream_core::load::{external_buffers, load, BufferRequest, LoadLimits};
use std::cell::RefCell;

/// Loads with a resolver that records every request and serves one triangle.
fn load_recording(bytes: &[u8]) -> (bloodstream_core::Result<usize>, Vec<(String, u64)>) {
    let asked = RefCell::new(Vec::new());
    let resolver = |r: BufferRequest| {
        asked.borrow_mut().push((r.path.to_string(), r.byte_length));
        Ok(Some(triangle_buffer()))
    };
    let result = load(bytes, &resolver, &LoadLimits::default()).map(|s| s.triangles.len());
    (result, asked.into_inner())
}

#[test]
fn uris_that_leave_the_folder_are_refused_before_the_resolver_is_asked() {
    let escapes = [
        "../secret.bin",
        "sub/../../secret.bin",
        "%2e%2e/secret.bin",
        "..%2Fsecret.bin",
        "/etc/passwd",
        "%2Fetc%2Fpasswd",
        "/dev/zero",
        "file:///etc/passwd",
        "https://example.com/a.bin",
        "C:/Windows/a.bin",
        "..\\secret.bin",
    ];
    for uri in escapes {
        let (result, asked) = load_recording(&gltf_with_external(uri, 48));
        assert_error(result, ErrorKind::Invalid, "which is not read");
        assert!(asked.is_empty(), "{uri}: the resolver was asked {asked:?}");
        let listed = external_buffers(&gltf_with_external(uri, 48));
        assert_error(listed, ErrorKind::Invalid, uri);
    }
    assert_eq!(escapes.len(), 11);
}

#[test]
fn percent_encoded_names_are_decoded_once() {
    for (uri, path) in [
        ("my%20model.bin", "my model.bin"),
        ("100%25.bin", "100%.bin"),
        ("sub/a%2520b.bin", "sub/a%20b.bin"),
        ("./plain.bin", "plain.bin"),
    ] {
        let (result, asked) = load_recording(&gltf_with_external(uri, 48));
        assert_eq!(result, Ok(1), "{uri}");
        assert_eq!(asked, vec![(path.to_string(), 48)], "{uri}");
        let listed = external_buffers(&gltf_with_external(uri, 48)).unwrap();
        assert_eq!(
            (listed[0].uri.as_str(), listed[0].path.as_str()),
            (uri, path)
        );
    }
}

#[test]
fn a_resolver_that_fails_is_reported_with_its_cause() {
    let bytes = gltf_with_external("model.bin", 48);
    let failing = |_: BufferRequest| Err("it is not a regular file".to_string());
    let result = load(&bytes, &failing, &LoadLimits::default());
    let e = assert_error(result, ErrorKind::Unsupported, "it is not a regular file");
    assert!(e.message.contains("\"model.bin\""), "{}", e.message);
    let missing = |_: BufferRequest| Ok(None);
    let result = load(&bytes, &missing, &LoadLimits::default());
    assert_error(result, ErrorKind::Unsupported, "was not provided");
}

#[test]
fn a_buffer_shorter_than_its_byte_length_is_refused() {
    let bytes = gltf_with_external("model.bin", 4096);
    let short = |_: BufferRequest| Ok(Some(triangle_buffer()));
    let result = load(&bytes, &short, &LoadLimits::default());
    assert_error(result, ErrorKind::Invalid, "declares byteLength 4096");
}
