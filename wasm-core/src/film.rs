//! The rivulet's cross-section from its flow (thin-film flow down an incline):
//!
//!   q = ρ·g·sinα·h³·w / (3μ)
//!
//! with a circular-cap profile of contact angle θ: h = (w/2)·tan(θ/2), so
//! w = (3μq / (ρ g sinα c³))^(1/4), c = tan(θ/2)/2. A heavier bleed is wider
//! and thicker (w ∝ q^¼), a steeper face thinner (w ∝ sinα^−¼). The profile's
//! area, ≈ (2/3)·w·h for a flat cap, sets the volume a length of groove holds.

/// Blood, at body temperature.
pub const DENSITY: f64 = 1060.0;
pub const VISCOSITY: f64 = 3.5e-3;
pub const SURFACE_TENSION: f64 = 0.052;
pub const GRAVITY: f64 = 9.81;

/// How the groove's cross-section is chosen.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WidthModel {
    /// From the flow and the slope (the default).
    ThinFilm,
    /// The paper's: every ball of `ballRadius`.
    Fixed,
}

/// Width and depth (height) of the groove, meters, and its area, m².
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Section {
    pub width: f64,
    pub depth: f64,
}

impl Section {
    pub fn area(&self) -> f64 {
        2.0 / 3.0 * self.width * self.depth
    }

    /// The thin-film section carrying `flow` m³/s down a slope of tangent `k`,
    /// for contact angle `theta` (radians). A gentle slope is floored at 1° so a
    /// near-flat face gives a wide, finite film.
    pub fn thin_film(flow: f64, k: f64, theta: f64) -> Section {
        let sin = (k / (1.0 + k * k).sqrt()).max(1f64.to_radians().sin());
        let c = (theta / 2.0).tan() / 2.0;
        let width =
            (3.0 * VISCOSITY * flow.max(0.0) / (DENSITY * GRAVITY * sin * c.powi(3))).powf(0.25);
        Section {
            width,
            depth: c * width,
        }
    }

    /// The paper's fixed tube of `radius` (flattened to a cap of the same aspect).
    pub fn fixed(radius: f64, theta: f64) -> Section {
        let width = 2.0 * radius;
        Section {
            width,
            depth: (theta / 2.0).tan() / 2.0 * width,
        }
    }

    /// The same profile holding only `area`: narrower and shallower alike.
    pub fn with_area(&self, area: f64) -> Section {
        let full = self.area();
        if full <= 0.0 || area >= full {
            return *self;
        }
        let s = (area.max(0.0) / full).sqrt();
        Section {
            width: self.width * s,
            depth: self.depth * s,
        }
    }
}

/// Volume at which a drop hanging with `pull` (the fraction of gravity pulling it
/// off the surface, 1 under a ceiling or at an edge) detaches: its Bond number
/// ρ·g·pull·R²/γ (R the radius of a sphere of its volume) reaches
/// `bond`·(1 − cos θ): a larger contact angle or a weaker pull holds more.
pub fn detach_volume(pull: f64, theta: f64, bond: f64) -> f64 {
    let critical = bond * (1.0 - theta.cos());
    let radius = (critical * SURFACE_TENSION / (DENSITY * GRAVITY * pull.max(1e-3))).sqrt();
    4.0 / 3.0 * std::f64::consts::PI * radius.powi(3)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn doubling_the_flow_widens_by_the_fourth_root_of_two() {
        let theta = 40f64.to_radians();
        let one = Section::thin_film(2.0 * crate::flow::ML_PER_MIN, 1.0, theta);
        let two = Section::thin_film(4.0 * crate::flow::ML_PER_MIN, 1.0, theta);
        assert!((two.width / one.width - 2f64.powf(0.25)).abs() < 1e-12);
        assert!(one.width > 1e-3 && one.width < 3e-3, "{} m", one.width);
        let steep = Section::thin_film(2.0 * crate::flow::ML_PER_MIN, 10.0, theta);
        assert!(steep.width < one.width);
    }

    #[test]
    fn a_drop_of_blood_detaches_at_about_a_twentieth_of_a_millilitre() {
        let v = detach_volume(1.0, 40f64.to_radians(), 4.5);
        assert!(v > 0.03e-6 && v < 0.08e-6, "{} mL", v * 1e6);
        assert!(detach_volume(0.5, 40f64.to_radians(), 4.5) > v);
    }
}
