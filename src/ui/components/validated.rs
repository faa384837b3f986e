//! A model's validation in the page (OSA, MPO, the correlation tests, an
//! ARX model's coefficient errors): computed once per (data, model) and
//! kept, so a model validated again on the same record (a session loaded
//! again, another tab's copy, a model kept after its worker died) costs no
//! evaluation; and, for models restored together (a session, the models
//! another tab trained), each model's in a piece of the page's queue of its
//! own (`ui::scheduler`), so a session of many models opens without one
//! long task.

use std::sync::Arc;

use leptos::prelude::*;

use crate::engine::data::DataSet;
use crate::engine::ident::arx::uncertainty::arx_coefficient_errors;
use crate::engine::ident::{AnyModel, Method, ModelFile};
use crate::engine::validation::{Evaluation, evaluate};
use crate::ui::memo_cache::{Cache, record_key, text_key};
use crate::ui::scheduler;
use crate::ui::state::{AppState, TrainedModel};

thread_local! {
    /// Evaluations already computed, per (model file, record, split).
    static EVALUATIONS: Cache<Arc<Evaluation>> = const { Cache::new() };
}

/// A short human name of a model.
pub fn model_name(file: &ModelFile) -> String {
    let lags = crate::engine::model::Predictor::lags(&file.model);
    let shape = match &file.model {
        AnyModel::Arx(_) => format!("ARX ny={} nu={}", lags.ny, lags.nu),
        AnyModel::Mlp(m) => {
            let net = m.net();
            let sizes: Vec<String> = net.sizes().iter().map(|s| s.to_string()).collect();
            format!("MLP {}", sizes.join("-"))
        }
        AnyModel::Rbf(_) => format!("RBF ny={} nu={}", lags.ny, lags.nu),
        AnyModel::Poly(m) => format!(
            "Polynomial NARX degree {} ({} terms) ny={} nu={}",
            m.degree,
            m.terms.len(),
            lags.ny,
            lags.nu
        ),
    };
    let method = match file.meta.method {
        Method::Ga => "GA ",
        Method::Ls => "LS ",
        Method::Mlp | Method::Rbf | Method::Frols => "",
    };
    format!("{method}{shape} · {}", file.meta.output)
}

/// Maximum lag of the correlation tests: the default of its row, as the
/// CLI's `--max-lag`.
fn max_lag() -> usize {
    crate::engine::ident::settings::field(crate::engine::ident::settings::DATA_FIELDS, "max-lag")
        .default as usize
}

/// Validates the model of `file` (whose JSON is `json`) on a data set that
/// has its input and output columns, estimation part `0..split`; `None`
/// when the data set lacks them. Kept per (model, data, split).
pub fn evaluate_on(
    file: &ModelFile,
    json: &str,
    data: &DataSet,
    split: usize,
) -> Option<Arc<Evaluation>> {
    let u = data.column(&file.meta.input)?;
    let y = data.column(&file.meta.output)?;
    let key = text_key(json, record_key(&[u, y], data.sample_period) ^ split as u64);
    let kept = EVALUATIONS.with(|c| {
        c.get_or(key, || {
            let mut ev = evaluate(&file.model, u, y, split, max_lag());
            if let AnyModel::Arx(m) = &file.model {
                ev.coefficients = arx_coefficient_errors(m, u, y, 0..split).ok();
            }
            Arc::new(ev)
        })
    });
    Some(Arc::clone(&kept))
}

/// The data set a model file names, for tables ("unknown data set" in
/// files written before models remembered it).
pub fn data_set_of(file: &ModelFile) -> String {
    file.meta
        .data_set
        .clone()
        .unwrap_or_else(|| "unknown data set".into())
}

/// Where a restored model's estimation part ends on `data`.
fn split_on(file: &ModelFile, data: &DataSet) -> usize {
    file.meta
        .estimation_end
        .unwrap_or(data.len() / 2)
        .min(data.len())
}

/// A model from a model file's JSON, not yet validated: to be validated on
/// `data` when it has the model's columns (`validation_data`).
fn unvalidated(
    state: AppState,
    file: &ModelFile,
    json: &str,
    data: Option<Arc<DataSet>>,
) -> TrainedModel {
    let fits = data.as_deref().is_some_and(|d| {
        d.column(&file.meta.input).is_some() && d.column(&file.meta.output).is_some()
    });
    TrainedModel {
        id: state.take_model_id(),
        name: model_name(file),
        method: file.meta.method,
        output: file.meta.output.clone(),
        history: file.meta.history.clone(),
        file_json: json.to_string(),
        data_set: data_set_of(file),
        validation_data: data.filter(|_| fits),
        evaluation: None,
        ls_sse: None,
        train_ms: 0.0,
    }
}

/// A model from a model file's JSON ("Import model", a model kept after
/// its worker died), validated now on `data` if it has the model's columns.
pub fn restore_model(
    state: AppState,
    json: &str,
    data: Option<Arc<DataSet>>,
) -> Result<TrainedModel, String> {
    let file = ModelFile::from_json(json)?;
    let mut m = unvalidated(state, &file, json, data);
    m.evaluation = m
        .validation_data
        .as_deref()
        .and_then(|d| evaluate_on(&file, json, d, split_on(&file, d)));
    if m.evaluation.is_none() {
        m.validation_data = None;
    }
    Ok(m)
}

/// Models from model files' JSON (a session, another tab's models), in
/// order, unreadable ones left out; each is validated on `data` in a piece
/// of the page's queue of its own, behind what is queued now (the first
/// result's charts), where it takes its place in `state.models` (until
/// then its row shows no figures).
pub fn restore_models<'a>(
    state: AppState,
    texts: impl IntoIterator<Item = &'a str>,
    data: Option<Arc<DataSet>>,
) -> Vec<TrainedModel> {
    texts
        .into_iter()
        .filter_map(|json| {
            let file = ModelFile::from_json(json).ok()?;
            let m = unvalidated(state, &file, json, data.clone());
            if m.validation_data.is_some() {
                let id = m.id;
                scheduler::push_last(scheduler::key(), "the models' validation", move || {
                    validate_later(state, id)
                });
            }
            Some(m)
        })
        .collect()
}

/// The piece of [`restore_models`]: model `id`, if it is still there and
/// not validated, validated on its `validation_data`.
fn validate_later(state: AppState, id: u32) {
    let Some(m) = state
        .models
        .try_with_untracked(|ms| ms.iter().find(|m| m.id == id).cloned())
        .flatten()
    else {
        return;
    };
    let Some(data) = m.validation_data.clone() else {
        return;
    };
    if m.evaluation.is_some() {
        return;
    }
    let Ok(file) = ModelFile::from_json(&m.file_json) else {
        return;
    };
    let evaluation = evaluate_on(&file, &m.file_json, &data, split_on(&file, &data));
    let validated = Arc::new(TrainedModel {
        validation_data: evaluation.as_ref().and(Some(data)),
        evaluation,
        ..(*m).clone()
    });
    state.models.update(|ms| {
        if let Some(slot) = ms.iter_mut().find(|m| m.id == id) {
            *slot = validated;
        }
    });
}
