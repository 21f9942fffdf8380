//! The sweep file's format: its first line, build line, runs line and columns, and how `merge`
//! tells a sweep file from an atlas file.

use std::path::Path;

/// The first line of a sweep file (v2: with the build line and the trailer of
/// [`rotorpath_core::provenance`]).
pub const MAGIC: &str = "# rotorpath sweep v2";

/// The prefix of the line giving the sweep's number of runs.
pub const RUNS: &str = "# runs: ";

/// The build line of a sweep file, with its newline: the core's and the CLI's sources (the
/// starts are drawn here, the runs flown by the core).
pub fn build_line() -> String {
    format!(
        "{}rotorpath {} core {} cli {}\n",
        rotorpath_core::provenance::BUILD_PREFIX,
        rotorpath_core::provenance::VERSION,
        rotorpath_core::provenance::CORE_SOURCE,
        env!("ROTORPATH_CLI_SOURCE")
    )
}

/// Whether the file at `path` starts like a sweep file of some version (so `merge` reads it
/// as one).
pub fn is_sweep_file(path: &Path) -> bool {
    use std::io::Read;
    let prefix = &MAGIC[..MAGIC.len() - 1];
    let mut head = vec![0u8; prefix.len()];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .is_ok()
        && head == prefix.as_bytes()
}

/// The CSV header, one column per [`Outcome`](super::run::Outcome) field.
pub const HEADER: &str = "index,seed,antipodal,tilt_deg,r3_r3d_deg,distance_m,speed_mps,rate_radps,convergence_secs,peak_thrust_n,peak_tau_radps2,peak_torque_nm,thrust_went_negative,stop,end_secs,final_e1_m,dt_secs,peak_rate_radps,method,accepted_steps,rejected_steps,min_step_secs,error_estimate";
