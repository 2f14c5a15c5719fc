//! The crate's error type.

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
