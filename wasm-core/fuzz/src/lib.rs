//! Shared by the fuzz targets: the one place that calls the library's loading
//! API (so a change of its signature is fixed here once), mesh and number
//! generation from fuzz input, and the invariants every target checks.
//!
//! Any panic in a target is a finding: either the library panicked, or one of
//! the `assert!`s below saw an `Ok` result that breaks a documented promise.

use arbitrary::{Arbitrary, Result as AResult, Unstructured};
use bloodstream_core::load::{self, BufferRequest, LoadLimits, TriangleSoup};
use bloodstream_core::surface::{Surface, SurfaceOptions};
use bloodstream_core::units::{Unit, UnitChoice};
use glam::DVec3;

/// What a fuzz resolver answers for an external buffer: (decoded path, declared byteLength).
pub type FuzzResolver<'a> = &'a dyn Fn(&str, u64) -> Result<Option<Vec<u8>>, String>;

/// `load::load` with the library's default limits and a resolver in fuzz terms.
pub fn load_bytes(bytes: &[u8], resolver: FuzzResolver) -> bloodstream_core::Result<TriangleSoup> {
    let adapter = |request: BufferRequest| resolver(request.path, request.byte_length);
    load::load(bytes, &adapter, &LoadLimits::default())
}

/// `load_bytes` with no external files.
pub fn load_alone(bytes: &[u8]) -> bloodstream_core::Result<TriangleSoup> {
    load_bytes(bytes, &|_, _| Ok(None))
}

/// A loaded soup keeps the promises `load` documents: triangles exist, every
/// index is in range, every position is finite. Then it is welded (as the
/// bindings do next); that may refuse, but must not panic.
pub fn check_soup(soup: &TriangleSoup) {
    assert!(!soup.triangles.is_empty(), "Ok soup without triangles");
    let n = soup.positions.len();
    for t in &soup.triangles {
        for &v in t {
            assert!((v as usize) < n, "Ok soup with index {v} >= {n} vertices");
        }
    }
    for p in &soup.positions {
        assert!(p.is_finite(), "Ok soup with a non-finite position {p:?}");
    }
    // Only weld small soups: welding is linear-ish but a 4M-triangle soup is
    // a slow input, not a finding.
    if soup.triangles.len() <= 1 << 14 {
        if let Ok(surface) = Surface::new(soup, &SurfaceOptions::default()) {
            let _ = surface.closest_point(DVec3::ZERO);
        }
    }
}

/// Runs `load_alone` and checks what comes back.
pub fn load_and_check(bytes: &[u8]) {
    check_result(&load_alone(bytes));
}

/// Checks a load result; with `FUZZ_VERBOSE` set, says what it was (to see
/// what a seed or an artifact does: `FUZZ_VERBOSE=1 cargo fuzz run T FILE`).
pub fn check_result(result: &bloodstream_core::Result<TriangleSoup>) {
    if verbose() {
        match result {
            Ok(s) => eprintln!(
                "loaded: {} triangles, {} positions, {:?}",
                s.triangles.len(),
                s.positions.len(),
                s.stats
            ),
            Err(e) => eprintln!("refused: {:?}: {}", e.kind, e.message),
        }
    }
    if let Ok(soup) = result {
        check_soup(soup);
    }
}

/// `FUZZ_VERBOSE` is set (read once).
pub fn verbose() -> bool {
    static VERBOSE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *VERBOSE.get_or_init(|| std::env::var_os("FUZZ_VERBOSE").is_some())
}

// ---------- numbers ----------

const SPECIAL_F64: [f64; 20] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    1e-6,
    1e-12,
    1e-300,
    f64::MIN_POSITIVE,
    5e-324,
    1e6,
    1e30,
    1e300,
    f64::MAX,
    f64::MIN,
    f64::EPSILON,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
    f32::MAX as f64,
];

/// An f64 that is usually a small, meaningful number and sometimes an extreme
/// one (NaN, ±inf, subnormals, MAX) or any bit pattern.
#[derive(Debug, Clone, Copy)]
pub struct Num(pub f64);

impl<'a> Arbitrary<'a> for Num {
    fn arbitrary(u: &mut Unstructured<'a>) -> AResult<Self> {
        Ok(Num(match u.int_in_range(0u8..=3)? {
            0 | 1 => f64::from(i16::arbitrary(u)?) / 256.0,
            2 => SPECIAL_F64[u.choose_index(SPECIAL_F64.len())?],
            _ => f64::arbitrary(u)?,
        }))
    }
}

#[derive(Debug, Clone, Copy)]
pub struct Vec3Num(pub DVec3);

impl<'a> Arbitrary<'a> for Vec3Num {
    fn arbitrary(u: &mut Unstructured<'a>) -> AResult<Self> {
        let [x, y, z] = <[Num; 3]>::arbitrary(u)?;
        Ok(Vec3Num(DVec3::new(x.0, y.0, z.0)))
    }
}

const SPECIAL_F32: [f32; 12] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    f32::MAX,
    f32::MIN,
    f32::MIN_POSITIVE,
    1e-45,
    f32::EPSILON,
    1e-20,
    1e20,
    16_777_216.0,
];

/// A mesh coordinate: a small grid value, an extreme, or any bit pattern.
#[derive(Debug, Clone, Copy)]
pub struct Coord(pub f32);

impl<'a> Arbitrary<'a> for Coord {
    fn arbitrary(u: &mut Unstructured<'a>) -> AResult<Self> {
        Ok(Coord(match u.int_in_range(0u8..=7)? {
            0..=4 => f32::from(i8::arbitrary(u)?) / 16.0,
            5 => SPECIAL_F32[u.choose_index(SPECIAL_F32.len())?],
            6 => f32::from(i8::arbitrary(u)?) / 16.0 * 1e-7 + 1000.0,
            _ => f32::arbitrary(u)?,
        }))
    }
}

/// An id: usually small (likely valid), sometimes any u32.
#[derive(Debug, Clone, Copy)]
pub struct Id(pub u32);

impl<'a> Arbitrary<'a> for Id {
    fn arbitrary(u: &mut Unstructured<'a>) -> AResult<Self> {
        Ok(Id(if u.ratio(7u8, 8u8)? {
            u32::from(u.int_in_range(0u8..=7)?)
        } else {
            u32::arbitrary(u)?
        }))
    }
}

// ---------- meshes ----------

pub const MAX_VERTICES: usize = 64;
pub const MAX_TRIANGLES: usize = 128;

/// A small arbitrary mesh: at most 64 vertices and 128 triangles. Half the
/// time a jittered height-field grid (so that walks are long), half the time a
/// soup with coordinates from `Coord` and indices usually in range, sometimes
/// any u32. The weld tolerance is any value the bindings accept; the unit any choice.
#[derive(Debug, Clone)]
pub struct FuzzMesh {
    pub positions: Vec<f32>,
    pub indices: Vec<u32>,
    pub weld_tolerance: f64,
    pub units: UnitChoice,
}

impl<'a> Arbitrary<'a> for FuzzMesh {
    fn arbitrary(u: &mut Unstructured<'a>) -> AResult<Self> {
        let (positions, indices) = if u.arbitrary::<bool>()? {
            Self::grid(u)?
        } else {
            Self::soup(u)?
        };
        // The bindings accept any finite weld tolerance >= 0.
        let weld_tolerance = match u.int_in_range(0u8..=3)? {
            0 | 1 => SurfaceOptions::default().weld_tolerance,
            2 => 0.0,
            _ => {
                let t = Num::arbitrary(u)?.0.abs();
                if t.is_finite() {
                    t
                } else {
                    1e-6
                }
            }
        };
        let units = [
            UnitChoice::Meters,
            UnitChoice::Auto,
            UnitChoice::Given(Unit::M),
            UnitChoice::Given(Unit::Cm),
            UnitChoice::Given(Unit::Mm),
        ][usize::from(u.int_in_range(0u8..=4)?)];
        Ok(FuzzMesh {
            positions,
            indices,
            weld_tolerance,
            units,
        })
    }
}

impl FuzzMesh {
    /// A height field over an n×n grid (n <= 7: 64 vertices, 98 triangles),
    /// heights and jitter from the input, each cell's diagonal chosen, the whole
    /// scaled by a factor that may be extreme: long walks over vertices and edges.
    fn grid(u: &mut Unstructured) -> AResult<(Vec<f32>, Vec<u32>)> {
        let n = u.int_in_range(1u32..=7)?;
        let scale = match u.int_in_range(0u8..=3)? {
            0 | 1 => 1.0,
            2 => SPECIAL_F32[u.choose_index(SPECIAL_F32.len())?],
            _ => f32::arbitrary(u)?,
        };
        let jitter = u.arbitrary::<bool>()?;
        let mut positions = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                let (mut x, mut z) = (i as f32, j as f32);
                if jitter {
                    x += f32::from(i8::arbitrary(u)?) / 384.0;
                    z += f32::from(i8::arbitrary(u)?) / 384.0;
                }
                let y = f32::from(i8::arbitrary(u)?) / 32.0;
                positions.extend([x * scale, y * scale, z * scale]);
            }
        }
        let id = |i: u32, j: u32| j * (n + 1) + i;
        let mut indices = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let [a, b, c, d] = [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)];
                match u.int_in_range(0u8..=7)? {
                    0..=2 => indices.extend([a, b, c, a, c, d]),
                    3..=5 => indices.extend([a, b, d, b, c, d]),
                    6 => indices.extend([a, c, b, a, d, c]), // flipped winding
                    _ => indices.extend([a, b, c]),          // a hole
                }
            }
        }
        Ok((positions, indices))
    }

    /// Any positions and triangles, indices usually in range.
    fn soup(u: &mut Unstructured) -> AResult<(Vec<f32>, Vec<u32>)> {
        let n_vertices = u.int_in_range(1..=MAX_VERTICES)?;
        let n_triangles = u.int_in_range(1..=MAX_TRIANGLES)?;
        let mut positions = Vec::with_capacity(n_vertices * 3);
        for _ in 0..n_vertices * 3 {
            positions.push(Coord::arbitrary(u)?.0);
        }
        let raw_indices = u.ratio(1u8, 16u8)?;
        let mut indices = Vec::with_capacity(n_triangles * 3);
        for _ in 0..n_triangles * 3 {
            let i = if raw_indices {
                u32::arbitrary(u)?
            } else {
                u32::from(u8::arbitrary(u)?) % n_vertices as u32
            };
            indices.push(i);
        }
        Ok((positions, indices))
    }

    /// The surface, through the same path `Surface.fromArrays` takes; `None`
    /// where the library refuses the mesh (a refusal is not a finding).
    pub fn surface(&self) -> Option<Surface> {
        let soup = load::from_arrays(&self.positions, &self.indices).ok()?;
        // The update keeps this compiling when SurfaceOptions gains a field.
        #[allow(clippy::needless_update)]
        let options = SurfaceOptions {
            weld_tolerance: self.weld_tolerance,
            units: self.units,
            ..SurfaceOptions::default()
        };
        Surface::new(&soup, &options).ok()
    }
}

pub fn assert_finite(what: &str, v: DVec3) {
    assert!(v.is_finite(), "{what} is not finite: {v:?}");
}
