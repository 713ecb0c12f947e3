//! bloodstream core: bytes → surface → walk → track.
//!
//! One module per concept; `bindings` is the only place that knows about wasm-bindgen.

// Input never panics: no unwrap, expect or unchecked indexing outside tests.
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing,
        clippy::unreachable,
        clippy::todo,
        clippy::unimplemented
    )
)]

pub mod basin;
pub mod bindings;
pub mod error;
pub mod film;
pub mod flow;
pub mod load;
pub mod options;
mod parallel;
pub mod speed;
pub mod stream;
pub mod surface;
#[cfg(test)]
mod test_numbers;
pub mod traces;
pub mod units;
pub mod walk;

pub use error::{Error, Result};
