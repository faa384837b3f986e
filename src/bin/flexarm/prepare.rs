//! `flexarm prepare --data IN --prepare RECIPE [--out OUT]`: a data file
//! prepared by a recipe (`engine::data::prepare`: remove mean, detrend,
//! band-pass, decimate, delay) and written as CSV whose first line records
//! the recipe (`# prepared: …`, docs/interfaces.md §2.1 and §2.4). Also the
//! one reader of data files and recipes the other commands share
//! ([`read_data`], [`recipe`]).

use std::io::Write;
use std::path::{Path, PathBuf};

use flexarm::engine::data::prepare::Recipe;
use flexarm::engine::data::{DataSet, ImportOptions};
use flexarm::engine::ident::settings::{DATA_FIELDS, field};

/// Options of `flexarm prepare`.
#[derive(clap::Args)]
pub struct PrepareArgs {
    /// Data file (either import format of docs/interfaces.md §2).
    #[arg(long, value_name = "FILE")]
    pub data: PathBuf,
    /// The recipe, steps separated by ';': "remove mean; detrend;
    /// bandpass F1 F2 (Hz); lowpass F; highpass F; decimate Q; delay N
    /// (samples)", applied in order to every column (delay: every column but
    /// --input).
    #[arg(long, value_name = "RECIPE")]
    pub prepare: String,
    /// The input column, which a delay step leaves in place.
    #[arg(long, value_name = "COLUMN", default_value = "torque")]
    pub input: String,
    /// Sample period of a file without a 't' column [s].
    #[arg(long, value_name = "S", allow_hyphen_values = true)]
    pub sample_period: Option<String>,
    /// Write the CSV to FILE instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// The recipe of `--prepare`, or its refusal naming the option.
pub fn recipe(text: &str) -> Result<Recipe, String> {
    Recipe::parse(text).map_err(|e| format!("option '--prepare': {e}"))
}

/// `--sample-period`, checked by its row (as `identify`'s).
pub fn sample_period(text: Option<&str>) -> Result<Option<f64>, String> {
    text.map(|t| {
        field(DATA_FIELDS, "sample-period")
            .parse(t)
            .map_err(|e| format!("--sample-period: {e}"))
    })
    .transpose()
}

/// Reads a data file as `identify` does: its name becomes the data set's.
pub fn read_data(path: &Path, sample_period: Option<f64>) -> Result<DataSet, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("option '--data': cannot read '{}': {e}", path.display()))?;
    let import = ImportOptions {
        sample_period,
        ..ImportOptions::default()
    };
    let mut data = DataSet::from_csv(&text, &import)
        .map_err(|e| format!("option '--data': '{}': {e}", path.display()))?;
    data.source = format!("{} ({})", path.display(), data.source);
    data.name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    Ok(data)
}

/// `recipe` applied to `data` (`input` the input column), refusals named
/// by the option.
pub fn apply(recipe: &Recipe, data: &DataSet, input: &str) -> Result<DataSet, String> {
    recipe
        .apply(data, input)
        .map_err(|e| format!("option '--prepare': {e}"))
}

/// Runs `flexarm prepare`.
pub fn run(args: PrepareArgs) -> Result<(), String> {
    let (recipe, period) = (
        recipe(&args.prepare),
        sample_period(args.sample_period.as_deref()),
    );
    let (recipe, period) = match (recipe, period) {
        (Ok(r), Ok(p)) => (r, p),
        (Err(a), Err(b)) => return Err(format!("{a}\n{b}")),
        (Err(e), _) | (_, Err(e)) => return Err(e),
    };
    let data = read_data(&args.data, period)?;
    let csv = apply(&recipe, &data, &args.input)?.to_csv();
    match &args.out {
        Some(path) => std::fs::write(path, csv)
            .map_err(|e| format!("option '--out': cannot write '{}': {e}", path.display())),
        None => {
            let mut out = std::io::stdout().lock();
            out.write_all(csv.as_bytes())
                .and_then(|()| out.flush())
                .map_err(|e| format!("cannot write to stdout: {e}"))
        }
    }
}
