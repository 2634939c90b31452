//! Null-space transformation of rigid constraints `v^T q = 0` by Gauss-Jordan elimination.
//!
//! Each independent constraint eliminates one full coordinate, expressed as a combination of
//! the coordinates that remain free; those become the reduced coordinates, so a reduced
//! coordinate is the angle (or displacement) of a real node and `T` is sparse.

use super::{SparseVec, add_entry};

/// Relative size below which a substituted constraint row counts as zero (redundant).
const REDUNDANT: f64 = 1e-12;

/// The result of eliminating the rigid constraints.
pub(super) struct Elimination {
    /// Row per full coordinate: its expression in reduced coordinates.
    pub transform: Vec<SparseVec>,
    /// Full coordinate that each reduced coordinate stands for.
    pub owners: Vec<usize>,
}

/// Eliminates the constraints (element index, measure). A one-node constraint (a rigid link to
/// ground) fixes its coordinate; a coupling of several coordinates that, after substitution,
/// fixes one coordinate absolutely is a lock of clashing rigid ratios, returned as
/// `Err(element)`.
pub(super) fn eliminate(
    dim: usize,
    constraints: &[(usize, &SparseVec)],
) -> Result<Elimination, usize> {
    // expr[i]: Some(combination of non-eliminated full coordinates) once i is eliminated.
    let mut expr: Vec<Option<SparseVec>> = vec![None; dim];
    for &(element, row) in constraints {
        if let Some(remaining) = pivot_row(&mut expr, row)
            && remaining == 0
            && row.len() > 1
        {
            return Err(element);
        }
    }
    let mut reduced_index = vec![usize::MAX; dim];
    let mut owners = Vec::new();
    for i in 0..dim {
        if expr[i].is_none() {
            reduced_index[i] = owners.len();
            owners.push(i);
        }
    }
    let transform = (0..dim)
        .map(|i| match &expr[i] {
            None => vec![(reduced_index[i], 1.0)],
            Some(e) => e.iter().map(|&(k, a)| (reduced_index[k], a)).collect(),
        })
        .collect();
    Ok(Elimination { transform, owners })
}

/// Rank of a set of sparse rows over `dim` coordinates.
pub(super) fn rank(dim: usize, rows: &[&SparseVec]) -> usize {
    let mut expr: Vec<Option<SparseVec>> = vec![None; dim];
    rows.iter()
        .filter(|row| pivot_row(&mut expr, row).is_some())
        .count()
}

/// One Gauss-Jordan step: substitutes the coordinates already eliminated into `row`, picks a
/// pivot and eliminates it. Returns `None` for a redundant row, else the number of other
/// coordinates the pivot was expressed in.
fn pivot_row(expr: &mut [Option<SparseVec>], row: &SparseVec) -> Option<usize> {
    let scale = row.iter().map(|&(_, a)| a.abs()).fold(0.0, f64::max);
    let mut sub: SparseVec = Vec::new();
    for &(j, a) in row {
        match &expr[j] {
            Some(e) => {
                for &(k, b) in e {
                    add_entry(&mut sub, k, a * b);
                }
            }
            None => add_entry(&mut sub, j, a),
        }
    }
    sub.retain(|&(_, a)| a.abs() > REDUNDANT * scale);
    if sub.is_empty() {
        return None;
    }
    // Pivot: the largest coefficient, the later coordinate on a tie (the driven side).
    let (p, ap) = sub
        .iter()
        .copied()
        .fold((usize::MAX, 0.0), |(bi, ba): (usize, f64), (i, a)| {
            let larger = a.abs() > ba.abs() * (1.0 + 1e-12);
            let tie = a.abs() >= ba.abs() * (1.0 - 1e-12) && i > bi;
            if larger || tie { (i, a) } else { (bi, ba) }
        });
    let e: SparseVec = sub
        .iter()
        .filter(|&&(i, _)| i != p)
        .map(|&(i, a)| (i, -a / ap))
        .collect();
    // Substitute p in the expressions already made.
    for other in expr.iter_mut().flatten() {
        if let Some(pos) = other.iter().position(|&(i, _)| i == p) {
            let (_, c) = other.swap_remove(pos);
            for &(k, b) in &e {
                add_entry(other, k, c * b);
            }
        }
    }
    let remaining = e.len();
    expr[p] = Some(e);
    Some(remaining)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rigid_gear_train_keeps_the_first_shaft() {
        // theta_1 = -0.5 theta_0 (external mesh radii 1, 2), theta_2 = theta_1 (rigid spring).
        let mesh = vec![(0, 1.0), (1, 2.0)];
        let spring = vec![(1, 1.0), (2, -1.0)];
        let e = eliminate(3, &[(0, &mesh), (1, &spring)]).unwrap();
        assert_eq!(e.owners, vec![0]);
        assert_eq!(e.transform[0], vec![(0, 1.0)]);
        assert!((e.transform[1][0].1 + 0.5).abs() < 1e-15);
        assert!((e.transform[2][0].1 + 0.5).abs() < 1e-15);
    }

    #[test]
    fn redundant_loop_is_skipped_and_clashing_loop_is_a_lock() {
        let a = vec![(0, 1.0), (1, -1.0)];
        let b = vec![(1, 1.0), (2, -1.0)];
        let c = vec![(2, 1.0), (0, -1.0)];
        let e = eliminate(3, &[(0, &a), (1, &b), (2, &c)]).unwrap();
        assert_eq!(e.owners.len(), 1);
        let clash = vec![(2, 1.0), (0, -2.0)];
        assert_eq!(
            eliminate(3, &[(0, &a), (1, &b), (7, &clash)]).err(),
            Some(7)
        );
    }
}
