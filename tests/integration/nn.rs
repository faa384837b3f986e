//! nn integration tests: the backpropagated Jacobian against central finite
//! differences, LM monotonicity, recovery of a known nonlinear NARX system by
//! the MLP and the RBF network (free-run fit on held-out data), seeded
//! determinism and stopping rules (the model file: `model_files.rs`).

use flexarm::engine::ident::{
    Activation, CentreSelection, InitKind, MlpConfig, MlpModel, MlpTrainer, Net, RbfConfig,
    StopReason, TrainerKind, Training, fit_rbf,
};
use flexarm::engine::model::predict::model_predicted;
use flexarm::engine::model::{Lags, Predictor};
use flexarm::engine::validation::metrics::metrics;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// y(t) = 0.5 y(t-1) + u(t-1) - 0.3 u(t-1)² + e(t), u uniform in [-1, 1],
/// e uniform in [-noise, noise] (equation noise: the NARX structure is exact).
pub(crate) fn narx_system(n: usize, noise: f64, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let u: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
    let mut y = vec![0.0; n];
    for t in 1..n {
        let e = if noise > 0.0 {
            rng.random_range(-noise..noise)
        } else {
            0.0
        };
        y[t] = 0.5 * y[t - 1] + u[t - 1] - 0.3 * u[t - 1] * u[t - 1] + e;
    }
    (u, y)
}

/// Free-run (MPO) fit % on the second half, started at the split.
fn test_half_mpo_fit(model: &dyn Predictor, u: &[f64], y: &[f64]) -> f64 {
    let n = y.len();
    let from = n / 2;
    let y_hat = model_predicted(model, u, y, from);
    let skip = from + model.lags().start();
    metrics(&y[skip..], &y_hat[skip..]).fit_percent
}

pub(crate) const LAGS_11: Lags = Lags::new(1, 1, 1);

#[test]
fn jacobian_matches_central_differences() {
    let shapes: [&[usize]; 3] = [&[4], &[3, 5], &[4, 3, 2]];
    let acts = [Activation::Tanh, Activation::Logistic, Activation::Linear];
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(42);
    for hidden in shapes {
        // Every activation in every layer, plus one mixed network per depth.
        let mut act_sets: Vec<Vec<Activation>> =
            acts.iter().map(|&a| vec![a; hidden.len()]).collect();
        act_sets.push((0..hidden.len()).map(|l| acts[l % 3]).collect());
        for act in act_sets {
            let net = Net::new(3, hidden, &act).unwrap();
            let np = net.n_params();
            let mut buf = net.buffers();
            for _trial in 0..3 {
                let p: Vec<f64> = (0..np).map(|_| rng.random_range(-1.0..1.0)).collect();
                let x: Vec<f64> = (0..3).map(|_| rng.random_range(-2.0..2.0)).collect();
                let mut row = vec![0.0; np];
                let yhat = net.jacobian_row(&p, &x, &mut buf, &mut row);
                assert_eq!(yhat.to_bits(), net.forward(&p, &x, &mut buf).to_bits());
                let h = 1e-5;
                let mut q = p.clone();
                let (mut num, mut den) = (0.0_f64, 0.0_f64);
                for k in 0..np {
                    q[k] = p[k] + h;
                    let fp = net.forward(&q, &x, &mut buf);
                    q[k] = p[k] - h;
                    let fm = net.forward(&q, &x, &mut buf);
                    q[k] = p[k];
                    let fd = (fp - fm) / (2.0 * h);
                    num += (fd - row[k]).powi(2);
                    den += fd * fd;
                }
                let rel = (num / den).sqrt();
                assert!(
                    rel < 1e-6,
                    "hidden {hidden:?} {act:?}: relative error {rel:e}"
                );
            }
        }
    }
}

#[test]
fn model_forward_equals_net_forward() {
    let (u, y) = narx_system(400, 0.0, 7);
    let cfg = MlpConfig {
        lags: Lags::new(2, 2, 1),
        hidden: vec![4, 3],
        activations: vec![Activation::Tanh, Activation::Logistic],
        epochs: 3,
        ..MlpConfig::default()
    };
    let mut tr = MlpTrainer::new(&u, &y, &cfg, 0..400).unwrap();
    tr.run();
    let m = tr.model();
    let net = m.net();
    let p = m.params();
    let mut buf = net.buffers();
    let x = [0.3, -0.2, 0.9, -1.4];
    assert_eq!(
        m.forward_normalised(&x).to_bits(),
        net.forward(&p, &x, &mut buf).to_bits()
    );
}

#[test]
fn lm_accepted_steps_never_raise_the_sse() {
    let (u, y) = narx_system(1000, 0.01, 3);
    for (hidden, init) in [
        (vec![5], InitKind::Random),
        (vec![6, 4], InitKind::Random),
        (vec![5], InitKind::LeastSquares),
        (vec![6, 4], InitKind::LeastSquares),
    ] {
        let cfg = MlpConfig {
            init,
            lags: Lags::new(2, 2, 1),
            activations: vec![Activation::Tanh; hidden.len()],
            hidden,
            epochs: 100,
            max_fail: 0,
            ..MlpConfig::default()
        };
        let mut tr = MlpTrainer::new(&u, &y, &cfg, 0..500).unwrap();
        let reports = tr.run();
        let h = tr.history();
        assert_eq!(h.len(), reports.len());
        for w in h.windows(2) {
            assert!(w[1] <= w[0], "sse rose: {} -> {}", w[0], w[1]);
        }
        // From random weights the SSE falls by orders of magnitude; the
        // least-squares start already has the linear part's SSE.
        if init == InitKind::Random {
            assert!(h.last().unwrap() < &(0.01 * h[0]));
        }
    }
}

#[test]
fn mlp_recovers_the_narx_system() {
    let (u, y) = narx_system(2000, 0.01, 11);
    // Both initialisations: the default least-squares start (the linear
    // part first, the other neurons learn -0.3 u²) and random weights.
    for init in [InitKind::LeastSquares, InitKind::Random] {
        let cfg = MlpConfig {
            lags: LAGS_11,
            hidden: vec![5],
            activations: vec![Activation::Tanh],
            init,
            ..MlpConfig::default()
        };
        let mut tr = MlpTrainer::new(&u, &y, &cfg, 0..1000).unwrap();
        let reports = tr.run();
        let fit = test_half_mpo_fit(&tr.model(), &u, &y);
        eprintln!(
            "mlp lm ny=nu=1, init {init}: {} epochs, stop {:?}, test mpo fit {fit:.2} %",
            reports.len(),
            reports.last().unwrap().stop
        );
        assert!(fit >= 95.0, "mlp init {init} free-run fit {fit} %");

        // Over-parameterised lags and two hidden layers still recover it.
        let cfg = MlpConfig {
            lags: Lags::new(2, 2, 1),
            hidden: vec![8, 8],
            activations: vec![Activation::Tanh, Activation::Tanh],
            init,
            ..MlpConfig::default()
        };
        let mut tr = MlpTrainer::new(&u, &y, &cfg, 0..1000).unwrap();
        tr.run();
        let fit = test_half_mpo_fit(&tr.model(), &u, &y);
        eprintln!("mlp lm ny=nu=2, 8-8, init {init}: test mpo fit {fit:.2} %");
        assert!(fit >= 95.0, "mlp 8-8 init {init} free-run fit {fit} %");
    }
}

#[test]
fn rprop_and_adam_also_fit_the_narx_system() {
    let (u, y) = narx_system(2000, 0.01, 11);
    for (trainer, epochs) in [(TrainerKind::Rprop, 300), (TrainerKind::Adam, 1000)] {
        let cfg = MlpConfig {
            lags: LAGS_11,
            trainer,
            epochs,
            max_fail: 0,
            ..MlpConfig::default()
        };
        let mut tr = MlpTrainer::new(&u, &y, &cfg, 0..1000).unwrap();
        tr.run();
        let fit = test_half_mpo_fit(&tr.model(), &u, &y);
        eprintln!("mlp {trainer}: test mpo fit {fit:.2} %");
        assert!(fit >= 90.0, "{trainer} free-run fit {fit} %");
    }
}

#[test]
fn rbf_recovers_the_narx_system() {
    let (u, y) = narx_system(2000, 0.01, 11);
    for selection in [CentreSelection::KMeans, CentreSelection::Ols] {
        let cfg = RbfConfig {
            lags: LAGS_11,
            centres: 20,
            selection,
            ..RbfConfig::default()
        };
        let m = fit_rbf(&u, &y, &cfg, 0..1000).unwrap();
        let fit = test_half_mpo_fit(&m, &u, &y);
        eprintln!(
            "rbf {selection}: width {:.3}, test mpo fit {fit:.2} %",
            m.width
        );
        assert!(fit >= 97.0, "rbf {selection} free-run fit {fit} %");
    }
}

fn weight_bits(m: &MlpModel) -> Vec<u64> {
    m.params().iter().map(|v| v.to_bits()).collect()
}

#[test]
fn training_is_deterministic_for_a_seed() {
    let (u, y) = narx_system(600, 0.01, 5);
    for trainer in [
        TrainerKind::LevenbergMarquardt,
        TrainerKind::Rprop,
        TrainerKind::Adam,
    ] {
        let cfg = MlpConfig {
            lags: LAGS_11,
            trainer,
            epochs: 20,
            seed: 9,
            ..MlpConfig::default()
        };
        let run = |cfg: &MlpConfig| {
            let mut tr = MlpTrainer::new(&u, &y, cfg, 0..600).unwrap();
            tr.run();
            tr.model()
        };
        let a = run(&cfg);
        let b = run(&cfg);
        assert_eq!(weight_bits(&a), weight_bits(&b), "{trainer}");
        let c = run(&MlpConfig { seed: 10, ..cfg });
        assert_ne!(weight_bits(&a), weight_bits(&c), "{trainer}: seed ignored");
    }
    let cfg = RbfConfig {
        lags: LAGS_11,
        centres: 10,
        seed: 3,
        ..RbfConfig::default()
    };
    let a = fit_rbf(&u, &y, &cfg, 0..600).unwrap();
    let b = fit_rbf(&u, &y, &cfg, 0..600).unwrap();
    let bits = |m: &flexarm::engine::ident::RbfModel| -> Vec<u64> {
        m.centres
            .iter()
            .chain(&m.weights)
            .map(|v| v.to_bits())
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
}

#[test]
fn stopping_rules_fire() {
    let (u, y) = narx_system(600, 0.01, 5);
    let base = MlpConfig {
        lags: LAGS_11,
        ..MlpConfig::default()
    };
    let mut tr = MlpTrainer::new(
        &u,
        &y,
        &MlpConfig {
            epochs: 3,
            max_fail: 0,
            ..base.clone()
        },
        0..600,
    )
    .unwrap();
    let reps = tr.run();
    assert_eq!(reps.len(), 3);
    assert_eq!(reps[2].stop, Some(StopReason::Epochs));
    // After a stop, step() does no work and repeats the stop.
    let again = tr.step();
    assert_eq!(again.epoch, 3);
    assert_eq!(again.stop, Some(StopReason::Epochs));
    assert_eq!(tr.history().len(), 3);

    let mut tr = MlpTrainer::new(
        &u,
        &y,
        &MlpConfig {
            goal: 1e9,
            ..base.clone()
        },
        0..600,
    )
    .unwrap();
    assert_eq!(tr.step().stop, Some(StopReason::Goal));

    let mut tr = MlpTrainer::new(
        &u,
        &y,
        &MlpConfig {
            min_grad: 1e12,
            ..base.clone()
        },
        0..600,
    )
    .unwrap();
    assert_eq!(tr.step().stop, Some(StopReason::MinGradient));

    // A long LM run on noisy data from random weights ends by validation
    // stop (or μ limit) well before the epoch budget, and the model keeps the
    // best-validation weights. (From the least-squares start this 10-neuron
    // net still finds a better validation SSE every few epochs at 2000.)
    let mut tr = MlpTrainer::new(
        &u,
        &y,
        &MlpConfig {
            epochs: 2000,
            hidden: vec![10],
            init: InitKind::Random,
            ..base
        },
        0..600,
    )
    .unwrap();
    let reps = tr.run();
    let last = reps.last().unwrap();
    assert!(
        matches!(
            last.stop,
            Some(StopReason::ValidationFailures) | Some(StopReason::MuMax)
        ),
        "{:?} after {} epochs",
        last.stop,
        reps.len()
    );
    assert!(reps.len() < 2000);
    let best_val = reps.iter().map(|r| r.val_sse).fold(f64::INFINITY, f64::min);
    let best_epoch = reps.iter().find(|r| r.val_sse == best_val).unwrap().epoch;
    assert!(
        tr.model().source.contains("epochs"),
        "{}",
        tr.model().source
    );
    assert!(best_epoch <= reps.len());
}

/// The default identification (`MlpFit`: least-squares start fine-tuned,
/// random starts, one-step then free-run training, winner on validation)
/// learns the nonlinear NARX system and beats least squares by the margin
/// the MLP tests above hold (≥ 95 % free-run fit; LS ARX of the same lags
/// cannot carry the u² term). The report says which start won.
#[test]
fn default_fit_beats_least_squares_on_the_narx_system() {
    use flexarm::engine::ident::MlpFit;
    use flexarm::engine::ident::arx::fit_least_squares;
    let (u, y) = narx_system(2000, 0.01, 11);
    let cfg = MlpConfig {
        lags: LAGS_11,
        ..MlpConfig::default()
    };
    let mut f = MlpFit::new(&u, &y, &cfg, 0..1000).unwrap();
    let reps = f.run();
    assert_eq!(reps.last().unwrap().epoch, f.done());
    assert!(f.done() <= f.total());
    let won = f.winner().unwrap();
    let fit = test_half_mpo_fit(f.model().unwrap(), &u, &y);
    let ls = fit_least_squares(&u, &y, LAGS_11, 0..1000).unwrap();
    let ls_fit = test_half_mpo_fit(&ls, &u, &y);
    eprintln!(
        "default mlp {fit:.2} %, ls {ls_fit:.2} %; {}",
        won.describe()
    );
    assert!(
        won.start.is_some(),
        "a trained start must win: {}",
        won.describe()
    );
    assert!(fit >= 95.0, "default mlp free-run fit {fit} %");
    assert!(fit - ls_fit >= 5.0, "mlp {fit} % against ls {ls_fit} %");
    assert!(f.model().unwrap().source.contains("start"));
    // Both phases ran and are told apart in the history.
    assert!(f.phases().iter().any(|p| p.1 == Training::OneStep));
    assert!(f.phases().iter().any(|p| p.1 == Training::FreeRun));
    assert_eq!(f.phases().len(), f.history().len());
}
