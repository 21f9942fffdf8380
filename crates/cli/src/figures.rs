//! `rotorpath figures` (being written).

use std::path::PathBuf;

use clap::Args;

/// Arguments of `rotorpath figures`.
#[derive(Debug, Args)]
pub struct FiguresArgs {
    /// The scenario file.
    pub scenario: PathBuf,
    /// Directory for the PNG and SVG files.
    #[arg(long)]
    pub out_dir: PathBuf,
}

/// `rotorpath figures`.
pub fn run(_args: &FiguresArgs) -> Result<(), String> {
    Err("figures is not implemented yet".into())
}
