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
pub mod fast_exp;
pub mod mlp;
pub mod normalizer;
pub mod onnx;
pub mod ppo;
pub mod ppo_loss;
pub mod real;
pub mod rng;
pub mod run_log;
pub mod runner;
pub mod storage;
pub mod toy;

pub use actor_critic::ActorCritic;
pub use backend::ActorCriticBackend;
pub use config::PpoConfig;
pub use ppo::Ppo;
pub use rng::Rng;

/// Everything that can go wrong, with a message that says what and where.
#[derive(Debug)]
pub enum Error {
    /// A configuration value is out of range or inconsistent.
    InvalidConfig(String),
    /// Array lengths or dimensions do not match.
    Shape(String),
    /// A NaN or infinity appeared (observations, rewards, losses, std).
    NonFinite(String),
    /// The environment reported an error.
    Env(String),
    /// File system errors (checkpoints, logs, exports) with the path.
    Io(String),
    /// A checkpoint or other file could not be parsed.
    Format(String),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::InvalidConfig(m) => write!(f, "invalid configuration: {m}"),
            Error::Shape(m) => write!(f, "shape mismatch: {m}"),
            Error::NonFinite(m) => write!(f, "non-finite value: {m}"),
            Error::Env(m) => write!(f, "environment error: {m}"),
            Error::Io(m) => write!(f, "I/O error: {m}"),
            Error::Format(m) => write!(f, "format error: {m}"),
        }
    }
}

impl std::error::Error for Error {}
