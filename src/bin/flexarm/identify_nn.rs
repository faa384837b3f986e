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
//! MLP defaults (`MlpConfig::default`): 5 tanh neurons, Levenberg–Marquardt,
//! 100 epochs, 6 validation failures, `--init ls` (the least-squares start)
//! and `--selection one-step`. With lags adequate to the arm's modes (e.g.
//! `--ny 10 --nu 10` for end acceleration) they free-run the default FD
//! data's test half as well as `--method ls` (tests/integration/identification.rs).
//! The model file's meta records `init` and `selection`, the model's
//! `source` (also in the report) the epoch whose weights were kept.

use flexarm::engine::ident::{
    Activation, AnyModel, CentreSelection, InitKind, MlpConfig, MlpTrainer, NnError, RbfConfig,
    Selection, TrainerKind, fit_rbf,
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
    /// MLP: the validation-row error that keeps the best weights and stops
    /// early, one-step (one-step-ahead SSE) or free-run (model predicted
    /// output SSE).
    #[arg(long, value_name = "one-step|free-run", default_value = "one-step")]
    pub selection: String,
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
    /// RBF: centre selection, kmeans or ols (orthogonal least squares).
    #[arg(long, value_name = "kmeans|ols", default_value = "kmeans")]
    pub centre_selection: String,
    /// RBF: Gaussian width σ in normalised units (≥ 0; 0 = auto, three times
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
    let cfg = MlpConfig {
        lags: p.lags,
        hidden,
        activations,
        trainer,
        init,
        selection,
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
    })
}

/// Fits the `mlp` or `rbf` model on the estimation part of `p`.
pub fn fit_nn(p: &Problem<'_>, a: &NnArgs, method: &str) -> Result<Fitted, String> {
    match method {
        "mlp" => {
            let cfg = mlp_config(a, p)?;
            let mut trainer =
                MlpTrainer::new(p.u, p.y, &cfg, 0..p.split).map_err(|e| nn_error("mlp", e))?;
            let reports = trainer.run();
            if let Some(last) = reports.last()
                && let Some(stop) = last.stop
            {
                eprintln!(
                    "flexarm: mlp (init {}, {} selection) trained {} epochs ({stop}), kept epoch {}; training sse {:.6e}, validation sse {:.6e} (normalised units)",
                    cfg.init,
                    cfg.selection,
                    last.epoch,
                    trainer.best_epoch(),
                    last.sse,
                    last.val_sse
                );
            }
            let model = trainer.model();
            let history = trainer.history().to_vec();
            let mut meta = p.meta("mlp", &history);
            meta.trainer = Some(cfg.trainer);
            meta.init = Some(cfg.init);
            meta.selection = Some(cfg.selection);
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
