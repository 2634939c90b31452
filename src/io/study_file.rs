//! The study file (`format = "driveline-study/1"`, TOML): read and checked into a
//! [`Study`] before any variant runs, every error naming the file and the field.

use crate::model::Model;
use crate::study::{
    Analysis, Design, Levels, Metric, MetricKind, Parameter, Study, StudyError, is_backlash_mesh,
    records,
};
use crate::transient::{Scenario, SummaryKind};
use serde::Deserialize;
use std::path::Path;

/// The format string of a study file.
pub const FORMAT: &str = "driveline-study/1";

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    format: String,
    model: String,
    #[serde(default)]
    design: Option<String>,
    #[serde(default)]
    samples: Option<usize>,
    #[serde(default)]
    seed: Option<u64>,
    #[serde(default)]
    parameter: Vec<RawParameter>,
    #[serde(default)]
    analysis: Vec<RawAnalysis>,
    #[serde(default)]
    metric: Vec<RawMetric>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawParameter {
    name: String,
    #[serde(default)]
    values: Option<Vec<f64>>,
    #[serde(default)]
    range: Option<[f64; 2]>,
    #[serde(default)]
    count: Option<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAnalysis {
    name: String,
    #[serde(default)]
    scenario: Option<String>,
    #[serde(default)]
    configuration: Option<String>,
    #[serde(default)]
    runup: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMetric {
    analysis: String,
    kind: String,
    #[serde(default)]
    of: Option<String>,
    #[serde(default)]
    mode: Option<usize>,
    #[serde(default)]
    order: Option<f64>,
    #[serde(default)]
    from: Option<f64>,
    #[serde(default)]
    to: Option<f64>,
}

impl Study {
    /// Reads and checks the study file at `path` (its model and scenarios relative to it).
    pub fn from_path(path: &Path) -> Result<Study, StudyError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| StudyError {
            file: file.clone(),
            field: "file".into(),
            reason: e.to_string(),
        })?;
        Study::from_toml_str(&text, &file, path.parent().unwrap_or(Path::new(".")))
    }

    /// Parses and checks TOML text; `file` names it, `dir` resolves its paths.
    pub fn from_toml_str(text: &str, file: &str, dir: &Path) -> Result<Study, StudyError> {
        let error = |field: &str, reason: String| StudyError {
            file: file.to_string(),
            field: field.to_string(),
            reason,
        };
        let raw: Raw = toml::from_str(text)
            .map_err(|e| error("file", crate::model::toml_syntax_message(text, &e)))?;
        if raw.format != FORMAT {
            return Err(error(
                "format",
                format!("expected \"{FORMAT}\", found \"{}\"", raw.format),
            ));
        }
        let model =
            Model::from_path(&dir.join(&raw.model)).map_err(|e| error("model", e.to_string()))?;
        let design = match raw.design.as_deref() {
            None | Some("grid") => {
                if raw.samples.is_some() || raw.seed.is_some() {
                    return Err(error(
                        "samples",
                        "a grid has no samples or seed (design = \"latin-hypercube\")".into(),
                    ));
                }
                Design::Grid
            }
            Some("latin-hypercube") => Design::LatinHypercube {
                samples: match raw.samples {
                    Some(n) if n >= 1 => n,
                    _ => {
                        return Err(error(
                            "samples",
                            "a Latin hypercube needs samples >= 1".into(),
                        ));
                    }
                },
                seed: raw.seed.unwrap_or(1),
            },
            Some(other) => {
                return Err(error(
                    "design",
                    format!("expected \"grid\" or \"latin-hypercube\", found \"{other}\""),
                ));
            }
        };
        if raw.parameter.is_empty() {
            return Err(error(
                "parameter",
                "a study varies at least one parameter".into(),
            ));
        }
        let mut parameters = Vec::with_capacity(raw.parameter.len());
        for (i, p) in raw.parameter.iter().enumerate() {
            let at = |field: &str| format!("parameter[{}].{field}", i + 1);
            let (param, unit) =
                Study::parameter(&model, &p.name).map_err(|reason| error(&at("name"), reason))?;
            if parameters.iter().any(|q: &Parameter| q.name == p.name) {
                return Err(error(&at("name"), format!("'{}' is varied twice", p.name)));
            }
            let finite = |x: &f64| x.is_finite();
            let levels = match (&p.values, p.range, p.count, design) {
                (Some(v), None, None, Design::Grid) if !v.is_empty() && v.iter().all(finite) => {
                    Levels::Values(v.clone())
                }
                (Some(_), None, None, Design::Grid) => {
                    return Err(error(&at("values"), "a non-empty list of numbers".into()));
                }
                (Some(_), _, _, Design::LatinHypercube { .. }) => {
                    return Err(error(
                        &at("values"),
                        "a Latin hypercube samples ranges: give range = [from, to]".into(),
                    ));
                }
                (None, Some([a, b]), count, _) if a.is_finite() && b.is_finite() && a < b => {
                    match (count, design) {
                        (Some(n), Design::Grid) if n >= 1 => Levels::Range {
                            from: a,
                            to: b,
                            count: Some(n),
                        },
                        (None, Design::LatinHypercube { .. }) => Levels::Range {
                            from: a,
                            to: b,
                            count: None,
                        },
                        (_, Design::Grid) => {
                            return Err(error(
                                &at("count"),
                                "a range in a grid needs count >= 1".into(),
                            ));
                        }
                        (Some(_), _) => {
                            return Err(error(
                                &at("count"),
                                "a Latin hypercube's count is the study's samples".into(),
                            ));
                        }
                    }
                }
                (None, Some(r), _, _) => {
                    return Err(error(
                        &at("range"),
                        format!(
                            "[{}, {}]: two numbers, the first below the second",
                            r[0], r[1]
                        ),
                    ));
                }
                _ => {
                    return Err(error(
                        &at("values"),
                        "give values = [...] or range = [from, to] (with count in a grid)".into(),
                    ));
                }
            };
            parameters.push(Parameter {
                name: p.name.clone(),
                param,
                unit,
                levels,
            });
        }
        if raw.analysis.is_empty() {
            return Err(error(
                "analysis",
                "a study has at least one analysis".into(),
            ));
        }
        let mut analyses: Vec<Analysis> = Vec::with_capacity(raw.analysis.len());
        for (i, a) in raw.analysis.iter().enumerate() {
            let at = |field: &str| format!("analysis[{}].{field}", i + 1);
            if analyses.iter().any(|x| x.name() == a.name) {
                return Err(error(
                    &at("name"),
                    format!("'{}' names two analyses", a.name),
                ));
            }
            let given = [&a.scenario, &a.configuration, &a.runup]
                .iter()
                .filter(|x| x.is_some())
                .count();
            if given > 1 {
                return Err(error(
                    &at("name"),
                    "an analysis is one of a scenario, a configuration or a run-up".into(),
                ));
            }
            if let Some(path) = &a.runup {
                let spec = crate::frequency::runup::RunupSpec::from_path(&dir.join(path))
                    .map_err(|e| error(&at("runup"), e.to_string()))?;
                let asm = crate::assembly::Assembly::new(&model)
                    .map_err(|e| error("model", e.to_string()))?;
                crate::frequency::runup::Runup::new(&asm, &spec)
                    .map_err(|e| error(&at("runup"), e.to_string()))?;
                analyses.push(Analysis::Runup {
                    name: a.name.clone(),
                    spec: Box::new(spec),
                });
                continue;
            }
            analyses.push(match (&a.scenario, &a.configuration) {
                (Some(path), None) => {
                    let scenario = Scenario::from_path(&dir.join(path))
                        .map_err(|e| error(&at("scenario"), e.to_string()))?;
                    scenario
                        .apply_to(&model)
                        .map_err(|e| error(&at("scenario"), e.to_string()))?;
                    Analysis::Transient {
                        name: a.name.clone(),
                        scenario: Box::new(scenario),
                    }
                }
                (None, configuration) => {
                    let configuration = configuration.clone().unwrap_or_default();
                    let asm = crate::assembly::Assembly::new(&model)
                        .map_err(|e| error("model", e.to_string()))?;
                    crate::laws::Configuration::parse(&asm, &configuration)
                        .map_err(|e| error(&at("configuration"), e.to_string()))?;
                    Analysis::Modal {
                        name: a.name.clone(),
                        configuration,
                    }
                }
                (Some(_), Some(_)) => unreachable!("one of them, checked above"),
            });
        }
        if raw.metric.is_empty() {
            return Err(error(
                "metric",
                "a study measures at least one metric".into(),
            ));
        }
        let mut metrics = Vec::with_capacity(raw.metric.len());
        for (i, m) in raw.metric.iter().enumerate() {
            let at = |field: &str| format!("metric[{}].{field}", i + 1);
            let analysis = analyses
                .iter()
                .position(|a| a.name() == m.analysis)
                .ok_or_else(|| error(&at("analysis"), format!("no analysis '{}'", m.analysis)))?;
            if let Analysis::Runup { spec, .. } = &analyses[analysis] {
                let order = m.order.unwrap_or(f64::NAN);
                let kind = match m.kind.as_str() {
                    "order_peak" => MetricKind::OrderPeak { order },
                    "order_peak_rpm" => MetricKind::OrderPeakRpm { order },
                    other => {
                        return Err(error(
                            &at("kind"),
                            format!(
                                "a run-up is measured by order_peak or order_peak_rpm, found \
                                 \"{other}\""
                            ),
                        ));
                    }
                };
                let of = m.of.clone().unwrap_or_default();
                if !spec.outputs.contains(&of) {
                    return Err(error(
                        &at("of"),
                        format!(
                            "'{of}' is not an output of the run-up ({})",
                            spec.outputs.join(", ")
                        ),
                    ));
                }
                if !spec.orders.iter().any(|o| o.order == order) {
                    return Err(error(
                        &at("order"),
                        format!("the run-up excites no order {order}"),
                    ));
                }
                let (unit, suffix) = match kind {
                    MetricKind::OrderPeak { .. } => ("rad/s", "peak"),
                    _ => ("rpm", "peak_rpm"),
                };
                metrics.push(Metric {
                    column: format!("{}.{of}.order{order}.{suffix}", m.analysis),
                    unit: unit.to_string(),
                    analysis,
                    kind,
                    of,
                    from: None,
                    to: None,
                });
                continue;
            }
            let transient = match &analyses[analysis] {
                Analysis::Transient { scenario, .. } => Some(scenario.as_ref()),
                _ => None,
            };
            let of = m.of.clone().unwrap_or_default();
            let needs = |what: &str| error(&at("kind"), format!("'{}' needs {what}", m.kind));
            let (kind, unit, column) = match (m.kind.as_str(), transient) {
                ("natural_frequency", None) => {
                    let mode = m.mode.unwrap_or(1);
                    if mode == 0 {
                        return Err(error(&at("mode"), "modes count from 1".into()));
                    }
                    (
                        MetricKind::NaturalFrequency { mode },
                        "Hz".to_string(),
                        format!("{}.f{mode}", m.analysis),
                    )
                }
                ("surging_frequency", Some(s)) => {
                    if s.summary.kind != SummaryKind::Surging {
                        return Err(needs("a scenario with summary.kind = \"surging\""));
                    }
                    (
                        MetricKind::SurgingFrequency,
                        "Hz".to_string(),
                        format!("{}.surging_frequency", m.analysis),
                    )
                }
                ("impacts" | "force_std", Some(s)) => {
                    if !is_backlash_mesh(&model, &of) {
                        return Err(error(
                            &at("of"),
                            format!("'{of}' is not a gear mesh with backlash of the model"),
                        ));
                    }
                    if m.kind == "impacts" {
                        if s.summary.kind != SummaryKind::Rattle {
                            return Err(needs("a scenario with summary.kind = \"rattle\""));
                        }
                        (
                            MetricKind::Impacts,
                            String::new(),
                            format!("{}.{of}.impacts", m.analysis),
                        )
                    } else {
                        (
                            MetricKind::ForceStd,
                            "N".to_string(),
                            format!("{}.{of}.force_std", m.analysis),
                        )
                    }
                }
                (kind @ ("peak_to_peak" | "rms" | "peak"), Some(s)) => {
                    let run_model = s
                        .apply_to(&model)
                        .map_err(|e| error(&at("analysis"), e.to_string()))?;
                    if !records(&run_model, &of) {
                        return Err(error(
                            &at("of"),
                            format!(
                                "'{of}' is no recorded channel (a column of the run's CSV: \
                                 <node>.speed, <node>.velocity, <element>.torque, <output \
                                 node>.rpm, engine.torque...)"
                            ),
                        ));
                    }
                    let unit = match of.rsplit_once('.').map(|(_, q)| q) {
                        Some("speed") => "rad/s",
                        Some("velocity") => "m/s",
                        Some("rpm") => "rpm",
                        _ => "N.m",
                    };
                    (
                        match kind {
                            "peak_to_peak" => MetricKind::PeakToPeak,
                            "rms" => MetricKind::Rms,
                            _ => MetricKind::Peak,
                        },
                        unit.to_string(),
                        format!("{}.{of}.{kind}", m.analysis),
                    )
                }
                ("natural_frequency", Some(_)) => {
                    return Err(needs("a modal analysis (a configuration)"));
                }
                ("order_peak" | "order_peak_rpm", _) => {
                    return Err(needs("a run-up analysis (runup = FILE)"));
                }
                (
                    "surging_frequency" | "impacts" | "force_std" | "peak_to_peak" | "rms" | "peak",
                    None,
                ) => return Err(needs("a transient analysis (a scenario)")),
                (other, _) => {
                    return Err(error(
                        &at("kind"),
                        format!(
                            "expected natural_frequency, surging_frequency, peak_to_peak, rms, \
                             peak, impacts, force_std, order_peak or order_peak_rpm, found \
                             \"{other}\""
                        ),
                    ));
                }
            };
            for (field, x) in [("from", m.from), ("to", m.to)] {
                if x.is_some_and(|x| !x.is_finite()) {
                    return Err(error(&at(field), "a time in seconds".into()));
                }
            }
            if let (Some(a), Some(b)) = (m.from, m.to)
                && a >= b
            {
                return Err(error(&at("to"), format!("the window [{a}, {b}] is empty")));
            }
            metrics.push(Metric {
                column,
                unit,
                analysis,
                kind,
                of,
                from: m.from,
                to: m.to,
            });
        }
        Ok(Study {
            file: file.to_string(),
            model,
            parameters,
            design,
            analyses,
            metrics,
        })
    }
}

/// Writes a study's results as CSV: per variant its parameter values, its metrics (empty when
/// it failed) and the reason it failed (empty when it ran), under [`Study::columns`].
pub fn write_results(
    out: &mut dyn std::io::Write,
    study: &Study,
    variants: &[Vec<f64>],
    results: &[Result<Vec<f64>, String>],
) -> std::io::Result<()> {
    writeln!(out, "{}", study.columns().join(","))?;
    for (values, result) in variants.iter().zip(results) {
        let mut fields: Vec<String> = values.iter().map(|v| v.to_string()).collect();
        match result {
            Ok(metrics) => {
                fields.extend(metrics.iter().map(|v| v.to_string()));
                fields.push(String::new());
            }
            Err(reason) => {
                fields.extend(std::iter::repeat_n(String::new(), study.metrics.len()));
                fields.push(format!("\"{}\"", reason.replace('"', "\"\"")));
            }
        }
        writeln!(out, "{}", fields.join(","))?;
    }
    Ok(())
}
