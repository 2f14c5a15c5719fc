//! 3-vectors.

use crate::scalar::Scalar;
use core::ops::{Add, AddAssign, Index, Mul, Neg, Sub, SubAssign};

/// A 3-vector `[x, y, z]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vector3<S>(pub [S; 3]);

impl<S: Scalar> Vector3<S> {
    /// `[x, y, z]`.
    #[inline]
    pub fn new(x: S, y: S, z: S) -> Self {
        Vector3([x, y, z])
    }
    /// The zero vector.
    #[inline]
    pub fn zero() -> Self {
        Vector3([S::zero(); 3])
    }
    /// A vector of constants.
    #[inline]
    pub fn constant(v: [f64; 3]) -> Self {
        Vector3([S::constant(v[0]), S::constant(v[1]), S::constant(v[2])])
    }
    /// Dot product.
    #[inline]
    pub fn dot(&self, o: &Self) -> S {
        self.0[0] * o.0[0] + self.0[1] * o.0[1] + self.0[2] * o.0[2]
    }
    /// Cross product `self × o`.
    #[inline]
    pub fn cross(&self, o: &Self) -> Self {
        let [a0, a1, a2] = self.0;
        let [b0, b1, b2] = o.0;
        Vector3([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])
    }
    /// `s · self`.
    #[inline]
    pub fn scale(&self, s: S) -> Self {
        Vector3([self.0[0] * s, self.0[1] * s, self.0[2] * s])
    }
    /// `self` rotated by the unit quaternion `(x, y, z, w)`: `v + w·t + u × t` with `t = 2 u × v`
    /// (cheaper than building the rotation matrix when only one vector is rotated).
    #[inline]
    pub fn rotated_by_quaternion(&self, x: S, y: S, z: S, w: S) -> Self {
        let u = Vector3([x, y, z]);
        let t = u.cross(self).scale(S::constant(2.0));
        *self + t.scale(w) + u.cross(&t)
    }
    /// Squared Euclidean norm.
    #[inline]
    pub fn norm_squared(&self) -> S {
        self.dot(self)
    }
}

impl Vector3<f64> {
    /// Converts a vector of `f64` constants into any scalar.
    #[inline]
    pub fn cast<T: Scalar>(&self) -> Vector3<T> {
        Vector3::constant(self.0)
    }
}

impl<S> Index<usize> for Vector3<S> {
    type Output = S;
    #[inline]
    fn index(&self, i: usize) -> &S {
        &self.0[i]
    }
}

impl<S: Scalar> Add for Vector3<S> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Vector3([self.0[0] + o.0[0], self.0[1] + o.0[1], self.0[2] + o.0[2]])
    }
}
impl<S: Scalar> Sub for Vector3<S> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Vector3([self.0[0] - o.0[0], self.0[1] - o.0[1], self.0[2] - o.0[2]])
    }
}
impl<S: Scalar> Neg for Vector3<S> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Vector3([-self.0[0], -self.0[1], -self.0[2]])
    }
}
impl<S: Scalar> AddAssign for Vector3<S> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl<S: Scalar> SubAssign for Vector3<S> {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
impl<S: Scalar> Mul<S> for Vector3<S> {
    type Output = Self;
    #[inline]
    fn mul(self, s: S) -> Self {
        self.scale(s)
    }
}
