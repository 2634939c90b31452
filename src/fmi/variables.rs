//! The one table of FMU variables: it gives the value references the runtime answers to and
//! everything `fmu-build` writes into `modelDescription.xml` (names, causality, variability,
//! units, start values). Value references are the positions in [`VariableTable::variables`].
#![forbid(unsafe_code)]

use crate::model::{Element, Load, Model, ModelError, NodeKind};
use crate::transient::SolverOptions;

/// FMI causality of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// The independent variable `time`.
    Independent,
    /// Set by the importer before initialization, fixed afterwards.
    Parameter,
    /// Set by the importer at every communication point.
    Input,
    /// Computed by the FMU.
    Output,
    /// Computed by the FMU from the parameters, fixed after initialization.
    CalculatedParameter,
}

impl Causality {
    /// The attribute value in modelDescription.xml.
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Independent => "independent",
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::CalculatedParameter => "calculatedParameter",
        }
    }
}

/// FMI variability of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialization (every parameter: changing one needs a new assembly and modal
    /// basis, which the engine builds only at `exitInitializationMode`).
    Fixed,
    /// Changes continuously (inputs, outputs, time).
    Continuous,
}

impl Variability {
    /// The attribute value in modelDescription.xml.
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Continuous => "continuous",
        }
    }
}

/// Data type of a variable (FMI 2 `Real`/`Integer`, FMI 3 `Float64`/`Int32`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    /// 64-bit float.
    Real,
    /// 32-bit signed integer.
    Integer,
}

/// What a parameter sets.
#[derive(Debug, Clone, PartialEq)]
pub enum Param {
    /// Own inertia (rotation) or mass (translation) of a model node.
    NodeMass(usize),
    /// A numeric field of a model element, addressed by its path in the model file
    /// (`stiffness`, `drive[1].hysteresis`, `radii[2]`; indices 1-based as in the name).
    ElementField {
        /// Element index.
        element: usize,
        /// Path segments: field names and 0-based array indices.
        path: Vec<PathPart>,
    },
    /// A numeric field of a road load.
    LoadField {
        /// Load index.
        load: usize,
        /// Field name.
        field: String,
    },
    /// `solver.modal_damping`: damping ratio of every elastic mode.
    ModalDamping,
    /// `solver.modes`: number of retained modes (0: no count limit).
    Modes,
    /// `solver.max_frequency`: retain the modes up to this frequency, Hz (0: the default
    /// limit `1 / (10 solver.step)` when `solver.modes` is 0, no frequency limit otherwise).
    MaxFrequency,
    /// `solver.step`: internal integration step, s.
    Step,
    /// `initial_rpm`: engine speed at the start, rpm.
    InitialRpm,
    /// `initial_angle`: angle of the input node (the crank) at the start, rad.
    InitialAngle,
    /// A numeric field of the file of an engine FMU (`geometry.bore`) or a vehicle FMU
    /// (`front.tyre.radius`), by its path.
    FileField(Vec<PathPart>),
    /// `initial_velocity`: the vehicle FMU's speed at the start, m/s.
    InitialVelocity,
}

/// One segment of a field path inside an element table.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PathPart {
    /// A table key.
    Key(String),
    /// An array index, 0-based.
    Index(usize),
}

/// What a variable is bound to.
#[derive(Debug, Clone, PartialEq)]
pub enum Binding {
    /// Communication time, s.
    Time,
    /// Engine torque input, N·m (with an engine model inside: a torque added to its).
    EngineTorque,
    /// Throttle input of the engine model inside, in [0, 1].
    Throttle,
    /// The load input of port number `j` (the model's `ports[j]`): N·m on a rotation node, N
    /// on a translation node.
    PortLoad(usize),
    /// Speed of a rotation node (full coordinate = node index), rad/s.
    Speed(usize),
    /// Velocity of a translation node, m/s.
    Velocity(usize),
    /// Angle (rad) of a rotation node or position (m) of a translation node: the input node
    /// and the ports.
    Angle(usize),
    /// Engine FMU input: the crank speed, rad/s.
    CrankSpeed,
    /// Engine FMU input: the crank angle, rad.
    CrankAngle,
    /// Engine FMU output: the torque on the crank, N·m.
    CrankTorque,
    /// Engine FMU output: the cycle-mean torque at the speed and throttle, N·m.
    MeanTorque,
    /// Engine FMU output: the pressure in a cylinder (0-based), Pa.
    CylinderPressure(usize),
    /// Engine FMU calculated parameter: the reciprocating masses' mean inertia, kg·m².
    ReciprocatingInertia,
    /// Torque (force for translational elements) of an element.
    Torque(usize),
    /// Vehicle FMU: the speed of wheel `w` (0-3: front left, front right, rear left, rear
    /// right), rad/s: an input of a driven wheel, an output of an undriven one.
    WheelSpeed(usize),
    /// Vehicle FMU input: the road's grade, rad.
    Grade,
    /// Vehicle FMU outputs of wheel `w`: the tyre's torque on the wheel `-Fx R` (N·m), its
    /// longitudinal force `Fx` and normal load `Fz` (N), its slip.
    WheelTorque(usize),
    TyreForce(usize),
    TyreLoad(usize),
    Slip(usize),
    /// Vehicle FMU outputs: the body's velocity (m/s), position (m), acceleration (m/s²).
    VehicleVelocity,
    VehiclePosition,
    VehicleAcceleration,
    /// A parameter.
    Param(Param),
}

/// One FMU variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Structured name, e.g. `clutch.drive[1].stiffness`.
    pub name: String,
    /// Value reference.
    pub value_reference: u32,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Data type.
    pub var_type: VarType,
    /// Unit name (a key of [`UNITS`]), empty for none.
    pub unit: &'static str,
    /// Start value (parameters and inputs), in the unit.
    pub start: Option<f64>,
    /// Description.
    pub description: String,
    /// What it reads or writes.
    pub binding: Binding,
    /// The inputs an output depends on directly (value references; ModelStructure).
    pub depends_on: Vec<u32>,
}

/// A unit of the UnitDefinitions: name, SI base-unit exponents (kg, m, s, rad), and an optional
/// display unit `(name, factor)` with display value = factor · value.
pub struct UnitDef {
    /// Unit name.
    pub name: &'static str,
    /// Exponents of kg, m, s, rad.
    pub base: [i32; 4],
    /// Factor of the base unit (value in SI = factor · value in this unit).
    pub factor: f64,
    /// Display unit and its factor.
    pub display: Option<(&'static str, f64)>,
}

/// Every unit a variable may use.
pub const UNITS: &[UnitDef] = &[
    UnitDef {
        name: "s",
        base: [0, 0, 1, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "Hz",
        base: [0, 0, -1, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "N.m",
        base: [1, 2, -2, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "N",
        base: [1, 1, -2, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "rad/s",
        base: [0, 0, -1, 1],
        factor: 1.0,
        display: Some(("rpm", 30.0 / std::f64::consts::PI)),
    },
    UnitDef {
        name: "m/s",
        base: [0, 1, -1, 0],
        factor: 1.0,
        display: Some(("km/h", 3.6)),
    },
    UnitDef {
        name: "rad",
        base: [0, 0, 0, 1],
        factor: 1.0,
        display: Some(("deg", 180.0 / std::f64::consts::PI)),
    },
    UnitDef {
        name: "rpm",
        base: [0, 0, -1, 1],
        factor: std::f64::consts::PI / 30.0,
        display: None,
    },
    UnitDef {
        name: "m",
        base: [0, 1, 0, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "kg",
        base: [1, 0, 0, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "kg.m2",
        base: [1, 2, 0, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "N.m/rad",
        base: [1, 2, -2, -1],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "N.m.s/rad",
        base: [1, 2, -1, -1],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "N/m",
        base: [1, 0, -2, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "N.s/m",
        base: [1, 0, -1, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "N.s2/m2",
        base: [1, -1, 0, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "s/rad",
        base: [0, 0, 1, -1],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "s/m",
        base: [0, -1, 1, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "Pa",
        base: [1, -1, -2, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "kg/m3",
        base: [1, -3, 0, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "m2",
        base: [0, 2, 0, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "m/s2",
        base: [0, 1, -2, 0],
        factor: 1.0,
        display: None,
    },
    UnitDef {
        name: "J",
        base: [1, 2, -2, 0],
        factor: 1.0,
        display: None,
    },
];

/// The names of a vehicle FMU's four wheels, in [`crate::vehicle::WHEELS`] order.
pub const WHEEL_NAMES: [&str; 4] = ["front_left", "front_right", "rear_left", "rear_right"];

/// The variables of one model, in value-reference order.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableTable {
    /// All variables; `variables[vr].value_reference == vr`.
    pub variables: Vec<Variable>,
}

/// Unit of an element field, by element type and field name.
fn field_unit(element: &Element, field: &str) -> &'static str {
    let translational = matches!(
        element,
        Element::GearMesh(_) | Element::Tyre(_) | Element::TranslationalSpring(_)
    );
    match field {
        "stiffness" if translational => "N/m",
        "stiffness" => "N.m/rad",
        "damping" if translational => "N.s/m",
        "damping" | "viscous" => "N.m.s/rad",
        "backlash" | "length" | "diameter" | "inner_diameter" | "radius" | "radii" => "m",
        "until" => "rad",
        "inertia" => "kg.m2",
        "hysteresis" | "preload_drive" | "preload_coast" | "constant" => "N.m",
        "smoothing" => "s/rad",
        "shear_modulus" => "Pa",
        "density" => "kg/m3",
        _ => "",
    }
}

/// Unit of an engine file field, by its structured name.
fn engine_field_unit(name: &str) -> &'static str {
    match name {
        "geometry.bore" | "geometry.stroke" | "geometry.conrod" => "m",
        "geometry.reciprocating_mass" => "kg",
        n if n.starts_with("gas.") && n.contains("pressure") => "Pa",
        "combustion.heat_per_cycle_full" => "J",
        "friction.a" => "Pa",
        _ => "",
    }
}

/// Unit of a vehicle file field, by its structured name.
fn vehicle_field_unit(name: &str) -> &'static str {
    let field = name.rsplit('.').next().unwrap_or(name);
    match field {
        "mass" => "kg",
        "wheelbase" | "cg_to_front" | "cg_height" | "radius" | "relaxation_length" => "m",
        "drag_area" => "m2",
        "air_density" => "kg/m3",
        "gravity" => "m/s2",
        "low_speed" => "m/s",
        "low_speed_damping" => "s/m",
        "wheel_inertia" => "kg.m2",
        _ => "",
    }
}

/// Every numeric leaf of a serialized element, with its path (integers such as `segments` are
/// structural and excluded).
fn numeric_leaves(value: &toml::Value, path: &mut Vec<PathPart>, out: &mut Vec<Vec<PathPart>>) {
    match value {
        toml::Value::Float(_) => out.push(path.clone()),
        toml::Value::Table(t) => {
            for (k, v) in t {
                path.push(PathPart::Key(k.clone()));
                numeric_leaves(v, path, out);
                path.pop();
            }
        }
        toml::Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                path.push(PathPart::Index(i));
                numeric_leaves(v, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

/// The structured-name form of a path: `drive[1].stiffness`.
fn path_name(path: &[PathPart]) -> String {
    let mut s = String::new();
    for p in path {
        match p {
            PathPart::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            PathPart::Index(i) => s.push_str(&format!("[{}]", i + 1)),
        }
    }
    s
}

fn element_value(element: &Element) -> toml::Value {
    toml::Value::try_from(element).expect("a validated element serializes to TOML")
}

/// The value at `path` inside `value`.
pub(super) fn leaf<'a>(
    value: &'a mut toml::Value,
    path: &[PathPart],
) -> Option<&'a mut toml::Value> {
    path.iter().try_fold(value, |v, p| match p {
        PathPart::Key(k) => v.as_table_mut()?.get_mut(k),
        PathPart::Index(i) => v.as_array_mut()?.get_mut(*i),
    })
}

/// A table of Real variables being built, value references in order (the engine's and the
/// vehicle's FMUs: parameters fixed, the rest continuous).
#[derive(Default)]
struct RealTable {
    vars: Vec<Variable>,
}

impl RealTable {
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        name: String,
        causality: Causality,
        unit: &'static str,
        start: Option<f64>,
        description: String,
        binding: Binding,
        depends_on: Vec<u32>,
    ) {
        let value_reference = self.vars.len() as u32;
        self.vars.push(Variable {
            name,
            value_reference,
            causality,
            variability: match causality {
                Causality::Parameter | Causality::CalculatedParameter => Variability::Fixed,
                _ => Variability::Continuous,
            },
            var_type: VarType::Real,
            unit,
            start,
            description,
            binding,
            depends_on,
        });
    }

    /// Every float field of a file (`what`: engine, vehicle) as a parameter, by its path.
    fn file_fields(&mut self, file: &toml::Table, unit_of: fn(&str) -> &'static str, what: &str) {
        let value = toml::Value::Table(file.clone());
        let mut paths = Vec::new();
        numeric_leaves(&value, &mut Vec::new(), &mut paths);
        for path in paths {
            let mut v = value.clone();
            let start = leaf(&mut v, &path).and_then(|x| x.as_float());
            let name = path_name(&path);
            self.push(
                name.clone(),
                Causality::Parameter,
                unit_of(&name),
                start,
                format!("Field '{name}' of the {what} file"),
                Binding::Param(Param::FileField(path)),
                vec![],
            );
        }
    }

    fn finish(self) -> VariableTable {
        VariableTable {
            variables: self.vars,
        }
    }
}

/// The file with the values of its [`Param::FileField`] parameters in `values` (of `table`),
/// and the list `name = value` of those that differ from their start, for messages.
pub(super) fn edited_file(
    file: &toml::Table,
    table: &VariableTable,
    values: &[f64],
) -> (toml::Table, String) {
    let mut value = toml::Value::Table(file.clone());
    let mut changed = Vec::new();
    for (v, &x) in table.variables.iter().zip(values) {
        if let Binding::Param(Param::FileField(path)) = &v.binding {
            if v.start != Some(x) {
                changed.push(format!("{} = {x}", v.name));
            }
            if let Some(slot) = leaf(&mut value, path) {
                *slot = toml::Value::Float(x);
            }
        }
    }
    let toml::Value::Table(table) = value else {
        unreachable!("a table stays a table")
    };
    (table, changed.join(", "))
}

impl VariableTable {
    /// Builds the table of a model with the solver defaults `options` and start speed
    /// `initial_rpm`; `with_engine`: the FMU carries an engine model (the `throttle` input).
    pub fn new(
        model: &Model,
        options: &SolverOptions,
        initial_rpm: f64,
        with_engine: bool,
    ) -> VariableTable {
        let mut vars: Vec<Variable> = Vec::new();
        let mut push = |name: String,
                        causality: Causality,
                        variability: Variability,
                        var_type: VarType,
                        unit: &'static str,
                        start: Option<f64>,
                        description: String,
                        binding: Binding| {
            let value_reference = vars.len() as u32;
            vars.push(Variable {
                name,
                value_reference,
                causality,
                variability,
                var_type,
                unit,
                start,
                description,
                binding,
                depends_on: Vec::new(),
            });
        };
        use Causality as C;
        use Variability as V;
        push(
            "time".into(),
            C::Independent,
            V::Continuous,
            VarType::Real,
            "s",
            None,
            "Simulation time".into(),
            Binding::Time,
        );
        let input = &model.nodes[model.input].name;
        push(
            "engine_torque".into(),
            C::Input,
            V::Continuous,
            VarType::Real,
            "N.m",
            Some(0.0),
            if with_engine {
                format!("External torque acting on node '{input}', added to the engine model's")
            } else {
                format!("Engine torque acting on node '{input}'")
            },
            Binding::EngineTorque,
        );
        if with_engine {
            push(
                "throttle".into(),
                C::Input,
                V::Continuous,
                VarType::Real,
                "",
                Some(0.0),
                "Throttle of the engine model, from 0 (idle intake pressure) to 1 (full load)"
                    .into(),
                Binding::Throttle,
            );
        }
        for (j, &n) in model.ports.iter().enumerate() {
            let node = &model.nodes[n];
            let (field, unit, what) = match node.kind {
                NodeKind::Rotation => ("load_torque", "N.m", "Torque"),
                NodeKind::Translation => ("load_force", "N", "Force"),
            };
            push(
                format!("{}.{field}", node.name),
                C::Input,
                V::Continuous,
                VarType::Real,
                unit,
                Some(0.0),
                format!(
                    "{what} acting on port '{}' from outside (a tyre's reaction), positive in \
                     the node's positive sense",
                    node.name
                ),
                Binding::PortLoad(j),
            );
        }
        // A port's speed and angle are outputs whether or not the model lists the node.
        let port_speeds = model.ports.iter().filter(|p| !model.outputs.contains(p));
        for &n in model.outputs.iter().chain(port_speeds) {
            let node = &model.nodes[n];
            match node.kind {
                NodeKind::Rotation => push(
                    format!("{}.speed", node.name),
                    C::Output,
                    V::Continuous,
                    VarType::Real,
                    "rad/s",
                    None,
                    format!("Angular speed of node '{}'", node.name),
                    Binding::Speed(n),
                ),
                NodeKind::Translation => push(
                    format!("{}.velocity", node.name),
                    C::Output,
                    V::Continuous,
                    VarType::Real,
                    "m/s",
                    None,
                    format!("Velocity of node '{}'", node.name),
                    Binding::Velocity(n),
                ),
            }
        }
        push(
            format!("{input}.angle"),
            C::Output,
            V::Continuous,
            VarType::Real,
            "rad",
            None,
            format!("Angle of the input node '{input}' (crank angle)"),
            Binding::Angle(model.input),
        );
        for &n in model.ports.iter().filter(|&&p| p != model.input) {
            let node = &model.nodes[n];
            let (field, unit, what) = match node.kind {
                NodeKind::Rotation => ("angle", "rad", "Angle"),
                NodeKind::Translation => ("position", "m", "Position"),
            };
            push(
                format!("{}.{field}", node.name),
                C::Output,
                V::Continuous,
                VarType::Real,
                unit,
                None,
                format!("{what} of port '{}'", node.name),
                Binding::Angle(n),
            );
        }
        for &e in &model.torques {
            let el = &model.elements[e];
            // Forces, N (as `Simulator::element_output` reports them).
            let translational = matches!(el, Element::TranslationalSpring(_) | Element::Tyre(_));
            push(
                format!("{}.torque", el.name()),
                C::Output,
                V::Continuous,
                VarType::Real,
                if translational { "N" } else { "N.m" },
                None,
                format!(
                    "{} transmitted by element '{}'",
                    if translational { "Force" } else { "Torque" },
                    el.name()
                ),
                Binding::Torque(e),
            );
        }
        for (i, node) in model.nodes.iter().enumerate() {
            let (field, unit) = match node.kind {
                NodeKind::Rotation => ("inertia", "kg.m2"),
                NodeKind::Translation => ("mass", "kg"),
            };
            push(
                format!("{}.{field}", node.name),
                C::Parameter,
                V::Fixed,
                VarType::Real,
                unit,
                Some(node.own_mass()),
                format!("Own {field} of node '{}'", node.name),
                Binding::Param(Param::NodeMass(i)),
            );
        }
        for (e, el) in model.elements.iter().enumerate() {
            let value = element_value(el);
            let mut paths = Vec::new();
            numeric_leaves(&value, &mut Vec::new(), &mut paths);
            for path in paths {
                let mut v = value.clone();
                let start = leaf(&mut v, &path).and_then(|x| x.as_float());
                let field = match path.iter().rev().find_map(|p| match p {
                    PathPart::Key(k) => Some(k.as_str()),
                    PathPart::Index(_) => None,
                }) {
                    Some(f) => f.to_string(),
                    None => continue,
                };
                let pname = path_name(&path);
                push(
                    format!("{}.{pname}", el.name()),
                    C::Parameter,
                    V::Fixed,
                    VarType::Real,
                    field_unit(el, &field),
                    start,
                    format!("Field '{pname}' of {} '{}'", el.type_name(), el.name()),
                    Binding::Param(Param::ElementField { element: e, path }),
                );
            }
        }
        for (l, load) in model.loads.iter().enumerate() {
            let Load::RoadLoad(r) = load;
            let mut fields = vec![("rolling", "N", r.rolling), ("aero", "N.s2/m2", r.aero)];
            if let Some(s) = r.smoothing {
                fields.push(("smoothing", "s/m", s));
            }
            for (field, unit, start) in fields {
                push(
                    format!("road_load[{}].{field}", l + 1),
                    C::Parameter,
                    V::Fixed,
                    VarType::Real,
                    unit,
                    Some(start),
                    format!("Field '{field}' of the road load on node '{}'", r.node),
                    Binding::Param(Param::LoadField {
                        load: l,
                        field: field.to_string(),
                    }),
                );
            }
        }
        push(
            "solver.modal_damping".into(),
            C::Parameter,
            V::Fixed,
            VarType::Real,
            "",
            Some(options.modal_damping),
            "Damping ratio on every elastic mode (rigid-body modes undamped)".into(),
            Binding::Param(Param::ModalDamping),
        );
        push(
            "solver.modes".into(),
            C::Parameter,
            V::Fixed,
            VarType::Integer,
            "",
            Some(options.modes.unwrap_or(0) as f64),
            "Number of retained modes, rigid-body modes included (pseudo-modal solver; 0: no \
             count limit, the modes up to solver.max_frequency; a count alone replaces the \
             default frequency limit)"
                .into(),
            Binding::Param(Param::Modes),
        );
        push(
            "solver.max_frequency".into(),
            C::Parameter,
            V::Fixed,
            VarType::Real,
            "Hz",
            Some(0.0),
            "Retain the modes up to this frequency (pseudo-modal solver; with solver.modes, \
             both limits; 0: 1/(10 solver.step) when solver.modes is 0, none otherwise), plus \
             the static-correction modes of closed contacts"
                .into(),
            Binding::Param(Param::MaxFrequency),
        );
        push(
            "solver.step".into(),
            C::Parameter,
            V::Fixed,
            VarType::Real,
            "s",
            Some(options.step),
            "Internal integration step (the last of a communication step that is not a multiple of it is shortened)".into(),
            Binding::Param(Param::Step),
        );
        push(
            "initial_rpm".into(),
            C::Parameter,
            V::Fixed,
            VarType::Real,
            "rpm",
            Some(initial_rpm),
            "Engine speed at the start (rigid-body motion at kinematically consistent speeds)"
                .into(),
            Binding::Param(Param::InitialRpm),
        );
        push(
            "initial_angle".into(),
            C::Parameter,
            V::Fixed,
            VarType::Real,
            "rad",
            Some(0.0),
            "Angle of the input node (the crank angle) at the start; every other angle follows from the quasi-static deflection relative to it".into(),
            Binding::Param(Param::InitialAngle),
        );
        VariableTable { variables: vars }
    }

    /// The table of an engine FMU: inputs `speed`, `crank_angle`, `throttle`; outputs
    /// `torque`, `mean_torque` and `cylinder[i].pressure` (each depending directly on the
    /// inputs it is computed from); every float field of the engine file `file` as a
    /// parameter (integers, the cylinder count and firing order, fix the layout and are not
    /// parameters).
    pub fn engine(file: &toml::Table, cylinders: usize, start_speed: f64) -> VariableTable {
        let mut t = RealTable::default();
        use Causality as C;
        t.push(
            "time".into(),
            C::Independent,
            "s",
            None,
            "Simulation time".into(),
            Binding::Time,
            vec![],
        );
        let (speed, angle, throttle) = (1, 2, 3);
        t.push(
            "speed".into(),
            C::Input,
            "rad/s",
            Some(start_speed),
            "Crank speed".into(),
            Binding::CrankSpeed,
            vec![],
        );
        t.push(
            "crank_angle".into(),
            C::Input,
            "rad",
            Some(0.0),
            "Crank angle (0: firing TDC of the first cylinder of the firing order)".into(),
            Binding::CrankAngle,
            vec![],
        );
        t.push(
            "throttle".into(),
            C::Input,
            "",
            Some(0.0),
            "Throttle, from 0 (idle intake pressure) to 1 (full load)".into(),
            Binding::Throttle,
            vec![],
        );
        t.push(
            "torque".into(),
            C::Output,
            "N.m",
            None,
            "Torque on the crank: gas, reciprocating inertia and friction".into(),
            Binding::CrankTorque,
            vec![speed, angle, throttle],
        );
        t.push(
            "mean_torque".into(),
            C::Output,
            "N.m",
            None,
            "Mean torque over the engine cycle at the speed and throttle".into(),
            Binding::MeanTorque,
            vec![speed, throttle],
        );
        t.push(
            "reciprocating_inertia".into(),
            C::CalculatedParameter,
            "kg.m2",
            None,
            "Mean inertia of the reciprocating masses about the crank: the torque output leaves \
             it out, it belongs to the inertia of the node the engine drives"
                .into(),
            Binding::ReciprocatingInertia,
            vec![],
        );
        for c in 0..cylinders {
            t.push(
                format!("cylinder[{}].pressure", c + 1),
                C::Output,
                "Pa",
                None,
                format!("Pressure in cylinder {}", c + 1),
                Binding::CylinderPressure(c),
                vec![angle, throttle],
            );
        }
        t.file_fields(file, engine_field_unit, "engine");
        t.finish()
    }

    /// The table of a vehicle FMU (`file`: the vehicle file's table, `driven`: which of the
    /// four wheels are driven): inputs the driven wheels' `<wheel>.speed` and `grade`;
    /// outputs per wheel `<wheel>.torque` (`-Fx R`, for the driveline's port), `.fx`, `.fz`,
    /// `.slip` (and `.speed` of an undriven wheel), and `vehicle.velocity`, `.position`,
    /// `.acceleration`; every float field of the file and `initial_velocity` parameters. The
    /// forces depend directly on the driven wheels' speeds (the low-speed damping and the load
    /// transfer take them) and on the grade.
    pub fn vehicle(file: &toml::Table, driven: [bool; 4], initial_velocity: f64) -> VariableTable {
        let mut t = RealTable::default();
        use Causality as C;
        t.push(
            "time".into(),
            C::Independent,
            "s",
            None,
            "Simulation time".into(),
            Binding::Time,
            vec![],
        );
        let mut inputs = Vec::new();
        for (w, wheel) in WHEEL_NAMES.iter().enumerate().filter(|(w, _)| driven[*w]) {
            inputs.push((inputs.len() + 1) as u32);
            t.push(
                format!("{wheel}.speed"),
                C::Input,
                "rad/s",
                Some(0.0),
                format!("Speed of the driven wheel {wheel} (the driveline's)"),
                Binding::WheelSpeed(w),
                vec![],
            );
        }
        inputs.push((inputs.len() + 1) as u32);
        t.push(
            "grade".into(),
            C::Input,
            "rad",
            Some(0.0),
            "Road grade, positive uphill".into(),
            Binding::Grade,
            vec![],
        );
        for (w, wheel) in WHEEL_NAMES.iter().enumerate() {
            t.push(
                format!("{wheel}.torque"),
                C::Output,
                "N.m",
                None,
                format!("Torque of the tyre on wheel {wheel}, -Fx R (the driveline port's load)"),
                Binding::WheelTorque(w),
                inputs.clone(),
            );
            t.push(
                format!("{wheel}.fx"),
                C::Output,
                "N",
                None,
                format!("Longitudinal force of the road on tyre {wheel}, forward positive"),
                Binding::TyreForce(w),
                inputs.clone(),
            );
            t.push(
                format!("{wheel}.fz"),
                C::Output,
                "N",
                None,
                format!("Normal load of tyre {wheel}"),
                Binding::TyreLoad(w),
                inputs.clone(),
            );
            t.push(
                format!("{wheel}.slip"),
                C::Output,
                "",
                None,
                format!("Longitudinal slip of tyre {wheel} (the relaxed slip)"),
                Binding::Slip(w),
                vec![],
            );
            if !driven[w] {
                t.push(
                    format!("{wheel}.speed"),
                    C::Output,
                    "rad/s",
                    None,
                    format!("Speed of the undriven wheel {wheel}"),
                    Binding::WheelSpeed(w),
                    vec![],
                );
            }
        }
        t.push(
            "vehicle.velocity".into(),
            C::Output,
            "m/s",
            None,
            "Velocity of the vehicle".into(),
            Binding::VehicleVelocity,
            vec![],
        );
        t.push(
            "vehicle.position".into(),
            C::Output,
            "m",
            None,
            "Distance travelled since the start".into(),
            Binding::VehiclePosition,
            vec![],
        );
        t.push(
            "vehicle.acceleration".into(),
            C::Output,
            "m/s2",
            None,
            "Acceleration of the vehicle".into(),
            Binding::VehicleAcceleration,
            inputs.clone(),
        );
        t.push(
            "initial_velocity".into(),
            C::Parameter,
            "m/s",
            Some(initial_velocity),
            "Velocity at the start, every wheel rolling without slip (give the driveline's \
             initial wheel speed times the tyre radius)"
                .into(),
            Binding::Param(Param::InitialVelocity),
            vec![],
        );
        t.file_fields(file, vehicle_field_unit, "vehicle");
        t.finish()
    }

    /// The variable with this value reference.
    pub fn get(&self, vr: u32) -> Option<&Variable> {
        self.variables.get(vr as usize)
    }

    /// The variable with this name.
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// A text fingerprint of the interface (names, value references, types, causalities) that
    /// the instantiation token is derived from.
    pub fn fingerprint(&self) -> String {
        self.variables
            .iter()
            .map(|v| {
                format!(
                    "{}:{}:{:?}:{}\n",
                    v.value_reference,
                    v.name,
                    v.var_type,
                    v.causality.as_str()
                )
            })
            .collect()
    }
}

/// Applies physical parameter values (`(param, value)` pairs) to a copy of `model` and
/// re-validates it. Solver parameters are ignored here.
pub fn apply_parameters(model: &Model, values: &[(&Param, f64)]) -> Result<Model, ModelError> {
    let mut m = model.clone();
    let mut touched: Vec<Option<toml::Value>> = vec![None; m.elements.len()];
    for &(p, v) in values {
        match p {
            Param::NodeMass(n) => {
                let node = &mut m.nodes[*n];
                match node.kind {
                    NodeKind::Rotation => node.inertia = Some(v),
                    NodeKind::Translation => node.mass = Some(v),
                }
            }
            Param::ElementField { element, path } => {
                let value =
                    touched[*element].get_or_insert_with(|| element_value(&m.elements[*element]));
                if let Some(x) = leaf(value, path) {
                    *x = toml::Value::Float(v);
                }
            }
            Param::LoadField { load, field } => {
                let Load::RoadLoad(r) = &mut m.loads[*load];
                match field.as_str() {
                    "rolling" => r.rolling = v,
                    "aero" => r.aero = v,
                    _ => r.smoothing = Some(v),
                }
            }
            Param::ModalDamping
            | Param::Modes
            | Param::MaxFrequency
            | Param::Step
            | Param::InitialRpm
            | Param::InitialAngle
            | Param::InitialVelocity
            | Param::FileField(_) => {}
        }
    }
    for (e, value) in touched.into_iter().enumerate() {
        if let Some(value) = value {
            m.elements[e] = value
                .try_into()
                .map_err(|err: toml::de::Error| ModelError::Item {
                    file: m.file.clone(),
                    item: "element",
                    name: m.elements[e].name().to_string(),
                    message: err.message().trim().to_string(),
                })?;
        }
    }
    m.revalidate()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_are_positions_and_names_unique() {
        let model = Model::default_model();
        let table = VariableTable::new(&model, &SolverOptions::default(), 1000.0, false);
        let mut names = std::collections::HashSet::new();
        for (i, v) in table.variables.iter().enumerate() {
            assert_eq!(v.value_reference as usize, i);
            assert!(names.insert(v.name.clone()), "duplicate {}", v.name);
            assert!(
                v.unit.is_empty() || UNITS.iter().any(|u| u.name == v.unit),
                "{}",
                v.unit
            );
        }
        let k = table
            .by_name("clutch.drive[2].stiffness")
            .expect("clutch main stage");
        assert_eq!(k.start, Some(600.0));
        assert_eq!(k.unit, "N.m/rad");
        assert!(table.by_name("vehicle.mass").is_some());
        assert!(table.by_name("flywheel.angle").is_some());
        assert!(table.by_name("vehicle.velocity").is_some());
    }

    #[test]
    fn a_tyre_output_is_a_force_in_newtons() {
        // The engine reports a tyre's carcass force (N), as for a translational spring.
        let mut model = Model::default_model();
        let tyre = model
            .element_index("tyre_left")
            .expect("the default car has tyres");
        model.torques.push(tyre);
        let table = VariableTable::new(&model, &SolverOptions::default(), 1000.0, false);
        let out = table.by_name("tyre_left.torque").expect("listed output");
        assert_eq!(out.unit, "N");
        assert!(out.description.starts_with("Force"), "{}", out.description);
        assert_eq!(
            table.by_name("clutch.torque").expect("default output").unit,
            "N.m"
        );
    }

    #[test]
    fn applying_parameters_changes_the_model_and_rejects_bad_values() {
        let model = Model::default_model();
        let table = VariableTable::new(&model, &SolverOptions::default(), 1000.0, false);
        let Binding::Param(p) = &table.by_name("clutch.drive[2].stiffness").unwrap().binding else {
            panic!()
        };
        let changed = apply_parameters(&model, &[(p, 900.0)]).unwrap();
        let Element::ClutchDamper(c) = &changed.elements[model.element_index("clutch").unwrap()]
        else {
            panic!()
        };
        assert_eq!(c.drive[1].stiffness, 900.0);
        let err = apply_parameters(&model, &[(p, -5.0)])
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("drive[2].stiffness") && err.contains("positive"),
            "{err}"
        );
    }
}
