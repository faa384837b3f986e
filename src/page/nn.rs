//! The NN section's kept settings (kept as `nn.*`, linked as `nn-*`,
//! `flexarm identify`'s option names): the lags, the network type, the
//! MLP's layers, neurons and activations per hidden layer, trainer, starts
//! and epochs, the RBF network's centres and width, the polynomial NARX
//! model's degree, terms and criterion (FROLS), and the section's
//! data chooser ([`DATA`]). The hidden layers are a count (`layers`, 3 to
//! 5 with input and output) and one neuron count and activation per
//! hidden layer (`hidden-1`, `activation-1`, …), where the CLI writes the
//! lists `--hidden 8,8 --activation tanh,logistic`.

use super::data::{self, DataRows};
use super::kept::{Kept, Kind, Section, choice, fixed, kept, number, row};
use crate::engine::ident::frols::FROLS_FIELDS;
use crate::engine::ident::settings::{LAG_FIELDS, MLP_FIELDS, NEURONS as NEURON_ROWS, RBF_FIELDS};
use crate::engine::ident::{
    Activation, CentreSelection, Criterion, InitKind, Selection, TrainerKind, Training,
};

crate::engine::core::choice::choice! {
    /// The model the section trains: a network, or the polynomial NARX
    /// model of FROLS (the other nonlinear model a course meets).
    pub enum NetKind: "network type" {
        Mlp = "mlp" => "Multilayer perceptron",
        Rbf = "rbf" => "Radial basis functions",
        Poly = "frols" => "Polynomial NARX (FROLS)",
    }
}

pub static SECTION: Section = Section {
    key: "nn",
    prefix: "nn-",
};

pub static DATA: DataRows = data::rows(&SECTION);

/// The model type (the CLI's `--method mlp|rbf|frols`, [`NetKind`]'s keys),
/// the layer count, and whether the RBF network is pure Gaussian (the page
/// keeps whether its linear terms are there, the CLI names their absence).
const METHOD: &[(&str, &str)] = &[
    ("mlp", "\"mlp\""),
    ("rbf", "\"rbf\""),
    ("frols", "\"frols\""),
];
const LAYER_COUNTS: &[(&str, &str)] = &[("3", "3"), ("4", "4"), ("5", "5")];
const PURE_GAUSSIAN: &[(&str, &str)] = &[("false", "true"), ("true", "false")];

pub static NY: Kept = kept(&SECTION, "ny", "ny", Kind::Lag(row(LAG_FIELDS, "ny")));
pub static NU: Kept = kept(&SECTION, "nu", "nu", Kind::Lag(row(LAG_FIELDS, "nu")));
pub static DELAY: Kept = number(&SECTION, "delay", row(LAG_FIELDS, "delay"));
pub static KIND: Kept = fixed(&SECTION, "kind", "method", &METHOD);
pub static LAYERS: Kept = fixed(&SECTION, "layers", "layers", &LAYER_COUNTS);
/// The neurons of each hidden layer.
pub static NEURONS: [Kept; 3] = [
    kept(
        &SECTION,
        "neurons1",
        "hidden-1",
        Kind::Number(&NEURON_ROWS[0]),
    ),
    kept(
        &SECTION,
        "neurons2",
        "hidden-2",
        Kind::Number(&NEURON_ROWS[1]),
    ),
    kept(
        &SECTION,
        "neurons3",
        "hidden-3",
        Kind::Number(&NEURON_ROWS[2]),
    ),
];
/// The activation of each hidden layer.
pub static ACTIVATIONS: [Kept; 3] = [
    activation("activation1", "activation-1"),
    activation("activation2", "activation-2"),
    activation("activation3", "activation-3"),
];

const fn activation(key: &'static str, name: &'static str) -> Kept {
    choice(
        &SECTION,
        key,
        name,
        &Activation::CHOICES,
        Activation::Tanh.key(),
    )
}

pub static TRAINER: Kept = choice(
    &SECTION,
    "trainer",
    "trainer",
    &TrainerKind::CHOICES,
    TrainerKind::LevenbergMarquardt.key(),
);
pub static INIT: Kept = choice(
    &SECTION,
    "init",
    "init",
    &InitKind::CHOICES,
    InitKind::LeastSquares.key(),
);
pub static SELECTION: Kept = choice(
    &SECTION,
    "selection",
    "selection",
    &Selection::CHOICES,
    Selection::FreeRun.key(),
);
pub static TRAINING: Kept = choice(
    &SECTION,
    "training",
    "training",
    &Training::CHOICES,
    Training::FreeRun.key(),
);
pub static STARTS: Kept = number(&SECTION, "starts", row(MLP_FIELDS, "starts"));
pub static EPOCHS: Kept = number(&SECTION, "epochs", row(MLP_FIELDS, "epochs"));
pub static MAX_FAIL: Kept = number(&SECTION, "max_fail", row(MLP_FIELDS, "max-fail"));
/// The network seed, the MLP's and the RBF network's alike.
pub static SEED: Kept = number(&SECTION, "seed", row(MLP_FIELDS, "seed"));
pub static CENTRES: Kept = number(&SECTION, "centres", row(RBF_FIELDS, "centres"));
pub static CENTRE_SELECTION: Kept = choice(
    &SECTION,
    "centre_selection",
    "centre-selection",
    &CentreSelection::CHOICES,
    CentreSelection::Ols.key(),
);
pub static RBF_LINEAR: Kept = fixed(&SECTION, "rbf_linear", "pure-gaussian", &PURE_GAUSSIAN);
pub static WIDTH: Kept = number(&SECTION, "width", row(RBF_FIELDS, "width"));
pub static DEGREE: Kept = number(&SECTION, "degree", row(FROLS_FIELDS, "degree"));
/// FROLS's number of terms: 0 lets the criterion choose.
pub static TERMS: Kept = number(&SECTION, "terms", row(FROLS_FIELDS, "terms"));
pub static MAX_TERMS: Kept = number(&SECTION, "max_terms", row(FROLS_FIELDS, "max-terms"));
pub static CRITERION: Kept = choice(
    &SECTION,
    "criterion",
    "criterion",
    &Criterion::CHOICES,
    Criterion::Aic.key(),
);

/// The section's rows (its data chooser's apart, [`DATA`]), in the order
/// a link lists them.
pub static ROWS: [&Kept; 27] = [
    &NY,
    &NU,
    &DELAY,
    &KIND,
    &LAYERS,
    &NEURONS[0],
    &NEURONS[1],
    &NEURONS[2],
    &ACTIVATIONS[0],
    &ACTIVATIONS[1],
    &ACTIVATIONS[2],
    &TRAINER,
    &INIT,
    &SELECTION,
    &TRAINING,
    &STARTS,
    &EPOCHS,
    &MAX_FAIL,
    &SEED,
    &CENTRES,
    &CENTRE_SELECTION,
    &RBF_LINEAR,
    &WIDTH,
    &DEGREE,
    &TERMS,
    &MAX_TERMS,
    &CRITERION,
];

/// The data chooser's rows of the section.
pub static DATA_ROWS: [&Kept; 4] = DATA.all();

#[cfg(test)]
mod tests {
    use super::*;
    use crate::page::kept::quote;

    /// The method's options are the network types, by key.
    #[test]
    fn methods_are_the_network_kinds() {
        let keys: Vec<_> = NetKind::ALL.iter().map(|k| k.key()).collect();
        let names: Vec<_> = METHOD.iter().map(|o| o.0).collect();
        assert_eq!(names, keys);
        for (name, json) in METHOD {
            assert_eq!(*json, quote(name));
        }
    }
}
