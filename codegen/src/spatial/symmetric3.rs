//! Symmetric 3×3 matrices (rotational inertias), storing only the six distinct entries so that
//! symbolic evaluation never computes an entry twice.

use super::{Matrix3, Vector3};
use crate::scalar::Scalar;
use core::ops::{Add, AddAssign, Sub, SubAssign};

/// A symmetric 3×3 matrix stored as `[xx, xy, xz, yy, yz, zz]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Symmetric3<S>(pub [S; 6]);

/// Index of `(i, j)` in the packed storage.
const fn packed(i: usize, j: usize) -> usize {
    let (a, b) = if i <= j { (i, j) } else { (j, i) };
    match (a, b) {
        (0, 0) => 0,
        (0, 1) => 1,
        (0, 2) => 2,
        (1, 1) => 3,
        (1, 2) => 4,
        _ => 5,
    }
}

/// The upper-triangle index pairs in packed order.
const UPPER: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];

impl<S: Scalar> Symmetric3<S> {
    /// The zero matrix.
    pub fn zero() -> Self {
        Symmetric3([S::zero(); 6])
    }
    /// `s · I`.
    pub fn diagonal(s: S) -> Self {
        let z = S::zero();
        Symmetric3([s, z, z, s, z, s])
    }
    /// Entry `(i, j)`.
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> S {
        self.0[packed(i, j)]
    }
    /// Builds from a function of the upper-triangle indices.
    pub fn from_fn(mut f: impl FnMut(usize, usize) -> S) -> Self {
        Symmetric3(UPPER.map(|(i, j)| f(i, j)))
    }
    /// As a full matrix.
    pub fn to_matrix(&self) -> Matrix3<S> {
        let mut m = Matrix3::zero();
        for i in 0..3 {
            for j in 0..3 {
                m.0[i][j] = self.get(i, j);
            }
        }
        m
    }
    /// `self · x`.
    pub fn mul_vec(&self, x: &Vector3<S>) -> Vector3<S> {
        let row = |i: usize| self.get(i, 0) * x[0] + self.get(i, 1) * x[1] + self.get(i, 2) * x[2];
        Vector3([row(0), row(1), row(2)])
    }
    /// `R · self · Rᵀ`.
    pub fn rotate(&self, r: &Matrix3<S>) -> Self {
        // t = R · self (general), result = t · Rᵀ (only the upper triangle).
        let mut t = Matrix3::zero();
        for i in 0..3 {
            for j in 0..3 {
                t.0[i][j] = r.0[i][0] * self.get(0, j) + r.0[i][1] * self.get(1, j) + r.0[i][2] * self.get(2, j);
            }
        }
        Self::from_fn(|i, j| t.0[i][0] * r.0[j][0] + t.0[i][1] * r.0[j][1] + t.0[i][2] * r.0[j][2])
    }
    /// `a bᵀ + b aᵀ`.
    pub fn symmetric_outer(a: &Vector3<S>, b: &Vector3<S>) -> Self {
        Self::from_fn(|i, j| a[i] * b[j] + b[i] * a[j])
    }
    /// `[a]×[b]× + [b]×[a]× = a bᵀ + b aᵀ − 2 (a·b) I`.
    pub fn skew_product_sum(a: &Vector3<S>, b: &Vector3<S>) -> Self {
        let two_dot = S::constant(2.0) * a.dot(b);
        Self::symmetric_outer(a, b) - Self::diagonal(two_dot)
    }
    /// `−[a]×[a]× = |a|² I − a aᵀ` (the parallel-axis term per unit mass).
    pub fn minus_skew_squared(a: &Vector3<S>) -> Self {
        Self::from_fn(|i, j| {
            let outer = a[i] * a[j];
            if i == j {
                a.norm_squared() - outer
            } else {
                -outer
            }
        })
    }
    /// `[w]× · self − self · [w]×` (symmetric; the rate of a rotational inertia spun at `w`).
    pub fn commutator_with_skew(&self, w: &Vector3<S>) -> Self {
        // t = [w]× · self; result = t + tᵀ because (self · [w]×)ᵀ = −[w]× · self.
        let t = Matrix3::skew(w).mul_mat(&self.to_matrix());
        Self::from_fn(|i, j| t.0[i][j] + t.0[j][i])
    }
    /// `s · self`.
    pub fn scale(&self, s: S) -> Self {
        Symmetric3(self.0.map(|x| x * s))
    }
}

impl Symmetric3<f64> {
    /// Converts constants into any scalar.
    pub fn cast<T: Scalar>(&self) -> Symmetric3<T> {
        Symmetric3(self.0.map(T::constant))
    }
}

impl<S: Scalar> Add for Symmetric3<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        let mut r = self;
        r += o;
        r
    }
}
impl<S: Scalar> Sub for Symmetric3<S> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        let mut r = self;
        r -= o;
        r
    }
}
impl<S: Scalar> AddAssign for Symmetric3<S> {
    fn add_assign(&mut self, o: Self) {
        for k in 0..6 {
            self.0[k] += o.0[k];
        }
    }
}
impl<S: Scalar> SubAssign for Symmetric3<S> {
    fn sub_assign(&mut self, o: Self) {
        for k in 0..6 {
            self.0[k] -= o.0[k];
        }
    }
}
