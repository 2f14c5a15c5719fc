//! Small dense symmetric positive-definite solves, without square roots (LDLᵀ).

use crate::scalar::Scalar;

/// Solves `A x = b` for a symmetric positive-definite `N × N` matrix `A` by LDLᵀ (reads the lower triangle).
pub fn solve_symmetric<S: Scalar, const N: usize>(a: &[[S; N]; N], b: &[S; N]) -> [S; N] {
    // Factor A = L D Lᵀ, L unit lower triangular.
    let mut l = [[S::zero(); N]; N];
    let mut d = [S::zero(); N];
    let mut inv_d = [S::zero(); N];
    for j in 0..N {
        let mut dj = a[j][j];
        for k in 0..j {
            dj -= l[j][k] * l[j][k] * d[k];
        }
        d[j] = dj;
        inv_d[j] = S::one() / dj;
        for i in j + 1..N {
            let mut x = a[i][j];
            for k in 0..j {
                x -= l[i][k] * l[j][k] * d[k];
            }
            l[i][j] = x * inv_d[j];
        }
    }
    // Forward, diagonal, backward substitution.
    let mut y = *b;
    for i in 0..N {
        for k in 0..i {
            let t = l[i][k] * y[k];
            y[i] -= t;
        }
    }
    for i in 0..N {
        y[i] *= inv_d[i];
    }
    for i in (0..N).rev() {
        for k in i + 1..N {
            let t = l[k][i] * y[k];
            y[i] -= t;
        }
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_spd_system() {
        let a = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0]];
        let x = [1.0, -2.0, 0.5];
        let b = [0, 1, 2].map(|i| (0..3).map(|j| a[i][j] * x[j]).sum::<f64>());
        let got = solve_symmetric(&a, &b);
        for i in 0..3 {
            assert!((got[i] - x[i]).abs() < 1e-14, "{got:?}");
        }
    }
}
