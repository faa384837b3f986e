//! Which rows (times) and columns (positions along the arm) of the 3D
//! surface are drawn, for the width the chart is shown at (issue 24,
//! "the 3D surface ≤ 30 ms": its mesh decimated to what the canvas shows).
//!
//! A drawn quad costs the same whatever its size, and a quad narrower than
//! a few pixels shows nothing a wider one does not: the mesh keeps at most
//! one cell per [`MIN_CELL_CSS`] CSS px of the chart's width along each
//! axis, and at most [`QUAD_BUDGET`] quads in all.
//!
//! - Columns (grid nodes along x) are spread evenly, the hub (first) and
//!   the tip (last) always kept.
//! - Rows (recorded instants) are cut into equal runs; each run keeps its
//!   row of largest |z| (the min/max decimation of a time trace, for a
//!   surface: the envelope of the motion survives, a peak is never
//!   dropped), and the range's first and last rows are kept too, so the
//!   drawn time axis spans the chosen range.
//!
//! Plain arithmetic over indices, tested natively; `ui::panels::results`
//! picks the rows of the chosen time range and draws what this keeps.

/// The narrowest cell drawn along either axis, CSS px.
pub const MIN_CELL_CSS: f64 = 10.0;

/// The fewest cells along an axis, whatever the width (a chart not laid
/// out yet, or very narrow, still shows its shape).
pub const MIN_CELLS: usize = 16;

/// The most quads drawn: what one draw affords within its frame budget.
pub const QUAD_BUDGET: usize = 1800;

/// The rows and columns to draw (indices into the surface, ascending).
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    pub rows: Vec<usize>,
    pub cols: Vec<usize>,
}

/// The mesh to draw of the surface `z` (row-major, `nx` values a row) over
/// the candidate `rows` (ascending: the chosen time range), on a chart
/// `css_width` CSS px wide (see the module docs).
pub fn mesh(z: &[f64], nx: usize, rows: &[usize], css_width: f64) -> Mesh {
    let width = if css_width.is_finite() {
        css_width
    } else {
        0.0
    };
    let per_axis = ((width / MIN_CELL_CSS).floor() as usize).max(MIN_CELLS);
    // Cells along x, then the rows the budget leaves (nodes = cells + 1).
    let col_cells = nx.saturating_sub(1).min(per_axis).max(1);
    let row_cells = per_axis.min(QUAD_BUDGET / col_cells).max(1);
    Mesh {
        rows: envelope_rows(z, nx, rows, row_cells + 1),
        cols: spread(nx, col_cells + 1),
    }
}

/// `k` indices of `0..n` spread evenly, the first and last included (all
/// of them when `n ≤ k`).
pub fn spread(n: usize, k: usize) -> Vec<usize> {
    if n <= k || n < 2 {
        return (0..n).collect();
    }
    if k < 2 {
        return vec![0, n - 1];
    }
    (0..k)
        .map(|i| ((i as u128 * (n as u128 - 1) + (k as u128 - 1) / 2) / (k as u128 - 1)) as usize)
        .collect()
}

/// At most `k` of `rows` (at least their first and last): `rows` cut into
/// `k - 2` equal runs, each giving its row of largest |z|, with the first
/// and last row added.
fn envelope_rows(z: &[f64], nx: usize, rows: &[usize], k: usize) -> Vec<usize> {
    let n = rows.len();
    if n <= k.max(2) {
        return rows.to_vec();
    }
    let peak = |r: usize| {
        z.get(r * nx..(r + 1) * nx).map_or(0.0, |row| {
            row.iter()
                .filter(|v| v.is_finite())
                .fold(0.0_f64, |m, v| m.max(v.abs()))
        })
    };
    let runs = k.saturating_sub(2).max(1);
    let mut out = Vec::with_capacity(runs + 2);
    out.push(rows[0]);
    for i in 0..runs {
        let (lo, hi) = (i * n / runs, (i + 1) * n / runs);
        let best = rows[lo..hi]
            .iter()
            .copied()
            .fold(None::<(usize, f64)>, |b, r| {
                let p = peak(r);
                match b {
                    Some((_, q)) if q >= p => b,
                    _ => Some((r, p)),
                }
            });
        if let Some((r, _)) = best
            && out.last() != Some(&r)
        {
            out.push(r);
        }
    }
    if out.last() != Some(&rows[n - 1]) {
        out.push(rows[n - 1]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_keeps_both_ends_evenly() {
        assert_eq!(spread(5, 10), vec![0, 1, 2, 3, 4]);
        assert_eq!(spread(11, 3), vec![0, 5, 10]);
        assert_eq!(spread(201, 5), vec![0, 50, 100, 150, 200]);
        assert_eq!(spread(10, 1), vec![0, 9]);
        assert!(spread(0, 4).is_empty());
        let s = spread(1000, 37);
        assert_eq!((s.len(), s[0], s[36]), (37, 0, 999));
        assert!(s.windows(2).all(|w| w[0] < w[1]));
    }

    /// A vibrating arm's record: 2000 rows of 21 nodes, a one-row spike
    /// (the largest |z| of the record) and a deep trough elsewhere. The
    /// mesh keeps both, the range's ends, and stays within the budget.
    #[test]
    fn rows_keep_every_runs_peak_and_the_ends() {
        let (nx, nt) = (21, 2000);
        let mut z: Vec<f64> = (0..nt * nx)
            .map(|k| {
                let (r, c) = (k / nx, k % nx);
                (r as f64 * 0.37).sin() * c as f64 * 1e-3
            })
            .collect();
        z[1234 * nx + 20] = 0.5;
        z[777 * nx + 13] = -0.4;
        let rows: Vec<usize> = (0..nt).collect();
        let m = mesh(&z, nx, &rows, 584.0);
        let cells = (m.rows.len() - 1) * (m.cols.len() - 1);
        assert!(cells <= QUAD_BUDGET, "{cells} quads");
        assert!(
            m.rows.len() <= 58 + 1 && m.rows.len() >= 50,
            "{}",
            m.rows.len()
        );
        assert_eq!(m.cols, (0..nx).collect::<Vec<_>>(), "21 nodes fit 58 cells");
        assert!(m.rows.contains(&1234) && m.rows.contains(&777));
        assert_eq!((m.rows[0], *m.rows.last().unwrap()), (0, nt - 1));
        assert!(m.rows.windows(2).all(|w| w[0] < w[1]));
        // Every run's kept row is its largest |z|: no row of the record
        // has a peak above the kept rows' peaks of its neighbourhood.
        let peak = |r: usize| {
            z[r * nx..(r + 1) * nx]
                .iter()
                .fold(0.0_f64, |a, v| a.max(v.abs()))
        };
        let kept_max = m.rows.iter().map(|&r| peak(r)).fold(0.0, f64::max);
        assert_eq!(kept_max, 0.5);
    }

    /// A time range (a slice of the rows), a phone's width, a fine grid:
    /// fewer cells, the columns' ends kept, the range's ends kept.
    #[test]
    fn a_narrow_chart_and_a_fine_grid_draw_fewer_cells() {
        let nx = 201;
        let z = vec![0.0; 500 * nx];
        let rows: Vec<usize> = (100..400).collect();
        let m = mesh(&z, nx, &rows, 330.0);
        assert_eq!(m.cols.len(), 34);
        assert_eq!((m.cols[0], *m.cols.last().unwrap()), (0, 200));
        assert!(m.rows.len() <= 34);
        assert_eq!((m.rows[0], *m.rows.last().unwrap()), (100, 399));
        // Wide and fine: the budget bounds the quads.
        let wide = mesh(&z, nx, &rows, 2000.0);
        let quads = (wide.rows.len() - 1) * (wide.cols.len() - 1);
        assert!(quads <= QUAD_BUDGET, "{quads}");
        // Not laid out: the fewest cells.
        let none = mesh(&z, nx, &rows, f64::NAN);
        assert_eq!(none.cols.len(), MIN_CELLS + 1);
    }

    #[test]
    fn few_rows_are_all_kept() {
        let z = vec![1.0; 5 * 3];
        let m = mesh(&z, 3, &[0, 1, 2, 3, 4], 900.0);
        assert_eq!(m.rows, vec![0, 1, 2, 3, 4]);
        assert_eq!(m.cols, vec![0, 1, 2]);
    }
}
