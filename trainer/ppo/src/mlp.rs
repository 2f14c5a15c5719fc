//! A multi-layer perceptron `Linear → ELU → … → Linear` (the rsl_rl `create_MLP` shape: ELU after every
//! hidden layer, none after the output layer) with a forward pass, a manual backward pass and PyTorch's
//! default initialisation.
//!
//! Layout: batches are row-major `[batch, features]`. Layer `l` maps `sizes[l]` → `sizes[l+1]` features and
//! stores its weight as `[out, in]` row-major (PyTorch's `nn.Linear.weight` layout, so exported weights need
//! no transpose) followed by its bias `[out]`; all layers live in one flat parameter vector in that order.

use rayon::prelude::*;

use crate::error::Error;
use crate::real::Real;
use deterministic_rng::Rng;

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
    /// Per row block, the weight gradients before they are summed.
    partial_grads: Vec<Vec<T>>,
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
            return Err(Error::Shape(format!("MLP {sizes:?} needs {total} parameters, got {}", params.len())));
        }
        Ok(Self { sizes: sizes.to_vec(), params })
    }

    /// Layer widths `[input, hidden…, output]`.
    pub fn sizes(&self) -> &[usize] {
        &self.sizes
    }
    /// Input features (`sizes[0]`).
    pub fn input_dim(&self) -> usize {
        self.sizes[0]
    }
    /// Output features (last entry of `sizes`).
    pub fn output_dim(&self) -> usize {
        *self.sizes.last().expect("at least two sizes")
    }
    /// Number of `Linear` layers (`sizes.len() − 1`).
    pub fn num_layers(&self) -> usize {
        self.sizes.len() - 1
    }
    /// All parameters, flat (layout in the module docs).
    pub fn params(&self) -> &[T] {
        &self.params
    }
    /// All parameters, flat and writable (same layout as [`Mlp::params`]).
    pub fn params_mut(&mut self) -> &mut [T] {
        &mut self.params
    }

    /// Offset of layer `l`'s weight `[out, in]` in the flat vector; its bias follows at `+ out·in`.
    pub fn layer_offset(&self, l: usize) -> usize {
        self.sizes.windows(2).take(l).map(|w| w[0] * w[1] + w[1]).sum()
    }

    /// Layer `l`'s weight `[out, in]` row-major and bias `[out]`, `None` if `l ≥ num_layers()`.
    pub fn layer(&self, l: usize) -> Option<(&[T], &[T])> {
        (l < self.num_layers()).then(|| self.layer_slices(l))
    }

    fn layer_slices(&self, l: usize) -> (&[T], &[T]) {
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
    ///
    /// The batch is cut into blocks of [`ROWS_PER_TASK`] rows that run through all layers as independent
    /// rayon tasks (single-threaded GEMMs inside), so the result does not depend on the thread count.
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
        let mut blocks = row_blocks(&mut ws.activations, &self.sizes, batch);
        let run = |block: &mut Vec<&mut [T]>| {
            let rows = block[0].len() / self.sizes[0];
            for l in 0..layers {
                let (i, o) = (self.sizes[l], self.sizes[l + 1]);
                let (w, b) = self.layer_slices(l);
                let (before, after) = block.split_at_mut(l + 1);
                let (x, y) = (&*before[l], &mut *after[0]);
                // y = x·Wᵀ, then bias and ELU in one pass over y (the output layer: bias only).
                T::gemm(rows, i, o, T::ONE, x, false, w, true, T::ZERO, y);
                T::bias_elu_in_place(y, b, l + 1 < layers);
            }
        };
        if blocks.len() == 1 {
            run(&mut blocks[0]);
        } else {
            blocks.par_iter_mut().for_each(run);
        }
        Ok(&ws.activations[layers][..batch * self.output_dim()])
    }

    /// Backward pass for the last [`Mlp::forward`] on `ws` with the same `batch`: given dL/d(output)
    /// `[batch, output_dim]`, writes dL/d(parameters) into `grads` (overwritten, same layout and length as
    /// [`Mlp::params`]). The input gradient is not computed. Row blocks run as parallel tasks, each
    /// producing partial weight gradients that are then summed in block order (deterministic).
    /// Errors on buffer lengths that do not match the network, the batch or the workspace.
    pub fn backward(
        &self,
        ws: &mut MlpWorkspace<T>,
        batch: usize,
        grad_output: &[T],
        grads: &mut [T],
    ) -> Result<(), Error> {
        if grads.len() != self.params.len()
            || grad_output.len() < batch * self.output_dim()
            || batch > ws.capacity
            || ws.activations.len() != self.sizes.len()
        {
            return Err(Error::Shape(format!(
                "MLP backward: {} gradient slots for {} parameters, {} output gradients for batch {batch} × {}, workspace capacity {}",
                grads.len(),
                self.params.len(),
                grad_output.len(),
                self.output_dim(),
                ws.capacity
            )));
        }
        let layers = self.num_layers();
        let n_params = self.params.len();
        let widest = *self.sizes.iter().max().expect("sizes");
        let n_blocks = batch.div_ceil(ROWS_PER_TASK).max(1);
        if ws.partial_grads.len() < n_blocks || ws.partial_grads.iter().any(|p| p.len() != n_params) {
            ws.partial_grads = vec![vec![T::ZERO; n_params]; n_blocks];
        }
        let MlpWorkspace { activations, delta, delta_next, partial_grads, .. } = ws;
        let acts = row_blocks_shared(activations, &self.sizes, batch);
        let deltas = delta[..batch * widest].chunks_mut(ROWS_PER_TASK * widest);
        let deltas_next = delta_next[..batch * widest].chunks_mut(ROWS_PER_TASK * widest);
        let outs = grad_output[..batch * self.output_dim()].chunks(ROWS_PER_TASK * self.output_dim());
        let mut tasks: Vec<_> = acts
            .into_iter()
            .zip(deltas)
            .zip(deltas_next)
            .zip(outs)
            .zip(partial_grads.iter_mut())
            .map(|((((a, d), dn), g_out), part)| (a, d, dn, g_out, part))
            .collect();
        let run = |(acts, delta, delta_next, g_out, part): &mut BackwardTask<'_, T>| {
            let rows = acts[0].len() / self.sizes[0];
            // δ of the current layer lives in `cur`, the previous layer's is written into `next`.
            let (mut cur, mut next): (&mut [T], &mut [T]) = (&mut **delta, &mut **delta_next);
            cur[..rows * self.output_dim()].copy_from_slice(g_out);
            for l in (0..layers).rev() {
                let (i, o) = (self.sizes[l], self.sizes[l + 1]);
                let off = self.layer_offset(l);
                let x = acts[l];
                let d = &cur[..rows * o];
                let (gw, gb) = part[off..off + o * i + o].split_at_mut(o * i);
                // dW = δᵀ·X  ([o, rows]·[rows, i]); db = column sums of δ.
                T::gemm(o, rows, i, T::ONE, d, true, x, false, T::ZERO, gw);
                gb.iter_mut().for_each(|g| *g = T::ZERO);
                for row in d.chunks_exact(o) {
                    for (g, &v) in gb.iter_mut().zip(row) {
                        *g += v;
                    }
                }
                if l > 0 {
                    // δ_prev = (δ·W) ⊙ ELU'(pre-activation); ELU' = 1 where the output is > 0, else output + 1.
                    let (w, _) = self.layer_slices(l);
                    let dn = &mut next[..rows * i];
                    T::gemm(rows, o, i, T::ONE, d, false, w, false, T::ZERO, dn);
                    T::elu_backward_in_place(dn, x);
                    std::mem::swap(&mut cur, &mut next);
                }
            }
        };
        if tasks.len() == 1 {
            run(&mut tasks[0]);
        } else {
            tasks.par_iter_mut().for_each(run);
        }
        drop(tasks);
        // Sum the partial gradients in block order.
        let parts = &partial_grads[..n_blocks];
        grads.par_chunks_mut(4096).enumerate().for_each(|(c, out)| {
            let range = c * 4096..c * 4096 + out.len();
            out.copy_from_slice(&parts[0][range.clone()]);
            for p in &parts[1..] {
                for (g, &v) in out.iter_mut().zip(&p[range.clone()]) {
                    *g += v;
                }
            }
        });
        Ok(())
    }
}

/// One row block of the backward pass: its activations per layer, two δ buffers, its output gradient and
/// its partial parameter gradients.
type BackwardTask<'a, T> = (Vec<&'a [T]>, &'a mut [T], &'a mut [T], &'a [T], &'a mut Vec<T>);

/// Rows per parallel task in [`Mlp::forward`] and [`Mlp::backward`]. Fixed, so results are independent of
/// the number of threads. 256: a block's activations of a 3×128 network (≈ 0.45 MB with the input and output)
/// stay in a core's L2 through the forward and backward passes, and a rollout batch of 1024 environments is 4
/// tasks (1024 gave one task, so inference ran on one core).
pub const ROWS_PER_TASK: usize = 256;

/// Splits every layer buffer's first `batch` rows into blocks of [`ROWS_PER_TASK`] rows; returns, per
/// block, one mutable slice per layer.
fn row_blocks<'a, T>(activations: &'a mut [Vec<T>], sizes: &[usize], batch: usize) -> Vec<Vec<&'a mut [T]>> {
    let n_blocks = batch.div_ceil(ROWS_PER_TASK).max(1);
    let mut blocks: Vec<Vec<&'a mut [T]>> = (0..n_blocks).map(|_| Vec::with_capacity(sizes.len())).collect();
    for (buf, &w) in activations.iter_mut().zip(sizes) {
        for (b, chunk) in buf[..batch * w].chunks_mut(ROWS_PER_TASK * w).enumerate() {
            blocks[b].push(chunk);
        }
    }
    blocks.retain(|b| b.len() == sizes.len());
    blocks
}

fn row_blocks_shared<'a, T>(activations: &'a [Vec<T>], sizes: &[usize], batch: usize) -> Vec<Vec<&'a [T]>> {
    let n_blocks = batch.div_ceil(ROWS_PER_TASK).max(1);
    let mut blocks: Vec<Vec<&'a [T]>> = (0..n_blocks).map(|_| Vec::with_capacity(sizes.len())).collect();
    for (buf, &w) in activations.iter().zip(sizes) {
        for (b, chunk) in buf[..batch * w].chunks(ROWS_PER_TASK * w).enumerate() {
            blocks[b].push(chunk);
        }
    }
    blocks.retain(|b| b.len() == sizes.len());
    blocks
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
        self.partial_grads = Vec::new();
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A batch spanning several row blocks gives the same outputs and summed gradients as the blocks run
    /// one by one (each a single-block call).
    #[test]
    fn multi_block_forward_and_backward_equal_block_by_block() {
        let mut rng = Rng::seed_from_u64(9);
        let net = Mlp::<f64>::new(&[3, 8, 5, 2], MlpInit::PyTorchDefault, &mut rng).unwrap();
        let batch = 2 * ROWS_PER_TASK + 300;
        let x: Vec<f64> = (0..batch * 3).map(|_| 4.0 * rng.uniform_f64() - 2.0).collect();
        let gy: Vec<f64> = (0..batch * 2).map(|_| rng.uniform_f64() - 0.5).collect();
        let mut ws = net.workspace(batch);
        ws.input_mut(net.sizes(), batch).copy_from_slice(&x);
        let y = net.forward(&mut ws, batch).unwrap().to_vec();
        let mut g = vec![0.0; net.params().len()];
        net.backward(&mut ws, batch, &gy, &mut g).unwrap();
        let mut g_sum = vec![0.0; g.len()];
        let mut small = net.workspace(ROWS_PER_TASK);
        for start in (0..batch).step_by(ROWS_PER_TASK) {
            let rows = ROWS_PER_TASK.min(batch - start);
            small.input_mut(net.sizes(), rows).copy_from_slice(&x[start * 3..(start + rows) * 3]);
            let yb = net.forward(&mut small, rows).unwrap();
            for (a, b) in yb.iter().zip(&y[start * 2..(start + rows) * 2]) {
                assert!((a - b).abs() < 1e-12);
            }
            let mut gb = vec![0.0; g.len()];
            net.backward(&mut small, rows, &gy[start * 2..(start + rows) * 2], &mut gb).unwrap();
            g_sum.iter_mut().zip(&gb).for_each(|(s, v)| *s += v);
        }
        for (a, b) in g.iter().zip(&g_sum) {
            assert!((a - b).abs() < 1e-9 * (1.0 + b.abs()), "{a} vs {b}");
        }
        assert!(net.forward(&mut small, batch).is_err(), "a too small workspace must be an error");
    }
}
