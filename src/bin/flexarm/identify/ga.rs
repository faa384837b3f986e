//! `flexarm identify --method ga`: the GA options, read into the job the
//! identify command runs (`engine::jobs`: `ga::ArxGa`, Sheffield-toolbox GA
//! on ARX models, seed eq. 13; with --lowest-order, `ga::OrderSearch`, the
//! page's "Best of attempted orders").
//!
//! The model is ARX with ny = nu = --order (the --ny / --nu options are not
//! used by this method) and the input delay of --delay. The fit runs on the
//! estimation part; the report's history is the best SSE (data units) after
//! each generation. Defaults are the engine's (`ArxGaConfig::default`) and
//! the page's: pole coding, free-run fitness, refinement on.

use flexarm::engine::core::choice::ParseChoiceError;
use flexarm::engine::ga::ArxGaConfig;
use flexarm::engine::ga::forms::ga_from_text;
use flexarm::engine::ga::settings::{BOUNDS, LOWEST_ORDER, ga_field};
use flexarm::engine::ident::arx::{Coding, Fitness};
use flexarm::engine::jobs::JobKind;

use super::problem::{ModelArgs, method_help, report};

fn help(key: &str) -> String {
    if key == "mutation-rate" {
        let f = ga_field(key);
        return format!("GA: {} [{}]", f.help, f.range());
    }
    method_help("GA", ga_field(key))
}

/// Options of the ga method: choices and switches parsed here, numbers as
/// raw text read through `ga::settings`.
#[derive(clap::Args, Clone, Debug)]
pub struct GaArgs {
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = help("population"))]
    pub population: Option<String>,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = help("generations"))]
    pub generations: Option<String>,
    #[arg(long, value_name = "F", allow_hyphen_values = true, help = help("generation-gap"))]
    pub generation_gap: Option<String>,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = help("precision"))]
    pub precision: Option<String>,
    #[arg(long, value_name = "K", allow_hyphen_values = true, help = help("order"))]
    pub order: Option<String>,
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
    #[arg(long, value_name = "LO,HI", allow_hyphen_values = true, help = format!(
        "GA, --coding coefficients: search interval LO,HI of every whitened coordinate, in units of the RMS-normalised estimation output's norm ‖y‖ [each {}, LO < HI, default -1,1, which contains the least-squares fit]",
        BOUNDS[0].range()
    ))]
    pub bounds: Option<String>,
    /// GA: memetic refinement: Levenberg–Marquardt iterations on the best
    /// individual every --refine-every generations (true) or none (false).
    #[arg(long, value_name = "BOOL", default_value_t = true, action = clap::ArgAction::Set)]
    pub refine: bool,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = help("refine-every"))]
    pub refine_every: Option<String>,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = help("refine-iterations"))]
    pub refine_iterations: Option<String>,
    /// GA, --coding poles: start one individual at the poles of the
    /// least-squares ARX fit of the same order (reflected into the unit
    /// circle if unstable) (true) or start all at random (false).
    #[arg(long, value_name = "BOOL", default_value_t = true, action = clap::ArgAction::Set)]
    pub ls_start: bool,
    /// GA: Gray-code the chromosomes (true) or plain binary (false).
    #[arg(long, value_name = "BOOL", default_value_t = true, action = clap::ArgAction::Set)]
    pub gray: bool,
    #[arg(long, value_name = "SP", allow_hyphen_values = true, help = help("selective-pressure"))]
    pub selective_pressure: Option<String>,
    #[arg(long, value_name = "P", allow_hyphen_values = true, help = help("crossover-rate"))]
    pub crossover_rate: Option<String>,
    #[arg(long, value_name = "P", allow_hyphen_values = true, help = help("mutation-rate"))]
    pub mutation_rate: Option<String>,
    /// GA: best of attempted orders: fit every order from K to --order
    /// (same settings and seed) and keep the one of lowest AIC.
    #[arg(long, value_name = "K", allow_hyphen_values = true, help = lowest_help())]
    pub lowest_order: Option<String>,
}

/// `--lowest-order`'s help: its row's, without a default (absent = one order).
fn lowest_help() -> String {
    format!(
        "GA: best of attempted orders: fit every order from K to --order (same settings and seed) and keep the one of lowest AIC [{}; absent: --order only]",
        LOWEST_ORDER.range()
    )
}

impl GaArgs {
    /// The text of option `key` of the table, if given.
    fn text(&self, key: &str) -> Option<String> {
        match key {
            "population" => self.population.clone(),
            "generations" => self.generations.clone(),
            "generation-gap" => self.generation_gap.clone(),
            "precision" => self.precision.clone(),
            "order" => self.order.clone(),
            "bounds" => self.bounds.clone(),
            "refine-every" => self.refine_every.clone(),
            "refine-iterations" => self.refine_iterations.clone(),
            "selective-pressure" => self.selective_pressure.clone(),
            "crossover-rate" => self.crossover_rate.clone(),
            "mutation-rate" => self.mutation_rate.clone(),
            _ => None,
        }
    }
}

/// The validated job of these options (the input delay and the seed from
/// `m`); the numbers are read by the engine's `ga::forms`, as the page's
/// fields are.
pub fn config(args: &GaArgs, m: &ModelArgs) -> Result<JobKind, String> {
    let coding: Coding = args
        .coding
        .parse()
        .map_err(|e: ParseChoiceError| format!("option '--coding': {e}"))?;
    let fitness: Fitness = match &args.fitness {
        Some(text) => text
            .parse()
            .map_err(|e: ParseChoiceError| format!("option '--fitness': {e}"))?,
        None => coding.default_fitness(),
    };
    let mut base = ArxGaConfig {
        coding,
        fitness,
        refine: args.refine,
        ls_start: args.ls_start,
        ..ArxGaConfig::default()
    };
    base.ga.gray = args.gray;
    let text = |k: &str| args.text(k).or_else(|| m.text(k));
    let cfg = ga_from_text(&text, &base).map_err(|e| report(&e))?;
    cfg.validate().map_err(|e| format!("method 'ga': {e}"))?;
    match &args.lowest_order {
        None => Ok(JobKind::Ga(cfg)),
        Some(text) => {
            let lowest = LOWEST_ORDER.parse(text).map_err(|e| report(&[e]))? as usize;
            Ok(JobKind::GaOrders { cfg, lowest })
        }
    }
}
