//! Asking for memory a crossing ahead. On a large mesh each read of a face, its
//! corners and its edges is a cache miss, and each step can only start its reads
//! once the step before found which face comes next: the walk spent most of its
//! time waiting. A prefetch starts a read and waits for nothing.

/// Starts bringing `record` into cache; changes nothing else. Where the target has no
/// prefetch instruction (WASM), nothing: the caller reads instead (see `FaceView::warm`).
#[inline(always)]
pub(super) fn prefetch<T>(record: Option<&T>) {
    #[cfg(target_arch = "x86_64")]
    if let Some(record) = record {
        // SAFETY: `_mm_prefetch` is a hint: it loads nothing into the program, never
        // faults, and only needs SSE, which every x86_64 has.
        unsafe {
            core::arch::x86_64::_mm_prefetch::<{ core::arch::x86_64::_MM_HINT_T0 }>(
                (record as *const T).cast::<i8>(),
            )
        };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = record;
}

/// Whether `prefetch` does anything on this target.
pub(super) const PREFETCHES: bool = cfg!(target_arch = "x86_64");
