//! The five correlation-based model validity tests of Billings & Voon (1986),
//! seed eq. 17, on residuals `ε` and input `u`:
//!
//! ```text
//! φ_εε(τ)     = E[ε(t-τ) ε(t)]                  = δ(τ)
//! φ_uε(τ)     = E[u(t-τ) ε(t)]                  = 0  ∀τ
//! φ_u²ε(τ)    = E[(u²(t-τ) - mean u²) ε(t)]     = 0  ∀τ
//! φ_u²ε²(τ)   = E[(u²(t-τ) - mean u²) ε²'(t)]   = 0  ∀τ
//! φ_ε(εu)(τ)  = E[ε(t) ε(t-1-τ) u(t-1-τ)]       = 0  τ ≥ 0
//! ```
//!
//! Before correlating, `ε` and `u` are made zero-mean, `u²` and `ε²` are
//! formed from the zero-mean signals and have their own means removed
//! (`ε²' = ε² - mean ε²`, as Billings & Voon do; without it the test is
//! dominated by the mean of `ε²`), and so is the product `εu`. Each
//! correlation is normalised as seed eq. 18:
//!
//! ```text
//! φ̂_ab(τ) = Σ_{t=1}^{N-τ} a(t) b(t+τ) / sqrt( Σ a² · Σ b² )     ∈ [-1, 1]
//! ```
//!
//! and judged against the 95 % band `±1.96/√N` (N = residual count).
//!
//! Lags reported: `ee` and `e_eu` on `0..=max_lag`; `ue`, `u2e`, `u2e2` on
//! `-max_lag..=max_lag` (negative τ: the residual leads the input, which
//! shows feedback rather than a model defect). `within_band` is the fraction
//! with `|φ| ≤ band` over the contract's lags (docs/interfaces.md): `1..=max_lag`
//! for `ee`, `0..=max_lag` for the others.
//!
//! Verdict (`passed`): the calibrated rule of [`super::portmanteau`]: per
//! test a portmanteau statistic `Q` over the judged lags (the input's own
//! correlation and the model's estimation error accounted for) against its
//! χ² distribution, the applicable tests combined by Holm's procedure at
//! 5 % family-wise. `within_band` stays as a description of the plots; the
//! plots show the raw correlations and their bands, which are not the
//! verdict (neighbouring lags of a coloured input are not independent).
//!
//! A sequence with zero energy after mean removal (e.g. exactly zero
//! residuals) has no structure to test: its correlations are reported as 0.
//! For a two-level input (PRBS, bang-bang) `u²` is an affine function of `u`,
//! so φu²ε and φu²ε² would only repeat φuε: they are marked not
//! `applicable`, their values are 0 and they pass.

use serde::{Deserialize, Serialize};

use crate::engine::core::choice::choice;

choice! {
    /// One of the five tests of seed eq. 17, in its order; the label is the
    /// plot's (`"φu²e"`), the key the JSON's (`"u2e"`).
    pub enum CorrelationTest: "correlation test" {
        /// Residual autocorrelation `φ_εε`.
        Ee = "ee" => "φee",
        /// Input–residual cross-correlation `φ_uε`.
        Ue = "ue" => "φue",
        /// `φ_u²ε`.
        U2e = "u2e" => "φu²e",
        /// `φ_u²ε²`.
        U2e2 = "u2e2" => "φu²e²",
        /// `φ_ε(εu)`.
        EEu = "e_eu" => "φe(eu)",
    }
}

impl CorrelationTest {
    /// Whether the test is defined for negative lags too (`∀τ`).
    fn two_sided(self) -> bool {
        matches!(
            self,
            CorrelationTest::Ue | CorrelationTest::U2e | CorrelationTest::U2e2
        )
    }

    /// The first lag the verdict counts (1 for `ee`: φ_εε(0) = 1 always).
    fn first_judged_lag(self) -> i64 {
        if self == CorrelationTest::Ee { 1 } else { 0 }
    }
}

use super::portmanteau::{self, EstimationError, Judged};

/// One normalised correlation function and its verdict.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Correlation {
    /// Which test.
    pub test: CorrelationTest,
    /// Lags τ in samples, ascending.
    pub lags: Vec<i64>,
    /// `φ̂(τ)`, index-aligned with `lags`, in [-1, 1].
    pub values: Vec<f64>,
    /// The 95 % confidence band `1.96/√N`.
    pub band: f64,
    /// Fraction of the judged lags (`1..=max_lag` for ee, `0..=max_lag`
    /// otherwise) with `|φ| ≤ band`.
    pub within_band: f64,
    /// The portmanteau statistic `Q` over the judged lags (NaN when void).
    pub statistic: f64,
    /// Its degrees of freedom: the number of judged lags.
    pub dof: usize,
    /// `P(χ²(dof) > Q)` (NaN when void).
    pub p_value: f64,
    /// Not rejected by Holm's procedure over the applicable tests at 5 %.
    pub passed: bool,
    /// False when the test cannot say anything on this input: the u² tests
    /// on a two-level input (then `values` are 0 and the test passes).
    pub applicable: bool,
    /// Residual samples N.
    pub n: usize,
}

/// The five tests of seed eq. 17 on residuals `e` and input `u` (over their
/// common length N), lags up to `max_lag`, for residuals of a known model
/// (no estimation error: see [`correlation_tests_with`]).
pub fn correlation_tests(u: &[f64], e: &[f64], max_lag: usize) -> Vec<Correlation> {
    correlation_tests_with(u, e, max_lag, None)
}

/// [`correlation_tests`] for the residuals of an estimated model, whose
/// estimation error `est` the verdict accounts for
/// (see [`super::portmanteau`]).
pub fn correlation_tests_with(
    u: &[f64],
    e: &[f64],
    max_lag: usize,
    est: Option<&EstimationError>,
) -> Vec<Correlation> {
    let n = u.len().min(e.len());
    let (u, e) = (&u[..n], &e[..n]);

    // Zero-mean signals and the derived sequences of the module notes.
    let ec = centred(e.iter().copied());
    let uc = centred(u.iter().copied());
    let mut u2 = centred(uc.iter().map(|v| v * v));
    // A two-level input (PRBS, bang-bang) makes u² an affine function of u:
    // the u² tests would only repeat φuε (or correlate rounding noise), so
    // they are void. Detected as u² having no energy of its own (relative to
    // Σ u⁴, so that rounding of the mean does not count) or |corr(u², u)| ≈ 1.
    let u2_applicable = {
        let raw: f64 = uc.iter().map(|v| v.powi(4)).sum();
        let (eu2, euc) = (energy(&u2), energy(&uc));
        let dot: f64 = u2.iter().zip(&uc).map(|(a, b)| a * b).sum();
        eu2 > 1e-12 * raw && dot.abs() < (1.0 - 1e-9) * (eu2 * euc).sqrt()
    };
    if !u2_applicable {
        u2.iter_mut().for_each(|v| *v = 0.0);
    }
    let e2 = centred(ec.iter().map(|v| v * v));
    let eu = centred(ec.iter().zip(&uc).map(|(a, b)| a * b));

    let band = if n > 0 {
        1.96 / (n as f64).sqrt()
    } else {
        f64::NAN
    };
    let max = max_lag as i64;

    let mut tests: Vec<Correlation> = CorrelationTest::ALL
        .iter()
        .map(|&test| {
            let lags: Vec<i64> = if test.two_sided() {
                (-max..=max).collect()
            } else {
                (0..=max).collect()
            };
            // (a, b, offset): φ(τ) = Σ a(t) b(t + τ + offset) / sqrt(Σa² Σb²).
            let (a, b, offset) = match test {
                CorrelationTest::Ee => (&ec, &ec, 0),
                CorrelationTest::Ue => (&uc, &ec, 0),
                CorrelationTest::U2e => (&u2, &ec, 0),
                CorrelationTest::U2e2 => (&u2, &e2, 0),
                // E[ε(t) (εu)(t-1-τ)]: εu leads ε by 1 + τ.
                CorrelationTest::EEu => (&eu, &ec, 1),
            };
            let (ea, eb) = (energy(a), energy(b));
            let values: Vec<f64> = lags
                .iter()
                .map(|&tau| normalised_with(a, b, tau + offset, ea, eb))
                .collect();
            let applicable =
                u2_applicable || !matches!(test, CorrelationTest::U2e | CorrelationTest::U2e2);
            let within_band = within(test, &lags, &values, band, n);
            let (shifts, judged): (Vec<usize>, Vec<f64>) = lags
                .iter()
                .zip(&values)
                .filter(|(tau, _)| **tau >= test.first_judged_lag())
                .map(|(tau, v)| ((*tau + offset) as usize, *v))
                .unzip();
            let dof = shifts.len();
            let statistic = if applicable && n > 0 {
                portmanteau::statistic(
                    &Judged {
                        a,
                        shifts,
                        values: judged,
                        ljung_box: test == CorrelationTest::Ee,
                        white: matches!(test, CorrelationTest::Ee | CorrelationTest::EEu),
                        corrected: matches!(
                            test,
                            CorrelationTest::Ee | CorrelationTest::Ue | CorrelationTest::U2e
                        ),
                    },
                    est,
                )
            } else {
                f64::NAN
            };
            Correlation {
                test,
                lags,
                values,
                band,
                within_band,
                statistic,
                dof,
                p_value: portmanteau::p_value(statistic, dof),
                passed: true,
                applicable,
                n,
            }
        })
        .collect();
    // Holm over the applicable tests; nothing passes on no data.
    let p: Vec<Option<f64>> = tests
        .iter()
        .map(|c| (c.applicable || n == 0).then_some(c.p_value))
        .collect();
    for (c, passed) in tests
        .iter_mut()
        .zip(portmanteau::holm(&p, portmanteau::LEVEL))
    {
        c.passed = passed && n > 0;
    }
    tests
}

/// `v - mean(v)` collected.
fn centred(v: impl Iterator<Item = f64> + Clone) -> Vec<f64> {
    let (sum, count) = v.clone().fold((0.0, 0usize), |(s, c), x| (s + x, c + 1));
    let mean = if count > 0 { sum / count as f64 } else { 0.0 };
    v.map(|x| x - mean).collect()
}

/// Seed eq. 18: `Σ_t a(t) b(t+τ) / sqrt(Σa² Σb²)`, τ of either sign; 0 when
/// either sequence has no energy. (The tests use it; the engine computes the
/// energies once per test with [`normalised_with`].)
#[cfg(test)]
fn normalised(a: &[f64], b: &[f64], tau: i64) -> f64 {
    normalised_with(a, b, tau, energy(a), energy(b))
}

/// `Σ x²`.
fn energy(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum()
}

/// [`normalised`] with the energies `Σa²`, `Σb²` computed once per test.
fn normalised_with(a: &[f64], b: &[f64], tau: i64, ea: f64, eb: f64) -> f64 {
    let n = a.len().min(b.len());
    let denom = (ea * eb).sqrt();
    if denom.is_nan() || denom <= 0.0 || denom.is_infinite() {
        return 0.0;
    }
    let shift = tau.unsigned_abs() as usize;
    if shift >= n {
        return 0.0;
    }
    let num: f64 = if tau >= 0 {
        a[..n - shift]
            .iter()
            .zip(&b[shift..n])
            .map(|(x, y)| x * y)
            .sum()
    } else {
        a[shift..n]
            .iter()
            .zip(&b[..n - shift])
            .map(|(x, y)| x * y)
            .sum()
    };
    num / denom
}

/// `within_band` over the judged lags (0 without data).
fn within(test: CorrelationTest, lags: &[i64], values: &[f64], band: f64, n: usize) -> f64 {
    if n == 0 {
        return 0.0;
    }
    let (mut m, mut inside) = (0usize, 0usize);
    for (_, v) in lags
        .iter()
        .zip(values)
        .filter(|(tau, _)| **tau >= test.first_judged_lag())
    {
        m += 1;
        inside += (v.abs() <= band) as usize;
    }
    if m == 0 {
        1.0
    } else {
        inside as f64 / m as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_and_labels() {
        let keys: Vec<_> = CorrelationTest::ALL.iter().map(|t| t.key()).collect();
        assert_eq!(keys, ["ee", "ue", "u2e", "u2e2", "e_eu"]);
        assert_eq!(CorrelationTest::U2e2.label(), "φu²e²");
        assert_eq!(
            serde_json::to_string(&CorrelationTest::EEu).unwrap(),
            "\"e_eu\""
        );
    }

    #[test]
    fn normalisation_by_hand() {
        // a = [1, -1, 1, -1] (zero mean): φ_aa(1) = (-1-1-1)/4 = -0.75
        let a = [1.0, -1.0, 1.0, -1.0];
        assert_eq!(normalised(&a, &a, 0), 1.0);
        assert_eq!(normalised(&a, &a, 1), -0.75);
        assert_eq!(normalised(&a, &a, -1), -0.75);
        assert_eq!(normalised(&a, &a, 4), 0.0);
        // b = a shifted right by one: φ_ab(1) = Σ a(t) b(t+1) = 3 / 4
        let b = [0.0, 1.0, -1.0, 1.0];
        assert!((normalised(&a, &b, 1) - 3.0 / (4.0_f64 * 3.0).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn e_eu_picks_up_a_product_term() {
        // ε(t) = 0.8 ε(t-1) u(t-1) + white: φ_ε(εu)(0) is large.
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(11);
        let n = 2000;
        let u: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let mut e = vec![0.0; n];
        for t in 1..n {
            e[t] = 0.8 * e[t - 1] * u[t - 1] + rng.random_range(-1.0..1.0);
        }
        let c = correlation_tests(&u, &e, 10);
        let eeu = &c[4];
        assert_eq!(eeu.test, CorrelationTest::EEu);
        assert!(eeu.values[0] > 5.0 * eeu.band, "{}", eeu.values[0]);
        assert!(!eeu.passed);
    }

    #[test]
    fn u2_tests_are_void_for_any_two_level_input() {
        // ±0.3 balanced: the mean is zero up to rounding only.
        let e: Vec<f64> = (0..400).map(|k| ((k * 37 % 17) as f64) - 8.0).collect();
        for (a, period) in [(0.3, 2), (0.3, 5), (1.0, 7), (2.5, 3)] {
            let u: Vec<f64> = (0..400)
                .map(|k| if (k / period) % 2 == 0 { a } else { -a })
                .collect();
            let c = correlation_tests(&u, &e, 10);
            assert!(
                !c[2].applicable && !c[3].applicable,
                "a = {a}, period {period}"
            );
            assert!(c[2].values.iter().chain(&c[3].values).all(|v| *v == 0.0));
        }
        // A three-level input keeps them.
        let u: Vec<f64> = (0..400).map(|k| [0.0, 1.0, -1.0, 1.0][k % 4]).collect();
        let c = correlation_tests(&u, &e, 10);
        assert!(c[2].applicable && c[3].applicable);
    }

    #[test]
    fn empty_and_flat_inputs_do_not_panic() {
        let c = correlation_tests(&[], &[], 5);
        assert!(c.iter().all(|t| !t.passed && t.within_band == 0.0));
        // Binary input: u² is constant, so φu²e has nothing to test (all 0).
        let u: Vec<f64> = (0..100)
            .map(|k| if k % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let e: Vec<f64> = (0..100).map(|k| ((k * 37 % 17) as f64) - 8.0).collect();
        let c = correlation_tests(&u, &e, 5);
        assert!(c[2].values.iter().all(|v| *v == 0.0));
        assert!(c.iter().all(|t| t.values.iter().all(|v| v.is_finite())));
        assert!(c[2].passed && c[2].within_band == 1.0 && !c[2].applicable);
        assert!(c[3].values.iter().all(|v| *v == 0.0) && !c[3].applicable);
        assert!(c[1].applicable && c[1].values.iter().any(|v| *v != 0.0));
    }
}
