//! Causal anti-alias resampling from the FD step to the identification
//! sample period (docs/physics.md §4, "Sampling the run for identification").
//!
//! The sample period `T` is rounded to `k` whole FD steps (`T = kΔt`). For
//! `k ≥ 2` every channel passes the same causal 6th-order Butterworth
//! low-pass — three biquads designed for the FD rate `1/Δt` by the bilinear
//! transform with pre-warping — with cutoff `f_c = 0.7 · (1/(2T))`, then
//! every k-th sample is kept, starting with the first (t = 0). Components
//! above the new Nyquist frequency are attenuated by at least about 18 dB at
//! `1/(2T)` and 50 dB at `1/T`. `k = 1` passes the data through unfiltered.
//! The filter starts at rest, like the arm.
//!
//! For identification data filter the OUTPUTS only and hold the input over
//! each sample period (as `engine::sim::simulate` does): the samples of a
//! filtered input do not say what it did between samples, and the sampled
//! relation between a filtered input and the filtered outputs contains the
//! inverse of this filter's ZOH equivalent, whose sampling zeros lie outside
//! the unit circle near z = −1; least-squares ARX fits then carry real poles
//! at z ≈ −1.4 … −25 and every free run diverges (measured on the default
//! run; `tests/integration/identification.rs`). With a held input the
//! sampled relation is exactly the ZOH discretisation of filter × arm.

/// Order of the Butterworth low-pass (three biquads).
pub const ORDER: usize = 6;
/// Cutoff as a fraction of the new Nyquist frequency `1/(2T)`.
pub const CUTOFF_RATIO: f64 = 0.7;

const SECTIONS: usize = ORDER / 2;

/// One second-order section `(b0, b1, b2, a1, a2)`, `a0 = 1`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Biquad {
    b0: f64,
    b1: f64,
    b2: f64,
    a1: f64,
    a2: f64,
}

impl Biquad {
    /// Bilinear low-pass section of quality `q` with pre-warped `k = tan(π f_c/f_s)`.
    fn lowpass(k: f64, q: f64) -> Biquad {
        let k2 = k * k;
        let norm = 1.0 / (1.0 + k / q + k2);
        let b0 = k2 * norm;
        Biquad {
            b0,
            b1: 2.0 * b0,
            b2: b0,
            a1: 2.0 * (k2 - 1.0) * norm,
            a2: (1.0 - k / q + k2) * norm,
        }
    }
}

/// The number of whole FD steps per output sample: `round(T/Δt)`, at
/// least 1; `T = 0` means every FD step.
pub fn decimation_factor(fd_dt: f64, sample_period: f64) -> usize {
    let valid = sample_period > 0.0 && fd_dt > 0.0 && sample_period.is_finite();
    if !valid {
        return 1;
    }
    ((sample_period / fd_dt).round() as usize).max(1)
}

/// The streaming anti-alias filter and decimator for a fixed number of
/// channels. Feed one frame (all channels at one FD step) per
/// [`AntiAlias::push`].
#[derive(Clone, Debug)]
pub struct AntiAlias {
    factor: usize,
    fd_dt: f64,
    sections: [Biquad; SECTIONS],
    /// Direct form II transposed state, `[channel][section] = [s1, s2]`.
    state: Vec<[[f64; 2]; SECTIONS]>,
    count: u64,
}

impl AntiAlias {
    /// A filter for `channels` channels at the FD step `fd_dt` (s), keeping
    /// every `factor`-th sample (see [`decimation_factor`]).
    pub fn new(fd_dt: f64, factor: usize, channels: usize) -> AntiAlias {
        let factor = factor.max(1);
        let period = factor as f64 * fd_dt;
        let fc = CUTOFF_RATIO / (2.0 * period);
        let k = crate::engine::core::maths::tan(std::f64::consts::PI * fc * fd_dt);
        // Butterworth pole pairs at angles (2i+1)π/(2N) from the negative
        // real axis: Q_i = 1/(2 cos θ_i).
        let sections = std::array::from_fn(|i| {
            let theta = (2 * i + 1) as f64 * std::f64::consts::PI / (2 * ORDER) as f64;
            Biquad::lowpass(k, 1.0 / (2.0 * crate::engine::core::maths::cos(theta)))
        });
        AntiAlias {
            factor,
            fd_dt,
            sections,
            state: vec![[[0.0; 2]; SECTIONS]; channels],
            count: 0,
        }
    }

    /// FD steps per output sample.
    pub fn factor(&self) -> usize {
        self.factor
    }

    /// The output sample period `factor · Δt`, s.
    pub fn sample_period(&self) -> f64 {
        self.factor as f64 * self.fd_dt
    }

    /// The −3 dB cutoff in Hz, or `None` when the data pass unfiltered (factor 1).
    pub fn cutoff_hz(&self) -> Option<f64> {
        (self.factor > 1).then(|| CUTOFF_RATIO / (2.0 * self.sample_period()))
    }

    /// Filters one frame (`frame.len()` must equal the channel count) and
    /// writes the filtered values to `out`. Returns true when this frame is
    /// a kept sample (frames 0, k, 2k, …).
    ///
    /// # Panics
    /// If `frame` or `out` is not as long as the channel count.
    pub fn push(&mut self, frame: &[f64], out: &mut [f64]) -> bool {
        assert_eq!(
            frame.len(),
            self.state.len(),
            "frame length must equal the channel count"
        );
        assert_eq!(
            out.len(),
            self.state.len(),
            "output length must equal the channel count"
        );
        let keep = self.count.is_multiple_of(self.factor as u64);
        self.count += 1;
        if self.factor == 1 {
            out.copy_from_slice(frame);
            return true;
        }
        for ((&x, y), st) in frame.iter().zip(out.iter_mut()).zip(self.state.iter_mut()) {
            let mut v = x;
            for (sec, s) in self.sections.iter().zip(st.iter_mut()) {
                let w = sec.b0 * v + s[0];
                s[0] = sec.b1 * v - sec.a1 * w + s[1];
                s[1] = sec.b2 * v - sec.a2 * w;
                v = w;
            }
            *y = v;
        }
        keep
    }
}

/// Resamples equally long `columns` (at the FD step `fd_dt`) by `factor`
/// with the same anti-alias filter on every column. Row `r` of the result
/// is the filtered value at FD step `r·factor`.
pub fn resample(columns: &[Vec<f64>], fd_dt: f64, factor: usize) -> Vec<Vec<f64>> {
    let channels = columns.len();
    let len = columns.iter().map(Vec::len).min().unwrap_or(0);
    let mut filter = AntiAlias::new(fd_dt, factor, channels);
    let rows = len.div_ceil(filter.factor());
    let mut result = vec![Vec::with_capacity(rows); channels];
    let mut frame = vec![0.0; channels];
    let mut out = vec![0.0; channels];
    for k in 0..len {
        for (f, col) in frame.iter_mut().zip(columns) {
            *f = col[k];
        }
        if filter.push(&frame, &mut out) {
            for (r, &v) in result.iter_mut().zip(&out) {
                r.push(v);
            }
        }
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Steady-state gain of the filter for a sine of `f` Hz at FD step `dt`.
    fn gain(dt: f64, factor: usize, f: f64) -> f64 {
        let mut aa = AntiAlias::new(dt, factor, 1);
        let n = (40.0 / (f * dt)) as usize; // 40 periods
        let mut peak = 0.0f64;
        let mut out = [0.0];
        for k in 0..n {
            let x = (2.0 * std::f64::consts::PI * f * k as f64 * dt).sin();
            aa.push(&[x], &mut out);
            if k > n / 2 {
                peak = peak.max(out[0].abs());
            }
        }
        peak
    }

    #[test]
    fn butterworth_magnitude() {
        // FD step 0.25 ms, T = 5 ms: Nyquist 100 Hz, f_c = 70 Hz.
        let (dt, k) = (2.5e-4, 20);
        assert!((gain(dt, k, 7.0) - 1.0).abs() < 1e-3);
        // |H(f_c)| = 1/√2 (pre-warped bilinear keeps the cutoff exact).
        assert!((gain(dt, k, 70.0) - std::f64::consts::FRAC_1_SQRT_2).abs() < 2e-3);
        // Analog Butterworth at 100/70: 1/sqrt(1 + 1.4286^12) = 0.117; the
        // bilinear map only adds attenuation.
        assert!(gain(dt, k, 100.0) < 0.118);
        assert!(gain(dt, k, 200.0) < 0.0032);
    }

    #[test]
    fn dc_passes_and_first_sample_kept() {
        let cols = vec![vec![1.0; 2000], vec![0.0; 2000]];
        let r = resample(&cols, 1e-4, 10);
        assert_eq!(r[0].len(), 200);
        assert!((r[0][199] - 1.0).abs() < 1e-9);
        assert!(r[1].iter().all(|&v| v == 0.0));
    }

    #[test]
    fn factor_one_is_the_identity() {
        let cols = vec![vec![1.0, -2.0, 3.5]];
        assert_eq!(resample(&cols, 1e-3, 1), cols);
        assert_eq!(decimation_factor(1e-3, 0.0), 1);
        assert_eq!(decimation_factor(2.4e-4, 0.005), 21);
    }
}
