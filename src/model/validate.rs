//! Cross-checks of a parsed model: names, references, node kinds, signs and stage order.
//!
//! Checks that need the assembled system (a degree of freedom without mass once rigid couplings
//! are resolved, a loose part with nothing holding it) live in `assembly`.

use super::ModelError;
use super::types::*;
use std::collections::{HashMap, HashSet};

/// Largest magnitude of a physical value of the model: beyond it, the products the solution
/// forms (stiffness times deflection, energies) overflow a 64-bit float.
pub const MAX_MAGNITUDE: f64 = 1e150;

/// Largest number of degrees of freedom of a model (nodes plus inner shaft nodes). A chain of
/// 1 000 000 needs 2.2 GB and 29 s for its three lowest modes; beyond it the cost exceeds what
/// a computer has to give.
pub const MAX_DEGREES_OF_FREEDOM: usize = 1_000_000;

struct Checker<'a> {
    file: &'a str,
}

impl Checker<'_> {
    fn err(&self, item: &'static str, name: &str, field: &str, reason: String) -> ModelError {
        ModelError::Invalid {
            file: self.file.to_string(),
            item,
            name: name.to_string(),
            field: field.to_string(),
            reason,
        }
    }

    /// A finite value in [0, MAX_MAGNITUDE] (or (0, MAX_MAGNITUDE] when `strict`).
    fn non_negative(
        &self,
        item: &'static str,
        name: &str,
        field: &str,
        value: Option<f64>,
        strict: bool,
    ) -> Result<(), ModelError> {
        let Some(v) = value else { return Ok(()) };
        if !v.is_finite() {
            return Err(self.err(
                item,
                name,
                field,
                format!("must be a finite number, got {v}"),
            ));
        }
        if strict && v <= 0.0 {
            return Err(self.err(item, name, field, format!("must be positive, got {v}")));
        }
        if v < 0.0 {
            return Err(self.err(item, name, field, format!("must not be negative, got {v}")));
        }
        if v > MAX_MAGNITUDE {
            return Err(self.err(
                item,
                name,
                field,
                format!(
                    "{v:e} is out of range: at most {MAX_MAGNITUDE:e} (the solution's products \
                     would overflow)"
                ),
            ));
        }
        Ok(())
    }

    fn valid_name(&self, item: &'static str, name: &str) -> Result<(), ModelError> {
        let mut chars = name.chars();
        let ok = chars.next().is_some_and(|c| c.is_ascii_lowercase())
            && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        if ok {
            Ok(())
        } else {
            Err(self.err(
                item,
                name,
                "name",
                "must match [a-z][a-z0-9_]* (lower-case letter first, then lower-case letters, digits, '_')".into(),
            ))
        }
    }
}

/// Validates a parsed model and resolves its top-level references.
pub(super) fn validate(raw: RawModel, file: &str) -> Result<Model, ModelError> {
    let c = Checker { file };
    if raw.format != super::MODEL_FORMAT {
        return Err(ModelError::Format {
            file: file.to_string(),
            found: raw.format,
        });
    }
    if raw.nodes.is_empty() {
        return Err(c.err("model", &raw.name, "node", "the model has no nodes".into()));
    }

    // Nodes: names, uniqueness, masses.
    let mut node_kind: HashMap<&str, NodeKind> = HashMap::new();
    for n in &raw.nodes {
        c.valid_name("node", &n.name)?;
        if node_kind.insert(&n.name, n.kind).is_some() {
            return Err(c.err("node", &n.name, "name", "duplicate node name".into()));
        }
        match n.kind {
            NodeKind::Rotation => {
                if n.mass.is_some() {
                    return Err(c.err(
                        "node",
                        &n.name,
                        "mass",
                        "a rotation node has an inertia, not a mass (or set kind = \"translation\")".into(),
                    ));
                }
                c.non_negative("node", &n.name, "inertia", n.inertia, false)?;
            }
            NodeKind::Translation => {
                if n.inertia.is_some() {
                    return Err(c.err(
                        "node",
                        &n.name,
                        "inertia",
                        "a translation node has a mass, not an inertia".into(),
                    ));
                }
                c.non_negative("node", &n.name, "mass", n.mass, false)?;
            }
        }
    }

    // Elements: names, references, kinds, values.
    let mut element_names: HashSet<&str> = HashSet::new();
    let mut used: HashSet<&str> = HashSet::new();
    for e in &raw.elements {
        let name = e.name();
        c.valid_name("element", name)?;
        if !element_names.insert(name) {
            return Err(c.err("element", name, "name", "duplicate element name".into()));
        }
        for (field, node) in e.node_refs() {
            let Some(kind) = node_kind.get(node) else {
                return Err(c.err("element", name, field, format!("unknown node '{node}'")));
            };
            let expected = expected_kind(e, field);
            if *kind != expected {
                return Err(c.err(
                    "element",
                    name,
                    field,
                    format!(
                        "node '{node}' is a {} node, a {} needs a {} node here",
                        kind_word(*kind),
                        e.type_name(),
                        kind_word(expected)
                    ),
                ));
            }
            used.insert(node);
        }
        check_element(&c, e)?;
    }
    degrees_of_freedom(&c, &raw)?;
    // Inner shaft nodes must not collide with declared nodes.
    for e in &raw.elements {
        if let Element::Shaft(s) = e {
            for k in 1..s.segment_count() {
                let inner = format!("{}_{k}", s.name);
                if node_kind.contains_key(inner.as_str()) {
                    return Err(c.err(
                        "element",
                        &s.name,
                        "segments",
                        format!("inner node '{inner}' clashes with a declared node"),
                    ));
                }
            }
        }
    }

    for l in &raw.loads {
        let Load::RoadLoad(r) = l;
        let Some(kind) = node_kind.get(r.node.as_str()) else {
            return Err(c.err(
                "load",
                &r.node,
                "node",
                format!("unknown node '{}'", r.node),
            ));
        };
        if *kind != NodeKind::Translation {
            return Err(c.err(
                "load",
                &r.node,
                "node",
                format!(
                    "a road_load acts on a translation node; '{}' is a rotation node",
                    r.node
                ),
            ));
        }
        c.non_negative("load", &r.node, "rolling", Some(r.rolling), false)?;
        c.non_negative("load", &r.node, "aero", Some(r.aero), false)?;
        c.non_negative("load", &r.node, "smoothing", r.smoothing, true)?;
    }

    if raw.nodes.len() > 1 {
        for n in &raw.nodes {
            if !used.contains(n.name.as_str()) {
                return Err(c.err(
                    "node",
                    &n.name,
                    "name",
                    "the node is used by no element (a loose part needs a mesh, drag or spring)"
                        .into(),
                ));
            }
        }
    }

    let node_index = |field: &str, name: &str| -> Result<usize, ModelError> {
        raw.nodes
            .iter()
            .position(|n| n.name == name)
            .ok_or_else(|| c.err("model", &raw.name, field, format!("unknown node '{name}'")))
    };
    let input = match &raw.input {
        Some(name) => node_index("input", name)?,
        None => 0,
    };
    if raw.nodes[input].kind != NodeKind::Rotation {
        return Err(c.err(
            "model",
            &raw.name,
            "input",
            format!(
                "the engine torque needs a rotation node; '{}' is a translation node",
                raw.nodes[input].name
            ),
        ));
    }
    let outputs = match &raw.outputs {
        Some(list) => list
            .iter()
            .map(|n| node_index("outputs", n))
            .collect::<Result<Vec<_>, _>>()?,
        None => (0..raw.nodes.len()).collect(),
    };
    let torques = match &raw.torques {
        Some(list) => list
            .iter()
            .map(|n| {
                raw.elements
                    .iter()
                    .position(|e| e.name() == n)
                    .ok_or_else(|| {
                        c.err(
                            "model",
                            &raw.name,
                            "torques",
                            format!("unknown element '{n}'"),
                        )
                    })
            })
            .collect::<Result<Vec<_>, _>>()?,
        None => Vec::new(),
    };

    let mut ports: Vec<usize> = Vec::with_capacity(raw.ports.len());
    for (i, name) in raw.ports.iter().enumerate() {
        let field = format!("ports[{}]", i + 1);
        let node = node_index(&field, name)?;
        if ports.contains(&node) {
            return Err(c.err(
                "model",
                &raw.name,
                &field,
                format!("node '{name}' is a port twice"),
            ));
        }
        ports.push(node);
    }

    let engine = match raw.engine {
        Some(path) if path.trim().is_empty() => {
            return Err(c.err(
                "model",
                &raw.name,
                "engine",
                "expected the path of an engine model file (engine-model/1)".into(),
            ));
        }
        engine => engine,
    };

    Ok(Model {
        file: file.to_string(),
        name: raw.name,
        description: raw.description,
        nodes: raw.nodes,
        elements: raw.elements,
        loads: raw.loads,
        input,
        outputs,
        torques,
        ports,
        engine,
    })
}

/// The model's degrees of freedom (nodes and inner shaft nodes) must not exceed
/// [`MAX_DEGREES_OF_FREEDOM`]; the error names the shaft with the most segments.
fn degrees_of_freedom(c: &Checker, raw: &RawModel) -> Result<(), ModelError> {
    let shafts = raw.elements.iter().filter_map(|e| match e {
        Element::Shaft(s) => Some(s),
        _ => None,
    });
    let total = shafts.clone().fold(raw.nodes.len() as u128, |n, s| {
        n + s.segment_count().saturating_sub(1) as u128
    });
    if total <= MAX_DEGREES_OF_FREEDOM as u128 {
        return Ok(());
    }
    let (item, name, field, what) = match shafts.max_by_key(|s| s.segment_count()) {
        Some(s) if s.segment_count() > 1 => (
            "element",
            s.name.as_str(),
            "segments",
            format!("{} segments make", s.segment_count()),
        ),
        _ => (
            "model",
            raw.name.as_str(),
            "node",
            "the nodes make".to_string(),
        ),
    };
    Err(c.err(
        item,
        name,
        field,
        format!(
            "{what} {total} degrees of freedom; a model has at most {MAX_DEGREES_OF_FREEDOM} \
             (its modes and time steps would need more memory and time than a computer has)"
        ),
    ))
}

fn kind_word(k: NodeKind) -> &'static str {
    match k {
        NodeKind::Rotation => "rotation",
        NodeKind::Translation => "translation",
    }
}

/// Node kind an element expects for the node in `field`.
fn expected_kind(e: &Element, field: &str) -> NodeKind {
    match (e, field) {
        (Element::TranslationalSpring(_), _) | (Element::Tyre(_), "hub") => NodeKind::Translation,
        _ => NodeKind::Rotation,
    }
}

fn count(
    c: &Checker,
    name: &str,
    field: &str,
    n: usize,
    allowed: &[usize],
) -> Result<(), ModelError> {
    if allowed.contains(&n) {
        return Ok(());
    }
    let want = allowed
        .iter()
        .map(|a| a.to_string())
        .collect::<Vec<_>>()
        .join(" or ");
    Err(c.err(
        "element",
        name,
        field,
        format!("expected {want} entries, got {n}"),
    ))
}

fn distinct(c: &Checker, name: &str, field: &str, nodes: &[&str]) -> Result<(), ModelError> {
    for (i, a) in nodes.iter().enumerate() {
        if nodes[i + 1..].contains(a) {
            return Err(c.err("element", name, field, format!("node '{a}' appears twice")));
        }
    }
    Ok(())
}

/// A stiffness of 0 without damping couples nothing: the parts it should hold drift apart.
fn couples_something(
    c: &Checker,
    name: &str,
    stiffness: Option<f64>,
    damping: Option<f64>,
) -> Result<(), ModelError> {
    if stiffness == Some(0.0) && damping.unwrap_or(0.0) == 0.0 {
        return Err(c.err(
            "element",
            name,
            "stiffness",
            "0 without damping couples nothing (give a positive stiffness, or omit it for a \
             rigid coupling)"
                .into(),
        ));
    }
    Ok(())
}

fn check_element(c: &Checker, e: &Element) -> Result<(), ModelError> {
    let name = e.name();
    let nn = |v: Option<f64>, field: &str| c.non_negative("element", name, field, v, false);
    let pos = |v: Option<f64>, field: &str| c.non_negative("element", name, field, v, true);
    match e {
        Element::Spring(s) => {
            count(c, name, "nodes", s.nodes.len(), &[1, 2])?;
            distinct(
                c,
                name,
                "nodes",
                &s.nodes.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
            )?;
            nn(s.stiffness, "stiffness")?;
            nn(s.damping, "damping")?;
            couples_something(c, name, s.stiffness, s.damping)?;
            if s.stiffness.is_none() && s.damping.is_some() {
                return Err(c.err(
                    "element",
                    name,
                    "damping",
                    "a rigid coupling (no stiffness) cannot have damping".into(),
                ));
            }
        }
        Element::Shaft(s) => {
            count(c, name, "nodes", s.nodes.len(), &[2])?;
            distinct(
                c,
                name,
                "nodes",
                &s.nodes.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
            )?;
            if s.segments == Some(0) {
                return Err(c.err("element", name, "segments", "must be at least 1".into()));
            }
            let given = s.stiffness.is_some() || s.inertia.is_some();
            let geometric = [
                s.length,
                s.diameter,
                s.inner_diameter,
                s.shear_modulus,
                s.density,
            ]
            .iter()
            .any(|v| v.is_some());
            if given && geometric {
                return Err(c.err("element", name, "stiffness", "give either stiffness + inertia or the geometry (length, diameter, shear_modulus, density), not both".into()));
            }
            if given {
                pos(s.stiffness, "stiffness")?;
                nn(s.inertia, "inertia")?;
                for (v, f) in [(s.stiffness, "stiffness"), (s.inertia, "inertia")] {
                    if v.is_none() {
                        return Err(c.err(
                            "element",
                            name,
                            f,
                            "missing (a shaft given by values needs stiffness and inertia)".into(),
                        ));
                    }
                }
            } else {
                for (v, f) in [
                    (s.length, "length"),
                    (s.diameter, "diameter"),
                    (s.shear_modulus, "shear_modulus"),
                    (s.density, "density"),
                ] {
                    if v.is_none() {
                        return Err(c.err("element", name, f, "missing (a shaft needs stiffness + inertia, or length, diameter, shear_modulus and density)".into()));
                    }
                    pos(v, f)?;
                }
                nn(s.inner_diameter, "inner_diameter")?;
                if s.inner_diameter.unwrap_or(0.0) >= s.diameter.unwrap_or(0.0) {
                    return Err(c.err(
                        "element",
                        name,
                        "inner_diameter",
                        "must be smaller than diameter".into(),
                    ));
                }
                let (k, i) = s.stiffness_and_inertia();
                for (v, what) in [(k, "stiffness G·Ip/L"), (i, "inertia rho·Ip·L")] {
                    if !(v > 0.0 && v <= MAX_MAGNITUDE) {
                        return Err(c.err(
                            "element",
                            name,
                            "diameter",
                            format!(
                                "the geometry gives a {what} of {v:e}, outside (0, \
                                 {MAX_MAGNITUDE:e}]"
                            ),
                        ));
                    }
                }
            }
            nn(s.damping, "damping")?;
        }
        Element::GearMesh(g) => {
            count(c, name, "nodes", g.nodes.len(), &[2])?;
            distinct(
                c,
                name,
                "nodes",
                &g.nodes.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
            )?;
            count(c, name, "radii", g.radii.len(), &[2])?;
            for &r in &g.radii {
                pos(Some(r), "radii")?;
            }
            pos(g.stiffness, "stiffness")?;
            nn(g.damping, "damping")?;
            nn(g.backlash, "backlash")?;
            if g.stiffness.is_none() {
                if g.backlash.unwrap_or(0.0) > 0.0 {
                    return Err(c.err(
                        "element",
                        name,
                        "backlash",
                        "a mesh with backlash needs a contact stiffness".into(),
                    ));
                }
                if g.damping.is_some() {
                    return Err(c.err(
                        "element",
                        name,
                        "damping",
                        "a rigid mesh (no stiffness) cannot have damping".into(),
                    ));
                }
            }
        }
        Element::Differential(d) => {
            count(c, name, "sides", d.sides.len(), &[2])?;
            let mut all = vec![d.carrier.as_str()];
            all.extend(d.sides.iter().map(|s| s.as_str()));
            distinct(c, name, "sides", &all)?;
            nn(d.stiffness, "stiffness")?;
            nn(d.damping, "damping")?;
            couples_something(c, name, d.stiffness, d.damping)?;
            if d.stiffness.is_none() && d.damping.is_some() {
                return Err(c.err(
                    "element",
                    name,
                    "damping",
                    "a rigid differential cannot have damping".into(),
                ));
            }
        }
        Element::ClutchDamper(k) => {
            count(c, name, "nodes", k.nodes.len(), &[2])?;
            distinct(
                c,
                name,
                "nodes",
                &k.nodes.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
            )?;
            for (side, stages) in [("drive", &k.drive), ("coast", &k.coast)] {
                if stages.is_empty() {
                    return Err(c.err("element", name, side, "needs at least one stage".into()));
                }
                let mut last = 0.0;
                for (i, s) in stages.iter().enumerate() {
                    let f = |x: &str| format!("{side}[{}].{x}", i + 1);
                    pos(Some(s.until), &f("until"))?;
                    if s.until <= last {
                        return Err(c.err(
                            "element",
                            name,
                            &f("until"),
                            format!("stage limits must increase: {} follows {}", s.until, last),
                        ));
                    }
                    last = s.until;
                    pos(Some(s.stiffness), &f("stiffness"))?;
                    nn(Some(s.hysteresis), &f("hysteresis"))?;
                }
            }
            nn(Some(k.preload_drive), "preload_drive")?;
            nn(Some(k.preload_coast), "preload_coast")?;
            pos(k.smoothing, "smoothing")?;
            nn(k.damping, "damping")?;
        }
        Element::Tyre(t) => {
            pos(Some(t.radius), "radius")?;
            nn(t.stiffness, "stiffness")?;
            nn(t.damping, "damping")?;
            couples_something(c, name, t.stiffness, t.damping)?;
            if t.stiffness.is_none() && t.damping.is_some() {
                return Err(c.err(
                    "element",
                    name,
                    "damping",
                    "a rigid tyre (no stiffness) cannot have damping".into(),
                ));
            }
        }
        Element::TranslationalSpring(s) => {
            count(c, name, "nodes", s.nodes.len(), &[1, 2])?;
            distinct(
                c,
                name,
                "nodes",
                &s.nodes.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
            )?;
            nn(s.stiffness, "stiffness")?;
            nn(s.damping, "damping")?;
            couples_something(c, name, s.stiffness, s.damping)?;
            if s.stiffness.is_none() && s.damping.is_some() {
                return Err(c.err(
                    "element",
                    name,
                    "damping",
                    "a rigid coupling (no stiffness) cannot have damping".into(),
                ));
            }
        }
        Element::Drag(d) => {
            count(c, name, "nodes", d.nodes.len(), &[1, 2])?;
            distinct(
                c,
                name,
                "nodes",
                &d.nodes.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
            )?;
            nn(Some(d.viscous), "viscous")?;
            nn(Some(d.constant), "constant")?;
            pos(d.smoothing, "smoothing")?;
        }
    }
    Ok(())
}
