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
    ($t:ty, $gemm:path) => {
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
                // SAFETY: the asserts above guarantee every index the strides reach lies in the slices,
                // and `c` is a unique borrow.
                unsafe {
                    $gemm(
                        m,
                        k,
                        n,
                        alpha,
                        a.as_ptr(),
                        rsa,
                        csa,
                        b.as_ptr(),
                        rsb,
                        csb,
                        beta,
                        c.as_mut_ptr(),
                        n as isize,
                        1,
                    );
                }
            }
        }
    };
}

trait EluKernel: Sized {
    fn elu_kernel(x: &mut [Self]);
}

impl EluKernel for f32 {
    #[inline]
    fn elu_kernel(x: &mut [f32]) {
        // Branch-free body (a select, no call) so that LLVM vectorises the loop with baseline SSE2.
        for v in x.iter_mut() {
            let e = crate::fast_exp::exp_f32(v.min(0.0)) - 1.0;
            *v = if *v > 0.0 { *v } else { e };
        }
    }
}

impl EluKernel for f64 {
    fn elu_kernel(x: &mut [f64]) {
        for v in x.iter_mut() {
            if *v <= 0.0 {
                *v = v.exp_m1();
            }
        }
    }
}

impl_real!(f32, matrixmultiply::sgemm);
impl_real!(f64, matrixmultiply::dgemm);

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
}
