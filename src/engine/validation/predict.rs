//! The predictions (OSA, k steps ahead, MPO) are the model layer's
//! (`engine::model::predict`), re-exported here for older paths. (The
//! Validation section's horizon row is the page's: `page::view::HORIZON_ROW`.)

pub use crate::engine::model::predict::*;
