//! The CAM rate k̇ = Ȧ_G v + A_G a, in world and base axes (the dCAM reward's inputs).

use crate::error::{Argument, EstimateError};
use crate::estimate::{mat_vec, quaternion};
use crate::input::{check_configuration, check_rates, check_result};
use crate::rotation::world_to_base;
use crate::scalar::Scalar;
use humanoid_dynamics::{NQ, NV};

/// The CAM and its rate, in world and base axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CamRate<T> {
    /// `k = (A_G v)[3..6]` (kg·m²/s), world-aligned axes about the CoM.
    pub cam_world: [T; 3],
    /// `Rᵀk` (kg·m²/s), base axes.
    pub cam_base: [T; 3],
    /// `k̇ = (Ȧ_G v + A_G a)[3..6]` (kg·m²/s²), world-aligned axes.
    pub cam_rate_world: [T; 3],
    /// `Rᵀk̇` (kg·m²/s²): the world rate rotated into base axes (not `d/dt(Rᵀk)`; docs/paper.md, D2).
    pub cam_rate_base: [T; 3],
}

impl<T: Scalar> CamRate<T> {
    /// `Σ_{i∈{x,y}} (Rᵀk)_i·(Rᵀk̇)_i` (kg²·m⁴/s³): the dCAM reward is `−max(0, ·)` of it (docs/paper.md, D2).
    pub fn damping_product(&self) -> T {
        self.cam_base[0] * self.cam_rate_base[0] + self.cam_base[1] * self.cam_rate_base[1]
    }
}

/// `k`, `k̇ = Ȧ_G(q, v)·v + A_G(q)·a` and both in base axes, from one
/// `centroidal_map_and_time_variation` call. `a = v̇` componentwise (Pinocchio's convention). Errors as
/// [`crate::cam_estimate`], and for a non-finite `a`.
pub fn cam_rate<T: Scalar>(q: &[T; NQ], v: &[T; NV], a: &[T; NV]) -> Result<CamRate<T>, EstimateError> {
    check_configuration(q)?;
    check_rates(v, Argument::V)?;
    check_rates(a, Argument::A)?;
    let mut map = [[T::ZERO; NV]; 6];
    let mut rate = [[T::ZERO; NV]; 6];
    T::centroidal_map_and_time_variation(q, v, &mut map, &mut rate);
    let h = mat_vec(&map, v);
    let (dv, ma) = (mat_vec(&rate, v), mat_vec(&map, a));
    let k = [h[3], h[4], h[5]];
    let k_dot = [dv[3] + ma[3], dv[4] + ma[4], dv[5] + ma[5]];
    check_result(&k)?;
    check_result(&k_dot)?;
    let quat = quaternion(q);
    Ok(CamRate {
        cam_world: k,
        cam_base: world_to_base(quat, k),
        cam_rate_world: k_dot,
        cam_rate_base: world_to_base(quat, k_dot),
    })
}
