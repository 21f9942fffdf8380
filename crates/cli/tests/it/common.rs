//! What the CLI test files share: running the binary, scratch directories, and the bad Lee
//! scenarios that `simulate` and `compare` must both refuse.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rotorpath"))
}

/// The standard output of `rotorpath <what>`, which must have succeeded (else its status and
/// standard error in the panic).
pub fn stdout_of(out: &Output, what: &str) -> String {
    assert!(
        out.status.success(),
        "rotorpath {what} failed ({}): {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The standard output of `rotorpath <what>`, whose runs must all have been flown: exit 0, or
/// 3 when one stopped early (a result like any other here; else its status and standard error
/// in the panic).
pub fn stdout_of_flown(out: &Output, what: &str) -> String {
    assert!(
        out.status.success() || out.status.code() == Some(EXIT_STOPPED),
        "rotorpath {what} failed ({}): {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh directory for one test. The tests share one process (and so one id in the
/// path) and run in parallel, so a name used twice would have two tests clear each other's
/// files: that panics.
pub fn scratch(name: &str) -> PathBuf {
    static TAKEN: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());
    let mut taken = TAKEN
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    assert!(
        !taken.iter().any(|t| t == name),
        "scratch directory {name:?} taken by two tests"
    );
    taken.push(name.to_owned());
    let dir =
        std::env::temp_dir().join(format!("rotorpath-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

pub fn read(rel: &str) -> String {
    std::fs::read_to_string(repo().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// `text` with `from` replaced once; panics if `from` is not there (the case would test
/// nothing).
fn edit(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{from:?} not in the scenario");
    text.replacen(from, to, 1)
}

/// Bad Lee scenarios: (what is wrong, the TOML, the key the error must name).
pub fn bad_lee_scenarios() -> Vec<(&'static str, String, &'static str)> {
    let case2 = read("assets/scenarios/lee-case2.toml");
    let climb = read("assets/scenarios/climb.toml");
    vec![
        (
            "unknown controller kind",
            edit(&case2, "kind = \"lee\"", "kind = \"pid\""),
            "controller.kind",
        ),
        (
            "negative kx",
            edit(&case2, "kx = 69.44", "kx = -69.44"),
            "controller.kx",
        ),
        (
            "zero b1d",
            edit(&case2, "b1d = [1.0, 0.0, 0.0]", "b1d = [0.0, 0.0, 0.0]"),
            "controller.b1d",
        ),
        (
            "\"tangent\" on a vertical climb",
            edit(
                &climb,
                "[timing]",
                "[controller]\nkind = \"lee\"\nb1d = \"tangent\"\n[timing]",
            ),
            "controller.b1d",
        ),
        (
            "malformed path expression",
            edit(&case2, "z = \"0\"", "z = \"0.1*s +\""),
            "path.z",
        ),
    ]
}

/// The exit status of bad input (a flag, a scenario file).
pub const EXIT_BAD_INPUT: i32 = 2;
/// The exit status of a run that stopped before its end.
pub const EXIT_STOPPED: i32 = 3;

/// The run was refused as bad input (exit status 2) with one line on stderr naming `key`, no
/// panic and nothing on stdout.
pub fn assert_refused(out: &Output, key: &str, what: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(EXIT_BAD_INPUT),
        "{what}: expected exit 2 (bad input), stderr {err:?}"
    );
    assert!(!err.contains("panicked"), "{what}: panicked: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{what}: error is not one line: {err:?}"
    );
    assert!(
        err.contains(key),
        "{what}: error {err:?} does not name {key}"
    );
    assert!(
        out.stdout.is_empty(),
        "{what}: wrote output despite the error"
    );
}
