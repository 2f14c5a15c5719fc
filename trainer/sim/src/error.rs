//! Errors of the simulator's public API.

use std::fmt;

/// What went wrong in a call to the simulator. Every public entry point checks its input and returns one of
/// these instead of panicking.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    /// A configuration value is out of its valid range (the message names the field and the value).
    InvalidConfig(String),
    /// An environment index is not below the number of environments.
    EnvIndexOutOfRange { index: usize, num_envs: usize },
    /// A slice has the wrong length (`what` names it).
    WrongLength { what: &'static str, expected: usize, got: usize },
    /// A state or value given to the simulator is not finite or not valid (e.g. a zero quaternion).
    InvalidValue(String),
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::InvalidConfig(message) => write!(f, "invalid simulator configuration: {message}"),
            SimError::EnvIndexOutOfRange { index, num_envs } => {
                write!(f, "environment index {index} out of range (the simulator has {num_envs} environments)")
            }
            SimError::WrongLength { what, expected, got } => {
                write!(f, "{what} has length {got}, expected {expected}")
            }
            SimError::InvalidValue(message) => write!(f, "invalid value: {message}"),
        }
    }
}

impl std::error::Error for SimError {}
