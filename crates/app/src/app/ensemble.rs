//! What the ensemble does to the app each frame: follow the sliders (a restart), fly the
//! native window's threads, hand the vehicles to the renderer, and fly a clicked vehicle as
//! the main flight.

use super::RotorApp;
use crate::render::frame::EnsembleVehicle;
use crate::ui::ensemble::standing_color;

impl RotorApp {
    /// The frame's ensemble work: restart on a slider's change, and (natively) pass the
    /// threads' ticks on.
    pub(super) fn ensemble_frame(&mut self) {
        if let Some(message) = self.ensemble.follow(self.flight.scenario()) {
            self.message = Some(message);
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            if let Some(plan) = self.ensemble.take_plan() {
                self.ensemble_runner = Some(crate::ensemble::native::NativeRunner::start(&plan));
            }
            if let Some(runner) = self.ensemble_runner.as_mut()
                && !runner.pump(&mut self.ensemble)
            {
                self.ensemble_runner = None;
            }
        }
        if self.ensemble.run.as_ref().is_some_and(|r| r.is_running()) {
            self.ctx.request_repaint();
        }
    }

    /// The vehicles to draw: every vehicle heard from, coloured by its standing (`None`
    /// without an ensemble shown).
    #[must_use]
    pub(super) fn ensemble_vehicles(&self) -> Option<Vec<EnsembleVehicle>> {
        let run = self.ensemble.run.as_ref().filter(|_| self.ensemble.show)?;
        let n = run.ensemble.n();
        Some(
            run.vehicles
                .iter()
                .enumerate()
                .filter(|(_, v)| v.pose[0].is_finite())
                .map(|(k, v)| EnsembleVehicle {
                    position_ned: [v.pose[0], v.pose[1], v.pose[2]],
                    world_from_body: [v.pose[3], v.pose[4], v.pose[5], v.pose[6]],
                    color: standing_color(v.standing(), k >= n),
                })
                .collect(),
        )
    }

    /// Fly vehicle `k` of the ensemble as the main flight (its plots, checks and why-panel);
    /// the ensemble flies on.
    ///
    /// # Errors
    /// No ensemble, no such vehicle, or its scenario cannot be flown.
    pub fn fly_ensemble_vehicle(&mut self, k: usize) -> Result<(), String> {
        let run = self.ensemble.run.as_ref().ok_or("no ensemble")?;
        if k >= run.vehicles.len() {
            return Err(format!(
                "no vehicle {k} (the ensemble has {})",
                run.vehicles.len()
            ));
        }
        let scenario = run.start_scenario(k)?;
        let what = format!("ensemble vehicle {k} ({})", run.ensemble.controller(k).as_str());
        self.flight.load(scenario).map_err(|e| format!("{what}: {e}"))?;
        self.ensemble.flew_member(k, self.flight.scenario().clone());
        self.frame_camera();
        self.flight.play();
        self.message = Some(format!("flying {what}"));
        Ok(())
    }
}
