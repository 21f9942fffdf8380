//! One worker's share of an ensemble: the vehicles `k ≡ w (mod W)` of worker `w` of `W`, flown
//! on to the time the app asks for, a batch at a time. The page's Web Workers
//! (`web/ensemble-worker.js`, through `web/ensemble.rs`) and the native window's threads
//! (`native.rs`) run this same code on the same core.

use rotorpath_core::Scenario;
use rotorpath_core::ensemble::{Ensemble, Member};
use rotorpath_core::sweep;

use super::settings::EnsembleSettings;

/// Floats per vehicle in [`Tick::poses`]: position NED (3), `world_from_body` as a quaternion
/// `x, y, z, w` (4), `‖e1‖` (1), simulated time (1).
pub const POSE_FLOATS: usize = 9;

/// A vehicle whose run has ended, as the app receives it.
#[derive(Clone, Debug, PartialEq)]
pub struct Ended {
    /// The vehicle.
    pub k: usize,
    /// Its row of the file ([`sweep::row`]), or why it could not be flown.
    pub row: Result<String, String>,
    /// The `stop` column (`converged`, `time_limit`, a stop reason), or `error`.
    pub stop: String,
    /// When it converged, s.
    pub convergence_secs: Option<f64>,
}

/// What a worker sends after each batch.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tick {
    /// The simulated time every vehicle of this worker that still flies has reached, s.
    pub time_secs: f64,
    /// [`POSE_FLOATS`] per vehicle of this worker, in its order (`w`, `w + W`, …).
    pub poses: Vec<f32>,
    /// The vehicles whose runs ended in this batch.
    pub ended: Vec<Ended>,
    /// Simulated time flown in this batch, summed over the vehicles, s (the cost's measure).
    pub flown_secs: f64,
}

/// A worker's vehicles.
#[derive(Debug)]
pub struct Part {
    ensemble: Ensemble,
    /// Vehicle `w + j W` at `j`; `Err` for one that could not be built (reported once).
    members: Vec<Result<Member, String>>,
    reported: Vec<bool>,
    ks: Vec<usize>,
}

impl Part {
    /// Worker `w` of `workers`' share of the ensemble `settings_text` ([`EnsembleSettings::to_text`])
    /// of the scenario `scenario_toml`: the same [`Ensemble`] the app built.
    ///
    /// # Errors
    /// The settings or the scenario refused (one line), or `w ≥ workers`.
    pub fn new(
        scenario_toml: &str,
        settings_text: &str,
        w: usize,
        workers: usize,
    ) -> Result<Part, String> {
        if w >= workers {
            return Err(format!("worker {w} of {workers}: no such worker"));
        }
        let settings = EnsembleSettings::from_text(settings_text)?;
        let scenario =
            Scenario::from_toml_str(scenario_toml).map_err(|e| format!("scenario: {e}"))?;
        let ensemble = settings.ensemble(scenario)?;
        let ks: Vec<usize> = (w..ensemble.len()).step_by(workers).collect();
        let members = ks.iter().map(|&k| ensemble.member(k)).collect();
        Ok(Part {
            reported: vec![false; ks.len()],
            ensemble,
            members,
            ks,
        })
    }

    /// The vehicles of this worker, in order.
    #[must_use]
    pub fn vehicles(&self) -> &[usize] {
        &self.ks
    }

    /// Fly every vehicle on to `until_secs` (or the end of its run) and report.
    pub fn advance(&mut self, until_secs: f64) -> Tick {
        let mut tick = Tick {
            time_secs: until_secs,
            poses: Vec::with_capacity(self.ks.len() * POSE_FLOATS),
            ended: Vec::new(),
            flown_secs: 0.0,
        };
        for (j, member) in self.members.iter_mut().enumerate() {
            let k = self.ks[j];
            let result = match member {
                Ok(m) => {
                    let before = m.pose().time_secs;
                    let r = self.ensemble.advance(m, until_secs).map(|_| ());
                    tick.flown_secs += m.pose().time_secs - before;
                    r
                }
                Err(e) => Err(e.clone()),
            };
            if let Err(e) = result {
                // A vehicle that cannot fly on (its start could not be drawn again) ends
                // here with its reason; the others fly on.
                tick.poses.extend([f32::NAN; POSE_FLOATS]);
                if !self.reported[j] {
                    self.reported[j] = true;
                    tick.ended.push(Ended {
                        k,
                        row: Err(e.clone()),
                        stop: "error".into(),
                        convergence_secs: None,
                    });
                }
                *member = Err(e);
                continue;
            }
            let Ok(m) = member else { continue };
            let p = m.pose();
            let q = p.world_from_body;
            tick.poses.extend(
                [
                    p.position_world.x,
                    p.position_world.y,
                    p.position_world.z,
                    q.x,
                    q.y,
                    q.z,
                    q.w,
                    p.e1_m,
                    p.time_secs,
                ]
                .map(|x| x as f32),
            );
            if p.ending.is_some() && !self.reported[j] {
                self.reported[j] = true;
                let o = m.outcome();
                tick.ended.push(Ended {
                    k,
                    row: Ok(sweep::row(&o)),
                    stop: o.ending.as_str().into(),
                    convergence_secs: o.convergence_secs,
                });
            } else if p.ending.is_none() {
                tick.time_secs = tick.time_secs.min(p.time_secs);
            }
        }
        tick
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn two_workers_share_the_vehicles_and_report_each_end_once() {
        let settings = EnsembleSettings {
            sweep: sweep::Options {
                runs: 5,
                time_limit_secs: 3.0,
                ..sweep::Options::default()
            },
            ..EnsembleSettings::default()
        };
        let toml = Scenario::paper().to_toml_string().expect("TOML");
        let mut parts: Vec<Part> = (0..2)
            .map(|w| Part::new(&toml, &settings.to_text(), w, 2).expect("a part"))
            .collect();
        assert_eq!(parts[0].vehicles(), [0, 2, 4]);
        assert_eq!(parts[1].vehicles(), [1, 3]);
        let mut ended = Vec::new();
        let mut t = 0.0;
        while ended.len() < 5 {
            t += 0.5;
            for p in &mut parts {
                let tick = p.advance(t);
                assert_eq!(tick.poses.len(), p.vehicles().len() * POSE_FLOATS);
                assert!(tick.poses.iter().all(|x| x.is_finite()), "poses at {t}");
                ended.extend(tick.ended);
            }
            assert!(t <= 3.5, "every run ends by its 3 s time limit");
        }
        let mut ks: Vec<usize> = ended.iter().map(|e| e.k).collect();
        ks.sort_unstable();
        assert_eq!(ks, [0, 1, 2, 3, 4], "each vehicle's end reported once");
        let e = settings.ensemble(Scenario::paper()).expect("ensemble");
        for end in &ended {
            let (_, want) = sweep::Sweep::new(Scenario::paper(), settings.sweep.clone())
                .expect("sweep")
                .run(end.k as u64)
                .expect("run");
            assert_eq!(end.row.as_deref(), Ok(sweep::row(&want).as_str()));
            assert_eq!(end.stop, want.ending.as_str());
        }
        assert_eq!(e.len(), 5);
    }

    #[test]
    fn a_bad_plan_is_refused() {
        assert_eq!(
            Part::new("not toml", "n.3", 0, 1)
                .expect_err("scenario")
                .lines()
                .count(),
            1
        );
        assert!(
            Part::new("", "n.3", 2, 2)
                .expect_err("worker 2 of 2")
                .contains("no such worker")
        );
    }
}
