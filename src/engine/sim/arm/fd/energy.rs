//! The FD scheme's own energy (docs/physics.md §7): the quantity the
//! leapfrog scheme conserves exactly (to round-off) when the arm is
//! undamped, unforced and without friction, so that a test can tell
//! whether friction only ever takes energy out.
//!
//! With `u = (σ, y_1 … y_n)`, `σ = Δx·s`, the scheme is
//! `u^{j+1} − 2u^j + u^{j−1} = −A·u^j` and `M·A` is symmetric for
//! `M = diag(I_h/(mΔx³), 1, …, 1, (1 + κ)/2)` (the row weights of
//! `fd::hub_inertia_limit`'s derivation). Multiplying the scheme by
//! `M(u^{j+1} − u^{j−1})/2` gives the invariant
//!
//! ```text
//! E^{j+1/2} = (mΔx/Δt²)·½·[ (Δu)ᵀ M (Δu) + (u^{j+1})ᵀ (M A) u^j ],   Δu = u^{j+1} − u^j
//! (u)ᵀ (M A) w = c·[ ½·δ²u_0·δ²w_0 + Σ_{i=1}^{n−1} δ²u_i·δ²w_i ],   δ²u_0 = u_1 + u_{−1}
//! ```
//!
//! in joules: the kinetic energy of the half-step velocities (beam cells
//! `mΔx`, the tip cell `mΔx/2 + M_p`, the hub `I_h`) plus the bending
//! energy `½∫EI y_xx²` of the two levels (trapezoidal weights; `δ²y_n = 0`
//! by the tip condition). A hub force `F` at level `j` changes it by
//! `−F·(s^{j+1} − s^{j−1})/2`, which is how `hub::friction_increment` is
//! kept from ever adding energy. It is positive while the scheme is stable.

use super::FdSolver;

impl FdSolver {
    /// The scheme's energy between the last two levels, J (module docs):
    /// conserved to round-off by the undamped, unforced arm without
    /// friction, never increased by hub friction. 0 at rest.
    pub fn energy(&self) -> f64 {
        let n = self.n;
        // Buffer index k = i + 1: a = level j, b = level j + 1.
        let (a, b) = (&self.y1, &self.y2);
        let ds = self.s[2] - self.s[1];
        let mdx = self.mass * self.dx;
        let tip_weight = 0.5 * (1.0 + self.kappa);
        let mut kinetic = self.hub_inertia / mdx * ds * ds;
        for k in 2..=n {
            let v = b[k] - a[k];
            kinetic += v * v;
        }
        let v = b[n + 1] - a[n + 1];
        kinetic += tip_weight * v * v;
        let curv = |y: &[f64], k: usize| y[k + 1] - 2.0 * y[k] + y[k - 1];
        let mut bending = 0.5 * (a[2] + a[0]) * (b[2] + b[0]);
        for k in 2..=n {
            bending += curv(a, k) * curv(b, k);
        }
        mdx / (self.dt * self.dt) * 0.5 * (kinetic + self.c * bending)
    }
}
