//! One physics step of one environment, in the stages of MuJoCo's `mj_step`:
//!
//! 1. **actuation** — `τ` = PD (coupled, clipped) + joint friction at the current state, zero on locked joints;
//! 2. **smooth dynamics** — `M(q)` (generated CRBA, armature included) and `b(q, v) = rnea(q, v, 0)` plus the exact
//!    terms of the base mass offset, with every body's placement and the contact points' positions, from one
//!    generated call (`physics_terms`: one `sincos` per joint); `M = LᵀDL` along the tree
//!    ([`crate::tree_factorization`]); the free velocity `v_f = v + dt·M⁻¹(τ − b + f_ext)`;
//! 3. **collision detection** — the toe/heel points against the terrain (closer than the margin), the URDF collision
//!    shapes against the terrain and against each other ([`crate::collision`]), the joints that would pass a
//!    position limit;
//! 4. **constraint assembly** — one row per contact direction (normal, two tangents) and per joint limit on the
//!    tree's root paths, `W = J·M⁻¹·Jᵀ`, `u_f = J·v_f`, target velocities ([`crate::constraints`]);
//! 5. **solve** — impulses by [`crate::contact_solver`] (Coulomb cones, unilateral limits);
//! 6. **integration** — `v⁺ = v_f + M⁻¹·Jᵀ·λ`, joint rates clamped to the velocity limits, `q⁺ = q ⊕ v⁺·dt` on
//!    SE(3) × ℝ¹⁸, and the reports (contact forces, illegal contact, limit torques).

use crate::actuation::{friction_torques, pd_torques};
use crate::collision::{CollisionModel, Contacts};
use crate::config::SimConfig;
use crate::constraints::{assemble, velocity_change, Row};
use crate::contact_solver::{self, ContactProblem, MAX_CONTACT_POINTS, MAX_ROWS};
use crate::illegal_contact::{report_index_of_shapes, NUM_ILLEGAL_CONTACT_BODIES};
use crate::integrate::{cross, integrate};
use crate::point_jacobian::point_jacobian;
use crate::state::{EnvState, CONTACT_POINT_FOOT, NUM_CONTACT_POINTS};
use crate::tree_factorization::{gather, PathVector, TreeFactor, TreeShape, PATH_WIDTH};
use humanoid_dynamics::{f64 as dynamics, BODY_COMS, NQ, NUM_BODIES, NUM_COLLISION_SHAPES, NUM_JOINTS, NV};

/// Fixed data derived from the generated model once.
#[derive(Debug, Clone)]
pub(crate) struct ModelData {
    pub shape: TreeShape,
    /// Velocity coordinates `[start, end)` of the leg chain each contact point moves with.
    pub point_chain: [(usize, usize); NUM_CONTACT_POINTS],
    pub base_com: [f64; 3],
    /// The collision shapes and the pairs that may touch.
    pub collision: CollisionModel,
    /// Per collision shape, its index in [`crate::ILLEGAL_CONTACT_BODY_NAMES`] (if listed).
    pub report_of_shape: [Option<usize>; NUM_COLLISION_SHAPES],
    /// The terrain's highest point \[m\] ([`crate::Terrain::highest`]; set by the simulator for its terrain).
    pub terrain_top: f64,
}

impl ModelData {
    pub fn new() -> Result<Self, crate::SimError> {
        let shape = TreeShape::of_generated_model()?;
        let mut point_chain = [(6, 6); NUM_CONTACT_POINTS];
        let mut foot_bodies = [0; 2];
        for (point, chain) in point_chain.iter_mut().enumerate() {
            let foot = ["right_foot", "left_foot"][CONTACT_POINT_FOOT[point]];
            let body = humanoid_dynamics::BODY_NAMES.iter().position(|&b| b == foot).ok_or_else(|| {
                crate::SimError::InvalidConfig(format!("the generated model has no body named {foot:?}"))
            })?;
            if body == 0 {
                return Err(crate::SimError::InvalidConfig(format!("{foot:?} is the base")));
            }
            foot_bodies[CONTACT_POINT_FOOT[point]] = body;
            *chain = shape.chain_of(6 + body - 1);
        }
        let collision = CollisionModel::of_generated_model(&foot_bodies)?;
        let report_of_shape = report_index_of_shapes(&collision)?;
        Ok(ModelData { shape, point_chain, base_com: BODY_COMS[0], collision, report_of_shape, terrain_top: 0.0 })
    }
}

/// Where a contact block came from (for the reports after the solve).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Source {
    /// Toe or heel point `k` of [`crate::CONTACT_POINT_NAMES`].
    FootPoint(usize),
    /// Collision shape `a` against the ground (`b` = `None`) or shape `b`.
    Shapes { a: usize, b: Option<usize> },
}

/// One contact of the problem: its origin and frame (normal first).
#[derive(Debug, Clone, Copy)]
struct Block {
    source: Source,
    frame: [[f64; 3]; 3],
}

/// One joint-limit row: the joint and the sign of its rate in the row (+1 lower limit, −1 upper).
#[derive(Debug, Clone, Copy)]
struct LimitRow {
    joint: usize,
    sign: f64,
}

/// Per-thread work space (never stored in an environment).
pub(crate) struct Scratch {
    mass: [[f64; NV]; NV],
    factor: TreeFactor,
    jacobian: [[f64; NV]; 6],
    placements: [[f64; 12]; NUM_BODIES],
    /// The collision shapes' contacts found by stage 3 (kept here: the list is large and reused).
    contacts: Contacts,
    rows: [Row; MAX_ROWS],
    problem: ContactProblem,
    blocks: [Block; MAX_CONTACT_POINTS],
    limits: [LimitRow; NUM_JOINTS],
}

impl Default for Scratch {
    fn default() -> Self {
        Scratch {
            mass: [[0.0; NV]; NV],
            factor: TreeFactor::default(),
            jacobian: [[0.0; NV]; 6],
            placements: [[0.0; 12]; NUM_BODIES],
            contacts: Contacts::default(),
            rows: [Row::default(); MAX_ROWS],
            problem: ContactProblem::default(),
            blocks: [Block { source: Source::FootPoint(0), frame: [[0.0; 3]; 3] }; MAX_CONTACT_POINTS],
            limits: [LimitRow { joint: 0, sign: 1.0 }; NUM_JOINTS],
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
    let d = [
        positions[heel][0] - positions[toe][0],
        positions[heel][1] - positions[toe][1],
        positions[heel][2] - positions[toe][2],
    ];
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

/// Orthonormal frame `[n, t1, t2]` with `t1 × t2 = n` for a unit normal `n`.
fn contact_frame(n: &[f64; 3]) -> [[f64; 3]; 3] {
    let a = if n[0].abs() < 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
    let d = a[0] * n[0] + a[1] * n[1] + a[2] * n[2];
    let t = [a[0] - d * n[0], a[1] - d * n[1], a[2] - d * n[2]];
    let norm = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
    let t1 = [t[0] / norm, t[1] / norm, t[2] / norm];
    let t2 = cross(n, &t1);
    [*n, t1, t2]
}

/// The target normal velocity of a contact (or limit) at signed distance `gap`: land exactly on the surface
/// (speculative, `−gap/dt`) when apart, push out by `β·depth/dt` when penetrating.
fn target_velocity(gap: f64, baumgarte: f64, dt: f64) -> f64 {
    if gap > 0.0 {
        -gap / dt
    } else {
        -baumgarte * gap / dt
    }
}

/// Stage 1: PD and friction torques at the current state (zero on locked joints).
fn actuation(config: &SimConfig, env: &EnvState) -> ([f64; NUM_JOINTS], [f64; NUM_JOINTS]) {
    let mut joint_q = [0.0; NUM_JOINTS];
    let mut joint_qd = [0.0; NUM_JOINTS];
    joint_q.copy_from_slice(&env.q[7..]);
    joint_qd.copy_from_slice(&env.v[6..]);
    let mut tau_pd = pd_torques(&config.actuators, &joint_q, &joint_qd, &env.joint_targets);
    let mut tau_friction = friction_torques(&config.actuators, &joint_qd);
    for k in 0..NUM_JOINTS {
        if config.locked_joints[k] {
            tau_pd[k] = 0.0;
            tau_friction[k] = 0.0;
        }
    }
    (tau_pd, tau_friction)
}

/// Stage 2: factorises `M` into `scratch.factor` and returns the free velocity `v + dt·M⁻¹(τ − b + f_ext)`;
/// `None` when `M` is not positive definite. The same generated call gives the body placements (into
/// `scratch.placements`, for stages 3 and 4) and the contact points' positions (into `positions`).
fn smooth_dynamics(
    config: &SimConfig,
    model: &ModelData,
    env: &EnvState,
    scratch: &mut Scratch,
    joint_torques: &[f64; NUM_JOINTS],
    base_wrench: Option<&[f64; 6]>,
    positions: &mut [[f64; 3]; NUM_CONTACT_POINTS],
) -> Option<[f64; NV]> {
    let mut bias = [0.0; NV];
    crate::free_dynamics::physics_terms(
        &env.q,
        &env.v,
        env.base_mass_offset,
        &mut scratch.mass,
        &mut bias,
        &mut scratch.placements,
        positions,
    );
    let mut force = [0.0; NV];
    for i in 0..NV {
        force[i] = -bias[i];
    }
    for k in 0..NUM_JOINTS {
        force[6 + k] += joint_torques[k];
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
    if !scratch.factor.factorize(&model.shape, &scratch.mass) {
        return None;
    }
    let mut v_free = force;
    scratch.factor.solve(&model.shape, &mut v_free);
    for i in 0..NV {
        v_free[i] = env.v[i] + config.physics_dt * v_free[i];
    }
    Some(v_free)
}

/// What stage 3 found.
struct Detected {
    /// Toe/heel points (index, normal, gap) closer than the margin.
    points: [(usize, [f64; 3], f64); NUM_CONTACT_POINTS],
    point_count: usize,
    /// Joints that would pass a limit: (joint, sign, gap \[rad\]).
    limits: [(usize, f64, f64); NUM_JOINTS],
    limit_count: usize,
}

/// Stage 3: toe/heel points and collision shapes within the margin, joints whose free rate would carry them within
/// the limit margin, from the body placements stage 2 left in `scratch.placements`. Writes the shapes' contacts
/// into `scratch.contacts`.
fn detect_collisions(
    config: &SimConfig,
    model: &ModelData,
    env: &EnvState,
    positions: &[[f64; 3]; NUM_CONTACT_POINTS],
    v_free: &[f64; NV],
    scratch: &mut Scratch,
) -> Detected {
    let mut detected = Detected {
        points: [(0, [0.0; 3], 0.0); NUM_CONTACT_POINTS],
        point_count: 0,
        limits: [(0, 0.0, 0.0); NUM_JOINTS],
        limit_count: 0,
    };
    for (point, p) in positions.iter().enumerate() {
        let (height, normal) = config.terrain.height_and_normal(p[0], p[1]);
        let gap = (p[2] - height) * normal[2];
        if gap < config.contact.margin {
            detected.points[detected.point_count] = (point, normal, gap);
            detected.point_count += 1;
        }
    }
    let c = &config.collision;
    scratch.contacts.count = 0;
    if c.body_ground || c.self_collision {
        model.collision.detect_into(
            &scratch.placements,
            &config.terrain,
            model.terrain_top,
            config.contact.margin,
            c.body_ground,
            c.self_collision,
            &mut scratch.contacts,
        );
    }
    if config.joint_limits.enabled {
        let dt = config.physics_dt;
        for k in 0..NUM_JOINTS {
            if config.locked_joints[k] {
                continue;
            }
            let [lower, upper] = config.actuators.position_limit[k];
            let (q, rate) = (env.q[7 + k], v_free[6 + k]);
            for (sign, gap) in [(1.0, q - lower), (-1.0, upper - q)] {
                if gap.is_finite() && gap + sign * rate * dt < config.joint_limits.margin {
                    detected.limits[detected.limit_count] = (k, sign, gap);
                    detected.limit_count += 1;
                    break;
                }
            }
        }
    }
    detected
}

/// Stage 4: the rows, targets, friction and warm start of every detected contact and limit; returns the rows used.
// The stage's inputs and outputs, each a separate borrow of the environment's scratch: one struct would need
// splitting again at every call.
#[allow(clippy::too_many_arguments)]
fn assemble_constraints(
    config: &SimConfig,
    model: &ModelData,
    env: &EnvState,
    positions: &[[f64; 3]; NUM_CONTACT_POINTS],
    v_free: &[f64; NV],
    detected: &Detected,
    scratch: &mut Scratch,
    lambda: &mut [f64; MAX_ROWS],
) -> usize {
    let dt = config.physics_dt;
    let beta = config.contact.baumgarte;
    let mut count = 0;
    // Toe and heel rows on the foot's root path; one generated Jacobian per foot (the heel's follows from it).
    let mut foot_jacobians: [Option<FootJacobians>; 2] = [None, None];
    for &(point, normal, gap) in &detected.points[..detected.point_count] {
        let foot = CONTACT_POINT_FOOT[point];
        let chain = model.point_chain[point];
        let jacobians = foot_jacobians[foot]
            .get_or_insert_with(|| foot_point_jacobians(foot, &env.q, positions, chain, &mut scratch.jacobian));
        let linear = if point % 2 == 1 { &jacobians.toe } else { &jacobians.heel };
        let frame = contact_frame(&normal);
        for (d, direction) in frame.iter().enumerate() {
            let row = &mut scratch.rows[3 * count + d];
            row.clear();
            row.add(chain, &project_rows(direction, linear), 1.0);
            lambda[3 * count + d] = env.warm_start[3 * point + d];
        }
        scratch.problem.normal_target[count] = target_velocity(gap, beta, dt);
        scratch.problem.friction[count] = env.friction_coefficient;
        scratch.blocks[count] = Block { source: Source::FootPoint(point), frame };
        count += 1;
    }
    // Collision shapes: against the ground (base and chain columns), or the difference of two bodies' point
    // Jacobians at the contact point (the base columns cancel).
    for contact in scratch.contacts.as_slice() {
        if count == MAX_CONTACT_POINTS {
            break;
        }
        let frame = contact_frame(&contact.normal);
        let body_a = model.collision.shapes[contact.shape_a].body;
        let other = contact.shape_b.map(|b| model.collision.shapes[b].body);
        let (chain_a, jacobian_a) =
            point_jacobian(&scratch.placements, &model.shape, body_a, &contact.point, other.is_none());
        let jacobian_b = other
            .filter(|&b| b != 0)
            .map(|b| point_jacobian(&scratch.placements, &model.shape, b, &contact.point, false));
        for (d, direction) in frame.iter().enumerate() {
            let row = &mut scratch.rows[3 * count + d];
            row.clear();
            if body_a != 0 || other.is_none() {
                row.add(chain_a, &project_rows(direction, &jacobian_a), 1.0);
            }
            if let Some((chain_b, jacobian_b)) = &jacobian_b {
                row.add(*chain_b, &project_rows(direction, jacobian_b), -1.0);
            }
            lambda[3 * count + d] = 0.0;
        }
        scratch.problem.normal_target[count] = target_velocity(contact.gap, beta, dt);
        scratch.problem.friction[count] = env.friction_coefficient;
        scratch.blocks[count] = Block { source: Source::Shapes { a: contact.shape_a, b: contact.shape_b }, frame };
        count += 1;
    }
    // Joint limits: one row `±q̇_k ≥ target` on the joint's chain.
    let contact_rows = 3 * count;
    for (j, &(joint, sign, gap)) in detected.limits[..detected.limit_count].iter().enumerate() {
        let coordinate = 6 + joint;
        let chain = model.shape.chain_of(coordinate);
        let mut values = [0.0; PATH_WIDTH];
        values[6 + coordinate - chain.0] = sign;
        let row = &mut scratch.rows[contact_rows + j];
        row.clear();
        row.add(chain, &values, 1.0);
        scratch.problem.limit_target[j] = target_velocity(gap, beta, dt);
        scratch.limits[j] = LimitRow { joint, sign };
        lambda[contact_rows + j] =
            if env.limit_warm_start[joint] * sign > 0.0 { env.limit_warm_start[joint].abs() } else { 0.0 };
    }
    scratch.problem.count = count;
    scratch.problem.limit_count = detected.limit_count;
    let n = scratch.problem.rows();
    assemble(&scratch.factor, v_free, &mut scratch.rows, n, &mut scratch.problem);
    n
}

/// `direction · J` for the three world rows of a point Jacobian.
fn project_rows(direction: &[f64; 3], linear: &[PathVector; 3]) -> PathVector {
    let mut row = [0.0; PATH_WIDTH];
    for t in 0..PATH_WIDTH {
        row[t] = direction[0] * linear[0][t] + direction[1] * linear[1][t] + direction[2] * linear[2][t];
    }
    row
}

/// Advances `env` by `config.physics_dt` with targets `env.joint_targets` and the extra base wrench `base_wrench`
/// (`[force (N); moment (N·m)]` about the base origin, base frame). Writes `q`, `v`, `v_dot`, torques, contact
/// forces/positions, foot flags, illegal contact and limit torques. Returns `false` when the mass matrix is not
/// positive definite or the new state is not finite (the caller resets the environment).
pub(crate) fn physics_step(
    config: &SimConfig,
    model: &ModelData,
    env: &mut EnvState,
    scratch: &mut Scratch,
    base_wrench: Option<&[f64; 6]>,
) -> bool {
    let dt = config.physics_dt;
    // 1. Actuation.
    let (tau_pd, tau_friction) = actuation(config, env);
    let mut joint_torques = tau_pd;
    for k in 0..NUM_JOINTS {
        joint_torques[k] += tau_friction[k];
    }
    // 2. Smooth dynamics.
    let mut positions = [[0.0; 3]; NUM_CONTACT_POINTS];
    let Some(v_free) = smooth_dynamics(config, model, env, scratch, &joint_torques, base_wrench, &mut positions) else {
        return false;
    };
    // 3. Collision detection.
    let detected = detect_collisions(config, model, env, &positions, &v_free, scratch);
    // 4. Constraint assembly and 5. solve.
    let mut lambda = [0.0; MAX_ROWS];
    let n = if detected.point_count + scratch.contacts.count + detected.limit_count > 0 {
        assemble_constraints(config, model, env, &positions, &v_free, &detected, scratch, &mut lambda)
    } else {
        scratch.problem.count = 0;
        scratch.problem.limit_count = 0;
        0
    };
    if n > 0 {
        env.contact_solver_sweeps += contact_solver::solve(
            &mut scratch.problem,
            config.contact.iterations,
            config.contact.tolerance,
            config.contact.regularization,
            &mut lambda,
        );
    }
    // 6. Integration and reports.
    let mut v_next = v_free;
    if n > 0 {
        let dv = velocity_change(&scratch.factor, &model.shape, &scratch.rows, n, &lambda);
        for k in 0..NV {
            v_next[k] += dv[k];
        }
    }
    for k in 0..NUM_JOINTS {
        let limit = config.actuators.velocity_limit[k];
        v_next[6 + k] = if config.locked_joints[k] { 0.0 } else { v_next[6 + k].clamp(-limit, limit) };
    }
    let mut q_next = env.q;
    integrate(&mut q_next, &v_next, dt);
    if !(q_next.iter().all(|x| x.is_finite()) && v_next.iter().all(|x| x.is_finite() && x.abs() < DIVERGED_VELOCITY)) {
        return false;
    }
    for i in 0..NV {
        env.v_dot[i] = (v_next[i] - env.v[i]) / dt;
    }
    env.q = q_next;
    env.v = v_next;
    env.joint_torques = tau_pd;
    env.friction_torques = tau_friction;
    env.contact_positions = positions;
    report(config, model, env, scratch, &lambda);
    true
}

/// The forces of the solved impulses: foot points, collision bodies (illegal contact), joint limits; warm starts.
fn report(config: &SimConfig, model: &ModelData, env: &mut EnvState, scratch: &Scratch, lambda: &[f64; MAX_ROWS]) {
    let dt = config.physics_dt;
    let problem = &scratch.problem;
    env.contact_forces = [[0.0; 3]; NUM_CONTACT_POINTS];
    env.warm_start = [0.0; 3 * NUM_CONTACT_POINTS];
    env.foot_contact = [false; 2];
    env.body_contact_forces = [[0.0; 3]; NUM_ILLEGAL_CONTACT_BODIES];
    env.joint_limit_torques = [0.0; NUM_JOINTS];
    env.limit_warm_start = [0.0; NUM_JOINTS];
    env.self_contacts = 0;
    for (c, block) in scratch.blocks[..problem.count].iter().enumerate() {
        let l = [lambda[3 * c], lambda[3 * c + 1], lambda[3 * c + 2]];
        let mut force = [0.0; 3];
        for k in 0..3 {
            force[k] = (block.frame[0][k] * l[0] + block.frame[1][k] * l[1] + block.frame[2][k] * l[2]) / dt;
        }
        match block.source {
            Source::FootPoint(point) => {
                env.contact_forces[point] = force;
                env.warm_start[3 * point..3 * point + 3].copy_from_slice(&l);
                // Normal force > 0 on one of the foot's points (docs/paper.md, D24).
                if l[0] > 0.0 {
                    env.foot_contact[CONTACT_POINT_FOOT[point]] = true;
                }
            }
            Source::Shapes { a, b } => {
                if let Some(i) = model.report_of_shape[a] {
                    for k in 0..3 {
                        env.body_contact_forces[i][k] += force[k];
                    }
                }
                if let Some(i) = b.and_then(|b| model.report_of_shape[b]) {
                    for k in 0..3 {
                        env.body_contact_forces[i][k] -= force[k];
                    }
                }
                if b.is_some() && l[0] > 0.0 {
                    env.self_contacts += 1;
                }
            }
        }
    }
    let threshold = config.collision.illegal_contact_force;
    for (flag, f) in env.illegal_contact.iter_mut().zip(&env.body_contact_forces) {
        *flag = f[0] * f[0] + f[1] * f[1] + f[2] * f[2] > threshold * threshold;
    }
    let contact_rows = 3 * problem.count;
    for (j, limit) in scratch.limits[..problem.limit_count].iter().enumerate() {
        let l = lambda[contact_rows + j];
        env.joint_limit_torques[limit.joint] = limit.sign * l / dt;
        env.limit_warm_start[limit.joint] = limit.sign * l;
    }
}

/// A base or joint speed above this [m/s, rad/s] counts as a diverged simulation (reset and reported like NaN).
pub(crate) const DIVERGED_VELOCITY: f64 = 1.0e4;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heel_jacobian_from_the_toe_matches_the_generated_one() {
        let model = ModelData::new().unwrap();
        let mut rng = deterministic_rng::Rng::direct_stream(4, 4);
        for _ in 0..10 {
            let mut q = [0.0; NQ];
            for x in q.iter_mut() {
                *x = rng.uniform_range_f64(-1.0, 1.0);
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
