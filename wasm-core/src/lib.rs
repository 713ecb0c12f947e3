//! bloodstream core: bytes → surface → walk → track.
//!
//! One module per concept; `bindings` is the only place that knows about wasm-bindgen.

pub mod bindings;
pub mod error;
pub mod load;
pub mod options;
pub mod speed;
pub mod stream;
pub mod surface;
pub mod walk;

pub use error::{Error, Result};
