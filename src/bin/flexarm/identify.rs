//! `flexarm identify`: fit a model to one input-output pair of a CSV data
//! set, validate it (OSA, MPO, correlation tests; `engine::validation`) and
//! write the JSON report of docs/interfaces.md to `--report` or stdout, and the
//! model file (`engine::ident::ModelFile`) to `--model-out`.
//!
//! The record is split at `round(split · N)`: samples before it estimate,
//! the rest are held out for testing. Every method is one match arm in
//! [`run`] calling a function `fn(&Problem, &MethodArgs) -> Result<Fitted, String>`:
//! it returns the fitted predictor, its history (best SSE per epoch or
//! generation) and its model-file JSON. Method-specific options live in
//! their own `#[command(flatten)]` structs ([`NnArgs`], [`GaArgs`]).
//!
//! Raw options become a validated [`Problem`] in exactly one place
//! ([`Problem::new`]); every refusal names the option, its unit and range.

use std::path::{Path, PathBuf};

use flexarm::engine::data::{DataSet, ImportOptions};
use flexarm::engine::ident::arx::fit_least_squares;
use flexarm::engine::ident::{AnyModel, ModelFile, ModelMeta};
use flexarm::engine::model::{Lags, Predictor};
use flexarm::engine::validation::uncertainty::arx_coefficient_errors;
use flexarm::engine::validation::{Report, evaluate};

/// Largest accepted `--ny`, `--nu`, `--delay` (samples).
const MAX_LAG_ORDER: usize = 100;
/// Largest accepted `--max-lag` (samples).
const MAX_CORRELATION_LAG: usize = 10_000;

/// Options of `flexarm identify`.
#[derive(clap::Args)]
pub struct IdentifyArgs {
    /// Data file: CSV with a header (the `simulate` format, `,` or `;`
    /// separated; needs `t` or --sample-period) or a headerless numeric table
    /// (whitespace, tab, `,` or `;` separated; columns column1, column2, …;
    /// needs --sample-period). Formats: docs/interfaces.md §2.
    #[arg(long, value_name = "FILE")]
    pub data: PathBuf,
    /// Output column to model, e.g. end_acceleration.
    #[arg(long, value_name = "COLUMN")]
    pub output: String,
    /// Identification method: mlp, rbf (NARX networks), ga (GA-fitted ARX)
    /// or ls (least-squares ARX, the reference).
    #[arg(long, value_name = "METHOD", value_parser = ["mlp", "rbf", "ga", "ls"])]
    pub method: String,
    /// Input column (column1, column2, … in a headerless table).
    #[arg(long, value_name = "COLUMN", default_value = "torque")]
    pub input: String,
    /// Model structure.
    #[command(flatten)]
    pub model: ModelArgs,
    /// Fraction of the samples used for estimation (0 < F < 1); the rest
    /// is the test part.
    #[arg(
        long,
        value_name = "F",
        default_value_t = 0.5,
        allow_negative_numbers = true
    )]
    pub split: f64,
    /// Largest lag of the correlation tests, samples (1..=10000).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 20,
        allow_negative_numbers = true
    )]
    pub max_lag: usize,
    /// Seed of the method's random generator (initial weights, GA population).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 1,
        allow_negative_numbers = true
    )]
    pub seed: u64,
    /// Sample period in seconds, for a file without a `t` column (always
    /// needed for a headerless table; nothing is guessed).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub sample_period: Option<f64>,
    /// Write the JSON report here instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub report: Option<PathBuf>,
    /// Write the fitted model (JSON model file) here.
    #[arg(long, value_name = "FILE")]
    pub model_out: Option<PathBuf>,
    /// Options of the mlp and rbf methods.
    #[command(flatten)]
    pub nn: NnArgs,
    /// Options of the ga method.
    #[command(flatten)]
    pub ga: GaArgs,
}

/// The NARX lag structure shared by every method.
#[derive(clap::Args)]
pub struct ModelArgs {
    /// Past outputs y(t-1)…y(t-ny), samples (0..=100).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 4,
        allow_negative_numbers = true
    )]
    pub ny: usize,
    /// Past inputs u(t-d)…u(t-d-nu+1), samples (0..=100; ny + nu ≥ 1).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 4,
        allow_negative_numbers = true
    )]
    pub nu: usize,
    /// Input delay d, samples (0..=100; 1 is the seed's form).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 1,
        allow_negative_numbers = true
    )]
    pub delay: usize,
}

// ---- mlp / rbf options (owned by the NN engineer) --------------------------
/// Options of the mlp and rbf methods (--hidden, --activation, --trainer,
/// --init, --selection, --epochs, --max-fail, --learning-rate, --centres,
/// --centre-selection, --width).
pub use super::identify_nn::NnArgs;
// ---- end of mlp / rbf options ----------------------------------------------

// ---- ga options (owned by the GA engineer) ---------------------------------
/// Options of the ga method (--population, --generations, --generation-gap,
/// --precision, --order, --fitness, --bounds).
pub use super::identify_ga::GaArgs;
// ---- end of ga options -----------------------------------------------------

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
    /// --seed.
    #[allow(dead_code)] // read by the mlp, rbf and ga arms; ls is deterministic
    pub seed: u64,
}

/// What a method returns: the fitted predictor, its history (best SSE per
/// epoch or generation; empty when there is none) and its model-file JSON.
pub type Fitted = (Box<dyn Predictor>, Vec<f64>, serde_json::Value);

impl<'a> Problem<'a> {
    /// Checks the options against the data; every error names the option.
    fn new(args: &'a IdentifyArgs, data: &'a DataSet) -> Result<Problem<'a>, String> {
        let m = &args.model;
        for (name, v) in [("--ny", m.ny), ("--nu", m.nu), ("--delay", m.delay)] {
            if v > MAX_LAG_ORDER {
                return Err(format!(
                    "option '{name}' is {v} samples, outside the range 0..={MAX_LAG_ORDER}"
                ));
            }
        }
        if m.ny + m.nu == 0 {
            return Err("options '--ny' and '--nu' are both 0: the model needs at least one lagged output or input (ny + nu ≥ 1)".into());
        }
        if !(args.split > 0.0 && args.split < 1.0) {
            return Err(format!(
                "option '--split' is {}, outside the range 0 < F < 1 (fraction of samples used for estimation)",
                args.split
            ));
        }
        if args.max_lag == 0 || args.max_lag > MAX_CORRELATION_LAG {
            return Err(format!(
                "option '--max-lag' is {} samples, outside the range 1..={MAX_CORRELATION_LAG}",
                args.max_lag
            ));
        }
        let column = |option: &str, name: &str| -> Result<&'a [f64], String> {
            data.column(name).ok_or_else(|| {
                format!(
                    "option '{option}': column '{name}' is not in {}; its columns are {}",
                    args.data.display(),
                    data.names.join(", ")
                )
            })
        };
        let u = column("--input", &args.input)?;
        let y = column("--output", &args.output)?;
        if args.input == args.output {
            return Err(format!(
                "options '--input' and '--output' both name column '{}'; they must differ",
                args.input
            ));
        }
        let n = data.len();
        let split = (args.split * n as f64).round() as usize;
        let lags = Lags {
            ny: m.ny,
            nu: m.nu,
            delay: m.delay,
        };
        if split <= lags.start() || split >= n {
            return Err(format!(
                "option '--split' {} leaves no usable estimation or test samples: {n} samples split at {split}, and the model's regressors start at sample {} (ny = {}, nu = {}, delay = {})",
                args.split,
                lags.start(),
                m.ny,
                m.nu,
                m.delay
            ));
        }
        Ok(Problem {
            data,
            input: &args.input,
            output: &args.output,
            u,
            y,
            lags,
            split,
            seed: args.seed,
        })
    }

    /// The model-file metadata of `method` for this problem.
    pub fn meta(&self, method: &str, history: &[f64]) -> ModelMeta {
        ModelMeta {
            method: method.into(),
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
    pub fn model_json(&self, method: &str, model: AnyModel, history: &[f64]) -> serde_json::Value {
        self.file_json(model, self.meta(method, history))
    }
}

/// `ls`: least-squares ARX on the estimation part (the reference).
fn fit_ls(p: &Problem<'_>) -> Result<Fitted, String> {
    let model =
        fit_least_squares(p.u, p.y, p.lags, 0..p.split).map_err(|e| format!("method 'ls': {e}"))?;
    let json = p.model_json("ls", AnyModel::Arx(model.clone()), &[]);
    Ok((Box::new(model), Vec::new(), json))
}

/// Runs `flexarm identify`.
pub fn run(args: IdentifyArgs) -> Result<(), String> {
    let text = std::fs::read_to_string(&args.data).map_err(|e| {
        format!(
            "option '--data': cannot read '{}': {e}",
            args.data.display()
        )
    })?;
    if let Some(dt) = args.sample_period
        && !(dt.is_finite() && dt > 0.0)
    {
        return Err(format!(
            "option '--sample-period' is {dt} s, outside the range > 0 s"
        ));
    }
    let options = ImportOptions {
        sample_period: args.sample_period,
        ..ImportOptions::default()
    };
    let mut data = DataSet::from_csv(&text, &options)
        .map_err(|e| format!("option '--data': '{}': {e}", args.data.display()))?;
    data.source = format!("{} ({})", args.data.display(), data.source);
    data.name = args.data.file_name().map_or_else(
        || args.data.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let problem = Problem::new(&args, &data)?;

    let (model, history, model_json) = match args.method.as_str() {
        "ls" => fit_ls(&problem)?,
        // ---- mlp / rbf (NN engineer): replace with a call like
        //      `fit_nn(&problem, &args.nn, &args.method)?` returning `Fitted`.
        "mlp" | "rbf" => super::identify_nn::fit_nn(&problem, &args.nn, &args.method)?,
        // ---- ga (GA engineer): replace with `fit_ga(&problem, &args.ga)?`.
        "ga" => super::identify_ga::fit_ga(&problem, &args.ga)?,
        other => {
            return Err(format!(
                "option '--method' is '{other}'; expected one of mlp, rbf, ga, ls"
            ));
        }
    };

    // The method may choose its own structure (e.g. the GA's --order): the
    // report describes the model actually fitted.
    let lags = model.lags();
    let eval = evaluate(
        model.as_ref(),
        problem.u,
        problem.y,
        problem.split,
        args.max_lag,
    );
    let mut report = Report::new(
        &args.method,
        problem.output,
        problem.input,
        lags,
        &eval,
        history,
    );
    report.model = model_json.get("model").cloned();
    if args.method == "ls" {
        // Standard errors of the least-squares coefficients (refitted: cheap).
        report.coefficients = fit_least_squares(problem.u, problem.y, lags, 0..problem.split)
            .ok()
            .and_then(|m| arx_coefficient_errors(&m, problem.u, problem.y, 0..problem.split).ok());
    }
    // Every linear model reports its stability margin.
    if let Some(AnyModel::Arx(arx)) = report
        .model
        .clone()
        .and_then(|v| serde_json::from_value::<AnyModel>(v).ok())
    {
        report.max_pole_modulus = Some(arx.max_pole_modulus());
    }

    let report_text = serde_json::to_string_pretty(&report)
        .map_err(|e| format!("cannot serialise the report: {e}"))?;
    match &args.report {
        Some(path) => write("--report", path, &report_text)?,
        None => println!("{report_text}"),
    }
    if let Some(path) = &args.model_out {
        let text = serde_json::to_string_pretty(&model_json)
            .map_err(|e| format!("cannot serialise the model: {e}"))?;
        write("--model-out", path, &text)?;
    }
    Ok(())
}

fn write(option: &str, path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, format!("{text}\n"))
        .map_err(|e| format!("option '{option}': cannot write '{}': {e}", path.display()))
}
