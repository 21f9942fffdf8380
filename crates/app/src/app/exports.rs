//! The export buttons' action (`Command::Export`, `window.rotorpath.export`): the file made
//! (the crate's `export`), kept as `last_export` and offered to the browser; the plots' PNG
//! from the screenshot of the next frame.

use std::sync::Arc;

use super::RotorApp;
use crate::export::{self, Export, ExportError, ExportKind};

impl RotorApp {
    /// Export the flight (CSV), the scenario (TOML) or the plots (PNG, from the next frame's
    /// screenshot): the file becomes [`Self::last_export`] and, in the page, a download. The
    /// status bar says what was exported or why not.
    ///
    /// # Errors
    /// Nothing to export (no flight yet, plots hidden), or the file cannot be written.
    pub fn export(&mut self, kind: ExportKind) -> Result<(), ExportError> {
        let made = match kind {
            ExportKind::Csv => export::flight_csv(&self.flight),
            ExportKind::Toml => export::scenario_toml(&self.flight),
            ExportKind::Png => {
                if !self.view.show_plots {
                    Err(ExportError(
                        "the plots are hidden: show them (View → plots) first".to_owned(),
                    ))
                } else {
                    let slot = Arc::clone(&self.screenshot);
                    let ctx = self.ctx.clone();
                    self.ctx.request_screenshot(move |image| {
                        if let Ok(mut s) = slot.lock() {
                            *s = Some(image);
                        }
                        ctx.request_repaint();
                    });
                    self.png_requested = true;
                    self.request_repaint();
                    self.message = Some("exporting the plots…".to_owned());
                    return Ok(());
                }
            }
        };
        self.deliver(made)
    }

    fn deliver(&mut self, made: Result<Export, ExportError>) -> Result<(), ExportError> {
        let result = made.and_then(|e| {
            export::offer(&e)?;
            self.message = Some(e.summary.clone());
            self.last_export = Some(e);
            Ok(())
        });
        if let Err(e) = &result {
            self.message = Some(e.to_string());
        }
        result
    }

    /// Turn a screenshot that arrived into the PNG export of the plots.
    pub(super) fn finish_png(&mut self, pixels_per_point: f32) {
        if !self.png_requested {
            return;
        }
        let Some(image) = self.screenshot.lock().ok().and_then(|mut s| s.take()) else {
            // Keep frames coming until the screenshot lands: wgpu reads the frame back
            // asynchronously, and on Firefox's WebGL2 the read completes only in a later frame,
            // which nothing else asks for while the flight is paused (the export then waited
            // for the next mouse move).
            self.ctx.request_repaint();
            return;
        };
        self.png_requested = false;
        let made = self
            .plots_rect
            .ok_or_else(|| ExportError("the plots are not on screen".to_owned()))
            .and_then(|rect| export::png_region(&image, rect, pixels_per_point))
            .map(|bytes| Export {
                file_name: format!(
                    "{}-plots.png",
                    export::file_stem(&self.flight.scenario().name)
                ),
                mime: "image/png",
                summary: format!("exported the plots ({} KiB PNG)", bytes.len() / 1024),
                bytes,
            });
        // The outcome is in the status bar.
        let _ = self.deliver(made);
    }
}
