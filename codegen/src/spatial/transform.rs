//! Rigid transforms (SE(3)) acting on points, motions and forces.

use super::{Force, Matrix3, Motion, Vector3};
use crate::scalar::Scalar;

/// `aXb = (R, p)`: `R` holds frame `b`'s axes expressed in `a`, `p` is `b`'s origin in `a`.
/// A point with coordinates `x` in `b` has coordinates `R x + p` in `a` (Pinocchio's `aMb`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform<S> {
    /// Rotation (b's axes in a).
    pub rotation: Matrix3<S>,
    /// Translation (b's origin in a).
    pub translation: Vector3<S>,
}

impl<S: Scalar> Transform<S> {
    /// `(rotation, translation)`.
    pub fn new(rotation: Matrix3<S>, translation: Vector3<S>) -> Self {
        Transform { rotation, translation }
    }
    /// The identity.
    pub fn identity() -> Self {
        Transform::new(Matrix3::identity(), Vector3::zero())
    }
    /// `aXb · bXc = aXc`.
    pub fn compose(&self, o: &Transform<S>) -> Transform<S> {
        Transform::new(self.rotation.mul_mat(&o.rotation), self.act_point(&o.translation))
    }
    /// The inverse `bXa`.
    pub fn inverse(&self) -> Transform<S> {
        let rt = self.rotation.transpose();
        Transform::new(rt, -rt.mul_vec(&self.translation))
    }
    /// A point from `b` coordinates to `a` coordinates.
    pub fn act_point(&self, x: &Vector3<S>) -> Vector3<S> {
        self.rotation.mul_vec(x) + self.translation
    }
    /// A motion from `b` to `a`: `(R v + p × R ω, R ω)`.
    pub fn act_motion(&self, m: &Motion<S>) -> Motion<S> {
        let w = self.rotation.mul_vec(&m.angular);
        Motion::new(self.rotation.mul_vec(&m.linear) + self.translation.cross(&w), w)
    }
    /// A motion from `a` to `b`: `(Rᵀ (v − p × ω), Rᵀ ω)`.
    pub fn inverse_act_motion(&self, m: &Motion<S>) -> Motion<S> {
        Motion::new(
            self.rotation.transpose_mul_vec(&(m.linear - self.translation.cross(&m.angular))),
            self.rotation.transpose_mul_vec(&m.angular),
        )
    }
    /// A force from `b` to `a`: `(R f, R n + p × R f)`.
    pub fn act_force(&self, f: &Force<S>) -> Force<S> {
        let lin = self.rotation.mul_vec(&f.linear);
        Force::new(lin, self.rotation.mul_vec(&f.angular) + self.translation.cross(&lin))
    }
    /// A force from `a` to `b`: `(Rᵀ f, Rᵀ (n − p × f))`.
    pub fn inverse_act_force(&self, f: &Force<S>) -> Force<S> {
        Force::new(
            self.rotation.transpose_mul_vec(&f.linear),
            self.rotation.transpose_mul_vec(&(f.angular - self.translation.cross(&f.linear))),
        )
    }
}

impl Transform<f64> {
    /// From a URDF `<origin xyz rpy>`.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Transform::new(Matrix3::from_rpy(rpy), Vector3(xyz))
    }
    /// Converts constants into any scalar.
    pub fn cast<T: Scalar>(&self) -> Transform<T> {
        Transform::new(self.rotation.cast(), self.translation.cast())
    }
}
