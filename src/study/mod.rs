//! Parameter studies: variants of one model by its FMU parameter names (a full grid or a
//! Latin hypercube), each run through the study's transient scenarios and modal
//! configurations, measured by the study's metrics. One variant is one independent
//! computation ([`Study::run_variant`]): a caller runs them in any order or in parallel and
//! gets the same numbers.

use crate::assembly::Assembly;
use crate::fmi::variables::{Binding, Param, VariableTable};
use crate::frequency::runup::{Runup, RunupResult, RunupSpec};
use crate::laws::Configuration;
use crate::model::{Element, Model};
use crate::transient::{Scenario, SolverOptions};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};

/// Why a study file or one of its variants was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: '{field}': {reason}")]
pub struct StudyError {
    /// The study file.
    pub file: String,
    /// The field at fault (`parameter[2].name`).
    pub field: String,
    /// What is wrong.
    pub reason: String,
}

/// The levels of one varied parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum Levels {
    /// These values (a grid only).
    Values(Vec<f64>),
    /// A range: `count` evenly spaced values from `from` to `to` in a grid; sampled across
    /// it by a Latin hypercube.
    Range {
        /// Lower end.
        from: f64,
        /// Upper end.
        to: f64,
        /// Points in a grid (None under a Latin hypercube).
        count: Option<usize>,
    },
}

/// A varied parameter: its FMU name, what it sets, its unit and levels.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The FMU parameter name (`clutch.drive[2].stiffness`).
    pub name: String,
    /// What it sets.
    pub param: Param,
    /// Its unit.
    pub unit: &'static str,
    /// Its levels.
    pub levels: Levels,
}

/// How the variants are chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Design {
    /// Every combination of the parameters' levels, the first parameter varying slowest.
    Grid,
    /// `samples` variants, each parameter's range cut into `samples` strata of which every
    /// variant takes one (a random permutation per parameter) at a random point: seeded, so
    /// the same file gives the same variants.
    LatinHypercube {
        /// Variants.
        samples: usize,
        /// Seed of the generator.
        seed: u64,
    },
}

/// One analysis each variant goes through.
#[derive(Debug, Clone)]
pub enum Analysis {
    /// A transient scenario.
    Transient {
        /// Its name in the metrics.
        name: String,
        /// The scenario (its model is the study's).
        scenario: Box<Scenario>,
    },
    /// The natural frequencies of a configuration.
    Modal {
        /// Its name in the metrics.
        name: String,
        /// The configuration (`clutch=drive2`; empty: the default).
        configuration: String,
    },
    /// An engine-order run-up (the linearized response against engine speed).
    Runup {
        /// Its name in the metrics.
        name: String,
        /// The run-up specification.
        spec: Box<RunupSpec>,
    },
}

impl Analysis {
    /// Its name.
    pub fn name(&self) -> &str {
        match self {
            Analysis::Transient { name, .. }
            | Analysis::Modal { name, .. }
            | Analysis::Runup { name, .. } => name,
        }
    }
}

/// What a metric measures.
#[derive(Debug, Clone, PartialEq)]
pub enum MetricKind {
    /// The `mode`-th elastic natural frequency (1: the first), Hz (a modal analysis).
    NaturalFrequency {
        /// 1-based.
        mode: usize,
    },
    /// The surging frequency the scenario's summary measured, Hz (`summary.kind = "surging"`).
    SurgingFrequency,
    /// Highest less lowest value of a recorded channel in the window.
    PeakToPeak,
    /// Root mean square of a channel's deviation from its mean in the window.
    Rms,
    /// Largest magnitude of a channel in the window (of the recorded rows, at the scenario's
    /// output interval).
    Peak,
    /// Impacts (contacts closed from the gap) of a backlash mesh in the scenario's rattle
    /// window (`summary.kind = "rattle"`).
    Impacts,
    /// Standard deviation of a backlash mesh's force along its line of action in the window,
    /// N (SAE 2023-01-1136's rattle rating), from the recorded mesh torque over the pinion
    /// radius.
    ForceStd,
    /// The largest speed amplitude of an engine order at a node over a run-up, rad/s.
    OrderPeak {
        /// The order.
        order: f64,
    },
    /// The engine speed of that largest amplitude, rpm.
    OrderPeakRpm {
        /// The order.
        order: f64,
    },
}

/// A metric: what, of which analysis, of which channel or mesh, over which window.
#[derive(Debug, Clone, PartialEq)]
pub struct Metric {
    /// Its column name (`tip_in.flywheel.speed.peak_to_peak`).
    pub column: String,
    /// Its unit.
    pub unit: String,
    /// The analysis it reads (index into [`Study::analyses`]).
    pub analysis: usize,
    /// What it measures.
    pub kind: MetricKind,
    /// The channel (`flywheel.speed`, `clutch.torque`) or the mesh's element name.
    pub of: String,
    /// The window, s (None: the whole run).
    pub from: Option<f64>,
    /// End of the window.
    pub to: Option<f64>,
}

/// A parameter study, checked: every name resolves, every level is a number.
#[derive(Debug, Clone)]
pub struct Study {
    /// The study file, for messages.
    pub file: String,
    /// The model the variants change.
    pub model: Model,
    /// The varied parameters.
    pub parameters: Vec<Parameter>,
    /// How the variants are chosen.
    pub design: Design,
    /// The analyses of each variant.
    pub analyses: Vec<Analysis>,
    /// The metrics, the CSV's columns after the parameters.
    pub metrics: Vec<Metric>,
}

/// What one variant's analyses gave, for its metrics.
enum Outcome {
    Transient(Box<crate::transient::RunOutput>),
    Modal(Vec<f64>),
    Runup(RunupResult),
}

impl Study {
    /// The FMU parameter `name` of `model` that a study may vary: a node's inertia or mass,
    /// an element's field or a road load's (not the solver's: those are the scenario's).
    pub fn parameter(model: &Model, name: &str) -> Result<(Param, &'static str), String> {
        let table = VariableTable::new(model, &SolverOptions::default(), 1000.0, false);
        let v = table
            .by_name(name)
            .ok_or_else(|| format!("model '{}' has no parameter '{name}'", model.name))?;
        match &v.binding {
            Binding::Param(
                p @ (Param::NodeMass(_) | Param::ElementField { .. } | Param::LoadField { .. }),
            ) => Ok((p.clone(), v.unit)),
            _ => Err(format!(
                "'{name}' is not a physical parameter of the model (the solver and the initial \
                 state are the scenario's)"
            )),
        }
    }

    /// The CSV's column names with their units: the parameters, the metrics, then `error`.
    pub fn columns(&self) -> Vec<String> {
        let with_unit = |name: &str, unit: &str| {
            if unit.is_empty() {
                name.to_string()
            } else {
                format!("{name} [{unit}]")
            }
        };
        self.parameters
            .iter()
            .map(|p| with_unit(&p.name, p.unit))
            .chain(self.metrics.iter().map(|m| with_unit(&m.column, &m.unit)))
            .chain(std::iter::once("error".to_string()))
            .collect()
    }

    /// The variants: per variant, the value of each parameter in order.
    pub fn variants(&self) -> Vec<Vec<f64>> {
        let grid_levels = |p: &Parameter| -> Vec<f64> {
            match &p.levels {
                Levels::Values(v) => v.clone(),
                Levels::Range { from, to, count } => {
                    let n = count.unwrap_or(1);
                    if n == 1 {
                        return vec![*from];
                    }
                    (0..n)
                        .map(|k| from + (to - from) * k as f64 / (n - 1) as f64)
                        .collect()
                }
            }
        };
        match self.design {
            Design::Grid => {
                let mut variants = vec![Vec::new()];
                for p in &self.parameters {
                    let levels = grid_levels(p);
                    variants = variants
                        .into_iter()
                        .flat_map(|v| {
                            levels.iter().map(move |&x| {
                                let mut next = v.clone();
                                next.push(x);
                                next
                            })
                        })
                        .collect();
                }
                variants
            }
            Design::LatinHypercube { samples, seed } => {
                let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
                let mut variants = vec![Vec::with_capacity(self.parameters.len()); samples];
                for p in &self.parameters {
                    let (from, to) = match p.levels {
                        Levels::Range { from, to, .. } => (from, to),
                        Levels::Values(_) => unreachable!("checked: a hypercube samples ranges"),
                    };
                    let mut strata: Vec<usize> = (0..samples).collect();
                    strata.shuffle(&mut rng);
                    for (v, &k) in variants.iter_mut().zip(&strata) {
                        let u: f64 = rng.random();
                        v.push(from + (to - from) * (k as f64 + u) / samples as f64);
                    }
                }
                variants
            }
        }
    }

    /// Runs one variant (`values` of the parameters): its metrics, or why it could not run
    /// (an invalid combination, a failed run), named.
    pub fn run_variant(&self, values: &[f64]) -> Result<Vec<f64>, String> {
        let settings: Vec<(&Param, f64)> = self
            .parameters
            .iter()
            .map(|p| &p.param)
            .zip(values.iter().copied())
            .collect();
        let model =
            crate::fmi::variables::apply_parameters(&self.model, &settings).map_err(|e| {
                let set: Vec<String> = self
                    .parameters
                    .iter()
                    .zip(values)
                    .map(|(p, v)| format!("{} = {v}", p.name))
                    .collect();
                format!("with {}: {e}", set.join(", "))
            })?;
        let mut outcomes = Vec::with_capacity(self.analyses.len());
        for analysis in &self.analyses {
            outcomes.push(match analysis {
                Analysis::Transient { name, scenario } => {
                    let run_model = scenario.apply_to(&model).map_err(|e| e.to_string())?;
                    let out = crate::transient::run(
                        &run_model,
                        scenario,
                        scenario.solver_options(),
                        &mut |_| {},
                    )
                    .map_err(|e| format!("{name}: {e}"))?;
                    Outcome::Transient(Box::new(out))
                }
                Analysis::Modal {
                    name,
                    configuration,
                } => {
                    let failed = |e: String| format!("{name}: {e}");
                    let asm = Assembly::new(&model).map_err(|e| failed(e.to_string()))?;
                    let cfg = Configuration::parse(&asm, configuration)
                        .map_err(|e| failed(e.to_string()))?;
                    let modes =
                        crate::modal::solve(&asm, &cfg, None).map_err(|e| failed(e.to_string()))?;
                    let rigid = modes.rigid_body_count();
                    Outcome::Modal(modes.frequencies_hz().split_off(rigid))
                }
                Analysis::Runup { name, spec } => {
                    let failed = |e: String| format!("{name}: {e}");
                    let asm = Assembly::new(&model).map_err(|e| failed(e.to_string()))?;
                    let result = Runup::new(&asm, spec)
                        .and_then(|mut r| r.sweep())
                        .map_err(|e| failed(e.to_string()))?;
                    Outcome::Runup(result)
                }
            });
        }
        self.metrics
            .iter()
            .map(|m| measure(m, &outcomes[m.analysis], &model))
            .collect()
    }
}

/// A metric's value from its analysis's outcome (NaN where the run shows none: no surging
/// found, a mode beyond the model's).
fn measure(metric: &Metric, outcome: &Outcome, model: &Model) -> Result<f64, String> {
    match (outcome, &metric.kind) {
        (Outcome::Modal(f), MetricKind::NaturalFrequency { mode }) => {
            Ok(f.get(mode - 1).copied().unwrap_or(f64::NAN))
        }
        (Outcome::Transient(out), MetricKind::SurgingFrequency) => Ok(out
            .summary
            .surging
            .as_ref()
            .and_then(|s| s.frequency_hz)
            .unwrap_or(f64::NAN)),
        (Outcome::Transient(out), MetricKind::Impacts) => Ok(out
            .summary
            .rattle
            .as_ref()
            .and_then(|r| r.meshes.get(&metric.of))
            .map_or(f64::NAN, |m| m.impacts as f64)),
        (Outcome::Transient(out), kind)
            if !matches!(
                kind,
                MetricKind::NaturalFrequency { .. }
                    | MetricKind::OrderPeak { .. }
                    | MetricKind::OrderPeakRpm { .. }
            ) =>
        {
            let rec = &out.recording;
            let channel = match kind {
                MetricKind::ForceStd => format!("{}.torque", metric.of),
                _ => metric.of.clone(),
            };
            let time = rec.column("time").expect("every recording has its time");
            let values = rec
                .column(&channel)
                .ok_or_else(|| format!("the run records no channel '{channel}'"))?;
            let from = metric.from.unwrap_or(f64::NEG_INFINITY);
            let to = metric.to.unwrap_or(f64::INFINITY);
            let window: Vec<f64> = time
                .iter()
                .zip(&values)
                .filter(|(t, _)| **t >= from && **t <= to)
                .map(|(_, x)| *x)
                .collect();
            if window.is_empty() {
                return Ok(f64::NAN);
            }
            let n = window.len() as f64;
            let mean = window.iter().sum::<f64>() / n;
            let deviation = (window.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
            Ok(match kind {
                MetricKind::PeakToPeak => {
                    window.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                        - window.iter().copied().fold(f64::INFINITY, f64::min)
                }
                MetricKind::Rms => deviation,
                MetricKind::Peak => window.iter().fold(0.0f64, |m, x| m.max(x.abs())),
                MetricKind::ForceStd => deviation / pinion_radius(model, &metric.of),
                _ => unreachable!("the modal metric on a transient is refused at reading"),
            })
        }
        (
            Outcome::Runup(r),
            MetricKind::OrderPeak { order } | MetricKind::OrderPeakRpm { order },
        ) => {
            let node = r.nodes.iter().position(|n| *n == metric.of);
            let k = r.orders.iter().position(|o| o == order);
            let (Some(node), Some(k)) = (node, k) else {
                unreachable!("checked: a node and an order of the run-up")
            };
            let amplitudes = &r.amplitude[node][k];
            let (at, peak) =
                amplitudes
                    .iter()
                    .enumerate()
                    .fold(
                        (0, f64::NEG_INFINITY),
                        |m, (s, &a)| if a > m.1 { (s, a) } else { m },
                    );
            Ok(match metric.kind {
                MetricKind::OrderPeak { .. } => peak,
                _ => r.rpm[at],
            })
        }
        _ => unreachable!("a metric's analysis kind is checked when the file is read"),
    }
}

/// The first radius of gear mesh `name` (the recorded mesh torque is on its first gear).
fn pinion_radius(model: &Model, name: &str) -> f64 {
    model
        .elements
        .iter()
        .find_map(|e| match e {
            Element::GearMesh(g) if g.name == name => Some(g.radii[0]),
            _ => None,
        })
        .expect("checked: a backlash mesh of the model")
}

/// Whether `channel` is a column a transient run of `model` records (other than `time`):
/// [`crate::transient::run::Channels`].
pub fn records(model: &Model, channel: &str) -> bool {
    Assembly::new(model).is_ok_and(|asm| {
        channel != "time"
            && crate::transient::run::Channels::new(model, &asm)
                .columns
                .iter()
                .any(|c| c == channel)
    })
}

/// Whether `name` is a gear mesh of `model` with backlash.
pub fn is_backlash_mesh(model: &Model, name: &str) -> bool {
    model.elements.iter().any(|e| {
        matches!(e, Element::GearMesh(g) if g.name == name && g.backlash.is_some_and(|b| b > 0.0))
    })
}
