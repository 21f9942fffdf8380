//! Export: the flight as CSV (the bytes `rotorpath simulate` writes for the same scenario), the
//! scenario as TOML, the plots as PNG. Pure functions of the flight or of a screenshot, so the
//! native tests check the bytes; the page hands them to the browser as downloads (`page.rs`).

use rotorpath_core::csv::{header, push_row};

use crate::flight::Flight;

/// Why nothing was exported: one line for the page.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExportError(pub String);

impl std::fmt::Display for ExportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "export: {}", self.0)
    }
}

impl std::error::Error for ExportError {}

/// What an export made: the file's name, type and bytes, and a line for the status bar.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Export {
    /// File name offered to the browser.
    pub file_name: String,
    /// MIME type.
    pub mime: &'static str,
    /// The file.
    pub bytes: Vec<u8>,
    /// What was exported, for the status bar.
    pub summary: String,
}

/// A file-name stem from the scenario's name: lower case, letters and digits, `-` between.
#[must_use]
pub fn file_stem(name: &str) -> String {
    let mut out = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.is_empty() && !out.ends_with('-') {
            out.push('-');
        }
    }
    let out = out.trim_end_matches('-');
    if out.is_empty() {
        "flight".to_owned()
    } else {
        out.chars().take(48).collect()
    }
}

/// The flight's recorded samples as the core's CSV ([`rotorpath_core::csv`]): the header and
/// one row per sample, oldest first — the rows `rotorpath simulate` writes for these times (the
/// telemetry records the core's own output samples). The telemetry keeps the last
/// [`crate::telemetry::Telemetry::DEFAULT_CAPACITY`] samples: the summary says where the rows
/// begin when older ones were dropped.
///
/// # Errors
/// Nothing flown yet (no step since the start).
pub fn flight_csv(flight: &Flight) -> Result<Export, ExportError> {
    if flight.state().steps == 0 {
        return Err(ExportError(
            "nothing flown yet: play or step the flight first".to_owned(),
        ));
    }
    let telemetry = flight.telemetry();
    let mut text = String::with_capacity(64 + telemetry.len() * 900);
    // With `[sensors]` each row ends with the measured position: the header says so, as
    // `rotorpath simulate`'s does (crates/cli/src/simulate.rs).
    text.push_str(&header(flight.scenario().sensors.is_some()));
    text.push('\n');
    for s in telemetry.iter() {
        push_row(s, &mut text);
        text.push('\n');
    }
    let (first, last) = (
        telemetry.iter().next().map_or(0.0, |s| s.t),
        telemetry.last().map_or(0.0, |s| s.t),
    );
    let from = if first > 0.0 {
        format!(
            " (older rows dropped: the page keeps the last {} samples)",
            telemetry.capacity()
        )
    } else {
        String::new()
    };
    let scenario = flight.scenario();
    Ok(Export {
        file_name: format!("{}.csv", file_stem(&scenario.name)),
        mime: "text/csv",
        summary: format!(
            "exported {} rows, t = {first} … {last} s{from}",
            telemetry.len()
        ),
        bytes: text.into_bytes(),
    })
}

/// The scenario as flown (live edits included, its own duration) in the core's TOML.
///
/// # Errors
/// The core cannot write it (it names why).
pub fn scenario_toml(flight: &Flight) -> Result<Export, ExportError> {
    let scenario = flight.to_scenario();
    let text = scenario
        .to_toml_string()
        .map_err(|e| ExportError(e.to_string()))?;
    Ok(Export {
        file_name: format!("{}.toml", file_stem(&scenario.name)),
        mime: "application/toml",
        summary: format!("exported the scenario ({} bytes of TOML)", text.len()),
        bytes: text.into_bytes(),
    })
}

/// PNG (8-bit RGBA) of the pixels of `image` inside `rect` (points; `pixels_per_point` of the
/// screenshot), clipped to the image.
///
/// # Errors
/// An empty region, or the encoder's error.
pub fn png_region(
    image: &egui::ColorImage,
    rect: egui::Rect,
    pixels_per_point: f32,
) -> Result<Vec<u8>, ExportError> {
    let [w, h] = image.size;
    let px = |x: f32, limit: usize| {
        let x = (x * pixels_per_point).round();
        if x.is_finite() {
            (x.max(0.0) as usize).min(limit)
        } else {
            0
        }
    };
    let (x0, x1) = (px(rect.min.x, w), px(rect.max.x, w));
    let (y0, y1) = (px(rect.min.y, h), px(rect.max.y, h));
    if x1 <= x0 || y1 <= y0 {
        return Err(ExportError(format!(
            "the plots are not on screen ({rect:?} in a {w}×{h} image)"
        )));
    }
    let mut rgba = Vec::with_capacity((x1 - x0) * (y1 - y0) * 4);
    for row in image.pixels.chunks(w.max(1)).take(y1).skip(y0) {
        for c in row.iter().take(x1).skip(x0) {
            rgba.extend_from_slice(&c.to_srgba_unmultiplied());
        }
    }
    crate::png::encode_rgba((x1 - x0) as u32, (y1 - y0) as u32, &rgba)
        .map_err(|e| ExportError(format!("PNG: {e}")))
}

/// Hand `export` to the user: in the page a download ([`download`]); natively nothing (the
/// app keeps it as `RotorApp::last_export`).
///
/// # Errors
/// The browser refused the download.
pub fn offer(export: &Export) -> Result<(), ExportError> {
    #[cfg(target_arch = "wasm32")]
    return download(export);
    #[cfg(not(target_arch = "wasm32"))]
    {
        let _ = export;
        Ok(())
    }
}

/// Offer `export` to the browser as a download: [`crate::page::download_bytes`].
///
/// # Errors
/// The browser's exception, as text.
#[cfg(target_arch = "wasm32")]
pub fn download(export: &Export) -> Result<(), ExportError> {
    crate::page::download_bytes(&export.file_name, export.mime, &export.bytes)
        .map_err(|why| ExportError(format!("the browser refused the download: {why}")))
}

/// What the export buttons (and `window.rotorpath.export`) make.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportKind {
    /// The flight's samples, as `rotorpath simulate` writes them.
    Csv,
    /// The scenario as flown.
    Toml,
    /// The plots panel as an image.
    Png,
}

impl std::str::FromStr for ExportKind {
    type Err = ExportError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "csv" => Ok(Self::Csv),
            "toml" => Ok(Self::Toml),
            "png" => Ok(Self::Png),
            _ => Err(ExportError(format!(
                "unknown kind {s:?}: one of csv, toml, png"
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use std::ops::ControlFlow;

    use rotorpath_core::{Scenario, Simulation};

    use super::*;

    /// What `rotorpath simulate` writes (crates/cli/src/simulate.rs), up to `t_max`.
    fn cli_csv(scenario: &Scenario, t_max: f64) -> String {
        let mut sim = Simulation::new(scenario).expect("flies");
        let mut text = format!("{}\n", header(sim.sensors().is_some()));
        let _ = sim.run_with(|s| {
            if s.t > t_max {
                return ControlFlow::Break(());
            }
            push_row(s, &mut text);
            text.push('\n');
            ControlFlow::Continue(())
        });
        text
    }

    #[test]
    fn csv_is_the_cli_csv_byte_for_byte() {
        for scenario in [
            Scenario::paper(),
            // Sensors add three columns to the header and to each row (web/e2e.mjs's replay of
            // this file found the page's header without them).
            Scenario::from_toml_str(include_str!(
                "../../../tests/scenarios/turbulence-noise.toml"
            ))
            .expect("turbulence-noise"),
            Scenario {
                integrator: rotorpath_core::IntegratorSpec {
                    method: rotorpath_core::Method::Rk4,
                    ..Scenario::paper().integrator
                },
                ..Scenario::paper()
            },
        ] {
            let mut f = Flight::new(scenario.clone()).expect("paper");
            assert_eq!(
                flight_csv(&f).expect_err("before any flight").to_string(),
                "export: nothing flown yet: play or step the flight first"
            );
            f.step_n(2000);
            let t = f.state().sample.t;
            let got = flight_csv(&f).expect("flown");
            let want = cli_csv(&scenario, t);
            assert!(
                got.bytes == want.as_bytes(),
                "{:?}: the page's CSV differs from the CLI's ({} vs {} bytes; first difference at byte {:?})",
                scenario.integrator.method,
                got.bytes.len(),
                want.len(),
                got.bytes
                    .iter()
                    .zip(want.bytes())
                    .position(|(a, b)| *a != b)
            );
            let slug = if scenario.sensors.is_some() {
                "turbulence-noise.csv"
            } else {
                "cdc-2009-section-v.csv"
            };
            assert_eq!(got.file_name, slug);
            assert!(
                got.summary.starts_with("exported 201 rows, t = 0 … 2 s"),
                "{}",
                got.summary
            );
        }
    }

    #[test]
    fn toml_export_loads_back_to_the_same_scenario() {
        let mut f = Flight::new(Scenario::paper()).expect("paper");
        f.set_param("k3", 7.5).expect("k3");
        let e = scenario_toml(&f).expect("writes");
        let text = String::from_utf8(e.bytes).expect("UTF-8");
        assert_eq!(
            Scenario::from_toml_str(&text).expect("loads"),
            f.to_scenario()
        );
    }

    #[test]
    fn png_crops_and_clips() {
        let mut image = egui::ColorImage::filled([8, 6], egui::Color32::BLACK);
        image.pixels[6 * 8 - 1] = egui::Color32::RED;
        let png = png_region(
            &image,
            egui::Rect::from_min_max(egui::pos2(2.0, 1.0), egui::pos2(100.0, 100.0)),
            2.0,
        )
        .expect("encodes");
        let decoder = png::Decoder::new(std::io::Cursor::new(png));
        let mut reader = decoder.read_info().expect("a PNG");
        let mut buf = vec![0; reader.output_buffer_size().expect("size")];
        let info = reader.next_frame(&mut buf).expect("a frame");
        assert_eq!((info.width, info.height), (4, 4), "clipped to the image");
        assert_eq!(&buf[buf.len() - 4..], &[255, 0, 0, 255], "the red corner");
        assert!(
            png_region(&image, egui::Rect::NOTHING, 1.0).is_err(),
            "an empty region is refused"
        );
    }
}
