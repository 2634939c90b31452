//! Modal analysis: the generalized symmetric eigenproblem `K phi = omega^2 M phi` (eq. 12) of a
//! configuration, mode shapes at every node, and each mode's energy distribution.
//!
//! Small problems are solved densely (Cholesky of `K + s M`, self-adjoint eigensolver of the
//! shift-invert form, see `dense`); the lowest modes of large ones by block shift-invert Krylov
//! iteration on a sparse Cholesky factorization (see `krylov`). Shapes are M-orthonormal in
//! reduced coordinates.
#![forbid(unsafe_code)]

mod dense;
mod energy;
mod krylov;

pub use energy::{ModeEnergy, mode_energy};

use crate::assembly::Assembly;
use crate::laws::{Configuration, LinearSystem};
use faer::Mat;

/// Above this many reduced coordinates, a request for a few modes uses the block Krylov solver.
pub const DENSE_LIMIT: usize = 600;

/// Frequencies below this, in Hz, are reported as rigid-body modes.
pub const RIGID_BODY_HZ: f64 = 1e-3;

/// A numerical failure of the eigen solution.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ModalError {
    /// The reduced mass matrix is singular or indefinite.
    #[error("the mass matrix is not positive definite (reduced coordinate of node '{node}')")]
    MassNotPositiveDefinite {
        /// Node owning the coordinate where the factorization failed.
        node: String,
    },
    /// An iterative solver did not converge.
    #[error("the eigensolver did not converge ({method})")]
    NoConvergence {
        /// Which solver.
        method: &'static str,
    },
    /// `K + s M` could not be factorized.
    #[error("the shifted stiffness matrix could not be factorized (shift {shift})")]
    ShiftFactorization {
        /// The shift used.
        shift: f64,
    },
}

/// Modes of one configuration, in ascending frequency.
#[derive(Debug, Clone)]
pub struct Modes {
    /// Eigenvalues omega^2, rad²/s², ascending (rigid-body modes clamped to 0).
    pub eigenvalues: Vec<f64>,
    /// M-orthonormal shapes in reduced coordinates, one column per mode.
    pub shapes: Mat<f64>,
}

impl Modes {
    /// Natural frequencies in Hz.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.eigenvalues
            .iter()
            .map(|l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
            .collect()
    }

    /// Number of modes.
    pub fn len(&self) -> usize {
        self.eigenvalues.len()
    }

    /// True when no mode was computed.
    pub fn is_empty(&self) -> bool {
        self.eigenvalues.is_empty()
    }

    /// Number of rigid-body modes (frequency below [`RIGID_BODY_HZ`]).
    pub fn rigid_body_count(&self) -> usize {
        self.frequencies_hz()
            .iter()
            .filter(|&&f| f < RIGID_BODY_HZ)
            .count()
    }

    /// Shape of mode `k` at every full coordinate.
    pub fn full_shape(&self, assembly: &Assembly, k: usize) -> Vec<f64> {
        let col: Vec<f64> = (0..self.shapes.nrows())
            .map(|i| self.shapes[(i, k)])
            .collect();
        assembly.expand(&col)
    }
}

/// Solves the eigenproblem of a configuration; `count` limits the result to the lowest modes
/// (all when `None`).
pub fn solve(
    assembly: &Assembly,
    configuration: &Configuration,
    count: Option<usize>,
) -> Result<Modes, ModalError> {
    let system = LinearSystem::new(assembly, configuration);
    solve_system(assembly, &system, count)
}

/// Solves the eigenproblem of an already linearized system.
pub fn solve_system(
    assembly: &Assembly,
    system: &LinearSystem,
    count: Option<usize>,
) -> Result<Modes, ModalError> {
    let n = assembly.reduced_dim;
    let wanted = count.unwrap_or(n).min(n);
    let mut modes = if n <= DENSE_LIMIT || 3 * wanted > n {
        dense::solve(assembly, system)?
    } else {
        krylov::solve(assembly, system, wanted)?
    };
    truncate(&mut modes, wanted);
    // Round-off makes rigid-body eigenvalues slightly negative or positive: clamp them.
    let scale = modes
        .eigenvalues
        .iter()
        .fold(0.0f64, |a, &b| a.max(b.abs()));
    for l in &mut modes.eigenvalues {
        if l.abs() <= 1e-12 * scale || *l < 0.0 {
            *l = 0.0;
        }
    }
    Ok(modes)
}

fn truncate(modes: &mut Modes, count: usize) {
    if modes.eigenvalues.len() > count {
        modes.eigenvalues.truncate(count);
        modes.shapes = modes.shapes.subcols(0, count).to_owned();
    }
}
