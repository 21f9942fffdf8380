//! What a panel asks of the rest of the app (egui's Command pattern): each panel gets `&mut`
//! the state it edits and `&` what it reads, and pushes a [`Command`] for anything else (the
//! status bar's message, the camera, an export, a link, an atlas cell to fly), which
//! `RotorApp::apply` carries out in one place after the panels are drawn.

use crate::export::ExportKind;

/// One action a panel asks for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Command {
    /// Show this in the status bar, or clear it (`None`: what was asked went through).
    Message(Option<String>),
    /// Frame the camera on the path and the vehicle.
    FrameCamera,
    /// Export the flight, the scenario or the plots (the status bar says how it went).
    Export(ExportKind),
    /// Copy a link to this scenario and view.
    CopyLink,
    /// Fly atlas cell (`controller`, `ix`, `iy`) of the current run.
    FlyAtlasCell {
        /// Index into the run's controllers.
        controller: usize,
        /// Column.
        ix: usize,
        /// Row.
        iy: usize,
    },
    /// Fly vehicle `k` of the ensemble as the main flight.
    FlyEnsembleVehicle(usize),
    /// Start the ensemble of the window's settings around the flight's scenario.
    StartEnsemble,
}

/// The commands of one frame, in the order asked.
#[derive(Debug, Default)]
pub struct Commands(Vec<Command>);

impl Commands {
    /// Ask for `command`.
    pub fn push(&mut self, command: Command) {
        self.0.push(command);
    }

    /// The status bar shows `result`'s error, or clears: what `RotorApp::report` does. True
    /// when it is `Ok`.
    pub fn report<E: std::fmt::Display>(&mut self, result: Result<(), E>) -> bool {
        let ok = result.is_ok();
        self.push(Command::Message(result.err().map(|e| e.to_string())));
        ok
    }

    /// The commands, oldest first, leaving none.
    pub fn take(&mut self) -> Vec<Command> {
        std::mem::take(&mut self.0)
    }
}
