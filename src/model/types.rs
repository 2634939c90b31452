//! Serde types of the model file, one struct per node, element and load kind.

use super::ModelError;
use serde::{Deserialize, Serialize};

/// Kind of a node's single degree of freedom.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum NodeKind {
    /// An angle in rad; carries an inertia in kg·m².
    #[default]
    Rotation,
    /// A displacement in m; carries a mass in kg.
    Translation,
}

/// One degree of freedom of the model (`[[node]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Node {
    /// Unique name, `[a-z][a-z0-9_]*`.
    pub name: String,
    /// Rotation (default) or translation.
    #[serde(default)]
    pub kind: NodeKind,
    /// Own moment of inertia of a rotation node, kg·m² (0 when shafts give it mass).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia: Option<f64>,
    /// Own mass of a translation node, kg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
}

impl Node {
    /// The node's own inertia (rotation) or mass (translation), 0 when omitted.
    pub fn own_mass(&self) -> f64 {
        match self.kind {
            NodeKind::Rotation => self.inertia.unwrap_or(0.0),
            NodeKind::Translation => self.mass.unwrap_or(0.0),
        }
    }
}

/// Linear torsional spring with optional viscous damper; rigid when `stiffness` is omitted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spring {
    /// Unique element name.
    pub name: String,
    /// Two rotation nodes, or one (a spring to ground).
    pub nodes: Vec<String>,
    /// N·m/rad; omitted means a rigid coupling.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// N·m·s/rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
}

/// Mass model of a shaft finite element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum MassModel {
    /// Consistent mass `I_e/6 [[2, 1], [1, 2]]`.
    #[default]
    Consistent,
    /// Lumped mass `I_e/2` on each end.
    Lumped,
}

/// Torsional rod of circular section, split into `segments` finite elements.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shaft {
    /// Unique element name; inner nodes are `<name>_1`, `<name>_2`, ...
    pub name: String,
    /// The two end nodes (rotation).
    pub nodes: Vec<String>,
    /// Total torsional stiffness G·Ip/L, N·m/rad (with `inertia`, instead of geometry).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// Total polar moment of inertia rho·Ip·L, kg·m².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia: Option<f64>,
    /// Length, m (geometric description).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length: Option<f64>,
    /// Outer diameter, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter: Option<f64>,
    /// Inner diameter of a hollow shaft, m (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inner_diameter: Option<f64>,
    /// Shear modulus, Pa.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_modulus: Option<f64>,
    /// Density, kg/m³.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
    /// Number of finite elements (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub segments: Option<usize>,
    /// Consistent (default) or lumped mass.
    #[serde(default)]
    pub mass_model: MassModel,
    /// Viscous damping across the whole shaft, N·m·s/rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
}

impl Shaft {
    /// Number of finite elements.
    pub fn segment_count(&self) -> usize {
        self.segments.unwrap_or(1)
    }

    /// Total stiffness and inertia, from the given values or from the geometry.
    /// Only meaningful after validation.
    pub fn stiffness_and_inertia(&self) -> (f64, f64) {
        match (self.stiffness, self.inertia) {
            (Some(k), Some(i)) => (k, i),
            _ => {
                let l = self.length.unwrap_or(f64::NAN);
                let d = self.diameter.unwrap_or(f64::NAN);
                let di = self.inner_diameter.unwrap_or(0.0);
                let polar = std::f64::consts::PI * (d.powi(4) - di.powi(4)) / 32.0;
                let k = self.shear_modulus.unwrap_or(f64::NAN) * polar / l;
                let i = self.density.unwrap_or(f64::NAN) * polar * l;
                (k, i)
            }
        }
    }
}

/// Pair of gears in mesh; rigid ratio when `stiffness` is omitted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearMesh {
    /// Unique element name.
    pub name: String,
    /// Driving and driven gear (rotation nodes).
    pub nodes: Vec<String>,
    /// Pitch radii, m; the ratio is `radii[1] / radii[0]`.
    pub radii: Vec<f64>,
    /// Internal (ring) gear: the two gears turn the same way.
    #[serde(default)]
    pub internal: bool,
    /// Mesh stiffness along the line of action, N/m; omitted means a rigid ratio.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// Mesh damping along the line of action, N·s/m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
    /// Total backlash at the pitch line, m; 0 or omitted means permanent contact.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub backlash: Option<f64>,
}

/// Open differential: `theta_left + theta_right - 2 theta_carrier` rigid or compliant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Differential {
    /// Unique element name.
    pub name: String,
    /// Carrier (crown) node.
    pub carrier: String,
    /// Left and right side-gear nodes.
    pub sides: Vec<String>,
    /// Stiffness on the measure `theta_l + theta_r - 2 theta_c`, N·m/rad; omitted means rigid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// Damping on the same measure, N·m·s/rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
}

/// One stage of a clutch damper characteristic (one side).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClutchStage {
    /// End of the stage, rad, as a positive deflection magnitude.
    pub until: f64,
    /// Stage stiffness `k_si`, N·m/rad.
    pub stiffness: f64,
    /// Total hysteresis width `H_si` of the stage, N·m (friction torque ±H/2).
    #[serde(default)]
    pub hysteresis: f64,
}

/// Multi-stage clutch damper of eq. 1 with preloads and smoothed dry friction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClutchDamper {
    /// Unique element name.
    pub name: String,
    /// Flywheel side and hub side (rotation nodes); gamma = theta_0 - theta_1.
    pub nodes: Vec<String>,
    /// Drive-side stages (gamma > 0), limits increasing.
    pub drive: Vec<ClutchStage>,
    /// Coast-side stages (gamma < 0), limits as positive magnitudes, increasing.
    pub coast: Vec<ClutchStage>,
    /// Drive preload `P_d`, N·m: torque jump at gamma = 0+.
    #[serde(default)]
    pub preload_drive: f64,
    /// Coast preload `P_r`, N·m: torque jump at gamma = 0-.
    #[serde(default)]
    pub preload_coast: f64,
    /// Smoothing `sigma` of the friction term, s/rad (default 100).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smoothing: Option<f64>,
    /// Viscous damping `c_c`, N·m·s/rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
}

impl ClutchDamper {
    /// Default friction smoothing, s/rad (the paper's figure 7 uses 100).
    pub const DEFAULT_SMOOTHING: f64 = 100.0;

    /// The smoothing parameter sigma, s/rad.
    pub fn sigma(&self) -> f64 {
        self.smoothing.unwrap_or(Self::DEFAULT_SMOOTHING)
    }
}

/// Tyre carcass: `delta = radius * theta_wheel - x_hub` with stiffness K_t.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tyre {
    /// Unique element name.
    pub name: String,
    /// Wheel (rotation node).
    pub wheel: String,
    /// Hub (translation node).
    pub hub: String,
    /// Rolling radius, m.
    pub radius: f64,
    /// Longitudinal carcass stiffness K_t, N/m; omitted means rolling without deflection.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// Longitudinal damping, N·s/m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
}

/// Linear spring between translation nodes (or one node to ground).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TranslationalSpring {
    /// Unique element name.
    pub name: String,
    /// Two translation nodes, or one.
    pub nodes: Vec<String>,
    /// N/m; omitted means rigid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// N·s/m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
}

/// Drag of a loose part on its carrier (two nodes) or on ground (one node).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Drag {
    /// Unique element name.
    pub name: String,
    /// The loose part, then optionally its carrier.
    pub nodes: Vec<String>,
    /// Viscous drag, N·m·s/rad.
    #[serde(default)]
    pub viscous: f64,
    /// Constant drag torque magnitude, N·m (smoothed sign of the relative speed).
    #[serde(default)]
    pub constant: f64,
    /// Smoothing of the constant part, s/rad (default 100): `constant (2/pi) atan(s w)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smoothing: Option<f64>,
}

impl Drag {
    /// Default smoothing of the constant drag, s/rad.
    pub const DEFAULT_SMOOTHING: f64 = 100.0;
}

/// Every element type of the model file, tagged by `type`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Element {
    /// Linear torsional spring/damper or rigid coupling.
    Spring(Spring),
    /// Finite-element rod.
    Shaft(Shaft),
    /// Gear pair.
    GearMesh(GearMesh),
    /// Open differential.
    Differential(Differential),
    /// Multi-stage clutch damper.
    ClutchDamper(ClutchDamper),
    /// Tyre carcass.
    Tyre(Tyre),
    /// Translational spring.
    TranslationalSpring(TranslationalSpring),
    /// Drag torque.
    Drag(Drag),
}

impl Element {
    /// The element's name.
    pub fn name(&self) -> &str {
        match self {
            Element::Spring(e) => &e.name,
            Element::Shaft(e) => &e.name,
            Element::GearMesh(e) => &e.name,
            Element::Differential(e) => &e.name,
            Element::ClutchDamper(e) => &e.name,
            Element::Tyre(e) => &e.name,
            Element::TranslationalSpring(e) => &e.name,
            Element::Drag(e) => &e.name,
        }
    }

    /// The `type` string of the element.
    pub fn type_name(&self) -> &'static str {
        match self {
            Element::Spring(_) => "spring",
            Element::Shaft(_) => "shaft",
            Element::GearMesh(_) => "gear_mesh",
            Element::Differential(_) => "differential",
            Element::ClutchDamper(_) => "clutch_damper",
            Element::Tyre(_) => "tyre",
            Element::TranslationalSpring(_) => "translational_spring",
            Element::Drag(_) => "drag",
        }
    }

    /// The node names the element references, each with the field it came from.
    pub fn node_refs(&self) -> Vec<(&'static str, &str)> {
        match self {
            Element::Spring(e) => e.nodes.iter().map(|n| ("nodes", n.as_str())).collect(),
            Element::Shaft(e) => e.nodes.iter().map(|n| ("nodes", n.as_str())).collect(),
            Element::GearMesh(e) => e.nodes.iter().map(|n| ("nodes", n.as_str())).collect(),
            Element::Differential(e) => std::iter::once(("carrier", e.carrier.as_str()))
                .chain(e.sides.iter().map(|n| ("sides", n.as_str())))
                .collect(),
            Element::ClutchDamper(e) => e.nodes.iter().map(|n| ("nodes", n.as_str())).collect(),
            Element::Tyre(e) => vec![("wheel", e.wheel.as_str()), ("hub", e.hub.as_str())],
            Element::TranslationalSpring(e) => {
                e.nodes.iter().map(|n| ("nodes", n.as_str())).collect()
            }
            Element::Drag(e) => e.nodes.iter().map(|n| ("nodes", n.as_str())).collect(),
        }
    }
}

/// Road load `F = rolling + aero v²`, opposing the motion of a translation node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadLoad {
    /// The translation node (vehicle body).
    pub node: String,
    /// Rolling resistance force, N.
    #[serde(default)]
    pub rolling: f64,
    /// Aerodynamic coefficient, N·s²/m² (0.5 rho Cd A).
    #[serde(default)]
    pub aero: f64,
    /// Smoothing of the rolling force sign, s/m (default 10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smoothing: Option<f64>,
}

impl RoadLoad {
    /// Default smoothing of the sign of the rolling resistance, s/m.
    pub const DEFAULT_SMOOTHING: f64 = 10.0;
}

/// Every load type of the model file, tagged by `type`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Load {
    /// Rolling plus aerodynamic resistance.
    RoadLoad(RoadLoad),
}

/// A validated model: every name is unique and every reference resolves.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Where the model came from, for error messages.
    pub file: String,
    /// Model name.
    pub name: String,
    /// Free-text description.
    pub description: Option<String>,
    /// Nodes in file order.
    pub nodes: Vec<Node>,
    /// Elements in file order.
    pub elements: Vec<Element>,
    /// Loads in file order.
    pub loads: Vec<Load>,
    /// Index of the node where the engine torque acts.
    pub input: usize,
    /// Nodes whose speed/velocity the FMU outputs.
    pub outputs: Vec<usize>,
    /// Elements whose torque the FMU outputs.
    pub torques: Vec<usize>,
    /// Ports: nodes where an external torque (rotation) or force (translation) set from
    /// outside acts, in file order (the FMU's `<node>.load_torque` / `<node>.load_force`).
    pub ports: Vec<usize>,
    /// The engine model file (`engine-model/1`) that drives the input node, as written in the
    /// model file (relative to its folder); its FMU then carries the engine inside.
    pub engine: Option<String>,
}

impl Model {
    pub(super) fn into_raw(self) -> RawModel {
        RawModel {
            format: super::MODEL_FORMAT.to_string(),
            input: Some(self.nodes[self.input].name.clone()),
            outputs: Some(
                self.outputs
                    .iter()
                    .map(|&i| self.nodes[i].name.clone())
                    .collect(),
            ),
            torques: Some(
                self.torques
                    .iter()
                    .map(|&i| self.elements[i].name().to_string())
                    .collect(),
            ),
            ports: self
                .ports
                .iter()
                .map(|&i| self.nodes[i].name.clone())
                .collect(),
            name: self.name,
            description: self.description,
            nodes: self.nodes,
            elements: self.elements,
            loads: self.loads,
            engine: self.engine,
        }
    }
}

/// The model file as parsed, before cross-checks.
#[derive(Debug, Clone)]
pub(super) struct RawModel {
    pub format: String,
    pub name: String,
    pub description: Option<String>,
    pub input: Option<String>,
    pub outputs: Option<Vec<String>>,
    pub torques: Option<Vec<String>>,
    pub ports: Vec<String>,
    pub nodes: Vec<Node>,
    pub elements: Vec<Element>,
    pub loads: Vec<Load>,
    pub engine: Option<String>,
}

/// The top-level keys of a model file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Top {
    format: String,
    name: String,
    #[serde(default)]
    description: Option<String>,
    #[serde(default)]
    input: Option<String>,
    #[serde(default)]
    outputs: Option<Vec<String>>,
    #[serde(default)]
    torques: Option<Vec<String>>,
    #[serde(default)]
    ports: Vec<String>,
    #[serde(default)]
    engine: Option<String>,
    #[serde(default)]
    node: Vec<toml::Table>,
    #[serde(default)]
    element: Vec<toml::Table>,
    #[serde(default)]
    load: Vec<toml::Table>,
}

/// Deserialises one `[[node]]`/`[[element]]`/`[[load]]` table, naming it in the error.
fn item<T: serde::de::DeserializeOwned>(
    table: toml::Table,
    item: &'static str,
    index: usize,
    file: &str,
) -> Result<T, ModelError> {
    let name = table
        .get("name")
        .and_then(|v| v.as_str())
        .map(|s| s.to_string())
        .unwrap_or_else(|| format!("#{}", index + 1));
    deserialize(table, &["type"]).map_err(|message| ModelError::Item {
        file: file.to_string(),
        item,
        name,
        message,
    })
}

/// Deserialises a table; the error message names the key at fault (`field 'k': ...` for a
/// missing field too). Serde names unknown fields itself but not the field of a wrong type or
/// value: that key is found by
/// deserialising each key on its own with the `tags` (keys that select the type, such as an
/// element's `type`).
pub(crate) fn deserialize<T: serde::de::DeserializeOwned>(
    table: toml::Table,
    tags: &[&str],
) -> Result<T, String> {
    let probe = table.clone();
    let error = match toml::Value::Table(table).try_into() {
        Ok(value) => return Ok(value),
        Err(e) => e.message().trim().to_string(),
    };
    if let Some(field) = error
        .strip_prefix("missing field `")
        .and_then(|rest| rest.strip_suffix('`'))
    {
        return Err(format!("field '{field}': missing (required)"));
    }
    let named = ["unknown field", "unknown variant"];
    if named.iter().any(|n| error.starts_with(n)) {
        return Err(error);
    }
    let with_tags = |key: Option<&String>| {
        let mut one: toml::Table = probe
            .iter()
            .filter(|(k, _)| tags.contains(&k.as_str()))
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        if let Some(k) = key {
            one.insert(k.clone(), probe[k].clone());
        }
        match toml::Value::Table(one).try_into::<T>() {
            Err(e) if !e.message().trim().starts_with("missing field") => Some(()),
            _ => None,
        }
    };
    let keys = std::iter::once(None).chain(probe.keys().map(Some));
    for key in keys {
        if with_tags(key).is_some() {
            let field = key.map_or_else(|| tags.join(", "), |k| k.clone());
            return Err(format!("field '{field}': {error}"));
        }
    }
    Err(error)
}

impl RawModel {
    pub(super) fn from_table(table: toml::Table, file: &str) -> Result<RawModel, ModelError> {
        let format = table.get("format").and_then(|v| v.as_str()).unwrap_or("");
        if format != super::MODEL_FORMAT {
            return Err(ModelError::Format {
                file: file.to_string(),
                found: format.to_string(),
            });
        }
        let top: Top = deserialize(table, &[]).map_err(|message| ModelError::Syntax {
            file: file.to_string(),
            message,
        })?;
        let nodes = top
            .node
            .into_iter()
            .enumerate()
            .map(|(i, t)| item(t, "node", i, file))
            .collect::<Result<_, _>>()?;
        let elements = top
            .element
            .into_iter()
            .enumerate()
            .map(|(i, t)| item(t, "element", i, file))
            .collect::<Result<_, _>>()?;
        let loads = top
            .load
            .into_iter()
            .enumerate()
            .map(|(i, t)| item(t, "load", i, file))
            .collect::<Result<_, _>>()?;
        Ok(RawModel {
            format: top.format,
            name: top.name,
            description: top.description,
            input: top.input,
            outputs: top.outputs,
            torques: top.torques,
            ports: top.ports,
            nodes,
            elements,
            loads,
            engine: top.engine,
        })
    }
}
