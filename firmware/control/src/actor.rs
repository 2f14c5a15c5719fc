//! A trained actor on the robot: the observation normaliser and the mean's MLP
//! (`Linear → ELU → … → Linear`), weights borrowed from flash (`&'static` constants written by
//! `trainer export --firmware`), evaluated one observation at a time without allocation.

use crate::activation::elu;
use crate::error::ActorError;

/// Widest layer an [`Actor`] evaluates (two buffers of this many `f32` live on the stack: 2 KiB).
pub const MAX_WIDTH: usize = 256;
/// Most linear layers an [`Actor`] has.
pub const MAX_LAYERS: usize = 8;

/// Outputs computed together: their weights for one input are contiguous, so one input value feeds
/// `BLOCK` accumulators (one load of it, one multi-register load of their weights).
pub const BLOCK: usize = 8;

/// Rewrites one layer's weight from PyTorch's `[out, in]` row-major (`torch`) into the actor's packed order
/// (`packed`, the same length): for each full block of [`BLOCK`] outputs, input by input, the block's
/// `BLOCK` weights; then each remaining output's row. Every output still sums its inputs in input order, so the
/// packing changes no bit of the result.
pub fn pack_weights(torch: &[f32], inputs: usize, outputs: usize, packed: &mut [f32]) -> Result<(), ActorError> {
    let n = inputs * outputs;
    if torch.len() != n || packed.len() != n {
        return Err(ActorError::ParameterCount { expected: n, got: torch.len().min(packed.len()) });
    }
    let full = outputs / BLOCK * BLOCK;
    let mut k = 0;
    for o0 in (0..full).step_by(BLOCK) {
        for i in 0..inputs {
            for j in 0..BLOCK {
                packed[k] = torch[(o0 + j) * inputs + i];
                k += 1;
            }
        }
    }
    for o in full..outputs {
        packed[k..k + inputs].copy_from_slice(&torch[o * inputs..(o + 1) * inputs]);
        k += inputs;
    }
    Ok(())
}

/// An actor's parameters. `sizes = [inputs, hidden…, outputs]`; `params` holds every layer's weight in the
/// packed order of [`pack_weights`] followed by its bias `[out]`; `obs_mean` and `obs_scale` are the
/// normaliser's `μ` and `1 / (σ + ε)`, so the network's input is `(x − μ)·scale`, the trainer's arithmetic.
#[derive(Clone, Copy, Debug)]
pub struct Actor<'a> {
    sizes: &'a [usize],
    obs_mean: &'a [f32],
    obs_scale: &'a [f32],
    params: &'a [f32],
}

impl<'a> Actor<'a> {
    /// Checks the shapes: at least one layer, at most [`MAX_LAYERS`], every width in `1..=MAX_WIDTH`,
    /// normaliser and parameter lengths as the sizes say.
    pub fn new(
        sizes: &'a [usize],
        obs_mean: &'a [f32],
        obs_scale: &'a [f32],
        params: &'a [f32],
    ) -> Result<Self, ActorError> {
        if sizes.len() < 2 || sizes.len() > MAX_LAYERS + 1 {
            return Err(ActorError::LayerCount { layers: sizes.len().saturating_sub(1) });
        }
        if let Some(&width) = sizes.iter().find(|&&w| w == 0 || w > MAX_WIDTH) {
            return Err(ActorError::Width { width });
        }
        let expected: usize = sizes.windows(2).map(|w| w[0] * w[1] + w[1]).sum();
        if params.len() != expected {
            return Err(ActorError::ParameterCount { expected, got: params.len() });
        }
        if obs_mean.len() != sizes[0] || obs_scale.len() != sizes[0] {
            return Err(ActorError::NormaliserLength { expected: sizes[0], got: obs_mean.len().min(obs_scale.len()) });
        }
        Ok(Actor { sizes, obs_mean, obs_scale, params })
    }

    /// Observation values it reads.
    pub fn input_dim(&self) -> usize {
        self.sizes[0]
    }
    /// Actions it writes.
    pub fn output_dim(&self) -> usize {
        self.sizes[self.sizes.len() - 1]
    }
    /// `[inputs, hidden…, outputs]`.
    pub fn sizes(&self) -> &'a [usize] {
        self.sizes
    }

    /// The policy mean for one observation: `obs` holds [`Self::input_dim`] values, `actions`
    /// [`Self::output_dim`]. Each output is `b + Σᵢ W·x` accumulated in input order, then ELU on hidden layers.
    pub fn forward(&self, obs: &[f32], actions: &mut [f32]) -> Result<(), ActorError> {
        if obs.len() != self.input_dim() {
            return Err(ActorError::InputLength { expected: self.input_dim(), got: obs.len() });
        }
        if actions.len() != self.output_dim() {
            return Err(ActorError::OutputLength { expected: self.output_dim(), got: actions.len() });
        }
        let mut a = [0.0f32; MAX_WIDTH];
        let mut b = [0.0f32; MAX_WIDTH];
        for ((x, (&o, &m)), &s) in a.iter_mut().zip(obs.iter().zip(self.obs_mean)).zip(self.obs_scale) {
            *x = (o - m) * s;
        }
        let layers = self.sizes.len() - 1;
        let mut rest = self.params;
        for l in 0..layers {
            let (inputs, outputs) = (self.sizes[l], self.sizes[l + 1]);
            let (weights, tail) = rest.split_at_checked(inputs * outputs).ok_or(self.short())?;
            let (bias, tail) = tail.split_at_checked(outputs).ok_or(self.short())?;
            rest = tail;
            layer(&a[..inputs], weights, bias, &mut b[..outputs], l + 1 < layers);
            core::mem::swap(&mut a, &mut b);
        }
        actions.copy_from_slice(&a[..actions.len()]);
        Ok(())
    }

    fn short(&self) -> ActorError {
        let expected = self.sizes.windows(2).map(|w| w[0] * w[1] + w[1]).sum();
        ActorError::ParameterCount { expected, got: self.params.len() }
    }
}

/// `y = W·x + b` (then ELU when `hidden`) with `W` packed by [`pack_weights`]; every output accumulates
/// `0 + w₀x₀ + w₁x₁ + …` in input order, then adds its bias.
#[inline(always)]
fn layer(x: &[f32], weights: &[f32], bias: &[f32], y: &mut [f32], hidden: bool) {
    let inputs = x.len();
    let full = y.len() / BLOCK * BLOCK;
    let (blocks, rows) = weights.split_at(full * inputs);
    let (y_blocks, y_rows) = y.split_at_mut(full);
    let (b_blocks, b_rows) = bias.split_at(full);
    for ((block, out), b) in
        blocks.chunks_exact(BLOCK * inputs).zip(y_blocks.chunks_exact_mut(BLOCK)).zip(b_blocks.chunks_exact(BLOCK))
    {
        let mut acc = [0.0f32; BLOCK];
        let (columns, _) = block.as_chunks::<BLOCK>();
        for (w, &xi) in columns.iter().zip(x) {
            for j in 0..BLOCK {
                acc[j] += w[j] * xi;
            }
        }
        for ((o, &s), &bj) in out.iter_mut().zip(&acc).zip(b) {
            *o = activate(s + bj, hidden);
        }
    }
    for ((o, row), &bj) in y_rows.iter_mut().zip(rows.chunks_exact(inputs)).zip(b_rows) {
        let dot = row.iter().zip(x).fold(0.0f32, |acc, (&w, &xi)| acc + w * xi);
        *o = activate(dot + bj, hidden);
    }
}

#[inline(always)]
fn activate(s: f32, hidden: bool) -> f32 {
    if hidden {
        elu(s)
    } else {
        s
    }
}
