//! Stable-by-construction coding of the ARX output polynomial by its poles
//! (Kristinsson & Dumont, 1992: the GA searches pole positions, not
//! coefficients).
//!
//! Order k has `⌊k/2⌋` pole pairs and, when k is odd, one real pole. Genes:
//!
//! ```text
//! pair i:   s_i ∈ [0, S],  w_i ∈ [-W, π + W]   r_i = 1 - 10^(-s_i)
//!           w ∈ [0, π]:   complex pair  r e^(±jw)
//!           w < 0:        real pair     r,  r (1 - 2|w|/W)
//!           w > π:        real pair    -r, -r (1 - 2(w-π)/W)
//! real:     v ∈ [-S, S]                       p = sign(v) (1 - 10^(-|v|))
//! ```
//!
//! with `W = π/2`: the pair moves continuously from a complex pair through
//! the double real pole at `±r` (w = 0 or π) to two distinct real poles, so
//! an integrator-like pole beside another real pole (a hub angle) is as
//! reachable as a resonance.
//!
//! so every pole lies strictly inside the unit circle (`|p| ≤ 1 - 10^(-S)`)
//! whatever the bits, and the radius is resolved on a log scale towards 1,
//! where lightly damped modes live (a mode of damping ζ at ωT has
//! `1 - r ≈ ζωT`). `S` is [`MAX_LOG_RADIUS`] = 8 (`|p| ≤ 1 - 10⁻⁸`).
//! The arm's rigid body and lightly damped modes sit on or next to the
//! circle, and least squares puts them a hair out (1.000005); with the
//! former cap 0.9999 (S = 4) a pole decays by e^-0.05 over a 500-sample
//! free run, and the GA of order 10 and up came out 8–640× worse than LS
//! on the default data (tests/integration/ga_models.rs). The stability is
//! checked after rounding (the objective refuses a candidate whose
//! coefficient polynomial fails the Schur–Cohn test), so the margin left
//! to f64 rounding costs nothing.
//!
//! The polynomial `A(q) = Π (1 - 2 r cos θ q⁻¹ + r² q⁻²) · (1 - p q⁻¹)`
//! gives the ARX coefficients in this crate's `+` convention:
//! `a_j = -[q⁻ʲ] A(q)` (so `ŷ(t) = Σ a_j y(t-j) + …`).
//!
//! `libm` is used for the powers and cosines so that the page (wasm) and the
//! CLI decode identical bits to identical poles.

use std::f64::consts::PI;

/// `S`: the largest gene `s`, i.e. `|p| ≤ 1 - 10^(-S)`.
pub const MAX_LOG_RADIUS: f64 = 8.0;

/// `W`: the angle gene's extension beyond [0, π] that codes real pairs.
pub const REAL_PAIR_SPAN: f64 = PI / 2.0;

/// Genes of order `k`: `2·⌊k/2⌋ + k mod 2 = k`.
pub fn genes(order: usize) -> usize {
    order
}

/// Search bounds of every gene of order `k`.
pub fn bounds(order: usize) -> Vec<(f64, f64)> {
    let mut b = Vec::with_capacity(order);
    for _ in 0..order / 2 {
        b.push((0.0, MAX_LOG_RADIUS));
        b.push((-REAL_PAIR_SPAN, PI + REAL_PAIR_SPAN));
    }
    if order % 2 == 1 {
        b.push((-MAX_LOG_RADIUS, MAX_LOG_RADIUS));
    }
    b
}

/// `r = 1 - 10^(-s)`.
pub fn radius(s: f64) -> f64 {
    1.0 - crate::engine::core::maths::pow(10.0, -s)
}

/// `s = -log10(1 - r)` for `0 ≤ r < 1` (the inverse of [`radius`]).
pub fn log_radius(r: f64) -> f64 {
    -crate::engine::core::maths::log10(1.0 - r)
}

/// Writes the ARX `a` (`+` convention, `a.len() == k`) of pole genes `g`.
/// `work` is scratch of length `k + 1`.
pub fn to_arx(g: &[f64], a: &mut [f64], work: &mut [f64]) {
    let k = a.len();
    debug_assert!(g.len() == k && work.len() == k + 1);
    // work = coefficients of A(q) in powers of q⁻¹, work[0] = 1.
    work.fill(0.0);
    work[0] = 1.0;
    let mut deg = 0;
    for pair in g[..2 * (k / 2)].chunks_exact(2) {
        let (c1, c2) = section(pair[0], pair[1]);
        for j in (1..=deg + 2).rev() {
            let mut v = work[j] + c1 * work[j - 1];
            if j >= 2 {
                v += c2 * work[j - 2];
            }
            work[j] = v;
        }
        deg += 2;
    }
    if k % 2 == 1 {
        let v = g[k - 1];
        let p = radius(v.abs()).copysign(v);
        for j in (1..=deg + 1).rev() {
            work[j] -= p * work[j - 1];
        }
    }
    for (aj, w) in a.iter_mut().zip(&work[1..]) {
        *aj = -w;
    }
}

/// The two real poles of a pair gene `w` outside [0, π] at radius `r`.
fn real_pair(r: f64, w: f64) -> (f64, f64) {
    if w < 0.0 {
        (r, r * (1.0 - 2.0 * (-w) / REAL_PAIR_SPAN))
    } else {
        (-r, -r * (1.0 - 2.0 * (w - PI) / REAL_PAIR_SPAN))
    }
}

/// `(c1, c2)` of the section `1 + c1 q⁻¹ + c2 q⁻²` of pair genes `(s, w)`.
fn section(s: f64, w: f64) -> (f64, f64) {
    let r = radius(s);
    if (0.0..=PI).contains(&w) {
        (-2.0 * r * crate::engine::core::maths::cos(w), r * r)
    } else {
        let (p1, p2) = real_pair(r, w);
        (-(p1 + p2), p1 * p2)
    }
}

/// The poles of genes `g` as `(re, im)` (per pair the one with `im ≥ 0`
/// and its conjugate, or two real poles; then the real pole).
pub fn poles(g: &[f64]) -> Vec<(f64, f64)> {
    let k = g.len();
    let mut out = Vec::with_capacity(k);
    for pair in g[..2 * (k / 2)].chunks_exact(2) {
        let r = radius(pair[0]);
        if (0.0..=PI).contains(&pair[1]) {
            let (s, c) = (
                crate::engine::core::maths::sin(pair[1]),
                crate::engine::core::maths::cos(pair[1]),
            );
            out.push((r * c, r * s));
            out.push((r * c, -r * s));
        } else {
            let (p1, p2) = real_pair(r, pair[1]);
            out.push((p1, 0.0));
            out.push((p2, 0.0));
        }
    }
    if k % 2 == 1 {
        let v = g[k - 1];
        out.push((radius(v.abs()).copysign(v), 0.0));
    }
    out
}

/// Genes (inside [`bounds`]) for `k` given poles `(re, im)` (conjugates in
/// pairs, as [`roots`](crate::engine::core::poly::roots) returns them): unstable poles are reflected into the
/// unit circle (`p → 1/p̄`) and radii capped at `1 - 10^(-S)`. Complex poles
/// fill pairs, then real poles in pairs (largest |p| first), the one left
/// over (odd k) goes to the real gene. `None` if the poles do not fit
/// (more complex pairs than `⌊k/2⌋`, or non-finite).
pub fn genes_of(p: &[(f64, f64)]) -> Option<Vec<f64>> {
    let k = p.len();
    let rmax = radius(MAX_LOG_RADIUS);
    let clamp = |re: f64, im: f64| {
        let r = (re * re + im * im).sqrt();
        let target = if r > 1.0 { 1.0 / r } else { r }.min(rmax);
        if r > 0.0 {
            (re * target / r, im * target / r)
        } else {
            (0.0, 0.0)
        }
    };
    if p.iter().any(|(re, im)| !(re.is_finite() && im.is_finite())) {
        return None;
    }
    let mut complex: Vec<(f64, f64)> = Vec::new();
    let mut real: Vec<f64> = Vec::new();
    for &(re, im) in p {
        let (re, im) = clamp(re, im);
        if im > 1e-9 {
            complex.push((re, im));
        } else if im >= -1e-9 {
            real.push(re);
        }
    }
    // Conjugates with im < 0 are dropped; the reals are what is left.
    if 2 * complex.len() + real.len() != k || complex.len() > k / 2 {
        return None;
    }
    let real =
        crate::engine::core::stable_sort::sorted_by(&real, |a, b| b.abs().total_cmp(&a.abs()));
    let mut g = Vec::with_capacity(k);
    for (re, im) in complex {
        let r = (re * re + im * im).sqrt();
        g.push(log_radius(r).clamp(0.0, MAX_LOG_RADIUS));
        g.push(crate::engine::core::maths::atan2(im, re).clamp(0.0, PI));
    }
    let mut it = real.chunks_exact(2);
    for pair in &mut it {
        let (p1, p2) = (pair[0], pair[1]);
        let r = p1.abs();
        g.push(log_radius(r).clamp(0.0, MAX_LOG_RADIUS));
        let frac = if r > 0.0 { p2 / p1 } else { 1.0 };
        // p2 = ±r (1 - 2 d / W), d the distance beyond [0, π].
        let d = 0.5 * REAL_PAIR_SPAN * (1.0 - frac);
        g.push(if p1 >= 0.0 { -d } else { PI + d });
    }
    if let [v] = it.remainder() {
        g.push((log_radius(v.abs()).clamp(0.0, MAX_LOG_RADIUS)).copysign(*v));
    }
    Some(g)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_pair_gives_the_second_order_polynomial() {
        // r = 0.9 (s = 1), θ = π/3: A = 1 - 2·0.9·0.5 q⁻¹ + 0.81 q⁻².
        let mut a = [0.0; 2];
        let mut w = [0.0; 3];
        to_arx(&[1.0, PI / 3.0], &mut a, &mut w);
        assert!(
            (a[0] - 0.9).abs() < 1e-12 && (a[1] + 0.81).abs() < 1e-12,
            "{a:?}"
        );
    }

    #[test]
    fn odd_order_adds_the_real_pole() {
        // Pair r = 0.99 at θ = π/2 (A₂ = 1 + 0.9801 q⁻²), real pole -0.9.
        let mut a = [0.0; 3];
        let mut w = [0.0; 4];
        to_arx(&[2.0, PI / 2.0, -1.0], &mut a, &mut w);
        // (1 + 0.9801 q⁻²)(1 + 0.9 q⁻¹) = 1 + 0.9 q⁻¹ + 0.9801 q⁻² + 0.88209 q⁻³.
        let want = [-0.9, -0.9801, -0.88209];
        for (x, y) in a.iter().zip(&want) {
            assert!((x - y).abs() < 1e-12, "{a:?}");
        }
        assert!((log_radius(0.99) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn real_pairs_and_genes_round_trip() {
        // Order 5: a complex pair, two real poles (0.99, -0.3) and 0.2.
        let want = [
            (0.6, 0.7),
            (0.6, -0.7),
            (0.99, 0.0),
            (-0.3, 0.0),
            (0.2, 0.0),
        ];
        let g = genes_of(&want).expect("fits");
        for (x, (lo, hi)) in g.iter().zip(bounds(5)) {
            assert!(*x >= lo && *x <= hi, "{g:?}");
        }
        let mut back = poles(&g);
        let mut w = want.to_vec();
        let key = |p: &(f64, f64)| (p.0 * 1e6).round() as i64 * 10 + (p.1 > 0.0) as i64;
        back.sort_by_key(key);
        w.sort_by_key(key);
        for (a, b) in back.iter().zip(&w) {
            assert!(
                (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9,
                "{back:?}"
            );
        }
        // An unstable pole is reflected: 2 → 0.5.
        let g = genes_of(&[(2.0, 0.0)]).unwrap();
        assert!((radius(g[0]) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn every_gene_inside_the_bounds_is_a_stable_pole() {
        for (lo, hi) in bounds(5) {
            for v in [lo, hi, 0.5 * (lo + hi)] {
                assert!(radius(v.abs()) < 1.0);
            }
        }
        assert_eq!(bounds(4).len(), genes(4));
        assert_eq!(bounds(5).len(), 5);
    }
}
