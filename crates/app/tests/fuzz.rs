//! Fuzzing the page's text inputs natively (issue 20, item 4): the share-link fragment
//! (`share::parse`), `set(name, value)`, `load_scenario(toml)` and `atlas(options)` (the pure
//! functions of `rotorpath_app::args` that `web.rs` calls with each `JsValue` as an [`Arg`]).
//! Every input must come back within a time bound ([`CASE_MS`] ms, judged on a second try
//! when the first was slower, so a busy machine's preemption is not taken for a hang), within
//! a memory bound ([`CASE_BYTES`] bytes allocated above what the case started with, counted by
//! this binary's allocator), without a panic, and as `Ok` or an error line naming the problem.
//!
//! A short run in the normal test suite (`PROPTEST_CASES`, default [`DEFAULT_CASES`] a
//! target); `ROTORPATH_FUZZ_SECS=S` runs each target for S seconds instead (the long run:
//! `tools/fuzz-long.sh`, its result in `assets/results/fuzz/page.md`). Each target prints
//! `fuzz <target>: <cases> cases in <s> s, slowest <ms> ms, peak <MB> MB` to stderr.
#![cfg(not(target_arch = "wasm32"))]
#![allow(unsafe_code)] // Only for the counting allocator below, which forwards to `System`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use rotorpath_app::Flight;
use rotorpath_app::args::{self, Arg};
use rotorpath_app::share::{self, LinkView};
use rotorpath_core::Scenario;

/// Cases per target in the normal test suite (overridden by `PROPTEST_CASES`).
const DEFAULT_CASES: u32 = 48;
/// The time bound of one input, ms (the page's handle answers within a frame or two).
const CASE_MS: u128 = 100;
/// The memory bound of one input: bytes allocated above the case's start, at the peak.
const CASE_BYTES: usize = 64 << 20;

// ---------------------------------------------------------------------------------------------
// A counting allocator: live bytes and their peak, per thread.

struct Counting;

thread_local! {
    static LIVE: Cell<usize> = const { Cell::new(0) };
    static PEAK: Cell<usize> = const { Cell::new(0) };
}

fn grew(bytes: usize) {
    let _ = LIVE.try_with(|l| {
        let now = l.get().saturating_add(bytes);
        l.set(now);
        let _ = PEAK.try_with(|p| p.set(p.get().max(now)));
    });
}

fn shrank(bytes: usize) {
    let _ = LIVE.try_with(|l| l.set(l.get().saturating_sub(bytes)));
}

// SAFETY: every call is forwarded unchanged to the system allocator; the counters are
// thread-local `Cell`s with no destructor, so touching them never allocates or re-enters.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        grew(layout.size());
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        shrank(layout.size());
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        shrank(layout.size());
        grew(new_size);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Run `f`, returning its result, its wall time and the most bytes it held above its start.
fn measured<R>(f: impl FnOnce() -> R) -> (R, Duration, usize) {
    let start = LIVE.with(Cell::get);
    PEAK.with(|p| p.set(start));
    let t0 = Instant::now();
    let r = f();
    let elapsed = t0.elapsed();
    let peak = PEAK.with(Cell::get).saturating_sub(start);
    (r, elapsed, peak)
}

// ---------------------------------------------------------------------------------------------
// The driver

/// How a target ran: cases, seconds, the slowest case and the largest peak.
struct Tally {
    cases: u64,
    accepted: u64,
    slowest: Duration,
    peak: usize,
}

/// Run `check` on inputs of `strategy`: `PROPTEST_CASES` (or [`DEFAULT_CASES`]) of them, or
/// for `ROTORPATH_FUZZ_SECS` seconds. `check` returns whether the input was accepted (`false`:
/// refused, rightly), or `Err` with why an answer is wrong; the
/// driver adds the time and memory bounds (a slow case is tried again, and fails only if it
/// is slow twice). A failure is shrunk by proptest and reported with its input.
fn fuzz<S>(target: &str, strategy: S, check: impl Fn(&S::Value) -> Result<bool, String>)
where
    S: Strategy,
    S::Value: std::fmt::Debug,
{
    let secs: Option<f64> = std::env::var("ROTORPATH_FUZZ_SECS")
        .ok()
        .and_then(|s| s.parse().ok());
    let cases: u32 = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(DEFAULT_CASES);
    let chunk = if secs.is_some() { 256 } else { cases };
    let tally = std::cell::RefCell::new(Tally {
        cases: 0,
        accepted: 0,
        slowest: Duration::ZERO,
        peak: 0,
    });
    let started = Instant::now();
    loop {
        // A new runner (a new seed) for each chunk: a runner that has run its cases runs
        // no more.
        let mut runner = TestRunner::new(Config {
            cases: chunk,
            failure_persistence: None,
            // Shrinking a slow case re-runs it (twice) per step: bounded, so a failure is
            // reported within a minute.
            max_shrink_time: 30_000,
            max_shrink_iters: 2_000,
            ..Config::default()
        });
        let result = runner.run(&strategy, |input| {
            let once = || {
                measured(|| {
                    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| check(&input)))
                })
            };
            let (mut r, mut t, mut bytes) = once();
            if t.as_millis() > CASE_MS {
                // A second try: a busy machine preempts; a real hang is slow every time.
                (r, t, bytes) = once();
            }
            let mut tl = tally.borrow_mut();
            tl.cases += 1;
            tl.slowest = tl.slowest.max(t);
            tl.peak = tl.peak.max(bytes);
            drop(tl);
            match r {
                Err(_) => return Err(TestCaseError::fail("panicked")),
                Ok(Err(why)) => return Err(TestCaseError::fail(why)),
                Ok(Ok(accepted)) => tally.borrow_mut().accepted += u64::from(accepted),
            }
            if t.as_millis() > CASE_MS {
                return Err(TestCaseError::fail(format!(
                    "took {} ms twice (bound {CASE_MS} ms)",
                    t.as_millis()
                )));
            }
            if bytes > CASE_BYTES {
                return Err(TestCaseError::fail(format!(
                    "held {bytes} bytes (bound {CASE_BYTES})"
                )));
            }
            Ok(())
        });
        if let Err(e) = result {
            panic!("fuzz {target}: {e}");
        }
        if secs.is_none_or(|s| started.elapsed().as_secs_f64() >= s) {
            break;
        }
    }
    let tl = tally.into_inner();
    eprintln!(
        "fuzz {target}: {} cases ({} accepted) in {:.1} s, slowest {:.1} ms, peak {:.1} MB",
        tl.cases,
        tl.accepted,
        started.elapsed().as_secs_f64(),
        tl.slowest.as_secs_f64() * 1e3,
        tl.peak as f64 / 1e6
    );
}

/// An error for the page: one line, not empty, not longer than the input plus a margin (it
/// may quote the input, shortened).
fn one_line(e: &str, input_len: usize) -> Result<(), String> {
    if e.trim().is_empty() {
        return Err("an empty error".into());
    }
    if e.len() > input_len + 2000 {
        return Err(format!(
            "an error of {} bytes for {input_len} of input",
            e.len()
        ));
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Inputs

/// The scenarios a page is given: the shipped ones (TOML as written, comments and all) and a
/// few of the results' (turbulence, sensor noise, wind, rotor lag).
fn seeds() -> Vec<String> {
    let mut v: Vec<String> = [
        include_str!("../../../assets/scenarios/paper.toml"),
        include_str!("../../../assets/scenarios/circle.toml"),
        include_str!("../../../assets/scenarios/helix.toml"),
        include_str!("../../../assets/scenarios/lemniscate.toml"),
        include_str!("../../../assets/scenarios/lee-case1.toml"),
        include_str!("../../../assets/scenarios/lee-case2.toml"),
        include_str!("../../../assets/results/realworld/noise-1.toml"),
        include_str!("../../../assets/results/realworld/turbulence-moderate.toml"),
        include_str!("../../../assets/results/realworld/lag-50ms-noise-1.toml"),
        include_str!("../../../assets/results/realworld/paper-wind.toml"),
        include_str!("../../../tests/scenarios/turbulence-noise.toml"),
    ]
    .iter()
    .map(|s| (*s).to_owned())
    .collect();
    v.push(Scenario::paper().to_toml_string().expect("paper"));
    v
}

/// Values a careless or hostile user types.
const TOKENS: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "+inf",
    "1e999",
    "-1e999",
    "1e308",
    "-1e308",
    "0",
    "-0.0",
    "1e-320",
    "5e-324",
    "1",
    "-1",
    "0.5",
    "1000000",
    "9999999999999999999999",
    "0x10",
    "1_000",
    "\"\"",
    "\"x\"",
    "[]",
    "[1, 2]",
    "[nan, 0, 0]",
    "[1e999, 0.0, 0.0]",
    "{}",
    "true",
    "false",
    "\"sqrt(-1-s*s)\"",
    "\"1/(s-s)\"",
    "\"1e999*s\"",
    "\"s^s^s^s\"",
    "\"log(0*s)\"",
    "\"((((s))))\"",
    "\"sin(\"",
    "\"expression\"",
    "\"paper\"",
    "\"dopri5\"",
    "\"rk4\"",
    "\"lee\"",
    "\"heading\"",
    "\"smooth\"",
    "\"severe\"",
    "'''",
    "\"\\u0000\"",
    "=",
    "[[x]]",
];

/// One mutation of a scenario's text.
#[derive(Clone, Debug)]
enum Edit {
    /// Line `i` (mod the count) keeps its key and gets `value`.
    Value(usize, String),
    /// Delete line `i`.
    Delete(usize),
    /// Repeat line `i`.
    Repeat(usize),
    /// Insert `text` at byte `at` (mod the length, on a char boundary).
    Insert(usize, String),
    /// Cut the text at byte `at`.
    Cut(usize),
    /// Append a table with a key (an unknown or a real one).
    Table(String, String, String),
}

fn arb_value() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => prop::sample::select(TOKENS).prop_map(str::to_owned),
        2 => any::<f64>().prop_map(|x| format!("{x:?}")),
        1 => (-1e6f64..1e6).prop_map(|x| x.to_string()),
        1 => "[a-z0-9+*/^(). -]{0,24}".prop_map(|s| format!("{s:?}")),
        1 => prop::collection::vec(any::<f64>(), 0..5)
            .prop_map(|v| format!("[{}]", v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(", "))),
    ]
}

fn arb_edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        6 => (any::<usize>(), arb_value()).prop_map(|(i, v)| Edit::Value(i, v)),
        1 => any::<usize>().prop_map(Edit::Delete),
        1 => any::<usize>().prop_map(Edit::Repeat),
        1 => (any::<usize>(), "\\PC{0,12}").prop_map(|(i, s)| Edit::Insert(i, s)),
        1 => any::<usize>().prop_map(Edit::Cut),
        1 => (
            prop::sample::select(&["path", "gains", "timing", "sensors", "environment", "environment.turbulence", "environment.gust", "integrator", "controller", "vehicle", "initial", "bogus"][..]),
            prop::sample::select(&["kind", "x", "y", "z", "rate", "seed", "intensity", "drag", "wind", "ground_altitude", "method", "dt", "mass", "inertia", "thrust_limits", "rotor_time_constant", "position_sigma", "tolerance", "max_steps", "radius", "pitch", "k1", "nope"][..]),
            arb_value(),
        )
            .prop_map(|(t, k, v)| Edit::Table(t.into(), k.into(), v)),
    ]
}

fn boundary(text: &str, at: usize) -> usize {
    let mut i = at % (text.len() + 1);
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut t = text.to_owned();
    for e in edits {
        let lines: Vec<&str> = t.lines().collect();
        let n = lines.len().max(1);
        t = match e {
            Edit::Value(i, v) => {
                let mut ls: Vec<String> = lines.iter().map(|l| (*l).to_owned()).collect();
                if let Some(l) = ls.get_mut(i % n)
                    && let Some((k, _)) = l.split_once('=')
                {
                    *l = format!("{k}= {v}");
                }
                ls.join("\n")
            }
            Edit::Delete(i) => lines
                .iter()
                .enumerate()
                .filter(|(k, _)| *k != i % n)
                .map(|(_, l)| *l)
                .collect::<Vec<_>>()
                .join("\n"),
            Edit::Repeat(i) => {
                let mut ls = lines.clone();
                if let Some(l) = lines.get(i % n) {
                    ls.insert(i % n, l);
                }
                ls.join("\n")
            }
            Edit::Insert(at, s) => {
                let i = boundary(&t, *at);
                format!("{}{s}{}", &t[..i], &t[i..])
            }
            Edit::Cut(at) => t[..boundary(&t, *at)].to_owned(),
            Edit::Table(table, key, v) => format!("{t}\n[{table}]\n{key} = {v}\n"),
        };
    }
    t
}

/// Scenario text: a seed with a few edits, an expression path, or any text at all.
fn arb_toml() -> impl Strategy<Value = String> {
    let seeds = seeds();
    let n = seeds.len();
    let expr = "(s|1|0|-s|pi|2\\.5|1e3|1e999|sin\\(s\\)|sqrt\\(s\\)|log\\(s\\)|1/s|s\\^s|exp\\(s\\*s\\)|\\(s\\+1\\)\\*s){1,3}";
    let paper = Scenario::paper().to_toml_string().expect("paper");
    prop_oneof![
        // Often none or one edit: most inputs should reach the load (and the flight) itself.
        6 => (0..n, prop::collection::vec(arb_edit(), 0..4))
            .prop_map(move |(i, edits)| apply(&seeds[i], &edits[..edits.len().min(1 + i % 3)])),
        2 => (expr, expr, expr).prop_map(move |(x, y, z)| {
            let head = paper.split("[path]").next().unwrap_or_default().to_owned();
            let tail = paper.split_once("[initial]").map_or(String::new(), |(_, t)| t.to_owned());
            format!("{head}[path]\nkind = \"expression\"\nx = {x:?}\ny = {y:?}\nz = {z:?}\n[initial]{tail}")
        }),
        1 => "\\PC{0,400}",
        1 => any::<String>(),
    ]
}

// ---------------------------------------------------------------------------------------------
// Targets

/// Share-link fragments: packed scenarios (good, edited), view pairs, and any text.
fn arb_fragment() -> impl Strategy<Value = String> {
    let pair = prop_oneof![
        (
            "(cam|follow|plots|scale|compare|speed|flyon|zoom|v1|)",
            "[-0-9a-z.,eE+_%]{0,40}"
        )
            .prop_map(|(k, v)| format!("{k}={v}")),
        (prop::collection::vec(any::<f32>(), 0..8)).prop_map(|v| format!(
            "cam={}",
            v.iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(",")
        )),
        "\\PC{0,20}",
    ];
    let packed = || arb_toml().prop_map(|t| share::fragment(&t, &LinkView::default()));
    prop_oneof![
        4 => (packed(), prop::collection::vec(pair, 0..5))
            .prop_map(|(f, pairs)| {
                let mut s = f;
                for p in pairs {
                    s.push('&');
                    s.push_str(&p);
                }
                s
            }),
        // A good link, then its characters edited (a mistyped or cut link).
        2 => (packed(), any::<usize>(), "[A-Za-z0-9_\\-%&=#]{0,3}", any::<bool>()).prop_map(|(f, at, s, cut)| {
            let i = boundary(&f, at);
            if cut { f[..i].to_owned() } else { format!("{}{s}{}", &f[..i], &f[(i + 1).min(f.len())..]) }
        }),
        // Raw DEFLATE of anything, in base64url.
        1 => prop::collection::vec(any::<u8>(), 0..600).prop_map(|b| {
            format!("v1={}", share::base64url_encode(&b))
        }),
        1 => "[#v1=A-Za-z0-9_\\-&]{0,300}",
        1 => any::<String>().prop_map(|s| format!("#{s}")),
        // Long ones, around the size limit.
        1 => (0usize..3, 30_000usize..34_000).prop_map(|(c, n)| {
            let ch = ['A', '-', '&'][c];
            format!("v1={}", std::iter::repeat_n(ch, n).collect::<String>())
        }),
    ]
}

#[test]
fn share_link_fragments() {
    fuzz("share::parse", arb_fragment(), |f| match share::parse(f) {
        Ok(link) => {
            // A link that opens is one the page can fly.
            Flight::new(link.scenario)
                .map(|_| true)
                .map_err(|e| format!("parsed, then {e}"))
        }
        Err(e) => {
            let e = e.to_string();
            if !e.starts_with("link: ") || e.contains('\n') {
                return Err(format!("not one `link: ` line: {e:?}"));
            }
            one_line(&e, f.len()).map(|()| false)
        }
    });
}

/// A JS value as `set`'s arguments arrive: mostly names of the table and numbers.
fn arb_js_scalar() -> impl Strategy<Value = Arg> {
    prop_oneof![
        4 => any::<f64>().prop_map(Arg::Number),
        2 => (-1e4f64..1e4).prop_map(Arg::Number),
        2 => prop::sample::select(TOKENS).prop_map(|s| Arg::Text(s.trim_matches('"').to_owned())),
        1 => "\\PC{0,30}".prop_map(Arg::Text),
        1 => Just(Arg::Undefined),
        1 => Just(Arg::Null),
        1 => any::<bool>().prop_map(Arg::Bool),
        1 => "\\PC{0,10}".prop_map(Arg::Other),
    ]
}

fn arb_js() -> impl Strategy<Value = Arg> {
    arb_js_scalar().prop_recursive(3, 24, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Arg::Array),
            prop::collection::vec(("[a-z]{1,10}", inner), 0..6).prop_map(Arg::Object),
        ]
    })
}

#[test]
fn set_name_value() {
    let names: Vec<String> = rotorpath_app::PARAMS
        .iter()
        .map(|p| p.name.to_owned())
        .chain(
            [
                "plots",
                "follow",
                "inset",
                "rotor_limits",
                "compare",
                "",
                "K1",
                "speed ",
            ]
            .map(String::from),
        )
        .collect();
    let name = prop_oneof![
        6 => prop::sample::select(names).prop_map(Arg::Text),
        1 => "\\PC{0,20}".prop_map(Arg::Text),
        1 => arb_js(),
    ];
    let compare = prop::sample::select(
        &[
            "none",
            "lee",
            "lee-nonnegative",
            "paper",
            "paper-limited",
            "pid",
            "LEE",
            "",
        ][..],
    )
    .prop_map(|s| Arg::Text(s.to_owned()));
    let value = prop_oneof![4 => arb_js_scalar(), 1 => compare, 1 => arb_js()];
    // A flight with the paper's scenario (fresh per case: edits restart it).
    let scenarios = [
        Scenario::paper(),
        Scenario::from_toml_str(include_str!(
            "../../../tests/scenarios/turbulence-noise.toml"
        ))
        .expect("turbulence-noise"),
    ];
    fuzz(
        "set",
        (
            0..scenarios.len(),
            prop::collection::vec((name, value), 1..4),
        ),
        |(i, calls)| {
            let mut flight = Flight::new(scenarios[*i].clone()).map_err(|e| e.to_string())?;
            let mut all = true;
            for (name, value) in calls {
                let r = args::parse_set(name, value)
                    .and_then(|c| args::apply_to_flight(&mut flight, &c));
                all &= r.is_ok();
                if let Err(e) = r {
                    one_line(&e, 200)?;
                    if e.contains('\n') {
                        return Err(format!("a message of several lines: {e:?}"));
                    }
                }
                flight.step_n(5);
                let st = flight.state();
                if !st.sample.t.is_finite() {
                    return Err(format!("t = {} after set", st.sample.t));
                }
            }
            Ok(all)
        },
    );
}

#[test]
fn load_scenario_text() {
    let paper = Scenario::paper();
    fuzz(
        "load_scenario",
        prop_oneof![8 => arb_toml().prop_map(Arg::Text), 1 => arb_js()],
        |toml| {
            let mut flight = Flight::new(paper.clone()).map_err(|e| e.to_string())?;
            match args::load_scenario(&mut flight, toml) {
                Ok(()) => {
                    // What the page does next: fly (five steps of dt; a frame at ×1 flies
                    // about 17, but a steep expression path may cost dopri5 hundreds of steps
                    // for each: that is the flight's cost, not the input's, and is timed by
                    // the e2e test's frames).
                    flight.step_n(5);
                    let _ = flight.state();
                    Ok(true)
                }
                Err(e) => {
                    one_line(&e, toml.as_str().map_or(0, str::len))?;
                    // The flight goes on unchanged.
                    if flight.scenario().name != paper.name {
                        return Err("a refused load changed the flight".into());
                    }
                    Ok(false)
                }
            }
        },
    );
}

/// An axis string: `NAME:LO:HI:N` with parts from real names and numbers, or edited.
fn arb_axis() -> impl Strategy<Value = String> {
    let name = prop_oneof![
        4 => prop::sample::select(&["tilt", "azimuth", "yaw", "distance", "speed", "rate", "k1", "k2", "k3", "k4", "pmax", "kx", "kv", "kr", "komega", "spin", "", "TILT"][..]).prop_map(str::to_owned),
        1 => "\\PC{0,8}",
    ];
    let num = prop_oneof![
        4 => (0u32..181).prop_map(|x| x.to_string()),
        2 => (-400f64..400.0).prop_map(|x| x.to_string()),
        1 => prop::sample::select(TOKENS).prop_map(str::to_owned),
        1 => any::<f64>().prop_map(|x| x.to_string()),
    ];
    let n = prop_oneof![
        4 => (0u64..20).prop_map(|n| n.to_string()),
        1 => prop::sample::select(&["512", "513", "256", "-1", "1e3", "4.0", "99999999999999999999", ""][..]).prop_map(str::to_owned),
    ];
    prop_oneof![
        6 => (name, num.clone(), num, n).prop_map(|(a, b, c, d)| format!("{a}:{b}:{c}:{d}")),
        1 => "[a-z0-9:.-]{0,30}",
        1 => "\\PC{0,30}",
    ]
}

#[test]
fn atlas_options() {
    let controllers = prop_oneof![
        6 => prop::sample::subsequence(vec!["paper", "lee", "paper-limited", "lee-nonnegative"], 1..=4)
            .prop_map(|v| Arg::Array(v.into_iter().map(|s| Arg::Text(s.to_owned())).collect())),
        2 => prop::collection::vec(
            prop::sample::select(&["paper", "lee", "paper-limited", "lee-nonnegative", "pid", ""][..]).prop_map(|s| Arg::Text(s.to_owned())),
            0..5,
        ).prop_map(Arg::Array),
        1 => arb_js(),
    ];
    let scenario = prop_oneof![3 => arb_toml().prop_map(Arg::Text), 1 => arb_js_scalar()];
    let workers =
        prop_oneof![3 => (1u32..65).prop_map(|n| Arg::Number(f64::from(n))), 1 => arb_js_scalar()];
    let options = (
        arb_axis(),
        arb_axis(),
        prop::option::weighted(0.7, controllers),
        prop::option::weighted(0.6, scenario),
        prop::option::weighted(0.3, workers),
        prop::option::weighted(0.1, ("[a-z]{1,8}", arb_js())),
    )
        .prop_map(|(x, y, c, s, w, extra)| {
            let mut pairs = vec![
                ("x".to_owned(), Arg::Text(x)),
                ("y".to_owned(), Arg::Text(y)),
            ];
            if let Some(c) = c {
                pairs.push(("controllers".into(), c));
            }
            if let Some(s) = s {
                pairs.push(("scenario".into(), s));
            }
            if let Some(w) = w {
                pairs.push(("workers".into(), w));
            }
            if let Some((k, v)) = extra {
                pairs.push((k, v));
            }
            Arg::Object(pairs)
        });
    // Well-formed options, so that plans are made too (and the row bound met).
    const AXIS_NAMES: [&str; 15] = [
        "tilt", "azimuth", "yaw", "distance", "speed", "rate", "k1", "k2", "k3", "k4", "pmax",
        "kx", "kv", "kr", "komega",
    ];
    let good_axis = || {
        (
            prop::sample::select(&AXIS_NAMES[..]),
            0.0f64..1.0,
            0.0f64..1.0,
            1usize..600,
        )
            .prop_map(|(name, a, b, n)| format!("{name}:{}:{}:{n}", 2.0 * a, 2.0 + 100.0 * b))
    };
    let good = (
        good_axis(),
        good_axis(),
        prop::sample::subsequence(
            vec!["paper", "lee", "paper-limited", "lee-nonnegative"],
            1..=4,
        ),
        prop::option::of(1u32..65),
    )
        .prop_map(|(x, y, c, w)| {
            let mut pairs = vec![
                ("x".to_owned(), Arg::Text(x)),
                ("y".to_owned(), Arg::Text(y)),
                (
                    "controllers".to_owned(),
                    Arg::Array(c.into_iter().map(|s| Arg::Text(s.to_owned())).collect()),
                ),
            ];
            if let Some(w) = w {
                pairs.push(("workers".into(), Arg::Number(f64::from(w))));
            }
            Arg::Object(pairs)
        });
    let paper = Scenario::paper().to_toml_string().expect("paper");
    fuzz(
        "atlas",
        prop_oneof![4 => good, 4 => options, 1 => arb_js()],
        |options| {
            let r = args::atlas_request(options, || Some(paper.clone()), "not running")
                .and_then(|r| Ok((args::atlas_workers(options)?, r)))
                .and_then(|(_, r)| r.plan().map(|a| (a, r)));
            match r {
                Ok((atlas, request)) => {
                    if atlas.is_empty() || atlas.len() > rotorpath_app::atlas::MAX_PAGE_ROWS {
                        return Err(format!("planned {} rows", atlas.len()));
                    }
                    // What a worker does first: the same plan, then the first cell's scenario.
                    let again = request.plan()?;
                    let _ = again.cell_scenario(atlas.controllers[0], 0, 0);
                    Ok(true)
                }
                Err(e) => {
                    if e.contains('\n') {
                        return Err(format!("a message of several lines: {e:?}"));
                    }
                    if std::env::var_os("ROTORPATH_FUZZ_SHOW").is_some() {
                        eprintln!("atlas refused: {e}");
                    }
                    one_line(&e, 40_000).map(|()| false)
                }
            }
        },
    );
}

/// What the long run found (tools/fuzz-long.sh, assets/results/fuzz/page.md), kept as tests.
///
/// The lemniscate with `l2 = 840954`: load + five steps of dt took 1.4 s. Told apart since:
/// the load is fast; the time is the flight — such a yaw gain makes the flight stiff (time
/// constants of a microsecond), which dopri5 follows with steps of 1e-7 to 5e-6 s (1,341 steps
/// for 5 ms natively, `rotorpath simulate` at opt-level 3; this test binary instantiates the
/// simulation at opt-level 0), and the stiff-run rule ends such a run. The page never flies a
/// frame's worth unbudgeted: it flies `step_toward` in chunks of its frame budget, so each
/// chunk stays short however stiff the flight — which this test checks.
#[test]
fn regression_lemniscate_huge_l2_loads_at_once_and_flies_in_budgeted_chunks() {
    let text = include_str!("../../../assets/scenarios/lemniscate.toml")
        .replace("l2 = 2.0", "l2 = 840954.4710935993");
    assert!(text.contains("l2 = 840954"), "the edit applies");
    let mut flight = Flight::new(Scenario::paper()).expect("paper");
    let ((), t, _) = measured(|| {
        args::load_scenario(&mut flight, &Arg::Text(text.clone())).expect("loads");
    });
    assert!(
        t.as_millis() <= CASE_MS,
        "the load alone took {} ms",
        t.as_millis()
    );
    let mut goal = flight.step_goal(5);
    for chunk in 0.. {
        assert!(chunk < 100_000, "five steps never end");
        let (progress, t, _) = measured(|| flight.step_toward(&mut goal, 0.005));
        assert!(
            t.as_millis() <= CASE_MS,
            "one chunk of a 5 ms budget took {} ms",
            t.as_millis()
        );
        if !matches!(progress, rotorpath_app::flight::StepProgress::Pending(_)) {
            break;
        }
    }
}

/// `window.rotorpath.ensemble(options)` and the links' `ens=`: random options (known keys with
/// plausible and wild values, unknown keys, non-objects) are refused with one line or make an
/// ensemble whose line reads back to the same settings and whose first vehicle can start.
#[test]
fn ensemble_options() {
    use rotorpath_app::ensemble::EnsembleSettings;
    use rotorpath_app::ensemble::settings::KEYS;
    let number = prop_oneof![
        4 => (0.0f64..2.0).prop_map(Arg::Number),
        2 => (0u32..2000).prop_map(|n| Arg::Number(f64::from(n))),
        1 => prop::sample::select(&[-1.0, f64::NAN, f64::INFINITY, 1e300, 0.5][..]).prop_map(Arg::Number),
    ];
    let value = prop_oneof![
        5 => number,
        2 => prop::sample::select(&["sweep", "grid", "perturbed", "lee", "none", "tilt:0:180:4", "distance:1:10:3", "k1:0:3:2", "swarm"][..])
            .prop_map(|s| Arg::Text(s.to_owned())),
        1 => arb_js_scalar(),
    ];
    let key = prop_oneof![
        9 => prop::sample::select(&KEYS[..24]).prop_map(str::to_owned),
        1 => "[a-z_]{1,10}",
    ];
    let options = prop_oneof![
        8 => prop::collection::vec((key, value), 0..8).prop_map(Arg::Object),
        1 => arb_js(),
    ];
    fuzz("ensemble", options, |options| {
        match EnsembleSettings::from_arg(options)
            .and_then(|s| Ok((s.ensemble(Scenario::paper())?, s)))
        {
            Ok((ensemble, settings)) => {
                let back = EnsembleSettings::from_text(&settings.to_text())?;
                if back.to_text() != settings.to_text() {
                    return Err(format!(
                        "{} read back as {}",
                        settings.to_text(),
                        back.to_text()
                    ));
                }
                if ensemble.is_empty() || ensemble.n() > rotorpath_core::ensemble::MAX_VEHICLES {
                    return Err(format!("{} vehicles", ensemble.len()));
                }
                // A vehicle's start may be refused (a drawn start the scenario rejects), with
                // one line; it never panics.
                if let Err(e) = ensemble.member(0) {
                    one_line(&e, 40_000)?;
                }
                Ok(true)
            }
            Err(e) => {
                if std::env::var_os("ROTORPATH_FUZZ_SHOW").is_some() {
                    eprintln!("ensemble refused: {e}");
                }
                one_line(&e, 40_000).map(|()| false)
            }
        }
    });
}
