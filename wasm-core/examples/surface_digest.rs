//! A digest of every array of the built surface, one line per model: run it before
//! and after a change to the build and compare the lines (surfaces bit-identical).
//!
//!   cargo run --release --example surface_digest -- MODEL...
//!
//! Each line: the model, then an FNV-1a hash of the parts' floats (bit patterns),
//! ints and info (JSON), or the load / build error.

use bloodstream_core::load::{self, BufferRequest, LoadLimits};
use bloodstream_core::surface::{Surface, SurfaceOptions};
use std::path::Path;

fn fnv(hash: &mut u64, bytes: &[u8]) {
    for &b in bytes {
        *hash = (*hash ^ u64::from(b)).wrapping_mul(0x100_0000_01b3);
    }
}

fn digest(path: &Path) -> Result<String, Box<dyn std::error::Error>> {
    let bytes = std::fs::read(path)?;
    let folder = path.parent().unwrap_or(Path::new("."));
    let resolver = |r: BufferRequest| match std::fs::read(folder.join(r.path)) {
        Ok(b) => Ok(Some(b)),
        Err(_) => Ok(None),
    };
    let soup = load::load(&bytes, &resolver, &LoadLimits::default())?;
    let surface = Surface::new(&soup, &SurfaceOptions::default())?;
    let parts = surface.to_parts();
    let (mut floats, mut ints, mut info) = (
        0xcbf2_9ce4_8422_2325u64,
        0xcbf2_9ce4_8422_2325u64,
        0xcbf2_9ce4_8422_2325u64,
    );
    for f in &parts.floats {
        fnv(&mut floats, &f.to_bits().to_le_bytes());
    }
    for i in &parts.ints {
        fnv(&mut ints, &i.to_le_bytes());
    }
    fnv(&mut info, serde_json::to_string(&parts.info)?.as_bytes());
    Ok(format!(
        "floats {} {floats:016x} ints {} {ints:016x} info {info:016x}",
        parts.floats.len(),
        parts.ints.len()
    ))
}

fn main() {
    for arg in std::env::args().skip(1) {
        let line = digest(Path::new(&arg)).unwrap_or_else(|e| format!("error: {e}"));
        println!("{arg} {line}");
    }
}
