//! The convergence atlas in the page: the request a script or the panel makes, and the run the
//! workers fill in. The grid, each cell's scenario and its verdict are the core's
//! ([`rotorpath_core::atlas`]); here the rows arrive one by one (from Web Workers in the page,
//! `web/atlas.js`), out of order, as the CSV lines `Cell::row` writes, and become the file
//! `rotorpath atlas --out` writes once all are in.

use rotorpath_core::Scenario;
use rotorpath_core::atlas::{Atlas, Axis, AxisName, Settings};
use rotorpath_core::contender::Contender;
use web_time::Instant;

/// The most rows one atlas in the page may have (x cells × y cells × controllers): 256 × 256
/// for one controller, 128 × 128 for all four. Every row is held twice while the atlas runs —
/// its CSV line and numbers in the app ([`Row`]), its fields as an object in `web/atlas.js`
/// until the Promise resolves — at about [`PAGE_BYTES_PER_ROW`] bytes in all (measured: 1,910
/// bytes a row of a 16 × 16 × 4 atlas, web/MEASUREMENTS.md), so the page's atlas stays under
/// about 130 MB; a 512 × 512 atlas (262,144 rows or more) is refused with one line pointing to
/// the CLI.
pub const MAX_PAGE_ROWS: usize = 65_536;

/// What one atlas row costs the page while its atlas is held, bytes (the bound above).
pub const PAGE_BYTES_PER_ROW: usize = 2_000;

/// What to compute: the scenario (TOML), two axes `NAME:LO:HI:N` and the controllers, with the
/// CLI's defaults for everything else ([`Settings::default`]). Workers rebuild the same
/// [`Atlas`] from the same request.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AtlasRequest {
    /// The scenario every cell starts from, in the core's TOML format.
    pub scenario_toml: String,
    /// The horizontal axis, `NAME:LO:HI:N`.
    pub x: String,
    /// The vertical axis, `NAME:LO:HI:N`.
    pub y: String,
    /// Controller names (`paper`, `paper-limited`, `lee`, `lee-nonnegative`).
    pub controllers: Vec<String>,
}

impl AtlasRequest {
    /// The atlas this request asks for, as `rotorpath atlas SCENARIO --x X --y Y --controller
    /// C` builds it.
    ///
    /// # Errors
    /// One line naming the option at fault (`x: …`, `controllers: …`, `scenario: …`).
    pub fn plan(&self) -> Result<Atlas, String> {
        let x = self.x.parse::<Axis>().map_err(|e| format!("x: {e}"))?;
        let y = self.y.parse::<Axis>().map_err(|e| format!("y: {e}"))?;
        if self.controllers.is_empty() {
            return Err("controllers: none given (expected one or more of paper, paper-limited, lee, lee-nonnegative)".into());
        }
        let controllers = self
            .controllers
            .iter()
            .map(|c| {
                c.parse::<Contender>()
                    .map_err(|e| format!("controllers: {e}"))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let rows = x.n * y.n * controllers.len();
        if rows > MAX_PAGE_ROWS {
            return Err(format!(
                "x, y, controllers: {} × {} cells × {} controller{} = {rows} rows, more than the \
                 {MAX_PAGE_ROWS} the page holds (about {} MB); `rotorpath atlas` computes any \
                 size, in shards with --shard K/N",
                x.n,
                y.n,
                controllers.len(),
                if controllers.len() == 1 { "" } else { "s" },
                MAX_PAGE_ROWS * PAGE_BYTES_PER_ROW / 1_000_000
            ));
        }
        let scenario =
            Scenario::from_toml_str(&self.scenario_toml).map_err(|e| format!("scenario: {e}"))?;
        Atlas::build(scenario, x, y, controllers, Settings::default()).map_err(|e| {
            if e.contains("listed twice") {
                format!("controllers: {e}")
            } else if e.contains("both vary") {
                format!("x, y: {e}")
            } else {
                format!("scenario: {e}")
            }
        })
    }
}

/// The numbers of one row that the heat map and the hover show (`None`: the CSV field is
/// empty).
#[derive(Clone, Debug, PartialEq)]
pub struct CellNumbers {
    /// `converged`, `time_limit`, a stop reason, or `cannot_fly`.
    pub stop: String,
    /// When `‖e1‖` went below the tolerance for good, s.
    pub convergence_secs: Option<f64>,
    /// Peak `|T|`, N.
    pub peak_thrust_n: Option<f64>,
    /// Peak `‖ω‖`, rad/s.
    pub peak_rate_radps: Option<f64>,
    /// Largest drop below the starting altitude, m.
    pub altitude_lost_m: Option<f64>,
    /// Time with `T < 0`, s.
    pub negative_thrust_secs: Option<f64>,
    /// The step the verdict was flown with, s.
    pub dt_secs: Option<f64>,
}

impl CellNumbers {
    /// Read them from a row of [`rotorpath_core::atlas::COLUMNS`].
    ///
    /// # Errors
    /// A line with too few fields or a field that is not a number.
    pub fn parse(line: &str) -> Result<Self, String> {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != rotorpath_core::atlas::COLUMN_COUNT {
            return Err(format!("an atlas row with {} fields: {line:?}", f.len()));
        }
        // Each field where the core's row puts it, found by its column name.
        let field = |name: &str| -> &str {
            let i = rotorpath_core::atlas::COLUMNS
                .split(',')
                .position(|c| c == name)
                .expect("a column of the core's atlas row");
            f[i]
        };
        let num = |name: &str| -> Result<Option<f64>, String> {
            let text = field(name);
            if text.is_empty() {
                Ok(None)
            } else {
                text.parse::<f64>()
                    .map(Some)
                    .map_err(|_| format!("{name} of an atlas row is not a number: {line:?}"))
            }
        };
        Ok(CellNumbers {
            stop: field("stop").to_owned(),
            convergence_secs: num("convergence_secs")?,
            peak_thrust_n: num("peak_thrust_n")?,
            peak_rate_radps: num("peak_rate_radps")?,
            altitude_lost_m: num("altitude_lost_m")?,
            negative_thrust_secs: num("negative_thrust_secs")?,
            dt_secs: num("dt_secs")?,
        })
    }
}

/// One row as it arrived: the CSV line and its numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The line `Cell::row` wrote (no newline).
    pub line: String,
    /// Its numbers.
    pub numbers: CellNumbers,
}

/// An atlas being computed (or done): the rows in file order, filled as they arrive.
#[derive(Debug)]
pub struct AtlasRun {
    /// Which run (a new run makes the old one's late rows stale).
    pub id: u32,
    /// The grid and how cells are flown.
    pub atlas: Atlas,
    /// The request it came from (for flying a cell and for the panel).
    pub request: AtlasRequest,
    rows: Vec<Option<Row>>,
    done: usize,
    /// Why the run stopped short (a worker died, …).
    pub error: Option<String>,
    started: Instant,
    elapsed_secs: Option<f64>,
}

impl AtlasRun {
    /// An empty run of `atlas`.
    #[must_use]
    pub fn new(id: u32, atlas: Atlas, request: AtlasRequest) -> Self {
        let n = atlas.len();
        AtlasRun {
            id,
            atlas,
            request,
            rows: vec![None; n],
            done: 0,
            error: None,
            started: Instant::now(),
            elapsed_secs: None,
        }
    }

    /// Rows in the file: controllers × cells.
    #[must_use]
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether the atlas has no rows (never: a planned atlas has at least one).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Rows in so far.
    #[must_use]
    pub fn done(&self) -> usize {
        self.done
    }

    /// All rows are in.
    #[must_use]
    pub fn is_complete(&self) -> bool {
        self.done == self.rows.len()
    }

    /// Still waiting for rows, and not failed.
    #[must_use]
    pub fn is_running(&self) -> bool {
        !self.is_complete() && self.error.is_none()
    }

    /// Wall-clock seconds from the start to the last row (or until now, while running).
    #[must_use]
    pub fn elapsed_secs(&self) -> f64 {
        self.elapsed_secs
            .unwrap_or_else(|| self.started.elapsed().as_secs_f64())
    }

    /// Row `k` (file order), once it has arrived.
    #[must_use]
    pub fn row(&self, k: usize) -> Option<&Row> {
        self.rows.get(k).and_then(Option::as_ref)
    }

    /// The row of `(controller, ix, iy)`, once it has arrived.
    #[must_use]
    pub fn cell(&self, controller: usize, ix: usize, iy: usize) -> Option<&Row> {
        let (nx, ny) = (self.atlas.x.n, self.atlas.y.n);
        self.row((controller * nx + ix) * ny + iy)
    }

    /// Take row `k`: `line` must be the row of that cell (its first three fields say which).
    ///
    /// # Errors
    /// A row of another cell, out of range, twice, or unreadable.
    pub fn receive(&mut self, k: usize, line: &str) -> Result<(), String> {
        if k >= self.rows.len() {
            return Err(format!(
                "atlas row {k} is out of range (the atlas has {})",
                self.rows.len()
            ));
        }
        let (c, ix, iy) = self.atlas.row_index(k);
        let prefix = format!("{c},{ix},{iy},");
        if !line.starts_with(&prefix) {
            return Err(format!(
                "atlas row {k} should be cell {prefix}… but is {line:?}"
            ));
        }
        if self.rows[k].is_some() {
            return Err(format!("atlas row {k} arrived twice"));
        }
        let numbers = CellNumbers::parse(line)?;
        self.rows[k] = Some(Row {
            line: line.to_owned(),
            numbers,
        });
        self.done += 1;
        if self.is_complete() {
            self.elapsed_secs = Some(self.started.elapsed().as_secs_f64());
        }
        Ok(())
    }

    /// The file `rotorpath atlas --out` writes for the same scenario, grid and controllers,
    /// once every row is in.
    #[must_use]
    pub fn csv(&self) -> Option<String> {
        if !self.is_complete() {
            return None;
        }
        Some(
            self.atlas
                .file_text(None, self.rows.iter().flatten().map(|r| r.line.as_str())),
        )
    }

    /// The largest convergence time among the rows in (the top of the colour scale), s.
    #[must_use]
    pub fn max_convergence_secs(&self) -> f64 {
        self.rows
            .iter()
            .flatten()
            .filter_map(|r| r.numbers.convergence_secs)
            .fold(0.0, f64::max)
    }

    /// How many of `controller`'s rows are in, and how many of those converged.
    #[must_use]
    pub fn tally(&self, controller: usize) -> (usize, usize) {
        let per = self.atlas.x.n * self.atlas.y.n;
        let mine = self.rows[controller * per..(controller + 1) * per]
            .iter()
            .flatten();
        let (mut done, mut converged) = (0, 0);
        for r in mine {
            done += 1;
            converged += usize::from(r.numbers.stop == "converged");
        }
        (done, converged)
    }

    /// Record that the run stopped short (the message the page shows).
    pub fn fail(&mut self, message: String) {
        if self.elapsed_secs.is_none() {
            self.elapsed_secs = Some(self.started.elapsed().as_secs_f64());
        }
        self.error = Some(message);
    }

    /// The scenario of a cell, to fly it.
    #[must_use]
    pub fn cell_scenario(&self, controller: usize, ix: usize, iy: usize) -> Option<Scenario> {
        let c = *self.atlas.controllers.get(controller)?;
        (ix < self.atlas.x.n && iy < self.atlas.y.n).then(|| self.atlas.cell_scenario(c, ix, iy))
    }
}

/// The colours of the endings that are not a convergence (those of the CLI's plot,
/// `crates/cli/src/atlas/plot.rs`).
pub const FAILURE_COLOURS: [(&str, [u8; 3]); 8] = [
    ("time_limit", [150, 150, 150]),
    ("diverged", [214, 39, 40]),
    ("step_too_coarse", [255, 127, 14]),
    ("step_too_small", [148, 103, 189]),
    ("non_finite", [227, 119, 194]),
    ("thrust_undefined", [0, 0, 0]),
    ("heading_undefined", [140, 86, 75]),
    ("cannot_fly", [255, 255, 255]),
];

/// A cell not computed yet.
pub const PENDING_COLOUR: [u8; 3] = [60, 62, 68];

/// Viridis, sampled (as the CLI's plot); `u` in [0, 1].
#[must_use]
pub fn viridis(u: f64) -> [u8; 3] {
    const STOPS: [[u8; 3]; 6] = [
        [68, 1, 84],
        [65, 68, 135],
        [42, 120, 142],
        [34, 168, 132],
        [122, 209, 81],
        [253, 231, 37],
    ];
    let u = if u.is_finite() {
        u.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = u * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: u8, q: u8| (f64::from(p) + (f64::from(q) - f64::from(p)) * f).round() as u8;
    [mix(a[0], b[0]), mix(a[1], b[1]), mix(a[2], b[2])]
}

/// A row's colour: convergence time on viridis up to `t_max`, else its ending's colour
/// (magenta for one the table does not know).
#[must_use]
pub fn cell_colour(row: Option<&Row>, t_max: f64) -> [u8; 3] {
    let Some(row) = row else {
        return PENDING_COLOUR;
    };
    match row.numbers.convergence_secs {
        Some(t) => viridis(t / t_max.max(1e-9)),
        None => FAILURE_COLOURS
            .iter()
            .find(|(name, _)| *name == row.numbers.stop)
            .map_or([255, 0, 255], |(_, c)| *c),
    }
}

impl AtlasRun {
    /// The heat maps as a PNG: one panel per controller, left to right, each cell a square of
    /// pixels (x to the right, y upwards, as the CLI's plot), cells not yet in dark grey, and a
    /// colour bar for convergence time (0 at the bottom, the largest time in this atlas at
    /// the top) on the right. The numbers themselves are in the CSV.
    #[must_use]
    pub fn png(&self) -> Option<Vec<u8>> {
        let (nx, ny) = (self.atlas.x.n, self.atlas.y.n);
        let px = (384 / nx.max(ny)).clamp(1, 48);
        let (gap, bar) = (12, 16);
        let panels = self.atlas.controllers.len();
        let w = gap + panels * (nx * px + gap) + bar + gap;
        let h = gap + ny * px + gap;
        let mut rgb = vec![255_u8; w * h * 3];
        let t_max = self.max_convergence_secs();
        let mut put = |x: usize, y: usize, c: [u8; 3]| {
            let i = 3 * (y * w + x);
            rgb[i..i + 3].copy_from_slice(&c);
        };
        for c in 0..panels {
            let left = gap + c * (nx * px + gap);
            for ix in 0..nx {
                for iy in 0..ny {
                    let colour = cell_colour(self.cell(c, ix, iy), t_max);
                    let top = gap + (ny - 1 - iy) * px;
                    for y in top..top + px {
                        for x in left + ix * px..left + (ix + 1) * px {
                            put(x, y, colour);
                        }
                    }
                }
            }
        }
        let left = w - gap - bar;
        for y in gap..h - gap {
            let u = 1.0 - (y - gap) as f64 / (h - 2 * gap - 1).max(1) as f64;
            for x in left..left + bar {
                put(x, y, viridis(u));
            }
        }
        let note = self.incomplete_note();
        let text: Vec<(&str, &str)> = note.iter().map(|n| ("Comment", n.as_str())).collect();
        crate::png::encode_rgb_with_text(
            u32::try_from(w).ok()?,
            u32::try_from(h).ok()?,
            &rgb,
            &text,
        )
        .ok()
    }

    /// `None` for a whole atlas; else the line an export of it carries (the PNG's tEXt
    /// `Comment`, the file name's `-incomplete`): how many rows are in, and why it stopped.
    #[must_use]
    pub fn incomplete_note(&self) -> Option<String> {
        if self.is_complete() {
            return None;
        }
        let why = match &self.error {
            Some(e) => format!("stopped: {}", ascii(e)),
            None => "still running".to_owned(),
        };
        Some(format!(
            "INCOMPLETE atlas: {} of {} rows in ({why}); cells not computed are dark grey",
            self.done,
            self.rows.len()
        ))
    }

    /// The export's file name: `atlas.png`, or `atlas-incomplete.png` for an atlas not whole.
    #[must_use]
    pub fn png_name(&self) -> &'static str {
        if self.is_complete() {
            "atlas.png"
        } else {
            "atlas-incomplete.png"
        }
    }
}

/// `text` with every character outside printable ASCII as `?` (a PNG tEXt chunk is Latin-1).
fn ascii(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c == ' ' || c.is_ascii_graphic() {
                c
            } else {
                '?'
            }
        })
        .collect()
}

/// The atlas part of the app: the panel's form, the current run, the panel's last message.
#[derive(Debug)]
pub struct AtlasState {
    /// The panel is shown.
    pub open: bool,
    /// The horizontal axis in the form: name, LO, HI, N.
    pub x: (AxisName, f64, f64, usize),
    /// The vertical axis in the form.
    pub y: (AxisName, f64, f64, usize),
    /// The controllers ticked, in [`Contender::ALL`]'s order.
    pub controllers: [bool; 4],
    /// A worker on every core (`workers: navigator.hardwareConcurrency`), not the default one
    /// per core but one that leaves the page's frames a core.
    pub every_core: bool,
    /// The current (or last) run.
    pub run: Option<AtlasRun>,
    /// The last error of a request, for the panel.
    pub message: Option<String>,
    next_id: u32,
}

impl Default for AtlasState {
    fn default() -> Self {
        AtlasState {
            open: false,
            x: (AxisName::Tilt, 0.0, 180.0, 16),
            y: (AxisName::Azimuth, 0.0, 360.0, 16),
            controllers: [true, false, false, false],
            every_core: false,
            run: None,
            message: None,
            next_id: 1,
        }
    }
}

impl AtlasState {
    /// The form's axes as `NAME:LO:HI:N` and its controllers.
    #[must_use]
    pub fn form_options(&self) -> (String, String, Vec<String>) {
        let axis = |(n, lo, hi, cells): (AxisName, f64, f64, usize)| {
            format!("{}:{lo}:{hi}:{cells}", n.as_str())
        };
        let controllers = Contender::ALL
            .iter()
            .zip(self.controllers)
            .filter(|(_, on)| *on)
            .map(|(c, _)| c.as_str().to_owned())
            .collect();
        (axis(self.x), axis(self.y), controllers)
    }

    /// Start a run of `request` (the previous one's late rows are refused from now on):
    /// `(id, rows)`, or the request's error (also kept for the panel).
    ///
    /// # Errors
    /// [`AtlasRequest::plan`]'s.
    pub fn begin(&mut self, request: AtlasRequest) -> Result<(u32, usize), String> {
        let atlas = request
            .plan()
            .inspect_err(|e| self.message = Some(e.clone()))?;
        let id = self.next_id;
        self.next_id = self.next_id.wrapping_add(1).max(1);
        let n = atlas.len();
        self.message = None;
        self.open = true;
        self.run = Some(AtlasRun::new(id, atlas, request));
        Ok((id, n))
    }

    /// A row of run `id` arrived.
    ///
    /// # Errors
    /// A stale run, or what [`AtlasRun::receive`] refuses.
    pub fn receive(&mut self, id: u32, k: usize, line: &str) -> Result<(), String> {
        match self.run.as_mut() {
            Some(run) if run.id == id => run.receive(k, line),
            _ => Err(format!("atlas run {id} is not the current one")),
        }
    }

    /// Run `id` stopped short (a worker died, …): the panel says so.
    pub fn fail(&mut self, id: u32, message: String) {
        if let Some(run) = self.run.as_mut().filter(|r| r.id == id && r.is_running()) {
            run.fail(message);
        }
    }
}

/// A sensible range for an axis when the panel switches to it.
#[must_use]
pub fn default_range(name: AxisName) -> (f64, f64) {
    match name {
        AxisName::Tilt => (0.0, 180.0),
        AxisName::Azimuth => (0.0, 360.0),
        AxisName::Yaw => (-180.0, 180.0),
        AxisName::Distance => (0.0, 100.0),
        AxisName::Speed => (0.0, 10.0),
        AxisName::Rate => (0.0, 10.0),
        AxisName::K1 | AxisName::K2 | AxisName::K4 => (0.25, 4.0),
        AxisName::K3 => (2.5, 40.0),
        AxisName::Pmax => (1.0, 20.0),
        AxisName::Kx => (20.0, 200.0),
        AxisName::Kv => (5.0, 60.0),
        AxisName::Kr => (2.0, 20.0),
        AxisName::Komega => (0.5, 6.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotorpath_core::atlas::Cell;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn request(x: &str, y: &str, controllers: &[&str]) -> AtlasRequest {
        AtlasRequest {
            scenario_toml: Scenario::paper().to_toml_string().expect("toml"),
            x: x.into(),
            y: y.into(),
            controllers: controllers.iter().map(|c| (*c).to_owned()).collect(),
        }
    }

    #[test]
    fn an_atlas_too_large_for_the_page_is_refused_in_one_line() {
        for (x, y, c) in [
            ("tilt:0:180:512", "azimuth:0:360:512", &["paper"][..]),
            (
                "tilt:0:180:129",
                "azimuth:0:360:128",
                &["paper", "lee", "paper-limited", "lee-nonnegative"][..],
            ),
            ("tilt:0:180:257", "azimuth:0:360:256", &["paper"][..]),
        ] {
            let e = request(x, y, c).plan().expect_err("too large");
            assert!(
                e.starts_with("x, y, controllers: ")
                    && e.contains("more than the 65536 the page holds")
                    && e.contains("rotorpath atlas")
                    && !e.contains('\n'),
                "{e}"
            );
        }
        let e = request("tilt:0:180:512", "azimuth:0:360:512", &["paper"])
            .plan()
            .expect_err("512 × 512");
        assert!(
            e.contains("512 × 512 cells × 1 controller = 262144 rows"),
            "{e}"
        );
        // The largest the page holds is planned (not flown).
        let a = request("tilt:0:180:256", "azimuth:0:360:256", &["paper"])
            .plan()
            .expect("256 × 256 × 1");
        assert_eq!(a.len(), MAX_PAGE_ROWS);
        let a = request(
            "tilt:0:180:128",
            "azimuth:0:360:128",
            &["paper", "lee", "paper-limited", "lee-nonnegative"],
        )
        .plan()
        .expect("128 × 128 × 4");
        assert_eq!(a.len(), MAX_PAGE_ROWS);
    }

    #[test]
    fn bad_requests_name_the_option() {
        for (r, what) in [
            (
                request("spin:0:1:2", "azimuth:0:360:2", &["paper"]),
                "x: axis `spin:0:1:2`: unknown axis",
            ),
            (
                request("tilt:0:180:2", "azimuth:0:360:513", &["paper"]),
                "y: axis `azimuth:0:360:513`: N must be within 1 … 512",
            ),
            (
                request("tilt:0:180:2", "azimuth:0:360:2", &["pid"]),
                "controllers: unknown controller `pid`",
            ),
            (
                request("tilt:0:180:2", "azimuth:0:360:2", &[]),
                "controllers: none given",
            ),
            (
                request("tilt:0:180:2", "azimuth:0:360:2", &["lee", "lee"]),
                "controllers: a controller is listed twice",
            ),
            (
                request("tilt:0:180:2", "tilt:0:90:2", &["paper"]),
                "x, y: --x and --y both vary tilt",
            ),
            (
                AtlasRequest {
                    scenario_toml: "dt = [".into(),
                    ..request("tilt:0:180:2", "azimuth:0:360:2", &["paper"])
                },
                "scenario: ",
            ),
        ] {
            let e = r.plan().expect_err(what);
            assert!(e.starts_with(what), "expected `{what}…`, got `{e}`");
            assert!(!e.contains('\n'), "one line: {e}");
        }
    }

    #[test]
    fn rows_fill_in_any_order_into_the_cli_file() {
        let atlas = request("tilt:0:180:2", "k1:0.5:2:2", &["paper", "lee"])
            .plan()
            .expect("valid");
        let mut run = AtlasRun::new(
            1,
            atlas.clone(),
            request("tilt:0:180:2", "k1:0.5:2:2", &["paper", "lee"]),
        );
        assert_eq!(run.len(), 8);
        let cells: Vec<Cell> = (0..atlas.len()).map(|k| atlas.cell(k)).collect();
        for k in (0..8).rev() {
            assert!(run.csv().is_none(), "no file before the last row");
            run.receive(k, &cells[k].row()).expect("its own row");
        }
        let want = atlas.file_text(None, cells.iter().map(Cell::row));
        assert_eq!(run.csv().as_deref(), Some(want.as_str()));
        assert!(want.starts_with("# rotorpath atlas v2\n"));
        assert_eq!(run.tally(0).0, 4);
        let e = run.receive(0, &cells[0].row()).expect_err("twice");
        assert!(e.contains("twice"), "{e}");
    }

    /// A run that stopped short (a worker killed) writes no CSV, and its PNG says it is not
    /// whole, in the file and in its name.
    #[test]
    fn an_incomplete_atlas_is_never_exported_as_whole() {
        let r = request("tilt:0:180:2", "azimuth:0:360:2", &["paper"]);
        let atlas = r.plan().expect("valid");
        let mut run = AtlasRun::new(1, atlas.clone(), r);
        run.receive(0, &atlas.cell(0).row()).expect("row 0");
        run.fail("atlas: an atlas worker died: killed — 1 of 4 rows".into());
        assert!(run.csv().is_none(), "no CSV of a partial atlas");
        let comment = |png: &[u8]| {
            let reader = png::Decoder::new(std::io::Cursor::new(png.to_vec()))
                .read_info()
                .expect("a PNG");
            reader
                .info()
                .uncompressed_latin1_text
                .iter()
                .find(|t| t.keyword == "Comment")
                .map(|t| t.text.clone())
        };
        let note = comment(&run.png().expect("a PNG")).expect("a comment");
        assert!(
            note.starts_with("INCOMPLETE atlas: 1 of 4 rows in (stopped: atlas: an atlas worker died: killed ? 1 of 4 rows)"),
            "{note}"
        );
        assert_eq!(run.png_name(), "atlas-incomplete.png");
        // Whole: no comment, the plain name.
        let r = request("tilt:0:180:2", "azimuth:0:360:2", &["paper"]);
        let mut run = AtlasRun::new(2, atlas.clone(), r);
        for k in 0..4 {
            run.receive(k, &atlas.cell(k).row()).expect("row");
        }
        assert_eq!(comment(&run.png().expect("a PNG")), None);
        assert_eq!(run.png_name(), "atlas.png");
        assert!(run.csv().is_some());
    }

    #[test]
    fn a_row_of_another_cell_is_refused() {
        let r = request("tilt:0:180:2", "azimuth:0:360:2", &["paper"]);
        let atlas = r.plan().expect("valid");
        let mut run = AtlasRun::new(1, atlas.clone(), r);
        let e = run
            .receive(1, &atlas.cell(2).row())
            .expect_err("row 2 as row 1");
        assert!(e.contains("should be cell paper,0,1,"), "{e}");
        assert!(
            run.receive(9, "x")
                .expect_err("range")
                .contains("out of range")
        );
        assert_eq!(run.done(), 0);
    }
}
