//! Hostile and extreme input: each defect found by the adversarial pass, as a
//! named regression test through the Rust API (the JS API and CLI have theirs in
//! tests/core/hardening.test.ts and tests/cli/).

#[path = "../common/mod.rs"]
mod common;
mod extremes;
mod files;
mod gltf;
mod lenient;
mod limits;
mod options;

use bloodstream_core::error::{Error, ErrorKind};

/// Fails unless `result` is an error of `kind` whose message contains `needle`.
#[track_caller]
pub fn assert_error<T>(result: Result<T, Error>, kind: ErrorKind, needle: &str) -> Error {
    match result {
        Ok(_) => panic!("expected a {kind:?} error containing {needle:?}, got Ok"),
        Err(e) => {
            assert_eq!(e.kind, kind, "wrong kind for {:?}", e.message);
            assert!(
                e.message.contains(needle),
                "{:?} lacks {needle:?}",
                e.message
            );
            e
        }
    }
}
