//! Signals: hub-torque excitations ([`excitation`]), causal anti-alias
//! resampling of FD output to the identification sample period
//! ([`resample`]), spectra and statistics.

pub mod excitation;
pub mod resample;

pub use excitation::{Excitation, ExcitationKind};
pub use resample::{AntiAlias, resample};
pub mod frf;
pub mod spectrum;
pub mod stats;
