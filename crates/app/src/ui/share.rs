//! The share and export row: copy link, and the flight (CSV), scenario (TOML) and plots (PNG)
//! as downloads.

use crate::app::{ExportKind, RotorApp};

/// Draw the row.
pub fn show(app: &mut RotorApp, ui: &mut egui::Ui) {
    ui.horizontal_wrapped(|ui| {
        if ui
            .button("copy link")
            .on_hover_text(
                "A link to this scenario (gains, timing and start as set now) and this view; \
                 opening it flies the same flight",
            )
            .clicked()
        {
            crate::share::copy_link(app, ui.ctx());
        }
        ui.label("export:");
        for (label, kind, hover) in [
            (
                "CSV",
                ExportKind::Csv,
                "The flight so far, one row per output sample: the bytes `rotorpath simulate` \
                 writes for this scenario",
            ),
            (
                "TOML",
                ExportKind::Toml,
                "The scenario as flown (live edits included)",
            ),
            ("PNG", ExportKind::Png, "The plots panel as an image"),
        ] {
            if ui.button(label).on_hover_text(hover).clicked() {
                // The outcome (or why not) is in the status bar.
                let _ = app.export(kind);
            }
        }
    });
}
