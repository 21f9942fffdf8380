use rotorpath_core::environment::EnvironmentSpec;
use rotorpath_core::{Scenario, Simulation};
fn main() {
    let text = r#"
name = "hold"
duration = 40.0
dt = 0.005
output_every = 0.1
[vehicle]
mass = 4.76
[timing]
cruise = 0.0
wait_radius = 5.0
[path]
kind = "line"
origin = [0.0, 0.0, -10.0]
direction = [1.0, 0.0, 0.0]
[initial]
position = [0.0, 0.0, -10.0]
velocity_body = [0.0, 0.0, 0.0]
attitude_rpy_deg = [0.0, 0.0, 0.0]
omega_body = [0.0, 0.0, 0.0]
gamma = 0.0
gamma_dot = 0.0
"#;
    for dir in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]] {
        for w in [[3.0, -2.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
            let mut s = Scenario::from_toml_str(text).unwrap();
            if let rotorpath_core::PathSpec::Line { direction, .. } = &mut s.path {
                *direction = dir;
            }
            s.environment = Some(EnvironmentSpec {
                wind: w,
                drag: 0.4,
                ..Default::default()
            });
            let mut sim = Simulation::new(&s).unwrap();
            let mut last = None;
            let r = sim.run(|x| last = Some(*x));
            let x = last.unwrap();
            println!(
                "dir {dir:?} wind {w:?}: {r:?} e1 = {:?} |e1| = {:.5} gamma {:.4} p {:?}",
                x.e1,
                x.e1.length(),
                x.gamma,
                x.position_world
            );
        }
    }
}
