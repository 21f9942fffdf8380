//! Native UI test of the whole app (egui_kittest on wgpu; llvmpipe/lavapipe without a GPU).
//!
//! The app is built exactly as eframe builds it, minus the depth attachment kittest's render
//! pass lacks; it must fly, answer its buttons, and draw the quad, the path and the plots.
#![cfg(not(target_arch = "wasm32"))]

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use rotorpath_app::RotorApp;

fn harness() -> Harness<'static, RotorApp> {
    Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .wgpu()
        .build_eframe(|cc| RotorApp::with_depth(cc, None))
}

fn count(image: &image::RgbaImage, pred: impl Fn(u8, u8, u8) -> bool) -> usize {
    image.pixels().filter(|p| pred(p[0], p[1], p[2])).count()
}

#[test]
fn app_flies_and_draws_scene_and_plots() {
    let mut h = harness();
    // Each kittest step is 0.25 s of input time; the app takes at most 0.1 s of it per frame.
    h.run_steps(20);
    let t = h.state().flight.sim().time_secs();
    assert!(t > 1.0, "the flight should have advanced, t = {t}");
    assert!(h.state().flight.is_running());
    let stats = h.state().stats;
    println!(
        "native frame: {:.2} ms in ui(), of which {:.2} ms stepping",
        stats.ui_ms, stats.step_ms
    );

    let image = h.render().expect("kittest renders with wgpu");
    let (w, hgt) = image.dimensions();
    assert!(w >= 1280 && hgt >= 800, "render is {w}×{hgt}");
    let rotor = count(&image, |r, g, b| {
        let (r, g, b) = (f32::from(r), f32::from(g), f32::from(b));
        r > 100.0 && g > 0.33 * r && g < 0.55 * r && b < 0.2 * r
    });
    let path = count(&image, |r, g, b| {
        r > 235 && (195..235).contains(&g) && b < 40
    });
    let v4 = count(&image, |r, g, b| {
        r.abs_diff(230) < 30 && g.abs_diff(60) < 35 && b.abs_diff(230) < 30
    });
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    image
        .save(dir.join("rotorpath-app-kittest.png"))
        .expect("save render");
    assert!(rotor > 15, "front rotors should be visible: {rotor} px");
    assert!(path > 200, "path should be visible: {path} px");
    assert!(v4 > 50, "the V4 plot line should be visible: {v4} px");
}

#[test]
fn buttons_pause_step_and_reset() {
    let mut h = harness();
    h.run_steps(4);
    h.get_by_label("Pause").click();
    h.run_steps(2);
    assert!(
        !h.state().flight.is_running(),
        "pause button should stop the clock"
    );
    let t = h.state().flight.sim().time_secs();
    h.run_steps(3);
    assert_eq!(
        h.state().flight.sim().time_secs(),
        t,
        "paused flight must not advance"
    );

    h.get_by_label("Step").click();
    h.run_steps(1);
    // One dt of simulated time, in whole steps of dopri5's own (each up to `max_step`).
    let dt = h.state().flight.scenario().dt_secs;
    let largest = h.state().flight.sim().max_step_secs();
    let stepped = h.state().flight.sim().time_secs();
    assert!(
        stepped >= t + dt - 1e-9 && stepped < t + dt + largest,
        "step button: {t} + {dt} (steps up to {largest} s) gave {stepped}"
    );

    h.get_by_label("Reset").click();
    h.run_steps(1);
    assert_eq!(
        h.state().flight.sim().time_secs(),
        0.0,
        "reset returns to t = 0"
    );
}

#[test]
fn bad_edits_are_messages_not_panics() {
    let mut h = harness();
    h.run_steps(2);
    let app = h.state_mut();
    assert!(app.flight.set_param("k1", f64::NAN).is_err());
    assert!(app.flight.set_param("nope", 1.0).is_err());
    assert!(app.flight.load_toml("= nonsense").is_err());
    app.message = Some("shown in the status bar".to_owned());
    h.run_steps(2);
    assert!(
        h.query_by_label_contains("shown in the status bar")
            .is_some()
    );

    // Overflowing and underflowing gains are refused by range, named in the status bar, and
    // the flight goes on with the gain it had.
    for bad in [1e308, 5e-324] {
        let app = h.state_mut();
        let refused = app.flight.set_param("k1", bad);
        assert!(!app.report(refused), "k1 = {bad:e} accepted");
        h.run_steps(2);
        assert!(
            h.query_by_label_contains("k1: must be within [0.001, 1000] 1/s")
                .is_some(),
            "k1 = {bad:e}: the range should be in the status bar"
        );
        assert_eq!(h.state().flight.param("k1"), Some(1.0));
        assert!(!h.state().flight.is_stopped(), "the flight goes on");
    }
}

#[test]
fn hovering_a_gain_names_its_role_and_equation() {
    let mut h = harness();
    h.run_steps(2);
    // The slider is the node with a value; egui shows tooltips after a short rest.
    let slider = h
        .get_all_by_label("k1")
        .find(|n| n.value().is_some())
        .expect("the k1 slider");
    slider.hover();
    h.run_steps(8);
    assert!(
        h.query_by_label_contains("eqs. (13)").is_some(),
        "hovering k1 should show its role with the equation number"
    );
}

/// Pixels of the comparison's trail colour, (255, 90, 170) unlit (render/mesh.rs `COMPARE`).
fn compare_px(image: &image::RgbaImage) -> usize {
    count(image, |r, g, b| {
        r > 235 && (70..110).contains(&g) && (150..190).contains(&b)
    })
}

#[test]
fn a_comparison_chosen_in_the_panel_flies_beside_with_its_own_trail() {
    let mut h = harness();
    // Plots off: their comparison lines share the trail's colour; count the scene alone.
    h.state_mut().view.show_plots = false;
    h.run_steps(12);
    let none = compare_px(&h.render().expect("render"));

    h.get_by_label("compare with").click();
    h.run_steps(2);
    h.get_by_label("lee").click();
    h.run_steps(20);
    let app = h.state();
    assert_eq!(app.flight.compare().map(|c| c.as_str()), Some("lee"));
    let second = app
        .flight
        .comparison()
        .and_then(|c| c.flight())
        .expect("Lee flies the paper's scenario");
    let t = app.flight.sim().time_secs();
    assert!(t > 1.0, "t = {t}");
    assert!(second.sim().time_secs() >= t, "the comparison keeps up");
    assert_eq!(
        app.flight.comparison_state().map(|s| s.sample.t),
        Some(app.flight.state().sample.t),
        "both report the same sample time"
    );
    assert!(
        h.query_by_label_contains("lee: |e1| = ").is_some(),
        "the status bar shows the comparison"
    );
    let image = h.render().expect("render");
    image
        .save(std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("rotorpath-app-compare.png"))
        .expect("save render");
    let lee = compare_px(&image);
    assert!(
        lee > 150 && none < 10,
        "the comparison's trail should appear: {lee} px with lee, {none} px without"
    );
}

#[test]
fn rotor_limits_switch_restarts_with_nonnegative_thrust() {
    let mut h = harness();
    h.run_steps(4);
    assert!(h.state().flight.rotor_limits().is_none());
    h.get_by_label("rotor limits").click();
    h.run_steps(12);
    let flight = &h.state().flight;
    assert!(
        flight.rotor_limits().is_some(),
        "the switch turns limits on"
    );
    assert!(
        flight.sim().time_secs() < 12.0 * 0.25,
        "the switch restarts the flight"
    );
    let min = flight
        .telemetry()
        .iter()
        .map(|s| s.thrust)
        .fold(f64::INFINITY, f64::min);
    assert!(
        flight.telemetry().len() > 10 && min >= 0.0,
        "T ≥ 0 with rotor limits [0, …]: min {min}"
    );
}

#[test]
fn a_lee_scenario_disables_the_papers_gains_and_offers_the_paper_to_compare() {
    let mut h = harness();
    let lee1 = rotorpath_core::scenario::presets()
        .into_iter()
        .find(|s| s.name.contains("case 1"))
        .expect("lee-case1 shipped");
    h.state_mut().flight.load(lee1).expect("Lee's case 1");
    h.run_steps(4);
    let k1 = h
        .get_all_by_label("k1")
        .find(|n| n.value().is_some())
        .expect("the k1 slider");
    assert!(
        k1.accesskit_node().is_disabled(),
        "k1 does not apply to Lee's controller"
    );
    h.get_by_label("compare with").click();
    h.run_steps(2);
    h.get_by_label("paper").click();
    h.run_steps(8);
    let flight = &h.state().flight;
    let c = flight.comparison().expect("a comparison");
    assert_eq!(c.contender().as_str(), "paper");
    assert!(
        c.flight().is_some(),
        "the paper's controller flies Lee's case 1: {:?}",
        c.reason()
    );
    // Stepped until it reaches the main vehicle's time: at most one of its own steps past it.
    let (tc, tm) = (
        c.flight().map(|f| f.sim().time_secs()).expect("flies"),
        flight.sim().time_secs(),
    );
    let largest = c.flight().map(|f| f.sim().max_step_secs()).expect("flies");
    assert!(
        tc >= tm && tc < tm + largest,
        "the comparison is at t = {tc} s, the main vehicle at {tm} s"
    );
}

// ---- Drawing, the vehicle, any screen (issue 11, items 6–8) ----

/// After a drawn frame the GPU holds the path's current segments and every sample of the
/// trail; more flying sends only the new samples (the path stays as it was).
#[test]
fn the_gpu_holds_the_path_once_and_the_trail_to_the_last_sample() {
    let mut h = harness();
    h.run_steps(4);
    h.render().expect("render");
    let app = h.state();
    let scene = app.scene.as_ref().expect("wgpu scene");
    let gpu = scene.gpu();
    let path_version = scene.path().version();
    assert_eq!(
        gpu.path_version, path_version,
        "the path's segments reached the GPU"
    );
    let t = app.flight.telemetry();
    assert_eq!(
        (gpu.trails[0].generation, gpu.trails[0].pushed),
        (t.generation(), t.pushed()),
        "the trail ring holds every sample"
    );
    let pushed = t.pushed();
    h.run_steps(4);
    h.render().expect("render");
    let app = h.state();
    let gpu = app.scene.as_ref().expect("scene").gpu();
    assert!(app.flight.telemetry().pushed() > pushed, "it flew on");
    assert_eq!(gpu.trails[0].pushed, app.flight.telemetry().pushed());
    assert_eq!(
        gpu.path_version, path_version,
        "the path was not sampled again"
    );
}

/// Space plays and pauses, r resets, s steps one dt.
#[test]
fn space_r_and_s_drive_the_flight() {
    let mut h = harness();
    h.run_steps(2);
    assert!(h.state().flight.is_running());
    h.key_press(egui::Key::Space);
    h.run_steps(1);
    assert!(!h.state().flight.is_running(), "space pauses");
    h.key_press(egui::Key::R);
    h.run_steps(1);
    assert_eq!(h.state().flight.sim().time_secs(), 0.0, "r resets");
    h.key_press(egui::Key::S);
    h.run_steps(1);
    // One dt of simulated time (dopri5 may take it in more than one step of its own).
    let (t, dt) = (
        h.state().flight.sim().time_secs(),
        h.state().flight.scenario().dt_secs,
    );
    let largest = h.state().flight.sim().max_step_secs();
    assert!(
        t >= dt && t < dt + largest,
        "s steps one dt = {dt} s (in steps up to {largest} s): t = {t} s"
    );
    assert!(!h.state().flight.is_running(), "s pauses");
    h.key_press(egui::Key::Space);
    h.run_steps(1);
    assert!(h.state().flight.is_running(), "space plays again");
}

/// Tab walks the controls: every button, switch and slider of the panel gets the focus.
#[test]
fn tab_reaches_every_control() {
    let mut h = harness();
    h.run_steps(2);
    let mut seen = Vec::new();
    for _ in 0..80 {
        h.key_press(egui::Key::Tab);
        h.run_steps(1);
        if let Some(n) = h
            .root()
            .children_recursive()
            .find(|n| n.accesskit_node().is_focused())
        {
            let label = n.accesskit_node().label().unwrap_or_default();
            if !seen.contains(&label) {
                seen.push(label);
            }
        }
    }
    for want in [
        "Pause",
        "Step",
        "Reset",
        "speed ×",
        "k1",
        "pmax",
        "rotor limits",
        "roll °",
        "View",
    ] {
        assert!(
            seen.iter().any(|l| l.contains(want)),
            "Tab never reached `{want}`; it reached {seen:?}"
        );
    }
}

/// At 390×844 the page shows one pane at a time: the scene (with the vehicle), the plots,
/// the controls.
#[test]
fn a_phone_gets_the_scene_plots_and_controls_one_at_a_time() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(390.0, 844.0))
        .wgpu()
        .build_eframe(|cc| RotorApp::with_depth(cc, None));
    h.run_steps(4);
    let image = h.render().expect("render");
    let rotor = count(&image, |r, g, b| {
        let (r, g, b) = (f32::from(r), f32::from(g), f32::from(b));
        r > 100.0 && g > 0.33 * r && g < 0.55 * r && b < 0.2 * r
    });
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    image
        .save(dir.join("rotorpath-app-phone.png"))
        .expect("save");
    assert!(rotor > 15, "the vehicle should show on a phone: {rotor} px");
    assert!(
        h.query_by_label("Reset").is_none(),
        "controls hidden behind their tab"
    );
    h.get_by_label("Controls").click();
    h.run_steps(2);
    assert!(
        h.query_by_label("Reset").is_some(),
        "the Controls tab shows them"
    );
    h.get_by_label(WHY).click();
    h.run_steps(2);
    assert!(
        h.query_by_label_contains("thrust: T").is_some(),
        "the Controls tab has the why-it-converges panel too"
    );
    h.get_by_label("Plots").click();
    h.run_steps(2);
    let image = h.render().expect("render");
    let v4 = count(&image, |r, g, b| {
        r.abs_diff(230) < 30 && g.abs_diff(60) < 35 && b.abs_diff(230) < 30
    });
    assert!(v4 > 30, "the Plots tab shows the V4 plot: {v4} px");
}

/// The paper's flight shows its checks in the controls, the first one passed at t = 0.
#[test]
fn the_papers_checks_are_ticked_in_the_panel() {
    let mut h = harness();
    h.run_steps(2);
    assert!(
        h.query_by_label_contains("T(0) < 0 while Td(0) > 0")
            .is_some(),
        "the checks panel shows for the paper's scenario"
    );
    assert!(
        h.query_all_by_label("pass").next().is_some(),
        "T(0) < 0 while Td(0) > 0 is passed from the first sample"
    );
    // What was seen is the check's hover text (asked for only while hovered), and the status
    // bar's numbers say what they are.
    assert!(h.query_by_label_contains("T(0) = ").is_none());
    h.get_by_label_contains("T(0) < 0 while Td(0) > 0").hover();
    h.run_steps(8);
    assert!(
        h.query_by_label_contains("T(0) = ").is_some(),
        "hovering the check shows T(0) and Td(0)"
    );
    h.get_by_label_contains("|e1| = ").hover();
    h.run_steps(8);
    assert!(
        h.query_by_label_contains("Position error e1").is_some(),
        "hovering the status bar's |e1| says what it is"
    );
    let lee1 = rotorpath_app::app::presets()
        .iter()
        .find(|s| s.name.contains("Lee"))
        .cloned()
        .expect("a Lee preset");
    let loaded = h.state_mut().flight.load(lee1);
    assert!(loaded.is_ok());
    h.run_steps(2);
    assert!(
        h.query_by_label_contains("T(0) < 0 while Td(0) > 0")
            .is_none(),
        "no paper checks on Lee's scenario"
    );
}

/// The share and export row: CSV before any flight is a message, after steps the CLI's CSV;
/// TOML is the scenario; "copy link" gives a link that opens the same scenario.
#[test]
fn share_and_export_buttons() {
    let mut h = harness();
    h.run_steps(1);
    h.get_by_label("Pause").click();
    h.run_steps(1);
    h.get_by_label("Reset").click();
    h.run_steps(1);
    h.get_by_label("CSV").click();
    h.run_steps(2);
    assert!(h.state().last_export.is_none(), "a CSV before any flight");
    assert!(
        h.query_by_label_contains("export: nothing flown yet")
            .is_some(),
        "the status bar should say why nothing was exported"
    );

    h.state_mut().flight.step_n(300);
    h.get_by_label("CSV").click();
    h.run_steps(2);
    let csv = h
        .state()
        .last_export
        .clone()
        .expect("a CSV after 300 steps");
    let text = String::from_utf8(csv.bytes).expect("UTF-8");
    assert!(
        text.starts_with(rotorpath_core::csv::HEADER),
        "header first"
    );
    assert_eq!(
        text.lines().count(),
        1 + 31,
        "header and rows t = 0 … 0.3 s"
    );
    assert!(
        h.query_by_label_contains("exported 31 rows").is_some(),
        "the status bar should say what was exported"
    );

    h.get_by_label("TOML").click();
    h.run_steps(2);
    let toml = h.state().last_export.clone().expect("the TOML");
    assert_eq!(toml.file_name, "cdc-2009-section-v.toml");
    assert_eq!(
        String::from_utf8(toml.bytes).expect("UTF-8"),
        h.state().flight.scenario_toml()
    );

    h.state_mut().flight.set_param("k2", 2.5).expect("k2");
    h.get_by_label("copy link").click();
    h.run_steps(2);
    assert!(h.query_by_label_contains("link copied").is_some());
    let fragment = h.state().link_fragment();
    let link = rotorpath_app::share::parse(&fragment).expect("the copied link parses");
    assert_eq!(link.scenario.gains.k2, 2.5, "the live edit is in the link");
}

// ---- The real world in the scene (issue 12, items 6–7) ----

/// Pixels of the scenario's ground plane: its fill (70, 58, 42) and its lines (150, 125, 90),
/// drawn unlit by the grid shader.
fn ground_px(image: &image::RgbaImage) -> usize {
    count(image, |r, g, b| {
        let near =
            |c: (u8, u8, u8)| r.abs_diff(c.0) < 6 && g.abs_diff(c.1) < 6 && b.abs_diff(c.2) < 6;
        near((70, 58, 42)) || near((150, 125, 90))
    })
}

/// The ground plane is drawn (through the real grid shader) only when the scenario has a
/// ground, and the wind shows in the status bar; both go when they are set back to zero.
#[test]
fn the_ground_and_the_wind_show_in_the_scene_only_when_set() {
    let mut h = harness();
    h.state_mut().view.show_plots = false;
    h.run_steps(4);
    let calm = ground_px(&h.render().expect("render"));
    assert!(
        h.query_by_label_contains(" m/s toward ").is_none(),
        "no wind, no label"
    );

    for (name, value) in [
        ("ground_clearance", 15.0),
        ("wind_speed", 6.0),
        ("drag", 0.4),
    ] {
        h.state_mut().flight.set_param(name, value).expect(name);
    }
    h.run_steps(4);
    let image = h.render().expect("render");
    image
        .save(std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("rotorpath-app-ground.png"))
        .expect("save render");
    let ground = ground_px(&image);
    let scene = h.state().scene.as_ref().expect("wgpu scene");
    let (arrow, version) = scene.wind();
    assert!(
        arrow.is_some() && scene.gpu().wind_version == version,
        "the wind arrow's mesh reached the GPU"
    );
    assert!(
        h.query_by_label_contains("wind 6.00 m/s toward 0°")
            .is_some(),
        "the status bar names the wind"
    );
    assert!(
        ground > 20_000 && calm == 0,
        "the ground plane should fill the scene's lower part: {ground} px with a ground, {calm} px without"
    );

    h.state_mut()
        .flight
        .set_param("ground_clearance", 0.0)
        .expect("off");
    h.run_steps(2);
    let off = ground_px(&h.render().expect("render"));
    assert_eq!(off, 0, "the plane goes with the ground");
}

/// A PNG export asked for while paused keeps frames coming until its screenshot lands: the
/// browser reads the frame back asynchronously, and on Firefox's WebGL2 the read completes only
/// in a later frame, which nothing else asks for while paused (the export then waited for the
/// next mouse move). With [`NoReadBack`] the screenshot never lands.
#[test]
fn png_export_keeps_frames_coming_until_its_screenshot() {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .renderer(NoReadBack)
        .build_eframe(|cc| RotorApp::with_depth(cc, None));
    h.run_steps(1);
    h.get_by_label("Pause").click();
    h.run_steps(2);
    h.state_mut().flight.step_n(300);
    h.run_steps(2);
    assert!(
        !h.ctx.has_requested_repaint(),
        "a paused page with nothing to do should not ask for frames"
    );
    h.state_mut()
        .export(rotorpath_app::app::ExportKind::Png)
        .expect("a PNG export is accepted while the plots show");
    for frame in 1..=5 {
        h.step();
        assert!(
            h.ctx.has_requested_repaint(),
            "frame {frame} after the export: the app should ask for another frame while the \
             screenshot has not arrived"
        );
    }
    assert!(
        h.query_by_label_contains("exporting the plots").is_some(),
        "the status bar should say the export is under way"
    );
}

/// A renderer whose frames are never read back, so that a screenshot the app asks for never
/// arrives: a browser's asynchronous read-back that has not landed yet.
struct NoReadBack;

impl egui_kittest::TestRenderer for NoReadBack {
    fn handle_delta(&mut self, delta: &mut egui::TexturesDelta) {
        delta.clear();
    }

    fn render(
        &mut self,
        _ctx: &egui::Context,
        _output: &egui::FullOutput,
    ) -> Result<image::RgbaImage, String> {
        Err("not read back yet".to_owned())
    }
}

// ---- Why it converges, and Lee's reproductions (issue 11, items 3 and 4) ----

const WHY: &str = "Why it converges (V4, (20))";

/// Every text the UI shows has its glyphs in the fonts egui draws with (no tofu boxes).
fn assert_glyphs(h: &Harness<'static, RotorApp>) {
    let labels: Vec<String> = h
        .root()
        .children_recursive()
        .filter_map(|n| n.accesskit_node().label())
        .collect();
    let font = egui::FontId::proportional(14.0);
    let mono = egui::FontId::monospace(14.0);
    for text in &labels {
        let ok = h
            .ctx
            .fonts_mut(|f| f.has_glyphs(&font, text) || f.has_glyphs(&mono, text));
        let missing: String = text
            .chars()
            .filter(|c| !h.ctx.fonts_mut(|f| f.has_glyph(&font, *c)))
            .collect();
        assert!(ok, "no glyph for {missing:?} in {text:?}");
    }
}

/// The panel at known states of the paper's run: upside down at t = 0 (σ caps e1, T < 0,
/// V4 makes no claim far away) and on the path at 8 s (σ linear, T > 0, V4 decreasing).
#[test]
fn the_why_panel_reads_the_papers_run_at_known_states() {
    let mut h = harness();
    h.state_mut().flight.pause();
    h.state_mut().flight.reset();
    h.run_steps(1);
    h.get_by_label(WHY).click();
    h.run_steps(2);
    assert_eq!(h.state().flight.sim().time_secs(), 0.0);
    for want in [
        "saturation: active, |σ(e1)| < |e1|",
        "thrust: T < 0, r3 points away from r3d (pushes toward the belly)",
        "−k1 e1·σ(e1)",
        "no sign: positive now",
        "so dV4/dt ≤ 0 here",
        "timing law now: tracking dγ_d/dt (outside the bump)",
    ] {
        assert!(
            h.query_by_label_contains(want).is_some(),
            "at t = 0 the panel should say {want:?}"
        );
    }
    assert!(h.query_by_label_contains("thrust: T > 0").is_none());
    assert_glyphs(&h);

    // Hovering an equation number says what the equation is.
    h.get_by_label("(20)").hover();
    h.run_steps(8);
    assert!(
        h.query_by_label_contains("only k1 e1·e2 has no sign")
            .is_some(),
        "hovering (20) should explain it"
    );
    // And every number the panel shows on this path ((24) and (29) are the climb's).
    let mut hovered = 0;
    for (number, text) in rotorpath_app::ui::why::EQUATIONS {
        // (28) shows twice: the condition and the regime now; hover the first.
        match h.query_all_by_label(number).next() {
            Some(node) => node.hover(),
            None => continue,
        }
        h.run_steps(4);
        let head: String = text.chars().take(40).collect();
        assert!(
            h.query_by_label_contains(&head).is_some(),
            "hovering {number} should show {head:?}…"
        );
        hovered += 1;
    }
    assert_eq!(hovered, 9, "(12) (14) (17) (18) (20) (21) (23) (28) Thm 1");

    // On the path at 8 s.
    h.state_mut().flight.step_n(8000);
    h.run_steps(2);
    let t = h.state().flight.sim().time_secs();
    assert!((7.99..8.02).contains(&t), "t = {t}");
    for want in [
        "saturation: off, |σ(e1)| ≥ |e1|",
        "thrust: T > 0, lifts",
        "so dV4/dt ≤ 0 here",
        "V4: decreasing",
    ] {
        assert!(
            h.query_by_label_contains(want).is_some(),
            "at t = {t} s the panel should say {want:?}"
        );
    }
    assert!(h.query_by_label_contains("thrust: T < 0").is_none());
    assert!(
        h.query_by_label("NaN").is_none() && h.query_by_label_contains("inf").is_none(),
        "never NaN on screen"
    );

    // Thrown at 30 m/s: |e2| beyond |σ(e1)| while |e1| > pmax − 1, so neither condition holds.
    let thrown = h
        .state_mut()
        .flight
        .edit_start(|s| s.initial.velocity_body = [30.0, 0.0, 0.0]);
    assert!(thrown.is_ok(), "{thrown:?}");
    h.run_steps(2);
    assert!(
        h.query_by_label_contains("neither holds").is_some(),
        "a fast start is outside both conditions"
    );
}

/// Lee's case 2 chosen from the preset menu while paused: it loads, paused at t = 0, with its
/// checks (the start's two passed, the rest waiting) and the panel on Ψ; flown on, the checks
/// tick as the flight passes them.
#[test]
fn lees_case_2_chosen_while_paused_loads_with_its_checks_and_psi() {
    let mut h = harness();
    h.run_steps(4);
    h.get_by_label("Pause").click();
    h.run_steps(1);
    let speed = h.state().flight.speed();
    h.get_by_label("preset").click();
    h.run_steps(2);
    // The menu's last entry, clicked with the pointer: the menu shows every preset.
    h.get_by_label("Lee 2010, case 2 (recovery from upside down)")
        .click();
    h.run_steps(2);
    let flight = &h.state().flight;
    assert!(flight.is_lee(), "Lee's case 2 loaded");
    assert!(!flight.is_running(), "still paused");
    assert_eq!(flight.sim().time_secs(), 0.0);
    assert_eq!(flight.speed(), speed, "the speed is kept");
    assert!(h.state().message.is_none(), "{:?}", h.state().message);
    assert!(
        h.query_by_label_contains("Reproduces Lee 2010? (case 2")
            .is_some(),
        "Lee's case 2 shows its checks"
    );
    assert!(
        h.query_by_label_contains("T(0) < 0 while Td(0) > 0")
            .is_none()
    );
    assert_eq!(
        h.query_all_by_label("pass").count(),
        2,
        "Ψ(0) and f(0) pass at t = 0, the rest wait"
    );
    h.get_by_label(WHY).click();
    h.run_steps(2);
    assert!(
        h.query_by_label_contains("This panel explains the paper's controller")
            .is_some()
    );
    assert!(h.query_by_label_contains("Ψ = ½ tr(I − Rc'R) =").is_some());
    assert!(h.query_by_label_contains("thrust: f < 0").is_some());
    assert_glyphs(&h);

    h.state_mut().flight.step_n(2200);
    h.run_steps(2);
    assert_eq!(
        h.query_all_by_label("pass").count(),
        3,
        "by 2.2 s Ψ < 0.01 from 1.98 s has passed too"
    );
}

/// Lee's case 1 flown through 10 s ticks every one of its checks.
#[test]
fn lees_case_1_ticks_every_check_by_ten_seconds() {
    let mut h = harness();
    let lee1 = rotorpath_app::app::presets()
        .iter()
        .find(|s| s.name.contains("case 1"))
        .cloned()
        .expect("lee-case1 shipped");
    h.state_mut().flight.pause();
    h.state_mut().flight.load(lee1).expect("loads");
    h.state_mut().flight.step_n(10_050);
    h.run_steps(2);
    assert_eq!(
        h.query_all_by_label("pass").count(),
        5,
        "all five checks pass"
    );
    assert!(h.query_by_label("FAIL").is_none());
    assert!(
        h.query_by_label_contains("Reproduces Lee 2010? (case 1")
            .is_some()
    );
}

/// Thrown upward past a horizontal line (`assets/results/integrator/bump-start.toml`, the
/// start of the core's tests/it/integrator.rs), the timing law (28) is in its bump: the panel says
/// so while the core's timing state does.
#[test]
fn the_why_panel_shows_the_timing_laws_bump_when_it_acts() {
    use rotorpath_core::control::AnyController;
    let s = rotorpath_core::Scenario::from_toml_str(include_str!(
        "../../../assets/results/integrator/bump-start.toml"
    ))
    .expect("the bump start parses");
    let mut h = harness();
    h.state_mut().flight.pause();
    h.state_mut().flight.load(s).expect("the bump start loads");
    h.run_steps(1);
    h.get_by_label(WHY).click();
    let bump = |h: &Harness<'static, RotorApp>| {
        let sim = h.state().flight.sim();
        let AnyController::Paper(c) = sim.controller() else {
            panic!("the paper's controller");
        };
        c.timing_state(&sim.controller_input())
            .expect("defined")
            .bump
    };
    let mut steps = 0;
    while bump(&h) < 1e-3 && steps < 2000 {
        h.state_mut().flight.step_n(1);
        steps += 1;
    }
    assert!(bump(&h) >= 1e-3, "the bump never acted in {steps} steps");
    h.run_steps(2);
    assert!(
        h.query_by_label_contains("timing law now: bump active")
            .is_some(),
        "at t = {} s (Ψε = {}) the panel should say the bump acts",
        h.state().flight.sim().time_secs(),
        bump(&h)
    );
    assert_glyphs(&h);
}

/// The large backgrounds are drawn by the page's own one-colour pipelines, not by egui's
/// shader (render/fill.rs; on SwiftShader egui's costs over 10× as much a pixel): the scene's
/// backdrop and every plot's background must still be there, in their colours.
#[test]
fn the_scene_and_every_plot_keep_their_backgrounds() {
    let mut h = harness();
    h.run_steps(4);
    let image = h.render().expect("render");
    let plots = h.state().plots_rect().expect("the plots are shown");
    let bg = egui::Visuals::dark().extreme_bg_color.to_array();
    let (mut plot_bg, mut scene_bg) = (0usize, 0usize);
    for (x, y, p) in image.enumerate_pixels() {
        let inside = plots.contains(egui::pos2(x as f32 + 0.5, y as f32 + 0.5));
        if inside && p.0 == bg {
            plot_bg += 1;
        }
        // render/frame.rs BACKGROUND, (14, 16, 20).
        if !inside && p.0 == [14, 16, 20, 255] {
            scene_bg += 1;
        }
    }
    let share = plot_bg as f32 / plots.area();
    assert!(
        share > 0.4,
        "the plots' background (extreme_bg_color) should cover most of the plots panel: {:.0} %",
        share * 100.0
    );
    assert!(
        scene_bg > 200_000,
        "the scene's backdrop should fill the 3D view: {scene_bg} px"
    );
}

/// The ensemble in the native window: the Ensemble button opens its window, Start flies its
/// vehicles on the native threads (the same `Part` the page's workers run) to the end, they
/// are drawn in the scene (converged: green), the file is the sweep's, and a vehicle flown as
/// the main flight becomes the flight.
#[test]
fn the_ensemble_window_flies_its_vehicles_natively_and_draws_them() {
    use rotorpath_app::ensemble::EnsembleSettings;
    let mut h = harness();
    h.run_steps(2);
    h.get_by_label("Pause").click();
    h.get_by_label("Ensemble").click();
    h.run_steps(2);
    assert!(
        h.state().ensemble.open,
        "the Ensemble button opens the window"
    );
    h.state_mut().ensemble.settings = EnsembleSettings {
        sweep: rotorpath_core::sweep::Options {
            runs: 24,
            seed: 3,
            time_limit_secs: 20.0,
            ..rotorpath_core::sweep::Options::default()
        },
        playback: 16.0,
        ..EnsembleSettings::default()
    };
    h.get_by_label("Start").click();
    let started = std::time::Instant::now();
    while !h
        .state()
        .ensemble
        .run
        .as_ref()
        .is_some_and(rotorpath_app::ensemble::EnsembleRun::is_complete)
    {
        h.run_steps(1);
        std::thread::sleep(std::time::Duration::from_millis(20));
        assert!(
            started.elapsed().as_secs() < 120,
            "the native ensemble never completed: {:?}",
            h.state()
                .ensemble
                .run
                .as_ref()
                .map(|r| (r.tally(), r.error.clone()))
        );
    }
    let run = h.state().ensemble.run.as_ref().expect("a run");
    assert_eq!(run.tally().converged, 24, "{:?}", run.tally());
    let sweep = rotorpath_core::sweep::Sweep::new(
        h.state().flight.scenario().clone(),
        run.settings.sweep.clone(),
    )
    .expect("the sweep");
    let outcomes: Vec<_> = (0..24).map(|i| sweep.run(i).expect("run").1).collect();
    assert_eq!(
        run.csv().as_deref(),
        Some(sweep.file(None, &outcomes).as_str()),
        "the native ensemble's file is the sweep's"
    );
    let green = |h: &mut Harness<'static, RotorApp>| {
        h.run_steps(2);
        let image = h.render().expect("renders");
        count(&image, |r, g, b| {
            let (r, g, b) = (f32::from(r), f32::from(g), f32::from(b));
            g > 60.0 && r > 0.2 * g && r < 0.45 * g && b > 0.4 * g && b < 0.62 * g
        })
    };
    let shown = green(&mut h);
    h.state_mut().ensemble.show = false;
    let hidden = green(&mut h);
    h.state_mut().ensemble.show = true;
    assert!(
        shown > hidden + 100,
        "the converged vehicles should be drawn green: {shown} px shown, {hidden} hidden"
    );
    h.state_mut()
        .fly_ensemble_vehicle(7)
        .expect("vehicle 7 flies");
    h.run_steps(1);
    assert!(
        h.state().flight.scenario().name.contains("sweep run 7 "),
        "{}",
        h.state().flight.scenario().name
    );
    assert!(
        h.state_mut().fly_ensemble_vehicle(99).is_err(),
        "no vehicle 99"
    );
}
