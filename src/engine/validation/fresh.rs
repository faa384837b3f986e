//! A model file validated on new data (a fresh experiment: another seed,
//! another excitation, a second measured record), as `flexarm validate`
//! and the page's "Validate on" both do (docs/interfaces.md §3.2).
//!
//! The data are first prepared as the model's were: the recipe its file
//! records (`meta.prepared`, `engine::data::prepare`), or another given in
//! its place. Data that record a recipe of their own get only the steps
//! they lack: their recipe must be the first steps of the model's, else
//! they are refused, naming both. Then the model's columns (`meta.input`,
//! `meta.output`) are read, and the whole record is the test part (split
//! 0): no sample of it estimated the model, so the train part is empty and
//! the correlation verdict carries no estimation-error term.

use std::fmt;

use crate::engine::data::DataSet;
use crate::engine::data::prepare::{Recipe, RecipeError};
use crate::engine::ident::{AnyModel, ModelFile};
use crate::engine::model::Predictor;
use crate::engine::validation::{Report, evaluate};

/// Why a model could not be validated on the data.
#[derive(Clone, Debug, PartialEq)]
pub enum FreshError {
    /// The model file's own recipe does not read.
    ModelRecipe(RecipeError),
    /// The data were prepared otherwise than the model's data began.
    PreparedOtherwise {
        /// The data's recipe.
        data: String,
        /// The recipe the model's data had.
        model: String,
    },
    /// A step of the recipe was refused on these data.
    Step(RecipeError),
    /// The data lack a column the model reads.
    NoColumn {
        /// The column's name.
        name: String,
        /// "input" or "output".
        role: &'static str,
        /// The data's columns, comma-separated.
        columns: String,
    },
    /// Too few rows for the model's lags.
    TooShort {
        /// Rows after preparation.
        rows: usize,
        /// Rows needed (more than the lags' start).
        needed: usize,
    },
}

impl fmt::Display for FreshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FreshError::ModelRecipe(e) => write!(f, "the model's recipe: {e}"),
            FreshError::PreparedOtherwise { data, model } => write!(
                f,
                "the data were prepared by '{data}', which is not how the model's data began: '{model}'"
            ),
            FreshError::Step(e) => write!(f, "preparing the data: {e}"),
            FreshError::NoColumn {
                name,
                role,
                columns,
            } => write!(
                f,
                "no column '{name}' (the model's {role}; columns: {columns})"
            ),
            FreshError::TooShort { rows, needed } => write!(
                f,
                "{rows} rows, too few for the model's lags (at least {needed} needed)"
            ),
        }
    }
}

impl std::error::Error for FreshError {}

/// `data` prepared as the model's were (`recipe` in place of the model
/// file's own when given; module docs).
///
/// # Errors
/// [`FreshError::ModelRecipe`], [`FreshError::PreparedOtherwise`],
/// [`FreshError::Step`].
pub fn prepare_like(
    file: &ModelFile,
    data: &DataSet,
    recipe: Option<&Recipe>,
) -> Result<DataSet, FreshError> {
    let target = match recipe {
        Some(r) => r.clone(),
        None => Recipe::parse(file.meta.prepared.as_deref().unwrap_or(""))
            .map_err(FreshError::ModelRecipe)?,
    };
    let done = Recipe::parse(&data.prepared).unwrap_or_default();
    let rest = target
        .after(&done)
        .ok_or_else(|| FreshError::PreparedOtherwise {
            data: done.to_string(),
            model: target.to_string(),
        })?;
    rest.apply(data, &file.meta.input).map_err(FreshError::Step)
}

/// The report of the model of `file` on the prepared `data` (module docs),
/// with the model and a linear model's stability margin attached, as
/// `flexarm identify` reports.
///
/// # Errors
/// Those of [`prepare_like`], [`FreshError::NoColumn`],
/// [`FreshError::TooShort`].
pub fn validate_on(
    file: &ModelFile,
    data: &DataSet,
    recipe: Option<&Recipe>,
    max_lag: usize,
) -> Result<Report, FreshError> {
    let data = prepare_like(file, data, recipe)?;
    let meta = &file.meta;
    let column = |name: &str, role: &'static str| {
        data.column(name).ok_or_else(|| FreshError::NoColumn {
            name: name.to_string(),
            role,
            columns: data.names.join(", "),
        })
    };
    let (u, y) = (
        column(&meta.input, "input")?,
        column(&meta.output, "output")?,
    );
    let lags = file.model.lags();
    if u.len() <= lags.start() + 1 {
        return Err(FreshError::TooShort {
            rows: u.len(),
            needed: lags.start() + 2,
        });
    }
    let eval = evaluate(&file.model, u, y, 0, max_lag);
    let mut out = Report::new(
        meta.method,
        &meta.output,
        &meta.input,
        lags,
        &eval,
        meta.history.clone(),
    );
    out.model = serde_json::to_value(&file.model).ok();
    if let AnyModel::Arx(arx) = &file.model {
        out.max_pole_modulus = Some(arx.max_pole_modulus());
    }
    Ok(out)
}
