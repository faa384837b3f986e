//! Signals: hub-torque excitations ([`excitation`]; the chirp and
//! multisine designs and the crest factor in [`design`]; the excitation
//! check in [`advice`]), causal anti-alias
//! resampling of FD output to the identification sample period
//! ([`resample`]), zero-phase Butterworth filtering of records
//! ([`filter`]), spectra ([`spectrum`]: Welch PSD, periodogram; [`peaks`]:
//! their strongest peaks and the analytic mode a peak shows; [`frf`]: the
//! nonparametric frequency response and coherence) and statistics.

pub mod advice;
pub mod design;
pub mod excitation;
pub mod filter;
pub mod resample;

pub use excitation::{Excitation, ExcitationKind};
pub use resample::{AntiAlias, resample};
pub mod frf;
pub mod peaks;
pub mod spectrum;
pub mod stats;
