//! Phase timers for profiling the build (the `profile` feature, native only):
//! each `lap` prints the time since the previous one to stderr. Without the
//! feature they compile to nothing.

#[cfg(feature = "profile")]
pub(crate) struct Laps(std::time::Instant);

#[cfg(feature = "profile")]
impl Laps {
    pub(crate) fn start() -> Self {
        Self(std::time::Instant::now())
    }
    pub(crate) fn lap(&mut self, phase: &str) {
        eprintln!(
            "phase {phase}: {:.1} ms",
            self.0.elapsed().as_secs_f64() * 1e3
        );
        self.0 = std::time::Instant::now();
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
