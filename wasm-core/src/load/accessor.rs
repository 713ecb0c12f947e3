//! glTF accessors, read through the gltf crate (which handles byteStride and
//! sparse substitution) after checks that make that safe.
//!
//! gltf's reader trusts the file: it `unwrap`s indices and types, computes
//! `offset + stride * (count - 1)` unchecked and asserts element sizes. So every
//! index, type, stride and byte range it will touch is checked here first, and
//! a bad one becomes an error instead of a panic.

use super::buffers::Buffers;
use crate::error::{Error, Result};
use crate::surface::{chunked, gathered};
use glam::Vec3;
use gltf::accessor::util::ItemIter;
use gltf::accessor::{DataType, Dimensions, Item, Iter};
use gltf::json::accessor::sparse::Sparse;
use gltf::json::validation::Checked::Valid;
use std::ops::Range;

/// Accessors with no buffer view are allocated from nothing but a count; cap
/// them so a tiny file cannot ask for gigabytes.
const MAX_UNBACKED_ELEMENTS: u64 = 1 << 20;

/// POSITION: float VEC3 or (KHR_mesh_quantization) any integer type, normalized or not.
pub(super) fn positions(buffers: &mut Buffers, index: usize) -> Result<Vec<Vec3>> {
    let Some(acc) = check(buffers, index, Dimensions::Vec3)? else {
        return Ok(Vec::new());
    };
    let norm = acc.normalized();
    if acc.data_type() == DataType::F32 {
        if let Some((bytes, stride)) = direct(buffers, &acc, 12)? {
            return Ok(elements(bytes, stride, acc.count(), |b: [u8; 12]| {
                let [x0, x1, x2, x3, y0, y1, y2, y3, z0, z1, z2, z3] = b;
                let f = f32::from_le_bytes;
                Vec3::new(
                    f([x0, x1, x2, x3]),
                    f([y0, y1, y2, y3]),
                    f([z0, z1, z2, z3]),
                )
            }));
        }
    }
    // gltf's `read_positions` only reads floats; integers are scaled as the extension says.
    Ok(match acc.data_type() {
        DataType::F32 => gathered(read::<[f32; 3]>(buffers, acc)?.map(Vec3::from)),
        DataType::I8 => quantized::<i8>(buffers, acc, norm, 127.0)?,
        DataType::U8 => quantized::<u8>(buffers, acc, norm, 255.0)?,
        DataType::I16 => quantized::<i16>(buffers, acc, norm, 32767.0)?,
        DataType::U16 => quantized::<u16>(buffers, acc, norm, 65535.0)?,
        DataType::U32 => quantized::<u32>(buffers, acc, norm, 4294967295.0)?,
    })
}

/// Indices: SCALAR of unsigned byte, short or int.
pub(super) fn indices(buffers: &mut Buffers, index: usize) -> Result<Vec<u32>> {
    let Some(acc) = check(buffers, index, Dimensions::Scalar)? else {
        return Ok(Vec::new());
    };
    let (count, le) = (acc.count(), u32::from_le_bytes);
    let read_direct = match acc.data_type() {
        DataType::U32 => {
            direct(buffers, &acc, 4)?.map(|(bytes, stride)| elements(bytes, stride, count, le))
        }
        DataType::U16 => direct(buffers, &acc, 2)?.map(|(bytes, stride)| {
            elements(bytes, stride, count, |b| u32::from(u16::from_le_bytes(b)))
        }),
        _ => None,
    };
    if let Some(read) = read_direct {
        return Ok(read);
    }
    Ok(match acc.data_type() {
        DataType::U8 => gathered(read::<u8>(buffers, acc)?.map(u32::from)),
        DataType::U16 => gathered(read::<u16>(buffers, acc)?.map(u32::from)),
        DataType::U32 => gathered(read::<u32>(buffers, acc)?),
        other => {
            return Err(Error::invalid(format!(
                "glTF accessor {index} holds {other:?} indices; they must be unsigned"
            )))
        }
    })
}

/// A TRIANGLES primitive's indices (u16 or u32 in a plain buffer view) read straight
/// into corner triples, trailing indices dropped; `None` when gltf's reader is
/// needed (`indices`, which also says what is wrong with a bad accessor).
pub(super) fn index_triples(buffers: &mut Buffers, index: usize) -> Result<Option<Vec<[u32; 3]>>> {
    let Some(acc) = check(buffers, index, Dimensions::Scalar)? else {
        return Ok(Some(Vec::new()));
    };
    let triples = acc.count() / 3;
    Ok(match acc.data_type() {
        DataType::U32 => direct(buffers, &acc, 4)?
            .map(|(bytes, stride)| corner_triples(bytes, stride, triples, u32::from_le_bytes)),
        DataType::U16 => direct(buffers, &acc, 2)?.map(|(bytes, stride)| {
            corner_triples(bytes, stride, triples, |b| u32::from(u16::from_le_bytes(b)))
        }),
        _ => None,
    })
}

/// `triples` triples of `N`-byte indices, `stride` apart in `bytes` (checked), made
/// by `make`, in chunks.
fn corner_triples<const N: usize>(
    bytes: &[u8],
    stride: usize,
    triples: usize,
    make: impl Fn([u8; N]) -> u32,
) -> Vec<[u32; 3]> {
    let index = |at: usize| {
        let element = bytes.get(at..at + N);
        element.and_then(|b| <[u8; N]>::try_from(b).ok()).map(&make)
    };
    let mut out = Vec::with_capacity(triples);
    if stride == N {
        // Packed (the usual case): whole triples, no bounds check per index.
        chunked(triples, |range| {
            let part = bytes.get(range.start * 3 * N..range.end * 3 * N);
            for t in part.unwrap_or_default().chunks_exact(3 * N) {
                let (a, rest) = t.split_at(N);
                let (b, c) = rest.split_at(N);
                let index = |b: &[u8]| <[u8; N]>::try_from(b).map_or(0, &make);
                out.push([index(a), index(b), index(c)]);
            }
        });
        return out;
    }
    chunked(triples, |range| {
        for t in range {
            let at = 3 * t * stride;
            if let (Some(a), Some(b), Some(c)) =
                (index(at), index(at + stride), index(at + 2 * stride))
            {
                out.push([a, b, c]);
            }
        }
    });
    out
}

/// The bytes (from the first element on) and stride of a checked accessor read
/// straight from its buffer view, when gltf would do no more (no sparse values):
/// read here, element by element, in place of gltf's slower item iterator.
fn direct<'s>(
    buffers: &'s mut Buffers,
    acc: &gltf::Accessor,
    elem: u64,
) -> Result<Option<(&'s [u8], usize)>> {
    let json = buffers.doc.as_json().accessors.get(acc.index());
    let Some((Some(view), None)) = json.map(|a| (a.buffer_view, a.sparse.as_ref())) else {
        return Ok(None);
    };
    let offset = json.and_then(|a| a.byte_offset).unwrap_or_default().0;
    let count = acc.count() as u64;
    let what = "";
    let (buffer, range, stride) = span(
        buffers,
        acc.index(),
        what,
        view.value(),
        offset,
        count,
        elem,
    )?;
    Ok(Some((
        buffers.bytes(buffer).get(range).unwrap_or_default(),
        stride,
    )))
}

/// `count` elements of `N` bytes, `stride` apart in `bytes`, each made by `make`
/// (in chunks: see `surface::chunked`). Elements past the end (none, once checked) are skipped.
fn elements<const N: usize, T>(
    bytes: &[u8],
    stride: usize,
    count: usize,
    make: impl Fn([u8; N]) -> T,
) -> Vec<T> {
    let mut out = Vec::with_capacity(count);
    chunked(count, |range| {
        for i in range {
            let at = i * stride;
            let element = bytes
                .get(at..at + N)
                .and_then(|b| <[u8; N]>::try_from(b).ok());
            out.extend(element.map(&make));
        }
    });
    out
}

/// Integer positions as f32, mapped to [-1, 1] / [0, 1] when `normalized`.
fn quantized<T: Item + Copy + Into<f64>>(
    buffers: &Buffers,
    acc: gltf::Accessor,
    normalized: bool,
    max: f64,
) -> Result<Vec<Vec3>> {
    let scale = |c: T| {
        let c = c.into();
        (if normalized { (c / max).max(-1.0) } else { c }) as f32
    };
    Ok(gathered(
        read::<[T; 3]>(buffers, acc)?.map(|p| Vec3::from(p.map(scale))),
    ))
}

/// The elements of a checked accessor, through gltf's iterator.
fn read<'s, T: Item>(buffers: &'s Buffers, acc: gltf::Accessor) -> Result<Iter<'s, T>> {
    let index = acc.index();
    Iter::new(acc, |b| buffers.data(b))
        .ok_or_else(|| Error::invalid(format!("glTF accessor {index} could not be read")))
}

/// Checks accessor `index` so gltf can read it, loading the buffers it needs.
/// None when it has no elements (gltf's reader cannot take a count of 0).
fn check<'a>(
    buffers: &mut Buffers<'a>,
    index: usize,
    kind: Dimensions,
) -> Result<Option<gltf::Accessor<'a>>> {
    let doc = buffers.doc;
    let acc = doc
        .as_json()
        .accessors
        .get(index)
        .ok_or_else(|| Error::invalid(format!("glTF accessor {index} does not exist")))?;
    let (Valid(found), Valid(comp)) = (acc.type_, acc.component_type) else {
        return Err(Error::invalid(format!(
            "glTF accessor {index} has an unknown type or componentType"
        )));
    };
    if found != kind {
        return Err(Error::invalid(format!(
            "glTF accessor {index} has type {found:?}, expected {kind:?}"
        )));
    }
    let elem = (comp.0.size() * kind.multiplicity()) as u64;
    let count = acc.count.0;
    let offset = acc.byte_offset.unwrap_or_default().0;
    match acc.buffer_view {
        Some(view) => {
            span(buffers, index, "", view.value(), offset, count, elem)?;
        }
        None if count > MAX_UNBACKED_ELEMENTS => {
            return Err(Error::unsupported(format!(
                "glTF accessor {index} has no buffer view and {count} elements, more than bloodstream accepts"
            )))
        }
        None if acc.sparse.is_none() => {
            return Err(Error::invalid(format!(
                "glTF accessor {index} has neither a buffer view nor sparse values"
            )))
        }
        None => {}
    }
    if let Some(sparse) = &acc.sparse {
        check_sparse(buffers, index, sparse, count, elem)?;
    }
    Ok((count > 0).then(|| doc.accessors().nth(index)).flatten())
}

/// The sparse indices and values lie inside their views, and the indices strictly
/// increase: gltf substitutes in one pass, so it would skip any out of order.
fn check_sparse(
    buffers: &mut Buffers,
    index: usize,
    sparse: &Sparse,
    count: u64,
    elem: u64,
) -> Result<()> {
    let n = sparse.count.0;
    let Valid(icomp) = sparse.indices.component_type else {
        return Err(Error::invalid(format!(
            "glTF accessor {index} has sparse indices of an unsupported componentType"
        )));
    };
    if n == 0 || n > count {
        return Err(Error::invalid(format!(
            "glTF accessor {index} has a sparse count of {n} (it has {count} elements)"
        )));
    }
    let (vview, voffset) = (sparse.values.buffer_view, sparse.values.byte_offset.0);
    let what = "'s sparse values";
    span(buffers, index, what, vview.value(), voffset, n, elem)?;
    let (iview, ioffset) = (sparse.indices.buffer_view, sparse.indices.byte_offset.0);
    let what = "'s sparse indices";
    let size = icomp.0.size();
    let (buffer, range, stride) =
        span(buffers, index, what, iview.value(), ioffset, n, size as u64)?;
    let bytes = buffers.bytes(buffer).get(range).unwrap_or_default();
    let last = match icomp.0 {
        DataType::U8 => last_increasing::<u8>(bytes, stride),
        DataType::U16 => last_increasing::<u16>(bytes, stride),
        _ => last_increasing::<u32>(bytes, stride),
    };
    match last {
        None => Err(Error::invalid(format!(
            "glTF accessor {index}'s sparse indices do not strictly increase"
        ))),
        Some(last) if u64::from(last) >= count => Err(Error::invalid(format!(
            "glTF accessor {index} has sparse index {last}, out of range (it has {count} elements)"
        ))),
        Some(_) => Ok(()),
    }
}

/// The last of indices that strictly increase, or None if they do not.
fn last_increasing<T: Item + Into<u32>>(bytes: &[u8], stride: usize) -> Option<u32> {
    let mut last: Option<u32> = None;
    let increasing = ItemIter::<T>::new(bytes, stride).all(|i| {
        let i = i.into();
        last.replace(i).is_none_or(|l| l < i)
    });
    if increasing {
        last
    } else {
        None
    }
}

/// Checks that `count` elements of `elem` bytes at `offset` lie inside buffer view
/// `view`, and the view inside its (loaded) buffer. Returns where they are:
/// buffer, byte range in it, stride.
fn span(
    buffers: &mut Buffers,
    index: usize,
    what: &str,
    view: usize,
    offset: u64,
    count: u64,
    elem: u64,
) -> Result<(usize, Range<usize>, usize)> {
    let v = buffers
        .doc
        .as_json()
        .buffer_views
        .get(view)
        .ok_or_else(|| Error::invalid(format!("glTF buffer view {view} does not exist")))?;
    let buffer = v.buffer.value();
    let len = buffers.ensure(buffer)? as u64;
    let (view_start, view_len) = (v.byte_offset.unwrap_or_default().0, v.byte_length.0);
    if view_start.checked_add(view_len).is_none_or(|end| end > len) {
        return Err(Error::invalid(format!(
            "glTF buffer view {view} reads past the end of buffer {buffer}"
        )));
    }
    // byteStride 0 is not valid glTF, but gltf (like other readers) takes it as packed.
    let stride = v.byte_stride.map_or(0, |s| s.0 as u64);
    let stride = if stride == 0 { elem } else { stride };
    if stride < elem {
        return Err(Error::invalid(format!(
            "glTF buffer view {view} has byteStride {stride}, smaller than accessor {index}'s {elem}-byte elements"
        )));
    }
    let end = match count {
        0 => Some(offset),
        n => (n - 1)
            .checked_mul(stride)
            .and_then(|s| s.checked_add(offset)?.checked_add(elem)),
    };
    if end.is_none_or(|end| end > view_len) {
        return Err(Error::invalid(format!(
            "glTF accessor {index}{what} reads past the end of buffer view {view}"
        )));
    }
    // All inside the buffer, whose length is a usize.
    let start = (view_start + offset) as usize;
    let end = (view_start + end.unwrap_or_default()) as usize;
    Ok((buffer, start..end, stride as usize))
}
