//! A complex dense LU workspace (faer, partial pivoting): the matrix, permutations and scratch
//! are allocated once, so that a frequency sweep factorizes and solves without allocating.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{Mat, MatMut, Par, c64};

/// Workspace for `A x = b` with a square complex `A` refilled before every solve.
pub(super) struct ComplexLu {
    /// The matrix to factorize; overwritten by its LU factors on [`ComplexLu::solve_in_place`].
    pub matrix: Mat<c64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    scratch: MemBuffer,
}

impl ComplexLu {
    /// Workspace for `dim x dim` systems with `rhs_cols` right-hand sides.
    pub fn new(dim: usize, rhs_cols: usize) -> ComplexLu {
        let req =
            factor::lu_in_place_scratch::<usize, c64>(dim, dim, Par::Seq, Default::default()).or(
                solve::solve_in_place_scratch::<usize, c64>(dim, rhs_cols, Par::Seq),
            );
        ComplexLu {
            matrix: Mat::zeros(dim, dim),
            perm: vec![0; dim],
            perm_inv: vec![0; dim],
            scratch: MemBuffer::new(req),
        }
    }

    /// Factorizes `matrix` in place and overwrites `rhs` with the solution.
    #[track_caller]
    pub fn solve_in_place(&mut self, rhs: MatMut<'_, c64>) {
        let stack = MemStack::new(&mut self.scratch);
        let (_, perm) = factor::lu_in_place(
            self.matrix.as_mut(),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            stack,
            Default::default(),
        );
        let lu = self.matrix.as_ref();
        solve::solve_in_place(
            lu,
            lu,
            perm,
            rhs,
            Par::Seq,
            MemStack::new(&mut self.scratch),
        );
    }
}

impl std::fmt::Debug for ComplexLu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ComplexLu")
            .field("dim", &self.perm.len())
            .finish_non_exhaustive()
    }
}
