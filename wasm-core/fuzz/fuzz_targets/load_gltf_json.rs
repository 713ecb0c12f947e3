//! glTF JSON with external buffers served from the same input.
//!
//! Layout (read with `arbitrary::Unstructured`, so the seeds can be written by hand):
//! byte 0: how many buffers (0..=3, modulo 4); byte 1: resolver flags; then per
//! buffer a name byte (index into `NAMES`), a u16 LE length and that many bytes;
//! the rest is the JSON document.
//!
//! Flags: bit 0 — an unknown path gets buffer 0 anyway; bit 1 — an unknown path
//! is an `Err` (the file exists but cannot be read) instead of `Ok(None)`;
//! bit 2 — served bytes are cut or zero-padded to the declared byteLength.
#![no_main]

use arbitrary::Unstructured;
use fuzz_common::{check_result, load_bytes};
use libfuzzer_sys::fuzz_target;

const NAMES: [&str; 6] = [
    "a.bin",
    "b.bin",
    "sub/c.bin",
    "my box.bin",
    "Box0.bin",
    "buffer.bin",
];

/// Resolver flags, the named buffers, the JSON.
type Parts<'a> = (u8, Vec<(&'static str, &'a [u8])>, &'a [u8]);

fn parse(data: &[u8]) -> arbitrary::Result<Parts<'_>> {
    let mut u = Unstructured::new(data);
    let count = u.arbitrary::<u8>()? % 4;
    let flags = u.arbitrary::<u8>()?;
    let mut buffers = Vec::new();
    for _ in 0..count {
        let name = NAMES[usize::from(u.arbitrary::<u8>()?) % NAMES.len()];
        let len = u.bytes(2)?;
        let len = usize::from(u16::from_le_bytes([len[0], len[1]]));
        let bytes = u.bytes(len.min(u.len()))?;
        buffers.push((name, bytes));
    }
    Ok((flags, buffers, u.take_rest()))
}

fuzz_target!(|data: &[u8]| {
    let Ok((flags, buffers, json)) = parse(data) else {
        return;
    };
    let resolver = |path: &str, byte_length: u64| -> Result<Option<Vec<u8>>, String> {
        let found = buffers.iter().find(|(name, _)| *name == path).map(|b| b.1);
        let found = match found {
            Some(b) => Some(b),
            None if flags & 1 != 0 => buffers.first().map(|b| b.1),
            None if flags & 2 != 0 => return Err(format!("{path} cannot be read (fuzz)")),
            None => None,
        };
        Ok(found.map(|b| {
            let mut b = b.to_vec();
            if flags & 4 != 0 {
                b.resize(byte_length.min(1 << 20) as usize, 0);
            }
            b
        }))
    };
    check_result(&load_bytes(json, &resolver));
});
