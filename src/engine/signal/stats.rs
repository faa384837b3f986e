//! Per-signal summary statistics and min-max decimation for drawing.
//!
//! ```text
//! mean = Σ x / N          rms = sqrt(Σ x² / N)
//! std  = sqrt(Σ (x - mean)² / N)      (population form: rms² = mean² + std²)
//! peak_to_peak = max - min
//! ```
//!
//! The variance is computed in two passes (mean first), which stays accurate
//! for signals with a large offset. Units are those of the signal.
//!
//! Limits: an empty slice gives `count = 0` and every statistic 0 (check
//! `count`). NaN samples make `mean`, `rms` and `std` NaN; `min` and `max`
//! skip NaN (they are NaN only when every sample is).
//!
//! [`minmax_decimate`] reduces a long trace to one (t, min, max) triple per
//! pixel column, so narrow peaks survive drawing (plain every-k-th picking
//! loses them). [`decimate_polyline`] does the same for any line of (x, y)
//! points about to be drawn: at most four points per pixel column (the
//! first, lowest, highest and last), whatever the record's length, so a
//! 60 s record draws as fast as a 5 s one and looks the same.
//!
//! [`detrend`] removes a record's least-squares line (the data
//! preparation step `detrend`, `engine::data::prepare`).

use serde::{Deserialize, Serialize};

/// Summary of one signal, in its own units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SignalStats {
    /// Number of samples summarised.
    pub count: usize,
    pub mean: f64,
    /// Root mean square `sqrt(Σx²/N)`.
    pub rms: f64,
    /// Population standard deviation `sqrt(Σ(x-mean)²/N)`.
    pub std: f64,
    pub min: f64,
    pub max: f64,
    /// `max - min`.
    pub peak_to_peak: f64,
}

/// Statistics of `x` (module docs for the definitions and limits).
pub fn stats(x: &[f64]) -> SignalStats {
    if x.is_empty() {
        return SignalStats {
            count: 0,
            mean: 0.0,
            rms: 0.0,
            std: 0.0,
            min: 0.0,
            max: 0.0,
            peak_to_peak: 0.0,
        };
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let (mut sq, mut dev, mut min, mut max) = (0.0, 0.0, f64::NAN, f64::NAN);
    for &v in x {
        sq += v * v;
        dev += (v - mean) * (v - mean);
        min = v.min(min);
        max = v.max(max);
    }
    SignalStats {
        count: x.len(),
        mean,
        rms: (sq / n).sqrt(),
        std: (dev / n).sqrt(),
        min,
        max,
        peak_to_peak: max - min,
    }
}

/// Min-max decimation of `y` sampled at `t0 + k·dt` into at most `buckets`
/// triples `(t, min, max)`, `t` the time of the bucket's first sample.
///
/// Bucket `i` holds samples `⌊iN/B⌋ … ⌊(i+1)N/B⌋ - 1`, so sizes differ by at
/// most one and every sample is in exactly one bucket: the global min and max
/// always survive. With `N ≤ buckets` every sample is its own bucket
/// `(t_k, y_k, y_k)`; `buckets = 0` gives nothing. To draw a zoomed range,
/// pass the sub-slice and its start time.
pub fn minmax_decimate(t0: f64, dt: f64, y: &[f64], buckets: usize) -> Vec<(f64, f64, f64)> {
    let mut out = Vec::with_capacity(buckets.min(y.len()));
    minmax_decimate_into(t0, dt, y, buckets, &mut out);
    out
}

/// [`minmax_decimate`] into a reused buffer (cleared first): no allocation
/// once `out` has grown, for redrawing every frame.
pub fn minmax_decimate_into(
    t0: f64,
    dt: f64,
    y: &[f64],
    buckets: usize,
    out: &mut Vec<(f64, f64, f64)>,
) {
    out.clear();
    let n = y.len();
    if buckets == 0 || n == 0 {
        return;
    }
    let b = buckets.min(n);
    for i in 0..b {
        // u128 so i·N cannot overflow for any slice length.
        let lo = (i as u128 * n as u128 / b as u128) as usize;
        let hi = ((i as u128 + 1) * n as u128 / b as u128) as usize;
        let (mn, mx) = y[lo..hi]
            .iter()
            .fold((f64::NAN, f64::NAN), |(a, c), &v| (v.min(a), v.max(c)));
        out.push((t0 + lo as f64 * dt, mn, mx));
    }
}

/// Min-max decimation of a line about to be drawn: the points of `points`
/// (x ascending) in each of `columns` equal columns of `x0..=x1` reduced to
/// the column's first, lowest, highest and last point, in x order, into
/// `out` (cleared first). The nearest point outside the range on each side
/// is kept, so the line still leaves the plot at its edges. At most
/// `4·columns + 2` points, whatever `points.len()`; a line short enough
/// (at most four points per column), not ascending in x, or a degenerate
/// range is copied as it is.
pub fn decimate_polyline(
    points: &[(f64, f64)],
    (x0, x1): (f64, f64),
    columns: usize,
    out: &mut Vec<(f64, f64)>,
) {
    out.clear();
    let ascending = points.windows(2).all(|w| w[0].0 <= w[1].0);
    let width = x1 - x0;
    if points.len() <= 4 * columns || !ascending || width.is_nan() || width <= 0.0 || columns == 0 {
        out.extend_from_slice(points);
        return;
    }
    let first_in = points.partition_point(|p| p.0 < x0);
    let end_in = points.partition_point(|p| p.0 <= x1);
    if first_in > 0 {
        out.push(points[first_in - 1]);
    }
    let column_of = |x: f64| (((x - x0) / width * columns as f64) as usize).min(columns - 1);
    let mut i = first_in;
    while i < end_in {
        let c = column_of(points[i].0);
        let start = i;
        let (mut lo, mut hi) = (i, i);
        while i < end_in && column_of(points[i].0) == c {
            if points[i].1 < points[lo].1 {
                lo = i;
            }
            if points[i].1 > points[hi].1 {
                hi = i;
            }
            i += 1;
        }
        let last = i - 1;
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        for k in [start, a, b, last] {
            if out.last() != Some(&points[k]) {
                out.push(points[k]);
            }
        }
    }
    if end_in < points.len() {
        out.push(points[end_in]);
    }
}

/// Removes the least-squares line `a + b·k` from `x` in place:
/// `b = Σ(k − k̄)(x − x̄) / Σ(k − k̄)²`, `a = x̄ − b·k̄`, `k̄ = (n−1)/2`.
pub fn detrend(x: &mut [f64]) {
    let n = x.len();
    if n < 2 {
        x.iter_mut().for_each(|v| *v = 0.0);
        return;
    }
    let kbar = (n - 1) as f64 / 2.0;
    let mean = x.iter().sum::<f64>() / n as f64;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (k, v) in x.iter().enumerate() {
        let dk = k as f64 - kbar;
        sxy += dk * (v - mean);
        sxx += dk * dk;
    }
    let slope = sxy / sxx;
    for (k, v) in x.iter_mut().enumerate() {
        *v -= mean + slope * (k as f64 - kbar);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_values() {
        let s = stats(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(s.count, 4);
        assert_eq!(s.mean, 2.5);
        assert_eq!(s.rms, 7.5_f64.sqrt()); // (1+4+9+16)/4
        assert_eq!(s.std, 1.25_f64.sqrt()); // (2.25+0.25+0.25+2.25)/4
        assert_eq!((s.min, s.max, s.peak_to_peak), (1.0, 4.0, 3.0));

        let s = stats(&[-3.0]);
        assert_eq!(
            (s.mean, s.rms, s.std, s.peak_to_peak),
            (-3.0, 3.0, 0.0, 0.0)
        );

        // Sine over whole periods: mean 0, rms = std = A/√2, p2p = 2A.
        let x: Vec<f64> = (0..1000)
            .map(|k| 2.0 * (2.0 * std::f64::consts::PI * k as f64 / 100.0).sin())
            .collect();
        let s = stats(&x);
        assert!(s.mean.abs() < 1e-12);
        assert!((s.rms - 2.0_f64.sqrt()).abs() < 1e-12);
        assert!((s.std - 2.0_f64.sqrt()).abs() < 1e-12);
        assert!((s.peak_to_peak - 4.0).abs() < 1e-12);
    }

    #[test]
    fn large_offset_keeps_std_accurate() {
        // One-pass Σx² - N·mean² would lose every digit here.
        let x: Vec<f64> = (0..1000)
            .map(|k: u32| 1e9 + if k.is_multiple_of(2) { 1.0 } else { -1.0 })
            .collect();
        let s = stats(&x);
        assert!((s.std - 1.0).abs() < 1e-6, "{}", s.std);
    }

    #[test]
    fn empty_and_nan() {
        let s = stats(&[]);
        assert_eq!(s.count, 0);
        assert_eq!(s.rms, 0.0);
        let s = stats(&[1.0, f64::NAN, 3.0]);
        assert!(s.mean.is_nan() && s.std.is_nan());
        assert_eq!((s.min, s.max), (1.0, 3.0));
        assert!(stats(&[f64::NAN]).min.is_nan());
        let json = serde_json::to_string(&stats(&[1.0, 2.0])).unwrap();
        let back: SignalStats = serde_json::from_str(&json).unwrap();
        assert_eq!(back, stats(&[1.0, 2.0]));
    }

    #[test]
    fn decimation_partitions_and_keeps_extremes() {
        let mut y: Vec<f64> = (0..10_007).map(|k| (k as f64 * 0.01).sin()).collect();
        y[4321] = 7.0; // a one-sample spike
        y[9999] = -5.0;
        let d = minmax_decimate(1.0, 0.5, &y, 300);
        assert_eq!(d.len(), 300);
        assert_eq!(d.iter().map(|b| b.2).fold(f64::MIN, f64::max), 7.0);
        assert_eq!(d.iter().map(|b| b.1).fold(f64::MAX, f64::min), -5.0);
        assert_eq!(d[0].0, 1.0);
        // Bucket times strictly increase and each bucket brackets its samples.
        for w in d.windows(2) {
            assert!(w[1].0 > w[0].0);
        }
        for b in &d {
            assert!(b.1 <= b.2);
        }
        // Bucket 0 holds samples 0..33 (10007/300 = 33.36).
        let lo = y[..33].iter().copied().fold(f64::MAX, f64::min);
        assert_eq!(d[0].1, lo);
        assert_eq!(d[1].0, 1.0 + 33.0 * 0.5);
    }

    #[test]
    fn decimation_small_and_degenerate() {
        let y = [1.0, 3.0, 2.0];
        assert_eq!(
            minmax_decimate(0.0, 1.0, &y, 10),
            vec![(0.0, 1.0, 1.0), (1.0, 3.0, 3.0), (2.0, 2.0, 2.0)]
        );
        assert!(minmax_decimate(0.0, 1.0, &y, 0).is_empty());
        assert!(minmax_decimate(0.0, 1.0, &[], 5).is_empty());
        assert_eq!(minmax_decimate(0.0, 1.0, &y, 1), vec![(0.0, 1.0, 3.0)]);
        let mut buf = Vec::new();
        minmax_decimate_into(0.0, 1.0, &y, 2, &mut buf);
        assert_eq!(buf, vec![(0.0, 1.0, 1.0), (1.0, 2.0, 3.0)]);
    }

    #[test]
    fn polyline_keeps_every_columns_extremes_in_bounded_points() {
        // A noisy 60 s record at 1 kHz with one-sample spikes.
        let n = 60_000;
        let mut pts: Vec<(f64, f64)> = (0..n)
            .map(|k| {
                let x = k as f64 * 1e-3;
                let noise =
                    ((k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 40) as f64 / 16_777_216.0;
                (x, (x * 7.0).sin() + 0.1 * noise)
            })
            .collect();
        pts[12_345].1 = 9.0;
        pts[54_321].1 = -9.0;
        let columns = 808;
        let range = (0.0, 59.999);
        let mut out = Vec::new();
        decimate_polyline(&pts, range, columns, &mut out);
        assert!(out.len() <= 4 * columns + 2, "{} points", out.len());
        // The same bound for a record ten times shorter or longer: the count
        // depends on the columns only.
        let mut long = pts.clone();
        long.extend((n..10 * n).map(|k| (k as f64 * 1e-3, (k as f64).sin())));
        let mut out_long = Vec::new();
        decimate_polyline(&long, (0.0, 599.999), columns, &mut out_long);
        assert!(out_long.len() <= 4 * columns + 2);
        // In x order, and every column's min and max are among the points.
        assert!(out.windows(2).all(|w| w[0].0 <= w[1].0));
        let col = |x: f64| {
            (((x - range.0) / (range.1 - range.0) * columns as f64) as usize).min(columns - 1)
        };
        let mut lo = vec![f64::INFINITY; columns];
        let mut hi = vec![f64::NEG_INFINITY; columns];
        for &(x, y) in &pts {
            lo[col(x)] = lo[col(x)].min(y);
            hi[col(x)] = hi[col(x)].max(y);
        }
        for c in 0..columns {
            let kept: Vec<f64> = out.iter().filter(|p| col(p.0) == c).map(|p| p.1).collect();
            assert!(kept.contains(&lo[c]) && kept.contains(&hi[c]), "column {c}");
        }
        assert!(out.contains(&pts[12_345]) && out.contains(&pts[54_321]));
        // The first and last points of the record are kept.
        assert_eq!((out[0], *out.last().unwrap()), (pts[0], pts[n - 1]));
    }

    #[test]
    fn polyline_zoomed_short_and_unordered() {
        let pts: Vec<(f64, f64)> = (0..10_000).map(|k| (k as f64, (k % 7) as f64)).collect();
        let mut out = Vec::new();
        // Zoomed to 1000..2000: the neighbour outside on each side, and
        // nothing further out.
        decimate_polyline(&pts, (1000.0, 2000.0), 50, &mut out);
        assert_eq!(out[0], (999.0, 999.0 % 7.0));
        assert_eq!(*out.last().unwrap(), (2001.0, 2001.0 % 7.0));
        assert!(out.len() <= 4 * 50 + 2);
        // Short, unordered or degenerate: copied unchanged.
        decimate_polyline(&pts[..100], (0.0, 99.0), 50, &mut out);
        assert_eq!(out, pts[..100]);
        let zigzag = [(0.0, 1.0), (2.0, 0.0), (1.0, 3.0)].repeat(200);
        decimate_polyline(&zigzag, (0.0, 2.0), 10, &mut out);
        assert_eq!(out, zigzag);
        decimate_polyline(&pts, (5.0, 5.0), 10, &mut out);
        assert_eq!(out, pts);
    }

    #[test]
    fn detrend_removes_an_exact_line() {
        let line: Vec<f64> = (0..1000).map(|k| 3.25 - 0.0125 * k as f64).collect();
        let wiggle: Vec<f64> = (0..1000).map(|k| ((k * 7919) % 13) as f64 - 6.0).collect();
        let mut x: Vec<f64> = line.iter().zip(&wiggle).map(|(a, b)| a + b).collect();
        let mut w = wiggle.clone();
        detrend(&mut w);
        detrend(&mut x);
        // The line is gone exactly: x detrended equals the wiggle detrended.
        for (a, b) in x.iter().zip(&w) {
            assert!((a - b).abs() < 1e-11, "{a} vs {b}");
        }
        let mut pure = line.clone();
        detrend(&mut pure);
        assert!(pure.iter().all(|v| v.abs() < 1e-11));
    }
}
