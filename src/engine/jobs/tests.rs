//! The job runner's tests: the order scan, the LS yardstick, the MLP's
//! winner and stages, the RBF that keeps least squares; the messages'
//! JSON round trip.

use super::runner::{lags_ls, osa_sse};
use super::*;
use crate::engine::ga::GaConfig;
use crate::engine::ident::arx::fit_least_squares;
use crate::engine::ident::{AnyModel, ModelFile};
use crate::engine::model::Predictor;

/// y(t) = 1.2 y(t-1) - 0.5 y(t-2) + u(t-1): a second-order system.
fn second_order(n: usize) -> (Vec<f64>, Vec<f64>) {
    let u: Vec<f64> = (0..n)
        .map(|k| if (k * 7919 + 13) % 11 < 5 { 1.0 } else { -1.0 })
        .collect();
    let mut y = vec![0.0; n];
    for t in 2..n {
        y[t] = 1.2 * y[t - 1] - 0.5 * y[t - 2] + u[t - 1];
    }
    (u, y)
}

#[test]
fn order_scan_runs_every_order_and_keeps_the_best() {
    let (u, y) = second_order(400);
    let cfg = ArxGaConfig {
        ga: GaConfig {
            population: 60,
            generations: 60,
            ..GaConfig::default()
        },
        order: 3,
        ..ArxGaConfig::default()
    };
    let request = JobRequest {
        kind: JobKind::GaOrders { cfg, lowest: 1 },
        u,
        y,
        estimation: (0, 200),
        meta: ModelMeta::default(),
    };
    let mut job = Job::new(request).expect("starts");
    assert_eq!(job.total(), 180);
    let mut last_done = 0;
    let finished = loop {
        match job.step() {
            JobEvent::Progress { done, .. } => {
                assert!(done >= last_done, "progress never goes back");
                last_done = done;
            }
            other => break other,
        }
    };
    let JobEvent::Finished {
        model_json,
        note,
        history,
        ..
    } = finished
    else {
        panic!("job failed: {finished:?}");
    };
    assert_eq!(history.len(), 60, "the kept order's own history");
    let file = ModelFile::from_json(&model_json).expect("a valid model file");
    let order = file.model.lags().ny;
    // Order 1 cannot represent a second-order system; 2 or 3 can.
    assert!(order >= 2, "kept order {order} ({note})");
    assert!(note.contains("best of orders 1..=3"), "{note}");
}

#[test]
fn least_squares_is_scored_by_the_ga_s_own_criterion() {
    // A GA job's LS row must use the GA's fitness: the free-run SSE of
    // the LS model for `mpo`, its one-step SSE for `osa`.
    let (u, mut y) = second_order(300);
    // Coloured "noise" so the one-step and free-run SSEs differ.
    for (t, v) in y.iter_mut().enumerate() {
        *v += 0.3 * ((t as f64) * 0.7).sin();
    }
    let lags = crate::engine::model::Lags::new(2, 2, 1);
    let ls = fit_least_squares(&u, &y, lags, 0..150).unwrap();
    let request = |fitness| JobRequest {
        kind: JobKind::Ga(ArxGaConfig {
            order: 2,
            fitness,
            ..ArxGaConfig::default()
        }),
        u: u.clone(),
        y: y.clone(),
        estimation: (0, 150),
        meta: ModelMeta::default(),
    };
    let mpo = lags_ls(
        &request(crate::engine::ident::arx::Fitness::Mpo),
        lags,
        0..150,
    )
    .unwrap();
    let osa = lags_ls(
        &request(crate::engine::ident::arx::Fitness::Osa),
        lags,
        0..150,
    )
    .unwrap();
    let free_run = crate::engine::model::predict::model_predicted(&ls, &u[..150], &y[..150], 0);
    let want_mpo: f64 = (2..150).map(|t| (y[t] - free_run[t]).powi(2)).sum();
    assert!(
        (mpo - want_mpo).abs() <= 1e-9 * want_mpo,
        "{mpo} vs {want_mpo}"
    );
    let want_osa = osa_sse(
        &ls,
        &request(crate::engine::ident::arx::Fitness::Osa),
        0..150,
    );
    assert!(
        (osa - want_osa).abs() <= 1e-9 * want_osa,
        "{osa} vs {want_osa}"
    );
    assert!(mpo > 1.5 * osa, "the criteria differ here: {mpo} vs {osa}");
}

#[test]
fn order_scan_refuses_a_lowest_order_above_the_highest() {
    let (u, y) = second_order(100);
    let request = JobRequest {
        kind: JobKind::GaOrders {
            cfg: ArxGaConfig::default(),
            lowest: 9,
        },
        u,
        y,
        estimation: (0, 50),
        meta: ModelMeta::default(),
    };
    let err = Job::new(request).err().expect("refused");
    assert_eq!(
        err,
        JobError::LowestOrder {
            lowest: 9,
            highest: 4
        }
    );
    assert!(err.to_string().contains("lowest attempted order"), "{err}");
}

/// An MLP job runs the default fit (several starts, both phases) and
/// its model file says which start and which training won; progress
/// counts the epochs actually run, which end before the budget when a
/// phase stops early.
#[test]
fn mlp_job_reports_the_winner_and_the_epochs_run() {
    let (u, y) = second_order(400);
    let cfg = MlpConfig {
        lags: crate::engine::model::Lags::new(2, 2, 1),
        ..MlpConfig::default()
    };
    let request = JobRequest {
        kind: JobKind::Mlp(cfg),
        u,
        y,
        estimation: (0, 200),
        meta: ModelMeta::default(),
    };
    let mut job = Job::new(request).expect("starts");
    let total = job.total();
    let mut last = 0;
    let mut stages = Vec::new();
    let finished = loop {
        match job.step() {
            JobEvent::Progress {
                done,
                total: t,
                stage,
                ..
            } => {
                assert_eq!(t, total);
                assert_eq!(done, last + 1, "one epoch per step");
                last = done;
                stages.extend(stage);
            }
            other => break other,
        }
    };
    let JobEvent::Finished {
        model_json,
        history,
        note,
        ..
    } = finished
    else {
        panic!("job failed: {finished:?}");
    };
    assert_eq!(history.len(), last + 1, "the last epoch finishes the job");
    // The stage's text is what the page shows; its phase is typed.
    assert!(
        stages[0].to_string().starts_with("start 1 of "),
        "{}",
        stages[0]
    );
    assert!(
        history.len() < total,
        "{} of {total}: some phase stopped early",
        history.len()
    );
    assert!(
        stages.iter().any(|s| s.phase == Training::FreeRun),
        "{stages:?}"
    );
    assert!(
        stages.iter().any(|s| s.phase == Training::OneStep),
        "{stages:?}"
    );
    let file = ModelFile::from_json(&model_json).expect("a valid model file");
    let winner = file.meta.winner.expect("the winner is recorded");
    assert!(note.contains(&winner.describe()), "{note}");
    assert_eq!(
        file.meta.training,
        Some(crate::engine::ident::Training::FreeRun)
    );
}

/// Where the RBF's linear terms alone win (linear data, where the
/// Gaussian units only overfit), the finished event says so and the
/// model file carries no centre.
#[test]
fn an_rbf_that_keeps_least_squares_says_so() {
    let mut y = vec![0.0; 400];
    use rand::{RngExt, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(2);
    let u: Vec<f64> = (0..400).map(|_| rng.random_range(-1.0..1.0)).collect();
    // Equation noise the Gaussian units can only overfit.
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    for t in 2..400 {
        y[t] = 1.2 * y[t - 1] - 0.5 * y[t - 2] + u[t - 1] + 0.2 * rng.random_range(-1.0..1.0);
    }
    let request = JobRequest {
        kind: JobKind::Rbf(RbfConfig {
            lags: crate::engine::model::Lags::new(2, 1, 1),
            ..RbfConfig::default()
        }),
        u,
        y,
        estimation: (0, 200),
        meta: ModelMeta::default(),
    };
    let finished = Job::new(request).expect("starts").run();
    let JobEvent::Finished {
        model_json, note, ..
    } = finished
    else {
        panic!("job failed: {finished:?}");
    };
    assert!(note.contains("least squares kept"), "{note}");
    let file = ModelFile::from_json(&model_json).expect("a valid model file");
    let AnyModel::Rbf(m) = file.model else {
        panic!("not an RBF model");
    };
    assert!(m.weights.is_empty() && m.linear.len() == 3);
}

/// A GA job's progress carries the best model so far when it improved: a
/// model file of the request's lags whose GA fitness is the event's best
/// SSE, each better than the one before, so a page whose worker dies can
/// keep it (docs/interfaces.md 4.3).
#[test]
fn ga_progress_carries_the_best_model_when_it_improves() {
    use crate::engine::ident::arx::ArxObjective;
    let (u, y) = second_order(400);
    let cfg = ArxGaConfig {
        ga: GaConfig {
            population: 40,
            generations: 30,
            ..GaConfig::default()
        },
        order: 2,
        ..ArxGaConfig::default()
    };
    let request = JobRequest {
        kind: JobKind::Ga(cfg.clone()),
        u: u.clone(),
        y: y.clone(),
        estimation: (0, 200),
        meta: ModelMeta::default(),
    };
    let mut objective =
        ArxObjective::new(&u, &y, 0..200, cfg.lags(), cfg.fitness, cfg.coding).expect("objective");
    let mut job = Job::new(request).expect("starts");
    let mut sent = Vec::new();
    let mut bests = Vec::new();
    let finished = loop {
        match job.step() {
            JobEvent::Progress {
                done,
                best,
                best_model,
                ..
            } => {
                bests.push(best);
                if let Some(json) = best_model {
                    let file = ModelFile::from_json(&json).expect("a model file");
                    let AnyModel::Arx(m) = &file.model else {
                        panic!("an ARX model");
                    };
                    assert_eq!(file.model.lags(), cfg.lags());
                    assert_eq!(file.meta.history.len(), done, "the history so far");
                    let sse = objective.sse_of(m).expect("scored");
                    assert!(
                        (sse - best).abs() <= 1e-9 * best.abs().max(1e-12),
                        "generation {done}: the model's SSE {sse} is the best {best}"
                    );
                    sent.push((done, best));
                }
            }
            other => break other,
        }
    };
    assert!(
        matches!(finished, JobEvent::Finished { .. }),
        "{finished:?}"
    );
    assert_eq!(
        sent.first().map(|s| s.0),
        Some(1),
        "the first generation's best is sent"
    );
    for w in sent.windows(2) {
        assert!(w[1].1 < w[0].1, "sent only when it improved: {sent:?}");
    }
    // Every improvement is sent: the best after each generation is the last sent.
    for (g, b) in bests.iter().enumerate() {
        let last = sent.iter().rev().find(|s| s.0 <= g + 1).expect("one sent");
        assert_eq!(last.1, *b, "generation {}", g + 1);
    }
}

/// Floats JSON text must carry exactly: shortest-repr edge cases, the
/// smallest subnormal, a negative zero.
const AWKWARD: [f64; 6] = [
    0.1 + 0.2,
    1e-300,
    -0.0,
    f64::MIN_POSITIVE,
    5e-324,
    -123456.789e10,
];

#[test]
fn a_request_crosses_as_json_bit_for_bit() {
    let request = JobRequest {
        kind: JobKind::Mlp(MlpConfig::default()),
        u: AWKWARD.to_vec(),
        y: AWKWARD.iter().rev().copied().collect(),
        estimation: (1, 5),
        meta: ModelMeta::default(),
    };
    let back = JobRequest::from_json(&request.to_json().unwrap()).unwrap();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&back.u), bits(&request.u));
    assert_eq!(bits(&back.y), bits(&request.y));
    assert_eq!(format!("{back:?}"), format!("{request:?}"));
}

#[test]
fn events_cross_as_json_with_infinite_sse_and_absent_options_kept_apart() {
    let events = [
        JobEvent::Ready,
        JobEvent::Progress {
            done: 1,
            total: 9,
            best: f64::INFINITY,
            mean: Some(f64::INFINITY),
            stage: None,
            best_model: None,
        },
        JobEvent::Progress {
            done: 2,
            total: 9,
            best: 0.1 + 0.2,
            mean: None,
            stage: Some(Stage {
                start: 1,
                starts: 3,
                phase: Training::FreeRun,
            }),
            best_model: Some("{\"format\": \"x\"}".into()),
        },
        JobEvent::Finished {
            model_json: "{}".into(),
            history: [f64::INFINITY].iter().chain(&AWKWARD).copied().collect(),
            ls_sse: None,
            note: "n".into(),
        },
        JobEvent::Finished {
            model_json: String::new(),
            history: Vec::new(),
            ls_sse: Some(f64::INFINITY),
            note: String::new(),
        },
        JobEvent::Failed {
            message: "why".into(),
        },
    ];
    for event in events {
        let text = event.to_json().unwrap();
        let back = JobEvent::from_json(&text).unwrap();
        // Debug prints the shortest text that reads back to the same bits.
        assert_eq!(format!("{back:?}"), format!("{event:?}"), "through {text}");
    }
}
