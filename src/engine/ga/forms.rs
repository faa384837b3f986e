//! The one way text becomes a GA ARX configuration ([`ga_from_text`]): the
//! page's GA section and `flexarm identify --method ga` both call it, with
//! the text of each field or option by its key (`--bounds` as "LO,HI"), so
//! they accept and refuse alike, in the one wording of the rows of
//! [`super::settings`]. Choices (coding, fitness, refinement, …) come in a
//! base configuration; numbers not given take their row's default.

use super::arx_fit::ArxGaConfig;
use super::settings::{BOUNDS, GA_FIELDS};
use crate::engine::core::settings::SettingError;
use crate::engine::ident::settings::{LAG_FIELDS, collect, value};

/// "LO,HI": two values of the [`BOUNDS`] rows with `LO < HI`.
pub fn bounds_from_text(text: &str) -> Result<(f64, f64), SettingError> {
    let Some((lo, hi)) = text.split_once(',') else {
        return Err(BOUNDS[0].error(format!(
            "bounds must be LO,HI (two numbers in {} with LO < HI), got '{}'",
            BOUNDS[0].range(),
            text.trim()
        )));
    };
    let (lo, hi) = (BOUNDS[0].parse(lo)?, BOUNDS[1].parse(hi)?);
    if lo < hi {
        Ok((lo, hi))
    } else {
        Err(BOUNDS[0].error(format!(
            "lower bound must be below the upper bound, got {lo} ≥ {hi}"
        )))
    }
}

/// The GA ARX configuration of these texts ([`GA_FIELDS`], `bounds`,
/// and the input `delay` of the lags); what is not given keeps `base`
/// (the choices) or the row's default; `mutation-rate` not given keeps
/// `base`'s (by default 0.7 / chromosome length).
pub fn ga_from_text(
    text: &dyn Fn(&str) -> Option<String>,
    base: &ArxGaConfig,
) -> Result<ArxGaConfig, Vec<SettingError>> {
    let mut errors = Vec::new();
    let mut get = |k| value(GA_FIELDS, k, text, &mut errors);
    let mut cfg = ArxGaConfig {
        order: get("order") as usize,
        refine_every: get("refine-every") as usize,
        refine_iterations: get("refine-iterations") as usize,
        ..base.clone()
    };
    cfg.ga.population = get("population") as usize;
    cfg.ga.generations = get("generations") as usize;
    cfg.ga.generation_gap = get("generation-gap");
    cfg.ga.precision = get("precision") as u32;
    cfg.ga.selective_pressure = get("selective-pressure");
    cfg.ga.crossover_rate = get("crossover-rate");
    cfg.ga.seed = get("seed") as u64;
    if text("mutation-rate").is_some() {
        cfg.ga.mutation_rate = Some(get("mutation-rate"));
    }
    if text("delay").is_some() {
        cfg.delay = value(LAG_FIELDS, "delay", text, &mut errors) as usize;
    }
    if let Some(t) = text("bounds") {
        match bounds_from_text(&t) {
            Ok(b) => cfg.bounds = b,
            Err(e) => errors.push(e),
        }
    }
    collect(cfg, errors)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_configs_defaults() {
        let none = |_: &str| None;
        let d = ArxGaConfig::default();
        assert_eq!(ga_from_text(&none, &d), Ok(d.clone()));
        assert_eq!((BOUNDS[0].default, BOUNDS[1].default), d.bounds);
        assert_eq!(d.ga.mutation_rate, None);
    }

    #[test]
    fn refusals_name_the_setting() {
        let t = |k: &str| match k {
            "population" => Some("1".to_string()),
            "bounds" => Some("2,1".to_string()),
            "mutation-rate" => Some("0.01".to_string()),
            _ => None,
        };
        let e = ga_from_text(&t, &ArxGaConfig::default()).unwrap_err();
        let msgs: Vec<&str> = e.iter().map(|e| e.message.as_str()).collect();
        assert_eq!(
            msgs,
            [
                "number of individuals must be a whole number in 2..=100000, got '1'",
                "lower bound must be below the upper bound, got 2 ≥ 1",
            ]
        );
        assert_eq!(
            bounds_from_text("-1").unwrap_err().message,
            "bounds must be LO,HI (two numbers in -1000..=1000 with LO < HI), got '-1'"
        );
        assert_eq!(
            bounds_from_text("-1,x").unwrap_err().message,
            "upper bound (× ‖y‖) must be a number in -1000..=1000, got 'x'"
        );
        let ok = |k: &str| (k == "mutation-rate").then(|| "0.01".to_string());
        let cfg = ga_from_text(&ok, &ArxGaConfig::default()).unwrap();
        assert_eq!(cfg.ga.mutation_rate, Some(0.01));
    }
}
