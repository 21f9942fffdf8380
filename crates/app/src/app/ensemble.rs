//! What the ensemble does to the app each frame: follow the sliders (a restart), fly the
//! native window's threads, hand the vehicles to the renderer, and fly a clicked vehicle as
//! the main flight.

use super::RotorApp;
use crate::command::Command;
use crate::render::camera::render_from_ned;
use crate::render::ensemble::pick;
use crate::ui::num;

/// How near the pointer must come to a vehicle's centre on screen to pick it, points.
const PICK_RADIUS_PX: f32 = 10.0;
use crate::render::ensemble::EnsembleVehicle;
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

    /// The vehicles to draw, vehicle `k` at `k` (one not heard from yet has NaN: drawn as
    /// nothing), coloured by its standing (`None` without an ensemble shown).
    #[must_use]
    pub(super) fn ensemble_vehicles(&self) -> Option<Vec<EnsembleVehicle>> {
        let run = self.ensemble.run.as_ref().filter(|_| self.ensemble.show)?;
        let n = run.ensemble.n();
        Some(
            run.vehicles
                .iter()
                .enumerate()
                .map(|(k, v)| EnsembleVehicle {
                    position_ned: [v.pose[0], v.pose[1], v.pose[2]],
                    world_from_body: [v.pose[3], v.pose[4], v.pose[5], v.pose[6]],
                    color: standing_color(v.standing(), k >= n),
                })
                .collect(),
        )
    }

    /// The scene's pointer over the ensemble: the vehicle under it says how it fares, and a
    /// click flies it as the main flight.
    pub(super) fn ensemble_pointer(
        &mut self,
        vehicles: &[EnsembleVehicle],
        rect: egui::Rect,
        response: &egui::Response,
    ) {
        let Some(pointer) = response.hover_pos() else {
            return;
        };
        let clip = self.camera.clip_from_world(rect.width() / rect.height());
        let points = vehicles.iter().map(|v| {
            let [x, y, z] = v.position_ned.map(f64::from);
            render_from_ned(glam::DVec3::new(x, y, z))
                * if v.position_ned[0].is_finite() {
                    1.0
                } else {
                    f32::NAN
                }
        });
        let Some(k) = pick(clip, rect, points, pointer, PICK_RADIUS_PX) else {
            return;
        };
        if let Some(text) = self.ensemble_vehicle_text(k) {
            response.show_tooltip_text(text);
        }
        if response.clicked() {
            self.commands.push(Command::FlyEnsembleVehicle(k));
        }
    }

    /// How vehicle `k` fares, one line (its hover text).
    #[must_use]
    pub fn ensemble_vehicle_text(&self, k: usize) -> Option<String> {
        let run = self.ensemble.run.as_ref()?;
        let v = run.vehicles.get(k)?;
        let who = format!("vehicle {k} ({})", run.ensemble.controller(k).as_str());
        let e1 = num(f64::from(v.pose[7]), 3);
        Some(match &v.end {
            None => format!("{who}: flying, |e1| = {e1} m — click to fly it"),
            Some(end) => match (&end.row, end.convergence_secs) {
                (Err(e), _) => format!("{who}: could not fly: {e}"),
                (Ok(_), Some(t)) => {
                    format!("{who}: converged at {} s — click to fly it", num(t, 2))
                }
                (Ok(_), None) => format!(
                    "{who}: {} (|e1| = {e1} m) — click to fly it",
                    end.stop.replace('_', " ")
                ),
            },
        })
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
        let what = format!(
            "ensemble vehicle {k} ({})",
            run.ensemble.controller(k).as_str()
        );
        self.flight
            .load(scenario)
            .map_err(|e| format!("{what}: {e}"))?;
        self.ensemble.flew_member(k, self.flight.scenario().clone());
        self.frame_camera();
        self.flight.play();
        self.message = Some(format!("flying {what}"));
        Ok(())
    }
}
