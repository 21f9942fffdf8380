//! How `rotorpath` ends: the exit status a script can rely on.
//!
//! | status | meaning |
//! |---|---|
//! | 0 | the work was done; for `simulate`, `figures` and `compare`, every run completed |
//! | 1 | the work could not be done (a file could not be written, `merge` or `verify` refused) |
//! | 2 | bad input: a flag, an unreadable or invalid scenario file (clap's usage errors are 2 too) |
//! | 3 | `simulate`, `figures`, `compare`: a run stopped early (diverged, non-finite, hit the ground, …); its output is written up to the stop |
//!
//! `sweep` and `atlas` exit 0 when runs fail: their failures are data (a row each).

use std::process::ExitCode;

/// The work could not be done (1).
pub const EXIT_FAILED: u8 = 1;
/// Bad input (2).
pub const EXIT_BAD_INPUT: u8 = 2;
/// A run stopped early (3).
pub const EXIT_STOPPED: u8 = 3;

/// Why a subcommand failed, which decides its exit status; the message is one line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Failure {
    /// A flag or a scenario file is wrong (exit 2).
    BadInput(String),
    /// A run stopped before its end; the output is written up to there (exit 3).
    Stopped(String),
    /// Anything else: a file that cannot be written, shards that do not merge (exit 1).
    Failed(String),
}

impl Failure {
    /// A bad-input failure (exit 2).
    pub fn input(message: impl Into<String>) -> Self {
        Failure::BadInput(message.into())
    }

    /// The process exit status.
    pub fn code(&self) -> u8 {
        match self {
            Failure::BadInput(_) => EXIT_BAD_INPUT,
            Failure::Stopped(_) => EXIT_STOPPED,
            Failure::Failed(_) => EXIT_FAILED,
        }
    }

    /// The one-line message.
    pub fn message(&self) -> &str {
        match self {
            Failure::BadInput(m) | Failure::Stopped(m) | Failure::Failed(m) => m,
        }
    }

    /// The process's exit code.
    pub fn exit_code(&self) -> ExitCode {
        ExitCode::from(self.code())
    }
}

/// Errors carried as plain text are failures of the work itself (exit 1); input errors are
/// marked where they are found ([`Failure::input`]).
impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure::Failed(message)
    }
}

impl From<&str> for Failure {
    fn from(message: &str) -> Self {
        Failure::Failed(message.to_string())
    }
}
