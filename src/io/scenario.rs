//! The scenario file (`format = "driveline-scenario/1"`, TOML): read and validated into a
//! [`Scenario`], with errors that name the file and the field.

use super::csv::{Header, Table};
use crate::engine::Engine;
use crate::io::EngineFile;
use crate::model::{MAX_MAGNITUDE, toml_syntax_message};
use crate::transient::SolverKind;
use crate::transient::scenario::{
    EngineDrive, EngineOrder, Excitation, MAX_STEP, MIN_STEP, ModalDamping, PortLoad, Scenario,
    ScenarioError, Schedule, Summary, SummaryKind,
};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The only format string this version reads.
pub const SCENARIO_FORMAT: &str = "driveline-scenario/1";

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    format: String,
    #[serde(default)]
    model: Option<String>,
    duration: f64,
    step: f64,
    #[serde(default)]
    output_interval: Option<f64>,
    #[serde(default)]
    initial_rpm: f64,
    #[serde(default)]
    initial_angle: f64,
    #[serde(default)]
    solver: Option<String>,
    #[serde(default)]
    modes: Option<i64>,
    #[serde(default)]
    max_frequency: Option<f64>,
    #[serde(default)]
    modal_damping: Option<toml::Value>,
    #[serde(default)]
    excitation: Option<RawExcitation>,
    #[serde(default)]
    summary: Option<RawSummary>,
    #[serde(default)]
    port: Vec<RawPort>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPort {
    node: String,
    #[serde(default)]
    load: Option<toml::Value>,
    #[serde(default)]
    load_file: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawExcitation {
    #[serde(default)]
    node: Option<String>,
    #[serde(default)]
    mean_torque: Option<toml::Value>,
    #[serde(default)]
    mean_torque_file: Option<String>,
    #[serde(default)]
    orders: Vec<EngineOrder>,
    #[serde(default)]
    engine: Option<String>,
    #[serde(default)]
    throttle: Option<toml::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSummary {
    #[serde(default)]
    kind: Option<String>,
    #[serde(default)]
    nodes: Vec<String>,
    #[serde(default)]
    from: Option<f64>,
    #[serde(default)]
    times: Vec<f64>,
}

impl Scenario {
    /// Reads and validates a scenario file.
    pub fn from_path(path: &Path) -> Result<Scenario, ScenarioError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|cause| ScenarioError::Io {
            file: file.clone(),
            cause,
        })?;
        Scenario::from_toml_str(&text, &file, path.parent())
    }

    /// Parses and validates TOML text; `file` names it in messages, `dir` resolves relative
    /// paths (model, torque table).
    pub fn from_toml_str(
        text: &str,
        file: &str,
        dir: Option<&Path>,
    ) -> Result<Scenario, ScenarioError> {
        let syntax = |message: String| ScenarioError::Syntax {
            file: file.to_string(),
            message,
        };
        let invalid = |field: &str, reason: String| ScenarioError::Invalid {
            file: file.to_string(),
            field: field.to_string(),
            reason,
        };
        let table: toml::Table =
            toml::from_str(text).map_err(|e| syntax(toml_syntax_message(text, &e)))?;
        let format = table.get("format").and_then(|v| v.as_str()).unwrap_or("");
        if format != SCENARIO_FORMAT {
            return Err(invalid(
                "format",
                format!("expected \"{SCENARIO_FORMAT}\", found \"{format}\""),
            ));
        }
        let raw: Raw = toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| syntax(e.message().trim().to_string()))?;
        let _ = &raw.format;
        let resolve = |p: &str| match dir {
            Some(d) => d.join(p),
            None => PathBuf::from(p),
        };
        let positive = |field: &str, x: f64| {
            if x > 0.0 && x.is_finite() {
                Ok(x)
            } else {
                Err(invalid(
                    field,
                    format!("must be a positive number, got {x}"),
                ))
            }
        };
        let step = positive("step", raw.step)?;
        if !(MIN_STEP..=MAX_STEP).contains(&step) {
            return Err(invalid(
                "step",
                format!("{step:e} s is out of range: from {MIN_STEP:e} s to {MAX_STEP} s"),
            ));
        }
        // Magnitudes beyond the model's bound overflow the solution's products.
        let bounded = |field: &str, x: f64| {
            if x.is_finite() && x.abs() <= MAX_MAGNITUDE {
                Ok(())
            } else {
                Err(invalid(
                    field,
                    format!("{x:e} is out of range: at most {MAX_MAGNITUDE:e} in magnitude"),
                ))
            }
        };
        // The `time, <what>` rows of a CSV file.
        let table_file = |p: &Path, field: &str, what: &str| {
            let text = std::fs::read_to_string(p)
                .map_err(|e| invalid(field, format!("cannot read {}: {e}", p.display())))?;
            read_csv_table(&text, what)
                .map_err(|reason| invalid(field, format!("{}: {reason}", p.display())))
        };
        let duration = positive("duration", raw.duration)?;
        let output_interval = match raw.output_interval {
            None => step,
            Some(oi) => {
                let oi = positive("output_interval", oi)?;
                let k = (oi / step).round();
                if k < 1.0 || (k * step - oi).abs() > 1e-9 * oi {
                    return Err(invalid(
                        "output_interval",
                        format!("{oi} s is not a multiple of the step {step} s"),
                    ));
                }
                oi
            }
        };
        bounded("initial_rpm", raw.initial_rpm)?;
        bounded("initial_angle", raw.initial_angle)?;
        let solver = match raw.solver.as_deref() {
            None => None,
            Some("pseudo-modal") => Some(SolverKind::PseudoModal),
            Some("full") => Some(SolverKind::Full),
            Some(other) => {
                return Err(invalid(
                    "solver",
                    format!("expected \"pseudo-modal\" or \"full\", found \"{other}\""),
                ));
            }
        };
        let modes = match raw.modes {
            None => None,
            Some(m) if m >= 1 => Some(m as usize),
            Some(m) => return Err(invalid("modes", format!("must be at least 1, got {m}"))),
        };
        let max_frequency = raw
            .max_frequency
            .map(|f| positive("max_frequency", f))
            .transpose()?;
        let ratio = |x: &toml::Value| -> Result<f64, ScenarioError> {
            let z = x
                .as_float()
                .or_else(|| x.as_integer().map(|i| i as f64))
                .ok_or_else(|| invalid("modal_damping", "expected a number".into()))?;
            if z >= 0.0 && z.is_finite() {
                Ok(z)
            } else {
                Err(invalid("modal_damping", format!("must be >= 0, got {z}")))
            }
        };
        let modal_damping = match &raw.modal_damping {
            None => ModalDamping::Uniform(0.06),
            Some(toml::Value::Array(list)) if !list.is_empty() => {
                ModalDamping::PerMode(list.iter().map(ratio).collect::<Result<_, _>>()?)
            }
            Some(v) => ModalDamping::Uniform(ratio(v)?),
        };
        let ex = raw.excitation.unwrap_or(RawExcitation {
            node: None,
            mean_torque: None,
            mean_torque_file: None,
            orders: Vec::new(),
            engine: None,
            throttle: None,
        });
        let number = |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
        // A number or a table [[time, value], ...] of `what`.
        let inline =
            |v: &toml::Value, field: &str, what: &str| -> Result<Schedule, ScenarioError> {
                match v {
                    toml::Value::Array(rows) => {
                        let mut table = Vec::new();
                        for (i, row) in rows.iter().enumerate() {
                            let pair = row
                                .as_array()
                                .filter(|r| r.len() == 2)
                                .and_then(|r| Some((number(&r[0])?, number(&r[1])?)));
                            table.push(pair.ok_or_else(|| {
                                invalid(field, format!("row {}: expected [time, {what}]", i + 1))
                            })?);
                        }
                        Ok(Schedule::Table(table))
                    }
                    v => Ok(Schedule::Constant(number(v).ok_or_else(|| {
                        invalid(
                            field,
                            format!("expected a number or a table [[time, {what}], ...]"),
                        )
                    })?)),
                }
            };
        // Every value bounded, a table not empty with its times increasing.
        let checked = |schedule: Schedule, field: &str| -> Result<Schedule, ScenarioError> {
            match &schedule {
                Schedule::Table(rows) => {
                    if rows.is_empty() {
                        return Err(invalid(field, "the table is empty".into()));
                    }
                    for (t, value) in rows {
                        bounded(field, *t)?;
                        bounded(field, *value)?;
                    }
                    if let Some(w) = rows.windows(2).position(|w| w[1].0 <= w[0].0) {
                        return Err(invalid(
                            field,
                            format!("times must increase (row {})", w + 2),
                        ));
                    }
                }
                Schedule::Constant(c) => bounded(field, *c)?,
            }
            Ok(schedule)
        };
        let mean = match (&ex.mean_torque, &ex.mean_torque_file) {
            (Some(_), Some(_)) => {
                return Err(invalid(
                    "excitation.mean_torque_file",
                    "give either mean_torque or mean_torque_file, not both".into(),
                ));
            }
            (None, None) => Schedule::Constant(0.0),
            (Some(v), None) => checked(
                inline(v, "excitation.mean_torque", "torque")?,
                "excitation.mean_torque",
            )?,
            (None, Some(path)) => {
                let field = "excitation.mean_torque_file";
                checked(
                    Schedule::Table(table_file(&resolve(path), field, "torque")?),
                    field,
                )?
            }
        };
        let mut ports: Vec<PortLoad> = Vec::with_capacity(raw.port.len());
        for (i, port) in raw.port.iter().enumerate() {
            let at = format!("port[{}]", i + 1);
            if ports.iter().any(|p| p.node == port.node) {
                return Err(invalid(
                    &format!("{at}.node"),
                    format!("port '{}' is loaded twice", port.node),
                ));
            }
            let load = match (&port.load, &port.load_file) {
                (Some(v), None) => {
                    let field = format!("{at}.load");
                    checked(inline(v, &field, "load")?, &field)?
                }
                (None, Some(path)) => {
                    let field = format!("{at}.load_file");
                    checked(
                        Schedule::Table(table_file(&resolve(path), &field, "load")?),
                        &field,
                    )?
                }
                _ => {
                    return Err(invalid(
                        &at,
                        "give either load (a number or a table [[time, load], ...]) or \
                         load_file, not both"
                            .into(),
                    ));
                }
            };
            ports.push(PortLoad {
                node: port.node.clone(),
                load,
            });
        }
        let engine = match (&ex.engine, &ex.throttle) {
            (None, None) => None,
            (None, Some(_)) => {
                return Err(invalid(
                    "excitation.throttle",
                    "a throttle needs an engine (excitation.engine = \"FILE\")".into(),
                ));
            }
            (Some(path), throttle) => {
                let field = "excitation.throttle";
                let throttle = match throttle {
                    Some(v) => checked(inline(v, field, "throttle")?, field)?,
                    None => Schedule::Constant(1.0),
                };
                let values = match &throttle {
                    Schedule::Constant(c) => vec![*c],
                    Schedule::Table(rows) => rows.iter().map(|r| r.1).collect(),
                };
                if let Some(x) = values.iter().find(|x| !(0.0..=1.0).contains(*x)) {
                    return Err(invalid(field, format!("{x}: a throttle lies in [0, 1]")));
                }
                let file = resolve(path);
                let spec = EngineFile::from_path(&file)
                    .map_err(|e| invalid("excitation.engine", e.to_string()))?;
                Some(EngineDrive {
                    file,
                    engine: Engine::new(spec),
                    throttle,
                })
            }
        };
        for (i, o) in ex.orders.iter().enumerate() {
            for (name, x) in [
                ("order", o.order),
                ("amplitude", o.amplitude),
                ("phase", o.phase),
            ] {
                bounded(&format!("excitation.orders[{}].{name}", i + 1), x)?;
            }
        }
        let raw_summary = raw.summary.unwrap_or(RawSummary {
            kind: None,
            nodes: Vec::new(),
            from: None,
            times: Vec::new(),
        });
        let kind = match raw_summary.kind.as_deref() {
            None | Some("none") => SummaryKind::None,
            Some("surging") => SummaryKind::Surging,
            Some("backout") => SummaryKind::Backout,
            Some("rattle") => SummaryKind::Rattle,
            Some(other) => {
                return Err(invalid(
                    "summary.kind",
                    format!(
                        "expected \"none\", \"surging\", \"backout\" or \"rattle\", found \"{other}\""
                    ),
                ));
            }
        };
        if let Some(f) = raw_summary.from
            && !(f >= 0.0 && f < duration)
        {
            return Err(invalid(
                "summary.from",
                format!("must lie in [0, duration), got {f}"),
            ));
        }
        if raw_summary.times.windows(2).any(|w| w[1] <= w[0])
            || raw_summary
                .times
                .iter()
                .any(|t| !(*t > 0.0 && *t < duration))
        {
            return Err(invalid(
                "summary.times",
                "times must increase and lie inside (0, duration)".into(),
            ));
        }
        Ok(Scenario {
            file: file.to_string(),
            model: raw.model.as_deref().map(resolve),
            duration,
            step,
            output_interval,
            initial_rpm: raw.initial_rpm,
            initial_angle: raw.initial_angle,
            solver,
            modes,
            max_frequency,
            modal_damping,
            excitation: Excitation {
                node: ex.node,
                mean,
                orders: ex.orders,
                engine,
            },
            summary: Summary {
                kind,
                nodes: raw_summary.nodes,
                from: raw_summary.from,
                times: raw_summary.times,
            },
            ports,
        })
    }
}

/// Reads `time, <what>` rows from CSV text (a header line and `#` comments allowed).
fn read_csv_table(text: &str, what: &str) -> Result<Vec<(f64, f64)>, String> {
    let table = Table::parse(text, Header::Optional).map_err(|e| e.to_string())?;
    match table.rows.first() {
        Some((line, row)) if row.len() != 2 => Err(format!(
            "line {line}: expected 'time, {what}', found {} fields",
            row.len()
        )),
        _ => Ok(table.rows.iter().map(|(_, r)| (r[0], r[1])).collect()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_torque_table_reads_with_or_without_its_header() {
        assert_eq!(
            read_csv_table("time,torque\n0, 1\n0.5,2\n", "torque").unwrap(),
            vec![(0.0, 1.0), (0.5, 2.0)]
        );
        assert_eq!(read_csv_table("0,1\n", "torque").unwrap(), vec![(0.0, 1.0)]);
        assert_eq!(
            read_csv_table("t,a,b\n0,1,2\n", "torque").unwrap_err(),
            "line 2: expected 'time, torque', found 3 fields"
        );
    }
}
