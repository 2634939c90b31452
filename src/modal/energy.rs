//! Energy distribution of a mode: which nodes move (kinetic energy) and which elements deform
//! (strain energy), as fractions of the mode's totals.

use crate::assembly::Assembly;
use crate::laws::{Configuration, piece};

/// Energy shares of one mode.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeEnergy {
    /// Share of kinetic energy per full coordinate, `u_i (M u)_i / u^T M u` (sums to 1; with
    /// consistent shaft masses an inner entry can be slightly negative).
    pub kinetic: Vec<f64>,
    /// Share of strain energy per model element (sums to 1; all zero for a rigid-body mode).
    pub strain: Vec<f64>,
}

/// Energy shares of the mode whose full-coordinate shape is `shape` and eigenvalue
/// `eigenvalue` (omega², 0 for a rigid-body mode, which has no strain energy).
#[track_caller]
pub fn mode_energy(
    assembly: &Assembly,
    configuration: &Configuration,
    shape: &[f64],
    eigenvalue: f64,
) -> ModeEnergy {
    assert_eq!(shape.len(), assembly.dofs.len(), "full shape length");
    let mut kinetic = vec![0.0; shape.len()];
    for &(i, j, m) in &assembly.mass_full {
        kinetic[i] += shape[i] * m * shape[j];
    }
    normalize(&mut kinetic);
    let mut strain = vec![0.0; assembly.element_names.len()];
    for (c, &state) in assembly.couplings.iter().zip(&configuration.states) {
        let delta: f64 = c.measure.iter().map(|&(i, a)| a * shape[i]).sum();
        strain[c.element] += piece(&c.law, state).stiffness * delta * delta;
    }
    if eigenvalue > 0.0 {
        normalize(&mut strain);
    } else {
        strain.iter_mut().for_each(|x| *x = 0.0);
    }
    ModeEnergy { kinetic, strain }
}

fn normalize(v: &mut [f64]) {
    let total: f64 = v.iter().sum();
    if total > 0.0 {
        v.iter_mut().for_each(|x| *x /= total);
    }
}
