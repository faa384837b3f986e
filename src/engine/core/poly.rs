//! Polynomial roots and the Schur–Cohn stability test, shared by the ARX
//! pole coding (`ident::arx::poles`), the ARX model's poles and stability
//! margin (`ident::arx`), and the NN trainer's check of a linearised
//! candidate (`ident::train::fit`): one recursion for all of them.
//!
//! Convention: `A(z) = 1 - a_1 z⁻¹ - … - a_k z⁻ᵏ` (this crate's `+` ARX
//! convention, `ŷ(t) = Σ a_j y(t-j) + …`), whose roots are those of
//! `zᵏ - a_1 zᵏ⁻¹ - … - a_k`. Only `+ − × ÷` and square roots: the same bits
//! natively and in the browser.

/// The Schur–Cohn (step-down) test of `A(z) = 1 - a_1 z⁻¹ - … - a_k z⁻ᵏ`
/// with `z` scaled by `rho` (coefficients `a_j / ρʲ`): true iff every root
/// of A lies strictly inside the circle `|z| < ρ`. O(k²), no roots needed;
/// `c` is scratch of length `k + 1`, `prev` of length `k + 1`.
pub fn schur_cohn_inside(a: &[f64], rho: f64, c: &mut [f64], prev: &mut [f64]) -> bool {
    let k = a.len();
    c[0] = 1.0;
    let mut scale = 1.0;
    for j in 0..k {
        scale /= rho;
        c[j + 1] = -a[j] * scale;
    }
    for m in (1..=k).rev() {
        let r = c[m];
        if r.is_nan() || r.abs() >= 1.0 {
            return false;
        }
        prev[..=m].copy_from_slice(&c[..=m]);
        let d = 1.0 - r * r;
        for i in 0..m {
            c[i] = (prev[i] - r * prev[m - i]) / d;
        }
    }
    true
}

/// `max |p|` over the roots of `zᵏ - a_1 zᵏ⁻¹ - … - a_k`, as the smallest
/// `ρ` for which [`schur_cohn_inside`] holds (bisection, 64 halvings): so
/// `max_pole_modulus(a) < 1` exactly when the f64 coefficients pass the
/// Schur–Cohn test, the same test the GA's objective applies.
pub fn max_pole_modulus(a: &[f64]) -> f64 {
    let k = a.len();
    if k == 0 {
        return 0.0;
    }
    if a.iter().any(|v| !v.is_finite()) {
        return f64::NAN;
    }
    let mut c = vec![0.0; k + 1];
    let mut prev = vec![0.0; k + 1];
    // Search below 1 when the coefficients pass at ρ = 1 (so the answer is
    // below 1 exactly then), else up to Cauchy's bound 1 + max |a_j|.
    let (mut lo, mut hi) = if schur_cohn_inside(a, 1.0, &mut c, &mut prev) {
        (0.0, 1.0)
    } else {
        (1.0, 1.0 + a.iter().fold(0.0_f64, |m, v| m.max(v.abs())))
    };
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if schur_cohn_inside(a, mid, &mut c, &mut prev) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    // Poles closer to the circle than f64 can resolve pass at ρ = 1 and
    // fail at every ρ below it, so the bisection never leaves hi = 1: the
    // answer is then the largest f64 below 1, keeping "< 1 exactly when the
    // test passes at 1" (a proptest found an order-15 case).
    if hi == 1.0 && lo < 1.0 {
        1.0_f64.next_down()
    } else {
        hi
    }
}

/// Durand–Kerner iterations at most (clustered roots converge linearly).
const MAX_ROOT_ITERATIONS: usize = 500;

/// The roots of the monic polynomial `z^k + c_1 z^(k-1) + … + c_k`
/// (`c = [c_1 … c_k]`) by the Durand–Kerner iteration, as `(re, im)` with
/// conjugates paired (imaginary parts below `1e-10·|z|` set to 0). Only
/// arithmetic and square roots: the same bits on every platform.
pub fn roots(c: &[f64]) -> Vec<(f64, f64)> {
    let k = c.len();
    if k == 0 {
        return Vec::new();
    }
    // Cauchy's bound on the root moduli.
    let bound = 1.0 + c.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let mut z: Vec<(f64, f64)> = Vec::with_capacity(k);
    let (mut wr, mut wi) = (1.0, 0.0);
    // Powers of 0.4 + 0.9i, scaled: distinct starting points.
    for _ in 0..k {
        z.push((wr * bound, wi * bound));
        let (nr, ni) = (wr * 0.4 - wi * 0.9, wr * 0.9 + wi * 0.4);
        let m = (nr * nr + ni * ni).sqrt();
        (wr, wi) = (nr / m, ni / m);
    }
    let eval = |zr: f64, zi: f64| {
        let (mut pr, mut pi) = (1.0, 0.0);
        for &ci in c {
            let (nr, ni) = (pr * zr - pi * zi + ci, pr * zi + pi * zr);
            (pr, pi) = (nr, ni);
        }
        (pr, pi)
    };
    for _ in 0..MAX_ROOT_ITERATIONS {
        let mut change: f64 = 0.0;
        for i in 0..k {
            let (zr, zi) = z[i];
            let (mut nr, mut ni) = eval(zr, zi);
            for (j, &(xr, xi)) in z.iter().enumerate() {
                if j == i {
                    continue;
                }
                let (dr, di) = (zr - xr, zi - xi);
                let d2 = dr * dr + di * di;
                if d2 == 0.0 {
                    continue;
                }
                // (nr + i ni) / (dr + i di)
                (nr, ni) = ((nr * dr + ni * di) / d2, (ni * dr - nr * di) / d2);
            }
            z[i] = (zr - nr, zi - ni);
            change = change.max((nr * nr + ni * ni).sqrt() / (1.0 + (zr * zr + zi * zi).sqrt()));
        }
        if change < 1e-13 {
            break;
        }
    }
    for p in &mut z {
        let m = (p.0 * p.0 + p.1 * p.1).sqrt();
        if p.1.abs() <= 1e-10 * m.max(1e-300) {
            p.1 = 0.0;
        }
    }
    z
}

/// [`schur_cohn_inside`] with its own scratch: true iff every root of
/// `zᵏ - a_1 zᵏ⁻¹ - … - a_k` has modulus below `rho`.
pub fn roots_within(a: &[f64], rho: f64) -> bool {
    let mut c = vec![0.0; a.len() + 1];
    let mut prev = vec![0.0; a.len() + 1];
    schur_cohn_inside(a, rho, &mut c, &mut prev)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_of_a_known_polynomial() {
        // (z - 0.5)(z + 0.9)(z² - 1.2 z + 0.72) = z⁴ - 0.8 z³ - 0.21 z² + 0.828 z - 0.324
        let c = [-0.8, -0.21, 0.828, -0.324];
        let mut r = roots(&c);
        r.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let want = [(-0.9, 0.0), (0.5, 0.0), (0.6, -0.6), (0.6, 0.6)];
        for (a, b) in r.iter().zip(&want) {
            assert!(
                (a.0 - b.0).abs() < 1e-10 && (a.1 - b.1).abs() < 1e-10,
                "{r:?}"
            );
        }
    }

    #[test]
    fn a_pole_one_ulp_inside_the_circle_is_inside() {
        // z − x with x the largest f64 below 1: the test passes at ρ = 1 and
        // fails at every f64 ρ below it, so only next_down(1) = x is right.
        let x = 1.0_f64.next_down();
        assert_eq!(max_pole_modulus(&[x]), x);
        assert!(max_pole_modulus(&[1.0]) >= 1.0);
    }

    #[test]
    fn max_pole_modulus_by_bisection_matches_known_poles() {
        // Poles 0.5, -0.9, 0.6 ± 0.6i: max |p| = 0.9.
        let a = [0.8, 0.21, -0.828, 0.324];
        assert!((max_pole_modulus(&a) - 0.9).abs() < 1e-12);
        // Unstable: a single pole at 1.25.
        assert!((max_pole_modulus(&[1.25]) - 1.25).abs() < 1e-12);
        assert_eq!(max_pole_modulus(&[]), 0.0);
    }

    #[test]
    fn schur_cohn_counts_roots_inside_the_radius() {
        // z² − 1.5z + 0.56 = (z − 0.7)(z − 0.8).
        assert!(roots_within(&[1.5, -0.56], 1.0));
        assert!(!roots_within(&[1.5, -0.56], 0.75));
        // z² − 2r cos θ z + r²: a complex pair of modulus r = 1.01.
        let (r, th) = (1.01_f64, 0.3_f64);
        let a = [2.0 * r * th.cos(), -r * r];
        assert!(!roots_within(&a, 1.0));
        assert!(!roots_within(&a, 1.002));
        assert!(roots_within(&a, 1.02));
        // An integrator z − 1 is inside any radius above 1.
        assert!(roots_within(&[1.0], 1.002));
        assert!(!roots_within(&[1.0], 0.999));
    }
}
