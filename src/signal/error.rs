//! Errors of the signal layer; each names the cause and, where there is one, the sample at fault.

/// A signal that cannot be processed, or a parameter that does not make sense for it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SignalError {
    /// The input has no samples.
    #[error("the signal is empty")]
    Empty,
    /// The input has fewer samples than the processing needs.
    #[error("the signal is too short: {samples} samples, at least {needed} needed")]
    TooShort {
        /// Number of samples given.
        samples: usize,
        /// Smallest number of samples accepted.
        needed: usize,
    },
    /// The time and value columns do not have the same length.
    #[error("time has {time} samples but the values have {values}")]
    LengthMismatch {
        /// Number of time samples.
        time: usize,
        /// Number of value samples.
        values: usize,
    },
    /// A time or value sample is NaN or infinite.
    #[error("sample {index} is not a finite number")]
    NotFinite {
        /// Index of the first non-finite sample.
        index: usize,
    },
    /// Time does not increase strictly from sample `index - 1` to sample `index`.
    #[error("time is not strictly increasing at sample {index}: {previous} s then {found} s")]
    NonMonotonicTime {
        /// Index of the first sample whose time is not after the previous one.
        index: usize,
        /// Time of sample `index - 1`, s.
        previous: f64,
        /// Time of sample `index`, s.
        found: f64,
    },
    /// The sampling is not uniform: a time step differs from the mean step by more than 1 %.
    #[error(
        "time is not uniformly sampled at sample {index}: step {found} s, expected {expected} s"
    )]
    NonUniformTime {
        /// Index of the sample that ends the offending step.
        index: usize,
        /// Mean time step of the record, s.
        expected: f64,
        /// Step found between samples `index - 1` and `index`, s.
        found: f64,
    },
    /// The angle does not increase strictly (order tracking needs a positive speed).
    #[error(
        "the angle is not strictly increasing at sample {index} (the speed must stay positive)"
    )]
    NonMonotonicAngle {
        /// Index of the first sample whose angle is not after the previous one.
        index: usize,
    },
    /// No tooth-passing carrier stands out of the spectrum.
    #[error(
        "no carrier found: the strongest spectral peak is only {ratio:.3} times the median \
         spectral power (at least {needed} needed); give the carrier range explicitly"
    )]
    NoCarrier {
        /// Peak over median power of the smoothed spectrum (0 for a zero signal).
        ratio: f64,
        /// Ratio required.
        needed: f64,
    },
    /// The pass band (carrier range widened by the speed bandwidth) does not fit in
    /// (0, Nyquist frequency).
    #[error(
        "the pass band {low_hz:.6} .. {high_hz:.6} Hz does not fit between 0 and the Nyquist \
         frequency {nyquist_hz:.6} Hz"
    )]
    BandOutOfRange {
        /// Lower edge of the pass band including its transition, Hz.
        low_hz: f64,
        /// Upper edge of the pass band including its transition, Hz.
        high_hz: f64,
        /// Half the sample rate, Hz.
        nyquist_hz: f64,
    },
    /// The record covers fewer revolutions than one order-tracking block.
    #[error(
        "the record covers {revolutions:.3} revolutions, at least {needed} needed for one block"
    )]
    TooFewRevolutions {
        /// Whole record, revolutions.
        revolutions: f64,
        /// Revolutions per block.
        needed: usize,
    },
    /// An order that the block length or angular sampling cannot resolve.
    #[error(
        "order {order} is not resolved: blocks of {revolutions} revolutions resolve multiples \
         of 1/{revolutions} up to {max}"
    )]
    OrderNotResolved {
        /// The order asked for.
        order: f64,
        /// Revolutions per block.
        revolutions: usize,
        /// Highest order resolved (half the samples per revolution).
        max: f64,
    },
    /// A parameter is out of its range.
    #[error("invalid parameter '{name}': {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// What is wrong with it.
        reason: String,
    },
}
