//! Plots of an ensemble (N runs of one scenario from different starts, in lock-step time):
//! every run's ‖e1‖ in one raster ([`E1Raster`]), and the convergence times as a histogram
//! that fills in as runs converge ([`histogram`]).
//!
//! 1,024 polylines of hundreds of points each are too many for egui every frame, so the runs'
//! ‖e1‖ are rasterised on the CPU, a segment per run per tick, into an image uploaded only
//! where it changed; only the median and the worst run are ordinary plot lines.

use egui::{Color32, Mesh, Rect, Shape, TextureHandle, TextureOptions, Ui, pos2};

/// The median run's line over the raster.
pub const MEDIAN_COLOR: Color32 = Color32::from_rgb(235, 235, 235);
/// The worst run's line over the raster: violet, apart from the runs' own amber, green, grey
/// and red, and from the scene's colours the end-to-end test counts.
pub const WORST_COLOR: Color32 = Color32::from_rgb(190, 120, 255);
/// The histogram's bars.
const BAR_COLOR: Color32 = Color32::from_rgb(90, 150, 255);

/// Side of the square tiles (pixels) the raster is painted by: only tiles something was drawn
/// into are painted, since a textured rectangle costs every pixel it covers in egui's shader
/// (a software renderer's frame, `render/fill.rs`), empty or not.
const TILE: usize = 16;

/// Every run's ‖e1‖ over time in one plot: x the time (s, linear, [0, t_max]), y ‖e1‖ (m,
/// log10, [e1_min, e1_max]); the runs as an additively blended raster, the median and the
/// worst run as lines over it.
pub struct E1Raster {
    t_max_secs: f64,
    /// log10 of the y range's ends (m).
    log_min: f64,
    log_max: f64,
    width: usize,
    height: usize,
    /// Premultiplied colours, summed (saturating) over the segments drawn; transparent where
    /// none was.
    pixels: Vec<Color32>,
    /// Whether anything was drawn into each [`TILE`]-square tile, row by row.
    tiles: Vec<bool>,
    tiles_x: usize,
    /// Pixels changed since the last upload: x0, y0, x1, y1 (ends exclusive).
    dirty: Option<[usize; 4]>,
    texture: Option<TextureHandle>,
    /// The overlays as plotted: (t s, log10 ‖e1‖ m).
    median: Vec<[f64; 2]>,
    worst: Vec<[f64; 2]>,
    gpu_fill: bool,
}

impl std::fmt::Debug for E1Raster {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("E1Raster")
            .field("t_max_secs", &self.t_max_secs)
            .field("log10_e1_range_m", &(self.log_min..=self.log_max))
            .field("size", &[self.width, self.height])
            .field("dirty", &self.dirty)
            .field("uploaded", &self.texture.is_some())
            .finish_non_exhaustive()
    }
}

/// `v` as a log10 of ‖e1‖ (m): `None` for a non-finite or non-positive value.
fn log10_of(e1_m: f64) -> Option<f64> {
    (e1_m.is_finite() && e1_m > 0.0).then(|| e1_m.log10())
}

/// The overlay points drawable on the log axis: (t, log10 ‖e1‖), finite and positive only.
fn to_log(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    points
        .iter()
        .filter(|p| p[0].is_finite())
        .filter_map(|p| log10_of(p[1]).map(|y| [p[0], y]))
        .collect()
}

impl E1Raster {
    /// An empty plot of runs up to `t_max_secs` (x, linear) and ‖e1‖ in [e1_min_m, e1_max_m]
    /// (y, log10), `width` × `height` pixels (best about the plot's size in physical pixels:
    /// the image is stretched to the plot's frame).
    ///
    /// # Panics
    /// If `t_max_secs` is not finite and positive, the range not 0 < `e1_min_m` < `e1_max_m`
    /// (finite), or a size zero.
    #[must_use]
    pub fn new(t_max_secs: f64, e1_min_m: f64, e1_max_m: f64, width: usize, height: usize) -> Self {
        assert!(
            t_max_secs.is_finite() && t_max_secs > 0.0,
            "t_max {t_max_secs} s"
        );
        assert!(
            e1_min_m > 0.0 && e1_max_m.is_finite() && e1_min_m < e1_max_m,
            "|e1| range [{e1_min_m}, {e1_max_m}] m"
        );
        assert!(width > 0 && height > 0, "{width} × {height} pixels");
        let tiles_x = width.div_ceil(TILE);
        Self {
            t_max_secs,
            log_min: e1_min_m.log10(),
            log_max: e1_max_m.log10(),
            width,
            height,
            pixels: vec![Color32::TRANSPARENT; width * height],
            tiles: vec![false; tiles_x * height.div_ceil(TILE)],
            tiles_x,
            dirty: None,
            texture: None,
            median: Vec::new(),
            worst: Vec::new(),
            gpu_fill: false,
        }
    }

    /// Paint the plot's background by the page's fill pipeline (`render/fill.rs`) instead of
    /// egui's shader: only where the 3D view runs (the pipeline is the scene's), as
    /// [`super::plots::Plotted::has_scene`] says for the other plots.
    pub fn set_gpu_fill(&mut self, on: bool) {
        self.gpu_fill = on;
    }

    /// Forget every run (a restart): the image and the overlays.
    pub fn clear(&mut self) {
        self.pixels.fill(Color32::TRANSPARENT);
        self.tiles.fill(false);
        self.dirty = Some([0, 0, self.width, self.height]);
        self.median.clear();
        self.worst.clear();
    }

    /// The image's pixel at column `x`, row `y` (row 0 the top, e1_max): premultiplied RGBA.
    ///
    /// # Panics
    /// Outside the image.
    #[must_use]
    pub fn pixel(&self, x: usize, y: usize) -> [u8; 4] {
        assert!(x < self.width && y < self.height, "pixel ({x}, {y})");
        self.pixels[y * self.width + x].to_array()
    }

    /// Where (t, ‖e1‖) is in the image, in pixels (continuous: pixel (x, y) spans [x, x + 1) ×
    /// [y, y + 1)), before any clamping; `None` for a non-finite time or an ‖e1‖ that is not
    /// finite and positive.
    fn to_image(&self, t_secs: f64, e1_m: f64) -> Option<(f64, f64)> {
        let log = log10_of(e1_m)?;
        if !t_secs.is_finite() {
            return None;
        }
        let u = t_secs / self.t_max_secs * self.width as f64;
        let v = (self.log_max - log) / (self.log_max - self.log_min) * self.height as f64;
        Some((u, v))
    }

    /// Run `run` went from (t0, e0) to (t1, e1): one thin anti-aliased line segment (Wu's:
    /// each step along the longer axis split between the two nearest pixels), added to what
    /// is there so that dense bundles show brighter; `color` the run's colour (its state), its
    /// alpha the brightness one line adds (premultiplied, as egui's colours are: e.g.
    /// `color.gamma_multiply(0.3)`; sums saturate at 255 a channel).
    ///
    /// Non-finite times, and ‖e1‖ that are non-finite or non-positive, skip the segment;
    /// ‖e1‖ outside [e1_min, e1_max] are clamped into it (the line runs along the edge); the
    /// part of a segment outside [0, t_max] is cut off. A segment is drawn from its start up
    /// to, not including, its end's pixel: consecutive segments of a run share no pixel.
    /// Cheap: called ~1,024 times per simulation tick.
    pub fn segment(
        &mut self,
        t0_secs: f64,
        e1_0_m: f64,
        t1_secs: f64,
        e1_1_m: f64,
        color: Color32,
    ) {
        let (Some((u0, v0)), Some((u1, v1))) = (
            self.to_image(t0_secs, e1_0_m),
            self.to_image(t1_secs, e1_1_m),
        ) else {
            return;
        };
        let (w, h) = (self.width as f64, self.height as f64);
        // ‖e1‖ clamped into the range (the image's rows).
        let (v0, v1) = (v0.clamp(0.0, h), v1.clamp(0.0, h));
        // Time clipped to [0, t_max] (the image's columns).
        let Some((u0, v0, u1, v1)) = clip_x(u0, v0, u1, v1, w) else {
            return;
        };
        // Pixel-centre coordinates, inside the image.
        let (x0, y0) = (
            (u0 - 0.5).clamp(0.0, w - 1.0),
            (v0 - 0.5).clamp(0.0, h - 1.0),
        );
        let (x1, y1) = (
            (u1 - 0.5).clamp(0.0, w - 1.0),
            (v1 - 0.5).clamp(0.0, h - 1.0),
        );
        self.wu_line(x0, y0, x1, y1, color);
    }

    /// Wu's line from (x0, y0) to (x1, y1) (pixel centres, inside the image), without its last
    /// step.
    fn wu_line(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, color: Color32) {
        let steep = (y1 - y0).abs() > (x1 - x0).abs();
        // Along the major axis a, the minor one b.
        let (a0, b0, a1, b1) = if steep {
            (y0, x0, y1, x1)
        } else {
            (x0, y0, x1, y1)
        };
        let (first, last) = (a0.round() as i64, a1.round() as i64);
        if first == last {
            return;
        }
        let slope = (b1 - b0) / (a1 - a0);
        let step = if last > first { 1 } else { -1 };
        let b_max = if steep { self.width } else { self.height } as f64 - 1.0;
        let [r, g, b, a] = color.to_array().map(u32::from);
        let (mut lo, mut hi) = ([usize::MAX; 2], [0usize; 2]);
        let mut i = first;
        while i != last {
            let minor = (b0 + slope * (i as f64 - a0)).clamp(0.0, b_max);
            let floor = minor.floor();
            // Coverage of the upper pixel, in 1/256ths.
            let frac = ((minor - floor) * 256.0) as u32;
            let (major, minor) = (i as usize, floor as usize);
            for (m, cover) in [(minor, 256 - frac), (minor + 1, frac)] {
                if cover == 0 {
                    continue;
                }
                let (x, y) = if steep { (m, major) } else { (major, m) };
                if x >= self.width || y >= self.height {
                    continue;
                }
                let add = |c: u32| ((c * cover) >> 8) as u8;
                let p = &mut self.pixels[y * self.width + x];
                *p = Color32::from_rgba_premultiplied(
                    p.r().saturating_add(add(r)),
                    p.g().saturating_add(add(g)),
                    p.b().saturating_add(add(b)),
                    p.a().saturating_add(add(a)),
                );
                self.tiles[(y / TILE) * self.tiles_x + x / TILE] = true;
                lo = [lo[0].min(x), lo[1].min(y)];
                hi = [hi[0].max(x), hi[1].max(y)];
            }
            i += step;
        }
        if lo[0] <= hi[0] {
            let d = self
                .dirty
                .get_or_insert([lo[0], lo[1], hi[0] + 1, hi[1] + 1]);
            *d = [
                d[0].min(lo[0]),
                d[1].min(lo[1]),
                d[2].max(hi[0] + 1),
                d[3].max(hi[1] + 1),
            ];
        }
    }

    /// Overlays: the median and the worst run's ‖e1‖ as polylines of (t s, ‖e1‖ m) points
    /// (e.g. from [`median_and_worst`]), drawn thicker over the runs in [`MEDIAN_COLOR`] and
    /// [`WORST_COLOR`], with a legend. Points with a non-finite time or an ‖e1‖ that is not
    /// finite and positive are left out.
    pub fn set_overlays(&mut self, median: Vec<[f64; 2]>, worst: Vec<[f64; 2]>) {
        self.median = to_log(&median);
        self.worst = to_log(&worst);
    }

    /// Bring the texture up to date: the whole image the first time, then only the rectangle
    /// of pixels changed since the last upload.
    fn upload(&mut self, ctx: &egui::Context) {
        let options = TextureOptions::LINEAR;
        let Some(texture) = &mut self.texture else {
            let image = egui::ColorImage::new([self.width, self.height], self.pixels.clone());
            self.texture = Some(ctx.load_texture("ensemble-e1-raster", image, options));
            self.dirty = None;
            return;
        };
        let Some([x0, y0, x1, y1]) = self.dirty.take() else {
            return;
        };
        let mut region = Vec::with_capacity((x1 - x0) * (y1 - y0));
        for y in y0..y1 {
            region.extend_from_slice(&self.pixels[y * self.width + x0..y * self.width + x1]);
        }
        let image = egui::ColorImage::new([x1 - x0, y1 - y0], region);
        texture.set_partial([x0, y0], image, options);
    }

    /// The raster as drawn into `rect` (the screen rectangle of [0, t_max] × the ‖e1‖ range):
    /// one textured rectangle per horizontal run of tiles something was drawn into.
    fn mesh(&self, texture: egui::TextureId, rect: Rect) -> Mesh {
        let mut mesh = Mesh::with_texture(texture);
        let (w, h) = (self.width as f32, self.height as f32);
        let at = |x: usize, y: usize| {
            let (fx, fy) = (
                (x.min(self.width)) as f32 / w,
                (y.min(self.height)) as f32 / h,
            );
            (
                pos2(fx, fy),
                pos2(
                    rect.left() + fx * rect.width(),
                    rect.top() + fy * rect.height(),
                ),
            )
        };
        for (row, tiles) in self.tiles.chunks(self.tiles_x).enumerate() {
            let mut x = 0;
            while x < tiles.len() {
                if !tiles[x] {
                    x += 1;
                    continue;
                }
                let start = x;
                while x < tiles.len() && tiles[x] {
                    x += 1;
                }
                let (uv0, p0) = at(start * TILE, row * TILE);
                let (uv1, p1) = at(x * TILE, (row + 1) * TILE);
                mesh.add_rect_with_uv(
                    Rect::from_min_max(p0, p1),
                    Rect::from_min_max(uv0, uv1),
                    Color32::WHITE,
                );
            }
        }
        mesh
    }

    /// Paint into `ui` at `size` (points): axes with tick labels in s and, on the log scale,
    /// in m at each decade; the image; the overlays with their legend; the time and ‖e1‖
    /// under the pointer. Uploads the texture only if segments were added (or
    /// [`Self::clear`] called) since the last paint, and then only the rectangle they changed.
    /// Painted directly, not through a plot widget: its layout cost the page's frames more
    /// than the raster.
    pub fn show(&mut self, ui: &mut Ui, size: egui::Vec2) -> egui::Response {
        self.upload(ui.ctx());
        let (t_max, log_min, log_max) = (self.t_max_secs, self.log_min, self.log_max);
        let (rect, response) = ui.allocate_exact_size(size, egui::Sense::hover());
        let font = egui::TextStyle::Small.resolve(ui.style());
        let row = ui.fonts_mut(|f| f.row_height(&font));
        let frame = Rect::from_min_max(
            rect.min + egui::vec2(38.0, 2.0),
            rect.max - egui::vec2(4.0, 2.0 * row + 6.0),
        );
        let x_of = |t: f64| frame.left() + (t / t_max) as f32 * frame.width();
        let y_of = |log_e1: f64| {
            frame.bottom() - ((log_e1 - log_min) / (log_max - log_min)) as f32 * frame.height()
        };
        let background = ui.painter().add(Shape::Noop);
        super::plots::paint_background(ui, background, frame, self.gpu_fill);
        let painter = ui.painter_at(rect);
        if let Some(texture) = &self.texture {
            painter
                .with_clip_rect(frame)
                .add(self.mesh(texture.id(), frame));
        }
        let visuals = ui.visuals();
        let (weak, grid) = (
            visuals.weak_text_color(),
            visuals
                .widgets
                .noninteractive
                .bg_stroke
                .color
                .gamma_multiply(0.6),
        );
        let few_decades = log_max - log_min < 1.5;
        let mut decade = log_min.ceil() as i32;
        while f64::from(decade) <= log_max + 1e-9 {
            let y = y_of(f64::from(decade));
            painter.hline(frame.x_range(), y, egui::Stroke::new(1.0, grid));
            painter.text(
                egui::pos2(frame.left() - 3.0, y),
                egui::Align2::RIGHT_CENTER,
                decade_label(decade),
                font.clone(),
                weak,
            );
            decade += 1;
        }
        if few_decades {
            for end in [log_min, log_max] {
                painter.text(
                    egui::pos2(frame.left() - 3.0, y_of(end)),
                    egui::Align2::RIGHT_CENTER,
                    format!("{:.2}", 10f64.powf(end)),
                    font.clone(),
                    weak,
                );
            }
        }
        let step = nice_step(t_max / 6.0);
        let mut t = 0.0;
        while t <= t_max + 1e-9 {
            let x = x_of(t);
            painter.vline(x, frame.y_range(), egui::Stroke::new(1.0, grid));
            painter.text(
                egui::pos2(x, frame.bottom() + 2.0),
                egui::Align2::CENTER_TOP,
                super::num(t, 0),
                font.clone(),
                weak,
            );
            t += step;
        }
        painter.text(
            egui::pos2(frame.center().x, rect.bottom()),
            egui::Align2::CENTER_BOTTOM,
            "|e1| of every run, log axis [m] · t [s]",
            font.clone(),
            visuals.text_color(),
        );
        let clipped = painter.with_clip_rect(frame);
        for (points, color, name, k) in [
            (&self.median, MEDIAN_COLOR, "median", 0.0),
            (&self.worst, WORST_COLOR, "worst run", 1.0),
        ] {
            let line = screen_points(points, frame, t_max, (log_min, log_max));
            if line.len() >= 2 {
                clipped.add(Shape::line(line, egui::Stroke::new(2.0, color)));
            }
            painter.text(
                egui::pos2(frame.right() - 4.0, frame.top() + 4.0 + k * row),
                egui::Align2::RIGHT_TOP,
                name,
                font.clone(),
                color,
            );
        }
        if let Some(p) = response.hover_pos().filter(|p| frame.contains(*p)) {
            let t = f64::from((p.x - frame.left()) / frame.width()) * t_max;
            let log_e1 =
                log_min + f64::from((frame.bottom() - p.y) / frame.height()) * (log_max - log_min);
            response.clone().on_hover_text_at_pointer(format!(
                "t = {t:.2} s\n|e1| = {:.3e} m",
                10f64.powf(log_e1)
            ));
        }
        response
    }
}

/// Overlay points `(t s, log10 ‖e1‖)` (as [`E1Raster::set_overlays`] keeps them) on the screen:
/// `frame` spans `[0, t_max]` across and the log10 range `log_range` up.
fn screen_points(
    points: &[[f64; 2]],
    frame: Rect,
    t_max: f64,
    (log_min, log_max): (f64, f64),
) -> Vec<egui::Pos2> {
    points
        .iter()
        .map(|[t, log_e1]| {
            egui::pos2(
                frame.left() + (t / t_max) as f32 * frame.width(),
                frame.bottom() - ((log_e1 - log_min) / (log_max - log_min)) as f32 * frame.height(),
            )
        })
        .collect()
}

/// A step of 1, 2 or 5 × 10ⁿ near `raw` (the time axis's ticks).
fn nice_step(raw: f64) -> f64 {
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let decade = 10f64.powf(raw.log10().floor());
    let m = raw / decade;
    decade
        * if m < 1.5 {
            1.0
        } else if m < 3.5 {
            2.0
        } else if m < 7.5 {
            5.0
        } else {
            10.0
        }
}

/// Cut the segment (u0, v0)–(u1, v1) to u in [0, `w`]; `None` if none of it is there.
fn clip_x(u0: f64, v0: f64, u1: f64, v1: f64, w: f64) -> Option<(f64, f64, f64, f64)> {
    if (u0 < 0.0 && u1 < 0.0) || (u0 > w && u1 > w) {
        return None;
    }
    let at = |u: f64| {
        if u1 == u0 {
            v0
        } else {
            v0 + (v1 - v0) * (u - u0) / (u1 - u0)
        }
    };
    let clip = |u: f64, v: f64| {
        if u < 0.0 {
            (0.0, at(0.0))
        } else if u > w {
            (w, at(w))
        } else {
            (u, v)
        }
    };
    let ((u0c, v0c), (u1c, v1c)) = (clip(u0, v0), clip(u1, v1));
    Some((u0c, v0c, u1c, v1c))
}

/// A decade's tick label, in m: plain decimals from 0.001 to 10,000 (`0.01`, `1`, `100`),
/// `1e-5` beyond.
fn decade_label(exponent: i32) -> String {
    if (-3..=4).contains(&exponent) {
        format!("{}", 10f64.powi(exponent))
    } else {
        format!("1e{exponent}")
    }
}

/// The median and the worst run of `histories`, each run's (t s, ‖e1‖ m) samples at common
/// times (the same t at the same index in every run; a run that has ended is shorter).
///
/// - The median: at each index, the median ‖e1‖ of the runs that have a sample there (the
///   mean of the two middle ones for an even count), at that index's t (the first such run's);
///   NaN samples are left out, an index with none has no point.
/// - The worst run: the whole history of the run with the largest ‖e1‖ at its last sample
///   (whenever that is: a run that ended early competes with its final value); NaN counts as
///   +∞ (its error is undefined: it failed), ties go to the first run. Empty when every
///   history is.
///
/// O(runs × samples) per call (a selection, no sort).
#[must_use]
pub fn median_and_worst(histories: &[&[[f64; 2]]]) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let len = histories.iter().map(|h| h.len()).max().unwrap_or(0);
    let mut median = Vec::with_capacity(len);
    let mut column = Vec::with_capacity(histories.len());
    for i in 0..len {
        column.clear();
        let mut t = None;
        for h in histories {
            if let Some(&[ti, e]) = h.get(i) {
                t.get_or_insert(ti);
                if !e.is_nan() {
                    column.push(e);
                }
            }
        }
        let (Some(t), false) = (t, column.is_empty()) else {
            continue;
        };
        let (n, mid) = (column.len(), column.len() / 2);
        let (below, &mut upper, _) = column.select_nth_unstable_by(mid, f64::total_cmp);
        let value = if n % 2 == 1 {
            upper
        } else {
            // The largest of the lower half is the other middle one.
            let lower = below.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            0.5 * (lower + upper)
        };
        median.push([t, value]);
    }
    let last = |h: &[[f64; 2]]| {
        let e = h[h.len() - 1][1];
        if e.is_nan() { f64::INFINITY } else { e }
    };
    let mut worst: Option<&[[f64; 2]]> = None;
    for h in histories.iter().filter(|h| !h.is_empty()) {
        if worst.is_none_or(|w| last(h) > last(w)) {
            worst = Some(h);
        }
    }
    (median, worst.map(<[_]>::to_vec).unwrap_or_default())
}

/// The counts per bin of `values_secs` on [0, `t_max_secs`] in `bins` equal bins (what
/// [`histogram`] draws): bin k holds [k·w, (k + 1)·w) with w = t_max / bins, the last one
/// its right end t_max too. Values below 0 go to the first bin, above t_max to the last;
/// non-finite ones are ignored. No bins for `bins` 0; with a `t_max_secs` not finite and
/// positive, every (finite) value is in the first bin.
#[must_use]
pub fn bin_counts(values_secs: &[f64], t_max_secs: f64, bins: usize) -> Vec<usize> {
    let mut counts = vec![0; bins];
    if bins == 0 {
        return counts;
    }
    let scale = if t_max_secs.is_finite() && t_max_secs > 0.0 {
        bins as f64 / t_max_secs
    } else {
        0.0
    };
    for v in values_secs.iter().filter(|v| v.is_finite()) {
        // `as` saturates: negative values to 0.
        let k = ((v * scale).floor() as usize).min(bins - 1);
        counts[k] += 1;
    }
    counts
}

/// Histogram of `convergence_secs` (one per run that has converged, s) on [0, `t_max_secs`]
/// in `bins` bins ([`bin_counts`]: outside values in the end bins, non-finite ones ignored);
/// its title says "n of `total` converged" (n the values counted), and an empty list draws
/// the empty axes with a note; `size` in points.
pub fn histogram(
    ui: &mut Ui,
    convergence_secs: &[f64],
    total: usize,
    t_max_secs: f64,
    bins: usize,
    size: egui::Vec2,
) -> egui::Response {
    let counts = bin_counts(convergence_secs, t_max_secs, bins);
    let converged: usize = counts.iter().sum();
    let t_max = if t_max_secs.is_finite() && t_max_secs > 0.0 {
        t_max_secs
    } else {
        1.0
    };
    let highest = counts.iter().copied().max().unwrap_or(0).max(1);
    // Painted directly (a frame, the bars, three ticks): a plot widget's axes and layout cost
    // more than the bars in the page's frame budget.
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::hover());
    let painter = ui.painter_at(rect);
    let visuals = ui.visuals();
    let font = egui::TextStyle::Small.resolve(ui.style());
    let row = ui.fonts_mut(|f| f.row_height(&font));
    let plot = egui::Rect::from_min_max(
        rect.min + egui::vec2(4.0, 4.0),
        rect.max - egui::vec2(4.0, 2.0 * row + 6.0),
    );
    painter.rect_stroke(
        plot,
        0.0,
        visuals.widgets.noninteractive.bg_stroke,
        egui::StrokeKind::Inside,
    );
    let bar_w = plot.width() / bins.max(1) as f32;
    for (k, &n) in counts.iter().enumerate().filter(|(_, n)| **n > 0) {
        let h = plot.height() * (n as f32 / (highest as f32 * 1.1));
        let x0 = plot.left() + k as f32 * bar_w;
        let bar = egui::Rect::from_min_max(
            egui::pos2(x0 + 0.5, plot.bottom() - h),
            egui::pos2(x0 + bar_w - 0.5, plot.bottom()),
        );
        painter.rect_filled(bar, 0.0, BAR_COLOR.gamma_multiply(0.7));
    }
    let weak = visuals.weak_text_color();
    for (u, align) in [
        (0.0, egui::Align2::LEFT_TOP),
        (0.5, egui::Align2::CENTER_TOP),
        (1.0, egui::Align2::RIGHT_TOP),
    ] {
        let x = plot.left() + u * plot.width();
        painter.text(
            egui::pos2(x, plot.bottom() + 2.0),
            align,
            format!("{} s", super::num(f64::from(u) * t_max, 0)),
            font.clone(),
            weak,
        );
    }
    painter.text(
        egui::pos2(plot.left(), plot.top() + 2.0),
        egui::Align2::LEFT_TOP,
        format!("{highest} runs"),
        font.clone(),
        weak,
    );
    painter.text(
        egui::pos2(rect.center().x, rect.bottom()),
        egui::Align2::CENTER_BOTTOM,
        format!("{converged} of {total} converged · convergence time [s]"),
        font,
        visuals.text_color(),
    );
    if converged == 0 {
        painter.text(
            plot.center(),
            egui::Align2::CENTER_CENTER,
            "no run has converged yet",
            egui::TextStyle::Body.resolve(ui.style()),
            weak,
        );
    }
    response
}

#[cfg(test)]
mod tests;
