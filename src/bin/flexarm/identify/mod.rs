//! `flexarm identify`: fit a model to one input-output pair of a CSV data
//! set, validate it (OSA, MPO, correlation tests; `engine::validation`) and
//! write the JSON report of docs/interfaces.md to `--report` or stdout, and the
//! model file (`engine::ident::ModelFile`) to `--model-out`.
//!
//! The record is split at `round(split · N)`: samples before it estimate,
//! the rest are held out for testing. Every method's options become a
//! validated `engine::jobs::JobKind` before the data are read (`nn::config`,
//! `ga::config`, through the engine's settings tables, as the page's
//! fields), and every method runs as the page's worker runs it: one
//! `engine::jobs::Job` over the same `JobRequest`, whose model file is
//! written as it is (so the CLI's file is the page's, byte for byte) and
//! whose model and history the report describes.
//!
//! Files: `problem` (what every method shares: the lag options, the
//! validated [`Problem`] and its job request), `nn` (mlp, rbf) and `ga`,
//! which depend on `problem` only; this file reads the data, builds the
//! problem and runs the job. Every refusal names the option, its unit and
//! range. After the report, stderr gets the summary (each fit with its
//! horizon) and, for a linear model, the modes table
//! (`engine::validation::modes`): with `--physics` beside the analytic and
//! FD modes of the arm the data were simulated with.

mod frols;
mod ga;
mod nn;
mod problem;

use std::path::{Path, PathBuf};

use flexarm::engine::data::DataSet;
use flexarm::engine::ident::arx::fit_least_squares;
use flexarm::engine::ident::arx::uncertainty::arx_coefficient_errors;
use flexarm::engine::ident::input::Columns;
use flexarm::engine::ident::settings::{
    DATA_FIELDS, NETWORK_SEED, collect, field, lags_from_text, value,
};
use flexarm::engine::ident::{AnyModel, IdentError, Method, ModelFile};
use flexarm::engine::jobs::{Job, JobError, JobEvent, JobKind};
use flexarm::engine::model::{Lags, Predictor};
use flexarm::engine::validation::horizon::{DEFAULT_HORIZONS, horizon_rrse, parse_horizons};
use flexarm::engine::validation::modes::{
    Physics, arx_modes, mode_entries, modes_table, physics, table_text,
};
use flexarm::engine::validation::{Report, evaluate};

use crate::args::help_of;
use crate::prepare;
use flexarm::engine::signal::ExcitationKind;
use flexarm::engine::sim::params::{self, Setup};
use frols::FrolsArgs;
use ga::GaArgs;
use nn::NnArgs;
use problem::{ModelArgs, Problem, report};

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
    /// Identification method: mlp, rbf (NARX networks), ga (GA-fitted ARX),
    /// frols (polynomial NARX by forward regression with the error reduction
    /// ratio) or ls (least-squares ARX, the reference).
    #[arg(long, value_name = "METHOD", value_parser = ["mlp", "rbf", "ga", "frols", "ls"])]
    pub method: String,
    /// Input column (column1, column2, … in a headerless table).
    #[arg(long, value_name = "COLUMN", default_value = "torque")]
    pub input: String,
    /// Model structure.
    #[command(flatten)]
    pub model: ModelArgs,
    #[arg(long, value_name = "F", allow_hyphen_values = true, help = help_of(field(DATA_FIELDS, "split")))]
    pub split: Option<String>,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = help_of(field(DATA_FIELDS, "max-lag")))]
    pub max_lag: Option<String>,
    #[arg(long, value_name = "S", allow_hyphen_values = true, help = period_help())]
    pub sample_period: Option<String>,
    /// Prepare the data first by this recipe ("detrend; decimate 2"; see
    /// `flexarm prepare --help`), after any the file records; the model
    /// file records the whole recipe.
    #[arg(long, value_name = "RECIPE")]
    pub prepare: Option<String>,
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
    /// Options of the frols method.
    #[command(flatten)]
    pub frols: Box<FrolsArgs>,
    /// Prediction horizons of the report's horizon_rrse, in samples, 'inf'
    /// for the free run [1..=100000 or inf, comma separated, default
    /// 1,2,5,10,20,50,inf]
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub horizons: Option<String>,
    /// The data are a `flexarm simulate` run: list the analytic and the FD
    /// scheme's modes beside the model's. The run's ARM and SIM options as
    /// KEY=VALUE pairs, comma separated (e.g. payload=0.01,segments=40;
    /// none: the preset)
    #[arg(long, value_name = "SETTINGS", num_args = 0..=1, default_missing_value = "")]
    pub physics: Option<String>,
}

/// The simulation `--physics` names (checked before the data are read).
fn physics_setup(args: &IdentifyArgs) -> Result<Option<Setup>, String> {
    let Some(text) = &args.physics else {
        return Ok(None);
    };
    let mut pairs = Vec::new();
    for item in text.split(',').map(str::trim).filter(|t| !t.is_empty()) {
        let Some((k, v)) = item.split_once('=') else {
            return Err(format!(
                "--physics: settings must be KEY=VALUE pairs (e.g. payload=0.01,segments=40), got '{item}'"
            ));
        };
        let k = k.trim();
        if params::field(k).is_none() {
            return Err(format!(
                "--physics: '{k}' is no option of flexarm simulate (e.g. length, payload, segments, stability)"
            ));
        }
        pairs.push((k.to_string(), v.trim().to_string()));
    }
    let setup = Setup::from_text(
        |k| pairs.iter().find(|(p, _)| p == k).map(|(_, v)| v.clone()),
        ExcitationKind::default(),
    )
    .map_err(|e| {
        e.iter()
            .map(|e| format!("--physics: {}: {}", e.key, e.message))
            .collect::<Vec<_>>()
            .join("\n")
    })?;
    Ok(Some(setup))
}

/// The arm's modes of `setup` at the data's sample period `dt`.
fn physics_of(setup: Option<&Setup>, dt: f64) -> Result<Option<Physics>, String> {
    setup
        .map(|s| physics(&s.arm, s.sim.segments, s.sim.stability, dt))
        .transpose()
        .map_err(|e| format!("--physics: {e}"))
}

/// Checks the method's options (before any data are read: a refused
/// option is reported at once), the lags among them: the job to run and
/// the lags (--ny, --nu, --delay) the data are checked against.
fn method_config(args: &IdentifyArgs, method: Method) -> Result<(Lags, JobKind), String> {
    let m = &args.model;
    if method.is_network() {
        // The network's configuration holds the lags (and their refusals).
        let kind = nn::config(&args.nn, m, method)?;
        return Ok((kind.lags(), kind));
    }
    let lags = lags_from_text(&|k| m.text(k)).map_err(|e| report(&e));
    let kind = match method {
        Method::Ga => ga::config(&args.ga, m).map(Some),
        // ls and frols are deterministic: --seed is not used, but still a seed.
        _ => match m.text("seed").map(|t| NETWORK_SEED.parse(&t)) {
            Some(Err(e)) => Err(report(&[e])),
            _ => Ok(None),
        },
    };
    if method == Method::Frols {
        // The FROLS options need the lags; each of the three reports its own.
        return match (lags, kind) {
            (Ok(lags), Ok(_)) => Ok((lags, frols::config(&args.frols, lags)?)),
            (Err(a), Err(b)) => Err(format!("{a}\n{b}")),
            (Err(e), _) | (_, Err(e)) => Err(e),
        };
    }
    match (lags, kind) {
        (Ok(lags), Ok(kind)) => Ok((lags, kind.unwrap_or(JobKind::Ls(lags)))),
        (Err(a), Err(b)) => Err(format!("{a}\n{b}")),
        (Err(e), _) | (_, Err(e)) => Err(e),
    }
}

/// `--sample-period`'s help: its row's, without a default (there is none).
fn period_help() -> String {
    let row = field(DATA_FIELDS, "sample-period");
    format!(
        "The {}; nothing is guessed [{}, {}]",
        row.help,
        row.unit,
        row.range()
    )
}

/// The data options, read by their rows of [`DATA_FIELDS`] (as the page's
/// fields are): split fraction, correlation lags, sample period if given.
struct DataOptions {
    split: f64,
    max_lag: usize,
    sample_period: Option<f64>,
}

fn data_options(args: &IdentifyArgs) -> Result<DataOptions, String> {
    let text = |k: &str| match k {
        "split" => args.split.clone(),
        "max-lag" => args.max_lag.clone(),
        _ => args.sample_period.clone(),
    };
    let mut errors = Vec::new();
    let mut get = |k| value(DATA_FIELDS, k, &text, &mut errors);
    let split = get("split");
    let max_lag = get("max-lag") as usize;
    let sample_period = args.sample_period.as_ref().map(|_| get("sample-period"));
    collect(
        DataOptions {
            split,
            max_lag,
            sample_period,
        },
        errors,
    )
    .map_err(|e| report(&e))
}

/// Checks the options against the data; every error names the option.
fn problem<'a>(
    args: &'a IdentifyArgs,
    data: &'a DataSet,
    lags: Lags,
    split: f64,
) -> Result<Problem<'a>, String> {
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
    let ident = Columns::choose(data, &args.input, &args.output, split)
        .and_then(|c| c.with_lags(lags))
        .map_err(option)?;
    Ok(Problem {
        data,
        input: &args.input,
        output: &args.output,
        u: ident.u,
        y: ident.y,
        split: ident.estimation.1,
    })
}

/// Runs the job of `kind` on `p` as the page's worker does: the model
/// file's text and the file it holds.
fn fit(p: &Problem<'_>, kind: JobKind) -> Result<(String, ModelFile), String> {
    let method = kind.method();
    let refused = |e: JobError| match e {
        JobError::LowestOrder { .. } => format!("option '--lowest-order': {e}"),
        e => format!("method '{method}': {e}"),
    };
    let mut job = Job::new(p.request(kind)).map_err(refused)?;
    match job.run() {
        JobEvent::Finished {
            model_json, note, ..
        } => {
            if !note.is_empty() {
                // An RBF's note names its method already.
                let prefix = format!("{method}: ");
                let note = note.strip_prefix(&prefix).unwrap_or(&note);
                eprintln!("flexarm: {method}: {note}");
            }
            let file =
                ModelFile::from_json(&model_json).map_err(|e| format!("method '{method}': {e}"))?;
            Ok((model_json, file))
        }
        JobEvent::Failed { message } => Err(format!("method '{method}': {message}")),
        other => Err(format!("method '{method}': the job ended with {other:?}")),
    }
}

/// Runs `flexarm identify`.
pub fn run(args: IdentifyArgs) -> Result<(), String> {
    let kind: Method = args
        .method
        .parse()
        .map_err(|e| format!("option '--method': {e}"))?;
    // Every option is checked before the data are read, each refusal on
    // its own line.
    let horizons = match &args.horizons {
        None => DEFAULT_HORIZONS.to_vec(),
        Some(t) => parse_horizons(t).map_err(|e| format!("--horizons: {e}"))?,
    };
    let simulated = physics_setup(&args)?;
    let (config, options) = (method_config(&args, kind), data_options(&args));
    let recipe = args.prepare.as_deref().map(prepare::recipe).transpose();
    let errors: Vec<String> = [
        config.as_ref().err(),
        options.as_ref().err(),
        recipe.as_ref().err(),
    ]
    .into_iter()
    .flatten()
    .cloned()
    .collect();
    let (Ok((lags, method)), Ok(options), Ok(recipe)) = (config, options, recipe) else {
        return Err(errors.join("\n"));
    };
    let mut data = prepare::read_data(&args.data, options.sample_period)?;
    if let Some(recipe) = &recipe {
        data = prepare::apply(recipe, &data, &args.input)?;
    }
    let problem = problem(&args, &data, lags, options.split)?;

    let (model_text, file) = fit(&problem, method)?;
    let model_json: serde_json::Value = serde_json::from_str(&model_text)
        .map_err(|e| format!("cannot read the model file: {e}"))?;

    // The method may choose its own structure (e.g. the GA's --order): the
    // report describes the model actually fitted.
    let lags = file.model.lags();
    let eval = evaluate(
        &file.model,
        problem.u,
        problem.y,
        problem.split,
        options.max_lag,
    );
    let history = file.meta.history.clone();
    let mut out = Report::new(kind, problem.output, problem.input, lags, &eval, history);
    out.model = model_json.get("model").cloned();
    if kind == Method::Ls {
        // Standard errors of the least-squares coefficients (refitted: cheap).
        out.coefficients = fit_least_squares(problem.u, problem.y, lags, 0..problem.split)
            .ok()
            .and_then(|m| arx_coefficient_errors(&m, problem.u, problem.y, 0..problem.split).ok());
    }
    if let AnyModel::Poly(poly) = &file.model {
        out.polynomial = Some(poly.into());
    }
    out.max_pole_modulus = max_pole_modulus(&file.model);
    let horizon = horizon_rrse(&file.model, problem.u, problem.y, problem.split, &horizons);
    out.horizon_rrse = Some(horizon.clone());
    let dt = data.sample_period;
    let samples = problem.u.len();
    // Every linear model reports its modes.
    let mut table = None;
    if let AnyModel::Arx(arx) = &file.model {
        let modes = arx_modes(arx, dt, samples);
        out.modes = Some(mode_entries(&modes));
        let phys = physics_of(simulated.as_ref(), dt)?;
        table = Some(table_text(
            &modes_table(phys.as_ref(), &[modes], dt),
            &[kind.key()],
        ));
    }

    put_report(&out, args.report.as_deref())?;
    if let Some(path) = &args.model_out {
        write("--model-out", path, &model_text)?;
    }
    // Every fit names its horizon: figures of different horizons are not
    // comparable.
    let fits: Vec<String> = horizon
        .0
        .iter()
        .map(|(h, rrse)| format!("{:.2} % ({})", 100.0 * (1.0 - rrse), h.label()))
        .collect();
    eprintln!("flexarm: {kind}: test fit {}", fits.join(", "));
    if let Some(t) = table {
        eprint!("{t}");
    } else {
        eprintln!("flexarm: {kind}: a network has no poles: no modes table");
    }
    Ok(())
}

/// Every linear model reports its stability margin.
pub(crate) fn max_pole_modulus(model: &AnyModel) -> Option<f64> {
    match model {
        AnyModel::Arx(arx) => Some(arx.max_pole_modulus()),
        _ => None,
    }
}

/// Writes the report to `--report`, else to stdout.
pub(crate) fn put_report(out: &Report, path: Option<&Path>) -> Result<(), String> {
    let report_text = serde_json::to_string_pretty(out)
        .map_err(|e| format!("cannot serialise the report: {e}"))?;
    match path {
        Some(path) => write("--report", path, &report_text),
        None => {
            println!("{report_text}");
            Ok(())
        }
    }
}

fn write(option: &str, path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, format!("{text}\n"))
        .map_err(|e| format!("option '{option}': cannot write '{}': {e}", path.display()))
}
