//! Model file integration tests: every model kind's file round trips
//! exactly (every number's bits), files written before `init` existed still
//! import, malformed or future files are refused with the reason, and the
//! configurations and models are plain JSON data.

use flexarm::engine::ident::arx::ArxModel;
use flexarm::engine::ident::{
    Activation, AnyModel, CentreSelection, InitKind, MlpConfig, MlpModel, MlpTrainer, ModelFile,
    ModelMeta, Normalisation, RbfConfig, Selection, TrainerKind, Training, Winner, fit_rbf,
};
use flexarm::engine::ident::{Criterion, FrolsConfig, TermCount, fit_frols};
use flexarm::engine::model::{Lags, Predictor};

use super::nn::{LAGS_11, narx_system};

fn sample_models() -> Vec<AnyModel> {
    let (u, y) = narx_system(600, 0.01, 5);
    let cfg = MlpConfig {
        lags: Lags::new(2, 3, 1),
        hidden: vec![3, 2],
        activations: vec![Activation::Tanh, Activation::Logistic],
        epochs: 5,
        ..MlpConfig::default()
    };
    let mut tr = MlpTrainer::new(&u, &y, &cfg, 0..600).unwrap();
    tr.run();
    let rbf = fit_rbf(
        &u,
        &y,
        &RbfConfig {
            lags: LAGS_11,
            centres: 6,
            selection: CentreSelection::Ols,
            ..RbfConfig::default()
        },
        0..600,
    )
    .unwrap();
    let poly = fit_frols(
        &u,
        &y,
        &FrolsConfig {
            lags: Lags::new(2, 2, 1),
            degree: 2,
            terms: TermCount::Criterion {
                criterion: Criterion::Bic,
                max: 8,
            },
        },
        0..600,
    )
    .unwrap();
    vec![
        AnyModel::Mlp(tr.model()),
        AnyModel::Rbf(rbf),
        AnyModel::Poly(poly),
        AnyModel::Arx(ArxModel {
            lags: LAGS_11,
            a: vec![0.5],
            b: vec![1.0 / 3.0],
        }),
    ]
}

fn all_numbers(m: &AnyModel) -> Vec<f64> {
    match m {
        AnyModel::Mlp(m) => {
            let n = m.normalisation;
            let mut v = m.params();
            v.extend([n.input.mean, n.input.std, n.output.mean, n.output.std]);
            v
        }
        AnyModel::Rbf(m) => {
            let n = m.normalisation;
            let mut v: Vec<f64> = m.centres.iter().chain(&m.weights).copied().collect();
            v.extend([
                m.width,
                m.bias,
                n.input.mean,
                n.input.std,
                n.output.mean,
                n.output.std,
            ]);
            v
        }
        AnyModel::Arx(m) => m.a.iter().chain(&m.b).copied().collect(),
        AnyModel::Poly(m) => m
            .theta
            .iter()
            .chain(&m.err)
            .chain(&m.curve)
            .copied()
            .collect(),
    }
}

/// Bit-exact JSON round trip of every kind of model file: every number
/// comes back with its bits (serde_json's `float_roundtrip` feature, which
/// Cargo.toml enables: without it about one 17-digit weight in ten came back
/// 1 ULP off), the files are equal and so are their predictions.
#[test]
fn model_file_round_trip_is_exact() {
    for model in sample_models() {
        let file = ModelFile::new(
            model,
            ModelMeta {
                method: flexarm::engine::ident::Method::Mlp,
                output: "end_acceleration".into(),
                input: "torque".into(),
                source: "test".into(),
                history: vec![1.0 / 7.0, 1e-300, 12345.678],
                estimation_end: Some(1000),
                trainer: Some(TrainerKind::Adam),
                init: Some(InitKind::LeastSquares),
                selection: Some(Selection::OneStep),
                data_set: Some("robot_arm.dat".into()),
                training: Some(Training::FreeRun),
                winner: Some(Winner {
                    start: Some(2),
                    init: InitKind::Random,
                    seed: 3,
                    linear_path: false,
                    output_error: false,
                    refit: false,
                    training: Some(Training::FreeRun),
                    selection: Selection::FreeRun,
                    score: 1.0 / 3.0,
                    ls_score: 0.5,
                }),
                prepared: Some("detrend; decimate 2".into()),
            },
        );
        let text = file.to_json();
        assert!(text.contains("\"format\": \"flexarm-model\""));
        let back = ModelFile::from_json(&text).unwrap();
        let (a, b) = (all_numbers(&file.model), all_numbers(&back.model));
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(
                x.to_bits(),
                y.to_bits(),
                "{}: {x} came back as {y}",
                file.model.kind()
            );
        }
        assert_eq!(back.meta, file.meta);
        assert_eq!(back.model.lags(), file.model.lags());
        assert_eq!(back.model.kind(), file.model.kind());
        assert_eq!(back, file, "{}", file.model.kind());
        let (yp, up) = ([0.1, -0.2, 0.3], [0.4, -0.5, 0.6]);
        assert_eq!(
            back.model.predict(&yp, &up).to_bits(),
            file.model.predict(&yp, &up).to_bits()
        );
    }
}

/// Files written before the MLP's meta recorded `init` and `selection`
/// still import (the fields are then absent), and new files name them.
#[test]
fn model_files_without_init_still_import() {
    let file = ModelFile::new(
        sample_models().remove(0),
        ModelMeta {
            method: flexarm::engine::ident::Method::Mlp,
            trainer: Some(TrainerKind::Rprop),
            init: Some(InitKind::Random),
            selection: Some(Selection::FreeRun),
            ..ModelMeta::default()
        },
    );
    let text = file.to_json();
    assert!(text.contains("\"init\": \"random\""), "{text}");
    assert!(text.contains("\"selection\": \"free-run\""), "{text}");
    assert!(text.contains("\"trainer\": \"rprop\""), "{text}");
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let meta = v["meta"].as_object_mut().unwrap();
    meta.remove("trainer");
    meta.remove("init");
    meta.remove("selection");
    let old = ModelFile::from_json(&v.to_string()).unwrap();
    assert_eq!(old.meta.trainer, None);
    assert_eq!(old.meta.init, None);
    assert_eq!(old.meta.selection, None);
    assert_eq!(old.model, file.model);
}

#[test]
fn malformed_or_future_model_files_are_refused() {
    let good = ModelFile::new(sample_models().remove(0), ModelMeta::default());
    let text = good.to_json();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let refuse = |v: &serde_json::Value, needle: &str| {
        let e = ModelFile::from_json(&v.to_string()).unwrap_err();
        assert!(e.contains(needle), "'{e}' lacks '{needle}'");
    };
    assert!(
        ModelFile::from_json("not json")
            .unwrap_err()
            .contains("not valid json")
    );
    assert!(ModelFile::from_json("{}").unwrap_err().contains("format"));

    let mut w = v.clone();
    w["format"] = "something-else".into();
    refuse(&w, "format is 'something-else'");
    let mut w = v.clone();
    w["version"] = 2.into();
    refuse(&w, "version 2 is not supported");
    let mut w = v.clone();
    w["version"] = 0.into();
    refuse(&w, "version 0 is not supported");
    let mut w = v.clone();
    w["model"]["kind"] = "svm".into();
    refuse(&w, "malformed");
    let mut w = v.clone();
    w["model"]["layers"][0]["weights"]
        .as_array_mut()
        .unwrap()
        .pop();
    refuse(&w, "weights");
    let mut w = v.clone();
    w["model"]["lags"]["ny"] = 4.into();
    refuse(&w, "inputs");
    let mut w = v.clone();
    w["model"]["activations"].as_array_mut().unwrap().pop();
    refuse(&w, "activations");
    let mut w = v.clone();
    w["model"]["layers"][1]["biases"][0] = serde_json::Value::Null;
    refuse(&w, "malformed");
    let mut w = v.clone();
    w["model"]["normalisation"]["output"]["std"] = 0.0.into();
    refuse(&w, "std > 0");
    // A damaged number inside the model is placed in the whole file, as
    // serde_json places it (the model is read apart from the file).
    let line = text.lines().position(|l| l.contains("\"biases\"")).unwrap() + 1;
    let t = text.replacen("\"biases\": [", "\"biases\": [\"x\", ", 1);
    let e = ModelFile::from_json(&t).unwrap_err();
    let column = text.lines().nth(line - 1).unwrap().find('[').unwrap() + 4;
    assert!(
        e.contains(&format!("at line {line} column {column}")),
        "{e}: line {line}, column {column} expected"
    );
    let whole =
        serde_json::from_str::<serde_json::Value>(&t.replacen("\"x\"", "x", 1)).unwrap_err();
    assert!(whole.line() == line, "{whole}");
    // A huge (overflowing) number is not finite once parsed.
    let t = text.replacen("\"biases\": [", "\"biases\": [1e999, ", 1);
    assert!(ModelFile::from_json(&t).is_err());

    // ARX: coefficient count must match the lags.
    let arx = ModelFile::new(
        AnyModel::Arx(ArxModel {
            lags: LAGS_11,
            a: vec![0.5, 0.1],
            b: vec![1.0],
        }),
        ModelMeta::default(),
    );
    assert!(
        ModelFile::from_json(&arx.to_json())
            .unwrap_err()
            .contains("arx has 2 a")
    );
    // RBF: centre coordinates must match centres × (ny + nu).
    v = serde_json::to_value(ModelFile::new(
        sample_models().remove(1),
        ModelMeta::default(),
    ))
    .unwrap();
    v["model"]["centres"].as_array_mut().unwrap().pop();
    refuse(&v, "centre coordinates");
}

#[test]
fn config_and_model_json_are_plain_data() {
    let cfg: MlpConfig = serde_json::from_str(
        r#"{"hidden": [8, 8], "activations": ["tanh", "logistic"], "trainer": "rprop"}"#,
    )
    .unwrap();
    assert_eq!(cfg.hidden, vec![8, 8]);
    assert_eq!(cfg.trainer, TrainerKind::Rprop);
    assert_eq!(cfg.epochs, 100);
    let cfg: RbfConfig = serde_json::from_str(r#"{"centres": 12, "selection": "ols"}"#).unwrap();
    assert_eq!(cfg.selection, CentreSelection::Ols);
    assert_eq!(cfg.width, 0.0);
    let m = MlpModel {
        lags: LAGS_11,
        layers: vec![],
        activations: vec![],
        normalisation: Normalisation::default(),
        source: String::new(),
    };
    assert!(m.validate().is_err());
}
