//! Speed (paper §1.2): how fast the front droplet runs on each face or edge.
//!
//! The paper's closed form `v = c1·exp(-c2/(k+1))`, k = tan(dip), is the default;
//! the inertial form it approximates (speed relaxing toward that terminal speed
//! at a rate set by the drag) can be chosen instead.

use crate::error::{Error, Result};

#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpeedModel {
    ClosedForm,
    Inertial,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedLaw {
    /// m/s: the limit on a vertical face.
    pub c1: f64,
    /// Dimensionless: how much gentle slopes slow the blood.
    pub c2: f64,
    pub model: SpeedModel,
    /// 1/s: relaxation rate of the inertial model (larger = reaches terminal speed sooner).
    pub drag: f64,
}

impl Default for SpeedLaw {
    /// Tuned for a 10–20 cm organ: ~2.6 cm/s on a 45° face, 4 cm/s near vertical.
    fn default() -> Self {
        Self {
            c1: 0.04,
            c2: 0.8,
            model: SpeedModel::ClosedForm,
            drag: 8.0,
        }
    }
}

impl SpeedLaw {
    /// Bounded so that every speed is positive and every time finite: c1 in
    /// [1e-9, 1000] m/s, c2 in [0, 100], drag in (0, 1e6] 1/s.
    pub fn new(c1: f64, c2: f64, model: SpeedModel, drag: f64) -> Result<Self> {
        if !(1e-9..=1000.0).contains(&c1) {
            return Err(Error::argument(format!(
                "c1 must be a speed in [1e-9, 1000] m/s, got {c1}"
            )));
        }
        if !(0.0..=100.0).contains(&c2) {
            return Err(Error::argument(format!(
                "c2 must be in [0, 100] (larger stops blood on every slope), got {c2}"
            )));
        }
        if !(drag > 0.0 && drag <= 1e6) {
            return Err(Error::argument(format!(
                "drag must be in (0, 1e6] 1/s, got {drag}"
            )));
        }
        Ok(Self {
            c1,
            c2,
            model,
            drag,
        })
    }

    /// Terminal speed on a face or edge whose descent has slope `k` = tan(dip) ≥ 0.
    pub fn terminal(&self, k: f64) -> f64 {
        let k = k.max(0.0);
        if k.is_infinite() {
            return self.c1;
        }
        self.c1 * (-self.c2 / (k + 1.0)).exp()
    }

    /// The speed after `t` seconds on a piece whose terminal speed is `terminal`,
    /// entered at speed `v0`.
    pub fn speed_after(&self, v0: f64, terminal: f64, t: f64) -> f64 {
        match self.model {
            SpeedModel::ClosedForm => terminal,
            SpeedModel::Inertial => terminal + (v0 - terminal) * (-self.drag * t).exp(),
        }
    }

    /// Distance covered in `t` seconds on that piece (the integral of `speed_after`).
    pub fn distance_after(&self, v0: f64, terminal: f64, t: f64) -> f64 {
        match self.model {
            SpeedModel::ClosedForm => terminal * t,
            SpeedModel::Inertial => {
                // -exp_m1 is 1 − e^(−drag·t) without cancelling for tiny t.
                (terminal * t + (v0 - terminal) * -(-self.drag * t).exp_m1() / self.drag).max(0.0)
            }
        }
    }

    /// Time to cover `distance` on that piece, or None if it never gets there
    /// (the inertial droplet slowing toward a zero terminal speed).
    pub fn time_to_cover(&self, v0: f64, terminal: f64, distance: f64) -> Option<f64> {
        if distance <= 0.0 {
            return Some(0.0);
        }
        match self.model {
            SpeedModel::ClosedForm => (terminal > 0.0).then(|| distance / terminal),
            SpeedModel::Inertial => self.inertial_time_to_cover(v0, terminal, distance),
        }
    }

    /// Distance is increasing in t, so bisection on a bracket always converges.
    fn inertial_time_to_cover(&self, v0: f64, terminal: f64, distance: f64) -> Option<f64> {
        let reach = |t: f64| self.distance_after(v0, terminal, t) - distance;
        // Enough: distance_after(t) >= terminal·t − terminal/drag, however slow it starts.
        let mut high = distance / terminal.max(f64::MIN_POSITIVE) + 1.0 / self.drag;
        let mut tries = 0;
        while reach(high) < 0.0 {
            high *= 2.0;
            tries += 1;
            if tries > 64 || !high.is_finite() {
                return None;
            }
        }
        let mut low = 0.0;
        for _ in 0..64 {
            let mid = 0.5 * (low + high);
            if reach(mid) < 0.0 {
                low = mid;
            } else {
                high = mid;
            }
        }
        Some(high)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_matches_the_paper_at_flat_45_degrees_and_vertical() {
        let law = SpeedLaw {
            c1: 0.05,
            c2: 1.0,
            ..SpeedLaw::default()
        };
        assert!((law.terminal(0.0) - 0.05 * (-1.0f64).exp()).abs() < 1e-15);
        assert!((law.terminal(1.0) - 0.05 * (-0.5f64).exp()).abs() < 1e-15);
        assert!((law.terminal(f64::INFINITY) - 0.05).abs() < 1e-15);
        assert!(law.terminal(1e9) < 0.05 && law.terminal(1e9) > 0.0499);
    }

    #[test]
    fn steeper_is_faster_with_diminishing_returns() {
        let law = SpeedLaw::default();
        let speeds: Vec<f64> = [0.0, 0.5, 1.0, 2.0, 4.0, 8.0]
            .iter()
            .map(|&k| law.terminal(k))
            .collect();
        let gains: Vec<f64> = speeds.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(
            gains.iter().all(|&g| g > 0.0),
            "speed must rise with slope: {speeds:?}"
        );
        assert!(
            gains[3] < gains[2] && gains[4] < gains[3],
            "gains must shrink: {gains:?}"
        );
    }

    #[test]
    fn inertial_speed_relaxes_to_terminal_faster_with_more_drag() {
        let slow = SpeedLaw {
            model: SpeedModel::Inertial,
            drag: 2.0,
            ..SpeedLaw::default()
        };
        let fast = SpeedLaw { drag: 20.0, ..slow };
        let terminal = slow.terminal(1.0);
        let (a, b) = (
            slow.speed_after(0.0, terminal, 0.1),
            fast.speed_after(0.0, terminal, 0.1),
        );
        assert!(a < b && b < terminal);
        assert!((slow.speed_after(0.0, terminal, 10.0) - terminal).abs() < 1e-6);
    }

    #[test]
    fn time_to_cover_inverts_distance_after() {
        let law = SpeedLaw {
            model: SpeedModel::Inertial,
            ..SpeedLaw::default()
        };
        let terminal = law.terminal(0.7);
        for v0 in [0.0, 0.01, 0.2] {
            let t = law.time_to_cover(v0, terminal, 0.03).expect("reachable");
            assert!((law.distance_after(v0, terminal, t) - 0.03).abs() < 1e-12);
        }
        let closed = SpeedLaw::default();
        assert_eq!(closed.time_to_cover(0.0, 0.0, 1.0), None);
    }

    #[test]
    fn bad_constants_are_refused_with_a_message() {
        let err = SpeedLaw::new(-1.0, 1.0, SpeedModel::ClosedForm, 1.0).unwrap_err();
        assert!(err.message.contains("c1"));
        assert!(SpeedLaw::new(0.05, f64::NAN, SpeedModel::ClosedForm, 1.0).is_err());
        assert!(SpeedLaw::new(0.05, 1.0, SpeedModel::Inertial, 0.0).is_err());
    }
}
