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
