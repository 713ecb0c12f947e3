//! OBJ. The first byte picks how the rest is used:
//! - 0: the raw bytes;
//! - 1: three `v` lines, then the rest (so detection picks OBJ);
//! - 2: a line per input byte pair, from a small OBJ grammar (vertices,
//!   faces with slashes and relative indices, groups, lines, comments,
//!   continuation lines, odd line ends), to reach tobj's deeper paths quickly.
#![no_main]

use fuzz_common::load_and_check;
use libfuzzer_sys::fuzz_target;
use std::fmt::Write;

fn grammar(bytes: &[u8]) -> String {
    let mut s = String::new();
    let num = |b: u8| match b % 8 {
        0 => "1e39".to_string(),
        1 => "nan".to_string(),
        2 => "-0".to_string(),
        3 => "x".to_string(),
        _ => format!("{}", f32::from(b as i8) / 8.0),
    };
    let idx = |b: u8| match b % 6 {
        0 => format!("-{}", b / 6),
        1 => "0".to_string(),
        2 => "4294967296".to_string(),
        3 => "-9223372036854775808".to_string(),
        _ => format!("{}", b / 6 + 1),
    };
    for pair in bytes.chunks(2) {
        let (op, arg) = (pair[0], *pair.get(1).unwrap_or(&0));
        let _ = match op % 16 {
            0..=3 => writeln!(
                s,
                "v {} {} {}",
                num(arg),
                num(arg.rotate_left(3)),
                num(arg.rotate_left(5))
            ),
            4..=6 => writeln!(
                s,
                "f {} {} {}",
                idx(arg),
                idx(arg.rotate_left(2)),
                idx(arg.rotate_left(5))
            ),
            7 => writeln!(
                s,
                "f {}/{}/{} {}//{} {}/{}",
                idx(arg),
                idx(op),
                idx(arg ^ op),
                idx(arg.rotate_left(1)),
                idx(op.rotate_left(3)),
                idx(arg.rotate_left(4)),
                idx(op ^ 0x55)
            ),
            8 => writeln!(
                s,
                "f {} {} {} {} {}",
                idx(arg),
                idx(arg ^ 1),
                idx(arg ^ 2),
                idx(arg ^ 3),
                idx(arg ^ 4)
            ),
            9 => writeln!(
                s,
                "{} name{arg}",
                ["o", "g", "s", "usemtl", "mtllib"][usize::from(arg) % 5]
            ),
            10 => writeln!(s, "vt {} {}\nvn {} 0 1", num(arg), num(op), num(arg ^ op)),
            11 => writeln!(s, "l {} {} {}", idx(arg), idx(op), idx(arg ^ op)),
            12 => write!(s, "f {} \\\n{} {}\r", idx(arg), idx(op), idx(arg ^ op)),
            13 => writeln!(
                s,
                "v {} {} {} 1 0 0 # colour",
                num(arg),
                num(op),
                num(arg ^ op)
            ),
            14 => write!(s, "# comment {arg}\r\n"),
            _ => writeln!(s, "f {}", idx(arg)),
        };
    }
    s
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    match mode % 3 {
        0 => load_and_check(rest),
        1 => load_and_check(&[b"v 0 0 0\nv 1 0 0\nv 0 1 0\n".as_slice(), rest].concat()),
        _ => load_and_check(grammar(rest).as_bytes()),
    }
});
