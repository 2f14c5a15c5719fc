//! Spatial motion vectors (twists, accelerations, joint motion subspaces).

use super::{Force, Vector3};
use crate::scalar::Scalar;
use core::ops::{Add, AddAssign, Neg, Sub};

/// A spatial motion `(v, ω)`, linear first: `v` is the velocity of the point at the frame's
/// origin, `ω` the angular velocity, both in the frame's coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion<S> {
    /// Linear part.
    pub linear: Vector3<S>,
    /// Angular part.
    pub angular: Vector3<S>,
}

impl<S: Scalar> Motion<S> {
    /// `(linear, angular)`.
    pub fn new(linear: Vector3<S>, angular: Vector3<S>) -> Self {
        Motion { linear, angular }
    }
    /// The zero motion.
    pub fn zero() -> Self {
        Motion::new(Vector3::zero(), Vector3::zero())
    }
    /// From a 6-vector `[v; ω]`.
    pub fn from_array(x: [S; 6]) -> Self {
        Motion::new(Vector3([x[0], x[1], x[2]]), Vector3([x[3], x[4], x[5]]))
    }
    /// As a 6-vector `[v; ω]`.
    pub fn to_array(&self) -> [S; 6] {
        let (l, a) = (self.linear.0, self.angular.0);
        [l[0], l[1], l[2], a[0], a[1], a[2]]
    }
    /// Unit motion along coordinate `k` (0..6).
    pub fn unit(k: usize) -> Self {
        let mut x = [S::zero(); 6];
        x[k] = S::one();
        Self::from_array(x)
    }
    /// `s · self`.
    pub fn scale(&self, s: S) -> Self {
        Motion::new(self.linear.scale(s), self.angular.scale(s))
    }
    /// Motion cross product `self × m` (the rate of a motion carried by a frame moving at `self`).
    pub fn cross_motion(&self, m: &Motion<S>) -> Motion<S> {
        Motion::new(self.angular.cross(&m.linear) + self.linear.cross(&m.angular), self.angular.cross(&m.angular))
    }
    /// Force cross product `self ×* f`.
    pub fn cross_force(&self, f: &Force<S>) -> Force<S> {
        Force::new(self.angular.cross(&f.linear), self.angular.cross(&f.angular) + self.linear.cross(&f.linear))
    }
    /// Power `self · f`.
    pub fn dot(&self, f: &Force<S>) -> S {
        self.linear.dot(&f.linear) + self.angular.dot(&f.angular)
    }
}

impl<S: Scalar> Add for Motion<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Motion::new(self.linear + o.linear, self.angular + o.angular)
    }
}
impl<S: Scalar> Sub for Motion<S> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Motion::new(self.linear - o.linear, self.angular - o.angular)
    }
}
impl<S: Scalar> Neg for Motion<S> {
    type Output = Self;
    fn neg(self) -> Self {
        Motion::new(-self.linear, -self.angular)
    }
}
impl<S: Scalar> AddAssign for Motion<S> {
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}
