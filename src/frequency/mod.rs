//! Frequency domain: linearized steady-state response of one configuration to harmonic
//! torques (paper section 4.2.3), engine-order run-up response, Campbell data.
//!
//! The equations are those of the configuration's [`LinearSystem`] in reduced coordinates,
//! `M q'' + (C + C_modal) q' + K q = F cos(omega t)`, with `C` the elements' dampers and
//! `C_modal = M Phi diag(2 zeta omega_j) Phi^T M` the modal damping ratio `zeta` on every elastic
//! mode (rigid-body modes undamped: `omega_j = 0`). The complex amplitude `X` of
//! `q = Re(X e^{i omega t})` solves `(K - omega² M + i omega (C + C_modal)) X = F`. Two solvers:
//!
//! - [`Method::Modal`]: modal superposition on the modes of [`crate::modal`]. In modal
//!   coordinates the matrix is `diag(omega_j² - omega² + 2 i zeta omega_j omega) + i omega
//!   Phi^T C Phi`; the projected element damping is kept in full (not only its diagonal) as the
//!   low-rank product `B^T diag(c) B` (`B = V^T Phi`, one row per damped coupling) and solved by
//!   the Woodbury identity: a complex system of the size of the number of damped couplings per
//!   frequency, `O(r² m + m·outputs)` work for `m` modes and `r` dampers. With all modes kept it
//!   is exact and agrees with the direct solve to round-off; with fewer modes it is the
//!   truncated modal model (no residual-flexibility correction).
//! - [`Method::Direct`]: the full reduced equations, a complex LU factorization (faer, partial
//!   pivoting) per frequency. The reference; `O(n³)` per frequency.
//!
//! As `omega -> 0` the rigid-body modes give the mass line (`|X| ~ |F_rb| / omega²`, speed
//! `~ 1/omega`); a zero or negative frequency is rejected ([`FrequencyError::NotPositive`]).
#![forbid(unsafe_code)]

mod campbell;
mod direct;
mod lu;
mod modal_sum;
pub mod runup;

pub use campbell::{CriticalSpeed, critical_speeds};

use crate::assembly::Assembly;
use crate::laws::{Configuration, LinearSystem};
use crate::modal::{self, ModalError, Modes};
use faer::c64;
use std::f64::consts::PI;

/// Bad input or numerical failure of a frequency-domain analysis. Each variant names the field
/// (CLI option or spec-file key) it comes from.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum FrequencyError {
    /// A node name that is not in the assembly.
    #[error("field '{field}': unknown node '{node}'")]
    UnknownNode {
        /// Field (CLI option or spec key) that named the node.
        field: String,
        /// The name given.
        node: String,
    },
    /// A frequency list that cannot be read.
    #[error("field '{field}': cannot read '{text}': {reason}")]
    BadList {
        /// Field that held the list.
        field: String,
        /// The text, or the entry of it, that failed.
        text: String,
        /// Why.
        reason: String,
    },
    /// A frequency or speed that must be positive is not.
    #[error(
        "field '{field}': frequency {value} Hz is not positive (the steady-state response is only defined for f > 0; with rigid-body modes it grows without bound as f -> 0)"
    )]
    NotPositive {
        /// Field that held the value.
        field: String,
        /// The value.
        value: f64,
    },
    /// A value out of its range (damping ratio, amplitude...).
    #[error("field '{field}': {reason}")]
    BadValue {
        /// Field that held the value.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// The dynamic stiffness is singular at this frequency (an undamped resonance).
    #[error(
        "the dynamic stiffness is singular at {frequency_hz} Hz (undamped resonance: add modal damping)"
    )]
    Singular {
        /// Frequency, Hz.
        frequency_hz: f64,
    },
    /// A run-up spec file that cannot be read or is not valid.
    #[error("{file}: {message}")]
    SpecFile {
        /// The file.
        file: String,
        /// What is wrong, naming the field.
        message: String,
    },
    /// The eigen solution failed.
    #[error(transparent)]
    Modal(#[from] ModalError),
}

/// Which solver computes the forced response.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Modal superposition with the full projected damping (exact with all modes kept).
    Modal,
    /// Complex LU of the full reduced equations per frequency.
    Direct,
}

impl Method {
    /// Parses `modal` or `direct`; `field` names the option or key for the error.
    pub fn parse(field: &str, text: &str) -> Result<Method, FrequencyError> {
        match text {
            "modal" => Ok(Method::Modal),
            "direct" => Ok(Method::Direct),
            _ => Err(FrequencyError::BadValue {
                field: field.to_string(),
                reason: format!("method '{text}' is not 'modal' or 'direct'"),
            }),
        }
    }
}

/// Options of a forced-response computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicOptions {
    /// Modal damping ratio on every elastic mode (rigid-body modes undamped), >= 0.
    pub modal_damping: f64,
    /// Solver.
    pub method: Method,
    /// Number of lowest modes the modal method keeps (all when `None`). The direct method
    /// always builds its modal damping from all modes.
    pub modes: Option<usize>,
}

/// Looks a node (full coordinate) up by name; `field` names the option or key for the error.
pub fn node_index(assembly: &Assembly, field: &str, name: &str) -> Result<usize, FrequencyError> {
    assembly
        .dofs
        .iter()
        .position(|d| d.name == name)
        .ok_or_else(|| FrequencyError::UnknownNode {
            field: field.to_string(),
            node: name.to_string(),
        })
}

/// Checks a modal damping ratio (finite, >= 0).
pub fn check_damping(field: &str, zeta: f64) -> Result<(), FrequencyError> {
    if zeta.is_finite() && zeta >= 0.0 {
        Ok(())
    } else {
        Err(FrequencyError::BadValue {
            field: field.to_string(),
            reason: format!("modal damping ratio {zeta} must be finite and >= 0"),
        })
    }
}

/// Forced response of one configuration to a fixed pattern of harmonic forces, at chosen output
/// coordinates; set up once, then evaluated at any number of frequencies. The workspaces are
/// allocated here; the modal solver does not allocate per frequency.
#[derive(Debug)]
pub struct ForcedResponse {
    solver: Solver,
}

#[derive(Debug)]
enum Solver {
    Modal(Box<modal_sum::ModalSolver>),
    Direct(Box<direct::DirectSolver>),
}

impl ForcedResponse {
    /// Sets up the response to the force pattern `excitation` (full-coordinate index, force
    /// amplitude in N·m or N, all in phase) observed at the full coordinates `outputs`;
    /// computes the modes the method needs.
    pub fn new(
        assembly: &Assembly,
        configuration: &Configuration,
        options: &HarmonicOptions,
        excitation: &[(usize, f64)],
        outputs: &[usize],
    ) -> Result<ForcedResponse, FrequencyError> {
        check_damping("modal_damping", options.modal_damping)?;
        let count = match options.method {
            Method::Modal => options.modes,
            Method::Direct => None,
        };
        let system = LinearSystem::new(assembly, configuration);
        let modes = modal::solve_system(assembly, &system, count)?;
        Ok(Self::with_modes(
            assembly,
            configuration,
            &modes,
            options,
            excitation,
            outputs,
        ))
    }

    /// As [`ForcedResponse::new`] with modes already computed (the lowest `options.modes` of
    /// them are used by the modal method; the direct method builds `C_modal` from all given).
    #[track_caller]
    pub fn with_modes(
        assembly: &Assembly,
        configuration: &Configuration,
        modes: &Modes,
        options: &HarmonicOptions,
        excitation: &[(usize, f64)],
        outputs: &[usize],
    ) -> ForcedResponse {
        let n_dof = assembly.dofs.len();
        assert!(
            excitation.iter().all(|&(i, _)| i < n_dof) && outputs.iter().all(|&i| i < n_dof),
            "coordinate index out of range"
        );
        let mut force = vec![0.0; assembly.reduced_dim];
        for &(dof, value) in excitation {
            assembly.reduce_force(dof, value, &mut force);
        }
        let solver = match options.method {
            Method::Modal => Solver::Modal(Box::new(modal_sum::ModalSolver::new(
                assembly,
                configuration,
                modes,
                options,
                &force,
                outputs,
            ))),
            Method::Direct => Solver::Direct(Box::new(direct::DirectSolver::new(
                assembly,
                configuration,
                modes,
                options.modal_damping,
                &force,
                outputs,
            ))),
        };
        ForcedResponse { solver }
    }

    /// Number of output coordinates.
    pub fn output_count(&self) -> usize {
        match &self.solver {
            Solver::Modal(s) => s.output_count(),
            Solver::Direct(s) => s.output_count(),
        }
    }

    /// Complex amplitudes `X` (rad or m) of the output coordinates at `frequency_hz` (> 0):
    /// `q(t) = Re(X e^{i omega t})` for the force `Re(F e^{i omega t})`.
    #[track_caller]
    pub fn solve(&mut self, frequency_hz: f64, out: &mut [c64]) -> Result<(), FrequencyError> {
        assert_eq!(out.len(), self.output_count(), "output length");
        if !(frequency_hz > 0.0 && frequency_hz.is_finite()) {
            return Err(FrequencyError::NotPositive {
                field: "frequency".into(),
                value: frequency_hz,
            });
        }
        let omega = 2.0 * PI * frequency_hz;
        match &mut self.solver {
            Solver::Modal(s) => s.solve(omega, out),
            Solver::Direct(s) => s.solve(omega, out),
        }
        if out.iter().all(|x| x.re.is_finite() && x.im.is_finite()) {
            Ok(())
        } else {
            Err(FrequencyError::Singular { frequency_hz })
        }
    }
}

/// Speed response of every node to one harmonic torque.
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicResponse {
    /// Frequencies, Hz.
    pub frequencies_hz: Vec<f64>,
    /// Node names (every full coordinate, inner shaft nodes included).
    pub nodes: Vec<String>,
    /// `speed_amplitude[node][k]`: `omega |X|`, rad/s (m/s on translation nodes).
    pub speed_amplitude: Vec<Vec<f64>>,
    /// `phase_rad[node][k]`: phase of the speed against the torque, in (-pi, pi]: the speed is
    /// `speed_amplitude cos(omega t + phase_rad)` for the torque `A cos(omega t)`.
    pub phase_rad: Vec<Vec<f64>>,
}

/// Steady-state speed response of every node to the torque `amplitude cos(2 pi f t)` at the
/// full coordinate `at`, for each frequency (each > 0).
pub fn harmonic(
    assembly: &Assembly,
    configuration: &Configuration,
    options: &HarmonicOptions,
    at: usize,
    amplitude: f64,
    frequencies_hz: &[f64],
) -> Result<HarmonicResponse, FrequencyError> {
    if let Some(&v) = frequencies_hz.iter().find(|&&v| !v.is_finite() || v <= 0.0) {
        return Err(FrequencyError::NotPositive {
            field: "frequencies".into(),
            value: v,
        });
    }
    if !amplitude.is_finite() {
        return Err(FrequencyError::BadValue {
            field: "amplitude".into(),
            reason: format!("{amplitude} is not a finite number"),
        });
    }
    let n = assembly.dofs.len();
    let outputs: Vec<usize> = (0..n).collect();
    let mut response = ForcedResponse::new(
        assembly,
        configuration,
        options,
        &[(at, amplitude)],
        &outputs,
    )?;
    let mut x = vec![c64::new(0.0, 0.0); n];
    let mut speed_amplitude = vec![Vec::with_capacity(frequencies_hz.len()); n];
    let mut phase_rad = vec![Vec::with_capacity(frequencies_hz.len()); n];
    for &f in frequencies_hz {
        response.solve(f, &mut x)?;
        let omega = 2.0 * PI * f;
        for (i, xi) in x.iter().enumerate() {
            let (a, p) = speed(omega, *xi);
            speed_amplitude[i].push(a);
            phase_rad[i].push(p);
        }
    }
    Ok(HarmonicResponse {
        frequencies_hz: frequencies_hz.to_vec(),
        nodes: assembly.dofs.iter().map(|d| d.name.clone()).collect(),
        speed_amplitude,
        phase_rad,
    })
}

/// Amplitude and phase of the speed `i omega X` of a complex angle amplitude.
pub fn speed(omega: f64, x: c64) -> (f64, f64) {
    let v = c64::new(0.0, omega) * x;
    (v.norm(), v.arg())
}
