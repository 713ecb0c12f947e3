//! The wasm-bindgen layer, kept thin: `Raw*` types convert at the edge and turn
//! every `Error` into a JavaScript exception carrying its message.

use crate::error::Error;
use crate::flow::{FLOW_PRESETS, VIBE_NAMES, VIBE_THRESHOLDS};
use crate::load::{self, BufferRequest};
use crate::options::{JsFlowOptions, JsOptions, JsSurfaceOptions};
use crate::stream::{timed_trace, Ball, Bleeding, Droplet, StreamOptions, TimedTrack};
use crate::surface::{in_coherent_order, Adoption, Surface, SurfaceParts};
use crate::walk::Stop;
use glam::DVec3;
use std::rc::Rc;
use wasm_bindgen::prelude::*;

/// A JavaScript `Error` with the message and a `kind` ("format", "unsupported",
/// "invalid", "argument" or "limit") that callers can branch on.
impl From<Error> for JsValue {
    fn from(error: Error) -> JsValue {
        let js = js_sys::Error::new(&error.message);
        js.set_name("BloodstreamError");
        let kind = JsValue::from_str(error.kind.name());
        // Setting a property on a fresh Error cannot fail; if it did, the message stays.
        let _ = js_sys::Reflect::set(&js, &JsValue::from_str("kind"), &kind);
        js.into()
    }
}

type JsResult<T> = std::result::Result<T, JsValue>;

/// A JavaScript number that must be a source id: a whole number in u32's range.
fn source_id(id: f64) -> JsResult<u32> {
    if id.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&id) {
        return Ok(id as u32);
    }
    Err(Error::argument(format!("source id must be a whole number >= 0, got {id}")).into())
}

/// Calls the page's resolver for one external buffer: undefined or null means
/// "no such file"; a throw is reported with its own message.
fn call_resolver(
    resolve: &js_sys::Function,
    request: BufferRequest,
) -> Result<Option<Vec<u8>>, String> {
    let path = JsValue::from_str(request.path);
    let length = JsValue::from_f64(request.byte_length as f64);
    let value = resolve
        .call2(&JsValue::NULL, &path, &length)
        .map_err(|e| thrown_message(&e))?;
    if value.is_undefined() || value.is_null() {
        return Ok(None);
    }
    if let Some(array) = value.dyn_ref::<js_sys::Uint8Array>() {
        return Ok(Some(array.to_vec()));
    }
    if let Some(buffer) = value.dyn_ref::<js_sys::ArrayBuffer>() {
        return Ok(Some(js_sys::Uint8Array::new(buffer).to_vec()));
    }
    Err(format!(
        "the resolver returned {}, not a Uint8Array",
        value.js_typeof().as_string().unwrap_or_default()
    ))
}

fn thrown_message(thrown: &JsValue) -> String {
    match thrown.dyn_ref::<js_sys::Error>() {
        Some(e) => String::from(e.message()),
        None => thrown
            .as_string()
            .unwrap_or_else(|| "the resolver threw".into()),
    }
}

/// A surface's parts (`RawSurface.toParts`): take each array once.
#[wasm_bindgen]
pub struct RawParts {
    floats: Vec<f64>,
    ints: Vec<u32>,
}

#[wasm_bindgen]
impl RawParts {
    #[wasm_bindgen(js_name = takeFloats)]
    pub fn take_floats(&mut self) -> Vec<f64> {
        std::mem::take(&mut self.floats)
    }
    #[wasm_bindgen(js_name = takeInts)]
    pub fn take_ints(&mut self) -> Vec<u32> {
        std::mem::take(&mut self.ints)
    }
}

/// Three floats per item, into a vector sized once (a flat_map collect grows it
/// step by step: slow for a million-vertex mesh).
fn flat_f32(count: u32, item: impl Fn(u32) -> [f32; 3]) -> Vec<f32> {
    let mut out = Vec::with_capacity(3 * count as usize);
    (0..count).for_each(|i| out.extend(item(i)));
    out
}

/// `fromParts` in steps, so a page stays responsive: the arrays arrive in chunks
/// (`pushFloats`, `pushInts`), then `start(info)`, then `step()` until it returns
/// true, then `finish()`. Each call is short.
#[wasm_bindgen]
pub struct RawAdoption {
    floats: Vec<f64>,
    ints: Vec<u32>,
    adoption: Option<Adoption>,
}

#[wasm_bindgen]
impl RawAdoption {
    /// Room for the parts' `floats` and `ints` values, or a "limit" error (never an
    /// allocation failure: that would trap in the page).
    #[wasm_bindgen(constructor)]
    pub fn new(floats: usize, ints: usize) -> JsResult<RawAdoption> {
        let too_many = |_| {
            Error::limit(format!(
                "surface parts: {floats} floats and {ints} integers do not fit in memory"
            ))
        };
        let mut adoption = RawAdoption {
            floats: Vec::new(),
            ints: Vec::new(),
            adoption: None,
        };
        adoption
            .floats
            .try_reserve_exact(floats)
            .map_err(too_many)?;
        adoption.ints.try_reserve_exact(ints).map_err(too_many)?;
        Ok(adoption)
    }
    #[wasm_bindgen(js_name = pushFloats)]
    pub fn push_floats(&mut self, chunk: &[f64]) {
        self.floats.extend_from_slice(chunk);
    }
    #[wasm_bindgen(js_name = pushInts)]
    pub fn push_ints(&mut self, chunk: &[u32]) {
        self.ints.extend_from_slice(chunk);
    }
    /// Checks the header and lengths; `info_json` is the built surface's `infoJson`.
    pub fn start(&mut self, info_json: &str) -> JsResult<()> {
        let info = serde_json::from_str(info_json)
            .map_err(|e| Error::invalid(format!("surface parts: the info is not valid: {e}")))?;
        let parts = SurfaceParts {
            floats: std::mem::take(&mut self.floats),
            ints: std::mem::take(&mut self.ints),
            info,
        };
        self.adoption = Some(Adoption::new(parts)?);
        Ok(())
    }
    /// Adopts the next part; true when all are in.
    pub fn step(&mut self) -> JsResult<bool> {
        match self.adoption.as_mut() {
            Some(adoption) => Ok(adoption.step()?),
            None => Err(Error::argument("surface parts: start() was not called").into()),
        }
    }
    pub fn fraction(&self) -> f64 {
        self.adoption.as_ref().map_or(0.0, Adoption::fraction)
    }
    pub fn finish(&mut self) -> JsResult<RawSurface> {
        match self.adoption.take() {
            Some(adoption) => Ok(RawSurface {
                inner: Rc::new(adoption.finish()?),
            }),
            None => Err(Error::argument("surface parts: start() was not called").into()),
        }
    }
}

#[wasm_bindgen]
pub struct RawSurface {
    inner: Rc<Surface>,
}

#[wasm_bindgen]
impl RawSurface {
    /// Model bytes; `resolve(path, byteLength)` returns an external glTF buffer's
    /// bytes, or undefined. `options_json`: `JsSurfaceOptions`.
    #[wasm_bindgen(js_name = fromBytes)]
    pub fn from_bytes(
        bytes: Vec<u8>,
        resolve: &js_sys::Function,
        options_json: &str,
    ) -> JsResult<RawSurface> {
        let options = JsSurfaceOptions::parse(options_json)?;
        let resolver = |request: BufferRequest| call_resolver(resolve, request);
        let soup = load::load(&bytes, &resolver, &options.limits()?)?;
        // The file's bytes are done with: the build reuses their memory.
        drop(bytes);
        Ok(RawSurface {
            inner: Rc::new(Surface::from_soup(soup, &options.surface()?)?),
        })
    }

    #[wasm_bindgen(js_name = fromArrays)]
    pub fn from_arrays(
        positions: &[f32],
        indices: &[u32],
        options_json: &str,
    ) -> JsResult<RawSurface> {
        let options = JsSurfaceOptions::parse(options_json)?;
        let soup = load::from_arrays(positions, indices)?;
        load::check_size(soup.triangles.len(), &options.limits()?)?;
        Ok(RawSurface {
            inner: Rc::new(Surface::new(&soup, &options.surface()?)?),
        })
    }

    /// A surface from another instance's `toParts` (the info as `infoJson` gave it):
    /// a copy and a check, not a rebuild; malformed parts are an "invalid" error.
    #[wasm_bindgen(js_name = fromParts)]
    pub fn from_parts(floats: Vec<f64>, ints: Vec<u32>, info_json: &str) -> JsResult<RawSurface> {
        let info = serde_json::from_str(info_json)
            .map_err(|e| Error::invalid(format!("surface parts: the info is not valid: {e}")))?;
        let parts = SurfaceParts { floats, ints, info };
        Ok(RawSurface {
            inner: Rc::new(Surface::from_parts(parts)?),
        })
    }

    /// The built arrays, to send to another instance's `fromParts`.
    #[wasm_bindgen(js_name = toParts)]
    pub fn to_parts(&self) -> RawParts {
        let parts = self.inner.to_parts();
        RawParts {
            floats: parts.floats,
            ints: parts.ints,
        }
    }

    #[wasm_bindgen(js_name = infoJson)]
    pub fn info_json(&self) -> String {
        serde_json::to_string(self.inner.info()).unwrap_or_default()
    }

    /// Welded vertex positions, xyz per vertex.
    pub fn positions(&self) -> Vec<f32> {
        let s = &self.inner;
        flat_f32(s.vertex_count(), |v| s.position(v).as_vec3().to_array())
    }

    /// Smooth vertex normals, xyz per vertex.
    pub fn normals(&self) -> Vec<f32> {
        let s = &self.inner;
        flat_f32(s.vertex_count(), |v| {
            s.vertex_normal(v).as_vec3().to_array()
        })
    }

    /// Triangle vertex indices, three per face.
    pub fn indices(&self) -> Vec<u32> {
        let s = &self.inner;
        let mut out = Vec::with_capacity(3 * s.face_count() as usize);
        (0..s.face_count()).for_each(|f| out.extend(s.triangle(f)));
        out
    }

    /// `[x, y, z, nx, ny, nz]` of the surface point closest to (x, y, z).
    #[wasm_bindgen(js_name = closestPoint)]
    pub fn closest_point(&self, x: f64, y: f64, z: f64) -> JsResult<Vec<f64>> {
        let p = finite_point(x, y, z)?;
        let point = self.inner.closest_point(p);
        let (at, normal) = (
            self.inner.point_position(&point),
            self.inner.point_normal(&point),
        );
        Ok([at.to_array(), normal.to_array()].concat())
    }

    /// The first hit of the ray from (ox, oy, oz) along (dx, dy, dz) within `max_distance`
    /// ray lengths, either side of a face: `[distance, x, y, z, nx, ny, nz]` (the smooth
    /// normal there), or empty for a miss. What a click picks.
    #[wasm_bindgen(js_name = rayCast)]
    #[allow(clippy::too_many_arguments)]
    pub fn ray_cast(
        &self,
        ox: f64,
        oy: f64,
        oz: f64,
        dx: f64,
        dy: f64,
        dz: f64,
        max_distance: f64,
    ) -> JsResult<Vec<f64>> {
        let origin = finite_point(ox, oy, oz)?;
        let direction = DVec3::new(dx, dy, dz);
        if !direction.is_finite() || direction == DVec3::ZERO {
            return Err(Error::argument(format!(
                "ray direction must be finite and not zero, got ({dx}, {dy}, {dz})"
            ))
            .into());
        }
        Ok(match self.inner.ray_cast(origin, direction, max_distance) {
            Some(hit) => [
                [hit.distance].as_slice(),
                &hit.position.to_array(),
                &self.inner.point_normal(&hit.point).to_array(),
            ]
            .concat(),
            None => Vec::new(),
        })
    }
}

/// Batched queries: points and rays cross the boundary as one typed array each way.
#[wasm_bindgen]
impl RawSurface {
    /// For each xyz of `points`: `[x, y, z, nx, ny, nz]` of the closest surface point,
    /// or with `normals` false its `[x, y, z]` alone (no normal to read and blend: what
    /// `MeshBVH.closestPointToPoint` answers). Answered in an order that follows space
    /// (see `surface::batch`).
    #[wasm_bindgen(js_name = closestPoints)]
    pub fn closest_points(&self, points: &[f64], normals: bool) -> JsResult<Vec<f64>> {
        let s = &self.inner;
        let points = triples(points, "points")?
            .map(|xyz| match *xyz {
                [x, y, z] => finite_point(x, y, z),
                _ => Ok(DVec3::ZERO),
            })
            .collect::<JsResult<Vec<DVec3>>>()?;
        if !normals {
            return Ok(s
                .closest_positions(&points)
                .iter()
                .flat_map(|v| v.to_array())
                .collect());
        }
        let answers = in_coherent_order(&points, |i| {
            let point = s.closest_point(points.get(i).copied().unwrap_or_default());
            [s.point_position(&point), s.point_normal(&point)]
        });
        Ok(answers
            .iter()
            .flatten()
            .flat_map(|v| v.to_array())
            .collect())
    }

    /// For each `[ox, oy, oz, dx, dy, dz]` of `rays`: `[distance, x, y, z]` of the
    /// first hit within `max_distance` ray lengths (NaN × 4 for a miss).
    #[wasm_bindgen(js_name = rayCasts)]
    pub fn ray_casts(&self, rays: &[f64], max_distance: f64) -> JsResult<Vec<f64>> {
        if !rays.len().is_multiple_of(6) {
            return Err(Error::argument(format!(
                "rays length {} is not a multiple of 6",
                rays.len()
            ))
            .into());
        }
        let rays: Vec<(DVec3, DVec3)> = rays
            .chunks_exact(6)
            .map(|ray| {
                let [o, d] =
                    [0, 3].map(|k| DVec3::from_slice(ray.get(k..k + 3).unwrap_or(&[0.0; 3])));
                (o, d)
            })
            .collect();
        let hits = self.inner.ray_casts(&rays, max_distance);
        Ok(hits
            .iter()
            .flat_map(|hit| match hit {
                Some(h) => [h.distance, h.position.x, h.position.y, h.position.z],
                None => [f64::NAN; 4],
            })
            .collect())
    }
}

/// `values` as xyz triples, or an argument error naming `what`.
fn triples<'v>(values: &'v [f64], what: &str) -> JsResult<std::slice::ChunksExact<'v, f64>> {
    if !values.len().is_multiple_of(3) {
        return Err(Error::argument(format!(
            "{what} length {} is not a multiple of 3",
            values.len()
        ))
        .into());
    }
    Ok(values.chunks_exact(3))
}

/// Many whole descents, flat (`traceMany` in web/src/core/walk.ts): per track the
/// point count, stop code, steps, length and time, the xyz of every point, the
/// speed of every segment. No JSON per point.
#[wasm_bindgen(js_name = traceMany)]
pub fn trace_many(
    surface: &RawSurface,
    starts: &[f64],
    options_json: &str,
) -> JsResult<js_sys::Float64Array> {
    let options = JsOptions::parse(options_json)?;
    let tracks = crate::traces::traces(
        &surface.inner,
        starts,
        &options.walk()?,
        &options.speed()?,
        options.max_time()?,
    )?;
    // Each track is copied once, from WASM memory into its place in the JS array
    // (lengths fit u32: all of WASM memory holds fewer than 2^32 numbers).
    let length = |n: usize| u32::try_from(n).map_err(|_| Error::argument("tracks too long"));
    let flat = js_sys::Float64Array::new_with_length(length(tracks.iter().map(Vec::len).sum())?);
    let mut at = 0;
    for track in &tracks {
        let end = at + length(track.len())?;
        flat.subarray(at, end).copy_from(track);
        at = end;
    }
    Ok(flat)
}

fn finite_point(x: f64, y: f64, z: f64) -> JsResult<DVec3> {
    let p = DVec3::new(x, y, z);
    if !p.is_finite() {
        return Err(Error::argument(format!("point must be finite, got ({x}, {y}, {z})")).into());
    }
    Ok(p)
}

/// The whole descent from the point closest to (x, y, z), as `TraceResult` JSON.
#[wasm_bindgen]
pub fn trace(surface: &RawSurface, x: f64, y: f64, z: f64, options_json: &str) -> JsResult<String> {
    let options = JsOptions::parse(options_json)?;
    let track = timed_trace(
        &surface.inner,
        finite_point(x, y, z)?,
        &options.walk()?,
        &options.speed()?,
        options.max_time()?,
    )?;
    Ok(serde_json::to_string(&TraceJson::from(&track)).unwrap_or_default())
}

/// `TraceResult` in web/src/core/walk.ts, fields in the documented order.
#[derive(serde::Serialize)]
struct TraceJson {
    start: [f64; 3],
    points: Vec<[f64; 3]>,
    speeds: Vec<f64>,
    length: f64,
    time: f64,
    stop: Stop,
    steps: u32,
}

impl From<&TimedTrack> for TraceJson {
    fn from(track: &TimedTrack) -> Self {
        Self {
            start: track.start.to_array(),
            points: track.points.iter().map(|p| p.to_array()).collect(),
            speeds: track.speeds.clone(),
            length: track.length,
            time: track.time,
            stop: track.stop,
            steps: track.steps,
        }
    }
}

/// `[{uri, path, byteLength}]` of the external buffers a glTF names, as JSON:
/// hosts fetch exactly these paths, decoded once, here.
#[wasm_bindgen(js_name = externalBuffersJson)]
pub fn external_buffers_json(bytes: &[u8]) -> JsResult<String> {
    let buffers = load::external_buffers(bytes)?;
    Ok(serde_json::to_string(&buffers).unwrap_or_default())
}

/// The default surface options (`weldTolerance`, `maxTriangles`), as JSON.
#[wasm_bindgen(js_name = defaultSurfaceOptionsJson)]
pub fn default_surface_options_json() -> String {
    JsSurfaceOptions::defaults_json()
}

/// The default `BleedingOptions`, as JSON: one source of truth for the defaults.
#[wasm_bindgen(js_name = defaultBleedingOptionsJson)]
pub fn default_bleeding_options_json() -> String {
    JsOptions::from(&StreamOptions::default()).to_json()
}

#[wasm_bindgen]
pub struct RawBleeding {
    surface: Rc<Surface>,
    inner: Bleeding,
}

#[wasm_bindgen]
impl RawBleeding {
    #[wasm_bindgen(constructor)]
    pub fn new(surface: &RawSurface, options_json: &str) -> JsResult<RawBleeding> {
        let options = JsOptions::parse(options_json)?.stream()?;
        Ok(RawBleeding {
            surface: surface.inner.clone(),
            inner: Bleeding::new(options)?,
        })
    }

    /// The resolved options (defaults filled in), as `BleedingOptions` JSON.
    #[wasm_bindgen(js_name = optionsJson)]
    pub fn options_json(&self) -> String {
        JsOptions::from(self.inner.options()).to_json()
    }

    #[wasm_bindgen(js_name = addSource)]
    /// A wound at the surface point closest to (x, y, z); `flow_json`: `FlowOptions`
    /// (rate in mL/min, pulse, heartRate per minute, clotHalfLife s), each optional.
    pub fn add_source(&mut self, x: f64, y: f64, z: f64, flow_json: &str) -> JsResult<u32> {
        let flow = JsFlowOptions::parse(flow_json)?.flow(&self.inner.options().flow)?;
        let at = finite_point(x, y, z)?;
        Ok(self.inner.add_source_with(&self.surface, at, flow)?)
    }

    /// Where the blood is, in mL: `Ledger` JSON.
    #[wasm_bindgen(js_name = ledgerJson)]
    pub fn ledger_json(&self) -> String {
        serde_json::to_string(&self.inner.ledger()).unwrap_or_default()
    }

    /// Events since the last call: `[Event]` JSON.
    #[wasm_bindgen(js_name = takeEventsJson)]
    pub fn take_events_json(&mut self) -> String {
        serde_json::to_string(&self.inner.take_events()).unwrap_or_default()
    }

    /// The pool of a stream, or `null`: `PoolShape` JSON.
    #[wasm_bindgen(js_name = poolJson)]
    pub fn pool_json(&self, stream: f64) -> JsResult<String> {
        let pool = self.inner.pool(source_id(stream)?)?;
        Ok(serde_json::to_string(&pool).unwrap_or_default())
    }

    /// Falling drops: `[x, y, z, vx, vy, vz, volume (mL)]` each.
    #[wasm_bindgen(js_name = fallingDrops)]
    pub fn falling_drops(&self) -> Vec<f64> {
        let drops = self.inner.falling_drops();
        let each = |(p, v, volume): (DVec3, DVec3, f64)| {
            let mut d = [0.0; 7];
            d[..3].copy_from_slice(&p.to_array());
            d[3..6].copy_from_slice(&v.to_array());
            d[6] = volume * 1e6;
            d
        };
        drops.into_iter().flat_map(each).collect()
    }

    /// Simulation time, seconds.
    pub fn time(&self) -> f64 {
        self.inner.time()
    }

    #[wasm_bindgen(js_name = woundCount)]
    pub fn wound_count(&self) -> u32 {
        self.inner.wound_count()
    }

    #[wasm_bindgen(js_name = sourceCount)]
    pub fn source_count(&self) -> u32 {
        self.inner.source_count()
    }

    pub fn step(&mut self, dt: f64) -> JsResult<()> {
        Ok(self.inner.step(&self.surface, dt)?)
    }

    #[wasm_bindgen(js_name = setGravity)]
    pub fn set_gravity(&mut self, x: f64, y: f64, z: f64) -> JsResult<()> {
        Ok(self.inner.set_gravity(&self.surface, DVec3::new(x, y, z))?)
    }

    /// New balls of one source: centre xyz and normal xyz each.
    #[wasm_bindgen(js_name = takeNewBalls)]
    pub fn take_new_balls(&mut self, source: f64) -> JsResult<Vec<f32>> {
        let balls = self.inner.take_new_balls(source_id(source)?)?;
        Ok(balls.iter().flat_map(ball_floats).collect())
    }

    /// New balls of every source that has some: `[source, x, y, z, nx, ny, nz]` each.
    #[wasm_bindgen(js_name = takeAllNewBalls)]
    pub fn take_all_new_balls(&mut self) -> Vec<f32> {
        let taken = self.inner.take_all_new_balls();
        let count: usize = taken.iter().map(|(_, balls)| balls.len()).sum();
        let mut out = Vec::with_capacity(count * (BALL_FLOATS + 1));
        for (id, balls) in taken {
            for b in balls {
                out.push(id as f32);
                out.extend(ball_floats(b));
            }
        }
        out
    }

    /// `[x, y, z, vx, vy, vz, speed, nx, ny, nz, travelled, stopCode, radius]`.
    pub fn droplet(&self, source: f64) -> JsResult<Vec<f64>> {
        Ok(droplet_array(&self.inner.droplet(source_id(source)?)?))
    }

    /// Balls held by all sources together.
    #[wasm_bindgen(js_name = ballCount)]
    pub fn ball_count(&self) -> u32 {
        self.inner.ball_count() as u32
    }

    pub fn clear(&mut self) {
        self.inner.clear();
    }

    /// Suction at (x, y, z) within `radius` m, up to `max_ml`: `Removed` JSON (mL).
    pub fn suction(
        &mut self,
        x: f64,
        y: f64,
        z: f64,
        radius: f64,
        max_ml: f64,
    ) -> JsResult<String> {
        let at = DVec3::new(x, y, z);
        let removed = self.inner.suction(&self.surface, at, radius, max_ml)?;
        Ok(serde_json::to_string(&removed).unwrap_or_default())
    }

    /// Gauze at (x, y, z) within `radius` m, soaking up to `capacity_ml`: `Removed` JSON.
    pub fn blot(
        &mut self,
        x: f64,
        y: f64,
        z: f64,
        radius: f64,
        capacity_ml: f64,
    ) -> JsResult<String> {
        let at = DVec3::new(x, y, z);
        let removed = self.inner.blot(&self.surface, at, radius, capacity_ml)?;
        Ok(serde_json::to_string(&removed).unwrap_or_default())
    }

    pub fn press(&mut self, source: f64, factor: f64) -> JsResult<()> {
        Ok(self
            .inner
            .press(&self.surface, source_id(source)?, factor)?)
    }

    pub fn release(&mut self, source: f64) -> JsResult<()> {
        Ok(self.inner.release(&self.surface, source_id(source)?)?)
    }

    pub fn clip(&mut self, source: f64) -> JsResult<()> {
        Ok(self.inner.clip(&self.surface, source_id(source)?)?)
    }

    pub fn cauterize(&mut self, source: f64) -> JsResult<()> {
        Ok(self.inner.cauterize(&self.surface, source_id(source)?)?)
    }

    /// Removes a wound with its blood: `Removed` JSON.
    #[wasm_bindgen(js_name = removeSource)]
    pub fn remove_source(&mut self, source: f64) -> JsResult<String> {
        let removed = self
            .inner
            .remove_source(&self.surface, source_id(source)?)?;
        Ok(serde_json::to_string(&removed).unwrap_or_default())
    }

    /// Balls taken away since the last call, as `takeAllNewBalls` gave them.
    #[wasm_bindgen(js_name = takeRemovedBalls)]
    pub fn take_removed_balls(&mut self) -> Vec<f32> {
        let taken = self.inner.take_removed_balls();
        let mut out = Vec::with_capacity(taken.len() * (BALL_FLOATS + 1));
        for (id, ball) in &taken {
            out.push(*id as f32);
            out.extend(ball_floats(ball));
        }
        out
    }

    /// Every wound: `[SourceInfo]` JSON.
    #[wasm_bindgen(js_name = sourcesJson)]
    pub fn sources_json(&self) -> String {
        serde_json::to_string(&self.inner.sources()).unwrap_or_default()
    }

    /// The wound cut nearest (x, y, z) within `radius`: its id, or undefined.
    #[wasm_bindgen(js_name = sourceAt)]
    pub fn source_at(&self, x: f64, y: f64, z: f64, radius: f64) -> JsResult<Option<u32>> {
        Ok(self.inner.source_at(DVec3::new(x, y, z), radius)?)
    }
}

/// The flow presets: `[{name, label, rate, pulse, heartRate, clotHalfLife}]` JSON
/// (mL/min, beats/min, s; clotHalfLife 0: never clots).
#[wasm_bindgen(js_name = flowPresetsJson)]
pub fn flow_presets_json() -> String {
    let presets: Vec<serde_json::Value> = FLOW_PRESETS
        .iter()
        .map(|p| {
            let mut v = serde_json::to_value(JsFlowOptions::from_flow(&p.flow)).unwrap_or_default();
            if let Some(map) = v.as_object_mut() {
                map.insert("name".into(), p.name.into());
                map.insert("label".into(), p.label.into());
            }
            v
        })
        .collect();
    serde_json::to_string(&presets).unwrap_or_default()
}

/// `{thresholds, names}` of the VIBe grades, as JSON.
#[wasm_bindgen(js_name = vibeScaleJson)]
pub fn vibe_scale_json() -> String {
    serde_json::json!({ "thresholds": VIBE_THRESHOLDS, "names": VIBE_NAMES }).to_string()
}

/// Floats per ball: centre, normal, width and depth (m), volume (µL), born (s).
/// Matches `BALL_STRIDE` in web/src/core/stream.ts.
const BALL_FLOATS: usize = 10;

fn ball_floats(b: &Ball) -> [f32; BALL_FLOATS] {
    let [x, y, z] = b.centre.as_vec3().to_array();
    let [nx, ny, nz] = b.normal.as_vec3().to_array();
    let volume = (b.volume * 1e9) as f32;
    [
        x,
        y,
        z,
        nx,
        ny,
        nz,
        b.width as f32,
        b.depth as f32,
        volume,
        b.born as f32,
    ]
}

fn droplet_array(d: &Droplet) -> Vec<f64> {
    let mut out = Vec::with_capacity(14);
    out.extend(d.position.to_array());
    out.extend(d.velocity.to_array());
    out.push(d.speed);
    out.extend(d.normal.to_array());
    out.push(d.travelled);
    out.push(stop_code(d.stop));
    out.push(d.radius);
    out.push(d.volume * 1e6);
    out
}

/// Stop reasons by the code `droplet` reports (0: still moving). JavaScript reads
/// the names from `stopNamesJson`, so the codes have one source.
const STOPS: [Stop; 8] = [
    Stop::Minimum,
    Stop::Flat,
    Stop::Boundary,
    Stop::MaxSteps,
    Stop::MaxLength,
    Stop::MaxTime,
    Stop::Overhang,
    Stop::Dry,
];

pub(crate) fn stop_code(stop: Option<Stop>) -> f64 {
    stop.and_then(|s| STOPS.iter().position(|&t| t == s))
        .map_or(0.0, |i| (i + 1) as f64)
}

/// `[null, "minimum", …]`: the stop reason of each code `droplet` reports.
#[wasm_bindgen(js_name = stopNamesJson)]
pub fn stop_names_json() -> String {
    let names: Vec<Option<Stop>> = std::iter::once(None).chain(STOPS.map(Some)).collect();
    serde_json::to_string(&names).unwrap_or_default()
}
