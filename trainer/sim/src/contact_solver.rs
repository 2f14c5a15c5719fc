//! Velocity-level contact with Coulomb friction: projected Gauss–Seidel on the Delassus system of the active
//! contact points.
//!
//! Per physics step the unknowns are the contact impulses `λ_i = (λ_n, λ_t1, λ_t2)` [N·s] in each point's contact
//! frame. The post-step contact velocity is `u = u_free + (W + R)·λ` with `W = J·M⁻¹·Jᵀ` (the Delassus matrix) and
//! the compliance `R = r·diag(W)`. The conditions are, per point: `λ_n ≥ 0`, `u_n ≥ u_n*`, `λ_n·(u_n − u_n*) = 0`
//! (Signorini with a target normal velocity), and maximal dissipation inside the disc `‖λ_t‖ ≤ μ·λ_n` (Coulomb
//! cone). Gauss–Seidel sweeps the points; the normal impulse is projected on `λ_n ≥ 0`, then the tangential pair is
//! solved with its 2×2 block and projected on the disc, so the cone holds exactly after every sweep.

/// The most contact points the solver takes (toe and heel of each foot).
pub const MAX_CONTACT_POINTS: usize = 4;
/// Rows of the largest problem (3 per point).
pub const MAX_ROWS: usize = 3 * MAX_CONTACT_POINTS;

/// One contact problem; rows `3i..3i+3` are point `i`'s `(normal, tangent 1, tangent 2)`.
#[derive(Debug, Clone)]
pub struct ContactProblem {
    /// Active points (≤ [`MAX_CONTACT_POINTS`]).
    pub count: usize,
    /// Delassus matrix `J·M⁻¹·Jᵀ` [m/s per N·s], upper-left `3·count` block used.
    pub delassus: [[f64; MAX_ROWS]; MAX_ROWS],
    /// Contact-frame velocities [m/s] without contact impulses.
    pub free_velocity: [f64; MAX_ROWS],
    /// Target normal velocity `u_n*` per point [m/s].
    pub normal_target: [f64; MAX_CONTACT_POINTS],
}

impl Default for ContactProblem {
    fn default() -> Self {
        ContactProblem {
            count: 0,
            delassus: [[0.0; MAX_ROWS]; MAX_ROWS],
            free_velocity: [0.0; MAX_ROWS],
            normal_target: [0.0; MAX_CONTACT_POINTS],
        }
    }
}

/// Solves `problem` for the impulses `lambda` (contact frame, N·s; its first `3·count` entries are the warm start on
/// entry and the result on return) with friction coefficient `mu`, `iterations` Gauss–Seidel sweeps and relative
/// compliance `regularization`; the sweeps stop early once no impulse changes a contact velocity by more than
/// `tolerance` [m/s] (`Δλ_r·W_rr`). Returns the number of sweeps (0 when the direct sticking solve was taken).
///
/// When the warm start had every point sticking, first tries that case again: the linear system `(W + R)·λ = u* − u_free` (target
/// normal velocities, zero slip) by Cholesky. If its solution has `λ_n ≥ 0` and lies inside every cone, it is the
/// exact solution of the complementarity problem and is returned (the common case of a robot standing or in
/// stance). Otherwise projected Gauss–Seidel runs from the warm start.
pub fn solve(
    problem: &ContactProblem,
    mu: f64,
    iterations: usize,
    tolerance: f64,
    regularization: f64,
    lambda: &mut [f64; MAX_ROWS],
) -> usize {
    let n = 3 * problem.count;
    let w = &problem.delassus;
    let mut compliance = [0.0; MAX_ROWS];
    for r in 0..n {
        compliance[r] = regularization * w[r][r];
    }
    // Only worth trying when the warm start (last step's impulses) had every point pressing and inside its cone.
    let was_sticking = (0..problem.count).all(|i| {
        let (ln, l1, l2) = (lambda[3 * i], lambda[3 * i + 1], lambda[3 * i + 2]);
        ln > 0.0 && l1 * l1 + l2 * l2 < 0.98 * mu * mu * ln * ln
    });
    if was_sticking {
        if let Some(sticking) = all_sticking(problem, &compliance, mu) {
            lambda[..n].copy_from_slice(&sticking[..n]);
            return 0;
        }
    }
    // Keep the warm start inside the cone.
    for i in 0..problem.count {
        project(&mut lambda[3 * i..3 * i + 3], mu);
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
    let apply = |u: &mut [f64; MAX_ROWS], column: usize, delta: f64| {
        if delta != 0.0 {
            for r in 0..n {
                u[r] += w[r][column] * delta;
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
            project(&mut lambda[b..b + 3], mu);
            for d in 0..3 {
                let delta = lambda[b + d] - old[d];
                largest_change = largest_change.max((delta * w[b + d][b + d]).abs());
                apply(&mut u, b + d, delta);
            }
        }
        if largest_change < tolerance {
            return sweep;
        }
    }
    iterations
}

/// The solution of `(W + R)·λ = u* − u_free` if it is positive definite and the solution is inside every cone.
fn all_sticking(problem: &ContactProblem, compliance: &[f64; MAX_ROWS], mu: f64) -> Option<[f64; MAX_ROWS]> {
    let n = 3 * problem.count;
    let mut a = [[0.0; MAX_ROWS]; MAX_ROWS];
    let mut x = [0.0; MAX_ROWS];
    for r in 0..n {
        a[r][..n].copy_from_slice(&problem.delassus[r][..n]);
        a[r][r] += compliance[r];
        let target = if r % 3 == 0 { problem.normal_target[r / 3] } else { 0.0 };
        x[r] = target - problem.free_velocity[r];
    }
    // In-place Cholesky a = G·Gᵀ (lower triangle).
    for j in 0..n {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if !(d > 0.0) {
            return None;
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
        let (ln, l1, l2) = (x[3 * i], x[3 * i + 1], x[3 * i + 2]);
        if !(ln >= 0.0) || l1 * l1 + l2 * l2 > mu * mu * ln * ln {
            return None;
        }
    }
    Some(x)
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
        for r in 0..3 {
            p.delassus[r][r] = 1.0;
        }
        p.free_velocity[..3].copy_from_slice(&free);
        p
    }

    #[test]
    fn sticking_inside_the_cone() {
        let p = point_mass([-1.0, 0.3, 0.0]);
        let mut lambda = [0.0; MAX_ROWS];
        solve(&p, 0.5, 20, 1e-12, 0.0, &mut lambda);
        assert!((lambda[0] - 1.0).abs() < 1e-12);
        assert!((lambda[1] + 0.3).abs() < 1e-12);
    }

    #[test]
    fn sliding_on_the_cone_boundary() {
        let p = point_mass([-1.0, 2.0, 0.0]);
        let mut lambda = [0.0; MAX_ROWS];
        solve(&p, 0.5, 20, 1e-12, 0.0, &mut lambda);
        assert!((lambda[0] - 1.0).abs() < 1e-12);
        assert!((lambda[1] + 0.5).abs() < 1e-12);
    }

    /// Two points on a rigid body (coupled rows): the direct sticking solution satisfies the equations exactly and
    /// PGS converges to the same impulses.
    #[test]
    fn direct_sticking_solution_matches_gauss_seidel() {
        let mut p = ContactProblem { count: 2, ..Default::default() };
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
        let direct = all_sticking(&p, &compliance, 1.0).expect("sticking");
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
        assert!(all_sticking(&p, &compliance, 0.01).is_none());
    }

    #[test]
    fn separating_point_gets_no_impulse() {
        let p = point_mass([0.5, 2.0, 1.0]);
        let mut lambda = [3.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        solve(&p, 0.5, 5, 1e-12, 0.0, &mut lambda);
        assert_eq!(&lambda[..3], &[0.0, 0.0, 0.0]);
    }
}
