//! The single-link flexible arm: its physical parameters, the simulation
//! settings, the finite-difference solver ([`FdSolver`]) and the analytic
//! natural frequencies ([`natural_frequencies`]) and the scheme's own
//! ([`scheme_modes`], the eigenvalues of its one-step transition matrix);
//! the hub's friction and drive limits ([`Hub`], off by default).
//!
//! Model (docs/physics.md): a pinned-free Euler-Bernoulli beam of length `L` with
//! hub inertia `I_h` and tip payload `M_p`, driven by a hub torque `τ`:
//!
//! ```text
//! EI y_xxxx + m y_tt - D_s y_xxt = 0,    y(0,t) = 0,
//! I_h y_xtt(0,t) - EI y_xx(0,t) = τ,     EI y_xx(L,t) = 0,   M_p y_tt(L,t) = EI y_xxx(L,t)
//! ```
//!
//! with `m = ρ·width·thickness` (kg/m, mass per unit LENGTH) and
//! `I = width·thickness³/12` (m⁴). All quantities are SI.

mod fd;
mod hub;
mod modes;
mod stencil;
mod transition;

pub use fd::{
    FdError, FdSolver, HUB_LIMIT_MARGIN, MAX_SEGMENTS, Outputs, friction_label, hub_inertia_limit,
    stability_limit,
};
pub use hub::{Hub, friction_increment};
pub use modes::{MAX_MODES, eigenvalues, frequency_equation, natural_frequencies};
pub use transition::{RIGID_BELOW_HZ, scheme_frequencies, scheme_modes};

use serde::{Deserialize, Serialize};

/// Physical parameters of the arm, SI units. `Default` is the Sheffield rig
/// of docs/physics.md ([`ArmParams::sheffield`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArmParams {
    /// Beam length `L` from the hub axis to the tip, m (Sheffield: 0.96).
    pub length: f64,
    /// Beam width (the stiff, vertical dimension), m (Sheffield: 19.008e-3).
    pub width: f64,
    /// Beam thickness (the bending dimension), m (Sheffield: 3.2004e-3).
    pub thickness: f64,
    /// Hub inertia `I_h` about the hub axis, kg·m² (Sheffield: 5.8598e-4).
    /// Zero makes the hub a frictionless pin with no inertia.
    pub hub_inertia: f64,
    /// Tip payload mass `M_p`, kg (Sheffield: 0).
    pub payload: f64,
    /// Structural damping `D_s` of the `-D_s y_xxt` term, N·s (Sheffield: 0).
    pub damping: f64,
    /// Young's modulus `E`, Pa (aluminium: 71e9).
    pub youngs_modulus: f64,
    /// Mass density `ρ` per unit VOLUME, kg/m³ (aluminium: 2710).
    pub density: f64,
}

impl ArmParams {
    /// The University of Sheffield aluminium rig used by SCEFMAS.
    pub fn sheffield() -> ArmParams {
        ArmParams {
            length: 0.96,
            width: 19.008e-3,
            thickness: 3.2004e-3,
            hub_inertia: 5.8598e-4,
            payload: 0.0,
            damping: 0.0,
            youngs_modulus: 71e9,
            density: 2710.0,
        }
    }

    /// The fields in declaration order (`params::ARM_KEYS`): length, width,
    /// thickness, hub inertia, payload, damping, E, ρ.
    pub fn to_array(&self) -> [f64; 8] {
        [
            self.length,
            self.width,
            self.thickness,
            self.hub_inertia,
            self.payload,
            self.damping,
            self.youngs_modulus,
            self.density,
        ]
    }

    /// The arm of [`ArmParams::to_array`]'s list.
    pub fn from_array(v: [f64; 8]) -> ArmParams {
        ArmParams {
            length: v[0],
            width: v[1],
            thickness: v[2],
            hub_inertia: v[3],
            payload: v[4],
            damping: v[5],
            youngs_modulus: v[6],
            density: v[7],
        }
    }

    /// Mass per unit length `m = ρ·width·thickness`, kg/m.
    pub fn mass_per_length(&self) -> f64 {
        self.density * self.width * self.thickness
    }

    /// Second moment of area `I = width·thickness³/12`, m⁴.
    pub fn second_moment(&self) -> f64 {
        self.width * self.thickness.powi(3) / 12.0
    }

    /// Flexural rigidity `EI`, N·m².
    pub fn flexural_rigidity(&self) -> f64 {
        self.youngs_modulus * self.second_moment()
    }

    /// Moment of inertia of the whole arm about the hub axis when rigid:
    /// `I_h + m L³/3 + M_p L²`, kg·m² (the rigid-body mode's inertia).
    pub fn rigid_inertia(&self) -> f64 {
        let l = self.length;
        self.hub_inertia + self.mass_per_length() * l.powi(3) / 3.0 + self.payload * l * l
    }
}

impl Default for ArmParams {
    fn default() -> ArmParams {
        ArmParams::sheffield()
    }
}

/// Settings of one FD run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimParams {
    /// Simulated time, s (default 5).
    pub duration: f64,
    /// Number of beam segments `n` (grid `Δx = L/n`), 4..=200 (default 20).
    pub segments: usize,
    /// Stability factor `λ = c = EI Δt²/(m Δx⁴)`; sets `Δt` (default 0.25,
    /// the largest stable value without damping).
    pub stability: f64,
    /// Output sample period, s (default 0.005). Rounded to whole FD steps;
    /// the data pass a causal anti-alias filter first. `0` = every FD step,
    /// unfiltered.
    pub sample_period: f64,
}

impl Default for SimParams {
    fn default() -> SimParams {
        SimParams {
            duration: 5.0,
            segments: 20,
            stability: 0.25,
            sample_period: 0.005,
        }
    }
}
