//! Initial weights of the NARX MLP: seeded Nguyen–Widrow weights and the
//! least-squares start (the network begins as the least-squares ARX of the
//! same lags, carried by a neuron pair in the near-linear region of its
//! activation), with the Householder-QR least squares it needs.

use std::ops::Range;

use nalgebra::{DMatrix, DVector};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::engine::ident::arx::ArxModel;
use crate::engine::ident::mlp::Net;
use crate::engine::ident::narx::{Activation, Regressors};
use crate::engine::ident::train::config::TrainerKind;

/// Seeded Nguyen–Widrow initialisation of the hidden layers (each neuron's
/// weight vector scaled to norm `β = 0.7 H^(1/n_in)`, biases uniform in
/// `[-β, β]`); output weights uniform in `±1/√H`, output bias 0.
pub(super) fn initialise(net: &Net, seed: u64) -> Vec<f64> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let sizes = net.sizes();
    let mut p = Vec::with_capacity(net.n_params());
    let n_layers = sizes.len() - 1;
    for l in 0..n_layers {
        let (n_in, n_out) = (sizes[l], sizes[l + 1]);
        if l + 1 < n_layers {
            let beta = 0.7 * crate::engine::core::maths::pow(n_out as f64, 1.0 / n_in as f64);
            let start = p.len();
            for _ in 0..n_in * n_out {
                p.push(rng.random_range(-0.5..0.5));
            }
            for i in 0..n_out {
                let w = &mut p[start + i * n_in..start + (i + 1) * n_in];
                let norm = w.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-12);
                for v in w {
                    *v *= beta / norm;
                }
            }
            for _ in 0..n_out {
                p.push(rng.random_range(-beta..beta));
            }
        } else {
            let s = 1.0 / (n_in as f64).sqrt();
            for _ in 0..n_in {
                p.push(rng.random_range(-s..s));
            }
            p.push(0.0);
        }
    }
    p
}

/// Largest net input `δ = ε max|v|` of the linear path's first neuron in
/// the least-squares start that training begins from: 0.25, in the region
/// where tanh is curved enough for the Jacobian columns of the path's input
/// weights to be of the same order as the others (with δ = 1e-4 they were
/// ~1e17 apart and Levenberg–Marquardt left the linear path frozen), and
/// linear enough for the start to predict what least squares predicts to
/// a relative `0.53 δ⁴ ≈ 2e-3` at the largest `|v|` (the neuron pair
/// cancels the cubic term). iRprop− and Adam: 0.5 (their fixed-size steps
/// need weights of order one).
pub(super) fn ls_start_delta(trainer: TrainerKind) -> f64 {
    match trainer {
        TrainerKind::LevenbergMarquardt => 0.25,
        TrainerKind::Rprop | TrainerKind::Adam => 0.5,
    }
}

/// δ of a network that carries a least-squares ARX as the kept model (no
/// training follows): exact to float rounding (tanh: a relative
/// `0.53 δ⁴ ≈ 5e-17`; logistic: the rounding of its 1/2 offset times the
/// output weight, `≈ 2⁻⁵³ · 7 max|v| / δ ≈ 1e-11`).
pub(super) const EXACT_DELTA: f64 = 1e-4;

/// The least-squares ARX of the regressor rows `rows` in normalised units:
/// `ŷ_n = θᵀx + c`, with `c` tied to `θ` so that the raw-unit model has no
/// constant, exactly as [`crate::engine::ident::arx::fit_least_squares`]:
///
/// ```text
/// y = Σ a_k y_k + Σ b_k u_k,   y = s_y y_n + m_y,  u = s_u u_n + m_u
/// ⇒ y_n + o_y = Σ a_k (y_n,k + o_y) + Σ (b_k s_u/s_y)(u_n,k + o_u),
///   o_y = m_y/s_y, o_u = m_u/s_u,  θ = [a, b s_u/s_y],  c = Σ θ_j o_j − o_y.
/// ```
///
/// Solved by a Householder QR of the column-scaled matrix (never the
/// normal equations, which square the condition number). QR needs only
/// `+ − × ÷ √`, so the start is bit-identical in the browser (nalgebra's SVD
/// calls the platform's `hypot`). Dependent columns (rank below the width,
/// judged as `fit_least_squares` does) get a ridge of `1e-10` of the
/// columns' mean square, so the answer is always finite.
///
/// With `constant`, the raw-unit model gets a free constant term `k`
/// (one more column of ones): `c = Σ θ_j o_j − o_y + k`.
pub(super) fn least_squares_map(
    reg: &Regressors,
    ny: usize,
    rows: Range<usize>,
    constant: bool,
) -> (Vec<f64>, f64) {
    let w0 = reg.width;
    let w = w0 + usize::from(constant);
    let n = rows.len();
    let (o_y, o_u) = (
        reg.norm.output.mean / reg.norm.output.std,
        reg.norm.input.mean / reg.norm.input.std,
    );
    let offset = |j: usize| if j < ny { o_y } else { o_u };
    // n rows, then w ridge rows (zero unless needed).
    let mut phi = DMatrix::<f64>::zeros(n + w, w);
    let mut target = DVector::<f64>::zeros(n + w);
    for (i, r) in rows.enumerate() {
        for (j, &v) in reg.row(r).iter().enumerate() {
            phi[(i, j)] = v + offset(j);
        }
        if constant {
            phi[(i, w0)] = 1.0;
        }
        target[i] = reg.target[r] + o_y;
    }
    let mut scale = vec![1.0; w];
    for (j, s) in scale.iter_mut().enumerate() {
        let rms = (phi.column(j).norm_squared() / n as f64).sqrt();
        if rms > 0.0 {
            *s = rms;
            phi.column_mut(j).scale_mut(1.0 / rms);
        }
    }
    let theta = qr_solve(
        &phi.rows(0, n).into_owned(),
        &target.rows(0, n).into_owned(),
    )
    .or_else(|| {
        let ridge = (1e-10 * n as f64).sqrt();
        for j in 0..w {
            phi[(n + j, j)] = ridge;
        }
        qr_solve(&phi, &target)
    })
    .unwrap_or_else(|| vec![0.0; w]);
    let mut theta: Vec<f64> = theta.iter().zip(&scale).map(|(t, s)| t / s).collect();
    let k = if constant {
        theta.pop().unwrap_or(0.0)
    } else {
        0.0
    };
    let c = theta
        .iter()
        .enumerate()
        .map(|(j, t)| t * offset(j))
        .sum::<f64>()
        - o_y
        + k;
    (theta, c)
}

/// `min ‖A x − b‖` by Householder QR and back substitution, for `A` with at
/// least as many rows as columns; `None` when `A` is rank deficient
/// (`|R_ii| ≤ max|R_jj| · max(rows, cols) · ε`) or the answer is not finite.
pub(super) fn qr_solve(a: &DMatrix<f64>, b: &DVector<f64>) -> Option<Vec<f64>> {
    let (m, w) = a.shape();
    if m < w || w == 0 {
        return None;
    }
    let qr = a.clone().qr();
    let mut qtb = b.clone();
    qr.q_tr_mul(&mut qtb);
    let r = qr.r();
    let r_max = (0..w).map(|i| r[(i, i)].abs()).fold(0.0, f64::max);
    let tol = r_max * m.max(w) as f64 * f64::EPSILON;
    if !r_max.is_finite() || (0..w).any(|i| r[(i, i)].abs() <= tol) {
        return None;
    }
    let mut x = vec![0.0; w];
    for i in (0..w).rev() {
        let mut v = qtb[i];
        for (j, xj) in x.iter().enumerate().skip(i + 1) {
            v -= r[(i, j)] * xj;
        }
        x[i] = v / r[(i, i)];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// `(f(0), f'(0))` of an activation: the offset and slope of its linear region.
fn linear_region(act: Activation) -> (f64, f64) {
    match act {
        Activation::Tanh => (0.0, 1.0),
        Activation::Logistic => (0.5, 0.25),
        Activation::Linear => (0.0, 1.0),
    }
}

/// The least-squares start: the seeded [`initialise`] weights, then the
/// first one or two hidden neurons of every layer (the "linear path")
/// rewired to carry the least-squares map `v = θᵀx + c` of the `rows`
/// ([`least_squares_map`]) in the near-linear region of their activation.
///
/// Both tanh and the logistic (`σ(z) − 1/2 = tanh(z/2)/2`) are odd about
/// their centre, so with `g(z) = (f(z) − f(0)) / f'(0)`
///
/// ```text
/// g(kεv) / (kε) = v (1 − κ k² ε² v² + O(ε⁴))            (κ = 1/3 tanh, 1/12 logistic)
/// r = (4/3) g(εv)/ε − (1/3) g(2εv)/(2ε) = v + O(ε⁴ v⁵)   (the cubic terms cancel)
/// ```
///
/// Layer 1: path neuron `j` (scale `k_j` = 1, 2) has `z = k_j ε (θᵀx + c)`.
/// Layer l > 1: `z = k_j ε r_{l−1}`, where `r_{l−1}` is the readout above of
/// the path neurons below. Output: `ŷ_n = r_{L−1}`. With one neuron in a
/// layer the path is that neuron alone, `r = g(εv)/ε = v (1 + O(ε²))`.
/// `ε = δ / max|v|` over the rows (`delta`: [`ls_start_delta`] to train
/// from, [`EXACT_DELTA`] to keep), or 1 when every hidden layer is linear
/// (then the start is exact).
///
/// Every other neuron keeps its random input weights but gets zero weight
/// into the next layer's path neurons and into the output, so the start
/// predicts what the least-squares ARX predicts; training adds what the
/// other neurons can, and Levenberg–Marquardt never raises the training SSE
/// doing so.
#[allow(clippy::too_many_arguments)]
pub(super) fn initialise_least_squares(
    net: &Net,
    reg: &Regressors,
    ny: usize,
    rows: Range<usize>,
    delta: f64,
    constant: bool,
    seed: u64,
) -> Vec<f64> {
    let (theta, c) = least_squares_map(reg, ny, rows.clone(), constant);
    initialise_linear(net, reg, rows, theta, c, delta, seed)
}

/// An ARX model in raw units (no constant) as the normalised map
/// `ŷ_n = θᵀx + c` of [`least_squares_map`] (the same algebra):
/// `θ = [a, b s_u/s_y]`, `c = Σ θ_j o_j − o_y`.
pub(super) fn arx_map(reg: &Regressors, model: &ArxModel) -> (Vec<f64>, f64) {
    let n = reg.norm;
    let (o_y, o_u) = (n.output.mean / n.output.std, n.input.mean / n.input.std);
    let gain = n.input.std / n.output.std;
    let theta: Vec<f64> = model
        .a
        .iter()
        .copied()
        .chain(model.b.iter().map(|b| b * gain))
        .collect();
    let ny = model.a.len();
    let c = theta
        .iter()
        .enumerate()
        .map(|(j, t)| t * if j < ny { o_y } else { o_u })
        .sum::<f64>()
        - o_y;
    (theta, c)
}

/// [`initialise_least_squares`] with the linear map `v = θᵀx + c` given
/// (e.g. [`arx_map`] of an output-error fit) instead of fitted.
pub(super) fn initialise_linear(
    net: &Net,
    reg: &Regressors,
    rows: Range<usize>,
    theta: Vec<f64>,
    c: f64,
    delta: f64,
    seed: u64,
) -> Vec<f64> {
    let mut p = initialise(net, seed);
    let acts = net.activations();
    let eps = if acts.iter().all(|&a| a == Activation::Linear) {
        1.0
    } else {
        let v_max = rows
            .map(|r| {
                let v: f64 = theta.iter().zip(reg.row(r)).map(|(t, x)| t * x).sum();
                (v + c).abs()
            })
            .fold(0.0_f64, f64::max);
        delta / v_max.max(1e-12)
    };
    let sizes = net.sizes();
    let n_layers = sizes.len() - 1;
    // Readout of the path below: r = Σ_j coef[j] a_j + offset (the output of
    // layer 0 is the input itself, read through θ and c).
    let mut coef: Vec<f64> = theta;
    let mut offset = c;
    let mut o = 0;
    for l in 0..n_layers {
        let (n_in, n_out) = (sizes[l], sizes[l + 1]);
        let (w, rest) = p[o..].split_at_mut(n_in * n_out);
        let b = &mut rest[..n_out];
        let readout = |row: &mut [f64], gain: f64| {
            row.fill(0.0);
            for (wj, cj) in row.iter_mut().zip(&coef) {
                *wj = gain * cj;
            }
            gain * offset
        };
        if l + 1 == n_layers {
            b[0] = readout(&mut w[..n_in], 1.0);
        } else {
            let path: &[(f64, f64)] = if n_out >= 2 {
                &[(1.0, 4.0 / 3.0), (2.0, -1.0 / 3.0)]
            } else {
                &[(1.0, 1.0)]
            };
            for (j, &(k, _)) in path.iter().enumerate() {
                b[j] = readout(&mut w[j * n_in..(j + 1) * n_in], k * eps);
            }
            // The next layer reads r = Σ_j m_j g(k_j ε r)/(k_j ε).
            let (f0, slope) = linear_region(acts[l]);
            coef = vec![0.0; n_out];
            offset = 0.0;
            for (j, &(k, m)) in path.iter().enumerate() {
                let cj = m / (slope * k * eps);
                coef[j] = cj;
                offset -= cj * f0;
            }
        }
        o += n_in * n_out + n_out;
    }
    p
}

/// The parameters of the linear path of [`initialise_least_squares`]
/// (`true`): the path neurons' weights from the inputs (layer 1) or from
/// the path neurons below, their biases, the output weights of the last
/// path and the output bias. Training only these fine-tunes the
/// least-squares ARX as a linear model (the other neurons stay out: their
/// output weights are zero and frozen).
pub(super) fn linear_path_mask(net: &Net) -> Vec<bool> {
    let sizes = net.sizes();
    let n_layers = sizes.len() - 1;
    let path_len = |n: usize| n.min(2);
    let mut mask = Vec::with_capacity(net.n_params());
    for l in 0..n_layers {
        let (n_in, n_out) = (sizes[l], sizes[l + 1]);
        let inputs_on_path = if l == 0 { n_in } else { path_len(n_in) };
        let out_on_path = if l + 1 == n_layers {
            n_out
        } else {
            path_len(n_out)
        };
        for i in 0..n_out {
            for j in 0..n_in {
                mask.push(i < out_on_path && j < inputs_on_path);
            }
        }
        for i in 0..n_out {
            mask.push(i < out_on_path);
        }
    }
    mask
}
