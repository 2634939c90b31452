//! The summary of a scenario run, typed: what `driveline transient --json` prints (its fields
//! in this order, the same names) and what a library caller reads.

use super::SolverKind;
use serde::{Serialize, Serializer};

/// Values by name in the model's order, serialized as one JSON object.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Named<T>(pub Vec<(String, T)>);

impl<T> Named<T> {
    /// The value of `name`.
    pub fn get(&self, name: &str) -> Option<&T> {
        self.0.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }
}

impl<T: Serialize> Serialize for Named<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_map(self.0.iter().map(|(n, v)| (n, v)))
    }
}

/// The summary of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    /// The model's name.
    pub model: String,
    /// The scenario's file.
    pub scenario: String,
    /// The solver that ran.
    pub solver: SolverKind,
    /// Simulated time, s.
    pub duration: f64,
    /// Nominal step, s.
    pub step: f64,
    /// Internal steps taken.
    pub steps: u64,
    /// Coordinates of the last basis.
    pub basis_dimension: usize,
    /// Changes of a coupling's state.
    pub configuration_switches: u64,
    /// Bases built (one per configuration met).
    pub basis_count: usize,
    /// The configuration at the end, described (`clutch=drive2,mesh2=contact,...`).
    pub final_configuration: String,
    /// The engine's warnings.
    pub warnings: Vec<String>,
    /// The largest magnitude of each element's torque (N·m) or force (N) over the run.
    pub peak_torques: Named<f64>,
    /// Surging (`summary.kind = "surging"`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub surging: Option<Surging>,
    /// Back-out phases (`summary.kind = "backout"`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub backout: Option<Backout>,
    /// Rattle (`summary.kind = "rattle"`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rattle: Option<Rattle>,
}

/// The surging oscillation of a node's speed after the tip-in.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Surging {
    /// The node measured.
    pub node: String,
    /// Whether the speed was averaged over each engine cycle first (under the engine model).
    pub cycle_mean: bool,
    /// Start of the measured window, s.
    pub window_start: f64,
    /// Measured frequency, Hz (None: no oscillation found).
    pub frequency_hz: Option<f64>,
    /// Full cycles between the first and the last zero crossing.
    pub cycles: Option<f64>,
    /// Largest deviation from the trend, rpm.
    pub amplitude_rpm: Option<f64>,
    /// The configuration at the end, described.
    pub loaded_configuration: String,
    /// The first elastic natural frequency of that configuration, Hz.
    pub first_natural_frequency_hz: Option<f64>,
    /// `(measured - natural) / natural`.
    pub relative_difference: Option<f64>,
}

/// A node's speed over one phase of a back-out scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedPhase {
    /// Start of the phase, s.
    pub from: f64,
    /// End of the phase, s.
    pub to: f64,
    /// Speed at the start, rpm.
    pub rpm_start: f64,
    /// Speed at the end, rpm.
    pub rpm_end: f64,
    /// Lowest speed in the phase, rpm.
    pub rpm_min: f64,
    /// Highest speed in the phase, rpm.
    pub rpm_max: f64,
}

/// Back-out: the phases between the summary's times, per node.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Backout {
    /// Each node's phases.
    pub phases: Named<Vec<SpeedPhase>>,
}

/// One backlash mesh's impacts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshRattle {
    /// Contacts closed from the gap in the window.
    pub impacts: u64,
    /// Impacts per second of the window.
    pub impacts_per_second: f64,
    /// The largest contact force of an impact, N.
    pub largest_impact_force_n: f64,
}

/// Rattle: per backlash mesh, its impacts in the window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rattle {
    /// Start of the window, s.
    pub window_start: f64,
    /// Its length, s.
    pub window: f64,
    /// Each mesh's impacts.
    pub meshes: Named<MeshRattle>,
}
