//! The ensemble's plots: the bins, the median and worst run, the raster's pixels, the
//! overlays' place, and both widgets drawn headless.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use super::{E1Raster, bin_counts, median_and_worst, screen_points};
use egui::Color32;

#[test]
fn bins_hold_their_left_end_and_the_last_its_right_end_too() {
    // Width 2.5 s: [0, 2.5), [2.5, 5), [5, 7.5), [7.5, 10].
    assert_eq!(
        bin_counts(&[0.0, 2.4999, 2.5, 5.0, 7.49, 7.5, 10.0], 10.0, 4),
        [2, 1, 2, 2]
    );
}

#[test]
fn values_outside_go_to_the_end_bins_and_non_finite_ones_nowhere() {
    assert_eq!(
        bin_counts(
            &[
                -3.0,
                -0.0,
                10.5,
                1e300,
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY
            ],
            10.0,
            4
        ),
        [2, 0, 0, 2]
    );
    assert_eq!(bin_counts(&[], 10.0, 3), [0, 0, 0]);
    assert!(bin_counts(&[1.0], 10.0, 0).is_empty());
    assert_eq!(bin_counts(&[1.0, 50.0], 10.0, 1), [2]);
    assert_eq!(bin_counts(&[1.0, 5.0], 0.0, 2), [2, 0], "no range");
}

#[test]
fn the_median_is_over_the_runs_present_and_the_worst_the_largest_last_value() {
    let a: &[[f64; 2]] = &[[0.0, 1.0], [0.1, 2.0], [0.2, 3.0], [0.3, 0.5]];
    let b: &[[f64; 2]] = &[[0.0, 5.0], [0.1, 4.0]];
    let c: &[[f64; 2]] = &[[0.0, 3.0], [0.1, 6.0], [0.2, 1.0]];
    let (median, worst) = median_and_worst(&[a, b, c]);
    assert_eq!(
        median,
        [[0.0, 3.0], [0.1, 4.0], [0.2, 2.0], [0.3, 0.5]],
        "3 runs, 3, 2 (mean of the middle two), 1"
    );
    // Last values: a 0.5 at 0.3 s, b 4.0 at 0.1 s (ended), c 1.0 at 0.2 s.
    assert_eq!(worst, b);
    let (median, worst) = median_and_worst(&[]);
    assert!(median.is_empty() && worst.is_empty());
    let empty: &[[f64; 2]] = &[];
    assert_eq!(median_and_worst(&[empty, c]).1, c);
}

#[test]
fn a_nan_is_no_median_sample_but_the_worst_end() {
    let a: &[[f64; 2]] = &[[0.0, 1.0], [0.1, f64::NAN]];
    let b: &[[f64; 2]] = &[[0.0, 3.0], [0.1, 1e9]];
    let (median, worst) = median_and_worst(&[b, a]);
    assert_eq!(median, [[0.0, 2.0], [0.1, 1e9]]);
    assert_eq!(worst.len(), 2);
    assert!(worst[1][1].is_nan(), "the NaN run is the worst: {worst:?}");
}

/// 100 × 40 pixels over 10 s and ‖e1‖ in [1e-3, 10] m: 10 px a second, 10 rows a decade.
fn raster() -> E1Raster {
    E1Raster::new(10.0, 1e-3, 10.0, 100, 40)
}

fn lit(r: &E1Raster) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for y in 0..r.height {
        for x in 0..r.width {
            if r.pixel(x, y)[3] > 0 {
                out.push((x, y));
            }
        }
    }
    out
}

fn rows_of(r: &E1Raster) -> Vec<usize> {
    let mut rows: Vec<usize> = lit(r).into_iter().map(|p| p.1).collect();
    rows.dedup();
    rows.sort_unstable();
    rows.dedup();
    rows
}

#[test]
fn a_segment_lands_on_the_row_and_columns_the_log_scale_says() {
    let mut r = raster();
    // ‖e1‖ = 1 m is 1 decade under the top (10 m): row 10's centre is 10.5 rows down, so
    // aim there: 10^(1 − 10.5/10) m.
    let e = 10f64.powf(1.0 - 10.5 / 10.0);
    r.segment(2.05, e, 4.05, e, Color32::WHITE);
    let px = lit(&r);
    assert_eq!(px.len(), 20, "{px:?}");
    assert!(px.iter().all(|&(_, y)| y == 10), "{px:?}");
    let cols: Vec<usize> = px.iter().map(|p| p.0).collect();
    assert_eq!(cols, (20..40).collect::<Vec<_>>(), "t 2–4 s: columns 20–39");
    assert_eq!(r.pixel(25, 10), [255; 4], "full cover, white");

    // At exactly 1 m (the boundary of rows 9 and 10) the line is split between them.
    let mut r = raster();
    r.segment(2.05, 1.0, 4.05, 1.0, Color32::WHITE);
    assert_eq!(rows_of(&r), [9, 10]);
    let (a, b) = (r.pixel(30, 9)[3], r.pixel(30, 10)[3]);
    assert!(a.abs_diff(b) <= 2 && a > 120, "split {a} / {b}");
}

#[test]
fn overlapping_segments_add_up_and_saturate() {
    let mut r = raster();
    let e = 10f64.powf(1.0 - 20.5 / 10.0);
    let dim = Color32::from_rgba_premultiplied(40, 20, 0, 50);
    r.segment(1.05, e, 3.05, e, dim);
    r.segment(1.05, e, 3.05, e, dim);
    assert_eq!(r.pixel(15, 20), [80, 40, 0, 100]);
    for _ in 0..10 {
        r.segment(1.05, e, 3.05, e, dim);
    }
    assert_eq!(r.pixel(15, 20), [255, 240, 0, 255]);
}

#[test]
fn a_steep_segment_lights_one_pixel_a_row() {
    let mut r = raster();
    // From 10 m (top) to 1e-3 m (bottom) within a column.
    r.segment(5.05, 10.0, 5.05, 1e-3, Color32::WHITE);
    let px = lit(&r);
    assert_eq!(rows_of(&r), (0..39).collect::<Vec<_>>(), "{px:?}");
    assert!(px.iter().all(|&(x, _)| x == 50), "{px:?}");
}

#[test]
fn values_outside_the_range_are_clamped_and_invalid_ones_skipped() {
    let mut r = raster();
    r.segment(1.05, 1e6, 2.05, 1e3, Color32::WHITE);
    assert_eq!(rows_of(&r), [0], "above e1_max: the top row");
    let mut r = raster();
    r.segment(1.05, 1e-9, 2.05, 1e-5, Color32::WHITE);
    assert_eq!(rows_of(&r), [39], "below e1_min: the bottom row");
    let mut r = raster();
    for (t0, e0, t1, e1) in [
        (1.0, f64::NAN, 2.0, 1.0),
        (1.0, 1.0, 2.0, f64::NAN),
        (1.0, 0.0, 2.0, 1.0),
        (1.0, 1.0, 2.0, -1.0),
        (1.0, f64::INFINITY, 2.0, 1.0),
        (f64::NAN, 1.0, 2.0, 1.0),
        (1.0, 1.0, f64::INFINITY, 1.0),
        (-5.0, 1.0, -1.0, 1.0),
        (11.0, 1.0, 12.0, 1.0),
    ] {
        r.segment(t0, e0, t1, e1, Color32::WHITE);
    }
    assert!(lit(&r).is_empty(), "{:?}", lit(&r));
    assert_eq!(r.dirty, None, "nothing to upload");
    // Half out in time: cut at t_max.
    r.segment(9.05, 1.0, 12.05, 1.0, Color32::WHITE);
    let cols: Vec<usize> = lit(&r).iter().map(|p| p.0).collect();
    assert_eq!(cols.iter().min(), Some(&90));
    assert_eq!(
        cols.iter().max(),
        Some(&98),
        "up to, not including, the end"
    );
}

#[test]
fn clear_empties_the_image_and_the_overlays() {
    let mut r = raster();
    r.segment(1.05, 1.0, 8.05, 0.01, Color32::WHITE);
    r.set_overlays(vec![[0.0, 1.0], [1.0, 0.5]], vec![[0.0, 2.0]]);
    assert!(!lit(&r).is_empty());
    r.clear();
    assert!(lit(&r).is_empty());
    assert!(r.tiles.iter().all(|t| !t));
    assert!(r.median.is_empty() && r.worst.is_empty());
    assert_eq!(r.dirty, Some([0, 0, 100, 40]), "the whole image to upload");
}

#[test]
fn only_the_changed_rectangle_is_marked_and_only_drawn_tiles_are_painted() {
    let mut r = raster();
    let e = 10f64.powf(1.0 - 10.5 / 10.0);
    r.segment(2.05, e, 4.05, e, Color32::WHITE);
    assert_eq!(r.dirty, Some([20, 10, 40, 11]));
    // Tiles 16 px: columns 20–39 are tiles 1 and 2 of tile row 0.
    let rect = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(100.0, 40.0));
    let mesh = r.mesh(egui::TextureId::default(), rect);
    assert_eq!(mesh.vertices.len(), 4, "one rectangle");
    let xs: Vec<f32> = mesh.vertices.iter().map(|v| v.pos.x).collect();
    assert_eq!(xs.iter().copied().fold(f32::INFINITY, f32::min), 16.0);
    assert_eq!(xs.iter().copied().fold(0.0, f32::max), 48.0);
}

#[test]
fn overlays_keep_only_what_a_log_axis_can_show() {
    let mut r = raster();
    r.set_overlays(
        vec![
            [0.0, 1.0],
            [1.0, 0.0],
            [2.0, f64::NAN],
            [f64::NAN, 1.0],
            [3.0, 100.0],
        ],
        vec![[0.0, -1.0]],
    );
    assert_eq!(r.median, [[0.0, 0.0], [3.0, 2.0]]);
    assert!(r.worst.is_empty());
}

/// Both widgets run in a headless egui context, empty and full, twice (the second frame
/// uploads only what changed).
#[test]
fn the_widgets_draw_headless_empty_and_full() {
    let ctx = egui::Context::default();
    let mut r = E1Raster::new(20.0, 1e-4, 10.0, 300, 150);
    // The positions of the raster's texture updates in a frame (None: the whole image).
    let frame = |r: &mut E1Raster, values: &[f64]| -> Vec<Option<[usize; 2]>> {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(800.0, 600.0),
            )),
            ..Default::default()
        };
        let mut out = ctx.run_ui(input, |ui| {
            r.show(ui, egui::vec2(400.0, 200.0));
            super::histogram(ui, values, 64, 20.0, 20, egui::vec2(400.0, 150.0));
        });
        assert!(!out.shapes.is_empty());
        let id = r.texture.as_ref().expect("uploaded").id();
        let ours = out
            .textures_delta
            .set
            .get(&id)
            .map(|deltas| deltas.iter().map(|d| d.pos).collect())
            .unwrap_or_default();
        // (A delta must be cleared, egui's check that it reached a renderer.)
        out.textures_delta.clear();
        ours
    };
    let first = frame(&mut r, &[]);
    assert_eq!(first, [None], "the whole image the first time");
    for run in 0..64 {
        let e0 = 10f64.powf(-f64::from(run) / 16.0);
        r.segment(1.0, e0, 1.1, e0 * 0.9, Color32::from_rgb(90, 205, 90));
    }
    let histories: Vec<Vec<[f64; 2]>> = (0..64)
        .map(|k| {
            (0..10)
                .map(|i| [f64::from(i), f64::from(k + 1) * 0.01])
                .collect()
        })
        .collect();
    let refs: Vec<&[[f64; 2]]> = histories.iter().map(Vec::as_slice).collect();
    let (median, worst) = median_and_worst(&refs);
    r.set_overlays(median, worst);
    let values: Vec<f64> = (0..64).map(|k| f64::from(k) * 0.3).collect();
    let second = frame(&mut r, &values);
    // From the first segment's start: t 1 s is column 15 of 300 over 20 s, ‖e1‖ 1 m the
    // rows 29 and 30 (1 decade down of 5 in 150 rows).
    assert_eq!(second, [Some([15, 29])], "one partial upload");
    let third = frame(&mut r, &values);
    assert!(third.is_empty(), "nothing new, nothing uploaded");
}

/// The cost of [`E1Raster::segment`]: 1,024 runs × 600 ticks over a 600 × 300 image
/// (`cargo test -p rotorpath-app --lib segment_cost -- --ignored --nocapture`, with
/// `--config 'profile.dev.package.rotorpath-app.opt-level=3'` for an optimised number).
#[cfg(not(target_arch = "wasm32"))]
#[test]
#[ignore = "a measurement, not a check"]
fn segment_cost() {
    let (runs, ticks, t_max) = (1024, 600, 20.0);
    let mut r = E1Raster::new(t_max, 1e-4, 10.0, 600, 300);
    let dt = t_max / f64::from(ticks);
    // Each run decays from its own start, wobbling.
    let e1 = |run: u32, tick: u32| {
        let t = f64::from(tick) * dt;
        let e0 = 0.1 + 4.0 * f64::from(run) / f64::from(runs);
        e0 * (-t * (0.2 + 0.01 * f64::from(run % 37))).exp() * (1.2 + (t * 3.0).sin())
    };
    let color = Color32::from_rgb(90, 205, 90).gamma_multiply(0.1);
    // The data first: only the segments are timed.
    let e: Vec<Vec<f64>> = (0..=ticks)
        .map(|tick| (0..runs).map(|run| e1(run, tick)).collect())
        .collect();
    let start = std::time::Instant::now();
    for tick in 1..=ticks {
        let (t0, t1) = (f64::from(tick - 1) * dt, f64::from(tick) * dt);
        let (before, now) = (&e[tick as usize - 1], &e[tick as usize]);
        for run in 0..runs as usize {
            r.segment(t0, before[run], t1, now[run], color);
        }
    }
    let elapsed = start.elapsed();
    let n = f64::from(runs * ticks);
    println!(
        "{} segments in {:.1} ms: {:.0} ns a segment, {:.3} ms a tick of {runs} runs",
        runs * ticks,
        elapsed.as_secs_f64() * 1e3,
        elapsed.as_secs_f64() * 1e9 / n,
        elapsed.as_secs_f64() * 1e3 / f64::from(ticks)
    );
    assert!(!lit(&r).is_empty());
}

#[test]
fn the_overlays_land_where_their_e1_is_on_the_log_axis() {
    let mut r = E1Raster::new(20.0, 1e-3, 100.0, 100, 50);
    r.set_overlays(vec![[0.0, 10.0], [10.0, 0.01]], vec![]);
    let frame = egui::Rect::from_min_size(egui::pos2(0.0, 0.0), egui::vec2(200.0, 100.0));
    let p = screen_points(&r.median, frame, 20.0, (r.log_min, r.log_max));
    // 10 m is 4 of the 5 decades up; 1 cm one of them; t = 10 s half across.
    assert!((p[0].y - 20.0).abs() < 1e-3, "10 m at y {}", p[0].y);
    assert!(
        (p[1].y - 80.0).abs() < 1e-3 && (p[1].x - 100.0).abs() < 1e-3,
        "{:?}",
        p[1]
    );
}
