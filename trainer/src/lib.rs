//! The humanoid task of the paper (observations, rewards, terminations, commands) and its multi-agent training.

// Index loops over parallel per-robot arrays (dones, falls, sums) read more plainly than zipped iterators here.
#![allow(clippy::needless_range_loop)]

pub mod cli;
pub mod config;
pub mod env;
pub mod evaluate;
pub mod experiment;
pub mod export;
pub mod figures;
pub mod firmware_export;
pub mod joint_order;
pub mod policy;
pub mod progress;
pub mod render;
pub mod robot;
pub mod task;
pub mod terrain;
pub mod training;
pub mod vec_env;
