//! A multi-layer perceptron `Linear → ELU → … → Linear` (the rsl_rl `create_MLP` shape: ELU after every
//! hidden layer, none after the output layer) with a forward pass, a manual backward pass and PyTorch's
//! default initialisation.
//!
//! Layout: batches are row-major `[batch, features]`. Layer `l` maps `sizes[l]` → `sizes[l+1]` features and
//! stores its weight as `[out, in]` row-major (PyTorch's `nn.Linear.weight` layout, so exported weights need
//! no transpose) followed by its bias `[out]`; all layers live in one flat parameter vector in that order.

use crate::elementwise::{for_each_row, zip_in_place};
use crate::real::Real;
use crate::rng::Rng;
use crate::Error;

/// How the layers start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MlpInit {
    /// PyTorch's `nn.Linear` default for every layer: weights kaiming-uniform with a = √5, i.e.
    /// U(−1/√fan_in, 1/√fan_in), and biases U(−1/√fan_in, 1/√fan_in).
    PyTorchDefault,
    /// PyTorch default for the hidden layers, weights and bias of the output layer set to 0 (rsl_rl's
    /// `custom_initialization=True`, the paper's arm actor).
    ZeroOutputLayer,
}

/// The network parameters (no per-batch state; see [`MlpWorkspace`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Mlp<T> {
    sizes: Vec<usize>,
    params: Vec<T>,
}

/// Buffers for one batch size: every layer's output (kept for the backward pass) and two gradient
/// buffers. Reusing one workspace avoids allocations in the training loop.
#[derive(Clone, Debug, Default)]
pub struct MlpWorkspace<T> {
    capacity: usize,
    /// `activations[0]` is the network input, `activations[l]` the output of layer `l − 1` (post-ELU for
    /// hidden layers), each `[capacity, sizes[l]]`.
    activations: Vec<Vec<T>>,
    delta: Vec<T>,
    delta_next: Vec<T>,
    ones: Vec<T>,
}

impl<T: Real> Mlp<T> {
    /// A network with layer widths `sizes = [input, hidden…, output]` (at least two entries, all > 0),
    /// initialised by `init` from `rng`.
    pub fn new(sizes: &[usize], init: MlpInit, rng: &mut Rng) -> Result<Self, Error> {
        if sizes.len() < 2 || sizes.contains(&0) {
            return Err(Error::InvalidConfig(format!(
                "MLP layer sizes must have at least input and output and no zero width, got {sizes:?}"
            )));
        }
        let total: usize = sizes.windows(2).map(|w| w[0] * w[1] + w[1]).sum();
        let mut params = Vec::with_capacity(total);
        let layers = sizes.len() - 1;
        for (l, w) in sizes.windows(2).enumerate() {
            let (fan_in, fan_out) = (w[0], w[1]);
            let zero = init == MlpInit::ZeroOutputLayer && l + 1 == layers;
            let bound = 1.0 / (fan_in as f64).sqrt();
            for _ in 0..fan_in * fan_out + fan_out {
                let v = if zero { 0.0 } else { bound * (2.0 * rng.uniform_f64() - 1.0) };
                params.push(T::from_f64(v));
            }
        }
        Ok(Self { sizes: sizes.to_vec(), params })
    }

    /// A network with the given layer widths and flat parameters (layout in the module docs).
    pub fn from_params(sizes: &[usize], params: Vec<T>) -> Result<Self, Error> {
        if sizes.len() < 2 || sizes.contains(&0) {
            return Err(Error::InvalidConfig(format!("bad MLP layer sizes {sizes:?}")));
        }
        let total: usize = sizes.windows(2).map(|w| w[0] * w[1] + w[1]).sum();
        if params.len() != total {
            return Err(Error::Shape(format!(
                "MLP {sizes:?} needs {total} parameters, got {}",
                params.len()
            )));
        }
        Ok(Self { sizes: sizes.to_vec(), params })
    }

    /// Layer widths `[input, hidden…, output]`.
    pub fn sizes(&self) -> &[usize] {
        &self.sizes
    }
    pub fn input_dim(&self) -> usize {
        self.sizes[0]
    }
    pub fn output_dim(&self) -> usize {
        *self.sizes.last().expect("at least two sizes")
    }
    pub fn num_layers(&self) -> usize {
        self.sizes.len() - 1
    }
    /// All parameters, flat (layout in the module docs).
    pub fn params(&self) -> &[T] {
        &self.params
    }
    pub fn params_mut(&mut self) -> &mut [T] {
        &mut self.params
    }

    /// Offset of layer `l`'s weight `[out, in]` in the flat vector; its bias follows at `+ out·in`.
    pub fn layer_offset(&self, l: usize) -> usize {
        self.sizes.windows(2).take(l).map(|w| w[0] * w[1] + w[1]).sum()
    }

    /// Layer `l`'s weight `[out, in]` row-major and bias `[out]`.
    pub fn layer(&self, l: usize) -> (&[T], &[T]) {
        let (i, o) = (self.sizes[l], self.sizes[l + 1]);
        let off = self.layer_offset(l);
        (&self.params[off..off + o * i], &self.params[off + o * i..off + o * i + o])
    }

    /// A workspace that holds batches of up to `capacity` rows.
    pub fn workspace(&self, capacity: usize) -> MlpWorkspace<T> {
        let mut ws = MlpWorkspace::default();
        ws.ensure(&self.sizes, capacity);
        ws
    }

    /// Forward pass on the first `batch` rows of the workspace input (write them with
    /// [`MlpWorkspace::input_mut`] first). Returns the output `[batch, output_dim]`, or a shape error if
    /// the workspace was not prepared for this network and batch size.
    pub fn forward<'w>(&self, ws: &'w mut MlpWorkspace<T>, batch: usize) -> Result<&'w [T], Error> {
        if ws.activations.len() != self.sizes.len()
            || batch > ws.capacity
            || ws.activations.iter().zip(&self.sizes).any(|(a, &s)| a.len() != s * ws.capacity)
        {
            return Err(Error::Shape(format!(
                "MLP workspace (capacity {}) not prepared for network {:?} and batch {batch}",
                ws.capacity, self.sizes
            )));
        }
        let layers = self.num_layers();
        for l in 0..layers {
            let (i, o) = (self.sizes[l], self.sizes[l + 1]);
            let (w, b) = self.layer(l);
            let (before, after) = ws.activations.split_at_mut(l + 1);
            let x = &before[l][..batch * i];
            let y = &mut after[0][..batch * o];
            for_each_row(y, o, |_, row| row.copy_from_slice(b));
            T::gemm(batch, i, o, T::ONE, x, false, w, true, T::ONE, y);
            if l + 1 < layers {
                crate::elementwise::map_in_place(y, |v| *v = v.elu());
            }
        }
        Ok(&ws.activations[layers][..batch * self.output_dim()])
    }

    /// Backward pass for the last [`Mlp::forward`] on `ws` with the same `batch`: given dL/d(output)
    /// `[batch, output_dim]`, writes dL/d(parameters) into `grads` (overwritten, same layout and length as
    /// [`Mlp::params`]). The input gradient is not computed.
    pub fn backward(&self, ws: &mut MlpWorkspace<T>, batch: usize, grad_output: &[T], grads: &mut [T]) {
        assert_eq!(grads.len(), self.params.len(), "gradient buffer length");
        assert!(grad_output.len() >= batch * self.output_dim(), "grad_output length");
        let layers = self.num_layers();
        let MlpWorkspace { activations, delta, delta_next, ones, .. } = ws;
        delta[..batch * self.output_dim()].copy_from_slice(&grad_output[..batch * self.output_dim()]);
        for l in (0..layers).rev() {
            let (i, o) = (self.sizes[l], self.sizes[l + 1]);
            let off = self.layer_offset(l);
            let d = &delta[..batch * o];
            let x = &activations[l][..batch * i];
            let (gw, gb) = grads[off..off + o * i + o].split_at_mut(o * i);
            // dW = δᵀ·X  ([o, batch]·[batch, i]); db = 1ᵀ·δ.
            T::gemm(o, batch, i, T::ONE, d, true, x, false, T::ZERO, gw);
            T::gemm(1, batch, o, T::ONE, &ones[..batch], false, d, false, T::ZERO, gb);
            if l > 0 {
                // δ_prev = (δ·W) ⊙ ELU'(pre-activation); ELU' = 1 where the output is > 0, else output + 1.
                let (w, _) = self.layer(l);
                let dn = &mut delta_next[..batch * i];
                T::gemm(batch, o, i, T::ONE, d, false, w, false, T::ZERO, dn);
                zip_in_place(dn, x, |g, &y| {
                    if !(y > T::ZERO) {
                        *g *= y + T::ONE;
                    }
                });
                std::mem::swap(delta, delta_next);
            }
        }
    }
}

impl<T: Real> MlpWorkspace<T> {
    fn ensure(&mut self, sizes: &[usize], batch: usize) {
        let same_shape = self.activations.len() == sizes.len()
            && self.activations.iter().zip(sizes).all(|(a, &s)| a.len() == s * self.capacity);
        if same_shape && batch <= self.capacity {
            return;
        }
        let cap = batch.max(self.capacity).max(1);
        self.capacity = cap;
        self.activations = sizes.iter().map(|&s| vec![T::ZERO; s * cap]).collect();
        let widest = sizes.iter().copied().max().unwrap_or(1);
        self.delta = vec![T::ZERO; widest * cap];
        self.delta_next = vec![T::ZERO; widest * cap];
        self.ones = vec![T::ONE; cap];
    }

    /// The input rows `[batch, input_dim]` for the next forward pass (grows the workspace if needed).
    pub fn input_mut(&mut self, sizes: &[usize], batch: usize) -> &mut [T] {
        self.ensure(sizes, batch);
        &mut self.activations[0][..batch * sizes[0]]
    }

    /// The output of the last forward pass on `batch` rows.
    pub fn output(&self, batch: usize) -> &[T] {
        let last = self.activations.last().expect("workspace used before forward");
        let width = last.len() / self.capacity.max(1);
        &last[..batch * width]
    }
}
