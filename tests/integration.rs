//! Native integration tests, one binary. Modules:
//! - fd: analytic limits, FD convergence to the analytic modes, stability, divergence, excitations
//! - frols_reference: FROLS against SysIdentPy's terms, ERR and parameters on a known polynomial system
//! - hub: hub friction and drive limits against their oracles (energy, stopping, rigid deceleration, exact maps)
//! - signal: spectra (Welch, Parseval, peaks), statistics
//! - csv: CSV round trip, refusal of malformed files at the right line, no panic
//! - import: headerless archive-format tables and ';'-separated CSV, refusals with line and reason
//! - validation: metrics, OSA/MPO, correlation tests, LS ARX recovery, the identify report
//! - modes: modes found against known systems and the FD scheme's, folding above Nyquist, error against horizon, the identify report
//! - nn: MLP/RBF, Jacobian, LM, NARX recovery
//! - model_files: model files round trip exactly, old files import, bad ones are refused
//! - ga: operators, convergence, ARX fitting against least squares
//! - ga_models: pole coding oracles, stability, default-data and measured-arm figures
//! - inputs: no panic from any user, URL or file text (property tests)
//! - choices: every choice enum: its keys, JSON form, aliases and labels
//! - control: closed-loop PD, input shaping, saturation
//! - settings: every setting's edges parse alike on the page and the CLI, in one wording
//! - identification: LS ARX and MLP free runs on the default FD data
//! - random_arms: the default MLP against least squares on five seeded random arms (numeric-heavy)
//! - sweep: parameter sweeps (FD modes against the analytic ones), `flexarm sweep`
//! - jobs: `flexarm identify` of every method writes the model file the job runner writes
//! - excitation: `flexarm simulate` with a multisine (its lines exactly at the chosen harmonics) and chirps, bad bands refused
//! - prepare: `flexarm prepare` and `identify --prepare` apply the engine's recipe, bad recipes refused by step; `flexarm validate` on a fresh record; two records estimate as LS on their stacked regressors
//! - layers: every `crate::` import of src/ follows the layer order, no import circle
//! - common: helpers the modules share (running the CLI, an independent pole check)
//! - calibration: Monte Carlo of the validation verdict's false-rejection rate and power, LS coefficient standard errors
#[path = "integration/calibration.rs"]
mod calibration;
#[path = "integration/choices.rs"]
mod choices;
#[path = "integration/common.rs"]
mod common;
#[path = "integration/control.rs"]
mod control;
#[path = "integration/csv.rs"]
mod csv;
#[path = "integration/excitation.rs"]
mod excitation;
#[path = "integration/fd.rs"]
mod fd;
#[path = "integration/frols_reference.rs"]
mod frols_reference;
#[path = "integration/ga.rs"]
mod ga;
#[path = "integration/ga_models.rs"]
mod ga_models;
#[path = "integration/hub.rs"]
mod hub;
#[path = "integration/identification.rs"]
mod identification;
#[path = "integration/import.rs"]
mod import;
#[path = "integration/inputs.rs"]
mod inputs;
#[path = "integration/jobs.rs"]
mod jobs;
#[path = "integration/layers.rs"]
mod layers;
#[path = "integration/model_files.rs"]
mod model_files;
#[path = "integration/modes.rs"]
mod modes;
#[path = "integration/nn.rs"]
mod nn;
#[path = "integration/prepare.rs"]
mod prepare;
#[path = "integration/random_arms.rs"]
mod random_arms;
#[path = "integration/settings.rs"]
mod settings;
#[path = "integration/signal.rs"]
mod signal;
#[path = "integration/sweep.rs"]
mod sweep;
#[path = "integration/validation.rs"]
mod validation;
