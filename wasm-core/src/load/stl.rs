//! STL reader on stl_io: binary (80-byte header, u32 count, 50 bytes a facet) and ASCII.
//!
//! Which of the two a file is, is decided in `detect_format` by the binary size
//! rule, not by stl_io: it takes any file whose first line starts "solid " for
//! ASCII, and real binary headers often do.

use super::{LoadStats, TriangleSoup};
use crate::error::{Error, Result};
use glam::DVec3;
use std::borrow::Cow;
use std::io::{self, Cursor};
use stl_io::{Triangle, TriangleIterator};

const HEADER: u64 = 84;
const FACET: u64 = 50;

/// The size a binary STL with this header's triangle count must have.
pub(super) fn binary_size(bytes: &[u8]) -> Option<u64> {
    let count: [u8; 4] = bytes.get(80..84)?.try_into().ok()?;
    Some(HEADER + FACET * u64::from(u32::from_le_bytes(count)))
}

/// Binary STL as common readers take it: the exact size its count promises, or
/// more (trailing bytes are ignored), or a count of 0 with whole facets after the
/// header (some exporters never fill the count in). Never a text file.
pub(super) fn is_binary(bytes: &[u8]) -> bool {
    binary_facets(bytes).is_some()
}

/// How many facets a binary STL holds, by the rules of `is_binary`.
fn binary_facets(bytes: &[u8]) -> Option<u64> {
    let declared = (binary_size(bytes)? - HEADER) / FACET;
    let len = bytes.len() as u64;
    if HEADER + FACET * declared == len {
        return Some(declared);
    }
    if super::is_text(bytes) {
        return None;
    }
    let whole = (len - HEADER) / FACET;
    match declared {
        0 if whole > 0 && (len - HEADER).is_multiple_of(FACET) => Some(whole),
        n if n > 0 && n <= whole => Some(n),
        _ => None,
    }
}

/// The binary file as stl_io reads it: cut to its facets, the count filled in,
/// and a header it cannot mistake for ASCII ("solid ...").
fn normalized_binary(bytes: &[u8], facets: u64) -> Cow<'_, [u8]> {
    let end = (HEADER + FACET * facets) as usize;
    let body = bytes.get(..end).unwrap_or(bytes);
    let count_ok = binary_size(body) == Some(body.len() as u64);
    if count_ok && !body.starts_with(b"solid") {
        return Cow::Borrowed(body);
    }
    let mut copy = body.to_vec();
    if let Some(first) = copy.first_mut() {
        *first = 0;
    }
    if let Some(count) = copy.get_mut(80..84) {
        count.copy_from_slice(&(facets as u32).to_le_bytes());
    }
    Cow::Owned(copy)
}

pub(super) fn load(bytes: &[u8]) -> Result<TriangleSoup> {
    let mut soup = TriangleSoup {
        stats: LoadStats {
            primitives: 1,
            skipped_primitives: 0,
        },
        ..TriangleSoup::default()
    };
    if let Some(facets) = binary_facets(bytes) {
        append(&mut soup, &normalized_binary(bytes, facets), "binary STL")?;
    } else {
        for solid in solids_for_stl_io(bytes) {
            append(&mut soup, &solid, "ASCII STL")?;
        }
    }
    Ok(soup)
}

/// Reads one STL with stl_io, which shares bit-identical corners (real welding
/// happens later), and appends its triangles.
fn append(soup: &mut TriangleSoup, bytes: &[u8], kind: &str) -> Result<()> {
    let before = soup.triangles.len();
    let mut cursor = Cursor::new(bytes);
    let reader = stl_io::create_stl_reader(&mut cursor);
    let mut facets = Counted {
        inner: reader.map_err(|e| stl_error(kind, before, e))?,
        read: 0,
    };
    let mesh = facets.as_indexed_triangles();
    let mesh = mesh.map_err(|e| stl_error(kind, before + facets.read, e))?;
    let base = soup.positions.len() as u32;
    soup.positions.extend(
        mesh.vertices
            .iter()
            .map(|v| DVec3::from(v.0.map(f64::from))),
    );
    let corners = mesh.vertices.iter().map(|v| &v.0[..]);
    soup.stored_precision = soup
        .stored_precision
        .max(super::stored_precision(corners, 1.0));
    // Fewer than 2^32 vertices: every one took at least 12 bytes of the file.
    let tris = mesh
        .faces
        .iter()
        .map(|f| f.vertices.map(|i| base + i as u32));
    soup.triangles.extend(tris);
    Ok(())
}

/// The solids of an ASCII STL, each as stl_io reads them. stl_io wants lower-case
/// keywords and a first line starting exactly "solid ", and stops at the first
/// "endsolid"; real files also have upper case, indentation, a bare "solid" and
/// several solids. (`detect_format` saw "solid" first, after any BOM and blanks.)
fn solids_for_stl_io(bytes: &[u8]) -> Vec<Vec<u8>> {
    let mut solids: Vec<Vec<u8>> = Vec::new();
    let text = super::skip_bom_and_space(bytes);
    for line in text.split_inclusive(|&b| b == b'\n') {
        let line = line.trim_ascii_start();
        let rest = match line.get(..5) {
            Some(head) if head.eq_ignore_ascii_case(b"solid") => {
                solids.push(b"solid ".to_vec());
                line.get(5..).unwrap_or_default()
            }
            _ => line,
        };
        if let Some(solid) = solids.last_mut() {
            solid.extend(rest.iter().map(u8::to_ascii_lowercase));
        }
    }
    solids
}

/// stl_io's messages say what it expected, not where; the facet number says where.
fn stl_error(kind: &str, facets_read: usize, e: io::Error) -> Error {
    let at = facets_read + 1;
    if e.kind() == io::ErrorKind::UnexpectedEof {
        Error::format(format!(
            "{kind} ends inside facet {at} (is the file truncated?): {e}"
        ))
    } else {
        Error::format(format!("{kind} facet {at}: {e}"))
    }
}

/// stl_io's facet iterator, counting facets read so an error can say where it is.
struct Counted<'a> {
    inner: Box<dyn TriangleIterator<Item = io::Result<Triangle>> + 'a>,
    read: usize,
}

impl Iterator for Counted<'_> {
    type Item = io::Result<Triangle>;

    fn next(&mut self) -> Option<Self::Item> {
        let next = self.inner.next();
        self.read += usize::from(matches!(next, Some(Ok(_))));
        next
    }
}

impl TriangleIterator for Counted<'_> {}
