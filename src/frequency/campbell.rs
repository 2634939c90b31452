//! Campbell data: critical speeds where an engine order meets a natural frequency.

use super::FrequencyError;
use crate::modal::RIGID_BODY_HZ;

/// An engine speed at which order `order` excites mode `mode`: `rpm = 60 f / k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalSpeed {
    /// Mode index (ascending frequency, rigid-body modes included in the count).
    pub mode: usize,
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Engine order (excitation frequency = order x engine speed).
    pub order: f64,
    /// Engine speed, rpm.
    pub rpm: f64,
}

/// Critical speeds of the elastic modes (`frequencies_hz`, ascending) for each order, with
/// `rpm_min <= rpm <= rpm_max`, sorted by speed. Orders and `rpm_max` must be positive.
pub fn critical_speeds(
    frequencies_hz: &[f64],
    orders: &[f64],
    rpm_min: f64,
    rpm_max: f64,
) -> Result<Vec<CriticalSpeed>, FrequencyError> {
    if let Some(&k) = orders.iter().find(|&&k| !(k > 0.0 && k.is_finite())) {
        return Err(FrequencyError::BadValue {
            field: "orders".into(),
            reason: format!("order {k} must be a positive number"),
        });
    }
    if !(rpm_max > 0.0 && rpm_max.is_finite() && rpm_min >= 0.0 && rpm_min <= rpm_max) {
        return Err(FrequencyError::BadValue {
            field: "rpm_max".into(),
            reason: format!("need 0 <= rpm_min ({rpm_min}) <= rpm_max ({rpm_max}), rpm_max > 0"),
        });
    }
    let mut list = Vec::new();
    for (mode, &f) in frequencies_hz.iter().enumerate() {
        if f < RIGID_BODY_HZ {
            continue;
        }
        for &order in orders {
            let rpm = 60.0 * f / order;
            if (rpm_min..=rpm_max).contains(&rpm) {
                list.push(CriticalSpeed {
                    mode,
                    frequency_hz: f,
                    order,
                    rpm,
                });
            }
        }
    }
    list.sort_by(|a, b| a.rpm.total_cmp(&b.rpm));
    Ok(list)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn critical_speeds_are_60_f_over_k_in_range() {
        // Modes 0 (rigid), 18.5 Hz, 64.2 Hz; orders 1, 2, 4; 0..3000 rpm.
        let list = critical_speeds(&[0.0, 18.5, 64.2], &[1.0, 2.0, 4.0], 0.0, 3000.0).unwrap();
        let rpm: Vec<f64> = list.iter().map(|c| c.rpm).collect();
        // 18.5 Hz: 1110, 555, 277.5; 64.2 Hz: 3852 (out), 1926, 963.
        let expected = [277.5, 555.0, 963.0, 1110.0, 1926.0];
        assert_eq!(rpm.len(), expected.len());
        for (a, b) in rpm.iter().zip(expected) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
        assert_eq!((list[2].mode, list[2].order), (2, 4.0));
    }

    #[test]
    fn bad_orders_and_speed_range_are_named() {
        let e = critical_speeds(&[10.0], &[1.0, 0.0], 0.0, 3000.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "field 'orders': order 0 must be a positive number"
        );
        let e = critical_speeds(&[10.0], &[1.0], 0.0, -5.0).unwrap_err();
        assert!(e.to_string().starts_with("field 'rpm_max':"), "{e}");
    }
}
