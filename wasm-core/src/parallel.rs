//! Work beside the build's own: natively on a second thread (these machines have
//! two cores or more), in WASM in turn on the one thread a module has (unless its
//! page is cross-origin isolated). Values are the same either way: the work
//! beside shares nothing mutable with the rest.

use std::marker::PhantomData;

/// Items (points, faces) below which work is not worth a thread: starting one
/// costs tens of microseconds.
const WORTH_A_THREAD: usize = 1 << 15;

/// Is work on `items` worth a second thread? Never in WASM, which has one.
pub(crate) fn worth_a_thread(items: usize) -> bool {
    !cfg!(target_arch = "wasm32") && items >= WORTH_A_THREAD
}

/// Runs `work` beside `body`, which gets its value from `Beside::join`.
/// Natively, where `worth` it, `work` starts on a scoped thread at once; else
/// (in WASM, or if no thread can be started) it runs at the `join`, if any.
pub(crate) fn beside<A: Send, R>(
    worth: bool,
    work: impl Fn() -> A + Sync,
    body: impl FnOnce(Beside<'_, '_, A>) -> R,
) -> R {
    #[cfg(not(target_arch = "wasm32"))]
    {
        std::thread::scope(|scope| {
            let start = || {
                let builder = std::thread::Builder::new().name("bloodstream-build".into());
                builder.spawn_scoped(scope, &work).ok()
            };
            let thread = if worth { start() } else { None };
            body(Beside {
                thread,
                work: &work,
                scope: PhantomData,
            })
        })
    }
    #[cfg(target_arch = "wasm32")]
    let _ = worth;
    #[cfg(target_arch = "wasm32")]
    body(Beside {
        work: &work,
        scope: PhantomData,
    })
}

/// `(first(), second())`, natively (where `worth` it) `first` beside `second`.
#[cfg(not(target_arch = "wasm32"))]
pub(crate) fn both<A: Send, B>(
    worth: bool,
    first: impl Fn() -> A + Sync,
    second: impl FnOnce() -> B,
) -> (A, B) {
    beside(worth, first, |first| {
        let b = second();
        (first.join(), b)
    })
}

/// `(first(), second())`, in that order: the first's scratch is freed before the
/// second's grows WASM memory (which never shrinks).
#[cfg(target_arch = "wasm32")]
pub(crate) fn both<A, B>(_: bool, first: impl Fn() -> A, second: impl FnOnce() -> B) -> (A, B) {
    let a = first();
    (a, second())
}

/// The value of work started by `beside`.
pub(crate) struct Beside<'scope, 'work, A> {
    #[cfg(not(target_arch = "wasm32"))]
    thread: Option<std::thread::ScopedJoinHandle<'scope, A>>,
    work: &'work (dyn Fn() -> A + Sync),
    scope: PhantomData<&'scope ()>,
}

impl<A> Beside<'_, '_, A> {
    /// Waits for the work (or does it now) and gives its value.
    pub(crate) fn join(self) -> A {
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(thread) = self.thread {
            return thread
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        }
        (self.work)()
    }
}

/// An empty vector with room for `len` items, every page of it written once:
/// natively a fresh page costs a fault of some microseconds at first touch (on
/// this kind of VM), which a thread beside the build can pay in advance.
/// In WASM, where nothing runs beside, only the room.
pub(crate) fn touched<T: Clone>(len: usize, filler: T) -> Vec<T> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        let mut items = Vec::with_capacity(len);
        items.resize(len, filler);
        std::hint::black_box(&mut items).clear();
        items
    }
    #[cfg(target_arch = "wasm32")]
    {
        let _ = filler;
        Vec::with_capacity(len)
    }
}
