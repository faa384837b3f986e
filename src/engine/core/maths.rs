//! The transcendental functions of the seeded paths (filter design, window,
//! activations, GA pole genes, criteria, χ²), bit-identical natively and in
//! the browser.
//!
//! Natively they are the `libm` crate's: the platform's maths library
//! differs between systems and from wasm's. In wasm they are std's `f64`
//! methods, which there are that same libm code (compiler_builtins carries
//! it, the target has no C library), so the page holds one copy of it, not
//! two (about 8 KB of code). The golden fingerprints of `tests/wasm.rs`,
//! computed natively and checked in Chromium, hold both ends to the same
//! bits.

#[cfg(not(target_arch = "wasm32"))]
pub use libm::{atan2, cos, exp, log, log10, pow, sin, tan, tanh};

// `ln Γ` has no std method: libm's in both builds.
pub use libm::lgamma;

#[cfg(target_arch = "wasm32")]
mod std_maths {
    #[inline]
    pub fn atan2(y: f64, x: f64) -> f64 {
        y.atan2(x)
    }
    #[inline]
    pub fn cos(x: f64) -> f64 {
        x.cos()
    }
    #[inline]
    pub fn exp(x: f64) -> f64 {
        x.exp()
    }
    #[inline]
    pub fn log(x: f64) -> f64 {
        x.ln()
    }
    #[inline]
    pub fn log10(x: f64) -> f64 {
        x.log10()
    }
    #[inline]
    pub fn pow(x: f64, y: f64) -> f64 {
        x.powf(y)
    }
    #[inline]
    pub fn sin(x: f64) -> f64 {
        x.sin()
    }
    #[inline]
    pub fn tan(x: f64) -> f64 {
        x.tan()
    }
    #[inline]
    pub fn tanh(x: f64) -> f64 {
        x.tanh()
    }
}

#[cfg(target_arch = "wasm32")]
pub use std_maths::{atan2, cos, exp, log, log10, pow, sin, tan, tanh};
