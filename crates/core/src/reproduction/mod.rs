//! What "reproduces" a published run means, defined once: each [`Reproduction`]'s checks, as
//! a function of a flight's samples, for the core's tests (`tests/it/paper_scenario.rs`,
//! `tests/it/lee_scenarios.rs`) and the page's checks panel alike. A scenario says which run it
//! reproduces with its `reproduces` key ([`Reproduction`], in `key.rs`).
//!
//! The checks judge the flight on its first [`RUN_END_SECS`] (the published runs' length),
//! however long it flies on, and say *pending* about what the samples have not reached yet,
//! so a flight can be judged as it goes. (The labels write |e1| for the norm: the page's
//! default fonts have no ‖.)

mod key;

pub use key::Reproduction;

use crate::sim::Sample;

/// The end of the published runs (s): the checks judge the flight up to here.
pub const RUN_END_SECS: f64 = 10.0;

/// Where a check stands.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// The flight has not reached the time (or the state) the check is about.
    Pending,
    /// Holds; what was seen, against the bound.
    Pass(String),
    /// Does not hold; what was seen, against the bound.
    Fail(String),
}

impl Verdict {
    fn of(ok: bool, seen: String) -> Verdict {
        if ok {
            Verdict::Pass(seen)
        } else {
            Verdict::Fail(seen)
        }
    }

    /// Is it a pass?
    pub fn passed(&self) -> bool {
        matches!(self, Verdict::Pass(_))
    }
}

/// One check and its verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// What is checked, with its bound and the figure it comes from.
    pub label: &'static str,
    /// Where it stands.
    pub verdict: Verdict,
}

impl core::fmt::Display for Check {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match &self.verdict {
            Verdict::Pending => write!(f, "pending: {}", self.label),
            Verdict::Pass(seen) => write!(f, "pass: {} ({seen})", self.label),
            Verdict::Fail(seen) => write!(f, "FAIL: {} ({seen})", self.label),
        }
    }
}

impl Reproduction {
    /// Its checks on a flight's samples, oldest first. They need the flight from t = 0: when
    /// the first sample is not at t = 0 (a history that dropped its start), every check is
    /// pending rather than judged on part of the run. Samples past [`RUN_END_SECS`] are not
    /// read, beyond the first of them (which says the run is over).
    pub fn checks<'a>(self, samples: impl IntoIterator<Item = &'a Sample>) -> Vec<Check> {
        let mut run: Vec<&Sample> = Vec::new();
        for s in samples {
            run.push(s);
            if s.t > RUN_END_SECS + 1e-9 {
                break;
            }
        }
        let flight = Flight::new(run);
        let mut checks = match self {
            Self::Cdc2009SectionV => paper_checks(&flight),
            Self::Lee2010Case1 => lee_case1_checks(&flight),
            Self::Lee2010Case2 => lee_case2_checks(&flight),
        };
        if !flight.starts_at_zero() {
            for c in &mut checks {
                c.verdict = Verdict::Pending;
            }
        }
        checks
    }
}

/// The samples read: up to the first past [`RUN_END_SECS`], in order of time.
struct Flight<'a> {
    samples: Vec<&'a Sample>,
    /// The time of the newest sample.
    now: f64,
}

impl<'a> Flight<'a> {
    fn new(samples: Vec<&'a Sample>) -> Self {
        let now = samples.last().map_or(0.0, |s| s.t);
        Flight { samples, now }
    }

    fn starts_at_zero(&self) -> bool {
        self.samples.first().is_some_and(|s| s.t.abs() < 1e-9)
    }

    /// The first sample at time `t` (within 1e-9 s).
    fn at(&self, t: f64) -> Option<&'a Sample> {
        let i = self.samples.partition_point(|s| s.t < t - 1e-9);
        self.samples
            .get(i)
            .copied()
            .filter(|s| (s.t - t).abs() < 1e-9)
    }

    /// The samples up to `until` (and up to [`RUN_END_SECS`]).
    fn up_to(&self, until: f64) -> impl Iterator<Item = &'a Sample> + '_ {
        let end = until.min(RUN_END_SECS) + 1e-9;
        self.samples.iter().copied().take_while(move |s| s.t <= end)
    }

    /// The first time from which `f` stays below `limit` up to `until`, or `None` while it is
    /// not below.
    fn settles_below(&self, until: f64, limit: f64, f: impl Fn(&Sample) -> f64) -> Option<f64> {
        let mut from = None;
        for s in self.up_to(until) {
            if f(s) >= limit {
                from = None;
            } else if from.is_none() {
                from = Some(s.t);
            }
        }
        from
    }

    /// A check that `f` settles below `limit` from a time within `window`: decided once the
    /// flight is past the window's end, and judged again up to [`RUN_END_SECS`].
    fn settle_check(
        &self,
        label: &'static str,
        what: &str,
        limit: f64,
        window: (f64, f64),
        f: impl Fn(&Sample) -> f64,
    ) -> Check {
        let now = self.now;
        let verdict = if now < window.1 {
            Verdict::Pending
        } else {
            match self.settles_below(now, limit, f) {
                Some(t) => Verdict::of(
                    (window.0..=window.1).contains(&t),
                    format!(
                        "{what} from t = {t:.2} s (the bound: {:.2}–{:.2} s)",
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

    /// Lee's runs at their end: `|e_x| < ex_limit` (m) and `Ψ < 1e-12`.
    fn converged_at_end(&self, label: &'static str, ex_limit: f64) -> Check {
        Check {
            label,
            verdict: self.at(RUN_END_SECS).map_or(Verdict::Pending, |s| {
                let ex = s.e1.length();
                Verdict::of(
                    ex < ex_limit && s.v4 < 1e-12,
                    format!("|e_x(10)| = {ex:.1e} m, Ψ(10) = {:.1e}", s.v4),
                )
            }),
        }
    }
}

/// The paper's Section V (Figs. 2–4): negative thrust at the start, r3 inverting within 2 s,
/// the reference waiting while far (the timing law (33)), position converging last.
fn paper_checks(flight: &Flight) -> Vec<Check> {
    let now = flight.now;
    let mut checks = Vec::with_capacity(5);

    checks.push(Check {
        label: "T(0) < 0 while Td(0) > 0 (Fig. 3)",
        verdict: flight.at(0.0).map_or(Verdict::Pending, |s| {
            Verdict::of(
                s.thrust < 0.0 && s.thrust_desired > 0.0,
                format!(
                    "T(0) = {:.1} N, Td(0) = {:.1} N",
                    s.thrust, s.thrust_desired
                ),
            )
        }),
    });

    let min_e33 = flight
        .up_to(2.0)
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
        verdict: flight.at(2.0).map_or(Verdict::Pending, |s| {
            Verdict::of(s.r3.z > 0.99, format!("r3z(2) = {:.4}", s.r3.z))
        }),
    });

    let (mut fastest, mut closed_in) = (0.0f64, false);
    for s in flight.up_to(now) {
        if s.e1.length() > 5.5 {
            fastest = fastest.max(s.gamma_dot.abs());
        } else {
            closed_in = true;
        }
    }
    let seen = format!("max |dγ/dt| = {fastest:.3} while |e1| > 5.5 m (the bound: 0.05)");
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
        verdict: flight.at(8.0).map_or(Verdict::Pending, |s| {
            Verdict::of(
                s.e1.length() < 1e-3,
                format!("|e1|(8) = {:.2} mm", s.e1.length() * 1e3),
            )
        }),
    });
    checks
}

/// Lee 2010, case 1: tracking `x_d(t) = [0.4t, 0.4 sin πt, 0.6 cos πt]` from rest at the
/// origin (the settling times measured 1.87 s and 2.70 s, min f 16.87 N).
fn lee_case1_checks(flight: &Flight) -> Vec<Check> {
    let now = flight.now;
    let ex = |s: &Sample| s.e1.length();
    let mut checks = Vec::with_capacity(5);
    checks.push(Check {
        label: "starts 0.6 m below x_d(0): |e_x(0)| = 0.6 m",
        verdict: flight.at(0.0).map_or(Verdict::Pending, |s| {
            Verdict::of(
                (ex(s) - 0.6).abs() < 1e-12,
                format!("|e_x(0)| = {:.6} m", ex(s)),
            )
        }),
    });
    checks.push(flight.settle_check(
        "|e_x| < 1 cm from t ≈ 1.9 s",
        "|e_x| < 1 cm",
        1e-2,
        (1.7, 2.05),
        ex,
    ));
    checks.push(flight.settle_check(
        "|e_x| < 1 mm from t ≈ 2.7 s",
        "|e_x| < 1 mm",
        1e-3,
        (2.5, 2.9),
        ex,
    ));
    let f_min = flight
        .up_to(now)
        .map(|s| s.thrust)
        .fold(f64::INFINITY, f64::min);
    let seen = format!(
        "min f = {f_min:.2} N by t = {:.2} s (the bound: 16–17.5 N)",
        now.min(RUN_END_SECS)
    );
    checks.push(Check {
        label: "f stays positive, min f ≈ 16.9 N (the nonnegative clip never acts)",
        verdict: if f_min < 16.0 {
            Verdict::Fail(seen)
        } else if now >= RUN_END_SECS {
            Verdict::of(f_min < 17.5, seen)
        } else {
            Verdict::Pending
        },
    });
    checks.push(flight.converged_at_end("at 10 s: |e_x| < 1 nm and Ψ < 1e-12", 1e-9));
    checks
}

/// Lee 2010, case 2: recovery from 178° upside down to hover at the origin, with signed
/// thrust (righted at 1.98 s, max |e_x| 1.003 m measured).
fn lee_case2_checks(flight: &Flight) -> Vec<Check> {
    let now = flight.now;
    let ex = |s: &Sample| s.e1.length();
    let mut checks = Vec::with_capacity(5);
    // R_c(0) = I (b3c = u3 at hover, b1d = u1), so Ψ(0) = 1 − cos θ
    // = 1 + 0.9995/√(0.9995² + 0.0314²) = 1.99950689…
    checks.push(Check {
        label: "Ψ(0) = 1.9995: 178° from R_c(0) = I",
        verdict: flight.at(0.0).map_or(Verdict::Pending, |s| {
            Verdict::of(
                (s.v4 - 1.999_506_89).abs() < 1e-8,
                format!("Ψ(0) = {:.8}", s.v4),
            )
        }),
    });
    checks.push(Check {
        label: "signed f(0) ≈ −42.55 N < 0 holds it in place upside down",
        verdict: flight.at(0.0).map_or(Verdict::Pending, |s| {
            Verdict::of(
                (s.thrust + 42.554).abs() < 1e-3,
                format!("f(0) = {:.3} N", s.thrust),
            )
        }),
    });
    checks.push(flight.settle_check(
        "rights itself: Ψ < 0.01 from t ≈ 1.98 s",
        "Ψ < 0.01",
        0.01,
        (1.9, 2.1),
        |s| s.v4,
    ));
    let ex_max = flight.up_to(now).map(ex).fold(0.0, f64::max);
    let seen = format!(
        "max |e_x| = {ex_max:.3} m by t = {:.2} s (the bound: 0.95–1.05 m)",
        now.min(RUN_END_SECS)
    );
    checks.push(Check {
        label: "the point is barely left: max |e_x| ≈ 1.0 m",
        verdict: if ex_max > 1.05 {
            Verdict::Fail(seen)
        } else if now >= RUN_END_SECS {
            Verdict::of(ex_max >= 0.95, seen)
        } else {
            Verdict::Pending
        },
    });
    checks.push(
        flight.converged_at_end("holds the point: at 10 s |e_x| < 10 nm and Ψ < 1e-12", 1e-8),
    );
    checks
}
