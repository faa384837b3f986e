//! Building blocks the sections share: form fields bound to kept settings
//! ([`fields`]), the confirm dialog ([`confirm`]), chart builders ([`charts`]), the coherence and frequency
//! response charts of Results and Validation ([`analysis`]), the data
//! chooser of the NN and GA sections ([`data_chooser`]), the file-import
//! button of data, sessions and model files ([`file_import`]), trained models
//! with their job view ([`models`]), the GA section's order selection
//! chart ([`orders`]), the polynomial NARX model's terms, equation and
//! criterion curve ([`poly`]), models validated once per data set, in
//! pieces ([`validated`]), the Validation section's cards of issue 27
//! ([`validation_figures`]: every model's frequency response,
//! [`model_responses`], error against horizon, [`horizon_chart`]),
//! computed a model a piece ([`per_model`]), their text set as markup
//! ([`text_table`]). A component depends on the state and the engine, never on a
//! section (`panels`), so sections do not import each other.

pub mod analysis;
pub mod charts;
pub mod confirm;
pub mod data_chooser;
pub mod fields;
pub mod file_import;
pub mod horizon_chart;
pub mod model_responses;
pub mod models;
pub mod orders;
pub mod per_model;
pub mod poly;
pub mod text_table;
pub mod validated;
pub mod validation_figures;
