//! Share by link: the flight and the view in the URL fragment.
//!
//! Format, version 1 (`#` not included):
//!
//! ```text
//! v1=<scenario>[&cam=<yaw>,<pitch>,<distance>,<tx>,<ty>,<tz>][&follow=0|1][&plots=0|1]
//!    [&scale=<model scale>][&compare=<name>][&speed=<factor>][&flyon=0|1]
//!    [&ens=<ensemble settings>[&ensfly=<vehicle>]]
//! ```
//!
//! `<scenario>` is the scenario as flown — [`Flight::to_scenario`], the gains, timing and start
//! edited live included — in the core's TOML (`Scenario::to_toml_string`), compressed with raw
//! DEFLATE (RFC 1951, miniz_oxide) and written in unpadded base64url (RFC 4648 §5). The view
//! pairs are plain text: the camera in render space (radians, metres), the view switches, the
//! comparison's name (`none`, `lee`, …) and the `speed` parameter of [`crate::params::PARAMS`].
//! With an ensemble, `ens` is its settings' line ([`EnsembleSettings::to_text`]: `mode.sweep~n.256~…`)
//! and the scenario its base; `ensfly` the vehicle flown as the main flight, if one was clicked.
//! Numbers are Rust's shortest round-trip form, so a link restores the same bits.
//!
//! Opening a link is all or nothing: every part is checked (size, version, base64url, DEFLATE,
//! UTF-8, the scenario through the core's validation, each view value) before anything
//! changes; a bad link leaves the flight as it was and comes back as one [`LinkError`] line.

use std::fmt::Write as _;

use rotorpath_core::Scenario;
use rotorpath_core::contender::Contender;
use rotorpath_core::reproduction::Reproduction;

use crate::ensemble::EnsembleSettings;
use crate::flight::{COMPARE_NONE, Flight};
use crate::params;

/// The version this page writes, and the only one it reads.
pub const VERSION: &str = "v1";

/// Longest fragment accepted, characters (the paper's scenario with its view takes 600).
pub const MAX_FRAGMENT_CHARS: usize = 32 * 1024;

/// Longest scenario text a fragment may inflate to, bytes (a deflate bomb stops here).
pub const MAX_SCENARIO_BYTES: usize = 256 * 1024;

/// Why a link could not be opened: one line for the page.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LinkError(String);

impl std::fmt::Display for LinkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "link: {}", self.0)
    }
}

impl std::error::Error for LinkError {}

impl LinkError {
    /// An error of a link: `message` (shown after "link: ").
    pub fn new(message: impl Into<String>) -> Self {
        Self(message.into())
    }
}

/// The view a link carries (each part optional: what a link leaves out stays as it is).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LinkView {
    /// Camera yaw, pitch (radians), distance (m) and target (render space, m).
    pub camera: Option<[f32; 6]>,
    /// Camera follows the vehicle.
    pub follow: Option<bool>,
    /// Plots panel shown.
    pub plots: Option<bool>,
    /// Model enlargement.
    pub model_scale: Option<f32>,
    /// The comparison vehicle's controller (`Some(None)`: none).
    pub compare: Option<Option<Contender>>,
    /// Simulated seconds per wall-clock second.
    pub speed: Option<f64>,
    /// Fly on past the scenario's duration.
    pub fly_on: Option<bool>,
    /// The ensemble flown around the scenario.
    pub ensemble: Option<EnsembleSettings>,
    /// The ensemble's vehicle flown as the main flight.
    pub ensemble_vehicle: Option<usize>,
}

/// A parsed, checked link.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// The scenario (the core validated it).
    pub scenario: Scenario,
    /// The view.
    pub view: LinkView,
}

// ---------------------------------------------------------------------------------------------
// base64url (RFC 4648 §5), no padding

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

/// `bytes` in unpadded base64url.
#[must_use]
pub fn base64url_encode(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..=chunk.len() {
            out.push(char::from(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize]));
        }
    }
    out
}

/// Decode unpadded base64url.
///
/// # Errors
/// A character outside the alphabet (with its position), or a length no encoding has.
pub fn base64url_decode(text: &str) -> Result<Vec<u8>, LinkError> {
    let mut out = Vec::with_capacity(text.len() / 4 * 3 + 2);
    let (mut acc, mut bits) = (0u32, 0u32);
    for (i, c) in text.char_indices() {
        let v = match c {
            'A'..='Z' => c as u32 - 'A' as u32,
            'a'..='z' => c as u32 - 'a' as u32 + 26,
            '0'..='9' => c as u32 - '0' as u32 + 52,
            '-' => 62,
            '_' => 63,
            _ => {
                return Err(LinkError::new(format!(
                    "{VERSION}: {c:?} at position {i} is not base64url (A–Z a–z 0–9 - _)"
                )));
            }
        };
        acc = (acc << 6) | v;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    if text.len() % 4 == 1 {
        return Err(LinkError::new(format!(
            "{VERSION}: {} base64url characters cannot be a whole number of bytes (cut short?)",
            text.len()
        )));
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------------------
// Writing

/// The fragment (without `#`) for `scenario_toml` and `view`.
#[must_use]
pub fn fragment(scenario_toml: &str, view: &LinkView) -> String {
    let packed = miniz_oxide::deflate::compress_to_vec(scenario_toml.as_bytes(), 9);
    let mut out = format!("{VERSION}={}", base64url_encode(&packed));
    // Writing to a String cannot fail.
    if let Some(c) = view.camera {
        let _ = write!(
            out,
            "&cam={},{},{},{},{},{}",
            c[0], c[1], c[2], c[3], c[4], c[5]
        );
    }
    let flag = |b: bool| u8::from(b);
    if let Some(b) = view.follow {
        let _ = write!(out, "&follow={}", flag(b));
    }
    if let Some(b) = view.plots {
        let _ = write!(out, "&plots={}", flag(b));
    }
    if let Some(s) = view.model_scale {
        let _ = write!(out, "&scale={s}");
    }
    if let Some(c) = view.compare {
        let _ = write!(out, "&compare={}", c.map_or(COMPARE_NONE, |c| c.as_str()));
    }
    if let Some(s) = view.speed {
        let _ = write!(out, "&speed={s}");
    }
    if let Some(b) = view.fly_on {
        let _ = write!(out, "&flyon={}", flag(b));
    }
    if let Some(e) = &view.ensemble {
        let _ = write!(out, "&ens={}", e.to_text());
        if let Some(k) = view.ensemble_vehicle {
            let _ = write!(out, "&ensfly={k}");
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Reading

fn flag(key: &str, value: &str) -> Result<bool, LinkError> {
    match value {
        "0" => Ok(false),
        "1" => Ok(true),
        _ => Err(LinkError::new(format!(
            "{key}: must be 0 or 1 (got {value:?})"
        ))),
    }
}

fn finite<T: std::str::FromStr + Into<f64> + Copy>(key: &str, value: &str) -> Result<T, LinkError> {
    match value.parse::<T>() {
        Ok(x) if x.into().is_finite() => Ok(x),
        Ok(_) => Err(LinkError::new(format!(
            "{key}: must be a finite number (got {value:?})"
        ))),
        Err(_) => Err(LinkError::new(format!(
            "{key}: not a number: {:?}",
            shorten(value)
        ))),
    }
}

/// At most 40 characters of `text` for a message.
fn shorten(text: &str) -> String {
    match text.char_indices().nth(40) {
        Some((i, _)) => format!("{}…", &text[..i]),
        None => text.to_owned(),
    }
}

/// The scenario's TOML inside a `v1` value.
fn scenario_text(value: &str) -> Result<String, LinkError> {
    let packed = base64url_decode(value)?;
    let bytes = miniz_oxide::inflate::decompress_to_vec_with_limit(&packed, MAX_SCENARIO_BYTES)
        .map_err(|e| match e.status {
            miniz_oxide::inflate::TINFLStatus::HasMoreOutput => LinkError::new(format!(
                "{VERSION}: the scenario inflates past {} KiB (refused)",
                MAX_SCENARIO_BYTES / 1024
            )),
            status => LinkError::new(format!(
                "{VERSION}: the scenario is not valid DEFLATE data ({status:?}; cut short or \
                 mistyped?)"
            )),
        })?;
    String::from_utf8(bytes).map_err(|e| {
        LinkError::new(format!(
            "{VERSION}: the scenario is not UTF-8 text (invalid byte at {})",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Parse and check a fragment (a leading `#`, or a whole URL up to its `#`, is skipped).
///
/// # Errors
/// One line naming the part that is wrong: too long, unknown version, a key given twice or
/// unknown, bad base64url or DEFLATE, not UTF-8, a scenario the core rejects (with its key),
/// a view value out of range or not finite.
pub fn parse(fragment: &str) -> Result<Link, LinkError> {
    let fragment = fragment.rsplit_once('#').map_or(fragment, |(_, f)| f);
    if fragment.len() > MAX_FRAGMENT_CHARS {
        return Err(LinkError::new(format!(
            "{} characters, more than the {} a link may have",
            fragment.len(),
            MAX_FRAGMENT_CHARS
        )));
    }
    let mut pairs = fragment.split('&');
    let first = pairs.next().unwrap_or_default();
    let Some(("v1", packed)) = first.split_once('=') else {
        let version = first.split_once('=').map_or(first, |(v, _)| v);
        return Err(if version.is_empty() {
            LinkError::new("empty: expected #v1=…")
        } else if version.starts_with('v') && version[1..].parse::<u32>().is_ok() {
            LinkError::new(format!(
                "version {:?} is not one this page reads (it reads {VERSION}); open the link \
                 with the page that made it",
                shorten(version)
            ))
        } else {
            LinkError::new(format!(
                "expected #{VERSION}=… at the start, found {:?}",
                shorten(first)
            ))
        });
    };
    let toml = scenario_text(packed)?;
    let mut scenario = Scenario::from_toml_str(&toml).map_err(|e| LinkError::new(e.to_string()))?;
    // A link made before scenarios said what they reproduce names the preset instead.
    if scenario.reproduces.is_none() {
        scenario.reproduces = Reproduction::of_former_name(&scenario.name);
    }
    // The same checks a load makes (a scenario can parse and still not fly).
    Flight::new(scenario.clone()).map_err(|e| LinkError::new(e.to_string()))?;

    let mut view = LinkView::default();
    let mut seen: Vec<&str> = Vec::new();
    for pair in pairs {
        let (key, value) = pair.split_once('=').unwrap_or((pair, ""));
        if seen.contains(&key) {
            return Err(LinkError::new(format!("{}: given twice", shorten(key))));
        }
        seen.push(key);
        match key {
            "cam" => {
                let parts: Vec<&str> = value.split(',').collect();
                let [yaw, pitch, distance, tx, ty, tz] = parts[..] else {
                    return Err(LinkError::new(format!(
                        "cam: expected yaw,pitch,distance,x,y,z (6 numbers, got {})",
                        parts.len()
                    )));
                };
                let mut c = [0f32; 6];
                for (slot, (name, text)) in c.iter_mut().zip([
                    ("cam.yaw", yaw),
                    ("cam.pitch", pitch),
                    ("cam.distance", distance),
                    ("cam.x", tx),
                    ("cam.y", ty),
                    ("cam.z", tz),
                ]) {
                    *slot = finite::<f32>(name, text)?;
                }
                if !(1.0..=2000.0).contains(&c[2]) {
                    return Err(LinkError::new(format!(
                        "cam.distance: must be within 1 … 2000 m (got {})",
                        c[2]
                    )));
                }
                if c[3..].iter().any(|x| x.abs() > 1e7) {
                    return Err(LinkError::new("cam: target beyond 10⁷ m"));
                }
                view.camera = Some(c);
            }
            "follow" => view.follow = Some(flag(key, value)?),
            "plots" => view.plots = Some(flag(key, value)?),
            "flyon" => view.fly_on = Some(flag(key, value)?),
            "scale" => {
                let s = finite::<f32>(key, value)?;
                if !(1.0..=12.0).contains(&s) {
                    return Err(LinkError::new(format!(
                        "scale: must be within 1 … 12 (got {s})"
                    )));
                }
                view.model_scale = Some(s);
            }
            "compare" => {
                view.compare = Some(if value == COMPARE_NONE {
                    None
                } else {
                    Some(value.parse::<Contender>().map_err(|_| {
                        LinkError::new(format!(
                            "compare: unknown controller {:?} (one of: {})",
                            shorten(value),
                            crate::flight::compare_names()
                        ))
                    })?)
                });
            }
            "speed" => {
                let x = finite::<f64>(key, value)?;
                let p = params::find("speed").ok_or_else(|| LinkError::new("speed: unknown"))?;
                view.speed = Some(
                    p.check(x)
                        .map_err(|e| LinkError::new(format!("speed: {e}")))?,
                );
            }
            "ens" => {
                let settings = EnsembleSettings::from_text(value)
                    .map_err(|e| LinkError::new(format!("ens: {e}")))?;
                // All or nothing: an ensemble the scenario cannot fly is refused here.
                settings
                    .ensemble(scenario.clone())
                    .map_err(|e| LinkError::new(format!("ens: {e}")))?;
                view.ensemble = Some(settings);
            }
            "ensfly" => {
                view.ensemble_vehicle = Some(value.parse::<usize>().map_err(|_| {
                    LinkError::new(format!(
                        "ensfly: must be a vehicle number (got {:?})",
                        shorten(value)
                    ))
                })?);
            }
            _ => {
                return Err(LinkError::new(format!(
                    "unknown key {:?} (v1 has cam, follow, plots, scale, compare, speed, flyon, ens, ensfly)",
                    shorten(key)
                )));
            }
        }
    }
    if let (Some(k), Some(e)) = (view.ensemble_vehicle, &view.ensemble) {
        let vehicles = e.ensemble(scenario.clone()).map_or(0, |e| e.len());
        if k >= vehicles {
            return Err(LinkError::new(format!(
                "ensfly: no vehicle {k} (the ensemble has {vehicles})"
            )));
        }
    } else if view.ensemble_vehicle.is_some() {
        return Err(LinkError::new("ensfly: given without ens"));
    }
    Ok(Link { scenario, view })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_toml() -> String {
        Scenario::paper()
            .to_toml_string()
            .expect("paper serialises")
    }

    #[test]
    fn base64url_round_trips_every_length() {
        let bytes: Vec<u8> = (0..=255u8).chain((0..=255u8).rev()).collect();
        for n in 0..40 {
            let enc = base64url_encode(&bytes[..n]);
            assert_eq!(enc.len(), (n * 4).div_ceil(3), "length of {n} bytes");
            assert_eq!(
                base64url_decode(&enc).expect("decodes"),
                &bytes[..n],
                "{n} bytes"
            );
        }
        // Every byte value at every alignment.
        let all: Vec<u8> = (0..=255u8).collect();
        for skip in 0..3 {
            let enc = base64url_encode(&all[skip..]);
            assert_eq!(
                base64url_decode(&enc).expect("decodes"),
                &all[skip..],
                "from byte {skip}"
            );
        }
        assert_eq!(base64url_decode("-_8").expect("decodes"), [0xfb, 0xff]);
        // RFC 4648 §10 test vectors, padding removed.
        assert_eq!(base64url_encode(b"foobar"), "Zm9vYmFy");
        assert_eq!(base64url_encode(b"fo"), "Zm8");
        assert_eq!(base64url_encode(&[0xfb, 0xff]), "-_8");
    }

    #[test]
    fn a_link_restores_scenario_and_view_bit_for_bit() {
        let mut scenario = Scenario::paper();
        scenario.gains.k1 = 1.0 / 3.0;
        scenario.initial.position[0] = 0.1 + 0.2;
        scenario.timing.cruise = 0.45;
        let view = LinkView {
            camera: Some([-2.234_567_8, 0.456_789_1, 55.5, 0.1, -3.0, 1e-3]),
            follow: Some(true),
            plots: Some(false),
            model_scale: Some(6.5),
            compare: Some(Some(Contender::LeeNonnegative)),
            speed: Some(2.5),
            fly_on: Some(false),
            ensemble: None,
            ensemble_vehicle: None,
        };
        let text = scenario.to_toml_string().expect("serialises");
        let f = fragment(&text, &view);
        assert!(f.starts_with("v1="), "{f}");
        assert!(f.len() < 1200, "a paper link is {} characters", f.len());
        let link = parse(&format!("http://x/#{f}")).expect("parses");
        assert_eq!(link.view, view);
        assert_eq!(link.scenario, scenario);
        assert_eq!(link.scenario.gains.k1.to_bits(), (1.0f64 / 3.0).to_bits());
    }

    /// A link made before scenarios said what they reproduce (no `reproduces`) still gets the
    /// preset's checks: by the name the preset had then ("Paper, Section V" before the paper
    /// was renamed), and only by such a name.
    #[test]
    fn an_old_link_of_a_preset_keeps_its_checks() {
        let keyless = paper_toml().replacen("reproduces = \"cdc2009-section-v\"\n", "", 1);
        assert!(!keyless.contains("reproduces"), "{keyless}");
        for (name, run) in [
            ("Paper, Section V", Some(Reproduction::Cdc2009SectionV)),
            ("CDC 2009, Section V", Some(Reproduction::Cdc2009SectionV)),
            ("my own flight", None),
        ] {
            let text = keyless.replacen("CDC 2009, Section V", name, 1);
            let link = parse(&fragment(&text, &LinkView::default())).expect("parses");
            assert_eq!(link.scenario.reproduces, run, "{name}");
        }
        // A link of today says it with the key, whatever the name.
        let renamed = paper_toml().replacen("CDC 2009, Section V", "mine", 1);
        let link = parse(&fragment(&renamed, &LinkView::default())).expect("parses");
        assert_eq!(
            link.scenario.reproduces,
            Some(Reproduction::Cdc2009SectionV)
        );
    }

    #[test]
    fn the_flight_from_a_link_is_the_same_flight() {
        let mut a = Flight::new(Scenario::paper()).expect("paper");
        a.set_param("k1", 1.7).expect("k1");
        a.set_param("roll_deg", 150.0).expect("roll");
        let link = parse(&fragment(&a.scenario_toml(), &LinkView::default())).expect("parses");
        let mut b = Flight::new(link.scenario).expect("flies");
        a.reset();
        a.step_n(1500);
        b.step_n(1500);
        assert_eq!(a.state(), b.state(), "the same state after 1500 steps");
    }

    #[test]
    fn bad_links_say_what_is_wrong() {
        let good = fragment(&paper_toml(), &LinkView::default());
        let packed = good.trim_start_matches("v1=");
        let not_utf8 = base64url_encode(&miniz_oxide::deflate::compress_to_vec(
            b"name = \"\xff\xfe\"",
            6,
        ));
        let nan = fragment(
            &paper_toml().replace("k1 = 1.0", "k1 = nan"),
            &LinkView::default(),
        );
        let bomb = base64url_encode(&miniz_oxide::deflate::compress_to_vec(
            &vec![b'#'; MAX_SCENARIO_BYTES + 1],
            9,
        ));
        let cases: Vec<(String, &str)> = vec![
            (String::new(), "empty"),
            ("v2=abc".into(), "version \"v2\""),
            ("hello".into(), "expected #v1="),
            ("v1=ab%FF".into(), "'%' at position 2"),
            ("v1=A".into(), "cut short"),
            ("v1=AAAA".into(), "not valid DEFLATE"),
            (format!("v1={not_utf8}"), "not UTF-8"),
            (nan, "gains.k1"),
            (format!("v1={bomb}"), "inflates past"),
            (
                format!("v1={}", "A".repeat(MAX_FRAGMENT_CHARS)),
                "more than",
            ),
            (format!("v1={packed}&cam=1,2,3"), "6 numbers, got 3"),
            (
                format!("v1={packed}&cam=NaN,0,50,0,0,0"),
                "cam.yaw: must be a finite",
            ),
            (format!("v1={packed}&cam=0,0,inf,0,0,0"), "cam.distance"),
            (format!("v1={packed}&speed=1e9"), "speed"),
            (format!("v1={packed}&speed=nan"), "speed: must be a finite"),
            (format!("v1={packed}&compare=pid"), "compare: unknown"),
            (format!("v1={packed}&follow=yes"), "follow: must be 0 or 1"),
            (format!("v1={packed}&plots=1&plots=0"), "plots: given twice"),
            (format!("v1={packed}&zoom=3"), "unknown key \"zoom\""),
        ];
        for (link, want) in cases {
            let e = parse(&link).expect_err(&shorten(&link)).to_string();
            assert!(
                e.starts_with("link: ") && e.contains(want) && !e.contains('\n'),
                "{}: got {e:?}, want one line with {want:?}",
                shorten(&link)
            );
        }
        // The good one parses.
        parse(&good).expect("the good link");
    }

    #[test]
    fn a_link_carries_the_ensemble_and_refuses_one_the_scenario_cannot_fly() {
        let toml = paper_toml();
        let settings = crate::ensemble::EnsembleSettings {
            mode: crate::ensemble::StartKind::Perturbed,
            playback: 2.0,
            ..crate::ensemble::EnsembleSettings::default()
        };
        let view = LinkView {
            ensemble: Some(settings.clone()),
            ensemble_vehicle: Some(7),
            ..LinkView::default()
        };
        let link = parse(&fragment(&toml, &view)).expect("opens");
        let mut want = settings;
        // The line carries what the mode reads.
        want.sweep.radius_m = link.view.ensemble.as_ref().expect("ens").sweep.radius_m;
        assert_eq!(link.view.ensemble, Some(want));
        assert_eq!(link.view.ensemble_vehicle, Some(7));

        let base = fragment(&toml, &LinkView::default());
        for (tail, want) in [
            (
                "&ens=n.5000",
                "link: ens: n: must be a whole number within 1 … 1024 (got 5000)",
            ),
            (
                "&ens=mode.sweep~n.4~compare.paper",
                "link: ens: compare: the scenario already flies paper; pick another controller",
            ),
            (
                "&ens=n.4&ensfly=4",
                "link: ensfly: no vehicle 4 (the ensemble has 4)",
            ),
            ("&ensfly=1", "link: ensfly: given without ens"),
        ] {
            let err = parse(&format!("{base}{tail}")).expect_err(tail);
            assert_eq!(err.to_string(), want, "{tail}");
        }
    }
}
