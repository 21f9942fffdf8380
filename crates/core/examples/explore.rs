use rotorpath_core::*;
fn main() {
    let name = std::env::args().nth(1).unwrap_or("paper".into());
    let text = scenario::SHIPPED
        .iter()
        .find(|(n, _)| *n == name)
        .unwrap()
        .1;
    let s = Scenario::from_toml_str(text).unwrap();
    let mut sim = Simulation::new(&s).unwrap();
    println!("{:?}", sim.timing_conditions());
    let t0 = std::time::Instant::now();
    let mut min_r3z: f64 = 1.0;
    let reason = sim.run(|x| {
        min_r3z = min_r3z.min(x.e3.z);
        if (x.t * 100.0).round() as i64 % 50 == 0 {
            println!(
                "t={:5.2} T={:8.3} Td={:8.3} |e1|={:.3e} r3={:.3?} gd={:.4} V4={:.4e} V4dot={:.3e}",
                x.t,
                x.thrust,
                x.thrust_desired,
                x.e1.length(),
                x.r3,
                x.gamma_dot,
                x.v4,
                x.v4_dot
            );
        }
    });
    println!("{reason:?} in {:?}, min e3z {min_r3z}", t0.elapsed());
}
