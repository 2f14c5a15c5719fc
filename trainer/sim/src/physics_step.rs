//! One physics step of one environment: PD torques, dynamics, contact impulses, integration.
//!
//! Semi-implicit (symplectic) Euler with velocity-level contact:
//! 1. `τ` = PD (coupled, clipped) + joint friction, evaluated at the current state;
//! 2. `M(q)` (generated CRBA, armature included) and `b(q, v) = rnea(q, v, 0)` (gravity, Coriolis), plus the exact
//!    terms of the base mass offset (a point mass at the base centre of mass);
//! 3. `M = LᵀDL` along the tree ([`crate::tree_factorization`], packed, no fill-in), free velocity `v_f = v + dt·M⁻¹(τ − b + f_ext)`;
//! 4. contact points closer to the ground than the margin: linear rows of the generated LOCAL_WORLD_ALIGNED
//!    Jacobians in the contact frame, `W = J·M⁻¹·Jᵀ = Zᵀ·D⁻¹·Z` with `Z = L⁻ᵀ·Jᵀ`, impulses from
//!    [`crate::contact_solver`], `v⁺ = v_f + M⁻¹·Jᵀ·λ`;
//! 5. joint rates clamped to the velocity limits, then `q⁺ = q ⊕ v⁺·dt` on SE(3) × ℝ¹⁸.

use crate::actuation::{friction_torques, pd_torques};
use crate::config::SimConfig;
use crate::contact_solver::{self, ContactProblem, MAX_ROWS};
use crate::illegal_contact::{Proxy, NUM_ILLEGAL_CONTACT_BODIES};
use crate::integrate::{cross, integrate};
use crate::state::{EnvState, NUM_CONTACT_POINTS};
use crate::tree_factorization::{gather, PathVector, TreeFactor, TreeShape, PATH_WIDTH};
use humanoid_dynamics::{f64 as dynamics, BODY_COMS, NQ, NUM_JOINTS, NV};

/// Fixed data derived from the generated model once.
#[derive(Debug, Clone)]
pub(crate) struct ModelData {
    pub shape: TreeShape,
    /// Velocity coordinates `[start, end)` of the leg chain each contact point moves with.
    pub point_chain: [(usize, usize); NUM_CONTACT_POINTS],
    pub base_com: [f64; 3],
    pub proxies: [Proxy; NUM_ILLEGAL_CONTACT_BODIES],
}

impl ModelData {
    pub fn new() -> Result<Self, crate::SimError> {
        let shape = TreeShape::of_generated_model()?;
        let mut point_chain = [(6, 6); NUM_CONTACT_POINTS];
        for (point, chain) in point_chain.iter_mut().enumerate() {
            let foot = ["right_foot", "left_foot"][crate::state::CONTACT_POINT_FOOT[point]];
            let body = humanoid_dynamics::BODY_NAMES.iter().position(|&b| b == foot).ok_or_else(|| {
                crate::SimError::InvalidConfig(format!("the generated model has no body named {foot:?}"))
            })?;
            if body == 0 {
                return Err(crate::SimError::InvalidConfig(format!("{foot:?} is the base")));
            }
            *chain = shape.chain_of(6 + body - 1);
        }
        Ok(ModelData { shape, point_chain, base_com: BODY_COMS[0], proxies: crate::illegal_contact::proxies()? })
    }
}

/// Per-thread work space (never stored in an environment).
pub(crate) struct Scratch {
    mass: [[f64; NV]; NV],
    factor: TreeFactor,
    jacobian: [[f64; NV]; 6],
    rows: [PathVector; MAX_ROWS],
    problem: ContactProblem,
}

impl Default for Scratch {
    fn default() -> Self {
        Scratch {
            mass: [[0.0; NV]; NV],
            factor: TreeFactor::default(),
            jacobian: [[0.0; NV]; 6],
            rows: [[0.0; PATH_WIDTH]; MAX_ROWS],
            problem: ContactProblem::default(),
        }
    }
}

/// Contact point positions \[m\], world frame, at `q` (CONTACT_FRAMES order).
pub(crate) fn contact_positions(q: &[f64; NQ]) -> [[f64; 3]; NUM_CONTACT_POINTS] {
    let mut p = [[0.0; 3]; NUM_CONTACT_POINTS];
    dynamics::right_heel_position(q, &mut p[0]);
    dynamics::right_toe_position(q, &mut p[1]);
    dynamics::left_heel_position(q, &mut p[2]);
    dynamics::left_toe_position(q, &mut p[3]);
    p
}

/// Linear LOCAL_WORLD_ALIGNED Jacobians (world frame, 3 rows) of a foot's toe and heel on the foot's root path
/// (see [`crate::tree_factorization::gather`]).
pub(crate) struct FootJacobians {
    pub toe: [PathVector; 3],
    pub heel: [PathVector; 3],
}

/// The toe Jacobian from the generated function, and the heel's from it: both points are fixed on the foot, so
/// `v_heel = v_toe + ω × (p_heel − p_toe)`, i.e. `J_heel = J_toe,lin − (p_heel − p_toe) × J_ω` column by column.
/// `foot` 0 = right, 1 = left; `positions` from [`contact_positions`] at `q`; `chain` = the foot's leg chain.
pub(crate) fn foot_point_jacobians(
    foot: usize,
    q: &[f64; NQ],
    positions: &[[f64; 3]; NUM_CONTACT_POINTS],
    chain: (usize, usize),
    work: &mut [[f64; NV]; 6],
) -> FootJacobians {
    let (heel, toe) = (2 * foot, 2 * foot + 1);
    if foot == 0 {
        dynamics::right_toe_jacobian(q, work);
    } else {
        dynamics::left_toe_jacobian(q, work);
    }
    let rows: [PathVector; 6] = core::array::from_fn(|r| gather(&work[r], chain));
    let d = [positions[heel][0] - positions[toe][0], positions[heel][1] - positions[toe][1], positions[heel][2] - positions[toe][2]];
    let mut heel_rows = [[0.0; PATH_WIDTH]; 3];
    for t in 0..PATH_WIDTH {
        let w = [rows[3][t], rows[4][t], rows[5][t]];
        let dxw = cross(&d, &w);
        for r in 0..3 {
            heel_rows[r][t] = rows[r][t] - dxw[r];
        }
    }
    FootJacobians { toe: [rows[0], rows[1], rows[2]], heel: heel_rows }
}

/// Orthonormal tangents `(t1, t2)` with `t1 × t2 = n` for a unit normal `n`.
fn tangent_basis(n: &[f64; 3]) -> ([f64; 3], [f64; 3]) {
    let a = if n[0].abs() < 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
    let d = a[0] * n[0] + a[1] * n[1] + a[2] * n[2];
    let t = [a[0] - d * n[0], a[1] - d * n[1], a[2] - d * n[2]];
    let norm = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
    let t1 = [t[0] / norm, t[1] / norm, t[2] / norm];
    let t2 = cross(n, &t1);
    (t1, t2)
}

/// Advances `env` by `config.physics_dt` with targets `env.joint_targets` and the extra base wrench `base_wrench`
/// (`[force (N); moment (N·m)]` about the base origin, base frame). Writes `q`, `v`, `v_dot`, torques, contact
/// forces/positions and foot flags. Returns `false` when the mass matrix is not positive definite or the new state
/// is not finite (the caller resets the environment).
pub(crate) fn physics_step(
    config: &SimConfig,
    model: &ModelData,
    env: &mut EnvState,
    scratch: &mut Scratch,
    base_wrench: Option<&[f64; 6]>,
) -> bool {
    let dt = config.physics_dt;
    let q = env.q;
    let v = env.v;
    let mut joint_q = [0.0; NUM_JOINTS];
    let mut joint_qd = [0.0; NUM_JOINTS];
    joint_q.copy_from_slice(&q[7..]);
    joint_qd.copy_from_slice(&v[6..]);
    let mut tau_pd = pd_torques(&config.actuators, &joint_q, &joint_qd, &env.joint_targets);
    let mut tau_friction = friction_torques(&config.actuators, &joint_qd);
    for k in 0..NUM_JOINTS {
        if config.locked_joints[k] {
            tau_pd[k] = 0.0;
            tau_friction[k] = 0.0;
        }
    }

    let mut bias = [0.0; NV];
    crate::free_dynamics::mass_matrix_and_bias(&q, &v, env.base_mass_offset, &mut scratch.mass, &mut bias);
    let mut force = [0.0; NV];
    for i in 0..NV {
        force[i] = -bias[i];
    }
    for k in 0..NUM_JOINTS {
        force[6 + k] += tau_pd[k] + tau_friction[k];
    }
    if let Some(w) = base_wrench {
        for i in 0..6 {
            force[i] += w[i];
        }
    }
    for k in 0..NUM_JOINTS {
        if config.locked_joints[k] {
            scratch.mass[6 + k][6 + k] += crate::config::LOCKED_JOINT_INERTIA;
        }
    }
    let shape = &model.shape;
    if !scratch.factor.factorize(shape, &scratch.mass) {
        return false;
    }
    let factor = &scratch.factor;
    let mut v_next = force;
    factor.solve(shape, &mut v_next);
    for i in 0..NV {
        v_next[i] = v[i] + dt * v_next[i];
    }

    // Contact.
    let positions = contact_positions(&q);
    let mut active = [0usize; NUM_CONTACT_POINTS];
    let mut normals = [[0.0; 3]; NUM_CONTACT_POINTS];
    let mut tangents = [([0.0; 3], [0.0; 3]); NUM_CONTACT_POINTS];
    let mut count = 0;
    for (point, p) in positions.iter().enumerate() {
        let (height, normal) = config.terrain.height_and_normal(p[0], p[1]);
        let gap = (p[2] - height) * normal[2];
        if gap < config.contact.margin {
            let problem = &mut scratch.problem;
            problem.normal_target[count] = if gap > 0.0 { -gap / dt } else { -config.contact.baumgarte * gap / dt };
            active[count] = point;
            normals[count] = normal;
            tangents[count] = tangent_basis(&normal);
            count += 1;
        }
    }
    let mut forces = [[0.0; 3]; NUM_CONTACT_POINTS];
    let mut warm_start = [0.0; MAX_ROWS];
    let mut foot_contact = [false; 2];
    if count > 0 {
        let mut lambda = [0.0; MAX_ROWS];
        // Contact rows on the point's root path (base + its leg chain; the Jacobian is zero elsewhere). One generated
        // Jacobian per foot: the heel's follows from the toe's (same body).
        let mut foot_jacobians: [Option<FootJacobians>; 2] = [None, None];
        for c in 0..count {
            let point = active[c];
            let foot = crate::state::CONTACT_POINT_FOOT[point];
            let chain = model.point_chain[point];
            let jacobians = foot_jacobians[foot].get_or_insert_with(|| {
                foot_point_jacobians(foot, &q, &positions, chain, &mut scratch.jacobian)
            });
            let linear = if point % 2 == 1 { &jacobians.toe } else { &jacobians.heel };
            let directions = [normals[c], tangents[c].0, tangents[c].1];
            for (d, direction) in directions.iter().enumerate() {
                let row = &mut scratch.rows[3 * c + d];
                for t in 0..PATH_WIDTH {
                    row[t] = direction[0] * linear[0][t] + direction[1] * linear[1][t] + direction[2] * linear[2][t];
                }
                lambda[3 * c + d] = env.warm_start[3 * point + d];
            }
        }
        let n = 3 * count;
        let problem = &mut scratch.problem;
        problem.count = count;
        // v_f and D⁻¹ on each leg's root path, gathered once per leg.
        let inverse_pivots = factor_inverse_pivots(factor);
        let legs = [model.point_chain[0], model.point_chain[2]];
        let leg_of = |point: usize| crate::state::CONTACT_POINT_FOOT[point];
        let path_v = [gather(&v_next, legs[0]), gather(&v_next, legs[1])];
        let path_d = [gather(&inverse_pivots, legs[0]), gather(&inverse_pivots, legs[1])];
        for r in 0..n {
            let leg = leg_of(active[r / 3]);
            let row = &scratch.rows[r];
            let mut u = 0.0;
            for t in 0..PATH_WIDTH {
                u += row[t] * path_v[leg][t];
            }
            problem.free_velocity[r] = u;
        }
        // Z = L⁻ᵀ·Jᵀ on each row's path, W = Zᵀ·D⁻¹·Z (points on different legs share only the base).
        let mut scaled = [[0.0; PATH_WIDTH]; MAX_ROWS];
        for r in 0..n {
            let leg = leg_of(active[r / 3]);
            factor.solve_lt_path(legs[leg], &mut scratch.rows[r]);
            for t in 0..PATH_WIDTH {
                scaled[r][t] = scratch.rows[r][t] * path_d[leg][t];
            }
        }
        for r in 0..n {
            let leg_r = leg_of(active[r / 3]);
            for c in r..n {
                let (zr, zc) = (&scaled[r], &scratch.rows[c]);
                let mut w = 0.0;
                if leg_of(active[c / 3]) == leg_r {
                    for t in 0..PATH_WIDTH {
                        w += zr[t] * zc[t];
                    }
                } else {
                    for t in 0..6 {
                        w += zr[t] * zc[t];
                    }
                }
                problem.delassus[r][c] = w;
                problem.delassus[c][r] = w;
            }
        }
        env.contact_solver_sweeps += contact_solver::solve(
            problem,
            env.friction_coefficient,
            config.contact.iterations,
            config.contact.tolerance,
            config.contact.regularization,
            &mut lambda,
        );
        // v⁺ = v_f + L⁻¹·D⁻¹·Z·λ.
        let mut dv = [0.0; NV];
        for r in 0..n {
            let l = lambda[r];
            if l != 0.0 {
                let chain = model.point_chain[active[r / 3]];
                let z = &scratch.rows[r];
                for t in 0..6 {
                    dv[t] += z[t] * l;
                }
                for (t, k) in (chain.0..chain.1).enumerate() {
                    dv[k] += z[6 + t] * l;
                }
            }
        }
        factor.solve_d(&mut dv);
        factor.solve_l(shape, &mut dv);
        for k in 0..NV {
            v_next[k] += dv[k];
        }
        for c in 0..count {
            let point = active[c];
            let (n_dir, (t1, t2)) = (normals[c], tangents[c]);
            let (ln, l1, l2) = (lambda[3 * c], lambda[3 * c + 1], lambda[3 * c + 2]);
            for k in 0..3 {
                forces[point][k] = (n_dir[k] * ln + t1[k] * l1 + t2[k] * l2) / dt;
            }
            warm_start[3 * point..3 * point + 3].copy_from_slice(&lambda[3 * c..3 * c + 3]);
            // Normal force > 0 on one of the foot's points (audit D4).
            if ln > 0.0 {
                foot_contact[crate::state::CONTACT_POINT_FOOT[point]] = true;
            }
        }
    }

    for k in 0..NUM_JOINTS {
        let limit = config.actuators.velocity_limit[k];
        v_next[6 + k] = if config.locked_joints[k] { 0.0 } else { v_next[6 + k].clamp(-limit, limit) };
    }
    let mut q_next = q;
    integrate(&mut q_next, &v_next, dt);
    if !(q_next.iter().all(|x| x.is_finite()) && v_next.iter().all(|x| x.is_finite() && x.abs() < DIVERGED_VELOCITY)) {
        return false;
    }
    for i in 0..NV {
        env.v_dot[i] = (v_next[i] - v[i]) / dt;
    }
    env.q = q_next;
    env.v = v_next;
    env.joint_torques = tau_pd;
    env.friction_torques = tau_friction;
    env.contact_forces = forces;
    env.contact_positions = positions;
    env.warm_start = warm_start;
    env.foot_contact = foot_contact;
    true
}

/// A base or joint speed above this [m/s, rad/s] counts as a diverged simulation (reset and reported like NaN).
pub(crate) const DIVERGED_VELOCITY: f64 = 1.0e4;

/// `1/D[k]` for every coordinate.
fn factor_inverse_pivots(factor: &TreeFactor) -> [f64; NV] {
    let mut out = [0.0; NV];
    for (k, x) in out.iter_mut().enumerate() {
        *x = 1.0 / factor.pivot(k);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heel_jacobian_from_the_toe_matches_the_generated_one() {
        let model = ModelData::new().unwrap();
        let mut rng = crate::rng::Rng::new(4, 4);
        for _ in 0..10 {
            let mut q = [0.0; NQ];
            for x in q.iter_mut() {
                *x = rng.uniform(-1.0, 1.0);
            }
            let n = (q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]).sqrt();
            for x in &mut q[3..7] {
                *x /= n;
            }
            let positions = contact_positions(&q);
            let mut work = [[0.0; NV]; 6];
            for foot in 0..2 {
                let chain = model.point_chain[2 * foot];
                let jacobians = foot_point_jacobians(foot, &q, &positions, chain, &mut work);
                let mut reference = [[0.0; NV]; 6];
                if foot == 0 {
                    dynamics::right_heel_jacobian(&q, &mut reference);
                } else {
                    dynamics::left_heel_jacobian(&q, &mut reference);
                }
                for r in 0..3 {
                    let expected = gather(&reference[r], chain);
                    for t in 0..PATH_WIDTH {
                        assert!((jacobians.heel[r][t] - expected[t]).abs() < 1e-12, "foot {foot} row {r} col {t}");
                    }
                    // Zero outside the path: the whole reference row lives on the base and this leg.
                    let mut outside = reference[r];
                    outside[..6].fill(0.0);
                    outside[chain.0..chain.1].fill(0.0);
                    assert!(outside.iter().all(|&x| x == 0.0));
                }
            }
        }
    }
}
