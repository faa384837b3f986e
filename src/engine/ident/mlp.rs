//! NARX multilayer perceptron: the network, its exact backpropagated
//! Jacobian, and the serialisable model ([`MlpModel`]).
//!
//! Layers `l = 1..L` (1 to 3 hidden layers, then a linear output neuron):
//!
//! ```text
//! a_0 = x (normalised regressor, width ny + nu)
//! a_l = f_l( W_l a_{l-1} + b_l )          l < L   (f_l: tanh, logistic or linear)
//! ŷ_n = W_L a_{L-1} + b_L                 (one linear output, normalised units)
//! ŷ   = ŷ_n · std_y + mean_y              (raw units)
//! ```
//!
//! Jacobian of `ŷ_n` with respect to the parameters by backpropagation
//! (one output, so one backward sweep per sample gives one Jacobian row):
//!
//! ```text
//! δ_L = 1
//! ∂ŷ/∂W_l[i][j] = δ_l[i] a_{l-1}[j],   ∂ŷ/∂b_l[i] = δ_l[i]
//! δ_{l-1}[j] = f'_{l-1}(a_{l-1}[j]) Σ_i W_l[i][j] δ_l[i]
//! ```
//!
//! Parameter layout (the "flat" vector the trainers work on): layer by layer,
//! the weights row-major (`outputs × inputs`) then the biases.
//!
//! Limits: every layer at most [`MAX_WIDTH`] neurons and inputs, so that
//! prediction runs on stack buffers without allocating.

use serde::{Deserialize, Serialize};

use crate::engine::core::settings::OutOfRange;
use crate::engine::ident::input::{IdentError, LAGGED};
use crate::engine::ident::narx::{Activation, MAX_WIDTH, Normalisation};
use crate::engine::model::{Lags, Predictor};

/// Largest number of hidden layers (3 hidden + the output = 5 layers with the input).
pub const MAX_HIDDEN_LAYERS: usize = 3;

/// One fully connected layer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DenseLayer {
    /// Number of inputs of the layer.
    pub inputs: usize,
    /// Number of neurons of the layer.
    pub outputs: usize,
    /// Row-major `outputs × inputs` weights: `weights[i * inputs + j]` links
    /// input `j` to neuron `i`.
    pub weights: Vec<f64>,
    /// One bias per neuron.
    pub biases: Vec<f64>,
}

/// `out[i] = act( Σ_j w[i·n_in + j] input[j] + b[i] )`.
#[inline]
fn layer_forward(w: &[f64], b: &[f64], input: &[f64], out: &mut [f64], act: Activation) {
    let n_in = input.len();
    for (i, o) in out.iter_mut().enumerate() {
        let row = &w[i * n_in..(i + 1) * n_in];
        let mut z = b[i];
        for (wij, xj) in row.iter().zip(input) {
            z += wij * xj;
        }
        *o = act.apply(z);
    }
}

/// The shape of a network over a flat parameter vector (see the module
/// docs for the layout). Used by the trainers and by [`MlpModel`].
#[derive(Clone, Debug)]
pub struct Net {
    /// `[n_in, h_1, …, h_k, 1]`.
    sizes: Vec<usize>,
    /// One per hidden layer.
    acts: Vec<Activation>,
    /// Start of each layer's weights in the flat vector (biases follow them).
    offsets: Vec<usize>,
    n_params: usize,
}

/// Work buffers of one [`Net`]: activations and deltas per hidden layer.
#[derive(Clone, Debug)]
pub struct NetBuffers {
    acts: Vec<Vec<f64>>,
    deltas: Vec<Vec<f64>>,
}

/// A count of `unit` in `1..=max`, or its refusal.
fn count_in(
    field: &'static str,
    unit: &'static str,
    n: usize,
    max: usize,
) -> Result<(), IdentError> {
    OutOfRange::new(field, unit, n as f64, 1.0, max as f64)
        .whole()
        .check()?;
    Ok(())
}

impl Net {
    /// A network with `inputs` inputs, the given hidden layers and one linear
    /// output. Checks 1..=3 hidden layers, widths 1..=MAX_WIDTH and one
    /// activation per hidden layer.
    pub fn new(inputs: usize, hidden: &[usize], acts: &[Activation]) -> Result<Net, IdentError> {
        count_in("hidden layers", "layers", hidden.len(), MAX_HIDDEN_LAYERS)?;
        count_in("ny + nu", LAGGED, inputs, MAX_WIDTH)?;
        for &h in hidden {
            count_in("hidden", "neurons", h, MAX_WIDTH)?;
        }
        if acts.len() != hidden.len() {
            return Err(IdentError::Inconsistent {
                what: format!(
                    "{} activations given for {} hidden layers: give one per hidden layer",
                    acts.len(),
                    hidden.len()
                ),
            });
        }
        let mut sizes = Vec::with_capacity(hidden.len() + 2);
        sizes.push(inputs);
        sizes.extend_from_slice(hidden);
        sizes.push(1);
        let mut offsets = Vec::with_capacity(sizes.len() - 1);
        let mut n = 0;
        for l in 0..sizes.len() - 1 {
            offsets.push(n);
            n += sizes[l] * sizes[l + 1] + sizes[l + 1];
        }
        Ok(Net {
            sizes,
            acts: acts.to_vec(),
            offsets,
            n_params: n,
        })
    }

    /// Number of parameters (weights and biases).
    pub fn n_params(&self) -> usize {
        self.n_params
    }

    /// Number of inputs.
    pub fn inputs(&self) -> usize {
        self.sizes[0]
    }

    /// `[n_in, h_1, …, 1]`.
    pub fn sizes(&self) -> &[usize] {
        &self.sizes
    }

    /// Hidden activations.
    pub fn activations(&self) -> &[Activation] {
        &self.acts
    }

    /// Fresh work buffers for this shape.
    pub fn buffers(&self) -> NetBuffers {
        let hidden = &self.sizes[1..self.sizes.len() - 1];
        NetBuffers {
            acts: hidden.iter().map(|&h| vec![0.0; h]).collect(),
            deltas: hidden.iter().map(|&h| vec![0.0; h]).collect(),
        }
    }

    /// `(weights, biases)` slices of layer `l` (0-based; the last is the output).
    #[inline]
    fn layer<'a>(&self, p: &'a [f64], l: usize) -> (&'a [f64], &'a [f64]) {
        let (n_in, n_out) = (self.sizes[l], self.sizes[l + 1]);
        let o = self.offsets[l];
        (
            &p[o..o + n_in * n_out],
            &p[o + n_in * n_out..o + n_in * n_out + n_out],
        )
    }

    /// The normalised output `ŷ_n` for the normalised regressor `x`.
    #[inline]
    pub fn forward(&self, p: &[f64], x: &[f64], buf: &mut NetBuffers) -> f64 {
        let k = self.acts.len();
        for l in 0..k {
            let (w, b) = self.layer(p, l);
            let (before, rest) = buf.acts.split_at_mut(l);
            let input: &[f64] = if l == 0 { x } else { &before[l - 1] };
            layer_forward(w, b, input, &mut rest[0], self.acts[l]);
        }
        let (w, b) = self.layer(p, k);
        let last = &buf.acts[k - 1];
        let mut z = b[0];
        for (wi, ai) in w.iter().zip(last) {
            z += wi * ai;
        }
        z
    }

    /// The normalised output and, in `row` (length [`Net::n_params`]), its
    /// exact gradient `∂ŷ_n/∂p` by backpropagation. Allocation-free.
    pub fn jacobian_row(&self, p: &[f64], x: &[f64], buf: &mut NetBuffers, row: &mut [f64]) -> f64 {
        let yhat = self.forward(p, x, buf);
        let k = self.acts.len();
        // Output layer: δ_L = 1.
        {
            let o = self.offsets[k];
            let h = self.sizes[k];
            row[o..o + h].copy_from_slice(&buf.acts[k - 1]);
            row[o + h] = 1.0;
            let w_out = &p[o..o + h];
            let act = self.acts[k - 1];
            for ((d, &w), &a) in buf.deltas[k - 1]
                .iter_mut()
                .zip(w_out)
                .zip(&buf.acts[k - 1])
            {
                *d = w * act.derivative_from_output(a);
            }
        }
        // Hidden layers, from the last down to the first.
        for l in (0..k).rev() {
            let (n_in, n_out) = (self.sizes[l], self.sizes[l + 1]);
            let o = self.offsets[l];
            {
                let input: &[f64] = if l == 0 { x } else { &buf.acts[l - 1] };
                let delta = &buf.deltas[l];
                for i in 0..n_out {
                    let di = delta[i];
                    let r = &mut row[o + i * n_in..o + (i + 1) * n_in];
                    for (rj, &aj) in r.iter_mut().zip(input) {
                        *rj = di * aj;
                    }
                }
                row[o + n_in * n_out..o + n_in * n_out + n_out].copy_from_slice(delta);
            }
            if l > 0 {
                let w = &p[o..o + n_in * n_out];
                let (lower, upper) = buf.deltas.split_at_mut(l);
                let below = &mut lower[l - 1];
                let delta = &upper[0];
                let act = self.acts[l - 1];
                for (j, dj) in below.iter_mut().enumerate() {
                    let mut s = 0.0;
                    for i in 0..n_out {
                        s += w[i * n_in + j] * delta[i];
                    }
                    *dj = s * act.derivative_from_output(buf.acts[l - 1][j]);
                }
            }
        }
        yhat
    }

    /// `∂ŷ_n/∂x` into `dx` (length [`Net::inputs`]), from the deltas the
    /// last [`Net::jacobian_row`] left in `buf`: `dx[j] = Σ_i W_1[i][j] δ_1[i]`.
    /// The free-run (recurrent) Jacobian chains it through the fed-back lags.
    pub fn input_gradient(&self, p: &[f64], buf: &NetBuffers, dx: &mut [f64]) {
        let (n_in, n_out) = (self.sizes[0], self.sizes[1]);
        let w = &p[..n_in * n_out];
        dx.fill(0.0);
        for (i, &d) in buf.deltas[0].iter().enumerate() {
            for (g, &wij) in dx.iter_mut().zip(&w[i * n_in..(i + 1) * n_in]) {
                *g += wij * d;
            }
        }
    }
}

/// A trained NARX MLP. Predicts in the data's raw units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MlpModel {
    /// Lag structure of the regressor.
    pub lags: Lags,
    /// Hidden layers then the (linear, one-neuron) output layer.
    pub layers: Vec<DenseLayer>,
    /// One activation per hidden layer.
    pub activations: Vec<Activation>,
    /// z-score normalisation of input and output (from the estimation part).
    pub normalisation: Normalisation,
    /// Where the model came from (method, trainer, data), free text.
    pub source: String,
}

impl MlpModel {
    /// Builds a model from a shape and a flat parameter vector.
    ///
    /// # Panics
    /// If `p.len() != net.n_params()` (internal invariant).
    pub fn from_flat(
        net: &Net,
        p: &[f64],
        lags: Lags,
        normalisation: Normalisation,
        source: String,
    ) -> MlpModel {
        assert_eq!(p.len(), net.n_params());
        let layers = (0..net.sizes.len() - 1)
            .map(|l| {
                let (w, b) = net.layer(p, l);
                DenseLayer {
                    inputs: net.sizes[l],
                    outputs: net.sizes[l + 1],
                    weights: w.to_vec(),
                    biases: b.to_vec(),
                }
            })
            .collect();
        MlpModel {
            lags,
            layers,
            activations: net.acts.clone(),
            normalisation,
            source,
        }
    }

    /// Checks sizes (against the lags and from layer to layer), the number of
    /// activations, and that every number is finite.
    pub fn validate(&self) -> Result<(), IdentError> {
        let bad = |what: String| Err(IdentError::Inconsistent { what });
        let k = self.layers.len();
        if !(2..=MAX_HIDDEN_LAYERS + 1).contains(&k) {
            return bad(format!(
                "mlp has {k} layers: 2 to {} (1 to {MAX_HIDDEN_LAYERS} hidden plus the output) are allowed",
                MAX_HIDDEN_LAYERS + 1
            ));
        }
        if self.activations.len() != k - 1 {
            return bad(format!(
                "mlp has {} activations for {} hidden layers",
                self.activations.len(),
                k - 1
            ));
        }
        let mut expect_in = self.lags.ny + self.lags.nu;
        for (l, layer) in self.layers.iter().enumerate() {
            if layer.inputs != expect_in {
                return bad(format!(
                    "mlp layer {l} has {} inputs, {expect_in} expected (ny + nu or the previous layer's width)",
                    layer.inputs
                ));
            }
            if layer.inputs == 0
                || layer.inputs > MAX_WIDTH
                || layer.outputs == 0
                || layer.outputs > MAX_WIDTH
            {
                return bad(format!("mlp layer {l} size is outside 1..={MAX_WIDTH}"));
            }
            if layer.weights.len() != layer.inputs * layer.outputs
                || layer.biases.len() != layer.outputs
            {
                return bad(format!(
                    "mlp layer {l} has {} weights and {} biases, {} and {} expected",
                    layer.weights.len(),
                    layer.biases.len(),
                    layer.inputs * layer.outputs,
                    layer.outputs
                ));
            }
            if layer
                .weights
                .iter()
                .chain(&layer.biases)
                .any(|v| !v.is_finite())
            {
                return bad(format!("mlp layer {l} has a non-finite weight or bias"));
            }
            expect_in = layer.outputs;
        }
        if expect_in != 1 {
            return bad(format!(
                "mlp output layer has {expect_in} neurons, 1 expected"
            ));
        }
        if !self.normalisation.input.is_valid() || !self.normalisation.output.is_valid() {
            return bad("mlp normalisation must be finite with std > 0".into());
        }
        Ok(())
    }

    /// The network shape of this model.
    ///
    /// # Panics
    /// If the model does not pass [`MlpModel::validate`].
    pub fn net(&self) -> Net {
        let hidden: Vec<usize> = self.layers[..self.layers.len() - 1]
            .iter()
            .map(|l| l.outputs)
            .collect();
        // Not `expect`: that would keep `NnError`'s Debug in the wasm for a
        // panic that validation rules out.
        let Ok(net) = Net::new(self.lags.ny + self.lags.nu, &hidden, &self.activations) else {
            unreachable!("validated mlp shape")
        };
        net
    }

    /// The flat parameter vector (layout in the module docs).
    pub fn params(&self) -> Vec<f64> {
        let mut p = Vec::new();
        for l in &self.layers {
            p.extend_from_slice(&l.weights);
            p.extend_from_slice(&l.biases);
        }
        p
    }

    /// The normalised output for a normalised regressor `x`
    /// (allocation-free, stack buffers).
    pub fn forward_normalised(&self, x: &[f64]) -> f64 {
        let mut a = [0.0; MAX_WIDTH];
        let mut b = [0.0; MAX_WIDTH];
        let n_in = x.len();
        a[..n_in].copy_from_slice(x);
        let mut width = n_in;
        let k = self.layers.len();
        for (l, layer) in self.layers[..k - 1].iter().enumerate() {
            layer_forward(
                &layer.weights,
                &layer.biases,
                &a[..width],
                &mut b[..layer.outputs],
                self.activations[l],
            );
            width = layer.outputs;
            std::mem::swap(&mut a, &mut b);
        }
        let out = &self.layers[k - 1];
        let mut z = out.biases[0];
        for (w, v) in out.weights.iter().zip(&a[..width]) {
            z += w * v;
        }
        z
    }
}

impl Predictor for MlpModel {
    fn lags(&self) -> Lags {
        self.lags
    }

    fn predict(&self, y_past: &[f64], u_past: &[f64]) -> f64 {
        self.normalisation
            .predict_raw(self.lags, y_past, u_past, |x| self.forward_normalised(x))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2-3-1 tanh net with hand-set weights: the forward pass equals the
    /// formula evaluated by hand.
    #[test]
    fn forward_matches_hand_computation() {
        let net = Net::new(2, &[3], &[Activation::Tanh]).unwrap();
        assert_eq!(net.n_params(), 2 * 3 + 3 + 3 + 1);
        let p = [
            0.1, -0.2, 0.3, 0.4, -0.5, 0.6, 0.01, 0.02, 0.03, 1.0, -2.0, 0.5, 0.25,
        ];
        let x = [0.7, -1.1];
        let h = [
            (0.1 * 0.7 - 0.2 * -1.1 + 0.01_f64).tanh(),
            (0.3 * 0.7 + 0.4 * -1.1 + 0.02_f64).tanh(),
            (-0.5 * 0.7 + 0.6 * -1.1 + 0.03_f64).tanh(),
        ];
        let want = 1.0 * h[0] - 2.0 * h[1] + 0.5 * h[2] + 0.25;
        let mut buf = net.buffers();
        assert!((net.forward(&p, &x, &mut buf) - want).abs() < 1e-15);
        let m = MlpModel::from_flat(
            &net,
            &p,
            Lags::new(1, 1, 1),
            Normalisation::default(),
            String::new(),
        );
        m.validate().unwrap();
        assert!((m.forward_normalised(&x) - want).abs() < 1e-15);
        assert_eq!(m.params(), p.to_vec());
    }

    #[test]
    fn shape_limits_are_refused() {
        assert!(Net::new(2, &[], &[]).is_err());
        assert!(Net::new(2, &[2, 2, 2, 2], &[Activation::Tanh; 4]).is_err());
        assert!(Net::new(2, &[0], &[Activation::Tanh]).is_err());
        assert!(Net::new(2, &[3], &[]).is_err());
    }
}
