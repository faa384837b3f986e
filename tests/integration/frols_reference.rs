//! FROLS against SysIdentPy (0.9.0), the reference implementation of
//! Billings' forward regression: on the known polynomial system of
//! `tests/data/frols_reference.py` (SysIdentPy's documentation example,
//! `y(k) = 0.2 y(k-1) + 0.1 y(k-1)u(k-1) + 0.9 u(k-2) + e(k)`), the same six
//! terms in the same order, each ERR and parameter to 1e-6, and the number
//! of terms AIC chooses. The data and the values were generated once by that
//! script (its header says how to run it again); this test only reads them.

use flexarm::engine::ident::{Criterion, FrolsConfig, PolyModel, TermCount, fit_frols};
use flexarm::engine::model::Lags;

const DATA: &str = include_str!("../data/frols_reference.csv");
const VALUES: &str = include_str!("../data/frols_reference.txt");

/// The lines of a reference file that are not comments.
fn lines(text: &str) -> impl Iterator<Item = &str> {
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
}

fn data() -> (Vec<f64>, Vec<f64>) {
    let (mut u, mut y) = (Vec::new(), Vec::new());
    for line in lines(DATA).skip(1) {
        let (a, b) = line.split_once(',').expect("u,y");
        u.push(a.parse().expect("u"));
        y.push(b.parse().expect("y"));
    }
    (u, y)
}

/// SysIdentPy's terms (name, parameter, ERR) and its AIC's number of terms.
fn reference() -> (Vec<(String, f64, f64)>, usize) {
    let all: Vec<&str> = lines(VALUES).collect();
    let (aic, terms) = all.split_last().expect("values");
    let terms = terms
        .iter()
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[0].to_string(),
                f[1].parse().unwrap(),
                f[2].parse().unwrap(),
            )
        })
        .collect();
    (terms, aic.parse().unwrap())
}

fn fit(terms: TermCount) -> PolyModel {
    let (u, y) = data();
    let cfg = FrolsConfig {
        // SysIdentPy's ylag = xlag = 2: y(k-1), y(k-2), u(k-1), u(k-2).
        lags: Lags::new(2, 2, 1),
        degree: 2,
        terms,
    };
    fit_frols(&u, &y, &cfg, 0..u.len()).unwrap()
}

#[test]
fn frols_chooses_sysidentpys_terms_with_its_err_and_parameters() {
    let (want, aic_terms) = reference();
    assert_eq!(want.len(), 6);
    assert_eq!(data().0.len(), 1000);
    let m = fit(TermCount::Fixed(6));
    let got: Vec<String> = (0..m.terms.len()).map(|i| m.term_name(i)).collect();
    let names: Vec<&str> = want.iter().map(|w| w.0.as_str()).collect();
    assert_eq!(got, names, "{}", m.equation());
    for (i, (name, theta, err)) in want.iter().enumerate() {
        assert!(
            (m.err[i] - err).abs() < 1e-6,
            "{name}: ERR {} vs SysIdentPy {err}",
            m.err[i]
        );
        assert!(
            (m.theta[i] - theta).abs() < 1e-6,
            "{name}: parameter {} vs SysIdentPy {theta}",
            m.theta[i]
        );
    }
    let m = fit(TermCount::Criterion {
        criterion: Criterion::Aic,
        max: 6,
    });
    assert_eq!(m.terms.len(), aic_terms, "AIC curve {:?}", m.curve);
}
