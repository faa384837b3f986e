//! Building blocks the sections share: form fields bound to kept settings
//! ([`fields`]), chart builders ([`charts`]), the coherence and frequency
//! response charts of Results and Validation ([`analysis`]). A component depends on the state and the engine, never on a
//! section (`panels`), so sections do not import each other.

pub mod analysis;
pub mod charts;
pub mod fields;
