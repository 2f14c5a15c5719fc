//! Articulated-body inertia: a general symmetric 6×6 spatial matrix.

use super::{Force, Inertia, Matrix3, Motion, Symmetric3, Transform};
use crate::scalar::Scalar;

/// A symmetric spatial matrix `[[A, B], [Bᵀ, D]]` mapping a motion `(v, ω)` to a force
/// `(A v + B ω, Bᵀ v + D ω)`; `A` and `D` symmetric.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArticulatedInertia<S> {
    /// Linear–linear block.
    pub a: Symmetric3<S>,
    /// Linear–angular block (force from angular velocity).
    pub b: Matrix3<S>,
    /// Angular–angular block.
    pub d: Symmetric3<S>,
}

impl<S: Scalar> ArticulatedInertia<S> {
    /// The matrix of a rigid-body inertia: `A = m·1`, `B = −[h]×`, `D = I_o`.
    pub fn from_rigid(i: &Inertia<S>) -> Self {
        ArticulatedInertia {
            a: Symmetric3::diagonal(i.mass),
            b: Matrix3::skew(&i.first_moment).scale(-S::one()),
            d: i.rotational,
        }
    }
    /// `self · m`.
    pub fn mul_motion(&self, m: &Motion<S>) -> Force<S> {
        Force::new(
            self.a.mul_vec(&m.linear) + self.b.mul_vec(&m.angular),
            self.b.transpose_mul_vec(&m.linear) + self.d.mul_vec(&m.angular),
        )
    }
    /// `self − u uᵀ / d` for a force-like column `u` (the rank-one update of the ABA).
    pub fn minus_scaled_outer(&self, u: &Force<S>, inv_d: S) -> Self {
        let (ul, ua) = (&u.linear, &u.angular);
        let ul_s = ul.scale(inv_d);
        ArticulatedInertia {
            a: self.a - Symmetric3::from_fn(|i, j| ul_s[i] * ul[j]),
            b: self.b - Matrix3::outer(&ul_s, ua),
            d: self.d - Symmetric3::from_fn(|i, j| ua[i] * ua[j] * inv_d),
        }
    }
    /// The same matrix seen from frame `a`, given `aXb` (this matrix is in `b`):
    /// rotate every block (`R · Rᵀ`), then shift the origin by `p`:
    /// `A' = A`, `B' = B − A[p]×`, `D' = D − Bᵀ[p]× + [p]×B − [p]×A[p]×`.
    pub fn transformed(&self, x: &Transform<S>) -> Self {
        let r = &x.rotation;
        let a = self.a.rotate(r);
        let b = r.mul_mat(&self.b).mul_mat(&r.transpose());
        let d = self.d.rotate(r);
        let px = Matrix3::skew(&x.translation);
        let a_px = a.to_matrix().mul_mat(&px);
        let b_new = b - a_px;
        // D' = D + [p]×B − Bᵀ[p]× − [p]×A[p]× ; with t = [p]×B − [p]×A[p]×/2, D' = D + t + tᵀ.
        let half = S::constant(0.5);
        let t = px.mul_mat(&b) - px.mul_mat(&a_px).scale(half);
        let d_new = d + Symmetric3::from_fn(|i, j| t.0[i][j] + t.0[j][i]);
        ArticulatedInertia { a, b: b_new, d: d_new }
    }
    /// As a full 6×6 matrix.
    pub fn to_matrix(&self) -> [[S; 6]; 6] {
        let mut out = [[S::zero(); 6]; 6];
        for i in 0..3 {
            for j in 0..3 {
                out[i][j] = self.a.get(i, j);
                out[i][3 + j] = self.b.0[i][j];
                out[3 + i][j] = self.b.0[j][i];
                out[3 + i][3 + j] = self.d.get(i, j);
            }
        }
        out
    }
}

impl<S: Scalar> core::ops::AddAssign for ArticulatedInertia<S> {
    fn add_assign(&mut self, o: Self) {
        self.a += o.a;
        self.b = self.b + o.b;
        self.d += o.d;
    }
}
