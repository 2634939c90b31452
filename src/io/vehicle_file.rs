//! The vehicle file (`format = "vehicle-model/1"`, TOML): read and validated into a
//! [`VehicleSpec`], with errors that name the file and the field.

use crate::model::toml_syntax_message;
use crate::vehicle::{Axle, MagicFormula, Tyre, VehicleError, VehicleSpec};
use serde::Deserialize;
use std::path::Path;

/// The format string of a vehicle file.
pub const FORMAT: &str = "vehicle-model/1";

/// The compact car's vehicle, embedded as the default.
pub const DEFAULT_VEHICLE_TOML: &str = include_str!("../../examples/compact_fwd_car_vehicle.toml");

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    format: String,
    #[serde(default)]
    name: String,
    mass: f64,
    wheelbase: f64,
    cg_to_front: f64,
    cg_height: f64,
    drag_area: f64,
    #[serde(default = "default_air_density")]
    air_density: f64,
    #[serde(default = "default_gravity")]
    gravity: f64,
    low_speed: f64,
    low_speed_damping: f64,
    front: RawAxle,
    rear: RawAxle,
}

fn default_air_density() -> f64 {
    1.2
}

fn default_gravity() -> f64 {
    9.81
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAxle {
    driven: bool,
    #[serde(default)]
    wheel_inertia: Option<f64>,
    tyre: RawTyre,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTyre {
    radius: f64,
    relaxation_length: f64,
    rolling_resistance: f64,
    shape: f64,
    friction: f64,
    slip_stiffness: f64,
    curvature: f64,
}

/// A vehicle file read and validated.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleFile {
    /// The vehicle's name (empty when the file gives none).
    pub name: String,
    /// What it describes.
    pub spec: VehicleSpec,
}

impl VehicleFile {
    /// Reads and validates a vehicle file.
    pub fn from_path(path: &Path) -> Result<VehicleFile, VehicleError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|cause| VehicleError::Io {
            file: file.clone(),
            cause,
        })?;
        VehicleFile::from_toml_str(&text, &file)
    }

    /// Parses and validates TOML text; `file` names it in messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<VehicleFile, VehicleError> {
        let raw: Raw = toml::from_str(text).map_err(|e| VehicleError::Syntax {
            file: file.to_string(),
            message: toml_syntax_message(text, &e),
        })?;
        VehicleFile::validate(raw, file)
    }

    /// The TOML table of a vehicle file (for the FMU's parameters, which edit its fields).
    pub fn table(text: &str, file: &str) -> Result<toml::Table, VehicleError> {
        toml::from_str(text).map_err(|e| VehicleError::Syntax {
            file: file.to_string(),
            message: toml_syntax_message(text, &e),
        })
    }

    /// Validates a vehicle file's table (as [`VehicleFile::table`] read it, fields edited).
    pub fn from_table(table: toml::Table, file: &str) -> Result<VehicleFile, VehicleError> {
        let raw: Raw = toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| VehicleError::Syntax {
                file: file.to_string(),
                message: e.message().trim().to_string(),
            })?;
        VehicleFile::validate(raw, file)
    }

    fn validate(raw: Raw, file: &str) -> Result<VehicleFile, VehicleError> {
        if raw.format != FORMAT {
            return Err(VehicleError::Format {
                file: file.to_string(),
                found: raw.format,
            });
        }
        let field = |field: &str, message: String| VehicleError::Field {
            file: file.to_string(),
            field: field.to_string(),
            message,
        };
        let positive = |name: &str, v: f64| {
            (v.is_finite() && v > 0.0)
                .then_some(v)
                .ok_or_else(|| field(name, format!("{v}: must be positive and finite")))
        };
        let at_least_zero = |name: &str, v: f64| {
            (v.is_finite() && v >= 0.0)
                .then_some(v)
                .ok_or_else(|| field(name, format!("{v}: must be >= 0 and finite")))
        };
        let axle = |name: &str, a: &RawAxle| -> Result<Axle, VehicleError> {
            let t = &a.tyre;
            let key = |k: &str| format!("{name}.tyre.{k}");
            let curvature = t.curvature;
            if !(curvature.is_finite() && curvature < 1.0) {
                return Err(field(
                    &key("curvature"),
                    format!("{curvature}: must be below 1 (from 1 on the force has no peak)"),
                ));
            }
            if !(t.shape.is_finite() && t.shape > 1.0 && t.shape <= 2.0) {
                return Err(field(
                    &key("shape"),
                    format!(
                        "{}: must lie in (1, 2] (at 1 or below the force has no peak)",
                        t.shape
                    ),
                ));
            }
            let inertia = format!("{name}.wheel_inertia");
            let wheel_inertia = match (a.driven, a.wheel_inertia) {
                (true, None) => 0.0,
                (true, Some(_)) => {
                    return Err(field(
                        &inertia,
                        "a driven axle's wheels are the driveline model's: give none here".into(),
                    ));
                }
                (false, Some(j)) => positive(&inertia, j)?,
                (false, None) => {
                    return Err(field(&inertia, "missing: an undriven axle needs it".into()));
                }
            };
            Ok(Axle {
                driven: a.driven,
                wheel_inertia,
                tyre: Tyre {
                    formula: MagicFormula {
                        shape: t.shape,
                        friction: positive(&key("friction"), t.friction)?,
                        slip_stiffness: positive(&key("slip_stiffness"), t.slip_stiffness)?,
                        curvature,
                    },
                    radius: positive(&key("radius"), t.radius)?,
                    relaxation_length: positive(&key("relaxation_length"), t.relaxation_length)?,
                    rolling_resistance: at_least_zero(
                        &key("rolling_resistance"),
                        t.rolling_resistance,
                    )?,
                },
            })
        };
        let wheelbase = positive("wheelbase", raw.wheelbase)?;
        if !(raw.cg_to_front > 0.0 && raw.cg_to_front < wheelbase) {
            return Err(field(
                "cg_to_front",
                format!(
                    "{}: must lie between the axles (0, wheelbase = {wheelbase})",
                    raw.cg_to_front
                ),
            ));
        }
        let (front, rear) = (axle("front", &raw.front)?, axle("rear", &raw.rear)?);
        if !front.driven && !rear.driven {
            return Err(field(
                "front.driven",
                "no axle is driven (nor rear.driven)".into(),
            ));
        }
        // The load transfer is solved with the factor 1 - (h / L) (force per load, rear less
        // front), which the friction and rolling coefficients bound.
        let grip = front.tyre.formula.friction
            + rear.tyre.formula.friction
            + front.tyre.rolling_resistance
            + rear.tyre.rolling_resistance;
        if raw.cg_height * grip >= wheelbase {
            return Err(field(
                "cg_height",
                format!(
                    "{}: with the tyres' friction the load transfer could lift an axle \
                     (cg_height x (friction + rolling, both axles) must stay below the \
                     wheelbase)",
                    raw.cg_height
                ),
            ));
        }
        Ok(VehicleFile {
            name: raw.name,
            spec: VehicleSpec {
                mass: positive("mass", raw.mass)?,
                wheelbase,
                cg_to_front: raw.cg_to_front,
                cg_height: at_least_zero("cg_height", raw.cg_height)?,
                drag_area: at_least_zero("drag_area", raw.drag_area)?,
                air_density: at_least_zero("air_density", raw.air_density)?,
                gravity: at_least_zero("gravity", raw.gravity)?,
                front,
                rear,
                low_speed: positive("low_speed", raw.low_speed)?,
                low_speed_damping: at_least_zero("low_speed_damping", raw.low_speed_damping)?,
            },
        })
    }

    /// The embedded compact car.
    pub fn default_vehicle() -> VehicleFile {
        VehicleFile::from_toml_str(DEFAULT_VEHICLE_TOML, "compact_fwd_car_vehicle.toml")
            .expect("the embedded vehicle is validated by the test suite")
    }
}
