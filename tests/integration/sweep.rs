//! Parameter sweeps against the analytic oracle, and `flexarm sweep`.

use crate::common::{flexarm, flexarm_line};
use flexarm::engine::sim::arm::natural_frequencies;
use flexarm::engine::sim::params::Setup;
use flexarm::engine::sweep::{SweepPlan, SweepText, measure};

fn plan(param: &str, from: &str, to: &str, steps: usize, segments: usize) -> SweepPlan {
    let mut base = Setup::default();
    base.sim.segments = segments;
    SweepPlan::new(
        &base,
        &SweepText {
            param: param.into(),
            from: from.into(),
            to: to.into(),
            steps: steps.to_string(),
            modes: "3".into(),
        },
    )
    .expect("a valid sweep")
}

/// Per value, the relative error (%) of each FD mode against the analytic
/// one, after checking the analytic modes are `flexarm modes`' (the same
/// function) for that arm; a mode not found is a failure.
fn errors(plan: &SweepPlan) -> Vec<[f64; 3]> {
    let r = plan.run().expect("runs");
    assert_eq!(r.values, plan.values);
    r.values
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let a = &r.analytic_hz[i];
            assert_eq!(a, &natural_frequencies(&plan.setup_at(i).arm, 3));
            std::array::from_fn(|k| {
                let fd = r.fd_hz[i][k]
                    .unwrap_or_else(|| panic!("{} = {v}: mode {} not found", r.param, k + 1));
                100.0 * (fd / a[k] - 1.0).abs()
            })
        })
        .collect()
}

/// The oracle of issue 16: at n = 40 every FD mode of a payload sweep
/// 0 … 0.1 kg lies within 1.5 % of the analytic one.
#[test]
fn fd_modes_match_analytic_within_1_5_percent_payload_n40() {
    let p = plan("payload", "0", "0.1", 11, 40);
    for (i, e) in errors(&p).iter().enumerate() {
        eprintln!("payload {:.3}: {e:.3?} %", p.values[i]);
        for (k, &err) in e.iter().enumerate() {
            assert!(
                err <= 1.5,
                "payload {}: mode {} off by {err} %",
                p.values[i],
                k + 1
            );
        }
    }
}

#[test]
fn fd_modes_follow_hub_inertia_length_and_thickness() {
    for p in [
        plan("hub-inertia", "0", "0.01", 4, 40),
        plan("length", "0.7", "1.2", 4, 40),
        plan("thickness", "0.0025", "0.004", 4, 40),
    ] {
        for (i, e) in errors(&p).iter().enumerate() {
            eprintln!("{:?} {:.5}: {e:.3?} %", p.param, p.values[i]);
            for (k, &err) in e.iter().enumerate() {
                assert!(
                    err <= 1.5,
                    "{:?} {}: mode {} off by {err} %",
                    p.param,
                    p.values[i],
                    k + 1
                );
            }
        }
    }
}

/// The values are independent: a point measured alone is the sweep's, bit for bit.
#[test]
fn a_point_alone_equals_the_sweeps() {
    let p = plan("payload", "0", "0.05", 3, 20);
    let whole = p.run().unwrap();
    let alone = measure(&p.setup_at(1), p.modes).unwrap();
    assert_eq!(whole.analytic_hz[1], alone.analytic_hz);
    let bits = |v: &[Option<f64>]| v.iter().map(|x| x.map(f64::to_bits)).collect::<Vec<_>>();
    assert_eq!(bits(&whole.fd_hz[1]), bits(&alone.fd_hz));
}

// ---------- the command line ----------

fn numbers(v: &serde_json::Value) -> Vec<Option<f64>> {
    v.as_array().unwrap().iter().map(|x| x.as_f64()).collect()
}

/// `flexarm sweep`: the contract's JSON; each row's analytic modes are
/// exactly `flexarm modes` for that value; the FD modes within 1.5 % at n = 40.
#[test]
fn cli_sweep_json_matches_flexarm_modes_per_value() {
    let (ok, out, err) =
        flexarm_line("sweep --param payload --from 0 --to 0.1 --steps 4 --segments 40 --modes 3");
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["param"], "payload");
    assert_eq!(v["unit"], "kg");
    let values = numbers(&v["values"]);
    assert_eq!(values.len(), 4);
    for (i, value) in values.iter().enumerate() {
        let value = value.unwrap();
        let (ok, modes, err) = flexarm(&["modes", "--payload", &value.to_string(), "--count", "3"]);
        assert!(ok, "{err}");
        let m: serde_json::Value = serde_json::from_str(&modes).unwrap();
        assert_eq!(v["analytic_hz"][i], m["modes_hz"], "payload {value}");
        for (a, f) in numbers(&v["analytic_hz"][i])
            .iter()
            .zip(numbers(&v["fd_hz"][i]))
        {
            let (a, f) = (a.unwrap(), f.expect("found"));
            assert!(
                (f / a - 1.0).abs() < 0.015,
                "payload {value}: {f} against {a}"
            );
        }
    }
    // --out writes the same document.
    let path = std::env::temp_dir().join(format!("flexarm-sweep-{}.json", std::process::id()));
    let (ok, _, err) = flexarm(&[
        "sweep",
        "--param",
        "length",
        "--from",
        "0.8",
        "--to",
        "1",
        "--steps",
        "2",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let _ = std::fs::remove_file(&path);
    assert_eq!(written["unit"], "m");
    assert_eq!(numbers(&written["values"]), vec![Some(0.8), Some(1.0)]);
    // A mode above the FD grid's reach is still measured, and `null` is
    // written where one is missing: ask for 10 modes of a 4-segment arm.
    let (ok, out, err) = flexarm_line(
        "sweep --param payload --from 0 --to 0.1 --steps 2 --segments 4 --sample-period 0 --modes 10",
    );
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let fd = numbers(&v["fd_hz"][0]);
    assert_eq!(fd.len(), 10);
    assert!(fd.iter().any(Option::is_none), "{out}");
}

#[test]
fn cli_sweep_refuses_bad_input_naming_option_unit_and_range() {
    let cases = [
        (
            "--param payload --from 0.1 --to 0.05 --steps 6",
            "flexarm: --to: to (kg) must be greater than from (0.1), got 0.05",
        ),
        (
            "--param payload --from 0 --to 0.1 --steps 0",
            "flexarm: --steps: steps must be a whole number in 2..=100, got '0'",
        ),
        (
            "--param mass --from 0 --to 0.1 --steps 6",
            "flexarm: --param: parameter must be one of payload, hub-inertia, length, thickness, damping, got 'mass'",
        ),
        (
            "--param length --from 0 --to 1 --steps 6",
            "flexarm: --from: from (m) must be a number in 0.05..=5, got '0'",
        ),
        (
            "--param payload --from 0 --to 0.1 --steps 100 --segments 200",
            "flexarm: --steps: steps: the sweep would cost",
        ),
    ];
    for (args, want) in cases {
        let (ok, out, err) = flexarm_line(&format!("sweep {args}"));
        assert!(!ok && out.is_empty(), "{args}");
        assert!(err.starts_with(want), "{args}: {err}");
    }
}
