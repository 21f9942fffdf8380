//! `rotorpath sweep` (being written).

use std::path::PathBuf;

use clap::Args;

/// Arguments of `rotorpath sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The scenario file the starts are drawn around.
    pub scenario: PathBuf,
}

/// `rotorpath sweep`.
pub fn run(_args: &SweepArgs) -> Result<(), String> {
    Err("sweep is not implemented yet".into())
}
