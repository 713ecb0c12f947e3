//! Long loops of the build, run as many short calls.
//!
//! V8 compiles WASM twice: a quick baseline first, optimized code in the
//! background for the functions that run hot, used from their *next call* on
//! (there is no on-stack replacement for WASM). A phase that is one long loop in
//! one call therefore runs entirely in baseline code on a cold load. Cut into
//! calls of a separate, never-inlined function, its later chunks run optimized.

use std::ops::Range;

const CHUNK: usize = 1 << 14;

/// Calls `body` on consecutive ranges covering `0..len`, in order.
pub(crate) fn chunked(len: usize, mut body: impl FnMut(Range<usize>)) {
    let mut start = 0;
    while start < len {
        let end = (start + CHUNK).min(len);
        run(&mut body, start..end);
        start = end;
    }
}

/// `iter.collect()`, the items taken in chunks (sized by the iterator's upper bound).
pub(crate) fn gathered<T>(mut iter: impl Iterator<Item = T>) -> Vec<T> {
    let (lower, upper) = iter.size_hint();
    let len = upper.unwrap_or(lower);
    let mut out = Vec::with_capacity(len);
    chunked(len, |range| out.extend(iter.by_ref().take(range.len())));
    out.extend(iter);
    out
}

/// Each count replaced by the running total up to and including it (a row's
/// counts at `[row + 1]` become its end offset); returns the total.
pub(crate) fn running_totals(counts: &mut [u32]) -> u32 {
    let mut total = 0u32;
    chunked(counts.len(), |range| {
        for c in counts.get_mut(range).unwrap_or_default() {
            total = total.wrapping_add(*c);
            *c = total;
        }
    });
    total
}

/// `chunked` for a body that can fail: stops at the first error and returns it.
pub(crate) fn try_chunked<E>(
    len: usize,
    mut body: impl FnMut(Range<usize>) -> Result<(), E>,
) -> Result<(), E> {
    let mut start = 0;
    while start < len {
        let end = (start + CHUNK).min(len);
        try_run(&mut body, start..end)?;
        start = end;
    }
    Ok(())
}

#[inline(never)]
fn try_run<E, F: FnMut(Range<usize>) -> Result<(), E>>(
    body: &mut F,
    range: Range<usize>,
) -> Result<(), E> {
    body(range)
}

#[inline(never)]
fn run<F: FnMut(Range<usize>)>(body: &mut F, range: Range<usize>) {
    body(range)
}

/// The index and value of the first item of `items` that `bad` picks, looked for in chunks.
pub(crate) fn first_bad<T: Copy>(items: &[T], bad: impl Fn(T) -> bool) -> Option<(usize, T)> {
    let mut found = None;
    let _ = try_chunked(items.len(), |range| {
        let first = range.start;
        let part = items.get(range).unwrap_or_default().iter().copied();
        found = part
            .enumerate()
            .find(|&(_, t)| bad(t))
            .map(|(i, t)| (first + i, t));
        found.map_or(Ok(()), |_| Err(()))
    });
    found
}
