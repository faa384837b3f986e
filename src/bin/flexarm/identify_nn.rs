//! `flexarm identify --method mlp|rbf`: the neural-network options and the
//! fit the identify command calls (`engine::ident`: [`MlpTrainer`] with
//! Levenberg–Marquardt / iRprop− / Adam, [`fit_rbf`] with k-means or OLS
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

use flexarm::engine::ident::{
    Activation, AnyModel, CentreSelection, InitKind, MlpConfig, MlpFit, NnError, RbfConfig,
    Selection, TrainerKind, Training, fit_rbf,
};

use super::identify::{Fitted, Problem};

/// Options of the mlp and rbf methods.
#[derive(clap::Args, Clone, Debug)]
pub struct NnArgs {
    /// MLP: neurons per hidden layer, 1 to 3 comma-separated layers of
    /// 1..=256 neurons, e.g. 5 or 8,8.
    #[arg(long, value_name = "N[,N…]", default_value = "5")]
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
    /// MLP: number of starts (1..=10): the --init start, then seeded random ones.
    #[arg(
        long,
        value_name = "N",
        default_value_t = 3,
        allow_negative_numbers = true
    )]
    pub starts: usize,
    /// MLP: maximum epochs of the free-run phase of each start (0..=1000000).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 30,
        allow_negative_numbers = true
    )]
    pub free_run_epochs: usize,
    /// MLP: maximum number of epochs (1..=1000000).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 100,
        allow_negative_numbers = true
    )]
    pub epochs: usize,
    /// MLP: consecutive validation failures before early stopping (0 = off).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 6,
        allow_negative_numbers = true
    )]
    pub max_fail: usize,
    /// MLP (adam): step size in normalised units (> 0, ≤ 10).
    #[arg(
        long,
        value_name = "R",
        default_value_t = 0.01,
        allow_negative_numbers = true
    )]
    pub learning_rate: f64,
    /// RBF: number of Gaussian centres (1..=500).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 30,
        allow_negative_numbers = true
    )]
    pub centres: usize,
    /// RBF: centre selection, ols (orthogonal least squares) or kmeans.
    #[arg(long, value_name = "ols|kmeans", default_value = "ols")]
    pub centre_selection: String,
    /// RBF: the pure Gaussian network, without the linear ARX terms beside
    /// the Gaussian units.
    #[arg(long)]
    pub pure_gaussian: bool,
    /// RBF: Gaussian width σ in normalised units (≥ 0; 0 = auto: chosen on
    /// the last 30 % of the estimation part among 0.5, 1, 2, 3 and 5 times
    /// the mean nearest-centre distance).
    #[arg(
        long,
        value_name = "W",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub width: f64,
}

/// The command-line option of an engine field, for error messages.
fn option_of(field: &str) -> &str {
    match field {
        "hidden" | "hidden layers" => "--hidden",
        "epochs" => "--epochs",
        "max_fail" => "--max-fail",
        "starts" => "--starts",
        "free_run_epochs" => "--free-run-epochs",
        "learning_rate" => "--learning-rate",
        "centres" => "--centres",
        "width" => "--width",
        "ny + nu" => "--ny/--nu",
        _ => field,
    }
}

fn nn_error(method: &str, e: NnError) -> String {
    match &e {
        NnError::OutOfRange {
            field,
            value,
            min,
            max,
        } => format!(
            "option '{}' is {value}, outside the range {min}..={max} (method '{method}')",
            option_of(field)
        ),
        _ => format!("method '{method}': {e}"),
    }
}

/// Parses "5" or "8,8".
fn parse_hidden(text: &str) -> Result<Vec<usize>, String> {
    let bad = || {
        format!(
            "option '--hidden' is '{text}'; expected 1 to 3 comma-separated neuron counts of 1..=256, e.g. 5 or 8,8"
        )
    };
    let layers: Vec<usize> = text
        .split(',')
        .map(|s| s.trim().parse::<usize>().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    if layers.is_empty() || layers.len() > 3 || layers.iter().any(|&h| h == 0 || h > 256) {
        return Err(bad());
    }
    Ok(layers)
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

/// The validated MLP configuration of these options.
pub fn mlp_config(a: &NnArgs, p: &Problem<'_>) -> Result<MlpConfig, String> {
    let hidden = parse_hidden(&a.hidden)?;
    let activations = parse_activations(&a.activation, hidden.len())?;
    let trainer: TrainerKind = a
        .trainer
        .parse()
        .map_err(|e| format!("option '--trainer': {e}"))?;
    let init: InitKind = a
        .init
        .parse()
        .map_err(|e| format!("option '--init': {e}"))?;
    let selection: Selection = a
        .selection
        .parse()
        .map_err(|e| format!("option '--selection': {e}"))?;
    let training: Training = a
        .training
        .parse()
        .map_err(|e| format!("option '--training': {e}"))?;
    let cfg = MlpConfig {
        lags: p.lags,
        hidden,
        activations,
        trainer,
        init,
        selection,
        training,
        starts: a.starts,
        free_run_epochs: a.free_run_epochs,
        epochs: a.epochs,
        max_fail: a.max_fail,
        learning_rate: a.learning_rate,
        seed: p.seed,
        ..MlpConfig::default()
    };
    cfg.validate().map_err(|e| nn_error("mlp", e))?;
    Ok(cfg)
}

/// The validated RBF configuration of these options.
pub fn rbf_config(a: &NnArgs, p: &Problem<'_>) -> Result<RbfConfig, String> {
    let selection: CentreSelection = a
        .centre_selection
        .parse()
        .map_err(|e| format!("option '--centre-selection': {e}"))?;
    Ok(RbfConfig {
        lags: p.lags,
        centres: a.centres,
        selection,
        width: a.width,
        seed: p.seed,
        linear: !a.pure_gaussian,
    })
}

/// Fits the `mlp` or `rbf` model on the estimation part of `p`.
pub fn fit_nn(p: &Problem<'_>, a: &NnArgs, method: &str) -> Result<Fitted, String> {
    match method {
        "mlp" => {
            let cfg = mlp_config(a, p)?;
            let mut fit =
                MlpFit::new(p.u, p.y, &cfg, 0..p.split).map_err(|e| nn_error("mlp", e))?;
            let reports = fit.run();
            let (Some(model), Some(winner)) = (fit.model().cloned(), fit.winner().cloned()) else {
                return Err("method 'mlp': training did not finish".into());
            };
            if let Some(stop) = reports.last().and_then(|r| r.stop) {
                eprintln!(
                    "flexarm: mlp ({} training, {} starts) ran {} epochs (last phase: {stop}); {}",
                    cfg.training,
                    fit.starts(),
                    fit.done(),
                    winner.describe()
                );
            }
            let history = fit.history().to_vec();
            let mut meta = p.meta("mlp", &history);
            meta.trainer = Some(cfg.trainer);
            meta.init = Some(cfg.init);
            meta.selection = Some(cfg.selection);
            meta.training = Some(cfg.training);
            meta.winner = Some(winner);
            let json = p.file_json(AnyModel::Mlp(model.clone()), meta);
            Ok((Box::new(model), history, json))
        }
        "rbf" => {
            let cfg = rbf_config(a, p)?;
            let model = fit_rbf(p.u, p.y, &cfg, 0..p.split).map_err(|e| nn_error("rbf", e))?;
            let json = p.model_json("rbf", AnyModel::Rbf(model.clone()), &[]);
            Ok((Box::new(model), Vec::new(), json))
        }
        other => Err(format!(
            "option '--method' is '{other}'; expected mlp or rbf"
        )),
    }
}
