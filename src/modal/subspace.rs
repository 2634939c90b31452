//! Lowest modes of a large sparse system by shift-invert subspace iteration.
//!
//! `A = K + s M` (s > 0, so A is positive definite even with rigid-body modes) is factorized
//! once by sparse Cholesky; each iteration applies `A^-1 M` to a block of `p > k` vectors,
//! M-orthonormalizes the block and solves the projected problem (Rayleigh-Ritz). A mode is
//! converged when `|K x - w² M x| <= tol (w² + s) |M x|`. Repeated eigenvalues (several free
//! sub-systems) are handled because the whole block iterates at once.

use super::{ModalError, Modes};
use crate::assembly::Assembly;
use crate::laws::LinearSystem;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Accum, Mat, Par, Side};

const TOLERANCE: f64 = 1e-9;
const MAX_ITERATIONS: usize = 500;

fn sparse(n: usize, triplets: &[(usize, usize, f64)]) -> SparseColMat<usize, f64> {
    let t: Vec<Triplet<usize, usize, f64>> = triplets
        .iter()
        .map(|&(row, col, val)| Triplet { row, col, val })
        .collect();
    SparseColMat::try_new_from_triplets(n, n, &t).expect("indices within the assembly")
}

/// Deterministic start vectors (SplitMix64), so that results are reproducible.
fn start_block(n: usize, p: usize, seed: u64) -> Mat<f64> {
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

/// M-orthonormalizes the columns of `z` through the eigen-decomposition of the Gram matrix,
/// twice; returns false when the block lost rank.
fn m_orthonormalize(z: &mut Mat<f64>, m: &SparseColMat<usize, f64>) -> bool {
    for _ in 0..2 {
        let mz = mul(m, z);
        let gram = z.transpose() * &mz;
        let Ok(evd) = gram.self_adjoint_eigen(Side::Lower) else {
            return false;
        };
        let p = z.ncols();
        let dmax = (0..p).map(|i| evd.S()[i]).fold(0.0, f64::max);
        if (0..p).any(|i| evd.S()[i] <= 1e-13 * dmax) {
            return false;
        }
        let scaled = Mat::from_fn(p, p, |i, j| evd.U()[(i, j)] / evd.S()[j].sqrt());
        *z = &*z * &scaled;
    }
    true
}

pub(super) fn solve(
    assembly: &Assembly,
    system: &LinearSystem,
    k: usize,
) -> Result<Modes, ModalError> {
    let n = system.dim;
    let p = (2 * k).max(k + 8).min(n);
    let m = sparse(n, &assembly.mass_reduced);
    let stiff = sparse(n, &system.stiffness);

    // Start with a small shift relative to the stiffest coordinate, then move it to a fraction
    // of the k-th eigenvalue estimate: far enough from zero to keep the block well conditioned,
    // close enough to keep the convergence ratio near w_k²/w_p².
    let mut diag_k = vec![0.0; n];
    let mut diag_m = vec![0.0; n];
    for &(i, j, v) in &system.stiffness {
        if i == j {
            diag_k[i] += v;
        }
    }
    for &(i, j, v) in &assembly.mass_reduced {
        if i == j {
            diag_m[i] += v;
        }
    }
    let ratio = (0..n)
        .map(|i| diag_k[i] / diag_m[i])
        .fold(0.0, f64::max)
        .max(1.0);
    let mut shift = 1e-8 * ratio;
    let factorize = |shift: f64| {
        let mut t = system.stiffness.clone();
        t.extend(
            assembly
                .mass_reduced
                .iter()
                .map(|&(i, j, v)| (i, j, shift * v)),
        );
        sparse(n, &t)
            .sp_cholesky(Side::Lower)
            .map_err(|_| ModalError::ShiftFactorization { shift })
    };
    let mut factor = factorize(shift)?;

    let mut x = start_block(n, p, 0x5EED);
    let mut seed = 1u64;
    for iteration in 0..MAX_ITERATIONS {
        let mut z = mul(&m, &x);
        factor.solve_in_place(z.as_mut());
        while !m_orthonormalize(&mut z, &m) {
            // Rank lost: perturb with fresh vectors and try again.
            seed += 1;
            z = &z + start_block(n, p, seed) * 1e-3;
        }
        let kz = mul(&stiff, &z);
        let mut h = z.transpose() * &kz;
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
        let w = evd.U().to_owned();
        let theta: Vec<f64> = (0..p).map(|i| evd.S()[i]).collect();
        x = &z * &w;
        let kx = &kz * &w;
        let mx = mul(&m, &x);
        let converged = (0..k).all(|j| {
            let mut r2 = 0.0;
            let mut m2 = 0.0;
            for i in 0..n {
                let r = kx[(i, j)] - theta[j] * mx[(i, j)];
                r2 += r * r;
                m2 += mx[(i, j)] * mx[(i, j)];
            }
            r2.sqrt() <= TOLERANCE * (theta[j].abs() + shift) * m2.sqrt()
        });
        if converged {
            return Ok(Modes {
                eigenvalues: theta[..k].to_vec(),
                shapes: x.subcols(0, k).to_owned(),
            });
        }
        if iteration == 0 {
            let better = 1e-3 * theta[k - 1].max(0.0);
            if better > shift {
                shift = better;
                factor = factorize(shift)?;
            }
        }
    }
    Err(ModalError::NoConvergence {
        method: "shift-invert subspace iteration",
    })
}
