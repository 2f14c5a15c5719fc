//! Two planar point masses joined by a spring (stiffness 2 N/m, rest length 0.5 m); agent `a` pushes mass
//! A, agent `b` pushes mass B, each towards its own random goal. Per-step reward terms of each agent:
//! `tracking` = exp(−‖p_i − g_i‖²/0.05) (its own mass), `effort` = −0.05‖a_i‖² (its own action), and the
//! shared `spring` = −0.5(‖p_A − p_B‖ − 0.5)² (the same for both agents), plus `out_of_bounds` = −5 for
//! both when either mass leaves ‖p‖∞ ≤ 3 (termination). Time-out after `max_episode_steps`.
//!
//! Local observation of agent i (6): `[p_i − g_i, v_i, p_other − p_i]`; central observation (10, the same
//! for both): `[p_A − g_A, v_A, p_B − g_B, v_B, p_B − p_A]`. Which of the two feeds the actors and which the
//! critics is the environment's [`Information`] (CTDE by default), as the trainer's variants decide it for the
//! humanoid. Episode term values are episodic sums divided by the maximal episode duration in seconds.

use super::{action_force, check_actions, sq_dist, Body, StateReader, StateWriter, DT};
use crate::env::{AgentSpec, EndedEpisode, MultiAgentVecEnv, ObservationKind, StepOutput};
use crate::error::Error;
use deterministic_rng::Rng;

const TERMS: [&str; 4] = ["tracking", "effort", "spring", "out_of_bounds"];
const SPRING_K: f32 = 2.0;
const REST: f32 = 0.5;

/// Which observation feeds the actors and which the critics (the paper's training schemes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Information {
    /// Centralised training, decentralised execution: actors local, critics central.
    #[default]
    Ctde,
    /// Decentralised training and execution: both local.
    Dtde,
    /// Centralised training and execution: both central.
    Ctce,
}

impl Information {
    /// Whether the observation for `kind` is the central one.
    fn central(self, kind: ObservationKind) -> bool {
        match (self, kind) {
            (Self::Ctde, ObservationKind::Actor) | (Self::Dtde, _) => false,
            (Self::Ctde, ObservationKind::Critic) | (Self::Ctce, _) => true,
        }
    }
}

/// Observation sizes, local and central.
const LOCAL_DIM: usize = 6;
const CENTRAL_DIM: usize = 10;

/// The vectorised two-agent task.
#[derive(Clone, Debug, PartialEq)]
pub struct CoupledMasses {
    pub num_envs: usize,
    pub max_episode_steps: u32,
    pub random_initial_counters: bool,
    /// Which observations the actors and critics get.
    pub information: Information,
    bodies: Vec<[Body; 2]>,
    goals: Vec<[[f32; 2]; 2]>,
    steps: Vec<u32>,
    /// Per env, per agent, per term.
    term_sums: Vec<[[f32; 4]; 2]>,
    rng: Rng,
}

impl CoupledMasses {
    /// `num_envs` ≥ 1 environments with episodes of `max_episode_steps` ≥ 1 steps (call `reset` before use).
    pub fn new(num_envs: usize, max_episode_steps: u32) -> Result<Self, Error> {
        if num_envs == 0 || max_episode_steps == 0 {
            return Err(Error::InvalidConfig("CoupledMasses needs ≥ 1 env and ≥ 1 step per episode".into()));
        }
        Ok(Self {
            num_envs,
            max_episode_steps,
            random_initial_counters: true,
            information: Information::Ctde,
            bodies: vec![[Body::default(); 2]; num_envs],
            goals: vec![[[0.0; 2]; 2]; num_envs],
            steps: vec![0; num_envs],
            term_sums: vec![[[0.0; 4]; 2]; num_envs],
            rng: Rng::seed_from_u64(0),
        })
    }

    /// The same task with `information` choosing the actors' and critics' observations.
    pub fn with_information(mut self, information: Information) -> Self {
        self.information = information;
        self
    }

    fn dim(&self, kind: ObservationKind) -> usize {
        if self.information.central(kind) {
            CENTRAL_DIM
        } else {
            LOCAL_DIM
        }
    }

    fn reset_env(&mut self, e: usize) {
        let r = &mut self.rng;
        let mut point = || [r.uniform_range_f32(-1.0, 1.0), r.uniform_range_f32(-1.0, 1.0)];
        self.bodies[e] = [Body { p: point(), v: [0.0; 2] }, Body { p: point(), v: [0.0; 2] }];
        self.goals[e] = [point(), point()];
        self.steps[e] = 0;
        self.term_sums[e] = [[0.0; 4]; 2];
    }
}

impl MultiAgentVecEnv for CoupledMasses {
    fn num_envs(&self) -> usize {
        self.num_envs
    }

    fn agents(&self) -> Vec<AgentSpec> {
        ["a", "b"]
            .iter()
            .map(|n| AgentSpec {
                name: n.to_string(),
                actor_obs_dim: self.dim(ObservationKind::Actor),
                critic_obs_dim: self.dim(ObservationKind::Critic),
                action_dim: 2,
                reward_terms: TERMS.iter().map(|s| s.to_string()).collect(),
            })
            .collect()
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
        let (dim, central) = (self.dim(kind), self.information.central(kind));
        if agent > 1 || out.len() != self.num_envs * dim {
            return Err(Error::Shape(format!(
                "CoupledMasses observe: agent {agent}, {} slots for {}×{dim}",
                out.len(),
                self.num_envs
            )));
        }
        for (e, row) in out.chunks_exact_mut(dim).enumerate() {
            let [ba, bb] = self.bodies[e];
            let [ga, gb] = self.goals[e];
            match central {
                false => {
                    let (me, other, g) = if agent == 0 { (ba, bb, ga) } else { (bb, ba, gb) };
                    row.copy_from_slice(&[
                        me.p[0] - g[0],
                        me.p[1] - g[1],
                        me.v[0],
                        me.v[1],
                        other.p[0] - me.p[0],
                        other.p[1] - me.p[1],
                    ]);
                }
                true => row.copy_from_slice(&[
                    ba.p[0] - ga[0],
                    ba.p[1] - ga[1],
                    ba.v[0],
                    ba.v[1],
                    bb.p[0] - gb[0],
                    bb.p[1] - gb[1],
                    bb.v[0],
                    bb.v[1],
                    bb.p[0] - ba.p[0],
                    bb.p[1] - ba.p[1],
                ]),
            }
        }
        Ok(())
    }

    fn step(&mut self, actions: &[&[f32]], out: &mut StepOutput) -> Result<(), Error> {
        check_actions(actions, &[2, 2], self.num_envs)?;
        let max_s = self.max_episode_steps as f32 * DT;
        for e in 0..self.num_envs {
            let [ba, bb] = self.bodies[e];
            let d = [bb.p[0] - ba.p[0], bb.p[1] - ba.p[1]];
            let len = (d[0] * d[0] + d[1] * d[1]).sqrt().max(1e-6);
            let stretch = len - REST;
            // Force on A towards B when stretched; the opposite on B.
            let fs = [SPRING_K * stretch * d[0] / len, SPRING_K * stretch * d[1] / len];
            let acts = [&actions[0][2 * e..2 * e + 2], &actions[1][2 * e..2 * e + 2]];
            let (fa, fb) = (action_force(acts[0]), action_force(acts[1]));
            self.bodies[e][0].integrate([fa[0] + fs[0], fa[1] + fs[1]]);
            self.bodies[e][1].integrate([fb[0] - fs[0], fb[1] - fs[1]]);
            self.steps[e] += 1;
            let [na, nb] = self.bodies[e];
            let nd = (sq_dist(na.p, nb.p)).sqrt();
            let spring = -0.5 * (nd - REST).powi(2);
            let out_of_bounds = na.p.iter().chain(&nb.p).any(|x| x.abs() > 3.0);
            let penalty = if out_of_bounds { -5.0 } else { 0.0 };
            for i in 0..2 {
                let body = self.bodies[e][i];
                let tracking = (-sq_dist(body.p, self.goals[e][i]) / 0.05).exp();
                let effort = -0.05 * (acts[i][0].clamp(-1.0, 1.0).powi(2) + acts[i][1].clamp(-1.0, 1.0).powi(2));
                let terms = [tracking, effort, spring, penalty];
                for k in 0..4 {
                    self.term_sums[e][i][k] += terms[k];
                }
                out.rewards[i][e] = terms.iter().sum();
            }
            let time_out = self.steps[e] >= self.max_episode_steps;
            out.time_outs[e] = time_out;
            out.dones[e] = time_out || out_of_bounds;
            if out.dones[e] {
                out.ended.push(EndedEpisode {
                    env: e,
                    length: self.steps[e],
                    time_out,
                    term_sums: self.term_sums[e].iter().map(|t| t.iter().map(|s| s / max_s).collect()).collect(),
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
            for i in 0..2 {
                w.body(&self.bodies[e][i]);
                w.f32s(&self.goals[e][i]);
                w.f32s(&self.term_sums[e][i]);
            }
            w.u64(self.steps[e] as u64);
        }
        Ok(Some(w.0))
    }

    fn load_state(&mut self, state: &[u8]) -> Result<(), Error> {
        let mut r = StateReader::new(state);
        let n = r.u64()? as usize;
        if n != self.num_envs {
            return Err(Error::Shape(format!("saved CoupledMasses has {n} envs, this one {}", self.num_envs)));
        }
        self.rng = r.rng()?;
        for e in 0..n {
            for i in 0..2 {
                self.bodies[e][i] = r.body()?;
                r.f32s(&mut self.goals[e][i])?;
                r.f32s(&mut self.term_sums[e][i])?;
            }
            self.steps[e] = r.u64()? as u32;
        }
        r.finish()
    }
}
