use super::*;
use crate::engine::signal::spectrum::SpectrumAnalyzer;

fn text(param: &str, from: &str, to: &str, steps: &str) -> SweepText {
    SweepText {
        param: param.into(),
        from: from.into(),
        to: to.into(),
        steps: steps.into(),
        modes: String::new(),
    }
}

fn refused(t: &SweepText) -> Vec<FieldError> {
    SweepPlan::new(&Setup::default(), t).expect_err("refused")
}

#[test]
fn values_are_evenly_spaced_with_exact_ends() {
    let plan = SweepPlan::new(&Setup::default(), &text("payload", "0", "0.1", "6")).unwrap();
    assert_eq!(plan.values.len(), 6);
    assert_eq!(plan.values[0], 0.0);
    assert_eq!(plan.values[5], 0.1);
    for (i, v) in plan.values.iter().enumerate() {
        assert!((v - 0.02 * i as f64).abs() < 1e-15, "{v}");
    }
    assert_eq!(plan.modes, DEFAULT_SWEEP_MODES);
    let s = plan.setup_at(3);
    assert_eq!(s.arm.payload, plan.values[3]);
    assert_eq!(broadband(&s).kind, ExcitationKind::BangBang);
    // Every other setting is the base's.
    assert_eq!(s.arm.length, Setup::default().arm.length);
    assert_eq!(s.sim, Setup::default().sim);
}

#[test]
fn bad_input_names_the_setting_unit_and_range() {
    // ("param from to steps", the field refused, its message if checked).
    for (line, key, message) in [
        (
            "payload 0.1 0.05 6",
            "to",
            Some("to (kg) must be greater than from (0.1), got 0.05"),
        ),
        (
            "payload 0 0.1 1",
            "steps",
            Some("steps must be a whole number in 2..=100, got '1'"),
        ),
        ("payload 0 0.1 101", "steps", None),
        (
            "length abc 0.5 4",
            "from",
            Some("from (m) must be a number in 0.05..=5, got 'abc'"),
        ),
    ] {
        let w: Vec<&str> = line.split(' ').collect();
        let e = refused(&text(w[0], w[1], w[2], w[3]));
        assert_eq!(e[0].key, key, "{line}");
        if let Some(m) = message {
            assert_eq!(e[0].message, m);
        }
    }
    let e = refused(&text("mass", "0", "1", "4"));
    assert_eq!(e[0].key, "param");
    assert!(
        e[0].message.contains("payload, hub-inertia, length"),
        "{}",
        e[0]
    );
    let mut t = text("payload", "0", "0.1", "4");
    t.modes = "11".into();
    assert_eq!(refused(&t)[0].key, "modes");
}

#[test]
fn a_value_the_form_would_refuse_is_refused_with_its_place() {
    // Damping raises the FD stability bound's demand: 0.5 N·s at λ = 0.25 fails.
    let e = refused(&text("damping", "0", "0.5", "2"));
    assert_eq!(e[0].key, "to");
    assert!(
        e[0].message
            .starts_with("at damping = 0.5 N·s (value 2 of 2): stability factor must be at most"),
        "{}",
        e[0]
    );
    // A hub inertia below the explicit hub row limit, at the first value.
    let e = refused(&text("hub-inertia", "1e-6", "1e-3", "3"));
    assert_eq!(e[0].key, "from");
    assert!(e[0].message.contains("value 1 of 3"), "{}", e[0]);
}

#[test]
fn a_sweep_over_the_point_update_cap_is_refused_on_steps() {
    let mut base = Setup::default();
    base.sim.segments = 200;
    // n = 200 at 5 s: 4.1e8 point updates per value; 100 values exceed 5e9.
    let e = SweepPlan::new(&base, &text("payload", "0", "0.1", "100")).unwrap_err();
    assert_eq!(e[0].key, "steps");
    assert!(
        e[0].message.contains("FD point updates, at most 5e9"),
        "{}",
        e[0]
    );
    assert!(SweepPlan::new(&base, &text("payload", "0", "0.1", "10")).is_ok());
}

/// A known line spectrum: the finder recovers its lines (and nothing else)
/// to a small fraction of a bin, whatever the noise between them.
#[test]
fn resonances_of_known_lines_in_noise() {
    let dt = 0.005;
    let n = 1000;
    let lines = [(11.3, 1.0), (27.9, 0.3), (52.2, 0.1)];
    let mut rng = 12345u64;
    let mut uniform = move || {
        rng = rng
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let x: Vec<f64> = (0..n)
        .map(|k| {
            let noise = uniform() * 1e-3;
            let t = k as f64 * dt;
            lines
                .iter()
                .map(|(f, a)| a * (2.0 * std::f64::consts::PI * f * t).sin())
                .sum::<f64>()
                + noise
        })
        .collect();
    let found = fd_modes(&x, dt, 70.0, 4);
    let bin = 1.0 / (256.0 * dt);
    for (k, (f, _)) in lines.iter().enumerate() {
        let got = found.modes_hz[k].expect("line found");
        assert!((got - f).abs() < 0.1 * bin, "line {f}: {got}");
    }
    assert_eq!(found.modes_hz[3], None, "{:?}", found.resonances);
    // White noise alone has no resonance.
    let noise: Vec<f64> = (0..n).map(|_| uniform()).collect();
    let s = SpectrumAnalyzer::new().welch(&noise, dt, &Default::default());
    assert!(!s.is_empty());
    let found = fd_modes(&noise, dt, 70.0, 2);
    assert_eq!(found.modes_hz, vec![None, None], "{:?}", found.resonances);
}

#[test]
fn result_json_and_csv_shapes() {
    let plan = SweepPlan::new(&Setup::default(), &text("payload", "0", "0.1", "2")).unwrap();
    let r = SweepResult::from_points(
        &plan,
        vec![
            SweepPoint {
                analytic_hz: vec![11.85, 32.24],
                fd_hz: vec![Some(11.8), None],
            },
            SweepPoint {
                analytic_hz: vec![8.5, 27.0],
                fd_hz: vec![Some(8.4), Some(26.9)],
            },
        ],
    );
    assert_eq!(
        r.to_json(),
        r#"{"param":"payload","unit":"kg","values":[0.0,0.1],"analytic_hz":[[11.85,32.24],[8.5,27.0]],"fd_hz":[[11.8,null],[8.4,26.9]]}"#
    );
    assert_eq!(
        r.to_csv(),
        "payload (kg),analytic_1_hz,analytic_2_hz,fd_1_hz,fd_2_hz\n0,11.85,32.24,11.8,\n0.1,8.5,27,8.4,26.9\n"
    );
    assert!(r.check().is_ok());
    let mut bad = r.clone();
    bad.fd_hz.pop();
    assert!(bad.check().is_err());
}

#[test]
fn tasks_and_points_survive_their_number_lists() {
    let plan =
        SweepPlan::new(&Setup::default(), &text("thickness", "0.002", "0.004", "3")).unwrap();
    let task = plan.task(2);
    assert_eq!(SweepTask::from_numbers(&task.to_numbers()), Some(task));
    assert_eq!(SweepTask::from_numbers(&[1.0, 2.0]), None);
    let p = SweepPoint {
        analytic_hz: vec![11.85, 32.2],
        fd_hz: vec![Some(11.8), None],
    };
    assert_eq!(SweepPoint::from_numbers(&p.to_numbers(4)), Some((4, p)));
    assert_eq!(SweepPoint::from_numbers(&[0.0, 3.0, 1.0]), None);
}

#[test]
fn each_parameter_is_its_form_row_by_key_and_label() {
    for &p in SweepParam::ALL {
        assert_eq!((p.key(), p.label()), (p.spec().key, p.spec().label));
        assert_eq!(SweepParam::parse(p.label()), Ok(p));
        assert_eq!(SweepParam::parse(&format!(" {} ", p.key())), Ok(p));
    }
    assert_eq!(
        SweepParam::parse("mass").unwrap_err().message,
        "parameter must be one of payload, hub-inertia, length, thickness, damping, got 'mass'"
    );
}
