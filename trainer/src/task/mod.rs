//! The humanoid task: commands, gait phase, observations, rewards, terminations.

pub mod commands;
pub mod gait;
pub mod momentum;
pub mod observations;
pub mod rewards;
pub mod robot_view;
pub mod terminations;
pub mod view;
