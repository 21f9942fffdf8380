//! The one-click reproductions' panel: the checks of the published run the scenario names
//! with `reproduces` (the core's `reproduction`, which the core's tests ask of the shipped
//! runs), ticked live as the flight passes them, and judged again only when the history
//! changes.

use std::cell::RefCell;

use rotorpath_core::reproduction::{Check, RUN_END_SECS, Reproduction, Verdict};

use crate::flight::Flight;
use crate::telemetry::Telemetry;
use crate::ui::LazyHover as _;

/// What a set of verdicts was judged on: the run, the flight (the history's generation), and
/// how much of it — every sample pushed while the flight is within the published run, and
/// then all of it at once, since past [`RUN_END_SECS`] no check reads anything new.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct JudgedOn {
    run: Reproduction,
    generation: u64,
    pushed: Option<u64>,
    from_start: bool,
}

/// [`Reproduction::checks`], judged again only when what they read has changed: each frame
/// while the flight is within its first [`RUN_END_SECS`] (up to a thousand samples), then once
/// per flight. (Judged every frame on a minute of history, they took ~0.5 ms of each frame of
/// the page on WebGL2.)
#[derive(Debug, Default)]
pub struct ChecksCache(RefCell<Option<(JudgedOn, Vec<Check>)>>);

impl ChecksCache {
    /// `run`'s checks on `telemetry`, as [`Reproduction::checks`] gives them (pending, all of
    /// them, once the history has dropped the flight's start).
    #[must_use]
    pub fn checks(&self, run: Reproduction, telemetry: &Telemetry) -> Vec<Check> {
        let past_end = telemetry.last().is_some_and(|s| s.t > RUN_END_SECS + 1e-9);
        let key = JudgedOn {
            run,
            generation: telemetry.generation(),
            pushed: (!past_end).then(|| telemetry.pushed()),
            from_start: from_start(telemetry),
        };
        let mut cache = self.0.borrow_mut();
        match cache.as_ref() {
            Some((judged, checks)) if *judged == key => checks.clone(),
            _ => {
                let checks = run.checks(telemetry.iter());
                *cache = Some((key, checks.clone()));
                checks
            }
        }
    }
}

/// Does the history still hold the flight's first sample (t = 0)?
#[must_use]
pub fn from_start(telemetry: &Telemetry) -> bool {
    telemetry.iter().next().is_some_and(|s| s.t.abs() < 1e-9)
}

/// The checks panel, when the scenario names a published run (`reproduces`).
pub fn show(ui: &mut egui::Ui, flight: &Flight, cache: &ChecksCache) {
    let Some(run) = flight.scenario().reproduces else {
        return;
    };
    egui::CollapsingHeader::new(run.title())
        .default_open(true)
        .show(ui, |ui| {
            if !from_start(flight.telemetry()) {
                ui.label(
                    egui::RichText::new(
                        "the flight's start has left the history (the last minute is kept): \
                         Reset to check again",
                    )
                    .weak(),
                );
            }
            for c in cache.checks(run, flight.telemetry()) {
                let (mark, color, seen) = match &c.verdict {
                    Verdict::Pending => ("…", ui.visuals().weak_text_color(), String::new()),
                    // Not the thrust arrow's green: the e2e test counts that colour.
                    Verdict::Pass(s) => ("pass", egui::Color32::from_rgb(110, 210, 90), s.clone()),
                    Verdict::Fail(s) => ("FAIL", ui.visuals().error_fg_color, s.clone()),
                };
                ui.horizontal_wrapped(|ui| {
                    ui.label(egui::RichText::new(mark).color(color).strong());
                    ui.label(c.label).lazy_hover_text(if seen.is_empty() {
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

    fn shipped(stem: &str) -> Scenario {
        let (_, text) = rotorpath_core::scenario::SHIPPED
            .iter()
            .find(|(s, _)| *s == stem)
            .expect("shipped");
        Scenario::from_toml_str(text).expect("parses")
    }

    fn flown(scenario: &Scenario, until: f64) -> Telemetry {
        let mut sim = Simulation::new(scenario).expect("scenario");
        let mut t = Telemetry::new(Telemetry::DEFAULT_CAPACITY);
        t.push(sim.sample());
        while sim.time_secs() < until && sim.stop_reason().is_none() {
            sim.step_sampled(|s| t.push(*s));
        }
        t
    }

    #[test]
    fn a_history_that_lost_its_start_judges_nothing() {
        let mut sim = Simulation::new(&shipped("lee-case2")).expect("scenario");
        let mut t = Telemetry::new(50);
        t.push(sim.sample());
        while sim.time_secs() < 2.5 {
            sim.step_sampled(|s| t.push(*s));
        }
        assert!(!from_start(&t));
        let cache = ChecksCache::default();
        for run in [Reproduction::Lee2010Case2, Reproduction::Cdc2009SectionV] {
            let checks = cache.checks(run, &t);
            assert!(
                checks.iter().all(|c| c.verdict == Verdict::Pending),
                "{run:?}: {checks:?}"
            );
        }
        assert!(from_start(&flown(&shipped("lee-case2"), 0.1)));
    }

    /// The cache never shows a stale verdict: at every frame of a flight (the paper's through
    /// its checks' times and past the run's end, Lee's case 2 in a history too short for its
    /// start, new flights in the same cache, one of them first seen past its end) it gives
    /// what judging afresh gives.
    #[test]
    fn cached_verdicts_are_always_what_judging_afresh_gives() {
        let cache = ChecksCache::default();
        let mut judged = 0;
        let mut compare = |run: Reproduction, t: &Telemetry| {
            let fresh = run.checks(t.iter());
            let cached = cache.checks(run, t);
            let now = t.last().map(|s| s.t);
            assert_eq!(
                cached, fresh,
                "{run:?} at t = {now:?} s: the cache is stale"
            );
            judged += 1;
        };
        for (run, scenario, capacity) in [
            (
                Reproduction::Cdc2009SectionV,
                Scenario::paper(),
                Telemetry::DEFAULT_CAPACITY,
            ),
            (Reproduction::Lee2010Case2, shipped("lee-case2"), 150),
            (
                Reproduction::Cdc2009SectionV,
                Scenario::paper(),
                Telemetry::DEFAULT_CAPACITY,
            ),
        ] {
            // The page flies on past a scenario's duration; so does this.
            let scenario = Scenario {
                duration_secs: 11.0,
                ..scenario
            };
            let mut sim = Simulation::new(&scenario).expect("scenario");
            let mut t = Telemetry::new(capacity);
            t.push(sim.sample());
            compare(run, &t);
            while sim.time_secs() < 10.6 && sim.stop_reason().is_none() {
                // A frame's worth of flight (about 0.2 s on the page's slowest backend).
                for _ in 0..4 {
                    sim.step_sampled(|s| t.push(*s));
                }
                compare(run, &t);
            }
        }
        // A new flight flown past the run's end between two frames (`step(2000)` after a
        // reset): an upright start, whose T(0) < 0 check fails where the last flight's passed.
        let mut upright = Scenario::paper();
        upright.initial.attitude_rpy_deg = [0.0, 0.0, 0.0];
        upright.duration_secs = 11.0;
        compare(Reproduction::Cdc2009SectionV, &flown(&upright, 10.6));
        assert!(judged > 600, "compared only {judged} times");
    }
}
