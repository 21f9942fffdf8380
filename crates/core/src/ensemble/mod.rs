//! An ensemble: many vehicles of one scenario flown at once from different starts, each a run
//! of its own, advanced together in simulated time — what the page draws live, hundreds at a
//! time, while the gains are tuned.
//!
//! The starts come three ways ([`Mode`]):
//! - [`Mode::Sweep`]: drawn exactly as `rotorpath sweep` draws them ([`crate::sweep`]): with
//!   the same options and seed, vehicle `i` *is* the sweep's run `i`, and flown to its end its
//!   row is the sweep file's row, to the bit (one loop flies both: [`crate::sweep::Refining`]);
//! - [`Mode::Grid`]: one vehicle per cell of an atlas grid ([`crate::atlas`]), the cell's
//!   scenario;
//! - [`Mode::Perturbed`]: the scenario's own start, each vehicle perturbed ([`Perturbation`]).
//!
//! With a comparison controller ([`Ensemble::new`]'s `compare`), vehicles `n … 2n − 1` fly
//! the same starts under it, vehicle `n + i` beside vehicle `i`.
//!
//! Every run is judged as the sweep judges one (the sweep options' tolerance, hold, time
//! limit, dt and refinement) and reports the sweep's [`Outcome`]; [`Ensemble::file`] writes
//! them as the sweep's CSV.

mod perturb;

use glam::{DQuat, DVec3};

pub use perturb::{MAX_FRACTION, MAX_ROTOR_LAG_SECS, Perturbation};

use crate::atlas::{Atlas, Axis, Settings};
use crate::contender::Contender;
use crate::control::{ControllerKind, LeeThrust};
use crate::outcome::{Convergence, Ending};
use crate::scenario::Scenario;
use crate::sweep::{self, Outcome, Refining, Start, Sweep};

/// The most vehicles an ensemble flies under one controller.
pub const MAX_VEHICLES: usize = 1024;

/// Where the vehicles start.
#[derive(Clone, Debug, PartialEq)]
pub enum Mode {
    /// The sweep's random starts (the options' seed and bounds).
    Sweep,
    /// One vehicle per cell of the grid `x` × `y` (file order: `ix`, then `iy`).
    Grid {
        /// The horizontal axis.
        x: Axis,
        /// The vertical axis.
        y: Axis,
    },
    /// The scenario's own start, each vehicle perturbed (drawn from the options' seed).
    Perturbed(Perturbation),
}

impl Mode {
    /// `sweep`, `grid` or `perturbed`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Mode::Sweep => "sweep",
            Mode::Grid { .. } => "grid",
            Mode::Perturbed(_) => "perturbed",
        }
    }
}

/// An ensemble: the scenario, how its starts are made, the comparison, checked.
#[derive(Clone, Debug)]
pub struct Ensemble {
    sweep: Sweep,
    mode: Mode,
    /// The grid's atlas (its cells' scenarios), in grid mode: the scenario's own controller
    /// first, then the comparison's.
    grid: Option<Atlas>,
    own: Contender,
    compare: Option<Contender>,
    /// Vehicles per controller.
    n: usize,
}

/// One vehicle in flight.
#[derive(Clone, Debug)]
pub struct Member {
    k: usize,
    run: Refining,
}

/// Where a vehicle is and how it fares, for drawing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Simulated time, s.
    pub time_secs: f64,
    /// Position, world NED, m.
    pub position_world: DVec3,
    /// Attitude, `world_from_body`.
    pub world_from_body: DQuat,
    /// `‖e1‖`, m (the true error; `NaN` once the controller has no output).
    pub e1_m: f64,
    /// How the run ended, or `None` while it flies.
    pub ending: Option<Ending>,
}

impl Ensemble {
    /// An ensemble of `base` with the sweep `options` (its runs the vehicles per controller,
    /// at most [`MAX_VEHICLES`]; its seed, bounds and judging rules), starts by `mode`, and
    /// optionally a comparison controller flying the same starts. In grid mode the vehicles
    /// are the grid's cells (`options.runs` must equal them). A one-line error naming the
    /// option otherwise.
    pub fn new(
        base: Scenario,
        options: sweep::Options,
        mode: Mode,
        compare: Option<Contender>,
    ) -> Result<Ensemble, String> {
        let n = usize::try_from(options.runs).unwrap_or(usize::MAX);
        if n > MAX_VEHICLES {
            return Err(format!(
                "n: at most {MAX_VEHICLES} vehicles (got {})",
                options.runs
            ));
        }
        if let Mode::Perturbed(p) = &mode {
            p.validate()?;
        }
        let own = own_contender(&base);
        if compare == Some(own) {
            return Err(format!(
                "compare: the scenario already flies {}; pick another controller",
                own.as_str()
            ));
        }
        let grid = match &mode {
            Mode::Grid { x, y } => {
                if x.n * y.n != n {
                    return Err(format!(
                        "n: a {} × {} grid has {} vehicles (got {n})",
                        x.n,
                        y.n,
                        x.n * y.n
                    ));
                }
                let settings = Settings {
                    convergence: Convergence {
                        tolerance_m: options.tolerance_m,
                        hold_secs: options.hold_secs,
                        time_limit_secs: options.time_limit_secs,
                    },
                    dt_secs: options.dt_secs,
                    refine: options.refine,
                };
                let controllers = [Some(own), compare].into_iter().flatten().collect();
                Some(Atlas::build(base.clone(), *x, *y, controllers, settings)?)
            }
            _ => None,
        };
        let sweep = Sweep::new(base, options)?;
        Ok(Ensemble {
            sweep,
            mode,
            grid,
            own,
            compare,
            n,
        })
    }

    /// Vehicles per controller.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Every vehicle: `n`, or `2 n` with a comparison.
    pub fn len(&self) -> usize {
        self.n * if self.compare.is_some() { 2 } else { 1 }
    }

    /// Never: an ensemble has at least one vehicle.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The options (the sweep's).
    pub fn options(&self) -> &sweep::Options {
        self.sweep.options()
    }

    /// How the starts are made.
    pub fn mode(&self) -> &Mode {
        &self.mode
    }

    /// The scenario the starts are made around.
    pub fn base(&self) -> &Scenario {
        self.sweep.base()
    }

    /// The controller vehicle `k` flies: the scenario's own for `k < n`, the comparison's
    /// after.
    pub fn controller(&self, k: usize) -> Contender {
        match self.compare {
            Some(c) if k >= self.n => c,
            _ => self.own,
        }
    }

    /// The comparison controller, if any.
    pub fn compare(&self) -> Option<Contender> {
        self.compare
    }

    /// Vehicle `k`'s start for the step `dt_secs` (the options' dt, or finer after a
    /// refinement).
    pub fn start(&self, k: usize, dt_secs: f64) -> Result<Start, String> {
        if k >= self.len() {
            return Err(format!(
                "vehicle {k}: the ensemble has {} vehicles",
                self.len()
            ));
        }
        let i = k % self.n;
        let index = i as u64;
        let o = self.sweep.options();
        let mut start = match (&self.mode, &self.grid) {
            (Mode::Sweep, _) => self.sweep.start(index, dt_secs)?,
            (Mode::Grid { .. }, Some(atlas)) => {
                let (_, ix, iy) = atlas.row_index(i);
                let mut scenario = atlas.cell_scenario(self.controller(k), ix, iy);
                scenario.name = format!("{}: grid cell ({ix}, {iy})", self.base().name);
                scenario.set_step(dt_secs);
                Start {
                    index,
                    seed: 0,
                    antipodal: false,
                    scenario,
                }
            }
            (Mode::Perturbed(p), _) => {
                let (mut scenario, seed) = p.apply(self.base(), o.seed, index);
                scenario.set_step(dt_secs);
                scenario.duration_secs = o.time_limit_secs;
                Start {
                    index,
                    seed,
                    antipodal: false,
                    scenario,
                }
            }
            (Mode::Grid { .. }, None) => unreachable!("a grid ensemble has its atlas"),
        };
        if let (Some(c), false) = (self.compare, matches!(self.mode, Mode::Grid { .. }))
            && k >= self.n
        {
            let name = start.scenario.name.clone();
            start.scenario = c.scenario(&start.scenario);
            start.scenario.name = format!("{name} under {}", c.as_str());
        }
        start
            .scenario
            .validate()
            .map_err(|e| format!("vehicle {k}: {e}"))?;
        Ok(start)
    }

    /// Vehicle `k` ready to fly.
    pub fn member(&self, k: usize) -> Result<Member, String> {
        let o = self.sweep.options();
        let run = Refining::new(
            self.start(k, o.dt_secs)?,
            o.tolerance_m,
            o.hold_secs,
            o.refine,
        )?;
        Ok(Member { k, run })
    }

    /// Fly `member` on until its simulated time reaches `until_secs` or its run ends; `true`
    /// once it has ended.
    pub fn advance(&self, member: &mut Member, until_secs: f64) -> Result<bool, String> {
        let k = member.k;
        while member.run.flyer().sim().time_secs() < until_secs {
            if member.run.step(|dt_secs| self.start(k, dt_secs))?.is_some() {
                return Ok(true);
            }
        }
        Ok(member.run.flyer().ending().is_some())
    }

    /// The file of the per-vehicle outcomes (in vehicle order). Sweep mode without a
    /// comparison writes [`Sweep::file`] itself — the bytes `rotorpath sweep` writes with the
    /// same options. Otherwise the same columns, after a `controller` column, under a header
    /// that says how the starts were made.
    pub fn file(&self, outcomes: &[Outcome]) -> String {
        self.file_of_rows(outcomes.iter().map(sweep::row))
    }

    /// [`Self::file`] from the rows already written ([`sweep::row`], vehicle `k`'s at `k`):
    /// what the page writes from the rows its workers sent.
    pub fn file_of_rows<S: AsRef<str>>(&self, rows: impl IntoIterator<Item = S>) -> String {
        if self.mode == Mode::Sweep && self.compare.is_none() {
            return self.sweep.file_of_rows(None, rows);
        }
        let mut text = self.sweep.identity().replacen(sweep::MAGIC, MAGIC, 1);
        text.push_str(&format!("# mode: {}\n", self.describe_mode()));
        text.push_str(&format!(
            "# controllers: {}\n",
            [Some(self.own), self.compare]
                .into_iter()
                .flatten()
                .map(|c| c.as_str())
                .collect::<Vec<_>>()
                .join(",")
        ));
        text.push_str("controller,");
        text.push_str(sweep::HEADER);
        text.push('\n');
        let mut n = 0;
        for (k, r) in rows.into_iter().enumerate() {
            text.push_str(self.controller(k).as_str());
            text.push(',');
            text.push_str(r.as_ref());
            text.push('\n');
            n += 1;
        }
        crate::provenance::seal(&mut text, n);
        text
    }

    fn describe_mode(&self) -> String {
        match &self.mode {
            Mode::Sweep => "sweep".into(),
            Mode::Grid { x, y } => format!("grid x {x} y {y}"),
            Mode::Perturbed(p) => format!(
                "perturbed mass {} inertia {} rotor_lag_secs {} noise {}",
                p.mass_fraction, p.inertia_fraction, p.rotor_lag_secs, p.noise_fraction
            ),
        }
    }
}

/// The first line of an ensemble file that is not a plain sweep's (other modes, or with a
/// comparison).
pub const MAGIC: &str = "# rotorpath ensemble v1";

/// The contender that flies `scenario` as it is: Lee's (signed or not) for Lee's
/// controller, the paper's otherwise.
pub fn own_contender(scenario: &Scenario) -> Contender {
    match (scenario.controller.kind, scenario.controller.thrust) {
        (ControllerKind::Lee, Some(LeeThrust::Nonnegative)) => Contender::LeeNonnegative,
        (ControllerKind::Lee, _) => Contender::Lee,
        _ => Contender::Paper,
    }
}

impl Member {
    /// The vehicle's number in the ensemble.
    pub fn k(&self) -> usize {
        self.k
    }

    /// Where it is now.
    pub fn pose(&self) -> Pose {
        let flyer = self.run.flyer();
        let sim = flyer.sim();
        let body = &sim.state().body;
        Pose {
            time_secs: sim.time_secs(),
            position_world: body.position_world,
            world_from_body: DQuat::from_mat3(&body.world_from_body),
            e1_m: sim.tracking_error().map_or(f64::NAN, |e| e.length()),
            ending: flyer.ending(),
        }
    }

    /// How the run ended, or `None` while it flies.
    pub fn ending(&self) -> Option<Ending> {
        self.run.flyer().ending()
    }

    /// What the run measured (the sweep's row, once it has ended).
    pub fn outcome(&self) -> Outcome {
        self.run.flyer().outcome()
    }

    /// The start flown now (after a refinement, the one at the finer dt): the scenario a click
    /// on the vehicle flies as the main flight.
    pub fn start(&self) -> &Start {
        self.run.start()
    }
}

#[cfg(test)]
mod tests;
