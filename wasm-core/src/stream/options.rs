//! The options of a `Bleeding`: the paper's walk and balls, the blood's
//! physics, and the limits that keep its memory bounded.

use super::drops::Floor;
use crate::error::{Error, Result};
use crate::film::WidthModel;
use crate::flow::SourceFlow;
use crate::speed::SpeedLaw;
use crate::walk::{unit_direction, WalkOptions};
use glam::DVec3;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StreamOptions {
    pub speed: SpeedLaw,
    /// Gravity for new sources (model space of the surface).
    pub gravity: DVec3,
    /// Groove ball radius, meters.
    pub ball_radius: f64,
    /// Distance between consecutive balls; at most `ball_radius / 3` for a smooth groove.
    pub ball_spacing: f64,
    /// The front droplet is larger than the groove balls (paper §1.3).
    pub droplet_radius: f64,
    pub max_steps: u32,
    pub limits: StreamLimits,
    /// How the groove's cross-section is set: from the flow (default) or fixed.
    pub width_model: WidthModel,
    /// Radians: the blood's contact angle on wet tissue (default 40°).
    pub contact_angle: f64,
    /// Tunes when a hanging drop lets go (see `film::detach_volume`; default 4.5).
    pub detach_bond: f64,
    /// The bleed of new sources unless they say otherwise.
    pub flow: SourceFlow,
    /// A plane drops land on, if the host gives one.
    pub floor: Option<Floor>,
}

/// Sizes the options and the caller's steps control, checked before allocating.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StreamLimits {
    /// Balls one `step` may lay across all sources (default 100,000).
    pub max_balls_per_step: u32,
    /// Balls held in total across all sources (default 2,000,000: about 96 MB).
    pub max_balls: u32,
}

impl Default for StreamLimits {
    fn default() -> Self {
        Self {
            max_balls_per_step: 100_000,
            max_balls: 2_000_000,
        }
    }
}

/// Default front droplet radius, in groove ball radii.
const DROPLET_SCALE: f64 = 1.6;

impl Default for StreamOptions {
    fn default() -> Self {
        Self::with_ball_radius(0.002)
    }
}

impl StreamOptions {
    /// Defaults for balls of `ball_radius`: spacing r/4, front droplet 1.6 r.
    pub fn with_ball_radius(ball_radius: f64) -> Self {
        Self {
            speed: SpeedLaw::default(),
            gravity: WalkOptions::default().gravity,
            ball_radius,
            ball_spacing: ball_radius / 4.0,
            droplet_radius: ball_radius * DROPLET_SCALE,
            max_steps: WalkOptions::default().max_steps,
            limits: StreamLimits::default(),
            width_model: WidthModel::ThinFilm,
            contact_angle: 40f64.to_radians(),
            detach_bond: 4.5,
            flow: SourceFlow::default(),
            floor: None,
        }
    }

    pub fn validate(&self) -> Result<()> {
        if !(self.ball_radius.is_finite() && self.ball_radius > 0.0) {
            return Err(Error::argument(format!(
                "ballRadius must be positive, got {}",
                self.ball_radius
            )));
        }
        if !(self.ball_spacing > 0.0 && self.ball_spacing <= self.ball_radius / 3.0 + 1e-12) {
            return Err(Error::argument(format!(
                "ballSpacing must be in (0, ballRadius/3 = {}], got {}",
                self.ball_radius / 3.0,
                self.ball_spacing
            )));
        }
        if self.limits.max_balls_per_step == 0 || self.limits.max_balls == 0 {
            return Err(Error::argument(
                "maxBallsPerStep and maxBalls must be at least 1",
            ));
        }
        if !(self.droplet_radius.is_finite() && self.droplet_radius > 0.0) {
            return Err(Error::argument(format!(
                "dropletRadius must be positive, got {}",
                self.droplet_radius
            )));
        }
        if !(self.contact_angle > 0.0 && self.contact_angle < std::f64::consts::PI) {
            return Err(Error::argument(format!(
                "contactAngle must be in (0, 180) degrees, got {}",
                self.contact_angle.to_degrees()
            )));
        }
        if !(self.detach_bond > 0.0 && self.detach_bond <= 1e3) {
            return Err(Error::argument(format!(
                "detachBond must be in (0, 1000], got {}",
                self.detach_bond
            )));
        }
        if let Some(floor) = &self.floor {
            if !(floor.point.is_finite() && unit_direction(floor.normal).is_some()) {
                return Err(Error::argument(
                    "floor needs a finite point and a nonzero normal",
                ));
            }
        }
        self.flow.validate()?;
        check_gravity(self.gravity)
    }
}

pub fn check_gravity(g: DVec3) -> Result<()> {
    if unit_direction(g).is_none() {
        return Err(Error::argument(format!(
            "gravity must be a nonzero finite vector, got {g:?}"
        )));
    }
    Ok(())
}
