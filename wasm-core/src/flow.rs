//! How much blood a wound gives over time: a rate in m³/s that clots away with a
//! half-life and, for an arterial bleed, pulses with the heart. Volumes are the
//! exact integral of the rate, so any split of the same time bleeds the same.

use crate::error::{Error, Result};
use std::f64::consts::{LN_2, TAU};

/// One mL/min in m³/s.
pub const ML_PER_MIN: f64 = 1e-6 / 60.0;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SourceFlow {
    /// m³/s at the cut (before clotting).
    pub rate: f64,
    /// 0 for a steady (venous, capillary) bleed; up to 1 for spurts that stop between beats.
    pub pulse: f64,
    /// Beats per second.
    pub heart_rate: f64,
    /// Seconds for the rate to halve as the wound clots (infinite: never).
    pub clot_half_life: f64,
}

impl Default for SourceFlow {
    /// A capillary ooze: 2 mL/min, steady, clotting with a 10 min half-life.
    fn default() -> Self {
        Self {
            rate: 2.0 * ML_PER_MIN,
            pulse: 0.0,
            heart_rate: 72.0 / 60.0,
            clot_half_life: 600.0,
        }
    }
}

impl SourceFlow {
    pub fn validate(&self) -> Result<()> {
        if !(self.rate.is_finite() && self.rate >= 0.0 && self.rate <= 1e-3) {
            return Err(Error::argument(format!(
                "rate must be in [0, 60000] mL/min, got {} mL/min",
                self.rate / ML_PER_MIN
            )));
        }
        if !(0.0..=1.0).contains(&self.pulse) {
            return Err(Error::argument(format!(
                "pulse must be in [0, 1], got {}",
                self.pulse
            )));
        }
        if !(self.heart_rate > 0.0 && self.heart_rate <= 10.0) {
            return Err(Error::argument(format!(
                "heartRate must be in (0, 600] beats/min, got {}",
                self.heart_rate * 60.0
            )));
        }
        if self.clot_half_life.is_nan() || self.clot_half_life <= 0.0 {
            return Err(Error::argument(format!(
                "clotHalfLife must be positive (s) or Infinity, got {}",
                self.clot_half_life
            )));
        }
        Ok(())
    }

    fn decay(&self) -> f64 {
        if self.clot_half_life.is_finite() {
            LN_2 / self.clot_half_life
        } else {
            0.0
        }
    }

    /// The rate `t` seconds after the cut: Q·e^(−λt)·(1 + A·sin(ωt)).
    pub fn rate_at(&self, t: f64) -> f64 {
        let w = TAU * self.heart_rate;
        self.rate * (-self.decay() * t).exp() * (1.0 + self.pulse * (w * t).sin())
    }

    /// Volume bled from the cut up to `t`: the integral of `rate_at` from 0.
    pub fn bled_by(&self, t: f64) -> f64 {
        let (l, w) = (self.decay(), TAU * self.heart_rate);
        let e = (-l * t).exp();
        let steady = if l > 0.0 { (1.0 - e) / l } else { t };
        let pulsed = (w - e * (l * (w * t).sin() + w * (w * t).cos())) / (l * l + w * w);
        self.rate * (steady + self.pulse * pulsed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bled_volume_is_the_integral_of_the_rate() {
        let flow = SourceFlow {
            pulse: 0.8,
            ..SourceFlow::default()
        };
        let (mut sum, h) = (0.0, 1e-4);
        for k in 0..200_000 {
            sum += flow.rate_at((k as f64 + 0.5) * h) * h;
        }
        assert!((sum - flow.bled_by(20.0)).abs() < 1e-9 * flow.bled_by(20.0) + 1e-18);
        let half = flow.bled_by(600.0) / flow.rate;
        let never = SourceFlow {
            clot_half_life: f64::INFINITY,
            pulse: 0.0,
            ..flow
        };
        assert!((never.bled_by(600.0) / never.rate - 600.0).abs() < 1e-9);
        assert!(half < 600.0 && half > 400.0, "clotting slows it: {half}");
    }
}
