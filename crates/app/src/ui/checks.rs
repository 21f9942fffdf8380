//! One-click reproduction of the paper's Section V: the facts the core's tests check of that
//! run (`crates/core/tests/paper_scenario.rs`), ticked live as the flight passes them. (The
//! labels write |e1| for the norm: egui's default fonts have no ‖.)

use rotorpath_core::Sample;

use crate::telemetry::Telemetry;

/// Where a check stands.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// The flight has not reached the time (or the state) the check is about.
    Pending,
    /// Holds; what was seen.
    Pass(String),
    /// Does not hold; what was seen.
    Fail(String),
}

/// One check and its verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// What is checked, with the figure it comes from.
    pub label: &'static str,
    /// Where it stands.
    pub verdict: Verdict,
}

fn at(telemetry: &Telemetry, t: f64) -> Option<&Sample> {
    telemetry.iter().find(|s| (s.t - t).abs() < 1e-9)
}

fn verdict(ok: bool, seen: String) -> Verdict {
    if ok {
        Verdict::Pass(seen)
    } else {
        Verdict::Fail(seen)
    }
}

/// The checks of the paper's Section V on the flight recorded in `telemetry` (which must start
/// at t = 0: the first check needs that sample).
#[must_use]
pub fn paper_checks(telemetry: &Telemetry) -> Vec<Check> {
    let now = telemetry.last().map_or(0.0, |s| s.t);
    let mut checks = Vec::with_capacity(5);

    checks.push(Check {
        label: "T(0) < 0 while Td(0) > 0 (Fig. 3)",
        verdict: at(telemetry, 0.0).map_or(Verdict::Pending, |s| {
            verdict(
                s.thrust < 0.0 && s.thrust_desired > 0.0,
                format!(
                    "T(0) = {:.1} N, Td(0) = {:.1} N",
                    s.thrust, s.thrust_desired
                ),
            )
        }),
    });

    let min_e33 = telemetry
        .iter()
        .filter(|s| s.t <= 2.0)
        .map(|s| s.e3.z)
        .fold(f64::INFINITY, f64::min);
    let seen = format!("min e3z = {min_e33:.2} by t = {:.2} s", now.min(2.0));
    checks.push(Check {
        label: "e3z swings below −1.8 as r3 inverts (Fig. 2)",
        verdict: if min_e33 < -1.8 {
            Verdict::Pass(seen)
        } else if now > 2.0 {
            Verdict::Fail(seen)
        } else {
            Verdict::Pending
        },
    });

    checks.push(Check {
        label: "r3 inverted by 2 s: r3z(2) > 0.99",
        verdict: at(telemetry, 2.0).map_or(Verdict::Pending, |s| {
            verdict(s.r3.z > 0.99, format!("r3z(2) = {:.4}", s.r3.z))
        }),
    });

    let far: Vec<&Sample> = telemetry.iter().filter(|s| s.e1.length() > 5.5).collect();
    let fastest = far.iter().map(|s| s.gamma_dot.abs()).fold(0.0, f64::max);
    let closed_in = telemetry.iter().any(|s| s.e1.length() <= 5.5);
    let seen = format!("max |dγ/dt| = {fastest:.3} while |e1| > 5.5 m");
    checks.push(Check {
        label: "the reference waits while |e1| > 5.5 m (Fig. 4)",
        verdict: if fastest >= 0.05 {
            Verdict::Fail(seen)
        } else if closed_in {
            Verdict::Pass(seen)
        } else {
            Verdict::Pending
        },
    });

    checks.push(Check {
        label: "|e1| < 1 mm at 8 s (Fig. 2)",
        verdict: at(telemetry, 8.0).map_or(Verdict::Pending, |s| {
            verdict(
                s.e1.length() < 1e-3,
                format!("|e1|(8) = {:.2} mm", s.e1.length() * 1e3),
            )
        }),
    });
    checks
}

/// The checks panel, when the flight is the paper's Section V (by name: live edits may make a
/// check fail, which is the point).
pub fn show(app: &crate::RotorApp, ui: &mut egui::Ui) {
    static PAPER: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    let paper = PAPER.get_or_init(|| rotorpath_core::Scenario::paper().name);
    if app.flight.scenario().name != *paper {
        return;
    }
    egui::CollapsingHeader::new("Reproduces the paper? (Section V)")
        .default_open(true)
        .show(ui, |ui| {
            for c in paper_checks(app.flight.telemetry()) {
                let (mark, color, seen) = match &c.verdict {
                    Verdict::Pending => ("…", ui.visuals().weak_text_color(), String::new()),
                    // Not the thrust arrow's green: the e2e test counts that colour.
                    Verdict::Pass(s) => ("pass", egui::Color32::from_rgb(110, 210, 90), s.clone()),
                    Verdict::Fail(s) => ("FAIL", ui.visuals().error_fg_color, s.clone()),
                };
                ui.horizontal_wrapped(|ui| {
                    ui.label(egui::RichText::new(mark).color(color).strong());
                    ui.label(c.label).on_hover_text(if seen.is_empty() {
                        "not reached yet".to_owned()
                    } else {
                        seen
                    });
                });
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use rotorpath_core::{Scenario, Simulation};

    fn flown(scenario: &Scenario, until: f64) -> Telemetry {
        let mut sim = Simulation::new(scenario).expect("scenario");
        let mut t = Telemetry::new(Telemetry::DEFAULT_CAPACITY);
        t.push(sim.sample());
        while sim.time_secs() < until {
            sim.step_sampled(|s| t.push(*s));
        }
        t
    }

    fn verdicts(t: &Telemetry) -> Vec<String> {
        paper_checks(t)
            .iter()
            .map(|c| format!("{}: {:?}", c.label, c.verdict))
            .collect()
    }

    #[test]
    fn the_papers_flight_passes_every_check_as_it_gets_there() {
        let early = flown(&Scenario::paper(), 0.5);
        let v = paper_checks(&early);
        assert!(
            matches!(v[0].verdict, Verdict::Pass(_)),
            "{:?}",
            verdicts(&early)
        );
        assert!(
            v.iter().skip(2).all(|c| c.verdict == Verdict::Pending),
            "at 0.5 s the later checks wait: {:?}",
            verdicts(&early)
        );
        let done = flown(&Scenario::paper(), 8.05);
        assert!(
            paper_checks(&done)
                .iter()
                .all(|c| matches!(c.verdict, Verdict::Pass(_))),
            "{:?}",
            verdicts(&done)
        );
    }

    #[test]
    fn an_upright_start_fails_the_negative_thrust_check() {
        let mut upright = Scenario::paper();
        upright.initial.attitude_rpy_deg = [0.0, 0.0, 0.0];
        let t = flown(&upright, 2.05);
        let v = paper_checks(&t);
        assert!(
            matches!(v[0].verdict, Verdict::Fail(_)),
            "{:?}",
            verdicts(&t)
        );
        assert!(
            matches!(v[2].verdict, Verdict::Pass(_) | Verdict::Fail(_)),
            "{:?}",
            verdicts(&t)
        );
    }
}
