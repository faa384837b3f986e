//! Every choice enum through `choice!`: its refusal lists the keys (in the
//! words once written by hand beside each table), each choice is its key
//! in JSON and reads back as itself, and aliases and labels name a choice.
//! (Here, not in `engine::core::choice`, which would otherwise import every area
//! that declares a choice.)

use flexarm::engine::control::{EndFeedback, ReferenceKind, ShaperKind};
use flexarm::engine::core::choice::Choice;
use flexarm::engine::ident::arx::objective::{Coding, Fitness};
use flexarm::engine::ident::narx::Activation;
use flexarm::engine::ident::rbf::CentreSelection;
use flexarm::engine::ident::train::{InitKind, Selection, TrainerKind, Training};
use flexarm::engine::ident::{Criterion, Method};
use flexarm::engine::signal::ExcitationKind;
use flexarm::engine::signal::spectrum::Scale;
use flexarm::engine::sim::preset::Preset;
use flexarm::engine::sweep::SweepParam;
use flexarm::engine::validation::CorrelationTest;

/// The refusals list the keys in the words of the texts once written
/// by hand beside each table.
#[test]
fn allowed_texts_are_written_from_the_keys() {
    for (allowed, written) in [
        (
            ExcitationKind::ALLOWED,
            "prbs, random, bang-bang, chirp, log-chirp, multisine",
        ),
        (Fitness::ALLOWED, "mpo (free-run), osa (one-step-ahead)"),
        (
            Coding::ALLOWED,
            "poles (stable pole coding), coefficients (the classic ARX coefficients)",
        ),
        (CentreSelection::ALLOWED, "kmeans, ols"),
        (Method::ALLOWED, "mlp, rbf, ga, frols, ls"),
        (Criterion::ALLOWED, "aic, bic, fpe"),
        (Preset::ALLOWED, "sheffield, sheffield-friction"),
        (Activation::ALLOWED, "tanh, logistic, linear"),
        (TrainerKind::ALLOWED, "lm, rprop, adam"),
        (InitKind::ALLOWED, "ls, random"),
        (Training::ALLOWED, "free-run, one-step"),
        (Selection::ALLOWED, "free-run, one-step"),
        (ReferenceKind::ALLOWED, "step, smooth, bang-bang"),
        (ShaperKind::ALLOWED, "none, zv, zvd"),
        (EndFeedback::ALLOWED, "none, deflection, acceleration"),
    ] {
        assert_eq!(allowed, written);
    }
    assert_eq!(
        "fast".parse::<Fitness>().unwrap_err().to_string(),
        "ga fitness must be one of mpo (free-run), osa (one-step-ahead), got 'fast'"
    );
}

/// Every choice is its key in JSON, read back as itself; a key that
/// is none of them is refused in the choice's words.
fn json_is_the_key<T: Choice + std::fmt::Debug + serde::de::DeserializeOwned>() {
    for &c in T::ALL {
        let json = serde_json::to_string(&c).unwrap();
        assert_eq!(json, format!("\"{}\"", c.key()));
        assert_eq!(serde_json::from_str::<T>(&json).unwrap(), c);
    }
    let refusal = serde_json::from_str::<T>("\"no-such-choice\"")
        .unwrap_err()
        .to_string();
    let parse = "no-such-choice".parse::<T>().err().unwrap().to_string();
    assert!(refusal.starts_with(&parse), "{refusal}");
    assert!(serde_json::from_str::<T>("3").is_err());
}

#[test]
fn every_choice_is_its_key_in_json() {
    json_is_the_key::<ExcitationKind>();
    json_is_the_key::<Fitness>();
    json_is_the_key::<Coding>();
    json_is_the_key::<CentreSelection>();
    json_is_the_key::<Method>();
    json_is_the_key::<Activation>();
    json_is_the_key::<TrainerKind>();
    json_is_the_key::<InitKind>();
    json_is_the_key::<Training>();
    json_is_the_key::<Selection>();
    json_is_the_key::<ReferenceKind>();
    json_is_the_key::<ShaperKind>();
    json_is_the_key::<EndFeedback>();
    json_is_the_key::<Scale>();
    json_is_the_key::<CorrelationTest>();
    json_is_the_key::<SweepParam>();
    json_is_the_key::<Criterion>();
    json_is_the_key::<Preset>();
}

/// The names serde derived before the keys wrote them, which files and
/// kept sessions hold.
#[test]
fn keys_are_the_names_files_hold() {
    for (written, expected) in [
        (
            serde_json::to_string(&TrainerKind::LevenbergMarquardt),
            "\"lm\"",
        ),
        (serde_json::to_string(&InitKind::LeastSquares), "\"ls\""),
        (serde_json::to_string(&Selection::OneStep), "\"one-step\""),
        (serde_json::to_string(&Training::FreeRun), "\"free-run\""),
        (
            serde_json::to_string(&ExcitationKind::BangBang),
            "\"bang-bang\"",
        ),
        (
            serde_json::to_string(&CentreSelection::KMeans),
            "\"kmeans\"",
        ),
        (serde_json::to_string(&CorrelationTest::EEu), "\"e_eu\""),
        (serde_json::to_string(&Scale::Decibel), "\"Decibel\""),
        (serde_json::to_string(&Scale::Linear), "\"Linear\""),
    ] {
        assert_eq!(written.unwrap(), expected);
    }
}

#[test]
fn aliases_and_labels_name_a_choice() {
    for (text, t) in [
        ("trainlm", TrainerKind::LevenbergMarquardt),
        ("Levenberg–Marquardt", TrainerKind::LevenbergMarquardt),
        (" LM ", TrainerKind::LevenbergMarquardt),
        ("irprop", TrainerKind::Rprop),
    ] {
        assert_eq!(text.parse::<TrainerKind>().unwrap(), t);
    }
    assert_eq!(
        "SIGMOID".parse::<Activation>().unwrap(),
        Activation::Logistic
    );
    assert_eq!("dB".parse::<Scale>().unwrap(), Scale::Decibel);
}
