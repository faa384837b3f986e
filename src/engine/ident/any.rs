//! Any identified model ([`AnyModel`]: ARX, MLP, RBF or polynomial NARX) and the model file
//! a user exports and imports ([`ModelFile`], JSON):
//!
//! ```text
//! {"format": "flexarm-model", "version": 1,
//!  "model": {"kind": "mlp", ...the model's fields...},
//!  "meta": {"method": "mlp", "output": "end_acceleration", "input": "torque",
//!           "source": "...", "history": [...]}}
//! ```
//!
//! Reading refuses, with a reason: text that is not JSON of this shape, a
//! different `format`, a `version` newer than [`MODEL_FILE_VERSION`], and
//! models whose sizes do not fit their lags and layers or that hold a
//! non-finite number.

use serde::{Deserialize, Serialize};

use crate::engine::core::choice::choice;
use crate::engine::core::file_header::Header;
use crate::engine::data::DataSet;
use crate::engine::ident::arx::ArxModel;
use crate::engine::ident::frols::PolyModel;
use crate::engine::ident::input::IdentError;
use crate::engine::ident::mlp::MlpModel;
use crate::engine::ident::narx::MAX_WIDTH;
use crate::engine::ident::rbf::RbfModel;
use crate::engine::ident::train::{InitKind, Selection, TrainerKind, Training, Winner};
use crate::engine::model::{Lags, Predictor};

/// The `format` string of a model file.
pub const MODEL_FILE_FORMAT: &str = "flexarm-model";
/// The newest model-file version this build reads and the one it writes.
pub const MODEL_FILE_VERSION: u32 = 1;

/// One identified model of any kind, written as `{"kind": "mlp", ...}`
/// (the fields of that kind beside the tag) and read by
/// [`AnyModel::from_json`].
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum AnyModel {
    /// Linear ARX (least squares or GA).
    Arx(ArxModel),
    /// NARX multilayer perceptron.
    Mlp(MlpModel),
    /// NARX radial-basis-function network.
    Rbf(RbfModel),
    /// Polynomial NARX (FROLS), `{"kind": "poly", ...}`.
    Poly(PolyModel),
}

/// The `kind` tag of a model object, read on its own.
#[derive(Deserialize)]
struct KindTag {
    kind: ModelKind,
}

#[derive(Deserialize)]
#[serde(rename_all = "lowercase")]
enum ModelKind {
    Arx,
    Mlp,
    Rbf,
    Poly,
}

impl AnyModel {
    /// Reads a model object as `Serialize` writes it.
    ///
    /// Why not a derived `Deserialize` (serde's internally tagged enum): it
    /// buffers the whole object in serde's `Content` and reads every kind
    /// through that buffer, about 27 KB of the page's wasm. Reading the tag
    /// first and then the object as that kind costs a second pass over a
    /// few KB of text.
    pub fn from_json(text: &str) -> Result<AnyModel, serde_json::Error> {
        let tag: KindTag = serde_json::from_str(text)?;
        Ok(match tag.kind {
            ModelKind::Arx => AnyModel::Arx(serde_json::from_str(text)?),
            ModelKind::Mlp => AnyModel::Mlp(serde_json::from_str(text)?),
            ModelKind::Rbf => AnyModel::Rbf(serde_json::from_str(text)?),
            ModelKind::Poly => AnyModel::Poly(serde_json::from_str(text)?),
        })
    }

    /// "arx", "mlp", "rbf" or "poly".
    pub fn kind(&self) -> &'static str {
        match self {
            AnyModel::Arx(_) => "arx",
            AnyModel::Mlp(_) => "mlp",
            AnyModel::Rbf(_) => "rbf",
            AnyModel::Poly(_) => "poly",
        }
    }

    /// Checks that sizes fit the lags (and layers) and that all numbers are finite.
    pub fn validate(&self) -> Result<(), IdentError> {
        match self {
            AnyModel::Arx(m) => {
                let w = m.lags.ny + m.lags.nu;
                if w == 0 || w > MAX_WIDTH {
                    return Err(IdentError::Inconsistent {
                        what: format!(
                            "arx regressor width ny + nu = {w} is outside 1..={MAX_WIDTH}"
                        ),
                    });
                }
                if m.a.len() != m.lags.ny || m.b.len() != m.lags.nu {
                    return Err(IdentError::Inconsistent {
                        what: format!(
                            "arx has {} a and {} b coefficients, ny = {} and nu = {} expected",
                            m.a.len(),
                            m.b.len(),
                            m.lags.ny,
                            m.lags.nu
                        ),
                    });
                }
                if m.a.iter().chain(&m.b).any(|v| !v.is_finite()) {
                    return Err(IdentError::Inconsistent {
                        what: "arx has a non-finite coefficient".into(),
                    });
                }
                Ok(())
            }
            AnyModel::Mlp(m) => m.validate(),
            AnyModel::Rbf(m) => m.validate(),
            AnyModel::Poly(m) => m.validate(),
        }
    }
}

impl Predictor for AnyModel {
    fn lags(&self) -> Lags {
        match self {
            AnyModel::Arx(m) => m.lags(),
            AnyModel::Mlp(m) => m.lags(),
            AnyModel::Rbf(m) => m.lags(),
            AnyModel::Poly(m) => m.lags(),
        }
    }

    fn predict(&self, y_past: &[f64], u_past: &[f64]) -> f64 {
        match self {
            AnyModel::Arx(m) => m.predict(y_past, u_past),
            AnyModel::Mlp(m) => m.predict(y_past, u_past),
            AnyModel::Rbf(m) => m.predict(y_past, u_past),
            AnyModel::Poly(m) => m.predict(y_past, u_past),
        }
    }
}

choice! {
    /// The identification method a model came from; in JSON its key ("mlp").
    #[derive(Default)]
    pub enum Method: "method" {
        /// NARX multilayer perceptron.
        Mlp = "mlp" => "MLP",
        /// NARX radial basis function network.
        Rbf = "rbf" => "RBF",
        /// GA-fitted ARX.
        Ga = "ga" => "GA",
        /// Polynomial NARX by FROLS (forward regression with the error
        /// reduction ratio).
        Frols = "frols" => "Polynomial NARX (FROLS)",
        /// Least-squares ARX, the reference (the default only fills a
        /// hand-written file without `method`: written files always have one).
        #[default]
        Ls = "ls" => "LS",
    }
}

impl Method {
    /// A neural network (MLP or RBF): the NN section's methods.
    pub fn is_network(self) -> bool {
        matches!(self, Method::Mlp | Method::Rbf)
    }
}

/// Where a model came from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(default)]
pub struct ModelMeta {
    /// Identification method (`"ls"`, `"ga"`, `"mlp"`, `"rbf"`, `"frols"` in the file).
    pub method: Method,
    /// Output column name.
    pub output: String,
    /// Input column name.
    pub input: String,
    /// Data source (file name or simulation settings).
    pub source: String,
    /// SSE per epoch or generation.
    pub history: Vec<f64>,
    /// Rows `0..estimation_end` of the data estimated the model (the rest is
    /// the test part); `None` in files that do not say (then half).
    pub estimation_end: Option<usize>,
    /// MLP: the optimiser that trained it (`"lm"`, `"rprop"` or `"adam"`);
    /// absent for other methods and in older files.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trainer: Option<TrainerKind>,
    /// MLP: the initial weights it was trained from (`"ls"` or `"random"`);
    /// absent for other methods and in older files.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub init: Option<InitKind>,
    /// MLP: the score that chose its weights (`"one-step"` or `"free-run"`);
    /// absent for other methods and in older files.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub selection: Option<Selection>,
    /// The data set the model was identified on: the imported file's name,
    /// or "simulation (…)"; absent in older files.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub data_set: Option<String>,
    /// MLP: what training minimised (`"one-step"` or `"free-run"`);
    /// absent for other methods and in older files.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub training: Option<Training>,
    /// MLP: which start and which training won (or that the least-squares
    /// ARX was kept); absent for other methods and in older files.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub winner: Option<Winner>,
    /// The preparation recipe of the data it was identified on
    /// (`engine::data::prepare::Recipe`'s text, e.g. "detrend; decimate 2"),
    /// which validation applies to new data; absent for data used as
    /// measured or simulated, and in older files.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prepared: Option<String>,
}

impl ModelMeta {
    /// The metadata of a model of `method` identified on the columns
    /// `input` → `output` of `data`, estimated on rows `0..estimation_end`:
    /// what the page and the CLI record alike. The method's own fields
    /// (history, the MLP's trainer and winner) are the job runner's.
    pub fn identified(
        method: Method,
        data: &DataSet,
        input: &str,
        output: &str,
        estimation_end: usize,
    ) -> ModelMeta {
        ModelMeta {
            method,
            output: output.into(),
            input: input.into(),
            source: data.source.clone(),
            history: Vec::new(),
            estimation_end: Some(estimation_end),
            data_set: Some(data.display_name().to_string()),
            prepared: (!data.prepared.is_empty()).then(|| data.prepared.clone()),
            ..ModelMeta::default()
        }
    }
}

/// A model file: format tag, version, the model, metadata.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelFile {
    /// Always [`MODEL_FILE_FORMAT`].
    pub format: String,
    /// [`MODEL_FILE_VERSION`] when written by this build.
    pub version: u32,
    /// The model.
    pub model: AnyModel,
    /// Where it came from.
    #[serde(default)]
    pub meta: ModelMeta,
}

impl ModelFile {
    /// A file of the current format and version.
    pub fn new(model: AnyModel, meta: ModelMeta) -> ModelFile {
        ModelFile {
            format: MODEL_FILE_FORMAT.into(),
            version: MODEL_FILE_VERSION,
            model,
            meta,
        }
    }

    /// Pretty JSON. Non-finite numbers cannot occur in a validated model.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a model file always serialises")
    }

    /// Parses and checks a model file; the error says why it was refused.
    pub fn from_json(text: &str) -> Result<ModelFile, String> {
        // Look at format and version first, so a future file is refused for
        // its version rather than for fields this build does not know.
        let header: Header =
            serde_json::from_str(text).map_err(|e| format!("model file is not valid json: {e}"))?;
        match header.format() {
            Some(MODEL_FILE_FORMAT) => {}
            Some(other) => {
                return Err(format!(
                    "model file format is '{other}', '{MODEL_FILE_FORMAT}' expected"
                ));
            }
            None => {
                return Err(format!(
                    "model file has no 'format' field ('{MODEL_FILE_FORMAT}' expected)"
                ));
            }
        }
        let version = header
            .version()
            .ok_or("model file has no unsigned integer 'version' field")?;
        if version == 0 || version > MODEL_FILE_VERSION as u64 {
            return Err(format!(
                "model file version {version} is not supported: this build reads versions 1..={MODEL_FILE_VERSION}"
            ));
        }
        // The model is kept as raw text and read by `AnyModel::from_json`;
        // its errors are placed in the whole file.
        #[derive(Deserialize)]
        struct Body<'a> {
            format: String,
            version: u32,
            #[serde(borrow)]
            model: &'a serde_json::value::RawValue,
            #[serde(default)]
            meta: ModelMeta,
        }
        let malformed = |e: serde_json::Error| format!("model file is malformed: {e}");
        let body: Body = serde_json::from_str(text).map_err(malformed)?;
        let model_text = body.model.get();
        let model = AnyModel::from_json(model_text)
            .map_err(|e| format!("model file is malformed: {}", placed(&e, text, model_text)))?;
        let file = ModelFile {
            format: body.format,
            version: body.version,
            model,
            meta: body.meta,
        };
        file.model
            .validate()
            .map_err(|e| format!("model file is inconsistent: {e}"))?;
        Ok(file)
    }
}

/// `e`, an error in `part` (a slice of `whole`), with its line and column
/// counted in `whole`, worded as serde_json words them.
fn placed(e: &serde_json::Error, whole: &str, part: &str) -> String {
    let message = e.to_string();
    if e.line() == 0 {
        return message;
    }
    let offset = (part.as_ptr() as usize).saturating_sub(whole.as_ptr() as usize);
    let before = &whole[..offset.min(whole.len())];
    let line = e.line() + before.matches('\n').count();
    let column = if e.line() == 1 {
        e.column() + offset - before.rfind('\n').map_or(0, |i| i + 1)
    } else {
        e.column()
    };
    let reason = message
        .rsplit_once(" at line ")
        .map_or(message.as_str(), |(r, _)| r);
    format!("{reason} at line {line} column {column}")
}
