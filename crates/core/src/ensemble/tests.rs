use super::*;

fn options(runs: u64) -> sweep::Options {
    sweep::Options {
        runs,
        time_limit_secs: 20.0,
        ..sweep::Options::default()
    }
}

/// Fly every vehicle a frame at a time (`frame_secs` of simulated time per call), as the page
/// does; the outcomes in vehicle order.
fn fly_in_frames(e: &Ensemble, frame_secs: f64) -> Vec<Outcome> {
    let mut members: Vec<Member> = (0..e.len())
        .map(|k| e.member(k).expect("a valid ensemble test input"))
        .collect();
    let mut t = 0.0;
    while members.iter().any(|m| m.ending().is_none()) {
        t += frame_secs;
        for m in &mut members {
            e.advance(m, t).expect("a valid ensemble test input");
        }
        assert!(t < 1000.0, "the runs never ended");
    }
    members.iter().map(Member::outcome).collect()
}

#[test]
fn sweep_mode_flown_a_frame_at_a_time_is_the_sweep_to_the_bit() {
    // The second case refines most runs (RK4 at 30 ms cannot hold 40 rad/s).
    for o in [
        options(12),
        sweep::Options {
            rate_radps: 40.0,
            dt_secs: 0.03,
            ..options(8)
        },
    ] {
        let mut base = Scenario::paper();
        if o.dt_secs == 0.03 {
            base.integrator.method = crate::Method::Rk4;
        }
        let e = Ensemble::new(base.clone(), o.clone(), Mode::Sweep, None)
            .expect("a valid ensemble test input");
        let flown = fly_in_frames(&e, 0.37);
        let s = Sweep::new(base, o).expect("a valid ensemble test input");
        let want: Vec<Outcome> = (0..s.options().runs)
            .map(|i| s.run(i).expect("a valid ensemble test input").1)
            .collect();
        for (i, (a, b)) in flown.iter().zip(&want).enumerate() {
            assert_eq!(
                sweep::row(a),
                sweep::row(b),
                "vehicle {i} flown in frames differs from the sweep's run {i}"
            );
        }
        assert_eq!(
            e.file(&flown),
            s.file(None, &want),
            "the ensemble's file is the sweep's"
        );
    }
}

#[test]
fn a_comparison_flies_the_same_starts_under_its_controller() {
    let e = Ensemble::new(
        Scenario::paper(),
        options(3),
        Mode::Sweep,
        Some(Contender::Lee),
    )
    .expect("a valid ensemble test input");
    assert_eq!(e.len(), 6);
    for i in 0..3 {
        let own = e
            .start(i, 0.005)
            .expect("a valid ensemble test input")
            .scenario;
        let other = e
            .start(3 + i, 0.005)
            .expect("a valid ensemble test input")
            .scenario;
        assert_eq!(
            own.initial,
            other.initial,
            "vehicle {} starts where {i} does",
            3 + i
        );
        assert_eq!(own.controller.kind, ControllerKind::Paper);
        assert_eq!(
            other.controller.kind,
            ControllerKind::Lee,
            "vehicle {} flies Lee's",
            3 + i
        );
        assert_eq!(e.controller(3 + i), Contender::Lee);
    }
    let outcomes = fly_in_frames(&e, 1.0);
    let file = e.file(&outcomes);
    assert!(file.starts_with(MAGIC), "{file}");
    assert!(file.contains("\n# controllers: paper,lee\n"), "{file}");
    assert!(
        file.contains(&format!("\ncontroller,{}\n", sweep::HEADER)),
        "{file}"
    );
    assert!(
        file.contains("\nlee,0,"),
        "vehicle 3 is start 0 under Lee: {file}"
    );
}

#[test]
fn grid_vehicles_are_the_atlas_cells() {
    let x: Axis = "tilt:0:180:4".parse().expect("a valid ensemble test input");
    let y: Axis = "distance:1:10:3"
        .parse()
        .expect("a valid ensemble test input");
    let o = options(12);
    let e = Ensemble::new(Scenario::paper(), o.clone(), Mode::Grid { x, y }, None)
        .expect("a valid ensemble test input");
    let atlas = Atlas::build(
        Scenario::paper(),
        x,
        y,
        vec![Contender::Paper],
        Settings {
            convergence: Convergence {
                tolerance_m: o.tolerance_m,
                hold_secs: o.hold_secs,
                time_limit_secs: o.time_limit_secs,
            },
            dt_secs: o.dt_secs,
            refine: o.refine,
        },
    )
    .expect("a valid ensemble test input");
    for k in 0..12 {
        let (_, ix, iy) = atlas.row_index(k);
        let mut want = atlas.cell_scenario(Contender::Paper, ix, iy);
        let got = e
            .start(k, o.dt_secs)
            .expect("a valid ensemble test input")
            .scenario;
        want.name.clone_from(&got.name);
        assert_eq!(got, want, "vehicle {k} is cell ({ix}, {iy})");
    }
}

#[test]
fn perturbed_vehicles_start_alike_and_differ_in_mass() {
    let e = Ensemble::new(
        Scenario::paper(),
        options(4),
        Mode::Perturbed(Perturbation::default()),
        None,
    )
    .expect("a valid ensemble test input");
    let a = e
        .start(0, 0.005)
        .expect("a valid ensemble test input")
        .scenario;
    let b = e
        .start(1, 0.005)
        .expect("a valid ensemble test input")
        .scenario;
    assert_eq!(
        a.initial,
        Scenario::paper().initial,
        "the scenario's own start"
    );
    assert_eq!(a.initial, b.initial);
    assert_ne!(a.vehicle.mass, b.vehicle.mass, "each its own vehicle");
    assert_eq!(a.duration_secs, 20.0, "the time limit is the duration");
}

#[test]
fn bad_options_are_refused_with_one_line() {
    let paper = Scenario::paper();
    let grid = Mode::Grid {
        x: "tilt:0:180:4".parse().expect("a valid ensemble test input"),
        y: "distance:1:10:3"
            .parse()
            .expect("a valid ensemble test input"),
    };
    for (o, mode, compare, want) in [
        (
            options(1025),
            Mode::Sweep,
            None,
            "n: at most 1024 vehicles (got 1025)",
        ),
        (options(0), Mode::Sweep, None, "runs: must be at least 1"),
        (
            options(10),
            grid,
            None,
            "n: a 4 × 3 grid has 12 vehicles (got 10)",
        ),
        (
            options(10),
            Mode::Sweep,
            Some(Contender::Paper),
            "compare: the scenario already flies paper; pick another controller",
        ),
        (
            options(10),
            Mode::Perturbed(Perturbation {
                mass_fraction: 2.0,
                ..Perturbation::default()
            }),
            None,
            "mass: the spread must be a fraction in [0, 0.9] (got 2)",
        ),
        (
            sweep::Options {
                radius_m: f64::INFINITY,
                ..options(10)
            },
            Mode::Sweep,
            None,
            "radius: must be a finite number ≥ 0 (got inf)",
        ),
    ] {
        let err = Ensemble::new(paper.clone(), o, mode, compare).expect_err(want);
        assert_eq!(err, want);
        assert!(!err.contains('\n'), "one line: {err}");
    }
}

#[test]
fn a_pose_is_where_the_simulation_is() {
    let e = Ensemble::new(Scenario::paper(), options(2), Mode::Sweep, None)
        .expect("a valid ensemble test input");
    let mut m = e.member(1).expect("a valid ensemble test input");
    let p0 = m.pose();
    assert_eq!(p0.time_secs, 0.0);
    assert_eq!(
        p0.position_world,
        glam::DVec3::from_array(m.start().scenario.initial.position)
    );
    assert!(
        !e.advance(&mut m, 0.5).expect("a valid ensemble test input"),
        "still flying at 0.5 s"
    );
    let p = m.pose();
    assert!(p.time_secs >= 0.5 && p.time_secs < 0.51, "{}", p.time_secs);
    assert!(p.e1_m.is_finite() && p.ending.is_none());
    assert!((p.world_from_body.length() - 1.0).abs() < 1e-12);
}
