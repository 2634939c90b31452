//! Generalized eigensolution of a tridiagonal pencil: the lowest `k` modes in O(k n) time and
//! memory (counts and Laguerre steps at O(k) shifts, one twisted factorization per mode, the
//! shapes stored as n x k), plus O(c² n) for the Gram-Schmidt of a cluster of `c` modes; all
//! modes in O(n²).
//!
//! A shaft chain discretized into segments couples each coordinate to at most two others: in
//! the order of the path (found from the coupling graph) both `K` and `M` are tridiagonal.
//! Components of the graph (free sub-systems) are independent blocks.
//!
//! Eigenvalues come from Sturm counts of `T(s) = K - s M`: the number of negative pivots of
//! its LDLᵀ recurrence `d_i = t_ii - t_i,i-1² / d_i-1` is the number of eigenvalues below
//! `s`, and the recurrence is backward stable entry by entry (a tiny pivot is replaced by
//! `-pivmin`, as in LAPACK's `dstebz`). Counts isolate every wanted eigenvalue (geometric
//! splitting above a floor, so a spread of ten decades costs a few counts). Laguerre steps on
//! the characteristic polynomial then converge cubically: `G = (log det T)'` and
//! `H = -(log det T)''` are sums of `d_i' / d_i` and `(d_i' / d_i)² - d_i'' / d_i`, carried
//! along the same recurrence. For a polynomial with real roots the Laguerre step towards the
//! side the count points to never passes the next root, so it stays in the isolating interval
//! but for round-off (then the interval is split instead). All shifts of one round run
//! through the recurrence together, the inner loop over shifts, so that it vectorizes.
//!
//! Each eigenvector comes from the twisted factorization of `T(lambda)` (top-down LDLᵀ and
//! bottom-up UDUᵀ, twist index `r` minimizing `|gamma_r|`, then `T z = gamma_r e_r` by two
//! recurrences), is M-normalized, and is M-orthogonalized by modified Gram-Schmidt (twice)
//! against the other members of its cluster (neighbours closer than [`CLUSTER`] relative or
//! [`CLUSTER_ABSOLUTE`] of the largest eigenvalue).
//! A cluster the counts cannot split (an eigenvalue repeated within one block, possible only
//! where an off-diagonal of `T(s)` vanishes) is reported as no convergence; `solve_system`
//! then uses the dense solver.
#![forbid(unsafe_code)]

use super::{ModalError, Modes};
use faer::Mat;

/// Gap below which neighbouring eigenvalues form a cluster to be orthogonalized: relative to
/// the eigenvalue, and relative to the block's largest eigenvalue. The second bound matters
/// for the lowest modes: the entries of `T(lambda)` are rounded at the scale of the stiffest
/// coupling, which tilts each independently computed vector towards its neighbours by about
/// `eps w²_max / gap`.
const CLUSTER: f64 = 1e-3;
/// See [`CLUSTER`].
const CLUSTER_ABSOLUTE: f64 = 1e-5;

/// Eigenvalues below `FLOOR` times the upper bound are isolated by arithmetic bisection, those
/// above by geometric splitting.
const FLOOR: f64 = 1e-13;

/// A Laguerre step below this, relative, ends the iteration (the error after it is of order
/// the cube of the step over the square of the gap to the neighbours).
const LAGUERRE_TOLERANCE: f64 = 1e-12;

/// Eigenvectors computed together in one pass of the twisted factorization.
const LANES: usize = 32;

/// A reversal of the direction after a step below this, relative, ends the iteration.
const STALL: f64 = 1e-8;

/// Rounds of counts or Laguerre steps before giving up (bisection alone needs about 110 to
/// shrink an interval from 1e300 to one ulp).
const MAX_ROUNDS: usize = 400;

/// A symmetric pencil (K, M) that is tridiagonal in the order of a path through the coupling
/// graph.
#[derive(Debug, Clone)]
pub(super) struct Pencil {
    /// Path position to reduced coordinate.
    order: Vec<usize>,
    /// First path position of every block, then the dimension.
    starts: Vec<usize>,
    k_diag: Vec<f64>,
    m_diag: Vec<f64>,
    /// `k_off[p]` couples path positions `p` and `p + 1` (zero between blocks).
    k_off: Vec<f64>,
    m_off: Vec<f64>,
}

impl Pencil {
    /// The pencil in path order, or `None` when some coordinate couples to three others or
    /// the couplings close a loop.
    pub(super) fn new(
        n: usize,
        stiffness: &[(usize, usize, f64)],
        mass: &[(usize, usize, f64)],
    ) -> Option<Pencil> {
        let mut k = vec![0.0; n];
        let mut m = vec![0.0; n];
        // Lower-triangle couplings (i > j) as (i, j, k_ij, m_ij); the triplets are symmetric.
        let mut off = Vec::new();
        for &(i, j, v) in stiffness {
            if i == j {
                k[i] += v;
            } else if i > j {
                off.push((i, j, v, 0.0));
            }
        }
        for &(i, j, v) in mass {
            if i == j {
                m[i] += v;
            } else if i > j {
                off.push((i, j, 0.0, v));
            }
        }
        // Stable sort: duplicates are summed in triplet order, as `laws::dense` does.
        off.sort_by_key(|&(i, j, _, _)| (i, j));
        let mut edges: Vec<(usize, usize, f64, f64)> = Vec::new();
        for (i, j, kv, mv) in off {
            match edges.last_mut() {
                Some(e) if (e.0, e.1) == (i, j) => {
                    e.2 += kv;
                    e.3 += mv;
                }
                _ => edges.push((i, j, kv, mv)),
            }
        }
        edges.retain(|e| e.2 != 0.0 || e.3 != 0.0);
        const NONE: usize = usize::MAX;
        let mut adjacent = vec![[NONE; 2]; n];
        for (index, &(i, j, _, _)) in edges.iter().enumerate() {
            for v in [i, j] {
                let slot = adjacent[v].iter().position(|&x| x == NONE)?;
                adjacent[v][slot] = index;
            }
        }
        let mut pencil = Pencil {
            order: Vec::with_capacity(n),
            starts: Vec::new(),
            k_diag: Vec::with_capacity(n),
            m_diag: Vec::with_capacity(n),
            k_off: Vec::with_capacity(n),
            m_off: Vec::with_capacity(n),
        };
        let mut visited = vec![false; n];
        for first in 0..n {
            if visited[first] || adjacent[first][1] != NONE {
                continue;
            }
            // An end of a path (or an isolated coordinate): walk to the other end.
            if !pencil.order.is_empty() {
                pencil.k_off.push(0.0);
                pencil.m_off.push(0.0);
            }
            pencil.starts.push(pencil.order.len());
            let (mut current, mut from) = (first, NONE);
            loop {
                visited[current] = true;
                pencil.order.push(current);
                pencil.k_diag.push(k[current]);
                pencil.m_diag.push(m[current]);
                let Some(&edge) = adjacent[current].iter().find(|&&e| e != NONE && e != from)
                else {
                    break;
                };
                let (i, j, kv, mv) = edges[edge];
                pencil.k_off.push(kv);
                pencil.m_off.push(mv);
                from = edge;
                current = if i == current { j } else { i };
            }
        }
        // Coordinates left over lie on loops.
        if pencil.order.len() < n {
            return None;
        }
        pencil.starts.push(n);
        Some(pencil)
    }

    fn block(&self, b: usize) -> Block<'_> {
        let (start, end) = (self.starts[b], self.starts[b + 1]);
        Block {
            ka: &self.k_diag[start..end],
            ma: &self.m_diag[start..end],
            kb: &self.k_off[start..end - 1],
            mb: &self.m_off[start..end - 1],
        }
    }
}

/// The lowest `wanted` modes of the pencil, ascending; `node` names the owner of a reduced
/// coordinate for errors.
pub(super) fn solve(
    pencil: &Pencil,
    wanted: usize,
    node: impl Fn(usize) -> String,
) -> Result<Modes, ModalError> {
    let n = pencil.order.len();
    // (eigenvalue, block, M-normalized vector in block coordinates)
    let mut pairs: Vec<(f64, usize, Vec<f64>)> = Vec::new();
    for b in 0..pencil.starts.len() - 1 {
        let block = pencil.block(b);
        if let Some(p) = block.mass_failure() {
            return Err(ModalError::MassNotPositiveDefinite {
                node: node(pencil.order[pencil.starts[b] + p]),
            });
        }
        let (values, top) = block.eigenvalues(wanted)?;
        let vectors = block.vectors(&values, top)?;
        pairs.extend(values.into_iter().zip(vectors).map(|(l, z)| (l, b, z)));
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    pairs.truncate(wanted);
    let mut shapes = Mat::<f64>::zeros(n, pairs.len());
    for (k, (_, b, z)) in pairs.iter().enumerate() {
        let start = pencil.starts[*b];
        for (p, &x) in z.iter().enumerate() {
            shapes[(pencil.order[start + p], k)] = x;
        }
    }
    Ok(Modes {
        eigenvalues: pairs.iter().map(|p| p.0).collect(),
        shapes,
    })
}

/// One unreduced block: diagonals `ka`, `ma`, off-diagonals `kb`, `mb` (one shorter).
struct Block<'a> {
    ka: &'a [f64],
    ma: &'a [f64],
    kb: &'a [f64],
    mb: &'a [f64],
}

/// An interval `[lo, hi]` with `below_lo` eigenvalues below `lo` and `below_hi` below `hi`.
#[derive(Clone, Copy)]
struct Bracket {
    lo: f64,
    hi: f64,
    below_lo: usize,
    below_hi: usize,
}

/// Split point of an interval: geometric mean when it spans more than an octave above zero.
fn split(lo: f64, hi: f64) -> f64 {
    if lo > 0.0 && hi > 2.0 * lo {
        (lo * hi).sqrt()
    } else {
        0.5 * (lo + hi)
    }
}

fn no_convergence() -> ModalError {
    ModalError::NoConvergence {
        method: "tridiagonal Sturm bisection",
    }
}

impl Block<'_> {
    fn len(&self) -> usize {
        self.ka.len()
    }

    /// First position where the LDLᵀ recurrence of M has a non-positive pivot.
    fn mass_failure(&self) -> Option<usize> {
        let mut d = self.ma[0];
        if d.is_nan() || d <= 0.0 {
            return Some(0);
        }
        for i in 1..self.len() {
            d = self.ma[i] - self.mb[i - 1] * self.mb[i - 1] / d;
            if d.is_nan() || d <= 0.0 {
                return Some(i);
            }
        }
        None
    }

    /// Smallest pivot magnitude for shifts up to `smax` in magnitude: keeps `t²/d` finite.
    fn pivmin(&self, smax: f64) -> f64 {
        let e = self
            .kb
            .iter()
            .zip(self.mb)
            .fold(0.0f64, |a, (k, m)| a.max(k.abs() + smax * m.abs()));
        f64::MIN_POSITIVE * (e * e).max(1.0)
    }

    /// Numbers of eigenvalues below each shift.
    fn counts(&self, shifts: &[f64]) -> Vec<usize> {
        let smax = shifts.iter().fold(0.0f64, |a, s| a.max(s.abs()));
        let pivmin = self.pivmin(smax);
        let guard = |d: f64| if d.abs() < pivmin { -pivmin } else { d };
        let mut d: Vec<f64> = shifts
            .iter()
            .map(|&s| guard(self.ka[0] - s * self.ma[0]))
            .collect();
        let mut negative: Vec<f64> = d.iter().map(|&x| f64::from(x < 0.0)).collect();
        for i in 1..self.len() {
            let (ka, ma, kb, mb) = (self.ka[i], self.ma[i], self.kb[i - 1], self.mb[i - 1]);
            for ((d, neg), &s) in d.iter_mut().zip(&mut negative).zip(shifts) {
                let e = kb - s * mb;
                let next = guard(ka - s * ma - e * e / *d);
                *neg += f64::from(next < 0.0);
                *d = next;
            }
        }
        negative.iter().map(|&x| x as usize).collect()
    }

    /// Numbers of eigenvalues below each shift, and there `G = (log |det T|)'` and
    /// `H = -(log |det T|)''`: with `p(s) = prod (s - l_j)`, `G = p'/p = sum 1 / (s - l_j)` and
    /// `H = sum 1 / (s - l_j)²`.
    fn laguerre(&self, shifts: &[f64]) -> (Vec<usize>, Vec<f64>, Vec<f64>) {
        let w = shifts.len();
        let smax = shifts.iter().fold(0.0f64, |a, s| a.max(s.abs()));
        let pivmin = self.pivmin(smax);
        let guard = |d: f64| if d.abs() < pivmin { -pivmin } else { d };
        let (ka, ma) = (self.ka[0], self.ma[0]);
        // Pivot d and its derivatives d', d'' along the recurrence, for every shift.
        let mut d: Vec<f64> = shifts.iter().map(|&s| guard(ka - s * ma)).collect();
        let mut d1 = vec![-ma; w];
        let mut d2 = vec![0.0; w];
        let mut g = vec![0.0; w];
        let mut h = vec![0.0; w];
        let mut negative: Vec<f64> = d.iter().map(|&x| f64::from(x < 0.0)).collect();
        for i in 1..self.len() {
            let (ka, ma, kb, mb) = (self.ka[i], self.ma[i], self.kb[i - 1], self.mb[i - 1]);
            let (d, d1, d2, g, h, negative) = (
                &mut d[..w],
                &mut d1[..w],
                &mut d2[..w],
                &mut g[..w],
                &mut h[..w],
                &mut negative[..w],
            );
            for l in 0..w {
                // d_i = a - e² q with a = ka - s ma, e = kb - s mb, q = 1 / d_i-1; with
                // u = d_i-1' q, v = d_i-1'' q and r = e² q:
                // d_i' = -ma + 2 mb e q + r u, d_i'' = -2 mb² q - 4 mb e q u + r v - 2 r u².
                let s = shifts[l];
                let q = 1.0 / d[l];
                let e = kb - s * mb;
                let (u, v, r, c) = (d1[l] * q, d2[l] * q, e * e * q, mb * e * q);
                g[l] += u;
                h[l] += u * u - v;
                let next = guard(ka - s * ma - r);
                d1[l] = 2.0 * c + r * u - ma;
                d2[l] = -2.0 * mb * mb * q - 4.0 * c * u + r * v - 2.0 * r * u * u;
                negative[l] += f64::from(next < 0.0);
                d[l] = next;
            }
        }
        for l in 0..w {
            let (u, v) = (d1[l] / d[l], d2[l] / d[l]);
            g[l] += u;
            h[l] += u * u - v;
        }
        (negative.iter().map(|&x| x as usize).collect(), g, h)
    }

    /// The lowest `wanted` eigenvalues, ascending, and an upper bound of all.
    fn eigenvalues(&self, wanted: usize) -> Result<(Vec<f64>, f64), ModalError> {
        let n = self.len();
        let wanted = wanted.min(n);
        if wanted == 0 {
            return Ok((Vec::new(), 0.0));
        }
        // Bounds: the largest diagonal ratio, raised until it counts all eigenvalues; a
        // negative lower bound lowered until it counts none.
        let mut hi = (0..n).map(|i| self.ka[i] / self.ma[i]).fold(1.0, f64::max);
        let mut rounds = 0;
        while self.counts(&[hi])[0] < n {
            hi *= 4.0;
            rounds += 1;
            if rounds > MAX_ROUNDS || !hi.is_finite() {
                return Err(no_convergence());
            }
        }
        let floor = FLOOR * hi;
        let mut lo = -floor;
        while self.counts(&[lo])[0] > 0 {
            lo *= 16.0;
            rounds += 1;
            if rounds > MAX_ROUNDS || !lo.is_finite() {
                return Err(no_convergence());
            }
        }
        let absolute = f64::EPSILON * floor;
        let below_floor = self.counts(&[floor])[0];
        let mut todo = vec![
            Bracket {
                lo,
                hi: floor,
                below_lo: 0,
                below_hi: below_floor,
            },
            Bracket {
                lo: floor,
                hi,
                below_lo: below_floor,
                below_hi: n,
            },
        ];
        // Isolation, breadth first so that each level's counts run together.
        let mut isolated = Vec::with_capacity(wanted);
        let mut rounds = 0;
        loop {
            let mut next = Vec::with_capacity(2 * todo.len());
            for b in todo {
                if b.below_hi == b.below_lo || b.below_lo >= wanted {
                    continue;
                }
                if b.below_hi == b.below_lo + 1 {
                    isolated.push(b);
                } else if b.hi - b.lo <= 4.0 * f64::EPSILON * b.lo.abs().max(b.hi.abs()) + absolute
                {
                    // A multiple eigenvalue within one block.
                    return Err(no_convergence());
                } else {
                    next.push(b);
                }
            }
            if next.is_empty() {
                break;
            }
            rounds += 1;
            if rounds > MAX_ROUNDS {
                return Err(no_convergence());
            }
            let mids: Vec<f64> = next.iter().map(|b| split(b.lo, b.hi)).collect();
            let counts = self.counts(&mids);
            todo = Vec::with_capacity(2 * next.len());
            for ((b, &mid), &c) in next.iter().zip(&mids).zip(&counts) {
                let c = c.clamp(b.below_lo, b.below_hi);
                todo.push(Bracket {
                    hi: mid,
                    below_hi: c,
                    ..*b
                });
                todo.push(Bracket {
                    lo: mid,
                    below_lo: c,
                    ..*b
                });
            }
        }
        isolated.sort_by_key(|b| b.below_lo);
        Ok((self.refine(isolated, absolute, floor)?, hi))
    }

    /// Laguerre iteration inside each isolating interval, towards its eigenvalue: for a
    /// polynomial with real roots the step in the direction of the count never passes the
    /// next root and converges cubically. A step leaving the interval is replaced by a split.
    /// Since the exact iteration is monotone, a count that reverses the direction after a
    /// small step means the iterate sits in the round-off of `det T`: it is accepted, and so
    /// is any reversal in an interval below `floor` (a rigid-body mode, whose round-off is
    /// about `eps w²_max`, large relative to the eigenvalue).
    fn refine(
        &self,
        mut brackets: Vec<Bracket>,
        absolute: f64,
        floor: f64,
    ) -> Result<Vec<f64>, ModalError> {
        let degree = self.len() as f64;
        let mut values = vec![f64::NAN; brackets.len()];
        let mut shift: Vec<f64> = brackets.iter().map(|b| split(b.lo, b.hi)).collect();
        // Direction and size of the last Laguerre step (none after a split).
        let mut last: Vec<Option<(bool, f64)>> = vec![None; brackets.len()];
        let mut active: Vec<usize> = (0..brackets.len()).collect();
        let mut rounds = 0;
        while !active.is_empty() {
            rounds += 1;
            if rounds > MAX_ROUNDS {
                return Err(no_convergence());
            }
            let shifts: Vec<f64> = active.iter().map(|&k| shift[k]).collect();
            let (counts, g, h) = self.laguerre(&shifts);
            let mut still = Vec::with_capacity(active.len());
            for (l, &k) in active.iter().enumerate() {
                let b = &mut brackets[k];
                let s = shift[k];
                let up = counts[l] <= b.below_lo;
                if up {
                    b.lo = s;
                } else {
                    b.hi = s;
                }
                if let Some((was_up, size)) = last[k]
                    && was_up != up
                    && (size <= STALL * s.abs() || b.hi <= floor)
                {
                    values[k] = s;
                    continue;
                }
                let root = ((degree - 1.0) * (degree * h[l] - g[l] * g[l]))
                    .max(0.0)
                    .sqrt();
                let step = -degree / if up { g[l] - root } else { g[l] + root };
                let candidate = s + step;
                if candidate.is_finite() && candidate >= b.lo && candidate <= b.hi {
                    if step.abs() <= LAGUERRE_TOLERANCE * candidate.abs() + absolute {
                        values[k] = candidate;
                        continue;
                    }
                    shift[k] = candidate;
                    last[k] = Some((up, step.abs()));
                } else {
                    shift[k] = split(b.lo, b.hi);
                    last[k] = None;
                }
                if b.hi - b.lo <= 2.0 * f64::EPSILON * b.lo.abs().max(b.hi.abs()) + absolute {
                    values[k] = 0.5 * (b.lo + b.hi);
                    continue;
                }
                still.push(k);
            }
            active = still;
        }
        Ok(values)
    }

    /// M-orthonormal eigenvectors at the (ascending) eigenvalues, all below `largest`.
    fn vectors(&self, values: &[f64], largest: f64) -> Result<Vec<Vec<f64>>, ModalError> {
        let mut vectors: Vec<Vec<f64>> = Vec::with_capacity(values.len());
        for chunk in values.chunks(LANES) {
            self.twisted(chunk, &mut vectors)?;
        }
        // Clusters: runs of close neighbours.
        let mut start = 0;
        for j in 1..=values.len() {
            let close = j < values.len()
                && values[j] - values[j - 1]
                    <= (CLUSTER * values[j].abs().max(values[j - 1].abs()))
                        .max(CLUSTER_ABSOLUTE * largest);
            if !close {
                if j - start > 1 {
                    self.orthogonalize(&mut vectors[start..j])?;
                }
                start = j;
            }
        }
        Ok(vectors)
    }

    /// M-normalized vectors from the twisted factorizations of `T(l)` at each of `values`,
    /// appended to `out`. The recurrences run over all values together, as in `counts`.
    fn twisted(&self, values: &[f64], out: &mut Vec<Vec<f64>>) -> Result<(), ModalError> {
        let (n, w) = (self.len(), values.len());
        let smax = values.iter().fold(0.0f64, |a, s| a.max(s.abs()));
        let pivmin = self.pivmin(smax);
        let guard = |d: f64| if d.abs() < pivmin { -pivmin } else { d };
        // Top-down LDLᵀ: lower[i w + l] = t_i,i+1 / d+_i; bottom-up UDUᵀ:
        // upper[i w + l] = t_i,i+1 / d-_i+1. Row i of each holds all values.
        let mut lower = vec![0.0; n.saturating_sub(1) * w];
        let mut upper = vec![0.0; n.saturating_sub(1) * w];
        let mut d: Vec<f64> = values
            .iter()
            .map(|&l| guard(self.ka[0] - l * self.ma[0]))
            .collect();
        for i in 1..n {
            let (ka, ma, kb, mb) = (self.ka[i], self.ma[i], self.kb[i - 1], self.mb[i - 1]);
            let row = &mut lower[(i - 1) * w..i * w];
            for ((d, x), &l) in d.iter_mut().zip(row).zip(values) {
                let e = kb - l * mb;
                let ratio = e / *d;
                *x = ratio;
                *d = guard(ka - l * ma - e * ratio);
            }
        }
        // gamma_r = d-_r - t_r-1,r² / d+_r-1: the twist index minimizes |gamma_r|.
        let (ka, ma) = (self.ka[n - 1], self.ma[n - 1]);
        let mut d: Vec<f64> = values.iter().map(|&l| guard(ka - l * ma)).collect();
        let mut best = vec![f64::INFINITY; w];
        let mut twist = vec![0.0; w];
        let gamma = |i: usize, d: &[f64], best: &mut [f64], twist: &mut [f64]| {
            for l in 0..w {
                let g = if i > 0 {
                    d[l] - (self.kb[i - 1] - values[l] * self.mb[i - 1]) * lower[(i - 1) * w + l]
                } else {
                    d[l]
                };
                if g.abs() < best[l] {
                    best[l] = g.abs();
                    twist[l] = i as f64;
                }
            }
        };
        gamma(n - 1, &d, &mut best, &mut twist);
        for i in (0..n - 1).rev() {
            let (ka, ma, kb, mb) = (self.ka[i], self.ma[i], self.kb[i], self.mb[i]);
            let row = &mut upper[i * w..(i + 1) * w];
            for ((d, x), &l) in d.iter_mut().zip(row.iter_mut()).zip(values) {
                let e = kb - l * mb;
                let ratio = e / *d;
                *x = ratio;
                *d = guard(ka - l * ma - e * ratio);
            }
            gamma(i, &d, &mut best, &mut twist);
        }
        // T z = gamma_r e_r: z_r = 1, z_i = -lower_i z_i+1 above r, z_i+1 = -upper_i z_i below.
        let mut z = vec![0.0; n * w];
        for l in 0..w {
            z[twist[l] as usize * w + l] = 1.0;
        }
        for i in (0..n - 1).rev() {
            let (head, tail) = z.split_at_mut((i + 1) * w);
            let (row, next) = (&mut head[i * w..], &tail[..w]);
            let ratios = &lower[i * w..(i + 1) * w];
            for l in 0..w {
                if (i as f64) < twist[l] {
                    row[l] = -ratios[l] * next[l];
                }
            }
        }
        for i in 0..n - 1 {
            let (head, tail) = z.split_at_mut((i + 1) * w);
            let (row, next) = (&head[i * w..], &mut tail[..w]);
            let ratios = &upper[i * w..(i + 1) * w];
            for l in 0..w {
                if (i as f64) >= twist[l] {
                    next[l] = -ratios[l] * row[l];
                }
            }
        }
        // M-norms, all values together.
        let mut norm = vec![0.0; w];
        for i in 0..n {
            let row = &z[i * w..(i + 1) * w];
            for (s, &x) in norm.iter_mut().zip(row) {
                *s += self.ma[i] * x * x;
            }
            if i + 1 < n {
                let next = &z[(i + 1) * w..(i + 2) * w];
                for ((s, &x), &y) in norm.iter_mut().zip(row).zip(next) {
                    *s += 2.0 * self.mb[i] * x * y;
                }
            }
        }
        for l in 0..w {
            let scale = 1.0 / norm[l].sqrt();
            if !(scale.is_finite() && scale > 0.0) {
                return Err(no_convergence());
            }
            out.push((0..n).map(|i| z[i * w + l] * scale).collect());
        }
        Ok(())
    }

    /// Modified Gram-Schmidt in the M inner product, twice.
    fn orthogonalize(&self, vectors: &mut [Vec<f64>]) -> Result<(), ModalError> {
        for j in 1..vectors.len() {
            let (done, rest) = vectors.split_at_mut(j);
            let z = &mut rest[0];
            for _ in 0..2 {
                for q in done.iter() {
                    let c = self.m_dot(q, z);
                    z.iter_mut().zip(q).for_each(|(x, y)| *x -= c * y);
                }
                let norm = self.m_dot(z, z).sqrt();
                // A vector that lost more than half its digits to its cluster is not trusted.
                if norm.is_nan() || norm <= 1e-8 {
                    return Err(no_convergence());
                }
                z.iter_mut().for_each(|x| *x /= norm);
            }
        }
        Ok(())
    }

    /// `x^T M y`.
    fn m_dot(&self, x: &[f64], y: &[f64]) -> f64 {
        let n = self.len();
        let mut sum = 0.0;
        for i in 0..n {
            sum += x[i] * self.ma[i] * y[i];
        }
        for i in 0..n - 1 {
            sum += self.mb[i] * (x[i] * y[i + 1] + x[i + 1] * y[i]);
        }
        sum
    }
}
