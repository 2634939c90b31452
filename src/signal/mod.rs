//! Signal processing of measured or simulated shaft motion: instantaneous angular speed from a
//! toothed-wheel probe by Hilbert demodulation ([`demodulate`]), order tracking in the angle
//! domain ([`order_track`]) and the synthetic probe signal of a simulated angle history
//! ([`probe_signal`]), as in section 4.1.3 of the paper.
//!
//! All functions work on slices of f64 in SI units (s, rad, rad/s, V, Hz; rpm only where a name
//! says so) and return a [`SignalError`] naming the cause for bad data.
#![forbid(unsafe_code)]

mod error;
mod hilbert;
mod history;
mod ias;
mod orders;
mod probe;

pub use error::SignalError;
pub use hilbert::analytic_signal;
pub use history::AngleHistory;
pub use ias::{Ias, IasOptions, MIN_SAMPLES, PEAK_OVER_MEDIAN, demodulate};
pub use orders::{
    AngleSamples, OrderBlock, OrderOptions, OrderSpectrum, Window, order_track, resample_by_angle,
};
pub use probe::{ProbeOptions, ProbeSignal, probe_signal};
