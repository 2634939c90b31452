//! Small dense kernels on column-major `d x d` buffers, for the time loop: they work in place on
//! preallocated storage, so a time step never allocates.

/// `out = a x` for a column-major `rows x cols` matrix: up to 32 rows in one block
/// accumulated in registers over all columns (taller matrices in blocks of 16, then 8, 4, 1
/// rows; the matrices are small, so loads and loop overhead, not arithmetic, set the cost).
#[inline(always)]
pub(crate) fn matvec(a: &[f64], rows: usize, cols: usize, x: &[f64], out: &mut [f64]) {
    blocked::<false>(a, rows, cols, x, out);
}

/// `out -= a x`, column by column (`out_i - a_i0 x_0 - a_i1 x_1 - ...` in that order, the
/// rounding of the plain loop over the columns), blocked as [`matvec`].
#[inline(always)]
pub(crate) fn matvec_sub(a: &[f64], rows: usize, cols: usize, x: &[f64], out: &mut [f64]) {
    blocked::<true>(a, rows, cols, x, out);
}

/// [`matvec`] (`SUBTRACT` false: the accumulators start at zero) or [`matvec_sub`] (they
/// start at `out`).
#[inline(always)]
fn blocked<const SUBTRACT: bool>(a: &[f64], rows: usize, cols: usize, x: &[f64], out: &mut [f64]) {
    let a = &a[..rows * cols];
    let x = &x[..cols];
    let out = &mut out[..rows];
    // One pass over the columns for the step's matrices (one instance per row count: each
    // row's sum runs over the columns in the same order whatever the block).
    macro_rules! whole {
        ($($b:literal)*) => {
            match rows {
                $($b => return row_block::<$b, SUBTRACT>(a, rows, 0, x, out),)*
                _ => {}
            }
        };
    }
    whole!(4 8 12 16 20 24 28 32);
    let mut i = 0;
    while i + 16 <= rows {
        row_block::<16, SUBTRACT>(a, rows, i, x, &mut out[i..i + 16]);
        i += 16;
    }
    if i + 8 <= rows {
        row_block::<8, SUBTRACT>(a, rows, i, x, &mut out[i..i + 8]);
        i += 8;
    }
    if i + 4 <= rows {
        row_block::<4, SUBTRACT>(a, rows, i, x, &mut out[i..i + 4]);
        i += 4;
    }
    // The last rows in one block too (independent sums, not one chain after the other).
    match rows - i {
        3 => row_block::<3, SUBTRACT>(a, rows, i, x, &mut out[i..]),
        2 => row_block::<2, SUBTRACT>(a, rows, i, x, &mut out[i..]),
        1 => row_block::<1, SUBTRACT>(a, rows, i, x, &mut out[i..]),
        _ => {}
    }
}

/// Rows `i..i + B` of `a x` into `out` (or subtracted from it).
#[inline(always)]
fn row_block<const B: usize, const SUBTRACT: bool>(
    a: &[f64],
    rows: usize,
    i: usize,
    x: &[f64],
    out: &mut [f64],
) {
    let out: &mut [f64; B] = out.try_into().expect("a block of rows");
    let mut acc = if SUBTRACT { *out } else { [0.0f64; B] };
    for (col, &xj) in a.chunks_exact(rows).zip(x) {
        let c: &[f64; B] = col[i..i + B].try_into().expect("a block of rows");
        for k in 0..B {
            if SUBTRACT {
                acc[k] -= c[k] * xj;
            } else {
                acc[k] += c[k] * xj;
            }
        }
    }
    *out = acc;
}

/// `out = a^T x` for a column-major `rows x cols` matrix.
#[inline]
pub(crate) fn matvec_t(a: &[f64], rows: usize, cols: usize, x: &[f64], out: &mut [f64]) {
    for (j, o) in out[..cols].iter_mut().enumerate() {
        *o = dot(&a[j * rows..(j + 1) * rows], &x[..rows]);
    }
}

/// Dot product (four partial sums, so that it vectorizes).
#[inline(always)]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            s[k] += x[k] * y[k];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}

/// Whether every value is finite: `0 x` is NaN exactly for NaN and the infinities, a zero
/// otherwise (four partial sums, so that it vectorizes).
#[inline]
pub(crate) fn all_finite(x: &[f64]) -> bool {
    let mut s = [0.0f64; 4];
    let chunks = x.chunks_exact(4);
    let tail: f64 = chunks.remainder().iter().map(|v| 0.0 * v).sum();
    for c in chunks {
        for k in 0..4 {
            s[k] += 0.0 * c[k];
        }
    }
    (s[0] + s[1]) + (s[2] + s[3]) + tail == 0.0
}

/// `sum_i w_i |x_i - y_i|` (four partial sums, so that it vectorizes).
#[inline(always)]
pub(crate) fn weighted_distance(w: &[f64], x: &[f64], y: &[f64]) -> f64 {
    let n = w.len().min(x.len()).min(y.len());
    let (w, x, y) = (&w[..n], &x[..n], &y[..n]);
    let mut s = [0.0f64; 4];
    let (cw, cx, cy) = (w.chunks_exact(4), x.chunks_exact(4), y.chunks_exact(4));
    let tail: f64 = (cw
        .remainder()
        .iter()
        .zip(cx.remainder())
        .zip(cy.remainder()))
    .map(|((w, x), y)| w * (x - y).abs())
    .sum();
    for ((w, x), y) in cw.zip(cx).zip(cy) {
        for k in 0..4 {
            s[k] += w[k] * (x[k] - y[k]).abs();
        }
    }
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}

/// `max_i a_i s_i` of non-negative values (zero for empty slices; four partial maxima, so
/// that it vectorizes).
#[inline(always)]
pub(crate) fn scaled_max(a: &[f64], s: &[f64]) -> f64 {
    let n = a.len().min(s.len());
    let (a, s) = (&a[..n], &s[..n]);
    let mut m = [0.0f64; 4];
    let (ca, cs) = (a.chunks_exact(4), s.chunks_exact(4));
    let tail = (ca.remainder().iter().zip(cs.remainder())).fold(0.0f64, |m, (a, s)| {
        let v = a * s;
        if v > m { v } else { m }
    });
    for (a, s) in ca.zip(cs) {
        for k in 0..4 {
            let v = a[k] * s[k];
            m[k] = if v > m[k] { v } else { m[k] };
        }
    }
    m.into_iter().fold(tail, |m, v| if v > m { v } else { m })
}

/// Lower Cholesky factor `L` (`a = L L^T`) in place, in the lower triangle of the
/// column-major `d x d` buffer `a` (the strict upper triangle is left as it was). Returns the
/// failing pivot index when `a` is not positive definite.
///
/// Left-looking, two earlier columns per pass over the column being formed: the matrices are
/// small (the retained modes, at every crossing inside a step), so the cost is the loops'
/// overhead and halving the number of passes matters more than blocking.
#[inline(always)]
pub(crate) fn cholesky_in_place(a: &mut [f64], d: usize) -> Result<(), usize> {
    let a = &mut a[..d * d];
    for j in 0..d {
        let (done, rest) = a.split_at_mut(j * d);
        let cj = &mut rest[j..d];
        let mut pairs = done.chunks_exact(2 * d);
        for pair in &mut pairs {
            let (c0, c1) = pair.split_at(d);
            let (c0, c1) = (&c0[j..], &c1[j..]);
            let (f0, f1) = (c0[0], c1[0]);
            for ((x, u), v) in cj.iter_mut().zip(c0).zip(c1) {
                *x -= u * f0 + v * f1;
            }
        }
        if let Some(c0) = pairs.remainder().get(j..d) {
            let f0 = c0[0];
            for (x, u) in cj.iter_mut().zip(c0) {
                *x -= u * f0;
            }
        }
        let pivot = cj[0];
        if !(pivot > 0.0 && pivot.is_finite()) {
            return Err(j);
        }
        let l = pivot.sqrt();
        cj[0] = l;
        let scale = 1.0 / l;
        cj[1..].iter_mut().for_each(|x| *x *= scale);
    }
    Ok(())
}

/// Solves `L y = b` in place (`x` holds `b` on entry) with the factor of
/// [`cholesky_in_place`]: [`forward_substitute_rows`] with one right-hand side.
pub(crate) fn forward_substitute(l: &[f64], d: usize, x: &mut [f64]) {
    forward_substitute_rows::<1>(l, d, x[..d].as_chunks_mut::<1>().0);
}

/// Solves `L Y = B` in place for `P` right-hand sides stored as rows (`y[i]` holds row `i`
/// of `B` on entry): column-oriented elimination, two columns of `L` per pass, the `P`
/// right-hand sides updated together (each gets the numbers it would get alone).
#[inline(always)]
pub(crate) fn forward_substitute_rows<const P: usize>(l: &[f64], d: usize, y: &mut [[f64; P]]) {
    let y = &mut y[..d];
    let mut j = 0;
    while j + 2 <= d {
        let (c0, c1) = (&l[j * d..(j + 1) * d], &l[(j + 1) * d..(j + 2) * d]);
        let (head, tail) = y.split_at_mut(j + 2);
        let y0 = head[j].map(|v| v / c0[j]);
        let mut y1 = head[j + 1];
        for k in 0..P {
            y1[k] = (y1[k] - c0[j + 1] * y0[k]) / c1[j + 1];
        }
        head[j] = y0;
        head[j + 1] = y1;
        for ((yi, &u), &v) in tail.iter_mut().zip(&c0[j + 2..]).zip(&c1[j + 2..]) {
            for k in 0..P {
                yi[k] -= u * y0[k] + v * y1[k];
            }
        }
        j += 2;
    }
    if j < d {
        let c = l[j + j * d];
        y[j] = y[j].map(|v| v / c);
    }
}

/// Solves `L^T x = y` in place (`x` holds `y` on entry): row `i` of `L^T` is column `i` of `L`.
pub(crate) fn back_substitute(l: &[f64], d: usize, x: &mut [f64]) {
    let x = &mut x[..d];
    for i in (0..d).rev() {
        let col = &l[i * d..(i + 1) * d];
        x[i] = (x[i] - dot(&col[i + 1..], &x[i + 1..])) / col[i];
    }
}

/// `a^-1` from the Cholesky factor `l` of `a`; `work` holds at least `d*d` values.
#[inline(always)]
pub(crate) fn inverse_from_factor(l: &[f64], d: usize, inv: &mut [f64], work: &mut [f64]) {
    let x = &mut work[..d * d];
    let inv = &mut inv[..d * d];
    // X = L^-1 (lower triangular), column by column.
    x.iter_mut().for_each(|v| *v = 0.0);
    for (c, xc) in x.chunks_exact_mut(d).enumerate() {
        xc[c] = 1.0;
        forward_substitute(l, d, xc);
    }
    // a^-1 = X^T X: entry (i, j), i >= j, is the dot of columns i and j of X over rows >= i.
    for j in 0..d {
        for i in j..d {
            let v = dot(&x[i * d + i..(i + 1) * d], &x[j * d + i..(j + 1) * d]);
            inv[i + j * d] = v;
            inv[j + i * d] = v;
        }
    }
}

/// Inverse of a symmetric positive definite matrix by Cholesky: `a` is overwritten by its
/// factor, `inv` receives `a^-1`, `work` holds at least `d*d` values. Returns the failing pivot
/// index when `a` is not positive definite.
pub(crate) fn spd_inverse(
    a: &mut [f64],
    d: usize,
    inv: &mut [f64],
    work: &mut [f64],
) -> Result<(), usize> {
    cholesky_in_place(a, d)?;
    inverse_from_factor(a, d, inv, work);
    Ok(())
}

/// Solves `a x = b` in place (`b` becomes `x`) by Gaussian elimination with partial pivoting;
/// `a` (column-major `p x p`) is destroyed. Returns false for a singular matrix.
pub(crate) fn solve_in_place(a: &mut [f64], p: usize, b: &mut [f64]) -> bool {
    for col in 0..p {
        let (mut piv, mut best) = (col, a[col + col * p].abs());
        for r in col + 1..p {
            if a[r + col * p].abs() > best {
                piv = r;
                best = a[r + col * p].abs();
            }
        }
        if best == 0.0 || !best.is_finite() {
            return false;
        }
        if piv != col {
            for c in 0..p {
                a.swap(col + c * p, piv + c * p);
            }
            b.swap(col, piv);
        }
        let d = a[col + col * p];
        for r in col + 1..p {
            let f = a[r + col * p] / d;
            if f != 0.0 {
                for c in col..p {
                    a[r + c * p] -= f * a[col + c * p];
                }
                b[r] -= f * b[col];
            }
        }
    }
    for r in (0..p).rev() {
        let mut s = b[r];
        for c in r + 1..p {
            s -= a[r + c * p] * b[c];
        }
        b[r] = s / a[r + r * p];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_finite_finds_nan_and_infinities_anywhere() {
        // Huge finite values (whose squares overflow) are finite.
        let mut x = vec![1.0, -2.5, 1e300, -1e308, 0.0, 3.0, 7.0];
        assert!(all_finite(&x));
        for i in 0..x.len() {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let keep = x[i];
                x[i] = bad;
                assert!(!all_finite(&x), "{bad} at {i}");
                x[i] = keep;
            }
        }
        assert!(all_finite(&[]));
    }

    #[test]
    fn inverse_and_solve_match_a_known_system() {
        // a = [[4, 1, 0], [1, 3, 1], [0, 1, 2]]
        let a0 = [4.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 2.0];
        let mut a = a0;
        let mut inv = [0.0; 9];
        spd_inverse(&mut a, 3, &mut inv, &mut [0.0; 9]).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let s: f64 = (0..3).map(|k| a0[i + k * 3] * inv[k + j * 3]).sum();
                assert!((s - if i == j { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
        let mut a = a0;
        let mut b = [1.0, 2.0, 3.0];
        assert!(solve_in_place(&mut a, 3, &mut b));
        let mut check = [0.0; 3];
        matvec(&a0, 3, 3, &b, &mut check);
        for (c, e) in check.iter().zip([1.0, 2.0, 3.0]) {
            assert!((c - e).abs() < 1e-14);
        }
        let mut bad = [1.0, 2.0, 2.0, 1.0];
        assert_eq!(
            spd_inverse(&mut bad, 2, &mut [0.0; 4], &mut [0.0; 4]),
            Err(1)
        );
        // The factor solves the system as well.
        let mut l = a0;
        cholesky_in_place(&mut l, 3).unwrap();
        let mut x = [1.0, 2.0, 3.0];
        forward_substitute(&l, 3, &mut x);
        back_substitute(&l, 3, &mut x);
        matvec(&a0, 3, 3, &x, &mut check);
        for (c, e) in check.iter().zip([1.0, 2.0, 3.0]) {
            assert!((c - e).abs() < 1e-14);
        }
    }

    /// The paired loops of the factor and the substitutions, at odd and even sizes: a
    /// tridiagonal SPD matrix (2 on the diagonal, -1 beside it, plus 1e-3 I) is factored, the
    /// factor's product is the matrix, and the solve of `a x = a x_known` returns `x_known`
    /// within the condition number (< 4/1e-3) times the rounding.
    #[test]
    fn factor_and_substitutions_at_odd_and_even_sizes() {
        for d in [1usize, 2, 5, 22, 23] {
            let mut a = vec![0.0; d * d];
            for i in 0..d {
                a[i + i * d] = 2.001;
                if i + 1 < d {
                    a[i + 1 + i * d] = -1.0;
                    a[i + (i + 1) * d] = -1.0;
                }
            }
            let mut l = a.clone();
            cholesky_in_place(&mut l, d).unwrap();
            for i in 0..d {
                for j in 0..=i {
                    let s: f64 = (0..=j).map(|k| l[i + k * d] * l[j + k * d]).sum();
                    assert!((s - a[i + j * d]).abs() < 1e-14, "d {d} ({i}, {j})");
                }
            }
            let known: Vec<f64> = (0..d).map(|i| (i as f64 * 0.7).sin() + 0.3).collect();
            let mut x = vec![0.0; d];
            matvec(&a, d, d, &known, &mut x);
            forward_substitute(&l, d, &mut x);
            back_substitute(&l, d, &mut x);
            for (xi, ki) in x.iter().zip(&known) {
                assert!(
                    (xi - ki).abs() < 4e3 * 1e-15 * d as f64,
                    "d {d}: {xi} vs {ki}"
                );
            }
        }
    }
}
