//! Surface: welding, degenerate faces, adjacency counts, normals, closest point.

#[path = "../common/mod.rs"]
mod common;
mod points;
mod topology;
mod weld;

use bloodstream_core::error::ErrorKind;
use bloodstream_core::load::{LoadStats, TriangleSoup};
use bloodstream_core::surface::{Surface, SurfaceOptions, SurfacePoint, NO_FACE};
use common::{soup, surface, Rng};
use glam::DVec3;

pub fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

/// The unit square in the xz plane, two triangles sharing the diagonal 0–2.
pub fn unit_square() -> Surface {
    let positions = [
        v(0.0, 0.0, 0.0),
        v(1.0, 0.0, 0.0),
        v(1.0, 0.0, 1.0),
        v(0.0, 0.0, 1.0),
    ];
    surface(&soup(&positions, &[[0, 1, 2], [0, 2, 3]]))
}
