//! Native window for the demo (`cargo run -p rotorpath-app`); the page is the main target.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> eframe::Result {
    eframe::run_native(
        "rotorpath",
        rotorpath_app::app::native_options(),
        Box::new(|cc| Ok(Box::new(rotorpath_app::RotorApp::new(cc)))),
    )
}

#[cfg(target_arch = "wasm32")]
fn main() {}
