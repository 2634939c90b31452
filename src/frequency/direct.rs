//! Direct solve of the full reduced equations: `(K - omega² M + i omega (C + C_modal)) X = F`,
//! one complex LU factorization per frequency.

use super::lu::ComplexLu;
use crate::assembly::Assembly;
use crate::laws::{Configuration, LinearSystem, dense};
use crate::modal::Modes;
use faer::{Mat, c64};

#[derive(Debug)]
pub(super) struct DirectSolver {
    mass: Mat<f64>,
    stiffness: Mat<f64>,
    /// Element dampers plus `C_modal = M Phi diag(2 zeta omega_j) Phi^T M`.
    damping: Mat<f64>,
    force: Vec<f64>,
    /// Rows of `T` of the output coordinates.
    outputs: Vec<Vec<(usize, f64)>>,
    lu: ComplexLu,
    x: Mat<c64>,
}

impl DirectSolver {
    pub fn new(
        assembly: &Assembly,
        configuration: &Configuration,
        modes: &Modes,
        zeta: f64,
        force: &[f64],
        outputs: &[usize],
    ) -> DirectSolver {
        let n = assembly.reduced_dim;
        let system = LinearSystem::new(assembly, configuration);
        let mass = dense(n, &assembly.mass_reduced);
        let stiffness = dense(n, &system.stiffness);
        let mut damping = dense(n, &system.damping);
        if zeta > 0.0 {
            // W = M Phi diag(sqrt(2 zeta omega_j)), C_modal = W W^T.
            let mut w = &mass * &modes.shapes;
            for (j, l) in modes.eigenvalues.iter().enumerate() {
                let s = (2.0 * zeta * l.sqrt()).sqrt();
                w.col_mut(j).iter_mut().for_each(|x| *x *= s);
            }
            damping += &w * w.transpose();
        }
        DirectSolver {
            mass,
            stiffness,
            damping,
            force: force.to_vec(),
            outputs: outputs
                .iter()
                .map(|&o| assembly.transform[o].clone())
                .collect(),
            lu: ComplexLu::new(n, 1),
            x: Mat::zeros(n, 1),
        }
    }

    pub fn output_count(&self) -> usize {
        self.outputs.len()
    }

    pub fn solve(&mut self, omega: f64, out: &mut [c64]) {
        let n = self.force.len();
        let w2 = omega * omega;
        for j in 0..n {
            for i in 0..n {
                self.lu.matrix[(i, j)] = c64::new(
                    self.stiffness[(i, j)] - w2 * self.mass[(i, j)],
                    omega * self.damping[(i, j)],
                );
            }
            self.x[(j, 0)] = c64::new(self.force[j], 0.0);
        }
        self.lu.solve_in_place(self.x.as_mut());
        for (x, row) in out.iter_mut().zip(&self.outputs) {
            *x = row.iter().map(|&(r, t)| self.x[(r, 0)] * t).sum();
        }
    }
}
