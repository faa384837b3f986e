//! `flexarm identify --method mlp|rbf`: the neural-network options, read
//! into the job the identify command runs (`engine::jobs`: `MlpFit` with
//! Levenberg–Marquardt / iRprop− / Adam, `fit_rbf` with k-means or OLS
//! centres).
//!
//! The lags come from the shared --ny, --nu, --delay. The network trains on
//! the estimation part (its last 15 % held out for early stopping); the
//! report's history is the training SSE per epoch in normalised units
//! (z-scored output), empty for rbf (no epochs: one least-squares solve).
//!
//! MLP defaults (`MlpConfig::default`, run by `MlpFit`): 5 tanh neurons,
//! Levenberg–Marquardt, `--training free-run` (100 one-step epochs, then
//! 30 free-run epochs, each phase with 6 validation failures), `--starts 3`
//! (`--init ls`: the least-squares start, plus its linear free-run
//! fine-tuning, plus 2 random starts), the winner by `--selection
//! free-run` on the last 30 % of the estimation part, least squares kept
//! where no start beats it. With lags adequate to the arm's modes (e.g.
//! `--ny 10 --nu 10` for end acceleration) they free-run the default FD
//! data's test half better than `--method ls`
//! (tests/integration/identification.rs). The model file's meta records
//! `init`, `selection`, `training` and `winner`; stderr says which won.

use flexarm::engine::ident::forms::{mlp_from_text, rbf_from_text};
use flexarm::engine::ident::settings::{MLP_FIELDS, RBF_FIELDS, field};
use flexarm::engine::ident::{
    Activation, CentreSelection, IdentError, InitKind, Method, MlpConfig, RbfConfig, Selection,
    TrainerKind, Training,
};
use flexarm::engine::jobs::JobKind;

use super::problem::{ModelArgs, method_help, report};

fn mlp_help(key: &str) -> String {
    method_help("MLP", field(MLP_FIELDS, key))
}

fn rbf_help(key: &str) -> String {
    method_help("RBF", field(RBF_FIELDS, key))
}

/// Options of the mlp and rbf methods: choices as text parsed by their
/// enums, numbers as raw text read through `ident::settings`.
#[derive(clap::Args, Clone, Debug)]
pub struct NnArgs {
    /// MLP: neurons per hidden layer, 1 to 3 comma-separated layers of
    /// 1..=256 neurons, e.g. 5 or 8,8.
    #[arg(
        long,
        value_name = "N[,N…]",
        default_value = "5",
        allow_hyphen_values = true
    )]
    pub hidden: String,
    /// MLP: hidden activation(s), tanh, logistic or linear; one for every
    /// layer or one per layer, e.g. tanh,logistic. The output is linear.
    #[arg(long, value_name = "NAME[,NAME…]", default_value = "tanh")]
    pub activation: String,
    /// MLP: trainer, lm (Levenberg–Marquardt), rprop (iRprop−) or adam.
    #[arg(long, value_name = "lm|rprop|adam", default_value = "lm")]
    pub trainer: String,
    /// MLP: initial weights, ls (least-squares start: the network begins as
    /// the least-squares ARX of the same lags, the other neurons random) or
    /// random (Nguyen–Widrow).
    #[arg(long, value_name = "ls|random", default_value = "ls")]
    pub init: String,
    /// MLP: the validation-row error that keeps the best weights of the
    /// free-run phase and picks the winning start, free-run (model
    /// predicted output SSE) or one-step (one-step-ahead SSE).
    #[arg(long, value_name = "free-run|one-step", default_value = "free-run")]
    pub selection: String,
    /// MLP: what training minimises, free-run (one-step, then fine-tuning
    /// on the free-run error) or one-step (one-step-ahead error only).
    #[arg(long, value_name = "free-run|one-step", default_value = "free-run")]
    pub training: String,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = mlp_help("starts"))]
    pub starts: Option<String>,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = mlp_help("free-run-epochs"))]
    pub free_run_epochs: Option<String>,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = mlp_help("epochs"))]
    pub epochs: Option<String>,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = mlp_help("max-fail"))]
    pub max_fail: Option<String>,
    #[arg(long, value_name = "R", allow_hyphen_values = true, help = mlp_help("learning-rate"))]
    pub learning_rate: Option<String>,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = rbf_help("centres"))]
    pub centres: Option<String>,
    /// RBF: centre selection, ols (orthogonal least squares) or kmeans.
    #[arg(long, value_name = "ols|kmeans", default_value = "ols")]
    pub centre_selection: String,
    /// RBF: the pure Gaussian network, without the linear ARX terms beside
    /// the Gaussian units.
    #[arg(long)]
    pub pure_gaussian: bool,
    #[arg(long, value_name = "W", allow_hyphen_values = true, help = rbf_help("width"))]
    pub width: Option<String>,
}

impl NnArgs {
    /// The text of option `key` of the tables, if given.
    fn text(&self, key: &str) -> Option<String> {
        match key {
            "hidden" => Some(self.hidden.clone()),
            "starts" => self.starts.clone(),
            "free-run-epochs" => self.free_run_epochs.clone(),
            "epochs" => self.epochs.clone(),
            "max-fail" => self.max_fail.clone(),
            "learning-rate" => self.learning_rate.clone(),
            "centres" => self.centres.clone(),
            "width" => self.width.clone(),
            _ => None,
        }
    }
}

fn nn_error(method: &str, e: IdentError) -> String {
    format!("method '{method}': {e}")
}

/// Parses "tanh" (for every layer) or one name per layer.
fn parse_activations(text: &str, layers: usize) -> Result<Vec<Activation>, String> {
    let acts: Vec<Activation> = text
        .split(',')
        .map(|s| {
            s.parse::<Activation>()
                .map_err(|e| format!("option '--activation': {e}"))
        })
        .collect::<Result<_, _>>()?;
    match acts.len() {
        1 => Ok(vec![acts[0]; layers]),
        n if n == layers => Ok(acts),
        n => Err(format!(
            "option '--activation' gives {n} activations for {layers} hidden layers; give one, or one per layer"
        )),
    }
}

fn choice<T: std::str::FromStr<Err: std::fmt::Display>>(
    option: &str,
    text: &str,
) -> Result<T, String> {
    text.parse()
        .map_err(|e| format!("option '--{option}': {e}"))
}

/// The validated configuration of `method` (MLP or RBF) from these
/// options; the numbers are read by the engine's `ident::forms`, as the
/// page's fields are.
pub fn config(a: &NnArgs, m: &ModelArgs, method: Method) -> Result<JobKind, String> {
    let text = |k: &str| a.text(k).or_else(|| m.text(k));
    if method == Method::Rbf {
        let base = RbfConfig {
            selection: choice::<CentreSelection>("centre-selection", &a.centre_selection)?,
            linear: !a.pure_gaussian,
            ..RbfConfig::default()
        };
        return rbf_from_text(&text, &base)
            .map(JobKind::Rbf)
            .map_err(|e| report(&e));
    }
    let base = MlpConfig {
        trainer: choice::<TrainerKind>("trainer", &a.trainer)?,
        init: choice::<InitKind>("init", &a.init)?,
        selection: choice::<Selection>("selection", &a.selection)?,
        training: choice::<Training>("training", &a.training)?,
        ..MlpConfig::default()
    };
    let mut cfg = mlp_from_text(&text, &base).map_err(|e| report(&e))?;
    cfg.activations = parse_activations(&a.activation, cfg.hidden.len())?;
    cfg.validate().map_err(|e| nn_error("mlp", e))?;
    Ok(JobKind::Mlp(cfg))
}
