//! Building blocks the sections share: form fields bound to kept settings
//! ([`fields`]). A component depends on the state and the engine, never on a
//! section (`panels`), so sections do not import each other.

pub mod fields;
