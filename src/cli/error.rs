//! Why a command failed, and the exit status that says so.

use crate::input::error::InputError;

/// Why a command failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CliError {
    /// A bad file.
    #[error("{0}")]
    Input(#[from] InputError),
    /// A bad flag value.
    #[error("{0}")]
    Flag(String),
    /// Writing the output failed.
    #[error("cannot write output: {0}")]
    Output(#[from] std::io::Error),
    /// The terminal UI failed.
    #[error("terminal: {0}")]
    Terminal(String),
    /// The analysis refuses the scenario (the file is valid, but too much work to check).
    #[error("{0}")]
    Refused(String),
}

impl CliError {
    /// The process exit code for this error.
    #[must_use]
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Input(_) | Self::Flag(_) | Self::Refused(_) => 2,
            Self::Output(_) | Self::Terminal(_) => 1,
        }
    }
}
