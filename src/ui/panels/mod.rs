//! One module per section of the page. Panels call engine functions and
//! state methods; the numerical work lives in the engine.

pub mod control;
pub mod ga;
pub mod live;
pub mod nn;
pub mod results;
pub mod simulation;
pub mod sweep;
pub mod validation;
