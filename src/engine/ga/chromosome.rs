//! Binary chromosomes and their decoding into real parameters (the toolbox's
//! `crtbp` and `bs2rv`, arithmetic scale, both bounds included).
//!
//! A chromosome is `n·PRECI` bits stored one per byte (0 or 1); parameter `i`
//! owns bits `[i·PRECI, (i+1)·PRECI)`, most significant bit first. With Gray
//! coding the gene is first converted to binary (`b₀ = g₀`, `bₖ = bₖ₋₁ ⊕ gₖ`).
//! The integer `m ∈ [0, 2^PRECI - 1]` maps linearly onto the bounds:
//!
//! ```text
//! x = lo + (hi - lo) · m / (2^PRECI - 1)
//! ```
//!
//! so the grid step is `(hi - lo)/(2^PRECI - 1)` and both bounds are reachable.
//! PRECI ≤ 52 keeps `m` exact in an f64.

use rand::RngExt;

use super::MAX_PRECISION;
use crate::engine::core::settings::OutOfRange;
use crate::engine::ident::IdentError;

/// How a chromosome maps onto parameters: bounds per parameter, bits each,
/// binary or Gray code.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    bounds: Vec<(f64, f64)>,
    precision: u32,
    gray: bool,
    // 2^PRECI - 1 as f64, the decoding denominator.
    top: f64,
}

impl Layout {
    /// A layout for `bounds.len()` parameters of `precision` bits.
    pub fn new(bounds: Vec<(f64, f64)>, precision: u32, gray: bool) -> Result<Self, IdentError> {
        if bounds.is_empty() {
            return Err(IdentError::NoParameters);
        }
        let (bits, max) = (f64::from(precision), f64::from(MAX_PRECISION));
        OutOfRange::new("precision", "bits per parameter", bits, 1.0, max)
            .whole()
            .check()?;
        for (index, &(lo, hi)) in bounds.iter().enumerate() {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(IdentError::InvalidBounds { index, lo, hi });
            }
        }
        let top = ((1u64 << precision) - 1) as f64;
        Ok(Self {
            bounds,
            precision,
            gray,
            top,
        })
    }

    /// Number of parameters.
    pub fn parameters(&self) -> usize {
        self.bounds.len()
    }

    /// Bits per parameter.
    pub fn precision(&self) -> u32 {
        self.precision
    }

    /// Whether genes are Gray coded.
    pub fn gray(&self) -> bool {
        self.gray
    }

    /// The parameter bounds.
    pub fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }

    /// Chromosome length in bits.
    pub fn len(&self) -> usize {
        self.bounds.len() * self.precision as usize
    }

    /// Never true: a layout has at least one parameter.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Decodes one chromosome into `out` (`out.len() == self.parameters()`).
    ///
    /// # Panics
    /// If `bits.len() != self.len()` or `out` has the wrong length.
    pub fn decode(&self, bits: &[u8], out: &mut [f64]) {
        assert_eq!(bits.len(), self.len(), "chromosome length");
        assert_eq!(out.len(), self.parameters(), "parameter count");
        let p = self.precision as usize;
        for ((gene, x), &(lo, hi)) in bits.chunks_exact(p).zip(out.iter_mut()).zip(&self.bounds) {
            let m = gene_value(gene, self.gray);
            *x = lo + (hi - lo) * (m as f64 / self.top);
        }
    }

    /// Encodes `params` as the nearest grid point (clamped into the bounds).
    /// `decode(encode(x))` is `x` to within half a grid step.
    ///
    /// # Panics
    /// If `bits.len() != self.len()` or `params` has the wrong length.
    pub fn encode(&self, params: &[f64], bits: &mut [u8]) {
        assert_eq!(bits.len(), self.len(), "chromosome length");
        assert_eq!(params.len(), self.parameters(), "parameter count");
        let p = self.precision as usize;
        for ((gene, &x), &(lo, hi)) in bits.chunks_exact_mut(p).zip(params).zip(&self.bounds) {
            let s = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
            let m = (s * self.top).round() as u64;
            set_gene(gene, m, self.gray);
        }
    }

    /// Fills `bits` with a uniformly random chromosome matrix (`crtbp`).
    pub fn random_bits<R: RngExt + ?Sized>(bits: &mut [u8], rng: &mut R) {
        // 64 bits per draw, consumed least significant first.
        for chunk in bits.chunks_mut(64) {
            let mut word: u64 = rng.random();
            for b in chunk {
                *b = (word & 1) as u8;
                word >>= 1;
            }
        }
    }
}

/// The integer a gene stands for, MSB first, Gray decoded if asked.
pub fn gene_value(gene: &[u8], gray: bool) -> u64 {
    let mut m = 0u64;
    let mut prev = 0u64;
    for &g in gene {
        let bit = if gray {
            prev ^= u64::from(g & 1);
            prev
        } else {
            u64::from(g & 1)
        };
        m = (m << 1) | bit;
    }
    m
}

/// Writes the integer `m` into `gene` (MSB first), Gray encoded if asked.
pub fn set_gene(gene: &mut [u8], m: u64, gray: bool) {
    let code = if gray { to_gray(m) } else { m };
    let p = gene.len();
    for (k, b) in gene.iter_mut().enumerate() {
        *b = ((code >> (p - 1 - k)) & 1) as u8;
    }
}

/// Binary-reflected Gray code of `m`.
pub fn to_gray(m: u64) -> u64 {
    m ^ (m >> 1)
}

/// Inverse of [`to_gray`].
pub fn from_gray(g: u64) -> u64 {
    let mut m = g;
    let mut shift = 1;
    while shift < 64 {
        m ^= m >> shift;
        shift <<= 1;
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decode_hits_both_bounds_and_the_grid() {
        let layout = Layout::new(vec![(-1.0, 3.0), (0.0, 7.0)], 3, false).unwrap();
        // 000 → lo; 111 → hi; 101 = 5 → 0 + 7·5/7 = 5.
        let mut x = [0.0; 2];
        layout.decode(&[0, 0, 0, 1, 0, 1], &mut x);
        assert_eq!(x, [-1.0, 5.0]);
        layout.decode(&[1, 1, 1, 0, 1, 1], &mut x);
        assert_eq!(x, [3.0, 3.0]);
    }

    #[test]
    fn gray_gene_values_by_hand() {
        // Gray 110 → binary 100 = 4; Gray 011 → binary 010 = 2.
        assert_eq!(gene_value(&[1, 1, 0], true), 4);
        assert_eq!(gene_value(&[0, 1, 1], true), 2);
        assert_eq!(gene_value(&[1, 1, 0], false), 6);
    }

    #[test]
    fn gray_round_trip_and_unit_distance() {
        for m in 0..4096u64 {
            assert_eq!(from_gray(to_gray(m)), m);
            // Neighbouring integers differ in exactly one Gray bit.
            assert_eq!((to_gray(m) ^ to_gray(m + 1)).count_ones(), 1);
        }
        assert_eq!(from_gray(to_gray(u64::MAX - 3)), u64::MAX - 3);
    }

    #[test]
    fn encode_decode_round_trip_within_half_a_step() {
        for gray in [false, true] {
            let layout = Layout::new(vec![(-3.0, 3.0); 3], 20, gray).unwrap();
            let step = 6.0 / ((1u64 << 20) - 1) as f64;
            let x = [-2.5, 0.0, 2.999_999];
            let mut bits = vec![0u8; layout.len()];
            layout.encode(&x, &mut bits);
            let mut back = [0.0; 3];
            layout.decode(&bits, &mut back);
            for (a, b) in x.iter().zip(&back) {
                assert!((a - b).abs() <= 0.5 * step + 1e-15, "{a} vs {b}");
            }
        }
    }

    #[test]
    fn bad_layouts_are_refused() {
        assert_eq!(Layout::new(vec![], 8, false), Err(IdentError::NoParameters));
        assert!(matches!(
            Layout::new(vec![(1.0, 1.0)], 8, false),
            Err(IdentError::InvalidBounds { index: 0, .. })
        ));
        assert!(matches!(
            Layout::new(vec![(0.0, f64::NAN)], 8, false),
            Err(IdentError::InvalidBounds { .. })
        ));
        assert!(matches!(
            Layout::new(vec![(0.0, 1.0)], 53, false),
            Err(IdentError::OutOfRange(e)) if e.setting.key == "precision"
        ));
    }
}
