//! `flexarm identify --method frols`: the polynomial NARX options (the
//! engine's `FROLS_FIELDS` rows and `--criterion`), read into the job the
//! page's worker would run.

use flexarm::engine::ident::frols::{Criterion, FROLS_FIELDS, frols_from_text};
use flexarm::engine::ident::settings::field;
use flexarm::engine::jobs::JobKind;
use flexarm::engine::model::Lags;

use super::problem::{method_help, report};

fn frols_help(key: &str) -> String {
    method_help("FROLS", field(FROLS_FIELDS, key))
}

/// Options of the frols method.
#[derive(clap::Args)]
#[command(next_help_heading = "Polynomial NARX (frols)")]
pub struct FrolsArgs {
    #[arg(long, value_name = "L", allow_hyphen_values = true, help = frols_help("degree"))]
    pub degree: Option<String>,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = frols_help("terms"))]
    pub terms: Option<String>,
    #[arg(long = "max-terms", value_name = "N", allow_hyphen_values = true, help = frols_help("max-terms"))]
    pub max_terms: Option<String>,
    /// FROLS: the information criterion that chooses the number of terms when --terms is not given: aic, bic, fpe [default aic]
    #[arg(long, value_name = "CRITERION", allow_hyphen_values = true)]
    pub criterion: Option<String>,
}

/// The FROLS job of these options on `lags`; every refusal names its option.
pub fn config(args: &FrolsArgs, lags: Lags) -> Result<JobKind, String> {
    let criterion = match &args.criterion {
        None => Criterion::default(),
        Some(t) => t.parse().map_err(|e| format!("--criterion: {e}"))?,
    };
    let given_terms = args.terms.as_deref().is_some_and(|t| t.trim() != "0");
    if given_terms && (args.criterion.is_some() || args.max_terms.is_some()) {
        return Err(
            "--terms: give --terms N, or --criterion (with --max-terms), not both".to_string(),
        );
    }
    let text = |k: &str| match k {
        "degree" => args.degree.clone(),
        "terms" => args.terms.clone(),
        "max-terms" => args.max_terms.clone(),
        _ => None,
    };
    frols_from_text(&text, lags, criterion)
        .map(JobKind::Frols)
        .map_err(|e| report(&e))
}
