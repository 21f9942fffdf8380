//! The arguments of `window.rotorpath`'s `set`, `load_scenario` and `atlas`, read without
//! JavaScript: [`Arg`] is a JS value as plain Rust data (`web/js.rs` converts a `JsValue` into
//! one, [`Arg::MAX_DEPTH`] levels deep), and the functions here are everything those methods
//! do with it before the app changes. So the parsing can be tested, and fuzzed, natively
//! (`tests/fuzz.rs`); the page calls the same functions.

use crate::atlas::AtlasRequest;
use crate::flight::{Flight, compare_names};
use crate::params;

/// A JavaScript value as a method of `window.rotorpath` received it.
#[derive(Clone, Debug, PartialEq)]
pub enum Arg {
    /// `undefined`.
    Undefined,
    /// `null`.
    Null,
    /// `true` / `false`.
    Bool(bool),
    /// A number.
    Number(f64),
    /// A string.
    Text(String),
    /// An array, element by element.
    Array(Vec<Arg>),
    /// A plain object: its own enumerable keys in `Object.keys` order, with their values.
    Object(Vec<(String, Arg)>),
    /// Anything else (a function, a symbol, a BigInt, or a value nested deeper than
    /// [`Arg::MAX_DEPTH`]), as the page would print it.
    Other(String),
}

impl Arg {
    /// How deep `web/js.rs` converts nested arrays and objects (the options of `atlas` are two
    /// levels: the object, and the array of controllers).
    pub const MAX_DEPTH: usize = 4;

    /// The string, if this is one.
    #[must_use]
    pub fn as_str(&self) -> Option<&str> {
        match self {
            Arg::Text(s) => Some(s),
            _ => None,
        }
    }

    /// The number, if this is one.
    #[must_use]
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Arg::Number(x) => Some(*x),
            _ => None,
        }
    }

    /// Key `k` of an object (`undefined` when absent or not an object).
    #[must_use]
    pub fn get(&self, k: &str) -> &Arg {
        match self {
            Arg::Object(pairs) => pairs
                .iter()
                .find(|(key, _)| key == k)
                .map_or(&Arg::Undefined, |(_, v)| v),
            _ => &Arg::Undefined,
        }
    }

    /// The value as an error message shows it: at most 40 characters.
    #[must_use]
    pub fn describe(&self) -> String {
        let text = match self {
            Arg::Undefined => "undefined".to_owned(),
            Arg::Null => "null".to_owned(),
            Arg::Bool(b) => b.to_string(),
            Arg::Number(x) => x.to_string(),
            Arg::Text(s) => format!("{s:?}"),
            Arg::Array(items) => format!("an array of {}", items.len()),
            Arg::Object(_) => "an object".to_owned(),
            Arg::Other(s) => s.clone(),
        };
        match text.char_indices().nth(40) {
            Some((i, _)) => format!("{}…", &text[..i]),
            None => text,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// set(name, value)

/// What `set(name, value)` asks for, checked as far as it can be without the app.
#[derive(Clone, Debug, PartialEq)]
pub enum SetCommand {
    /// The plots panel on or off.
    Plots(bool),
    /// The camera follows the vehicle.
    Follow(bool),
    /// The close-up inset.
    Inset(bool),
    /// The rotor limits on (the scenario's, or the default) or off.
    RotorLimits(bool),
    /// The comparison vehicle's controller by name (`none` for none).
    Compare(String),
    /// A named parameter of [`params::PARAMS`] (the name is checked when it is applied).
    Param(String, f64),
}

/// Read `set(name, value)`'s arguments: the name must be a string; `compare` takes a string,
/// everything else a number or a numeric string (`plots`, `follow`, `inset`: 0 is off;
/// `rotor_limits`: 0 or 1).
///
/// # Errors
/// One line naming the problem (a name that is not a string lists the names).
pub fn parse_set(name: &Arg, value: &Arg) -> Result<SetCommand, String> {
    let Some(name) = name.as_str() else {
        return Err(format!(
            "parameter name must be a string; known: {} plots follow inset rotor_limits compare",
            params::names()
        ));
    };
    if name == "compare" {
        let Some(choice) = value.as_str() else {
            return Err(format!(
                "compare: value must be a string, one of: {}",
                compare_names()
            ));
        };
        return Ok(SetCommand::Compare(choice.to_owned()));
    }
    let number = value
        .as_f64()
        .or_else(|| value.as_str().and_then(|s| s.trim().parse::<f64>().ok()));
    let Some(number) = number else {
        return Err(format!("{}: value must be a number", short(name)));
    };
    Ok(match name {
        "plots" => SetCommand::Plots(number != 0.0),
        "follow" => SetCommand::Follow(number != 0.0),
        "inset" => SetCommand::Inset(number != 0.0),
        "rotor_limits" if number == 0.0 || number == 1.0 => SetCommand::RotorLimits(number == 1.0),
        "rotor_limits" => return Err(format!("rotor_limits: must be 0 or 1 (got {number:?})")),
        _ => SetCommand::Param(name.to_owned(), number),
    })
}

/// Apply the flight's part of a [`SetCommand`] (the view switches are the app's, and are not
/// the flight's: `Ok(false)` for them, nothing done); `Ok(true)` once applied.
///
/// # Errors
/// The flight's refusal, one line (unknown parameter, out of range, a scenario the core
/// rejects); nothing changes then.
pub fn apply_to_flight(flight: &mut Flight, command: &SetCommand) -> Result<bool, String> {
    match command {
        SetCommand::Plots(_) | SetCommand::Follow(_) | SetCommand::Inset(_) => Ok(false),
        SetCommand::RotorLimits(on) => flight
            .set_rotor_limits(*on)
            .map(|()| true)
            .map_err(|e| e.to_string()),
        SetCommand::Compare(name) => flight
            .set_compare_name(name)
            .map(|()| true)
            .map_err(|e| e.to_string()),
        SetCommand::Param(name, x) => flight
            .set_param(name, *x)
            .map(|()| true)
            .map_err(|e| e.to_string()),
    }
}

/// A name in a message: at most 40 characters.
fn short(text: &str) -> String {
    Arg::Text(text.to_owned())
        .describe()
        .trim_matches('"')
        .to_owned()
}

// ---------------------------------------------------------------------------------------------
// load_scenario(toml)

/// `load_scenario(toml)` on `flight`: the text must be a string, the scenario one the core
/// accepts and can fly.
///
/// # Errors
/// One line: not a string, or the core's error naming the key; the flight goes on unchanged.
pub fn load_scenario(flight: &mut Flight, toml: &Arg) -> Result<(), String> {
    let Some(text) = toml.as_str() else {
        return Err("load_scenario takes the scenario's TOML text".to_owned());
    };
    flight.load_toml(text).map_err(|e| e.to_string())
}

// ---------------------------------------------------------------------------------------------
// atlas(options)

/// The most Web Workers one atlas may ask for (`workers` in `window.rotorpath.atlas`).
pub const MAX_ATLAS_WORKERS: u32 = 64;

/// The options of `window.rotorpath.atlas`: `{x, y, controllers?, scenario?, workers?}`
/// (`controllers` defaults to `["paper"]` as the CLI's `--controller`; `scenario` to
/// `current_toml()`, the one flying; `workers` is [`atlas_workers`]'s). `not_running` is the
/// error when there is no current scenario.
///
/// # Errors
/// One line naming the option (the caller prefixes `atlas: `).
pub fn atlas_request(
    options: &Arg,
    current_toml: impl FnOnce() -> Option<String>,
    not_running: &str,
) -> Result<AtlasRequest, String> {
    const KEYS: [&str; 5] = ["x", "y", "controllers", "scenario", "workers"];
    let Arg::Object(pairs) = options else {
        return Err("takes an object {x: \"tilt:0:180:16\", y: \"azimuth:0:360:16\", controllers: [\"paper\"]}".into());
    };
    for (key, _) in pairs {
        if !KEYS.contains(&key.as_str()) {
            return Err(format!(
                "unknown option `{}` (expected x, y, controllers, scenario, workers)",
                short(key)
            ));
        }
    }
    let axis = |k: &str| {
        options
            .get(k)
            .as_str()
            .map(str::to_owned)
            .ok_or_else(|| format!("{k} must be an axis NAME:LO:HI:N, e.g. tilt:0:180:16"))
    };
    let (x, y) = (axis("x")?, axis("y")?);
    let controllers = match options.get("controllers") {
        Arg::Undefined => vec!["paper".to_owned()],
        v => strings(v, "controllers")?,
    };
    let scenario_toml = match options.get("scenario") {
        Arg::Undefined => current_toml().ok_or_else(|| not_running.to_owned())?,
        v => v
            .as_str()
            .map(str::to_owned)
            .ok_or("scenario must be the scenario's TOML text")?,
    };
    Ok(AtlasRequest {
        scenario_toml,
        x,
        y,
        controllers,
    })
}

/// An array of strings (the controllers' names).
///
/// # Errors
/// Not an array, or an element that is not a string.
pub fn strings(v: &Arg, what: &str) -> Result<Vec<String>, String> {
    let Arg::Array(items) = v else {
        return Err(format!(
            "{what} must be an array of names, e.g. [\"paper\", \"lee\"]"
        ));
    };
    items
        .iter()
        .map(|x| {
            x.as_str()
                .map(str::to_owned)
                .ok_or_else(|| format!("{what} must be an array of names (got {})", x.describe()))
        })
        .collect()
}

/// `workers` of `window.rotorpath.atlas`'s options: how many Web Workers fly the cells, a whole
/// number within 1 … [`MAX_ATLAS_WORKERS`]; `None` (absent) leaves the page's default, one per
/// core but one (`web/atlas.js`).
///
/// # Errors
/// Anything else, with what was given.
pub fn atlas_workers(options: &Arg) -> Result<Option<u32>, String> {
    let v = options.get("workers");
    if *v == Arg::Undefined {
        return Ok(None);
    }
    match v.as_f64() {
        Some(n) if n.fract() == 0.0 && (1.0..=f64::from(MAX_ATLAS_WORKERS)).contains(&n) => {
            Ok(Some(n as u32))
        }
        _ => Err(format!(
            "workers must be a whole number within 1 … {MAX_ATLAS_WORKERS} (got {})",
            match v {
                Arg::Text(s) => short(s),
                v => v.describe(),
            }
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotorpath_core::Scenario;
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
    fn set_reads_names_and_numbers_as_the_page_did() {
        let t = |s: &str| Arg::Text(s.to_owned());
        assert_eq!(
            parse_set(&t("k1"), &t(" 2.5 ")),
            Ok(SetCommand::Param("k1".into(), 2.5))
        );
        assert_eq!(
            parse_set(&t("plots"), &Arg::Number(0.0)),
            Ok(SetCommand::Plots(false))
        );
        assert_eq!(
            parse_set(&t("compare"), &t("lee")),
            Ok(SetCommand::Compare("lee".into()))
        );
        assert!(
            parse_set(&Arg::Number(42.0), &Arg::Number(1.0))
                .expect_err("refused")
                .starts_with("parameter name must be a string")
        );
        assert_eq!(
            parse_set(&t("k1"), &t("abc")),
            Err("k1: value must be a number".into())
        );
        assert!(
            parse_set(&t("rotor_limits"), &Arg::Number(0.5))
                .expect_err("refused")
                .contains("must be 0 or 1")
        );
        let mut f = Flight::new(Scenario::paper()).expect("paper");
        let cmd = parse_set(&t("bogus"), &Arg::Number(1.0)).expect("parses");
        assert!(apply_to_flight(&mut f, &cmd).is_err());
        let cmd = parse_set(&t("k1"), &Arg::Number(f64::NAN)).expect("parses");
        assert!(apply_to_flight(&mut f, &cmd).is_err());
    }

    #[test]
    fn atlas_options_name_the_option_at_fault() {
        let t = |s: &str| Arg::Text(s.to_owned());
        let good = obj(&[("x", t("tilt:0:180:4")), ("y", t("azimuth:0:360:4"))]);
        let r = atlas_request(&good, || Some("toml".into()), "off").expect("good");
        assert_eq!(r.controllers, ["paper"]);
        assert_eq!(r.scenario_toml, "toml");
        assert_eq!(atlas_workers(&good), Ok(None));
        let cases = [
            (t("tilt"), "takes an object"),
            (
                obj(&[("x", t("a")), ("y", t("b")), ("speed", Arg::Number(3.0))]),
                "unknown option `speed`",
            ),
            (obj(&[("x", t("a"))]), "y must be an axis"),
            (
                obj(&[("x", t("a")), ("y", t("b")), ("controllers", t("lee"))]),
                "controllers must be an array",
            ),
            (
                obj(&[
                    ("x", t("a")),
                    ("y", t("b")),
                    ("controllers", Arg::Array(vec![Arg::Number(5.0)])),
                ]),
                "(got 5)",
            ),
        ];
        for (options, want) in cases {
            let e = atlas_request(&options, || None, "off").expect_err(want);
            assert!(e.contains(want), "{e:?} should contain {want:?}");
        }
        assert_eq!(
            atlas_request(&obj(&[("x", t("a")), ("y", t("b"))]), || None, "off"),
            Err("off".into())
        );
        for (w, want) in [
            (Arg::Number(0.0), "(got 0)"),
            (Arg::Number(2.5), "(got 2.5)"),
            (t("2"), "(got 2)"),
        ] {
            let e = atlas_workers(&obj(&[("workers", w)])).expect_err(want);
            assert!(e.contains(want), "{e:?}");
        }
        assert_eq!(
            atlas_workers(&obj(&[("workers", Arg::Number(3.0))])),
            Ok(Some(3))
        );
    }
}
