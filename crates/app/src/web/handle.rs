//! [`WebHandle`], the app as the page owns it, and how its methods reach the app
//! (`with_app` and its two variants: each asks for a frame, now, soon or when told).

use eframe::wasm_bindgen::{self, prelude::wasm_bindgen};

use crate::app::RotorApp;

/// The running app, owned by the page.
#[wasm_bindgen]
pub struct WebHandle {
    pub(super) runner: eframe::WebRunner,
}

impl std::fmt::Debug for WebHandle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WebHandle")
            .field("has_panicked", &self.runner.has_panicked())
            .finish_non_exhaustive()
    }
}

/// What every method says when there is no app to ask.
pub(super) const NOT_RUNNING: &str =
    "rotorpath is not running (not started, destroyed, or panicked)";

impl WebHandle {
    /// As [`Self::with_app`], asking for a frame within a quarter second rather than now: the
    /// atlas's rows arrive faster than the heat map needs repainting, and every frame painted
    /// takes the CPU from the workers (and from the software renderer of a headless browser).
    pub(super) fn with_app_soon<R>(&self, f: impl FnOnce(&mut RotorApp) -> R) -> Option<R> {
        let mut app = self.runner.app_mut::<RotorApp>()?;
        let r = f(&mut app);
        app.request_repaint_after(std::time::Duration::from_millis(250));
        Some(r)
    }

    pub(super) fn with_app<R>(&self, f: impl FnOnce(&mut RotorApp) -> R) -> Option<R> {
        let mut app = self.runner.app_mut::<RotorApp>()?;
        let r = f(&mut app);
        app.request_repaint();
        Some(r)
    }

    /// As [`Self::with_app`], asking for a new frame only when `f` says so (a chunk of a
    /// long `step(n)` would otherwise make a frame after every chunk and halve its pace).
    pub(super) fn with_app_quiet<R>(
        &self,
        f: impl FnOnce(&mut RotorApp) -> (R, bool),
    ) -> Option<R> {
        let mut app = self.runner.app_mut::<RotorApp>()?;
        let (r, repaint) = f(&mut app);
        if repaint {
            app.request_repaint();
        }
        Some(r)
    }
}
