//! Synthetic inductive-probe signal from an angle history: the inverse of [`super::demodulate`].

use super::error::SignalError;
use super::history::AngleHistory;
use rand::SeedableRng;
use rand::rngs::StdRng;
use rand_distr::{Distribution, Normal};

/// Settings of [`probe_signal`].
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeOptions {
    /// Number of teeth Z of the wheel, >= 1.
    pub teeth: usize,
    /// Sample rate of the output, Hz, > 0.
    pub sample_rate: f64,
    /// Amplitude of the carrier, V (at `reference_speed` when that is given).
    pub amplitude: f64,
    /// `Some(w_ref)` [rad/s]: the amplitude is proportional to speed, `amplitude` x |w| / w_ref,
    /// like a variable-reluctance sensor. `None`: constant amplitude.
    pub reference_speed: Option<f64>,
    /// Standard deviation of the added white Gaussian noise, V, >= 0.
    pub noise: f64,
    /// Seed of the noise generator (the same seed gives the same noise).
    pub seed: u64,
}

impl ProbeOptions {
    /// A noise-free constant-amplitude (1 V) probe on `teeth` teeth sampled at `sample_rate` Hz.
    pub fn new(teeth: usize, sample_rate: f64) -> Self {
        Self {
            teeth,
            sample_rate,
            amplitude: 1.0,
            reference_speed: None,
            noise: 0.0,
            seed: 0,
        }
    }
}

/// A sampled probe signal.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeSignal {
    /// Sample instants, s: start of the history, then every 1 / sample_rate up to its end.
    pub time: Vec<f64>,
    /// Probe voltage, V.
    pub voltage: Vec<f64>,
}

/// The signal v(t) = a(t) sin(Z theta(t)) + noise that a probe facing a wheel of Z teeth on a
/// shaft turning as `history` gives, sampled at `options.sample_rate` over the history's span.
///
/// Errors: [`SignalError::InvalidParameter`] for no teeth, a non-positive sample rate, a
/// negative noise, a non-finite amplitude or a non-positive reference speed.
pub fn probe_signal(
    history: &AngleHistory,
    options: &ProbeOptions,
) -> Result<ProbeSignal, SignalError> {
    let invalid = |name, reason: String| Err(SignalError::InvalidParameter { name, reason });
    if options.teeth == 0 {
        return invalid("teeth", "the wheel needs at least one tooth".into());
    }
    if !(options.sample_rate.is_finite() && options.sample_rate > 0.0) {
        return invalid(
            "sample_rate",
            format!("need a positive rate, got {} Hz", options.sample_rate),
        );
    }
    if !options.amplitude.is_finite() {
        return invalid(
            "amplitude",
            format!("need a finite amplitude, got {} V", options.amplitude),
        );
    }
    if !(options.noise.is_finite() && options.noise >= 0.0) {
        return invalid(
            "noise",
            format!("need a standard deviation >= 0, got {} V", options.noise),
        );
    }
    let scale = match options.reference_speed {
        Some(w) if w.is_finite() && w > 0.0 => options.amplitude / w,
        Some(w) => {
            return invalid(
                "reference_speed",
                format!("need a positive speed, got {w} rad/s"),
            );
        }
        None => options.amplitude,
    };
    let noise = Normal::new(0.0, options.noise).expect("standard deviation checked");
    let mut rng = StdRng::seed_from_u64(options.seed);
    let start = history.start_time();
    let count = ((history.end_time() - start) * options.sample_rate).floor() as usize + 1;
    let teeth = options.teeth as f64;
    let mut hint = 0;
    let mut time = Vec::with_capacity(count);
    let mut voltage = Vec::with_capacity(count);
    for k in 0..count {
        let t = start + k as f64 / options.sample_rate;
        let (angle, speed) = history.angle_and_speed(t, &mut hint);
        let amplitude = if options.reference_speed.is_some() {
            scale * speed.abs()
        } else {
            scale
        };
        let mut v = amplitude * (teeth * angle).sin();
        if options.noise > 0.0 {
            v += noise.sample(&mut rng);
        }
        time.push(t);
        voltage.push(v);
    }
    Ok(ProbeSignal { time, voltage })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_speed_probe_is_a_sine_with_speed_amplitude() {
        let history = AngleHistory::from_speed(&[0.0, 1.0], &[50.0, 50.0]).unwrap();
        let options = ProbeOptions {
            reference_speed: Some(25.0),
            amplitude: 0.5,
            ..ProbeOptions::new(10, 1000.0)
        };
        let probe = probe_signal(&history, &options).unwrap();
        assert_eq!(probe.time.len(), 1001);
        for (t, v) in probe.time.iter().zip(&probe.voltage) {
            assert!((v - (500.0 * t).sin()).abs() < 1e-12);
        }
    }

    #[test]
    fn noise_is_seeded_with_the_given_deviation() {
        let history = AngleHistory::from_speed(&[0.0, 1.0], &[0.0, 0.0]).unwrap();
        let options = ProbeOptions {
            noise: 0.1,
            seed: 7,
            ..ProbeOptions::new(60, 20_000.0)
        };
        let a = probe_signal(&history, &options).unwrap();
        let b = probe_signal(&history, &options).unwrap();
        assert_eq!(a, b);
        let n = a.voltage.len() as f64;
        let rms = (a.voltage.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
        assert!((rms - 0.1).abs() < 0.002, "rms {rms}");
        let c = probe_signal(&history, &ProbeOptions { seed: 8, ..options }).unwrap();
        assert_ne!(a.voltage, c.voltage);
    }
}
