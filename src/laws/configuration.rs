//! Configurations: the active clutch stage of each clutch damper and the contact side of each
//! backlash mesh. Written as `clutch=drive2,gear3=open` (stages numbered from 1).

use crate::assembly::{Assembly, LawSpec};
use std::fmt;

/// Side of a clutch damper characteristic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ClutchSide {
    /// gamma >= 0.
    Drive,
    /// gamma < 0.
    Coast,
    /// Held at zero deflection (stage 0): the torque it has to pass lies inside its preload
    /// band `(-P_r, P_d)`, where the characteristic jumps, so that it stays at rest there as
    /// a dry friction sticks (the Filippov solution). Realized as a stiff spring whose
    /// deflection is the reaction torque over its stiffness
    /// ([`crate::laws::clutch_damper::held_stiffness`]); left when the reaction leaves the band.
    Held,
}

/// Active stage of a clutch damper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ClutchState {
    /// Drive or coast side.
    pub side: ClutchSide,
    /// Stage index from 0.
    pub stage: usize,
}

/// Contact state of a backlash mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MeshState {
    /// In contact on the drive flank (delta >= b/2).
    Drive,
    /// Teeth separated, inside the gap.
    Open,
    /// In contact on the coast flank (delta <= -b/2).
    Coast,
}

/// State of one coupling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum State {
    /// A law without configurations (linear, drag).
    Fixed,
    /// Clutch damper stage.
    Clutch(ClutchState),
    /// Backlash mesh contact.
    Mesh(MeshState),
}

/// One state per coupling of an assembly.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Configuration {
    /// States in coupling order.
    pub states: Vec<State>,
}

/// A configuration string that does not fit the model.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ConfigurationError {
    /// The entry is not `element=state`.
    #[error("configuration entry '{entry}': expected ELEMENT=STATE")]
    Syntax {
        /// The entry.
        entry: String,
    },
    /// No clutch damper or backlash mesh has that name.
    #[error(
        "configuration: element '{element}' is not a clutch_damper or a gear_mesh with backlash"
    )]
    UnknownElement {
        /// The name given.
        element: String,
    },
    /// The state does not exist for that element.
    #[error("configuration: element '{element}': state '{state}' is not valid ({expected})")]
    BadState {
        /// Element name.
        element: String,
        /// State given.
        state: String,
        /// What would be valid.
        expected: String,
    },
}

impl Configuration {
    /// The default: first drive stage of every clutch damper, every mesh in drive contact.
    pub fn default_for(assembly: &Assembly) -> Configuration {
        let states = assembly
            .couplings
            .iter()
            .map(|c| match c.law {
                LawSpec::Linear { .. } | LawSpec::Drag { .. } => State::Fixed,
                LawSpec::Backlash { .. } => State::Mesh(MeshState::Drive),
                LawSpec::Clutch(_) => State::Clutch(ClutchState {
                    side: ClutchSide::Drive,
                    stage: 0,
                }),
            })
            .collect();
        Configuration { states }
    }

    /// The default configuration changed by `spec` (`clutch=drive2,gear3=open`; mesh states
    /// `contact`/`drive`, `coast`, `open`; clutch states `driveN`, `coastN`).
    pub fn parse(assembly: &Assembly, spec: &str) -> Result<Configuration, ConfigurationError> {
        let mut cfg = Configuration::default_for(assembly);
        for entry in spec.split(',').map(str::trim).filter(|e| !e.is_empty()) {
            let (name, state) =
                entry
                    .split_once('=')
                    .ok_or_else(|| ConfigurationError::Syntax {
                        entry: entry.to_string(),
                    })?;
            let (name, state) = (name.trim(), state.trim());
            let index = assembly
                .couplings
                .iter()
                .position(|c| {
                    assembly.element_names[c.element] == name
                        && matches!(c.law, LawSpec::Clutch(_) | LawSpec::Backlash { .. })
                })
                .ok_or_else(|| ConfigurationError::UnknownElement {
                    element: name.to_string(),
                })?;
            let bad = |expected: String| ConfigurationError::BadState {
                element: name.to_string(),
                state: state.to_string(),
                expected,
            };
            cfg.states[index] = match &assembly.couplings[index].law {
                LawSpec::Backlash { .. } => State::Mesh(match state {
                    "contact" | "drive" | "closed" => MeshState::Drive,
                    "coast" => MeshState::Coast,
                    "open" => MeshState::Open,
                    _ => return Err(bad("contact, drive, coast or open".into())),
                }),
                LawSpec::Clutch(c) => {
                    let (side, list, digits) = if let Some(d) = state.strip_prefix("drive") {
                        (ClutchSide::Drive, &c.drive, d)
                    } else if let Some(d) = state.strip_prefix("coast") {
                        (ClutchSide::Coast, &c.coast, d)
                    } else {
                        return Err(bad(format!(
                            "drive1..drive{}, coast1..coast{}",
                            c.drive.len(),
                            c.coast.len()
                        )));
                    };
                    let n = list.len();
                    match digits.parse::<usize>() {
                        Ok(k) if (1..=n).contains(&k) => {
                            State::Clutch(ClutchState { side, stage: k - 1 })
                        }
                        _ => return Err(bad(format!("stage number 1..{n}"))),
                    }
                }
                _ => unreachable!("selected above"),
            };
        }
        Ok(cfg)
    }

    /// Whether each coupling has a stiffness in this configuration.
    pub fn elastic(&self, assembly: &Assembly) -> Vec<bool> {
        assembly
            .couplings
            .iter()
            .zip(&self.states)
            .map(|(c, &s)| super::piece(&c.law, s).stiffness > 0.0)
            .collect()
    }

    /// Writes the configuration of an assembly in the `parse` syntax (non-default entries and
    /// defaults alike, every non-linear element).
    pub fn describe(&self, assembly: &Assembly) -> String {
        self.states
            .iter()
            .zip(&assembly.couplings)
            .filter(|(s, _)| **s != State::Fixed)
            .map(|(s, c)| format!("{}={}", assembly.element_names[c.element], StateName(*s)))
            .collect::<Vec<_>>()
            .join(",")
    }
}

struct StateName(State);

impl fmt::Display for StateName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            State::Fixed => write!(f, "fixed"),
            State::Clutch(ClutchState {
                side: ClutchSide::Drive,
                stage,
            }) => write!(f, "drive{}", stage + 1),
            State::Clutch(ClutchState {
                side: ClutchSide::Coast,
                stage,
            }) => write!(f, "coast{}", stage + 1),
            State::Clutch(ClutchState {
                side: ClutchSide::Held,
                ..
            }) => write!(f, "held"),
            State::Mesh(MeshState::Drive) => write!(f, "contact"),
            State::Mesh(MeshState::Coast) => write!(f, "coast"),
            State::Mesh(MeshState::Open) => write!(f, "open"),
        }
    }
}
