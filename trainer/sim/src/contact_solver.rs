//! Velocity-level constraints: projected Gauss–Seidel on the Delassus system of the active contacts (with Coulomb
//! friction) and joint-limit rows (unilateral, frictionless).
//!
//! Per physics step the unknowns are the contact impulses `λ_i = (λ_n, λ_t1, λ_t2)` [N·s] in each contact's frame,
//! then one impulse `λ_j ≥ 0` per active joint limit [N·m·s]. The post-step constraint velocity is
//! `u = u_free + (W + R)·λ` with `W = J·M⁻¹·Jᵀ` (the Delassus matrix) and the compliance `R = r·diag(W)`. The
//! conditions are, per contact: `λ_n ≥ 0`, `u_n ≥ u_n*`, `λ_n·(u_n − u_n*) = 0` (Signorini with a target normal
//! velocity), and maximal dissipation inside the disc `‖λ_t‖ ≤ μ_i·λ_n` (Coulomb cone); per limit row the same
//! Signorini condition alone. Gauss–Seidel sweeps the contacts, then the limit rows; a contact's normal impulse is
//! projected on `λ_n ≥ 0`, then its tangential pair is solved with its 2×2 block and projected on the disc, so the
//! cone holds exactly after every sweep.

/// The most contacts the solver takes: the four toe/heel points and
/// [`crate::collision::MAX_DETECTED_CONTACTS`] others.
pub const MAX_CONTACT_POINTS: usize = 4 + crate::collision::MAX_DETECTED_CONTACTS;
/// The most joint-limit rows (one per joint).
pub const MAX_LIMIT_ROWS: usize = humanoid_dynamics::NUM_JOINTS;
/// Rows of the largest problem (3 per contact, 1 per limit).
pub const MAX_ROWS: usize = 3 * MAX_CONTACT_POINTS + MAX_LIMIT_ROWS;

/// One constraint problem; rows `3i..3i+3` are contact `i`'s `(normal, tangent 1, tangent 2)`, rows
/// `3·count + j` are limit row `j`.
#[derive(Debug, Clone)]
pub struct ContactProblem {
    /// Active contacts (≤ [`MAX_CONTACT_POINTS`]).
    pub count: usize,
    /// Active limit rows (≤ [`MAX_LIMIT_ROWS`]).
    pub limit_count: usize,
    /// Delassus matrix `J·M⁻¹·Jᵀ` [m/s per N·s], upper-left `rows()` block used; symmetric (the solver reads a
    /// column as the row of the same index).
    pub delassus: [[f64; MAX_ROWS]; MAX_ROWS],
    /// Constraint velocities [m/s, rad/s] without the impulses.
    pub free_velocity: [f64; MAX_ROWS],
    /// Target normal velocity `u_n*` per contact [m/s].
    pub normal_target: [f64; MAX_CONTACT_POINTS],
    /// Friction coefficient per contact.
    pub friction: [f64; MAX_CONTACT_POINTS],
    /// Target velocity per limit row [rad/s].
    pub limit_target: [f64; MAX_LIMIT_ROWS],
    /// Work space of the direct solve (its upper-left block is overwritten; kept to avoid clearing it every call).
    work: [[f64; MAX_ROWS]; MAX_ROWS],
}

impl Default for ContactProblem {
    fn default() -> Self {
        ContactProblem {
            count: 0,
            limit_count: 0,
            delassus: [[0.0; MAX_ROWS]; MAX_ROWS],
            free_velocity: [0.0; MAX_ROWS],
            normal_target: [0.0; MAX_CONTACT_POINTS],
            friction: [0.0; MAX_CONTACT_POINTS],
            limit_target: [0.0; MAX_LIMIT_ROWS],
            work: [[0.0; MAX_ROWS]; MAX_ROWS],
        }
    }
}

impl ContactProblem {
    /// Number of rows in use.
    pub fn rows(&self) -> usize {
        3 * self.count + self.limit_count
    }

    /// Target velocity of row `r` (tangential rows: 0).
    fn target(&self, r: usize) -> f64 {
        let contact_rows = 3 * self.count;
        if r >= contact_rows {
            self.limit_target[r - contact_rows]
        } else if r.is_multiple_of(3) {
            self.normal_target[r / 3]
        } else {
            0.0
        }
    }
}

/// Solves `problem` for the impulses `lambda` (its first `rows()` entries are the warm start on entry and the result
/// on return) with `iterations` Gauss–Seidel sweeps and relative compliance `regularization`; the sweeps stop early
/// once no impulse changes a constraint velocity by more than `tolerance` (`Δλ_r·W_rr`). Returns the number of
/// sweeps (0 when the direct solve was taken).
///
/// When the warm start had every contact sticking and every limit row pressing, first tries that case again: the
/// linear system `(W + R)·λ = u* − u_free` (target normal velocities, zero slip, limits at their targets) by
/// Cholesky. If its solution has `λ_n ≥ 0`, `λ_limit ≥ 0` and lies inside every cone, it is the exact solution of
/// the complementarity problem and is returned (the common case of a robot standing or in stance). Otherwise
/// projected Gauss–Seidel runs from the warm start.
pub fn solve(
    problem: &mut ContactProblem,
    iterations: usize,
    tolerance: f64,
    regularization: f64,
    lambda: &mut [f64; MAX_ROWS],
) -> usize {
    let n = problem.rows();
    let contact_rows = 3 * problem.count;
    let mut compliance = [0.0; MAX_ROWS];
    for r in 0..n {
        compliance[r] = regularization * problem.delassus[r][r];
    }
    // Only worth trying when the warm start (last step's impulses) had every contact pressing and inside its cone.
    let was_sticking = (0..problem.count).all(|i| {
        let (ln, l1, l2, mu) = (lambda[3 * i], lambda[3 * i + 1], lambda[3 * i + 2], problem.friction[i]);
        ln > 0.0 && l1 * l1 + l2 * l2 < 0.98 * mu * mu * ln * ln
    }) && (contact_rows..n).all(|r| lambda[r] > 0.0);
    if was_sticking && all_sticking(problem, &compliance, lambda) {
        return 0;
    }
    let problem = &*problem;
    let w = &problem.delassus;
    // Keep the warm start feasible.
    for i in 0..problem.count {
        project(&mut lambda[3 * i..3 * i + 3], problem.friction[i]);
    }
    for r in contact_rows..n {
        lambda[r] = lambda[r].max(0.0);
    }
    // u = u_free + (W + R)·λ, kept up to date as λ changes.
    let mut u = [0.0; MAX_ROWS];
    for r in 0..n {
        let mut value = problem.free_velocity[r] + compliance[r] * lambda[r];
        for c in 0..n {
            value += w[r][c] * lambda[c];
        }
        u[r] = value;
    }
    // Column `column` of W read as its row (W is symmetric, stored so exactly): contiguous, so it vectorises.
    let apply = |u: &mut [f64; MAX_ROWS], column: usize, delta: f64| {
        if delta != 0.0 {
            for (u, w) in u[..n].iter_mut().zip(&w[column][..n]) {
                *u += w * delta;
            }
            u[column] += compliance[column] * delta;
        }
    };
    for sweep in 1..=iterations {
        let mut largest_change: f64 = 0.0;
        for i in 0..problem.count {
            let b = 3 * i;
            let old = [lambda[b], lambda[b + 1], lambda[b + 2]];
            let diagonal = w[b][b] + compliance[b];
            if diagonal > 0.0 {
                lambda[b] = (lambda[b] - (u[b] - problem.normal_target[i]) / diagonal).max(0.0);
            }
            // Tangential pair with the new normal impulse: u_t + W_tn·Δλ_n.
            let dn = lambda[b] - old[0];
            let u1 = u[b + 1] + w[b + 1][b] * dn;
            let u2 = u[b + 2] + w[b + 2][b] * dn;
            let a11 = w[b + 1][b + 1] + compliance[b + 1];
            let a22 = w[b + 2][b + 2] + compliance[b + 2];
            let a12 = w[b + 1][b + 2];
            let det = a11 * a22 - a12 * a12;
            if det > 0.0 {
                lambda[b + 1] -= (a22 * u1 - a12 * u2) / det;
                lambda[b + 2] -= (a11 * u2 - a12 * u1) / det;
            }
            project(&mut lambda[b..b + 3], problem.friction[i]);
            for d in 0..3 {
                let delta = lambda[b + d] - old[d];
                largest_change = largest_change.max((delta * w[b + d][b + d]).abs());
                apply(&mut u, b + d, delta);
            }
        }
        for r in contact_rows..n {
            let diagonal = w[r][r] + compliance[r];
            if diagonal > 0.0 {
                let old = lambda[r];
                lambda[r] = (old - (u[r] - problem.target(r)) / diagonal).max(0.0);
                let delta = lambda[r] - old;
                largest_change = largest_change.max((delta * w[r][r]).abs());
                apply(&mut u, r, delta);
            }
        }
        if largest_change < tolerance {
            return sweep;
        }
    }
    iterations
}

/// Writes the solution of `(W + R)·λ = u* − u_free` into `lambda` and returns `true` if the system is positive
/// definite and the solution is inside every cone and presses every limit (else `lambda` is unchanged).
fn all_sticking(problem: &mut ContactProblem, compliance: &[f64; MAX_ROWS], lambda: &mut [f64; MAX_ROWS]) -> bool {
    let n = problem.rows();
    let mut x = [0.0; MAX_ROWS];
    for r in 0..n {
        x[r] = problem.target(r) - problem.free_velocity[r];
    }
    let a = &mut problem.work;
    for r in 0..n {
        a[r][..n].copy_from_slice(&problem.delassus[r][..n]);
        a[r][r] += compliance[r];
    }
    // In-place Cholesky a = G·Gᵀ (lower triangle).
    for j in 0..n {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if !(d > 0.0) {
            return false;
        }
        let d = d.sqrt();
        a[j][j] = d;
        let inverse = 1.0 / d;
        for i in j + 1..n {
            let mut v = a[i][j];
            for k in 0..j {
                v -= a[i][k] * a[j][k];
            }
            a[i][j] = v * inverse;
        }
    }
    for i in 0..n {
        let mut v = x[i];
        for k in 0..i {
            v -= a[i][k] * x[k];
        }
        x[i] = v / a[i][i];
    }
    for i in (0..n).rev() {
        let mut v = x[i];
        for k in i + 1..n {
            v -= a[k][i] * x[k];
        }
        x[i] = v / a[i][i];
    }
    for i in 0..problem.count {
        let (ln, l1, l2, mu) = (x[3 * i], x[3 * i + 1], x[3 * i + 2], problem.friction[i]);
        if !(ln >= 0.0) || l1 * l1 + l2 * l2 > mu * mu * ln * ln {
            return false;
        }
    }
    if !(3 * problem.count..n).all(|r| x[r] >= 0.0) {
        return false;
    }
    lambda[..n].copy_from_slice(&x[..n]);
    true
}

/// Projects `(λ_n, λ_t1, λ_t2)` onto `λ_n ≥ 0`, `‖λ_t‖ ≤ μ·λ_n` (radial projection of the tangential part).
fn project(point: &mut [f64], mu: f64) {
    if point[0] <= 0.0 {
        point[0] = 0.0;
        point[1] = 0.0;
        point[2] = 0.0;
        return;
    }
    let limit = mu * point[0];
    let tangential = (point[1] * point[1] + point[2] * point[2]).sqrt();
    if tangential > limit {
        let scale = limit / tangential;
        point[1] *= scale;
        point[2] *= scale;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit point mass on the ground: W = I. Pressing down and sideways.
    fn point_mass(free: [f64; 3]) -> ContactProblem {
        let mut p = ContactProblem { count: 1, ..Default::default() };
        p.friction[0] = 0.5;
        for r in 0..3 {
            p.delassus[r][r] = 1.0;
        }
        p.free_velocity[..3].copy_from_slice(&free);
        p
    }

    #[test]
    fn sticking_inside_the_cone() {
        let mut p = point_mass([-1.0, 0.3, 0.0]);
        let mut lambda = [0.0; MAX_ROWS];
        solve(&mut p, 20, 1e-12, 0.0, &mut lambda);
        assert!((lambda[0] - 1.0).abs() < 1e-12);
        assert!((lambda[1] + 0.3).abs() < 1e-12);
    }

    #[test]
    fn sliding_on_the_cone_boundary() {
        let mut p = point_mass([-1.0, 2.0, 0.0]);
        let mut lambda = [0.0; MAX_ROWS];
        solve(&mut p, 20, 1e-12, 0.0, &mut lambda);
        assert!((lambda[0] - 1.0).abs() < 1e-12);
        assert!((lambda[1] + 0.5).abs() < 1e-12);
    }

    /// Two points on a rigid body (coupled rows): the direct sticking solution satisfies the equations exactly and
    /// PGS converges to the same impulses.
    #[test]
    fn direct_sticking_solution_matches_gauss_seidel() {
        let mut p = ContactProblem { count: 2, ..Default::default() };
        p.friction[..2].fill(1.0);
        let w = [
            [2.0, 0.1, 0.0, 0.8, 0.0, 0.1],
            [0.1, 1.5, 0.2, 0.0, 0.4, 0.0],
            [0.0, 0.2, 1.7, 0.1, 0.0, 0.3],
            [0.8, 0.0, 0.1, 2.2, 0.1, 0.0],
            [0.0, 0.4, 0.0, 0.1, 1.4, 0.2],
            [0.1, 0.0, 0.3, 0.0, 0.2, 1.6],
        ];
        for r in 0..6 {
            p.delassus[r][..6].copy_from_slice(&w[r]);
        }
        p.free_velocity[..6].copy_from_slice(&[-1.0, 0.1, -0.05, -0.8, -0.1, 0.02]);
        let compliance = [0.0; MAX_ROWS];
        let mut direct = [0.0; MAX_ROWS];
        assert!(all_sticking(&mut p, &compliance, &mut direct), "sticking");
        for r in 0..6 {
            let u: f64 = p.free_velocity[r] + (0..6).map(|c| w[r][c] * direct[c]).sum::<f64>();
            assert!(u.abs() < 1e-12, "row {r}: {u}");
        }
        // Gauss–Seidel alone (a tighter cone would reject the direct path, so compare through the iteration).
        let mut lambda = [0.0; MAX_ROWS];
        let mut q = p.clone();
        q.count = 2;
        let n = 6;
        let mut u = [0.0; MAX_ROWS];
        for _ in 0..200 {
            for r in 0..n {
                u[r] = q.free_velocity[r] + (0..n).map(|c| w[r][c] * lambda[c]).sum::<f64>();
                lambda[r] -= u[r] / w[r][r];
            }
        }
        for r in 0..6 {
            assert!((lambda[r] - direct[r]).abs() < 1e-9);
        }
        // With μ too small for sticking, the direct path is rejected.
        p.friction[..2].fill(0.01);
        assert!(!all_sticking(&mut p, &compliance, &mut [0.0; MAX_ROWS]));
    }

    #[test]
    fn separating_point_gets_no_impulse() {
        let mut p = point_mass([0.5, 2.0, 1.0]);
        let mut lambda = [0.0; MAX_ROWS];
        lambda[..2].copy_from_slice(&[3.0, 1.0]);
        solve(&mut p, 5, 1e-12, 0.0, &mut lambda);
        assert_eq!(&lambda[..3], &[0.0, 0.0, 0.0]);
    }

    /// A unit-inertia joint pushed into its limit (free rate −2 rad/s, target 0): the limit row takes exactly the
    /// impulse that stops it, alone and next to a contact; a joint moving away gets none.
    #[test]
    fn limit_rows_stop_the_joint_and_release() {
        let mut p = ContactProblem { count: 0, limit_count: 1, ..Default::default() };
        p.delassus[0][0] = 1.0;
        p.free_velocity[0] = -2.0;
        let mut lambda = [0.0; MAX_ROWS];
        solve(&mut p, 20, 1e-12, 0.0, &mut lambda);
        assert!((lambda[0] - 2.0).abs() < 1e-12);
        // Warm-started and pressing: the direct path gives the same.
        assert_eq!(solve(&mut p, 20, 1e-12, 0.0, &mut lambda), 0);
        assert!((lambda[0] - 2.0).abs() < 1e-12);
        p.free_velocity[0] = 1.0;
        solve(&mut p, 20, 1e-12, 0.0, &mut lambda);
        assert_eq!(lambda[0], 0.0);
        // With a contact coupled to it (W_nl = 0.5).
        let mut p = point_mass([-1.0, 0.0, 0.0]);
        p.limit_count = 1;
        p.delassus[3][3] = 1.0;
        p.delassus[0][3] = 0.5;
        p.delassus[3][0] = 0.5;
        p.free_velocity[3] = -2.0;
        let mut lambda = [0.0; MAX_ROWS];
        solve(&mut p, 200, 1e-14, 0.0, &mut lambda);
        // λ_n + 0.5 λ_l = 1, 0.5 λ_n + λ_l = 2 → λ_n = 0, λ_l = 2 (λ_n ≥ 0 binds at 0: check u_n ≥ 0).
        let u_n = -1.0 + lambda[0] + 0.5 * lambda[3];
        let u_l = -2.0 + 0.5 * lambda[0] + lambda[3];
        assert!(u_n >= -1e-10 && u_l.abs() < 1e-10 && lambda[0] >= 0.0, "{:?}", &lambda[..4]);
        assert!((lambda[0] * u_n).abs() < 1e-10);
    }
}
