//! `rotorpath.compare(...)`: one start flown by several controllers, as `rotorpath compare`
//! flies it — the core's [`rotorpath_core::compare::fly`] for each contender, in parallel with
//! the GIL released; each contender's flight as a [`Flight`] (the CSV the CLI writes for it) and
//! the CLI's `summary.csv`.

use numpy::PyArray1;
use pyo3::exceptions::{PyKeyError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rotorpath_core::StopReason;
use rotorpath_core::compare::{Flight as Flown, Judge, SUMMARY_HEADER, summary_csv};
use rotorpath_core::contender::Contender;

use crate::flight::{Flight, apply_overrides, push_values};
use crate::parallel::fly_all;
use crate::scenario::Scenario;

/// A comparison: `flights[name]` is the contender's [`Flight`] (its `to_csv()` the file
/// `rotorpath compare` writes as `<name>.csv`), `summary_text` the CLI's `summary.csv`,
/// `summary()` the same rows as columns; `cannot_fly[name]` the reason a contender could not
/// fly the scenario (it has no flight and a `cannot_fly` row).
#[pyclass(module = "rotorpath", frozen)]
#[derive(Debug)]
pub struct CompareResult {
    order: Vec<&'static str>,
    flights: Vec<(&'static str, Py<Flight>)>,
    cannot_fly: Vec<(&'static str, String)>,
    summary_text: String,
    flown: Vec<Flown>,
}

#[pymethods]
impl CompareResult {
    /// The contenders, in the order given.
    #[getter]
    fn controllers(&self) -> Vec<&'static str> {
        self.order.clone()
    }

    /// `{name: Flight}` of the contenders that flew.
    #[getter]
    fn flights<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, f) in &self.flights {
            d.set_item(name, f.clone_ref(py))?;
        }
        Ok(d)
    }

    /// `{name: reason}` of the contenders that could not fly the scenario.
    #[getter]
    fn cannot_fly<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, why) in &self.cannot_fly {
            d.set_item(name, why)?;
        }
        Ok(d)
    }

    /// The CLI's `summary.csv`, byte for byte.
    #[getter]
    fn summary_text(&self) -> String {
        self.summary_text.clone()
    }

    /// One contender's flight (`KeyError` for a contender not flown, or one that could not fly:
    /// the message says why).
    fn __getitem__(&self, py: Python<'_>, name: &str) -> PyResult<Py<Flight>> {
        if let Some((_, f)) = self.flights.iter().find(|(n, _)| *n == name) {
            return Ok(f.clone_ref(py));
        }
        match self.cannot_fly.iter().find(|(n, _)| *n == name) {
            Some((_, why)) => Err(PyKeyError::new_err(format!("{name} cannot fly: {why}"))),
            None => Err(PyKeyError::new_err(format!(
                "`{name}` was not compared (controllers: {})",
                self.order.join(", ")
            ))),
        }
    }

    /// `summary.csv`'s rows as columns: `controller`, `stop`, `reason` (lists of str),
    /// `converged` (bool), the numbers as float64 (NaN where the file's cell is empty).
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let f = &self.flown;
        d.set_item(
            "controller",
            PyList::new(py, f.iter().map(|x| x.contender.as_str()))?,
        )?;
        d.set_item(
            "stop",
            PyList::new(
                py,
                f.iter().map(|x| match &x.outcome {
                    Ok(m) => m.stop.as_str(),
                    Err(_) => "cannot_fly",
                }),
            )?,
        )?;
        d.set_item(
            "reason",
            PyList::new(
                py,
                f.iter().map(|x| match &x.outcome {
                    Ok(m) if m.stop == StopReason::Completed => String::new(),
                    Ok(m) => m.stop.to_string(),
                    Err(why) => why.clone(),
                }),
            )?,
        )?;
        let num = |g: fn(&rotorpath_core::compare::Measured) -> f64| -> Vec<f64> {
            f.iter()
                .map(|x| x.outcome.as_ref().map(g).unwrap_or(f64::NAN))
                .collect()
        };
        d.set_item(
            "converged",
            PyArray1::from_vec(
                py,
                f.iter()
                    .map(|x| matches!(&x.outcome, Ok(m) if m.convergence_secs.is_some()))
                    .collect::<Vec<bool>>(),
            ),
        )?;
        for (name, values) in [
            ("end_secs", num(|m| m.end_secs)),
            ("dt_secs", num(|m| m.dt_secs)),
            (
                "convergence_secs",
                num(|m| m.convergence_secs.unwrap_or(f64::NAN)),
            ),
            ("final_e1_m", num(|m| m.final_e1_m)),
            ("altitude_lost_m", num(|m| m.altitude_lost_m)),
            ("peak_thrust_n", num(|m| m.peak_thrust_n)),
            ("peak_tau_radps2", num(|m| m.peak_tau_radps2)),
            ("peak_torque_nm", num(|m| m.peak_torque_nm)),
            ("negative_thrust_secs", num(|m| m.negative_thrust_secs)),
        ] {
            d.set_item(name, PyArray1::from_vec(py, values))?;
        }
        Ok(d)
    }

    /// The column names of `summary.csv`.
    #[staticmethod]
    fn summary_column_names() -> Vec<&'static str> {
        SUMMARY_HEADER.split(',').collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "CompareResult(controllers={:?}, cannot_fly={:?})",
            self.order,
            self.cannot_fly.iter().map(|(n, _)| *n).collect::<Vec<_>>()
        )
    }
}

/// One start flown by several controllers, as `rotorpath compare` flies it: `controllers` a
/// comma-separated string or a list of `paper`, `paper-limited`, `lee`, `lee-nonnegative`
/// (default all four); `duration` and `dt` override the scenario's (as the CLI's flags);
/// converged when `‖e1‖` stays below `tolerance` (m) for `hold` (s).
#[pyfunction]
#[pyo3(signature = (scenario, *, controllers=None, duration=None, dt=None, tolerance=0.01, hold=1.0, threads=None))]
#[allow(clippy::too_many_arguments)]
pub fn compare(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    controllers: Option<&Bound<'_, PyAny>>,
    duration: Option<f64>,
    dt: Option<f64>,
    tolerance: f64,
    hold: f64,
    threads: Option<usize>,
) -> PyResult<CompareResult> {
    let scenario = scenario
        .cast::<Scenario>()
        .map_err(|_| PyTypeError::new_err("compare: expected a rotorpath.Scenario"))?;
    let contenders: Vec<Contender> = match controllers {
        None => Contender::ALL.to_vec(),
        Some(c) => {
            let list = crate::atlas::controllers_of(c)?;
            let names = list.iter().map(|c| c.as_str()).collect::<Vec<_>>();
            Contender::parse_list(&names.join(","))
                .map_err(|e| PyValueError::new_err(format!("controllers: {e}")))?
        }
    };
    let judge = Judge {
        tolerance_m: tolerance,
        hold_secs: hold,
    };
    judge
        .validate()
        .map_err(|(option, message)| PyValueError::new_err(format!("{option}: {message}")))?;
    let mut base = scenario.get().inner.clone();
    apply_overrides(py, &mut base, duration, dt, None, None)?;
    let flown = fly_all(py, "compare", &contenders, threads, None, |&c| {
        let mut values = Vec::new();
        let mut rows = 0usize;
        let flight = rotorpath_core::compare::fly(c, &base, judge, |s| {
            push_values(s, &mut values);
            rows += 1;
            std::ops::ControlFlow::<std::convert::Infallible>::Continue(())
        });
        (flight, values, rows)
    })?;
    let mut flights = Vec::new();
    let mut cannot_fly = Vec::new();
    let mut all = Vec::new();
    for (flight, values, rows) in flown {
        let Ok(flight) = flight;
        let name = flight.contender.as_str();
        match &flight.outcome {
            Ok(m) => {
                let f = Flight::of_run(
                    &flight.scenario,
                    values,
                    rows,
                    flight.scenario.sensors.is_some(),
                    m.stop,
                    m.integration_end_secs,
                    m.steps,
                    m.warning.clone(),
                );
                flights.push((name, Py::new(py, f)?));
            }
            Err(why) => cannot_fly.push((name, why.clone())),
        }
        all.push(flight);
    }
    Ok(CompareResult {
        order: contenders.iter().map(|c| c.as_str()).collect(),
        summary_text: summary_csv(&all),
        flights,
        cannot_fly,
        flown: all,
    })
}
