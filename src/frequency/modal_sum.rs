//! Modal superposition with the full projected element damping (Woodbury identity).
//!
//! Modal coordinates `eta`: `(D + i omega B^T diag(c) B) eta = p` with
//! `D = diag(omega_j² - omega² + 2 i zeta omega_j omega)`, `p = Phi^T F`, `B = V^T Phi` (one row
//! per damped coupling, `V` its reduced measure, `c` its damping). With `u = D^-1 p`,
//! `S = B D^-1 B^T` and `G = i omega diag(c)`: `(I + G S) y = G B u`, `eta = u - D^-1 B^T y`.
//! Exact (the projected damping is not diagonalized); the `r x r` system is factorized per
//! frequency. Where a mode's `D` entry is small against its own projected element damping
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
use faer::{Mat, c64};

#[derive(Debug)]
pub(super) struct ModalSolver {
    /// Eigenvalues omega_j², kept modes.
    lambda: Vec<f64>,
    /// `2 zeta omega_j` (0 for rigid-body modes).
    modal_damping: Vec<f64>,
    /// Modal forces `Phi^T F`.
    p: Vec<f64>,
    /// `B`, row-major `r x m`.
    b: Vec<f64>,
    /// Damping of each damped coupling.
    c: Vec<f64>,
    /// Projected element damping `Phi^T C Phi`, `m x m`.
    projected: Mat<f64>,
    /// Mode shapes at the outputs, row-major `outputs x m`.
    phi_out: Vec<f64>,
    outputs: usize,
    // Workspaces.
    d_inv: Vec<c64>,
    eta: Vec<c64>,
    bu: Vec<c64>,
    lu: ComplexLu,
    y: Mat<c64>,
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
        let zero = c64::new(0.0, 0.0);
        ModalSolver {
            lambda,
            modal_damping,
            p,
            b,
            c,
            projected,
            phi_out,
            outputs: outputs.len(),
            d_inv: vec![zero; m],
            eta: vec![zero; m],
            bu: vec![zero; r],
            lu: ComplexLu::new(r, 1),
            y: Mat::zeros(r, 1),
            full: ComplexLu::new(if r > 0 { m } else { 0 }, 1),
            eta_full: Mat::zeros(if r > 0 { m } else { 0 }, 1),
        }
    }

    pub fn output_count(&self) -> usize {
        self.outputs
    }

    pub fn solve(&mut self, omega: f64, out: &mut [c64]) {
        let m = self.lambda.len();
        let r = self.c.len();
        let w2 = omega * omega;
        let mut near_resonance = false;
        for j in 0..m {
            let d = c64::new(self.lambda[j] - w2, self.modal_damping[j] * omega);
            near_resonance |= r > 0 && d.norm() < 1e-3 * omega * self.projected[(j, j)];
            self.d_inv[j] = d.inv();
            self.eta[j] = self.d_inv[j] * self.p[j];
        }
        if near_resonance {
            self.solve_full(omega);
        } else if r > 0 {
            // S = B D^-1 B^T (symmetric), A = I + G S, rhs = G B u.
            for k in 0..r {
                let bk = &self.b[k * m..(k + 1) * m];
                self.bu[k] = bk.iter().zip(&self.eta).map(|(b, u)| *u * *b).sum();
                for l in 0..=k {
                    let bl = &self.b[l * m..(l + 1) * m];
                    let mut s = c64::new(0.0, 0.0);
                    for j in 0..m {
                        s += self.d_inv[j] * (bk[j] * bl[j]);
                    }
                    self.lu.matrix[(k, l)] = s;
                    self.lu.matrix[(l, k)] = s;
                }
            }
            for k in 0..r {
                let g = c64::new(0.0, omega * self.c[k]);
                for l in 0..r {
                    self.lu.matrix[(k, l)] *= g;
                }
                self.lu.matrix[(k, k)] += 1.0;
                self.y[(k, 0)] = g * self.bu[k];
            }
            self.lu.solve_in_place(self.y.as_mut());
            for j in 0..m {
                let bty: c64 = (0..r).map(|k| self.y[(k, 0)] * self.b[k * m + j]).sum();
                self.eta[j] -= self.d_inv[j] * bty;
            }
        }
        self.superpose(out);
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
            self.eta[j] = self.eta_full[(j, 0)];
        }
    }

    /// Output amplitudes from the modal amplitudes.
    fn superpose(&self, out: &mut [c64]) {
        let m = self.lambda.len();
        for (o, x) in out.iter_mut().enumerate() {
            let row = &self.phi_out[o * m..(o + 1) * m];
            *x = row.iter().zip(&self.eta).map(|(f, e)| *e * *f).sum();
        }
    }
}
