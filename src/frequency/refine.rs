//! Rayleigh-Ritz refinement of computed modes.
//!
//! The dense modal solver works on `L^-1 K L^-T`; on a stiff model with tiny inertias (the
//! paper test rig: natural frequencies from 2.6 Hz to 2.4e5 Hz) its backward error
//! `eps ||L^-1 K L^-T||` leaves the low modes with `Phi^T K Phi` off-diagonal terms far above
//! round-off of their own eigenvalues, and a modal superposition built on them misses the
//! direct solution by 0.4%. Projecting `K` and `M` on the modes (`Phi^T K Phi`, `Phi^T M Phi`,
//! both nearly diagonal) and diagonalizing that small problem again by cyclic Jacobi rotations,
//! which keep high relative accuracy on a nearly diagonal matrix, restores `Phi^T K Phi =
//! diag(omega²)` to the accuracy of the projected matrices.

use crate::assembly::Assembly;
use crate::laws::{LinearSystem, dense};
use crate::modal::Modes;
use faer::{Mat, Side};

/// Refines `modes` (any number of columns) of `system` in place: M-orthonormal Ritz vectors
/// and values of the subspace they span, ascending.
pub(super) fn refine(assembly: &Assembly, system: &LinearSystem, modes: &mut Modes) {
    let n = system.dim;
    let m = modes.len();
    if m == 0 {
        return;
    }
    let mass = dense(n, &assembly.mass_reduced);
    let stiffness = dense(n, &system.stiffness);
    let phi = &modes.shapes;
    let mut mh = phi.transpose() * &mass * phi;
    let mut kh = phi.transpose() * &stiffness * phi;
    symmetrize(&mut mh);
    symmetrize(&mut kh);
    // M-hat = I + O(eps): its Cholesky factor is well conditioned.
    let Ok(llt) = mh.llt(Side::Lower) else {
        return;
    };
    let l = llt.L();
    l.solve_lower_triangular_in_place(kh.as_mut());
    let mut a = kh.transpose().to_owned();
    l.solve_lower_triangular_in_place(a.as_mut());
    symmetrize(&mut a);
    let mut v = Mat::<f64>::identity(m, m);
    jacobi(&mut a, &mut v);
    l.transpose().solve_upper_triangular_in_place(v.as_mut());
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| a[(i, i)].total_cmp(&a[(j, j)]));
    let rotated = phi * &v;
    let scale = (0..m).fold(0.0f64, |s, i| s.max(a[(i, i)].abs()));
    modes.eigenvalues = order
        .iter()
        .map(|&i| {
            let l = a[(i, i)];
            if l < 0.0 || l.abs() <= 1e-12 * scale {
                0.0
            } else {
                l
            }
        })
        .collect();
    modes.shapes = Mat::from_fn(n, m, |r, j| rotated[(r, order[j])]);
}

fn symmetrize(a: &mut Mat<f64>) {
    for j in 0..a.ncols() {
        for i in j + 1..a.nrows() {
            let mean = 0.5 * (a[(i, j)] + a[(j, i)]);
            a[(i, j)] = mean;
            a[(j, i)] = mean;
        }
    }
}

/// Cyclic Jacobi diagonalization of the symmetric `a`, rotations accumulated into `v`; stops
/// when every off-diagonal entry is below `eps sqrt(|a_pp a_qq|)` (or exactly zero).
fn jacobi(a: &mut Mat<f64>, v: &mut Mat<f64>) {
    let m = a.nrows();
    for _sweep in 0..50 {
        let mut rotated = false;
        for p in 0..m {
            for q in p + 1..m {
                let apq = a[(p, q)];
                if apq == 0.0 || apq.abs() <= f64::EPSILON * (a[(p, p)] * a[(q, q)]).abs().sqrt() {
                    continue;
                }
                rotated = true;
                let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..m {
                    let (akp, akq) = (a[(k, p)], a[(k, q)]);
                    a[(k, p)] = c * akp - s * akq;
                    a[(k, q)] = s * akp + c * akq;
                }
                for k in 0..m {
                    let (apk, aqk) = (a[(p, k)], a[(q, k)]);
                    a[(p, k)] = c * apk - s * aqk;
                    a[(q, k)] = s * apk + c * aqk;
                }
                for k in 0..m {
                    let (vkp, vkq) = (v[(k, p)], v[(k, q)]);
                    v[(k, p)] = c * vkp - s * vkq;
                    v[(k, q)] = s * vkp + c * vkq;
                }
            }
        }
        if !rotated {
            return;
        }
    }
}
