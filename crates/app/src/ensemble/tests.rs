use super::*;
use rotorpath_core::sweep::{self, Sweep};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

fn small(runs: u64) -> EnsembleSettings {
    EnsembleSettings {
        sweep: sweep::Options {
            runs,
            time_limit_secs: 4.0,
            ..sweep::Options::default()
        },
        ..EnsembleSettings::default()
    }
}

/// Fly `state`'s pending plan with `workers` parts in this thread, a wall-clock second per
/// round: every answer after the first is a batch to fly.
fn fly(state: &mut EnsembleState, workers: usize) {
    let plan = state.take_plan().expect("a plan");
    let mut parts: Vec<worker::Part> = (0..workers)
        .map(|w| {
            worker::Part::new(&plan.scenario_toml, &plan.settings_text, w, workers).expect("a part")
        })
        .collect();
    let mut until = vec![0.0; workers];
    let t0 = Instant::now();
    for round in 0..100_000 {
        let run = state.run.as_mut().expect("a run");
        if run.is_complete() {
            return;
        }
        let now = t0 + std::time::Duration::from_secs(round);
        for (w, part) in parts.iter_mut().enumerate() {
            let tick = part.advance(until[w]);
            match run
                .receive(w, workers, tick, 0.0, now)
                .expect("a fitting tick")
            {
                Next::Advance { until_secs, .. } => until[w] = until_secs,
                Next::Done => {}
                // Ahead of the slowest worker (or of the clock): asked again next round.
                Next::Wait(_) => {}
            }
        }
    }
    panic!("the ensemble never completed");
}

#[test]
fn the_file_is_the_sweeps_once_every_run_is_in_and_none_before() {
    let mut state = EnsembleState::default();
    let settings = small(6);
    state
        .begin(settings.clone(), Scenario::paper())
        .expect("begins");
    assert_eq!(
        state.run.as_ref().and_then(EnsembleRun::csv),
        None,
        "no file before the rows"
    );
    fly(&mut state, 4);
    let run = state.run.as_ref().expect("a run");
    let sweep = Sweep::new(Scenario::paper(), settings.sweep).expect("sweep");
    let outcomes: Vec<_> = (0..6).map(|i| sweep.run(i).expect("run").1).collect();
    assert_eq!(
        run.csv().as_deref(),
        Some(sweep.file(None, &outcomes).as_str())
    );
    let t = run.tally();
    assert_eq!(t.flying, 0);
    assert_eq!(t.converged + t.timed_out + t.failed, 6);
    assert!(!run.vehicles[0].history.is_empty(), "histories filled in");
    assert!(
        run.vehicles[0]
            .history
            .windows(2)
            .all(|w| (w[1][0] - w[0][0] - HISTORY_SECS).abs() < 1e-9),
        "one history point per {HISTORY_SECS} s"
    );
}

#[test]
fn the_pacing_keeps_a_horizon_ahead_of_the_wall_clock_and_slows_down_rather_than_burst() {
    let mut state = EnsembleState::default();
    state.begin(small(2), Scenario::paper()).expect("begins");
    let run = state.run.as_mut().expect("a run");
    let t0 = Instant::now();
    let at = |secs: f64| t0 + std::time::Duration::from_secs_f64(secs);
    let tick = |t: f64| Tick {
        time_secs: t,
        poses: vec![0.0; 2 * POSE_FLOATS],
        ..Tick::default()
    };
    let horizon = |next: Result<Next, String>| match next {
        Ok(Next::Advance {
            until_secs,
            chunk_secs,
            ..
        }) => {
            assert!(
                (chunk_secs - TICK_WALL_SECS).abs() < 1e-12,
                "chunk {chunk_secs}"
            );
            until_secs
        }
        other => panic!("expected a horizon, got {other:?}"),
    };
    // The clock starts at the first tick: the horizon is HORIZON_WALL_SECS ahead.
    let u = horizon(run.receive(0, 1, tick(0.0), 0.0, at(0.0)));
    assert!((u - HORIZON_WALL_SECS).abs() < 1e-9, "{u}");
    // 0.2 s later, the horizon has moved 0.2 s on.
    let u = horizon(run.receive(0, 1, tick(0.2), 0.0, at(0.2)));
    assert!((u - 0.2 - HORIZON_WALL_SECS).abs() < 1e-9, "{u}");
    // At the horizon before the clock: wait.
    assert!(
        matches!(
            run.receive(0, 1, tick(0.3 + HORIZON_WALL_SECS), 0.0, at(0.2)),
            Ok(Next::Wait(_))
        ),
        "a worker at its horizon waits"
    );
    // Far behind (9.9 s late), the clock is let go: the horizon is MAX_LAG_WALL_SECS past
    // where the worker is, not 9.9 s on — and stays so while it catches up.
    let u = horizon(run.receive(0, 1, tick(0.07), 0.0, at(10.0)));
    assert!((u - 0.07 - MAX_LAG_WALL_SECS).abs() < 1e-9, "{u}");
    let u = horizon(Ok(run.next(0, at(10.2))));
    assert!((u - 0.07 - MAX_LAG_WALL_SECS).abs() < 1e-9, "no burst: {u}");
}

#[test]
fn a_tick_that_does_not_fit_is_refused() {
    let mut state = EnsembleState::default();
    state.begin(small(3), Scenario::paper()).expect("begins");
    let run = state.run.as_mut().expect("a run");
    let now = Instant::now();
    let bad = Tick {
        poses: vec![0.0; 5],
        ..Tick::default()
    };
    let err = run.receive(0, 2, bad, 0.0, now).expect_err("5 floats");
    assert_eq!(err, "worker 0: 5 pose floats for 2 vehicles (expected 18)");
    let other = Tick {
        poses: vec![0.0; 2 * POSE_FLOATS],
        ended: vec![Ended {
            k: 1,
            row: Err("x".into()),
            stop: "error".into(),
            convergence_secs: None,
        }],
        ..Tick::default()
    };
    assert_eq!(
        run.receive(0, 2, other, 0.0, now)
            .expect_err("vehicle 1 is worker 1's"),
        "worker 0: an end of vehicle 1 is another worker's"
    );
    assert!(
        state.receive(99, 0, 1, Tick::default(), 0.0).is_err(),
        "a stale run is refused"
    );
}

#[test]
fn a_vehicle_that_cannot_fly_shows_its_reason_and_writes_no_file() {
    let mut state = EnsembleState::default();
    state.begin(small(2), Scenario::paper()).expect("begins");
    let run = state.run.as_mut().expect("a run");
    let ended = |k, row: Result<String, String>| Ended {
        k,
        stop: if row.is_ok() { "converged" } else { "error" }.into(),
        row,
        convergence_secs: Some(1.0),
    };
    let tick = Tick {
        poses: vec![f32::NAN; 2 * POSE_FLOATS],
        ended: vec![
            ended(0, Ok("0,1".into())),
            ended(1, Err("vehicle 1: no".into())),
        ],
        ..Tick::default()
    };
    run.receive(0, 1, tick, 0.0, Instant::now()).expect("fits");
    assert!(run.is_complete());
    assert_eq!(run.vehicles[1].standing(), Standing::Failed);
    assert_eq!(run.csv(), None, "no file with a row missing");
}

#[test]
fn a_slider_change_restarts_from_the_same_starts_and_a_clicked_vehicle_does_not() {
    let mut state = EnsembleState::default();
    let paper = Scenario::paper();
    state.begin(small(4), paper.clone()).expect("begins");
    state.take_plan();
    let id = state.run.as_ref().map(|r| r.id);
    assert_eq!(
        state.follow(&paper),
        None,
        "the first frame sees the flight"
    );
    assert_eq!(state.follow(&paper), None, "nothing changed");
    let mut longer = paper.clone();
    longer.duration_secs += 10.0;
    assert_eq!(state.follow(&longer), None, "flying on is not a change");

    // A clicked vehicle flies as the main flight: not followed.
    let member = state
        .run
        .as_ref()
        .expect("run")
        .start_scenario(2)
        .expect("start");
    state.flew_member(2, member.clone());
    assert_eq!(state.flown_vehicle(&member), Some(2));
    assert_eq!(state.follow(&member), None);
    assert_eq!(state.run.as_ref().map(|r| r.id), id, "not restarted");

    // A gain moved on that flight: restarted around the same base, with the gain.
    let mut tuned = member;
    tuned.gains.k1 = 2.5;
    let message = state.follow(&tuned).expect("restarted");
    assert!(message.contains("restarted"), "{message}");
    let run = state.run.as_ref().expect("run");
    assert_ne!(Some(run.id), id);
    assert_eq!(run.ensemble.base().gains.k1, 2.5);
    assert_eq!(
        run.ensemble.base().initial,
        paper.initial,
        "the same starts"
    );
    assert!(state.take_plan().is_some(), "the workers get the new plan");
}

#[test]
fn another_scenario_loaded_restarts_around_it() {
    let mut state = EnsembleState::default();
    state.begin(small(2), Scenario::paper()).expect("begins");
    assert_eq!(
        state.follow(&Scenario::paper()),
        None,
        "the first frame sees the flight"
    );
    let mut other = Scenario::paper();
    other.initial.position = [5.0, 0.0, -3.0];
    state.follow(&other).expect("restarted");
    assert_eq!(
        state
            .run
            .as_ref()
            .expect("run")
            .ensemble
            .base()
            .initial
            .position,
        [5.0, 0.0, -3.0]
    );
}

#[test]
fn an_ensemble_of_another_scenario_than_the_flights_is_not_replaced_by_it() {
    let mut state = EnsembleState::default();
    let mut own = Scenario::paper();
    own.initial.position = [1.0, 2.0, -3.0];
    state.begin(small(2), own.clone()).expect("begins");
    let flight = Scenario::paper();
    assert_eq!(
        state.follow(&flight),
        None,
        "the flight as it was at the start"
    );
    assert_eq!(state.follow(&flight), None);
    assert_eq!(
        state.run.as_ref().expect("run").ensemble.base().initial,
        own.initial,
        "still the script's scenario"
    );
}

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn the_native_threads_fly_the_sweep() {
    let mut state = EnsembleState::default();
    let settings = EnsembleSettings {
        playback: 16.0,
        workers: Some(2),
        ..small(4)
    };
    state
        .begin(settings.clone(), Scenario::paper())
        .expect("begins");
    let plan = state.take_plan().expect("plan");
    let mut runner = native::NativeRunner::start(&plan);
    let t = Instant::now();
    while runner.pump(&mut state) {
        std::thread::sleep(std::time::Duration::from_millis(2));
        assert!(
            t.elapsed().as_secs() < 60,
            "the native ensemble never completed"
        );
    }
    let run = state.run.as_ref().expect("run");
    assert!(run.is_complete(), "error: {:?}", run.error);
    let sweep = Sweep::new(Scenario::paper(), settings.sweep).expect("sweep");
    let outcomes: Vec<_> = (0..4).map(|i| sweep.run(i).expect("run").1).collect();
    assert_eq!(
        run.csv().as_deref(),
        Some(sweep.file(None, &outcomes).as_str())
    );
}
