//! Sparse `LᵀDL` factorisation of the joint-space mass matrix along the kinematic tree (Featherstone, *Rigid Body
//! Dynamics Algorithms*, §6.5, "LTDL"), packed for a floating base with serial limbs.
//!
//! Factoring from the leaves to the root, `M = Lᵀ·D·L` with `L` unit lower triangular has no fill-in: `L[k][i]`
//! is non-zero only when velocity coordinate `i` is an ancestor of `k`. The free base is the chain of its six
//! coordinates; every limb is a serial chain hanging from it (legs and arms never couple). Row `k` is stored packed
//! as its values at the ancestors of `k` in ascending order, then the diagonal. For such a tree the ancestors of an
//! ancestor of `k` are a prefix of `k`'s, so every update of the factorisation is a contiguous slice operation. The
//! humanoid's matrix has 179 such entries instead of 576, and factorising costs ~600 multiply-adds.

use crate::error::SimError;
use humanoid_dynamics::{BODY_PARENTS, NUM_BODIES, NUM_JOINTS, NV};

/// Entries of the packed lower triangle (Σ over coordinates of depth + 1).
const MAX_PACKED: usize = NV * (NV + 1) / 2;

/// The tree shape: per velocity coordinate the first coordinate of its limb chain.
#[derive(Debug, Clone, PartialEq)]
pub struct TreeShape {
    /// For a joint coordinate `k ≥ 6`: the first coordinate of its chain (its ancestors are `0..6` and
    /// `chain_start[k]..k`). For a base coordinate: 6 (no chain part).
    chain_start: [usize; NV],
    /// Offset of row `k` in the packed storage; `offset[NV]` is the total.
    offset: [usize; NV + 1],
}

impl TreeShape {
    /// The shape of the generated model ([`humanoid_dynamics::BODY_PARENTS`]: body `k + 1` is the child of joint
    /// `k`). Errors when a joint's parent is neither the base nor the previous joint (not serial limbs on a base).
    pub fn of_generated_model() -> Result<Self, SimError> {
        if NUM_BODIES != NUM_JOINTS + 1 {
            return Err(SimError::InvalidConfig(format!(
                "the generated model has {NUM_BODIES} bodies for {NUM_JOINTS} joints (expected one body per joint)"
            )));
        }
        let mut chain_start = [6; NV];
        for k in 0..NUM_JOINTS {
            let parent_body = BODY_PARENTS[k + 1];
            let dof = 6 + k;
            chain_start[dof] = if parent_body == 0 {
                dof
            } else if parent_body == k {
                chain_start[dof - 1]
            } else {
                return Err(SimError::InvalidConfig(format!(
                    "joint {k} hangs from body {parent_body}: the simulator needs serial limbs on the base"
                )));
            };
        }
        let mut offset = [0; NV + 1];
        for k in 0..NV {
            offset[k + 1] = offset[k] + Self::depth_of(&chain_start, k) + 1;
        }
        Ok(TreeShape { chain_start, offset })
    }

    fn depth_of(chain_start: &[usize; NV], k: usize) -> usize {
        if k < 6 {
            k
        } else {
            6 + (k - chain_start[k])
        }
    }

    /// Number of ancestors of coordinate `k`.
    #[inline]
    pub fn depth(&self, k: usize) -> usize {
        self.offset[k + 1] - self.offset[k] - 1
    }

    /// The `p`-th ancestor of `k` in ascending order.
    #[inline]
    fn ancestor(&self, k: usize, p: usize) -> usize {
        if p < 6 {
            p
        } else {
            self.chain_start[k] + (p - 6)
        }
    }

    /// Whether `i` is an ancestor of `k` or `k` itself.
    pub fn is_ancestor_or_self(&self, i: usize, k: usize) -> bool {
        i == k || (i < 6 && i < k) || (k >= 6 && i >= self.chain_start[k] && i < k)
    }

    /// The coordinates `[start, end)` of the limb chain that `k` belongs to (`(6, 6)` for a base coordinate).
    pub fn chain_of(&self, k: usize) -> (usize, usize) {
        if k < 6 {
            return (6, 6);
        }
        let start = self.chain_start[k];
        let mut end = k + 1;
        while end < NV && self.chain_start[end] == start {
            end += 1;
        }
        (start, end)
    }
}

/// `M = Lᵀ·D·L` in packed form.
#[derive(Debug, Clone)]
pub struct TreeFactor {
    packed: [f64; MAX_PACKED],
}

impl Default for TreeFactor {
    fn default() -> Self {
        TreeFactor { packed: [0.0; MAX_PACKED] }
    }
}

impl TreeFactor {
    /// Factorises the full symmetric matrix `m` (only the ancestor entries of each row are read). Returns `false`
    /// when a pivot is not positive and finite (`m` not positive definite).
    pub fn factorize(&mut self, shape: &TreeShape, m: &[[f64; NV]; NV]) -> bool {
        for k in 0..NV {
            let start = shape.offset[k];
            let depth = shape.depth(k);
            let row = &mut self.packed[start..start + depth + 1];
            for (p, value) in row.iter_mut().enumerate().take(depth) {
                *value = m[k][shape.ancestor(k, p)];
            }
            row[depth] = m[k][k];
        }
        for k in (0..NV).rev() {
            let depth = shape.depth(k);
            let (lower, rest) = self.packed.split_at_mut(shape.offset[k]);
            let row_k = &mut rest[..depth + 1];
            let pivot = row_k[depth];
            if !(pivot > 0.0 && pivot.is_finite()) {
                return false;
            }
            let inverse_pivot = 1.0 / pivot;
            for p in (0..depth).rev() {
                let i = shape.ancestor(k, p);
                let a = row_k[p] * inverse_pivot;
                let row_i = &mut lower[shape.offset[i]..shape.offset[i] + p + 1];
                for (x, &y) in row_i.iter_mut().zip(row_k[..p + 1].iter()) {
                    *x -= y * a;
                }
                row_k[p] = a;
            }
        }
        true
    }

    /// `D[k]`, the `k`-th pivot.
    #[inline]
    pub fn pivot(&self, shape: &TreeShape, k: usize) -> f64 {
        self.packed[shape.offset[k + 1] - 1]
    }

    /// `b ← L⁻ᵀ·b`.
    pub fn solve_lt(&self, shape: &TreeShape, b: &mut [f64; NV]) {
        for k in (0..NV).rev() {
            let bk = b[k];
            if bk == 0.0 {
                continue;
            }
            let row = &self.packed[shape.offset[k]..shape.offset[k + 1]];
            let base = k.min(6);
            for p in 0..base {
                b[p] -= row[p] * bk;
            }
            if k >= 6 {
                let s = shape.chain_start[k];
                for (t, bt) in b[s..k].iter_mut().enumerate() {
                    *bt -= row[6 + t] * bk;
                }
            }
        }
    }

    /// `b ← L⁻ᵀ·b` for a `b` that is zero outside the base coordinates `0..6` and the chain `[start, end)` (from
    /// [`TreeShape::chain_of`]); the result has the same support.
    pub fn solve_lt_on_chain(&self, shape: &TreeShape, chain: (usize, usize), b: &mut [f64; NV]) {
        for k in (chain.0..chain.1).rev() {
            let bk = b[k];
            let row = &self.packed[shape.offset[k]..shape.offset[k + 1]];
            for p in 0..6 {
                b[p] -= row[p] * bk;
            }
            for t in 0..(k - chain.0) {
                b[chain.0 + t] -= row[6 + t] * bk;
            }
        }
        for k in (1..6).rev() {
            let bk = b[k];
            let row = &self.packed[shape.offset[k]..shape.offset[k + 1]];
            for p in 0..k {
                b[p] -= row[p] * bk;
            }
        }
    }

    /// `b ← D⁻¹·b`.
    pub fn solve_d(&self, shape: &TreeShape, b: &mut [f64; NV]) {
        for k in 0..NV {
            b[k] /= self.pivot(shape, k);
        }
    }

    /// `b ← L⁻¹·b`.
    pub fn solve_l(&self, shape: &TreeShape, b: &mut [f64; NV]) {
        for k in 1..NV {
            let row = &self.packed[shape.offset[k]..shape.offset[k + 1]];
            let base = k.min(6);
            let mut sum = 0.0;
            for p in 0..base {
                sum += row[p] * b[p];
            }
            if k >= 6 {
                let s = shape.chain_start[k];
                for (t, &bt) in b[s..k].iter().enumerate() {
                    sum += row[6 + t] * bt;
                }
            }
            b[k] -= sum;
        }
    }

    /// `b ← M⁻¹·b`.
    pub fn solve(&self, shape: &TreeShape, b: &mut [f64; NV]) {
        self.solve_lt(shape, b);
        self.solve_d(shape, b);
        self.solve_l(shape, b);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use humanoid_dynamics::{f64 as dynamics, NQ};

    fn random_configuration(seed: u64) -> [f64; NQ] {
        let mut rng = crate::rng::Rng::new(seed, 0);
        let mut q = [0.0; NQ];
        for x in q.iter_mut() {
            *x = rng.uniform(-1.0, 1.0);
        }
        let norm = (q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]).sqrt();
        for x in &mut q[3..7] {
            *x /= norm;
        }
        q
    }

    #[test]
    fn generated_mass_matrix_has_the_tree_sparsity() {
        let shape = TreeShape::of_generated_model().unwrap();
        assert_eq!(shape.offset[NV], 179);
        let mut m = [[0.0; NV]; NV];
        dynamics::mass_matrix(&random_configuration(3), &mut m);
        for i in 0..NV {
            for j in 0..NV {
                if !shape.is_ancestor_or_self(i, j) && !shape.is_ancestor_or_self(j, i) {
                    assert_eq!(m[i][j], 0.0, "M[{i}][{j}] should be a structural zero");
                }
            }
        }
        assert_eq!(shape.chain_of(8), (6, 11));
        assert_eq!(shape.chain_of(22), (20, 24));
    }

    #[test]
    fn solve_inverts_the_mass_matrix() {
        let shape = TreeShape::of_generated_model().unwrap();
        let mut factor = TreeFactor::default();
        for seed in 0..20 {
            let mut m = [[0.0; NV]; NV];
            dynamics::mass_matrix(&random_configuration(seed), &mut m);
            assert!(factor.factorize(&shape, &m));
            let mut rng = crate::rng::Rng::new(seed, 9);
            let mut b = [0.0; NV];
            for x in b.iter_mut() {
                *x = rng.uniform(-10.0, 10.0);
            }
            let mut x = b;
            factor.solve(&shape, &mut x);
            // The chain-restricted L⁻ᵀ agrees with the full one on a vector supported on the base and one chain.
            let mut sparse = [0.0; NV];
            sparse[..6].copy_from_slice(&b[..6]);
            sparse[11..16].copy_from_slice(&b[11..16]);
            let mut full = sparse;
            factor.solve_lt(&shape, &mut full);
            factor.solve_lt_on_chain(&shape, (11, 16), &mut sparse);
            assert_eq!(sparse, full);
            for i in 0..NV {
                let row: f64 = (0..NV).map(|j| m[i][j] * x[j]).sum();
                assert!((row - b[i]).abs() < 1e-10 * (1.0 + b[i].abs()), "row {i}: {row} vs {}", b[i]);
            }
        }
    }

    #[test]
    fn not_positive_definite_is_reported() {
        let shape = TreeShape::of_generated_model().unwrap();
        let mut m = [[0.0; NV]; NV];
        dynamics::mass_matrix(&random_configuration(1), &mut m);
        m[10][10] = -1.0;
        assert!(!TreeFactor::default().factorize(&shape, &m));
    }
}
