//! STL, binary and ASCII. The first byte picks how the rest is used:
//! - 0: the raw bytes;
//! - 1: a binary STL: up to 80 header bytes, then whole 50-byte facets, with the
//!   count filled in to match (so the size rule always holds);
//! - 2: a binary STL of small coordinates: every 12 bytes are one facet's normal
//!   and corners as i8/16;
//! - 3: ASCII: `solid fuzz\n` + the rest + `\nendsolid fuzz\n`.
#![no_main]

use fuzz_common::load_and_check;
use libfuzzer_sys::fuzz_target;

fn binary(header: &[u8], facets: &[[u8; 50]]) -> Vec<u8> {
    let mut out = header.to_vec();
    out.resize(80, 0);
    out.extend((facets.len() as u32).to_le_bytes());
    for f in facets {
        out.extend(f);
    }
    out
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    match mode % 4 {
        0 => load_and_check(rest),
        1 => {
            let (header, body) = rest.split_at(rest.len().min(80));
            let facets: Vec<[u8; 50]> = body.as_chunks::<50>().0.to_vec();
            load_and_check(&binary(header, &facets));
        }
        2 => {
            let facets: Vec<[u8; 50]> = rest
                .as_chunks::<12>()
                .0
                .iter()
                .map(|c| {
                    let mut f = [0u8; 50];
                    for (i, &b) in c.iter().enumerate() {
                        let v = f32::from(b as i8) / 16.0;
                        f[i * 4..i * 4 + 4].copy_from_slice(&v.to_le_bytes());
                    }
                    f
                })
                .collect();
            load_and_check(&binary(b"fuzz", &facets));
        }
        _ => {
            let text = [b"solid fuzz\n".as_slice(), rest, b"\nendsolid fuzz\n"].concat();
            load_and_check(&text);
        }
    }
});
