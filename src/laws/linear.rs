//! Linear spring and viscous damper: `F = k delta + c delta_dot`.

/// Force of a linear spring-damper.
pub fn force(stiffness: f64, damping: f64, delta: f64, delta_dot: f64) -> f64 {
    stiffness * delta + damping * delta_dot
}

#[cfg(test)]
mod tests {
    #[test]
    fn hooke_and_dashpot_add() {
        assert_eq!(super::force(200.0, 3.0, 0.01, -2.0), 2.0 - 6.0);
    }
}
