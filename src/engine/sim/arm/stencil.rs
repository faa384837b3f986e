//! The interior rows of the FD step: the solver's hot loop, O(n) per step.
//!
//! Row `k` (buffer index, interior rows `2..=n`) of the new level is
//!
//! ```text
//! x[k] = k2 (c[k+2] + c[k-2]) + k1 (c[k+1] + c[k-1]) + k0 c[k]
//!      + p1 (p[k+1] + p[k-1]) + p0 p[k]
//! ```
//!
//! from the current level `c` and the previous one `p`. The portable version
//! relies on the compiler's auto-vectorisation, which LLVM does well for x86
//! but barely for wasm. On wasm with `simd128` (enabled for the page in
//! `.cargo/config.toml`), an explicit version computes four rows per iteration
//! in two `f64x2` lanes pairs, which V8 turns into SIMD code about twice as
//! fast. Both evaluate the same operations in the same order, and IEEE
//! arithmetic is exact per lane, so their results are bit-identical (checked
//! by `tests/wasm.rs`, and by the seeded fingerprints shared with native).

/// The stencil's coefficients (see the module docs).
#[derive(Clone, Copy, Debug)]
pub(super) struct Stencil {
    pub k2: f64,
    pub k1: f64,
    pub k0: f64,
    pub p1: f64,
    pub p0: f64,
}

impl Stencil {
    /// One row from the windows `c[k-2..=k+2]`, `p[k-1..=k+1]`.
    #[inline(always)]
    fn row(&self, cw: &[f64; 5], pw: &[f64; 3]) -> f64 {
        self.k2 * (cw[4] + cw[0])
            + self.k1 * (cw[3] + cw[1])
            + self.k0 * cw[2]
            + self.p1 * (pw[2] + pw[0])
            + self.p0 * pw[1]
    }

    /// Writes `x[2..=n]` from `c` and `p` (each at least `n + 3` long).
    ///
    /// # Panics
    /// If a buffer is shorter than `n + 3` or `n < 1`.
    #[inline]
    pub fn interior_rows(&self, x: &mut [f64], c: &[f64], p: &[f64], n: usize) {
        #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
        {
            self.interior_rows_simd(x, c, p, n);
        }
        #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
        {
            self.interior_rows_portable(x, c, p, n);
        }
    }

    /// The portable loop. Fixed-size windows let the compiler drop bounds
    /// checks and vectorise.
    #[cfg_attr(
        all(target_arch = "wasm32", target_feature = "simd128"),
        allow(dead_code)
    )]
    #[inline]
    pub fn interior_rows_portable(&self, x: &mut [f64], c: &[f64], p: &[f64], n: usize) {
        for ((xk, cw), pw) in x[2..=n]
            .iter_mut()
            .zip(c[..=n + 2].array_windows::<5>())
            .zip(p[1..=n + 1].array_windows::<3>())
        {
            *xk = self.row(cw, pw);
        }
    }

    /// The explicit wasm SIMD loop: rows `k, k+1` per `f64x2`, two pairs per
    /// iteration so the engine can overlap their loads and arithmetic. The
    /// helpers are `inline(always)` because the page is built for size
    /// (`opt-level = "z"`), which would otherwise leave them as calls.
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    #[inline(always)]
    pub fn interior_rows_simd(&self, x: &mut [f64], c: &[f64], p: &[f64], n: usize) {
        use core::arch::wasm32::{f64x2_splat, v128, v128_store};
        // Row k reads c[k-2..=k+2] and p[k-1..=k+1] and writes x[k], k in 2..=n;
        // a pair (k, k+1) with k + 1 <= n stays inside these bounds.
        assert!(n >= 1 && x.len() > n && c.len() > n + 2 && p.len() > n + 1);
        let w = Lanes {
            k2: f64x2_splat(self.k2),
            k1: f64x2_splat(self.k1),
            k0: f64x2_splat(self.k0),
            p1: f64x2_splat(self.p1),
            p0: f64x2_splat(self.p0),
        };
        let (cp, pp, xp) = (c.as_ptr(), p.as_ptr(), x.as_mut_ptr());
        let mut k = 2;
        // SAFETY (all three blocks): the loop conditions keep k + 1 <= n, so
        // every access is within the bounds asserted above; v128 loads and
        // stores need no alignment.
        while k + 3 <= n {
            unsafe {
                let (a, b) = (w.pair(cp, pp, k), w.pair(cp, pp, k + 2));
                v128_store(xp.add(k).cast::<v128>(), a);
                v128_store(xp.add(k + 2).cast::<v128>(), b);
            }
            k += 4;
        }
        while k < n {
            unsafe { v128_store(xp.add(k).cast::<v128>(), w.pair(cp, pp, k)) };
            k += 2;
        }
        if k == n {
            let cw = c[n - 2..=n + 2].try_into().expect("five values");
            let pw = p[n - 1..=n + 1].try_into().expect("three values");
            x[n] = self.row(cw, pw);
        }
    }
}

/// The coefficients splatted into both lanes.
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
struct Lanes {
    k2: core::arch::wasm32::v128,
    k1: core::arch::wasm32::v128,
    k0: core::arch::wasm32::v128,
    p1: core::arch::wasm32::v128,
    p0: core::arch::wasm32::v128,
}

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
impl Lanes {
    /// Rows `k` and `k + 1`, in the scalar row's order of operations.
    ///
    /// # Safety
    /// `c[k-2..=k+3]` and `p[k-1..=k+2]` must be in bounds.
    #[inline(always)]
    unsafe fn pair(&self, c: *const f64, p: *const f64, k: usize) -> core::arch::wasm32::v128 {
        use core::arch::wasm32::{f64x2_add, f64x2_mul};
        // SAFETY: the caller's bounds.
        let (c2, c1, c0, cm1, cm2, q1, q0, qm1) = unsafe {
            (
                load(c, k + 2),
                load(c, k + 1),
                load(c, k),
                load(c, k - 1),
                load(c, k - 2),
                load(p, k + 1),
                load(p, k),
                load(p, k - 1),
            )
        };
        f64x2_add(
            f64x2_add(
                f64x2_add(
                    f64x2_add(
                        f64x2_mul(self.k2, f64x2_add(c2, cm2)),
                        f64x2_mul(self.k1, f64x2_add(c1, cm1)),
                    ),
                    f64x2_mul(self.k0, c0),
                ),
                f64x2_mul(self.p1, f64x2_add(q1, qm1)),
            ),
            f64x2_mul(self.p0, q0),
        )
    }
}

/// Two consecutive values `q[j], q[j+1]`.
///
/// # Safety
/// Both must be in bounds.
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
#[inline(always)]
unsafe fn load(q: *const f64, j: usize) -> core::arch::wasm32::v128 {
    // SAFETY: the caller's bounds; v128 loads need no alignment.
    unsafe { core::arch::wasm32::v128_load(q.add(j).cast()) }
}
