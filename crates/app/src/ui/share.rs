//! The share and export row: copy link, and the flight (CSV), scenario (TOML) and plots (PNG)
//! as downloads.

use crate::command::{Command, Commands};
use crate::export::ExportKind;

/// Draw the row; a click asks for the link or the export ([`Command`]).
pub fn show(ui: &mut egui::Ui, commands: &mut Commands) {
    ui.horizontal_wrapped(|ui| {
        if ui
            .button("copy link")
            .on_hover_text(
                "A link to this scenario (gains, timing and start as set now) and this view; \
                 opening it flies the same flight",
            )
            .clicked()
        {
            commands.push(Command::CopyLink);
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
                commands.push(Command::Export(kind));
            }
        }
    });
}
