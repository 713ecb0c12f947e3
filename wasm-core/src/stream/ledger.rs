//! Where the blood is: the volume ledger and the events a simulation reports.

use crate::walk::Stop;

/// Every volume in millilitres. `bled` equals on_tissue + in_flight + on_floor +
/// lost + suctioned + blotted + removed.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Ledger {
    /// Out of every wound since its cut.
    pub bled: f64,
    /// In the grooves (the laid balls).
    pub groove: f64,
    /// In the front droplets.
    pub fronts: f64,
    /// In pools on the tissue.
    pub pools: f64,
    /// In drops hanging from overhangs and edges.
    pub hanging: f64,
    /// groove + fronts + pools + hanging.
    pub on_tissue: f64,
    /// In drops falling.
    pub in_flight: f64,
    /// Landed on the floor.
    pub on_floor: f64,
    /// Dripped off into nothing.
    pub lost: f64,
    /// Taken by suction.
    pub suctioned: f64,
    /// Soaked up by gauze.
    pub blotted: f64,
    /// Taken away with cuts that were removed (undone).
    pub removed: f64,
}

impl Ledger {
    /// The ledger's imbalance, relative to what bled (0 when nothing has).
    pub fn imbalance(&self) -> f64 {
        let rest = self.on_tissue
            + self.in_flight
            + self.on_floor
            + self.lost
            + self.suctioned
            + self.blotted
            + self.removed;
        if self.bled > 0.0 {
            (self.bled - rest).abs() / self.bled
        } else {
            rest.abs()
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EventKind {
    /// A wound starts bleeding (a stream starts at it).
    Cut,
    /// A front stopped (`stop` says why).
    Stop,
    /// A stopped front started a pool.
    Pool,
    /// A full pool overflows at its rim: a new stream starts there.
    Spill,
    /// A drop let go of an overhang or an edge.
    Drip,
    /// A falling drop landed on the organ: a new stream starts there.
    Land,
    /// A falling drop landed on the floor.
    Floor,
    /// A falling drop fell past everything.
    Lost,
    /// A pool or stopped front runs again after gravity turned.
    Drain,
    /// A wound's rate fell below 5 % of its first: it has clotted.
    Clot,
    /// Suction took blood within `radius` of `position` (`volume`: mL taken).
    Suction,
    /// Gauze soaked up blood within `radius` of `position`.
    Gauze,
    /// Pressure held on a wound: its rate is scaled by `factor` while held.
    Pressure,
    /// Pressure released: the wound bleeds at its own rate again.
    Release,
    /// A wound clipped: it bleeds no more.
    Clip,
    /// A wound burnt shut (`position`: the burn mark): it bleeds no more.
    Cautery,
    /// A cut removed with its blood (`volume`: mL taken away with it).
    Remove,
    /// A cleared stretch of groove starts re-forming from its upstream end.
    Reform,
    /// A re-forming stream reached the end of its stretch: it joins the flow below.
    Rejoin,
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Event {
    /// Simulation time, seconds.
    pub time: f64,
    pub kind: EventKind,
    /// The stream it concerns (for a cut, the stream it starts); `NONE` for a
    /// suction or gauze (they take from any stream), written `null` in JSON.
    #[serde(serialize_with = "id_or_null")]
    pub stream: u32,
    /// The wound the blood came from; `NONE` where there is none.
    #[serde(serialize_with = "id_or_null")]
    pub source: u32,
    pub position: [f64; 3],
    /// mL: of the drop, the spill, the pool so far.
    pub volume: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stop: Option<Stop>,
    /// For suction and gauze: the radius, meters.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// For pressure: what the rate is scaled by.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub factor: Option<f64>,
}

/// Marks an event's stream or source as none (a tool's event).
pub const NONE: u32 = u32::MAX;

/// An id, or `null` for `NONE` (the page must not read 4294967295 as a stream).
fn id_or_null<S: serde::Serializer>(id: &u32, to: S) -> std::result::Result<S::Ok, S::Error> {
    if *id == NONE {
        to.serialize_none()
    } else {
        to.serialize_u32(*id)
    }
}

/// m³ → mL.
pub fn ml(volume: f64) -> f64 {
    volume * 1e6
}
