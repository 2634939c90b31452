//! The engine file (`format = "engine-model/1"`, TOML or JSON): read and validated into an
//! [`EngineSpec`], with errors that name the file, the section and the field.

use super::csv::{Header, Table};
use crate::engine::{Combustion, EngineError, EngineSpec, Friction, Gas, Geometry, PressureTrace};
use crate::model::{MAX_MAGNITUDE, deserialize, toml_syntax_message};
use serde::Deserialize;
use std::path::Path;

/// The format string of an engine file.
pub const FORMAT: &str = "engine-model/1";

/// The example engine (`examples/engine_inline_four.toml`), embedded.
pub const DEFAULT_ENGINE_TOML: &str = include_str!("../../examples/engine_inline_four.toml");

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGeometry {
    cylinders: i64,
    bore: f64,
    stroke: f64,
    conrod: f64,
    compression_ratio: f64,
    reciprocating_mass: f64,
    firing_order: Vec<i64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGas {
    gamma: f64,
    intake_pressure_idle: f64,
    intake_pressure_full: f64,
    exhaust_pressure: f64,
    crankcase_pressure: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCombustion {
    start_deg: f64,
    duration_deg: f64,
    wiebe_a: f64,
    wiebe_m: f64,
    heat_per_cycle_full: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFriction {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
}

/// Reading engine files.
pub struct EngineFile;

const SECTIONS: [&str; 4] = ["geometry", "gas", "combustion", "friction"];

impl EngineFile {
    /// Reads an engine file (JSON when its extension is `.json`, TOML otherwise); a pressure
    /// trace it names is read relative to the file's directory.
    pub fn from_path(path: &Path) -> Result<EngineSpec, EngineError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|cause| EngineError::Io {
            file: file.clone(),
            cause,
        })?;
        let is_json = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        let table = Self::table(&text, is_json, &file)?;
        let base = path.parent().unwrap_or(Path::new("."));
        from_table(table, &file, Some(base))
    }

    /// The table of an engine file's text, JSON or TOML (`file` names it in messages).
    pub fn table(text: &str, json: bool, file: &str) -> Result<toml::Table, EngineError> {
        if json {
            serde_json::from_str(text).map_err(|e| EngineError::Syntax {
                file: file.to_string(),
                message: e.to_string(),
            })
        } else {
            toml::from_str(text).map_err(|e| EngineError::Syntax {
                file: file.to_string(),
                message: toml_syntax_message(text, &e),
            })
        }
    }

    /// Validates an engine file's table ([`EngineFile::table`]); a pressure trace it names is
    /// read relative to `base`, and refused without one.
    pub fn from_table(
        table: toml::Table,
        file: &str,
        base: Option<&Path>,
    ) -> Result<EngineSpec, EngineError> {
        from_table(table, file, base)
    }

    /// Parses TOML text (`file` names it in messages); a pressure trace is refused (it is a
    /// path, relative to a file).
    pub fn from_toml_str(text: &str, file: &str) -> Result<EngineSpec, EngineError> {
        from_table(Self::table(text, false, file)?, file, None)
    }

    /// The embedded example engine.
    pub fn default_engine() -> EngineSpec {
        Self::from_toml_str(DEFAULT_ENGINE_TOML, "engine_inline_four.toml")
            .expect("the embedded engine is validated by the test suite")
    }
}

fn from_table(
    mut table: toml::Table,
    file: &str,
    base: Option<&Path>,
) -> Result<EngineSpec, EngineError> {
    let syntax = |message: String| EngineError::Syntax {
        file: file.to_string(),
        message,
    };
    let found = match table.remove("format") {
        Some(toml::Value::String(s)) => s,
        Some(other) => other.to_string(),
        None => String::new(),
    };
    if found != FORMAT {
        return Err(EngineError::Format {
            file: file.to_string(),
            found,
        });
    }
    let name = match table.remove("name") {
        Some(toml::Value::String(s)) => s,
        Some(_) => return Err(syntax("field 'name': expected a string".into())),
        None => String::new(),
    };
    let trace_path = match table.remove("pressure_trace") {
        Some(toml::Value::String(s)) => Some(s),
        Some(_) => return Err(syntax("field 'pressure_trace': expected a path".into())),
        None => None,
    };
    let mut section = |name: &'static str| -> Result<toml::Table, EngineError> {
        match table.remove(name) {
            Some(toml::Value::Table(t)) => Ok(t),
            Some(_) => Err(syntax(format!("[{name}]: expected a table"))),
            None => Err(syntax(format!("[{name}]: missing (required)"))),
        }
    };
    let tables: Vec<toml::Table> = SECTIONS
        .iter()
        .map(|s| section(s))
        .collect::<Result<_, _>>()?;
    if let Some(key) = table.keys().next() {
        return Err(syntax(format!(
            "unknown key '{key}' (expected format, name, pressure_trace, {})",
            SECTIONS.join(", ")
        )));
    }
    let [geometry, gas, combustion, friction]: [toml::Table; 4] =
        tables.try_into().expect("four sections");
    let field = |section: &'static str| {
        move |message: String| EngineError::Field {
            file: file.to_string(),
            section,
            message,
        }
    };
    let geometry = validate_geometry(deserialize(geometry, &[]).map_err(field("geometry"))?)
        .map_err(field("geometry"))?;
    let gas = validate_gas(deserialize(gas, &[]).map_err(field("gas"))?).map_err(field("gas"))?;
    let combustion =
        validate_combustion(deserialize(combustion, &[]).map_err(field("combustion"))?)
            .map_err(field("combustion"))?;
    let friction = validate_friction(deserialize(friction, &[]).map_err(field("friction"))?)
        .map_err(field("friction"))?;
    let pressure_trace = match (trace_path, base) {
        (None, _) => None,
        (Some(_), None) => {
            return Err(syntax(
                "field 'pressure_trace': a path needs a file to be relative to".into(),
            ));
        }
        (Some(p), Some(base)) => Some(read_trace(&base.join(p))?),
    };
    Ok(EngineSpec {
        name,
        geometry,
        gas,
        combustion,
        friction,
        pressure_trace,
    })
}

/// `field 'name': reason` unless `ok`.
fn check(ok: bool, name: &str, value: f64, reason: &str) -> Result<(), String> {
    if ok && value.abs() <= MAX_MAGNITUDE {
        Ok(())
    } else if !value.is_finite() || value.abs() > MAX_MAGNITUDE {
        Err(format!(
            "field '{name}': {value} is not a finite value of at most {MAX_MAGNITUDE:e}"
        ))
    } else {
        Err(format!("field '{name}': {value}: {reason}"))
    }
}

fn positive(name: &str, value: f64) -> Result<(), String> {
    check(value > 0.0, name, value, "must be > 0")
}

fn validate_geometry(raw: RawGeometry) -> Result<Geometry, String> {
    if !(1..=24).contains(&raw.cylinders) {
        return Err(format!(
            "field 'cylinders': {}: must be 1 to 24",
            raw.cylinders
        ));
    }
    let n = raw.cylinders as usize;
    positive("bore", raw.bore)?;
    positive("stroke", raw.stroke)?;
    check(
        raw.conrod > 0.5 * raw.stroke,
        "conrod",
        raw.conrod,
        "must be longer than the crank radius (stroke / 2)",
    )?;
    check(
        raw.compression_ratio > 1.0,
        "compression_ratio",
        raw.compression_ratio,
        "must be > 1",
    )?;
    check(
        raw.reciprocating_mass >= 0.0,
        "reciprocating_mass",
        raw.reciprocating_mass,
        "must be >= 0",
    )?;
    let mut sorted = raw.firing_order.clone();
    sorted.sort_unstable();
    if sorted != (1..=raw.cylinders).collect::<Vec<_>>() {
        return Err(format!(
            "field 'firing_order': {:?}: must hold each cylinder 1..{n} once",
            raw.firing_order
        ));
    }
    Ok(Geometry {
        cylinders: n,
        bore: raw.bore,
        stroke: raw.stroke,
        conrod: raw.conrod,
        compression_ratio: raw.compression_ratio,
        reciprocating_mass: raw.reciprocating_mass,
        firing_order: raw.firing_order.iter().map(|&c| c as usize).collect(),
    })
}

fn validate_gas(raw: RawGas) -> Result<Gas, String> {
    check(
        raw.gamma > 1.0 && raw.gamma < 2.0,
        "gamma",
        raw.gamma,
        "must be between 1 and 2",
    )?;
    positive("intake_pressure_full", raw.intake_pressure_full)?;
    positive("intake_pressure_idle", raw.intake_pressure_idle)?;
    check(
        raw.intake_pressure_idle <= raw.intake_pressure_full,
        "intake_pressure_idle",
        raw.intake_pressure_idle,
        &format!(
            "must be <= intake_pressure_full ({})",
            raw.intake_pressure_full
        ),
    )?;
    positive("exhaust_pressure", raw.exhaust_pressure)?;
    check(
        raw.crankcase_pressure >= 0.0,
        "crankcase_pressure",
        raw.crankcase_pressure,
        "must be >= 0",
    )?;
    Ok(Gas {
        gamma: raw.gamma,
        intake_pressure_idle: raw.intake_pressure_idle,
        intake_pressure_full: raw.intake_pressure_full,
        exhaust_pressure: raw.exhaust_pressure,
        crankcase_pressure: raw.crankcase_pressure,
    })
}

fn validate_combustion(raw: RawCombustion) -> Result<Combustion, String> {
    check(
        raw.start_deg > -180.0 && raw.start_deg < 180.0,
        "start_deg",
        raw.start_deg,
        "must lie within the closed part, -180 to 180",
    )?;
    check(
        raw.duration_deg > 0.0 && raw.start_deg + raw.duration_deg <= 180.0,
        "duration_deg",
        raw.duration_deg,
        "must be > 0 and end by the BDC of expansion (start_deg + duration_deg <= 180)",
    )?;
    // Beyond these the burn rate a (m + 1) y^m e^(-a y^(m+1)) overflows to inf x 0: the
    // textbook values are a of 5 - 7 (a = 6.9 burns 99.9 %) and m of 1 - 3.
    check(
        raw.wiebe_a > 0.0 && raw.wiebe_a <= 50.0,
        "wiebe_a",
        raw.wiebe_a,
        "must be > 0 and at most 50",
    )?;
    check(
        (0.0..=20.0).contains(&raw.wiebe_m),
        "wiebe_m",
        raw.wiebe_m,
        "must lie in [0, 20]",
    )?;
    check(
        raw.heat_per_cycle_full >= 0.0,
        "heat_per_cycle_full",
        raw.heat_per_cycle_full,
        "must be >= 0",
    )?;
    Ok(Combustion {
        start_deg: raw.start_deg,
        duration_deg: raw.duration_deg,
        wiebe_a: raw.wiebe_a,
        wiebe_m: raw.wiebe_m,
        heat_per_cycle_full: raw.heat_per_cycle_full,
    })
}

fn validate_friction(raw: RawFriction) -> Result<Friction, String> {
    for (name, value) in [("a", raw.a), ("b", raw.b), ("c", raw.c), ("d", raw.d)] {
        check(value >= 0.0, name, value, "must be >= 0")?;
    }
    Ok(Friction {
        a: raw.a,
        b: raw.b,
        c: raw.c,
        d: raw.d,
    })
}

/// A pressure trace CSV: a header line, then `crank angle [deg], pressure [Pa]` rows with the
/// angles ascending within [0, 720).
fn read_trace(path: &Path) -> Result<PressureTrace, EngineError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|cause| EngineError::Io {
        file: file.clone(),
        cause,
    })?;
    let bad = |line: usize, message: String| EngineError::Field {
        file: file.clone(),
        section: "pressure_trace",
        message: format!("line {line}: {message}"),
    };
    let table = Table::parse(&text, Header::Required).map_err(|e| EngineError::Field {
        file: file.clone(),
        section: "pressure_trace",
        message: e.to_string(),
    })?;
    let mut trace = PressureTrace {
        angle_deg: Vec::new(),
        pressure: Vec::new(),
    };
    for &(line, ref row) in &table.rows {
        let &[angle, pressure] = &row[..] else {
            return Err(bad(
                line,
                format!("expected 2 columns, found {}", row.len()),
            ));
        };
        if !(0.0..720.0).contains(&angle) || trace.angle_deg.last().is_some_and(|&a| angle <= a) {
            return Err(bad(
                line,
                format!("angle {angle}: the angles must ascend within [0, 720)"),
            ));
        }
        if pressure < 0.0 {
            return Err(bad(line, format!("pressure {pressure}: must be >= 0")));
        }
        trace.angle_deg.push(angle);
        trace.pressure.push(pressure);
    }
    if trace.angle_deg.len() < 4 {
        return Err(bad(
            text.lines().count(),
            format!("{} rows: a cycle needs at least 4", trace.angle_deg.len()),
        ));
    }
    Ok(trace)
}
