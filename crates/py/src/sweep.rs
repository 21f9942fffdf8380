//! `rotorpath.sweep(...)`: many random starts around a scenario, as `rotorpath sweep` flies
//! them — the core's [`Sweep`] from the same options, flown run by run in parallel (rayon, the
//! GIL released), returned as the CLI's file text, the summary line, and columns.

use std::time::Instant;

use numpy::PyArray1;
use pyo3::exceptions::{PyIndexError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rotorpath_core::sweep::{HEADER, Options, Outcome, Sweep, summary};

use crate::atlas::parse_shard;
use crate::flight::apply_overrides;
use crate::guard::unwinding;
use crate::parallel::fly_all;
use crate::scenario::Scenario;

/// A sweep: `text` is the file `rotorpath sweep --out` writes for the same options (header
/// lines, columns, one row per run, the trailer), `summary` its summary line; `columns()` the
/// same rows as arrays (numbers as float64, NaN where the file's field is empty; `index`,
/// `seed` and step counts as uint64 / int64; `antipodal`, `thrust_went_negative` as bool;
/// `stop`, `method` as lists of str).
#[pyclass(module = "rotorpath", frozen)]
#[derive(Debug)]
pub struct SweepResult {
    text: String,
    summary: String,
    outcomes: Vec<Outcome>,
    sweep: Sweep,
}

fn floats(o: &[Outcome], f: impl Fn(&Outcome) -> f64) -> Vec<f64> {
    o.iter().map(f).collect()
}

#[pymethods]
impl SweepResult {
    /// The CLI's file text.
    #[getter]
    fn text(&self) -> String {
        self.text.clone()
    }

    /// The summary line the CLI prints (converged fraction, convergence times, failures,
    /// peaks, speed).
    #[getter]
    fn summary(&self) -> String {
        self.summary.clone()
    }

    /// Rows (runs).
    fn __len__(&self) -> usize {
        self.outcomes.len()
    }

    /// The column names of the file (`index,seed,antipodal,...`).
    #[staticmethod]
    fn column_names() -> Vec<&'static str> {
        HEADER.split(',').collect()
    }

    /// `{column: array or list}` for every column of the file, row for row.
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let o = &self.outcomes;
        let d = PyDict::new(py);
        let ints = |f: &dyn Fn(&Outcome) -> u64| o.iter().map(f).collect::<Vec<u64>>();
        let bools = |f: &dyn Fn(&Outcome) -> bool| o.iter().map(f).collect::<Vec<bool>>();
        d.set_item("index", PyArray1::from_vec(py, ints(&|x| x.index)))?;
        d.set_item("seed", PyArray1::from_vec(py, ints(&|x| x.seed)))?;
        d.set_item("antipodal", PyArray1::from_vec(py, bools(&|x| x.antipodal)))?;
        for (name, values) in [
            ("tilt_deg", floats(o, |x| x.tilt_deg)),
            ("r3_r3d_deg", floats(o, |x| x.r3_r3d_deg)),
            ("distance_m", floats(o, |x| x.distance_m)),
            ("speed_mps", floats(o, |x| x.speed_mps)),
            ("rate_radps", floats(o, |x| x.rate_radps)),
            (
                "convergence_secs",
                floats(o, |x| x.convergence_secs.unwrap_or(f64::NAN)),
            ),
            ("peak_thrust_n", floats(o, |x| x.peak_thrust_n)),
            ("peak_tau_radps2", floats(o, |x| x.peak_tau_radps2)),
            ("peak_torque_nm", floats(o, |x| x.peak_torque_nm)),
        ] {
            d.set_item(name, PyArray1::from_vec(py, values))?;
        }
        d.set_item(
            "thrust_went_negative",
            PyArray1::from_vec(py, bools(&|x| x.thrust_went_negative)),
        )?;
        d.set_item(
            "stop",
            PyList::new(py, o.iter().map(|x| x.ending.as_str()))?,
        )?;
        for (name, values) in [
            ("end_secs", floats(o, |x| x.end_secs)),
            ("final_e1_m", floats(o, |x| x.final_e1_m)),
            ("dt_secs", floats(o, |x| x.dt_secs)),
            ("peak_rate_radps", floats(o, |x| x.peak_rate_radps)),
        ] {
            d.set_item(name, PyArray1::from_vec(py, values))?;
        }
        d.set_item(
            "method",
            PyList::new(py, o.iter().map(|x| x.steps.method.as_str()))?,
        )?;
        d.set_item(
            "accepted_steps",
            PyArray1::from_vec(py, ints(&|x| x.steps.accepted)),
        )?;
        d.set_item(
            "rejected_steps",
            PyArray1::from_vec(py, ints(&|x| x.steps.rejected)),
        )?;
        d.set_item(
            "min_step_secs",
            PyArray1::from_vec(py, floats(o, |x| x.steps.min_step_secs)),
        )?;
        d.set_item(
            "error_estimate",
            PyArray1::from_vec(py, floats(o, |x| x.steps.error_estimate)),
        )?;
        Ok(d)
    }

    /// Run `index`'s scenario (what `rotorpath sweep --replay INDEX --write-scenario FILE`
    /// writes; flying it gives that run's row). Any index of the sweep, flown or not by this
    /// shard. Flies the run once to know its step (a refined run's dt).
    fn scenario(&self, py: Python<'_>, index: u64) -> PyResult<Scenario> {
        if index >= self.sweep.options().runs {
            return Err(PyIndexError::new_err(format!(
                "index: {index} is not a run of this sweep (runs: {})",
                self.sweep.options().runs
            )));
        }
        let sweep = &self.sweep;
        let replayed = py.detach(|| unwinding("sweep", || sweep.replay(index)))?;
        let (text, _) = replayed.map_err(PyValueError::new_err)?;
        let inner = rotorpath_core::Scenario::from_toml_str(&text)
            .map_err(|e| PyValueError::new_err(format!("run {index}: {e}")))?;
        Ok(Scenario { inner })
    }

    /// The rows as a pandas DataFrame (`ImportError` without pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::guard::data_frame(
            py,
            "SweepResult.to_pandas()",
            self.columns(py)?,
            Self::column_names(),
        )
    }

    fn __repr__(&self) -> String {
        let converged = self
            .outcomes
            .iter()
            .filter(|o| o.convergence_secs.is_some())
            .count();
        format!(
            "SweepResult(runs={}, converged={converged}, seed={})",
            self.outcomes.len(),
            self.sweep.options().seed
        )
    }
}

/// Random starts around a scenario, flown as `rotorpath sweep` flies them. The keywords are the
/// CLI's flags (`--gamma-span` is `gamma_span`); `distances` (m) switches to the distance
/// scan. `progress(done, total)` is called about ten times a second (the GIL released
/// meanwhile); an exception it raises stops the sweep and is raised here.
#[pyfunction]
#[pyo3(signature = (scenario, *, runs=1000, seed=1, radius=20.0, speed=5.0, rate=3.0, gamma_span=10.0, gamma_dot_max=0.5, antipodal_fraction=0.05, antipodal_deg=1.0, tolerance=0.01, hold=1.0, time_limit=60.0, dt=0.005, method=None, integrator_tolerance=None, distances=None, secs_per_metre=0.3, refine=2, threads=None, shard=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    runs: u64,
    seed: u64,
    radius: f64,
    speed: f64,
    rate: f64,
    gamma_span: f64,
    gamma_dot_max: f64,
    antipodal_fraction: f64,
    antipodal_deg: f64,
    tolerance: f64,
    hold: f64,
    time_limit: f64,
    dt: f64,
    method: Option<&str>,
    integrator_tolerance: Option<f64>,
    distances: Option<Vec<f64>>,
    secs_per_metre: f64,
    refine: u32,
    threads: Option<usize>,
    shard: Option<&str>,
    progress: Option<Py<PyAny>>,
) -> PyResult<SweepResult> {
    let scenario = scenario
        .cast::<Scenario>()
        .map_err(|_| PyTypeError::new_err("sweep: expected a rotorpath.Scenario"))?;
    let options = Options {
        runs,
        seed,
        radius_m: radius,
        speed_mps: speed,
        rate_radps: rate,
        gamma_span,
        gamma_dot_max,
        antipodal_fraction,
        antipodal_deg,
        distances_m: distances.unwrap_or_default(),
        secs_per_metre,
        tolerance_m: tolerance,
        hold_secs: hold,
        time_limit_secs: time_limit,
        dt_secs: dt,
        refine,
    };
    options
        .validate()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let mut base = scenario.get().inner.clone();
    apply_overrides(py, &mut base, None, None, method, integrator_tolerance)?;
    let sweep = Sweep::new(base, options).map_err(PyValueError::new_err)?;
    let shard = shard.map(parse_shard).transpose()?;
    let indices = sweep.indices(shard);
    let started = Instant::now();
    let flown = fly_all(py, "sweep", &indices, threads, progress.as_ref(), |&i| {
        sweep.run(i).map(|(_, o)| o)
    })?;
    let elapsed = started.elapsed().as_secs_f64();
    let outcomes = flown
        .into_iter()
        .collect::<Result<Vec<_>, String>>()
        .map_err(PyValueError::new_err)?;
    let threads = threads.unwrap_or_else(rayon::current_num_threads);
    Ok(SweepResult {
        text: sweep.file(shard, &outcomes),
        summary: summary(&outcomes, seed, elapsed, threads),
        outcomes,
        sweep,
    })
}
