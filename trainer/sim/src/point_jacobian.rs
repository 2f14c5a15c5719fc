//! Linear velocity Jacobians of points fixed on a body, from the generated body placements and joint axes.
//!
//! For a point `p` (world) fixed on body `b`: the base columns are `[R | (R·e_j) × (p − o_base)]` (Pinocchio's
//! local base velocity, `v_p = R·(v + ω × r)`), and the column of each joint `k` on `b`'s root path is
//! `a_k × (p − o_k)` for a revolute joint (`a_k` its axis in the world, `o_k` its origin), `a_k` for a prismatic
//! one. A Jacobian lives on the root path of `b` ([`crate::tree_factorization`]'s path vectors): the base, then
//! `b`'s limb chain up to `b` (zero beyond).

use crate::integrate::cross;
use crate::tree_factorization::{PathVector, TreeShape, PATH_WIDTH};
use humanoid_dynamics::{JOINT_AXES, JOINT_IS_PRISMATIC, NUM_BODIES};

/// The chain `[start, end)` of body `body`'s limb ((6, 6) for the base) and the three world rows of the Jacobian of
/// the point `p` fixed on it, as path vectors of that chain. `with_base`: fill the base columns (else zero: for a
/// point shared by two bodies the base columns cancel).
pub(crate) fn point_jacobian(
    placements: &[[f64; 12]; NUM_BODIES],
    shape: &TreeShape,
    body: usize,
    p: &[f64; 3],
    with_base: bool,
) -> ((usize, usize), [PathVector; 3]) {
    let mut rows = [[0.0; PATH_WIDTH]; 3];
    if with_base {
        let base = &placements[0];
        let d = [p[0] - base[9], p[1] - base[10], p[2] - base[11]];
        for j in 0..3 {
            let column = [base[j], base[3 + j], base[6 + j]];
            let angular = cross(&column, &d);
            for r in 0..3 {
                rows[r][j] = column[r];
                rows[r][3 + j] = angular[r];
            }
        }
    }
    if body == 0 {
        return ((6, 6), rows);
    }
    let coordinate = 6 + body - 1;
    let chain = shape.chain_of(coordinate);
    for c in chain.0..=coordinate {
        let joint = c - 6;
        let carrier = &placements[joint + 1];
        let a = JOINT_AXES[joint];
        let axis = [
            carrier[0] * a[0] + carrier[1] * a[1] + carrier[2] * a[2],
            carrier[3] * a[0] + carrier[4] * a[1] + carrier[5] * a[2],
            carrier[6] * a[0] + carrier[7] * a[1] + carrier[8] * a[2],
        ];
        let column = if JOINT_IS_PRISMATIC[joint] {
            axis
        } else {
            cross(&axis, &[p[0] - carrier[9], p[1] - carrier[10], p[2] - carrier[11]])
        };
        let t = 6 + c - chain.0;
        for r in 0..3 {
            rows[r][t] = column[r];
        }
    }
    (chain, rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tree_factorization::gather;
    use humanoid_dynamics::{f64 as dynamics, BODY_NAMES, NQ, NV};

    /// The toe's Jacobian from placements and axes equals the generated one on the whole root path.
    #[test]
    fn point_jacobian_matches_the_generated_toe_jacobian() {
        let shape = TreeShape::of_generated_model().unwrap();
        let mut rng = deterministic_rng::Rng::direct_stream(7, 7);
        for _ in 0..10 {
            let mut q = [0.0; NQ];
            for x in q.iter_mut() {
                *x = rng.uniform_range_f64(-1.0, 1.0);
            }
            let n = (q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]).sqrt();
            for x in &mut q[3..7] {
                *x /= n;
            }
            let mut placements = [[0.0; 12]; NUM_BODIES];
            dynamics::body_placements(&q, &mut placements);
            for (foot, toe) in [("right_foot", "right_toe"), ("left_foot", "left_toe")] {
                let body = BODY_NAMES.iter().position(|&b| b == foot).unwrap();
                let mut p = [0.0; 3];
                let mut reference = [[0.0; NV]; 6];
                if toe == "right_toe" {
                    dynamics::right_toe_position(&q, &mut p);
                    dynamics::right_toe_jacobian(&q, &mut reference);
                } else {
                    dynamics::left_toe_position(&q, &mut p);
                    dynamics::left_toe_jacobian(&q, &mut reference);
                }
                let (chain, rows) = point_jacobian(&placements, &shape, body, &p, true);
                for r in 0..3 {
                    let expected = gather(&reference[r], chain);
                    for t in 0..PATH_WIDTH {
                        assert!((rows[r][t] - expected[t]).abs() < 1e-12, "{toe} row {r} col {t}");
                    }
                }
            }
        }
    }
}
