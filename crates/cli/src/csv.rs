//! `rotorpath simulate`: one CSV row per output sample.

use std::io::{BufWriter, Write};
use std::path::PathBuf;

use clap::Args;
use rotorpath_core::{Sample, Simulation, StopReason};

/// Arguments of `rotorpath simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The scenario file (TOML).
    pub scenario: PathBuf,
    /// Write the CSV here instead of standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override the scenario's duration, s.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Override the scenario's RK4 step, s.
    #[arg(long)]
    pub dt: Option<f64>,
}

/// The CSV header: the columns the issue names, then torques, rotor forces and extras.
pub const HEADER: &str = "t,px,py,pz,vx,vy,vz,r3x,r3y,r3z,gamma,gamma_dot,T,Td,e1x,e1y,e1z,e2x,e2y,e2z,e3x,e3y,e3z,e4x,e4y,e4z,V4,n1,n2,n3,F1,F2,F3,F4,tau1,tau2,tau3,V4_dot,gamma_dot_d,r3dx,r3dy,r3dz,pdx,pdy,pdz";

/// One CSV row (no newline). Numbers use Rust's shortest round-trip formatting, so a row read
/// back gives the same f64 bits.
pub fn row(s: &Sample, out: &mut String) {
    use std::fmt::Write as _;
    let mut put = |x: f64| {
        if !out.is_empty() {
            out.push(',');
        }
        let _ = write!(out, "{x}");
    };
    put(s.t);
    for v in [s.position, s.velocity_world, s.r3] {
        put(v.x);
        put(v.y);
        put(v.z);
    }
    put(s.gamma);
    put(s.gamma_dot);
    put(s.thrust);
    put(s.thrust_desired);
    for v in [s.e1, s.e2, s.e3, s.e4] {
        put(v.x);
        put(v.y);
        put(v.z);
    }
    put(s.v4);
    for x in s.torque.to_array() {
        put(x);
    }
    for x in s.rotor_forces {
        put(x);
    }
    for x in s.tau.to_array() {
        put(x);
    }
    put(s.v4_dot);
    put(s.gamma_dot_d);
    for v in [s.r3d, s.reference] {
        put(v.x);
        put(v.y);
        put(v.z);
    }
}

/// Simulate, writing the CSV to `w`; returns why the run ended.
pub fn write_csv(sim: &mut Simulation, w: &mut dyn Write) -> Result<StopReason, String> {
    writeln!(w, "{HEADER}").map_err(|e| e.to_string())?;
    let mut line = String::with_capacity(1024);
    let mut error = None;
    let reason = sim.run(|s| {
        if error.is_some() {
            return;
        }
        line.clear();
        row(s, &mut line);
        line.push('\n');
        if let Err(e) = w.write_all(line.as_bytes()) {
            error = Some(e.to_string());
        }
    });
    if let Some(e) = error {
        return Err(e);
    }
    w.flush().map_err(|e| e.to_string())?;
    Ok(reason)
}

/// `rotorpath simulate`.
pub fn run(args: &SimulateArgs) -> Result<(), String> {
    let scenario = crate::load::scenario(&args.scenario, args.duration, args.dt)?;
    let mut sim = Simulation::new(&scenario).map_err(|e| e.to_string())?;
    if let Some(m) = sim.timing_conditions().message() {
        eprintln!("rotorpath: warning: {m}");
    }
    let reason = match &args.out {
        Some(path) => {
            let file = std::fs::File::create(path)
                .map_err(|e| format!("{}: cannot create: {e}", path.display()))?;
            write_csv(&mut sim, &mut BufWriter::new(file))
                .map_err(|e| format!("{}: {e}", path.display()))?
        }
        None => {
            let stdout = std::io::stdout();
            write_csv(&mut sim, &mut BufWriter::new(stdout.lock()))?
        }
    };
    if reason != StopReason::Completed {
        eprintln!("rotorpath: {reason} at t = {} s", sim.time_secs());
    }
    Ok(())
}
