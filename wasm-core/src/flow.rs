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

    /// The rate `t` seconds after the cut averaged over a heartbeat: Q·e^(−λt).
    pub fn mean_rate_at(&self, t: f64) -> f64 {
        self.rate * (-self.decay() * t).exp()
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

/// A bleed a clinician names: what a cut of that kind bleeds. The groove's
/// width follows from the rate through the thin-film model (a faster flow runs
/// wider), so a preset needs no width of its own.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowPreset {
    /// "capillary", "venous" or "arterial-pulsatile".
    pub name: &'static str,
    pub label: &'static str,
    pub flow: SourceFlow,
}

/// The presets, rates in the middle of their VIBe band (see `VIBE_THRESHOLDS`):
/// a capillary ooze of 2 mL/min (grade 1, "capillary-like": it wells up again
/// within a minute or two after blotting) that clots with a 3 min half-life (a
/// skin bleeding time is 2–7 min); a venous bleed of 8 mL/min (grade 2,
/// "continuous flow, venule-like"), clotting slowly (10 min); an arterial bleed
/// of 40 mL/min (grade 3, "spurting, non-central artery") that pulses at 72
/// beats/min and does not stop by itself.
pub const FLOW_PRESETS: [FlowPreset; 3] = [
    FlowPreset {
        name: "capillary",
        label: "capillary ooze",
        flow: SourceFlow {
            rate: 2.0 * ML_PER_MIN,
            pulse: 0.0,
            heart_rate: 72.0 / 60.0,
            clot_half_life: 180.0,
        },
    },
    FlowPreset {
        name: "venous",
        label: "venous bleed",
        flow: SourceFlow {
            rate: 8.0 * ML_PER_MIN,
            pulse: 0.0,
            heart_rate: 72.0 / 60.0,
            clot_half_life: 600.0,
        },
    },
    FlowPreset {
        name: "arterial-pulsatile",
        label: "arterial (pulsing)",
        flow: SourceFlow {
            rate: 40.0 * ML_PER_MIN,
            pulse: 0.9,
            heart_rate: 72.0 / 60.0,
            clot_half_life: f64::INFINITY,
        },
    },
];

/// mL/min above which a bleed is VIBe grade 1, 2, 3 and 4: the Validated
/// Intraoperative Bleeding scale's rates of blood loss (Lewis et al., Surgery
/// 2017;161:771; as tabled in Int J Spine Surg 2022;16(4):740): ≤ 1 none,
/// 1–5 mild (ooze, capillary-like), 5–10 moderate (continuous flow,
/// venule/arteriole-like), 10–50 severe (controllable spurting, non-central
/// vessels), > 50 life-threatening (central vessels). The scale is judged by
/// eye; here a bleed's grade is that of its rate alone.
pub const VIBE_THRESHOLDS: [f64; 4] = [1.0, 5.0, 10.0, 50.0];

/// Names of the grades 0 to 4.
pub const VIBE_NAMES: [&str; 5] = ["none", "mild", "moderate", "severe", "life-threatening"];

/// The VIBe grade (0–4) of a bleed of `rate_ml_min` mL/min.
pub fn vibe_grade(rate_ml_min: f64) -> u8 {
    VIBE_THRESHOLDS.iter().filter(|&&t| rate_ml_min > t).count() as u8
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

    #[test]
    fn grades_follow_the_vibe_rates_and_the_presets_are_valid() {
        let grades: Vec<u8> = [0.0, 1.0, 1.01, 5.0, 7.0, 10.0, 30.0, 50.0, 51.0, f64::NAN]
            .iter()
            .map(|&r| vibe_grade(r))
            .collect();
        assert_eq!(grades, [0, 0, 1, 1, 2, 2, 3, 3, 4, 0]);
        let preset_grades: Vec<u8> = FLOW_PRESETS
            .iter()
            .map(|p| {
                p.flow.validate().unwrap();
                vibe_grade(p.flow.rate / ML_PER_MIN)
            })
            .collect();
        assert_eq!(preset_grades, [1, 2, 3]);
    }
}
