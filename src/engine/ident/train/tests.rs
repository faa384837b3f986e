//! Unit tests of the MLP training: every trainer descends, the
//! least-squares start reproduces least squares, the choices parse, bad
//! settings are refused.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use super::trainer::StartSpec;
use super::*;
use crate::engine::ident::input::IdentError;
use crate::engine::ident::narx::Activation;
use crate::engine::model::Lags;

fn data(n: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let u: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
    let mut y = vec![0.0; n];
    for t in 1..n {
        y[t] = 0.5 * y[t - 1] + u[t - 1] - 0.3 * u[t - 1] * u[t - 1];
    }
    (u, y)
}

#[test]
fn every_trainer_lowers_the_sse() {
    let (u, y) = data(400, 3);
    for kind in [
        TrainerKind::LevenbergMarquardt,
        TrainerKind::Rprop,
        TrainerKind::Adam,
    ] {
        for init in [InitKind::Random, InitKind::LeastSquares] {
            let cfg = MlpConfig {
                lags: Lags::new(1, 1, 1),
                trainer: kind,
                epochs: 60,
                max_fail: 0,
                init,
                ..MlpConfig::default()
            };
            let mut tr = MlpTrainer::new(&u, &y, &cfg, 0..400).unwrap();
            let first = tr.sse();
            let reps = tr.run();
            let last = reps.last().unwrap();
            // The least-squares start already holds the linear part.
            let factor = if init == InitKind::Random { 0.1 } else { 1.0 };
            assert!(
                last.sse < factor * first,
                "{kind}, init {init}: {first} -> {}",
                last.sse
            );
        }
    }
}

/// The kept least-squares network predicts what the least-squares ARX of
/// the estimation rows predicts, for every shape.
#[test]
fn least_squares_start_reproduces_least_squares() {
    use crate::engine::ident::arx::fit_least_squares;
    use crate::engine::model::Predictor;
    use crate::engine::model::predict::one_step_ahead;
    let (u, y) = data(500, 4);
    let lags = Lags::new(2, 3, 1);
    let ls = fit_least_squares(&u, &y, lags, 0..400).unwrap();
    let want = one_step_ahead(&ls, &u, &y);
    let scale = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    // (hidden, activations, relative tolerance).
    let tanh = Activation::Tanh;
    let logistic = Activation::Logistic;
    let cases: [(&[usize], &[Activation], f64); 6] = [
        (&[5], &[tanh], 1e-12),
        (&[4, 3], &[tanh, tanh], 1e-12),
        (&[3, 3, 2], &[tanh, logistic, tanh], 1e-9),
        (&[5], &[logistic], 1e-9),
        // One neuron: no pair, so the cubic term stays: δ²/3 ≈ 3e-9.
        (&[1], &[tanh], 1e-8),
        (&[2], &[Activation::Linear], 1e-12),
    ];
    for (hidden, acts, tol) in cases {
        let cfg = MlpConfig {
            lags,
            hidden: hidden.to_vec(),
            activations: acts.to_vec(),
            ..MlpConfig::default()
        };
        assert_eq!(cfg.init, InitKind::LeastSquares);
        let exact = StartSpec {
            all_rows: true,
            ..StartSpec::exact_ls(1)
        };
        let tr = MlpTrainer::with_start(&u, &y, &cfg, 0..400, exact, 0, None).unwrap();
        let m = tr.model();
        let got = one_step_ahead(&m, &u, &y);
        // Every row, the test part included (the map is the same).
        let worst = (lags.start()..y.len())
            .map(|t| (got[t] - want[t]).abs())
            .fold(0.0, f64::max);
        assert!(
            worst <= tol * scale,
            "{hidden:?} {acts:?}: |mlp - ls| {worst:e} > {:e}",
            tol * scale
        );
        assert_eq!(m.lags(), lags);
    }
}

#[test]
fn init_and_selection_parse() {
    for &k in InitKind::ALL {
        assert_eq!(k.key().parse::<InitKind>().unwrap(), k);
    }
    for &s in Selection::ALL {
        assert_eq!(s.key().parse::<Selection>().unwrap(), s);
    }
    // The older and MATLAB names are still read.
    for (text, k) in [
        ("initnw", InitKind::Random),
        ("Least-Squares", InitKind::LeastSquares),
    ] {
        assert_eq!(text.parse::<InitKind>(), Ok(k));
    }
    assert_eq!(
        "trainlm".parse::<TrainerKind>(),
        Ok(TrainerKind::LevenbergMarquardt)
    );
    assert_eq!("oe".parse::<Training>(), Ok(Training::FreeRun));
    assert_eq!("osa".parse::<Selection>(), Ok(Selection::OneStep));
    assert_eq!(
        "zero".parse::<InitKind>().unwrap_err().to_string(),
        "initial weights must be one of ls, random, got 'zero'"
    );
    // Settings without the new fields (older JSON) get the defaults.
    let cfg: MlpConfig = serde_json::from_str(r#"{"epochs": 5}"#).unwrap();
    assert_eq!(cfg.init, InitKind::LeastSquares);
    assert_eq!(cfg.selection, Selection::FreeRun);
    assert_eq!(cfg.training, Training::FreeRun);
    assert_eq!(cfg.starts, 3);
}

#[test]
fn refuses_bad_settings() {
    let (u, y) = data(100, 1);
    let cfg = MlpConfig {
        mu_dec: 1.5,
        ..MlpConfig::default()
    };
    assert!(matches!(
        MlpTrainer::new(&u, &y, &cfg, 0..100),
        Err(IdentError::OutOfRange(e)) if e.setting.key == "mu_dec"
    ));
    let cfg = MlpConfig {
        hidden: vec![50],
        ..MlpConfig::default()
    };
    assert!(matches!(
        MlpTrainer::new(&u, &y, &cfg, 0..100),
        Err(IdentError::TooFewSamples { .. })
    ));
}

/// The least-squares start that training begins from (δ = 0.25, fitted on
/// the training rows) is close to, not equal to, least squares on a linear
/// system; where the data have an offset (the -0.3 u² term has mean -0.1)
/// it takes a constant term and predicts better than least squares.
#[test]
fn trainable_least_squares_start_is_near_least_squares() {
    use crate::engine::ident::arx::fit_least_squares;
    use crate::engine::model::predict::one_step_ahead;
    let lags = Lags::new(2, 3, 1);
    let (u, y_nl) = data(500, 4);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(6);
    let mut y_lin = vec![0.0; u.len()];
    for t in 1..u.len() {
        y_lin[t] = 0.5 * y_lin[t - 1] + u[t - 1] + rng.random_range(-0.01..0.01);
    }
    let cfg = MlpConfig {
        lags,
        ..MlpConfig::default()
    };
    for (y, linear) in [(&y_lin, true), (&y_nl, false)] {
        let tr = MlpTrainer::new(&u, y, &cfg, 0..400).unwrap();
        let (n_train, _) = tr.rows();
        // Training rows are the regressor rows from lags.start(): the LS of those samples.
        let ls = fit_least_squares(&u, y, lags, 0..lags.start() + n_train).unwrap();
        let want = one_step_ahead(&ls, &u, y);
        let got = one_step_ahead(&tr.model(), &u, y);
        let rows = lags.start()..400;
        let sse = |p: &[f64]| rows.clone().map(|t| (p[t] - y[t]).powi(2)).sum::<f64>();
        if linear {
            let scale = y.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let worst = rows
                .clone()
                .map(|t| (got[t] - want[t]).abs())
                .fold(0.0, f64::max);
            assert!(worst <= 1e-2 * scale, "|start - ls| {worst:e}");
            assert!(worst > 1e-9 * scale, "the start is in the curved region");
        } else {
            assert!(
                sse(&got) < 0.9 * sse(&want),
                "{} vs {}",
                sse(&got),
                sse(&want)
            );
        }
    }
}

/// The free-run gradient (recurrent Jacobian, 2 Jᵀr) equals central
/// differences of the free-run SSE, for one and two hidden layers.
#[test]
fn free_run_gradient_matches_central_differences() {
    let (u, y) = data(300, 8);
    for hidden in [vec![4], vec![3, 3]] {
        let cfg = MlpConfig {
            lags: Lags::new(3, 2, 1),
            activations: vec![Activation::Tanh; hidden.len()],
            hidden,
            init: InitKind::Random,
            ..MlpConfig::default()
        };
        let mut tr = MlpTrainer::new(&u, &y, &cfg, 0..300).unwrap();
        tr.begin_free_run(Selection::FreeRun, 5);
        let (sse, grad) = tr.free_run_gradient();
        let p0 = tr.params().to_vec();
        let h = 1e-6;
        let (mut num, mut den) = (0.0_f64, 0.0_f64);
        for k in 0..p0.len() {
            let mut q = p0.clone();
            q[k] = p0[k] + h;
            let fp = tr.free_run_sse_at(&q);
            q[k] = p0[k] - h;
            let fm = tr.free_run_sse_at(&q);
            let fd = (fp - fm) / (2.0 * h);
            num += (fd - grad[k]).powi(2);
            den += fd * fd;
        }
        let rel = (num / den).sqrt();
        assert!(sse.is_finite() && sse > 0.0);
        assert!(rel < 1e-5, "{:?}: relative error {rel:e}", cfg.hidden);
    }
}
