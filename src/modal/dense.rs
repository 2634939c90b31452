//! Dense generalized symmetric eigensolution in shift-invert form.
//!
//! Drivelines couple soft shafts with stiff gear meshes on small inertias: the eigenvalues of
//! one model span ten decades or more. The standard form `L^-1 K L^-T` (with `M = L L^T`) loses
//! the low modes in the round-off of the highest (relative error ~ eps w²_max / w²). The
//! shift-invert form `B = L_A^-1 M L_A^-T` with `A = K + s M = L_A L_A^T` has eigenvalues
//! `mu = 1 / (w² + s)`, and a mode's relative error is ~ eps max(s / w², w² / s): with `s` the
//! geometric mean of the spectrum's ends both the surging mode and the mesh modes keep nine or
//! more digits.

use super::{ModalError, Modes};
use crate::assembly::Assembly;
use crate::laws::{LinearSystem, dense};
use faer::Side;

/// Lowest eigenvalue the shift is balanced against, rad²/s² (a 0.16 Hz mode).
const LOWEST_OF_INTEREST: f64 = 1.0;

/// The shift `s`: geometric mean of [`LOWEST_OF_INTEREST`] and an upper estimate of the largest
/// eigenvalue, the largest diagonal ratio `K_ii / M_ii`.
pub(super) fn balanced_shift(system: &LinearSystem, mass: &[(usize, usize, f64)]) -> f64 {
    let n = system.dim;
    let mut diag_k = vec![0.0; n];
    let mut diag_m = vec![0.0; n];
    for &(i, j, v) in &system.stiffness {
        if i == j {
            diag_k[i] += v;
        }
    }
    for &(i, j, v) in mass {
        if i == j {
            diag_m[i] += v;
        }
    }
    let largest = (0..n)
        .map(|i| diag_k[i] / diag_m[i])
        .fold(LOWEST_OF_INTEREST, f64::max);
    (LOWEST_OF_INTEREST * largest).sqrt()
}

/// All modes of the system, ascending.
pub(super) fn solve(assembly: &Assembly, system: &LinearSystem) -> Result<Modes, ModalError> {
    let n = system.dim;
    let shift = balanced_shift(system, &assembly.mass_reduced);
    let m = dense(n, &assembly.mass_reduced);
    let mut a = dense(n, &system.stiffness);
    for &(i, j, v) in &assembly.mass_reduced {
        a[(i, j)] += shift * v;
    }
    let llt = a.llt(Side::Lower).map_err(|e| {
        let faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index } = e;
        ModalError::MassNotPositiveDefinite {
            node: assembly.dofs[assembly.reduced_owner[index.min(n - 1)]]
                .name
                .clone(),
        }
    })?;
    let l = llt.L();
    // B = L^-1 M L^-T, built with two triangular solves and symmetrized against round-off.
    let mut b = m;
    l.solve_lower_triangular_in_place(b.as_mut());
    let mut b = b.transpose().to_owned();
    l.solve_lower_triangular_in_place(b.as_mut());
    for j in 0..n {
        for i in j + 1..n {
            let mean = 0.5 * (b[(i, j)] + b[(j, i)]);
            b[(i, j)] = mean;
            b[(j, i)] = mean;
        }
    }
    let evd = b
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| ModalError::NoConvergence {
            method: "dense self-adjoint eigensolver",
        })?;
    // mu ascending = w² descending: reverse. phi = L^-T y / sqrt(mu) is M-normalized.
    let mu: Vec<f64> = (0..n).rev().map(|i| evd.S()[i]).collect();
    if let Some(index) = mu.iter().position(|&x| x <= 0.0) {
        return Err(ModalError::MassNotPositiveDefinite {
            node: assembly.dofs[assembly.reduced_owner[index]].name.clone(),
        });
    }
    let mut shapes = faer::Mat::from_fn(n, n, |i, k| evd.U()[(i, n - 1 - k)] / mu[k].sqrt());
    l.transpose()
        .solve_upper_triangular_in_place(shapes.as_mut());
    Ok(Modes {
        eigenvalues: mu.iter().map(|x| 1.0 / x - shift).collect(),
        shapes,
    })
}
