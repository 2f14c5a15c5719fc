//! The rigid-body algorithms, written once, generic over the scalar (one algorithm per file).
//!
//! Inputs follow Pinocchio's conventions (the table in docs/conventions.md):
//! `q = [p_base (world), quaternion (x, y, z, w), joint coordinates]` (length `nq`),
//! `v = [v_lin, ω (both in the base frame), joint rates]` (length `nv`), `a = v̇`,
//! gravity `(0, 0, −9.81)` in the world frame. Matrices are returned row-major as
//! `Vec` of rows.

pub mod aba;
pub mod centroidal;
pub mod centroidal_derivative;
pub mod com;
pub mod crba;
pub mod frames;
pub mod kinematics;
pub mod linear_solve;
pub mod rnea;

/// A dense row-major matrix: `m[row][col]`.
pub type Matrix<S> = Vec<Vec<S>>;

/// A `rows × cols` matrix of zeros.
pub fn zeros<S: crate::scalar::Scalar>(rows: usize, cols: usize) -> Matrix<S> {
    vec![vec![S::zero(); cols]; rows]
}
