//! `kind = "expression"` paths: every operator's and function's jet derivatives against finite
//! differences, the paper's path as an expression against `kind = "paper"` (path values and a
//! whole flight), and bad input as one-line errors naming the key and the position.
// Reference values from the platform's own functions, independent of the core's libm.
#![allow(clippy::disallowed_methods)]

use crate::common;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use rotorpath_core::expr::{Expr, MAX_DEPTH};
use rotorpath_core::jet::{JVec3, Jet};
use rotorpath_core::{Path, PathSpec, Sample, Scenario, Simulation, TimingLaw};

const PAPER: &str = include_str!("../../scenarios/paper.toml");

/// The paper file with its `[path]` table's `kind` line replaced by `path_keys`.
fn with_path(path_keys: &str) -> String {
    let replaced = PAPER.replacen(
        PAPER
            .lines()
            .find(|l| l.starts_with("kind ="))
            .expect("paper.toml has a kind line"),
        path_keys,
        1,
    );
    assert_ne!(replaced, PAPER);
    replaced
}

const PAPER_AS_EXPRESSION: &str =
    "kind = \"expression\"\nx = \"20*cos(0.1*s)\"\ny = \"10*sin(0.2*s)\"\nz = \"0.1*s\"";

/// Value, first and second derivative of `src` at `s0` from a jet of order 3, against the plain
/// closure `f` and its central differences.
fn check(src: &str, s0: f64, f: impl Fn(f64) -> f64) {
    let e = Expr::parse(src).unwrap_or_else(|err| panic!("{src}: {err}"));
    let j = e.eval_jet(Jet::<3>::from_derivatives(&[s0, 1.0]));
    let h = 1e-4;
    let d1 = (f(s0 + h) - f(s0 - h)) / (2.0 * h);
    let d2 = (f(s0 + h) - 2.0 * f(s0) + f(s0 - h)) / (h * h);
    let v = f(s0);
    assert!(
        (j.value() - v).abs() <= 1e-13 * (1.0 + v.abs()),
        "{src}: value {} vs {v}",
        j.value()
    );
    assert!(
        (e.eval(s0) - v).abs() <= 1e-13 * (1.0 + v.abs()),
        "{src}: eval {} vs {v}",
        e.eval(s0)
    );
    assert!(
        (j.derivative(1) - d1).abs() < 1e-6 * (1.0 + d1.abs()),
        "{src}: first derivative {} vs finite difference {d1}",
        j.derivative(1)
    );
    assert!(
        (j.derivative(2) - d2).abs() < 1e-4 * (1.0 + d2.abs()),
        "{src}: second derivative {} vs finite difference {d2}",
        j.derivative(2)
    );
}

#[test]
fn every_operator_and_function_matches_finite_differences() {
    let s0 = 0.7;
    check("s + s*s", s0, |s| s + s * s);
    check("3 + s", s0, |s| 3.0 + s);
    check("s - s*s - 2", s0, |s| s - s * s - 2.0);
    check("2 - s*s", s0, |s| 2.0 - s * s);
    check("s*s*s*4", s0, |s| s * s * s * 4.0);
    check("(s + 2) / (s*s + 1)", s0, |s| (s + 2.0) / (s * s + 1.0));
    check("s*s / 4", s0, |s| s * s / 4.0);
    check("3 / (s + 1)", s0, |s| 3.0 / (s + 1.0));
    check("-(s*s)", s0, |s| -(s * s));
    check("-s^2", s0, |s| -(s * s));
    check("s^3", -s0, |s| s * s * s);
    check("(s - 2)^-2", s0, |s| 1.0 / ((s - 2.0) * (s - 2.0)));
    check("s^2.5", s0, |s| s.powf(2.5));
    check("2^s", s0, |s| 2f64.powf(s));
    check("(s + 1)^(s*s)", s0, |s| (s + 1.0).powf(s * s));
    check("sin(3*s)", s0, |s| (3.0 * s).sin());
    check("cos(s*s)", s0, |s| (s * s).cos());
    check("tan(s)", s0, |s| s.tan());
    check("exp(-s*s)", s0, |s| (-s * s).exp());
    check("log(s*s + 0.3)", s0, |s| (s * s + 0.3).ln());
    check("sqrt(s*s + 0.3)", s0, |s| (s * s + 0.3).sqrt());
    check("abs(s*s*s)", -s0, |s| (s * s * s).abs());
    check("pi*s + 1e-3*s^2", s0, |s| {
        core::f64::consts::PI * s + 1e-3 * s * s
    });
    check("sin(s)^2 + cos(s)^2 - exp(log(s))", s0, |s| {
        s.sin().powi(2) + s.cos().powi(2) - s
    });
}

#[test]
fn high_orders_match_a_known_series() {
    // exp(2s) at s0: the k-th derivative is 2^k exp(2 s0), up to the largest order a path asks.
    let e = Expr::parse("exp(2*s)").expect("valid");
    let s0 = 0.3;
    let mut c = [0.0; 8];
    c[0] = s0;
    c[1] = 1.0;
    let j = e.eval_jet(Jet { c });
    for k in 0..8 {
        let want = 2f64.powi(k as i32) * (2.0 * s0).exp();
        assert!(
            (j.derivative(k) - want).abs() < 1e-12 * want,
            "order {k}: {} vs {want}",
            j.derivative(k)
        );
    }
}

fn close(a: JVec3<3>, b: JVec3<3>, what: &str, gamma: f64) {
    for k in 0..3 {
        let (x, y) = (a.derivative(k), b.derivative(k));
        assert!(
            (x - y).length() <= 1e-14 * (1.0 + y.length()),
            "{what}, derivative {k} at γ = {gamma}: {x:?} vs paper {y:?}"
        );
    }
}

#[test]
fn the_paper_path_as_an_expression_is_the_paper_path() {
    let expr = PathSpec::expression("20*cos(0.1*s)", "10*sin(0.2*s)", "0.1*s").expect("valid");
    assert_eq!(expr.timing_law(), TimingLaw::BinormalVertical);
    for i in 0..40 {
        let g0 = -3.0 + 1.7 * i as f64;
        // γ(t) with γ̇ = 0.5, γ̈ = −0.2: every derivative of p_d(γ(t)) is in play.
        let gamma = Jet::<3>::from_derivatives(&[g0, 0.5, -0.2]);
        let a = expr.eval(gamma);
        let b = PathSpec::Paper.eval(gamma);
        close(a.pd, b.pd, "p_d", g0);
        close(a.pd1, b.pd1, "p_d'", g0);
        close(a.pd2, b.pd2, "p_d''", g0);
        let one = expr.eval(Jet::<1>::constant(g0));
        assert!((one.pd2.value() - b.pd2.value()).length() < 1e-14);
        assert!((expr.position(g0) - PathSpec::Paper.position(g0)).length() < 1e-13);
    }
}

fn run(text: &str) -> Vec<Sample> {
    let scenario = Scenario::from_toml_str(text).unwrap_or_else(|e| panic!("{e}"));
    let mut sim = Simulation::new(&scenario).expect("valid");
    let mut samples = Vec::new();
    sim.run(|s| samples.push(*s));
    samples
}

#[test]
fn the_paper_scenario_flies_the_same_with_the_path_as_an_expression() {
    let paper = run(PAPER);
    let expr = run(&with_path(PAPER_AS_EXPRESSION));
    assert_eq!(paper.len(), expr.len(), "runs of different lengths");
    assert!(paper.len() > 1000, "{} samples", paper.len());
    let mut worst = 0.0f64;
    for (a, b) in expr.iter().zip(&paper) {
        let vectors = [
            (a.position_world, b.position_world),
            (a.velocity_world, b.velocity_world),
            (a.omega_body, b.omega_body),
            (a.r3d, b.r3d),
            (a.e1, b.e1),
            (a.e2, b.e2),
            (a.e4, b.e4),
            (a.tau, b.tau),
            (a.reference, b.reference),
        ];
        for (x, y) in vectors {
            worst = worst.max(common::rel(x, y, 1.0));
        }
        for (x, y) in [
            (a.gamma, b.gamma),
            (a.gamma_dot, b.gamma_dot),
            (a.gamma_ddot, b.gamma_ddot),
            (a.thrust, b.thrust),
            (a.v4, b.v4),
        ] {
            worst = worst.max((x - y).abs() / y.abs().max(1.0));
        }
        assert!(
            worst <= 1e-12,
            "t = {}: relative difference {worst:e} from kind = \"paper\"",
            b.t
        );
    }
}

#[test]
fn expression_paths_round_trip_through_toml() {
    let s = Scenario::from_toml_str(&with_path(PAPER_AS_EXPRESSION)).expect("valid");
    assert_eq!(s.path.kind(), "expression");
    let back =
        Scenario::from_toml_str(&s.to_toml_string().expect("serialises")).expect("reads back");
    assert_eq!(back, s);
}

#[test]
fn a_steep_unit_speed_line_uses_law_29_like_kind_line() {
    let steep = PathSpec::expression("0.6*s", "0", "-0.8*s + 3").expect("valid");
    assert_eq!(steep.timing_law(), TimingLaw::TangentVertical);
    assert_eq!(steep.frame_period(), None);
    let slow = PathSpec::expression("0.3*s", "0", "-0.4*s").expect("valid");
    assert_eq!(slow.timing_law(), TimingLaw::BinormalVertical);
    let curve = PathSpec::expression("0.6*s", "s^2", "-0.8*s").expect("valid");
    assert_eq!(curve.timing_law(), TimingLaw::BinormalVertical);
    assert!(curve.frame_period().is_some());
}

fn error_of(text: &str) -> String {
    match Scenario::from_toml_str(text) {
        Ok(_) => panic!("accepted a bad scenario:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// `[path]` with `x` set to `x_src` (TOML literal string), the paper's y and z.
fn with_x(x_src: &str) -> String {
    with_path(&format!(
        "kind = \"expression\"\nx = '{x_src}'\ny = \"10*sin(0.2*s)\"\nz = \"0.1*s\""
    ))
}

fn expect(text: &str, parts: &[&str]) {
    let msg = error_of(text);
    assert!(!msg.contains('\n'), "error is not one line: {msg:?}");
    for p in parts {
        assert!(msg.contains(p), "error {msg:?} does not say {p:?}");
    }
}

#[test]
fn malformed_expressions_name_the_key_and_the_position() {
    expect(
        &with_x("20*cos(*s)"),
        &[
            "path.x: expected an operand, found `*` at position 8 in \"20*cos(*s)\"",
            "line ",
        ],
    );
    expect(
        &with_x("20*cos(0.1*s"),
        &[
            "path.x",
            "expected `)` closing the `(` at position 7",
            "position 13",
        ],
    );
    expect(
        &with_x("20*cosh(s)"),
        &["path.x", "unknown function `cosh`", "position 4"],
    );
    expect(
        &with_x("20*cos(0.1*t)"),
        &["path.x", "unknown name `t`", "position 12"],
    );
    expect(
        &with_x("sin s"),
        &["path.x", "expected `(` after `sin`", "position 5"],
    );
    expect(
        &with_x("2 s"),
        &[
            "path.x",
            "expected an operator or the end, found `s`",
            "position 3",
        ],
    );
    expect(&with_x("s)"), &["path.x", "unmatched `)`", "position 2"]);
    expect(&with_x(""), &["path.x", "found the end at position 1"]);
    expect(&with_x("   "), &["path.x", "found the end at position 4"]);
    expect(
        &with_x("1e+ * s"),
        &["path.x", "malformed number `1e+`", "position 1"],
    );
    expect(&with_x("s # 2"), &["path.x", "found `#` at position 3"]);
    expect(
        &with_path("kind = \"expression\"\nx = \"s\"\ny = \"0\"\nz = \"s\"\nwhat = \"s\""),
        &["path.what"],
    );
    expect(
        &with_path("kind = \"expression\"\nx = \"s\"\ny = \"0\""),
        &["path.z", "missing"],
    );
    expect(
        &with_path("kind = \"circle\"\ncenter = [0.0, 0.0, 0.0]\nradius = 2.0\nx = \"s\""),
        &["path.x", "not a key"],
    );
    expect(
        &with_path("kind = \"expression\"\nx = \"s\"\ny = 3.0\nz = \"s\""),
        &["path.y", "invalid type"],
    );
    // y's error names y even when x is fine.
    expect(
        &with_path("kind = \"expression\"\nx = \"s\"\ny = \"s +\"\nz = \"s\""),
        &["path.y: expected an operand, found the end at position 4"],
    );
}

#[test]
fn huge_nesting_is_an_error_not_a_stack_overflow() {
    let deep = format!("{}s{}", "(".repeat(100_000), ")".repeat(100_000));
    let msg = error_of(&with_x(&deep));
    assert!(msg.contains("path.x"), "{msg}");
    assert!(
        msg.contains(&format!(
            "nested more than {MAX_DEPTH} levels deep at position {}",
            MAX_DEPTH + 1
        )),
        "{msg}"
    );
    assert!(
        msg.len() < 300,
        "the error quotes too much: {} bytes",
        msg.len()
    );
    let functions = format!("{}s{}", "sin(".repeat(10_000), ")".repeat(10_000));
    assert!(error_of(&with_x(&functions)).contains("levels deep"));
    let signs = format!("{}s", "-".repeat(10_000));
    assert!(error_of(&with_x(&signs)).contains("levels deep"));
    let pending = format!("{}s{}", "s*(".repeat(40), ")".repeat(40));
    assert!(error_of(&with_x(&pending)).contains("operands pending"));
    // Long flat sums and products are fine (they loop, they do not nest).
    let long = vec!["s"; 10_000].join(" + ");
    let e = Expr::parse(&long).expect("a long sum is fine");
    assert_eq!(e.eval(2.0), 20_000.0);
    let at_limit = format!(
        "{}s{}",
        "(".repeat(MAX_DEPTH - 1),
        ")".repeat(MAX_DEPTH - 1)
    );
    assert_eq!(Expr::parse(&at_limit).expect("at the limit").eval(3.0), 3.0);
}

#[test]
fn a_path_the_paper_controller_cannot_follow_is_rejected_with_its_reason() {
    // A fixed point: valid as a path, not for the paper's controller.
    let hover = PathSpec::expression("1", "2*pi", "-10").expect("a fixed point is a valid path");
    let reason = hover
        .check_for_path_following(1.0)
        .expect_err("p_d' = 0 everywhere");
    assert!(reason.contains("do not depend on s"), "{reason}");
    expect(
        &with_path("kind = \"expression\"\nx = \"1\"\ny = \"2\"\nz = \"-10\""),
        &["path: x, y and z do not depend on s", "lee"],
    );
    // Depends on s in form only.
    expect(
        &with_path("kind = \"expression\"\nx = \"s - s\"\ny = \"0*s\"\nz = \"-10\""),
        &["path: p_d'(γ(0) = 1) = 0"],
    );
    // Stationary at the start (γ(0) = 1 in the paper file).
    expect(
        &with_path("kind = \"expression\"\nx = \"(s - 1)^2\"\ny = \"0\"\nz = \"-10\""),
        &["path: p_d'(γ(0) = 1) = 0"],
    );
    // Undefined at the start.
    expect(
        &with_path("kind = \"expression\"\nx = \"log(s - 2)\"\ny = \"s\"\nz = \"-10\""),
        &["path: p_d(γ(0) = 1)", "not finite"],
    );
    assert_eq!(PathSpec::Paper.check_for_path_following(1.0), Ok(()));
}
