//! The engine's one stable sort. Why one: every `sort_by` on a new element
//! type or comparator compiles a copy of the standard library's driftsort,
//! about 3 KB of the page's wasm each (there were eight). Sorting indices
//! through one `dyn` comparator compiles it once; the results are those of
//! `sort_by` with the same comparator (stable: ties keep their order).

use std::cmp::Ordering;

/// Sorts the indices in `order` stably by `cmp`.
pub fn sort_indices(order: &mut [usize], cmp: &dyn Fn(usize, usize) -> Ordering) {
    order.sort_by(|&a, &b| cmp(a, b));
}

/// `items` in the order `items.sort_by(cmp)` would leave them.
pub fn sorted_by<T: Clone>(items: &[T], cmp: impl Fn(&T, &T) -> Ordering) -> Vec<T> {
    let mut order: Vec<usize> = (0..items.len()).collect();
    sort_indices(&mut order, &|a, b| cmp(&items[a], &items[b]));
    order.into_iter().map(|i| items[i].clone()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sorts_like_the_standard_stable_sort() {
        // Ties on the key (the first element) must keep their input order.
        let items: Vec<(i32, usize)> = [3, 1, 2, 1, 3, 0, 2, 1]
            .iter()
            .enumerate()
            .map(|(i, &k)| (k, i))
            .collect();
        let by_key = |a: &(i32, usize), b: &(i32, usize)| a.0.cmp(&b.0);
        let mut want = items.clone();
        want.sort_by(by_key);
        assert_eq!(sorted_by(&items, by_key), want);
        assert_eq!(want[..3], [(0, 5), (1, 1), (1, 3)]);
    }
}
