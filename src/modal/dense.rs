//! Dense generalized symmetric eigensolution: `M = L L^T`, eigen of `L^-1 K L^-T`.

use super::{ModalError, Modes};
use crate::assembly::Assembly;
use crate::laws::{LinearSystem, dense};
use faer::Side;

/// All modes of the system, ascending.
pub(super) fn solve(assembly: &Assembly, system: &LinearSystem) -> Result<Modes, ModalError> {
    let n = system.dim;
    let m = dense(n, &assembly.mass_reduced);
    let k = dense(n, &system.stiffness);
    let llt = m.llt(Side::Lower).map_err(|e| {
        let index = match e {
            faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index } => index,
        };
        ModalError::MassNotPositiveDefinite {
            node: assembly.dofs[assembly.reduced_owner[index.min(n - 1)]]
                .name
                .clone(),
        }
    })?;
    let l = llt.L();
    // A = L^-1 K L^-T, built with two triangular solves and symmetrized against round-off.
    let mut b = k;
    l.solve_lower_triangular_in_place(b.as_mut());
    let mut a = b.transpose().to_owned();
    l.solve_lower_triangular_in_place(a.as_mut());
    for j in 0..n {
        for i in j + 1..n {
            let mean = 0.5 * (a[(i, j)] + a[(j, i)]);
            a[(i, j)] = mean;
            a[(j, i)] = mean;
        }
    }
    let evd = a
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| ModalError::NoConvergence {
            method: "dense self-adjoint eigensolver",
        })?;
    let eigenvalues: Vec<f64> = (0..n).map(|i| evd.S()[i]).collect();
    let mut shapes = evd.U().to_owned();
    l.transpose()
        .solve_upper_triangular_in_place(shapes.as_mut());
    Ok(Modes {
        eigenvalues,
        shapes,
    })
}
