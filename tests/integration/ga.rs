//! GA integration tests: operator statistics (SUS, ranking, crossover,
//! mutation, Gray code), convergence on sphere and Rastrigin, ARX fitting
//! against least squares (one-step-ahead and free-run), determinism.

use crate::common::seeded;
use flexarm::engine::ga::chromosome::{Layout, from_gray, gene_value, to_gray};
use flexarm::engine::ga::operators::{crossover_single_point, mutate, ranking, sus};
use flexarm::engine::ga::{ArxGa, ArxGaConfig, Ga, GaConfig, best_of_orders};
use flexarm::engine::ident::IdentError;
use flexarm::engine::ident::arx::{ArxModel, ArxObjective, Coding, Fitness, fit_least_squares};
use flexarm::engine::model::Lags;
use flexarm::engine::model::predict::model_predicted;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

fn rng(seed: u64) -> Xoshiro256PlusPlus {
    Xoshiro256PlusPlus::seed_from_u64(seed)
}

// Standard normal by Box-Muller.
fn gauss(r: &mut Xoshiro256PlusPlus) -> f64 {
    let u1: f64 = 1.0 - r.random::<f64>();
    let u2: f64 = r.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

// A random binary (±1) input held for 1..=3 samples: rich, PRBS-like.
fn binary_input(n: usize, seed: u64) -> Vec<f64> {
    let mut r = rng(seed);
    let mut u = Vec::with_capacity(n);
    while u.len() < n {
        let v = if r.random::<bool>() { 1.0 } else { -1.0 };
        let hold = r.random_range(1..=3);
        for _ in 0..hold {
            u.push(v);
        }
    }
    u.truncate(n);
    u
}

// The second-order test system y(t) = 1.5 y(t-1) - 0.7 y(t-2) + u(t-1) + 0.5 u(t-2)
// (poles 0.75 ± 0.37i, |p| = 0.84).
const A: [f64; 2] = [1.5, -0.7];
const B: [f64; 2] = [1.0, 0.5];
const LAGS2: Lags = Lags::new(2, 2, 1);

/// Equation-error (ARX) data: white noise of std `sigma` enters the equation.
fn arx_data(n: usize, sigma: f64, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let u = binary_input(n, seed);
    let mut r = rng(seed + 1000);
    let mut y = vec![0.0; n];
    for t in 2..n {
        y[t] = A[0] * y[t - 1]
            + A[1] * y[t - 2]
            + B[0] * u[t - 1]
            + B[1] * u[t - 2]
            + sigma * gauss(&mut r);
    }
    (u, y)
}

/// Output-error data: the noise-free response plus white measurement noise.
/// Also returns the noise-free output.
fn oe_data(n: usize, sigma: f64, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let u = binary_input(n, seed);
    let mut r = rng(seed + 2000);
    let mut x = vec![0.0; n];
    for t in 2..n {
        x[t] = A[0] * x[t - 1] + A[1] * x[t - 2] + B[0] * u[t - 1] + B[1] * u[t - 2];
    }
    let y = x.iter().map(|v| v + sigma * gauss(&mut r)).collect();
    (u, y, x)
}

fn sse(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

// ---------------------------------------------------------------- operators

#[test]
fn sus_selection_counts_match_the_fitness_share() {
    let fitness = [0.05, 1.9, 0.35, 1.2, 0.0, 2.0, 0.8, 1.7];
    let total: f64 = fitness.iter().sum();
    let nsel = 7;
    let trials = 20_000;
    let mut counts = [0usize; 8];
    let mut sel = vec![0usize; nsel];
    let mut r = rng(11);
    for _ in 0..trials {
        sus(&fitness, &mut sel, &mut r);
        for (i, &f) in fitness.iter().enumerate() {
            let e = nsel as f64 * f / total;
            let c = sel.iter().filter(|&&s| s == i).count() as f64;
            // One SUS draw: floor or ceil of the expectation, never more spread.
            assert!(
                c >= e.floor() && c <= e.ceil(),
                "individual {i}: {c} vs {e}"
            );
            counts[i] += c as usize;
        }
    }
    for (i, &f) in fitness.iter().enumerate() {
        let e = nsel as f64 * f / total;
        // Per trial the count is ⌊e⌋ + Bernoulli(frac e): a binomial band.
        let frac = e - e.floor();
        let mean = trials as f64 * e;
        let sd = (trials as f64 * frac * (1.0 - frac)).sqrt();
        let dev = (counts[i] as f64 - mean).abs();
        assert!(
            dev <= 4.0 * sd + 1e-9,
            "individual {i}: {} vs {mean} ± {sd}",
            counts[i]
        );
    }
    // The zero-fitness individual is never chosen.
    assert_eq!(counts[4], 0);
}

#[test]
fn ranking_values_follow_the_linear_formula() {
    let mut r = rng(2);
    for &sp in &[1.0, 1.3, 1.7, 2.0] {
        let n = 13;
        let objv: Vec<f64> = (0..n).map(|_| r.random::<f64>() * 100.0).collect();
        let mut fit = vec![0.0; n];
        let mut order = vec![0; n];
        ranking(&objv, sp, &mut fit, &mut order);
        // Pos = number of individuals with a larger (worse) objective.
        for i in 0..n {
            let pos = objv.iter().filter(|&&o| o > objv[i]).count() as f64;
            let want = 2.0 - sp + 2.0 * (sp - 1.0) * pos / (n - 1) as f64;
            assert!(
                (fit[i] - want).abs() < 1e-12,
                "sp {sp}, i {i}: {} vs {want}",
                fit[i]
            );
        }
        let sum: f64 = fit.iter().sum();
        assert!((sum - n as f64).abs() < 1e-9);
    }
}

#[test]
fn crossover_conserves_the_bits_at_every_locus() {
    let mut r = rng(3);
    let len = 37;
    let pairs = 4000;
    let mut bits = vec![0u8; 2 * pairs * len];
    Layout::random_bits(&mut bits, &mut r);
    let before = bits.clone();
    let crossed = crossover_single_point(&mut bits, len, 0.7, &mut r);
    let mut changed = 0;
    for p in 0..pairs {
        let (a0, b0) = before[2 * p * len..2 * (p + 1) * len].split_at(len);
        let (a1, b1) = bits[2 * p * len..2 * (p + 1) * len].split_at(len);
        for k in 0..len {
            // The multiset {a, b} at each locus is unchanged.
            assert_eq!(a0[k] + b0[k], a1[k] + b1[k], "pair {p} locus {k}");
            assert!(a1[k] == a0[k] || a1[k] == b0[k]);
        }
        // A single cut: a1 = a0 up to some point, b0 after it.
        let cut = (0..len).find(|&k| a1[k] != a0[k]);
        if let Some(c) = cut {
            assert!(a1[c..] == b0[c..] || (0..len).any(|k| a0[k] == b0[k]));
            changed += 1;
        }
    }
    assert!(changed <= crossed);
    let p = 0.7;
    let sd = (pairs as f64 * p * (1.0 - p)).sqrt();
    assert!(
        (crossed as f64 - pairs as f64 * p).abs() <= 2.576 * sd,
        "{crossed} of {pairs} pairs crossed"
    );
}

#[test]
fn mutation_flips_bits_at_the_default_rate() {
    let mut r = rng(4);
    let len = 160; // 8 parameters × 20 bits, the default ARX order 4
    let rows = 36;
    let rate = 0.7 / len as f64;
    let mut bits = vec![0u8; rows * len];
    let trials = 300;
    let mut flips = 0usize;
    for _ in 0..trials {
        let before = bits.clone();
        let f = mutate(&mut bits, rate, &mut r);
        let diff = before.iter().zip(&bits).filter(|(a, b)| a != b).count();
        assert_eq!(f, diff);
        flips += f;
    }
    let n = (trials * rows * len) as f64;
    let sd = (n * rate * (1.0 - rate)).sqrt();
    let mean = n * rate;
    // 99 % binomial band.
    assert!(
        (flips as f64 - mean).abs() <= 2.576 * sd,
        "{flips} flips, expected {mean} ± {sd}"
    );
    // The engine uses 0.7 / L by default.
    let ga = Ga::new(GaConfig::default(), vec![(0.0, 1.0); 8], |_: &[f64]| 0.0).unwrap();
    assert_eq!(ga.mutation_rate(), 0.7 / 160.0);
}

#[test]
fn gray_code_round_trips_through_chromosomes() {
    let mut r = rng(5);
    for _ in 0..10_000 {
        let m: u64 = r.random::<u64>() >> 12;
        assert_eq!(from_gray(to_gray(m)), m);
    }
    let layout = Layout::new(vec![(-2.0, 5.0), (0.0, 1.0), (-1e3, 1e3)], 16, true).unwrap();
    let mut bits = vec![0u8; layout.len()];
    let mut x = [0.0; 3];
    for _ in 0..1000 {
        Layout::random_bits(&mut bits, &mut r);
        layout.decode(&bits, &mut x);
        let mut again = vec![0u8; layout.len()];
        layout.encode(&x, &mut again);
        assert_eq!(bits, again);
        // The Gray gene decodes to the integer whose Gray code it is.
        let m = gene_value(&bits[..16], true);
        let code = gene_value(&bits[..16], false);
        assert_eq!(to_gray(m), code);
    }
}

// -------------------------------------------------------------- convergence

#[test]
fn converges_on_the_5d_sphere() {
    // f = Σ x², bounds ±5.12 (range 10.24, range² ≈ 104.9); target 1e-6·range².
    let cfg = GaConfig {
        generations: 600,
        seed: 7,
        ..GaConfig::default()
    };
    let mut ga = Ga::new(cfg, vec![(-5.12, 5.12); 5], |x: &[f64]| {
        x.iter().map(|v| v * v).sum::<f64>()
    })
    .unwrap();
    let best = ga.run();
    let target = 1e-6 * 10.24 * 10.24;
    assert!(best < target, "sphere: best {best:e}, target {target:e}");
}

#[test]
fn converges_on_2d_rastrigin() {
    // f = 10 n + Σ (x² - 10 cos 2πx), global minimum 0 at the origin, bounds ±5.12.
    let rastrigin = |x: &[f64]| {
        10.0 * x.len() as f64
            + x.iter()
                .map(|v| v * v - 10.0 * (std::f64::consts::TAU * v).cos())
                .sum::<f64>()
    };
    let mut hits = 0;
    for seed in 1..=10 {
        let cfg = GaConfig {
            generations: 300,
            seed,
            ..GaConfig::default()
        };
        let mut ga = Ga::new(cfg, vec![(-5.12, 5.12); 2], rastrigin).unwrap();
        let best = ga.run();
        if best < 1.0 {
            hits += 1;
        }
    }
    assert!(
        hits >= 8,
        "only {hits}/10 seeds reached within 1 of the global minimum"
    );
}

// ------------------------------------------------------------- ARX vs LS

#[test]
fn whitened_classic_osa_ga_reaches_the_least_squares_sse() {
    // Equation-error data, so least squares is the optimum of the osa SSE.
    // The classic coefficient coding in whitened coordinates at the default
    // budget (40 × 100), without the memetic refinement: the GA alone.
    let n = 2000;
    let (u, y) = arx_data(n, 0.1, 21);
    let est = 0..n / 2;
    let ls = fit_least_squares(&u, &y, LAGS2, est.clone()).unwrap();
    let mut yard = ArxObjective::new(
        &u,
        &y,
        est.clone(),
        LAGS2,
        Fitness::Osa,
        Coding::Coefficients,
    )
    .unwrap();
    let ls_sse = yard.sse_of(&ls).unwrap();
    for seed in 1..=5 {
        let cfg = ArxGaConfig {
            coding: Coding::Coefficients,
            fitness: Fitness::Osa,
            refine: false,
            ..seeded(seed, 2)
        };
        let mut ga = ArxGa::new(&u, &y, est.clone(), &cfg).unwrap();
        ga.run();
        let m = ga.model();
        let ga_sse = yard.sse_of(&m).unwrap();
        assert!((ga.best_sse() - ga_sse).abs() <= 1e-9 * ga_sse);
        assert!(
            ga_sse <= 1.01 * ls_sse,
            "seed {seed}: GA osa SSE {ga_sse} vs LS {ls_sse} ({m:?})"
        );
        // The history is the best SSE per generation, non-increasing.
        let h = ga.history();
        assert_eq!(h.len(), 100);
        assert!(h.windows(2).all(|w| w[1] <= w[0]));
        assert_eq!(*h.last().unwrap(), ga.best_sse());
        assert!(ga.refined_at().is_empty());
    }
}

#[test]
fn mpo_ga_beats_least_squares_in_free_run_on_output_error_data() {
    // Output error: white measurement noise of 30 % of the output's RMS.
    // LS, an equation-error fit, is then badly biased (its a ≈ [0.74, -0.02]
    // against the true [1.5, -0.7]); the free-run GA fits the OE criterion.
    let n = 2000;
    let (_, _, x) = oe_data(n, 0.0, 31);
    let sigma = 0.3 * rms(&x);
    let (u, y, _) = oe_data(n, sigma, 31);
    let est = 0..n / 2;
    let ls = fit_least_squares(&u, &y, LAGS2, est.clone()).unwrap();
    // Free run over the test half, seeded from measured outputs at its start.
    let from = n / 2;
    let start = from + LAGS2.start();
    let test_sse = |m: &ArxModel| {
        let run = model_predicted(m, &u, &y, from);
        sse(&run[start..], &y[start..])
    };
    let ls_test = test_sse(&ls);
    let dist = |m: &ArxModel| sse(&m.a, &A);
    for seed in 1..=5 {
        // The defaults: pole coding, free-run fitness, refinement; order 2.
        let cfg = seeded(seed, 2);
        let mut ga = ArxGa::new(&u, &y, est.clone(), &cfg).unwrap();
        ga.run();
        let m = ga.model();
        let ga_test = test_sse(&m);
        assert!(
            ga_test <= ls_test,
            "seed {seed}: GA free-run test SSE {ga_test} vs LS {ls_test} ({m:?})"
        );
        // Its denominator is also closer to the truth than LS's.
        assert!(dist(&m) < dist(&ls), "seed {seed}: GA {m:?} LS {ls:?}");
    }
}

#[test]
fn same_seed_same_bits() {
    let (u, y) = arx_data(600, 0.1, 41);
    let cfg = ArxGaConfig {
        ga: GaConfig {
            generations: 30,
            seed: 9,
            ..GaConfig::default()
        },
        order: 2,
        ..ArxGaConfig::default()
    };
    let run = |cfg: &ArxGaConfig| {
        let mut g = ArxGa::new(&u, &y, 0..300, cfg).unwrap();
        let stats: Vec<_> = (0..30).map(|_| g.step()).collect();
        (g.model(), g.history(), stats)
    };
    let (m1, h1, s1) = run(&cfg);
    let (m2, h2, s2) = run(&cfg);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&h1), bits(&h2));
    assert_eq!(bits(&m1.a), bits(&m2.a));
    assert_eq!(bits(&m1.b), bits(&m2.b));
    for (a, b) in s1.iter().zip(&s2) {
        assert_eq!(a.mean_sse.to_bits(), b.mean_sse.to_bits());
        assert_eq!(bits(&a.best_params), bits(&b.best_params));
    }
    let other = ArxGaConfig {
        ga: GaConfig {
            seed: 10,
            ..cfg.ga.clone()
        },
        ..cfg.clone()
    };
    let (_, h3, _) = run(&other);
    assert_ne!(bits(&h1), bits(&h3));
}

#[test]
fn best_of_orders_rejects_too_low_and_too_high_orders() {
    let (u, y) = arx_data(1000, 0.1, 51);
    let cfg = ArxGaConfig {
        ga: GaConfig {
            generations: 150,
            ..GaConfig::default()
        },
        ..ArxGaConfig::default()
    };
    // AIC, not the SSE: the SSE alone always prefers the highest order.
    let (order, model, history) = best_of_orders(&u, &y, 0..500, &cfg, 1..=5).unwrap();
    assert!((2..5).contains(&order), "chose order {order}");
    assert_eq!(model.a.len(), order);
    assert_eq!(history.len(), 150);
    let empty = std::ops::RangeInclusive::new(3, 2);
    assert_eq!(
        best_of_orders(&u, &y, 0..500, &cfg, empty).unwrap_err(),
        IdentError::NoOrders
    );
}

#[test]
fn config_errors_name_the_field_and_range() {
    let refusal = |set: fn(&mut GaConfig)| {
        let mut bad = GaConfig::default();
        set(&mut bad);
        bad.validate().unwrap_err()
    };
    // The one wording of the settings tables (the page's and the CLI's).
    insta::assert_snapshot!(
        refusal(|c| c.generation_gap = 1.5).to_string(),
        @"generation gap must be a number in 0.01..=1, got '1.5'"
    );
    insta::assert_snapshot!(
        refusal(|c| c.selective_pressure = 2.5).to_string(),
        @"selective pressure must be a number in 1..=2, got '2.5'"
    );
    assert!(matches!(
        refusal(|c| c.population = 1),
        IdentError::Setting(flexarm::engine::core::settings::SettingError {
            key: "population",
            ..
        })
    ));
    let cfg = serde_json::to_string(&ArxGaConfig::default()).unwrap();
    let back: ArxGaConfig = serde_json::from_str(&cfg).unwrap();
    assert_eq!(back, ArxGaConfig::default());
    // Partial JSON falls back to the defaults.
    let partial: ArxGaConfig = serde_json::from_str(r#"{"order": 6, "fitness": "mpo"}"#).unwrap();
    assert_eq!(partial.order, 6);
    assert_eq!(partial.fitness, Fitness::Mpo);
    assert_eq!(partial.ga.population, 40);
    assert_eq!(partial.coding, Coding::Poles);
    assert!(partial.refine);
    let d = ArxGaConfig::default();
    assert_eq!(
        (d.coding, d.fitness, d.refine),
        (Coding::Poles, Fitness::Mpo, true)
    );
    let bad = ArxGaConfig {
        refine_every: 0,
        ..ArxGaConfig::default()
    };
    insta::assert_snapshot!(
        bad.validate().unwrap_err().to_string(),
        @"refine every (generations) must be a whole number in 1..=10000, got '0'"
    );
}
