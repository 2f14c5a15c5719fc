//! Pictures of rollouts: animated GIFs of the robot drawn from the URDF's collision shapes ([`gif`]), and
//! recordings for Rerun's viewer ([`rerun`], behind the optional cargo feature `rerun`). The command line is
//! `trainer render` ([`command`]).

pub mod command;
pub mod gif;
#[cfg(feature = "rerun")]
pub mod rerun;
pub mod scene;
