//! FROLS against its oracles: a known polynomial NARX system has exactly its
//! terms recovered, with their parameters; degree 1 is least-squares ARX;
//! the ERRs add up to the explained fraction of the output's energy.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use super::*;
use crate::engine::ident::arx::fit_least_squares;

/// `u` uniform in [-1, 1] and `y` of `f(y(k-1), y(k-2), u(k-1), u(k-2))`
/// plus uniform equation noise of half-width `noise`.
fn system(n: usize, noise: f64, f: impl Fn(f64, f64, f64, f64) -> f64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(29);
    let u: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
    let mut y = vec![0.0; n];
    for k in 2..n {
        y[k] = f(y[k - 1], y[k - 2], u[k - 1], u[k - 2]) + noise * rng.random_range(-1.0..1.0);
    }
    (u, y)
}

fn names(m: &PolyModel) -> Vec<String> {
    (0..m.terms.len()).map(|i| m.term_name(i)).collect()
}

#[test]
fn candidates_are_every_monomial_once() {
    let c = candidates(3, 2);
    assert_eq!(c.len(), 10); // C(5, 2)
    assert_eq!(c[0], Vec::<usize>::new());
    assert_eq!(&c[1..4], &[vec![0], vec![1], vec![2]]);
    assert_eq!(c[4], vec![0, 0]);
    assert_eq!(c[9], vec![2, 2]);
    assert_eq!(candidates(24, 3).len(), 2925); // ny = nu = 12, degree 3
    assert_eq!(candidates(4, 1).len(), 5);
}

#[test]
fn a_known_polynomial_system_is_recovered_term_for_term() {
    // y(k) = 0.5 y(k-1) + u(k-1) − 0.3 u(k-1)² + 0.1 y(k-1)u(k-1) + e(k)
    let (u, y) = system(1500, 0.01, |y1, _, u1, _| {
        0.5 * y1 + u1 - 0.3 * u1 * u1 + 0.1 * y1 * u1
    });
    let lags = Lags::new(2, 2, 1);
    for criterion in [Criterion::Bic, Criterion::Aic, Criterion::Fpe] {
        let cfg = FrolsConfig {
            lags,
            degree: 2,
            terms: TermCount::Criterion { criterion, max: 10 },
        };
        let m = fit_frols(&u, &y, &cfg, 0..1500).unwrap();
        // The four true terms come first, whatever the criterion.
        let mut first: Vec<String> = names(&m).into_iter().take(4).collect();
        first.sort();
        assert_eq!(
            first,
            ["u(k-1)", "u(k-1)^2", "y(k-1)", "y(k-1)u(k-1)"],
            "{criterion:?}: {}",
            m.equation()
        );
        // BIC stops there; AIC and FPE penalise a term less (2 against
        // ln N = 7.3) and may keep a spurious one, which then explains
        // next to nothing.
        if criterion == Criterion::Bic {
            assert_eq!(m.terms.len(), 4, "{}", m.equation());
        }
        assert!(m.terms.len() <= 6, "{criterion:?}: {}", m.equation());
        let param = |name: &str| m.theta[names(&m).iter().position(|n| n == name).unwrap()];
        // Equation noise of RMS 0.006 over 1500 rows: parameter errors ~1e-3.
        for (name, want) in [
            ("y(k-1)", 0.5),
            ("u(k-1)", 1.0),
            ("u(k-1)^2", -0.3),
            ("y(k-1)u(k-1)", 0.1),
        ] {
            assert!(
                (param(name) - want).abs() < 5e-3,
                "{name}: {} vs {want}",
                param(name)
            );
        }
        for i in 4..m.terms.len() {
            assert!(
                m.theta[i].abs() < 5e-3 && m.err[i] < 1e-5,
                "spurious {}: {}",
                m.term_name(i),
                m.equation()
            );
        }
        assert_eq!(m.curve.len(), 10);
        assert_eq!(m.criterion, Some(criterion));
        // The curve's minimum is at the chosen number of terms.
        let best = (0..10).fold(0, |b, i| if m.curve[i] < m.curve[b] { i } else { b });
        assert_eq!(best + 1, m.terms.len());
        m.validate().unwrap();
    }
    // Degree 3 and more lags do not invite spurious terms under BIC.
    let cfg = FrolsConfig {
        lags: Lags::new(3, 3, 1),
        degree: 3,
        terms: TermCount::Criterion {
            criterion: Criterion::Bic,
            max: 12,
        },
    };
    let m = fit_frols(&u, &y, &cfg, 0..1500).unwrap();
    assert_eq!(m.terms.len(), 4, "{}", m.equation());
}

#[test]
fn degree_one_is_least_squares_arx_and_err_sums_to_the_explained_fraction() {
    let (u, y) = system(800, 0.05, |y1, y2, u1, u2| {
        1.2 * y1 - 0.5 * y2 + 0.8 * u1 + 0.3 * u2
    });
    let lags = Lags::new(2, 2, 1);
    let cfg = FrolsConfig {
        lags,
        degree: 1,
        terms: TermCount::Fixed(4),
    };
    let m = fit_frols(&u, &y, &cfg, 0..800).unwrap();
    assert!(m.terms.iter().all(|t| t.len() == 1), "{}", m.equation());
    let ls = fit_least_squares(&u, &y, lags, 0..800).unwrap();
    let coeff = |f: usize| m.theta[m.terms.iter().position(|t| t == &vec![f]).unwrap()];
    for (f, want) in ls.a.iter().chain(&ls.b).enumerate() {
        assert!(
            (coeff(f) - want).abs() < 1e-8,
            "term {f}: {} vs LS {want}",
            coeff(f)
        );
    }
    // Σ ERR = 1 − SSE/yᵀy, the SSE of the LS fit on the rows FROLS used.
    let rows = lags.start()..800;
    let yy: f64 = rows.clone().map(|t| y[t] * y[t]).sum();
    let sse: f64 = rows
        .map(|t| {
            let p =
                ls.a[0] * y[t - 1] + ls.a[1] * y[t - 2] + ls.b[0] * u[t - 1] + ls.b[1] * u[t - 2];
            (y[t] - p).powi(2)
        })
        .sum();
    let explained: f64 = m.err.iter().sum();
    assert!(
        (explained - (1.0 - sse / yy)).abs() < 1e-10,
        "{explained} vs {}",
        1.0 - sse / yy
    );
    // (ERR need not fall term by term: orthogonalising a candidate against
    // a newly chosen term can raise its share; SysIdentPy's reference
    // values have such a step.)
}

#[test]
fn names_equation_prediction_and_refusals() {
    let m = PolyModel {
        lags: Lags::new(1, 2, 0),
        degree: 3,
        terms: vec![vec![0], vec![1, 2, 2], vec![]],
        theta: vec![0.5, -0.25, 2.0],
        err: vec![0.5, 0.3, 0.1],
        criterion: None,
        curve: Vec::new(),
    };
    assert_eq!(m.term_name(1), "u(k)u(k-1)^2");
    assert_eq!(m.equation(), "y(k) = 0.5 y(k-1) - 0.25 u(k)u(k-1)^2 + 2");
    assert_eq!(
        m.predict(&[2.0], &[3.0, -1.0]),
        0.5 * 2.0 - 0.25 * 3.0 + 2.0
    );
    m.validate().unwrap();
    let bad = PolyModel {
        terms: vec![vec![0], vec![3], vec![]],
        ..m.clone()
    };
    assert!(bad.validate().is_err());
    let (u, y) = system(100, 0.0, |y1, _, u1, _| 0.5 * y1 + u1);
    let cfg = |degree, terms| FrolsConfig {
        lags: Lags::new(12, 12, 1),
        degree,
        terms,
    };
    let e = fit_frols(&u, &y, &cfg(4, TermCount::Fixed(3)), 0..100).unwrap_err();
    assert_eq!(
        e.to_string(),
        "degree must be a whole number in 1..=3, got '4'"
    );
    let e = fit_frols(&u, &y, &cfg(1, TermCount::Fixed(0)), 0..100).unwrap_err();
    assert_eq!(
        e.to_string(),
        "terms must be a whole number in 1..=100, got '0'"
    );
    let wide = FrolsConfig {
        lags: Lags::new(30, 30, 1),
        ..cfg(3, TermCount::Fixed(3))
    };
    let e = fit_frols(&u, &y, &wide, 0..100).unwrap_err();
    assert!(
        e.to_string().contains("candidate terms, at most 5000"),
        "{e}"
    );
}
