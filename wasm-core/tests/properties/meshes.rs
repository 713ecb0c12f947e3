//! Random meshes, gravities and starts, as small specs (what proptest shrinks
//! and prints) that build deterministic flat arrays.

use bloodstream_core::load::from_arrays;
use bloodstream_core::surface::{Surface, SurfaceOptions, SurfacePoint};
use glam::DVec3;
use proptest::prelude::*;
use std::collections::HashMap;

/// Deterministic noise (SplitMix64): a spec's seed gives the same mesh every time.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [-1, 1).
    pub fn signed(&mut self) -> f64 {
        2.0 * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }
}

/// A height field z = f(x, y) over the unit square: tilt, bumps, noise, terraces.
#[derive(Debug, Clone)]
pub struct Grid {
    pub n: u32,
    pub seed: u64,
    pub tilt: [f64; 2],
    pub bumps: f64,
    pub noise: f64,
    /// Interior points moved by up to this fraction of a cell in x and y.
    pub jitter: f64,
    /// Heights rounded to this many levels: many exactly flat faces.
    pub terraces: Option<u32>,
}

/// A subdivided icosahedron with radial noise, stretched; `open` cuts a cap off.
#[derive(Debug, Clone)]
pub struct Blob {
    pub level: u32,
    pub seed: u64,
    pub noise: f64,
    pub stretch: [f64; 3],
    pub open: bool,
}

#[derive(Debug, Clone)]
pub enum Shape {
    Grid(Grid),
    Blob(Blob),
    /// Random points (some repeated or a hair apart) and random triangles.
    Soup {
        points: u32,
        triangles: u32,
        seed: u64,
    },
}

/// A defect added to a mesh; the `u32` picks the triangle it is applied to.
#[derive(Debug, Clone, Copy)]
pub enum Flaw {
    /// An extra triangle with a repeated index.
    ZeroArea(u32),
    /// An extra triangle over one edge and its midpoint.
    Collinear(u32),
    /// One corner moved to a copy of its vertex (welding merges it back).
    DuplicateVertex(u32),
    /// One corner moved to a copy 10^-k (relative) away: welded or a tiny crack.
    NearDuplicate(u32, i32),
    /// A triangle split in three, one of them of height 10^-k × its base.
    Sliver(u32, i32),
    /// One vertex moved to within 10^-k of a neighbour: needles around it.
    Squeeze(u32, i32),
    /// The same triangle again, with the other winding.
    DuplicateTriangle(u32),
    /// Winding reversed.
    Flip(u32),
    /// A third face on an edge: non-manifold.
    Fin(u32),
    /// A triangle split at an edge midpoint its neighbour does not share.
    TJunction(u32),
}

/// A mesh: a shape, its flaws, and where it sits (size `scale`, shifted by `offset` × scale).
#[derive(Debug, Clone)]
pub struct MeshSpec {
    pub shape: Shape,
    pub flaws: Vec<Flaw>,
    pub scale: f64,
    pub offset: [f64; 3],
}

/// What `from_arrays` takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    pub positions: Vec<f32>,
    pub indices: Vec<u32>,
}

impl Mesh {
    /// `None` when the crate refuses the mesh (e.g. every triangle degenerate).
    pub fn surface(&self) -> Option<Surface> {
        let soup = from_arrays(&self.positions, &self.indices).ok()?;
        Surface::new(&soup, &SurfaceOptions::default()).ok()
    }
}

/// Working form, in f64 before placing.
struct Parts {
    points: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
}

impl MeshSpec {
    pub fn mesh(&self) -> Mesh {
        let mut parts = match &self.shape {
            Shape::Grid(g) => grid(g),
            Shape::Blob(b) => blob(b),
            Shape::Soup {
                points,
                triangles,
                seed,
            } => soup(*points, *triangles, *seed),
        };
        for flaw in &self.flaws {
            apply(&mut parts, *flaw);
        }
        let offset = DVec3::from_array(self.offset);
        Mesh {
            positions: parts
                .points
                .iter()
                .flat_map(|p| ((*p + offset) * self.scale).as_vec3().to_array())
                .collect(),
            indices: parts.triangles.iter().flatten().copied().collect(),
        }
    }
}

fn grid(g: &Grid) -> Parts {
    let mut rng = Rng(g.seed);
    let n = g.n.max(1);
    let cell = 1.0 / n as f64;
    let mut points = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (mut x, mut y) = (i as f64 * cell, j as f64 * cell);
            if i > 0 && i < n && j > 0 && j < n {
                x += g.jitter * cell * rng.signed();
                y += g.jitter * cell * rng.signed();
            }
            let mut z = g.tilt[0] * x
                + g.tilt[1] * y
                + g.bumps * (7.0 * x).sin() * (5.0 * y + 1.0).cos()
                + g.noise * rng.signed();
            if let Some(levels) = g.terraces {
                z = (z * levels as f64).round() / levels as f64;
            }
            points.push(DVec3::new(x, y, z));
        }
    }
    let id = |i: u32, j: u32| j * (n + 1) + i;
    let mut triangles = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if rng.next_u64() & 1 == 0 {
                triangles.extend([[a, b, c], [a, c, d]]);
            } else {
                triangles.extend([[a, b, d], [b, c, d]]);
            }
        }
    }
    Parts { points, triangles }
}

fn blob(b: &Blob) -> Parts {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut points: Vec<DVec3> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .map(|p| DVec3::from_array(p).normalize())
    .to_vec();
    let mut triangles: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..b.level {
        let mut middle = HashMap::new();
        let mut mid = |a: u32, c: u32, points: &mut Vec<DVec3>| -> u32 {
            *middle.entry((a.min(c), a.max(c))).or_insert_with(|| {
                points.push(((points[a as usize] + points[c as usize]) / 2.0).normalize());
                points.len() as u32 - 1
            })
        };
        let mut finer = Vec::with_capacity(triangles.len() * 4);
        for [a, c, d] in triangles {
            let (ac, cd, da) = (
                mid(a, c, &mut points),
                mid(c, d, &mut points),
                mid(d, a, &mut points),
            );
            finer.extend([[a, ac, da], [c, cd, ac], [d, da, cd], [ac, cd, da]]);
        }
        triangles = finer;
    }
    let mut rng = Rng(b.seed);
    let stretch = DVec3::from_array(b.stretch);
    for p in points.iter_mut() {
        *p = *p * (1.0 + b.noise * rng.signed()) * stretch;
    }
    if b.open {
        let cut = 0.6 * stretch.y;
        triangles.retain(|t| t.iter().all(|&v| points[v as usize].y < cut));
        if triangles.is_empty() {
            triangles.push([0, 1, 2]);
        }
    }
    Parts { points, triangles }
}

fn soup(points: u32, triangles: u32, seed: u64) -> Parts {
    let mut rng = Rng(seed);
    let mut ps: Vec<DVec3> = (0..points.max(3))
        .map(|_| DVec3::new(rng.signed(), rng.signed(), rng.signed()))
        .collect();
    for k in 0..ps.len() / 3 {
        let p = ps[rng.below(ps.len())];
        let tiny = [0.0, 1e-9, 1e-6, 1e-4][k % 4];
        ps.push(p + DVec3::new(rng.signed(), rng.signed(), rng.signed()) * tiny);
    }
    let count = ps.len();
    let tris = (0..triangles.max(1))
        .map(|_| [0; 3].map(|_| rng.below(count) as u32))
        .collect();
    Parts {
        points: ps,
        triangles: tris,
    }
}

fn apply(parts: &mut Parts, flaw: Flaw) {
    let count = parts.triangles.len();
    if count == 0 {
        return;
    }
    let pick = |at: u32| at as usize % count;
    let new_point = |parts: &mut Parts, p: DVec3| -> u32 {
        parts.points.push(p);
        parts.points.len() as u32 - 1
    };
    let size = |parts: &Parts, t: [u32; 3]| {
        let [a, b, c] = t.map(|v| parts.points[v as usize]);
        a.distance(b)
            .max(b.distance(c))
            .max(c.distance(a))
            .max(1e-3)
    };
    match flaw {
        Flaw::ZeroArea(at) => {
            let [a, b, _] = parts.triangles[pick(at)];
            parts.triangles.push([a, a, b]);
        }
        Flaw::Collinear(at) => {
            let [a, b, _] = parts.triangles[pick(at)];
            let m = (parts.points[a as usize] + parts.points[b as usize]) / 2.0;
            let m = new_point(parts, m);
            parts.triangles.push([a, m, b]);
        }
        Flaw::DuplicateVertex(at) => {
            let i = pick(at);
            let v = parts.triangles[i][0];
            let copy = new_point(parts, parts.points[v as usize]);
            parts.triangles[i][0] = copy;
        }
        Flaw::NearDuplicate(at, k) => {
            let i = pick(at);
            let t = parts.triangles[i];
            let d = size(parts, t) * 10f64.powi(-k);
            let p = parts.points[t[1] as usize] + DVec3::new(d, -d, d) / 3f64.sqrt();
            parts.triangles[i][1] = new_point(parts, p);
        }
        Flaw::Sliver(at, k) => {
            let i = pick(at);
            let [a, b, c] = parts.triangles[i];
            let [pa, pb, pc] = [a, b, c].map(|v| parts.points[v as usize]);
            let base = (pa + pb) / 2.0;
            let m = new_point(parts, base + (pc - base) * 10f64.powi(-k));
            parts.triangles[i] = [a, m, c];
            parts.triangles.extend([[m, b, c], [a, b, m]]);
        }
        Flaw::Squeeze(at, k) => {
            let [a, b, _] = parts.triangles[pick(at)];
            let (pa, pb) = (parts.points[a as usize], parts.points[b as usize]);
            parts.points[a as usize] = pb + (pa - pb) * 10f64.powi(-k);
        }
        Flaw::DuplicateTriangle(at) => {
            let [a, b, c] = parts.triangles[pick(at)];
            parts.triangles.push([a, c, b]);
        }
        Flaw::Flip(at) => {
            let t = &mut parts.triangles[pick(at)];
            t.swap(1, 2);
        }
        Flaw::Fin(at) => {
            let t = parts.triangles[pick(at)];
            let [pa, pb, pc] = t.map(|v| parts.points[v as usize]);
            let normal = (pb - pa).cross(pc - pa).normalize_or_zero();
            let tip = (pa + pb) / 2.0 + normal * size(parts, t) + DVec3::new(0.01, 0.02, 0.03);
            let tip = new_point(parts, tip);
            parts.triangles.push([t[0], t[1], tip]);
        }
        Flaw::TJunction(at) => {
            let i = pick(at);
            let [a, b, c] = parts.triangles[i];
            let m = (parts.points[a as usize] + parts.points[b as usize]) / 2.0;
            let m = new_point(parts, m);
            parts.triangles[i] = [a, m, c];
            parts.triangles.push([m, b, c]);
        }
    }
}

// Strategies.

pub fn grid_shape() -> impl Strategy<Value = Shape> {
    (
        2u32..=30,
        any::<u64>(),
        prop_oneof![
            4 => [-2.0..2.0f64, -2.0..2.0f64],
            1 => Just([0.0, 0.0]),
            1 => (-2.0..2.0f64).prop_map(|t| [t, 0.0]),
        ],
        prop_oneof![Just(0.0), 0.0..0.4f64],
        prop_oneof![Just(0.0), 0.0..0.05f64],
        prop_oneof![Just(0.0), 0.0..0.4f64],
        prop::option::weighted(0.2, 2u32..8),
    )
        .prop_map(|(n, seed, tilt, bumps, noise, jitter, terraces)| {
            Shape::Grid(Grid {
                n,
                seed,
                tilt,
                bumps,
                noise,
                jitter,
                terraces,
            })
        })
}

pub fn blob_shape() -> impl Strategy<Value = Shape> {
    (
        0u32..=3,
        any::<u64>(),
        0.0..0.3f64,
        [0.3..2.0f64, 0.3..2.0f64, 0.3..2.0f64],
        prop::bool::weighted(0.2),
    )
        .prop_map(|(level, seed, noise, stretch, open)| {
            Shape::Blob(Blob {
                level,
                seed,
                noise,
                stretch,
                open,
            })
        })
}

pub fn soup_shape() -> impl Strategy<Value = Shape> {
    (4u32..40, 1u32..80, any::<u64>()).prop_map(|(points, triangles, seed)| Shape::Soup {
        points,
        triangles,
        seed,
    })
}

pub fn flaw() -> impl Strategy<Value = Flaw> {
    let at = any::<u32>;
    prop_oneof![
        at().prop_map(Flaw::ZeroArea),
        at().prop_map(Flaw::Collinear),
        at().prop_map(Flaw::DuplicateVertex),
        (at(), 4i32..10).prop_map(|(a, k)| Flaw::NearDuplicate(a, k)),
        (at(), 2i32..13).prop_map(|(a, k)| Flaw::Sliver(a, k)),
        (at(), 2i32..10).prop_map(|(a, k)| Flaw::Squeeze(a, k)),
        at().prop_map(Flaw::DuplicateTriangle),
        at().prop_map(Flaw::Flip),
        at().prop_map(Flaw::Fin),
        at().prop_map(Flaw::TJunction),
    ]
}

fn placement() -> impl Strategy<Value = (f64, [f64; 3])> {
    (
        prop_oneof![Just(1.0), (-3.0..3.0f64).prop_map(|e| 10f64.powf(e))],
        prop_oneof![Just([0.0; 3]), [-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64]],
    )
}

/// Well-formed meshes: grids and blobs, no flaws.
pub fn clean_mesh() -> impl Strategy<Value = MeshSpec> {
    (prop_oneof![grid_shape(), blob_shape()], placement()).prop_map(|(shape, (scale, offset))| {
        MeshSpec {
            shape,
            flaws: Vec::new(),
            scale,
            offset,
        }
    })
}

/// Grids and blobs with defects: zero-area, duplicate vertices, slivers, fins…
pub fn flawed_mesh() -> impl Strategy<Value = MeshSpec> {
    (
        prop_oneof![grid_shape(), blob_shape()],
        prop::collection::vec(flaw(), 1..8),
        placement(),
    )
        .prop_map(|(shape, flaws, (scale, offset))| MeshSpec {
            shape,
            flaws,
            scale,
            offset,
        })
}

pub fn soup_mesh() -> impl Strategy<Value = MeshSpec> {
    (soup_shape(), placement()).prop_map(|(shape, (scale, offset))| MeshSpec {
        shape,
        flaws: Vec::new(),
        scale,
        offset,
    })
}

/// Every kind of mesh.
pub fn any_mesh() -> impl Strategy<Value = MeshSpec> {
    prop_oneof![
        4 => clean_mesh(),
        4 => flawed_mesh(),
        1 => soup_mesh(),
    ]
}

/// A gravity direction, some of them resolved against the surface.
#[derive(Debug, Clone, Copy)]
pub enum GravitySpec {
    /// Any direction, of length 10^e.
    Random([f64; 3], f64),
    /// Exactly ±X, ±Y or ±Z.
    Axis(usize),
    /// An axis tilted by 10^-k.
    NearAxis(usize, [f64; 3], i32),
    /// In the plane of a face, tipped out of it by `tip` (0 or tiny): near-horizontal there.
    AlongFace { face: u32, angle: f64, tip: f64 },
}

const AXES: [DVec3; 6] = [
    DVec3::X,
    DVec3::NEG_X,
    DVec3::Y,
    DVec3::NEG_Y,
    DVec3::Z,
    DVec3::NEG_Z,
];

impl GravitySpec {
    /// Nonzero and finite.
    pub fn resolve(&self, surface: &Surface) -> DVec3 {
        match *self {
            GravitySpec::Random(d, e) => {
                let d = DVec3::from_array(d);
                let d = if d.length() < 1e-3 { DVec3::NEG_Y } else { d };
                d.normalize() * 10f64.powf(e)
            }
            GravitySpec::Axis(i) => AXES[i % 6],
            GravitySpec::NearAxis(i, d, k) => AXES[i % 6] + DVec3::from_array(d) * 10f64.powi(-k),
            GravitySpec::AlongFace { face, angle, tip } => {
                let n = surface.face_normal(face % surface.face_count().max(1));
                let n = n.try_normalize().unwrap_or(DVec3::Z);
                let (t1, t2) = n.any_orthonormal_pair();
                t1 * angle.cos() + t2 * angle.sin() + n * tip
            }
        }
    }
}

pub fn gravity() -> impl Strategy<Value = GravitySpec> {
    let unit = || [-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64];
    prop_oneof![
        3 => (unit(), -3.0..3.0f64).prop_map(|(d, e)| GravitySpec::Random(d, e)),
        1 => (unit(), prop_oneof![Just(-300.0), Just(300.0)])
            .prop_map(|(d, e)| GravitySpec::Random(d, e)),
        2 => (0usize..6).prop_map(GravitySpec::Axis),
        1 => (0usize..6, unit(), 3i32..15).prop_map(|(i, d, k)| GravitySpec::NearAxis(i, d, k)),
        2 => (
            any::<u32>(),
            0.0..std::f64::consts::TAU,
            prop_oneof![
                Just(0.0),
                (-12i32..-2, any::<bool>())
                    .prop_map(|(k, s)| if s { 1.0 } else { -1.0 } * 10f64.powi(k)),
            ],
        )
            .prop_map(|(face, angle, tip)| GravitySpec::AlongFace { face, angle, tip }),
    ]
}

/// Where a walk starts; ids are taken modulo the surface's counts.
#[derive(Debug, Clone, Copy)]
pub enum StartSpec {
    /// The surface point closest to a point of the (enlarged) bounding box.
    Near([f64; 3]),
    Vertex(u32),
    Edge(u32, f64),
    /// Raw barycentric coordinates (any sign): the walker clamps them.
    Face(u32, [f64; 3]),
    /// Not a point of the surface (id out of range, or NaN).
    Invalid(u8),
}

impl StartSpec {
    pub fn resolve(&self, surface: &Surface) -> SurfacePoint {
        let modulo = |i: u32, n: u32| i % n.max(1);
        match *self {
            StartSpec::Near(u) => {
                let bbox = surface.info().bbox;
                let (min, max) = (DVec3::from_array(bbox.min), DVec3::from_array(bbox.max));
                let u = DVec3::from_array(u) * 1.4 - 0.2;
                surface.closest_point(min + (max - min) * u)
            }
            StartSpec::Vertex(v) => SurfacePoint::Vertex(modulo(v, surface.vertex_count())),
            StartSpec::Edge(e, t) => SurfacePoint::Edge {
                edge: modulo(e, surface.edge_count()),
                t,
            },
            StartSpec::Face(f, bary) => SurfacePoint::Face {
                face: modulo(f, surface.face_count()),
                bary: DVec3::from_array(bary),
            },
            StartSpec::Invalid(k) => match k % 4 {
                0 => SurfacePoint::Vertex(u32::MAX),
                1 => SurfacePoint::Edge {
                    edge: surface.edge_count(),
                    t: 0.5,
                },
                2 => SurfacePoint::Face {
                    face: 0,
                    bary: DVec3::new(f64::NAN, 0.5, 0.5),
                },
                _ => SurfacePoint::Edge {
                    edge: 0,
                    t: f64::INFINITY,
                },
            },
        }
    }
}

/// Starts on the surface.
pub fn start() -> impl Strategy<Value = StartSpec> {
    let unit = || [0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64];
    prop_oneof![
        3 => unit().prop_map(StartSpec::Near),
        1 => any::<u32>().prop_map(StartSpec::Vertex),
        1 => (any::<u32>(), 0.0..=1.0f64).prop_map(|(e, t)| StartSpec::Edge(e, t)),
        1 => (any::<u32>(), [-0.5..1.5f64, -0.5..1.5f64, -0.5..1.5f64])
            .prop_map(|(f, b)| StartSpec::Face(f, b)),
    ]
}

/// Starts on the surface, and a few that are not.
pub fn any_start() -> impl Strategy<Value = StartSpec> {
    prop_oneof![6 => start(), 1 => any::<u8>().prop_map(StartSpec::Invalid)]
}
