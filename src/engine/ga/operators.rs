//! The genetic operators of the Sheffield toolbox, re-implemented from their
//! published descriptions: `ranking`, `sus`, `xovsp`, `mut`, `reins`.
//!
//! Chromosome matrices are row-major `rows × len` byte arrays of 0/1 bits.
//! Objective values are minimised; non-finite values must be mapped to a
//! large finite number by the caller (the engine does).
//!
//! Linear ranking (N individuals, Pos = 0 for the worst, N-1 for the best):
//!
//! ```text
//! F(Pos) = 2 - SP + 2 (SP - 1) · Pos / (N - 1),      SP ∈ [1, 2]
//! ```
//!
//! so Σ F = N, the best gets SP and the worst 2 - SP. Individuals with equal
//! objective values share the mean of their ranks' fitness (as the toolbox).
//!
//! Stochastic universal sampling (Baker 1987): `Nsel` equally spaced pointers
//! `(r + j)·ΣF/Nsel`, `r ~ U[0, 1)`, on the cumulative fitness; individual i
//! is chosen `⌊e_i⌋` or `⌈e_i⌉` times, `e_i = Nsel·F_i/ΣF`. The selection is
//! then shuffled, because crossover pairs consecutive rows.

use rand::RngExt;

use crate::engine::core::stable_sort::sort_indices;

/// Linear-ranking fitness of `objv` (minimised) into `fitness`; `order` is
/// scratch of the same length (left holding the indices worst first).
///
/// # Panics
/// If the slices differ in length or are shorter than 2.
pub fn ranking(objv: &[f64], sp: f64, fitness: &mut [f64], order: &mut [usize]) {
    let n = objv.len();
    assert!(n >= 2 && fitness.len() == n && order.len() == n);
    worst_first(objv, order);
    let slope = 2.0 * (sp - 1.0) / (n - 1) as f64;
    let mut pos = 0;
    while pos < n {
        // A run of equal objective values [pos, end) shares its mean fitness.
        let mut end = pos + 1;
        while end < n && objv[order[end]] == objv[order[pos]] {
            end += 1;
        }
        let mean_pos = 0.5 * (pos + end - 1) as f64;
        let f = 2.0 - sp + slope * mean_pos;
        for &i in &order[pos..end] {
            fitness[i] = f;
        }
        pos = end;
    }
}

/// Sorts `0..n` into `order` by objective value, worst (largest) first; ties
/// keep index order so the result is deterministic.
pub fn worst_first(objv: &[f64], order: &mut [usize]) {
    for (k, o) in order.iter_mut().enumerate() {
        *o = k;
    }
    sort_indices(order, &|a, b| objv[b].total_cmp(&objv[a]).then(a.cmp(&b)));
}

/// Stochastic universal sampling of `selected.len()` indices by `fitness`
/// (all ≥ 0, not all 0), shuffled afterwards.
///
/// # Panics
/// If `fitness` is empty.
pub fn sus<R: RngExt + ?Sized>(fitness: &[f64], selected: &mut [usize], rng: &mut R) {
    assert!(!fitness.is_empty());
    let nsel = selected.len();
    if nsel == 0 {
        return;
    }
    let total: f64 = fitness.iter().sum();
    let spacing = total / nsel as f64;
    let r: f64 = rng.random();
    let last = fitness.len() - 1;
    let mut i = 0;
    let mut cum = fitness[0];
    for (j, s) in selected.iter_mut().enumerate() {
        let pointer = (r + j as f64) * spacing;
        // Rounding may leave the last pointer a hair above the final sum.
        while pointer >= cum && i < last {
            i += 1;
            cum += fitness[i];
        }
        *s = i;
    }
    shuffle(selected, rng);
}

/// Fisher-Yates shuffle.
pub fn shuffle<T, R: RngExt + ?Sized>(v: &mut [T], rng: &mut R) {
    for k in (1..v.len()).rev() {
        let j = rng.random_range(0..=k);
        v.swap(k, j);
    }
}

/// Single-point crossover (`xovsp`) of consecutive rows (0,1), (2,3), … of a
/// `rows × len` bit matrix, each pair with probability `rate`; the cut point
/// is uniform in `1..len`, and the tails after it are swapped. An odd last
/// row is left as it is. Returns the number of pairs crossed.
pub fn crossover_single_point<R: RngExt + ?Sized>(
    bits: &mut [u8],
    len: usize,
    rate: f64,
    rng: &mut R,
) -> usize {
    if len < 2 {
        return 0;
    }
    let mut crossed = 0;
    for pair in bits.chunks_exact_mut(2 * len) {
        // The draw happens for every pair so the stream does not depend on rate.
        let u: f64 = rng.random();
        let cut = rng.random_range(1..len);
        if u < rate {
            let (a, b) = pair.split_at_mut(len);
            a[cut..].swap_with_slice(&mut b[cut..]);
            crossed += 1;
        }
    }
    crossed
}

/// Bit mutation (`mut`): every bit flips independently with probability
/// `rate`. Returns the number of flips.
pub fn mutate<R: RngExt + ?Sized>(bits: &mut [u8], rate: f64, rng: &mut R) -> usize {
    let mut flips = 0;
    for b in bits.iter_mut() {
        let u: f64 = rng.random();
        if u < rate {
            *b ^= 1;
            flips += 1;
        }
    }
    flips
}

/// Fitness-based reinsertion (`reins`, rate 1): every offspring row replaces
/// one of the worst parents (the worst parent gets the first offspring).
/// `order` is scratch of the parents' length.
///
/// # Panics
/// If there are more offspring than parents or the lengths disagree.
pub fn reinsert(
    chrom: &mut [u8],
    objv: &mut [f64],
    offspring: &[u8],
    objv_off: &[f64],
    len: usize,
    order: &mut [usize],
) {
    let n = objv.len();
    let nsel = objv_off.len();
    assert!(nsel <= n && chrom.len() == n * len && offspring.len() == nsel * len);
    worst_first(objv, order);
    for (k, &slot) in order[..nsel].iter().enumerate() {
        chrom[slot * len..(slot + 1) * len].copy_from_slice(&offspring[k * len..(k + 1) * len]);
        objv[slot] = objv_off[k];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_xoshiro::Xoshiro256PlusPlus;

    #[test]
    fn ranking_matches_the_formula_by_hand() {
        // Objectives (minimised): index 2 is best, index 0 worst.
        let objv = [5.0, 3.0, 1.0, 4.0];
        let mut fit = [0.0; 4];
        let mut order = [0; 4];
        ranking(&objv, 2.0, &mut fit, &mut order);
        // SP = 2: F = 2·Pos/3 → worst 0, then 2/3, 4/3, best 2.
        assert_eq!(order, [0, 3, 1, 2]);
        let want = [0.0, 4.0 / 3.0, 2.0, 2.0 / 3.0];
        for (f, w) in fit.iter().zip(want) {
            assert!((f - w).abs() < 1e-15);
        }
        ranking(&objv, 1.5, &mut fit, &mut order);
        // SP = 1.5: F = 0.5 + Pos/3.
        let want = [0.5, 0.5 + 2.0 / 3.0, 1.5, 0.5 + 1.0 / 3.0];
        for (f, w) in fit.iter().zip(want) {
            assert!((f - w).abs() < 1e-15);
        }
        ranking(&objv, 1.0, &mut fit, &mut order);
        assert!(fit.iter().all(|&f| f == 1.0));
    }

    #[test]
    fn ties_share_the_mean_rank_fitness() {
        let objv = [2.0, 2.0, 1.0];
        let mut fit = [0.0; 3];
        let mut order = [0; 3];
        ranking(&objv, 2.0, &mut fit, &mut order);
        // Positions 0 and 1 (fitness 0 and 1) share 0.5; the best gets 2.
        assert_eq!(fit, [0.5, 0.5, 2.0]);
    }

    #[test]
    fn sus_gives_floor_or_ceil_of_the_expectation() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        let fit = [0.1, 2.3, 0.7, 1.9, 0.0, 1.0];
        let total: f64 = fit.iter().sum();
        let mut sel = [0usize; 9];
        for _ in 0..2000 {
            sus(&fit, &mut sel, &mut rng);
            for (i, &f) in fit.iter().enumerate() {
                let e = sel.len() as f64 * f / total;
                let c = sel.iter().filter(|&&s| s == i).count() as f64;
                assert!(
                    c >= e.floor() && c <= e.ceil(),
                    "individual {i}: {c} vs {e}"
                );
            }
        }
    }

    #[test]
    fn crossover_swaps_tails_only() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
        let len = 10;
        let mut bits = vec![0u8; 2 * len];
        bits[len..].fill(1);
        assert_eq!(crossover_single_point(&mut bits, len, 1.0, &mut rng), 1);
        let a = &bits[..len];
        let cut = a.iter().position(|&b| b == 1).unwrap();
        assert!((1..len).contains(&cut));
        assert!(a[..cut].iter().all(|&b| b == 0) && a[cut..].iter().all(|&b| b == 1));
        assert!(bits[len..len + cut].iter().all(|&b| b == 1));
        assert!(bits[len + cut..].iter().all(|&b| b == 0));
        // Rate 0 leaves everything alone.
        let before = bits.clone();
        assert_eq!(crossover_single_point(&mut bits, len, 0.0, &mut rng), 0);
        assert_eq!(bits, before);
    }

    #[test]
    fn reinsertion_replaces_the_worst() {
        let len = 2;
        let mut chrom = vec![0, 0, 0, 1, 1, 0, 1, 1];
        let mut objv = vec![4.0, 1.0, 9.0, 2.0];
        let off = vec![7, 7, 8, 8];
        let objv_off = vec![0.5, 0.25];
        let mut order = vec![0; 4];
        reinsert(&mut chrom, &mut objv, &off, &objv_off, len, &mut order);
        // Worst was index 2 (9.0), then index 0 (4.0).
        assert_eq!(chrom, vec![8, 8, 0, 1, 7, 7, 1, 1]);
        assert_eq!(objv, vec![0.25, 1.0, 0.5, 2.0]);
    }
}
