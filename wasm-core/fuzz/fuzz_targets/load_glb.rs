//! GLB containers around arbitrary bytes, through `load::load` with no external files.
//!
//! The first byte picks how the rest is used:
//! - 0: the raw bytes (any format detection, any reader);
//! - 1: `glTF` + the raw bytes (a GLB header of arbitrary fields);
//! - 2: a well-formed GLB 2 whose JSON and BIN chunks are the rest, split at a
//!   u16 (LE) read first (the JSON chunk is padded with spaces, BIN with zeros);
//! - 3: like 2, but the version, total length, chunk lengths and chunk types are
//!   perturbed by the next 8 bytes.
#![no_main]

use fuzz_common::load_and_check;
use libfuzzer_sys::fuzz_target;

fn glb(json: &[u8], bin: &[u8], tweak: [u8; 8]) -> Vec<u8> {
    let pad = |v: &[u8], fill: u8| {
        let mut v = v.to_vec();
        while v.len() % 4 != 0 {
            v.push(fill);
        }
        v
    };
    let (json, bin) = (pad(json, b' '), pad(bin, 0));
    let mut chunks = Vec::new();
    let delta = |b: u8| i32::from(b as i8);
    let json_len = (json.len() as i32).wrapping_add(delta(tweak[2])) as u32;
    chunks.extend(json_len.to_le_bytes());
    chunks.extend(match tweak[3] % 8 {
        1 => *b"BIN\0",
        2 => [tweak[3], tweak[4], 0, 0],
        _ => *b"JSON",
    });
    chunks.extend(&json);
    if !bin.is_empty() || tweak[5] % 4 == 1 {
        let bin_len = (bin.len() as i32).wrapping_add(delta(tweak[6])) as u32;
        chunks.extend(bin_len.to_le_bytes());
        chunks.extend(if tweak[5] % 8 == 2 {
            *b"JSON"
        } else {
            *b"BIN\0"
        });
        chunks.extend(&bin);
    }
    let version = match tweak[0] % 8 {
        1 => 1,
        2 => u32::from(tweak[1]),
        _ => 2,
    };
    let total = (12 + chunks.len() as i32).wrapping_add(delta(tweak[7])) as u32;
    let mut out = b"glTF".to_vec();
    out.extend(version.to_le_bytes());
    out.extend(total.to_le_bytes());
    out.extend(chunks);
    out
}

fn split(rest: &[u8]) -> (&[u8], &[u8]) {
    let Some((head, payload)) = rest.split_first_chunk::<2>() else {
        return (rest, &[]);
    };
    let at = usize::from(u16::from_le_bytes(*head)).min(payload.len());
    payload.split_at(at)
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    match mode % 4 {
        0 => load_and_check(rest),
        1 => load_and_check(&[b"glTF".as_slice(), rest].concat()),
        2 => {
            let (json, bin) = split(rest);
            load_and_check(&glb(json, bin, [0; 8]));
        }
        _ => {
            let Some((tweak, rest)) = rest.split_first_chunk::<8>() else {
                return;
            };
            let (json, bin) = split(rest);
            load_and_check(&glb(json, bin, *tweak));
        }
    }
});
