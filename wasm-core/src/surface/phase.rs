//! Phase timers for profiling the build (the `profile` feature): each `lap` prints
//! the time since the previous one (stderr natively, the console in WASM, timed by
//! `performance.now`). Without the feature they compile to nothing.

#[cfg(all(feature = "profile", not(target_arch = "wasm32")))]
pub(crate) struct Laps(std::time::Instant, f64, u64);

/// Minor page faults of this process so far (Linux; 0 where unknown): on this VM a
/// first touch of a fresh page costs 1.5-2.8 µs, a third of a native cold load.
#[cfg(all(feature = "profile", not(target_arch = "wasm32")))]
fn minor_faults() -> u64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // After the command's closing parenthesis: the state is field 3, minflt field 10.
    let fields = stat.rsplit_once(')').map_or("", |(_, rest)| rest);
    fields
        .split_whitespace()
        .nth(7)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0)
}

/// Seconds this thread has run on a CPU (Linux), so that other processes'
/// time on a shared machine does not count; 0 where unknown.
#[cfg(all(feature = "profile", not(target_arch = "wasm32")))]
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/thread-self/schedstat").unwrap_or_default();
    let ns: f64 = stat
        .split_whitespace()
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.0);
    ns * 1e-9
}

#[cfg(all(feature = "profile", not(target_arch = "wasm32")))]
impl Laps {
    pub(crate) fn start() -> Self {
        Self(std::time::Instant::now(), cpu_seconds(), minor_faults())
    }
    pub(crate) fn lap(&mut self, phase: &str) {
        let (cpu, faults) = (cpu_seconds(), minor_faults());
        eprintln!(
            "phase {phase}: {:.1} ms (cpu {:.1}, {} page faults)",
            self.0.elapsed().as_secs_f64() * 1e3,
            (cpu - self.1) * 1e3,
            faults.saturating_sub(self.2)
        );
        *self = Self(std::time::Instant::now(), cpu, faults);
    }
}

#[cfg(all(feature = "profile", target_arch = "wasm32"))]
mod js {
    use wasm_bindgen::prelude::*;
    #[wasm_bindgen]
    extern "C" {
        #[wasm_bindgen(js_namespace = performance)]
        pub fn now() -> f64;
        #[wasm_bindgen(js_namespace = console)]
        pub fn log(line: &str);
    }
}

#[cfg(all(feature = "profile", target_arch = "wasm32"))]
pub(crate) struct Laps(f64);

#[cfg(all(feature = "profile", target_arch = "wasm32"))]
impl Laps {
    pub(crate) fn start() -> Self {
        Self(js::now())
    }
    pub(crate) fn lap(&mut self, phase: &str) {
        let now = js::now();
        let mib = core::arch::wasm32::memory_size(0) as f64 / 16.0;
        js::log(&format!(
            "phase {phase}: {:.1} ms ({mib:.0} MiB)",
            now - self.0
        ));
        self.0 = js::now();
    }
}

#[cfg(not(feature = "profile"))]
pub(crate) struct Laps;

#[cfg(not(feature = "profile"))]
impl Laps {
    pub(crate) fn start() -> Self {
        Self
    }
    pub(crate) fn lap(&mut self, _phase: &str) {}
}
