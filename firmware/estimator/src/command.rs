//! The policy's velocity command and the generalized velocity it stands for.

use crate::scalar::Scalar;
use humanoid_dynamics::NV;

/// A velocity command: forward `c_vx` and lateral `c_vy` speed (m/s, base frame) and yaw rate `c_ωz`
/// (rad/s, about the base z axis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityCommand<T> {
    /// Forward speed `c_vx` (m/s).
    pub vx: T,
    /// Lateral speed `c_vy` (m/s).
    pub vy: T,
    /// Yaw rate `c_ωz` (rad/s).
    pub wz: T,
}

impl<T: Scalar> VelocityCommand<T> {
    /// `v̂ = [c_vx, c_vy, 0, 0, 0, c_ωz, 0, …, 0]`: the command as a base twist (base frame) with every
    /// joint at rest (docs/paper.md §6.4).
    pub fn generalized_velocity(&self) -> [T; NV] {
        let mut v = [T::ZERO; NV];
        v[0] = self.vx;
        v[1] = self.vy;
        v[5] = self.wz;
        v
    }
}
