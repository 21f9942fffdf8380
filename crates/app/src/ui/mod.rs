//! The panels: controls (left, with the reproductions' checks and "why it converges"),
//! status (top), plots (bottom), the atlas window.

pub mod atlas;
pub mod checks;
pub mod controls;
pub mod ensemble;
pub mod ensemble_plots;
pub mod path;
pub mod plots;
pub mod share;
pub mod status;
pub mod why;

/// A number for the screen: never "NaN" or "inf".
#[must_use]
pub fn num(x: f64, decimals: usize) -> String {
    if x.is_finite() {
        format!("{x:.decimals$}")
    } else {
        "—".to_owned()
    }
}

/// Hover text asked for only when egui could show it.
pub trait LazyHover {
    /// [`egui::Response::on_hover_text`], called only while the pointer is on the widget or its
    /// tooltip is open: egui shows a (non-interactive) tooltip only then, and asking sets up a
    /// popup each time (~0.1 ms of a WebGL2 frame for the status bar's, whose texts change
    /// every frame).
    fn lazy_hover_text(self, text: impl Into<egui::WidgetText>) -> Self;
}

impl LazyHover for egui::Response {
    fn lazy_hover_text(self, text: impl Into<egui::WidgetText>) -> Self {
        if self.contains_pointer() || self.hovered() || self.is_tooltip_open() {
            self.on_hover_text(text)
        } else {
            self
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;
    #[test]
    fn never_nan_on_screen() {
        assert_eq!(super::num(f64::NAN, 2), "—");
        assert_eq!(super::num(f64::INFINITY, 2), "—");
        assert_eq!(super::num(1.234, 2), "1.23");
    }
}
