//! The Validation section's k-step horizon setting; the predictions
//! themselves (OSA, k steps ahead, MPO) are the model layer's
//! (`engine::model::predict`), re-exported here for older paths.

use crate::engine::core::settings::{Setting, row};
pub use crate::engine::model::predict::*;

/// The horizon `k` of [`k_step_ahead`](crate::engine::model::predict::k_step_ahead) as the Validation section sets it.
pub const HORIZON: Setting = row(
    "horizon",
    "Horizon",
    "samples",
    1.0,
    1000.0,
    true,
    10.0,
    "steps ahead of the k-step prediction",
);
