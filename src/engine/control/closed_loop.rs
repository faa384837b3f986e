//! The stepped closed loop: [`ClosedLoop::new`] validates and builds the
//! solver, [`ClosedLoop::step_n`] advances a bounded number of FD steps (so
//! a page or a worker decides how much fits in a frame), and
//! [`ClosedLoop::finish`] returns the record and the figures (module docs of
//! `control` for the control law, timing and the runaway rule).
//!
//! FD step `j` (0-based) applies τ_j and produces level `j`'s outputs (the
//! solver's outputs lag its newest level by one step). A control update at
//! step `j` (every `k` steps, from j = 0) reads the outputs of level `j - 1`
//! (the rest state at j = 0).

use super::figures::FigureAccumulator;
use super::{
    ControlConfig, ControlError, ControlRun, EndFeedback, Impulses, ReferenceKind, ShaperKind,
    column_names, trajectory,
};
use crate::engine::data::DataSet;
use crate::engine::signal::resample::decimation_factor;
use crate::engine::sim::arm::{FdError, FdSolver, Outputs};
use crate::engine::sim::params::Setup;

/// A closed-loop run in progress.
#[derive(Clone, Debug)]
pub struct ClosedLoop {
    cfg: ControlConfig,
    solver: FdSolver,
    impulses: Impulses,
    shaper_frequency_hz: Option<f64>,
    move_end: f64,
    control_steps: usize,
    record_steps: usize,
    total_steps: usize,
    next: usize,
    torque: f64,
    last: Outputs,
    runaway_angle: f64,
    length: f64,
    acc: FigureAccumulator,
    columns: Vec<Vec<f64>>,
    updates: u64,
    saturated_updates: u64,
}

impl ClosedLoop {
    /// Validates `cfg` and builds the loop at rest on the arm of `setup`,
    /// for `setup.sim.duration` seconds.
    pub fn new(setup: &Setup, cfg: &ControlConfig) -> Result<ClosedLoop, ControlError> {
        cfg.validate()?;
        let solver = FdSolver::new(&setup.arm, setup.sim.segments, setup.sim.stability)
            .and_then(|s| s.with_hub(&setup.hub))
            .map_err(ControlError::Fd)?;
        let dt = solver.dt();
        let control_steps = decimation_factor(dt, cfg.control_period);
        let record_steps = match cfg.sample_period {
            None => control_steps,
            Some(t) => decimation_factor(dt, t),
        };
        let period = record_steps as f64 * dt;
        let duration = setup.sim.duration;
        let rows = ((duration / period + 1e-9).floor() as usize + 1).max(2);
        if rows as f64 > crate::engine::sim::params::MAX_ROWS {
            let f = super::control_field("sample-period").expect("known key");
            let mut e = f.out_of_range(period);
            e.setting.min = duration / crate::engine::sim::params::MAX_ROWS;
            return Err(ControlError::OutOfRange(e));
        }
        let total_steps = (rows - 1) * record_steps + 1;

        let (impulses, shaper_frequency_hz) = match cfg.shaper {
            ShaperKind::None => (Impulses::new(ShaperKind::None, 1.0, 0.0), None),
            kind => {
                let f = match cfg.shaper_frequency {
                    Some(f) => f,
                    None => super::held_hub_mode1(&setup.arm, cfg.kp).ok_or_else(|| {
                        let f = super::control_field("shaper-frequency").expect("known key");
                        ControlError::OutOfRange(f.out_of_range(f64::NAN))
                    })?,
                };
                (Impulses::new(kind, f, cfg.shaper_damping), Some(f))
            }
        };
        let move_time = match cfg.reference {
            ReferenceKind::Step => 0.0,
            _ => cfg.move_time,
        };
        let move_end = move_time + impulses.span();
        let acc = FigureAccumulator::new(
            cfg.target,
            move_end + cfg.settle_window,
            (total_steps - 1) as f64 * dt,
        );
        Ok(ClosedLoop {
            cfg: cfg.clone(),
            solver,
            impulses,
            shaper_frequency_hz,
            move_end,
            control_steps,
            record_steps,
            total_steps,
            next: 0,
            torque: 0.0,
            last: Outputs::default(),
            runaway_angle: (10.0 * cfg.target.abs()).max(2.0 * std::f64::consts::PI),
            length: setup.arm.length,
            acc,
            columns: (0..column_names().len())
                .map(|_| Vec::with_capacity(rows))
                .collect(),
            updates: 0,
            saturated_updates: 0,
        })
    }

    /// The shaped reference θ_s(t), rad.
    pub fn reference(&self, t: f64) -> f64 {
        let (kind, target, tm) = (self.cfg.reference, self.cfg.target, self.cfg.move_time);
        self.impulses.apply(t, |s| trajectory(kind, target, tm, s))
    }

    /// FD steps per control update.
    pub fn control_steps(&self) -> usize {
        self.control_steps
    }

    /// (FD steps done, FD steps in the run).
    pub fn progress(&self) -> (usize, usize) {
        (self.next, self.total_steps)
    }

    /// True when the run has reached its duration.
    pub fn is_done(&self) -> bool {
        self.next >= self.total_steps
    }

    fn diverged(&self, time: f64, what: String) -> ControlError {
        ControlError::Diverged {
            time,
            what,
            kp: self.cfg.kp,
            kd: self.cfg.kd,
            end_feedback: self.cfg.end_feedback,
            end_gain: self.cfg.end_gain,
            control_period: self.control_steps as f64 * self.solver.dt(),
        }
    }

    /// Advances at most `k` FD steps; `Ok(true)` once the run is complete.
    pub fn step_n(&mut self, k: usize) -> Result<bool, ControlError> {
        let dt = self.solver.dt();
        let stop = (self.next + k).min(self.total_steps);
        let (kp, kd, gain, limit, fb) = (
            self.cfg.kp,
            self.cfg.kd,
            self.cfg.end_gain,
            self.cfg.torque_limit,
            self.cfg.end_feedback,
        );
        while self.next < stop {
            let j = self.next;
            let t = j as f64 * dt;
            let r = self.reference(t);
            if j.is_multiple_of(self.control_steps) {
                let m = &self.last;
                let end = match fb {
                    EndFeedback::None => 0.0,
                    EndFeedback::Deflection => m.end_deflection,
                    EndFeedback::Acceleration => m.end_acceleration,
                };
                let u = kp * (r - m.hub_angle) - kd * m.hub_velocity - gain * end;
                self.updates += 1;
                if u.abs() > limit {
                    self.saturated_updates += 1;
                }
                self.torque = if u.is_nan() {
                    u
                } else {
                    u.clamp(-limit, limit)
                };
            }
            if let Err(e) = self.solver.step(self.torque) {
                let what = match e {
                    FdError::Diverged { .. } => "the FD solution became non-finite".to_string(),
                    other => other.to_string(),
                };
                return Err(self.diverged(t, what));
            }
            let out = self.solver.outputs();
            if !(out.hub_angle - r).is_finite() || (out.hub_angle - r).abs() > self.runaway_angle {
                let what = format!(
                    "hub angle error {:.3e} rad, more than {:.3} rad",
                    out.hub_angle - r,
                    self.runaway_angle
                );
                return Err(self.diverged(t, what));
            }
            if !out.end_deflection.is_finite() || out.end_deflection.abs() > self.length {
                let what = format!(
                    "end deflection {:.3e} m, more than the arm length {} m",
                    out.end_deflection, self.length
                );
                return Err(self.diverged(t, what));
            }
            self.acc
                .push(t, out.hub_angle, out.end_deflection, self.torque);
            if j.is_multiple_of(self.record_steps) {
                self.columns[0].push(self.torque);
                for (col, v) in self.columns[1..8].iter_mut().zip(out.to_array()) {
                    col.push(v);
                }
                self.columns[8].push(r);
            }
            self.last = out;
            self.next += 1;
        }
        Ok(self.is_done())
    }

    /// The record and the figures of the steps done so far.
    pub fn finish(self) -> ControlRun {
        let dt = self.solver.dt();
        let figures = self.acc.finish(self.updates, self.saturated_updates);
        let source = format!(
            "closed loop: PD kp {} N·m/rad, kd {} N·m·s/rad, {} reference to {} rad, shaper {}, end feedback {}",
            self.cfg.kp,
            self.cfg.kd,
            self.cfg.reference.key(),
            self.cfg.target,
            self.cfg.shaper.key(),
            self.cfg.end_feedback.key()
        );
        ControlRun {
            data: DataSet {
                names: column_names(),
                columns: self.columns,
                sample_period: self.record_steps as f64 * dt,
                source,
                name: "closed-loop run".into(),
                prepared: String::new(),
            },
            saturated: self.saturated_updates > 0,
            figures,
            fd_dt: dt,
            fd_steps: self.next,
            control_period: self.control_steps as f64 * dt,
            impulses: self.impulses,
            shaper_frequency_hz: self.shaper_frequency_hz,
            move_end: self.move_end,
        }
    }
}
