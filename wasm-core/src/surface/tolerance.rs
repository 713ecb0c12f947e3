//! Every numerical tolerance of the surface and the walk, in one place.
//!
//! Lengths are relative to the model size (`Surface::scale`, the bounding-box
//! diagonal); angles are sines; barycentric tolerances are fractions of a face.

/// A triangle is dropped as degenerate when |e1 × e2| ≤ this × (longest edge)²,
/// i.e. its smallest angle has a sine below ~1e-10: numerically a line.
pub const DEGENERATE_SINE: f64 = 1e-10;

/// A barycentric coordinate this close to 0 puts the point on the edge (two of
/// them: on the vertex). Also the edge parameter `t` within this of 0 or 1.
pub const SNAP_BARY: f64 = 1e-9;

/// A face (or edge) is horizontal when the sine of its dip is at most this.
pub const FLAT_SLOPE: f64 = 1e-9;

/// A direction points into a face only when the sine of its angle with the
/// edge/wedge side exceeds this; within it, it runs along the side.
pub const DIRECTION_SINE: f64 = 1e-9;

/// Every emitted move lowers the droplet by more than this × scale.
pub const MIN_DROP: f64 = 1e-12;

/// Moves too small to lower the droplet ("hops", e.g. around a vertex) are merged
/// into the next real move; this many in a row, or this much hop length × scale,
/// means the droplet is not going anywhere: the walk stops as flat.
pub const MAX_HOPS: u32 = 32;
pub const MAX_HOP_LENGTH: f64 = 1e-9;

/// Slope k of a vertical face or edge (tan 90°): a finite cap, so every track
/// value stays JSON-serialisable. The speed law saturates long before this.
pub const SLOPE_CAP: f64 = 1e6;
