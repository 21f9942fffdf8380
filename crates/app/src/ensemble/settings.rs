//! What an ensemble is asked: [`EnsembleSettings`], read from `window.rotorpath.ensemble`'s
//! options ([`EnsembleSettings::from_arg`]) and written into share links and worker plans as
//! one line of `key.value` pairs ([`EnsembleSettings::to_text`], read back by the same
//! parser). The names are `rotorpath sweep`'s flags (`radius`, `time_limit`, …) and
//! Python's keywords.

use rotorpath_core::Scenario;
use rotorpath_core::atlas::Axis;
use rotorpath_core::contender::Contender;
use rotorpath_core::ensemble::{Ensemble, MAX_VEHICLES, Mode, Perturbation};
use rotorpath_core::sweep;

use crate::args::Arg;

/// The most Web Workers (or native threads) an ensemble uses.
pub const MAX_WORKERS: u32 = 16;

/// The fastest playback, simulated seconds per second.
pub const MAX_PLAYBACK: f64 = 16.0;

/// How the starts are made (the core's [`Mode`] without its parameters).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StartKind {
    /// `rotorpath sweep`'s random starts.
    Sweep,
    /// One vehicle per cell of an atlas grid.
    Grid,
    /// The scenario's own start, each vehicle perturbed.
    Perturbed,
}

impl StartKind {
    /// Every kind, as the panel lists them.
    pub const ALL: [StartKind; 3] = [StartKind::Sweep, StartKind::Grid, StartKind::Perturbed];

    /// `sweep`, `grid`, `perturbed`.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            StartKind::Sweep => "sweep",
            StartKind::Grid => "grid",
            StartKind::Perturbed => "perturbed",
        }
    }
}

/// An ensemble's settings, as the panel edits them.
#[derive(Clone, Debug, PartialEq)]
pub struct EnsembleSettings {
    /// How the starts are made.
    pub mode: StartKind,
    /// The sweep's options: `runs` is the number of vehicles per controller, and its seed,
    /// bounds and judging apply in every mode (the bounds only in sweep mode).
    pub sweep: sweep::Options,
    /// The grid's axes, `NAME:LO:HI:N` (grid mode; the vehicles are its cells).
    pub x: String,
    /// See [`Self::x`].
    pub y: String,
    /// How each vehicle differs (perturbed mode).
    pub perturbation: Perturbation,
    /// A second controller flying the same starts.
    pub compare: Option<Contender>,
    /// Simulated seconds per second.
    pub playback: f64,
    /// Web Workers (threads) to fly it; `None`: the page's default.
    pub workers: Option<u32>,
}

impl Default for EnsembleSettings {
    /// 256 of the sweep's starts (seed 1, its defaults otherwise) at real time.
    fn default() -> Self {
        EnsembleSettings {
            mode: StartKind::Sweep,
            sweep: sweep::Options {
                runs: 256,
                ..sweep::Options::default()
            },
            x: "tilt:0:180:16".into(),
            y: "azimuth:0:360:16".into(),
            perturbation: Perturbation::default(),
            compare: None,
            playback: 1.0,
            workers: None,
        }
    }
}

/// The options `window.rotorpath.ensemble` takes, and the link's keys.
pub const KEYS: [&str; 27] = [
    "n",
    "seed",
    "mode",
    "compare",
    "radius",
    "speed",
    "rate",
    "gamma_span",
    "gamma_dot_max",
    "antipodal_fraction",
    "antipodal_deg",
    "tolerance",
    "hold",
    "time_limit",
    "dt",
    "refine",
    "x",
    "y",
    "mass",
    "inertia",
    "rotor_lag",
    "noise",
    "playback",
    "workers",
    "distances",
    "secs_per_metre",
    "scenario",
];

fn whole(key: &str, v: &Arg, lo: f64, hi: f64) -> Result<f64, String> {
    match v.as_f64() {
        Some(x) if x.fract() == 0.0 && (lo..=hi).contains(&x) => Ok(x),
        _ => Err(format!(
            "{key}: must be a whole number within {lo} … {hi} (got {})",
            v.describe()
        )),
    }
}

fn number(key: &str, v: &Arg) -> Result<f64, String> {
    match v.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        _ => Err(format!(
            "{key}: must be a finite number (got {})",
            v.describe()
        )),
    }
}

impl EnsembleSettings {
    /// Read `options` (a JS object; `undefined` or `null` for every default): the keys of
    /// [`KEYS`] but `scenario` (the caller's), each checked as far as it can be alone; the
    /// core checks the rest when the ensemble is built ([`Self::ensemble`]). In grid mode
    /// without `n` the vehicles are the grid's cells.
    ///
    /// # Errors
    /// One line naming the key: unknown, of the wrong type, or out of range.
    pub fn from_arg(options: &Arg) -> Result<EnsembleSettings, String> {
        let pairs = match options {
            Arg::Undefined | Arg::Null => return Ok(EnsembleSettings::default()),
            Arg::Object(pairs) => pairs,
            other => {
                return Err(format!(
                    "takes an object {{n: 256, seed: 1, mode: \"sweep\"}} (got {})",
                    other.describe()
                ));
            }
        };
        let mut s = EnsembleSettings::default();
        let mut n_given = false;
        for (key, v) in pairs {
            let o = &mut s.sweep;
            let p = &mut s.perturbation;
            match key.as_str() {
                "n" => {
                    o.runs = whole(key, v, 1.0, MAX_VEHICLES as f64)? as u64;
                    n_given = true;
                }
                "seed" => o.seed = whole(key, v, 0.0, 9_007_199_254_740_991.0)? as u64,
                "mode" => {
                    s.mode = v
                        .as_str()
                        .and_then(|m| StartKind::ALL.into_iter().find(|k| k.as_str() == m))
                        .ok_or_else(|| {
                            format!(
                                "mode: must be \"sweep\", \"grid\" or \"perturbed\" (got {})",
                                v.describe()
                            )
                        })?;
                }
                "compare" => {
                    s.compare = match v {
                        Arg::Null | Arg::Undefined => None,
                        Arg::Text(t) if t == "none" => None,
                        Arg::Text(t) => Some(t.parse().map_err(|e| format!("compare: {e}"))?),
                        other => {
                            return Err(format!(
                                "compare: must be a controller's name or null (got {})",
                                other.describe()
                            ));
                        }
                    };
                }
                "radius" => o.radius_m = number(key, v)?,
                "speed" => o.speed_mps = number(key, v)?,
                "rate" => o.rate_radps = number(key, v)?,
                "gamma_span" => o.gamma_span = number(key, v)?,
                "gamma_dot_max" => o.gamma_dot_max = number(key, v)?,
                "antipodal_fraction" => o.antipodal_fraction = number(key, v)?,
                "antipodal_deg" => o.antipodal_deg = number(key, v)?,
                "tolerance" => o.tolerance_m = number(key, v)?,
                "hold" => o.hold_secs = number(key, v)?,
                "time_limit" => o.time_limit_secs = number(key, v)?,
                "dt" => o.dt_secs = number(key, v)?,
                "refine" => o.refine = whole(key, v, 0.0, 5.0)? as u32,
                "x" | "y" => {
                    let text = v.as_str().ok_or_else(|| {
                        format!("{key}: must be an axis NAME:LO:HI:N, e.g. tilt:0:180:16")
                    })?;
                    text.parse::<Axis>().map_err(|e| format!("{key}: {e}"))?;
                    if key == "x" {
                        s.x = text.to_owned();
                    } else {
                        s.y = text.to_owned();
                    }
                }
                "mass" => p.mass_fraction = number(key, v)?,
                "inertia" => p.inertia_fraction = number(key, v)?,
                "rotor_lag" => p.rotor_lag_secs = number(key, v)?,
                "noise" => p.noise_fraction = number(key, v)?,
                "playback" => {
                    s.playback = number(key, v)?;
                    if !(s.playback > 0.0 && s.playback <= MAX_PLAYBACK) {
                        return Err(format!(
                            "playback: must be in (0, {MAX_PLAYBACK}] simulated seconds per second (got {})",
                            s.playback
                        ));
                    }
                }
                "workers" => {
                    s.workers = match v {
                        Arg::Null | Arg::Undefined => None,
                        v => Some(whole(key, v, 1.0, f64::from(MAX_WORKERS))? as u32),
                    };
                }
                "distances" | "secs_per_metre" => {
                    return Err(format!(
                        "{key}: the distance scan is the CLI's (`rotorpath sweep --distances`); an ensemble draws the sweep's own starts"
                    ));
                }
                "scenario" => {}
                other => {
                    return Err(format!(
                        "unknown option `{}` (expected {})",
                        Arg::Text(other.to_owned()).describe().trim_matches('"'),
                        KEYS[..24].join(", ")
                    ));
                }
            }
        }
        if s.mode == StartKind::Grid && !n_given {
            s.sweep.runs = (s.grid_axes()?.0.n * s.grid_axes()?.1.n) as u64;
        }
        Ok(s)
    }

    fn grid_axes(&self) -> Result<(Axis, Axis), String> {
        let x = self.x.parse::<Axis>().map_err(|e| format!("x: {e}"))?;
        let y = self.y.parse::<Axis>().map_err(|e| format!("y: {e}"))?;
        Ok((x, y))
    }

    /// The ensemble of `base` these settings ask for.
    ///
    /// # Errors
    /// The core's refusal, one line naming the option.
    pub fn ensemble(&self, base: Scenario) -> Result<Ensemble, String> {
        let mode = match self.mode {
            StartKind::Sweep => Mode::Sweep,
            StartKind::Grid => {
                let (x, y) = self.grid_axes()?;
                Mode::Grid { x, y }
            }
            StartKind::Perturbed => Mode::Perturbed(self.perturbation),
        };
        Ensemble::new(base, self.sweep.clone(), mode, self.compare)
    }

    /// One line of `key.value` pairs joined by `~` (the share link's `ens=` value, a worker's
    /// plan): every key the mode reads, so a link made today means the same tomorrow.
    /// [`Self::from_text`] reads it back to the same settings.
    #[must_use]
    pub fn to_text(&self) -> String {
        let o = &self.sweep;
        let p = &self.perturbation;
        let mut pairs: Vec<(&str, String)> = vec![
            ("mode", self.mode.as_str().into()),
            ("n", o.runs.to_string()),
            ("seed", o.seed.to_string()),
            (
                "compare",
                self.compare.map_or("none", |c| c.as_str()).into(),
            ),
        ];
        match self.mode {
            StartKind::Sweep => pairs.extend([
                ("radius", o.radius_m.to_string()),
                ("speed", o.speed_mps.to_string()),
                ("rate", o.rate_radps.to_string()),
                ("gamma_span", o.gamma_span.to_string()),
                ("gamma_dot_max", o.gamma_dot_max.to_string()),
                ("antipodal_fraction", o.antipodal_fraction.to_string()),
                ("antipodal_deg", o.antipodal_deg.to_string()),
            ]),
            StartKind::Grid => pairs.extend([("x", self.x.clone()), ("y", self.y.clone())]),
            StartKind::Perturbed => pairs.extend([
                ("mass", p.mass_fraction.to_string()),
                ("inertia", p.inertia_fraction.to_string()),
                ("rotor_lag", p.rotor_lag_secs.to_string()),
                ("noise", p.noise_fraction.to_string()),
            ]),
        }
        pairs.extend([
            ("tolerance", o.tolerance_m.to_string()),
            ("hold", o.hold_secs.to_string()),
            ("time_limit", o.time_limit_secs.to_string()),
            ("dt", o.dt_secs.to_string()),
            ("refine", o.refine.to_string()),
            ("playback", self.playback.to_string()),
        ]);
        if let Some(w) = self.workers {
            pairs.push(("workers", w.to_string()));
        }
        pairs
            .iter()
            .map(|(k, v)| format!("{k}.{v}"))
            .collect::<Vec<_>>()
            .join("~")
    }

    /// Read [`Self::to_text`]'s line (numbers as numbers, `none` as no comparison).
    ///
    /// # Errors
    /// A pair without `.`, a key given twice, or [`Self::from_arg`]'s errors.
    pub fn from_text(text: &str) -> Result<EnsembleSettings, String> {
        let mut pairs: Vec<(String, Arg)> = Vec::new();
        for pair in text.split('~').filter(|p| !p.is_empty()) {
            let Some((key, value)) = pair.split_once('.') else {
                return Err(format!(
                    "`{}`: expected key.value",
                    Arg::Text(pair.to_owned()).describe().trim_matches('"')
                ));
            };
            if pairs.iter().any(|(k, _)| k == key) {
                return Err(format!("{key}: given twice"));
            }
            let arg = match value.parse::<f64>() {
                Ok(x) if !matches!(key, "mode" | "compare" | "x" | "y") => Arg::Number(x),
                _ => Arg::Text(value.to_owned()),
            };
            pairs.push((key.to_owned(), arg));
        }
        // Every mode's line names `n`; a grid's keeps it even when it equals the cells.
        EnsembleSettings::from_arg(&Arg::Object(pairs))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn obj(pairs: &[(&str, Arg)]) -> Arg {
        Arg::Object(
            pairs
                .iter()
                .map(|(k, v)| ((*k).to_owned(), v.clone()))
                .collect(),
        )
    }

    #[test]
    fn the_defaults_are_256_of_the_sweeps_starts() {
        let s = EnsembleSettings::from_arg(&Arg::Undefined).expect("defaults");
        assert_eq!(s.sweep.runs, 256);
        assert_eq!(
            sweep::Options {
                runs: 1000,
                ..s.sweep.clone()
            },
            sweep::Options::default(),
            "every other option is the CLI's default"
        );
        assert_eq!(s.mode, StartKind::Sweep);
    }

    #[test]
    fn the_text_form_reads_back_to_the_same_settings_in_every_mode() {
        for mode in ["sweep", "grid", "perturbed"] {
            let s = EnsembleSettings::from_arg(&obj(&[
                ("mode", Arg::Text(mode.into())),
                ("n", Arg::Number(64.0)),
                ("seed", Arg::Number(42.0)),
                ("compare", Arg::Text("lee".into())),
                ("radius", Arg::Number(7.25)),
                ("x", Arg::Text("tilt:0:180:8".into())),
                ("y", Arg::Text("distance:0.5:20:8".into())),
                ("mass", Arg::Number(0.35)),
                ("time_limit", Arg::Number(0.1 + 0.2)),
                ("playback", Arg::Number(2.0)),
                ("workers", Arg::Number(3.0)),
            ]))
            .expect("valid settings");
            let back = EnsembleSettings::from_text(&s.to_text()).expect("its own text");
            // The text carries only the keys the mode reads.
            let mut want = s.clone();
            match s.mode {
                StartKind::Sweep => {
                    want.x = back.x.clone();
                    want.y = back.y.clone();
                    want.perturbation = back.perturbation;
                }
                StartKind::Grid => {
                    want.sweep.radius_m = back.sweep.radius_m;
                    want.perturbation = back.perturbation;
                }
                StartKind::Perturbed => {
                    want.sweep.radius_m = back.sweep.radius_m;
                    want.x = back.x.clone();
                    want.y = back.y.clone();
                }
            }
            assert_eq!(back, want, "{mode}: {}", s.to_text());
        }
    }

    #[test]
    fn a_grid_without_n_has_a_vehicle_per_cell() {
        let s = EnsembleSettings::from_arg(&obj(&[
            ("mode", Arg::Text("grid".into())),
            ("x", Arg::Text("tilt:0:180:8".into())),
            ("y", Arg::Text("distance:1:10:4".into())),
        ]))
        .expect("a grid");
        assert_eq!(s.sweep.runs, 32);
        let e = s.ensemble(Scenario::paper()).expect("an ensemble");
        assert_eq!(e.len(), 32);
    }

    #[test]
    fn bad_options_are_refused_with_one_line_naming_the_key() {
        for (options, want) in [
            (
                Arg::Number(3.0),
                "takes an object {n: 256, seed: 1, mode: \"sweep\"} (got 3)",
            ),
            (
                obj(&[("n", Arg::Number(1025.0))]),
                "n: must be a whole number within 1 … 1024 (got 1025)",
            ),
            (
                obj(&[("n", Arg::Number(0.5))]),
                "n: must be a whole number within 1 … 1024 (got 0.5)",
            ),
            (
                obj(&[("mode", Arg::Text("swarm".into()))]),
                "mode: must be \"sweep\", \"grid\" or \"perturbed\" (got \"swarm\")",
            ),
            (
                obj(&[("compare", Arg::Text("pid".into()))]),
                "compare: unknown controller `pid` (expected one of paper, paper-limited, lee, lee-nonnegative)",
            ),
            (
                obj(&[("radius", Arg::Number(f64::NAN))]),
                "radius: must be a finite number (got NaN)",
            ),
            (
                obj(&[("x", Arg::Text("tilt:180:0:8".into()))]),
                "x: axis `tilt:180:0:8`: LO must be below HI (got 180 ≥ 0)",
            ),
            (
                obj(&[("playback", Arg::Number(0.0))]),
                "playback: must be in (0, 16] simulated seconds per second (got 0)",
            ),
            (
                obj(&[("nn", Arg::Number(3.0))]),
                "unknown option `nn` (expected n, seed, mode, compare, radius, speed, rate, gamma_span, gamma_dot_max, antipodal_fraction, antipodal_deg, tolerance, hold, time_limit, dt, refine, x, y, mass, inertia, rotor_lag, noise, playback, workers)",
            ),
        ] {
            let err = EnsembleSettings::from_arg(&options).expect_err(want);
            assert_eq!(err, want);
        }
        // What only the core can check is refused when the ensemble is built.
        let s =
            EnsembleSettings::from_arg(&obj(&[("mass", Arg::Number(1.5))])).expect("checked later");
        let s = EnsembleSettings {
            mode: StartKind::Perturbed,
            ..s
        };
        assert_eq!(
            s.ensemble(Scenario::paper()).expect_err("mass 1.5"),
            "mass: the spread must be a fraction in [0, 0.9] (got 1.5)"
        );
        let reversed = EnsembleSettings::from_arg(&obj(&[("radius", Arg::Number(-1.0))]))
            .expect("checked later");
        assert_eq!(
            reversed.ensemble(Scenario::paper()).expect_err("radius −1"),
            "radius: must be a finite number ≥ 0 (got -1)"
        );
    }

    #[test]
    fn a_mangled_line_is_refused_by_the_pair() {
        assert_eq!(
            EnsembleSettings::from_text("n.3~n.4").expect_err("twice"),
            "n: given twice"
        );
        assert_eq!(
            EnsembleSettings::from_text("n3").expect_err("no dot"),
            "`n3`: expected key.value"
        );
    }
}
