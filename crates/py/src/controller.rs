//! `ControllerCore`: one evaluation of the paper's controller or Lee's at a state the caller
//! gives, for a simulator that is not rotorpath's (the RotorPy adapters call it every step).
//!
//! Everything here is in the core's frames (`rotorpath_core` docs): the world is north-east-
//! down, the body frame forward-right-down, `R` is world-from-body, `ω` and the torque are in
//! the body frame. The adapters in `rotorpath/rotorpy.py` convert RotorPy's z-up frames.
//!
//! The path is the scenario's (`PathSpec`, a function of `γ`) or, with `local_path`, given at
//! every call as `p_d` and its first four derivatives at the call's `γ` ([`LocalPath`]): exact
//! for the controllers, which only evaluate the path at their input's `γ`.

use glam::{DMat3, DVec3};
use numpy::{AllowTypeChange, PyArrayLike1, PyArrayLike2, ToPyArray};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rotorpath_core::control::{AnyController, Controller, Heading, LeeController};
use rotorpath_core::jet::Jet;
use rotorpath_core::model::torque_for_angular_acceleration;
use rotorpath_core::path::{LocalPath, Path, PathJets, PathSpec, TimingLaw};
use rotorpath_core::{ControlInput, StopReason, Vehicle};

use crate::guard::unwinding;
use crate::scenario::Scenario;

pyo3::create_exception!(
    rotorpath,
    ControlError,
    PyRuntimeError,
    "The controller has no output at this state: `.reason` is the stop reason a simulation \
     would give (`thrust_undefined`, `heading_undefined`, `non_finite`)."
);

/// The scenario's path, or one given by its derivatives at each evaluation.
#[derive(Clone, Debug, PartialEq)]
pub enum AdapterPath {
    /// A path of the scenario file.
    Spec(PathSpec),
    /// `p_d` and four derivatives at one `γ`.
    Local(LocalPath),
}

impl Path for AdapterPath {
    #[inline(always)]
    fn eval<const N: usize>(&self, gamma: Jet<N>) -> PathJets<N> {
        match self {
            AdapterPath::Spec(p) => p.eval(gamma),
            AdapterPath::Local(p) => p.eval(gamma),
        }
    }

    fn timing_law(&self) -> TimingLaw {
        match self {
            AdapterPath::Spec(p) => p.timing_law(),
            AdapterPath::Local(p) => p.timing_law(),
        }
    }

    fn frame_period(&self) -> Option<f64> {
        match self {
            AdapterPath::Spec(p) => p.frame_period(),
            AdapterPath::Local(p) => p.frame_period(),
        }
    }
}

/// One controller of a scenario (`[controller] kind`, gains, timing, mass and inertia as the
/// controller believes them), evaluated at states the caller gives (NED world, FRD body).
///
/// `ControllerCore(scenario, local_path=None)`: with `local_path` set to `"binormal_vertical"`
/// (the timing law (28)) or `"tangent_vertical"` ((29)), the scenario's path is not used and
/// every `evaluate` must be given `path_derivatives`.
#[pyclass(module = "rotorpath._rotorpath")]
#[derive(Debug)]
pub struct ControllerCore {
    controller: AnyController<AdapterPath>,
    /// The inertia the controller believes, for the torque (9).
    believed: Vehicle,
    local: bool,
}

fn law_of(name: &str) -> PyResult<TimingLaw> {
    match name {
        "binormal_vertical" => Ok(TimingLaw::BinormalVertical),
        "tangent_vertical" => Ok(TimingLaw::TangentVertical),
        other => Err(PyValueError::new_err(format!(
            "local_path: `{other}` is not a timing law (expected \"binormal_vertical\", (28), or \
             \"tangent_vertical\", (29))"
        ))),
    }
}

fn vec3(name: &str, a: &PyArrayLike1<'_, f64, AllowTypeChange>) -> PyResult<DVec3> {
    let v = a.as_array();
    if v.len() != 3 {
        return Err(PyValueError::new_err(format!(
            "{name}: expected 3 numbers (got {})",
            v.len()
        )));
    }
    let out = DVec3::new(v[0], v[1], v[2]);
    if !out.is_finite() {
        return Err(PyValueError::new_err(format!(
            "{name}: must be finite (got {:?})",
            out.to_array()
        )));
    }
    Ok(out)
}

fn finite(name: &str, x: f64) -> PyResult<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(PyValueError::new_err(format!(
            "{name}: must be finite (got {x})"
        )))
    }
}

/// A 3×3 rotation (rows as given: `m[i][j]` is row i, column j), checked orthonormal with
/// determinant +1 to 1e-6.
fn rotation(name: &str, a: &PyArrayLike2<'_, f64, AllowTypeChange>) -> PyResult<DMat3> {
    let m = a.as_array();
    if m.shape() != [3, 3] {
        return Err(PyValueError::new_err(format!(
            "{name}: expected a 3×3 matrix (got shape {:?})",
            m.shape()
        )));
    }
    let r = DMat3::from_cols(
        DVec3::new(m[[0, 0]], m[[1, 0]], m[[2, 0]]),
        DVec3::new(m[[0, 1]], m[[1, 1]], m[[2, 1]]),
        DVec3::new(m[[0, 2]], m[[1, 2]], m[[2, 2]]),
    );
    if !r.is_finite() {
        return Err(PyValueError::new_err(format!("{name}: must be finite")));
    }
    let err = rotorpath_core::math::orthonormality_error(r);
    if err > 1e-6 || r.determinant() <= 0.0 {
        return Err(PyValueError::new_err(format!(
            "{name}: not a rotation (‖RᵀR − I‖ = {err:e}, det = {})",
            r.determinant()
        )));
    }
    Ok(r)
}

fn array3(py: Python<'_>, v: DVec3) -> Bound<'_, PyAny> {
    v.to_array().to_pyarray(py).into_any()
}

fn matrix(py: Python<'_>, m: DMat3) -> PyResult<Bound<'_, PyAny>> {
    let rows: Vec<Vec<f64>> = (0..3).map(|i| m.row(i).to_array().to_vec()).collect();
    Ok(numpy::PyArray2::from_vec2(py, &rows)
        .map_err(|e| PyValueError::new_err(e.to_string()))?
        .into_any())
}

/// `[p_d, p_d', p_d'', p_d''', p_d'''']` (NED, per unit of `γ`ᵏ) of a scenario's path at
/// `gamma`: from one evaluation of the path on the jet `γ(t) = γ + t`, whose second-order
/// derivatives of `p_d'` and `p_d''` are `p_d'''` and `p_d''''`.
#[pyfunction]
pub fn path_derivatives<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    gamma: f64,
) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    let gamma = finite("gamma", gamma)?;
    let path = &scenario.inner.path;
    let j = unwinding("path_derivatives", || {
        path.eval(Jet::<3>::from_derivatives(&[gamma, 1.0, 0.0]))
    })?;
    let rows: Vec<Vec<f64>> = [
        j.pd.value(),
        j.pd.derivative(1),
        j.pd.derivative(2),
        j.pd1.derivative(2),
        j.pd2.derivative(2),
    ]
    .iter()
    .map(|v| v.to_array().to_vec())
    .collect();
    if !rows.iter().flatten().all(|x| x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "path_derivatives: the path is not finite at gamma = {gamma}"
        )));
    }
    numpy::PyArray2::from_vec2(py, &rows).map_err(|e| PyValueError::new_err(e.to_string()))
}

#[pymethods]
impl ControllerCore {
    #[new]
    #[pyo3(signature = (scenario, local_path=None))]
    fn new(scenario: &Scenario, local_path: Option<&str>) -> PyResult<Self> {
        let s = &scenario.inner;
        let built = s
            .build_controller()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let path = |p: PathSpec| -> PyResult<AdapterPath> {
            Ok(match local_path {
                None => AdapterPath::Spec(p),
                Some(law) => AdapterPath::Local(LocalPath {
                    at: 0.0,
                    derivatives: [DVec3::ZERO; 5],
                    law: law_of(law)?,
                }),
            })
        };
        let controller = match built {
            AnyController::Paper(c) => {
                AnyController::Paper(Controller::new(path(c.path)?, c.gains, c.timing, c.mass))
            }
            AnyController::Lee(c) => AnyController::Lee(LeeController {
                path: path(c.path)?,
                gains: c.gains,
                thrust: c.thrust,
                heading: match c.heading {
                    Heading::Fixed(v) => Heading::Fixed(v),
                    Heading::Tangent => Heading::Tangent,
                    Heading::Curve(p) => Heading::Curve(AdapterPath::Spec(p)),
                },
                cruise: c.cruise,
                mass: c.mass,
                inertia: c.inertia,
            }),
        };
        let believed = Vehicle {
            inertia: s.controller_inertia(),
            ..s.vehicle
        };
        Ok(ControllerCore {
            controller,
            believed,
            local: local_path.is_some(),
        })
    }

    /// `"paper"` or `"lee"`.
    #[getter]
    fn kind(&self) -> &'static str {
        match self.controller {
            AnyController::Paper(_) => "paper",
            AnyController::Lee(_) => "lee",
        }
    }

    /// The mass the controller believes, kg.
    #[getter]
    fn mass_kg(&self) -> f64 {
        self.controller.mass()
    }

    /// The inertia the controller believes (principal moments), kg m².
    #[getter]
    fn inertia_kgm2(&self) -> [f64; 3] {
        self.believed.inertia
    }

    /// Lee: the reference's constant `c = γ̇`, 1/s; the paper: the desired speed's cruise.
    #[getter]
    fn cruise(&self) -> f64 {
        match &self.controller {
            AnyController::Paper(c) => c.timing.cruise,
            AnyController::Lee(c) => c.cruise,
        }
    }

    /// One evaluation at a state (NED world, FRD body): `position_ned` (m),
    /// `velocity_ned` (m/s, world frame), `world_from_body_ned` (3×3), `omega_body_frd`
    /// (rad/s), `gamma` and `gamma_dot` (the path parameter and its rate; Lee reads `gamma`
    /// as `γ(0) + c t` and ignores `gamma_dot`). With `local_path`, `path_derivatives_ned` is
    /// the 5×3 array `[p_d, p_d', p_d'', p_d''', p_d'''']` at `gamma`. `b1d_ned` (Lee only)
    /// replaces the heading with a fixed vector for this call.
    ///
    /// Returns a dict: `thrust_n` (signed, along −r3), `torque_body_frd_nm` (the torque (9)
    /// from the believed inertia), `tau_body_frd` (angular acceleration, rad/s²),
    /// `gamma_ddot`, `thrust_desired_n`, `r3d_ned`, `reference_ned`, `e1_ned`,
    /// `acceleration_ned` (p̈ the model gives), `gamma_dot_d`, `v4`; Lee also
    /// `world_from_desired_ned` and `omega_desired`. Raises `ControlError` where the law is
    /// undefined.
    #[pyo3(signature = (position_ned, velocity_ned, world_from_body_ned, omega_body_frd, gamma, gamma_dot, path_derivatives_ned=None, b1d_ned=None))]
    #[allow(clippy::too_many_arguments)]
    fn evaluate<'py>(
        &mut self,
        py: Python<'py>,
        position_ned: PyArrayLike1<'py, f64, AllowTypeChange>,
        velocity_ned: PyArrayLike1<'py, f64, AllowTypeChange>,
        world_from_body_ned: PyArrayLike2<'py, f64, AllowTypeChange>,
        omega_body_frd: PyArrayLike1<'py, f64, AllowTypeChange>,
        gamma: f64,
        gamma_dot: f64,
        path_derivatives_ned: Option<PyArrayLike2<'py, f64, AllowTypeChange>>,
        b1d_ned: Option<PyArrayLike1<'py, f64, AllowTypeChange>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let input = ControlInput {
            position_world: vec3("position_ned", &position_ned)?,
            velocity_world: vec3("velocity_ned", &velocity_ned)?,
            world_from_body: rotation("world_from_body_ned", &world_from_body_ned)?,
            omega_body: vec3("omega_body_frd", &omega_body_frd)?,
            gamma: finite("gamma", gamma)?,
            gamma_dot: finite("gamma_dot", gamma_dot)?,
        };
        match (&path_derivatives_ned, self.local) {
            (Some(d), true) => {
                let d = d.as_array();
                if d.shape() != [5, 3] {
                    return Err(PyValueError::new_err(format!(
                        "path_derivatives_ned: expected a 5×3 array [p_d, p_d', p_d'', p_d''', \
                         p_d''''] (got shape {:?})",
                        d.shape()
                    )));
                }
                let derivatives: [DVec3; 5] =
                    core::array::from_fn(|k| DVec3::new(d[[k, 0]], d[[k, 1]], d[[k, 2]]));
                if !derivatives.iter().all(|v| v.is_finite()) {
                    return Err(PyValueError::new_err(
                        "path_derivatives_ned: must be finite",
                    ));
                }
                let set = |p: &mut AdapterPath| {
                    if let AdapterPath::Local(l) = p {
                        l.at = gamma;
                        l.derivatives = derivatives;
                    }
                };
                match &mut self.controller {
                    AnyController::Paper(c) => set(&mut c.path),
                    AnyController::Lee(c) => set(&mut c.path),
                }
            }
            (None, true) => {
                return Err(PyValueError::new_err(
                    "path_derivatives_ned: required (this controller was built with local_path)",
                ));
            }
            (Some(_), false) => {
                return Err(PyValueError::new_err(
                    "path_derivatives_ned: this controller follows its scenario's path (build it \
                     with local_path to give the path at each call)",
                ));
            }
            (None, false) => {}
        }
        if let Some(b) = &b1d_ned {
            let b = vec3("b1d_ned", b)?;
            if b.length_squared() == 0.0 {
                return Err(PyValueError::new_err("b1d_ned: must be a non-zero vector"));
            }
            match &mut self.controller {
                AnyController::Lee(c) => c.heading = Heading::Fixed(b),
                AnyController::Paper(_) => {
                    return Err(PyValueError::new_err(
                        "b1d_ned: only Lee's controller takes a heading (the paper's yaw law sets \
                         its own)",
                    ));
                }
            }
        }
        let controller = &self.controller;
        let believed = self.believed;
        let result = unwinding("ControllerCore.evaluate", || {
            let frame = match controller {
                AnyController::Lee(c) => c.evaluate_with_frame(&input).map(|(o, f)| (o, Some(f))),
                AnyController::Paper(c) => c.evaluate(&input).map(|o| (o, None)),
            };
            frame.map(|(out, frame)| {
                let torque =
                    torque_for_angular_acceleration(&believed, input.omega_body, out.command.tau);
                (out, frame, torque)
            })
        })?;
        let (out, frame, torque) = result.map_err(|e| {
            let err = ControlError::new_err(e.to_string());
            let _ = err
                .value(py)
                .setattr("reason", StopReason::from(e).as_str());
            err
        })?;
        let d = PyDict::new(py);
        d.set_item("thrust_n", out.command.thrust)?;
        d.set_item("torque_body_frd_nm", array3(py, torque))?;
        d.set_item("tau_body_frd", array3(py, out.command.tau))?;
        d.set_item("gamma_ddot", out.command.gamma_ddot)?;
        d.set_item("thrust_desired_n", out.td)?;
        d.set_item("r3d_ned", array3(py, out.r3d[0]))?;
        d.set_item("reference_ned", array3(py, out.reference))?;
        d.set_item("e1_ned", array3(py, out.e1))?;
        d.set_item("acceleration_ned", array3(py, out.acceleration_world))?;
        d.set_item("gamma_dot_d", out.gamma_dot_d)?;
        d.set_item("v4", out.v4)?;
        if let Some(f) = frame {
            d.set_item(
                "world_from_desired_ned",
                matrix(py, f.world_from_desired[0])?,
            )?;
            d.set_item("omega_desired", array3(py, f.omega))?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "ControllerCore(kind={:?}, mass_kg={}, local_path={})",
            self.kind(),
            self.mass_kg(),
            self.local
        )
    }
}
