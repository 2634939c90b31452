//! Small dense kernels on column-major `d x d` buffers, for the time loop: they work in place on
//! preallocated storage, so a time step never allocates.

/// `out = a x` for a column-major `rows x cols` matrix (four columns per pass over `out`).
#[inline]
pub(crate) fn matvec(a: &[f64], rows: usize, cols: usize, x: &[f64], out: &mut [f64]) {
    let out = &mut out[..rows];
    out.iter_mut().for_each(|o| *o = 0.0);
    let a = &a[..rows * cols];
    let x = &x[..cols];
    let mut j = 0;
    while j + 4 <= cols {
        let (c0, c1, c2, c3) = (
            &a[j * rows..(j + 1) * rows],
            &a[(j + 1) * rows..(j + 2) * rows],
            &a[(j + 2) * rows..(j + 3) * rows],
            &a[(j + 3) * rows..(j + 4) * rows],
        );
        let (x0, x1, x2, x3) = (x[j], x[j + 1], x[j + 2], x[j + 3]);
        for i in 0..rows {
            out[i] += (c0[i] * x0 + c1[i] * x1) + (c2[i] * x2 + c3[i] * x3);
        }
        j += 4;
    }
    for j in j..cols {
        let xj = x[j];
        let col = &a[j * rows..(j + 1) * rows];
        for (o, &c) in out.iter_mut().zip(col) {
            *o += c * xj;
        }
    }
}

/// `out = a^T x` for a column-major `rows x cols` matrix.
#[inline]
pub(crate) fn matvec_t(a: &[f64], rows: usize, cols: usize, x: &[f64], out: &mut [f64]) {
    for (j, o) in out[..cols].iter_mut().enumerate() {
        *o = dot(&a[j * rows..(j + 1) * rows], &x[..rows]);
    }
}

/// Dot product (four partial sums, so that it vectorizes).
#[inline]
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

/// Lower Cholesky factor `L` (`a = L L^T`) in place, in the lower triangle of the
/// column-major `d x d` buffer `a` (the strict upper triangle is left as it was). Returns the
/// failing pivot index when `a` is not positive definite.
///
/// Right-looking: every update is an `axpy` on a contiguous column tail, so the inner loops
/// vectorize and carry no serial dependency (it runs at every crossing inside a step).
pub(crate) fn cholesky_in_place(a: &mut [f64], d: usize) -> Result<(), usize> {
    let a = &mut a[..d * d];
    for k in 0..d {
        let pivot = a[k + k * d];
        if !(pivot > 0.0 && pivot.is_finite()) {
            return Err(k);
        }
        let l = pivot.sqrt();
        let scale = 1.0 / l;
        a[k + k * d] = l;
        a[k * d + k + 1..(k + 1) * d]
            .iter_mut()
            .for_each(|x| *x *= scale);
        let (head, tail) = a.split_at_mut((k + 1) * d);
        let col_k = &head[k * d..];
        for (jj, col_j) in tail.chunks_exact_mut(d).enumerate() {
            let j = k + 1 + jj;
            let f = col_k[j];
            for (x, y) in col_j[j..].iter_mut().zip(&col_k[j..]) {
                *x -= f * y;
            }
        }
    }
    Ok(())
}

/// Solves `L L^T x = b` in place (`x` holds `b` on entry) with the factor of
/// [`cholesky_in_place`].
pub(crate) fn cholesky_solve(l: &[f64], d: usize, x: &mut [f64]) {
    let x = &mut x[..d];
    // L y = b: column-oriented forward substitution.
    for j in 0..d {
        let col = &l[j * d..(j + 1) * d];
        let xj = x[j] / col[j];
        x[j] = xj;
        for (xr, c) in x[j + 1..].iter_mut().zip(&col[j + 1..]) {
            *xr -= c * xj;
        }
    }
    // L^T x = y: row i of L^T is column i of L.
    for i in (0..d).rev() {
        let col = &l[i * d..(i + 1) * d];
        x[i] = (x[i] - dot(&col[i + 1..], &x[i + 1..])) / col[i];
    }
}

/// `a^-1` from the Cholesky factor `l` of `a`; `work` holds at least `d*d` values.
pub(crate) fn inverse_from_factor(l: &[f64], d: usize, inv: &mut [f64], work: &mut [f64]) {
    let x = &mut work[..d * d];
    let inv = &mut inv[..d * d];
    // X = L^-1 (lower triangular), column c by forward substitution on the columns of L.
    x.iter_mut().for_each(|v| *v = 0.0);
    for c in 0..d {
        let xc = &mut x[c * d..(c + 1) * d];
        xc[c] = 1.0;
        for i in c..d {
            let col = &l[i * d..(i + 1) * d];
            let xi = xc[i] / col[i];
            xc[i] = xi;
            for (xr, v) in xc[i + 1..].iter_mut().zip(&col[i + 1..]) {
                *xr -= v * xi;
            }
        }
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

/// Solves `a x = b` in place by Gaussian elimination without pivoting, for matrices whose
/// leading minors are known to be positive (`I + E D` with `E` positive semi-definite and `D >=
/// 0` diagonal); false (with `a` and `b` overwritten) at a pivot that is not positive and
/// finite.
pub(crate) fn solve_unpivoted(a: &mut [f64], p: usize, b: &mut [f64]) -> bool {
    for col in 0..p {
        let d = a[col + col * p];
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let inv = 1.0 / d;
        for r in col + 1..p {
            let f = a[r + col * p] * inv;
            for c in col + 1..p {
                a[r + c * p] -= f * a[col + c * p];
            }
            b[r] -= f * b[col];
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
        cholesky_solve(&l, 3, &mut x);
        matvec(&a0, 3, 3, &x, &mut check);
        for (c, e) in check.iter().zip([1.0, 2.0, 3.0]) {
            assert!((c - e).abs() < 1e-14);
        }
    }
}
