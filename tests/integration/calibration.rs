//! Monte Carlo calibration of the validation verdict and of the least-squares
//! coefficient standard errors (issue 17), seeded:
//!
//! - a true-order LS ARX on three inputs (white Gaussian, a two-level input
//!   held 3 samples, the product's composite PRBS) is rejected 3–7 % of the
//!   time (the rule's 5 % family-wise level);
//! - an under-ordered model (ny = nu = 1) is rejected ≥ 95 %, a model
//!   missing an input lag ≥ 90 %;
//! - the u² tests are void for the two-level input and run for the others;
//! - the standard errors agree with an independent formula to 1 % and
//!   their 95 % intervals cover the true coefficients 93–97 % of the time.
//!
//! The system: `y(t) = 1.5 y(t-1) - 0.7 y(t-2) + u(t-1) + 0.5 u(t-2) + v(t)`,
//! v white Gaussian of standard deviation [`NOISE`], input of unit peak;
//! N = [`SAMPLES`], the first half estimates, the second half tests (the
//! product's default split), correlation lags up to 20.

use flexarm::engine::ident::arx::uncertainty::arx_coefficient_errors;
use flexarm::engine::ident::arx::{ArxModel, fit_least_squares};
use flexarm::engine::model::{Lags, Predictor};
use flexarm::engine::signal::excitation::{Excitation, ExcitationKind};
use flexarm::engine::validation::{correlation_tests, evaluate};
use nalgebra::{DMatrix, DVector};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::f64::consts::PI;

const SAMPLES: usize = 1000;
/// Records per input for the false-rejection rate (≥ 200; the README's
/// figures use `FLEXARM_MC_RUNS=1000` in release).
const RUNS: u64 = 300;
/// Records per input and structure for the power figures.
const POWER_RUNS: u64 = 200;
const NOISE: f64 = 0.5;
const MAX_LAG: usize = 20;

fn gaussian(rng: &mut Xoshiro256PlusPlus, n: usize) -> Vec<f64> {
    (0..n)
        .map(|_| {
            let u1: f64 = 1.0 - rng.random::<f64>();
            let u2: f64 = rng.random::<f64>();
            (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
        })
        .collect()
}

fn lags(ny: usize, nu: usize) -> Lags {
    Lags { ny, nu, delay: 1 }
}

fn truth() -> ArxModel {
    ArxModel {
        lags: lags(2, 2),
        a: vec![1.5, -0.7],
        b: vec![1.0, 0.5],
    }
}

#[derive(Clone, Copy, Debug)]
enum Input {
    Gaussian,
    TwoLevelHeld3,
    CompositePrbs,
}

fn input(kind: Input, rng: &mut Xoshiro256PlusPlus, seed: u64) -> Vec<f64> {
    match kind {
        Input::Gaussian => gaussian(rng, SAMPLES),
        Input::TwoLevelHeld3 => {
            let mut level = 1.0;
            (0..SAMPLES)
                .map(|k| {
                    if k % 3 == 0 {
                        level = if rng.random::<f64>() < 0.5 { 1.0 } else { -1.0 };
                    }
                    level
                })
                .collect()
        }
        // The page's default clock: pulse width 0.01 s at 0.005 s samples.
        Input::CompositePrbs => Excitation {
            kind: ExcitationKind::Prbs,
            amplitude: 1.0,
            pulse_width: 2.0,
            seed,
            ..Excitation::default()
        }
        .generate(1.0, SAMPLES),
    }
}

/// One record of the true system.
fn record(kind: Input, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let u = input(kind, &mut rng, seed);
    let v = gaussian(&mut rng, SAMPLES);
    let m = truth();
    let mut y = vec![0.0; SAMPLES];
    let (mut yp, mut up) = (vec![0.0; 2], vec![0.0; 2]);
    for t in 2..SAMPLES {
        m.lags.gather(&y, &u, t, &mut yp, &mut up);
        y[t] = m.predict(&yp, &up) + NOISE * v[t];
    }
    (u, y)
}

/// Rejection counts of `runs` records for a model of `structure`:
/// (overall, per test in the order of `CorrelationTest::ALL`, applicable,
/// overall without the estimation-error term).
fn rejections(
    kind: Input,
    structure: Lags,
    seed0: u64,
    runs: u64,
) -> (usize, [usize; 5], [usize; 5], usize) {
    let (mut overall, mut uncorrected) = (0, 0);
    let (mut per, mut applicable) = ([0; 5], [0; 5]);
    for run in 0..runs {
        let (u, y) = record(kind, seed0 + run);
        let split = SAMPLES / 2;
        let m = fit_least_squares(&u, &y, structure, 0..split).unwrap();
        let ev = evaluate(&m, &u, &y, split, MAX_LAG);
        overall += !ev.correlations.iter().all(|c| c.passed) as usize;
        if structure == truth().lags {
            let e: Vec<f64> = (split..SAMPLES).map(|t| y[t] - ev.osa[t]).collect();
            let plain = correlation_tests(&u[split..], &e, MAX_LAG);
            uncorrected += !plain.iter().all(|c| c.passed) as usize;
        }
        for (k, c) in ev.correlations.iter().enumerate() {
            per[k] += !c.passed as usize;
            applicable[k] += c.applicable as usize;
        }
    }
    (overall, per, applicable, uncorrected)
}

/// `runs`, or `FLEXARM_MC_RUNS` when set (more runs for the README).
fn runs(default: u64) -> u64 {
    std::env::var("FLEXARM_MC_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn pct(k: usize, runs: u64) -> f64 {
    100.0 * k as f64 / runs as f64
}

#[test]
fn a_true_order_model_is_rejected_at_the_stated_rate() {
    for (kind, seed0) in [
        (Input::Gaussian, 10_000),
        (Input::TwoLevelHeld3, 20_000),
        (Input::CompositePrbs, 30_000),
    ] {
        let n = runs(RUNS);
        let (overall, per, applicable, uncorrected) = rejections(kind, lags(2, 2), seed0, n);
        eprintln!(
            "{kind:?}: true order rejected {:.1} % ({per:?} per test [ee, ue, u2e, u2e2, e_eu] of {n}; applicable {applicable:?}); without the estimation-error term {:.1} %",
            pct(overall, n),
            pct(uncorrected, n),
        );
        let rate = pct(overall, n);
        assert!((3.0..=7.0).contains(&rate), "{kind:?}: {rate} %");
        // Held-out residuals still carry the estimation error: ignoring it
        // rejects a correct model more often than stated.
        assert!(uncorrected > overall, "{kind:?}: {uncorrected} ≤ {overall}");
        // The u² tests are void for the two-level input, run for the others.
        let u2 = [applicable[2], applicable[3]];
        match kind {
            Input::TwoLevelHeld3 => assert_eq!(u2, [0, 0]),
            _ => assert_eq!(u2, [n as usize; 2]),
        }
        assert_eq!(applicable[0], n as usize);
    }
}

#[test]
fn wrong_structures_are_rejected() {
    for (kind, seed0) in [
        (Input::Gaussian, 40_000),
        (Input::TwoLevelHeld3, 50_000),
        (Input::CompositePrbs, 60_000),
    ] {
        let n = runs(POWER_RUNS);
        let (under, per_under, _, _) = rejections(kind, lags(1, 1), seed0, n);
        let (missing, per_missing, _, _) = rejections(kind, lags(2, 1), seed0, n);
        let (under, missing) = (pct(under, n), pct(missing, n));
        eprintln!(
            "{kind:?}: ny = nu = 1 rejected {under:.1} % {per_under:?}; nu = 1 (u(t-2) missing) rejected {missing:.1} % {per_missing:?} of {n}",
        );
        assert!(under >= 95.0, "{kind:?}: under-ordered {under}");
        assert!(missing >= 90.0, "{kind:?}: missing lag {missing}");
    }
}

/// The regressor matrix and targets of the estimation part, built here
/// independently of the engine.
fn normal_equations(u: &[f64], y: &[f64], end: usize) -> (DMatrix<f64>, DVector<f64>) {
    let rows = end - 2;
    let phi = DMatrix::from_fn(rows, 4, |r, c| {
        let t = r + 2;
        match c {
            0 => y[t - 1],
            1 => y[t - 2],
            2 => u[t - 1],
            _ => u[t - 2],
        }
    });
    let target = DVector::from_fn(rows, |r, _| y[r + 2]);
    (phi, target)
}

#[test]
fn standard_errors_agree_with_the_normal_equations_and_cover_the_truth() {
    let truth = truth();
    let theta0: Vec<f64> = truth.a.iter().chain(&truth.b).copied().collect();
    let split = SAMPLES / 2;
    let n = runs(400);
    let mut covered = [0usize; 4];
    let mut total = 0;
    for (kind, seed0) in [(Input::Gaussian, 70_000), (Input::CompositePrbs, 80_000)] {
        let mut estimates: Vec<[f64; 4]> = Vec::new();
        let mut mean_se = [0.0; 4];
        for run in 0..n / 2 {
            let (u, y) = record(kind, seed0 + run);
            let fit = fit_least_squares(&u, &y, lags(2, 2), 0..split).unwrap();
            let ce = arx_coefficient_errors(&fit, &u, &y, 0..split).unwrap();
            let se: Vec<f64> = ce.a_se.iter().chain(&ce.b_se).copied().collect();
            let theta: Vec<f64> = fit.a.iter().chain(&fit.b).copied().collect();
            // Independent: σ̂² (ΦᵀΦ)⁻¹ by the normal equations and an inverse.
            if run < 20 {
                let (phi, target) = normal_equations(&u, &y, split);
                let inv = (phi.transpose() * &phi).try_inverse().unwrap();
                let th = DVector::from_vec(theta.clone());
                let rss = (&target - &phi * th).norm_squared();
                let s2 = rss / (phi.nrows() - 4) as f64;
                for i in 0..4 {
                    let reference = (s2 * inv[(i, i)]).sqrt();
                    assert!(
                        (se[i] - reference).abs() <= 0.01 * reference,
                        "{kind:?} run {run}: SE[{i}] {} vs {reference}",
                        se[i]
                    );
                }
            }
            for i in 0..4 {
                covered[i] += ((theta[i] - theta0[i]).abs() <= 1.96 * se[i]) as usize;
                mean_se[i] += se[i] / (n / 2) as f64;
            }
            estimates.push([theta[0], theta[1], theta[2], theta[3]]);
        }
        total += estimates.len();
        // The SEs are the spread of the estimates across runs (to sampling
        // error: ±10 % at 200 runs is about two standard errors).
        for i in 0..4 {
            let k = estimates.len() as f64;
            let mean = estimates.iter().map(|e| e[i]).sum::<f64>() / k;
            let sd =
                (estimates.iter().map(|e| (e[i] - mean).powi(2)).sum::<f64>() / (k - 1.0)).sqrt();
            eprintln!(
                "{kind:?} coefficient {i}: mean SE {:.4}, spread of the estimates {sd:.4}",
                mean_se[i]
            );
            assert!(
                (sd / mean_se[i] - 1.0).abs() < 0.15,
                "{kind:?} {i}: {sd} vs {}",
                mean_se[i]
            );
        }
    }
    let coverage: Vec<f64> = covered
        .iter()
        .map(|c| 100.0 * *c as f64 / total as f64)
        .collect();
    let pooled = 100.0 * covered.iter().sum::<usize>() as f64 / (4 * total) as f64;
    eprintln!(
        "95 % intervals cover the truth: {coverage:?} % per coefficient, {pooled:.1} % pooled over {total} runs"
    );
    assert!((93.0..=97.0).contains(&pooled), "pooled coverage {pooled}");
    for (i, c) in coverage.iter().enumerate() {
        assert!((90.0..=99.0).contains(c), "coefficient {i}: {c} %");
    }
}
