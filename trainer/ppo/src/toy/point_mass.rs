//! One agent steers a planar point mass to a random goal. Observation (local) `[p − g (2), v (2)]`,
//! central `[p (2), v (2), g (2)]`; action: force direction `[2]` in [−1, 1] (clipped). Per-step reward
//! terms: `tracking` = exp(−‖p − g‖²/0.05), `effort` = −0.05‖a‖². Episodes time out after
//! `max_episode_steps`, and terminate when ‖p‖∞ > 3 with a reward term `out_of_bounds` of −5. Episode term values are the episodic sums divided by the maximal episode duration in
//! seconds (the paper's logging normalisation, docs/paper.md, D37).

use super::{action_force, check_actions, sq_dist, Body, StateReader, StateWriter, DT};
use crate::env::{AgentSpec, EndedEpisode, MultiAgentVecEnv, ObservationKind, StepOutput};
use crate::error::Error;
use deterministic_rng::Rng;

/// The vectorised point-mass task.
#[derive(Clone, Debug, PartialEq)]
pub struct PointMass {
    pub num_envs: usize,
    pub max_episode_steps: u32,
    /// Start every env at a random episode counter in 0..max_episode_steps on `reset` (rsl_rl's
    /// `init_at_random_ep_len`).
    pub random_initial_counters: bool,
    bodies: Vec<Body>,
    goals: Vec<[f32; 2]>,
    steps: Vec<u32>,
    term_sums: Vec<[f32; 3]>,
    rng: Rng,
}

const TERMS: [&str; 3] = ["tracking", "effort", "out_of_bounds"];

impl PointMass {
    /// `num_envs` ≥ 1 environments with episodes of `max_episode_steps` ≥ 1 steps.
    pub fn new(num_envs: usize, max_episode_steps: u32) -> Result<Self, Error> {
        if num_envs == 0 || max_episode_steps == 0 {
            return Err(Error::InvalidConfig("PointMass needs ≥ 1 env and ≥ 1 step per episode".into()));
        }
        Ok(Self {
            num_envs,
            max_episode_steps,
            random_initial_counters: true,
            bodies: vec![Body::default(); num_envs],
            goals: vec![[0.0; 2]; num_envs],
            steps: vec![0; num_envs],
            term_sums: vec![[0.0; 3]; num_envs],
            rng: Rng::seed_from_u64(0),
        })
    }

    fn reset_env(&mut self, e: usize) {
        let r = &mut self.rng;
        self.bodies[e] = Body { p: [r.uniform_range_f32(-1.0, 1.0), r.uniform_range_f32(-1.0, 1.0)], v: [0.0; 2] };
        self.goals[e] = [r.uniform_range_f32(-1.0, 1.0), r.uniform_range_f32(-1.0, 1.0)];
        self.steps[e] = 0;
        self.term_sums[e] = [0.0; 3];
    }
}

impl MultiAgentVecEnv for PointMass {
    fn num_envs(&self) -> usize {
        self.num_envs
    }

    fn agents(&self) -> Vec<AgentSpec> {
        vec![AgentSpec {
            name: "mass".into(),
            actor_obs_dim: 4,
            critic_obs_dim: 6,
            action_dim: 2,
            reward_terms: TERMS.iter().map(|s| s.to_string()).collect(),
        }]
    }

    fn reset(&mut self, seed: u64) -> Result<(), Error> {
        self.rng = Rng::seed_from_u64(seed);
        for e in 0..self.num_envs {
            self.reset_env(e);
            if self.random_initial_counters {
                self.steps[e] = self.rng.below(self.max_episode_steps as u64) as u32;
            }
        }
        Ok(())
    }

    fn observe(&mut self, agent: usize, kind: ObservationKind, out: &mut [f32]) -> Result<(), Error> {
        let dim = match kind {
            ObservationKind::Actor => 4,
            ObservationKind::Critic => 6,
        };
        if agent != 0 || out.len() != self.num_envs * dim {
            return Err(Error::Shape(format!(
                "PointMass observe: agent {agent}, {} slots for {}×{dim}",
                out.len(),
                self.num_envs
            )));
        }
        for (e, row) in out.chunks_exact_mut(dim).enumerate() {
            let (b, g) = (self.bodies[e], self.goals[e]);
            match kind {
                ObservationKind::Actor => row.copy_from_slice(&[b.p[0] - g[0], b.p[1] - g[1], b.v[0], b.v[1]]),
                ObservationKind::Critic => row.copy_from_slice(&[b.p[0], b.p[1], b.v[0], b.v[1], g[0], g[1]]),
            }
        }
        Ok(())
    }

    fn step(&mut self, actions: &[&[f32]], out: &mut StepOutput) -> Result<(), Error> {
        check_actions(actions, &[2], self.num_envs)?;
        let a = actions[0];
        let max_s = self.max_episode_steps as f32 * DT;
        for e in 0..self.num_envs {
            let act = &a[2 * e..2 * e + 2];
            self.bodies[e].integrate(action_force(act));
            self.steps[e] += 1;
            let b = self.bodies[e];
            let tracking = (-sq_dist(b.p, self.goals[e]) / 0.05).exp();
            let effort = -0.05 * (act[0].clamp(-1.0, 1.0).powi(2) + act[1].clamp(-1.0, 1.0).powi(2));
            let out_of_bounds = b.p.iter().any(|x| x.abs() > 3.0);
            let penalty = if out_of_bounds { -5.0 } else { 0.0 };
            let time_out = self.steps[e] >= self.max_episode_steps;
            let terms = [tracking, effort, penalty];
            for k in 0..3 {
                self.term_sums[e][k] += terms[k];
            }
            out.rewards[0][e] = terms.iter().sum();
            out.time_outs[e] = time_out;
            out.dones[e] = time_out || out_of_bounds;
            if out.dones[e] {
                out.ended.push(EndedEpisode {
                    env: e,
                    length: self.steps[e],
                    time_out,
                    term_sums: vec![self.term_sums[e].iter().map(|s| s / max_s).collect()],
                });
                self.reset_env(e);
            }
        }
        Ok(())
    }

    fn save_state(&self) -> Result<Option<Vec<u8>>, Error> {
        let mut w = StateWriter::default();
        w.u64(self.num_envs as u64);
        w.rng(&self.rng);
        for e in 0..self.num_envs {
            w.body(&self.bodies[e]);
            w.f32s(&self.goals[e]);
            w.u64(self.steps[e] as u64);
            w.f32s(&self.term_sums[e]);
        }
        Ok(Some(w.0))
    }

    fn load_state(&mut self, state: &[u8]) -> Result<(), Error> {
        let mut r = StateReader::new(state);
        let n = r.u64()? as usize;
        if n != self.num_envs {
            return Err(Error::Shape(format!("saved PointMass has {n} envs, this one {}", self.num_envs)));
        }
        self.rng = r.rng()?;
        for e in 0..n {
            self.bodies[e] = r.body()?;
            r.f32s(&mut self.goals[e])?;
            self.steps[e] = r.u64()? as u32;
            r.f32s(&mut self.term_sums[e])?;
        }
        r.finish()
    }
}
