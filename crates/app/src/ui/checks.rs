//! One-click reproductions: the facts the core's tests check of the shipped runs, ticked live
//! as the flight passes them — the paper's Section V (`crates/core/tests/it/paper_scenario.rs`)
//! and Lee's two published cases (`lee-case1`, `lee-case2`: `crates/core/tests/it/lee.rs`,
//! `lee_scenarios.rs`). (The labels write |e1| for the norm: egui's default fonts have no ‖.)

use std::cell::RefCell;

use rotorpath_core::Sample;

use crate::telemetry::Telemetry;
use crate::ui::LazyHover as _;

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
    telemetry.at_time(t)
}

fn verdict(ok: bool, seen: String) -> Verdict {
    if ok {
        Verdict::Pass(seen)
    } else {
        Verdict::Fail(seen)
    }
}

/// The checks of the paper's Section V on the flight recorded in `telemetry` (which must start
/// at t = 0: the first check needs that sample), judged on its first [`RUN_END_SECS`].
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

    let min_e33 = up_to(telemetry, 2.0)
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

    let (mut fastest, mut closed_in) = (0.0f64, false);
    for s in up_to(telemetry, now) {
        if s.e1.length() > 5.5 {
            fastest = fastest.max(s.gamma_dot.abs());
        } else {
            closed_in = true;
        }
    }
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

/// The end of the published runs (s): the checks judge the flight up to here, however long the
/// page flies on.
const RUN_END_SECS: f64 = 10.0;

/// The samples up to `until` (and up to [`RUN_END_SECS`]).
fn up_to(telemetry: &Telemetry, until: f64) -> impl Iterator<Item = &Sample> {
    let end = until.min(RUN_END_SECS) + 1e-9;
    telemetry.iter().take_while(move |s| s.t <= end)
}

/// The first time from which `f` stays below `limit` up to `until` (as the core's tests'
/// `settles_below`), or `None` while it is not below.
fn settles_below(
    telemetry: &Telemetry,
    until: f64,
    limit: f64,
    f: impl Fn(&Sample) -> f64,
) -> Option<f64> {
    let run: Vec<&Sample> = up_to(telemetry, until).collect();
    match run.iter().rposition(|s| f(s) >= limit) {
        None => run.first().map(|s| s.t),
        Some(i) => run.get(i + 1).map(|s| s.t),
    }
}

/// A check that `f` settles below `limit` from a time within `window`: decided once the flight
/// is past the window's end, and judged again each frame up to [`RUN_END_SECS`].
fn settle_check(
    telemetry: &Telemetry,
    label: &'static str,
    what: &str,
    limit: f64,
    window: (f64, f64),
    f: impl Fn(&Sample) -> f64,
) -> Check {
    let now = telemetry.last().map_or(0.0, |s| s.t);
    let verdict = if now < window.1 {
        Verdict::Pending
    } else {
        match settles_below(telemetry, now, limit, f) {
            Some(t) => verdict(
                (window.0..=window.1).contains(&t),
                format!(
                    "{what} from t = {t:.2} s (the tests ask {:.2}–{:.2} s)",
                    window.0, window.1
                ),
            ),
            None => Verdict::Fail(format!(
                "{what} not reached by t = {:.2} s",
                now.min(RUN_END_SECS)
            )),
        }
    };
    Check { label, verdict }
}

/// Lee's runs at their end ([`RUN_END_SECS`]): `|e_x| < ex_limit` (m) and `Ψ < 1e-12`.
fn converged_at_end(telemetry: &Telemetry, label: &'static str, ex_limit: f64) -> Check {
    Check {
        label,
        verdict: at(telemetry, RUN_END_SECS).map_or(Verdict::Pending, |s| {
            let ex = s.e1.length();
            verdict(
                ex < ex_limit && s.v4 < 1e-12,
                format!("|e_x(10)| = {ex:.1e} m, Ψ(10) = {:.1e}", s.v4),
            )
        }),
    }
}

/// The checks of Lee 2010, case 1 (tracking `x_d(t) = [0.4t, 0.4 sin πt, 0.6 cos πt]` from
/// rest at the origin), as `core/tests/it/lee.rs` and `lee_scenarios.rs` check that run.
#[must_use]
pub fn lee_case1_checks(telemetry: &Telemetry) -> Vec<Check> {
    let now = telemetry.last().map_or(0.0, |s| s.t);
    let ex = |s: &Sample| s.e1.length();
    let mut checks = Vec::with_capacity(5);
    checks.push(Check {
        label: "starts 0.6 m below x_d(0): |e_x(0)| = 0.6 m",
        verdict: at(telemetry, 0.0).map_or(Verdict::Pending, |s| {
            verdict(
                (ex(s) - 0.6).abs() < 1e-12,
                format!("|e_x(0)| = {:.6} m", ex(s)),
            )
        }),
    });
    checks.push(settle_check(
        telemetry,
        "|e_x| < 1 cm from t ≈ 1.9 s",
        "|e_x| < 1 cm",
        1e-2,
        (1.7, 2.05),
        ex,
    ));
    checks.push(settle_check(
        telemetry,
        "|e_x| < 1 mm from t ≈ 2.7 s",
        "|e_x| < 1 mm",
        1e-3,
        (2.5, 2.9),
        ex,
    ));
    let f_min = up_to(telemetry, now)
        .map(|s| s.thrust)
        .fold(f64::INFINITY, f64::min);
    let seen = format!("min f = {f_min:.2} N by t = {:.2} s", now.min(RUN_END_SECS));
    checks.push(Check {
        label: "f stays positive, min f ≈ 16.9 N (the nonnegative clip never acts)",
        verdict: if f_min < 16.0 {
            Verdict::Fail(seen)
        } else if now >= RUN_END_SECS {
            verdict(f_min < 17.5, seen)
        } else {
            Verdict::Pending
        },
    });
    checks.push(converged_at_end(
        telemetry,
        "at 10 s: |e_x| < 1 nm and Ψ < 1e-12",
        1e-9,
    ));
    checks
}

/// The checks of Lee 2010, case 2 (recovery from 178° upside down to hover at the origin), as
/// `core/tests/it/lee.rs` and `lee_scenarios.rs` check that run.
#[must_use]
pub fn lee_case2_checks(telemetry: &Telemetry) -> Vec<Check> {
    let now = telemetry.last().map_or(0.0, |s| s.t);
    let ex = |s: &Sample| s.e1.length();
    let mut checks = Vec::with_capacity(5);
    checks.push(Check {
        label: "Ψ(0) = 1.9995: 178° from R_c(0) = I",
        verdict: at(telemetry, 0.0).map_or(Verdict::Pending, |s| {
            verdict(
                (s.v4 - 1.999_506_89).abs() < 1e-8,
                format!("Ψ(0) = {:.8}", s.v4),
            )
        }),
    });
    checks.push(Check {
        label: "signed f(0) ≈ −42.55 N < 0 holds it in place upside down",
        verdict: at(telemetry, 0.0).map_or(Verdict::Pending, |s| {
            verdict(
                (s.thrust + 42.554).abs() < 1e-3,
                format!("f(0) = {:.3} N", s.thrust),
            )
        }),
    });
    checks.push(settle_check(
        telemetry,
        "rights itself: Ψ < 0.01 from t ≈ 1.98 s",
        "Ψ < 0.01",
        0.01,
        (1.9, 2.1),
        |s| s.v4,
    ));
    let ex_max = up_to(telemetry, now).map(ex).fold(0.0, f64::max);
    let seen = format!(
        "max |e_x| = {ex_max:.3} m by t = {:.2} s",
        now.min(RUN_END_SECS)
    );
    checks.push(Check {
        label: "the point is barely left: max |e_x| ≈ 1.0 m",
        verdict: if ex_max > 1.05 {
            Verdict::Fail(seen)
        } else if now >= RUN_END_SECS {
            verdict(ex_max >= 0.95, seen)
        } else {
            Verdict::Pending
        },
    });
    checks.push(converged_at_end(
        telemetry,
        "holds the point: at 10 s |e_x| < 10 nm and Ψ < 1e-12",
        1e-8,
    ));
    checks
}

/// A shipped run with checks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reproduction {
    /// The paper's Section V (`paper.toml`).
    Paper,
    /// Lee 2010, case 1 (`lee-case1.toml`).
    LeeCase1,
    /// Lee 2010, case 2 (`lee-case2.toml`).
    LeeCase2,
}

impl Reproduction {
    /// The paper's scenario's name before it was "CDC 2009, Section V": a link made then
    /// carries it, and still gets the paper's checks.
    const PAPER_FORMER_NAME: &str = "Paper, Section V";

    /// The reproduction a scenario is, by its name (the shipped file's `name`; live edits keep
    /// it, and may make a check fail, which is the point).
    #[must_use]
    pub fn of_name(name: &str) -> Option<Self> {
        if name == Self::PAPER_FORMER_NAME {
            return Some(Self::Paper);
        }
        static NAMES: std::sync::OnceLock<[(String, Reproduction); 3]> = std::sync::OnceLock::new();
        let names = NAMES.get_or_init(|| {
            let shipped = |stem: &str| {
                rotorpath_core::scenario::SHIPPED
                    .iter()
                    .find(|(s, _)| *s == stem)
                    .and_then(|(_, text)| rotorpath_core::Scenario::from_toml_str(text).ok())
                    .map_or_else(|| format!("(no {stem})"), |s| s.name)
            };
            [
                (rotorpath_core::Scenario::paper().name, Self::Paper),
                (shipped("lee-case1"), Self::LeeCase1),
                (shipped("lee-case2"), Self::LeeCase2),
            ]
        });
        names.iter().find(|(n, _)| n == name).map(|(_, r)| *r)
    }

    /// The panel's title.
    #[must_use]
    pub fn title(self) -> &'static str {
        match self {
            Self::Paper => "Reproduces the paper? (Section V)",
            Self::LeeCase1 => "Reproduces Lee 2010? (case 1, tracking)",
            Self::LeeCase2 => "Reproduces Lee 2010? (case 2, upside down)",
        }
    }

    /// Its checks on the flight recorded in `telemetry`. They need the history from t = 0: once
    /// the ring buffer has dropped the start (a minute of flying on), every check is pending
    /// again rather than judged on part of the run.
    #[must_use]
    pub fn checks(self, telemetry: &Telemetry) -> Vec<Check> {
        let mut checks = match self {
            Self::Paper => paper_checks(telemetry),
            Self::LeeCase1 => lee_case1_checks(telemetry),
            Self::LeeCase2 => lee_case2_checks(telemetry),
        };
        if !from_start(telemetry) {
            for c in &mut checks {
                c.verdict = Verdict::Pending;
            }
        }
        checks
    }
}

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
    /// `run`'s checks on `telemetry`, as [`Reproduction::checks`] gives them.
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
                let checks = run.checks(telemetry);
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

/// The checks panel, when the flight is one of the shipped reproductions ([`Reproduction`]).
pub fn show(app: &crate::RotorApp, ui: &mut egui::Ui) {
    let Some(run) = Reproduction::of_name(&app.flight.scenario().name) else {
        return;
    };
    egui::CollapsingHeader::new(run.title())
        .default_open(true)
        .show(ui, |ui| {
            if !from_start(app.flight.telemetry()) {
                ui.label(
                    egui::RichText::new(
                        "the flight's start has left the history (the last minute is kept): \
                         Reset to check again",
                    )
                    .weak(),
                );
            }
            for c in app.checks.checks(run, app.flight.telemetry()) {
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

    fn flown(scenario: &Scenario, until: f64) -> Telemetry {
        let mut sim = Simulation::new(scenario).expect("scenario");
        let mut t = Telemetry::new(Telemetry::DEFAULT_CAPACITY);
        t.push(sim.sample());
        while sim.time_secs() < until && sim.stop_reason().is_none() {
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

    fn shipped(stem: &str) -> Scenario {
        let (_, text) = rotorpath_core::scenario::SHIPPED
            .iter()
            .find(|(s, _)| *s == stem)
            .expect("shipped");
        Scenario::from_toml_str(text).expect("parses")
    }

    fn all_of(checks: &[Check], pred: impl Fn(&Verdict) -> bool) -> bool {
        checks.iter().all(|c| pred(&c.verdict))
    }

    fn listed(checks: &[Check]) -> Vec<String> {
        checks
            .iter()
            .map(|c| format!("{}: {:?}", c.label, c.verdict))
            .collect()
    }

    #[test]
    fn lees_cases_pass_every_check_as_they_get_there() {
        for (stem, run) in [
            ("lee-case1", Reproduction::LeeCase1),
            ("lee-case2", Reproduction::LeeCase2),
        ] {
            let s = shipped(stem);
            assert_eq!(Reproduction::of_name(&s.name), Some(run), "{stem}");
            let early = run.checks(&flown(&s, 0.5));
            let at_start = if run == Reproduction::LeeCase1 { 1 } else { 2 };
            assert!(
                all_of(&early[..at_start], |v| matches!(v, Verdict::Pass(_))),
                "{stem} at 0.5 s: {:?}",
                listed(&early)
            );
            assert!(
                all_of(&early[at_start..], |v| *v == Verdict::Pending),
                "{stem} at 0.5 s the later checks wait: {:?}",
                listed(&early)
            );
            let done = run.checks(&flown(&s, 10.05));
            assert!(
                all_of(&done, |v| matches!(v, Verdict::Pass(_))),
                "{stem} at 10 s: {:?}",
                listed(&done)
            );
        }
        assert_eq!(
            Reproduction::of_name(&Scenario::paper().name),
            Some(Reproduction::Paper)
        );
        assert_eq!(
            Reproduction::of_name("Paper, Section V"),
            Some(Reproduction::Paper),
            "a link made before the rename to \"CDC 2009, Section V\" keeps the paper's checks"
        );
        assert_eq!(Reproduction::of_name("my own flight"), None);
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
        for run in [Reproduction::LeeCase2, Reproduction::Paper] {
            let checks = run.checks(&t);
            assert!(
                all_of(&checks, |v| *v == Verdict::Pending),
                "{run:?} on samples from t = {:?} s: {:?}",
                t.iter().next().map(|s| s.t),
                listed(&checks)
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
            let fresh = run.checks(t);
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
                Reproduction::Paper,
                Scenario::paper(),
                Telemetry::DEFAULT_CAPACITY,
            ),
            (Reproduction::LeeCase2, shipped("lee-case2"), 150),
            (
                Reproduction::Paper,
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
        compare(Reproduction::Paper, &flown(&upright, 10.6));
        assert!(judged > 600, "compared only {judged} times");
    }

    #[test]
    fn lees_case_2_with_nonnegative_thrust_fails_what_signed_thrust_does() {
        let mut s = shipped("lee-case2");
        s.controller.thrust = Some(rotorpath_core::control::LeeThrust::Nonnegative);
        let checks = Reproduction::LeeCase2.checks(&flown(&s, 3.0));
        let v: Vec<&Verdict> = checks.iter().map(|c| &c.verdict).collect();
        // Ψ(0) is the start's; f(0) is clipped to 0; the vehicle falls ~11 m.
        assert!(matches!(v[0], Verdict::Pass(_)), "{:?}", listed(&checks));
        assert!(matches!(v[1], Verdict::Fail(_)), "{:?}", listed(&checks));
        assert!(matches!(v[3], Verdict::Fail(_)), "{:?}", listed(&checks));
        // Case 1 from a start 10 cm off fails its first check.
        let mut s = shipped("lee-case1");
        s.initial.position[2] = 0.1;
        let checks = Reproduction::LeeCase1.checks(&flown(&s, 0.1));
        assert!(
            matches!(checks[0].verdict, Verdict::Fail(_)),
            "{:?}",
            listed(&checks)
        );
    }
}
