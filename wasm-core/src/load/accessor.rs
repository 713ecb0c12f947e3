//! glTF buffers and accessors: componentType, normalized, byteOffset,
//! byteStride, sparse substitution, each read bounds-checked.
//!
//! Our own decoder rather than the gltf crate's reader: it must take quantized
//! (KHR_mesh_quantization) positions and sparse accessors without a buffer view,
//! and turn every overrun into an error instead of a panic.

use super::gltf_json::{Accessor, Root};
use super::uri;
use super::Resolver;
use crate::error::{Error, Result};
use glam::Vec3;
use std::borrow::Cow;

/// Accessors with no buffer view are allocated from nothing but a count; cap
/// them so a tiny file cannot ask for gigabytes.
const MAX_UNBACKED_ELEMENTS: u64 = 1 << 24;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Component {
    I8,
    U8,
    I16,
    U16,
    U32,
    F32,
}

impl Component {
    fn from_gl(code: u32) -> Option<Self> {
        Some(match code {
            5120 => Self::I8,
            5121 => Self::U8,
            5122 => Self::I16,
            5123 => Self::U16,
            5125 => Self::U32,
            5126 => Self::F32,
            _ => return None,
        })
    }

    fn size(self) -> u64 {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::U32 | Self::F32 => 4,
        }
    }

    /// One component as f64 (exact for every type), normalized to [-1, 1] or [0, 1] if asked.
    fn decode(self, b: &[u8], normalized: bool) -> f64 {
        let (value, scale) = match (self, b) {
            (Self::I8, &[x]) => (f64::from(x as i8), 127.0),
            (Self::U8, &[x]) => (f64::from(x), 255.0),
            (Self::I16, &[x, y]) => (f64::from(i16::from_le_bytes([x, y])), 32767.0),
            (Self::U16, &[x, y]) => (f64::from(u16::from_le_bytes([x, y])), 65535.0),
            (Self::U32, &[x, y, z, w]) => {
                (f64::from(u32::from_le_bytes([x, y, z, w])), 4294967295.0)
            }
            (Self::F32, &[x, y, z, w]) => return f64::from(f32::from_le_bytes([x, y, z, w])),
            _ => return f64::NAN,
        };
        if normalized {
            (value / scale).max(-1.0)
        } else {
            value
        }
    }
}

/// The document's buffers, fetched (GLB BIN, data: URI or resolver) only when an accessor needs them.
pub(super) struct Buffers<'a> {
    doc: &'a Root,
    bin: Option<&'a [u8]>,
    resolver: Resolver<'a>,
    loaded: Vec<Option<Cow<'a, [u8]>>>,
}

impl<'a> Buffers<'a> {
    pub fn new(doc: &'a Root, bin: Option<&'a [u8]>, resolver: Resolver<'a>) -> Self {
        let loaded = doc.buffers.iter().map(|_| None).collect();
        Self {
            doc,
            bin,
            resolver,
            loaded,
        }
    }

    /// POSITION: VEC3 of float or (KHR_mesh_quantization) any integer type, normalized or not.
    pub fn positions(&mut self, index: usize) -> Result<Vec<Vec3>> {
        let flat = self.read(index, "VEC3", 3, &[], |x| x as f32)?;
        Ok(flat.chunks_exact(3).map(Vec3::from_slice).collect())
    }

    /// Indices: SCALAR of unsigned byte, short or int.
    pub fn indices(&mut self, index: usize) -> Result<Vec<u32>> {
        let allowed = [Component::U8, Component::U16, Component::U32];
        self.read(index, "SCALAR", 1, &allowed, |x| x as u32)
    }

    /// Flat components of accessor `index` (`count * comps`), converted by `conv`.
    fn read<T: Copy + Default>(
        &mut self,
        index: usize,
        kind: &str,
        comps: u64,
        allowed: &[Component],
        conv: impl Fn(f64) -> T,
    ) -> Result<Vec<T>> {
        let doc = self.doc;
        let acc = doc
            .accessors
            .get(index)
            .ok_or_else(|| Error::invalid(format!("glTF accessor {index} does not exist")))?;
        if acc.kind != kind {
            return Err(Error::invalid(format!(
                "glTF accessor {index} has type {:?}, expected {kind}",
                acc.kind
            )));
        }
        let comp = Component::from_gl(acc.component_type)
            .filter(|c| allowed.is_empty() || allowed.contains(c))
            .ok_or_else(|| {
                Error::invalid(format!(
                    "glTF accessor {index} has unsupported componentType {}",
                    acc.component_type
                ))
            })?;
        let sparse_views = acc
            .sparse
            .as_ref()
            .map(|s| (s.indices.buffer_view, s.values.buffer_view));
        let views = [
            acc.buffer_view,
            sparse_views.map(|v| v.0),
            sparse_views.map(|v| v.1),
        ];
        for view in views.into_iter().flatten() {
            self.ensure_view(view)?;
        }
        let elem = comps * comp.size();
        let norm = acc.normalized;
        let decode = |bytes: &[u8], out: &mut [T]| {
            for (o, b) in out.iter_mut().zip(bytes.chunks_exact(comp.size() as usize)) {
                *o = conv(comp.decode(b, norm));
            }
        };

        let mut out = match acc.buffer_view {
            Some(view) => {
                let (bytes, stride) = self.view(view)?;
                // byteStride 0 is not valid glTF but some exporters write it for "packed".
                let stride = stride.filter(|&s| s > 0).unwrap_or(elem);
                if stride < elem {
                    return Err(Error::invalid(format!(
                        "glTF buffer view {view} has byteStride {stride}, smaller than accessor {index}'s {elem}-byte elements"
                    )));
                }
                let past = format!("glTF accessor {index} reads past the end of buffer view {view}");
                let end = span(acc.byte_offset, acc.count, stride, elem);
                if end.is_none_or(|e| e > bytes.len() as u64) {
                    return Err(Error::invalid(past));
                }
                let mut out = vec![T::default(); (acc.count * comps) as usize];
                for (k, slot) in out.chunks_exact_mut(comps as usize).enumerate() {
                    let at = acc.byte_offset + k as u64 * stride;
                    let b = slice_at(bytes, at, elem).ok_or_else(|| Error::invalid(past.clone()))?;
                    decode(b, slot);
                }
                out
            }
            None if acc.count > MAX_UNBACKED_ELEMENTS => {
                return Err(Error::unsupported(format!(
                    "glTF accessor {index} has no buffer view and {} elements, more than bloodstream accepts",
                    acc.count
                )))
            }
            None => vec![conv(0.0); (acc.count * comps) as usize],
        };
        if acc.sparse.is_some() {
            self.apply_sparse(index, acc, elem, &mut out, comps as usize, decode)?;
        }
        Ok(out)
    }

    /// Overwrites the elements listed in `acc.sparse` with its packed values.
    fn apply_sparse<T>(
        &self,
        index: usize,
        acc: &Accessor,
        elem: u64,
        out: &mut [T],
        comps: usize,
        decode: impl Fn(&[u8], &mut [T]),
    ) -> Result<()> {
        let Some(sparse) = &acc.sparse else {
            return Ok(());
        };
        let icomp = Component::from_gl(sparse.indices.component_type)
            .filter(|c| matches!(c, Component::U8 | Component::U16 | Component::U32))
            .ok_or_else(|| {
                Error::invalid(format!(
                    "glTF accessor {index} has sparse indices of unsupported componentType {}",
                    sparse.indices.component_type
                ))
            })?;
        let (ibytes, _) = self.view(sparse.indices.buffer_view)?;
        let (vbytes, _) = self.view(sparse.values.buffer_view)?;
        let past = |what: &str, view: usize| {
            Error::invalid(format!(
                "glTF accessor {index}'s sparse {what} read past the end of buffer view {view}"
            ))
        };
        let isz = icomp.size();
        for k in 0..sparse.count {
            let ia = k
                .checked_mul(isz)
                .and_then(|o| o.checked_add(sparse.indices.byte_offset));
            let ib = ia
                .and_then(|a| slice_at(ibytes, a, isz))
                .ok_or_else(|| past("indices", sparse.indices.buffer_view))?;
            let target = icomp.decode(ib, false) as u64;
            if target >= acc.count {
                return Err(Error::invalid(format!(
                    "glTF accessor {index}'s sparse index {target} is out of range (accessor has {} elements)",
                    acc.count
                )));
            }
            let va = k
                .checked_mul(elem)
                .and_then(|o| o.checked_add(sparse.values.byte_offset));
            let vb = va
                .and_then(|a| slice_at(vbytes, a, elem))
                .ok_or_else(|| past("values", sparse.values.buffer_view))?;
            let start = target as usize * comps;
            if let Some(slot) = out.get_mut(start..start + comps) {
                decode(vb, slot);
            }
        }
        Ok(())
    }

    /// Loads the buffer behind buffer view `view`.
    fn ensure_view(&mut self, view: usize) -> Result<()> {
        let doc = self.doc;
        let v = doc
            .buffer_views
            .get(view)
            .ok_or_else(|| Error::invalid(format!("glTF buffer view {view} does not exist")))?;
        self.ensure_buffer(v.buffer)
    }

    /// The bytes of buffer view `view` (its buffer already loaded) and its byteStride.
    fn view(&self, view: usize) -> Result<(&[u8], Option<u64>)> {
        let v = self
            .doc
            .buffer_views
            .get(view)
            .ok_or_else(|| Error::invalid(format!("glTF buffer view {view} does not exist")))?;
        let buffer = self
            .loaded
            .get(v.buffer)
            .and_then(|b| b.as_deref())
            .unwrap_or_default();
        let bytes = slice_at(buffer, v.byte_offset, v.byte_length).ok_or_else(|| {
            Error::invalid(format!(
                "glTF buffer view {view} reads past the end of buffer {}",
                v.buffer
            ))
        })?;
        Ok((bytes, v.byte_stride))
    }

    /// Fetches buffer `i` once, cut to its declared byteLength (GLB chunks may carry padding).
    fn ensure_buffer(&mut self, i: usize) -> Result<()> {
        let missing = || Error::invalid(format!("glTF buffer {i} does not exist"));
        let decl = self.doc.buffers.get(i).ok_or_else(missing)?;
        if self.loaded.get(i).ok_or_else(missing)?.is_some() {
            return Ok(());
        }
        let data: Cow<[u8]> = match &decl.uri {
            None => match self.bin {
                Some(bin) if i == 0 => Cow::Borrowed(bin),
                _ => {
                    return Err(Error::invalid(format!(
                        "glTF buffer {i} has no uri and the file has no GLB binary chunk"
                    )))
                }
            },
            Some(u) if u.starts_with("data:") => {
                Cow::Owned(uri::decode_data_uri(u).ok_or_else(|| {
                    Error::format(format!("glTF buffer {i} has a malformed data: URI"))
                })?)
            }
            Some(u) => {
                let name = uri::percent_decode(u);
                Cow::Owned((self.resolver)(&name).ok_or_else(|| {
                    Error::unsupported(format!(
                        "glTF buffer {i} is in the external file \"{name}\", which was not provided \
                         (open the .glb, or give the .bin together with the .gltf)"
                    ))
                })?)
            }
        };
        let declared = decl.byte_length;
        let data = match data {
            Cow::Borrowed(b) => Cow::Borrowed(slice_at(b, 0, declared).unwrap_or(b)),
            Cow::Owned(mut b) => {
                if let Ok(n) = usize::try_from(declared) {
                    b.truncate(n);
                }
                Cow::Owned(b)
            }
        };
        if (data.len() as u64) < declared {
            return Err(Error::invalid(format!(
                "glTF buffer {i} has {} bytes but declares byteLength {declared}",
                data.len()
            )));
        }
        if let Some(slot) = self.loaded.get_mut(i) {
            *slot = Some(data);
        }
        Ok(())
    }
}

/// `len` bytes at `offset`, or None if they are not all inside `bytes`.
fn slice_at(bytes: &[u8], offset: u64, len: u64) -> Option<&[u8]> {
    let start = usize::try_from(offset).ok()?;
    let end = start.checked_add(usize::try_from(len).ok()?)?;
    bytes.get(start..end)
}

/// Bytes from the view start to the end of the last element, or None on overflow.
fn span(offset: u64, count: u64, stride: u64, elem: u64) -> Option<u64> {
    if count == 0 {
        return Some(offset);
    }
    offset
        .checked_add((count - 1).checked_mul(stride)?)?
        .checked_add(elem)
}
