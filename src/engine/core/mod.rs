//! The foundations every area builds on; nothing here imports another
//! engine area.
//!
//! - [`settings`]: `Setting` (one row per numeric field), its one parser and
//!   wording, `OutOfRange`; [`choice`]: the one convention of the choice enums
//! - [`file_header`]: the `format`/`version` header of sessions and model files
//! - [`maths`]: the transcendental functions of seeded paths (bit-identical
//!   natively and in wasm)
//! - [`stable_sort`]: the one stable sort (indices through a `dyn` comparator);
//!   [`decimal`]: the one decimal-text reader, `str::parse::<f64>`'s values
//!   through serde_json's float parser
//! - the numerics several areas share, once: [`lsq`] (allocation-free
//!   Householder QR least squares, Cholesky solves), [`lm`] (a bounded
//!   Levenberg–Marquardt over any [`lm::Residuals`]), [`poly`] (polynomial
//!   roots and the Schur–Cohn stability test), [`modes`] (a sampled pole's
//!   continuous mode: Hz, damping, the rigid body, aliasing)

pub mod choice;
pub mod decimal;
pub mod file_header;
pub mod lm;
pub mod lsq;
pub mod maths;
pub mod modes;
pub mod poly;
pub mod settings;
pub mod stable_sort;
