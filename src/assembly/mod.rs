//! Assembly: degrees of freedom, element measures, rigid constraints and the mass matrix.
//!
//! Every element acts on a linear measure `delta = v^T q` of the node coordinates (DESIGN.md, "the
//! core idea"). A rigid element is the constraint `v^T q = 0`; all constraints are eliminated by a
//! null-space transformation `q = T q_r` built by Gauss-Jordan elimination, so every analysis works
//! in the reduced coordinates `q_r`, and [`Assembly::expand`] maps back to every node. Elements
//! with a law become [`Coupling`]s carrying their measure in both coordinate sets and a
//! [`LawSpec`], the law's parameters; the `laws` layer evaluates them.
#![forbid(unsafe_code)]

mod constraints;

use crate::model::{ClutchDamper, Element, MassModel, Model, NodeKind};

/// A sparse vector: (index, coefficient) pairs with distinct indices.
pub type SparseVec = Vec<(usize, f64)>;

/// One degree of freedom of the full coordinate set.
#[derive(Debug, Clone, PartialEq)]
pub struct Dof {
    /// Node name (model node, or `<shaft>_<k>` for an inner shaft node).
    pub name: String,
    /// Rotation (rad) or translation (m).
    pub kind: NodeKind,
}

/// Parameters of the constitutive law of one coupling; evaluated by `crate::laws`.
#[derive(Debug, Clone, PartialEq)]
pub enum LawSpec {
    /// Linear spring and damper on the measure (stiffness may be 0 for a pure damper).
    Linear {
        /// Stiffness on the measure.
        stiffness: f64,
        /// Viscous damping on the measure.
        damping: f64,
    },
    /// Linear contact stiffness outside a dead zone (eq. 3-5).
    Backlash {
        /// Contact stiffness on the measure, N/m.
        stiffness: f64,
        /// Contact damping, N·s/m (zero inside the gap).
        damping: f64,
        /// Half the backlash, m.
        half_gap: f64,
    },
    /// Multi-stage clutch damper (eq. 1).
    Clutch(ClutchDamper),
    /// Drag: viscous plus smoothed constant torque, no stiffness.
    Drag {
        /// Viscous coefficient.
        viscous: f64,
        /// Constant torque magnitude.
        constant: f64,
        /// Smoothing of the sign, s/rad.
        smoothing: f64,
    },
}

impl LawSpec {
    /// True when the law has a stiffness in at least one configuration.
    pub fn is_elastic(&self) -> bool {
        match self {
            LawSpec::Linear { stiffness, .. } => *stiffness > 0.0,
            LawSpec::Backlash { .. } | LawSpec::Clutch(_) => true,
            LawSpec::Drag { .. } => false,
        }
    }
}

/// One element (or shaft segment) acting through a measure and a law.
#[derive(Debug, Clone, PartialEq)]
pub struct Coupling {
    /// Index of the model element.
    pub element: usize,
    /// Segment number within a shaft (0 otherwise).
    pub segment: usize,
    /// Measure in full coordinates.
    pub measure: SparseVec,
    /// Measure in reduced coordinates, `T^T v`.
    pub reduced: SparseVec,
    /// The law's parameters.
    pub law: LawSpec,
    /// Factor from the law's generalized force to the reported element torque (N·m) or force
    /// (N): the pinion radius for a gear mesh, 1 otherwise.
    pub output_scale: f64,
}

/// Road load on a translation degree of freedom.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadLoadSpec {
    /// Full-coordinate index.
    pub dof: usize,
    /// Rolling force, N.
    pub rolling: f64,
    /// Aerodynamic coefficient, N·s²/m².
    pub aero: f64,
    /// Smoothing of the rolling force sign, s/m.
    pub smoothing: f64,
}

/// Errors found when assembling a valid model.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum AssemblyError {
    /// A reduced degree of freedom carries no inertia or mass at all.
    #[error(
        "{file}: node '{node}': field '{field}': the degree of freedom has no mass at all (give the node an inertia/mass, or attach a shaft or a rigid coupling to a node that has one)"
    )]
    NoMass {
        /// Model file.
        file: String,
        /// The node whose coordinate has no mass.
        node: String,
        /// `inertia` for a rotation node, `mass` for a translation node.
        field: &'static str,
    },
    /// The model is too large for an analysis whose work space grows with the square of its
    /// reduced coordinates.
    #[error(
        "{file}: {item} '{name}': field '{field}': {dim} coordinates (after the rigid couplings) are too many for {analysis}: at most {limit} (its dense work space grows with their square)"
    )]
    TooLarge {
        /// Model file.
        file: String,
        /// "element" (the shaft with the most segments) or "model".
        item: &'static str,
        /// Name of the shaft or the model.
        name: String,
        /// `segments`, or `node` when no shaft is split.
        field: &'static str,
        /// Reduced coordinates of the model.
        dim: usize,
        /// The analysis refused.
        analysis: &'static str,
        /// Its largest number of reduced coordinates.
        limit: usize,
    },
    /// Rigid couplings fix a node absolutely (e.g. a loop of rigid gears with clashing ratios).
    #[error(
        "{file}: element '{element}': the rigid couplings lock the driveline (inconsistent rigid ratios in a loop)"
    )]
    Locked {
        /// Model file.
        file: String,
        /// The rigid element that closed the lock.
        element: String,
    },
}

/// The assembled driveline: everything the analyses need, configuration-independent.
#[derive(Debug, Clone)]
pub struct Assembly {
    /// Model name.
    pub name: String,
    /// Full coordinates: model nodes in file order, then inner shaft nodes.
    pub dofs: Vec<Dof>,
    /// Number of reduced coordinates.
    pub reduced_dim: usize,
    /// Row `i` of `T`: full coordinate `i` as a combination of reduced coordinates.
    pub transform: Vec<SparseVec>,
    /// Full-coordinate mass contributions `(i, j, m)`, both triangles; one list per source so
    /// that kinetic energy can be attributed to nodes: own masses on the diagonal, shaft
    /// segment matrices as they are.
    pub mass_full: Vec<(usize, usize, f64)>,
    /// Reduced mass matrix `T^T M T` as triplets (duplicates to be summed).
    pub mass_reduced: Vec<(usize, usize, f64)>,
    /// Couplings in element order (shaft segments in order).
    pub couplings: Vec<Coupling>,
    /// Road loads.
    pub road_loads: Vec<RoadLoadSpec>,
    /// Full-coordinate index of the engine-torque input.
    pub input: usize,
    /// Full-coordinate indices of the ports (the model's `ports`, in its order).
    pub ports: Vec<usize>,
    /// Names of the model elements, by element index.
    pub element_names: Vec<String>,
    /// Index of each reduced coordinate's own full coordinate (the node it stands for).
    pub reduced_owner: Vec<usize>,
}

/// A node of the assembly (one full coordinate, in [`Assembly::dofs`]' order), as
/// [`Assembly::node`] finds it by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub(crate) usize);

/// An element of the model (in [`Assembly::element_names`]' order), as [`Assembly::element`]
/// finds it by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ElementId(pub(crate) usize);

/// A coupling of the assembly (one linear measure and its law, in [`Assembly::couplings`]'
/// order), as [`Assembly::coupling`] finds it for an element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CouplingId(pub(crate) usize);

macro_rules! index_of {
    ($($id:ident),+) => {$(
        impl $id {
            /// Its position in the assembly's list.
            pub fn index(self) -> usize {
                self.0
            }
        }
    )+};
}
index_of!(NodeId, ElementId, CouplingId);

impl Assembly {
    /// The node called `name`.
    pub fn node(&self, name: &str) -> Option<NodeId> {
        self.dofs.iter().position(|d| d.name == name).map(NodeId)
    }

    /// Every node, in order.
    pub fn nodes(&self) -> impl Iterator<Item = NodeId> + use<> {
        (0..self.dofs.len()).map(NodeId)
    }

    /// The node the input torque acts on.
    pub fn input_node(&self) -> NodeId {
        NodeId(self.input)
    }

    /// The ports' nodes, in the model's order.
    pub fn ports(&self) -> impl ExactSizeIterator<Item = NodeId> + '_ {
        self.ports.iter().map(|&i| NodeId(i))
    }

    /// The element called `name`.
    pub fn element(&self, name: &str) -> Option<ElementId> {
        self.element_names
            .iter()
            .position(|n| n == name)
            .map(ElementId)
    }

    /// The first coupling of `element` (a shaft has one per segment; a rigid element none).
    pub fn coupling(&self, element: ElementId) -> Option<CouplingId> {
        self.couplings_of(element).next()
    }

    /// Every coupling of `element`, in order (a shaft's segments from its first node).
    pub fn couplings_of(&self, element: ElementId) -> impl Iterator<Item = CouplingId> + '_ {
        // Couplings are in element order: the element's first one by bisection.
        let first = self.couplings.partition_point(|c| c.element < element.0);
        self.couplings[first..]
            .iter()
            .take_while(move |c| c.element == element.0)
            .enumerate()
            .map(move |(k, _)| CouplingId(first + k))
    }

    /// Assembles a validated model.
    pub fn new(model: &Model) -> Result<Assembly, AssemblyError> {
        let mut dofs: Vec<Dof> = model
            .nodes
            .iter()
            .map(|n| Dof {
                name: n.name.clone(),
                kind: n.kind,
            })
            .collect();
        let node = |name: &str| {
            model
                .node_index(name)
                .expect("validated model: node references resolve")
        };
        let mut mass_full: Vec<(usize, usize, f64)> = model
            .nodes
            .iter()
            .enumerate()
            .filter(|(_, n)| n.own_mass() > 0.0)
            .map(|(i, n)| (i, i, n.own_mass()))
            .collect();

        // Measures: (element, segment, full measure, law or None for rigid, output scale).
        let mut measures: Vec<(usize, usize, SparseVec, Option<LawSpec>, f64)> = Vec::new();
        for (ei, e) in model.elements.iter().enumerate() {
            match e {
                Element::Spring(s) => {
                    let v = difference(&s.nodes.iter().map(|n| node(n)).collect::<Vec<_>>());
                    let law = s.stiffness.map(|k| LawSpec::Linear {
                        stiffness: k,
                        damping: s.damping.unwrap_or(0.0),
                    });
                    measures.push((ei, 0, v, law, 1.0));
                }
                Element::TranslationalSpring(s) => {
                    let v = difference(&s.nodes.iter().map(|n| node(n)).collect::<Vec<_>>());
                    let law = s.stiffness.map(|k| LawSpec::Linear {
                        stiffness: k,
                        damping: s.damping.unwrap_or(0.0),
                    });
                    measures.push((ei, 0, v, law, 1.0));
                }
                Element::Shaft(s) => {
                    let (k, inertia) = s.stiffness_and_inertia();
                    let n = s.segment_count();
                    let (a, b) = (node(&s.nodes[0]), node(&s.nodes[1]));
                    let mut chain = vec![a];
                    for j in 1..n {
                        chain.push(dofs.len());
                        dofs.push(Dof {
                            name: format!("{}_{j}", s.name),
                            kind: NodeKind::Rotation,
                        });
                    }
                    chain.push(b);
                    let ke = k * n as f64;
                    let ce = s.damping.unwrap_or(0.0) * n as f64;
                    let ie = inertia / n as f64;
                    for (seg, w) in chain.windows(2).enumerate() {
                        let (i, j) = (w[0], w[1]);
                        match s.mass_model {
                            MassModel::Consistent => {
                                mass_full.push((i, i, ie / 3.0));
                                mass_full.push((j, j, ie / 3.0));
                                mass_full.push((i, j, ie / 6.0));
                                mass_full.push((j, i, ie / 6.0));
                            }
                            MassModel::Lumped => {
                                mass_full.push((i, i, ie / 2.0));
                                mass_full.push((j, j, ie / 2.0));
                            }
                        }
                        let law = LawSpec::Linear {
                            stiffness: ke,
                            damping: ce,
                        };
                        measures.push((ei, seg, vec![(i, 1.0), (j, -1.0)], Some(law), 1.0));
                    }
                }
                Element::GearMesh(g) => {
                    let (a, b) = (node(&g.nodes[0]), node(&g.nodes[1]));
                    let sign = if g.internal { -1.0 } else { 1.0 };
                    let v = vec![(a, g.radii[0]), (b, sign * g.radii[1])];
                    let damping = g.damping.unwrap_or(0.0);
                    let law = g.stiffness.map(|k| match g.backlash {
                        Some(bl) if bl > 0.0 => LawSpec::Backlash {
                            stiffness: k,
                            damping,
                            half_gap: bl / 2.0,
                        },
                        _ => LawSpec::Linear {
                            stiffness: k,
                            damping,
                        },
                    });
                    measures.push((ei, 0, v, law, g.radii[0]));
                }
                Element::Differential(d) => {
                    let c = node(&d.carrier);
                    let (l, r) = (node(&d.sides[0]), node(&d.sides[1]));
                    let v = vec![(l, 1.0), (r, 1.0), (c, -2.0)];
                    let law = d.stiffness.map(|k| LawSpec::Linear {
                        stiffness: k,
                        damping: d.damping.unwrap_or(0.0),
                    });
                    measures.push((ei, 0, v, law, 1.0));
                }
                Element::ClutchDamper(c) => {
                    let v = vec![(node(&c.nodes[0]), 1.0), (node(&c.nodes[1]), -1.0)];
                    measures.push((ei, 0, v, Some(LawSpec::Clutch(c.clone())), 1.0));
                }
                Element::Tyre(t) => {
                    let v = vec![(node(&t.wheel), t.radius), (node(&t.hub), -1.0)];
                    let law = t.stiffness.map(|k| LawSpec::Linear {
                        stiffness: k,
                        damping: t.damping.unwrap_or(0.0),
                    });
                    measures.push((ei, 0, v, law, 1.0));
                }
                Element::Drag(d) => {
                    let v = difference(&d.nodes.iter().map(|n| node(n)).collect::<Vec<_>>());
                    let law = LawSpec::Drag {
                        viscous: d.viscous,
                        constant: d.constant,
                        smoothing: d.smoothing.unwrap_or(crate::model::Drag::DEFAULT_SMOOTHING),
                    };
                    measures.push((ei, 0, v, Some(law), 1.0));
                }
            }
        }

        // Rigid constraints -> T.
        let rigid: Vec<(usize, &SparseVec)> = measures
            .iter()
            .filter(|m| m.3.is_none())
            .map(|m| (m.0, &m.2))
            .collect();
        let elim = constraints::eliminate(dofs.len(), &rigid).map_err(|element| {
            AssemblyError::Locked {
                file: model.file.clone(),
                element: model.elements[element].name().to_string(),
            }
        })?;

        let transform = elim.transform;
        let reduced_dim = elim.owners.len();
        let reduce = |v: &SparseVec| -> SparseVec {
            let mut out: SparseVec = Vec::new();
            for &(i, a) in v {
                for &(r, t) in &transform[i] {
                    add_entry(&mut out, r, a * t);
                }
            }
            out.retain(|&(_, x)| x != 0.0);
            out
        };

        let mut mass_reduced = Vec::new();
        for &(i, j, m) in &mass_full {
            for &(a, ta) in &transform[i] {
                for &(b, tb) in &transform[j] {
                    mass_reduced.push((a, b, m * ta * tb));
                }
            }
        }
        // Every reduced coordinate must carry mass.
        let mut has_mass = vec![false; reduced_dim];
        for &(a, b, m) in &mass_reduced {
            if a == b && m > 0.0 {
                has_mass[a] = true;
            }
        }
        if let Some(r) = has_mass.iter().position(|&h| !h) {
            let dof = &dofs[elim.owners[r]];
            return Err(AssemblyError::NoMass {
                file: model.file.clone(),
                node: dof.name.clone(),
                field: match dof.kind {
                    NodeKind::Rotation => "inertia",
                    NodeKind::Translation => "mass",
                },
            });
        }

        let couplings: Vec<Coupling> = measures
            .into_iter()
            .filter_map(|(element, segment, measure, law, output_scale)| {
                law.map(|law| Coupling {
                    element,
                    segment,
                    reduced: reduce(&measure),
                    measure,
                    law,
                    output_scale,
                })
            })
            .collect();
        debug_assert!(couplings.is_sorted_by_key(|c| c.element), "element order");

        let road_loads = model
            .loads
            .iter()
            .map(|l| {
                let crate::model::Load::RoadLoad(r) = l;
                RoadLoadSpec {
                    dof: node(&r.node),
                    rolling: r.rolling,
                    aero: r.aero,
                    smoothing: r
                        .smoothing
                        .unwrap_or(crate::model::RoadLoad::DEFAULT_SMOOTHING),
                }
            })
            .collect();

        Ok(Assembly {
            name: model.name.clone(),
            dofs,
            reduced_dim,
            transform,
            mass_full,
            mass_reduced,
            couplings,
            road_loads,
            input: model.input,
            ports: model.ports.clone(),
            element_names: model
                .elements
                .iter()
                .map(|e| e.name().to_string())
                .collect(),
            reduced_owner: elim.owners,
        })
    }

    /// Refuses `analysis` when the reduced coordinates exceed `limit`, before it allocates its
    /// dense work space; the error names the shaft of `model` with the most segments.
    pub fn check_size(
        &self,
        model: &Model,
        analysis: &'static str,
        limit: usize,
    ) -> Result<(), AssemblyError> {
        if self.reduced_dim <= limit {
            return Ok(());
        }
        let shaft = model
            .elements
            .iter()
            .filter_map(|e| match e {
                Element::Shaft(s) if s.segment_count() > 1 => Some(s),
                _ => None,
            })
            .max_by_key(|s| s.segment_count());
        let (item, name, field) = match shaft {
            Some(s) => ("element", s.name.clone(), "segments"),
            None => ("model", model.name.clone(), "node"),
        };
        Err(AssemblyError::TooLarge {
            file: model.file.clone(),
            item,
            name,
            field,
            dim: self.reduced_dim,
            analysis,
            limit,
        })
    }

    /// Full coordinates `q = T q_r` from reduced ones.
    #[track_caller]
    pub fn expand(&self, reduced: &[f64]) -> Vec<f64> {
        assert_eq!(reduced.len(), self.reduced_dim, "reduced vector length");
        self.transform
            .iter()
            .map(|row| row.iter().map(|&(r, t)| t * reduced[r]).sum())
            .collect()
    }

    /// Generalized reduced force `T^T f` of a full-coordinate force vector given sparsely.
    pub fn reduce_force(&self, dof: usize, value: f64, out: &mut [f64]) {
        for &(r, t) in &self.transform[dof] {
            out[r] += t * value;
        }
    }

    /// Number of rigid-body modes of a configuration, counted kinematically: the dimension
    /// of the motions that leave every measure with a stiffness unchanged (`n_r` minus the
    /// rank of those measures). `elastic[c]` says whether coupling `c` has a stiffness in the
    /// configuration. One per free sub-system, plus one for each open differential whose
    /// sides are free to turn against each other.
    pub fn rigid_body_modes(&self, elastic: &[bool]) -> usize {
        let rows: Vec<&SparseVec> = self
            .couplings
            .iter()
            .zip(elastic)
            .filter(|(_, e)| **e)
            .map(|(c, _)| &c.reduced)
            .collect();
        self.reduced_dim - constraints::rank(self.reduced_dim, &rows)
    }
}

/// Measure `theta_0 - theta_1` (or `theta_0` for an element to ground).
fn difference(nodes: &[usize]) -> SparseVec {
    match nodes {
        [a] => vec![(*a, 1.0)],
        [a, b] => vec![(*a, 1.0), (*b, -1.0)],
        _ => unreachable!("validated model: one or two nodes"),
    }
}

/// Adds `x` to entry `i` of a sparse vector.
pub(crate) fn add_entry(v: &mut SparseVec, i: usize, x: f64) {
    match v.iter_mut().find(|(j, _)| *j == i) {
        Some((_, y)) => *y += x,
        None => v.push((i, x)),
    }
}
