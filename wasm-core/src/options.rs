//! Options as JavaScript passes them (camelCase JSON, every field optional),
//! turned into the core's typed, validated options.

use crate::error::{Error, Result};
use crate::speed::{SpeedLaw, SpeedModel};
use crate::stream::StreamOptions;
use crate::walk::WalkOptions;
use glam::DVec3;
use serde::{Deserialize, Serialize};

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
}

impl JsOptions {
    pub fn parse(json: &str) -> Result<Self> {
        if json.trim().is_empty() {
            return Ok(Self::default());
        }
        serde_json::from_str(json).map_err(|e| Error::argument(format!("bad options: {e}")))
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

    pub fn walk(&self) -> Result<WalkOptions> {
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

    pub fn stream(&self) -> Result<StreamOptions> {
        let walk = self.walk()?;
        let d = StreamOptions::with_ball_radius(
            self.ball_radius
                .unwrap_or(StreamOptions::default().ball_radius),
        );
        let options = StreamOptions {
            speed: self.speed()?,
            gravity: walk.gravity,
            ball_spacing: self.ball_spacing.unwrap_or(d.ball_spacing),
            droplet_radius: self.droplet_radius.unwrap_or(d.droplet_radius),
            max_steps: walk.max_steps,
            ..d
        };
        options.validate()?;
        Ok(options)
    }
}

impl From<&StreamOptions> for JsOptions {
    fn from(o: &StreamOptions) -> Self {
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
