//! The identification report: the JSON of `flexarm identify` (docs/interfaces.md)
//! and the page's "Validation" export.
//!
//! ```text
//! {"method", "output", "input", "ny", "nu", "delay", "samples", "split",
//!  "train": {"osa": Metrics, "mpo": Metrics, "sse_osa"},
//!  "test":  {"osa": Metrics, "mpo": Metrics, "sse_osa"},
//!  "mpo_diverged", "mpo_diverged_at",
//!  "correlation": {"band", "max_lag", "n", "passed", "rule", "level",
//!                  "tests": {"ee" | "ue" | "u2e" | "u2e2" | "e_eu":
//!                            {"label", "within_band", "statistic", "dof",
//!                             "p_value", "passed", "applicable",
//!                             "lags", "values"}}},
//!  "history": [...], "model": {...}?,
//!  "coefficients": {"a", "a_se", "b", "b_se", "sigma", "dof", "covariance"}?,
//!  "modes": [{"frequency_hz", "damping", "kind", "poles"}]?,
//!  "horizon_rrse": {"1", "2", "5", "10", "20", "50", "inf"}?,
//!  "polynomial": {"equation", "degree", "criterion"?, "curve",
//!                 "err_sum", "terms": [{"term", "parameter", "err"}]}?}
//! ```
//!
//! `modes` (linear models): the rigid body, then one entry per complex pole
//! pair ascending ([`super::modes`]); `horizon_rrse`: the test RRSE per
//! prediction horizon, `"1"` the one-step and `"inf"` the free run
//! ([`super::horizon`]).
//!
//! `polynomial`: for `frols`, the chosen terms in the order FROLS chose
//! them, each with its parameter and error reduction ratio, their ERR sum
//! (the explained fraction of the estimation output's energy), the model as
//! an equation, and the criterion per number of terms that chose how many.
//!
//! `passed` per test: not rejected by the rule (`rule`, at family-wise
//! `level` 0.05; [`super::portmanteau`]); `statistic` is the portmanteau Q
//! on `dof` degrees of freedom and `p_value` its χ² upper tail (`null` for
//! a void test). `coefficients`: for `ls`, the standard errors of the ARX
//! coefficients ([`super::uncertainty`]).
//!
//! `Metrics` is `{"rrse", "fit_percent", "mse", "sse", "n"}`. `sse_osa` is
//! the part's one-step-ahead SSE (seed eq. 13). `history` is the best
//! sum-squared error per epoch or generation (empty for `ls`). Non-finite
//! numbers are written as `null` and read back as NaN.

use serde::{Deserialize, Deserializer, Serialize};

use super::horizon::HorizonRrse;
use super::metrics::f64_or_nan;
use super::modes::ModeEntry;
use super::{Correlation, CorrelationTest, Evaluation, Metrics, PartMetrics};
use crate::engine::ident::Method;
use crate::engine::ident::arx::uncertainty::CoefficientErrors;
use crate::engine::ident::frols::{Criterion, PolyModel};
use crate::engine::model::Lags;

/// Metrics of one part of the record in the report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PartReport {
    /// One-step-ahead metrics.
    pub osa: Metrics,
    /// Model predicted output metrics.
    pub mpo: Metrics,
    /// One-step-ahead sum-squared error of this part, (output unit)².
    #[serde(deserialize_with = "f64_or_nan")]
    pub sse_osa: f64,
}

impl From<&PartMetrics> for PartReport {
    fn from(p: &PartMetrics) -> Self {
        PartReport {
            osa: p.osa,
            mpo: p.mpo,
            sse_osa: p.osa.sse,
        }
    }
}

/// One correlation test in the report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TestReport {
    /// Plot label, e.g. "φu²e".
    pub label: String,
    /// Fraction of judged lags inside the band (see [`super::correlation`]).
    pub within_band: f64,
    /// Portmanteau statistic Q (NaN/`null` when void).
    #[serde(default = "nan", deserialize_with = "f64_or_nan")]
    pub statistic: f64,
    /// Degrees of freedom of Q.
    #[serde(default)]
    pub dof: usize,
    /// `P(χ²(dof) > Q)` (NaN/`null` when void).
    #[serde(default = "nan", deserialize_with = "f64_or_nan")]
    pub p_value: f64,
    /// Not rejected by the rule.
    pub passed: bool,
    /// False for the u² tests on a two-level input (see [`super::correlation`]).
    #[serde(default = "yes")]
    pub applicable: bool,
    /// Lags τ in samples.
    pub lags: Vec<i64>,
    /// Normalised correlation at each lag.
    pub values: Vec<f64>,
}

impl From<&Correlation> for TestReport {
    fn from(c: &Correlation) -> Self {
        TestReport {
            label: c.test.label().to_string(),
            within_band: c.within_band,
            statistic: c.statistic,
            dof: c.dof,
            p_value: c.p_value,
            passed: c.passed,
            applicable: c.applicable,
            lags: c.lags.clone(),
            values: c.values.clone(),
        }
    }
}

/// The five tests by key.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CorrelationTests {
    /// φ_εε.
    pub ee: TestReport,
    /// φ_uε.
    pub ue: TestReport,
    /// φ_u²ε.
    pub u2e: TestReport,
    /// φ_u²ε².
    pub u2e2: TestReport,
    /// φ_ε(εu).
    pub e_eu: TestReport,
}

/// The correlation section of the report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CorrelationReport {
    /// 95 % band `1.96/√N`.
    #[serde(deserialize_with = "f64_or_nan")]
    pub band: f64,
    /// Largest lag.
    pub max_lag: usize,
    /// Residual samples N (the test part).
    pub n: usize,
    /// No test rejected by the rule.
    pub passed: bool,
    /// The rule, in words ([`super::RULE`]).
    #[serde(default)]
    pub rule: String,
    /// Its family-wise level ([`super::LEVEL`]).
    #[serde(default = "nan", deserialize_with = "f64_or_nan")]
    pub level: f64,
    /// The tests by key.
    pub tests: CorrelationTests,
}

/// The identification report (see the module notes for the JSON shape).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// "mlp", "rbf", "ga" or "ls".
    pub method: Method,
    /// Output column name.
    pub output: String,
    /// Input column name.
    pub input: String,
    /// Output lags.
    pub ny: usize,
    /// Input lags.
    pub nu: usize,
    /// Input delay, samples.
    pub delay: usize,
    /// Samples in the record.
    pub samples: usize,
    /// First test sample.
    pub split: usize,
    /// Estimation part.
    pub train: PartReport,
    /// Held-out part.
    pub test: PartReport,
    /// Whether the free run was capped (diverged).
    pub mpo_diverged: bool,
    /// First capped free-run sample.
    pub mpo_diverged_at: Option<usize>,
    /// Correlation tests on the test part's OSA residuals.
    pub correlation: CorrelationReport,
    /// Best sum-squared error per epoch or generation.
    #[serde(deserialize_with = "vec_f64_or_nan")]
    pub history: Vec<f64>,
    /// The largest |root| of a linear model's output polynomial A(q) (below
    /// 1: stable), when the caller attaches it (ls, ga).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_pole_modulus: Option<f64>,
    /// The fitted model as JSON, when the caller attaches it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<serde_json::Value>,
    /// Standard errors of a least-squares ARX model's coefficients.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coefficients: Option<CoefficientErrors>,
    /// A linear model's modes: the rigid body, then its complex pairs
    /// ascending (continuous-time equivalents at the sample period).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes: Option<Vec<ModeEntry>>,
    /// Test RRSE per prediction horizon (`"1"` … `"inf"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub horizon_rrse: Option<HorizonRrse>,
    /// A polynomial NARX model's terms, equation and criterion curve.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polynomial: Option<PolyReport>,
}

/// One chosen term of a polynomial NARX model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TermReport {
    /// "y(k-1)u(k-1)^2".
    pub term: String,
    /// Its parameter θ, data units.
    pub parameter: f64,
    /// Its error reduction ratio when chosen.
    pub err: f64,
}

/// The `polynomial` section of the report (module notes).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolyReport {
    /// "y(k) = 0.5 y(k-1) + …".
    pub equation: String,
    /// The candidates' degree.
    pub degree: usize,
    /// The criterion that chose the number of terms (none: it was given).
    #[serde(default)]
    pub criterion: Option<Criterion>,
    /// The criterion for 1, 2, … terms.
    #[serde(default)]
    pub curve: Vec<f64>,
    /// Σ ERR of the chosen terms.
    pub err_sum: f64,
    /// The chosen terms.
    pub terms: Vec<TermReport>,
}

impl From<&PolyModel> for PolyReport {
    fn from(m: &PolyModel) -> Self {
        PolyReport {
            equation: m.equation(),
            degree: m.degree,
            criterion: m.criterion,
            curve: m.curve.clone(),
            err_sum: m.err.iter().sum(),
            terms: (0..m.terms.len())
                .map(|i| TermReport {
                    term: m.term_name(i),
                    parameter: m.theta[i],
                    err: m.err[i],
                })
                .collect(),
        }
    }
}

fn yes() -> bool {
    true
}

fn nan() -> f64 {
    f64::NAN
}

fn vec_f64_or_nan<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    let v = Vec::<Option<f64>>::deserialize(d)?;
    Ok(v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
}

impl Report {
    /// Builds the report of `eval` (from [`super::evaluate`]) for a model of
    /// structure `lags`. `model` is left `None`; set it to attach the model.
    pub fn new(
        method: Method,
        output: &str,
        input: &str,
        lags: Lags,
        eval: &Evaluation,
        history: Vec<f64>,
    ) -> Report {
        let find = |t: CorrelationTest| -> TestReport {
            eval.correlations
                .iter()
                .find(|c| c.test == t)
                .map(TestReport::from)
                .unwrap_or_else(|| TestReport {
                    label: t.label().to_string(),
                    within_band: 0.0,
                    statistic: f64::NAN,
                    dof: 0,
                    p_value: f64::NAN,
                    passed: false,
                    applicable: true,
                    lags: Vec::new(),
                    values: Vec::new(),
                })
        };
        let n = eval.correlations.first().map_or(0, |c| c.n);
        let band = eval.correlations.first().map_or(f64::NAN, |c| c.band);
        let tests = CorrelationTests {
            ee: find(CorrelationTest::Ee),
            ue: find(CorrelationTest::Ue),
            u2e: find(CorrelationTest::U2e),
            u2e2: find(CorrelationTest::U2e2),
            e_eu: find(CorrelationTest::EEu),
        };
        let passed = [&tests.ee, &tests.ue, &tests.u2e, &tests.u2e2, &tests.e_eu]
            .iter()
            .all(|t| t.passed);
        Report {
            method,
            output: output.to_string(),
            input: input.to_string(),
            ny: lags.ny,
            nu: lags.nu,
            delay: lags.delay,
            samples: eval.osa.len(),
            split: eval.split,
            train: PartReport::from(&eval.train),
            test: PartReport::from(&eval.test),
            mpo_diverged: eval.mpo_diverged,
            mpo_diverged_at: eval.mpo_diverged_at,
            correlation: CorrelationReport {
                band,
                max_lag: eval.max_lag,
                n,
                passed,
                rule: super::RULE.to_string(),
                level: super::LEVEL,
                tests,
            },
            history,
            max_pole_modulus: None,
            model: None,
            coefficients: None,
            modes: None,
            horizon_rrse: None,
            polynomial: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::ident::arx::ArxModel;
    use crate::engine::validation::evaluate;

    #[test]
    fn json_has_the_contract_keys_and_round_trips() {
        let lags = Lags::new(1, 1, 1);
        let m = ArxModel {
            lags,
            a: vec![0.5],
            b: vec![1.0],
        };
        let u: Vec<f64> = (0..400).map(|k| ((k * 29 % 13) as f64) - 6.0).collect();
        let y: Vec<f64> = (0..400).map(|k| (k as f64 * 0.1).sin()).collect();
        let ev = evaluate(&m, &u, &y, 200, 20);
        let r = Report::new(Method::Ls, "hub_angle", "torque", lags, &ev, vec![3.0, 2.0]);
        let v = serde_json::to_value(&r).unwrap();
        for key in [
            "method",
            "output",
            "input",
            "ny",
            "nu",
            "train",
            "test",
            "correlation",
            "history",
        ] {
            assert!(v.get(key).is_some(), "missing {key}");
        }
        assert!(v["train"]["osa"]["rrse"].is_number());
        assert!(v["train"]["mpo"]["rrse"].is_number());
        assert!(v["train"]["sse_osa"].is_number());
        assert!(v["test"]["mpo"]["rrse"].is_number());
        assert_eq!(v["correlation"]["max_lag"], 20);
        assert!((v["correlation"]["band"].as_f64().unwrap() - 1.96 / 200f64.sqrt()).abs() < 1e-15);
        for key in ["ee", "ue", "u2e", "u2e2", "e_eu"] {
            assert!(
                v["correlation"]["tests"][key]["within_band"].is_number(),
                "{key}"
            );
        }
        assert!(v.get("model").is_none());
        assert_eq!(v["correlation"]["level"], 0.05);
        assert!(v["correlation"]["rule"].as_str().unwrap().contains("Holm"));
        for key in ["ee", "ue", "e_eu"] {
            let t = &v["correlation"]["tests"][key];
            let p = t["p_value"].as_f64().unwrap();
            assert!((0.0..=1.0).contains(&p) && t["statistic"].as_f64().unwrap() >= 0.0);
            assert!(t["passed"].is_boolean() && t["dof"].as_u64().unwrap() >= 20);
        }
        // NaN p-values (void tests) do not compare equal: compare the text.
        let back: Report = serde_json::from_value(v).unwrap();
        assert_eq!(
            serde_json::to_string(&back).unwrap(),
            serde_json::to_string(&r).unwrap()
        );
    }
}
