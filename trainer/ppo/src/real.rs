//! The floating-point element type of the networks: `f32` for training and inference, `f64` for the
//! finite-difference gradient checks (same code, tighter tolerances).

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A float the MLP and the PPO loss are written over. Implemented for `f32` and `f64`.
pub trait Real:
    Copy
    + Send
    + Sync
    + Default
    + PartialOrd
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + 'static
{
    const ZERO: Self;
    const ONE: Self;
    fn from_f64(x: f64) -> Self;
    fn to_f64(self) -> f64;
    fn exp(self) -> Self;
    fn ln(self) -> Self;
    fn sqrt(self) -> Self;
    /// ELU with α = 1 in place: `x` for `x > 0`, `exp(x) − 1` otherwise. `f32` uses the branch-free
    /// polynomial exp of [`crate::fast_exp`] (the loop vectorises; ≤ 2 ulp on the negative half-line);
    /// `f64` uses `f64::exp_m1`.
    fn elu_in_place(x: &mut [Self]);
    /// Backward of ELU through its output: `grad[i] *= 1` where `output[i] > 0`, else `output[i] + 1`
    /// (= eˣ, ELU's derivative for x ≤ 0). Vectorised like [`Real::elu_in_place`].
    fn elu_backward_in_place(grad: &mut [Self], output: &[Self]);
    /// A layer's epilogue in one pass: adds `bias` to every row of the row-major `y` (rows of
    /// `bias.len()` elements), then applies ELU when `elu`. Same bits as the two steps one after the other.
    fn bias_elu_in_place(y: &mut [Self], bias: &[Self], elu: bool);
    /// C = α·op(A)·op(B) + β·C for contiguous row-major matrices: C is m×n; op(A) is m×k (A stored m×k,
    /// or k×m when `transpose_a`); op(B) is k×n (B stored k×n, or n×k when `transpose_b`).
    /// Panics if a slice is shorter than its stated shape (an internal invariant, checked before the
    /// unsafe call).
    #[allow(clippy::too_many_arguments)]
    fn gemm(
        m: usize,
        k: usize,
        n: usize,
        alpha: Self,
        a: &[Self],
        transpose_a: bool,
        b: &[Self],
        transpose_b: bool,
        beta: Self,
        c: &mut [Self],
    );
}

fn strides(rows: usize, cols: usize, transpose: bool) -> (isize, isize) {
    // The logical matrix is rows×cols; stored row-major either as is or transposed.
    if transpose {
        (1, rows as isize)
    } else {
        (cols as isize, 1)
    }
}

macro_rules! impl_real {
    ($t:ty, $gemm:expr) => {
        impl Real for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            #[inline(always)]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn exp(self) -> Self {
                <$t>::exp(self)
            }
            #[inline(always)]
            fn ln(self) -> Self {
                <$t>::ln(self)
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
            fn elu_in_place(x: &mut [Self]) {
                <$t as EluKernel>::elu_kernel(x)
            }
            fn elu_backward_in_place(grad: &mut [Self], output: &[Self]) {
                <$t as EluKernel>::elu_backward_kernel(grad, output)
            }
            fn bias_elu_in_place(y: &mut [Self], bias: &[Self], elu: bool) {
                if bias.is_empty() {
                    return;
                }
                if elu {
                    <$t as EluKernel>::bias_elu_kernel(y, bias)
                } else {
                    for row in y.chunks_exact_mut(bias.len()) {
                        row.iter_mut().zip(bias).for_each(|(v, &b)| *v += b);
                    }
                }
            }
            fn gemm(
                m: usize,
                k: usize,
                n: usize,
                alpha: Self,
                a: &[Self],
                transpose_a: bool,
                b: &[Self],
                transpose_b: bool,
                beta: Self,
                c: &mut [Self],
            ) {
                assert!(a.len() >= m * k && b.len() >= k * n && c.len() >= m * n, "gemm shape");
                if m == 0 || n == 0 {
                    return;
                }
                let (rsa, csa) = strides(m, k, transpose_a);
                let (rsb, csb) = strides(k, n, transpose_b);
                // gemm's convention: dst = alpha_dst·dst + beta_prod·lhs·rhs, with column stride first.
                let read_dst = beta != Self::ZERO;
                // SAFETY: the asserts above guarantee every index the strides reach lies in the slices,
                // and `c` is a unique borrow.
                unsafe {
                    $gemm(
                        m,
                        n,
                        k,
                        c.as_mut_ptr(),
                        1,
                        n as isize,
                        read_dst,
                        a.as_ptr(),
                        csa,
                        rsa,
                        b.as_ptr(),
                        csb,
                        rsb,
                        beta,
                        alpha,
                        false,
                        false,
                        false,
                        gemm_common::Parallelism::None,
                    );
                }
            }
        }
    };
}

trait EluKernel: Sized {
    fn elu_kernel(x: &mut [Self]);
    fn elu_backward_kernel(grad: &mut [Self], output: &[Self]);
    fn bias_elu_kernel(y: &mut [Self], bias: &[Self]);
}

impl EluKernel for f32 {
    #[inline]
    fn elu_kernel(x: &mut [f32]) {
        // The widest vector unit the CPU has. Rust never fuses a·b + c on its own, so every path computes
        // the same bits; the wider ones only do more lanes per instruction.
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the CPU has AVX-512F (checked on the line above).
                return unsafe { elu_f32_avx512(x) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2 (checked on the line above).
                return unsafe { elu_f32_avx2(x) };
            }
        }
        elu_f32(x)
    }

    #[inline]
    fn elu_backward_kernel(grad: &mut [f32], output: &[f32]) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the CPU has AVX-512F (checked on the line above).
                return unsafe { elu_backward_avx512(grad, output) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2 (checked on the line above).
                return unsafe { elu_backward_avx2(grad, output) };
            }
        }
        elu_backward(grad, output)
    }

    #[inline]
    fn bias_elu_kernel(y: &mut [f32], bias: &[f32]) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the CPU has AVX-512F (checked on the line above).
                return unsafe { bias_elu_f32_avx512(y, bias) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2 (checked on the line above).
                return unsafe { bias_elu_f32_avx2(y, bias) };
            }
        }
        bias_elu_f32(y, bias)
    }
}

/// `y = ELU(y + bias)` row by row on `f32`, branch-free so that LLVM vectorises it.
#[inline(always)]
fn bias_elu_f32(y: &mut [f32], bias: &[f32]) {
    for row in y.chunks_exact_mut(bias.len()) {
        for (v, &b) in row.iter_mut().zip(bias) {
            let s = *v + b;
            let e = crate::fast_exp::exp_f32(s.min(0.0)) - 1.0;
            *v = if s > 0.0 { s } else { e };
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn bias_elu_f32_avx512(y: &mut [f32], bias: &[f32]) {
    bias_elu_f32(y, bias)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn bias_elu_f32_avx2(y: &mut [f32], bias: &[f32]) {
    bias_elu_f32(y, bias)
}

/// ELU on `f32`, branch-free (a select, no call) so that LLVM vectorises the loop.
#[inline(always)]
fn elu_f32(x: &mut [f32]) {
    for v in x.iter_mut() {
        let e = crate::fast_exp::exp_f32(v.min(0.0)) - 1.0;
        *v = if *v > 0.0 { *v } else { e };
    }
}

/// `grad ⊙ ELU'` from ELU's output `y`: 1 where y > 0, else y + 1 (= eˣ). Branch-free.
#[inline(always)]
fn elu_backward<T: Real>(grad: &mut [T], output: &[T]) {
    for (g, &y) in grad.iter_mut().zip(output) {
        *g *= if y > T::ZERO { T::ONE } else { y + T::ONE };
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn elu_f32_avx512(x: &mut [f32]) {
    elu_f32(x)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn elu_f32_avx2(x: &mut [f32]) {
    elu_f32(x)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn elu_backward_avx512(grad: &mut [f32], output: &[f32]) {
    elu_backward(grad, output)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn elu_backward_avx2(grad: &mut [f32], output: &[f32]) {
    elu_backward(grad, output)
}

impl EluKernel for f64 {
    fn elu_kernel(x: &mut [f64]) {
        for v in x.iter_mut() {
            if *v <= 0.0 {
                *v = v.exp_m1();
            }
        }
    }

    fn elu_backward_kernel(grad: &mut [f64], output: &[f64]) {
        elu_backward(grad, output)
    }

    fn bias_elu_kernel(y: &mut [f64], bias: &[f64]) {
        for row in y.chunks_exact_mut(bias.len()) {
            row.iter_mut().zip(bias).for_each(|(v, &b)| *v += b);
        }
        Self::elu_kernel(y)
    }
}

impl_real!(f32, (gemm_f32::gemm::f32::get_gemm_fn()));
impl_real!(f64, (gemm_f64::gemm::f64::get_gemm_fn()));

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gemm_transposes_match_naive() {
        let (m, k, n) = (3, 4, 5);
        let a: Vec<f64> = (0..m * k).map(|i| i as f64 * 0.5 - 2.0).collect();
        let b: Vec<f64> = (0..k * n).map(|i| (i as f64).sin()).collect();
        let mut naive = vec![0.0; m * n];
        for i in 0..m {
            for j in 0..n {
                naive[i * n + j] = (0..k).map(|p| a[i * k + p] * b[p * n + j]).sum();
            }
        }
        let at: Vec<f64> = (0..k * m).map(|idx| a[(idx % m) * k + idx / m]).collect();
        let bt: Vec<f64> = (0..n * k).map(|idx| b[(idx % k) * n + idx / k]).collect();
        for (aa, ta) in [(&a, false), (&at, true)] {
            for (bb, tb) in [(&b, false), (&bt, true)] {
                let mut c = vec![1.0; m * n];
                f64::gemm(m, k, n, 2.0, aa, ta, bb, tb, 3.0, &mut c);
                for (x, y) in c.iter().zip(&naive) {
                    assert!((x - (2.0 * y + 3.0)).abs() < 1e-12);
                }
            }
        }
    }

    /// The vectorised ELU paths (AVX-512 or AVX2, whichever this CPU has) give the portable loop's bits.
    #[test]
    fn dispatched_elu_matches_portable_bit_for_bit() {
        let mut rng = deterministic_rng::Rng::seed_from_u64(3);
        let mut x = vec![0f32; 4099];
        rng.fill_standard_normal(&mut x);
        x.iter_mut().for_each(|v| *v *= 4.0);
        x[..4].copy_from_slice(&[0.0, -0.0, -90.0, 1e-30]);
        let (mut fast, mut portable) = (x.clone(), x.clone());
        f32::elu_in_place(&mut fast);
        elu_f32(&mut portable);
        assert!(fast.iter().zip(&portable).all(|(a, b)| a.to_bits() == b.to_bits()));
        let mut g = vec![0f32; x.len()];
        rng.fill_standard_normal(&mut g);
        let (mut fast_g, mut portable_g) = (g.clone(), g.clone());
        f32::elu_backward_in_place(&mut fast_g, &fast);
        elu_backward(&mut portable_g, &portable);
        assert!(fast_g.iter().zip(&portable_g).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert!(fast_g.iter().zip(&g).zip(&fast).all(|((a, b), &y)| if y > 0.0 { a == b } else { a.abs() <= b.abs() }));
        // The fused epilogue equals bias-add then ELU.
        let bias: Vec<f32> = (0..37).map(|j| 0.1 * j as f32 - 1.5).collect();
        let rows = &x[..37 * 100];
        let mut fused = rows.to_vec();
        f32::bias_elu_in_place(&mut fused, &bias, true);
        let mut two_step = rows.to_vec();
        f32::bias_elu_in_place(&mut two_step, &bias, false);
        elu_f32(&mut two_step);
        assert!(fused.iter().zip(&two_step).all(|(a, b)| a.to_bits() == b.to_bits()));
    }
}
