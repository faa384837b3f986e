//! `flexarm validate --model M.json --data D.csv [--prepare R] [--report
//! R.json]`: a model file (the page's "Export model" or `identify
//! --model-out`) applied to new data, with the report of `identify`
//! (docs/interfaces.md §3.2) over the whole record as its test part.
//!
//! The data are prepared as the model's were (the recipe its file records,
//! or `--prepare R` in its place) and validated by
//! `engine::validation::fresh`, the page's "Validate on" procedure.

use std::path::PathBuf;

use flexarm::engine::ident::ModelFile;
use flexarm::engine::ident::settings::{DATA_FIELDS, field};
use flexarm::engine::validation::fresh::{FreshError, validate_on};

use crate::args::help_of;
use crate::identify::put_report;
use crate::prepare;

/// Options of `flexarm validate`.
#[derive(clap::Args)]
pub struct ValidateArgs {
    /// Model file (JSON, docs/interfaces.md §3.4).
    #[arg(long, value_name = "FILE")]
    pub model: PathBuf,
    /// Data file (either import format of docs/interfaces.md §2) with the
    /// model's input and output columns.
    #[arg(long, value_name = "FILE")]
    pub data: PathBuf,
    /// Prepare the data by this recipe instead of the model's own.
    #[arg(long, value_name = "RECIPE")]
    pub prepare: Option<String>,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = help_of(field(DATA_FIELDS, "max-lag")))]
    pub max_lag: Option<String>,
    /// Sample period of a file without a 't' column [s].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub sample_period: Option<String>,
    /// Write the JSON report here instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub report: Option<PathBuf>,
}

fn model_file(args: &ValidateArgs) -> Result<ModelFile, String> {
    let text = std::fs::read_to_string(&args.model).map_err(|e| {
        format!(
            "option '--model': cannot read '{}': {e}",
            args.model.display()
        )
    })?;
    ModelFile::from_json(&text)
        .map_err(|e| format!("option '--model': '{}': {e}", args.model.display()))
}

fn max_lag(text: Option<&str>) -> Result<usize, String> {
    let row = field(DATA_FIELDS, "max-lag");
    match text {
        None => Ok(row.default as usize),
        Some(t) => row
            .parse(t)
            .map(|v| v as usize)
            .map_err(|e| format!("--max-lag: {e}")),
    }
}

/// Runs `flexarm validate`.
pub fn run(args: ValidateArgs) -> Result<(), String> {
    let recipe = args.prepare.as_deref().map(prepare::recipe).transpose();
    let (period, lag) = (
        prepare::sample_period(args.sample_period.as_deref()),
        max_lag(args.max_lag.as_deref()),
    );
    let errors: Vec<String> = [
        recipe.as_ref().err(),
        period.as_ref().err(),
        lag.as_ref().err(),
    ]
    .into_iter()
    .flatten()
    .cloned()
    .collect();
    let (Ok(given), Ok(period), Ok(max_lag)) = (recipe, period, lag) else {
        return Err(errors.join("\n"));
    };
    let file = model_file(&args)?;
    let data = prepare::read_data(&args.data, period)?;
    let out = validate_on(&file, &data, given.as_ref(), max_lag).map_err(|e| {
        let (option, path) = match &e {
            FreshError::ModelRecipe(_) => ("--model", &args.model),
            _ => ("--data", &args.data),
        };
        format!("option '{option}': '{}': {e}", path.display())
    })?;
    put_report(&out, args.report.as_deref())
}
