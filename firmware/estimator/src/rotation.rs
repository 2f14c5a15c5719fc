//! The base orientation from the quaternion in `q`, and vectors taken from world to base axes.

use crate::scalar::Scalar;

/// `Rᵀ·x` with `R` (base → world) the rotation of the unit quaternion `(x, y, z, w)` = `quat`, in
/// Pinocchio's convention (the same formula the generated functions use): a world-frame vector
/// expressed in base-frame axes.
pub fn world_to_base<T: Scalar>(quat: [T; 4], x: [T; 3]) -> [T; 3] {
    let r = rotation_matrix(quat);
    [
        r[0][0] * x[0] + r[1][0] * x[1] + r[2][0] * x[2],
        r[0][1] * x[0] + r[1][1] * x[1] + r[2][1] * x[2],
        r[0][2] * x[0] + r[1][2] * x[1] + r[2][2] * x[2],
    ]
}

/// `R` (row-major, base → world) of the unit quaternion `(x, y, z, w)`.
pub fn rotation_matrix<T: Scalar>(quat: [T; 4]) -> [[T; 3]; 3] {
    let [x, y, z, w] = quat;
    let two = T::ONE + T::ONE;
    [
        [T::ONE - two * (y * y + z * z), two * (x * y - z * w), two * (x * z + y * w)],
        [two * (x * y + z * w), T::ONE - two * (x * x + z * z), two * (y * z - x * w)],
        [two * (x * z - y * w), two * (y * z + x * w), T::ONE - two * (x * x + y * y)],
    ]
}

/// The observation's "mixed" CAM of a world-frame angular momentum `k`: `[(Rᵀk)_x, (Rᵀk)_y, k_z]`
/// (docs/paper.md §6.4: k^b_x, k^b_y in the base frame, k^w_z in the world frame).
pub fn mixed_frame<T: Scalar>(quat: [T; 4], k: [T; 3]) -> [T; 3] {
    let r = rotation_matrix(quat);
    [r[0][0] * k[0] + r[1][0] * k[1] + r[2][0] * k[2], r[0][1] * k[0] + r[1][1] * k[1] + r[2][1] * k[2], k[2]]
}
