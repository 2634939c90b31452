//! Modal superposition with the full projected element damping (Woodbury identity).
//!
//! Modal coordinates `eta`: `(D + i omega B^T diag(c) B) eta = p` with
//! `D = diag(omega_j² - omega² + 2 i zeta omega_j omega)`, `p = Phi^T F`, `B = V^T Phi` (one row
//! per damped coupling, `V` its reduced measure, `c` its damping). With `u = D^-1 p`,
//! `S = B D^-1 B^T` and `G = i omega diag(c)`: `(I + G S) y = G B u`, `eta = u - D^-1 B^T y`.
//! Exact (the projected damping is not diagonalized); the `r x r` system is factorized per
//! frequency. The products with `B`, `B B^T` (pairwise, precomputed) and the output shapes are
//! real matrix products on the (real, imaginary) column pairs, so the work per frequency is
//! `O(r² m + m·outputs)` in dense kernels and nothing is allocated. Where a mode's `D` entry is small against its own projected element damping
//! (a resonance with little or no modal damping), the identity would cancel large terms, so at
//! such frequencies the `m x m` modal system `D + i omega Phi^T C Phi` is factorized instead.
//! A rigid-body mode has no deflection in any coupling: its entries of `B` that are round-off
//! (below `1e-9` of the coupling's scale) are set to zero, so that the mass line
//! `1 / omega²` does not amplify them at low frequency.

use super::HarmonicOptions;
use super::lu::ComplexLu;
use crate::assembly::Assembly;
use crate::laws::{Configuration, piece};
use crate::modal::Modes;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par, c64};

#[derive(Debug)]
pub(super) struct ModalSolver {
    /// Eigenvalues omega_j², kept modes.
    lambda: Vec<f64>,
    /// `2 zeta omega_j` (0 for rigid-body modes).
    modal_damping: Vec<f64>,
    /// Modal forces `Phi^T F`.
    p: Vec<f64>,
    /// `B`, `r x m`.
    b: Mat<f64>,
    /// Rows `b_k * b_l` (elementwise) for `l <= k`, `r(r+1)/2 x m`.
    pairs: Mat<f64>,
    /// Damping of each damped coupling.
    c: Vec<f64>,
    /// Diagonal of the projected element damping `Phi^T C Phi`.
    projected_diagonal: Vec<f64>,
    /// Projected element damping `Phi^T C Phi`, `m x m` (only when `r > 0`).
    projected: Mat<f64>,
    /// Mode shapes at the outputs, `outputs x m`.
    phi_out: Mat<f64>,
    // Workspaces: complex vectors as (real, imaginary) columns.
    d_inv: Mat<f64>,
    eta: Mat<f64>,
    s: Mat<f64>,
    bu: Mat<f64>,
    y: Mat<f64>,
    bty: Mat<f64>,
    x: Mat<f64>,
    lu: ComplexLu,
    rhs: Mat<c64>,
    full: ComplexLu,
    eta_full: Mat<c64>,
}

impl ModalSolver {
    pub fn new(
        assembly: &Assembly,
        configuration: &Configuration,
        modes: &Modes,
        options: &HarmonicOptions,
        force: &[f64],
        outputs: &[usize],
    ) -> ModalSolver {
        let m = options.modes.unwrap_or(modes.len()).min(modes.len());
        let shapes = modes.shapes.as_ref();
        let lambda: Vec<f64> = modes.eigenvalues[..m].to_vec();
        let modal_damping = lambda
            .iter()
            .map(|l| 2.0 * options.modal_damping * l.sqrt())
            .collect();
        let p = (0..m)
            .map(|j| (0..force.len()).map(|i| shapes[(i, j)] * force[i]).sum())
            .collect();
        let mut b = Vec::new();
        let mut c = Vec::new();
        for (coupling, &state) in assembly.couplings.iter().zip(&configuration.states) {
            let damping = piece(&coupling.law, state).damping;
            if damping == 0.0 {
                continue;
            }
            c.push(damping);
            b.extend((0..m).map(|j| {
                coupling
                    .reduced
                    .iter()
                    .map(|&(r, a)| a * shapes[(r, j)])
                    .sum::<f64>()
            }));
        }
        let r = c.len();
        // Round-off of the rigid-body modes' (exactly zero) deflections.
        for (k, coupling) in assembly
            .couplings
            .iter()
            .zip(&configuration.states)
            .filter(|(cp, st)| piece(&cp.law, **st).damping != 0.0)
            .map(|(cp, _)| cp)
            .enumerate()
        {
            let size: f64 = coupling.reduced.iter().map(|(_, a)| a.abs()).sum();
            for j in (0..m).filter(|&j| lambda[j] == 0.0) {
                let shape_max =
                    (0..shapes.nrows()).fold(0.0f64, |x, i| x.max(shapes[(i, j)].abs()));
                if b[k * m + j].abs() <= 1e-9 * size * shape_max {
                    b[k * m + j] = 0.0;
                }
            }
        }
        let mut projected = Mat::zeros(m, m);
        for k in 0..r {
            let bk = &b[k * m..(k + 1) * m];
            for j in 0..m {
                for l in 0..m {
                    projected[(j, l)] += c[k] * bk[j] * bk[l];
                }
            }
        }
        let mut phi_out = Vec::with_capacity(outputs.len() * m);
        for &o in outputs {
            phi_out.extend((0..m).map(|j| {
                assembly.transform[o]
                    .iter()
                    .map(|&(r, t)| t * shapes[(r, j)])
                    .sum::<f64>()
            }));
        }
        let b_mat = Mat::from_fn(r, m, |k, j| b[k * m + j]);
        let mut pair_rows = Vec::new();
        for k in 0..r {
            for l in 0..=k {
                pair_rows.push((k, l));
            }
        }
        let pairs = Mat::from_fn(pair_rows.len(), m, |i, j| {
            let (k, l) = pair_rows[i];
            b[k * m + j] * b[l * m + j]
        });
        let projected_diagonal = (0..m).map(|j| projected[(j, j)]).collect();
        let n_out = outputs.len();
        let phi_out = Mat::from_fn(n_out, m, |o, j| phi_out[o * m + j]);
        let full = if r > 0 { m } else { 0 };
        ModalSolver {
            lambda,
            modal_damping,
            p,
            b: b_mat,
            s: Mat::zeros(pairs.nrows(), 2),
            pairs,
            c,
            projected_diagonal,
            projected: if r > 0 { projected } else { Mat::zeros(0, 0) },
            phi_out,
            d_inv: Mat::zeros(m, 2),
            eta: Mat::zeros(m, 2),
            bu: Mat::zeros(r, 2),
            y: Mat::zeros(r, 2),
            bty: Mat::zeros(m, 2),
            x: Mat::zeros(n_out, 2),
            lu: ComplexLu::new(r, 1),
            rhs: Mat::zeros(r, 1),
            full: ComplexLu::new(full, 1),
            eta_full: Mat::zeros(full, 1),
        }
    }

    pub fn output_count(&self) -> usize {
        self.phi_out.nrows()
    }

    pub fn solve(&mut self, omega: f64, out: &mut [c64]) {
        let m = self.lambda.len();
        let r = self.c.len();
        let w2 = omega * omega;
        let mut near_resonance = false;
        for j in 0..m {
            let d = c64::new(self.lambda[j] - w2, self.modal_damping[j] * omega);
            near_resonance |= r > 0 && d.norm() < 1e-3 * omega * self.projected_diagonal[j];
            let di = d.inv();
            self.d_inv[(j, 0)] = di.re;
            self.d_inv[(j, 1)] = di.im;
            self.eta[(j, 0)] = di.re * self.p[j];
            self.eta[(j, 1)] = di.im * self.p[j];
        }
        if near_resonance {
            self.solve_full(omega);
        } else if r > 0 {
            // S = B D^-1 B^T (symmetric, from the pair rows), A = I + G S, rhs = G B u.
            matmul(
                &mut self.s,
                Accum::Replace,
                &self.pairs,
                &self.d_inv,
                1.0,
                Par::Seq,
            );
            matmul(
                &mut self.bu,
                Accum::Replace,
                &self.b,
                &self.eta,
                1.0,
                Par::Seq,
            );
            let mut i = 0;
            for k in 0..r {
                for l in 0..=k {
                    let s = c64::new(self.s[(i, 0)], self.s[(i, 1)]);
                    self.lu.matrix[(k, l)] = s;
                    self.lu.matrix[(l, k)] = s;
                    i += 1;
                }
            }
            for k in 0..r {
                let g = c64::new(0.0, omega * self.c[k]);
                for l in 0..r {
                    self.lu.matrix[(k, l)] *= g;
                }
                self.lu.matrix[(k, k)] += 1.0;
                self.rhs[(k, 0)] = g * c64::new(self.bu[(k, 0)], self.bu[(k, 1)]);
            }
            self.lu.solve_in_place(self.rhs.as_mut());
            for k in 0..r {
                self.y[(k, 0)] = self.rhs[(k, 0)].re;
                self.y[(k, 1)] = self.rhs[(k, 0)].im;
            }
            // eta = u - D^-1 B^T y.
            matmul(
                &mut self.bty,
                Accum::Replace,
                self.b.transpose(),
                &self.y,
                1.0,
                Par::Seq,
            );
            for j in 0..m {
                let di = c64::new(self.d_inv[(j, 0)], self.d_inv[(j, 1)]);
                let v = di * c64::new(self.bty[(j, 0)], self.bty[(j, 1)]);
                self.eta[(j, 0)] -= v.re;
                self.eta[(j, 1)] -= v.im;
            }
        }
        matmul(
            &mut self.x,
            Accum::Replace,
            &self.phi_out,
            &self.eta,
            1.0,
            Par::Seq,
        );
        for (o, x) in out.iter_mut().enumerate() {
            *x = c64::new(self.x[(o, 0)], self.x[(o, 1)]);
        }
    }

    /// `eta` from the `m x m` modal system.
    fn solve_full(&mut self, omega: f64) {
        let m = self.lambda.len();
        let w2 = omega * omega;
        for l in 0..m {
            for j in 0..m {
                self.full.matrix[(j, l)] = c64::new(0.0, omega * self.projected[(j, l)]);
            }
            self.full.matrix[(l, l)] +=
                c64::new(self.lambda[l] - w2, self.modal_damping[l] * omega);
            self.eta_full[(l, 0)] = c64::new(self.p[l], 0.0);
        }
        self.full.solve_in_place(self.eta_full.as_mut());
        for j in 0..m {
            self.eta[(j, 0)] = self.eta_full[(j, 0)].re;
            self.eta[(j, 1)] = self.eta_full[(j, 0)].im;
        }
    }
}
