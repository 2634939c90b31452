//! Gear backlash (eq. 3-5): no force and no damping inside the gap of half-width `b/2`, linear
//! contact stiffness and damping on the drive flank (`delta >= b/2`) and on the coast flank
//! (`delta <= -b/2`).

use super::{LinearPiece, MeshState};

/// The clearance function `y(delta, b)` of eq. 4.
pub fn clearance(half_gap: f64, delta: f64) -> f64 {
    if delta >= half_gap {
        delta - half_gap
    } else if delta <= -half_gap {
        delta + half_gap
    } else {
        0.0
    }
}

/// Contact side at deflection `delta`.
pub fn state_at(half_gap: f64, delta: f64) -> MeshState {
    if delta >= half_gap {
        MeshState::Drive
    } else if delta <= -half_gap {
        MeshState::Coast
    } else {
        MeshState::Open
    }
}

/// Mesh force `k y + c y_dot` (eq. 3 with eq. 5).
pub fn force(stiffness: f64, damping: f64, half_gap: f64, delta: f64, delta_dot: f64) -> f64 {
    match state_at(half_gap, delta) {
        MeshState::Open => 0.0,
        _ => stiffness * clearance(half_gap, delta) + damping * delta_dot,
    }
}

/// The linear piece of a contact state.
pub fn piece(stiffness: f64, damping: f64, half_gap: f64, state: MeshState) -> LinearPiece {
    match state {
        MeshState::Open => LinearPiece {
            stiffness: 0.0,
            damping: 0.0,
            offset: 0.0,
        },
        MeshState::Drive => LinearPiece {
            stiffness,
            damping,
            offset: -stiffness * half_gap,
        },
        MeshState::Coast => LinearPiece {
            stiffness,
            damping,
            offset: stiffness * half_gap,
        },
    }
}

/// Strain energy `k y^2 / 2` of the contact.
pub fn potential(stiffness: f64, half_gap: f64, delta: f64) -> f64 {
    0.5 * stiffness * clearance(half_gap, delta).powi(2)
}

/// Range of the measure in which a contact state holds.
pub fn interval(half_gap: f64, state: MeshState) -> (f64, f64) {
    match state {
        MeshState::Drive => (half_gap, f64::INFINITY),
        MeshState::Open => (-half_gap, half_gap),
        MeshState::Coast => (f64::NEG_INFINITY, -half_gap),
    }
}

/// The state entered when the measure leaves `state` upwards or downwards.
pub fn neighbour(state: MeshState, upward: bool) -> MeshState {
    match (state, upward) {
        (MeshState::Open, true) => MeshState::Drive,
        (MeshState::Open, false) => MeshState::Coast,
        _ => MeshState::Open,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dead_zone_has_no_force_and_no_damping() {
        assert_eq!(force(1e8, 1e3, 5e-5, 2e-5, 3.0), 0.0);
        assert_eq!(force(1e8, 1e3, 5e-5, -4.9e-5, -3.0), 0.0);
    }

    #[test]
    fn contact_force_matches_the_pieces() {
        let (k, c, h) = (2.5e8, 800.0, 5e-5);
        for &(d, v) in &[(1.2e-4, 0.3), (-2.0e-4, -0.1), (5e-5, 0.0)] {
            let p = piece(k, c, h, state_at(h, d));
            let expected = p.stiffness * d + p.damping * v + p.offset;
            assert!((force(k, c, h, d, v) - expected).abs() <= 1e-9 * expected.abs().max(1.0));
        }
        assert!((force(k, c, h, 1.5e-4, 0.0) - k * 1.0e-4).abs() < 1e-6);
        assert!((force(k, c, h, -1.5e-4, 0.0) + k * 1.0e-4).abs() < 1e-6);
    }
}
