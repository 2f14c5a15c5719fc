//! Sparse `LᵀDL` factorisation of the joint-space mass matrix along the kinematic tree (Featherstone, *Rigid Body
//! Dynamics Algorithms*, §6.5, "LTDL"), packed for a floating base with serial limbs.
//!
//! Factoring from the leaves to the root, `M = Lᵀ·D·L` with `L` unit lower triangular has no fill-in: `L[k][i]`
//! is non-zero only when velocity coordinate `i` is an ancestor of `k`. The free base is the chain of its six
//! coordinates; every limb is a serial chain hanging from it (legs and arms never couple). Row `k` is stored as its
//! values at the ancestors of `k` in ascending order, i.e. along its root path (base coordinates, then its chain),
//! in a fixed-width row. The ancestors of an ancestor of `k` are a prefix of `k`'s path, so every update is a
//! fixed-width vector operation (no index chasing); the factorisation needs ~670 multiply-adds for the humanoid
//! instead of a dense Cholesky's ~2.3 k.

use crate::error::SimError;
use humanoid_dynamics::{BODY_PARENTS, NUM_BODIES, NUM_JOINTS, NV};

/// Width of a packed row: the deepest coordinate's ancestors plus itself must fit (the legs need 11).
pub const PATH_WIDTH: usize = 12;

/// The tree shape: per velocity coordinate the first coordinate of its limb chain.
#[derive(Debug, Clone, PartialEq)]
pub struct TreeShape {
    /// For a joint coordinate `k ≥ 6`: the first coordinate of its chain (its ancestors are `0..6` and
    /// `chain_start[k]..k`). For a base coordinate: 6 (no chain part).
    chain_start: [usize; NV],
    /// The limb chains `[start, end)`, in increasing order.
    chains: Vec<(usize, usize)>,
}

impl TreeShape {
    /// The shape of the generated model ([`humanoid_dynamics::BODY_PARENTS`]: body `k + 1` is the child of joint
    /// `k`). Errors when a joint's parent is neither the base nor the previous joint (not serial limbs on a base),
    /// or a limb is longer than `PATH_WIDTH − 7` joints.
    pub fn of_generated_model() -> Result<Self, SimError> {
        if NUM_BODIES != NUM_JOINTS + 1 {
            return Err(SimError::InvalidConfig(format!(
                "the generated model has {NUM_BODIES} bodies for {NUM_JOINTS} joints (expected one body per joint)"
            )));
        }
        let mut chain_start = [6; NV];
        let mut chains: Vec<(usize, usize)> = Vec::new();
        for k in 0..NUM_JOINTS {
            let parent_body = BODY_PARENTS[k + 1];
            let dof = 6 + k;
            if parent_body == 0 {
                chain_start[dof] = dof;
                chains.push((dof, dof + 1));
            } else if parent_body == k && k > 0 {
                chain_start[dof] = chain_start[dof - 1];
                if let Some(last) = chains.last_mut() {
                    last.1 = dof + 1;
                }
            } else {
                return Err(SimError::InvalidConfig(format!(
                    "joint {k} hangs from body {parent_body}: the simulator needs serial limbs on the base"
                )));
            }
        }
        if let Some(&(s, e)) = chains.iter().find(|(s, e)| 6 + (e - s) > PATH_WIDTH) {
            return Err(SimError::InvalidConfig(format!(
                "a limb of {} joints is longer than the simulator supports",
                e - s
            )));
        }
        Ok(TreeShape { chain_start, chains })
    }

    /// Number of ancestors of coordinate `k` (its position on its root path).
    #[inline]
    pub fn depth(&self, k: usize) -> usize {
        if k < 6 {
            k
        } else {
            6 + (k - self.chain_start[k])
        }
    }

    /// Whether `i` is an ancestor of `k` or `k` itself.
    pub fn is_ancestor_or_self(&self, i: usize, k: usize) -> bool {
        i == k || (i < 6 && i < k) || (k >= 6 && i >= self.chain_start[k] && i < k)
    }

    /// The coordinates `[start, end)` of the limb chain that `k` belongs to (`(6, 6)` for a base coordinate).
    pub fn chain_of(&self, k: usize) -> (usize, usize) {
        self.chains.iter().copied().find(|&(s, e)| k >= s && k < e).unwrap_or((6, 6))
    }

    /// The limb chains `[start, end)`.
    pub fn chains(&self) -> &[(usize, usize)] {
        &self.chains
    }
}

/// A vector on one root path (base coordinates `0..6`, then a chain's), as [`TreeFactor`]'s path operations use.
pub type PathVector = [f64; PATH_WIDTH];

/// Gathers `b[0..6]` and `b[chain]` into a path vector (zero beyond).
#[inline]
pub fn gather(b: &[f64; NV], chain: (usize, usize)) -> PathVector {
    let mut x = [0.0; PATH_WIDTH];
    x[..6].copy_from_slice(&b[..6]);
    x[6..6 + chain.1 - chain.0].copy_from_slice(&b[chain.0..chain.1]);
    x
}

/// `M = Lᵀ·D·L`: row `k` of `L` packed as its values at the ancestors of `k` (ascending), zero beyond; `D` apart.
#[derive(Debug, Clone)]
pub struct TreeFactor {
    rows: [[f64; PATH_WIDTH]; NV],
    pivots: [f64; NV],
}

impl Default for TreeFactor {
    fn default() -> Self {
        TreeFactor { rows: [[0.0; PATH_WIDTH]; NV], pivots: [1.0; NV] }
    }
}

/// Eliminates one limb chain of `LEN` coordinates starting at `start`: Featherstone's LTDL restricted to the chain's
/// rows (leaf first), with the updates of the base rows accumulated into `base` (the base block, lower triangle,
/// shared by all limbs). Writes the chain's packed factor rows and pivots. `false` on a non-positive pivot.
fn eliminate_chain<const LEN: usize>(
    m: &[[f64; NV]; NV],
    start: usize,
    base: &mut [[f64; 6]; 6],
    rows: &mut [[f64; PATH_WIDTH]; NV],
    pivots: &mut [f64; NV],
) -> bool {
    let mut local = [[0.0; PATH_WIDTH]; LEN];
    for (j, row) in local.iter_mut().enumerate() {
        let k = start + j;
        row[..6].copy_from_slice(&m[k][..6]);
        row[6..6 + j + 1].copy_from_slice(&m[k][start..start + j + 1]);
    }
    for j in (0..LEN).rev() {
        let pivot = local[j][6 + j];
        if !(pivot > 0.0 && pivot.is_finite()) {
            return false;
        }
        let inverse_pivot = 1.0 / pivot;
        let (before, rest) = local.split_at_mut(j);
        let row = &mut rest[0];
        // Ancestors in the chain: local rows i < j, at path position 6 + i.
        // Whole-row updates: an ancestor's path is a prefix of this row's, so entries up to its diagonal are exact;
        // entries beyond it collect garbage, cleared at the end (never read before).
        for i in (0..j).rev() {
            let p = 6 + i;
            let a = row[p] * inverse_pivot;
            for t in 0..PATH_WIDTH {
                before[i][t] -= row[t] * a;
            }
            row[p] = a;
        }
        // Ancestors in the base: base rows p < 6 (their upper triangle collects garbage, never read).
        for p in (0..6).rev() {
            let a = row[p] * inverse_pivot;
            for t in 0..6 {
                base[p][t] -= row[t] * a;
            }
            row[p] = a;
        }
        pivots[start + j] = pivot;
    }
    for (j, row) in local.iter_mut().enumerate() {
        for x in row[6 + j..].iter_mut() {
            *x = 0.0;
        }
        rows[start + j] = *row;
    }
    true
}

impl TreeFactor {
    /// Factorises the full symmetric matrix `m` (only the ancestor entries of each row are read). Returns `false`
    /// when a pivot is not positive and finite (`m` not positive definite).
    pub fn factorize(&mut self, shape: &TreeShape, m: &[[f64; NV]; NV]) -> bool {
        let mut base = [[0.0; 6]; 6];
        for (i, row) in base.iter_mut().enumerate() {
            row[..i + 1].copy_from_slice(&m[i][..i + 1]);
        }
        // Limbs from the last to the first (any order gives the same result: their base updates commute).
        for &(start, end) in shape.chains().iter().rev() {
            let ok = match end - start {
                1 => eliminate_chain::<1>(m, start, &mut base, &mut self.rows, &mut self.pivots),
                2 => eliminate_chain::<2>(m, start, &mut base, &mut self.rows, &mut self.pivots),
                3 => eliminate_chain::<3>(m, start, &mut base, &mut self.rows, &mut self.pivots),
                4 => eliminate_chain::<4>(m, start, &mut base, &mut self.rows, &mut self.pivots),
                5 => eliminate_chain::<5>(m, start, &mut base, &mut self.rows, &mut self.pivots),
                6 => eliminate_chain::<6>(m, start, &mut base, &mut self.rows, &mut self.pivots),
                // Longer limbs are rejected by `TreeShape::of_generated_model`.
                _ => false,
            };
            if !ok {
                return false;
            }
        }
        // The base block: a dense 6×6 LTDL (its coordinates form a chain).
        for k in (0..6).rev() {
            let pivot = base[k][k];
            if !(pivot > 0.0 && pivot.is_finite()) {
                return false;
            }
            let inverse_pivot = 1.0 / pivot;
            let (before, rest) = base.split_at_mut(k);
            let row = &mut rest[0];
            for p in (0..k).rev() {
                let a = row[p] * inverse_pivot;
                for t in 0..6 {
                    before[p][t] -= row[t] * a;
                }
                row[p] = a;
            }
            self.pivots[k] = pivot;
            let mut packed = [0.0; PATH_WIDTH];
            packed[..k].copy_from_slice(&row[..k]);
            self.rows[k] = packed;
        }
        true
    }

    /// `D[k]`, the `k`-th pivot.
    #[inline]
    pub fn pivot(&self, k: usize) -> f64 {
        self.pivots[k]
    }

    /// `x ← L⁻ᵀ·x` for a vector on the root path of `chain` (see [`gather`]); the chain part of `L⁻ᵀ` only.
    #[inline]
    fn path_lt_chain(&self, chain: (usize, usize), x: &mut PathVector) {
        for k in (chain.0..chain.1).rev() {
            let xk = x[6 + k - chain.0];
            let row = &self.rows[k];
            for t in 0..PATH_WIDTH {
                x[t] -= row[t] * xk;
            }
        }
    }

    /// `x[0..6] ← L_base⁻ᵀ·x[0..6]`.
    #[inline]
    fn base_lt(&self, x: &mut [f64]) {
        for k in (1..6).rev() {
            let xk = x[k];
            let row = &self.rows[k];
            for t in 0..k {
                x[t] -= row[t] * xk;
            }
        }
    }

    /// `x ← L⁻ᵀ·x` for a path vector of `chain` (zero outside the base and the chain, as a contact Jacobian row of a
    /// point on that limb); the result lives on the same path.
    pub fn solve_lt_path(&self, chain: (usize, usize), x: &mut PathVector) {
        self.path_lt_chain(chain, x);
        self.base_lt(&mut x[..6]);
    }

    /// `b ← L⁻ᵀ·b`.
    pub fn solve_lt(&self, shape: &TreeShape, b: &mut [f64; NV]) {
        for &chain in shape.chains().iter().rev() {
            let mut x = gather(b, chain);
            self.path_lt_chain(chain, &mut x);
            b[..6].copy_from_slice(&x[..6]);
            b[chain.0..chain.1].copy_from_slice(&x[6..6 + chain.1 - chain.0]);
        }
        self.base_lt(&mut b[..6]);
    }

    /// `b ← D⁻¹·b`.
    pub fn solve_d(&self, b: &mut [f64; NV]) {
        for k in 0..NV {
            b[k] /= self.pivots[k];
        }
    }

    /// `b ← L⁻¹·b`.
    pub fn solve_l(&self, shape: &TreeShape, b: &mut [f64; NV]) {
        for k in 1..6 {
            let row = &self.rows[k];
            let mut sum = 0.0;
            for t in 0..k {
                sum += row[t] * b[t];
            }
            b[k] -= sum;
        }
        for &chain in shape.chains() {
            let mut x = gather(b, chain);
            for k in chain.0..chain.1 {
                let row = &self.rows[k];
                let mut sum = 0.0;
                for t in 0..PATH_WIDTH {
                    sum += row[t] * x[t];
                }
                x[6 + k - chain.0] -= sum;
            }
            b[chain.0..chain.1].copy_from_slice(&x[6..6 + chain.1 - chain.0]);
        }
    }

    /// `b ← M⁻¹·b`.
    pub fn solve(&self, shape: &TreeShape, b: &mut [f64; NV]) {
        self.solve_lt(shape, b);
        self.solve_d(b);
        self.solve_l(shape, b);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use humanoid_dynamics::{f64 as dynamics, NQ};

    fn random_configuration(seed: u64) -> [f64; NQ] {
        let mut rng = deterministic_rng::Rng::direct_stream(seed, 0);
        let mut q = [0.0; NQ];
        for x in q.iter_mut() {
            *x = rng.uniform_range_f64(-1.0, 1.0);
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
            let mut rng = deterministic_rng::Rng::direct_stream(seed, 9);
            let mut b = [0.0; NV];
            for x in b.iter_mut() {
                *x = rng.uniform_range_f64(-10.0, 10.0);
            }
            let mut x = b;
            factor.solve(&shape, &mut x);
            // The path L⁻ᵀ agrees with the full one on a vector supported on the base and one chain.
            let mut sparse = [0.0; NV];
            sparse[..6].copy_from_slice(&b[..6]);
            sparse[11..16].copy_from_slice(&b[11..16]);
            let mut full = sparse;
            factor.solve_lt(&shape, &mut full);
            let mut path = gather(&sparse, (11, 16));
            factor.solve_lt_path((11, 16), &mut path);
            assert_eq!(path, gather(&full, (11, 16)));
            assert!(full[6..11].iter().chain(full[16..].iter()).all(|&x| x == 0.0));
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
