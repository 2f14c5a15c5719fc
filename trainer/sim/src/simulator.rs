//! The batched simulator: N environments stepped in parallel (rayon), one scratch space per worker.

use crate::config::SimConfig;
use crate::error::SimError;
use crate::physics_step::{physics_step, ModelData, Scratch};
use crate::reset::{clear_step_outputs, draw_environment_constants, reset_env, update_observables};
use crate::state::{AppliedImpulse, EnvState};
use deterministic_rng::Rng;
use humanoid_dynamics::{NQ, NUM_JOINTS, NV};
use rayon::prelude::*;

/// Environments per parallel work item.
const CHUNK: usize = 64;

/// What [`Simulator::save_state`] writes.
#[derive(serde::Serialize, serde::Deserialize)]
struct Snapshot {
    /// The configuration's `Debug` text, to refuse a state saved under another configuration.
    config: String,
    envs: Vec<EnvState>,
    nan_resets: Vec<usize>,
    nan_reset_count: u64,
}

/// N simulated humanoids. Environments hold state only; every call is deterministic for a given seed (each
/// environment draws from its own random stream), whatever the number of threads.
pub struct Simulator {
    config: SimConfig,
    model: ModelData,
    envs: Vec<EnvState>,
    nan_resets: Vec<usize>,
    nan_reset_count: u64,
}

impl Simulator {
    /// `num_envs` environments (≥ 1) with `config` (validated) and run seed `seed`. Each environment draws its
    /// friction coefficient, base mass offset and first push timer, then is reset (docs/paper.md §4.3).
    pub fn new(config: SimConfig, num_envs: usize, seed: u64) -> Result<Self, SimError> {
        config.validate()?;
        if num_envs == 0 {
            return Err(SimError::InvalidConfig("num_envs = 0 (need at least one environment)".into()));
        }
        let mut model = ModelData::new()?;
        model.terrain_top = config.terrain.highest();
        let mut envs = Vec::with_capacity(num_envs);
        for i in 0..num_envs {
            let mut env = EnvState::blank(Rng::direct_stream(seed, i as u64));
            draw_environment_constants(&config, &mut env);
            reset_env(&config, &model, &mut env);
            envs.push(env);
        }
        Ok(Simulator { config, model, envs, nan_resets: Vec::new(), nan_reset_count: 0 })
    }

    /// The configuration in use.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Number of environments.
    pub fn num_envs(&self) -> usize {
        self.envs.len()
    }

    fn check_index(&self, env: usize) -> Result<(), SimError> {
        if env < self.envs.len() {
            Ok(())
        } else {
            Err(SimError::EnvIndexOutOfRange { index: env, num_envs: self.envs.len() })
        }
    }

    /// Resets the listed environments with the randomisation of docs/paper.md §4.3 (push timers keep running, μ and Δm are
    /// kept). Checks every index first: on an error nothing is reset.
    pub fn reset(&mut self, env_ids: &[usize]) -> Result<(), SimError> {
        for &id in env_ids {
            self.check_index(id)?;
        }
        for &id in env_ids {
            reset_env(&self.config, &self.model, &mut self.envs[id]);
        }
        Ok(())
    }

    /// Resets every environment.
    pub fn reset_all(&mut self) {
        let (config, model) = (&self.config, &self.model);
        self.envs.par_iter_mut().for_each(|env| reset_env(config, model, env));
    }

    /// One policy step of every environment: `actions` holds `num_envs × 18` joint position offsets \[rad\] around
    /// the default pose, environment-major, joints in Pinocchio order (target = default + scale·action). Each
    /// environment runs `decimation` physics steps (PD torque from the targets, then dynamics and contact);
    /// pending impulses act during the first one. Then the push timers advance; an expired one queues a random
    /// push for the first physics step of the next policy step.
    ///
    /// An environment whose actions are not finite, or whose state stops being finite (or diverges), is reset
    /// instead; it is flagged in its state (`nan_reset`), listed by [`Simulator::take_nan_resets`] and counted.
    /// Errors only when `actions` has the wrong length (then nothing is stepped).
    pub fn step(&mut self, actions: &[f64]) -> Result<(), SimError> {
        let expected = self.envs.len() * NUM_JOINTS;
        if actions.len() != expected {
            return Err(SimError::WrongLength { what: "actions", expected, got: actions.len() });
        }
        let (config, model) = (&self.config, &self.model);
        // The work space is large (~100 kB): boxed, so that rayon moves a pointer rather than the whole of it.
        self.envs.par_chunks_mut(CHUNK).zip(actions.par_chunks(CHUNK * NUM_JOINTS)).for_each_init(
            || Box::new(Scratch::default()),
            |scratch, (envs, actions)| {
                for (env, action) in envs.iter_mut().zip(actions.chunks_exact(NUM_JOINTS)) {
                    step_env(config, model, env, action, scratch);
                }
            },
        );
        for (i, env) in self.envs.iter().enumerate() {
            if env.nan_reset {
                self.nan_resets.push(i);
                self.nan_reset_count += 1;
            }
        }
        Ok(())
    }

    /// The state of environment `env`.
    pub fn state(&self, env: usize) -> Result<&EnvState, SimError> {
        self.check_index(env)?;
        Ok(&self.envs[env])
    }

    /// Every environment's state, in index order.
    pub fn states(&self) -> &[EnvState] {
        &self.envs
    }

    /// Queues an impulse on the base of `env`, delivered during the first physics step of the next policy step as
    /// `impulse / physics_dt` (the paper's one-step application, docs/paper.md §4.3–§4.4): `linear` [N·s] at the base centre
    /// of mass and `angular` [N·m·s], both in the **base frame**. Impulses queued before one step add up.
    pub fn apply_impulse(&mut self, env: usize, linear: [f64; 3], angular: [f64; 3]) -> Result<(), SimError> {
        self.check_index(env)?;
        if !linear.iter().chain(angular.iter()).all(|x| x.is_finite()) {
            return Err(SimError::InvalidValue(format!("impulse {linear:?} / {angular:?} is not finite")));
        }
        let e = &mut self.envs[env];
        let mut pending = e.pending_external.unwrap_or([0.0; 6]);
        for i in 0..3 {
            pending[i] += linear[i];
            pending[3 + i] += angular[i];
        }
        e.pending_external = Some(pending);
        Ok(())
    }

    /// Sets a persistent force \[N\] at the base centre of mass and torque [N·m], both in the **base frame**, applied
    /// during every physics step until changed (zero to remove). For experiments (e.g. a ramped push); the task's
    /// random pushes use impulses.
    pub fn set_base_force(&mut self, env: usize, force: [f64; 3], torque: [f64; 3]) -> Result<(), SimError> {
        self.check_index(env)?;
        if !force.iter().chain(torque.iter()).all(|x| x.is_finite()) {
            return Err(SimError::InvalidValue(format!("base force {force:?} / {torque:?} is not finite")));
        }
        let e = &mut self.envs[env];
        e.base_force[..3].copy_from_slice(&force);
        e.base_force[3..].copy_from_slice(&torque);
        Ok(())
    }

    /// The environments reset because of non-finite actions or state since the last call (in step order; an
    /// environment appears once per event).
    pub fn take_nan_resets(&mut self) -> Vec<usize> {
        std::mem::take(&mut self.nan_resets)
    }

    /// Everything that evolves in the simulator — every environment's state, random stream, push timer, pending
    /// impulses, persistent forces and contact warm start, and the reset counters — as bytes, for an exact resume
    /// with [`Simulator::load_state`] (same configuration and number of environments; floats round-trip exactly).
    pub fn save_state(&self) -> Result<Vec<u8>, SimError> {
        let snapshot = Snapshot {
            config: format!("{:?}", self.config),
            envs: self.envs.clone(),
            nan_resets: self.nan_resets.clone(),
            nan_reset_count: self.nan_reset_count,
        };
        serde_json::to_vec(&snapshot).map_err(|e| SimError::InvalidValue(format!("saving the simulator state: {e}")))
    }

    /// Restores a state written by [`Simulator::save_state`]. Errors (and leaves the simulator unchanged) when the
    /// bytes do not parse, or were saved with another configuration or number of environments.
    pub fn load_state(&mut self, bytes: &[u8]) -> Result<(), SimError> {
        let snapshot: Snapshot = serde_json::from_slice(bytes)
            .map_err(|e| SimError::InvalidValue(format!("simulator state does not parse: {e}")))?;
        if snapshot.config != format!("{:?}", self.config) {
            return Err(SimError::InvalidConfig("the simulator state was saved with a different configuration".into()));
        }
        if snapshot.envs.len() != self.envs.len() {
            return Err(SimError::InvalidConfig(format!(
                "the simulator state has {} environments, this simulator {}",
                snapshot.envs.len(),
                self.envs.len()
            )));
        }
        self.envs = snapshot.envs;
        self.nan_resets = snapshot.nan_resets;
        self.nan_reset_count = snapshot.nan_reset_count;
        Ok(())
    }

    /// Total number of such resets since construction.
    pub fn nan_reset_count(&self) -> u64 {
        self.nan_reset_count
    }

    /// Overwrites the state of `env` with `q` (the quaternion is normalised) and `v`; step outputs (accelerations,
    /// torques, contact forces) are cleared and the episode time set to 0. For tests and experiments.
    pub fn set_state(&mut self, env: usize, q: &[f64; NQ], v: &[f64; NV]) -> Result<(), SimError> {
        self.check_index(env)?;
        if !q.iter().chain(v.iter()).all(|x| x.is_finite()) {
            return Err(SimError::InvalidValue("state with a non-finite entry".into()));
        }
        let norm = (q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]).sqrt();
        if !(norm > 1e-9) {
            return Err(SimError::InvalidValue(format!("base quaternion {:?} has norm {norm}", &q[3..7])));
        }
        let e = &mut self.envs[env];
        e.q = *q;
        for x in &mut e.q[3..7] {
            *x /= norm;
        }
        e.v = *v;
        clear_step_outputs(e);
        e.episode_time = 0.0;
        update_observables(&self.model, e);
        Ok(())
    }

    /// Sets the foot–ground friction coefficient of `env` (finite, ≥ 0).
    pub fn set_friction_coefficient(&mut self, env: usize, mu: f64) -> Result<(), SimError> {
        self.check_index(env)?;
        if !(mu.is_finite() && mu >= 0.0) {
            return Err(SimError::InvalidValue(format!("friction coefficient {mu}")));
        }
        self.envs[env].friction_coefficient = mu;
        Ok(())
    }

    /// Sets the base mass offset of `env` \[kg\] (finite, > −base mass).
    pub fn set_base_mass_offset(&mut self, env: usize, dm: f64) -> Result<(), SimError> {
        self.check_index(env)?;
        if !(dm.is_finite() && dm > -humanoid_dynamics::BODY_MASSES[0]) {
            return Err(SimError::InvalidValue(format!("base mass offset {dm} kg")));
        }
        self.envs[env].base_mass_offset = dm;
        Ok(())
    }
}

/// One policy step of one environment (see [`Simulator::step`]).
fn step_env(config: &SimConfig, model: &ModelData, env: &mut EnvState, action: &[f64], scratch: &mut Scratch) {
    env.nan_reset = false;
    env.applied_impulse = None;
    env.contact_solver_sweeps = 0;
    let policy_dt = config.policy_dt();
    env.total_time += policy_dt;
    if action.iter().all(|a| a.is_finite()) {
        for k in 0..NUM_JOINTS {
            env.joint_targets[k] = config.default_joint_pos[k] + config.action_scale * action[k];
        }
        let mut impulse = [0.0; 6];
        let (random_push, external) = (env.pending_push.take(), env.pending_external.take());
        for p in random_push.iter().chain(external.iter()) {
            for i in 0..6 {
                impulse[i] += p[i];
            }
        }
        if random_push.is_some() || external.is_some() {
            env.applied_impulse = Some(AppliedImpulse {
                linear: [impulse[0], impulse[1], impulse[2]],
                angular: [impulse[3], impulse[4], impulse[5]],
                random_push: random_push.is_some(),
                external: external.is_some(),
            });
        }
        // The impulse acts as impulse/dt during the first physics step, on top of the persistent base force.
        let inverse_dt = 1.0 / config.physics_dt;
        let mut first = env.base_force;
        for i in 0..6 {
            first[i] += impulse[i] * inverse_dt;
        }
        let first_wrench = base_wrench_at_origin(&model.base_com, &first);
        let later_wrench = base_wrench_at_origin(&model.base_com, &env.base_force);
        let has_force = env.base_force.iter().any(|&x| x != 0.0);
        let mut ok = true;
        for s in 0..config.decimation {
            let w = if s == 0 && (has_force || env.applied_impulse.is_some()) {
                Some(&first_wrench)
            } else if has_force {
                Some(&later_wrench)
            } else {
                None
            };
            if !physics_step(config, model, env, scratch, w) {
                ok = false;
                break;
            }
        }
        if ok {
            env.episode_time += policy_dt;
            update_observables(model, env);
        } else {
            reset_env(config, model, env);
            env.nan_reset = true;
        }
    } else {
        reset_env(config, model, env);
        env.nan_reset = true;
    }
    if config.pushes.enabled {
        env.push_timer -= policy_dt;
        if env.push_timer < 1e-6 {
            let p = &config.pushes;
            let mut push = [0.0; 6];
            for i in 0..3 {
                push[i] = env.rng.uniform_range_f64(-p.max_linear_impulse[i], p.max_linear_impulse[i]);
                push[3 + i] = env.rng.uniform_range_f64(-p.max_angular_impulse[i], p.max_angular_impulse[i]);
            }
            env.pending_push = Some(push);
            env.push_timer = env.rng.uniform_range_f64(p.interval[0], p.interval[1]);
        }
    }
}

/// A force and torque `[f; τ]` at the base centre of mass `c` (base frame) as the wrench about the base origin
/// `[f; c × f + τ]` (what the generated dynamics take in `τ[0..6]`).
fn base_wrench_at_origin(c: &[f64; 3], force_torque: &[f64; 6]) -> [f64; 6] {
    let f = [force_torque[0], force_torque[1], force_torque[2]];
    let m = crate::integrate::cross(c, &f);
    [f[0], f[1], f[2], m[0] + force_torque[3], m[1] + force_torque[4], m[2] + force_torque[5]]
}
