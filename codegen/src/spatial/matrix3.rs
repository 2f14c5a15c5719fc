//! 3×3 matrices (rotations, general blocks of spatial matrices).

use super::Vector3;
use crate::scalar::Scalar;
use core::ops::{Add, Mul, Sub};

/// A 3×3 matrix, row-major: `self.0[row][col]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Matrix3<S>(pub [[S; 3]; 3]);

impl<S: Scalar> Matrix3<S> {
    /// The identity.
    pub fn identity() -> Self {
        let (o, z) = (S::one(), S::zero());
        Matrix3([[o, z, z], [z, o, z], [z, z, o]])
    }
    /// The zero matrix.
    pub fn zero() -> Self {
        Matrix3([[S::zero(); 3]; 3])
    }
    /// A matrix of constants.
    pub fn constant(m: [[f64; 3]; 3]) -> Self {
        Matrix3(m.map(|r| r.map(S::constant)))
    }
    /// Column `j`.
    pub fn column(&self, j: usize) -> Vector3<S> {
        Vector3([self.0[0][j], self.0[1][j], self.0[2][j]])
    }
    /// Row `i`.
    pub fn row(&self, i: usize) -> Vector3<S> {
        Vector3(self.0[i])
    }
    /// The cross-product matrix `[w]×`, with `[w]× x = w × x`.
    pub fn skew(w: &Vector3<S>) -> Self {
        let z = S::zero();
        let [x, y, k] = w.0;
        Matrix3([[z, -k, y], [k, z, -x], [-y, x, z]])
    }
    /// Transpose.
    pub fn transpose(&self) -> Self {
        let m = &self.0;
        Matrix3([[m[0][0], m[1][0], m[2][0]], [m[0][1], m[1][1], m[2][1]], [m[0][2], m[1][2], m[2][2]]])
    }
    /// `self · x`.
    pub fn mul_vec(&self, x: &Vector3<S>) -> Vector3<S> {
        Vector3([self.row(0).dot(x), self.row(1).dot(x), self.row(2).dot(x)])
    }
    /// `selfᵀ · x`.
    pub fn transpose_mul_vec(&self, x: &Vector3<S>) -> Vector3<S> {
        Vector3([self.column(0).dot(x), self.column(1).dot(x), self.column(2).dot(x)])
    }
    /// `self · o`.
    pub fn mul_mat(&self, o: &Self) -> Self {
        let mut r = Self::zero();
        for i in 0..3 {
            for j in 0..3 {
                r.0[i][j] = self.0[i][0] * o.0[0][j] + self.0[i][1] * o.0[1][j] + self.0[i][2] * o.0[2][j];
            }
        }
        r
    }
    /// `s · self`.
    pub fn scale(&self, s: S) -> Self {
        Matrix3(self.0.map(|r| r.map(|x| x * s)))
    }
    /// Outer product `a bᵀ`.
    pub fn outer(a: &Vector3<S>, b: &Vector3<S>) -> Self {
        let mut r = Self::zero();
        for i in 0..3 {
            for j in 0..3 {
                r.0[i][j] = a[i] * b[j];
            }
        }
        r
    }
    /// Rotation by `angle` about the unit `axis` (Rodrigues): `cos·I + sin·[k]× + (1−cos)·k kᵀ`.
    ///
    /// With a constant axis along x, y or z the symbolic scalar folds this to the familiar
    /// sparse elementary rotation.
    pub fn axis_angle(axis: &Vector3<f64>, sin: S, cos: S) -> Self {
        // Along ±x, ±y or ±z: the elementary rotation, written directly so that the fixed entry is
        // exactly 1 (Rodrigues would give the symbolic `(1 − cos) + cos`).
        let nonzero: Vec<usize> = (0..3).filter(|&i| axis[i] != 0.0).collect();
        if let [i] = nonzero[..] {
            if axis[i].abs() == 1.0 {
                let s = if axis[i] > 0.0 { sin } else { -sin };
                let (j, k) = ((i + 1) % 3, (i + 2) % 3);
                let mut r = Self::zero();
                r.0[i][i] = S::one();
                r.0[j][j] = cos;
                r.0[k][k] = cos;
                r.0[k][j] = s;
                r.0[j][k] = -s;
                return r;
            }
        }
        let k: Vector3<S> = axis.cast();
        let one_minus_cos = S::one() - cos;
        let mut r = Self::zero();
        for i in 0..3 {
            for j in 0..3 {
                let mut x = k[i] * k[j] * one_minus_cos;
                if i == j {
                    x += cos;
                }
                r.0[i][j] = x;
            }
        }
        let s = Self::skew(&k).scale(sin);
        r + s
    }
    /// The rotation of a unit quaternion `(x, y, z, w)` (Hamilton, scalar last, as Pinocchio's `q`).
    pub fn from_quaternion(x: S, y: S, z: S, w: S) -> Self {
        let two = S::constant(2.0);
        let (xx, yy, zz) = (x * x, y * y, z * z);
        let (xy, xz, yz) = (x * y, x * z, y * z);
        let (wx, wy, wz) = (w * x, w * y, w * z);
        let one = S::one();
        Matrix3([
            [one - two * (yy + zz), two * (xy - wz), two * (xz + wy)],
            [two * (xy + wz), one - two * (xx + zz), two * (yz - wx)],
            [two * (xz - wy), two * (yz + wx), one - two * (xx + yy)],
        ])
    }
}

impl Matrix3<f64> {
    /// URDF roll-pitch-yaw: `R = Rz(yaw) · Ry(pitch) · Rx(roll)`.
    pub fn from_rpy(rpy: [f64; 3]) -> Self {
        let (sr, cr) = rpy[0].sin_cos();
        let (sp, cp) = rpy[1].sin_cos();
        let (sy, cy) = rpy[2].sin_cos();
        Matrix3([
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ])
    }
    /// Converts a matrix of `f64` constants into any scalar.
    pub fn cast<T: Scalar>(&self) -> Matrix3<T> {
        Matrix3::constant(self.0)
    }
}

impl<S: Scalar> Add for Matrix3<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        let mut r = self;
        for i in 0..3 {
            for j in 0..3 {
                r.0[i][j] += o.0[i][j];
            }
        }
        r
    }
}
impl<S: Scalar> Sub for Matrix3<S> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        let mut r = self;
        for i in 0..3 {
            for j in 0..3 {
                r.0[i][j] -= o.0[i][j];
            }
        }
        r
    }
}
impl<S: Scalar> Mul for Matrix3<S> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        self.mul_mat(&o)
    }
}
