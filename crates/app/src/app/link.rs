//! The app and its share links: the view a link carries, the link of this flight, the "copy
//! link" action, and opening a link (`share` is the link format; this is what it does to the
//! app).

use super::RotorApp;
use crate::share::{self, LinkError, LinkView, fragment};

impl RotorApp {
    /// The view as a link carries it.
    #[must_use]
    pub fn link_view(&self) -> LinkView {
        let c = &self.camera;
        LinkView {
            camera: Some([
                c.yaw, c.pitch, c.distance, c.target.x, c.target.y, c.target.z,
            ]),
            follow: Some(self.view.follow),
            plots: Some(self.view.show_plots),
            model_scale: Some(self.view.model_scale),
            compare: Some(self.flight.compare()),
            speed: Some(self.flight.speed()),
            fly_on: Some(self.flight.fly_on()),
            ensemble: self.ensemble.run.as_ref().map(|r| r.settings.clone()),
            ensemble_vehicle: self.ensemble.flown_vehicle(self.flight.scenario()),
        }
    }

    /// The fragment (without `#`) that reproduces this flight and view.
    #[must_use]
    pub fn link_fragment(&self) -> String {
        let view = self.link_view();
        // Flying one of the ensemble's vehicles: the link carries the ensemble's scenario and
        // the vehicle (`ensfly`), which opening it flies again.
        let scenario = match (&view.ensemble_vehicle, &self.ensemble.run) {
            (Some(_), Some(run)) => run.scenario_toml.clone(),
            _ => self.flight.scenario_toml(),
        };
        fragment(&scenario, &view)
    }

    /// The "copy link" button: the link to the clipboard and the address bar, and a line in the
    /// status bar.
    pub fn copy_link(&mut self, ctx: &egui::Context) -> String {
        let fragment = self.link_fragment();
        let url = crate::page::page_url(&fragment);
        crate::page::show_in_address_bar(&fragment);
        ctx.copy_text(url.clone());
        self.message = Some(format!(
            "link copied ({} characters): it opens this scenario and view",
            url.len()
        ));
        url
    }

    /// Open `fragment`: its scenario restarts the flight (play/pause as before) and its
    /// view replaces the view.
    ///
    /// # Errors
    /// [`share::parse`]'s; the app is unchanged then.
    pub fn open_link(&mut self, fragment: &str) -> Result<(), LinkError> {
        let link = share::parse(fragment)?;
        self.flight
            .load(link.scenario)
            .map_err(|e| LinkError::new(e.to_string()))?;
        self.frame_camera();
        let v = link.view;
        if let Some(fly_on) = v.fly_on {
            self.flight.set_fly_on(fly_on);
        }
        if let Some(speed) = v.speed {
            // Checked by `parse`.
            let _ = self.flight.set_param("speed", speed);
        }
        if let Some(compare) = v.compare
            && compare != self.flight.compare()
        {
            self.flight.set_compare(compare);
        }
        if let Some([yaw, pitch, distance, x, y, z]) = v.camera {
            self.camera.yaw = yaw;
            self.camera.pitch = pitch.clamp(-1.55, 1.55);
            self.camera.distance = distance;
            self.camera.target = glam::Vec3::new(x, y, z);
        }
        if let Some(b) = v.follow {
            self.view.follow = b;
        }
        if let Some(b) = v.plots {
            self.view.show_plots = b;
        }
        if let Some(s) = v.model_scale {
            self.view.model_scale = s;
        }
        if let Some(settings) = v.ensemble {
            // Checked by `parse` (the same scenario, the same settings).
            let base = self.flight.scenario().clone();
            if let Err(e) = self.ensemble.begin(settings, base) {
                return Err(LinkError::new(format!("ens: {e}")));
            }
            if let Some(k) = v.ensemble_vehicle {
                self.fly_ensemble_vehicle(k).map_err(LinkError::new)?;
            }
        }
        Ok(())
    }
}
