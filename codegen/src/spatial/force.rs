//! Spatial force vectors (wrenches, momenta).

use super::{Motion, Vector3};
use crate::scalar::Scalar;
use core::ops::{Add, AddAssign, Neg, Sub, SubAssign};

/// A spatial force `(f, n)`, linear first: `n` is the moment about the frame's origin.
/// Momenta use the same type: `(linear momentum, angular momentum about the origin)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Force<S> {
    /// Linear part (force, linear momentum).
    pub linear: Vector3<S>,
    /// Angular part (moment, angular momentum) about the frame's origin.
    pub angular: Vector3<S>,
}

impl<S: Scalar> Force<S> {
    /// `(linear, angular)`.
    pub fn new(linear: Vector3<S>, angular: Vector3<S>) -> Self {
        Force { linear, angular }
    }
    /// The zero force.
    pub fn zero() -> Self {
        Force::new(Vector3::zero(), Vector3::zero())
    }
    /// As a 6-vector `[f; n]`.
    pub fn to_array(&self) -> [S; 6] {
        let (l, a) = (self.linear.0, self.angular.0);
        [l[0], l[1], l[2], a[0], a[1], a[2]]
    }
    /// From a 6-vector `[f; n]`.
    pub fn from_array(x: [S; 6]) -> Self {
        Force::new(Vector3([x[0], x[1], x[2]]), Vector3([x[3], x[4], x[5]]))
    }
    /// `s · self`.
    pub fn scale(&self, s: S) -> Self {
        Force::new(self.linear.scale(s), self.angular.scale(s))
    }
    /// The same force with its moment taken about the point `c` (same axes): `(f, n − c × f)`.
    pub fn shift_to_point(&self, c: &Vector3<S>) -> Self {
        Force::new(self.linear, self.angular - c.cross(&self.linear))
    }
    /// Power `m · self`.
    pub fn dot(&self, m: &Motion<S>) -> S {
        m.dot(self)
    }
}

impl<S: Scalar> Add for Force<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Force::new(self.linear + o.linear, self.angular + o.angular)
    }
}
impl<S: Scalar> Sub for Force<S> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Force::new(self.linear - o.linear, self.angular - o.angular)
    }
}
impl<S: Scalar> Neg for Force<S> {
    type Output = Self;
    fn neg(self) -> Self {
        Force::new(-self.linear, -self.angular)
    }
}
impl<S: Scalar> AddAssign for Force<S> {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
impl<S: Scalar> SubAssign for Force<S> {
    fn sub_assign(&mut self, o: Self) {
        *self = *self - o;
    }
}
