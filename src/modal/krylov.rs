//! Lowest modes of a large sparse system: block shift-invert Krylov (block Lanczos with full
//! re-orthogonalization) and Rayleigh-Ritz on the original pencil.
//!
//! `A = K + s M` is factorized once by sparse Cholesky (s > 0 keeps it positive definite with
//! rigid-body modes). The basis grows by blocks `A^-1 M Q_j`, each M-orthogonalized twice
//! against all previous blocks; the Ritz values of `Q^T K Q` converge first at the low end.
//! Blocks of several vectors find repeated eigenvalues (several free sub-systems, identical
//! loose gears). The lowest `k` Ritz values have converged when they change by less than
//! [`TOLERANCE`] (relative, above the round-off floor `eps w²_max` of the projected problem)
//! from one Rayleigh-Ritz step to the next; Ritz values of a Krylov basis decrease
//! monotonically to the eigenvalues.

use super::{ModalError, Modes};
use crate::assembly::Assembly;
use crate::laws::LinearSystem;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Accum, Mat, Par, Side};

/// Relative change of the Ritz values that counts as converged.
const TOLERANCE: f64 = 1e-11;
const BLOCK: usize = 6;

fn sparse(n: usize, triplets: &[(usize, usize, f64)]) -> SparseColMat<usize, f64> {
    let t: Vec<Triplet<usize, usize, f64>> = triplets
        .iter()
        .map(|&(row, col, val)| Triplet { row, col, val })
        .collect();
    SparseColMat::try_new_from_triplets(n, n, &t).expect("indices within the assembly")
}

/// Deterministic start vectors (SplitMix64), so that results are reproducible.
fn random_block(n: usize, p: usize, seed: u64) -> Mat<f64> {
    let mut state = seed;
    Mat::from_fn(n, p, |_, _| {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    })
}

fn mul(a: &SparseColMat<usize, f64>, x: &Mat<f64>) -> Mat<f64> {
    let mut out = Mat::<f64>::zeros(x.nrows(), x.ncols());
    sparse_dense_matmul(
        out.as_mut(),
        Accum::Replace,
        a.as_ref(),
        x.as_ref(),
        1.0,
        Par::Seq,
    );
    out
}

/// M-orthogonalizes `w` against the basis `q` (twice) and M-orthonormalizes it within itself
/// through its Gram matrix; false when the block lost rank.
fn orthonormalize(q: &Mat<f64>, w: &mut Mat<f64>, m: &SparseColMat<usize, f64>) -> bool {
    for _ in 0..2 {
        if q.ncols() > 0 {
            let mw = mul(m, w);
            let coefficients = q.transpose() * &mw;
            *w = &*w - q * &coefficients;
        }
        let mw = mul(m, w);
        let gram = w.transpose() * &mw;
        let Ok(evd) = gram.self_adjoint_eigen(Side::Lower) else {
            return false;
        };
        let p = w.ncols();
        let largest = (0..p).map(|i| evd.S()[i]).fold(0.0, f64::max);
        if largest <= 0.0 || (0..p).any(|i| evd.S()[i] <= 1e-12 * largest) {
            return false;
        }
        let scaled = Mat::from_fn(p, p, |i, j| evd.U()[(i, j)] / evd.S()[j].sqrt());
        *w = &*w * &scaled;
    }
    true
}

pub(super) fn solve(
    assembly: &Assembly,
    system: &LinearSystem,
    k: usize,
) -> Result<Modes, ModalError> {
    let n = system.dim;
    let m = sparse(n, &assembly.mass_reduced);
    let stiff = sparse(n, &system.stiffness);
    // A small shift separates the low eigenvalues well in 1/(w² + s); 1e-9 of the largest
    // diagonal ratio keeps the Cholesky pivots of rigid-body directions far above round-off.
    let largest = super::dense::balanced_shift(system, &assembly.mass_reduced).powi(2);
    let shift = (1e-9 * largest).max(1e-6);
    let mut a = system.stiffness.clone();
    a.extend(
        assembly
            .mass_reduced
            .iter()
            .map(|&(i, j, v)| (i, j, shift * v)),
    );
    let factor = sparse(n, &a)
        .sp_cholesky(Side::Lower)
        .map_err(|_| ModalError::ShiftFactorization { shift })?;

    let mut basis = Mat::<f64>::zeros(n, 0);
    let mut previous: Option<Vec<f64>> = None;
    let mut block = random_block(n, BLOCK, 0x5EED);
    let mut seed = 1;
    while !orthonormalize(&basis, &mut block, &m) {
        seed += 1;
        block = random_block(n, BLOCK, seed);
    }
    loop {
        let mut next = mul(&m, &block);
        factor.solve_in_place(next.as_mut());
        basis = append(&basis, &block);
        if basis.ncols() >= k + 2 * BLOCK {
            let modes = rayleigh_ritz(&basis, &stiff, k)?;
            if let Some(before) = &previous {
                let floor = 1e2 * f64::EPSILON * modes.1;
                let settled = (0..k).all(|j| {
                    let change = (before[j] - modes.0.eigenvalues[j]).abs();
                    change <= TOLERANCE * modes.0.eigenvalues[j].abs() + floor
                });
                if settled {
                    return Ok(modes.0);
                }
            }
            previous = Some(modes.0.eigenvalues);
        }
        if basis.ncols() + BLOCK > n {
            return Err(ModalError::NoConvergence {
                method: "block shift-invert Krylov",
            });
        }
        while !orthonormalize(&basis, &mut next, &m) {
            // An invariant subspace was found: continue with fresh directions.
            seed += 1;
            next = random_block(n, BLOCK, seed);
        }
        block = next;
    }
}

fn append(a: &Mat<f64>, b: &Mat<f64>) -> Mat<f64> {
    let (p, q) = (a.ncols(), b.ncols());
    Mat::from_fn(a.nrows(), p + q, |i, j| {
        if j < p { a[(i, j)] } else { b[(i, j - p)] }
    })
}

/// The lowest `k` Ritz pairs of the basis, and the largest Ritz value.
fn rayleigh_ritz(
    q: &Mat<f64>,
    stiff: &SparseColMat<usize, f64>,
    k: usize,
) -> Result<(Modes, f64), ModalError> {
    let kq = mul(stiff, q);
    let mut h = q.transpose() * &kq;
    let p = h.ncols();
    for j in 0..p {
        for i in j + 1..p {
            let mean = 0.5 * (h[(i, j)] + h[(j, i)]);
            h[(i, j)] = mean;
            h[(j, i)] = mean;
        }
    }
    let evd = h
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| ModalError::NoConvergence {
            method: "projected eigenproblem",
        })?;
    let w = evd.U().subcols(0, k).to_owned();
    let modes = Modes {
        eigenvalues: (0..k).map(|i| evd.S()[i]).collect(),
        shapes: q * &w,
    };
    Ok((modes, evd.S()[p - 1].abs()))
}
