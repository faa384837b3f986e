//! The explicit finite-difference solver of the arm (docs/physics.md, "Finite
//! differences"), O(n) per step with three preallocated level buffers.
//!
//! Grid `x_i = iΔx`, `Δx = L/n`, unknowns `y_1 … y_n` (total displacement,
//! m), `y_0 = 0`, fictitious points `y_{-1}`, `y_{n+1}`, `y_{n+2}`. With
//! `c = λ = EI Δt²/(m Δx⁴)` and `d = D_s Δt/(m Δx²)`:
//!
//! ```text
//! y_i^{j+1} = -c (y_{i+2} + y_{i-2}) + 4c (y_{i+1} + y_{i-1}) + (2 - 6c) y_i - y_i^{j-1}
//!             + d (δ²y_i^j - δ²y_i^{j-1})                           i = 1..n
//! tip:  y_{n+1} = 2y_n - y_{n-1}   (EI y_xx(L) = 0)
//!       y_{n+2} = 2y_{n+1} - 2y_{n-1} + y_{n-2} + K (y_n^{j+1} - 2y_n^j + y_n^{j-1}),
//!       K = 2Δx³ M_p/(EI Δt²)      (M_p y_tt = EI y_xxx), solved exactly for y_n^{j+1}
//! hub:  I_h (s^{j+1} - 2s^j + s^{j-1})/Δt² = τ^j + EI (y_1^j + y_{-1}^j)/Δx²,
//!       y_{-1}^{j+1} = y_1^{j+1} - 2Δx s^{j+1},    θ = s = (y_1 - y_{-1})/(2Δx)
//! I_h = 0: EI y_xx(0) = -τ, i.e. y_{-1} = -y_1 - τΔx²/EI (pinned; y_{-1} = -y_1 unforced)
//! ```
//!
//! `Δt = sqrt(λ m Δx⁴/EI)`. Stable for `c + d/2 ≤ 1/4`, `d ≤ 1/2`
//! ([`stability_limit`]), and, for a small positive hub inertia, for
//! `I_h` above the explicit hub row's own limit ([`hub_inertia_limit`]).
//! Outputs are central differences of the levels `j-1, j, j+1`, so they
//! describe the level one step behind the newest one.
//!
//! The hub's friction and drive limits ([`Hub`], off by default) enter the
//! hub row only: the drive maps the torque, friction shrinks the hub's
//! slope increment ([`super::hub::friction_increment`]); the
//! [`FdSolver::energy`] of the scheme ([`energy`]) is what they dissipate.

use super::ArmParams;
use super::hub::{Hub, friction_increment};
use super::stencil::Stencil;
use crate::engine::core::settings::OutOfRange;
use std::fmt;

/// Largest number of segments the solver accepts (memory and cost guard;
/// the parameter form allows 4..=200).
pub const MAX_SEGMENTS: usize = 10_000;

/// Elastic tip deflection, in arm lengths, above which a run is called a
/// runaway even while the numbers are still finite (the model is linear and
/// no physical deflection comes near it; an unstable run passes it within a
/// few hundred steps of growing).
const RUNAWAY_LENGTHS: f64 = 1e6;

/// Margin of the hub-row limit over the exact stability edge of the
/// coupled hub/beam rows (see [`hub_inertia_limit`]).
pub const HUB_LIMIT_MARGIN: f64 = 1.01;

/// Why the solver refused settings or stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum FdError {
    /// A parameter outside its physically meaningful range.
    OutOfRange(OutOfRange),
    /// The stability factor exceeds the bound `c + d/2 ≤ 1/4`, `d ≤ 1/2`.
    Unstable {
        /// The requested λ.
        factor: f64,
        /// The largest stable λ for this arm's damping.
        limit: f64,
    },
    /// A positive hub inertia below the explicit hub row's stability limit.
    HubInertia {
        /// The requested `I_h`, kg·m².
        value: f64,
        /// The smallest stable positive `I_h` at these segments and λ, kg·m².
        limit: f64,
    },
    /// Hub friction on a hub without inertia (a bare pin has no hub row
    /// for friction to act on).
    FrictionWithoutHub {
        /// The key of the friction field that is set, e.g. "coulomb-friction".
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// Non-finite or runaway values appeared.
    Diverged {
        /// The 1-based FD step that produced them.
        step: u64,
        /// The simulated time of that step's new level, s.
        time: f64,
    },
}

impl fmt::Display for FdError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FdError::OutOfRange(e) => e.fmt(f),
            FdError::Unstable { factor, limit } => write!(
                f,
                "stability factor must be at most {limit:.6} for this damping (c + d/2 ≤ 1/4 and d ≤ 1/2), got {factor}"
            ),
            FdError::HubInertia { value, limit } => write!(
                f,
                "hub inertia (kg·m²) must be 0 or at least {limit:.4e} at these segments and stability factor (explicit hub row limit), got {value}"
            ),
            FdError::FrictionWithoutHub { field, value } => write!(
                f,
                "{} must be 0 with hub inertia 0 (a bare pin has no hub for friction to act on), got {value}",
                friction_label(field)
            ),
            FdError::Diverged { step, time } => write!(
                f,
                "the simulation diverged at FD step {step} (t = {time:.6} s): non-finite or runaway values"
            ),
        }
    }
}

impl std::error::Error for FdError {}

/// "coulomb friction (N·m)" for its key: the refusal's wording of the field.
pub fn friction_label(key: &str) -> &'static str {
    if key == "viscous-friction" {
        "viscous friction (N·m·s)"
    } else {
        "coulomb friction (N·m)"
    }
}

impl From<OutOfRange> for FdError {
    fn from(e: OutOfRange) -> FdError {
        FdError::OutOfRange(e)
    }
}

/// The seven outputs at one FD level, SI units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    /// Hub angle θ = y_x(0), rad.
    pub hub_angle: f64,
    /// Hub angular velocity, rad/s.
    pub hub_velocity: f64,
    /// Hub angular acceleration, rad/s².
    pub hub_acceleration: f64,
    /// Tip total displacement y(L), m.
    pub end_displacement: f64,
    /// Tip elastic deflection w(L) = y(L) - Lθ, m.
    pub end_deflection: f64,
    /// Tip velocity of y(L), m/s.
    pub end_velocity: f64,
    /// Tip acceleration of y(L), m/s².
    pub end_acceleration: f64,
}

impl Outputs {
    /// The outputs in the order of `data::SIGNALS[1..]`.
    pub fn to_array(&self) -> [f64; 7] {
        [
            self.hub_angle,
            self.hub_velocity,
            self.hub_acceleration,
            self.end_displacement,
            self.end_deflection,
            self.end_velocity,
            self.end_acceleration,
        ]
    }
}

/// The largest stable stability factor λ for this arm (independent of n).
///
/// `d = D_s Δt/(m Δx²) = 2q sqrt(λ)` with `q = D_s/(2 sqrt(m EI))`, so
/// `c + d/2 ≤ 1/4` reads `λ + q sqrt(λ) ≤ 1/4`, i.e.
/// `sqrt(λ) ≤ (sqrt(q² + 1) - q)/2`; then `d = q (sqrt(q²+1) - q) < 1/2` holds
/// by itself.
pub fn stability_limit(arm: &ArmParams) -> f64 {
    let q = arm.damping / (2.0 * (arm.mass_per_length() * arm.flexural_rigidity()).sqrt());
    let r = ((q * q + 1.0).sqrt() - q) / 2.0;
    r * r
}

/// The smallest stable positive hub inertia, kg·m², at `segments` and λ
/// (times a 1 % margin, [`HUB_LIMIT_MARGIN`]).
///
/// Derivation. Without damping and torque the scheme is
/// `δ_t² u = -A u` for `u = (σ, y_1 … y_n)`, `σ = Δx·s`, and leapfrog is
/// stable while every eigenvalue of `A` lies in `[0, 4]`. With
/// `G = EIΔt²/Δx = λ m Δx³` the rows of `A` are
///
/// ```text
/// hub:    (2G σ - 2G y_1)/I_h                      (from y_{-1} = y_1 - 2σ)
/// i = 1:  c (-2σ + 7y_1 - 4y_2 + y_3)
/// i = 2:  c (-4y_1 + 6y_2 - 4y_3 + y_4)
/// i = 3..n-2: c (y_{i-2} - 4y_{i-1} + 6y_i - 4y_{i+1} + y_{i+2})
/// i = n-1: c (y_{n-3} - 4y_{n-2} + 5y_{n-1} - 2y_n)
/// i = n:  c (2y_{n-2} - 4y_{n-1} + 2y_n)/(1 + κ),  κ = 2M_p/(mΔx)
/// ```
///
/// As `I_h` falls, the top eigenvalue rises through 4; the edge is where
/// `det(A - 4·1) = 0`. Multiplying the hub row by `I_h` makes that
/// determinant affine in `I_h`; with the Schur complement over the beam
/// block `C = (A - 4·1)_{yy}`, `b = -2c e_1`, `C z = b`:
/// `I_edge = (G/2)(1 + z_1)`. `G/2` alone is the hub row's own leapfrog
/// limit (`2G/I_h ≤ 4`); the beam's coupling raises it (by 6 % at λ = 0.1,
/// 39 % at λ = 0.25 for n = 20). `C` is banded (bandwidth 2), so this costs
/// O(n). The damping term is left out: the limit is that of the undamped
/// scheme.
pub fn hub_inertia_limit(arm: &ArmParams, segments: usize, stability: f64) -> f64 {
    let n = segments.max(4);
    let m = arm.mass_per_length();
    let dx = arm.length / n as f64;
    let c = stability;
    let g = c * m * dx.powi(3);
    let kappa = 2.0 * arm.payload / (m * dx);
    // Band rows of C: band[r][q] is the coefficient of y_{r+1+q-2} in row r.
    let mut band = vec![[0.0f64; 5]; n];
    for (r, row) in band.iter_mut().enumerate() {
        let i = r + 1;
        let coeffs: [f64; 5] = if i == 1 {
            [0.0, 0.0, 7.0, -4.0, 1.0]
        } else if i == 2 {
            [0.0, -4.0, 6.0, -4.0, 1.0]
        } else if i == n - 1 {
            [1.0, -4.0, 5.0, -2.0, 0.0]
        } else if i == n {
            let w = 1.0 / (1.0 + kappa);
            [2.0 * w, -4.0 * w, 2.0 * w, 0.0, 0.0]
        } else {
            [1.0, -4.0, 6.0, -4.0, 1.0]
        };
        for (q, v) in row.iter_mut().enumerate() {
            *v = c * coeffs[q];
        }
        row[2] -= 4.0;
    }
    let mut rhs = vec![0.0; n];
    rhs[0] = -2.0 * c;
    let z = solve_banded(&mut band, &mut rhs);
    HUB_LIMIT_MARGIN * 0.5 * g * (1.0 + z)
}

/// Solves the bandwidth-2 system in place by Gaussian elimination without
/// pivoting (C is similar to a negative-definite matrix for a stable
/// interior, so its leading minors do not vanish) and returns `x_1`.
fn solve_banded(band: &mut [[f64; 5]], rhs: &mut [f64]) -> f64 {
    let n = band.len();
    for k in 0..n {
        let pivot = band[k][2];
        for i in (k + 1)..(k + 3).min(n) {
            // Entry (i, k) sits at q = k - i + 2.
            let q = k + 2 - i;
            let f = band[i][q] / pivot;
            if f == 0.0 {
                continue;
            }
            for col in k..(k + 3).min(n) {
                let (qi, qk) = (col + 2 - i, col + 2 - k);
                band[i][qi] -= f * band[k][qk];
            }
            rhs[i] -= f * rhs[k];
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let mut acc = rhs[k];
        for col in (k + 1)..(k + 3).min(n) {
            acc -= band[k][col + 2 - k] * x[col];
        }
        x[k] = acc / band[k][2];
    }
    x[0]
}

/// The explicit FD solver. Build with [`FdSolver::new`], advance with
/// [`FdSolver::step`] / [`FdSolver::step_n`], read [`FdSolver::outputs`] and
/// [`FdSolver::profile`]. Starts at rest.
#[derive(Clone, Debug)]
pub struct FdSolver {
    pub(super) n: usize,
    length: f64,
    pub(super) dx: f64,
    pub(super) dt: f64,
    // Interior stencil with the damping term folded in:
    // y^{j+1} = k2 (y_{i+2}+y_{i-2}) + k1 (y_{i±1}) + k0 y_i + p1 (y^{j-1}_{i±1}) + p0 y^{j-1}_i
    k2: f64,
    k1: f64,
    k0: f64,
    p1: f64,
    p0: f64,
    c: f64,
    d: f64,
    /// `c·K = 2 M_p/(m Δx)`: the payload's weight in the implicit tip row.
    kappa: f64,
    /// `Δt²/I_h`, or 0 for a pinned hub without inertia.
    hub_gain: f64,
    pub(super) pinned: bool,
    /// The hub's friction and drive (off: the linear arm's exact step).
    hub: Hub,
    /// `(Δt²/I_h)·F_c` and `Δt·b/I_h`: the friction's weights in slope
    /// increments ([`friction_increment`]).
    friction_a: f64,
    friction_beta: f64,
    /// `I_h`, kg·m², and `m`, kg/m: the scheme's energy weights (the
    /// payload's is in `kappa`).
    hub_inertia: f64,
    mass: f64,
    /// `EI/Δx²`, N·m/m² → the hub moment from `y_1 + y_{-1}`.
    ei_dx2: f64,
    /// `Δx²/EI`: the torque's ghost-point offset of a pinned hub.
    dx2_ei: f64,
    // Levels j-1 (y0), j (y1, the output level), j+1 (y2, the newest), each
    // indexed by i+1 for i = -1..=n+2 (length n+4); s = hub slope per level.
    y0: Vec<f64>,
    pub(super) y1: Vec<f64>,
    pub(super) y2: Vec<f64>,
    pub(super) s: [f64; 3],
    steps: u64,
}

/// A positive number: the range its refusal has always named (a positive
/// subnormal, below it, is refused too).
fn check_positive(field: &'static str, unit: &'static str, value: f64) -> Result<f64, OutOfRange> {
    OutOfRange::new(field, unit, value, f64::MIN_POSITIVE, f64::MAX).check()
}

impl FdSolver {
    /// A solver at rest. Validates the arm, `segments` (4..=10000), the
    /// stability bound ([`stability_limit`]) and the hub-row limit
    /// ([`hub_inertia_limit`]) before anything runs.
    pub fn new(arm: &ArmParams, segments: usize, stability: f64) -> Result<FdSolver, FdError> {
        let solver = FdSolver::new_unchecked(arm, segments, stability)?;
        let limit = stability_limit(arm);
        if stability > limit {
            return Err(FdError::Unstable {
                factor: stability,
                limit,
            });
        }
        if arm.hub_inertia > 0.0 {
            let limit = hub_inertia_limit(arm, segments, stability);
            if arm.hub_inertia < limit {
                return Err(FdError::HubInertia {
                    value: arm.hub_inertia,
                    limit,
                });
            }
        }
        Ok(solver)
    }

    /// Like [`FdSolver::new`] but without the stability and hub-row checks:
    /// for demonstrating and testing divergence. Basic validity (positive,
    /// finite parameters, 4..=10000 segments, λ > 0) is still checked.
    pub fn new_unchecked(
        arm: &ArmParams,
        segments: usize,
        stability: f64,
    ) -> Result<FdSolver, FdError> {
        check_positive("length", "m", arm.length)?;
        check_positive("width", "m", arm.width)?;
        check_positive("thickness", "m", arm.thickness)?;
        check_positive("youngs modulus", "Pa", arm.youngs_modulus)?;
        check_positive("density", "kg/m³", arm.density)?;
        OutOfRange::new("hub inertia", "kg·m²", arm.hub_inertia, 0.0, f64::MAX).check()?;
        OutOfRange::new("payload", "kg", arm.payload, 0.0, f64::MAX).check()?;
        OutOfRange::new("damping", "N·s", arm.damping, 0.0, f64::MAX).check()?;
        check_positive("stability factor", "", stability)?;
        OutOfRange::new("segments", "", segments as f64, 4.0, MAX_SEGMENTS as f64)
            .whole()
            .check()?;
        let n = segments;
        let m = arm.mass_per_length();
        let ei = arm.flexural_rigidity();
        let dx = arm.length / n as f64;
        let dt = (stability * m * dx.powi(4) / ei).sqrt();
        let c = stability;
        let d = arm.damping * dt / (m * dx * dx);
        let (a, b) = (2.0 - 6.0 * c, 4.0 * c);
        let pinned = arm.hub_inertia == 0.0;
        Ok(FdSolver {
            n,
            length: arm.length,
            dx,
            dt,
            // d(δ²y^j - δ²y^{j-1}) expanded into the neighbour weights.
            k2: -c,
            k1: b + d,
            k0: a - 2.0 * d,
            p1: -d,
            p0: -(1.0 - 2.0 * d),
            c,
            d,
            kappa: 2.0 * arm.payload / (m * dx),
            hub_gain: if pinned {
                0.0
            } else {
                dt * dt / arm.hub_inertia
            },
            pinned,
            hub: Hub::default(),
            friction_a: 0.0,
            friction_beta: 0.0,
            hub_inertia: arm.hub_inertia,
            mass: m,
            ei_dx2: ei / (dx * dx),
            dx2_ei: dx * dx / ei,
            y0: vec![0.0; n + 4],
            y1: vec![0.0; n + 4],
            y2: vec![0.0; n + 4],
            s: [0.0; 3],
            steps: 0,
        })
    }

    /// The solver with the hub's friction and drive limits `hub` (docs/
    /// physics.md §7). Refuses negative or non-finite values, and friction
    /// on a hub without inertia ([`FdError::FrictionWithoutHub`]).
    pub fn with_hub(mut self, hub: &Hub) -> Result<FdSolver, FdError> {
        let fields = [
            ("coulomb friction", "N·m", hub.coulomb_friction),
            ("viscous friction", "N·m·s", hub.viscous_friction),
            ("motor torque limit", "N·m", hub.torque_limit),
            ("dead zone", "N·m", hub.dead_zone),
        ];
        for (field, unit, v) in fields {
            OutOfRange::new(field, unit, v, 0.0, f64::MAX).check()?;
        }
        if self.pinned {
            for (field, value) in [
                ("coulomb-friction", hub.coulomb_friction),
                ("viscous-friction", hub.viscous_friction),
            ] {
                if value > 0.0 {
                    return Err(FdError::FrictionWithoutHub { field, value });
                }
            }
        }
        self.hub = *hub;
        if !self.pinned {
            self.friction_a = self.hub_gain * hub.coulomb_friction;
            self.friction_beta = self.dt * hub.viscous_friction / self.hub_inertia;
        }
        Ok(self)
    }

    /// The hub's friction and drive limits.
    pub fn hub(&self) -> &Hub {
        &self.hub
    }

    /// FD time step Δt, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Grid spacing Δx = L/n, m.
    pub fn dx(&self) -> f64 {
        self.dx
    }

    /// Number of segments n.
    pub fn segments(&self) -> usize {
        self.n
    }

    /// Steps taken so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The interior stencil constants `(c, d)`.
    pub fn constants(&self) -> (f64, f64) {
        (self.c, self.d)
    }

    /// Time of the level [`FdSolver::outputs`] and [`FdSolver::profile`]
    /// describe, s: `(steps - 1)·Δt` (central differences need the level
    /// after it), 0 before the first step (the rest state). So after
    /// `step(τ_k)` the outputs belong to `t_k = kΔt`, the time of `τ_k`.
    pub fn time(&self) -> f64 {
        self.steps.saturating_sub(1) as f64 * self.dt
    }

    /// Advances one FD step with hub torque `torque` (N·m) commanded at the
    /// newest level (through the [`Hub`]'s drive when it has one). O(n), no
    /// allocation.
    pub fn step(&mut self, torque: f64) -> Result<(), FdError> {
        let torque = self.hub.drive(torque);
        let n = self.n;
        let len = n + 4;
        let (k2, k1, k0, p1, p0) = (self.k2, self.k1, self.k0, self.p1, self.p0);
        {
            // x: the new level j+1 (overwrites j-1's buffer); c: level j; p: level j-1.
            let x = &mut self.y0[..len];
            let p = &self.y1[..len];
            let c = &self.y2[..len];

            // Interior rows i = 1..n-1 (buffer index k = i+1).
            Stencil { k2, k1, k0, p1, p0 }.interior_rows(x, c, p, n);

            // Tip row i = n: y_{n+2} = P + K y_n^{j+1}; moving -c K y_n^{j+1}
            // to the left gives the factor (1 + cK) = (1 + κ).
            let t = n + 1;
            let (yn, ym1, ym2, yp1) = (c[t], c[t - 1], c[t - 2], c[t + 1]);
            let ghost_known = 2.0 * yp1 - 2.0 * ym1 + ym2; // P without the payload term
            let rhs = k2 * (ghost_known + ym2)
                + self.kappa * (2.0 * yn - p[t])
                + k1 * (yp1 + ym1)
                + k0 * yn
                + p1 * (p[t + 1] + p[t - 1])
                + p0 * p[t];
            let tip = rhs / (1.0 + self.kappa);
            x[t] = tip;
            x[t + 1] = 2.0 * tip - x[t - 1];
            x[1] = 0.0;

            // Hub.
            let s_new = if self.pinned {
                // Zero-order hold of the torque over the step.
                x[0] = -x[2] - torque * self.dx2_ei;
                (x[2] - x[0]) / (2.0 * self.dx)
            } else {
                let push = self.hub_gain * (torque + self.ei_dx2 * (c[2] + c[0]));
                let s_new = if self.friction_a > 0.0 || self.friction_beta > 0.0 {
                    let d_minus = self.s[2] - self.s[1];
                    let d = friction_increment(
                        d_minus,
                        d_minus + push,
                        self.friction_a,
                        self.friction_beta,
                    );
                    self.s[2] + d
                } else {
                    // The linear arm's row, as it always was (same bits).
                    2.0 * self.s[2] - self.s[1] + push
                };
                x[0] = x[2] - 2.0 * self.dx * s_new;
                s_new
            };
            self.s = [self.s[1], self.s[2], s_new];
            self.steps += 1;

            let w = tip - self.length * s_new;
            if !(w.is_finite() && tip.is_finite()) || w.abs() > RUNAWAY_LENGTHS * self.length {
                return Err(FdError::Diverged {
                    step: self.steps,
                    time: self.steps as f64 * self.dt,
                });
            }
        }
        // Rotate (j-1, j, j+1) ← (j, j+1, new): pointer swaps only.
        std::mem::swap(&mut self.y0, &mut self.y1); // (j, new, j+1)
        std::mem::swap(&mut self.y1, &mut self.y2); // (j, j+1, new)
        Ok(())
    }

    /// [`FdSolver::step`] once per torque, stopping at the first error.
    pub fn step_n(&mut self, torques: &[f64]) -> Result<(), FdError> {
        for &tau in torques {
            self.step(tau)?;
        }
        Ok(())
    }

    /// The seven outputs at [`FdSolver::time`], by central differences of
    /// the levels around it.
    pub fn outputs(&self) -> Outputs {
        let t = self.n + 1;
        let (dt, s) = (self.dt, self.s);
        let (a, b, c) = (self.y0[t], self.y1[t], self.y2[t]);
        Outputs {
            hub_angle: s[1],
            hub_velocity: (s[2] - s[0]) / (2.0 * dt),
            hub_acceleration: (s[2] - 2.0 * s[1] + s[0]) / (dt * dt),
            end_displacement: b,
            end_deflection: b - self.length * s[1],
            end_velocity: (c - a) / (2.0 * dt),
            end_acceleration: (c - 2.0 * b + a) / (dt * dt),
        }
    }

    /// Hub angle θ at [`FdSolver::time`], rad.
    pub fn hub_angle(&self) -> f64 {
        self.s[1]
    }

    /// Total displacement `y(x_i)`, i = 0..=n, at [`FdSolver::time`], m.
    ///
    /// # Panics
    /// If `total.len() != segments() + 1`.
    pub fn profile(&self, total: &mut [f64]) {
        assert_eq!(
            total.len(),
            self.n + 1,
            "profile buffer must hold n+1 points"
        );
        total.copy_from_slice(&self.y1[1..self.n + 2]);
    }
}

mod energy;
#[cfg(test)]
mod tests;
