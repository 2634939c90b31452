//! Run-up (engine-order) response: for each engine speed of a sweep, the steady-state speed
//! amplitude at chosen nodes for each engine order, and their total (paper section 4.2.3, figs.
//! 13-16).
//!
//! Order `k` is the torque `A_k(rpm) sin(k theta + phi_k)` at the excitation node (`theta` the
//! crank angle, as in the scenario file), at the frequency `k rpm / 60` Hz; the response of each
//! node is `a_k sin(k theta + psi_k)`. Two totals are given, both documented in the output:
//! - `rss = sqrt(sum a_k²)`: the amplitude of one sinusoid with the same RMS value as the
//!   multi-order signal (distinct orders are orthogonal over an engine cycle); the default
//!   total, the one plotted;
//! - `sum = sum a_k`: an upper bound of the peak fluctuation, reached when the phases align.

use super::{ForcedResponse, FrequencyError, HarmonicOptions, Method, check_damping, node_index};
use crate::assembly::Assembly;
use crate::laws::Configuration;
use faer::c64;
use serde::Deserialize;
use std::f64::consts::PI;

/// The `format` value of a run-up spec file.
pub const FORMAT: &str = "driveline-runup/1";

/// Torque amplitude of one order against engine speed.
#[derive(Debug, Clone, PartialEq)]
pub enum Amplitude {
    /// The same at every speed, N·m.
    Constant(f64),
    /// Table of (rpm, N·m), rpm strictly ascending; linear interpolation, constant beyond the
    /// first and last rows.
    Table(Vec<(f64, f64)>),
}

impl Amplitude {
    /// The amplitude at `rpm`.
    pub fn at(&self, rpm: f64) -> f64 {
        match self {
            Amplitude::Constant(a) => *a,
            Amplitude::Table(t) => {
                let (first, last) = (t[0], t[t.len() - 1]);
                if rpm <= first.0 {
                    return first.1;
                }
                if rpm >= last.0 {
                    return last.1;
                }
                let i = t.partition_point(|&(r, _)| r <= rpm);
                let ((r0, a0), (r1, a1)) = (t[i - 1], t[i]);
                a0 + (a1 - a0) * (rpm - r0) / (r1 - r0)
            }
        }
    }
}

/// One engine order of the excitation.
#[derive(Debug, Clone, PartialEq)]
pub struct Order {
    /// Order `k` (> 0): cycles per crankshaft revolution.
    pub order: f64,
    /// Torque amplitude, N·m.
    pub amplitude: Amplitude,
    /// Phase `phi_k`, rad.
    pub phase: f64,
}

/// A validated run-up spec (`driveline-runup/1`).
#[derive(Debug, Clone, PartialEq)]
pub struct RunupSpec {
    /// Engine speeds of the sweep, rpm, ascending.
    pub rpm: Vec<f64>,
    /// Node where the torque acts (`None`: the model's input node).
    pub excitation_node: Option<String>,
    /// The orders.
    pub orders: Vec<Order>,
    /// Nodes whose response is reported.
    pub outputs: Vec<String>,
    /// Modal damping ratio on every elastic mode.
    pub modal_damping: f64,
    /// Configuration in the `Configuration::parse` syntax.
    pub configuration: String,
    /// Solver.
    pub method: Method,
    /// Modes kept by the modal method (all when `None`).
    pub modes: Option<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpec {
    format: String,
    rpm_min: f64,
    rpm_max: f64,
    rpm_step: Option<f64>,
    count: Option<usize>,
    outputs: Vec<String>,
    modal_damping: f64,
    #[serde(default)]
    configuration: String,
    method: Option<String>,
    modes: Option<usize>,
    excitation: RawExcitation,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawExcitation {
    node: Option<String>,
    orders: Vec<RawOrder>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOrder {
    order: f64,
    amplitude: toml::Value,
    #[serde(default)]
    phase: f64,
}

impl RunupSpec {
    /// Reads a spec file.
    pub fn from_path(path: &std::path::Path) -> Result<RunupSpec, FrequencyError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| FrequencyError::SpecFile {
            file: file.clone(),
            message: format!("cannot read: {e}"),
        })?;
        RunupSpec::from_toml_str(&text, &file)
    }

    /// Parses and validates a spec; `file` names it in errors.
    pub fn from_toml_str(text: &str, file: &str) -> Result<RunupSpec, FrequencyError> {
        let err = |message: String| FrequencyError::SpecFile {
            file: file.to_string(),
            message,
        };
        let table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| err(e.to_string()))?;
        match table.get("format") {
            Some(toml::Value::String(f)) if f == FORMAT => {}
            Some(v) => {
                return Err(err(format!(
                    "field 'format': expected \"{FORMAT}\", found {v}"
                )));
            }
            None => return Err(err(format!("field 'format': missing (\"{FORMAT}\")"))),
        }
        let raw: RawSpec = table
            .try_into()
            .map_err(|e: toml::de::Error| err(e.message().to_string()))?;
        let field = |name: &str, reason: String| err(format!("field '{name}': {reason}"));
        debug_assert_eq!(raw.format, FORMAT);
        if !(raw.rpm_min > 0.0 && raw.rpm_min.is_finite()) {
            return Err(field(
                "rpm_min",
                format!("{} must be positive", raw.rpm_min),
            ));
        }
        if !(raw.rpm_max >= raw.rpm_min && raw.rpm_max.is_finite()) {
            return Err(field(
                "rpm_max",
                format!(
                    "{} must not be below rpm_min ({})",
                    raw.rpm_max, raw.rpm_min
                ),
            ));
        }
        let span = raw.rpm_max - raw.rpm_min;
        let rpm: Vec<f64> = match (raw.rpm_step, raw.count) {
            (Some(step), None) => {
                if !(step > 0.0 && step.is_finite()) {
                    return Err(field("rpm_step", format!("{step} must be positive")));
                }
                let n = (span / step * (1.0 + 1e-12)).floor() as usize + 1;
                (0..n).map(|i| raw.rpm_min + i as f64 * step).collect()
            }
            (None, Some(n)) => {
                if n < 2 {
                    return Err(field("count", format!("{n} speeds: need at least 2")));
                }
                (0..n)
                    .map(|i| raw.rpm_min + span * i as f64 / (n - 1) as f64)
                    .collect()
            }
            _ => {
                return Err(field(
                    "rpm_step",
                    "give exactly one of rpm_step and count".into(),
                ));
            }
        };
        if rpm.len() > 1_000_000 {
            return Err(field("rpm_step", "more than 1000000 speeds".into()));
        }
        check_damping("modal_damping", raw.modal_damping).map_err(|e| err(e.to_string()))?;
        let method = match raw.method.as_deref() {
            None => Method::Modal,
            Some(m) => Method::parse("method", m).map_err(|e| err(e.to_string()))?,
        };
        if raw.outputs.is_empty() {
            return Err(field("outputs", "no output node".into()));
        }
        if raw.excitation.orders.is_empty() {
            return Err(field("excitation.orders", "no order".into()));
        }
        let mut orders = Vec::new();
        for (i, o) in raw.excitation.orders.into_iter().enumerate() {
            let name = |key: &str| format!("excitation.orders[{i}].{key}");
            if !(o.order > 0.0 && o.order.is_finite()) {
                return Err(field(
                    &name("order"),
                    format!("{} must be positive", o.order),
                ));
            }
            if !o.phase.is_finite() {
                return Err(field(&name("phase"), "not a finite number".into()));
            }
            let amplitude =
                amplitude(&o.amplitude).map_err(|reason| field(&name("amplitude"), reason))?;
            orders.push(Order {
                order: o.order,
                amplitude,
                phase: o.phase,
            });
        }
        Ok(RunupSpec {
            rpm,
            excitation_node: raw.excitation.node,
            orders,
            outputs: raw.outputs,
            modal_damping: raw.modal_damping,
            configuration: raw.configuration,
            method,
            modes: raw.modes,
        })
    }
}

/// Reads an amplitude: a number, or a table `[[rpm, N·m], ...]`.
fn amplitude(value: &toml::Value) -> Result<Amplitude, String> {
    let number = |v: &toml::Value| match v {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    };
    let checked = |a: f64| {
        if a >= 0.0 && a.is_finite() {
            Ok(a)
        } else {
            Err(format!("amplitude {a} must be finite and >= 0"))
        }
    };
    let expected = "expected a number (N·m) or a table [[rpm, N·m], ...]";
    if let Some(a) = number(value) {
        return Ok(Amplitude::Constant(checked(a)?));
    }
    let toml::Value::Array(rows) = value else {
        return Err(expected.into());
    };
    let mut table = Vec::new();
    for row in rows {
        let pair = match row {
            toml::Value::Array(p) if p.len() == 2 => (number(&p[0]), number(&p[1])),
            _ => (None, None),
        };
        let (Some(r), Some(a)) = pair else {
            return Err(format!("row {row}: {expected}"));
        };
        if let Some(&(last, _)) = table.last()
            && r.partial_cmp(&last) != Some(std::cmp::Ordering::Greater)
        {
            return Err(format!(
                "rpm {r} after {last}: rows must be in ascending rpm"
            ));
        }
        table.push((r, checked(a)?));
    }
    if table.is_empty() {
        return Err(format!("empty table: {expected}"));
    }
    Ok(Amplitude::Table(table))
}

/// Result of a run-up.
#[derive(Debug, Clone, PartialEq)]
pub struct RunupResult {
    /// Engine speeds, rpm.
    pub rpm: Vec<f64>,
    /// The orders.
    pub orders: Vec<f64>,
    /// Output node names.
    pub nodes: Vec<String>,
    /// `amplitude[node][order][speed]`: speed amplitude, rad/s (m/s on translation nodes).
    pub amplitude: Vec<Vec<Vec<f64>>>,
    /// `phase[node][order][speed]`: `psi_k` of the response `a_k sin(k theta + psi_k)`, rad.
    pub phase: Vec<Vec<Vec<f64>>>,
    /// `rss[node][speed]`: root sum of squares of the order amplitudes.
    pub rss: Vec<Vec<f64>>,
    /// `sum[node][speed]`: sum of the order amplitudes (peak upper bound).
    pub sum: Vec<Vec<f64>>,
}

/// A run-up set up on one configuration: the unit response at the output nodes is prepared
/// once (modes and modal participations for the modal method).
#[derive(Debug)]
pub struct Runup {
    spec: RunupSpec,
    nodes: Vec<String>,
    response: ForcedResponse,
    out: Vec<c64>,
}

impl Runup {
    /// Resolves the spec against the assembly and computes the modes.
    pub fn new(assembly: &Assembly, spec: &RunupSpec) -> Result<Runup, FrequencyError> {
        let configuration = Configuration::parse(assembly, &spec.configuration).map_err(|e| {
            FrequencyError::BadValue {
                field: "configuration".into(),
                reason: e.to_string(),
            }
        })?;
        let at = match &spec.excitation_node {
            Some(name) => node_index(assembly, "excitation.node", name)?,
            None => assembly.input,
        };
        let outputs = spec
            .outputs
            .iter()
            .map(|name| node_index(assembly, "outputs", name))
            .collect::<Result<Vec<_>, _>>()?;
        let options = HarmonicOptions {
            modal_damping: spec.modal_damping,
            method: spec.method,
            modes: spec.modes,
        };
        let response =
            ForcedResponse::new(assembly, &configuration, &options, &[(at, 1.0)], &outputs)?;
        Ok(Runup {
            spec: spec.clone(),
            nodes: spec.outputs.clone(),
            out: vec![c64::new(0.0, 0.0); outputs.len()],
            response,
        })
    }

    /// Sweeps the engine speeds.
    pub fn sweep(&mut self) -> Result<RunupResult, FrequencyError> {
        let (n_node, n_order, n_rpm) = (
            self.nodes.len(),
            self.spec.orders.len(),
            self.spec.rpm.len(),
        );
        let mut amplitude = vec![vec![vec![0.0; n_rpm]; n_order]; n_node];
        let mut phase = amplitude.clone();
        for (k, order) in self.spec.orders.iter().enumerate() {
            for (s, &rpm) in self.spec.rpm.iter().enumerate() {
                let f = order.order * rpm / 60.0;
                self.response.solve(f, &mut self.out)?;
                let torque = order.amplitude.at(rpm);
                for (node, x) in self.out.iter().enumerate() {
                    let (a, p) = super::speed(2.0 * PI * f, *x);
                    amplitude[node][k][s] = torque * a;
                    phase[node][k][s] = wrap(p + order.phase);
                }
            }
        }
        let total = |f: fn(&[f64]) -> f64| -> Vec<Vec<f64>> {
            amplitude
                .iter()
                .map(|per_order| {
                    (0..n_rpm)
                        .map(|s| f(&per_order.iter().map(|a| a[s]).collect::<Vec<_>>()))
                        .collect()
                })
                .collect()
        };
        let rss = total(|a| a.iter().map(|x| x * x).sum::<f64>().sqrt());
        let sum = total(|a| a.iter().sum());
        Ok(RunupResult {
            rpm: self.spec.rpm.clone(),
            orders: self.spec.orders.iter().map(|o| o.order).collect(),
            nodes: self.nodes.clone(),
            amplitude,
            phase,
            rss,
            sum,
        })
    }
}

/// Angle in (-pi, pi].
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI { w - 2.0 * PI } else { w }
}
