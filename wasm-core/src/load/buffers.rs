//! glTF buffers, fetched only when an accessor needs them: the GLB BIN chunk,
//! a `data:` URI, or an external file through the resolver. (gltf's own
//! loader for these sits behind its `import` feature, which reads files and
//! decodes images, so it is not used.)

use super::uri;
use super::{BufferRequest, Resolver};
use crate::error::{Error, Result};
use gltf::buffer::Source;
use std::borrow::Cow;

/// The document's buffers; `loaded[i]` is filled on first use.
pub(super) struct Buffers<'a> {
    pub doc: &'a gltf::Document,
    bin: Option<&'a [u8]>,
    resolver: Resolver<'a>,
    loaded: Vec<Option<Cow<'a, [u8]>>>,
}

impl<'a> Buffers<'a> {
    pub fn new(doc: &'a gltf::Document, bin: Option<&'a [u8]>, resolver: Resolver<'a>) -> Self {
        let loaded = doc.buffers().map(|_| None).collect();
        Self {
            doc,
            bin,
            resolver,
            loaded,
        }
    }

    /// Bytes of a loaded buffer, as gltf's reader asks for them.
    pub fn data(&self, buffer: gltf::Buffer) -> Option<&[u8]> {
        self.loaded.get(buffer.index())?.as_deref()
    }

    /// Bytes of buffer `i`; empty if it is not loaded.
    pub fn bytes(&self, i: usize) -> &[u8] {
        self.loaded
            .get(i)
            .and_then(|b| b.as_deref())
            .unwrap_or_default()
    }

    /// Fetches buffer `i` once, cut to its declared byteLength (GLB chunks may carry
    /// padding), and returns its length.
    pub fn ensure(&mut self, i: usize) -> Result<usize> {
        let missing = || Error::invalid(format!("glTF buffer {i} does not exist"));
        let decl = self.doc.buffers().nth(i).ok_or_else(missing)?;
        if let Some(data) = self.loaded.get(i).ok_or_else(missing)? {
            return Ok(data.len());
        }
        // Read from the JSON, not `decl.length()`, which truncates on 32-bit targets.
        let declared = self
            .doc
            .as_json()
            .buffers
            .get(i)
            .ok_or_else(missing)?
            .byte_length
            .0;
        let data: Cow<[u8]> = match decl.source() {
            Source::Bin => match self.bin {
                Some(bin) if i == 0 => Cow::Borrowed(bin),
                _ => {
                    return Err(Error::invalid(format!(
                        "glTF buffer {i} has no uri and the file has no GLB binary chunk"
                    )))
                }
            },
            Source::Uri(u) if u.starts_with("data:") => {
                Cow::Owned(uri::decode_data_uri(u).ok_or_else(|| {
                    Error::format(format!("glTF buffer {i} has a malformed data: URI"))
                })?)
            }
            Source::Uri(u) => Cow::Owned(self.external(i, u, declared)?),
        };
        if (data.len() as u64) < declared {
            return Err(Error::invalid(format!(
                "glTF buffer {i} has {} bytes but declares byteLength {declared}",
                data.len()
            )));
        }
        let data = match data {
            Cow::Borrowed(b) => Cow::Borrowed(b.get(..declared as usize).unwrap_or(b)),
            Cow::Owned(mut b) => {
                b.truncate(declared as usize);
                Cow::Owned(b)
            }
        };
        let len = data.len();
        if let Some(slot) = self.loaded.get_mut(i) {
            *slot = Some(data);
        }
        Ok(len)
    }

    /// An external file, asked of the resolver only once its URI is known to
    /// name a file inside the model's folder.
    fn external(&self, i: usize, uri: &str, declared: u64) -> Result<Vec<u8>> {
        let path = uri::external_path(uri).map_err(|why| {
            Error::invalid(format!(
                "glTF buffer {i} has the URI \"{uri}\", which is not read: {why}"
            ))
        })?;
        let request = BufferRequest {
            path: &path,
            byte_length: declared,
        };
        match (self.resolver)(request) {
            Ok(Some(bytes)) => Ok(bytes),
            Ok(None) => Err(Error::unsupported(format!(
                "glTF buffer {i} is in the external file \"{path}\", which was not provided \
                 (open the .glb, or give the .bin together with the .gltf)"
            ))),
            Err(cause) => Err(Error::unsupported(format!(
                "glTF buffer {i}: the external file \"{path}\" could not be read: {cause}"
            ))),
        }
    }
}
