//! `rotorpath verify`: prove atlas and sweep files (whole, merged or shards) whole by their
//! trailer, so a copied or transferred file can be checked.

use std::path::PathBuf;

use clap::Args;

use crate::failure::Failure;

/// Arguments of `rotorpath verify`.
#[derive(Debug, Args)]
#[command(after_long_help = "Examples:
  rotorpath verify atlas.csv
  rotorpath verify shards/*.csv

Each file's last line counts and digests its rows (`# end: rows N fnv1a64 0x…`): a file cut
short, a row lost, added or changed, or a file without the trailer (written before 0.2.0) is
reported. Prints one line per file; exit status 0 when every file is whole, 1 otherwise.")]
pub struct VerifyArgs {
    /// The files (`rotorpath atlas|sweep --out F`, their shards, `rotorpath merge --out F`).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
}

/// `rotorpath verify`: a line per file on standard output; fails (exit 1) when one is not
/// whole, naming each.
pub fn run(args: &VerifyArgs) -> Result<(), Failure> {
    let mut bad = Vec::new();
    for path in &args.files {
        let result = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read: {e}"))
            .and_then(|text| {
                rotorpath_core::provenance::check(&text).map(|c| {
                    format!(
                        "whole: {} rows, written by {}",
                        c.rows.len(),
                        c.build.unwrap_or("an unnamed build (no `# build:` line)")
                    )
                })
            });
        match result {
            Ok(line) => println!("{}: {line}", path.display()),
            Err(e) => {
                println!("{}: NOT WHOLE: {e}", path.display());
                bad.push(format!("{}: {e}", path.display()));
            }
        }
    }
    match bad.len() {
        0 => Ok(()),
        1 => Err(Failure::Failed(bad.remove(0))),
        n => Err(Failure::Failed(format!(
            "{n} of {} files are not whole",
            args.files.len()
        ))),
    }
}
