//! The linear data of one configuration in the coordinates a solver integrates in, and the
//! Newmark operator of a step length.
//!
//! Pseudo-modal: coordinates are the modal amplitudes `q` of the retained modes, `x = x_s +
//! Phi q` (reduced coordinates), where `x_s` is the configuration's zero-force deflection (the
//! response to the piece offsets: backlash shift, clutch preloads and stage starts), so that a
//! truncated basis still places every contact exactly; mass `I`, stiffness `diag(w^2)`,
//! damping `Phi^T C Phi + diag(2 zeta w)`. Full: the reduced coordinates themselves with `M`,
//! `K`, `C + M Phi diag(2 zeta w) Phi^T M` (all elastic modes) and the offsets as a force.

use super::dense::{
    back_substitute, cholesky_in_place, forward_substitute, forward_substitute_rows,
    inverse_from_factor, matvec, matvec_sub, matvec_t, spd_inverse,
};
use super::measures::{MAX_SMOOTH, fixed_size};
use super::{SolverKind, TransientError};
use crate::assembly::{Assembly, LawSpec};
use crate::laws::smooth::{Curvature, Smooth};
use crate::laws::{Configuration, LinearSystem, State, dense};
use crate::modal;

/// What a smooth term acts on: a coupling's measure or a road-loaded coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum SmoothSource {
    /// Coupling index.
    Coupling(usize),
    /// Road load index.
    Road(usize),
}

/// The smooth force of a source in a configuration.
pub(crate) fn smooth_law(asm: &Assembly, source: SmoothSource, cfg: &Configuration) -> Smooth {
    match source {
        SmoothSource::Coupling(c) => match (&asm.couplings[c].law, cfg.states[c]) {
            (LawSpec::Clutch(cl), State::Clutch(s)) => {
                crate::laws::clutch_damper::friction_law(cl, s)
            }
            (
                LawSpec::Drag {
                    constant,
                    smoothing,
                    ..
                },
                _,
            ) => crate::laws::drag::constant_part(*constant, *smoothing),
            _ => unreachable!("smooth sources are clutches and drags"),
        },
        SmoothSource::Road(r) => {
            let l = &asm.road_loads[r];
            crate::laws::road_load::law(l.rolling, l.aero, l.smoothing)
        }
    }
}

/// Reduced-coordinate vector (dense) of a smooth source's measure.
pub(crate) fn source_vector(asm: &Assembly, source: SmoothSource) -> Vec<f64> {
    let mut v = vec![0.0; asm.reduced_dim];
    match source {
        SmoothSource::Coupling(c) => {
            for &(r, a) in &asm.couplings[c].reduced {
                v[r] += a;
            }
        }
        SmoothSource::Road(r) => asm.reduce_force(asm.road_loads[r].dof, 1.0, &mut v),
    }
    v
}

/// `Y = L^-1 B` (column-major into `columns`) and `E = hh Y^T Y` (into `e`) for the `p <= P`
/// smooth forces, the right-hand sides eliminated together as the rows of `rows` (`d x P`,
/// columns beyond `p` zero; a crossing's partial step does this for its operator, so it is
/// worth the fixed size, [`super::measures::fixed_size`]).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn forces_through_factor<const P: usize>(
    l: &[f64],
    d: usize,
    p: usize,
    nl: &[f64],
    hh: f64,
    rows: &mut [f64],
    columns: &mut [f64],
    e: &mut [f64],
) {
    let (y, _) = rows[..d * P].as_chunks_mut::<P>();
    for (i, row) in y.iter_mut().enumerate() {
        for (k, v) in row.iter_mut().enumerate() {
            *v = if k < p { nl[i + k * d] } else { 0.0 };
        }
    }
    forward_substitute_rows::<P>(l, d, y);
    let mut gram = [[0.0; P]; P];
    for row in y.iter() {
        for (g, &ri) in gram.iter_mut().zip(row) {
            for (gij, &rj) in g.iter_mut().zip(row) {
                *gij += ri * rj;
            }
        }
    }
    for (i, g) in gram.iter().enumerate().take(p) {
        for (j, &gij) in g.iter().enumerate().take(p) {
            e[i + j * p] = hh * gij;
        }
    }
    for (i, row) in y.iter().enumerate() {
        for (k, &v) in row.iter().enumerate().take(p) {
            columns[i + k * d] = v;
        }
    }
}

/// Row count of the matrices applied at every step, padded with zero rows to a multiple of
/// four: [`matvec`] then works in register blocks only.
pub(crate) fn padded_rows(rows: usize) -> usize {
    rows.next_multiple_of(4)
}

/// The Newmark (average acceleration) operator of one step length `h`, in the velocity form
/// of the step (`S v1 = M vp + h/2 (f - K (q0 + h/2 v0)) - h/2 B g1`, `S = M + h/2 C +
/// h^2/4 K`), and `E = h/2 B^T S^-1 B`, the smooth forces' equation in their measures.
///
/// Two forms. Explicit (the nominal step, applied at every step): `S^-1` with `B^T S^-1` below
/// it (the linear part of the step and its measures in one product) and `h/2 S^-1 B`.
/// Factored (the partial steps at crossings, used once): the Cholesky factor `L` of `S` and
/// `Y = L^-1 B`, so that `E = h/2 Y^T Y`, the linear part of the step is `z = L^-1 r`, its
/// measures `Y^T z`, and the end velocity `L^-T (z - h/2 Y g1)`: one forward substitution per
/// column of B and no inversion.
#[derive(Debug, Clone)]
pub(crate) struct Operator {
    pub h: f64,
    /// Cholesky factor of `S` (lower triangle, column-major).
    pub factor: Vec<f64>,
    /// `[S^-1; B^T S^-1]` (`(d + p) x d`, rows padded with zeros to a multiple of four, see
    /// [`padded_rows`]) when [`Operator::explicit`].
    pub sinv: Vec<f64>,
    /// True for the explicit form.
    pub explicit: bool,
    /// `h/2 S^-1 B` (explicit, its rows padded with zeros to [`padded_rows`]`(d)`) or `L^-1 B`
    /// (factored, `d x p`).
    pub columns: Vec<f64>,
    /// Workspace of [`Operator::fill`]: `L^-1 B` by rows, `d x fixed_size(p)`.
    rows: Vec<f64>,
    pub e: Vec<f64>,
    /// The largest magnitude in each column of `E` (`p`): the weights of the smooth forces'
    /// remainder bound ([`super::measures::Equation::e_column_max`]).
    pub e_column_max: Vec<f64>,
}

impl Operator {
    /// An operator with room for dimension `d` and `p` smooth terms.
    pub(crate) fn with_capacity(d: usize, p: usize) -> Operator {
        Operator {
            h: f64::NAN,
            factor: vec![0.0; d * d],
            sinv: vec![0.0; padded_rows(d + p) * d],
            explicit: false,
            columns: vec![0.0; padded_rows(d) * p],
            rows: vec![0.0; d * fixed_size(p)],
            e: vec![0.0; p * p],
            e_column_max: vec![0.0; p],
        }
    }

    /// Fills the operator for step `h` of `basis` (the explicit form when `explicit`);
    /// `scratch` holds at least `d*d` values. The Cholesky factorization, `L^-1 B` and the
    /// inverse's `X^T X` are compiled for the instruction set `arch` (the simulator's, as the
    /// step that calls it at every crossing; the same numbers for each: no fused multiply-adds,
    /// the same order of operations); the single substitutions stay out of line, shared with
    /// the step's partial path.
    pub(crate) fn fill(
        &mut self,
        arch: pulp::Arch,
        basis: &Basis,
        h: f64,
        explicit: bool,
        scratch: &mut [f64],
    ) -> Result<(), TransientError> {
        arch.dispatch(Fill {
            op: self,
            basis,
            h,
            explicit,
            scratch,
        })
    }

    /// [`Operator::fill`], inlined into [`Fill::with_simd`].
    #[inline(always)]
    fn fill_in_place(
        &mut self,
        basis: &Basis,
        h: f64,
        explicit: bool,
        scratch: &mut [f64],
    ) -> Result<(), TransientError> {
        let d = basis.dim;
        let p = basis.smooth.len();
        let (hh, hh2) = (0.5 * h, 0.25 * h * h);
        let s = &mut self.factor[..d * d];
        for (x, c) in s.iter_mut().zip(&basis.damping[..d * d]) {
            *x = hh * c;
        }
        match &basis.coordinates {
            Coordinates::Modal { .. } => {
                for i in 0..d {
                    s[i + i * d] = s[i + i * d] + 1.0 + hh2 * basis.stiffness[i];
                }
            }
            Coordinates::Physical { mass, .. } => {
                for ((x, m), k) in s.iter_mut().zip(&mass[..d * d]).zip(&basis.stiffness) {
                    *x = *x + m + hh2 * k;
                }
            }
        }
        cholesky_in_place(s, d).map_err(|_| TransientError::Singular { step: h })?;
        let l = &self.factor[..d * d];
        self.explicit = explicit;
        let columns = &mut self.columns[..d * p];
        let e = &mut self.e[..p * p];
        let nl = &basis.nl[..d * p];
        let rows = &mut self.rows[..];
        // Y = L^-1 B and E = h/2 B^T S^-1 B = h/2 Y^T Y.
        match fixed_size(p) {
            0 => {}
            1 => forces_through_factor::<1>(l, d, p, nl, hh, rows, columns, e),
            2 => forces_through_factor::<2>(l, d, p, nl, hh, rows, columns, e),
            3 => forces_through_factor::<3>(l, d, p, nl, hh, rows, columns, e),
            4 => forces_through_factor::<4>(l, d, p, nl, hh, rows, columns, e),
            5 => forces_through_factor::<5>(l, d, p, nl, hh, rows, columns, e),
            6 => forces_through_factor::<6>(l, d, p, nl, hh, rows, columns, e),
            7 => forces_through_factor::<7>(l, d, p, nl, hh, rows, columns, e),
            8 => forces_through_factor::<8>(l, d, p, nl, hh, rows, columns, e),
            16 => forces_through_factor::<16>(l, d, p, nl, hh, rows, columns, e),
            32 => forces_through_factor::<32>(l, d, p, nl, hh, rows, columns, e),
            _ => forces_through_factor::<MAX_SMOOTH>(l, d, p, nl, hh, rows, columns, e),
        }
        for (m, col) in self
            .e_column_max
            .iter_mut()
            .zip(self.e.chunks_exact(p.max(1)))
        {
            *m = col.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        }
        if explicit {
            // S^-1 into the scratch (the stacked matrix's storage is the work space meanwhile),
            // then both blocks of the stacked matrix.
            let inv = &mut scratch[..d * d];
            inverse_from_factor(l, d, inv, &mut self.sinv[..d * d]);
            let rows = padded_rows(d + p);
            for (j, col) in columns.chunks_exact_mut(d).enumerate() {
                back_substitute(l, d, col);
                // Row d + j of the stacked matrix: (S^-1 B)^T.
                for (i, &x) in col.iter().enumerate() {
                    self.sinv[d + j + i * rows] = x;
                }
                col.iter_mut().for_each(|x| *x *= hh);
            }
            for (i, src) in inv.chunks_exact(d).enumerate() {
                self.sinv[i * rows..i * rows + d].copy_from_slice(src);
            }
            // The columns' rows padded (from the last column, so that none is overwritten
            // before it moved).
            let dp = padded_rows(d);
            for j in (0..p).rev() {
                self.columns.copy_within(j * d..(j + 1) * d, j * dp);
                self.columns[j * dp + d..(j + 1) * dp].fill(0.0);
            }
        }
        self.h = h;
        Ok(())
    }

    /// The linear part of the step from `r` and its `p` measures, into `out[..d]` and
    /// `out[d..d + p]` (`out` holds [`padded_rows`]`(d + p)` values): `S^-1 r` and
    /// `B^T S^-1 r` (explicit), `z = L^-1 r` and `Y^T z` (factored, the same measures).
    #[inline(always)]
    pub(crate) fn linear(&self, d: usize, p: usize, r: &[f64], out: &mut [f64]) {
        if self.explicit {
            matvec(&self.sinv, padded_rows(d + p), d, r, out);
        } else {
            let (z, w) = out.split_at_mut(d);
            z.copy_from_slice(&r[..d]);
            forward_substitute(&self.factor, d, z);
            matvec_t(&self.columns, d, p, z, w);
        }
    }

    /// The end velocity from the linear part `x` (`out[..d]` of [`Operator::linear`], in
    /// place) and the smooth forces `g` of the step. `x` holds [`padded_rows`]`(d)` values
    /// (those beyond `d` are left as they are).
    #[inline(always)]
    pub(crate) fn finish(&self, d: usize, g: &[f64], x: &mut [f64]) {
        let p = g.len();
        if self.explicit {
            let dp = padded_rows(d);
            matvec_sub(&self.columns[..dp * p], dp, p, g, &mut x[..dp]);
        } else {
            let x = &mut x[..d];
            let mut scaled = [0.0; MAX_SMOOTH];
            for (s, gj) in scaled.iter_mut().zip(g) {
                *s = 0.5 * self.h * gj;
            }
            matvec_sub(&self.columns, d, p, &scaled[..p], x);
            back_substitute(&self.factor, d, x);
        }
    }
}

/// One [`Operator::fill`] for [`pulp::Arch::dispatch`].
struct Fill<'a> {
    op: &'a mut Operator,
    basis: &'a Basis,
    h: f64,
    explicit: bool,
    scratch: &'a mut [f64],
}

impl pulp::WithSimd for Fill<'_> {
    type Output = Result<(), TransientError>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
        self.op
            .fill_in_place(self.basis, self.h, self.explicit, self.scratch)
    }
}

/// The solver's coordinates, with what only that kind of coordinates has.
#[derive(Debug, Clone)]
pub(crate) enum Coordinates {
    /// Pseudo-modal: the reduced coordinates are `Phi q + x_static`; the mass is the identity
    /// and the stiffness diagonal.
    Modal {
        /// `Phi` (n x d, column-major).
        phi: Vec<f64>,
        /// `M Phi` (n x d), which projects a full state onto the basis.
        mphi: Vec<f64>,
        /// The zero-force deflection (n).
        x_static: Vec<f64>,
    },
    /// Full: the reduced coordinates themselves, with the mass and its inverse (`d x d`).
    Physical {
        /// Mass.
        mass: Vec<f64>,
        /// Inverse mass.
        mass_inv: Vec<f64>,
    },
}

/// One configuration's linear system in the solver's coordinates.
#[derive(Debug, Clone)]
pub(crate) struct Basis {
    pub config: Configuration,
    /// Number of coordinates.
    pub dim: usize,
    /// Number of rigid-body modes: the first coordinates of a pseudo-modal basis.
    pub rigid: usize,
    /// What the coordinates are: modal or the model's own.
    pub coordinates: Coordinates,
    /// Natural circular frequencies of the coordinates (pseudo-modal) or of all modes (full).
    pub omega: Vec<f64>,
    /// Stiffness: `d` diagonal values (modal) or `d x d`.
    pub stiffness: Vec<f64>,
    /// Element dampers and modal damping, `d x d` each, and their sum.
    pub c_elements: Vec<f64>,
    pub c_modal: Vec<f64>,
    pub damping: Vec<f64>,
    /// Constant generalized force (offsets) and the unit input torque, projected.
    pub load: Vec<f64>,
    pub input: Vec<f64>,
    /// `M^-1 input` in these coordinates.
    pub minv_input: Vec<f64>,
    /// The ports' unit loads, projected (`d x ports`), and `M^-1` of each.
    pub ports: Vec<f64>,
    pub minv_ports: Vec<f64>,
    /// Smooth terms: measure columns (d x p) and laws.
    pub nl: Vec<f64>,
    pub smooth: Vec<Smooth>,
    /// The laws' curvature coefficients (in [`Basis::smooth`]'s order).
    pub curvature: Vec<Curvature>,
    /// Measure columns of every coupling (d x couplings) and their value at `q = 0`.
    pub measure: Vec<f64>,
    pub measure_static: Vec<f64>,
    /// Range of each coupling's measure in which its state holds ([`crate::laws::interval`]).
    pub bounds: Vec<(f64, f64)>,
    /// `v^T M^-1 v` of each coupling's measure (the squared norm of its column when every
    /// mode is kept).
    pub measure_norm: Vec<f64>,
    /// Residual flexibility of the dropped modes (pseudo-modal; zero when every mode is kept):
    /// per coupling, the static measure of a unit input torque, and (couplings x p, row-major)
    /// of a unit force of each smooth term (mode-acceleration correction of the measures).
    pub resid_input: Vec<f64>,
    pub resid_nl: Vec<f64>,
    /// The same of a unit load at each port (couplings x ports, row-major).
    pub resid_ports: Vec<f64>,
    /// Frequency of the highest mode the retention limits chose, Hz (pseudo-modal: the
    /// lowest modes by [`Retained`], not the static-correction modes that
    /// [`retained_modes`] adds for closed contacts; full: the model's highest).
    pub highest_hz: f64,
    /// The operator of the nominal step.
    pub op: Operator,
    /// The measures of the switching couplings as one matrix (`switching x (d + p + 2 +
    /// ports)`, column-major, rows padded to [`padded_rows`], [`Basis::pack_switching`]):
    /// times `[q; g; 1; torque; port loads]` it gives each measure with its static value and
    /// residual-flexibility terms.
    pub switch_rows: Vec<f64>,
    /// The magnitudes of [`Basis::switch_rows`]' entries (the rounding bound of the measures
    /// they give; for the crossing guard, empty where it does not serve).
    pub switch_rows_abs: Vec<f64>,
}

impl Basis {
    /// Fills [`Basis::switch_rows`] and its magnitudes for the couplings `switching`.
    pub(crate) fn pack_switching(&mut self, switching: &[usize]) {
        let (d, p) = (self.dim, self.smooth.len());
        let np = self.port_count();
        let ns = padded_rows(switching.len());
        let mut rows = vec![0.0; ns * (d + p + 2 + np)];
        for (k, &ci) in switching.iter().enumerate() {
            for i in 0..d {
                rows[k + i * ns] = self.measure[i + ci * d];
            }
            for j in 0..p {
                rows[k + (d + j) * ns] = -self.resid_nl[ci * p + j];
            }
            rows[k + (d + p) * ns] = self.measure_static[ci];
            rows[k + (d + p + 1) * ns] = self.resid_input[ci];
            for j in 0..np {
                rows[k + (d + p + 2 + j) * ns] = self.resid_ports[ci * np + j];
            }
        }
        self.switch_rows_abs = if self.guards_crossings() {
            rows.iter().map(|x| x.abs()).collect()
        } else {
            Vec::new()
        };
        self.switch_rows = rows;
    }

    /// Number of ports.
    pub(crate) fn port_count(&self) -> usize {
        self.ports.len() / self.dim.max(1)
    }

    /// Whether the crossing guard serves this basis: in modal coordinates most of them stand
    /// still in steady drive (the full solver's physical coordinates all move with the
    /// driveline's rotation, so the guard would never clear a step).
    pub(crate) fn guards_crossings(&self) -> bool {
        matches!(self.coordinates, Coordinates::Modal { .. })
    }
}

/// The product of the sparse `n x n` matrix of `triplets` (duplicates summed) with the `n x
/// cols` matrix of entries `x(row, col)`, column-major: O(nnz cols).
fn sparse_times(
    triplets: &[(usize, usize, f64)],
    n: usize,
    cols: usize,
    x: impl Fn(usize, usize) -> f64,
) -> Vec<f64> {
    let mut out = vec![0.0; n * cols];
    for &(i, r, v) in triplets {
        for j in 0..cols {
            out[i + j * n] += v * x(r, j);
        }
    }
    out
}

/// Builds the basis of a configuration.
#[allow(clippy::too_many_arguments)]
pub(crate) fn build(
    asm: &Assembly,
    cfg: &Configuration,
    kind: SolverKind,
    retained: Retained,
    mode_damping: &dyn Fn(usize) -> f64,
    sources: &[(SmoothSource, Vec<f64>)],
    step: f64,
    scratch: &mut [f64],
    arch: pulp::Arch,
) -> Result<Basis, TransientError> {
    let n = asm.reduced_dim;
    let system = LinearSystem::new(asm, cfg);
    let all = modal::solve_system(asm, &system, None)?;
    let k = dense(n, &system.stiffness);
    let omega_all: Vec<f64> = all.eigenvalues.iter().map(|l| l.max(0.0).sqrt()).collect();
    let rigid = all.rigid_body_count();
    let p = sources.len();
    let nc = asm.couplings.len();
    // Zero-force deflection: elastic modes' response to the offset force.
    let mut x_static = vec![0.0; n];
    for (j, &l) in all.eigenvalues.iter().enumerate().skip(rigid) {
        let amp: f64 = (0..n)
            .map(|i| all.shapes[(i, j)] * system.offset_force[i])
            .sum::<f64>()
            / l;
        for (i, x) in x_static.iter_mut().enumerate() {
            *x += amp * all.shapes[(i, j)];
        }
    }
    let coupling_vec = |ci: usize| {
        let mut v = vec![0.0; n];
        for &(r, a) in &asm.couplings[ci].reduced {
            v[r] += a;
        }
        v
    };
    let mut input_r = vec![0.0; n];
    asm.reduce_force(asm.input, 1.0, &mut input_r);
    let np = asm.ports.len();
    let ports_r: Vec<Vec<f64>> = asm
        .ports
        .iter()
        .map(|&dof| {
            let mut v = vec![0.0; n];
            asm.reduce_force(dof, 1.0, &mut v);
            v
        })
        .collect();
    let measure_norm: Vec<f64> = asm
        .couplings
        .iter()
        .map(|c| {
            (0..n)
                .map(|j| {
                    let m: f64 = c.reduced.iter().map(|&(r, a)| a * all.shapes[(r, j)]).sum();
                    m * m
                })
                .sum()
        })
        .collect();
    let bounds: Vec<(f64, f64)> = asm
        .couplings
        .iter()
        .zip(&cfg.states)
        .map(|(c, &st)| crate::laws::interval(&c.law, st))
        .collect();

    let smooth: Vec<Smooth> = sources
        .iter()
        .map(|(s, _)| smooth_law(asm, *s, cfg))
        .collect();
    let curvature = smooth.iter().map(Smooth::curvature).collect();
    match kind {
        SolverKind::PseudoModal => {
            let frequencies = all.frequencies_hz();
            let count = retained.count(&frequencies).max(rigid.min(n)).min(n);
            let keep = retained_modes(asm, cfg, &all, rigid, count);
            let d = keep.len();
            let mut phi = vec![0.0; n * d];
            for (j, &mode) in keep.iter().enumerate() {
                for i in 0..n {
                    phi[i + j * n] = all.shapes[(i, mode)];
                }
            }
            let mphi = sparse_times(&asm.mass_reduced, n, d, |r, j| phi[r + j * n]);
            let cphi = sparse_times(&system.damping, n, d, |r, j| phi[r + j * n]);
            let project = |v: &[f64]| -> Vec<f64> {
                let mut out = vec![0.0; d];
                matvec_t(&phi, n, d, v, &mut out);
                out
            };
            let omega: Vec<f64> = keep.iter().map(|&j| omega_all[j]).collect();
            let stiffness: Vec<f64> = keep.iter().map(|&j| all.eigenvalues[j]).collect();
            let mut c_elements = vec![0.0; d * d];
            for b in 0..d {
                for a in 0..d {
                    c_elements[a + b * d] =
                        super::dense::dot(&phi[a * n..(a + 1) * n], &cphi[b * n..(b + 1) * n]);
                }
            }
            let mut c_modal = vec![0.0; d * d];
            for (j, &mode) in keep.iter().enumerate().skip(rigid) {
                c_modal[j + j * d] = 2.0 * mode_damping(mode - rigid) * omega[j];
            }
            let damping = c_elements
                .iter()
                .zip(&c_modal)
                .map(|(a, b)| a + b)
                .collect();
            // Offsets are carried by x_static; what remains is their rigid-body part (zero
            // for self-equilibrated couplings).
            let mut residual = system.offset_force.clone();
            for (i, r) in residual.iter_mut().enumerate() {
                *r -= (0..n).map(|j| k[(i, j)] * x_static[j]).sum::<f64>();
            }
            let load = project(&residual);
            let input = project(&input_r);
            let ports: Vec<f64> = ports_r.iter().flat_map(|v| project(v)).collect();
            let mut nl = Vec::with_capacity(d * p);
            for (_, v) in sources {
                nl.extend(project(v));
            }
            let mut measure = Vec::with_capacity(d * nc);
            let mut measure_static = Vec::with_capacity(nc);
            for ci in 0..nc {
                let v = coupling_vec(ci);
                measure.extend(project(&v));
                measure_static.push(super::dense::dot(&v, &x_static));
            }
            // Residual flexibility R = sum over the dropped elastic modes of phi phi^T / w^2.
            let mut resid_input = vec![0.0; nc];
            let mut resid_nl = vec![0.0; nc * p];
            let mut resid_ports = vec![0.0; nc * np];
            for j in (rigid..n).filter(|j| !keep.contains(j)) {
                let col = |v: &[f64]| -> f64 { (0..n).map(|i| all.shapes[(i, j)] * v[i]).sum() };
                let l = all.eigenvalues[j];
                let fin = col(&input_r) / l;
                let fnl: Vec<f64> = sources.iter().map(|(_, v)| col(v) / l).collect();
                let fports: Vec<f64> = ports_r.iter().map(|v| col(v) / l).collect();
                for ci in 0..nc {
                    let m: f64 = asm.couplings[ci]
                        .reduced
                        .iter()
                        .map(|&(r, a)| a * all.shapes[(r, j)])
                        .sum();
                    resid_input[ci] += m * fin;
                    for (jj, f) in fnl.iter().enumerate() {
                        resid_nl[ci * p + jj] += m * f;
                    }
                    for (jj, f) in fports.iter().enumerate() {
                        resid_ports[ci * np + jj] += m * f;
                    }
                }
            }
            // The limits' choice: the static-correction modes above it are the method's own.
            let highest_hz = frequencies[..count].last().copied().unwrap_or(0.0);
            let mut basis = Basis {
                config: cfg.clone(),
                dim: d,
                rigid,
                resid_input,
                resid_nl,
                resid_ports,
                coordinates: Coordinates::Modal {
                    phi,
                    mphi,
                    x_static,
                },
                omega,
                stiffness,
                c_elements,
                c_modal,
                damping,
                load,
                minv_input: input.clone(),
                input,
                minv_ports: ports.clone(),
                ports,
                nl,
                smooth,
                curvature,
                measure,
                measure_static,
                bounds,
                measure_norm: measure_norm.clone(),
                highest_hz,
                op: Operator::with_capacity(0, 0), // the filled operator below
                switch_rows: Vec::new(),
                switch_rows_abs: Vec::new(),
            };
            let mut op = Operator::with_capacity(d, p);
            op.fill(arch, &basis, step, true, scratch)?;
            basis.op = op;
            Ok(basis)
        }
        SolverKind::Full => {
            let d = n;
            let flat = |a: &faer::Mat<f64>| -> Vec<f64> {
                let mut v = vec![0.0; n * n];
                for j in 0..n {
                    for i in 0..n {
                        v[i + j * n] = a[(i, j)];
                    }
                }
                v
            };
            // C_modal = M Phi diag(2 zeta w) Phi^T M over the elastic modes.
            let mphi_all = sparse_times(&asm.mass_reduced, n, n, |r, j| all.shapes[(r, j)]);
            let mut c_modal = vec![0.0; n * n];
            for j in rigid..n {
                let f = 2.0 * mode_damping(j - rigid) * omega_all[j];
                if f == 0.0 {
                    continue;
                }
                for b in 0..n {
                    let mb = f * mphi_all[b + j * n];
                    for a in 0..n {
                        c_modal[a + b * n] += mphi_all[a + j * n] * mb;
                    }
                }
            }
            let c_elements = flat(&dense(n, &system.damping));
            let damping = c_elements
                .iter()
                .zip(&c_modal)
                .map(|(a, b)| a + b)
                .collect();
            let mass = flat(&dense(n, &asm.mass_reduced));
            let mut mcopy = mass.clone();
            let mut mass_inv = vec![0.0; n * n];
            spd_inverse(&mut mcopy, n, &mut mass_inv, &mut vec![0.0; n * n]).map_err(|i| {
                TransientError::SingularMass {
                    node: asm.dofs[asm.reduced_owner[i]].name.clone(),
                }
            })?;
            let mut minv_input = vec![0.0; n];
            matvec(&mass_inv, n, n, &input_r, &mut minv_input);
            let mut minv_ports = vec![0.0; n * np];
            for (v, out) in ports_r.iter().zip(minv_ports.chunks_exact_mut(n)) {
                matvec(&mass_inv, n, n, v, out);
            }
            let mut nl = Vec::with_capacity(d * p);
            for (_, v) in sources {
                nl.extend_from_slice(v);
            }
            let mut measure = Vec::with_capacity(d * nc);
            for ci in 0..nc {
                measure.extend(coupling_vec(ci));
            }
            let highest_hz =
                omega_all.last().copied().unwrap_or(0.0) / (2.0 * std::f64::consts::PI);
            let mut basis = Basis {
                config: cfg.clone(),
                dim: d,
                rigid,
                resid_input: vec![0.0; nc],
                resid_nl: vec![0.0; nc * p],
                resid_ports: vec![0.0; nc * np],
                coordinates: Coordinates::Physical { mass, mass_inv },
                omega: omega_all,
                stiffness: flat(&k),
                c_elements,
                c_modal,
                damping,
                load: system.offset_force.clone(),
                input: input_r,
                minv_input,
                ports: ports_r.concat(),
                minv_ports,
                nl,
                smooth,
                curvature,
                measure,
                measure_static: vec![0.0; nc],
                bounds,
                measure_norm: measure_norm.clone(),
                highest_hz,
                op: Operator::with_capacity(0, 0), // the filled operator below
                switch_rows: Vec::new(),
                switch_rows_abs: Vec::new(),
            };
            let mut op = Operator::with_capacity(d, p);
            op.fill(arch, &basis, step, true, scratch)?;
            basis.op = op;
            Ok(basis)
        }
    }
}

/// Smallest share of a closed switching coupling's static flexibility that a truncated basis
/// must carry (see [`retained_modes`]). The share left out is the static correction's, which
/// follows the load without delay: with half of a loose gear's contact left to it (the
/// default basis of the car's 1st gear at 1000 Hz), its impacts lose the contact's duration
/// and bounce without end within one step (`mesh1`: 64 state changes in the step at 25.5 ms
/// of a jump from 30 to 60 N·m at 2000 rpm); at 0.9 the basis keeps its contact mode.
const CONTACT_FLEXIBILITY_SHARE: f64 = 0.9;

/// The modes a pseudo-modal basis keeps (ascending): the lowest `count`, plus, for every
/// switching coupling that is closed in `cfg` (clutch stage, mesh in contact), the dropped
/// modes that carry most of its static flexibility `v^T K^+ v = sum (phi_k . v)^2 / w_k^2`
/// until the kept ones carry at least [`CONTACT_FLEXIBILITY_SHARE`] of it.
///
/// Without them, a loose gear whose contact mode lies above the retained band while a mesh
/// elsewhere is open (every free sub-system adds a rigid-body mode and pushes one more elastic
/// mode out of a fixed count) has a contact measure orthogonal to the basis: it cannot deflect,
/// and the measure-preserving projection at the switch divides by that vanishing projection.
fn retained_modes(
    asm: &Assembly,
    cfg: &Configuration,
    all: &modal::Modes,
    rigid: usize,
    count: usize,
) -> Vec<usize> {
    let n = all.eigenvalues.len();
    let mut keep: Vec<usize> = (0..count).collect();
    for (c, &state) in asm.couplings.iter().zip(&cfg.states) {
        let closed = match (&c.law, state) {
            (LawSpec::Backlash { .. }, State::Mesh(m)) => m != crate::laws::MeshState::Open,
            // A held clutch's flexibility is that of its holding spring, whose mode the
            // basis drops: its deflection (the reaction over that stiffness) is then the
            // residual flexibility's static response, the constraint's reaction.
            (LawSpec::Clutch(_), State::Clutch(s)) => s.side != crate::laws::ClutchSide::Held,
            _ => false,
        };
        if !closed {
            continue;
        }
        let share: Vec<f64> = (0..n)
            .map(|j| {
                if j < rigid {
                    return 0.0;
                }
                let m: f64 = c.reduced.iter().map(|&(r, a)| a * all.shapes[(r, j)]).sum();
                m * m / all.eigenvalues[j]
            })
            .collect();
        let total: f64 = share.iter().sum();
        let mut kept: f64 = keep.iter().map(|&j| share[j]).sum();
        while kept < CONTACT_FLEXIBILITY_SHARE * total {
            let Some(best) = (rigid..n)
                .filter(|j| !keep.contains(j))
                .max_by(|&a, &b| share[a].total_cmp(&share[b]))
            else {
                break;
            };
            keep.push(best);
            kept += share[best];
        }
    }
    keep.sort_unstable();
    keep
}

/// How many modes a pseudo-modal basis keeps.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Retained {
    /// The lowest `n`.
    Count(usize),
    /// Every mode up to this frequency, Hz.
    UpTo(f64),
    /// Both limits.
    Both(usize, f64),
}

impl Retained {
    fn count(&self, frequencies: &[f64]) -> usize {
        let below = |f: f64| frequencies.iter().filter(|&&x| x <= f).count();
        match *self {
            Retained::Count(n) => n,
            Retained::UpTo(f) => below(f),
            Retained::Both(n, f) => n.min(below(f)),
        }
    }
}
