//! Frequency lists, as the command line and files give them.

use crate::frequency::FrequencyError;

/// Reads a frequency list in Hz: comma-separated values (`10,20.5,40`) or a range
/// `F1:F2:STEP` (F1, F1+STEP, ... up to F2 inclusive). Every frequency must be positive and
/// finite; `field` names the option or key for the error.
pub fn parse_frequencies(field: &str, text: &str) -> Result<Vec<f64>, FrequencyError> {
    let bad = |t: &str, reason: &str| FrequencyError::BadList {
        field: field.to_string(),
        text: t.to_string(),
        reason: reason.to_string(),
    };
    let number = |t: &str| -> Result<f64, FrequencyError> {
        let t = t.trim();
        match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(bad(t, "not a finite number")),
        }
    };
    let text = text.trim();
    if text.is_empty() {
        return Err(bad(text, "empty list"));
    }
    let values = if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        let [a, b, s] = parts[..] else {
            return Err(bad(text, "a range is F1:F2:STEP"));
        };
        let (a, b, s) = (number(a)?, number(b)?, number(s)?);
        if s <= 0.0 {
            return Err(bad(text, "STEP must be positive"));
        }
        if b < a {
            return Err(bad(text, "F2 must not be below F1"));
        }
        let count = ((b - a) / s * (1.0 + 1e-12)).floor() as usize + 1;
        if count > 1_000_000 {
            return Err(bad(text, "more than 1000000 frequencies"));
        }
        (0..count).map(|i| a + i as f64 * s).collect()
    } else {
        text.split(',')
            .map(number)
            .collect::<Result<Vec<f64>, _>>()?
    };
    if let Some(&v) = values.iter().find(|&&v| v <= 0.0) {
        return Err(FrequencyError::NotPositive {
            field: field.to_string(),
            value: v,
        });
    }
    Ok(values)
}
