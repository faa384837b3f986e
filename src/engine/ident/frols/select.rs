//! FROLS itself (module docs of [`super`]): the candidate monomials, the
//! forward selection by error reduction ratio over modified Gram–Schmidt
//! columns, the number of terms by a criterion, and the least-squares
//! parameters of the chosen terms.

use std::ops::Range;

use serde::{Deserialize, Serialize};

use super::{Criterion, MAX_CANDIDATES, MAX_DEGREE, MAX_TERMS, PolyModel};
use crate::engine::core::lsq;
use crate::engine::core::settings::OutOfRange;
use crate::engine::ident::input::{IdentError, IdentInput};
use crate::engine::model::Lags;

/// How many terms: given, or by a criterion over `1..=max` terms.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum TermCount {
    /// Exactly this many (fewer if the candidates run out of independent ones).
    Fixed(usize),
    /// The `n ≤ max` that minimises the criterion.
    Criterion { criterion: Criterion, max: usize },
}

/// A FROLS fit's settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrolsConfig {
    /// Lags of the candidates' lagged values.
    pub lags: Lags,
    /// Polynomial degree ℓ, 1..=3.
    pub degree: usize,
    /// The number of terms.
    pub terms: TermCount,
}

/// Every monomial of degree `0..=degree` in `width` lagged values, as
/// ascending factor lists, by degree then lexicographically: `[]`, `[0]`,
/// `[1]`, …, `[0, 0]`, `[0, 1]`, ….
pub fn candidates(width: usize, degree: usize) -> Vec<Vec<usize>> {
    let mut out = vec![Vec::new()];
    let mut level: Vec<Vec<usize>> = vec![Vec::new()];
    for _ in 0..degree {
        let mut next = Vec::new();
        for t in &level {
            let from = t.last().copied().unwrap_or(0);
            for f in from..width {
                let mut m = t.clone();
                m.push(f);
                next.push(m);
            }
        }
        out.extend(next.iter().cloned());
        level = next;
    }
    out
}

/// The number of candidates, `C(width + degree, degree)`, without building them.
fn candidate_count(width: usize, degree: usize) -> f64 {
    (1..=degree).fold(1.0, |acc, k| acc * (width + k) as f64 / k as f64)
}

/// One FROLS step's choice: the candidate's index and its ERR.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Choice {
    pub index: usize,
    pub err: f64,
}

/// Forward selection of up to `steps` columns of the column-major
/// `rows × cols` matrix `p` (destroyed: it ends orthogonalised) against the
/// target `y`: at each step the remaining column of largest ERR, then every
/// remaining column made orthogonal to it. A column whose orthogonal part
/// is below `1e-10` of its own norm is dependent on the chosen ones and is
/// never chosen; the selection stops early when no independent column is
/// left, or when the target is zero.
pub fn select(p: &mut [f64], rows: usize, cols: usize, y: &[f64], steps: usize) -> Vec<Choice> {
    assert!(p.len() == rows * cols && y.len() == rows, "frols shapes");
    let yy: f64 = y.iter().map(|v| v * v).sum();
    let norms: Vec<f64> = (0..cols)
        .map(|j| p[j * rows..(j + 1) * rows].iter().map(|v| v * v).sum())
        .collect();
    let mut taken = vec![false; cols];
    let mut out = Vec::new();
    if yy == 0.0 {
        return out;
    }
    for _ in 0..steps.min(cols) {
        let mut best: Option<Choice> = None;
        for j in (0..cols).filter(|&j| !taken[j]) {
            let col = &p[j * rows..(j + 1) * rows];
            let ww: f64 = col.iter().map(|v| v * v).sum();
            if norms[j] == 0.0 || ww <= 1e-20 * norms[j] {
                continue;
            }
            let wy: f64 = col.iter().zip(y).map(|(a, b)| a * b).sum();
            let err = wy * wy / (ww * yy);
            // Ties go to the earlier (lower-degree) candidate.
            if best.is_none_or(|b| err > b.err) {
                best = Some(Choice { index: j, err });
            }
        }
        let Some(choice) = best else { break };
        taken[choice.index] = true;
        out.push(choice);
        let w: Vec<f64> = p[choice.index * rows..(choice.index + 1) * rows].to_vec();
        let ww: f64 = w.iter().map(|v| v * v).sum();
        for j in (0..cols).filter(|&j| !taken[j]) {
            let col = &mut p[j * rows..(j + 1) * rows];
            let a = col.iter().zip(&w).map(|(c, v)| c * v).sum::<f64>() / ww;
            for (c, v) in col.iter_mut().zip(&w) {
                *c -= a * v;
            }
        }
    }
    out
}

/// The polynomial NARX model FROLS chooses on the estimation rows `range`
/// of `u → y` (module docs of [`super`]).
///
/// # Errors
/// [`IdentError`]: the checks of [`IdentInput::new`], a degree outside
/// 1..=3, more than [`MAX_CANDIDATES`] candidates, a number of terms outside
/// 1..=[`MAX_TERMS`], fewer rows than terms, or no term that explains
/// anything.
pub fn fit_frols(
    u: &[f64],
    y: &[f64],
    cfg: &FrolsConfig,
    range: Range<usize>,
) -> Result<PolyModel, IdentError> {
    let lags = cfg.lags;
    let input = IdentInput::new(u, y, range.clone(), lags)?;
    OutOfRange::new("degree", "", cfg.degree as f64, 1.0, MAX_DEGREE as f64)
        .whole()
        .check()?;
    let width = lags.ny + lags.nu;
    let count = candidate_count(width, cfg.degree);
    if count > MAX_CANDIDATES as f64 {
        return Err(IdentError::Inconsistent {
            what: format!(
                "degree {} over ny + nu = {width} lagged values gives {count:.0} candidate terms, at most {MAX_CANDIDATES}: lower the degree or the lags",
                cfg.degree
            ),
        });
    }
    let (steps, criterion) = match cfg.terms {
        TermCount::Fixed(n) => {
            OutOfRange::new("terms", "", n as f64, 1.0, MAX_TERMS as f64)
                .whole()
                .check()?;
            (n, None)
        }
        TermCount::Criterion { criterion, max } => {
            OutOfRange::new("max terms", "", max as f64, 1.0, MAX_TERMS as f64)
                .whole()
                .check()?;
            (max, Some(criterion))
        }
    };
    let rows = input.require_rows(steps + 1)?;
    let first = input.first();
    let terms = candidates(width, cfg.degree);
    let cols = terms.len();

    // The candidates' columns over the estimation rows, column-major.
    let mut p = vec![0.0; rows * cols];
    let mut target = vec![0.0; rows];
    let (mut y_past, mut u_past) = (vec![0.0; lags.ny], vec![0.0; lags.nu]);
    let mut x = vec![0.0; width];
    for (r, t) in (first..range.end).enumerate() {
        lags.gather(y, u, t, &mut y_past, &mut u_past);
        x[..lags.ny].copy_from_slice(&y_past);
        x[lags.ny..].copy_from_slice(&u_past);
        target[r] = y[t];
        for (j, term) in terms.iter().enumerate() {
            p[j * rows + r] = term.iter().map(|&f| x[f]).product();
        }
    }
    let original = p.clone();
    let chosen = select(&mut p, rows, cols, &target, steps);
    if chosen.is_empty() {
        return Err(IdentError::Inconsistent {
            what: "no candidate term explains any of the output (all zero or dependent)".into(),
        });
    }

    // The number of terms by the criterion, from the ERRs: the residual of
    // the first n orthogonal terms is (1 − Σ ERR)·yᵀy exactly.
    let yy: f64 = target.iter().map(|v| v * v).sum();
    let mut curve = Vec::new();
    let mut keep = chosen.len();
    if let Some(c) = criterion {
        let mut explained = 0.0;
        for (n, ch) in chosen.iter().enumerate() {
            explained += ch.err;
            let var = ((1.0 - explained) * yy / rows as f64).max(f64::MIN_POSITIVE);
            curve.push(c.value(var, n + 1, rows));
        }
        keep = 1 + (0..curve.len()).fold(0, |b, i| if curve[i] < curve[b] { i } else { b });
    }
    let chosen = &chosen[..keep];

    // The parameters: least squares on the chosen terms' own columns.
    let n = chosen.len();
    let mut a = vec![0.0; rows * n];
    for (k, ch) in chosen.iter().enumerate() {
        a[k * rows..(k + 1) * rows]
            .copy_from_slice(&original[ch.index * rows..(ch.index + 1) * rows]);
    }
    let (mut tau, mut b, mut theta) = (vec![0.0; n], target.clone(), vec![0.0; n]);
    lsq::least_squares(&mut a, rows, n, &mut tau, &mut b, &mut theta);
    Ok(PolyModel {
        lags,
        degree: cfg.degree,
        terms: chosen.iter().map(|c| terms[c.index].clone()).collect(),
        theta,
        err: chosen.iter().map(|c| c.err).collect(),
        criterion,
        curve,
    })
}
