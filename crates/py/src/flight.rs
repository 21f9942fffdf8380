//! `rotorpath.simulate(scenario) -> Flight`: one run, its CSV's columns as numpy arrays.
//!
//! The numbers are the ones the CLI's CSV writer formats: both go through
//! [`rotorpath_core::csv::for_each_value`] on the same samples of the same run, so
//! `Flight.to_csv()` is `rotorpath simulate`'s output byte for byte and every array element is
//! the f64 its CSV cell reads back as.

use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::{PyAttributeError, PyKeyError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rotorpath_core::csv::{for_each_value, header, push_f64};
use rotorpath_core::{Method, Simulation, StepStats};

use crate::guard::unwinding;
use crate::scenario::{Scenario, scenario_error};

/// A finished run: the CSV's columns (numpy float64 arrays, by the CSV's names: `flight["px"]`
/// or `flight.px`), why it stopped, and what the integrator did.
#[pyclass(module = "rotorpath", frozen)]
#[derive(Debug)]
pub struct Flight {
    columns: Vec<String>,
    /// Row-major: `rows × columns.len()`.
    values: Vec<f64>,
    rows: usize,
    stop_reason: &'static str,
    stop_message: String,
    end_time_secs: f64,
    stats: StepStats,
    tolerance: f64,
    warning: Option<String>,
    name: String,
}

impl Flight {
    /// A finished run of `scenario`: `values` row-major, `rows` of the CSV's columns (with
    /// `measured`'s `pmx, pmy, pmz`).
    #[allow(clippy::too_many_arguments)]
    pub fn of_run(
        scenario: &rotorpath_core::Scenario,
        values: Vec<f64>,
        rows: usize,
        measured: bool,
        reason: rotorpath_core::StopReason,
        end_time_secs: f64,
        stats: StepStats,
        warning: Option<String>,
    ) -> Flight {
        Flight {
            columns: header(measured).split(',').map(str::to_string).collect(),
            values,
            rows,
            stop_reason: reason.as_str(),
            stop_message: reason.to_string(),
            end_time_secs,
            stats,
            tolerance: scenario.integrator.tolerance,
            warning,
            name: scenario.name.clone(),
        }
    }

    fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    fn column(&self, j: usize) -> Vec<f64> {
        let n = self.columns.len();
        (0..self.rows).map(|i| self.values[i * n + j]).collect()
    }
}

#[pymethods]
impl Flight {
    /// The column names, in the CSV's order (`rotorpath.CSV_HEADER`, then `pmx, pmy, pmz` for
    /// a run with `[sensors]`).
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.columns.clone()
    }

    /// Why the run ended: `completed`, `non_finite`, `diverged`, `step_too_coarse`,
    /// `thrust_undefined`, `heading_undefined`, `step_too_small` or `crashed`.
    #[getter]
    fn stop_reason(&self) -> &'static str {
        self.stop_reason
    }

    /// The stop reason in a sentence (what the CLI prints).
    #[getter]
    fn stop_message(&self) -> String {
        self.stop_message.clone()
    }

    /// Simulated time where the integration ended, s (for dopri5, the end of the last
    /// accepted step, which may lie past the duration; the last row is at the duration).
    #[getter]
    fn end_time_secs(&self) -> f64 {
        self.end_time_secs
    }

    /// The integrator's accounting: `method` (`"rk4"` or `"dopri5"`), `tolerance`, `accepted`
    /// and `rejected` steps, `min_step_secs`, `max_step_secs`, `error_estimate` (NaN for RK4).
    #[getter]
    fn step_stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let s = &self.stats;
        d.set_item(
            "method",
            match s.method {
                Method::Rk4 => "rk4",
                Method::Dopri5 => "dopri5",
            },
        )?;
        d.set_item("tolerance", self.tolerance)?;
        d.set_item("accepted", s.accepted)?;
        d.set_item("rejected", s.rejected)?;
        d.set_item("min_step_secs", s.min_step_secs)?;
        d.set_item("max_step_secs", s.max_step_secs)?;
        d.set_item("error_estimate", s.error_estimate)?;
        Ok(d)
    }

    /// The timing law's warning for this path and these gains (what the CLI prints as
    /// `warning:`), or None.
    #[getter]
    fn warning(&self) -> Option<String> {
        self.warning.clone()
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> String {
        self.name.clone()
    }

    /// One column as a new float64 array (`KeyError` for an unknown name).
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        match self.column_index(name) {
            Some(j) => Ok(PyArray1::from_vec(py, self.column(j))),
            None => Err(PyKeyError::new_err(format!(
                "no column `{name}` (columns: {})",
                self.columns.join(", ")
            ))),
        }
    }

    /// `flight.px` is `flight["px"]`.
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        match self.column_index(name) {
            Some(j) => Ok(PyArray1::from_vec(py, self.column(j))),
            None => Err(PyAttributeError::new_err(format!(
                "'Flight' has no attribute or column `{name}`"
            ))),
        }
    }

    fn __contains__(&self, name: &str) -> bool {
        self.column_index(name).is_some()
    }

    /// Rows (output samples).
    fn __len__(&self) -> usize {
        self.rows
    }

    /// All columns as one `(rows, columns)` float64 array.
    fn to_numpy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.columns.len();
        let rows: Vec<Vec<f64>> = (0..self.rows)
            .map(|i| self.values[i * n..(i + 1) * n].to_vec())
            .collect();
        PyArray2::from_vec2(py, &rows).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// `{column: array}` for every column.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (j, name) in self.columns.iter().enumerate() {
            d.set_item(name, PyArray1::from_vec(py, self.column(j)))?;
        }
        Ok(d)
    }

    /// The CSV `rotorpath simulate` writes for the same scenario, as text: the header line,
    /// then one line per row.
    fn to_csv(&self) -> String {
        let n = self.columns.len();
        let mut out = String::with_capacity(self.values.len() * 20);
        out.push_str(&self.columns.join(","));
        out.push('\n');
        for i in 0..self.rows {
            for (j, x) in self.values[i * n..(i + 1) * n].iter().enumerate() {
                if j > 0 {
                    out.push(',');
                }
                // NaN is an empty cell (not computed): a computed value is never NaN, as a
                // run stops at the first non-finite one.
                if !x.is_nan() {
                    push_f64(&mut out, *x);
                }
            }
            out.push('\n');
        }
        out
    }

    /// The columns as a pandas DataFrame (`ImportError` without pandas, which rotorpath does
    /// not need otherwise).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::guard::data_frame(py, "Flight.to_pandas()", self.to_dict(py)?, self.columns())
    }

    fn __repr__(&self) -> String {
        format!(
            "Flight(name={:?}, rows={}, stop_reason={:?}, end_time_secs={})",
            self.name, self.rows, self.stop_reason, self.end_time_secs
        )
    }
}

/// The CLI's `--duration`, `--dt`, `--method`, `--integrator-tolerance` on a scenario: the
/// duration and step by the core's one rule ([`rotorpath_core::Scenario::apply_overrides`]:
/// `dt` is RK4's step and dopri5's largest, and a coarser `dt` than `output_every` widens the
/// output spacing), then the integrator.
pub fn apply_overrides(
    py: Python<'_>,
    s: &mut rotorpath_core::Scenario,
    duration: Option<f64>,
    dt: Option<f64>,
    method: Option<&str>,
    integrator_tolerance: Option<f64>,
) -> PyResult<()> {
    s.apply_overrides(duration, dt);
    s.validate().map_err(|e| scenario_error(py, &e))?;
    match method {
        None => {}
        Some("rk4") => s.integrator.method = Method::Rk4,
        Some("dopri5") => s.integrator.method = Method::Dopri5,
        Some(other) => {
            return Err(PyValueError::new_err(format!(
                "method: `{other}` is not an integrator (expected \"rk4\" or \"dopri5\")"
            )));
        }
    }
    if let Some(t) = integrator_tolerance {
        s.integrator.tolerance = t;
    }
    s.validate().map_err(|e| scenario_error(py, &e))
}

/// A sample's CSV row as numbers: NaN where the CSV's cell is empty (the controller was not
/// evaluated there).
pub fn push_values(s: &rotorpath_core::Sample, values: &mut Vec<f64>) {
    for_each_value(s, |x| values.push(x.unwrap_or(f64::NAN)));
}

struct Run {
    values: Vec<f64>,
    rows: usize,
    measured: bool,
    reason: rotorpath_core::StopReason,
    end_time_secs: f64,
    stats: StepStats,
    warning: Option<String>,
}

fn run(sim: &mut Simulation) -> Run {
    let measured = sim.sensors().is_some();
    let warning = sim.timing_conditions().and_then(|tc| tc.message());
    let mut values = Vec::new();
    let mut rows = 0;
    let reason = sim.run(|s| {
        push_values(s, &mut values);
        rows += 1;
    });
    Run {
        values,
        rows,
        measured,
        reason,
        end_time_secs: sim.time_secs(),
        stats: sim.step_stats(),
        warning,
    }
}

/// Fly a scenario to its end (the GIL released meanwhile), as `rotorpath simulate` does.
///
/// Keyword arguments are the CLI's options: `duration` (s), `dt` (s: RK4's step and dopri5's
/// largest), `method` (`"rk4"` or `"dopri5"`), `integrator_tolerance`. Raises
/// `ScenarioError` for an invalid override.
#[pyfunction]
#[pyo3(signature = (scenario, *, duration=None, dt=None, method=None, integrator_tolerance=None))]
pub fn simulate(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    duration: Option<f64>,
    dt: Option<f64>,
    method: Option<&str>,
    integrator_tolerance: Option<f64>,
) -> PyResult<Flight> {
    let scenario = scenario.cast::<Scenario>().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(format!(
            "simulate: expected a rotorpath.Scenario (got {}); build one with \
             Scenario.from_toml, from_file, from_dict or shipped",
            scenario
                .get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_default()
        ))
    })?;
    let mut s = scenario.get().inner.clone();
    apply_overrides(py, &mut s, duration, dt, method, integrator_tolerance)?;
    let result = py.detach(|| {
        unwinding("simulate", || {
            Simulation::new(&s).map(|mut sim| run(&mut sim))
        })
    })?;
    let r = result.map_err(|e| scenario_error(py, &e))?;
    Ok(Flight::of_run(
        &s,
        r.values,
        r.rows,
        r.measured,
        r.reason,
        r.end_time_secs,
        r.stats,
        r.warning,
    ))
}
