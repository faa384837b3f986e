//! The centres of the RBF network's Gaussian layer: seeded k-means++ with
//! Lloyd iterations, or forward orthogonal least squares (OLS) over the
//! candidate rows; and the automatic width from the centres' spacing.
//! Everything is in the normalised regressor space of `narx`.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::engine::ident::narx::Regressors;

/// Largest number of OLS candidates.
const MAX_CANDIDATES: usize = 500;

pub(super) fn dist2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// Seeded k-means++ initialisation, then Lloyd iterations (at most 100, or
/// until no assignment changes). Returns row-major `k × width` centres.
pub(super) fn kmeans(reg: &Regressors, k: usize, seed: u64) -> Vec<f64> {
    let n = reg.rows();
    let w = reg.width;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut c = Vec::with_capacity(k * w);
    let first = rng.random_range(0..n);
    c.extend_from_slice(reg.row(first));
    let mut d2: Vec<f64> = (0..n).map(|r| dist2(reg.row(r), &c[..w])).collect();
    for _ in 1..k {
        let total: f64 = d2.iter().sum();
        let pick = if total > 0.0 {
            let mut target = rng.random::<f64>() * total;
            let mut chosen = n - 1;
            for (r, &d) in d2.iter().enumerate() {
                if target < d {
                    chosen = r;
                    break;
                }
                target -= d;
            }
            chosen
        } else {
            rng.random_range(0..n)
        };
        let start = c.len();
        c.extend_from_slice(reg.row(pick));
        for (r, d) in d2.iter_mut().enumerate() {
            *d = d.min(dist2(reg.row(r), &c[start..start + w]));
        }
    }
    let mut assign = vec![usize::MAX; n];
    let mut sums = vec![0.0; k * w];
    let mut counts = vec![0usize; k];
    for _ in 0..100 {
        let mut changed = false;
        for (r, a) in assign.iter_mut().enumerate() {
            let x = reg.row(r);
            let (best, _) = c
                .chunks_exact(w)
                .enumerate()
                .map(|(j, cj)| (j, dist2(x, cj)))
                .fold(
                    (0, f64::INFINITY),
                    |acc, v| if v.1 < acc.1 { v } else { acc },
                );
            if *a != best {
                *a = best;
                changed = true;
            }
        }
        if !changed {
            break;
        }
        sums.fill(0.0);
        counts.fill(0);
        for (r, &a) in assign.iter().enumerate() {
            counts[a] += 1;
            for (s, x) in sums[a * w..(a + 1) * w].iter_mut().zip(reg.row(r)) {
                *s += x;
            }
        }
        for j in 0..k {
            if counts[j] > 0 {
                for d in 0..w {
                    c[j * w + d] = sums[j * w + d] / counts[j] as f64;
                }
            } else {
                // Empty cluster: move it to the row farthest from its centre.
                let far = (0..n)
                    .map(|r| (r, dist2(reg.row(r), &c[assign[r] * w..(assign[r] + 1) * w])))
                    .fold((0, -1.0), |acc, v| if v.1 > acc.1 { v } else { acc })
                    .0;
                let row = reg.row(far).to_vec();
                c[j * w..(j + 1) * w].copy_from_slice(&row);
            }
        }
    }
    c
}

/// Auto width = this × the mean nearest-centre distance. Wide, strongly
/// overlapping Gaussians suit the smooth maps of arm data: on the NARX test
/// system (y = 0.5y₋₁ + u₋₁ - 0.3u₋₁², 20 centres, ny = nu = 2) the free-run
/// test fit rises from 81 % (factor 1) through 95 % (2) to 97 % (3), with
/// k-means centres; beyond 3 the gain is small and the fit ill conditioned.
pub(super) const AUTO_WIDTH_FACTOR: f64 = 3.0;

/// [`AUTO_WIDTH_FACTOR`] × the mean distance from each centre to its nearest
/// other centre (the auto width).
pub(super) fn auto_width(c: &[f64], w: usize) -> f64 {
    let m = c.len() / w;
    if m < 2 {
        return 1.0;
    }
    let mut total = 0.0;
    for i in 0..m {
        let ci = &c[i * w..(i + 1) * w];
        let near = (0..m)
            .filter(|&j| j != i)
            .map(|j| dist2(ci, &c[j * w..(j + 1) * w]))
            .fold(f64::INFINITY, f64::min);
        total += near.sqrt();
    }
    let s = AUTO_WIDTH_FACTOR * total / m as f64;
    if s.is_finite() && s > 1e-9 { s } else { 1.0 }
}

/// Forward OLS: picks `m` centres among the candidate rows `rows`, every
/// candidate first orthogonalised against the constant and (with `linear`)
/// the regressor's own columns, so the centres model what the linear part
/// leaves.
pub(super) fn ols_select(
    reg: &Regressors,
    rows: usize,
    m: usize,
    width: f64,
    linear: bool,
) -> Vec<f64> {
    let n = rows;
    let w = reg.width;
    let n_cand = n.min(MAX_CANDIDATES).max(m);
    let cand: Vec<usize> = (0..n_cand).map(|i| i * n / n_cand).collect();
    let k = -0.5 / (width * width);
    // Column-major candidate responses: col i = φ_{cand i}(x_t), t = 0..n.
    let mut cols = vec![0.0; n * n_cand];
    for (i, &ci) in cand.iter().enumerate() {
        let c = reg.row(ci);
        for t in 0..n {
            cols[i * n + t] = crate::engine::core::maths::exp(k * dist2(reg.row(t), c));
        }
    }
    // The bias is always in the model: orthogonalise against the constant first.
    let y = &reg.target[..n];
    let ymean = y.iter().sum::<f64>() / n as f64;
    let yy: f64 = y
        .iter()
        .map(|v| (v - ymean) * (v - ymean))
        .sum::<f64>()
        .max(1e-300);
    for i in 0..n_cand {
        let col = &mut cols[i * n..(i + 1) * n];
        let mean = col.iter().sum::<f64>() / n as f64;
        for v in col.iter_mut() {
            *v -= mean;
        }
    }
    let mut wk = vec![0.0; n];
    if linear {
        // Orthonormal basis of the (centred) regressor columns, by modified
        // Gram–Schmidt; every candidate loses its part in their span.
        let mut basis: Vec<Vec<f64>> = Vec::with_capacity(w);
        for j in 0..w {
            for (t, v) in wk.iter_mut().enumerate() {
                *v = reg.row(t)[j];
            }
            let mean = wk.iter().sum::<f64>() / n as f64;
            wk.iter_mut().for_each(|v| *v -= mean);
            for q in &basis {
                let d: f64 = wk.iter().zip(q).map(|(a, b)| a * b).sum();
                wk.iter_mut().zip(q).for_each(|(v, qi)| *v -= d * qi);
            }
            let norm = wk.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm > 1e-9 * (n as f64).sqrt() {
                basis.push(wk.iter().map(|v| v / norm).collect());
            }
        }
        for i in 0..n_cand {
            let col = &mut cols[i * n..(i + 1) * n];
            for q in &basis {
                let d: f64 = col.iter().zip(q).map(|(a, b)| a * b).sum();
                col.iter_mut().zip(q).for_each(|(v, qi)| *v -= d * qi);
            }
        }
    }
    let mut used = vec![false; n_cand];
    let mut chosen = Vec::with_capacity(m);
    for _ in 0..m {
        let mut best = None;
        let mut best_err = -1.0;
        for i in 0..n_cand {
            if used[i] {
                continue;
            }
            let col = &cols[i * n..(i + 1) * n];
            let ww: f64 = col.iter().map(|v| v * v).sum();
            if ww < 1e-10 {
                continue;
            }
            let wy: f64 = col.iter().zip(y).map(|(a, b)| a * b).sum();
            let err = wy * wy / (ww * yy);
            if err > best_err {
                best_err = err;
                best = Some(i);
            }
        }
        let Some(b) = best else { break };
        used[b] = true;
        chosen.push(cand[b]);
        wk.copy_from_slice(&cols[b * n..(b + 1) * n]);
        let kk: f64 = wk.iter().map(|v| v * v).sum();
        for i in 0..n_cand {
            if used[i] {
                continue;
            }
            let col = &mut cols[i * n..(i + 1) * n];
            let dot: f64 = col.iter().zip(&wk).map(|(a, b)| a * b).sum();
            let f = dot / kk;
            for (v, q) in col.iter_mut().zip(&wk) {
                *v -= f * q;
            }
        }
    }
    let mut c = Vec::with_capacity(chosen.len() * w);
    for r in chosen {
        c.extend_from_slice(reg.row(r));
    }
    c
}
