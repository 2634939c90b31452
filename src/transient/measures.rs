//! The smooth forces' equation of one step, `w + E g(w) = w0`, solved by Newton in the space
//! of the `p` measures (a handful: clutch frictions, constant drags, road loads).
//!
//! The solver runs at every step, with one evaluation of the forces in steady drive and in a
//! decaying surge (a last Newton step is accepted without evaluating again when the forces'
//! curvature bounds keep its residual within the tolerance), two or three around crossings:
//! its cost is loop overhead and the latency of its divisions, not arithmetic. It is therefore written for a size known at compile time (`P` = `p` up to 8,
//! inlined into the step; the next power of two above that, padded with zero forces, out of
//! line), so that the small loops unroll and the matrices live on the stack.

use super::basis::Smooth;

/// Largest number of smooth forces a step can carry.
pub(crate) const MAX_SMOOTH: usize = 64;

/// The compile-time size that serves `p` smooth forces: `p` itself up to 8, then the next
/// power of two (padded with zero forces), at most [`MAX_SMOOTH`].
pub(crate) fn fixed_size(p: usize) -> usize {
    match p {
        0..=8 => p,
        9..=16 => 16,
        17..=32 => 32,
        _ => MAX_SMOOTH,
    }
}

/// A force that is zero at every rate: the padding of the fixed-size solver.
const ZERO: Smooth = Smooth::Drag {
    amplitude: 0.0,
    smoothing: 0.0,
};

/// The equation of a step: `E = h/2 B^T S^-1 B` (column-major `p x p`, positive
/// semi-definite), the laws `g`, and the rates `w0` of the step without its smooth forces.
pub(crate) struct Equation<'a> {
    pub e: &'a [f64],
    pub laws: &'a [Smooth],
    pub w0: &'a [f64],
}

/// Where the iteration starts and what it returns: on entry `g` holds the forces of the
/// last step (the start is `w0 - E g`) and `predictor` either nothing or the last step's
/// solution and slopes `[w; g']` (the start is then the solution of the equation with the
/// forces linearized there); on return `w`, `g`, `gd` hold the solution, its forces and their
/// slopes.
pub(crate) struct Unknowns<'a> {
    pub predictor: &'a [f64],
    pub w: &'a mut [f64],
    pub g: &'a mut [f64],
    pub gd: &'a mut [f64],
}

/// Solves the equation to `1e-13` of the rates' scale (accepting `1e-9` when Newton stalls
/// at rounding level); false when it does not get there. The returned forces are the laws'
/// at the returned rates, or their linearization when the last step was accepted by its
/// remainder bound (the equation holds with the exact laws to the tolerance).
#[inline(always)]
pub(crate) fn solve(eq: &Equation, x: Unknowns) -> bool {
    match fixed_size(eq.laws.len()) {
        0 => true,
        1 => fixed::<1>(eq, x),
        2 => fixed::<2>(eq, x),
        3 => fixed::<3>(eq, x),
        4 => fixed::<4>(eq, x),
        5 => fixed::<5>(eq, x),
        6 => fixed::<6>(eq, x),
        7 => fixed::<7>(eq, x),
        8 => fixed::<8>(eq, x),
        16 => padded::<16>(eq, x),
        32 => padded::<32>(eq, x),
        _ => padded::<MAX_SMOOTH>(eq, x),
    }
}

/// The padded sizes, kept out of line (their arrays would enlarge the stack frame of every
/// step).
#[inline(never)]
fn padded<const P: usize>(eq: &Equation, x: Unknowns) -> bool {
    fixed::<P>(eq, x)
}

/// The solver for `p <= P` measures (rows and columns beyond `p` are zero forces).
#[inline(always)]
fn fixed<const P: usize>(eq: &Equation, x: Unknowns) -> bool {
    let p = eq.laws.len();
    debug_assert!(p <= P);
    let mut e = [[0.0; P]; P];
    for (col, src) in e.iter_mut().zip(eq.e.chunks_exact(p)) {
        col[..p].copy_from_slice(src);
    }
    let mut laws = [ZERO; P];
    laws[..p].copy_from_slice(eq.laws);
    let mut w0 = [0.0; P];
    w0[..p].copy_from_slice(eq.w0);
    let mut g = [0.0; P];
    g[..p].copy_from_slice(&x.g[..p]);
    let mut gd = [0.0; P];
    let mut res = [0.0; P];
    // Start: w0 - E g_last, or the linearized solution about the last step's.
    let mut w = w0;
    for (col, gc) in e.iter().zip(&g) {
        for (wr, ec) in w.iter_mut().zip(col) {
            *wr -= ec * gc;
        }
    }
    if x.predictor.len() == 2 * p {
        let (last, slopes) = x.predictor.split_at(p);
        let mut start = [0.0; P];
        start[..p].copy_from_slice(last);
        gd[..p].copy_from_slice(slopes);
        for ((r, s), wr) in res.iter_mut().zip(&start).zip(&w) {
            *r = s - wr;
        }
        if let Some(delta) = direction(&e, &gd, &res) {
            for ((wr, s), dr) in w.iter_mut().zip(&start).zip(&delta) {
                *wr = s + dr;
            }
        }
    }
    let scale = w0.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let mut norm = residual(&e, &laws, &w, &w0, &mut g, &mut gd, &mut res);
    let mut converged = false;
    for _ in 0..60 {
        if norm <= 1e-13 * scale {
            converged = true;
            break;
        }
        let Some(delta) = direction(&e, &gd, &res) else {
            break;
        };
        if linearization_bound(&e, &laws, &w, &delta).is_some_and(|b| b <= 1e-13 * scale) {
            // The Newton step solves the equation with the forces linearized at w; their
            // remainder at w + delta leaves a residual of at most the bound: accept it with
            // the linearized forces (the slopes stay those at w).
            for j in 0..P {
                w[j] += delta[j];
                g[j] += gd[j] * delta[j];
            }
            converged = true;
            break;
        }
        // Halve the step until the residual decreases (at most 30 times).
        let mut lambda = 1.0;
        for trial in 0.. {
            let mut trial_w = w;
            for (t, dr) in trial_w.iter_mut().zip(&delta) {
                *t += lambda * dr;
            }
            let new_norm = residual(&e, &laws, &trial_w, &w0, &mut g, &mut gd, &mut res);
            if new_norm < norm || trial >= 30 {
                w = trial_w;
                norm = new_norm;
                break;
            }
            lambda *= 0.5;
        }
    }
    x.w[..p].copy_from_slice(&w[..p]);
    x.g[..p].copy_from_slice(&g[..p]);
    x.gd[..p].copy_from_slice(&gd[..p]);
    converged || norm <= 1e-9 * scale
}

/// A bound on the residual `w + delta - w0 + E g(w + delta)` when `delta` solves the equation
/// with the forces linearized at `w`: row `i` is at most `sum_j |E_ij| M_j delta_j² / 2` with
/// `M_j` the bound on force `j`'s curvature between `w_j` and `w_j + delta_j`. None when it is
/// not finite.
#[inline(always)]
fn linearization_bound<const P: usize>(
    e: &[[f64; P]; P],
    laws: &[Smooth; P],
    w: &[f64; P],
    delta: &[f64; P],
) -> Option<f64> {
    let mut rows = [0.0; P];
    for (j, col) in e.iter().enumerate() {
        let remainder = 0.5 * laws[j].curvature_bound(w[j], w[j] + delta[j]) * delta[j] * delta[j];
        for (r, ec) in rows.iter_mut().zip(col) {
            *r += ec.abs() * remainder;
        }
    }
    let bound = rows.iter().fold(0.0f64, |m, &r| m.max(r));
    bound.is_finite().then_some(bound)
}

/// Forces and slopes at `w` into `g`, `gd`; the residual `w - w0 + E g` into `res`; returns
/// its largest magnitude.
#[inline(always)]
fn residual<const P: usize>(
    e: &[[f64; P]; P],
    laws: &[Smooth; P],
    w: &[f64; P],
    w0: &[f64; P],
    g: &mut [f64; P],
    gd: &mut [f64; P],
    res: &mut [f64; P],
) -> f64 {
    for j in 0..P {
        (g[j], gd[j]) = laws[j].eval(w[j]);
        res[j] = w[j] - w0[j];
    }
    for (col, gc) in e.iter().zip(g.iter()) {
        for (r, ec) in res.iter_mut().zip(col) {
            *r += ec * gc;
        }
    }
    res.iter().fold(0.0f64, |m, r| m.max(r.abs()))
}

/// The Newton direction: `(I + E diag(gd)) delta = -res`. E is positive semi-definite and
/// `gd >= 0`, so the matrix is a diagonal scaling of `I + diag(gd)^1/2 E diag(gd)^1/2`
/// (columns with `gd = 0` are those of the identity): elimination without pivoting is stable
/// and every pivot is at least 1. None when a pivot is not finite.
#[inline(always)]
fn direction<const P: usize>(e: &[[f64; P]; P], gd: &[f64; P], res: &[f64; P]) -> Option<[f64; P]> {
    let mut a = [[0.0; P]; P];
    for c in 0..P {
        for r in 0..P {
            a[c][r] = e[c][r] * gd[c];
        }
        a[c][c] += 1.0;
    }
    let mut b = res.map(|r| -r);
    let mut inverse_pivots = [0.0; P];
    for k in 0..P {
        let pivot = a[k][k];
        if !(pivot > 0.0 && pivot.is_finite()) {
            return None;
        }
        let inv = 1.0 / pivot;
        inverse_pivots[k] = inv;
        for r in k + 1..P {
            a[k][r] *= inv;
        }
        for c in k + 1..P {
            let f = a[c][k];
            for r in k + 1..P {
                a[c][r] -= a[k][r] * f;
            }
        }
        let f = b[k];
        for r in k + 1..P {
            b[r] -= a[k][r] * f;
        }
    }
    for k in (0..P).rev() {
        let x = b[k] * inverse_pivots[k];
        b[k] = x;
        for r in 0..k {
            b[r] -= a[k][r] * x;
        }
    }
    Some(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Newton on a 3-measure system against a fixed-point solution computed independently
    /// (bisection on each measure of a diagonal E), and the padded size against the exact.
    #[test]
    fn solves_a_diagonal_system_and_padding_changes_nothing() {
        let laws = [
            Smooth::Friction {
                amplitude: 3.0,
                sigma: 100.0,
            },
            Smooth::Drag {
                amplitude: 0.1,
                smoothing: 50.0,
            },
            Smooth::Road {
                rolling: 200.0,
                aero: 0.4,
                smoothing: 10.0,
            },
        ];
        let e = [0.02, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.01];
        let w0 = [0.3, -0.02, 25.0];
        let run = |padded: bool| {
            let (mut w, mut g, mut gd) = ([0.0; 3], [0.0; 3], [0.0; 3]);
            let eq = Equation {
                e: &e,
                laws: &laws,
                w0: &w0,
            };
            let x = Unknowns {
                predictor: &[],
                w: &mut w,
                g: &mut g,
                gd: &mut gd,
            };
            assert!(if padded {
                fixed::<16>(&eq, x)
            } else {
                solve(&eq, x)
            });
            (w, g)
        };
        let (w, g) = run(false);
        for j in 0..3 {
            // Bisection of w + e_jj g_j(w) = w0_j (monotone in w).
            let f = |v: f64| v + e[j * 4] * laws[j].eval(v).0 - w0[j];
            let (mut lo, mut hi) = (-100.0, 100.0);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if f(mid) > 0.0 { hi = mid } else { lo = mid }
            }
            assert!(
                (w[j] - lo).abs() <= 1e-12 * (1.0 + lo.abs()),
                "{j}: {} vs {lo}",
                w[j]
            );
            // The returned force is the law's at w, or its linearization accepted by the
            // remainder bound: the equation holds with the exact force to the tolerance.
            let exact = w[j] + e[j * 4] * laws[j].eval(w[j]).0 - w0[j];
            assert!(exact.abs() <= 1e-13 * 25.0, "{j}: residual {exact}");
            assert!((w[j] + e[j * 4] * g[j] - w0[j]).abs() <= 1e-13 * 25.0);
        }
        let (wp, gp) = run(true);
        for j in 0..3 {
            assert!((wp[j] - w[j]).abs() <= 1e-14 * (1.0 + w[j].abs()));
            assert!((gp[j] - g[j]).abs() <= 1e-12 * (1.0 + g[j].abs()));
        }
    }
}
