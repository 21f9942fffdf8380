//! The status bar: time, speed, frame rate, |e1|, stop reason, timing-law conditions.

use super::{LazyHover as _, num};
use crate::flight::Flight;
use crate::view::FrameStats;

/// The status bar's words for the wind's constant part `wind` (m/s, NED): its speed and the
/// compass direction it blows toward; `None` without wind.
#[must_use]
pub fn wind_label(wind: [f64; 3]) -> Option<String> {
    let [n, e, d] = wind;
    let speed = (n * n + e * e + d * d).sqrt();
    if !(speed.is_finite() && speed > 1e-9) {
        return None;
    }
    let horizontal = (n * n + e * e).sqrt();
    let toward = if horizontal > 1e-9 {
        let deg = rotorpath_core::math::atan2(e, n).to_degrees();
        format!(
            " toward {}°",
            num(if deg < 0.0 { deg + 360.0 } else { deg }, 0)
        )
    } else if d > 0.0 {
        " down".to_owned()
    } else {
        " up".to_owned()
    };
    Some(format!("wind {} m/s{toward}", num(speed, 2)))
}

/// Draw the status bar.
pub fn show(ui: &mut egui::Ui, flight: &Flight, stats: &FrameStats, message: Option<&str>) {
    let state = flight.state();
    let s = &state.sample;
    ui.horizontal_wrapped(|ui| {
        ui.strong("rotorpath");
        ui.separator();
        ui.label(format!("t = {} s", num(s.t, 2)))
            .lazy_hover_text("Simulated time since the start of the flight");
        ui.label(format!("×{} real time", num(stats.real_time_factor, 2)))
            .lazy_hover_text("Simulated seconds per wall-clock second (the speed factor when it keeps up)");
        ui.label(format!("{} fps", num(stats.fps, 0)));
        ui.label(format!("{} ms/frame ({} sim)", num(stats.ui_ms, 2), num(stats.step_ms, 2)))
            .lazy_hover_text("Time the app spends per frame stepping the simulation and laying out the UI and plots");
        ui.separator();
        ui.label(format!("|e1| = {} m", num(state.e1_norm, 4)))
            .lazy_hover_text("Position error e1 = p − p_d(γ), eq. (11)");
        ui.label(format!("T = {} N", num(s.thrust, 2))).lazy_hover_text("Applied thrust T, eq. (17)");
        ui.label(format!("dγ/dt = {}", num(s.gamma_dot, 3))).lazy_hover_text("Path parameter rate, timing law (28)/(29)");
        let environment = flight.sim().environment().map(rotorpath_core::environment::Environment::spec);
        if let Some(text) = environment.and_then(|e| wind_label(e.wind)) {
            ui.label(text).lazy_hover_text("environment.wind, the constant part (the white arrow in the 3D view; turbulence and gusts come on top)");
        }
        ui.separator();
        let status = egui::RichText::new(&state.status);
        if flight.is_stopped() {
            let completed = matches!(flight.sim().stop_reason(), Some(rotorpath_core::StopReason::Completed));
            let color = if completed { ui.visuals().warn_fg_color } else { ui.visuals().error_fg_color };
            ui.label(status.color(color).strong());
        } else {
            ui.label(status);
        }
        if let Some(tc) = flight.timing_conditions().filter(|tc| !tc.holds) {
            let text = tc.message().unwrap_or_else(|| crate::flight::timing_warning(tc));
            ui.label(egui::RichText::new(format!("! {text}")).color(ui.visuals().warn_fg_color))
                .lazy_hover_text("Conditions of the timing law: (28) needs ε < g·α, (29) needs kγ < g·α (Lemma 3)");
        }
        if let Some(c) = flight.comparison() {
            ui.separator();
            let text = match c.flight() {
                Some(f) => {
                    let st = f.state();
                    format!(
                        "{}: |e1| = {} m, T = {} N, {}",
                        c.contender(),
                        num(st.e1_norm, 4),
                        num(st.sample.thrust, 2),
                        st.status
                    )
                }
                None => format!("{}: {}", c.contender(), c.status()),
            };
            ui.label(text)
                .lazy_hover_text("The comparison vehicle (translucent, pink trail): same start, same simulated time");
        }
        if let Some(msg) = message {
            ui.separator();
            ui.label(egui::RichText::new(msg).color(ui.visuals().error_fg_color));
        }
    });
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::wind_label;

    #[test]
    fn the_wind_reads_as_its_speed_and_the_compass_direction_it_blows_toward() {
        // [3, −2, 0] NED: 3.61 m/s toward north-west-ish, 360° − 33.7°.
        assert_eq!(
            wind_label([3.0, -2.0, 0.0]).as_deref(),
            Some("wind 3.61 m/s toward 326°")
        );
        assert_eq!(
            wind_label([0.0, 5.0, 0.0]).as_deref(),
            Some("wind 5.00 m/s toward 90°")
        );
        assert_eq!(
            wind_label([0.0, 0.0, 1.0]).as_deref(),
            Some("wind 1.00 m/s down")
        );
        assert_eq!(wind_label([0.0; 3]), None);
        assert_eq!(wind_label([f64::NAN, 0.0, 0.0]), None);
    }
}
