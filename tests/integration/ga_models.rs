//! GA modelling oracles (issue 12): the stable pole coding recovers a known
//! system, every pole-coded chromosome is stable, the whitened classic
//! reaches least squares on the default arm data, the old free-run
//! divergence stays fixed, no order 2–16 model diverges, memetic refinement
//! shows in the history, the order-10 GA finds the FD scheme's modes. The DaISy measured-arm checks are `#[ignore]`d
//! (data not in the repository): `FLEXARM_DAISY=… cargo test --release
//! --test integration ga_models -- --ignored`.
//!
//! "Default data" = `flexarm simulate` defaults (the Sheffield preset),
//! first half estimates, the report's metrics (`validation::evaluate`: the
//! free run starts at sample 0 and runs through both halves).

use crate::common::{max_pole, seeded};
use flexarm::engine::data::{DataSet, ImportOptions};
use flexarm::engine::ga::chromosome::Layout;
use flexarm::engine::ga::{ArxGa, ArxGaConfig};
use flexarm::engine::ident::arx::{ArxModel, fit_least_squares};
use flexarm::engine::ident::arx::{ArxObjective, Coding, Fitness, poles};
use flexarm::engine::model::Lags;
use flexarm::engine::sim::params::Setup;
use flexarm::engine::sim::simulate::simulate;
use flexarm::engine::validation::{Evaluation, evaluate};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

fn lags(k: usize) -> Lags {
    Lags::new(k, k, 1)
}

fn default_data() -> DataSet {
    simulate(&Setup::default())
        .expect("the preset simulates")
        .data
}

/// The Schur–Cohn (step-down) test of `A(z) = 1 - a_1 z⁻¹ - … - a_k z⁻ᵏ`:
/// the largest |reflection coefficient|; below 1 iff every root is inside
/// the unit circle. Independent of any root finder, and well conditioned
/// where eigenvalues of the companion matrix of a high-order polynomial
/// with clustered poles near 1 are not.
fn schur_cohn(a: &[f64]) -> f64 {
    let mut c: Vec<f64> = std::iter::once(1.0).chain(a.iter().map(|v| -v)).collect();
    let mut worst: f64 = 0.0;
    for m in (1..c.len()).rev() {
        let k = c[m];
        worst = worst.max(k.abs());
        if k.abs() >= 1.0 {
            return worst;
        }
        let prev = c.clone();
        for i in 0..m {
            c[i] = (prev[i] - k * prev[m - i]) / (1.0 - k * k);
        }
        c.truncate(m);
    }
    worst
}

fn ga(u: &[f64], y: &[f64], split: usize, cfg: &ArxGaConfig) -> (ArxGa, Evaluation) {
    let mut g = ArxGa::new(u, y, 0..split, cfg).expect("GA starts");
    g.run();
    let ev = evaluate(&g.model(), u, y, split, 20);
    (g, ev)
}

// ------------------------------------------------------------- oracles

#[test]
#[cfg_attr(debug_assertions, ignore = "numeric-heavy: cargo test --release")]
fn pole_coding_recovers_a_known_stable_system() {
    // Output-error system of order 4: resonances 0.97 e^{±0.35j} and
    // 0.9 e^{±1.2j}, numerator known, noise-free, so the free-run optimum
    // is the truth. (With 1 % measurement noise the optimum itself moves
    // the weakly excited second mode to 0.917∠1.181, every seed agreeing.)
    let truth = [(0.97, 0.35), (0.9, 1.2)];
    let mut a = [0.0; 4];
    let mut w = [0.0; 5];
    poles::to_arx(
        &[
            poles::log_radius(truth[0].0),
            truth[0].1,
            poles::log_radius(truth[1].0),
            truth[1].1,
        ],
        &mut a,
        &mut w,
    );
    let b = [0.5, -0.2, 0.3, 0.1];
    let n = 1200;
    let mut r = Xoshiro256PlusPlus::seed_from_u64(5);
    let u: Vec<f64> = (0..n)
        .map(|_| if r.random::<bool>() { 1.0 } else { -1.0 })
        .collect();
    let mut x = vec![0.0; n];
    for t in 4..n {
        x[t] = (0..4)
            .map(|j| a[j] * x[t - 1 - j] + b[j] * u[t - 1 - j])
            .sum();
    }
    let y = x;
    for seed in 1..=5 {
        let (g, _) = ga(&u, &y, n / 2, &seeded(seed, 4));
        let m = g.model();
        for &(rt, th) in &truth {
            let (re, im) = (rt * th.cos(), rt * th.sin());
            let nearest = m
                .poles()
                .iter()
                .map(|p| (p.0 - re).hypot(p.1 - im))
                .fold(f64::INFINITY, f64::min);
            assert!(
                nearest <= 0.01 * rt,
                "seed {seed}: pole {rt}∠{th} missed by {nearest} ({:?})",
                m.poles()
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    // Every pole-coded chromosome's poles are inside the circle
    // (|p| ≤ 1 − 10⁻⁸), but its f64 coefficients' polynomial may not be
    // when poles cluster within ~1e-8 of the circle (rounding moves such
    // roots by about that much, at any order from 2: a 5th-order case had a
    // reflection coefficient of 1 + 2e-12). The objective refuses exactly
    // those (scored above every bounded run), so no returned model has one:
    // checked here for orders 1 to 20, and on the returned models below.
    #[test]
    fn chromosomes_are_stable_or_refused(order in 1usize..=20, seed in any::<u64>()) {
        let layout = Layout::new(poles::bounds(order), 20, true).unwrap();
        let mut r = Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut bits = vec![0u8; layout.len()];
        Layout::random_bits(&mut bits, &mut r);
        let mut g = vec![0.0; order];
        layout.decode(&bits, &mut g);
        let mut a = vec![0.0; order];
        let mut w = vec![0.0; order + 1];
        poles::to_arx(&g, &mut a, &mut w);
        let u: Vec<f64> = (0..400).map(|t| ((t * 7919) % 13) as f64 - 6.0).collect();
        let mut obj = ArxObjective::new(&u, &u, 0..400, lags(order), Fitness::Mpo, Coding::Poles).unwrap();
        let sse = obj.evaluate(&g);
        let worst_bounded = obj.evaluate(&vec![0.0; order]).max(1.0);
        let model = ArxModel { lags: lags(order), a: a.clone(), b: vec![0.0; order] };
        if schur_cohn(&a) < 1.0 {
            prop_assert!(model.max_pole_modulus() < 1.0);
            prop_assert!(sse.is_finite());
        } else {
            prop_assert!(model.max_pole_modulus() >= 1.0);
            prop_assert!(sse > 1e6 * worst_bounded, "refused candidate scored {sse}");
        }
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "numeric-heavy: cargo test --release")]
fn whitened_classic_reaches_least_squares_on_the_default_data() {
    // Default data, end acceleration, order 4, one-step fitness, 40 × 100,
    // classic coefficient coding: estimation SSE ≤ 1.01 × LS, every seed,
    // with the defaults (refinement on) and by the GA alone.
    let d = default_data();
    let u = d.column("torque").unwrap();
    let y = d.column("end_acceleration").unwrap();
    let split = u.len() / 2;
    let ls = fit_least_squares(u, y, lags(4), 0..split).unwrap();
    let mut yard =
        ArxObjective::new(u, y, 0..split, lags(4), Fitness::Osa, Coding::Coefficients).unwrap();
    let ls_sse = yard.sse_of(&ls).unwrap();
    for refine in [true, false] {
        for seed in 1..=5 {
            let cfg = ArxGaConfig {
                coding: Coding::Coefficients,
                fitness: Fitness::Osa,
                refine,
                ..seeded(seed, 4)
            };
            let (g, _) = ga(u, y, split, &cfg);
            let ratio = yard.sse_of(&g.model()).unwrap() / ls_sse;
            assert!(ratio <= 1.01, "refine {refine}, seed {seed}: {ratio}");
        }
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "numeric-heavy: cargo test --release")]
fn free_run_at_order_6_no_longer_diverges() {
    // The old divergence (issue 12): free-run fitness at order 6 on the
    // default data returned a model whose test free run had an RRSE in the
    // thousands. Defaults now: test free-run fit ≥ 85 % for ≥ 4 of 5 seeds,
    // every model stable, while LS ARX of order 6 free-runs far worse.
    let d = default_data();
    let u = d.column("torque").unwrap();
    let y = d.column("end_acceleration").unwrap();
    let split = u.len() / 2;
    let ls = fit_least_squares(u, y, lags(6), 0..split).unwrap();
    let ls_rrse = evaluate(&ls, u, y, split, 20).test.mpo.rrse;
    assert!(ls_rrse > 0.5, "LS order 6 free run RRSE {ls_rrse}");
    let mut good = 0;
    for seed in 1..=5 {
        let (g, ev) = ga(u, y, split, &seeded(seed, 6));
        assert!(!ev.mpo_diverged, "seed {seed}");
        assert!(max_pole(&g.model().a) < 1.0, "seed {seed}");
        assert!(schur_cohn(&g.model().a) < 1.0, "seed {seed}");
        if ev.test.mpo.rrse <= 0.15 {
            good += 1;
        }
    }
    assert!(good >= 4, "only {good}/5 seeds free-run at ≥ 85 %");
}

#[test]
#[cfg_attr(debug_assertions, ignore = "numeric-heavy: cargo test --release")]
fn ga_of_order_10_finds_the_fd_scheme_s_modes() {
    // Issue 27: the default GA of order 10 returns modes 1–3 within 0.2 %
    // of the FD scheme's own (11.799, 31.977, 57.344 Hz at n = 20), seed 1
    // (the CLI's default).
    use flexarm::engine::sim::arm::ArmParams;
    use flexarm::engine::validation::modes::{arx_modes, modes_table, physics};
    let d = default_data();
    let u = d.column("torque").unwrap();
    let y = d.column("end_acceleration").unwrap();
    let dt = d.sample_period;
    let (g, _) = ga(u, y, u.len() / 2, &seeded(1, 10));
    let phys = physics(&ArmParams::sheffield(), 20, 0.25, dt).unwrap();
    let t = modes_table(Some(&phys), &[arx_modes(&g.model(), dt, u.len())], dt);
    for row in &t.rows[..3] {
        let m = row.models[0].expect("modes 1-3 are found");
        assert!(m.error.abs() < 2e-3, "mode {}: {m:?}", row.number);
        assert!(m.mode.damping.abs() < 0.01, "mode {}: {m:?}", row.number);
    }
}

/// The GA's defaults (poles, free run, LS start, refinement) against least
/// squares of the same order on the default data's test half, at the
/// orders users pick (the NN lags default to 10). Measured test free-run
/// RRSE, GA / LS:
///
/// | output           | 6     | 8     | 10    | 12    |
/// |------------------|-------|-------|-------|-------|
/// | end acceleration | 0.093 | 0.023 | 0.420 | 0.115 |
/// | end deflection   | 0.156 | 0.035 | 0.081 | 0.313 |
/// | hub velocity     | 0.103 | 0.093 | 0.006 | 0.113 |
///
/// Before, order 10 and up came out 8–640× worse than LS: the radii were
/// capped at 0.9999 (S = 4), where the arm's marginal modes need
/// 1 − 10⁻⁸, and the grid's rounding of the least-squares start and of
/// each refinement lost what they had found (now kept off the grid).
#[test]
#[cfg_attr(debug_assertions, ignore = "numeric-heavy: cargo test --release")]
fn default_ga_free_runs_better_than_least_squares_at_orders_6_to_12() {
    let d = default_data();
    let u = d.column("torque").unwrap();
    let split = u.len() / 2;
    for output in ["end_acceleration", "end_deflection", "hub_velocity"] {
        let y = d.column(output).unwrap();
        for order in [6, 8, 10, 12] {
            let ls = fit_least_squares(u, y, lags(order), 0..split).unwrap();
            let ls_rrse = evaluate(&ls, u, y, split, 20).test.mpo.rrse;
            let (_, ev) = ga(u, y, split, &seeded(1, order));
            let ratio = ev.test.mpo.rrse / ls_rrse;
            eprintln!("{output} order {order}: GA / LS {ratio:.3}");
            assert!(ratio < 1.0, "{output} order {order}: GA / LS = {ratio}");
        }
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "numeric-heavy: cargo test --release")]
fn no_default_model_of_order_2_to_16_diverges() {
    let d = default_data();
    let u = d.column("torque").unwrap();
    let split = u.len() / 2;
    for output in ["hub_angle", "hub_velocity", "end_acceleration"] {
        let y = d.column(output).unwrap();
        for order in 2..=16 {
            let (g, ev) = ga(u, y, split, &seeded(1, order));
            let m = g.model();
            let p = m.max_pole_modulus();
            assert!(p < 1.0, "{output} order {order}: max |pole| {p}");
            assert!(schur_cohn(&m.a) < 1.0, "{output} order {order}");
            assert!(!ev.mpo_diverged, "{output} order {order}");
            assert!(ev.test.mpo.rrse.is_finite(), "{output} order {order}");
        }
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "numeric-heavy: cargo test --release")]
fn refinement_runs_on_schedule_and_only_helps() {
    let d = default_data();
    let u = d.column("torque").unwrap();
    let y = d.column("end_acceleration").unwrap();
    let split = u.len() / 2;
    let (on, _) = ga(u, y, split, &seeded(2, 6));
    let want: Vec<usize> = (1..=10).map(|k| 10 * k).collect();
    assert_eq!(on.refined_at(), want.as_slice());
    let h = on.history();
    assert!(h.windows(2).all(|w| w[1] <= w[0]));
    let off = ArxGaConfig {
        refine: false,
        ..seeded(2, 6)
    };
    let (off, _) = ga(u, y, split, &off);
    assert!(off.refined_at().is_empty());
    assert!(
        on.best_sse() <= off.best_sse(),
        "{} vs {}",
        on.best_sse(),
        off.best_sse()
    );
}

// ------------------------------------------------------ the measured arm

/// The DaISy robot arm's torque and acceleration (env `FLEXARM_DAISY`, default
/// `~/.cache/flexarm-data/robot_arm.csv`).
pub(crate) fn daisy() -> (Vec<f64>, Vec<f64>) {
    let path = std::env::var("FLEXARM_DAISY").unwrap_or_else(|_| {
        format!(
            "{}/.cache/flexarm-data/robot_arm.csv",
            std::env::var("HOME").unwrap_or_default()
        )
    });
    let text = std::fs::read_to_string(&path).expect("the DaISy robot arm CSV");
    let d = DataSet::from_csv(&text, &ImportOptions::default()).expect("parses");
    (
        d.column("column1").unwrap().to_vec(),
        d.column("column2").unwrap().to_vec(),
    )
}

#[test]
#[ignore = "needs the DaISy robot arm data (FLEXARM_DAISY)"]
fn measured_arm_order_8_free_runs_like_least_squares() {
    let (u, y) = daisy();
    let split = u.len() / 2;
    let ls = fit_least_squares(&u, &y, lags(8), 0..split).unwrap();
    let ls_rrse = evaluate(&ls, &u, &y, split, 20).test.mpo.rrse;
    for seed in 1..=5 {
        let (_, ev) = ga(&u, &y, split, &seeded(seed, 8));
        let r = ev.test.mpo.rrse;
        assert!(r <= 1.25 * ls_rrse, "seed {seed}: {r} vs LS {ls_rrse}");
    }
}

#[test]
#[ignore = "needs the DaISy robot arm data (FLEXARM_DAISY)"]
fn measured_arm_no_model_of_order_2_to_16_diverges() {
    let (u, y) = daisy();
    let split = u.len() / 2;
    for order in 2..=16 {
        let (g, ev) = ga(&u, &y, split, &seeded(1, order));
        let p = g.model().max_pole_modulus();
        assert!(p < 1.0, "order {order}: max |pole| {p}");
        assert!(schur_cohn(&g.model().a) < 1.0, "order {order}");
        assert!(!ev.mpo_diverged, "order {order}");
    }
}
