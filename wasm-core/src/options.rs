//! Options as JavaScript passes them (camelCase JSON, every field optional),
//! turned into the core's typed, validated options.
//!
//! Absent means default; anything present must be valid. `null` (what JSON
//! makes of NaN and Infinity) is an error naming the option, and so is an
//! option the object being made does not use.

use crate::error::{Error, Result};
use crate::film::WidthModel;
use crate::flow::{SourceFlow, ML_PER_MIN};
use crate::load::LoadLimits;
use crate::speed::{SpeedLaw, SpeedModel};
use crate::stream::{Floor, StreamLimits, StreamOptions};
use crate::surface::SurfaceOptions;
use crate::units::UnitChoice;
use crate::walk::WalkOptions;
use glam::DVec3;
use serde::{Deserialize, Serialize};
use serde_json::Value;

#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct JsOptions {
    pub c1: Option<f64>,
    pub c2: Option<f64>,
    pub speed_model: Option<SpeedModel>,
    pub drag: Option<f64>,
    pub gravity: Option<[f64; 3]>,
    pub max_steps: Option<u32>,
    pub max_length: Option<f64>,
    pub max_time: Option<f64>,
    pub ball_radius: Option<f64>,
    pub ball_spacing: Option<f64>,
    pub droplet_radius: Option<f64>,
    pub max_balls_per_step: Option<u32>,
    pub max_balls: Option<u32>,
    /// "thin-film" (default) or "fixed" (the paper's ball radius).
    pub width_model: Option<WidthModel>,
    /// Degrees.
    pub contact_angle: Option<f64>,
    pub detach_bond: Option<f64>,
    /// The default flow of new sources (see `JsFlowOptions`).
    pub rate: Option<f64>,
    pub pulse: Option<f64>,
    pub heart_rate: Option<f64>,
    pub clot_half_life: Option<f64>,
    pub floor: Option<JsFloor>,
}

/// A wound's flow as JavaScript gives it: mL/min, beats per minute, seconds.
#[derive(Debug, Default, Clone, Copy, Deserialize, Serialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct JsFlowOptions {
    pub rate: Option<f64>,
    pub pulse: Option<f64>,
    pub heart_rate: Option<f64>,
    /// Seconds; 0 means the wound never clots.
    pub clot_half_life: Option<f64>,
}

#[derive(Debug, Clone, Copy, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct JsFloor {
    pub point: [f64; 3],
    pub normal: [f64; 3],
}

impl JsFlowOptions {
    pub fn parse(json: &str) -> Result<Self> {
        parse_object(json, "flow")
    }

    /// The flow, anything left out as in `base`.
    pub fn flow(&self, base: &SourceFlow) -> Result<SourceFlow> {
        let clot = self
            .clot_half_life
            .map(|h| if h == 0.0 { f64::INFINITY } else { h });
        let flow = SourceFlow {
            rate: self.rate.map_or(base.rate, |r| r * ML_PER_MIN),
            pulse: self.pulse.unwrap_or(base.pulse),
            heart_rate: self.heart_rate.map_or(base.heart_rate, |h| h / 60.0),
            clot_half_life: clot.unwrap_or(base.clot_half_life),
        };
        flow.validate()?;
        Ok(flow)
    }

    /// The flow as JavaScript reads it (mL/min, beats/min, 0: never clots).
    pub fn from_flow(flow: &SourceFlow) -> Self {
        Self {
            rate: Some(flow.rate / ML_PER_MIN),
            pulse: Some(flow.pulse),
            heart_rate: Some(flow.heart_rate * 60.0),
            clot_half_life: Some(if flow.clot_half_life.is_finite() {
                flow.clot_half_life
            } else {
                0.0
            }),
        }
    }
}

/// Options of `Surface.fromBytes` / `fromArrays`.
#[derive(Debug, Default, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct JsSurfaceOptions {
    pub weld_tolerance: Option<f64>,
    pub max_triangles: Option<u32>,
    /// "m" (default), "cm", "mm" or "auto".
    pub units: Option<String>,
}

/// Parses an options object, refusing `null` anywhere with the option's name.
fn parse_object<T: for<'de> Deserialize<'de> + Default>(json: &str, what: &str) -> Result<T> {
    if json.trim().is_empty() {
        return Ok(T::default());
    }
    let value: Value = serde_json::from_str(json)
        .map_err(|e| Error::argument(format!("bad {what} options: {e}")))?;
    let Value::Object(map) = &value else {
        return Err(Error::argument(format!("{what} options must be an object")));
    };
    for (name, v) in map {
        let is_null = |v: &Value| v.is_null();
        if v.is_null() || v.as_array().is_some_and(|a| a.iter().any(is_null)) {
            return Err(Error::argument(format!(
                "option {name} is not a finite value (NaN, Infinity, null or undefined in an array)"
            )));
        }
    }
    serde_json::from_value(value).map_err(|e| Error::argument(format!("bad {what} options: {e}")))
}

impl JsSurfaceOptions {
    pub fn parse(json: &str) -> Result<Self> {
        parse_object(json, "surface")
    }

    pub fn defaults_json() -> String {
        serde_json::json!({
            "weldTolerance": SurfaceOptions::default().weld_tolerance,
            "maxTriangles": LoadLimits::default().max_triangles,
            "units": "m",
        })
        .to_string()
    }

    pub fn surface(&self) -> Result<SurfaceOptions> {
        let weld_tolerance = self
            .weld_tolerance
            .unwrap_or(SurfaceOptions::default().weld_tolerance);
        if !(weld_tolerance.is_finite() && weld_tolerance >= 0.0) {
            return Err(Error::argument(format!(
                "weldTolerance must be >= 0, got {weld_tolerance}"
            )));
        }
        let units = match &self.units {
            Some(text) => UnitChoice::parse(text)?,
            None => UnitChoice::default(),
        };
        Ok(SurfaceOptions {
            weld_tolerance,
            units,
        })
    }

    pub fn limits(&self) -> Result<LoadLimits> {
        let d = LoadLimits::default();
        let max_triangles = self.max_triangles.map_or(d.max_triangles, |m| m as usize);
        if max_triangles == 0 {
            return Err(Error::argument("maxTriangles must be at least 1"));
        }
        Ok(LoadLimits { max_triangles })
    }
}

/// Options only `Bleeding` uses, and options only `trace` uses.
const BLEEDING_ONLY: [&str; 13] = [
    "ballRadius",
    "ballSpacing",
    "dropletRadius",
    "maxBallsPerStep",
    "maxBalls",
    "widthModel",
    "contactAngle",
    "detachBond",
    "rate",
    "pulse",
    "heartRate",
    "clotHalfLife",
    "floor",
];
const TRACE_ONLY: [&str; 2] = ["maxLength", "maxTime"];

impl JsOptions {
    pub fn parse(json: &str) -> Result<Self> {
        parse_object(json, "")
    }

    /// Names of the fields that are set.
    fn set_fields(&self) -> Vec<String> {
        match serde_json::to_value(self) {
            Ok(Value::Object(map)) => map
                .into_iter()
                .filter(|(_, v)| !v.is_null())
                .map(|(k, _)| k)
                .collect(),
            _ => Vec::new(),
        }
    }

    fn refuse(&self, names: &[&str], user: &str, owner: &str) -> Result<()> {
        let set = self.set_fields();
        match names.iter().find(|n| set.iter().any(|s| s == *n)) {
            Some(name) => Err(Error::argument(format!(
                "option {name} is not used by {user} (it is an option of {owner})"
            ))),
            None => Ok(()),
        }
    }

    fn flow_options(&self) -> JsFlowOptions {
        JsFlowOptions {
            rate: self.rate,
            pulse: self.pulse,
            heart_rate: self.heart_rate,
            clot_half_life: self.clot_half_life,
        }
    }

    pub fn speed(&self) -> Result<SpeedLaw> {
        let d = SpeedLaw::default();
        SpeedLaw::new(
            self.c1.unwrap_or(d.c1),
            self.c2.unwrap_or(d.c2),
            self.speed_model.unwrap_or(d.model),
            self.drag.unwrap_or(d.drag),
        )
    }

    /// The options of `trace` (refusing those only `Bleeding` uses).
    pub fn walk(&self) -> Result<WalkOptions> {
        self.refuse(&BLEEDING_ONLY, "trace", "Bleeding")?;
        self.walk_common()
    }

    fn walk_common(&self) -> Result<WalkOptions> {
        let d = WalkOptions::default();
        let max_length = self.max_length.unwrap_or(d.max_length);
        if max_length.is_nan() || max_length <= 0.0 {
            return Err(Error::argument(format!(
                "maxLength must be positive, got {max_length}"
            )));
        }
        // Gravity is checked where it is used: `timed_trace` and `StreamOptions::validate`.
        Ok(WalkOptions {
            gravity: self.gravity.map(DVec3::from).unwrap_or(d.gravity),
            max_steps: self.max_steps.unwrap_or(d.max_steps),
            max_length,
        })
    }

    pub fn max_time(&self) -> Result<f64> {
        let max_time = self.max_time.unwrap_or(f64::INFINITY);
        if max_time.is_nan() || max_time <= 0.0 {
            return Err(Error::argument(format!(
                "maxTime must be positive, got {max_time}"
            )));
        }
        Ok(max_time)
    }

    /// The options of `Bleeding` (refusing those only `trace` uses).
    pub fn stream(&self) -> Result<StreamOptions> {
        self.refuse(&TRACE_ONLY, "Bleeding", "trace")?;
        let walk = self.walk_common()?;
        let d = StreamOptions::with_ball_radius(
            self.ball_radius
                .unwrap_or(StreamOptions::default().ball_radius),
        );
        let limits = StreamLimits {
            max_balls_per_step: self
                .max_balls_per_step
                .unwrap_or(d.limits.max_balls_per_step),
            max_balls: self.max_balls.unwrap_or(d.limits.max_balls),
        };
        let floor = self.floor.map(|f| Floor {
            point: DVec3::from(f.point),
            normal: DVec3::from(f.normal),
        });
        let options = StreamOptions {
            speed: self.speed()?,
            gravity: walk.gravity,
            ball_spacing: self.ball_spacing.unwrap_or(d.ball_spacing),
            droplet_radius: self.droplet_radius.unwrap_or(d.droplet_radius),
            max_steps: walk.max_steps,
            limits,
            width_model: self.width_model.unwrap_or(d.width_model),
            contact_angle: self.contact_angle.map_or(d.contact_angle, f64::to_radians),
            detach_bond: self.detach_bond.unwrap_or(d.detach_bond),
            flow: self.flow_options().flow(&d.flow)?,
            floor,
            ..d
        };
        options.validate()?;
        Ok(options)
    }
}

impl From<&StreamOptions> for JsOptions {
    fn from(o: &StreamOptions) -> Self {
        let flow = JsFlowOptions::from_flow(&o.flow);
        Self {
            c1: Some(o.speed.c1),
            c2: Some(o.speed.c2),
            speed_model: Some(o.speed.model),
            drag: Some(o.speed.drag),
            gravity: Some(o.gravity.to_array()),
            max_steps: Some(o.max_steps),
            ball_radius: Some(o.ball_radius),
            ball_spacing: Some(o.ball_spacing),
            droplet_radius: Some(o.droplet_radius),
            max_balls_per_step: Some(o.limits.max_balls_per_step),
            max_balls: Some(o.limits.max_balls),
            width_model: Some(o.width_model),
            contact_angle: Some(o.contact_angle.to_degrees()),
            detach_bond: Some(o.detach_bond),
            rate: flow.rate,
            pulse: flow.pulse,
            heart_rate: flow.heart_rate,
            clot_half_life: flow.clot_half_life,
            floor: o.floor.map(|f| JsFloor {
                point: f.point.to_array(),
                normal: f.normal.to_array(),
            }),
            ..Self::default()
        }
    }
}

impl JsOptions {
    /// Only the fields that are set.
    pub fn to_json(&self) -> String {
        let mut value = serde_json::to_value(self).unwrap_or_default();
        if let Some(map) = value.as_object_mut() {
            map.retain(|_, v| !v.is_null());
        }
        value.to_string()
    }
}
