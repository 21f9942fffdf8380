//! The convergence atlas: a grid over two initial conditions or gains, each cell one start
//! flown by each chosen controller to a [`Verdict`]. The grid, the cells' scenarios and the
//! verdicts are computed here, so the CLI (natively, or in shards on a cluster) and the page (in
//! Web Workers) produce the same rows to the bit.
//!
//! An axis is `NAME:LO:HI:N`: `N` cells whose centres run from `LO` to `HI` (both included;
//! one cell sits at the midpoint). Names and what they set in the scenario's start:
//!
//! - `tilt` (deg): the angle of `r3(0)` from level (`r3 = u3`), 180 = upside down;
//! - `azimuth` (deg): the horizontal axis the tilt is about, `[cos az, sin az, 0]`;
//! - `yaw` (deg): heading, `R(0) = Rot([cos az, sin az, 0], tilt) · Rz(yaw)`. Axes not on the
//!   grid keep the scenario's own value of that decomposition (the paper's `R(0) = diag(1, −1,
//!   −1)` is tilt 180°, azimuth 0°, yaw 0°). A changed attitude keeps the start's velocity in
//!   the world frame.
//! - `distance` (m): from `p_d(γ(0))` along the direction to the scenario's own start (straight
//!   up, `−u3`, if the start is on the path);
//! - `speed` (m/s): `‖ṗ(0)‖` along the start's own velocity direction (north, `u1`, if at rest);
//! - `rate` (rad/s): `‖ω(0)‖` along the start's own rate axis (body `[1, 1, 1]/√3` if at rest);
//! - `k1 k2 k3 k4 pmax`: the paper's gains; `kx kv kr komega`: Lee's. A gain axis applies to
//!   the controllers that read it; the others fly the cell with their own gains.

use core::fmt;
use core::str::FromStr;

use glam::{DMat3, DVec3};

use crate::contender::Contender;
use crate::control::ControllerKind;
use crate::csv::fnv1a64;
use crate::jet::Jet;
use crate::math::{self, U1, U3, rpy_from_world_from_body, world_from_body_rpy};
use crate::outcome::{Convergence, Verdict, fly_refined};
use crate::path::Path;
use crate::scenario::Scenario;

/// Most cells along one axis.
pub const MAX_CELLS_PER_AXIS: usize = 512;

/// What an axis varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AxisName {
    /// Angle of `r3(0)` from level, degrees.
    Tilt,
    /// Horizontal direction of the tilt axis, degrees.
    Azimuth,
    /// Heading, degrees.
    Yaw,
    /// Distance from `p_d(γ(0))`, m.
    Distance,
    /// Initial speed, m/s.
    Speed,
    /// Initial body rate, rad/s.
    Rate,
    /// Paper gain `k1`.
    K1,
    /// Paper gain `k2`.
    K2,
    /// Paper gain `k3`.
    K3,
    /// Paper gain `k4`.
    K4,
    /// Paper saturation bound `pmax`.
    Pmax,
    /// Lee gain `k_x`.
    Kx,
    /// Lee gain `k_v`.
    Kv,
    /// Lee gain `k_R`.
    Kr,
    /// Lee gain `k_Ω`.
    Komega,
}

impl AxisName {
    /// Every name, in the order the docs list them.
    pub const ALL: [AxisName; 15] = [
        AxisName::Tilt,
        AxisName::Azimuth,
        AxisName::Yaw,
        AxisName::Distance,
        AxisName::Speed,
        AxisName::Rate,
        AxisName::K1,
        AxisName::K2,
        AxisName::K3,
        AxisName::K4,
        AxisName::Pmax,
        AxisName::Kx,
        AxisName::Kv,
        AxisName::Kr,
        AxisName::Komega,
    ];

    /// The name as written in `NAME:LO:HI:N`.
    pub fn as_str(&self) -> &'static str {
        match self {
            AxisName::Tilt => "tilt",
            AxisName::Azimuth => "azimuth",
            AxisName::Yaw => "yaw",
            AxisName::Distance => "distance",
            AxisName::Speed => "speed",
            AxisName::Rate => "rate",
            AxisName::K1 => "k1",
            AxisName::K2 => "k2",
            AxisName::K3 => "k3",
            AxisName::K4 => "k4",
            AxisName::Pmax => "pmax",
            AxisName::Kx => "kx",
            AxisName::Kv => "kv",
            AxisName::Kr => "kr",
            AxisName::Komega => "komega",
        }
    }

    /// The unit, for axis labels.
    pub fn unit(&self) -> &'static str {
        match self {
            AxisName::Tilt | AxisName::Azimuth | AxisName::Yaw => "deg",
            AxisName::Distance => "m",
            AxisName::Speed => "m/s",
            AxisName::Rate => "rad/s",
            AxisName::K1 | AxisName::K2 | AxisName::K3 | AxisName::K4 => "1/s",
            AxisName::Pmax => "m/s",
            AxisName::Kx => "N/m",
            AxisName::Kv => "N·s/m",
            AxisName::Kr => "N·m",
            AxisName::Komega => "N·m·s",
        }
    }

    /// The floor of the axis's values and whether the floor itself is allowed: distances, speeds
    /// and rates may be zero, gains must be positive; angles have none.
    fn lowest(&self) -> Option<(f64, bool)> {
        match self {
            AxisName::Tilt | AxisName::Azimuth | AxisName::Yaw => None,
            AxisName::Distance | AxisName::Speed | AxisName::Rate => Some((0.0, true)),
            _ => Some((0.0, false)),
        }
    }
}

impl FromStr for AxisName {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        AxisName::ALL
            .into_iter()
            .find(|a| a.as_str() == s)
            .ok_or_else(|| {
                format!(
                    "unknown axis `{s}` (expected one of {})",
                    AxisName::ALL.map(|a| a.as_str()).join(", ")
                )
            })
    }
}

/// One axis of the grid: `n` cell centres from `lo` to `hi`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axis {
    /// What it varies.
    pub name: AxisName,
    /// First centre.
    pub lo: f64,
    /// Last centre.
    pub hi: f64,
    /// Number of cells.
    pub n: usize,
}

impl Axis {
    /// The centre of cell `i`.
    pub fn centre(&self, i: usize) -> f64 {
        if self.n == 1 {
            0.5 * (self.lo + self.hi)
        } else {
            self.lo + (self.hi - self.lo) * i as f64 / (self.n - 1) as f64
        }
    }

    /// The label `name (unit)`.
    pub fn label(&self) -> String {
        format!("{} ({})", self.name.as_str(), self.name.unit())
    }
}

impl FromStr for Axis {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let parts: Vec<&str> = s.split(':').collect();
        let [name, lo, hi, n] = parts[..] else {
            return Err(format!(
                "axis `{s}`: expected NAME:LO:HI:N, e.g. tilt:0:180:16"
            ));
        };
        let name: AxisName = name.parse().map_err(|e| format!("axis `{s}`: {e}"))?;
        let num = |what: &str, v: &str| -> Result<f64, String> {
            v.trim()
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("axis `{s}`: {what} `{v}` is not a finite number"))
        };
        let (lo, hi) = (num("LO", lo)?, num("HI", hi)?);
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| format!("axis `{s}`: N `{n}` is not a whole number"))?;
        if n == 0 || n > MAX_CELLS_PER_AXIS {
            return Err(format!(
                "axis `{s}`: N must be within 1 … {MAX_CELLS_PER_AXIS} (got {n})"
            ));
        }
        if lo >= hi {
            return Err(format!("axis `{s}`: LO must be below HI (got {lo} ≥ {hi})"));
        }
        if let Some((floor, inclusive)) = name.lowest()
            && (lo < floor || (!inclusive && lo <= floor))
        {
            return Err(format!(
                "axis `{s}`: {} must be {} {floor} (got LO = {lo})",
                name.as_str(),
                if inclusive { "at least" } else { "above" }
            ));
        }
        Ok(Axis { name, lo, hi, n })
    }
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}:{}",
            self.name.as_str(),
            self.lo,
            self.hi,
            self.n
        )
    }
}

/// A whole atlas: the base scenario, two axes, the controllers, and how runs are judged.
#[derive(Clone, Debug, PartialEq)]
pub struct Atlas {
    /// The scenario every cell starts from.
    pub scenario: Scenario,
    /// The horizontal axis.
    pub x: Axis,
    /// The vertical axis.
    pub y: Axis,
    /// The controllers, each flying every cell.
    pub controllers: Vec<Contender>,
    /// When a run has converged, and when to give up.
    pub convergence: Convergence,
    /// Re-runs at dt / 5 where the integration fails.
    pub refine: u32,
}

/// One cell under one controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    /// The controller.
    pub controller: Contender,
    /// Column.
    pub ix: usize,
    /// Row.
    pub iy: usize,
    /// The x axis value.
    pub x: f64,
    /// The y axis value.
    pub y: f64,
    /// The verdict, or why the cell's scenario cannot be flown (one line).
    pub verdict: Result<Verdict, &'static str>,
}

/// The first line of an atlas file: the kind of file and its format (v2: with the build line
/// and the trailer of [`crate::provenance`]).
pub const MAGIC: &str = "# rotorpath atlas v2";

/// The CSV columns of one row.
pub const COLUMNS: &str = "controller,ix,iy,x,y,stop,convergence_secs,peak_thrust_n,peak_rate_radps,altitude_lost_m,negative_thrust_secs,dt_secs,method,accepted_steps,rejected_steps,min_step_secs,error_estimate";

/// How cells are flown besides the grid: the defaults of `rotorpath atlas`'s flags
/// (`--tolerance 0.01 --hold 1 --time-limit 60 --dt 0.005 --refine 2`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// When a run has converged, and when to give up.
    pub convergence: Convergence,
    /// The largest step (dopri5) or the step (RK4), s.
    pub dt_secs: f64,
    /// Re-runs at dt / 5 where the integration fails.
    pub refine: u32,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            convergence: Convergence::default(),
            dt_secs: 0.005,
            refine: 2,
        }
    }
}

impl Atlas {
    /// The atlas `rotorpath atlas` flies: `scenario` with `dt = settings.dt_secs` (its output
    /// spacing widened to at least dt), its duration the time limit; the controllers each once.
    /// Every front end builds its atlas here, so the same inputs give the same rows.
    pub fn build(
        mut scenario: Scenario,
        x: Axis,
        y: Axis,
        controllers: Vec<Contender>,
        settings: Settings,
    ) -> Result<Atlas, String> {
        // The step: RK4's, and dopri5's largest (what `--dt` sets in the CLI).
        scenario.set_step(settings.dt_secs);
        scenario.duration_secs = settings.convergence.time_limit_secs;
        let mut sorted = controllers.clone();
        sorted.sort();
        sorted.dedup();
        if sorted.len() != controllers.len() {
            return Err("a controller is listed twice".into());
        }
        let atlas = Atlas {
            scenario,
            x,
            y,
            controllers,
            convergence: settings.convergence,
            refine: settings.refine,
        };
        atlas.validate()?;
        Ok(atlas)
    }

    /// The whole file: [`Self::header`], a `# shard: K/N` line for a shard, [`COLUMNS`], then
    /// `rows` ([`Cell::row`]), then the trailer that proves them whole
    /// ([`crate::provenance`]), each line ending in a newline.
    pub fn file_text<S: AsRef<str>>(
        &self,
        shard: Option<(usize, usize)>,
        rows: impl IntoIterator<Item = S>,
    ) -> String {
        let mut text = self.header();
        if let Some((k, n)) = shard {
            text.push_str(&format!("# shard: {k}/{n}\n"));
        }
        text.push_str(COLUMNS);
        text.push('\n');
        let mut n = 0;
        for r in rows {
            text.push_str(r.as_ref());
            text.push('\n');
            n += 1;
        }
        crate::provenance::seal(&mut text, n);
        text
    }

    /// Check the axes and the settings (an axis twice, no controller, a bad convergence rule).
    pub fn validate(&self) -> Result<(), String> {
        if self.x.name == self.y.name {
            return Err(format!("--x and --y both vary {}", self.x.name.as_str()));
        }
        if self.controllers.is_empty() {
            return Err("no controller to fly".into());
        }
        self.convergence.validate()?;
        self.scenario.validate().map_err(|e| e.to_string())
    }

    /// Number of rows: cells times controllers.
    pub fn len(&self) -> usize {
        self.x.n * self.y.n * self.controllers.len()
    }

    /// Whether the atlas has no rows (never, once validated).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Row `k` in the file's order (controller, then ix, then iy) as `(controller, ix, iy)`.
    pub fn row_index(&self, k: usize) -> (Contender, usize, usize) {
        let per_controller = self.x.n * self.y.n;
        let c = self.controllers[k / per_controller];
        let rest = k % per_controller;
        (c, rest / self.y.n, rest % self.y.n)
    }

    /// The scenario of cell `(ix, iy)` under `controller`.
    pub fn cell_scenario(&self, controller: Contender, ix: usize, iy: usize) -> Scenario {
        let mut s = controller.scenario(&self.scenario);
        let values = [
            (self.x.name, self.x.centre(ix)),
            (self.y.name, self.y.centre(iy)),
        ];
        apply_start(&mut s, &values);
        let kind = s.controller.kind;
        for (name, v) in values {
            match (name, kind) {
                (AxisName::K1, ControllerKind::Paper) => s.gains.k1 = v,
                (AxisName::K2, ControllerKind::Paper) => s.gains.k2 = v,
                (AxisName::K3, ControllerKind::Paper) => s.gains.k3 = v,
                (AxisName::K4, ControllerKind::Paper) => s.gains.k4 = v,
                (AxisName::Pmax, ControllerKind::Paper) => s.gains.pmax = v,
                (AxisName::Kx, ControllerKind::Lee) => s.controller.kx = Some(v),
                (AxisName::Kv, ControllerKind::Lee) => s.controller.kv = Some(v),
                (AxisName::Kr, ControllerKind::Lee) => s.controller.kr = Some(v),
                (AxisName::Komega, ControllerKind::Lee) => s.controller.komega = Some(v),
                _ => {}
            }
        }
        s
    }

    /// Fly row `k`.
    pub fn cell(&self, k: usize) -> Cell {
        let (controller, ix, iy) = self.row_index(k);
        let scenario = self.cell_scenario(controller, ix, iy);
        let verdict =
            fly_refined(&scenario, &self.convergence, self.refine).map_err(|_| "cannot_fly");
        Cell {
            controller,
            ix,
            iy,
            x: self.x.centre(ix),
            y: self.y.centre(iy),
            verdict,
        }
    }

    /// The header lines (each starting `# `): the format ([`MAGIC`]), the build that computed
    /// the rows ([`crate::provenance::build_line`]), then what identifies the atlas — a shard
    /// or a merge of shards must carry the same ones. The scenario enters as the FNV-1a digest
    /// of its TOML.
    pub fn header(&self) -> String {
        let toml = self
            .scenario
            .to_toml_string()
            .unwrap_or_else(|e| e.to_string());
        let c = &self.convergence;
        format!(
            "{MAGIC}\n{}# scenario: {} (fnv1a64 {:#018x})\n# x: {}\n# y: {}\n# controllers: {}\n# convergence: tolerance_m {} hold_secs {} time_limit_secs {} dt_secs {} refine {}\n# integrator: {} tolerance {}\n",
            crate::provenance::build_line(),
            self.scenario.name.replace('\n', " "),
            fnv1a64(toml.as_bytes()),
            self.x,
            self.y,
            self.controllers
                .iter()
                .map(|c| c.as_str())
                .collect::<Vec<_>>()
                .join(","),
            c.tolerance_m,
            c.hold_secs,
            c.time_limit_secs,
            self.scenario.dt_secs,
            self.refine,
            self.scenario.integrator.method.as_str(),
            self.scenario.integrator.tolerance
        )
    }

    /// Where the scenario's own start lies on the axes, when both axes are start conditions
    /// inside their ranges (the plot marks it).
    pub fn own_start(&self) -> Option<(f64, f64)> {
        let x = start_value(&self.scenario, self.x.name)?;
        let y = start_value(&self.scenario, self.y.name)?;
        let inside = |a: &Axis, v: f64| v >= a.lo - 1e-9 && v <= a.hi + 1e-9;
        (inside(&self.x, x) && inside(&self.y, y)).then_some((x, y))
    }
}

/// One field of an atlas row, typed: what the CSV writes ([`Cell::row`]) and the page's
/// `window.rotorpath.atlas` gives as a JS value are both made from it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Field {
    /// A name (the controller, the stop, the method).
    Text(&'static str),
    /// An index or a count.
    Count(u64),
    /// A number, written shortest round-trip.
    Number(f64),
    /// Not defined (a cell that could not be flown; no convergence time).
    Empty,
}

impl fmt::Display for Field {
    /// The field as the CSV writes it: empty where not defined.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Field::Text(t) => f.write_str(t),
            Field::Count(n) => write!(f, "{n}"),
            Field::Number(x) => write!(f, "{x}"),
            Field::Empty => Ok(()),
        }
    }
}

/// The number of [`COLUMNS`].
pub const COLUMN_COUNT: usize = 17;

impl Cell {
    /// The row's fields by column name, in the order of [`COLUMNS`]: the one definition of an
    /// atlas row, for the CSV and the page's JS object alike.
    pub fn fields(&self) -> [(&'static str, Field); COLUMN_COUNT] {
        use Field::{Count, Empty, Number, Text};
        let head = [
            ("controller", Text(self.controller.as_str())),
            ("ix", Count(self.ix as u64)),
            ("iy", Count(self.iy as u64)),
            ("x", Number(self.x)),
            ("y", Number(self.y)),
        ];
        let tail = match &self.verdict {
            Ok(v) => [
                ("stop", Text(v.ending.as_str())),
                ("convergence_secs", v.convergence_secs.map_or(Empty, Number)),
                ("peak_thrust_n", Number(v.peak_thrust_n)),
                ("peak_rate_radps", Number(v.peak_rate_radps)),
                ("altitude_lost_m", Number(v.altitude_lost_m)),
                ("negative_thrust_secs", Number(v.negative_thrust_secs)),
                ("dt_secs", Number(v.dt_secs)),
                ("method", Text(v.steps.method.as_str())),
                ("accepted_steps", Count(v.steps.accepted)),
                ("rejected_steps", Count(v.steps.rejected)),
                ("min_step_secs", Number(v.steps.min_step_secs)),
                ("error_estimate", Number(v.steps.error_estimate)),
            ],
            Err(reason) => [
                ("stop", Text(reason)),
                ("convergence_secs", Empty),
                ("peak_thrust_n", Empty),
                ("peak_rate_radps", Empty),
                ("altitude_lost_m", Empty),
                ("negative_thrust_secs", Empty),
                ("dt_secs", Empty),
                ("method", Empty),
                ("accepted_steps", Empty),
                ("rejected_steps", Empty),
                ("min_step_secs", Empty),
                ("error_estimate", Empty),
            ],
        };
        let mut fields = [("", Empty); COLUMN_COUNT];
        for (slot, field) in fields.iter_mut().zip(head.into_iter().chain(tail)) {
            *slot = field;
        }
        fields
    }

    /// The CSV row (no newline): [`Self::fields`] joined by commas (shortest round-trip
    /// numbers, empty fields where not defined).
    pub fn row(&self) -> String {
        let mut row = String::new();
        for (i, (_, field)) in self.fields().iter().enumerate() {
            if i > 0 {
                row.push(',');
            }
            // Writing to a String cannot fail.
            let _ = fmt::Write::write_fmt(&mut row, format_args!("{field}"));
        }
        row
    }
}

/// `R = Rot(a, tilt) Rz(yaw)`, `a = [cos az, sin az, 0]`, all in radians.
pub fn world_from_body_tilt(tilt: f64, azimuth: f64, yaw: f64) -> DMat3 {
    let (s, c) = math::sin_cos(azimuth);
    DMat3::from_axis_angle(DVec3::new(c, s, 0.0), tilt) * DMat3::from_rotation_z(yaw)
}

/// `(tilt, azimuth, yaw)` of `R` in radians (azimuth 0 where the tilt is 0 or 180°).
pub fn tilt_azimuth_yaw(r: DMat3) -> (f64, f64, f64) {
    let r3 = r.z_axis;
    let tilt = math::acos(r3.z.clamp(-1.0, 1.0));
    let axis = U3.cross(r3);
    let azimuth = if axis.length() > 1e-12 {
        math::atan2(axis.y, axis.x)
    } else {
        0.0
    };
    let (s, c) = math::sin_cos(azimuth);
    let tilt_only = DMat3::from_axis_angle(DVec3::new(c, s, 0.0), tilt);
    let rz = tilt_only.transpose() * r;
    (tilt, azimuth, math::atan2(rz.x_axis.y, rz.x_axis.x))
}

fn start_value(s: &Scenario, name: AxisName) -> Option<f64> {
    let [roll, pitch, yaw] = s.initial.attitude_rpy_deg.map(f64::to_radians);
    let r = world_from_body_rpy(roll, pitch, yaw);
    let (tilt, az, yw) = tilt_azimuth_yaw(r);
    let p = DVec3::from_array(s.initial.position);
    Some(match name {
        AxisName::Tilt => tilt.to_degrees(),
        AxisName::Azimuth => az.to_degrees(),
        AxisName::Yaw => yw.to_degrees(),
        AxisName::Distance => (p - path_start(s)).length(),
        AxisName::Speed => (r * DVec3::from_array(s.initial.velocity_body)).length(),
        AxisName::Rate => DVec3::from_array(s.initial.omega_body).length(),
        _ => return None,
    })
}

fn path_start(s: &Scenario) -> DVec3 {
    s.path.eval::<1>(Jet::constant(s.initial.gamma)).pd.value()
}

/// Set the start conditions among `values`; every other field stays the scenario's.
fn apply_start(s: &mut Scenario, values: &[(AxisName, f64)]) {
    let get = |n: AxisName| values.iter().find(|(m, _)| *m == n).map(|(_, v)| *v);
    let [roll, pitch, yaw] = s.initial.attitude_rpy_deg.map(f64::to_radians);
    let r_old = world_from_body_rpy(roll, pitch, yaw);
    let velocity_world = r_old * DVec3::from_array(s.initial.velocity_body);
    let mut r = r_old;
    if get(AxisName::Tilt).is_some()
        || get(AxisName::Azimuth).is_some()
        || get(AxisName::Yaw).is_some()
    {
        let (t0, a0, y0) = tilt_azimuth_yaw(r_old);
        let deg = |n: AxisName, own: f64| get(n).map(f64::to_radians).unwrap_or(own);
        r = world_from_body_tilt(
            deg(AxisName::Tilt, t0),
            deg(AxisName::Azimuth, a0),
            deg(AxisName::Yaw, y0),
        );
        let (roll, pitch, yaw) = rpy_from_world_from_body(r);
        s.initial.attitude_rpy_deg = [roll.to_degrees(), pitch.to_degrees(), yaw.to_degrees()];
        // Write back what the scenario will rebuild, so velocities below use the same R.
        let [roll, pitch, yaw] = s.initial.attitude_rpy_deg.map(f64::to_radians);
        r = world_from_body_rpy(roll, pitch, yaw);
        s.initial.velocity_body = (r.transpose() * velocity_world).to_array();
    }
    if let Some(d) = get(AxisName::Distance) {
        let pd = path_start(s);
        let offset = DVec3::from_array(s.initial.position) - pd;
        let dir = if offset.length() > 1e-12 {
            offset.normalize()
        } else {
            -U3
        };
        s.initial.position = (pd + d * dir).to_array();
    }
    if let Some(v) = get(AxisName::Speed) {
        let dir = if velocity_world.length() > 1e-12 {
            velocity_world.normalize()
        } else {
            U1
        };
        s.initial.velocity_body = (r.transpose() * (v * dir)).to_array();
    }
    if let Some(w) = get(AxisName::Rate) {
        let own = DVec3::from_array(s.initial.omega_body);
        let dir = if own.length() > 1e-12 {
            own.normalize()
        } else {
            DVec3::ONE.normalize()
        };
        s.initial.omega_body = (w * dir).to_array();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn atlas(x: &str, y: &str) -> Atlas {
        Atlas {
            scenario: Scenario::paper(),
            x: x.parse().expect("x axis"),
            y: y.parse().expect("y axis"),
            controllers: vec![Contender::Paper],
            convergence: Convergence::default(),
            refine: 2,
        }
    }

    #[test]
    fn axes_parse_and_bad_ones_say_why() {
        let a: Axis = "tilt:0:180:16".parse().expect("valid");
        assert_eq!((a.centre(0), a.centre(15)), (0.0, 180.0));
        assert_eq!(a.to_string(), "tilt:0:180:16");
        for (bad, what) in [
            ("spin:0:1:4", "unknown axis"),
            ("tilt:10:10:4", "LO must be below HI"),
            ("tilt:0:180:0", "N must be within"),
            ("tilt:0:180:100000", "N must be within"),
            ("tilt:0:nan:4", "not a finite number"),
            ("tilt:0:180", "expected NAME:LO:HI:N"),
            ("k1:0:2:4", "above 0"),
            ("speed:-1:2:4", "at least 0"),
            ("tilt:0:180:2.5", "whole number"),
        ] {
            let e = bad.parse::<Axis>().expect_err(bad);
            assert!(e.contains(what), "{bad}: {e}");
        }
    }

    #[test]
    fn the_paper_start_decomposes_and_recomposes() {
        let s = Scenario::paper();
        let a = atlas("tilt:0:180:16", "azimuth:0:360:16");
        assert_eq!(
            a.own_start().map(|(x, y)| (x.round(), y.round())),
            Some((180.0, 0.0)),
            "R(0) = diag(1, −1, −1) is tilt 180° about north"
        );
        // The cell at the paper's own start is the paper's start.
        let cell = a.cell_scenario(Contender::Paper, 15, 0);
        let r = |s: &Scenario| {
            let [r, p, y] = s.initial.attitude_rpy_deg.map(f64::to_radians);
            world_from_body_rpy(r, p, y)
        };
        assert!((r(&cell).z_axis - r(&s).z_axis).length() < 1e-12);
        let v = |s: &Scenario| r(s) * DVec3::from_array(s.initial.velocity_body);
        assert!(
            (v(&cell) - v(&s)).length() < 1e-12,
            "velocity kept in the world frame"
        );
        for (t, az, yaw) in [(0.3, 1.0, -2.0), (2.0, -0.5, 0.4), (1.0, 3.0, 3.0)] {
            let (t2, az2, yaw2) = tilt_azimuth_yaw(world_from_body_tilt(t, az, yaw));
            assert!(
                (t - t2).abs() < 1e-12 && (az - az2).abs() < 1e-12 && (yaw - yaw2).abs() < 1e-12
            );
        }
    }

    #[test]
    fn start_and_gain_axes_set_what_they_name() {
        let a = atlas("distance:1:100:4", "k1:0.5:2:4");
        let s = a.cell_scenario(Contender::Paper, 3, 0);
        let d = (DVec3::from_array(s.initial.position) - path_start(&s)).length();
        assert!((d - 100.0).abs() < 1e-9, "distance {d}");
        assert_eq!(s.gains.k1, 0.5);
        let lee = a.cell_scenario(Contender::Lee, 3, 0);
        assert_eq!(
            lee.gains,
            Scenario::paper().gains,
            "a paper gain axis leaves Lee alone"
        );
        let b = atlas("speed:0:10:3", "rate:0:4:3");
        let s = b.cell_scenario(Contender::Paper, 2, 2);
        let [roll, pitch, yaw] = s.initial.attitude_rpy_deg.map(f64::to_radians);
        let vw = world_from_body_rpy(roll, pitch, yaw) * DVec3::from_array(s.initial.velocity_body);
        assert!((vw.length() - 10.0).abs() < 1e-12 && (vw.normalize() - U1).length() < 1e-12);
        assert!((DVec3::from_array(s.initial.omega_body).length() - 4.0).abs() < 1e-12);
    }

    #[test]
    fn build_sets_the_cli_flight_and_refuses_a_repeated_controller() {
        let (x, y) = (
            "tilt:0:180:2".parse().expect("x"),
            "azimuth:0:360:2".parse().expect("y"),
        );
        let mut s = Scenario::paper();
        s.output_every_secs = 0.001;
        let a = Atlas::build(s.clone(), x, y, vec![Contender::Paper], Settings::default())
            .expect("valid");
        assert_eq!(
            (
                a.scenario.dt_secs,
                a.scenario.duration_secs,
                a.scenario.output_every_secs
            ),
            (0.005, 60.0, 0.005),
            "dt 5 ms, the time limit as duration, the output spacing widened to dt"
        );
        assert_eq!(a.refine, 2);
        let e = Atlas::build(
            s,
            x,
            y,
            vec![Contender::Lee, Contender::Lee],
            Settings::default(),
        )
        .expect_err("lee twice");
        assert!(e.contains("listed twice"), "{e}");
        let text = a.file_text(Some((1, 3)), ["r0", "r1"]);
        assert!(text.starts_with(&a.header()), "{text}");
        assert!(crate::provenance::check(&text).is_ok(), "{text}");
        assert!(
            text.contains(&format!(
                "# shard: 1/3\n{COLUMNS}\nr0\nr1\n# end: rows 2 fnv1a64 0x"
            )),
            "{text}"
        );
    }

    /// The row's fields are [`COLUMNS`], in order; the CSV row is the committed files' bytes
    /// (a row of `assets/results/atlas/paper-k1-k3.csv`, with `ix` 3), and a cell that could
    /// not be flown has only its head and reason.
    #[test]
    fn a_row_is_its_fields_in_the_columns_order() {
        let mut steps = crate::integrator::StepStats::new(crate::integrator::Method::Dopri5);
        steps.accepted = 6577;
        steps.rejected = 1;
        steps.min_step_secs = 0.0006213188171386719;
        steps.error_estimate = 0.0000013846281118516534;
        let verdict = Verdict {
            ending: crate::outcome::Ending::Converged,
            convergence_secs: Some(25.275503487586285),
            end_secs: 26.3,
            final_e1_m: 0.001,
            peak_thrust_n: 49.939491949045944,
            peak_rate_radps: 6.79414094515656,
            peak_tau_radps2: 100.0,
            altitude_lost_m: 11.270724037341163,
            negative_thrust_secs: 0.2941020727157593,
            dt_secs: 0.005,
            steps,
        };
        let mut cell = Cell {
            controller: Contender::Paper,
            ix: 3,
            iy: 0,
            x: 0.25,
            y: 1.0,
            verdict: Ok(verdict),
        };
        let names: Vec<&str> = cell.fields().iter().map(|(name, _)| *name).collect();
        assert_eq!(names.join(","), COLUMNS);
        assert_eq!(
            cell.row(),
            "paper,3,0,0.25,1,converged,25.275503487586285,49.939491949045944,6.79414094515656,11.270724037341163,0.2941020727157593,0.005,dopri5,6577,1,0.0006213188171386719,0.0000013846281118516534"
        );
        cell.verdict = Ok(Verdict {
            ending: crate::outcome::Ending::TimeLimit,
            convergence_secs: None,
            ..verdict
        });
        assert!(
            cell.row().starts_with("paper,3,0,0.25,1,time_limit,,49.9"),
            "{}",
            cell.row()
        );
        cell.controller = Contender::LeeNonnegative;
        cell.verdict = Err("cannot fly");
        let names: Vec<&str> = cell.fields().iter().map(|(name, _)| *name).collect();
        assert_eq!(names.join(","), COLUMNS);
        assert_eq!(
            cell.row(),
            "lee-nonnegative,3,0,0.25,1,cannot fly,,,,,,,,,,,"
        );
    }

    #[test]
    fn rows_are_ordered_by_controller_then_ix_then_iy() {
        let mut a = atlas("tilt:0:180:3", "azimuth:0:360:2");
        a.controllers = vec![Contender::Paper, Contender::Lee];
        let order: Vec<_> = (0..a.len()).map(|k| a.row_index(k)).collect();
        assert_eq!(order[0], (Contender::Paper, 0, 0));
        assert_eq!(order[1], (Contender::Paper, 0, 1));
        assert_eq!(order[2], (Contender::Paper, 1, 0));
        assert_eq!(order[6], (Contender::Lee, 0, 0));
        assert_eq!(a.len(), 12);
        a.y = a.x;
        assert!(a.validate().expect_err("same axis").contains("both vary"));
    }
}
