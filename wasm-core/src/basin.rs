//! Pools that fill and spill: the depression around a pit filled to a flat
//! level with a given volume, as in hydrology (fill-and-spill).
//!
//! **Flood.** A priority flood over the mesh's vertices from the pit (a
//! min-heap on height along −gravity) grows the basin vertex by vertex in order
//! of height. The water level needed to reach a vertex is the running maximum
//! of the heights popped so far. The flood stops at the first *spill*: a
//! vertex lower than that level (the water runs over the rim vertex that
//! reached it: [`SpillKind::Outlet`]), an open boundary or non-manifold vertex
//! (the water touches it and drips off: [`SpillKind::Boundary`]), or, on a
//! closed mesh whose component it fills completely, its top
//! ([`SpillKind::Sealed`]). Every vertex is pushed once, so the flood is
//! O(n log n) in the basin's size and always ends.
//!
//! **Volume.** The volume below a level L is exact on the mesh: every face
//! touching the basin is clipped at the plane h = L and the water column over
//! the part below it is integrated in closed form (piecewise cubic in L,
//! continuous, with continuous derivative, the free surface's area):
//! `V(L) = Σ ∫ (L − h) (n·up) dA` over the wetted faces. By the divergence
//! theorem this is the volume of the water body bounded by the wetted
//! surface and the flat top, also where walls overhang the water. The level
//! for a volume is found by safeguarded Newton (bisection fallback) on V,
//! evaluated in O(log n + rim · log n) per step (rim: the faces the level
//! cuts) with prefix sums over the faces entirely under water and an
//! interval tree (an implicit max-augmented search tree) for the cut ones.
//! `fill` floods only as far as its volume needs (it checks after 1, 2, 4, …
//! vertices whether the basin so far holds it); `Basin` floods to the spill
//! once and then answers any volume.
//!
//! **Side.** Water sits on one side of the surface. [`Side::Front`] is the
//! side the face normals point to (outward normals: blood on an organ), so a
//! pit whose faces point down is the bottom of an overhang: nothing pools
//! there ([`SpillKind::Overhang`]), the blood hangs and drips. [`Side::Auto`]
//! takes the side that faces up at the pit (winding-agnostic; the bottom of a
//! closed blob then fills like a cup from inside).
//!
//! Heights are along `up = −gravity / |gravity|` (`height(p) = p·up`), in
//! meters; volumes in m³. Nothing here panics; every reported value is finite.

use crate::error::{Error, Result};
use crate::surface::tolerance::MIN_DROP;
use crate::surface::{Surface, SurfacePoint};
use crate::walk::unit_direction;
use glam::DVec3;
use std::cmp::{Ordering, Reverse};
use std::collections::{BinaryHeap, HashMap, HashSet};

/// Which side of the surface the water lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Side {
    /// The side that faces up at the pit (the sign of the pit's faces'
    /// projected area); independent of the mesh's winding.
    #[default]
    Auto,
    /// The side the face normals point to (outward normals: the outside).
    Front,
    /// The side opposite the face normals.
    Back,
}

/// How a basin overflows once full.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpillKind {
    /// Over the rim at `Spill::point` toward a lower vertex outside the basin
    /// (`Spill::start`), where a front carrying the excess walks on downhill.
    Outlet,
    /// The water reaches an open boundary (or non-manifold) vertex and drips there.
    Boundary,
    /// The water side faces down at the pit (the underside of an overhang):
    /// no pool forms, everything hangs and drips from the pit.
    Overhang,
    /// The basin is a whole closed component (a sealed cavity) filled to its
    /// top vertex: the excess has nowhere to go.
    Sealed,
}

/// Where and how a full basin overflows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spill {
    pub kind: SpillKind,
    /// The lowest rim point, where the water leaves the basin (a vertex at
    /// the spill level; the pit for `Overhang`, the top for `Sealed`).
    pub point: SurfacePoint,
    pub position: DVec3,
    /// Where a new front carrying the excess should start. For `Outlet`, the
    /// lower vertex just outside the rim: strictly below the level and in
    /// another part of the sublevel set, so a walk from it never runs back
    /// into this basin. Otherwise `point`.
    pub start: SurfacePoint,
    /// The spill level: height along −gravity of the full pool's surface.
    pub level: f64,
}

/// A pool: a flat level on the mesh holding a volume in a basin.
#[derive(Debug, Clone, PartialEq)]
pub struct Pool {
    /// The pit the basin was flooded from (always a vertex: a start on an
    /// edge or face is moved to the lowest vertex of that edge or face).
    pub pit: SurfacePoint,
    pub pit_position: DVec3,
    /// Unit −gravity: heights are `p · up`.
    pub up: DVec3,
    /// Height along −gravity of the pool's flat surface, meters.
    pub level: f64,
    /// `level` − the basin's lowest point (≥ 0).
    pub depth: f64,
    /// Wetted area: the mesh's area below the level in the basin, m², with
    /// the faces the level cuts clipped exactly.
    pub area: f64,
    /// Area of the flat free surface, m² (dV/dlevel).
    pub top_area: f64,
    /// Volume held, m³: the volume between the level and the mesh below it.
    pub volume: f64,
    /// Volume that did not fit (it spills at `spill`), m³; 0 unless full.
    pub excess: f64,
    /// The basin's vertices at or below the level, in flood order.
    pub vertices: Vec<u32>,
    /// Faces with a part below the level (ascending ids).
    pub faces: Vec<u32>,
    /// Present when the pool is full: where it spills.
    pub spill: Option<Spill>,
}

impl Pool {
    /// The volume reached the basin's capacity: the excess spills at `spill`.
    pub fn is_full(&self) -> bool {
        self.spill.is_some()
    }
}

/// A pool after gravity changed.
#[derive(Debug, Clone, PartialEq)]
pub enum Relevel {
    /// Still in a basin: the pool at its new level (it may be full and spill).
    Pool(Pool),
    /// The pit is no longer a minimum (its basin holds nothing): all of
    /// `volume` leaves as a front starting at `spill.start` (for
    /// `SpillKind::Overhang`/`Boundary`: a hanging drop there).
    Drains { volume: f64, spill: Spill },
}

/// A basin flooded from its pit up to its spill level: answers the pool for
/// any volume without flooding again.
#[derive(Debug, Clone)]
pub struct Basin {
    frame: Frame,
    /// Popped vertices with their heights relative to the pit, flood order.
    popped: Vec<(u32, f64)>,
    profile: Profile,
    spill: Spill,
    /// Spill level relative to the pit.
    spill_rel: f64,
    capacity: f64,
}

impl Basin {
    /// Floods the basin around `start` (a vertex, or the lowest vertex of the
    /// edge or face it lies on) under `gravity` up to its first spill.
    /// Errors: `start` not on `surface`, gravity zero or not finite.
    pub fn new(
        surface: &Surface,
        start: SurfacePoint,
        gravity: DVec3,
        side: Side,
    ) -> Result<Basin> {
        Basin::merged(surface, &[start], gravity, side)
    }
    /// Floods several pits together as one basin: two full pools that spill
    /// into each other over the same rim point (each one's `Spill::start`
    /// lies in the other's basin) are one basin above that rim. Flood them
    /// together and give the merged basin their total volume (its pools
    /// assume one level over all of it, so ask it for at least what both hold
    /// up to their common rim). The pit is the lowest start. Errors as `new`,
    /// and for no starts.
    pub fn merged(
        surface: &Surface,
        starts: &[SurfacePoint],
        gravity: DVec3,
        side: Side,
    ) -> Result<Basin> {
        let frame = Frame::new(surface, starts, gravity, side)?;
        let flood = flood(surface, &frame, f64::INFINITY);
        let (spill, spill_rel) = match flood.end {
            End::Spill(spill, rel) => (spill, rel),
            // Unreachable with an infinite limit; treated as sealed at the bound.
            End::Enough(bound) => (frame.spill_at(surface, SpillKind::Sealed, bound), bound),
        };
        let capacity = frame.capacity(&flood.profile, spill_rel);
        Ok(Basin {
            frame,
            popped: flood.popped,
            profile: flood.profile,
            spill,
            spill_rel,
            capacity,
        })
    }
    /// What the basin holds up to its spill level, m³.
    pub fn capacity(&self) -> f64 {
        self.capacity
    }
    /// Where it overflows once full.
    pub fn spill(&self) -> &Spill {
        &self.spill
    }
    /// The vertex it was flooded from.
    pub fn pit(&self) -> SurfacePoint {
        SurfacePoint::Vertex(self.frame.seed)
    }
    /// The basin's vertices up to the spill level, in flood order.
    pub fn vertices(&self) -> Vec<u32> {
        self.popped.iter().map(|&(v, _)| v).collect()
    }
    /// The exact volume (m³) the basin holds below a level (height along
    /// −gravity), clamped to the spill level.
    pub fn volume_below(&self, level: f64) -> f64 {
        let rel = finite_or(level - self.frame.origin_height, 0.0).clamp(0.0, self.spill_rel);
        self.profile.sums(rel).volume.max(0.0)
    }
    /// The pool holding `volume` m³ (negative or NaN: 0; infinite: f64::MAX):
    /// full at the spill level when it does not fit.
    pub fn pool(&self, volume: f64) -> Pool {
        let volume = clean_volume(volume);
        if volume >= self.capacity {
            return self.frame.pool(
                &self.profile,
                &self.popped,
                self.spill_rel,
                self.capacity,
                volume - self.capacity,
                Some(self.spill),
            );
        }
        let rel = solve(&self.profile, volume, self.spill_rel);
        self.frame
            .pool(&self.profile, &self.popped, rel, volume, 0.0, None)
    }
}

/// The pool holding `volume` m³ in the basin around `start` under `gravity`.
/// Floods only as far as the volume needs (O(n log n) in the vertices it
/// floods, up to the first spill). A start that is not a minimum gives a full
/// pool of zero capacity that spills at once. Zero volume: zero depth at the pit.
pub fn fill(
    surface: &Surface,
    start: SurfacePoint,
    gravity: DVec3,
    volume: f64,
    side: Side,
) -> Result<Pool> {
    Ok(fill_frame(surface, start, gravity, volume, side)?.0)
}

/// Re-checks a pool of `volume` m³ at `pit` after gravity changed: re-levelled
/// in its basin, or drains when the pit no longer holds anything (it is no
/// longer a minimum, or faces down). Same errors as `fill`.
pub fn relevel(
    surface: &Surface,
    pit: SurfacePoint,
    gravity: DVec3,
    volume: f64,
    side: Side,
) -> Result<Relevel> {
    let (pool, frame) = fill_frame(surface, pit, gravity, volume, side)?;
    Ok(match pool.spill {
        Some(spill) if spill.level - frame.origin_height <= frame.tolerance => Relevel::Drains {
            volume: pool.volume + pool.excess,
            spill,
        },
        _ => Relevel::Pool(pool),
    })
}

fn fill_frame(
    surface: &Surface,
    start: SurfacePoint,
    gravity: DVec3,
    volume: f64,
    side: Side,
) -> Result<(Pool, Frame)> {
    let frame = Frame::new(surface, &[start], gravity, side)?;
    let volume = clean_volume(volume);
    let flood = flood(surface, &frame, volume);
    let pool = match flood.end {
        End::Enough(bound) => {
            let rel = solve(&flood.profile, volume, bound);
            frame.pool(&flood.profile, &flood.popped, rel, volume, 0.0, None)
        }
        End::Spill(spill, rel) => {
            let capacity = frame.capacity(&flood.profile, rel);
            if volume >= capacity {
                let excess = volume - capacity;
                frame.pool(
                    &flood.profile,
                    &flood.popped,
                    rel,
                    capacity,
                    excess,
                    Some(spill),
                )
            } else {
                let level = solve(&flood.profile, volume, rel);
                frame.pool(&flood.profile, &flood.popped, level, volume, 0.0, None)
            }
        }
    };
    Ok((pool, frame))
}

/// Negative and NaN volumes are empty; infinite ones the largest finite.
fn clean_volume(volume: f64) -> f64 {
    if volume.is_nan() {
        0.0
    } else {
        volume.clamp(0.0, f64::MAX)
    }
}

fn finite_or(x: f64, fallback: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        fallback
    }
}

/// The pit, the direction of up and the water side.
#[derive(Debug, Clone)]
struct Frame {
    /// The pit: the lowest start; heights are relative to it.
    seed: u32,
    /// Further starts flooded together with it (merged basins).
    others: Vec<u32>,
    up: DVec3,
    origin: DVec3,
    origin_height: f64,
    /// +1: water on the front side of the faces, −1: on the back.
    sign: f64,
    /// The water side faces down at the pit: nothing pools.
    overhang: bool,
    /// Heights closer than this are equal (flats).
    tolerance: f64,
}

impl Frame {
    fn new(
        surface: &Surface,
        starts: &[SurfacePoint],
        gravity: DVec3,
        side: Side,
    ) -> Result<Frame> {
        let up = -unit_direction(gravity)
            .ok_or_else(|| Error::argument("gravity must be nonzero and finite"))?;
        let height = |v: u32| surface.position(v).dot(up);
        let lowest = |vertices: &[u32]| {
            vertices
                .iter()
                .copied()
                .min_by(|&a, &b| height(a).total_cmp(&height(b)).then(a.cmp(&b)))
        };
        let mut seeds = Vec::with_capacity(starts.len());
        for &start in starts {
            let point = surface.snap(start).ok_or_else(|| {
                Error::argument("the pool's start is not a point of this surface")
            })?;
            seeds.push(match point {
                SurfacePoint::Vertex(v) => v,
                SurfacePoint::Edge { edge, .. } => {
                    lowest(&surface.edge(edge).vertices).unwrap_or(0)
                }
                SurfacePoint::Face { face, .. } => lowest(&surface.triangle(face)).unwrap_or(0),
            });
        }
        let seed = lowest(&seeds).ok_or_else(|| Error::argument("a basin needs a start"))?;
        let mut others: Vec<u32> = seeds.into_iter().filter(|&v| v != seed).collect();
        others.sort_unstable();
        others.dedup();
        let origin = surface.position(seed);
        // Twice the signed area of the pit's faces projected along gravity.
        let facing: f64 = surface
            .vertex_faces(seed)
            .iter()
            .map(|&f| {
                let [a, b, c] = surface.corners(f);
                (b - a).cross(c - a).dot(up)
            })
            .sum();
        let sign = match side {
            Side::Auto if facing < 0.0 => -1.0,
            Side::Auto | Side::Front => 1.0,
            Side::Back => -1.0,
        };
        // NaN (never, for finite meshes) counts as an overhang too.
        let overhang = facing.is_nan() || sign * facing <= 0.0;
        Ok(Frame {
            seed,
            others,
            up,
            origin,
            origin_height: origin.dot(up),
            sign,
            overhang,
            tolerance: MIN_DROP * surface.scale(),
        })
    }
    /// What the basin holds up to its spill level `rel`: nothing when that is
    /// the pit's own level (a flat's rounding noise is no basin).
    fn capacity(&self, profile: &Profile, rel: f64) -> f64 {
        if rel <= self.tolerance {
            0.0
        } else {
            finite_or(profile.sums(rel).volume, 0.0).max(0.0)
        }
    }
    /// Height of a vertex above the pit.
    fn height(&self, surface: &Surface, v: u32) -> f64 {
        (surface.position(v) - self.origin).dot(self.up)
    }
    fn record(&self, surface: &Surface, face: u32) -> FaceRecord {
        let [a, b, c] = surface.corners(face);
        let cross = (b - a).cross(c - a);
        let mut sorted = [a, b, c].map(|p| (p - self.origin).dot(self.up));
        sorted.sort_by(f64::total_cmp);
        FaceRecord {
            face,
            vertices: surface.triangle(face),
            sorted,
            projected: finite_or(0.5 * self.sign * cross.dot(self.up), 0.0),
            area: finite_or(0.5 * cross.length(), 0.0),
        }
    }
    /// A spill at a vertex (`point` = `start` = that vertex).
    fn spill_at(&self, surface: &Surface, kind: SpillKind, rel: f64) -> Spill {
        let vertex = self.seed;
        Spill {
            kind,
            point: SurfacePoint::Vertex(vertex),
            position: surface.position(vertex),
            start: SurfacePoint::Vertex(vertex),
            level: self.origin_height + rel,
        }
    }
    /// The pool at relative level `rel` holding `volume` (already decided).
    fn pool(
        &self,
        profile: &Profile,
        popped: &[(u32, f64)],
        rel: f64,
        volume: f64,
        excess: f64,
        spill: Option<Spill>,
    ) -> Pool {
        let rel = finite_or(rel, 0.0).max(0.0);
        // An empty pool wets nothing (not even a flat at the pit's height).
        let sums = if volume > 0.0 {
            profile.sums(rel)
        } else {
            Sums::default()
        };
        let lowest = popped
            .iter()
            .filter(|&&(_, h)| h <= rel)
            .fold(0.0_f64, |low, &(_, h)| low.min(h));
        Pool {
            pit: SurfacePoint::Vertex(self.seed),
            pit_position: self.origin,
            up: self.up,
            level: finite_or(self.origin_height + rel, self.origin_height),
            depth: finite_or(rel - lowest, 0.0).max(0.0),
            area: finite_or(sums.area, 0.0).max(0.0),
            top_area: finite_or(sums.top, 0.0).max(0.0),
            volume: finite_or(volume, 0.0).max(0.0),
            excess: finite_or(excess, 0.0).max(0.0),
            vertices: popped
                .iter()
                .filter(|&&(_, h)| h <= rel)
                .map(|&(v, _)| v)
                .collect(),
            faces: if volume > 0.0 {
                profile.wet_faces(rel)
            } else {
                Vec::new()
            },
            spill,
        }
    }
}

/// A face of the basin, heights relative to the pit.
#[derive(Debug, Clone, Copy)]
struct FaceRecord {
    face: u32,
    vertices: [u32; 3],
    /// Corner heights, ascending.
    sorted: [f64; 3],
    /// Area projected along gravity, signed by the water side (> 0 under water
    /// lying on top of the face).
    projected: f64,
    area: f64,
}

impl FaceRecord {
    fn bottom(&self) -> f64 {
        self.sorted[0]
    }
    fn top(&self) -> f64 {
        self.sorted[2]
    }
    fn mean(&self) -> f64 {
        let [a, b, c] = self.sorted;
        (a + b + c) / 3.0
    }
    /// Water column, free-surface area and wetted area of the face's part below `level`.
    fn column(&self, level: f64) -> Sums {
        let [h0, h1, h2] = self.sorted;
        if level <= h0 {
            return Sums::default();
        }
        if level >= h2 {
            return Sums {
                volume: self.projected * (level - self.mean()),
                top: self.projected,
                area: self.area,
            };
        }
        if level <= h1 {
            // A corner triangle at the lowest vertex, scaled by r1·r2.
            let d = level - h0;
            let fraction = ratio(d, h1 - h0) * ratio(d, h2 - h0);
            Sums {
                volume: self.projected * fraction * d / 3.0,
                top: self.projected * fraction,
                area: self.area * fraction,
            }
        } else {
            // All of it less the dry corner triangle at the highest vertex.
            let e = h2 - level;
            let dry = ratio(e, h2 - h0) * ratio(e, h2 - h1);
            Sums {
                volume: self.projected * ((level - self.mean()) + dry * e / 3.0),
                top: self.projected * (1.0 - dry),
                area: self.area * (1.0 - dry),
            }
        }
    }
}

/// x / y in [0, 1] (1 where y is 0).
fn ratio(x: f64, y: f64) -> f64 {
    if y > 0.0 {
        (x / y).clamp(0.0, 1.0)
    } else {
        1.0
    }
}

#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Sums {
    volume: f64,
    top: f64,
    area: f64,
}

impl std::ops::AddAssign for Sums {
    fn add_assign(&mut self, other: Sums) {
        self.volume += other.volume;
        self.top += other.top;
        self.area += other.area;
    }
}

/// The basin's faces, for V(level), the free surface and the wetted area in
/// O(log n + faces cut): prefix sums over faces entirely below the level
/// (sorted by their top) and an interval tree over the faces it cuts.
#[derive(Debug, Clone, Default)]
struct Profile {
    /// Sorted by lowest corner: the order of the implicit interval tree.
    faces: Vec<FaceRecord>,
    /// Highest top in the implicit subtree whose root is this index.
    reach: Vec<f64>,
    /// Face ids sorted by their highest corner, with the tops.
    by_top: Vec<(f64, u32)>,
    /// Running sums over `by_top`: projected area, projected × mean height, area.
    prefix: Vec<[f64; 3]>,
}

impl Profile {
    fn new(mut faces: Vec<FaceRecord>) -> Profile {
        faces.sort_by(|a, b| a.bottom().total_cmp(&b.bottom()).then(a.face.cmp(&b.face)));
        let mut reach = vec![f64::NEG_INFINITY; faces.len()];
        build_reach(&faces, &mut reach, 0, faces.len());
        let mut order: Vec<&FaceRecord> = faces.iter().collect();
        order.sort_by(|a, b| a.top().total_cmp(&b.top()).then(a.face.cmp(&b.face)));
        let mut prefix = Vec::with_capacity(order.len() + 1);
        let mut sum = [0.0; 3];
        prefix.push(sum);
        for f in &order {
            sum = [
                sum[0] + f.projected,
                sum[1] + f.projected * f.mean(),
                sum[2] + f.area,
            ];
            prefix.push(sum);
        }
        let by_top = order.iter().map(|f| (f.top(), f.face)).collect();
        Profile {
            faces,
            reach,
            by_top,
            prefix,
        }
    }
    /// Faces entirely below `level` (top < level).
    fn below(&self, level: f64) -> usize {
        self.by_top.partition_point(|&(top, _)| top < level)
    }
    /// Calls `visit` for every face the level cuts: bottom < level ≤ top.
    fn cut(&self, level: f64, mut visit: impl FnMut(&FaceRecord)) {
        let mut stack = vec![(0usize, self.faces.len())];
        while let Some((lo, hi)) = stack.pop() {
            if lo >= hi {
                continue;
            }
            let mid = lo + (hi - lo) / 2;
            let (Some(face), Some(&reach)) = (self.faces.get(mid), self.reach.get(mid)) else {
                continue;
            };
            if reach < level {
                continue;
            }
            stack.push((lo, mid));
            if face.bottom() < level {
                if face.top() >= level {
                    visit(face);
                }
                stack.push((mid + 1, hi));
            }
        }
    }
    fn sums(&self, level: f64) -> Sums {
        let [projected, moment, area] = self
            .prefix
            .get(self.below(level))
            .copied()
            .unwrap_or([0.0; 3]);
        let mut sums = Sums {
            volume: level * projected - moment,
            top: projected,
            area,
        };
        self.cut(level, |f| sums += f.column(level));
        sums
    }
    /// Ids of the faces with a part below `level`, ascending.
    fn wet_faces(&self, level: f64) -> Vec<u32> {
        let below = self.below(level);
        let mut ids: Vec<u32> = self
            .by_top
            .get(..below)
            .unwrap_or(&[])
            .iter()
            .map(|&(_, f)| f)
            .collect();
        self.cut(level, |f| ids.push(f.face));
        ids.sort_unstable();
        ids.dedup();
        ids
    }
}

/// Fills `reach` for the implicit tree over `faces[lo..hi]`; returns its highest top.
fn build_reach(faces: &[FaceRecord], reach: &mut [f64], lo: usize, hi: usize) -> f64 {
    if lo >= hi {
        return f64::NEG_INFINITY;
    }
    let mid = lo + (hi - lo) / 2;
    let own = faces.get(mid).map_or(f64::NEG_INFINITY, FaceRecord::top);
    let left = build_reach(faces, reach, lo, mid);
    let right = build_reach(faces, reach, mid + 1, hi);
    let highest = own.max(left).max(right);
    if let Some(r) = reach.get_mut(mid) {
        *r = highest;
    }
    highest
}

/// The relative level in (0, hi] where V = `volume`, given V(0) = 0 ≤ volume < V(hi):
/// Newton from above (V is increasing, mostly convex), bisection when a step leaves the bracket.
fn solve(profile: &Profile, volume: f64, hi: f64) -> f64 {
    if volume.is_nan() || hi.is_nan() || volume <= 0.0 || hi <= 0.0 {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0_f64, hi);
    let mut x = hi;
    let mut best = (f64::INFINITY, hi);
    for _ in 0..200 {
        let sums = profile.sums(x);
        let residual = sums.volume - volume;
        if residual.abs() < best.0 {
            best = (residual.abs(), x);
        }
        if residual.abs() <= 4.0 * f64::EPSILON * volume {
            break;
        }
        if residual > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let newton = x - residual / sums.top;
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if next == x || next <= lo || next >= hi {
            break;
        }
        x = next;
    }
    best.1
}

/// A vertex waiting in the flood's heap, lowest first (ties: first pushed).
#[derive(Debug, Clone, Copy)]
struct Queued {
    height: f64,
    order: u64,
    vertex: u32,
}

impl PartialEq for Queued {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Queued {}
impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        self.height
            .total_cmp(&other.height)
            .then(self.order.cmp(&other.order))
    }
}

enum End {
    /// The flood reached its first spill (at this relative level).
    Spill(Spill, f64),
    /// The basin so far holds more than the volume asked for below this relative level.
    Enough(f64),
}

struct Flood {
    popped: Vec<(u32, f64)>,
    profile: Profile,
    end: End,
}

/// Priority flood from the frame's pit until the first spill, or until the
/// basin holds more than `limit` below the next vertex's height.
fn flood(surface: &Surface, frame: &Frame, limit: f64) -> Flood {
    if frame.overhang {
        return Flood {
            popped: Vec::new(),
            profile: Profile::default(),
            end: End::Spill(frame.spill_at(surface, SpillKind::Overhang, 0.0), 0.0),
        };
    }
    const NONE: u32 = u32::MAX;
    // Vertex → the basin vertex that reached it (NONE for the pit); popped ones.
    let mut parent: HashMap<u32, u32> = HashMap::new();
    let mut in_basin: HashSet<u32> = HashSet::new();
    let mut seen_faces: HashSet<u32> = HashSet::new();
    let mut records: Vec<FaceRecord> = Vec::new();
    let mut popped: Vec<(u32, f64)> = Vec::new();
    let mut heap = BinaryHeap::new();
    let mut order = 0u64;
    heap.push(Reverse(Queued {
        height: 0.0,
        order,
        vertex: frame.seed,
    }));
    parent.insert(frame.seed, NONE);
    for &other in &frame.others {
        order += 1;
        heap.push(Reverse(Queued {
            height: frame.height(surface, other),
            order,
            vertex: other,
        }));
        parent.insert(other, NONE);
    }
    let (mut level, mut top) = (0.0_f64, frame.seed);
    let mut next_check = 1usize;
    let vertex = |v: u32| SurfacePoint::Vertex(v);
    let end = loop {
        let Some(&Reverse(next)) = heap.peek() else {
            let mut spill = frame.spill_at(surface, SpillKind::Sealed, level);
            spill.point = vertex(top);
            spill.start = vertex(top);
            spill.position = surface.position(top);
            break End::Spill(spill, level);
        };
        if next.height < level - frame.tolerance {
            // Lower than the water: it runs over the rim vertex that reached it.
            let rim = parent
                .get(&next.vertex)
                .copied()
                .filter(|&p| p != NONE)
                .unwrap_or(frame.seed);
            let spill = Spill {
                kind: SpillKind::Outlet,
                point: vertex(rim),
                position: surface.position(rim),
                start: vertex(next.vertex),
                level: frame.origin_height + level,
            };
            break End::Spill(spill, level);
        }
        if surface.is_boundary_vertex(next.vertex) {
            let at = next.height.max(level);
            let mut spill = frame.spill_at(surface, SpillKind::Boundary, at);
            spill.point = vertex(next.vertex);
            spill.start = vertex(next.vertex);
            spill.position = surface.position(next.vertex);
            break End::Spill(spill, at);
        }
        // Enough water below the next vertex? Checked after 1, 2, 4, ... pops
        // (O(n) in all), and only above a flat (its rounding noise holds nothing).
        if popped.len() >= next_check && next.height > level + frame.tolerance {
            next_check = popped.len().saturating_mul(2);
            let bound = next.height;
            let held: f64 = records.iter().map(|r| r.column(bound).volume).sum();
            if held > limit {
                break End::Enough(bound);
            }
        }
        heap.pop();
        let v = next.vertex;
        in_basin.insert(v);
        popped.push((v, next.height));
        if next.height >= level {
            level = next.height;
            top = v;
        }
        for &f in surface.vertex_faces(v) {
            if seen_faces.insert(f) {
                records.push(frame.record(surface, f));
            }
        }
        for e in surface.vertex_edges(v) {
            let [a, b] = surface.edge(e).vertices;
            let other = if a == v { b } else { a };
            if other == v || parent.contains_key(&other) {
                continue;
            }
            parent.insert(other, v);
            order += 1;
            heap.push(Reverse(Queued {
                height: frame.height(surface, other),
                order,
                vertex: other,
            }));
        }
    };
    // Faces reaching down to a vertex outside the basin below the spill level
    // hold water that flows out (their basin corners lie at the level).
    if let End::Spill(_, spill_level) = end {
        records.retain(|r| {
            r.vertices
                .iter()
                .all(|&v| in_basin.contains(&v) || frame.height(surface, v) >= spill_level)
        });
    }
    Flood {
        popped,
        profile: Profile::new(records),
        end,
    }
}
