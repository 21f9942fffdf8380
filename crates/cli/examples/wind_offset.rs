//! The steady offset of the paper's controller holding a point in a constant wind, against the
//! wind speed, beside the naive balance σ(e1) = F/(m k1² k2) — the wind figure of docs/real-world.md.
//!
//!     cargo run --release -p rotorpath --example wind_offset -- assets/results/wind
//!
//! Flies `assets/scenarios/wind/hold.toml` (drag 0.4 N·s/m, m = 4.76 kg, k1 = k2 = 1, pmax = 5)
//! with the wind along [3, −2, 0] at 0…12 m/s for 30 s each and writes `offset.csv` and
//! `offset.png` to the directory given. Also prints, per speed, the angle between r3 and r3d
//! at the end and T against the weight-plus-drag the thrust must carry.

use std::fmt::Write as _;
use std::path::PathBuf;

use plotters::prelude::*;
use rotorpath_core::{Scenario, Simulation};

const HOLD: &str = include_str!("../../core/scenarios/wind/hold.toml");

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "assets/results/wind".into()),
    );
    std::fs::create_dir_all(&dir)?;
    let base = Scenario::from_toml_str(HOLD)?;
    let env0 = base
        .environment
        .clone()
        .expect("hold.toml has [environment]");
    let (m, drag) = (base.vehicle.mass, env0.drag);
    let (k1, k2, pmax) = (base.gains.k1, base.gains.k2, base.gains.pmax);
    let direction = glam::DVec3::new(3.0, -2.0, 0.0).normalize();

    let mut csv = String::from(
        "wind_mps,offset_m,naive_offset_m,downwind_cos,r3_r3d_deg,thrust_n,needed_n,final_speed_mps\n",
    );
    let mut rows = Vec::new();
    for i in 0..=24 {
        let speed = 0.5 * f64::from(i);
        let mut s = base.clone();
        let wind = direction * speed;
        s.environment.as_mut().expect("environment").wind = wind.to_array();
        let mut sim = Simulation::new(&s)?;
        let mut last = None;
        let stop = sim.run(|x| last = Some(*x));
        let x = last.expect("samples");
        let force = drag * speed;
        // σ(x) = pmax x/(1 + x) = F/(m k1² k2).
        let sig = force / (m * k1 * k1 * k2);
        let naive = sig / (pmax - sig);
        let offset = x.e1.length();
        let cos = if offset > 0.0 && speed > 0.0 {
            x.e1.dot(wind) / (offset * speed)
        } else {
            f64::NAN
        };
        let angle = x.r3.dot(x.r3d).clamp(-1.0, 1.0).acos().to_degrees();
        let needed = (glam::DVec3::new(0.0, 0.0, m * 9.81) + wind * drag).length();
        writeln!(
            csv,
            "{speed},{offset:.6},{naive:.6},{cos:.6},{angle:.4},{:.4},{needed:.4},{:.2e}",
            x.thrust,
            x.velocity_world.length()
        )?;
        println!(
            "wind {speed:4.1} m/s: offset {:6.2} cm (naive {:6.2} cm), cos {cos:.5}, ∠(r3, r3d) {angle:.3}°, T {:.3} N (weight+drag {needed:.3} N), {stop:?}",
            100.0 * offset,
            100.0 * naive,
            x.thrust
        );
        rows.push((speed, offset, naive));
    }
    std::fs::write(dir.join("offset.csv"), csv)?;

    let png = dir.join("offset.png");
    let root = BitMapBackend::new(&png, (900, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let y_max = rows.iter().map(|r| r.1.max(r.2)).fold(0.0, f64::max) * 1.1;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Holding a point in a steady wind: drag 0.4 N·s/m, m = 4.76 kg, k1 = k2 = 1, pmax = 5",
            ("sans-serif", 20),
        )
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..12.0, 0.0..(100.0 * y_max))?;
    chart
        .configure_mesh()
        .x_desc("wind speed, m/s")
        .y_desc("steady offset ‖e1‖, cm")
        .draw()?;
    chart
        .draw_series(LineSeries::new(
            rows.iter().map(|r| (r.0, 100.0 * r.1)),
            BLUE.stroke_width(3),
        ))?
        .label("measured (simulation)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(3)));
    chart.draw_series(
        rows.iter()
            .map(|r| Circle::new((r.0, 100.0 * r.1), 3, BLUE.filled())),
    )?;
    chart
        .draw_series(LineSeries::new(
            rows.iter().map(|r| (r.0, 100.0 * r.2)),
            RED.stroke_width(2),
        ))?
        .label("naive balance σ(e1) = F/(m k1² k2)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(2)));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    println!(
        "wrote {} and {}",
        dir.join("offset.csv").display(),
        png.display()
    );
    Ok(())
}
