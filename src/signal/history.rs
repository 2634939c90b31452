//! A continuous angle history theta(t) built from sampled speed or angle, with its speed and its
//! inverse t(theta): the common ground of order tracking and of the synthetic probe.

use super::error::SignalError;

/// A shaft angle theta(t) \[rad\] and speed omega(t) = theta'(t) \[rad/s\] between sampled instants.
///
/// Built from samples by a natural cubic spline: of the speed (the angle is then its exact
/// integral, a quartic on each interval, starting at 0 rad) or of the angle (the speed is then
/// its derivative). The samples need not be uniform in time. Between samples the error is of
/// fourth order in the step, e.g. 1e-7 of a sinusoid sampled 300 times per period, except within
/// a few intervals of the ends, where the natural end conditions make it second order.
#[derive(Debug, Clone)]
pub struct AngleHistory {
    /// Sample instants, s, strictly increasing.
    knots: Vec<f64>,
    /// theta(t) = sum_j coef[i][j] (t - knots[i])^j on [knots[i], knots[i + 1]].
    coef: Vec<[f64; 5]>,
    /// Angle at the last knot, rad.
    end_angle: f64,
}

/// Checks a (time, value) pair of columns: same length, at least `needed` samples, finite,
/// strictly increasing time.
pub(crate) fn check_samples(
    time: &[f64],
    values: &[f64],
    needed: usize,
) -> Result<(), SignalError> {
    if time.len() != values.len() {
        return Err(SignalError::LengthMismatch {
            time: time.len(),
            values: values.len(),
        });
    }
    if time.is_empty() {
        return Err(SignalError::Empty);
    }
    if time.len() < needed {
        return Err(SignalError::TooShort {
            samples: time.len(),
            needed,
        });
    }
    if let Some(index) = time
        .iter()
        .zip(values)
        .position(|(t, v)| !t.is_finite() || !v.is_finite())
    {
        return Err(SignalError::NotFinite { index });
    }
    if let Some(i) = time.windows(2).position(|w| w[1] <= w[0]) {
        return Err(SignalError::NonMonotonicTime {
            index: i + 1,
            previous: time[i],
            found: time[i + 1],
        });
    }
    Ok(())
}

/// Natural cubic spline of (x, y): returns per interval [y_i, b, c, d] of
/// y_i + b s + c s^2 + d s^3, s = x - x_i. Needs at least 2 points.
fn natural_spline(x: &[f64], y: &[f64]) -> Vec<[f64; 4]> {
    let n = x.len();
    // Second derivatives m_i, m_0 = m_{n-1} = 0, by the Thomas algorithm.
    let mut m = vec![0.0; n];
    if n > 2 {
        let mut diag = vec![0.0; n];
        let mut rhs = vec![0.0; n];
        for i in 1..n - 1 {
            let h0 = x[i] - x[i - 1];
            let h1 = x[i + 1] - x[i];
            diag[i] = 2.0 * (h0 + h1);
            rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
            if i > 1 {
                let w = h0 / diag[i - 1];
                diag[i] -= w * h0;
                rhs[i] -= w * rhs[i - 1];
            }
        }
        for i in (1..n - 1).rev() {
            let h1 = x[i + 1] - x[i];
            m[i] = (rhs[i] - h1 * m[i + 1]) / diag[i];
        }
    }
    (0..n - 1)
        .map(|i| {
            let h = x[i + 1] - x[i];
            let b = (y[i + 1] - y[i]) / h - h * (2.0 * m[i] + m[i + 1]) / 6.0;
            [y[i], b, 0.5 * m[i], (m[i + 1] - m[i]) / (6.0 * h)]
        })
        .collect()
}

fn poly(c: &[f64; 5], s: f64) -> f64 {
    (((c[4] * s + c[3]) * s + c[2]) * s + c[1]) * s + c[0]
}

fn poly_derivative(c: &[f64; 5], s: f64) -> f64 {
    ((4.0 * c[4] * s + 3.0 * c[3]) * s + 2.0 * c[2]) * s + c[1]
}

impl AngleHistory {
    /// Builds the history from sampled speed \[rad/s\] at instants `time` \[s\]; the angle starts at
    /// 0 rad at `time[0]`. Needs at least 2 samples, finite, with strictly increasing time.
    pub fn from_speed(time: &[f64], speed: &[f64]) -> Result<Self, SignalError> {
        check_samples(time, speed, 2)?;
        let mut angle = 0.0;
        let coef = natural_spline(time, speed)
            .into_iter()
            .zip(time.windows(2))
            .map(|(s, w)| {
                let c = [angle, s[0], s[1] / 2.0, s[2] / 3.0, s[3] / 4.0];
                angle = poly(&c, w[1] - w[0]);
                c
            })
            .collect();
        Ok(Self {
            knots: time.to_vec(),
            coef,
            end_angle: angle,
        })
    }

    /// Builds the history from sampled angle \[rad\] at instants `time` \[s\]. Needs at least 2
    /// samples, finite, with strictly increasing time.
    pub fn from_angle(time: &[f64], angle: &[f64]) -> Result<Self, SignalError> {
        check_samples(time, angle, 2)?;
        let coef = natural_spline(time, angle)
            .into_iter()
            .map(|s| [s[0], s[1], s[2], s[3], 0.0])
            .collect();
        Ok(Self {
            knots: time.to_vec(),
            coef,
            end_angle: angle[angle.len() - 1],
        })
    }

    /// First instant, s.
    pub fn start_time(&self) -> f64 {
        self.knots[0]
    }

    /// Last instant, s.
    pub fn end_time(&self) -> f64 {
        self.knots[self.knots.len() - 1]
    }

    /// Angle at the first instant, rad.
    pub fn start_angle(&self) -> f64 {
        self.coef[0][0]
    }

    /// Angle at the last instant, rad.
    pub fn end_angle(&self) -> f64 {
        self.end_angle
    }

    /// The first sample index at which the angle does not increase strictly, if any.
    pub fn first_non_increasing(&self) -> Option<usize> {
        let mut previous = self.start_angle();
        (1..self.knots.len()).find(|&i| {
            let next = if i < self.coef.len() {
                self.coef[i][0]
            } else {
                self.end_angle
            };
            let stop = next <= previous;
            previous = next;
            stop
        })
    }

    /// Interval containing `t` (clamped to the record), searched from `hint` (updated).
    fn interval(&self, t: f64, hint: &mut usize) -> usize {
        let last = self.coef.len() - 1;
        let mut i = (*hint).min(last);
        if t < self.knots[i] {
            i = self.knots[..=i]
                .partition_point(|&k| k <= t)
                .saturating_sub(1);
        }
        while i < last && t >= self.knots[i + 1] {
            i += 1;
        }
        *hint = i;
        i
    }

    /// Angle \[rad\] and speed \[rad/s\] at `t`; `hint` is a search start carried between calls
    /// (start with 0; calls at increasing times cost O(1) each). Times outside the record are
    /// extrapolated by the end polynomials.
    pub fn angle_and_speed(&self, t: f64, hint: &mut usize) -> (f64, f64) {
        let i = self.interval(t, hint);
        let s = t - self.knots[i];
        (poly(&self.coef[i], s), poly_derivative(&self.coef[i], s))
    }

    /// The instant \[s\] at which the angle reaches `angle` (clamped to the record), with the speed
    /// there \[rad/s\]; `hint` is an interval index carried between calls at increasing angles.
    /// Needs an angle that increases strictly at the samples (see [`Self::first_non_increasing`]).
    pub fn time_at_angle(&self, angle: f64, hint: &mut usize) -> (f64, f64) {
        let last = self.coef.len() - 1;
        let mut i = (*hint).min(last);
        if angle < self.coef[i][0] {
            i = self.coef[..=i]
                .partition_point(|c| c[0] <= angle)
                .saturating_sub(1);
        }
        while i < last && angle >= self.coef[i + 1][0] {
            i += 1;
        }
        *hint = i;
        let c = &self.coef[i];
        let h = self.knots[i + 1] - self.knots[i];
        // Safeguarded Newton on [0, h]: the angle is increasing at both ends of the interval.
        let (mut lo, mut hi) = (0.0, h);
        let end = if i < last {
            self.coef[i + 1][0]
        } else {
            self.end_angle
        };
        let mut s = h * ((angle - c[0]) / (end - c[0])).clamp(0.0, 1.0);
        for _ in 0..50 {
            let f = poly(c, s) - angle;
            if f > 0.0 {
                hi = s;
            } else {
                lo = s;
            }
            let d = poly_derivative(c, s);
            let mut next = s - f / d;
            let newton_ok = d > 0.0 && next > lo && next < hi;
            if !newton_ok {
                next = 0.5 * (lo + hi);
            }
            if (next - s).abs() <= 1e-15 * h.max(self.knots[i].abs()) {
                s = next;
                break;
            }
            s = next;
        }
        (self.knots[i] + s, poly_derivative(c, s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_speed_is_integrated_exactly_inside() {
        // A linear speed is reproduced exactly by the natural spline (zero curvature).
        let time: Vec<f64> = (0..11).map(|i| 0.1 * i as f64).collect();
        let speed: Vec<f64> = time.iter().map(|t| 10.0 + 4.0 * t).collect();
        let h = AngleHistory::from_speed(&time, &speed).unwrap();
        let mut hint = 0;
        let (a, w) = h.angle_and_speed(0.55, &mut hint);
        assert!((a - (10.0 * 0.55 + 2.0 * 0.55 * 0.55)).abs() < 1e-12);
        assert!((w - (10.0 + 4.0 * 0.55)).abs() < 1e-12);
        let (t, w) = h.time_at_angle(a, &mut hint);
        assert!((t - 0.55).abs() < 1e-12 && (w - 12.2).abs() < 1e-12);
    }

    #[test]
    fn spline_of_sine_is_fourth_order_accurate() {
        let n = 400;
        let time: Vec<f64> = (0..=n).map(|i| i as f64 / n as f64).collect();
        let angle: Vec<f64> = time
            .iter()
            .map(|t| 5.0 * t + 0.1 * (20.0 * t).sin())
            .collect();
        let h = AngleHistory::from_angle(&time, &angle).unwrap();
        let mut hint = 0;
        let mut worst: f64 = 0.0;
        for k in 100..900 {
            let t = k as f64 * 1e-3 + 3e-4;
            let (a, w) = h.angle_and_speed(t, &mut hint);
            worst = worst.max((a - (5.0 * t + 0.1 * (20.0 * t).sin())).abs());
            worst = worst.max((w - (5.0 + 2.0 * (20.0 * t).cos())).abs() * 1e-2);
        }
        assert!(worst < 3e-8, "worst error {worst}");
    }
}
