//! Trained actors read back from a checkpoint, run deterministically (the Gaussian's mean), as `play`,
//! `eval` and the ONNX export use them, or with the exploration noise they were trained with
//! ([`SampledPolicies`], `eval --sample SEED`).

use crate::env::HumanoidEnv;
use multi_agent_ppo::checkpoint::Checkpoint;
use multi_agent_ppo::{ActorCritic, ActorCriticBackend, Rng};
use std::path::Path;

/// One actor-critic per agent, in the environment's agent order.
pub struct Policies {
    /// Agent names (as in the checkpoint).
    pub names: Vec<String>,
    /// The models.
    pub models: Vec<ActorCritic<f32>>,
    /// Iterations the checkpoint had completed.
    pub iteration: usize,
    obs: Vec<Vec<f32>>,
}

impl Policies {
    /// Loads the actors of `checkpoint` for the agents of `env` (names and sizes must match).
    pub fn load(checkpoint: &Path, env: &HumanoidEnv) -> Result<Self, String> {
        let ck = Checkpoint::read(checkpoint).map_err(|e| e.to_string())?;
        let agents = env.agents();
        if ck.agents.len() != agents.len() || ck.agents.iter().zip(agents).any(|(r, a)| r.name != a.name) {
            return Err(format!(
                "{}: agents {:?}, but the variant {:?} has {:?}",
                checkpoint.display(),
                ck.agents.iter().map(|a| &a.name).collect::<Vec<_>>(),
                env.variant(),
                agents.iter().map(|a| &a.name).collect::<Vec<_>>()
            ));
        }
        let mut models = Vec::new();
        for (rec, a) in ck.agents.iter().zip(agents) {
            let mut m = ActorCritic::<f32>::new(
                &rec.config,
                a.actor.dim(),
                a.critic.dim(),
                a.num_actions(),
                &mut Rng::seed_from_u64(0),
            )
            .map_err(|e| format!("agent {}: {e}", a.name))?;
            m.load_state(&(&rec.model).into())
                .map_err(|e| format!("{}: agent {}: {e}", checkpoint.display(), a.name))?;
            models.push(m);
        }
        Ok(Policies {
            names: ck.agents.iter().map(|a| a.name.clone()).collect(),
            models,
            iteration: ck.iteration,
            obs: agents.iter().map(|a| vec![0.0; env.num_envs() * a.actor.dim()]).collect(),
        })
    }

    /// The deterministic actions (the policy means) of every agent for the current observations of `env`.
    pub fn act(&mut self, env: &mut HumanoidEnv) -> Result<Vec<Vec<f32>>, String> {
        let n = env.num_envs();
        let mut out = Vec::with_capacity(self.models.len());
        for (i, model) in self.models.iter_mut().enumerate() {
            env.observations(i, false, &mut self.obs[i]);
            let mean = model.forward_actor(&self.obs[i], n, false).map_err(|e| e.to_string())?;
            out.push(mean.to_vec());
        }
        Ok(out)
    }
}

/// The policies as they act during training: each action drawn from its actor's Gaussian, `mean + σ·ε` with the
/// learned per-dimension σ and `ε ~ N(0, 1)` (as the learner's rollouts), from one random stream per agent seeded
/// by `seed`, so a sampled rollout replays exactly. What the training signal sees, where [`Policies`] shows the
/// mean motion a deployed policy makes.
pub struct SampledPolicies {
    /// The loaded policies (their means).
    pub policies: Policies,
    rngs: Vec<Rng>,
    noise: Vec<f32>,
}

impl SampledPolicies {
    /// Samples around `policies`' means with streams derived from `seed`.
    pub fn new(policies: Policies, seed: u64) -> Self {
        let rngs = (0..policies.models.len()).map(|i| Rng::seed_stream(seed, i as u64)).collect();
        SampledPolicies { policies, rngs, noise: Vec::new() }
    }

    /// The actions of every agent: each policy mean plus its σ times a standard normal draw.
    pub fn act(&mut self, env: &mut HumanoidEnv) -> Result<Vec<Vec<f32>>, String> {
        let mut out = self.policies.act(env)?;
        for ((actions, model), rng) in out.iter_mut().zip(&self.policies.models).zip(&mut self.rngs) {
            self.noise.resize(actions.len(), 0.0);
            rng.fill_standard_normal(&mut self.noise);
            for (row, noise) in actions.chunks_exact_mut(model.std.len()).zip(self.noise.chunks_exact(model.std.len()))
            {
                for ((a, sigma), e) in row.iter_mut().zip(&model.std).zip(noise) {
                    *a += sigma * e;
                }
            }
        }
        Ok(out)
    }
}
