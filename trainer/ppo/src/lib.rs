//! PPO as in rsl_rl (the paper's training code): Gaussian MLP actors with a learned std, MLP critics,
//! running observation normalisation, GAE with time-out bootstrapping, clipped surrogate and value loss,
//! adaptive-KL learning rate; a generic multi-agent runner (one independent learner per agent, CTDE /
//! DTDE / CTCE); checkpoints with exact resume; CSV and PNG logs; ONNX export of actors.
//!
//! See `README.md` in this crate for the API tour, the rsl_rl-faithful choices and measured numbers.

// Index loops over parallel arrays (agents, envs, features) read more plainly than zipped iterators here.
#![allow(clippy::needless_range_loop)]

pub mod actor_critic;
pub mod adam;
pub mod backend;
pub mod checkpoint;
pub mod config;
pub mod elementwise;
pub mod env;
pub mod error;
pub mod fast_exp;
pub mod iteration_stats;
pub mod mlp;
pub mod normalizer;
pub mod onnx;
pub mod ppo;
pub mod ppo_loss;
pub mod real;
pub mod run_log;
pub mod runner;
pub mod storage;
pub mod toy;

pub use actor_critic::ActorCritic;
pub use backend::ActorCriticBackend;
pub use config::PpoConfig;
pub use deterministic_rng::Rng;
pub use error::Error;
pub use ppo::Ppo;
