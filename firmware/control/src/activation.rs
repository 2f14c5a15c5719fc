//! The actors' activation, the same arithmetic as the trainer's learner (`multi-agent-ppo`'s `fast_exp`,
//! pinned equal bit for bit by a trainer test): ELU with a branch-free single-precision `exp` (the Cephes
//! `expf` polynomial, about 2 ulp on [−87, 88], inputs clamped there).

const LOG2E: f32 = core::f32::consts::LOG2_E;
const LN2_HI: f32 = 0.693_359_4;
const LN2_LO: f32 = -2.121_944_4e-4;
/// 1.5·2²³: adding it rounds a float of magnitude < 2²² to an integer held in the low mantissa bits.
const ROUND_MAGIC: f32 = 12_582_912.0;

/// e^x for x in [−87, 88] (clamped outside), about 2 ulp.
#[inline(always)]
pub fn exp_f32(x: f32) -> f32 {
    let x = x.clamp(-87.0, 88.0);
    let shifted = x * LOG2E + ROUND_MAGIC;
    let n = shifted - ROUND_MAGIC;
    let n_int = shifted.to_bits().wrapping_sub(ROUND_MAGIC.to_bits()) as i32;
    let r = x - n * LN2_HI - n * LN2_LO;
    let r2 = r * r;
    let mut p = 1.987_569_1e-4_f32;
    p = p * r + 1.398_199_9e-3;
    p = p * r + 8.333_452e-3;
    p = p * r + 4.166_579_6e-2;
    p = p * r + 1.666_666_5e-1;
    p = p * r + 0.5;
    let y = p * r2 + r + 1.0;
    let scale = f32::from_bits(((n_int + 127) as u32) << 23);
    y * scale
}

/// ELU with α = 1: `x` for `x > 0`, `eˣ − 1` otherwise.
#[inline(always)]
pub fn elu(x: f32) -> f32 {
    let e = exp_f32(x.min(0.0)) - 1.0;
    if x > 0.0 {
        x
    } else {
        e
    }
}
