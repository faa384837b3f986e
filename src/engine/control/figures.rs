//! Figures of merit of one closed-loop run, accumulated online at every FD
//! step (the full resolution, independent of the recording period).
//!
//! With θ the hub angle, `target` the commanded final angle and `w` the end
//! deflection `w(L) = y(L) - Lθ`:
//! - rise time: from the first time θ reaches 10 % of the target to the first
//!   time it reaches 90 % (s);
//! - settling time: the last time |θ - target| exceeds 2 % of |target|,
//!   i.e. the time from which θ stays in the band until the run ends (s;
//!   `None` if θ is outside the band at the end of the run);
//! - overshoot: `100 (max θ - target)/target` %, at least 0, measured in
//!   the direction of the move, and the peak time where that maximum occurs;
//! - residual vibration: the peak |w(L)| from `move end + settle window` to
//!   the end of the run (m), where `move end` is the move time (0 for a
//!   step) plus the shaper's span; `None` if that window is empty;
//! - peak |torque| (N·m) and the fraction of control updates whose demand
//!   exceeded the torque limit;
//! - steady-state error: `target - mean θ` over the last 10 % of the run (rad).
//!
//! The relative figures (rise, settling, overshoot) are `None` for a zero target.
//! The residual's frequency and damping ratio are estimated from its
//! upward zero crossings (mean period) and the decay of the peaks between
//! them (logarithmic decrement `δ`, `ζ = δ/sqrt(4π² + δ²)`): what the
//! shaper should be tuned to.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Figures of merit of a run (module docs for the definitions). `None`
/// stands for "not defined / not reached" (JSON `null`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Figures {
    /// 10–90 % rise time of the hub angle, s.
    pub rise_time: Option<f64>,
    /// 2 % settling time of the hub angle, s.
    pub settling_time: Option<f64>,
    /// Overshoot of the hub angle beyond the target, %.
    pub overshoot_percent: Option<f64>,
    /// Time of the hub angle's peak, s.
    pub peak_time: Option<f64>,
    /// Start of the residual window (move end + settle window), s.
    pub residual_from: f64,
    /// Peak |end deflection| in the residual window, m.
    pub residual_vibration: Option<f64>,
    /// Frequency of the residual end deflection, Hz (zero crossings).
    pub residual_frequency_hz: Option<f64>,
    /// Damping ratio of the residual end deflection (peak decay).
    pub residual_damping: Option<f64>,
    /// Peak |end deflection| over the whole run, m.
    pub peak_deflection: f64,
    /// Peak |torque| applied, N·m.
    pub peak_torque: f64,
    /// Fraction of control updates that hit the torque limit, 0..=1.
    pub saturated_fraction: f64,
    /// `target - mean hub angle` over the last 10 % of the run, rad.
    pub steady_state_error: f64,
}

/// Online accumulator of [`Figures`]. No allocation per step except the
/// residual's peak list, which grows once per vibration cycle.
#[derive(Clone, Debug)]
pub(crate) struct FigureAccumulator {
    target: f64,
    residual_from: f64,
    final_from: f64,
    t10: Option<f64>,
    t90: Option<f64>,
    last_outside: Option<f64>,
    outside_at_end: bool,
    peak: f64,
    peak_time: f64,
    residual: Option<f64>,
    peak_deflection: f64,
    peak_torque: f64,
    final_sum: f64,
    final_count: u64,
    // Residual mode estimate.
    prev_w: Option<(f64, f64)>,
    first_up: Option<f64>,
    last_up: Option<f64>,
    ups: u32,
    cycle_peak: f64,
    cycle_peaks: Vec<f64>,
}

impl FigureAccumulator {
    /// `residual_from`: start of the residual window, s; `duration`: end of the run, s.
    pub fn new(target: f64, residual_from: f64, duration: f64) -> FigureAccumulator {
        FigureAccumulator {
            target,
            residual_from,
            final_from: 0.9 * duration,
            t10: None,
            t90: None,
            last_outside: None,
            outside_at_end: false,
            peak: f64::NEG_INFINITY,
            peak_time: 0.0,
            residual: None,
            peak_deflection: 0.0,
            peak_torque: 0.0,
            final_sum: 0.0,
            final_count: 0,
            prev_w: None,
            first_up: None,
            last_up: None,
            ups: 0,
            cycle_peak: 0.0,
            cycle_peaks: Vec::with_capacity(64),
        }
    }

    /// One FD level: time t (s), hub angle θ (rad), end deflection w (m), torque τ (N·m).
    pub fn push(&mut self, t: f64, theta: f64, w: f64, tau: f64) {
        self.peak_torque = self.peak_torque.max(tau.abs());
        self.peak_deflection = self.peak_deflection.max(w.abs());
        if t >= self.final_from {
            self.final_sum += theta;
            self.final_count += 1;
        }
        if self.target != 0.0 {
            // Progress in the direction of the move: 0 at rest, 1 at the target.
            let p = theta / self.target;
            if self.t10.is_none() && p >= 0.1 {
                self.t10 = Some(t);
            }
            if self.t90.is_none() && p >= 0.9 {
                self.t90 = Some(t);
            }
            let outside = (p - 1.0).abs() > 0.02;
            if outside {
                self.last_outside = Some(t);
            }
            self.outside_at_end = outside;
            if p > self.peak {
                self.peak = p;
                self.peak_time = t;
            }
        }
        if t >= self.residual_from {
            self.residual = Some(self.residual.unwrap_or(0.0).max(w.abs()));
            if let Some((prev_t, prev)) = self.prev_w
                && prev < 0.0
                && w >= 0.0
            {
                // Linear interpolation of the crossing inside the step.
                let tc = prev_t + (t - prev_t) * (-prev) / (w - prev);
                self.ups += 1;
                self.first_up.get_or_insert(tc);
                self.last_up = Some(tc);
                if self.ups >= 2 {
                    self.cycle_peaks.push(self.cycle_peak);
                }
                self.cycle_peak = 0.0;
            }
            self.cycle_peak = self.cycle_peak.max(w);
            self.prev_w = Some((t, w));
        }
    }

    /// The figures; `updates` and `saturated_updates` count control updates.
    pub fn finish(&self, updates: u64, saturated_updates: u64) -> Figures {
        let relative = self.target != 0.0;
        let (freq, damping) = self.residual_mode();
        Figures {
            rise_time: match (self.t10, self.t90) {
                (Some(a), Some(b)) => Some(b - a),
                _ => None,
            },
            settling_time: (relative && !self.outside_at_end)
                .then(|| self.last_outside.unwrap_or(0.0)),
            overshoot_percent: relative.then(|| 100.0 * (self.peak - 1.0).max(0.0)),
            peak_time: relative.then_some(self.peak_time),
            residual_from: self.residual_from,
            residual_vibration: self.residual,
            residual_frequency_hz: freq,
            residual_damping: damping,
            peak_deflection: self.peak_deflection,
            peak_torque: self.peak_torque,
            saturated_fraction: if updates == 0 {
                0.0
            } else {
                saturated_updates as f64 / updates as f64
            },
            steady_state_error: if self.final_count == 0 {
                0.0
            } else {
                self.target - self.final_sum / self.final_count as f64
            },
        }
    }

    /// Frequency (Hz) from the mean period between upward zero crossings,
    /// damping ratio from the decay of the per-cycle peaks.
    fn residual_mode(&self) -> (Option<f64>, Option<f64>) {
        let freq = match (self.first_up, self.last_up) {
            (Some(a), Some(b)) if self.ups >= 2 && b > a => Some((self.ups - 1) as f64 / (b - a)),
            _ => None,
        };
        let p = &self.cycle_peaks;
        let damping = if p.len() >= 2 && p[0] > 0.0 && p[p.len() - 1] > 0.0 {
            let delta = (p[0] / p[p.len() - 1]).ln() / (p.len() - 1) as f64;
            Some(delta / (4.0 * PI * PI + delta * delta).sqrt())
        } else {
            None
        };
        (freq, damping)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn second_order_step_figures_match_theory() {
        // θ(t) of an underdamped second-order step, sampled finely.
        let (wn, z, target) = (2.0 * PI, 0.3, 0.5);
        let wd = wn * (1.0f64 - z * z).sqrt();
        let phi = (z / (1.0f64 - z * z).sqrt()).atan();
        let theta = |t: f64| {
            target * (1.0 - (-z * wn * t).exp() * ((wd * t).cos() + phi.tan() * (wd * t).sin()))
        };
        let dt = 1e-5;
        let mut acc = FigureAccumulator::new(target, 1.0, 6.0);
        // A decaying 5 Hz oscillation with ζ = 0.02 as the "deflection".
        let (fw, zw) = (5.0, 0.02);
        let ww = 2.0 * PI * fw;
        let wwd = ww * (1.0f64 - zw * zw).sqrt();
        for k in 0..=600_000 {
            let t = k as f64 * dt;
            let w = 1e-3 * (-zw * ww * t).exp() * (wwd * t).sin();
            acc.push(t, theta(t), w, 0.1);
        }
        let f = acc.finish(10, 2);
        let os = 100.0 * (-z * PI / (1.0 - z * z).sqrt()).exp();
        assert!((f.overshoot_percent.unwrap() - os).abs() < 1e-3, "{f:?}");
        assert!((f.peak_time.unwrap() - PI / wd).abs() < 2e-5);
        assert!(f.rise_time.unwrap() > 0.0 && f.settling_time.unwrap() > 1.0);
        assert!(f.steady_state_error.abs() < 1e-4);
        assert!((f.residual_frequency_hz.unwrap() - fw * (1.0 - zw * zw).sqrt()).abs() < 1e-3);
        assert!((f.residual_damping.unwrap() - zw).abs() < 1e-3, "{f:?}");
        assert_eq!(f.saturated_fraction, 0.2);
        assert_eq!(f.peak_torque, 0.1);
    }
}
