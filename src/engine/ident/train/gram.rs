//! [`Gram`]: the upper triangle of `JᵀJ` for the Levenberg–Marquardt
//! trainer, accumulated from one Jacobian row at a time in blocks.
//!
//! Rows are gathered in blocks of [`BLOCK`] and added to the triangle in 4 × 4 tiles whose 16 sums stay in
//! registers across the block. Each entry receives the same products in the
//! same row order as one rank-1 update per row would give it, so the sums
//! are bit-identical to that; what changes is the memory traffic. One
//! rank-1 update of 111 parameters (the default MLP at ny = nu = 10) loads
//! and stores 6 200 sums per row, most of an epoch's work, and in wasm,
//! without SIMD, those loads and stores cost more than the products.

/// Jacobian rows gathered before they are added to the triangle.
const BLOCK: usize = 16;
/// Side of the register tiles.
const TILE: usize = 4;

/// `acc[b] += s · y[b]` for one row of a tile (constant indices, so the
/// accumulators can live in registers even in the size-optimised wasm).
#[inline(always)]
fn axpy4(acc: &mut [f64; TILE], s: f64, y: &[f64; TILE]) {
    acc[0] += s * y[0];
    acc[1] += s * y[1];
    acc[2] += s * y[2];
    acc[3] += s * y[3];
}

/// `sum += blockᵀ block` on the tiles `j ≥ i` of the `w × w` row-major
/// `sum`, `block` being rows of `w` (`w` a multiple of [`TILE`]); each sum
/// adds its products in row order.
fn add_block(sum: &mut [f64], block: &[f64], w: usize) {
    let wt = w / TILE;
    let (sum, _) = sum.as_chunks_mut::<TILE>();
    let (block, _) = block.as_chunks::<TILE>();
    for ti in 0..wt {
        for tj in ti..wt {
            let at = |a: usize| (ti * TILE + a) * wt + tj;
            let (mut a0, mut a1, mut a2, mut a3) = (sum[at(0)], sum[at(1)], sum[at(2)], sum[at(3)]);
            for r in block.chunks_exact(wt) {
                let (x, y) = (&r[ti], &r[tj]);
                axpy4(&mut a0, x[0], y);
                axpy4(&mut a1, x[1], y);
                axpy4(&mut a2, x[2], y);
                axpy4(&mut a3, x[3], y);
            }
            (sum[at(0)], sum[at(1)], sum[at(2)], sum[at(3)]) = (a0, a1, a2, a3);
        }
    }
}

/// `JᵀJ`, accumulated row by row.
#[derive(Clone, Debug)]
pub(super) struct Gram {
    /// Parameters per row.
    np: usize,
    /// `np` rounded up to a multiple of [`TILE`]; the padding columns of
    /// the block stay zero.
    width: usize,
    /// [`BLOCK`] gathered rows of `width`.
    block: Vec<f64>,
    /// Rows gathered in `block`.
    rows: usize,
    /// `width × width`, row-major: the sums, upper triangle tile-wise.
    sum: Vec<f64>,
}

impl Gram {
    /// For rows of `np` parameters.
    pub(super) fn new(np: usize) -> Gram {
        let width = np.div_ceil(TILE) * TILE;
        Gram {
            np,
            width,
            block: vec![0.0; BLOCK * width],
            rows: 0,
            sum: vec![0.0; width * width],
        }
    }

    /// Starts a new pass over the rows.
    pub(super) fn clear(&mut self) {
        self.sum.fill(0.0);
        self.rows = 0;
    }

    /// Adds one Jacobian row (`np` values).
    pub(super) fn add(&mut self, row: &[f64]) {
        let at = self.rows * self.width;
        self.block[at..at + self.np].copy_from_slice(&row[..self.np]);
        self.rows += 1;
        if self.rows == BLOCK {
            self.finish();
        }
    }

    /// Adds the rows gathered so far to the sums; call at the end of a pass.
    pub(super) fn finish(&mut self) {
        add_block(
            &mut self.sum,
            &self.block[..self.rows * self.width],
            self.width,
        );
        self.rows = 0;
    }

    /// `(JᵀJ)[i][j]` for `j ≥ i`, once [`Gram::finish`]ed.
    #[inline]
    pub(super) fn at(&self, i: usize, j: usize) -> f64 {
        self.sum[i * self.width + j]
    }
}

#[cfg(test)]
mod tests {
    use super::Gram;

    /// The blocked sums equal one rank-1 update per row, bit for bit, for
    /// row counts around the block size (zero columns, as frozen
    /// parameters have, included).
    #[test]
    fn blocked_sums_equal_rank_one_updates_exactly() {
        let np = 11;
        let frozen: Vec<bool> = (0..np).map(|i| i % 4 == 1).collect();
        let mut seed = 0x9e37_79b9_u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % 2001) as f64 / 1000.0 - 1.0
        };
        for n_rows in [1, 15, 16, 17, 40] {
            let rows: Vec<Vec<f64>> = (0..n_rows)
                .map(|_| {
                    (0..np)
                        .map(|i| if frozen[i] { 0.0 } else { next() })
                        .collect()
                })
                .collect();
            let mut want = vec![0.0; np * np];
            for r in &rows {
                for i in 0..np {
                    for j in i..np {
                        want[i * np + j] += r[i] * r[j];
                    }
                }
            }
            let mut g = Gram::new(np);
            g.clear();
            for r in &rows {
                g.add(r);
            }
            g.finish();
            for i in 0..np {
                for j in i..np {
                    assert_eq!(g.at(i, j).to_bits(), want[i * np + j].to_bits(), "{i},{j}");
                }
            }
        }
    }
}
