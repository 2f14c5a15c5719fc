//! Constraint rows on the kinematic tree: assembly of the Delassus system (the fourth stage of a physics step) and
//! the velocity change of the impulses (part of the last).
//!
//! A row's Jacobian `j` (one contact direction, or one joint limit) is stored as at most two **pieces**, each a path
//! vector of one limb chain ([`crate::tree_factorization`]): the base coordinates, then the chain's. A contact of a
//! body with the ground is one piece (base + the body's chain); a contact between two bodies is the difference of
//! their point Jacobians at the same point, whose base columns cancel, so it is one piece per chain (or one when
//! both bodies share a chain or one is the base); a joint limit is one piece with a single ±1.
//!
//! With `M = Lᵀ·D·L`, `W = J·M⁻¹·Jᵀ = Zᵀ·D⁻¹·Z` where `Z = L⁻ᵀ·Jᵀ`. `L⁻ᵀ` maps a vector on a root path to the same
//! path, so `Z` is computed piece by piece, and two pieces on different chains overlap only in the base: the entry
//! of `W` is the sum over piece pairs of their `D⁻¹`-weighted dot product on the full path (same chain) or on the six
//! base coordinates (different chains). The velocity change is `M⁻¹·Jᵀ·λ = L⁻¹·D⁻¹·(Σ_r λ_r·Z_r)`.

use crate::contact_solver::{ContactProblem, MAX_ROWS};
use crate::tree_factorization::{gather, PathVector, TreeFactor, TreeShape, PATH_WIDTH};
use humanoid_dynamics::NV;

/// One piece of a row: a path vector on `chain`'s root path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Piece {
    /// The limb chain `[start, end)` ((6, 6): the base alone).
    pub chain: (usize, usize),
    /// Values at the base coordinates, then the chain's.
    pub values: PathVector,
}

/// One constraint row: the sum of its pieces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Row {
    pub count: usize,
    pub pieces: [Piece; 2],
    /// `D⁻¹·Z` of each piece, written by [`assemble`].
    scaled: [PathVector; 2],
}

impl Default for Row {
    fn default() -> Self {
        let empty = Piece { chain: (6, 6), values: [0.0; PATH_WIDTH] };
        Row { count: 0, pieces: [empty; 2], scaled: [[0.0; PATH_WIDTH]; 2] }
    }
}

impl Row {
    /// Empties the row (its storage is reused: nothing is cleared).
    pub fn clear(&mut self) {
        self.count = 0;
    }

    /// Adds `sign · values` on `chain`, merging with a piece on the same chain (the base-only chain merges into any).
    pub fn add(&mut self, chain: (usize, usize), values: &PathVector, sign: f64) {
        let base_only = chain.0 == chain.1;
        for piece in &mut self.pieces[..self.count] {
            if piece.chain == chain || base_only || piece.chain.0 == piece.chain.1 {
                if piece.chain.0 == piece.chain.1 {
                    piece.chain = chain;
                }
                for t in 0..PATH_WIDTH {
                    piece.values[t] += sign * values[t];
                }
                return;
            }
        }
        let piece = &mut self.pieces[self.count];
        piece.chain = chain;
        for t in 0..PATH_WIDTH {
            piece.values[t] = sign * values[t];
        }
        self.count += 1;
    }

    /// `Σ_k j_k·x_k` for a full velocity vector.
    pub fn dot(&self, x: &[f64; NV]) -> f64 {
        let mut sum = 0.0;
        for piece in &self.pieces[..self.count] {
            let path = gather(x, piece.chain);
            for t in 0..PATH_WIDTH {
                sum += piece.values[t] * path[t];
            }
        }
        sum
    }
}

/// Fills the Delassus matrix and free velocities of `problem` for `rows[..n]` (turning the rows into `Z = L⁻ᵀ·Jᵀ`
/// in place), with `v_free` the velocity without impulses.
pub(crate) fn assemble(
    factor: &TreeFactor,
    v_free: &[f64; NV],
    rows: &mut [Row; MAX_ROWS],
    n: usize,
    problem: &mut ContactProblem,
) {
    for r in 0..n {
        problem.free_velocity[r] = rows[r].dot(v_free);
    }
    let mut inverse_pivots = [0.0; NV];
    for (k, x) in inverse_pivots.iter_mut().enumerate() {
        *x = 1.0 / factor.pivot(k);
    }
    // Z, and D⁻¹·Z beside it.
    for row in rows[..n].iter_mut() {
        for (piece, scaled) in row.pieces[..row.count].iter_mut().zip(row.scaled.iter_mut()) {
            factor.solve_lt_path(piece.chain, &mut piece.values);
            let d = gather(&inverse_pivots, piece.chain);
            for t in 0..PATH_WIDTH {
                scaled[t] = piece.values[t] * d[t];
            }
        }
    }
    for r in 0..n {
        let row = &rows[r];
        for c in r..n {
            let other = &rows[c];
            let w = if row.count == 1 && other.count == 1 {
                // The common case (a foot point or a limit against another): one piece each.
                piece_product(0.0, &row.pieces[0], &row.scaled[0], &other.pieces[0])
            } else {
                let mut w = 0.0;
                for (p, zp) in row.pieces[..row.count].iter().zip(&row.scaled) {
                    for q in &other.pieces[..other.count] {
                        w = piece_product(w, p, zp, q);
                    }
                }
                w
            };
            problem.delassus[r][c] = w;
            problem.delassus[c][r] = w;
        }
    }
}

/// `w` plus the `D⁻¹`-weighted product of pieces `p` (whose `D⁻¹·Z` is `zp`) and `q`: on the whole path when they
/// share the chain, else on the base coordinates.
#[inline(always)]
fn piece_product(w: f64, p: &Piece, zp: &PathVector, q: &Piece) -> f64 {
    if p.chain == q.chain {
        accumulate::<PATH_WIDTH>(w, zp, &q.values)
    } else {
        accumulate::<6>(w, zp, &q.values)
    }
}

/// `w + Σ_{t < WIDTH} a_t·b_t`, added in order of `t` (a fixed width, so the loop is unrolled).
#[inline(always)]
fn accumulate<const WIDTH: usize>(mut w: f64, a: &PathVector, b: &PathVector) -> f64 {
    for t in 0..WIDTH {
        w += a[t] * b[t];
    }
    w
}

/// `M⁻¹·Jᵀ·λ` for the rows after [`assemble`] (which hold `Z`).
pub(crate) fn velocity_change(
    factor: &TreeFactor,
    shape: &TreeShape,
    rows: &[Row; MAX_ROWS],
    n: usize,
    lambda: &[f64; MAX_ROWS],
) -> [f64; NV] {
    let mut dv = [0.0; NV];
    for r in 0..n {
        let l = lambda[r];
        if l == 0.0 {
            continue;
        }
        for piece in &rows[r].pieces[..rows[r].count] {
            for t in 0..6 {
                dv[t] += piece.values[t] * l;
            }
            for (t, k) in (piece.chain.0..piece.chain.1).enumerate() {
                dv[k] += piece.values[6 + t] * l;
            }
        }
    }
    factor.solve_d(&mut dv);
    factor.solve_l(shape, &mut dv);
    dv
}

#[cfg(test)]
mod tests {
    use super::*;
    use humanoid_dynamics::NQ;

    /// Rows on one chain, on two chains and a joint-limit row: `W` and `M⁻¹·Jᵀ·λ` equal their dense definitions.
    #[test]
    fn delassus_and_velocity_change_match_the_dense_computation() {
        let shape = TreeShape::of_generated_model().unwrap();
        let chains = shape.chains().to_vec();
        let mut rng = deterministic_rng::Rng::direct_stream(3, 9);
        let mut q = [0.0; NQ];
        for x in q.iter_mut() {
            *x = rng.uniform_range_f64(-0.5, 0.5);
        }
        q[3..7].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
        let v: [f64; NV] = core::array::from_fn(|_| rng.uniform_range_f64(-1.0, 1.0));
        let mut mass = [[0.0; NV]; NV];
        let mut bias = [0.0; NV];
        crate::free_dynamics::mass_matrix_and_bias(&q, &v, 0.0, &mut mass, &mut bias);
        let mut factor = TreeFactor::default();
        assert!(factor.factorize(&shape, &mass));
        // Dense rows: base + chain 0; chain 1 and chain 3 without base; a limit on chain 2; base only.
        let mut dense = [[0.0; NV]; 4];
        let mut rows = [Row::default(); MAX_ROWS];
        let fill = |dense: &mut [f64; NV],
                    row: &mut Row,
                    chain: (usize, usize),
                    with_base: bool,
                    rng: &mut deterministic_rng::Rng| {
            let mut values = [0.0; PATH_WIDTH];
            if with_base {
                for t in 0..6 {
                    values[t] = rng.uniform_range_f64(-1.0, 1.0);
                    dense[t] += values[t];
                }
            }
            for (t, k) in (chain.0..chain.1).enumerate() {
                values[6 + t] = rng.uniform_range_f64(-1.0, 1.0);
                dense[k] += values[6 + t];
            }
            row.add(chain, &values, 1.0);
        };
        fill(&mut dense[0], &mut rows[0], chains[0], true, &mut rng);
        fill(&mut dense[1], &mut rows[1], chains[1], false, &mut rng);
        fill(&mut dense[1], &mut rows[1], chains[3], false, &mut rng);
        let limit = chains[2].0 + 1;
        let mut values = [0.0; PATH_WIDTH];
        values[6 + 1] = -1.0;
        rows[2].add(chains[2], &values, 1.0);
        dense[2][limit] = -1.0;
        fill(&mut dense[3], &mut rows[3], (6, 6), true, &mut rng);
        assert_eq!((rows[1].count, rows[3].count), (2, 1));
        let mut problem = ContactProblem::default();
        let n = 4;
        assemble(&factor, &v, &mut rows, n, &mut problem);
        // Dense M⁻¹·Jᵀ.
        let mut minv_jt = [[0.0; NV]; 4];
        for r in 0..n {
            minv_jt[r] = dense[r];
            factor.solve(&shape, &mut minv_jt[r]);
        }
        for r in 0..n {
            let u: f64 = (0..NV).map(|k| dense[r][k] * v[k]).sum();
            assert!((problem.free_velocity[r] - u).abs() < 1e-12, "u {r}");
            for c in 0..n {
                let w: f64 = (0..NV).map(|k| dense[r][k] * minv_jt[c][k]).sum();
                assert!(
                    (problem.delassus[r][c] - w).abs() < 1e-9 * (1.0 + w.abs()),
                    "W {r} {c}: {} vs {w}",
                    problem.delassus[r][c]
                );
            }
        }
        let mut lambda = [0.0; MAX_ROWS];
        lambda[..4].copy_from_slice(&[0.3, -0.7, 1.1, 0.5]);
        let dv = velocity_change(&factor, &shape, &rows, n, &lambda);
        for k in 0..NV {
            let expected: f64 = (0..n).map(|r| minv_jt[r][k] * lambda[r]).sum();
            assert!((dv[k] - expected).abs() < 1e-9 * (1.0 + expected.abs()), "dv {k}");
        }
    }
}
