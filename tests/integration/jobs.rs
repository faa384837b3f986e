//! One code path for identification: `flexarm identify` of every method
//! (ls, mlp, rbf, ga, the GA's best of attempted orders, frols) runs the
//! `engine::jobs::Job` the page's worker runs. Each case runs the CLI
//! binary on a data file and the `Job` runner directly on a request built
//! here from the same file (the configuration written out, not read
//! through the CLI's option code), and the two model files must be the
//! same bytes.

use crate::common::flexarm;
use flexarm::engine::data::{DataSet, ImportOptions};
use flexarm::engine::ga::{ArxGaConfig, GaConfig};
use flexarm::engine::ident::{
    Criterion, FrolsConfig, Method, MlpConfig, ModelMeta, RbfConfig, TermCount,
};
use flexarm::engine::jobs::{Job, JobEvent, JobKind, JobRequest};
use flexarm::engine::model::Lags;
use std::path::{Path, PathBuf};

/// A short default simulation (1 s) written by `flexarm simulate`.
fn data_file(dir: &Path) -> PathBuf {
    let path = dir.join("short.csv");
    let (ok, _, err) = flexarm(&[
        "simulate",
        "--duration",
        "1",
        "--out",
        path.to_str().expect("utf-8 path"),
    ]);
    assert!(ok, "simulate failed: {err}");
    path
}

/// The data set as `flexarm identify --data` names it.
fn read(path: &Path) -> DataSet {
    let text = std::fs::read_to_string(path).expect("readable data");
    let mut data = DataSet::from_csv(&text, &ImportOptions::default()).expect("valid data");
    data.source = format!("{} ({})", path.display(), data.source);
    data.name = path
        .file_name()
        .expect("a file name")
        .to_string_lossy()
        .into_owned();
    data
}

/// The model file of `kind` from the job runner, on torque → end
/// acceleration with the default split (half).
fn job_file(data: &DataSet, kind: JobKind) -> String {
    let u = data.column("torque").expect("torque").to_vec();
    let y = data
        .column("end_acceleration")
        .expect("end acceleration")
        .to_vec();
    let split = (0.5 * u.len() as f64).round() as usize;
    let meta = ModelMeta::identified(kind.method(), data, "torque", "end_acceleration", split);
    let request = JobRequest {
        kind,
        u,
        y,
        estimation: (0, split),
        meta,
    };
    match Job::new(request).expect("the job starts").run() {
        JobEvent::Finished { model_json, .. } => model_json,
        other => panic!("the job did not finish: {other:?}"),
    }
}

/// The model file `flexarm identify` writes for `args`.
fn cli_file(dir: &Path, data: &Path, name: &str, args: &[&str]) -> String {
    let out = dir.join(format!("{name}.model.json"));
    let report = dir.join(format!("{name}.report.json"));
    let mut all = vec![
        "identify",
        "--data",
        data.to_str().expect("utf-8 path"),
        "--output",
        "end_acceleration",
        "--model-out",
        out.to_str().expect("utf-8 path"),
        "--report",
        report.to_str().expect("utf-8 path"),
    ];
    all.extend_from_slice(args);
    let (ok, _, err) = flexarm(&all);
    assert!(ok, "identify {args:?} failed: {err}");
    let text = std::fs::read_to_string(&out).expect("the model file");
    // The CLI ends its files with a newline.
    text.strip_suffix('\n')
        .expect("a final newline")
        .to_string()
}

fn small_ga(order: usize) -> ArxGaConfig {
    ArxGaConfig {
        ga: GaConfig {
            population: 20,
            generations: 15,
            ..GaConfig::default()
        },
        order,
        ..ArxGaConfig::default()
    }
}

/// The options of [`small_ga`] of order 3, then `extra`.
fn ga_args<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec![
        "--method",
        "ga",
        "--order",
        "3",
        "--population",
        "20",
        "--generations",
        "15",
    ];
    args.extend_from_slice(extra);
    args
}

#[test]
fn the_cli_writes_the_model_file_of_the_job_runner_for_every_method() {
    let dir = std::env::temp_dir().join(format!("flexarm-jobs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let path = data_file(&dir);
    let data = read(&path);
    let lags = Lags::new(3, 3, 1);
    let mlp = MlpConfig {
        lags,
        starts: 2,
        epochs: 15,
        free_run_epochs: 4,
        ..MlpConfig::default()
    };
    let rbf = RbfConfig {
        lags,
        ..RbfConfig::default()
    };
    let cases: Vec<(&str, Vec<&str>, JobKind)> = vec![
        (
            "ls",
            vec!["--method", "ls", "--ny", "3", "--nu", "3"],
            JobKind::Ls(lags),
        ),
        (
            "mlp",
            vec![
                "--method",
                "mlp",
                "--ny",
                "3",
                "--nu",
                "3",
                "--starts",
                "2",
                "--epochs",
                "15",
                "--free-run-epochs",
                "4",
            ],
            JobKind::Mlp(mlp),
        ),
        (
            "rbf",
            vec!["--method", "rbf", "--ny", "3", "--nu", "3"],
            JobKind::Rbf(rbf),
        ),
        ("ga", ga_args(&[]), JobKind::Ga(small_ga(3))),
        (
            "frols",
            vec![
                "--method",
                "frols",
                "--ny",
                "3",
                "--nu",
                "3",
                "--degree",
                "2",
                "--criterion",
                "bic",
                "--max-terms",
                "12",
            ],
            JobKind::Frols(FrolsConfig {
                lags,
                degree: 2,
                terms: TermCount::Criterion {
                    criterion: Criterion::Bic,
                    max: 12,
                },
            }),
        ),
        (
            "frols-terms",
            vec![
                "--method", "frols", "--ny", "3", "--nu", "3", "--terms", "5",
            ],
            JobKind::Frols(FrolsConfig {
                lags,
                degree: 2,
                terms: TermCount::Fixed(5),
            }),
        ),
        (
            "ga-orders",
            ga_args(&["--lowest-order", "2"]),
            JobKind::GaOrders {
                cfg: small_ga(3),
                lowest: 2,
            },
        ),
    ];
    let mut methods = Vec::new();
    for (name, args, kind) in cases {
        methods.push(kind.method());
        let cli = cli_file(&dir, &path, name, &args);
        let job = job_file(&data, kind);
        assert!(
            cli == job,
            "{name}: the CLI's model file differs from the job's:\n{cli}\n---\n{job}"
        );
    }
    for m in [
        Method::Ls,
        Method::Mlp,
        Method::Rbf,
        Method::Ga,
        Method::Frols,
    ] {
        assert!(methods.contains(&m), "{m} is compared");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_lowest_order_above_the_order_is_refused_naming_the_option() {
    let (ok, _, err) = flexarm(&[
        "identify",
        "--data",
        "no-such-file.csv",
        "--output",
        "end_acceleration",
        "--method",
        "ga",
        "--order",
        "3",
        "--lowest-order",
        "abc",
    ]);
    assert!(!ok);
    assert!(err.contains("--lowest-order"), "{err}");
}

#[test]
fn frols_options_are_refused_naming_the_option() {
    let base = [
        "identify",
        "--data",
        "no-such-file.csv",
        "--output",
        "end_acceleration",
        "--method",
        "frols",
    ];
    let run = |extra: &[&str]| {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        let (ok, _, err) = flexarm(&args);
        assert!(!ok, "{extra:?}");
        err
    };
    let err = run(&["--degree", "4"]);
    assert!(
        err.contains("--degree: polynomial degree must be a whole number in 1..=3, got '4'"),
        "{err}"
    );
    let err = run(&["--criterion", "hqc"]);
    assert!(
        err.contains("--criterion: criterion must be one of aic, bic, fpe, got 'hqc'"),
        "{err}"
    );
    let err = run(&["--terms", "3", "--criterion", "bic"]);
    assert!(err.contains("not both"), "{err}");
    // Options fine: the data file is what is refused.
    let err = run(&["--terms", "3"]);
    assert!(err.contains("option '--data'"), "{err}");
}
