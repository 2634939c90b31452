//! The FMU packager: writes `modelDescription.xml` (FMI 2.0 and 3.0) from the variable table of
//! [`driveline::fmi::variables`], builds the `cdylib` and zips the archives.
//!
//! The XML is generated from the same [`VariableTable`] the shared library answers to, so value
//! references cannot drift apart; the instantiation token (FMI 2 `guid`) hashes the table and the
//! resource files' text, and the library refuses resources that do not match it. A driveline
//! with an engine model (the model's `engine`, or `--engine`) is packed with the engine file as
//! `resources/engine.toml` (or `.json`) into `DrivelineEngine.fmu`; an engine file alone into
//! `Engine.fmu`, a vehicle file (`vehicle-model/1`) as `resources/vehicle.toml` into
//! `Vehicle.fmu`.

pub mod import;
pub mod system;

use driveline::fmi::variables::{Causality, UNITS, VarType, VariableTable};
use driveline::fmi::{
    LOG_CATEGORIES, MODEL_IDENTIFIER, RESOURCE_ENGINE_FILES, RESOURCE_MODEL_FILES,
    RESOURCE_VEHICLE_FILE, instantiation_token, resource_text, slave::DEFAULT_INITIAL_RPM,
    vehicle_unit::START_VELOCITY,
};
use driveline::io::{EngineFile, VehicleFile};
use driveline::model::Model;
use driveline::transient::SolverOptions;
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// FMI version of a description or archive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0 co-simulation.
    Fmi2,
    /// FMI 3.0 co-simulation.
    Fmi3,
}

impl FmiVersion {
    /// Folder name used under `target/fmu/` and `modelDescription/<model>/`.
    pub fn dir(self) -> &'static str {
        match self {
            FmiVersion::Fmi2 => "fmi2",
            FmiVersion::Fmi3 => "fmi3",
        }
    }

    /// Platform folder of the binary inside the archive.
    pub fn platform(self) -> &'static str {
        match self {
            FmiVersion::Fmi2 => "linux64",
            FmiVersion::Fmi3 => "x86_64-linux",
        }
    }
}

/// Errors of packaging.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// File system.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The error.
        source: std::io::Error,
    },
    /// The model file is invalid.
    #[error(transparent)]
    Model(#[from] driveline::model::ModelError),
    /// The engine file is invalid.
    #[error(transparent)]
    Engine(#[from] driveline::engine::EngineError),
    /// The vehicle file is invalid.
    #[error(transparent)]
    Vehicle(#[from] driveline::vehicle::VehicleError),
    /// An engine the FMU cannot carry.
    #[error("{file}: {reason}")]
    Unpackable {
        /// The engine file.
        file: String,
        /// Why.
        reason: &'static str,
    },
    /// cargo failed.
    #[error("building the shared library failed: {0}")]
    Cargo(String),
    /// Zip writing.
    #[error("writing the archive: {0}")]
    Zip(#[from] zip::result::ZipError),
    /// A system file is invalid.
    #[error("{file}: {reason}")]
    System {
        /// The system file.
        file: String,
        /// What is wrong, naming the field.
        reason: String,
    },
}

pub(crate) fn io(path: &Path) -> impl FnOnce(std::io::Error) -> BuildError + '_ {
    move |source| BuildError::Io {
        path: path.display().to_string(),
        source,
    }
}

struct Xml {
    w: Writer<Vec<u8>>,
}

impl Xml {
    fn new() -> Xml {
        let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
        w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
            .expect("writing to memory");
        Xml { w }
    }
    fn start(name: &str, attrs: &[(&str, String)]) -> BytesStart<'static> {
        let mut e = BytesStart::new(name.to_string());
        for (k, v) in attrs {
            e.push_attribute((*k, v.as_str()));
        }
        e
    }
    fn open(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.w
            .write_event(Event::Start(Self::start(name, attrs)))
            .expect("writing to memory");
    }
    fn empty(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.w
            .write_event(Event::Empty(Self::start(name, attrs)))
            .expect("writing to memory");
    }
    fn close(&mut self, name: &str) {
        self.w
            .write_event(Event::End(BytesEnd::new(name.to_string())))
            .expect("writing to memory");
    }
    fn finish(self) -> String {
        let mut s = String::from_utf8(self.w.into_inner()).expect("UTF-8 XML");
        s.push('\n');
        s
    }
}

/// Formats a number for the XML (shortest form that reads back exactly).
fn num(x: f64) -> String {
    format!("{x}")
}

/// The variable table of a model with the FMU's defaults (`with_engine`: an engine model
/// inside).
pub fn variable_table(model: &Model, with_engine: bool) -> VariableTable {
    VariableTable::new(
        model,
        &SolverOptions::default(),
        DEFAULT_INITIAL_RPM,
        with_engine,
    )
}

/// Whether a file is JSON by its extension (TOML otherwise).
fn is_json(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
}

/// The files an FMU packs: the model file and the engine file it carries.
pub struct Source {
    /// The model.
    pub model: Model,
    /// The model file's text and whether it is JSON.
    pub model_text: String,
    model_json: bool,
    /// The engine file's text and whether it is JSON.
    pub engine: Option<(String, bool)>,
}

impl Source {
    /// Reads the model file at `model_path` and the engine it drives with: `engine` when
    /// given, else the model's `engine` (relative to the model file's folder), else none.
    /// The engine file is validated (it is read as the FMU will read it).
    pub fn read(model_path: &Path, engine: Option<&Path>) -> Result<Source, BuildError> {
        let model_text = std::fs::read_to_string(model_path).map_err(io(model_path))?;
        let model_json = is_json(model_path);
        let file = model_path.display().to_string();
        let model = if model_json {
            Model::from_json_str(&model_text, &file)?
        } else {
            Model::from_toml_str(&model_text, &file)?
        };
        let engine_path = match (engine, &model.engine) {
            (Some(p), _) => Some(p.to_path_buf()),
            (None, Some(named)) => Some(model_path.parent().unwrap_or(Path::new(".")).join(named)),
            (None, None) => None,
        };
        let engine = match engine_path {
            Some(path) => {
                let spec = EngineFile::from_path(&path)?;
                if spec.pressure_trace.is_some() {
                    return Err(BuildError::Unpackable {
                        file: path.display().to_string(),
                        reason: "an engine with a measured pressure trace cannot be packed \
                                 into an FMU yet (its trace file is not carried)",
                    });
                }
                let text = std::fs::read_to_string(&path).map_err(io(&path))?;
                Some((text, is_json(&path)))
            }
            None => None,
        };
        Ok(Source {
            model,
            model_text,
            model_json,
            engine,
        })
    }

    /// The archives' file stem: `Driveline`, or `DrivelineEngine` with an engine inside.
    pub fn archive_stem(&self) -> &'static str {
        if self.engine.is_some() {
            "DrivelineEngine"
        } else {
            MODEL_IDENTIFIER
        }
    }
}

impl Source {
    /// The interface its FMU declares.
    pub fn interface(&self) -> Interface {
        let table = variable_table(&self.model, self.engine.is_some());
        let token = instantiation_token(
            &resource_text(
                &self.model_text,
                self.engine.as_ref().map(|(t, _)| t.as_str()),
            ),
            &table,
        );
        Interface {
            identifier: MODEL_IDENTIFIER,
            model_name: self.model.name.clone(),
            description: self.model.description.clone(),
            table,
            token,
            can_interpolate_inputs: true,
            max_output_derivative_order: 0,
        }
    }

    /// The resource files: the model file, and the engine file inside.
    fn resources(&self) -> Vec<(String, &str)> {
        let mut files = vec![(
            RESOURCE_MODEL_FILES[usize::from(self.model_json)].to_string(),
            self.model_text.as_str(),
        )];
        if let Some((text, json)) = &self.engine {
            files.push((
                RESOURCE_ENGINE_FILES[usize::from(*json)].to_string(),
                text.as_str(),
            ));
        }
        files
    }
}

/// An engine model file as the engine FMU (`Engine.fmu`) packs it.
pub struct EngineSource {
    /// The engine file's table.
    pub table: toml::Table,
    /// Its name.
    pub name: String,
    /// Its cylinders.
    pub cylinders: usize,
    text: String,
    json: bool,
}

impl EngineSource {
    /// Reads and validates the engine file at `path` (a pressure trace is refused, as for the
    /// driveline with the engine inside).
    pub fn read(path: &Path) -> Result<EngineSource, BuildError> {
        let text = std::fs::read_to_string(path).map_err(io(path))?;
        let json = is_json(path);
        let file = path.display().to_string();
        let table = EngineFile::table(&text, json, &file)?;
        let spec = EngineFile::from_path(path)?;
        if spec.pressure_trace.is_some() {
            return Err(BuildError::Unpackable {
                file,
                reason: "an engine with a measured pressure trace cannot be packed into an \
                         FMU yet (its trace file is not carried)",
            });
        }
        Ok(EngineSource {
            table,
            name: spec.name,
            cylinders: spec.geometry.cylinders,
            text,
            json,
        })
    }

    /// The interface the engine FMU declares.
    pub fn interface(&self) -> Interface {
        let table = VariableTable::engine(&self.table, self.cylinders, ENGINE_START_SPEED);
        let token = instantiation_token(&resource_text(&self.text, None), &table);
        Interface {
            identifier: ENGINE_IDENTIFIER,
            model_name: self.name.clone(),
            description: Some(
                "Crank-angle-resolved engine torque: gas pressure through the slider-crank, \
                 reciprocating inertia and friction, cylinder by cylinder"
                    .into(),
            ),
            table,
            token,
            can_interpolate_inputs: false,
            max_output_derivative_order: 1,
        }
    }
}

/// The model identifier of the engine FMU (the shared library's name inside it).
pub const ENGINE_IDENTIFIER: &str = "Engine";

/// A vehicle model file (`vehicle-model/1`) as the vehicle FMU (`Vehicle.fmu`) packs it.
pub struct VehicleSource {
    /// The vehicle file's table.
    pub table: toml::Table,
    /// Its name.
    pub name: String,
    /// Which wheels are driven (front left, front right, rear left, rear right).
    pub driven: [bool; 4],
    text: String,
}

impl VehicleSource {
    /// Reads and validates the vehicle file at `path`.
    pub fn read(path: &Path) -> Result<VehicleSource, BuildError> {
        let text = std::fs::read_to_string(path).map_err(io(path))?;
        let file = path.display().to_string();
        let table = VehicleFile::table(&text, &file)?;
        let vehicle = VehicleFile::from_table(table.clone(), &file)?;
        Ok(VehicleSource {
            table,
            name: vehicle.name,
            driven: std::array::from_fn(|w| vehicle.spec.axle(w).driven),
            text,
        })
    }

    /// The interface the vehicle FMU declares.
    pub fn interface(&self) -> Interface {
        let table = VariableTable::vehicle(&self.table, self.driven, START_VELOCITY);
        let token = instantiation_token(&resource_text(&self.text, None), &table);
        Interface {
            identifier: VEHICLE_IDENTIFIER,
            model_name: self.name.clone(),
            description: Some(
                "Longitudinal vehicle on slip tyres: Magic Formula with slip relaxation, load \
                 transfer, drag, rolling resistance and grade"
                    .into(),
            ),
            table,
            token,
            can_interpolate_inputs: true,
            max_output_derivative_order: 0,
        }
    }
}

/// The model identifier of the vehicle FMU.
pub const VEHICLE_IDENTIFIER: &str = "Vehicle";

/// Writes `<out>/fmi2/Vehicle.fmu` and `<out>/fmi3/Vehicle.fmu` for `vehicle` with the shared
/// library `lib`; returns the two archive paths.
pub fn package_vehicle(
    vehicle: &VehicleSource,
    lib: &Path,
    out: &Path,
) -> Result<Vec<PathBuf>, BuildError> {
    write_archives(
        VEHICLE_IDENTIFIER,
        &vehicle.interface(),
        &[(RESOURCE_VEHICLE_FILE.to_string(), vehicle.text.as_str())],
        lib,
        out,
    )
}

/// Start value of the engine FMU's `speed`, rad/s (1000 rpm, the driveline's `initial_rpm`).
const ENGINE_START_SPEED: f64 = DEFAULT_INITIAL_RPM * std::f64::consts::PI / 30.0;

/// What a `modelDescription.xml` declares.
pub struct Interface {
    /// `modelIdentifier`: the shared library's name.
    pub identifier: &'static str,
    /// `modelName`.
    pub model_name: String,
    /// `description`.
    pub description: Option<String>,
    /// The variables.
    pub table: VariableTable,
    /// FMI 2 `guid`, FMI 3 `instantiationToken`.
    pub token: String,
    /// FMI 2 `canInterpolateInputs`.
    pub can_interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder`.
    pub max_output_derivative_order: u32,
}

/// `modelDescription.xml` of `interface`; `date` is the `generationDateAndTime` (omitted when
/// `None`, as in the checked-in descriptions).
pub fn model_description(interface: &Interface, version: FmiVersion, date: Option<&str>) -> String {
    let table = &interface.table;
    let token = interface.token.clone();
    let mut x = Xml::new();
    let mut root = vec![
        (
            "fmiVersion",
            match version {
                FmiVersion::Fmi2 => "2.0",
                FmiVersion::Fmi3 => "3.0",
            }
            .to_string(),
        ),
        ("modelName", interface.model_name.clone()),
        (
            match version {
                FmiVersion::Fmi2 => "guid",
                FmiVersion::Fmi3 => "instantiationToken",
            },
            token,
        ),
    ];
    if let Some(d) = &interface.description {
        root.push(("description", d.clone()));
    }
    root.push((
        "generationTool",
        format!("Driveline fmu-build {}", env!("CARGO_PKG_VERSION")),
    ));
    if let Some(d) = date {
        root.push(("generationDateAndTime", d.to_string()));
    }
    root.push(("variableNamingConvention", "structured".into()));
    if version == FmiVersion::Fmi2 {
        root.push(("numberOfEventIndicators", "0".into()));
    }
    x.open("fmiModelDescription", &root);

    let t = || "true".to_string();
    let f = || "false".to_string();
    let mut cs = vec![
        ("modelIdentifier", interface.identifier.to_string()),
        ("canHandleVariableCommunicationStepSize", t()),
    ];
    match version {
        FmiVersion::Fmi2 => cs.extend([
            (
                "canInterpolateInputs",
                interface.can_interpolate_inputs.to_string(),
            ),
            (
                "maxOutputDerivativeOrder",
                interface.max_output_derivative_order.to_string(),
            ),
            ("canRunAsynchronuously", f()),
            ("canBeInstantiatedOnlyOncePerProcess", f()),
            ("canNotUseMemoryManagementFunctions", t()),
            ("canGetAndSetFMUstate", t()),
            ("canSerializeFMUstate", t()),
            ("providesDirectionalDerivative", f()),
        ]),
        FmiVersion::Fmi3 => cs.extend([
            ("canGetAndSetFMUState", t()),
            ("canSerializeFMUState", t()),
            ("providesDirectionalDerivatives", f()),
            ("providesAdjointDerivatives", f()),
            ("canBeInstantiatedOnlyOncePerProcess", f()),
            (
                "maxOutputDerivativeOrder",
                interface.max_output_derivative_order.to_string(),
            ),
            ("hasEventMode", f()),
            ("providesIntermediateUpdate", f()),
            ("canReturnEarlyAfterIntermediateUpdate", f()),
        ]),
    }
    x.empty("CoSimulation", &cs);

    x.open("UnitDefinitions", &[]);
    for u in UNITS
        .iter()
        .filter(|u| table.variables.iter().any(|v| v.unit == u.name))
    {
        x.open("Unit", &[("name", u.name.to_string())]);
        let mut base: Vec<(&str, String)> = ["kg", "m", "s", "rad"]
            .iter()
            .zip(u.base)
            .filter(|(_, e)| *e != 0)
            .map(|(n, e)| (*n, e.to_string()))
            .collect();
        if u.factor != 1.0 {
            base.push(("factor", num(u.factor)));
        }
        x.empty("BaseUnit", &base);
        if let Some((name, factor)) = u.display {
            x.empty(
                "DisplayUnit",
                &[("name", name.to_string()), ("factor", num(factor))],
            );
        }
        x.close("Unit");
    }
    x.close("UnitDefinitions");

    x.open("LogCategories", &[]);
    for (name, description) in LOG_CATEGORIES {
        x.empty(
            "Category",
            &[
                ("name", name.to_string()),
                ("description", description.to_string()),
            ],
        );
    }
    x.close("LogCategories");
    x.empty(
        "DefaultExperiment",
        &[
            ("startTime", "0".into()),
            ("stopTime", "1".into()),
            ("stepSize", "0.001".into()),
        ],
    );

    x.open("ModelVariables", &[]);
    for v in &table.variables {
        let mut attrs = vec![
            ("name", v.name.clone()),
            ("valueReference", v.value_reference.to_string()),
            ("description", v.description.clone()),
            ("causality", v.causality.as_str().to_string()),
            ("variability", v.variability.as_str().to_string()),
        ];
        match v.causality {
            Causality::Parameter => attrs.push(("initial", "exact".into())),
            Causality::Output | Causality::CalculatedParameter => {
                attrs.push(("initial", "calculated".into()))
            }
            _ => {}
        }
        let mut type_attrs: Vec<(&str, String)> = Vec::new();
        if !v.unit.is_empty() && v.var_type == VarType::Real {
            type_attrs.push(("unit", v.unit.to_string()));
            if let Some((display, _)) = UNITS
                .iter()
                .find(|u| u.name == v.unit)
                .and_then(|u| u.display)
            {
                type_attrs.push(("displayUnit", display.to_string()));
            }
        }
        if let Some(s) = v.start {
            type_attrs.push((
                "start",
                match v.var_type {
                    VarType::Real => num(s),
                    VarType::Integer => format!("{}", s as i64),
                },
            ));
        }
        match version {
            FmiVersion::Fmi2 => {
                x.open("ScalarVariable", &attrs);
                x.empty(
                    match v.var_type {
                        VarType::Real => "Real",
                        VarType::Integer => "Integer",
                    },
                    &type_attrs,
                );
                x.close("ScalarVariable");
            }
            FmiVersion::Fmi3 => {
                attrs.extend(type_attrs);
                x.empty(
                    match v.var_type {
                        VarType::Real => "Float64",
                        VarType::Integer => "Int32",
                    },
                    &attrs,
                );
            }
        }
    }
    x.close("ModelVariables");

    x.open("ModelStructure", &[]);
    let outputs: Vec<_> = table
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    // The initial unknowns: the outputs, and the calculated parameters (FMI 2 section 2.2.8,
    // FMI 3 section 2.4.8).
    let initial: Vec<_> = table
        .variables
        .iter()
        .filter(|v| {
            matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter
            )
        })
        .collect();
    // The inputs an output depends on directly, by 1-based position in ModelVariables (FMI 2)
    // or by value reference (FMI 3). A driveline's outputs depend on no input at the same
    // communication point (speeds, angles and element torques are states of the simulator):
    // `dependencies=""`, so that a master does not see an algebraic loop where the engine
    // torque depends on them; the engine's outputs depend on its inputs. Initially the
    // driveline's do depend on its input (the quasi-static state): no attribute there.
    let dependencies = |v: &driveline::fmi::variables::Variable, offset: u32| {
        v.depends_on
            .iter()
            .map(|vr| (vr + offset).to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    match version {
        FmiVersion::Fmi2 => {
            let index =
                |v: &&driveline::fmi::variables::Variable| (v.value_reference + 1).to_string();
            x.open("Outputs", &[]);
            for v in &outputs {
                x.empty(
                    "Unknown",
                    &[("index", index(v)), ("dependencies", dependencies(v, 1))],
                );
            }
            x.close("Outputs");
            x.open("InitialUnknowns", &[]);
            for v in &initial {
                x.empty("Unknown", &[("index", index(v))]);
            }
            x.close("InitialUnknowns");
        }
        FmiVersion::Fmi3 => {
            for v in &outputs {
                x.empty(
                    "Output",
                    &[
                        ("valueReference", v.value_reference.to_string()),
                        ("dependencies", dependencies(v, 0)),
                    ],
                );
            }
            for v in &initial {
                x.empty(
                    "InitialUnknown",
                    &[("valueReference", v.value_reference.to_string())],
                );
            }
        }
    }
    x.close("ModelStructure");
    x.close("fmiModelDescription");
    x.finish()
}

/// The current UTC time as `YYYY-MM-DDThh:mm:ssZ` (or `SOURCE_DATE_EPOCH` when set).
pub fn now_utc() -> String {
    let secs = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.parse::<i64>().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_secs() as i64)
                .unwrap_or(0)
        });
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil-from-days (H. Hinnant).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

/// Builds the `cdylib` in release mode: with `cargo zigbuild` for glibc 2.17 when it is on the
/// PATH (or `DRIVELINE_ZIGBUILD=1`), else with plain `cargo build`. Returns the library path.
pub fn build_cdylib(workspace: &Path) -> Result<PathBuf, BuildError> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let zig = std::env::var("DRIVELINE_ZIGBUILD")
        .map(|v| v != "0")
        .unwrap_or_else(|_| {
            Command::new(&cargo)
                .args(["zigbuild", "--help"])
                .output()
                .is_ok_and(|o| o.status.success())
        });
    let mut cmd = Command::new(&cargo);
    cmd.current_dir(workspace);
    let lib = if zig {
        cmd.args([
            "zigbuild",
            "--release",
            "--lib",
            "-p",
            "driveline",
            "--no-default-features",
            "--target",
            "x86_64-unknown-linux-gnu.2.17",
        ]);
        workspace.join("target/x86_64-unknown-linux-gnu/release/libdriveline.so")
    } else {
        cmd.args([
            "build",
            "--release",
            "--lib",
            "-p",
            "driveline",
            "--no-default-features",
        ]);
        workspace.join("target/release/libdriveline.so")
    };
    let status = cmd.status().map_err(|e| BuildError::Cargo(e.to_string()))?;
    if !status.success() {
        return Err(BuildError::Cargo(format!("{cmd:?} exited with {status}")));
    }
    Ok(lib)
}

/// Writes `<out>/fmi2/<stem>.fmu` and `<out>/fmi3/<stem>.fmu` ([`Source::archive_stem`]) for
/// `source` with the shared library `lib`; returns the two archive paths.
pub fn package(source: &Source, lib: &Path, out: &Path) -> Result<Vec<PathBuf>, BuildError> {
    write_archives(
        source.archive_stem(),
        &source.interface(),
        &source.resources(),
        lib,
        out,
    )
}

/// Writes `<out>/fmi2/Engine.fmu` and `<out>/fmi3/Engine.fmu` for `engine` with the shared
/// library `lib` (the same library as the driveline's, named `Engine` inside); returns the two
/// archive paths.
pub fn package_engine(
    engine: &EngineSource,
    lib: &Path,
    out: &Path,
) -> Result<Vec<PathBuf>, BuildError> {
    let resource = RESOURCE_ENGINE_FILES[usize::from(engine.json)].to_string();
    write_archives(
        ENGINE_IDENTIFIER,
        &engine.interface(),
        &[(resource, engine.text.as_str())],
        lib,
        out,
    )
}

/// The two archives of `interface`: its description, the library as
/// `binaries/<platform>/<identifier>.so` and `resources` (name in `resources/`, text).
fn write_archives(
    stem: &str,
    interface: &Interface,
    resources: &[(String, &str)],
    lib: &Path,
    out: &Path,
) -> Result<Vec<PathBuf>, BuildError> {
    let binary = std::fs::read(lib).map_err(io(lib))?;
    let date = now_utc();
    let mut written = Vec::new();
    for version in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
        let dir = out.join(version.dir());
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        let path = dir.join(format!("{stem}.fmu"));
        let f = std::fs::File::create(&path).map_err(io(&path))?;
        let mut zip = zip::ZipWriter::new(f);
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("modelDescription.xml", opts)?;
        zip.write_all(model_description(interface, version, Some(&date)).as_bytes())
            .map_err(io(&path))?;
        zip.start_file(
            format!(
                "binaries/{}/{}.so",
                version.platform(),
                interface.identifier
            ),
            opts.unix_permissions(0o755),
        )?;
        zip.write_all(&binary).map_err(io(&path))?;
        for (name, text) in resources {
            zip.start_file(format!("resources/{name}"), opts)?;
            zip.write_all(text.as_bytes()).map_err(io(&path))?;
        }
        zip.finish()?;
        written.push(path);
    }
    Ok(written)
}

/// Path of the checked-in description of a model file for a version:
/// `modelDescription/<model file stem>/<fmi2|fmi3>/modelDescription.xml`.
pub fn checked_in_path(workspace: &Path, model_path: &Path, version: FmiVersion) -> PathBuf {
    let stem = model_path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    workspace
        .join("modelDescription")
        .join(stem)
        .join(version.dir())
        .join("modelDescription.xml")
}

/// Whether a file is an engine model file (`engine-model/1`) rather than a driveline model.
pub fn is_engine_file(path: &Path) -> bool {
    std::fs::read_to_string(path).is_ok_and(|t| {
        t.contains("format = \"engine-model/1\"") || t.contains("\"format\": \"engine-model/1\"")
    })
}

/// Whether a file is a vehicle model file (`vehicle-model/1`).
pub fn is_vehicle_file(path: &Path) -> bool {
    std::fs::read_to_string(path).is_ok_and(|t| t.contains("format = \"vehicle-model/1\""))
}

/// The model and engine files of a directory (its `*.toml` files that are `driveline-model/1`
/// or `engine-model/1`), sorted: those whose descriptions are checked in.
pub fn described_files(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == "toml")
            && (is_engine_file(&path)
                || is_vehicle_file(&path)
                || std::fs::read_to_string(&path)
                    .is_ok_and(|t| t.contains("format = \"driveline-model/1\"")))
        {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}

/// The interface of the FMU a model, engine or vehicle file is packed into (a driveline
/// model without an engine inside).
pub fn interface_of(path: &Path) -> Result<Interface, BuildError> {
    Ok(if is_engine_file(path) {
        EngineSource::read(path)?.interface()
    } else if is_vehicle_file(path) {
        VehicleSource::read(path)?.interface()
    } else {
        Source::read(path, None)?.interface()
    })
}

/// Packs a driveline (with the engine it names inside), engine or vehicle file into its FMUs
/// (FMI 2 and 3) in `<out>/fmi2/`, `<out>/fmi3/`; returns the model identifier and the archives.
pub fn package_file(
    path: &Path,
    lib: &Path,
    out: &Path,
) -> Result<(&'static str, Vec<PathBuf>), BuildError> {
    Ok(if is_engine_file(path) {
        (
            ENGINE_IDENTIFIER,
            package_engine(&EngineSource::read(path)?, lib, out)?,
        )
    } else if is_vehicle_file(path) {
        (
            VEHICLE_IDENTIFIER,
            package_vehicle(&VehicleSource::read(path)?, lib, out)?,
        )
    } else {
        (
            MODEL_IDENTIFIER,
            package(&Source::read(path, None)?, lib, out)?,
        )
    })
}

/// The checked-in form (no generation date) of a model or engine file's description.
pub fn checked_in_description(
    model_path: &Path,
    version: FmiVersion,
) -> Result<String, BuildError> {
    Ok(model_description(&interface_of(model_path)?, version, None))
}
