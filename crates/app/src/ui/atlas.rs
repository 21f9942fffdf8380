//! The atlas window: the form (two axes, their ranges and resolution, the controllers), the
//! heat maps filling in as the workers report (egui painting), a cell's numbers on hover, a
//! click to fly that start, and the CSV and PNG exports.

use rotorpath_core::atlas::AxisName;
use rotorpath_core::contender::Contender;

use crate::atlas::AtlasState;
use crate::atlas::{AtlasRun, FAILURE_COLOURS, PENDING_COLOUR, Row, cell_colour, default_range};
use crate::command::{Command, Commands};
use crate::ui::num;

fn rgb(c: [u8; 3]) -> egui::Color32 {
    egui::Color32::from_rgb(c[0], c[1], c[2])
}

fn axis_form(ui: &mut egui::Ui, label: &str, axis: &mut (AxisName, f64, f64, usize)) {
    ui.horizontal(|ui| {
        ui.label(label);
        let before = axis.0;
        egui::ComboBox::from_id_salt(label)
            .selected_text(axis.0.as_str())
            .width(80.0)
            .show_ui(ui, |ui| {
                for name in AxisName::ALL {
                    ui.selectable_value(&mut axis.0, name, name.as_str());
                }
            });
        if axis.0 != before {
            (axis.1, axis.2) = default_range(axis.0);
        }
        ui.add(egui::DragValue::new(&mut axis.1).speed(0.5).max_decimals(4))
            .on_hover_text("LO: the first cell's centre");
        ui.add(egui::DragValue::new(&mut axis.2).speed(0.5).max_decimals(4))
            .on_hover_text("HI: the last cell's centre");
        ui.add(egui::DragValue::new(&mut axis.3).range(1..=64).speed(0.2))
            .on_hover_text("N: cells along this axis");
        ui.label(axis.0.unit());
    });
}

/// Ask the page to compute the form's atlas (`window.rotorpath.atlas`, after this frame: the
/// handle needs the app, which the frame holds now).
#[cfg(target_arch = "wasm32")]
fn start_in_page(x: String, y: String, controllers: Vec<String>, every_core: bool) {
    use eframe::wasm_bindgen::JsValue;
    wasm_bindgen_futures::spawn_local(async move {
        let opts = js_sys::Object::new();
        let list = js_sys::Array::new();
        for c in &controllers {
            list.push(&JsValue::from_str(c));
        }
        for (k, v) in [
            ("x", JsValue::from_str(&x)),
            ("y", JsValue::from_str(&y)),
            ("controllers", list.into()),
        ] {
            let _ = js_sys::Reflect::set(&opts, &JsValue::from_str(k), &v);
        }
        if every_core {
            // navigator.hardwareConcurrency, within the handle's 1 … 64.
            let cores = js_sys::Reflect::get(&js_sys::global(), &JsValue::from_str("navigator"))
                .and_then(|n| js_sys::Reflect::get(&n, &JsValue::from_str("hardwareConcurrency")))
                .ok()
                .and_then(|c| c.as_f64())
                .filter(|c| c.is_finite())
                .map_or(1.0, |c| c.floor().clamp(1.0, 64.0));
            let _ = js_sys::Reflect::set(
                &opts,
                &JsValue::from_str("workers"),
                &JsValue::from_f64(cores),
            );
        }
        if let Err(e) = crate::page::call_page("rotorpathAtlasStart", &[opts.into()]) {
            log::error!("rotorpath: cannot start the atlas: {e}");
        }
    });
}

fn controls(st: &mut AtlasState, ui: &mut egui::Ui) {
    axis_form(ui, "x", &mut st.x);
    axis_form(ui, "y", &mut st.y);
    ui.horizontal(|ui| {
        for (c, on) in Contender::ALL.iter().zip(st.controllers.iter_mut()) {
            ui.checkbox(on, c.as_str());
        }
    });
    ui.checkbox(&mut st.every_core, "every core").on_hover_text(
        "A Web Worker on every core: faster, but on a machine without a GPU the page's frames \
         may stall while it runs (by default one core is left to them)",
    );
    ui.horizontal(|ui| {
        let running = st.run.as_ref().is_some_and(AtlasRun::is_running);
        let compute = ui
            .add_enabled(
                cfg!(target_arch = "wasm32"),
                egui::Button::new(if running { "Restart" } else { "Compute" }),
            )
            .on_hover_text(
                "Compute the atlas of the current scenario in Web Workers (the CLI's \
                 `rotorpath atlas` with its defaults: 1 cm held 1 s within 60 s, dt 5 ms)",
            )
            .on_disabled_hover_text("The atlas is computed in the page's Web Workers");
        if compute.clicked() {
            let (x, y, controllers) = st.form_options();
            #[cfg(target_arch = "wasm32")]
            start_in_page(x, y, controllers, st.every_core);
            #[cfg(not(target_arch = "wasm32"))]
            let _ = (x, y, controllers);
        }
        let complete = st.run.as_ref().is_some_and(AtlasRun::is_complete);
        if ui
            .add_enabled(complete, egui::Button::new("CSV"))
            .on_hover_text("The file `rotorpath atlas --out` writes")
            .clicked()
            && let Some(csv) = st.run.as_ref().and_then(AtlasRun::csv)
        {
            st.message = crate::page::download("atlas.csv", "text/csv", csv.as_bytes()).err();
        }
        if ui
            .add_enabled(st.run.is_some(), egui::Button::new("PNG"))
            .on_hover_text(
                "The heat maps as they are now (an atlas not whole is saved as \
                 atlas-incomplete.png, and says so in the file)",
            )
            .clicked()
        {
            let name = st.run.as_ref().map_or("atlas.png", AtlasRun::png_name);
            st.message = match st.run.as_ref().and_then(AtlasRun::png) {
                Some(png) => crate::page::download(name, "image/png", &png).err(),
                None => Some("the heat map cannot be drawn".into()),
            };
        }
    });
    if let Some(m) = &st.message {
        ui.colored_label(ui.visuals().error_fg_color, m);
    }
    if let Some(run) = &st.run {
        let status = match &run.error {
            Some(e) => format!("stopped: {e}"),
            None => format!(
                "{}/{} rows in {:.1} s{}",
                run.done(),
                run.len(),
                run.elapsed_secs(),
                if run.is_complete() { "" } else { "…" }
            ),
        };
        ui.label(status);
    }
}

fn hover_text(run: &AtlasRun, c: usize, ix: usize, iy: usize, row: Option<&Row>) -> String {
    let (x, y) = (run.atlas.x, run.atlas.y);
    let mut text = format!(
        "{}  {} = {}  {} = {}  (ix {ix}, iy {iy})",
        run.atlas.controllers[c],
        x.label(),
        num(x.centre(ix), 3),
        y.label(),
        num(y.centre(iy), 3)
    );
    match row {
        None => text.push_str("\nnot computed yet"),
        Some(r) => {
            let n = &r.numbers;
            let opt = |v: Option<f64>, d: usize| v.map_or("—".into(), |v| num(v, d));
            text.push_str(&format!(
                "\n{}{}\npeak |T| {} N, peak ‖ω‖ {} rad/s\naltitude lost {} m, T < 0 for {} s, dt {} s",
                n.stop,
                n.convergence_secs
                    .map(|t| format!(" at {} s", num(t, 3)))
                    .unwrap_or_default(),
                opt(n.peak_thrust_n, 1),
                opt(n.peak_rate_radps, 2),
                opt(n.altitude_lost_m, 2),
                opt(n.negative_thrust_secs, 3),
                opt(n.dt_secs, 4)
            ));
            text.push_str("\nclick: fly this start");
        }
    }
    text
}

/// One controller's heat map; returns the cell clicked.
fn heat_map(ui: &mut egui::Ui, run: &AtlasRun, c: usize, side: f32) -> Option<(usize, usize)> {
    let (nx, ny) = (run.atlas.x.n, run.atlas.y.n);
    let (done, converged) = run.tally(c);
    ui.label(format!(
        "{}: {converged}/{done} converged",
        run.atlas.controllers[c]
    ));
    let cell = side / nx.max(ny) as f32;
    let size = egui::vec2(cell * nx as f32, cell * ny as f32);
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click());
    let painter = ui.painter_at(rect);
    let t_max = run.max_convergence_secs();
    let cell_rect = |ix: usize, iy: usize| {
        let min = rect.min + egui::vec2(ix as f32 * cell, (ny - 1 - iy) as f32 * cell);
        egui::Rect::from_min_size(min, egui::vec2(cell, cell))
    };
    for ix in 0..nx {
        for iy in 0..ny {
            let colour = cell_colour(run.cell(c, ix, iy), t_max);
            painter.rect_filled(cell_rect(ix, iy), 0.0, rgb(colour));
        }
    }
    if let Some((sx, sy)) = run.atlas.own_start() {
        let (x, y) = (run.atlas.x, run.atlas.y);
        let frac = |a: &rotorpath_core::atlas::Axis, v: f64| {
            if a.n > 1 {
                ((v - a.lo) / (a.hi - a.lo)) as f32 * (a.n - 1) as f32 + 0.5
            } else {
                0.5
            }
        };
        let p = egui::pos2(
            rect.min.x + frac(&x, sx) * cell,
            rect.max.y - frac(&y, sy) * cell,
        );
        painter.circle_stroke(p, (cell * 0.35).max(3.0), (2.0, egui::Color32::WHITE));
    }
    let under = |pos: egui::Pos2| {
        let ix = ((pos.x - rect.min.x) / cell).floor();
        let iy = ((rect.max.y - pos.y) / cell).floor();
        (ix >= 0.0 && iy >= 0.0 && (ix as usize) < nx && (iy as usize) < ny)
            .then_some((ix as usize, iy as usize))
    };
    let hovered = response.hover_pos().and_then(under);
    if let Some((ix, iy)) = hovered {
        painter.rect_stroke(
            cell_rect(ix, iy),
            0.0,
            (1.5, egui::Color32::WHITE),
            egui::StrokeKind::Inside,
        );
    }
    let clicked = response
        .clicked()
        .then(|| response.interact_pointer_pos().and_then(under))
        .flatten();
    if let Some((ix, iy)) = hovered {
        response.on_hover_ui_at_pointer(|ui| {
            ui.label(hover_text(run, c, ix, iy, run.cell(c, ix, iy)));
        });
    }
    clicked
}

fn legend(ui: &mut egui::Ui, run: &AtlasRun) {
    ui.horizontal_wrapped(|ui| {
        let t_max = run.max_convergence_secs();
        let swatch = |ui: &mut egui::Ui, c: [u8; 3], text: &str| {
            let (r, _) = ui.allocate_exact_size(egui::vec2(12.0, 12.0), egui::Sense::hover());
            ui.painter().rect_filled(r, 0.0, rgb(c));
            ui.label(text);
        };
        swatch(ui, crate::atlas::viridis(0.0), "0 s");
        swatch(
            ui,
            crate::atlas::viridis(1.0),
            &format!("{} s converged", num(t_max, 1)),
        );
        let present =
            |name: &str| (0..run.len()).any(|k| run.row(k).is_some_and(|r| r.numbers.stop == name));
        for (name, c) in FAILURE_COLOURS {
            if present(name) {
                swatch(ui, c, name);
            }
        }
        if run.is_running() {
            swatch(ui, PENDING_COLOUR, "pending");
        }
        if run.atlas.own_start().is_some() {
            ui.label("○ the scenario's own start");
        }
    });
}

/// The atlas window (when open): edits the atlas's form and run; a click on a cell asks to fly
/// it ([`Command::FlyAtlasCell`]).
pub fn window(atlas: &mut AtlasState, ctx: &egui::Context, commands: &mut Commands) {
    let mut open = atlas.open;
    let mut clicked = None;
    egui::Window::new("Convergence atlas")
        .open(&mut open)
        .default_width(560.0)
        .default_pos(egui::pos2(320.0, 60.0))
        .show(ctx, |ui| {
            controls(atlas, ui);
            let Some(run) = atlas.run.as_ref() else {
                ui.label("Choose two axes and the controllers, then Compute.");
                return;
            };
            ui.separator();
            let panels = run.atlas.controllers.len();
            let side =
                ((ui.available_width() - 8.0 * panels as f32) / panels as f32).clamp(80.0, 260.0);
            ui.horizontal(|ui| {
                for c in 0..panels {
                    ui.vertical(|ui| {
                        if let Some((ix, iy)) = heat_map(ui, run, c, side) {
                            clicked = Some((c, ix, iy));
                        }
                    });
                }
            });
            ui.label(format!(
                "x: {}, y: {} (y upwards)",
                run.atlas.x.label(),
                run.atlas.y.label()
            ));
            legend(ui, run);
        });
    atlas.open = open;
    if let Some((controller, ix, iy)) = clicked {
        commands.push(Command::FlyAtlasCell { controller, ix, iy });
    }
    if atlas.run.as_ref().is_some_and(AtlasRun::is_running) {
        // The elapsed time ticks; new rows also ask for a frame when they arrive.
        ctx.request_repaint_after(std::time::Duration::from_millis(250));
    }
}
