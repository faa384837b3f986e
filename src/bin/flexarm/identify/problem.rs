//! What every method of `flexarm identify` shares and depends on: the
//! model-structure options ([`ModelArgs`]: `--ny`, `--nu`, `--delay`,
//! `--seed`, raw text read by the engine's tables), the validated
//! [`Problem`] (columns, lags, split) and what a method returns
//! ([`Fitted`]). The method files (`nn`, `ga`) import this module only.

use flexarm::engine::core::settings::Setting;
use flexarm::engine::data::DataSet;
use flexarm::engine::ident::settings::{LAG_FIELDS, NETWORK_SEED, field};
use flexarm::engine::ident::{AnyModel, Method, ModelFile, ModelMeta};
use flexarm::engine::model::{Lags, Predictor};

use crate::args::help_of;

pub use crate::args::report;

/// "MLP: maximum number of … [1..=1e6, default 100]".
pub fn method_help(method: &str, row: &Setting) -> String {
    let h = help_of(row);
    let mut chars = h.chars();
    let first = chars.next().map(|c| c.to_lowercase().to_string());
    format!("{method}: {}{}", first.unwrap_or_default(), chars.as_str())
}

fn lag_help(key: &str) -> String {
    help_of(field(LAG_FIELDS, key))
}

/// The NARX lag structure shared by every method, and the seed.
#[derive(clap::Args)]
pub struct ModelArgs {
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = lag_help("ny"))]
    pub ny: Option<String>,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = lag_help("nu"))]
    pub nu: Option<String>,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = lag_help("delay"))]
    pub delay: Option<String>,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = help_of(&NETWORK_SEED))]
    pub seed: Option<String>,
}

impl ModelArgs {
    /// The text of option `key` ("ny", "nu", "delay", "seed"), if given.
    pub fn text(&self, key: &str) -> Option<String> {
        match key {
            "ny" => self.ny.clone(),
            "nu" => self.nu.clone(),
            "delay" => self.delay.clone(),
            "seed" => self.seed.clone(),
            _ => None,
        }
    }
}

/// A validated identification problem: the columns, the structure, the split.
pub struct Problem<'a> {
    /// The whole data set (for its `source` and other columns).
    pub data: &'a DataSet,
    /// Input column name.
    pub input: &'a str,
    /// Output column name.
    pub output: &'a str,
    /// Input samples.
    pub u: &'a [f64],
    /// Output samples.
    pub y: &'a [f64],
    /// Lag structure from --ny, --nu, --delay.
    pub lags: Lags,
    /// First test sample: samples `0..split` estimate.
    pub split: usize,
}

/// What a method returns: the fitted predictor, its history (best SSE per
/// epoch or generation; empty when there is none) and its model-file JSON.
pub type Fitted = (Box<dyn Predictor>, Vec<f64>, serde_json::Value);

impl Problem<'_> {
    /// The model-file metadata of `method` for this problem.
    pub fn meta(&self, method: Method, history: &[f64]) -> ModelMeta {
        ModelMeta {
            method,
            output: self.output.into(),
            input: self.input.into(),
            source: self.data.source.clone(),
            history: history.to_vec(),
            estimation_end: Some(self.split),
            data_set: Some(self.data.display_name().to_string()),
            ..ModelMeta::default()
        }
    }

    /// The model file of `model` with `meta`, as JSON.
    pub fn file_json(&self, model: AnyModel, meta: ModelMeta) -> serde_json::Value {
        serde_json::to_value(ModelFile::new(model, meta)).unwrap_or(serde_json::Value::Null)
    }

    /// The model file of `model` for this problem, as JSON.
    pub fn model_json(
        &self,
        method: Method,
        model: AnyModel,
        history: &[f64],
    ) -> serde_json::Value {
        self.file_json(model, self.meta(method, history))
    }
}
