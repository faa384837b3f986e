//! `flexarm identify --method ga`: the GA options and the fit the identify
//! command calls (`engine::ga::ArxGa`, Sheffield-toolbox GA on ARX
//! coefficients, seed eq. 13).
//!
//! The model is ARX with ny = nu = --order (the --ny / --nu options are not
//! used by this method) and the input delay of --delay. The fit runs on the
//! estimation part; the report's history is the best SSE (data units) after
//! each generation. Defaults are the engine's (`ArxGaConfig::default`) and
//! the page's: pole coding, free-run fitness, refinement on.

use flexarm::engine::ga::{ArxGa, ArxGaConfig, Coding, Fitness, GaConfig, GaError};
use flexarm::engine::ident::AnyModel;

use super::identify::{Fitted, Problem};

/// Options of the ga method.
#[derive(clap::Args, Clone, Debug)]
pub struct GaArgs {
    /// GA: number of individuals (2..=100000).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 40,
        allow_negative_numbers = true
    )]
    pub population: usize,
    /// GA: maximum number of generations (1..=10000000).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 100,
        allow_negative_numbers = true
    )]
    pub generations: usize,
    /// GA: generation gap, the fraction of the population replaced by
    /// offspring each generation (0 < F ≤ 1).
    #[arg(
        long,
        value_name = "F",
        default_value_t = 0.9,
        allow_negative_numbers = true
    )]
    pub generation_gap: f64,
    /// GA: binary precision, bits per coefficient (1..=52).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 20,
        allow_negative_numbers = true
    )]
    pub precision: u32,
    /// GA: order of the ARX model, ny = nu = K (1..=50).
    #[arg(
        long,
        value_name = "K",
        default_value_t = 4,
        allow_negative_numbers = true
    )]
    pub order: usize,
    /// GA: what the chromosome codes: poles (the poles of A(q), stable by
    /// construction, with the numerator B solved by least squares for each
    /// candidate) or coefficients (the Sheffield classic: all ARX
    /// coefficients, searched in whitened coordinates).
    #[arg(long, value_name = "poles|coefficients", default_value = "poles")]
    pub coding: String,
    /// GA: error minimised: osa (one-step-ahead SSE, seed eq. 13) or mpo
    /// (free-run / output-error SSE) [default: mpo with --coding poles, osa
    /// with --coding coefficients].
    #[arg(long, value_name = "osa|mpo")]
    pub fitness: Option<String>,
    /// GA, --coding coefficients: search interval LO,HI of every whitened
    /// coordinate, in units of the RMS-normalised estimation output's norm
    /// ‖y‖ (default -1,1, which contains the least-squares fit).
    #[arg(long, value_name = "LO,HI", allow_hyphen_values = true)]
    pub bounds: Option<String>,
    /// GA: memetic refinement: Levenberg–Marquardt iterations on the best
    /// individual every --refine-every generations (true) or none (false).
    #[arg(long, value_name = "BOOL", default_value_t = true, action = clap::ArgAction::Set)]
    pub refine: bool,
    /// GA: generations between refinements (1..=10000).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 10,
        allow_negative_numbers = true
    )]
    pub refine_every: usize,
    /// GA: Levenberg–Marquardt iterations per refinement (1..=10000).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 5,
        allow_negative_numbers = true
    )]
    pub refine_iterations: usize,
    /// GA, --coding poles: start one individual at the poles of the
    /// least-squares ARX fit of the same order (reflected into the unit
    /// circle if unstable) (true) or start all at random (false).
    #[arg(long, value_name = "BOOL", default_value_t = true, action = clap::ArgAction::Set)]
    pub ls_start: bool,
    /// GA: Gray-code the chromosomes (true) or plain binary (false).
    #[arg(long, value_name = "BOOL", default_value_t = true, action = clap::ArgAction::Set)]
    pub gray: bool,
    /// GA: selective pressure of linear ranking (1..=2).
    #[arg(
        long,
        value_name = "SP",
        default_value_t = 2.0,
        allow_negative_numbers = true
    )]
    pub selective_pressure: f64,
    /// GA: crossover probability per pair (0..=1).
    #[arg(
        long,
        value_name = "P",
        default_value_t = 0.7,
        allow_negative_numbers = true
    )]
    pub crossover_rate: f64,
    /// GA: mutation probability per bit (0..=1; default 0.7 / chromosome length).
    #[arg(long, value_name = "P", allow_negative_numbers = true)]
    pub mutation_rate: Option<f64>,
}

/// The option a config field comes from.
fn option_of(field: &str) -> String {
    format!("--{}", field.replace('_', "-"))
}

/// Parses "LO,HI" (two finite numbers, LO < HI).
fn parse_bounds(text: &str) -> Result<(f64, f64), String> {
    let bad = || {
        format!(
            "option '--bounds' is '{text}'; expected LO,HI: two finite numbers with LO < HI (whitened coordinates, in units of ‖y‖)"
        )
    };
    let (lo, hi) = text.split_once(',').ok_or_else(bad)?;
    let lo: f64 = lo.trim().parse().map_err(|_| bad())?;
    let hi: f64 = hi.trim().parse().map_err(|_| bad())?;
    if lo.is_finite() && hi.is_finite() && lo < hi {
        Ok((lo, hi))
    } else {
        Err(bad())
    }
}

/// The validated engine configuration of these options.
pub fn config(args: &GaArgs, delay: usize, seed: u64) -> Result<ArxGaConfig, String> {
    let coding: Coding = args
        .coding
        .parse()
        .map_err(|e: GaError| format!("option '--coding': {e}"))?;
    let fitness: Fitness = match &args.fitness {
        Some(text) => text
            .parse()
            .map_err(|e: GaError| format!("option '--fitness': {e}"))?,
        None => coding.default_fitness(),
    };
    let bounds = match &args.bounds {
        Some(text) => parse_bounds(text)?,
        None => ArxGaConfig::default().bounds,
    };
    let cfg = ArxGaConfig {
        ga: GaConfig {
            population: args.population,
            generations: args.generations,
            generation_gap: args.generation_gap,
            precision: args.precision,
            gray: args.gray,
            selective_pressure: args.selective_pressure,
            crossover_rate: args.crossover_rate,
            mutation_rate: args.mutation_rate,
            seed,
        },
        order: args.order,
        delay,
        coding,
        fitness,
        bounds,
        refine: args.refine,
        refine_every: args.refine_every,
        refine_iterations: args.refine_iterations,
        ls_start: args.ls_start,
    };
    cfg.validate().map_err(|e| cli_error(&e))?;
    Ok(cfg)
}

fn cli_error(e: &GaError) -> String {
    match e {
        GaError::OutOfRange { field, .. } => format!("option '{}': {e}", option_of(field)),
        _ => format!("method 'ga': {e}"),
    }
}

/// `ga`: GA-fitted ARX of order --order on the estimation part.
pub fn fit_ga(p: &Problem<'_>, args: &GaArgs) -> Result<Fitted, String> {
    let cfg = config(args, p.lags.delay, p.seed)?;
    let mut ga = ArxGa::new(p.u, p.y, 0..p.split, &cfg).map_err(|e| cli_error(&e))?;
    ga.run();
    let model = ga.model();
    let history = ga.history();
    let json = p.model_json("ga", AnyModel::Arx(model.clone()), &history);
    Ok((Box::new(model), history, json))
}
