//! What every method of `flexarm identify` shares and depends on: the
//! model-structure options ([`ModelArgs`]: `--ny`, `--nu`, `--delay`,
//! `--seed`, raw text read by the engine's tables) and the validated
//! [`Problem`] (columns, lags, split) with the job request of a method on
//! it. The method files (`nn`, `ga`) import this module only.

use flexarm::engine::core::settings::Setting;
use flexarm::engine::data::DataSet;
use flexarm::engine::ident::ModelMeta;
use flexarm::engine::ident::settings::{LAG_FIELDS, NETWORK_SEED, field};
use flexarm::engine::jobs::{JobKind, JobRequest};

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
    /// First test sample: samples `0..split` estimate.
    pub split: usize,
}

impl Problem<'_> {
    /// The job of `kind` on this problem, as the page's worker gets it:
    /// the estimation part `0..split`, the metadata of the data and columns.
    pub fn request(&self, kind: JobKind) -> JobRequest {
        let meta = ModelMeta::identified(
            kind.method(),
            self.data,
            self.input,
            self.output,
            self.split,
        );
        JobRequest {
            kind,
            u: self.u.to_vec(),
            y: self.y.to_vec(),
            estimation: (0, self.split),
            meta,
        }
    }
}
