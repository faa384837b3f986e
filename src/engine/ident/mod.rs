//! System identification: least-squares ARX (the reference), NARX MLP and
//! RBF networks and their trainers.
//!
//! - [`input`]: the one validated input of every method ([`IdentInput`]:
//!   data, estimation rows, lags) and the one error type [`IdentError`]
//! - [`arx`]: linear ARX models and their least-squares fit
//! - [`narx`]: normalised NARX regressors, activations
//! - [`mlp`]: the MLP network, its backpropagated Jacobian, [`MlpModel`]
//! - [`train`]: [`MlpFit`] (several starts, one-step then free-run training,
//!   least squares as the floor) over [`MlpTrainer`] (Levenberg–Marquardt,
//!   iRprop−, Adam), one epoch per step
//! - [`rbf`]: Gaussian RBF networks, centres by k-means or OLS, [`fit_rbf`]
//! - [`frols`]: polynomial NARX models chosen term by term by FROLS (the
//!   error reduction ratio), the number of terms by AIC, BIC or FPE
//! - [`any`]: [`AnyModel`] and the JSON [`ModelFile`]
//! - [`settings`]: the tables of the lags, MLP and RBF settings; [`forms`]:
//!   their text as an [`MlpConfig`] or [`RbfConfig`] (page and CLI alike)

pub mod any;
pub mod arx;
pub mod forms;
pub mod frols;
pub mod input;
pub mod mlp;
pub mod narx;
pub mod rbf;
pub mod settings;
pub mod train;

pub use any::{AnyModel, MODEL_FILE_FORMAT, MODEL_FILE_VERSION, Method, ModelFile, ModelMeta};
pub use frols::{Criterion, FrolsConfig, PolyModel, TermCount, fit_frols};
pub use input::{IdentError, IdentInput, split_index};
pub use mlp::{DenseLayer, MlpModel, Net, NetBuffers};
pub use narx::{Activation, Normalisation, Normaliser, Regressors, build_regressors};
pub use rbf::{CentreSelection, RbfConfig, RbfModel, fit_rbf};
pub use train::{
    EpochReport, InitKind, MlpConfig, MlpFit, MlpTrainer, Selection, StopReason, TrainerKind,
    Training, Winner,
};
