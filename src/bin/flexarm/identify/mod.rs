//! `flexarm identify`: fit a model to one input-output pair of a CSV data
//! set, validate it (OSA, MPO, correlation tests; `engine::validation`) and
//! write the JSON report of docs/interfaces.md to `--report` or stdout, and the
//! model file (`engine::ident::ModelFile`) to `--model-out`.
//!
//! The record is split at `round(split · N)`: samples before it estimate,
//! the rest are held out for testing. Every method is one arm of
//! [`MethodConfig`]: its options become a validated configuration before
//! the data are read (`nn::config`, `ga::config`, through the engine's
//! settings tables, as the page's fields), and its fit returns the fitted
//! predictor, its history (best SSE per epoch or generation) and its
//! model-file JSON ([`Fitted`]).
//!
//! Files: `problem` (what every method shares: the lag options, the
//! validated [`Problem`]), `nn` (mlp, rbf) and `ga`, which depend on
//! `problem` only; this file reads the data, builds the problem and
//! dispatches. Every refusal names the option, its unit and range.

mod ga;
mod nn;
mod problem;

use std::path::{Path, PathBuf};

use flexarm::engine::data::{DataSet, ImportOptions};
use flexarm::engine::ga::ArxGaConfig;
use flexarm::engine::ident::arx::fit_least_squares;
use flexarm::engine::ident::input::Columns;
use flexarm::engine::ident::settings::{NETWORK_SEED, lags_from_text};
use flexarm::engine::ident::{AnyModel, IdentError, Method};
use flexarm::engine::model::Lags;
use flexarm::engine::validation::uncertainty::arx_coefficient_errors;
use flexarm::engine::validation::{Report, evaluate};

use ga::GaArgs;
use nn::{NnArgs, NnConfig};
use problem::{Fitted, ModelArgs, Problem, report};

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
    pub nn: Box<NnArgs>,
    /// Options of the ga method.
    #[command(flatten)]
    pub ga: Box<GaArgs>,
}

/// The validated configuration of the chosen method.
enum MethodConfig {
    Ls,
    Nn(NnConfig),
    Ga(ArxGaConfig),
}

/// Checks the method's options (before any data are read: a refused
/// option is reported at once), the lags among them.
fn method_config(args: &IdentifyArgs, method: Method) -> Result<(Lags, MethodConfig), String> {
    let m = &args.model;
    if method.is_network() {
        // The network's configuration holds the lags (and their refusals).
        let cfg = nn::config(&args.nn, m, method)?;
        return Ok((cfg.lags(), MethodConfig::Nn(cfg)));
    }
    let lags = lags_from_text(&|k| m.text(k)).map_err(|e| report(&e));
    let method = match method {
        Method::Ga => ga::config(&args.ga, m).map(MethodConfig::Ga),
        // ls is deterministic: --seed is not used, but still a seed.
        _ => match m.text("seed").map(|t| NETWORK_SEED.parse(&t)) {
            Some(Err(e)) => Err(report(&[e])),
            _ => Ok(MethodConfig::Ls),
        },
    };
    match (lags, method) {
        (Ok(lags), Ok(method)) => Ok((lags, method)),
        (Err(a), Err(b)) => Err(format!("{a}\n{b}")),
        (Err(e), _) | (_, Err(e)) => Err(e),
    }
}

/// Checks the options against the data; every error names the option.
fn problem<'a>(
    args: &'a IdentifyArgs,
    data: &'a DataSet,
    lags: Lags,
) -> Result<Problem<'a>, String> {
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
    let option = |e: IdentError| {
        let options = match &e {
            IdentError::NoColumn { name, .. } if *name == args.input => "option '--input'",
            IdentError::NoColumn { .. } => "option '--output'",
            IdentError::SameColumn { .. } => "options '--input' and '--output'",
            IdentError::BadSplit { .. } => "option '--split'",
            _ => "option '--data'",
        };
        format!("{options}: '{}': {e}", args.data.display())
    };
    let ident = Columns::choose(data, &args.input, &args.output, args.split)
        .and_then(|c| c.with_lags(lags))
        .map_err(option)?;
    Ok(Problem {
        data,
        input: &args.input,
        output: &args.output,
        u: ident.u,
        y: ident.y,
        lags,
        split: ident.estimation.1,
    })
}

/// `ls`: least-squares ARX on the estimation part (the reference).
fn fit_ls(p: &Problem<'_>) -> Result<Fitted, String> {
    let model =
        fit_least_squares(p.u, p.y, p.lags, 0..p.split).map_err(|e| format!("method 'ls': {e}"))?;
    let json = p.model_json(Method::Ls, AnyModel::Arx(model.clone()), &[]);
    Ok((Box::new(model), Vec::new(), json))
}

/// Runs `flexarm identify`.
pub fn run(args: IdentifyArgs) -> Result<(), String> {
    let kind: Method = args
        .method
        .parse()
        .map_err(|e| format!("option '--method': {e}"))?;
    let (lags, method) = method_config(&args, kind)?;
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
    let problem = problem(&args, &data, lags)?;

    let (model, history, model_json) = match &method {
        MethodConfig::Ls => fit_ls(&problem)?,
        MethodConfig::Nn(cfg) => nn::fit_nn(&problem, cfg)?,
        MethodConfig::Ga(cfg) => ga::fit_ga(&problem, cfg)?,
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
    let mut out = Report::new(kind, problem.output, problem.input, lags, &eval, history);
    out.model = model_json.get("model").cloned();
    if kind == Method::Ls {
        // Standard errors of the least-squares coefficients (refitted: cheap).
        out.coefficients = fit_least_squares(problem.u, problem.y, lags, 0..problem.split)
            .ok()
            .and_then(|m| arx_coefficient_errors(&m, problem.u, problem.y, 0..problem.split).ok());
    }
    // Every linear model reports its stability margin.
    if let Some(AnyModel::Arx(arx)) = out
        .model
        .clone()
        .and_then(|v| serde_json::from_value::<AnyModel>(v).ok())
    {
        out.max_pole_modulus = Some(arx.max_pole_modulus());
    }

    let report_text = serde_json::to_string_pretty(&out)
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
