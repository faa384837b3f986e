//! One open-loop FD run of the arm: the excitation drives [`FdSolver`]; the
//! seven outputs pass a causal anti-alias filter ([`AntiAlias`]) and are
//! kept every `k = round(T/Δt)` steps (T = the sample period; `T = 0` keeps
//! every step unfiltered), into a [`DataSet`] with the columns [`SIGNALS`];
//! the beam shape `y(x, t)` is recorded (unfiltered) for the 3D view.
//!
//! Row `r` is at `t_r = r·kΔt` (first row at t = 0): the torque applied at
//! that FD level and the (filtered) outputs of that level.
//!
//! **The torque is a zero-order hold at the sample period** (for `k ≥ 2`):
//! the excitation is generated at `T` (its pulse width / PRBS clock rounded
//! to whole sample periods), each value is held over the `k` FD steps of
//! `[t_r, t_{r+1})`, as a DAC would, and the torque column is that held value,
//! unfiltered. The sampled relation from torque to output is then exactly
//! the ZOH discretisation of (anti-alias filter × arm), a finite-order,
//! stable-or-marginal linear system that an ARX of enough order represents
//! (delay 1). Why not filter the torque too, as the outputs: the samples of
//! a filtered torque do not tell what it did between samples, and the
//! sampled relation between filtered torque and filtered output contains
//! the inverse of the filter's ZOH equivalent, whose sampling zeros lie
//! outside the unit circle near z = −1. Least squares then finds that
//! inverse — real poles at z ≈ −1.4 … −25 — and every free run diverges
//! although one-step fits exceed 99 % (measured on the default run: ARX
//! 8/8 to 16/16 all diverge with a filtered torque; with the held torque
//! 10/10 reaches a 99.7 % test free-run fit on end acceleration).

use crate::engine::data::{DataSet, SIGNALS};
use crate::engine::signal::resample::decimation_factor;
use crate::engine::signal::{AntiAlias, Excitation, ExcitationKind};
use crate::engine::sim::arm::{FdError, FdSolver, natural_frequencies};
use crate::engine::sim::params::Setup;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Most rows of the recorded surface (the 3D view needs no more).
pub const MAX_SURFACE_ROWS: usize = 2000;

/// Number of analytic modes reported with a run.
pub const MODES_REPORTED: usize = 5;

/// The beam's motion: total displacement `y` and elastic deflection
/// `w = y - xθ` at the grid points, over time.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Surface {
    /// Grid positions `x_i = iL/n`, i = 0..=n, m.
    pub x: Vec<f64>,
    /// Times of the rows, s.
    pub times: Vec<f64>,
    /// Total displacement, row-major `[time][x]`, m.
    pub total: Vec<f64>,
    /// Elastic deflection `w = y - xθ`, row-major `[time][x]`, m.
    pub elastic: Vec<f64>,
}

impl Surface {
    /// Number of time rows.
    pub fn rows(&self) -> usize {
        self.times.len()
    }

    /// Total displacement of row `r` (n+1 values).
    pub fn total_row(&self, r: usize) -> &[f64] {
        let w = self.x.len();
        &self.total[r * w..(r + 1) * w]
    }

    /// Elastic deflection of row `r` (n+1 values).
    pub fn elastic_row(&self, r: usize) -> &[f64] {
        let w = self.x.len();
        &self.elastic[r * w..(r + 1) * w]
    }
}

/// The result of [`simulate`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Simulation {
    /// Torque and outputs at the sample period (columns [`SIGNALS`]).
    pub data: DataSet,
    /// The beam's motion, at most [`MAX_SURFACE_ROWS`] rows.
    pub surface: Surface,
    /// The FD step Δt, s.
    pub fd_dt: f64,
    /// FD steps taken.
    pub fd_steps: usize,
    /// FD steps per output row.
    pub decimation: usize,
    /// The anti-alias cutoff, Hz (`None` when unfiltered).
    pub cutoff_hz: Option<f64>,
    /// The first analytic natural frequencies of the arm, Hz.
    pub modes_hz: Vec<f64>,
}

/// Why a simulation failed.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// The FD solver refused the settings or diverged.
    Fd(FdError),
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Fd(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for SimError {}

impl From<FdError> for SimError {
    fn from(e: FdError) -> SimError {
        SimError::Fd(e)
    }
}

/// Runs the FD simulation of `setup` (validate it with
/// [`Setup::from_text`] first; the solver re-checks its own limits).
pub fn simulate(setup: &Setup) -> Result<Simulation, SimError> {
    let mut run = Simulator::new(setup)?;
    while !run.advance(usize::MAX)? {}
    Ok(run.finish())
}

/// [`simulate`] in installments, so a caller can run a long simulation a
/// few milliseconds at a time (the page does, between frames) and show its
/// progress. The result is the same, bit for bit, however it is divided.
#[derive(Debug)]
pub struct Simulator {
    setup: Setup,
    solver: FdSolver,
    /// FD steps per output row.
    factor: usize,
    /// The torque samples, each held over `factor` FD steps (kept at the
    /// sample period, not per FD step: a long run would need gigabytes).
    torque: Vec<f64>,
    /// FD steps in all.
    steps: usize,
    /// The next FD step to take (index into `torque`).
    next: usize,
    /// Record the surface every this many output rows.
    surface_every: usize,
    surface: Surface,
    profile: Vec<f64>,
    filter: AntiAlias,
    columns: Vec<Vec<f64>>,
}

impl Simulator {
    /// Prepares the run (the solver, the torque, the buffers); takes no step.
    pub fn new(setup: &Setup) -> Result<Simulator, SimError> {
        let solver = FdSolver::new(&setup.arm, setup.sim.segments, setup.sim.stability)?
            .with_hub(&setup.hub)?;
        let dt = solver.dt();
        let n = solver.segments();
        let factor = decimation_factor(dt, setup.sim.sample_period);
        let period = factor as f64 * dt;
        // Rows at t = 0, T, …, ≤ duration (at least two).
        let rows = ((setup.sim.duration / period + 1e-9).floor() as usize + 1).max(2);
        // Output level r·k needs step r·k + 1 (central differences).
        let steps = (rows - 1) * factor + 1;
        let torque = held_torque(&setup.excitation, dt, factor, rows, steps);
        debug_assert!(torque.len() * factor >= steps);

        let surface_every = rows.div_ceil(MAX_SURFACE_ROWS);
        let surface_rows = rows.div_ceil(surface_every);
        let x: Vec<f64> = (0..=n)
            .map(|i| i as f64 * setup.arm.length / n as f64)
            .collect();
        let surface = Surface {
            x,
            times: Vec::with_capacity(surface_rows),
            total: Vec::with_capacity(surface_rows * (n + 1)),
            elastic: Vec::with_capacity(surface_rows * (n + 1)),
        };
        Ok(Simulator {
            setup: *setup,
            solver,
            factor,
            torque,
            steps,
            next: 0,
            surface_every,
            surface,
            profile: vec![0.0; n + 1],
            // The outputs only: the torque column is the held torque itself.
            filter: AntiAlias::new(dt, factor, SIGNALS.len() - 1),
            columns: (0..SIGNALS.len())
                .map(|_| Vec::with_capacity(rows))
                .collect(),
        })
    }

    /// FD steps taken and in all.
    pub fn progress(&self) -> (usize, usize) {
        (self.next, self.steps)
    }

    /// Point updates (segments × steps) of the whole run: its cost.
    pub fn point_updates(&self) -> f64 {
        self.steps as f64 * self.solver.segments() as f64
    }

    /// Takes up to `max_steps` more FD steps; `Ok(true)` once all are taken.
    /// A divergence stops the run with its error.
    pub fn advance(&mut self, max_steps: usize) -> Result<bool, SimError> {
        let end = self.next.saturating_add(max_steps).min(self.steps);
        let mut filtered = [0.0; SIGNALS.len() - 1];
        let record_every = self.factor * self.surface_every;
        for j in self.next..end {
            let tau = self.torque[j / self.factor];
            self.solver.step(tau)?;
            if self
                .filter
                .push(&self.solver.outputs().to_array(), &mut filtered)
            {
                self.columns[0].push(tau);
                for (col, &v) in self.columns[1..].iter_mut().zip(&filtered) {
                    col.push(v);
                }
            }
            if j % record_every == 0 {
                self.record_surface();
            }
        }
        self.next = end;
        Ok(self.next == self.steps)
    }

    fn record_surface(&mut self) {
        let surface = &mut self.surface;
        self.solver.profile(&mut self.profile);
        let theta = self.solver.hub_angle();
        surface.times.push(self.solver.time());
        surface.total.extend_from_slice(&self.profile);
        surface.elastic.extend(
            self.profile
                .iter()
                .zip(&surface.x)
                .map(|(y, x)| y - x * theta),
        );
    }

    /// The result. Call it once [`Simulator::advance`] returned `Ok(true)`;
    /// earlier, the data hold the rows simulated so far.
    pub fn finish(self) -> Simulation {
        let (setup, dt, n) = (&self.setup, self.solver.dt(), self.solver.segments());
        let period = self.factor as f64 * dt;
        let e = &setup.excitation;
        let mut source = format!(
            "FD simulation: {} s, n = {n}, λ = {}, Δt = {dt:.4e} s, sample period {period:.4e} s; {} torque held over the sample period, amplitude {} N·m, pulse width {} s ({:.4e} s used), seed {}",
            setup.sim.duration,
            setup.sim.stability,
            e.kind.label(),
            e.amplitude,
            e.pulse_width,
            held_pulse_width(e.pulse_width, dt, self.factor),
            e.seed
        );
        // The designed inputs' band (their only settings beyond the peak).
        let b = &e.band;
        match e.kind {
            ExcitationKind::Chirp | ExcitationKind::LogChirp => {
                source.push_str(&format!(", band {}–{} Hz", b.low, b.high));
            }
            ExcitationKind::Multisine => source.push_str(&format!(
                ", band {}–{} Hz, {} lines, {} periods",
                b.low, b.high, b.lines, b.periods
            )),
            _ => {}
        }
        let hub = &setup.hub;
        if !hub.is_linear() {
            // The torque column is the command; say what the hub made of it.
            source.push_str(&format!(
                "; hub: Coulomb friction {} N·m, viscous friction {} N·m·s, motor torque limit {} N·m, dead zone {} N·m (the torque column is the command, before the drive)",
                hub.coulomb_friction, hub.viscous_friction, hub.torque_limit, hub.dead_zone
            ));
        }
        // Short enough for a table cell; what tells two runs apart most often.
        let name = format!(
            "simulation ({} seed {}, {} s, payload {} kg)",
            e.kind.key(),
            e.seed,
            setup.sim.duration,
            setup.arm.payload
        );
        Simulation {
            data: DataSet {
                names: SIGNALS.iter().map(|s| s.to_string()).collect(),
                columns: self.columns,
                sample_period: period,
                source,
                name,
                prepared: String::new(),
            },
            surface: self.surface,
            fd_dt: dt,
            fd_steps: self.steps,
            decimation: self.factor,
            cutoff_hz: self.filter.cutoff_hz(),
            modes_hz: natural_frequencies(&setup.arm, MODES_REPORTED),
        }
    }
}

/// The pulse width actually used: rounded to whole sample periods `kΔt`
/// (at least one) when `k ≥ 2`, else as given (the excitation itself rounds
/// to whole FD steps).
pub fn held_pulse_width(pulse_width: f64, fd_dt: f64, factor: usize) -> f64 {
    if factor < 2 {
        return pulse_width;
    }
    let period = factor as f64 * fd_dt;
    let periods = if pulse_width.is_finite() {
        (pulse_width / period).round().max(1.0)
    } else {
        1.0
    };
    periods * period
}

/// The torque samples, `samples[j / factor]` being the torque at FD step
/// `j`: for `factor ≥ 2` the excitation generated at the sample period
/// (pulse width from [`held_pulse_width`]), one sample per row; for
/// `factor = 1` the excitation at the FD step, one per step.
fn held_torque(e: &Excitation, fd_dt: f64, factor: usize, rows: usize, steps: usize) -> Vec<f64> {
    if factor < 2 {
        return e.generate(fd_dt, steps);
    }
    let held = Excitation {
        pulse_width: held_pulse_width(e.pulse_width, fd_dt, factor),
        ..*e
    };
    held.generate(factor as f64 * fd_dt, rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_run_shape() {
        let sim = simulate(&Setup::default()).unwrap();
        let k = sim.decimation;
        assert_eq!(k, 21); // round(5 ms / 0.2436 ms)
        assert_eq!(sim.data.len(), (5.0 / sim.data.sample_period) as usize + 1);
        assert_eq!(sim.data.names, SIGNALS);
        assert!(sim.surface.rows() <= MAX_SURFACE_ROWS);
        assert_eq!(sim.surface.total.len(), sim.surface.rows() * 21);
        assert_eq!(sim.surface.times[0], 0.0);
        assert!(sim.data.columns.iter().flatten().all(|v| v.is_finite()));
        // Elastic deflection at the hub is zero, at the tip it is the output's.
        assert!(sim.surface.elastic_row(3)[0].abs() < 1e-15);
    }

    #[test]
    fn installments_give_the_same_run() {
        let mut setup = Setup::default();
        setup.sim.duration = 1.0;
        let whole = simulate(&setup).unwrap();
        let mut run = Simulator::new(&setup).unwrap();
        let mut calls = 0;
        while !run.advance(777).unwrap() {
            calls += 1;
            let (done, total) = run.progress();
            assert!(done < total && done == 777 * calls);
        }
        assert!(calls > 3);
        assert_eq!(run.finish(), whole);
    }

    #[test]
    fn torque_is_held_over_each_sample_period() {
        let mut setup = Setup::default();
        setup.sim.duration = 0.5;
        let sim = simulate(&setup).unwrap();
        let (k, dt) = (sim.decimation, sim.fd_dt);
        // 10 ms at T = 21Δt = 5.1158 ms rounds to two sample periods.
        assert_eq!(held_pulse_width(0.01, dt, k), 2.0 * k as f64 * dt);
        let tau = sim.data.column("torque").unwrap();
        // The column is the torque the FD run applied over [t_r, t_r+1):
        // the PRBS of clock 2T generated at T, unfiltered.
        let e = Excitation {
            pulse_width: 2.0 * k as f64 * dt,
            ..setup.excitation
        };
        assert_eq!(tau, e.generate(k as f64 * dt, tau.len()).as_slice());
        // Composite PRBS levels only (±A, ±2A/3, ±A/3, 0), changing only
        // at even rows (the fast register's clock is two samples).
        let a = setup.excitation.amplitude;
        for (r, w) in tau.windows(2).enumerate() {
            let level = w[1] / (a / 6.0);
            assert!((level - level.round()).abs() < 1e-9, "{}", w[1]);
            if r % 2 == 0 {
                assert_eq!(w[0], w[1], "row {r}");
            }
        }
        // The outputs are those of the arm driven by the held torque, through
        // the anti-alias filter, kept every k-th step.
        let mut solver = FdSolver::new(&setup.arm, 20, 0.25).unwrap();
        let mut filter = AntiAlias::new(dt, k, SIGNALS.len() - 1);
        let mut out = [0.0; SIGNALS.len() - 1];
        let mut r = 0;
        for j in 0..sim.fd_steps {
            solver.step(tau[j / k]).unwrap();
            if filter.push(&solver.outputs().to_array(), &mut out) {
                for (col, v) in sim.data.columns[1..].iter().zip(out) {
                    assert_eq!(col[r].to_bits(), v.to_bits(), "row {r}");
                }
                r += 1;
            }
        }
        assert_eq!(r, tau.len());
    }

    #[test]
    fn unfiltered_rows_are_the_solver_outputs() {
        let mut setup = Setup::default();
        setup.sim.duration = 0.05;
        setup.sim.sample_period = 0.0;
        let sim = simulate(&setup).unwrap();
        let mut solver = FdSolver::new(&setup.arm, 20, 0.25).unwrap();
        let torque = setup.excitation.generate(sim.fd_dt, sim.fd_steps);
        for (r, &tau) in torque.iter().enumerate() {
            solver.step(tau).unwrap();
            let o = solver.outputs().to_array();
            assert_eq!(sim.data.columns[0][r], tau);
            for (col, v) in sim.data.columns[1..].iter().zip(o) {
                assert_eq!(col[r].to_bits(), v.to_bits());
            }
        }
    }
}
