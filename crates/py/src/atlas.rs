//! `rotorpath.atlas(...)`: the convergence atlas of `rotorpath atlas`, built by the same
//! [`Atlas::build`] from the same options, flown cell by cell in parallel (rayon, the GIL
//! released), returned as the CLI's file text and as columns.

use std::str::FromStr;

use numpy::PyArray1;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use rotorpath_core::atlas::{Atlas, Axis, COLUMNS, Cell, Settings};
use rotorpath_core::contender::Contender;
use rotorpath_core::outcome::Convergence;

use crate::flight::apply_overrides;
use crate::guard::unwinding;
use crate::parallel::fly_all;
use crate::scenario::Scenario;

/// An atlas: `text` is the file `rotorpath atlas --out` writes for the same options (header
/// lines, columns, one row per cell and controller, in the same order); `columns()` the same
/// rows as arrays (numbers as float64, NaN where the file's field is empty; `controller`,
/// `stop`, `method` as lists of str; `ix`, `iy`, step counts as int64).
#[pyclass(module = "rotorpath", frozen)]
#[derive(Debug)]
pub struct AtlasResult {
    text: String,
    cells: Vec<Cell>,
    nx: usize,
    ny: usize,
    controllers: Vec<&'static str>,
}

fn f(values: impl Iterator<Item = f64>) -> Vec<f64> {
    values.collect()
}

#[pymethods]
impl AtlasResult {
    /// The CLI's file text.
    #[getter]
    fn text(&self) -> String {
        self.text.clone()
    }

    /// `(nx, ny)`: cells along x and y.
    #[getter]
    fn shape(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// The controllers, in the file's order.
    #[getter]
    fn controllers(&self) -> Vec<&'static str> {
        self.controllers.clone()
    }

    /// Rows (cells times controllers).
    fn __len__(&self) -> usize {
        self.cells.len()
    }

    /// The column names of the file (`controller,ix,iy,x,y,stop,...`).
    #[staticmethod]
    fn column_names() -> Vec<&'static str> {
        COLUMNS.split(',').collect()
    }

    /// `{column: array or list}` for every column of the file, row for row.
    fn columns<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = &self.cells;
        let d = PyDict::new(py);
        let nan = f64::NAN;
        let ok = |cell: &Cell| cell.verdict.ok();
        d.set_item(
            "controller",
            PyList::new(py, c.iter().map(|x| x.controller.as_str()))?,
        )?;
        d.set_item(
            "ix",
            PyArray1::from_vec(py, c.iter().map(|x| x.ix as i64).collect()),
        )?;
        d.set_item(
            "iy",
            PyArray1::from_vec(py, c.iter().map(|x| x.iy as i64).collect()),
        )?;
        d.set_item("x", PyArray1::from_vec(py, f(c.iter().map(|x| x.x))))?;
        d.set_item("y", PyArray1::from_vec(py, f(c.iter().map(|x| x.y))))?;
        d.set_item(
            "stop",
            PyList::new(
                py,
                c.iter().map(|x| match x.verdict {
                    Ok(v) => v.ending.as_str(),
                    Err(e) => e,
                }),
            )?,
        )?;
        let num = |g: &dyn Fn(&rotorpath_core::outcome::Verdict) -> f64| {
            f(c.iter().map(|x| ok(x).map(|v| g(&v)).unwrap_or(nan)))
        };
        for (name, values) in [
            (
                "convergence_secs",
                num(&|v| v.convergence_secs.unwrap_or(f64::NAN)),
            ),
            ("peak_thrust_n", num(&|v| v.peak_thrust_n)),
            ("peak_rate_radps", num(&|v| v.peak_rate_radps)),
            ("altitude_lost_m", num(&|v| v.altitude_lost_m)),
            ("negative_thrust_secs", num(&|v| v.negative_thrust_secs)),
            ("dt_secs", num(&|v| v.dt_secs)),
        ] {
            d.set_item(name, PyArray1::from_vec(py, values))?;
        }
        d.set_item(
            "method",
            PyList::new(
                py,
                c.iter()
                    .map(|x| ok(x).map(|v| v.steps.method.as_str()).unwrap_or("")),
            )?,
        )?;
        let count = |g: &dyn Fn(&rotorpath_core::outcome::Verdict) -> u64| -> Vec<i64> {
            c.iter()
                .map(|x| ok(x).map(|v| g(&v) as i64).unwrap_or(-1))
                .collect()
        };
        d.set_item(
            "accepted_steps",
            PyArray1::from_vec(py, count(&|v| v.steps.accepted)),
        )?;
        d.set_item(
            "rejected_steps",
            PyArray1::from_vec(py, count(&|v| v.steps.rejected)),
        )?;
        d.set_item(
            "min_step_secs",
            PyArray1::from_vec(py, num(&|v| v.steps.min_step_secs)),
        )?;
        d.set_item(
            "error_estimate",
            PyArray1::from_vec(py, num(&|v| v.steps.error_estimate)),
        )?;
        Ok(d)
    }

    /// The rows as a pandas DataFrame (`ImportError` without pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::guard::data_frame(
            py,
            "AtlasResult.to_pandas()",
            self.columns(py)?,
            Self::column_names(),
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "AtlasResult(shape=({}, {}), controllers={:?}, rows={})",
            self.nx,
            self.ny,
            self.controllers,
            self.cells.len()
        )
    }
}

pub fn controllers_of(v: &Bound<'_, PyAny>) -> PyResult<Vec<Contender>> {
    let names: Vec<String> = if let Ok(s) = v.cast::<PyString>() {
        s.to_cow()?
            .split(',')
            .map(|x| x.trim().to_string())
            .collect()
    } else {
        v.extract().map_err(|_| {
            PyTypeError::new_err(
                "controller: expected a name or a list of names (paper, paper-limited, lee, \
                 lee-nonnegative)",
            )
        })?
    };
    names
        .iter()
        .map(|c| {
            c.parse::<Contender>()
                .map_err(|e| PyValueError::new_err(format!("controller: {e}")))
        })
        .collect()
}

/// The `shard="K/N"` keyword ([`rotorpath_core::provenance::parse_shard`]).
pub fn parse_shard(text: &str) -> PyResult<(usize, usize)> {
    rotorpath_core::provenance::parse_shard(text).ok_or_else(|| {
        PyValueError::new_err(format!("shard `{text}`: expected \"K/N\" with 0 ≤ K < N"))
    })
}

/// The convergence atlas over two axes, as `rotorpath atlas` computes it: `x` and `y` are
/// `"NAME:LO:HI:N"` (tilt, azimuth, yaw in degrees; distance m; speed m/s; rate rad/s; k1 k2 k3
/// k4 pmax; kx kv kr komega), `controller` a name, a comma-separated string or a list (paper,
/// paper-limited, lee, lee-nonnegative). The other keywords are the CLI's flags: `tolerance`
/// (m), `hold` (s), `time_limit` (s), `dt` (s), `method`, `integrator_tolerance`, `refine`,
/// `threads` (default: every core), `shard` (`"K/N"`). `progress(done, total)` is called about
/// ten times a second while the cells are flown (the GIL released meanwhile); an exception it
/// raises stops the atlas and is raised here.
#[pyfunction]
#[pyo3(signature = (scenario, *, x, y, controller=None, tolerance=0.01, hold=1.0, time_limit=60.0, dt=0.005, method=None, integrator_tolerance=None, refine=2, threads=None, shard=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn atlas(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    x: &str,
    y: &str,
    controller: Option<&Bound<'_, PyAny>>,
    tolerance: f64,
    hold: f64,
    time_limit: f64,
    dt: f64,
    method: Option<&str>,
    integrator_tolerance: Option<f64>,
    refine: u32,
    threads: Option<usize>,
    shard: Option<&str>,
    progress: Option<Py<PyAny>>,
) -> PyResult<AtlasResult> {
    let scenario = scenario
        .cast::<Scenario>()
        .map_err(|_| PyTypeError::new_err("atlas: expected a rotorpath.Scenario"))?;
    let mut s = scenario.get().inner.clone();
    apply_overrides(py, &mut s, None, Some(dt), method, integrator_tolerance)?;
    let controllers = match controller {
        None => vec![Contender::Paper],
        Some(c) => controllers_of(c)?,
    };
    let x = Axis::from_str(x).map_err(|e| PyValueError::new_err(format!("x: {e}")))?;
    let y = Axis::from_str(y).map_err(|e| PyValueError::new_err(format!("y: {e}")))?;
    let settings = Settings {
        convergence: Convergence {
            tolerance_m: tolerance,
            hold_secs: hold,
            time_limit_secs: time_limit,
        },
        dt_secs: dt,
        refine,
    };
    let atlas = unwinding("atlas", || {
        Atlas::build(s, x, y, controllers.clone(), settings)
    })?
    .map_err(|e| {
        PyValueError::new_err(if e.contains("listed twice") {
            format!("controller: {e}")
        } else {
            e
        })
    })?;
    let shard = shard.map(parse_shard).transpose()?;
    let rows: Vec<usize> = match shard {
        Some((k, n)) => (k..atlas.len()).step_by(n).collect(),
        None => (0..atlas.len()).collect(),
    };
    let cells = fly_all(py, "atlas", &rows, threads, progress.as_ref(), |&k| {
        atlas.cell(k)
    })?;
    let text = atlas.file_text(shard, cells.iter().map(Cell::row));
    Ok(AtlasResult {
        text,
        nx: atlas.x.n,
        ny: atlas.y.n,
        controllers: atlas.controllers.iter().map(|c| c.as_str()).collect(),
        cells,
    })
}
