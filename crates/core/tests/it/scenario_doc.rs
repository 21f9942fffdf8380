//! `docs/scenario-format.md` lists every key a scenario file may use: each key of every shipped
//! scenario, of the regression files and of the committed result scenarios must appear in its
//! table as `` `section.key` ``. Native only: the documentation is read from the checkout.

use std::path::{Path, PathBuf};

fn keys(prefix: &str, table: &toml::Table, out: &mut Vec<String>) {
    for (k, v) in table {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(t) => keys(&key, t, out),
            _ => out.push(key),
        }
    }
}

fn toml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            toml_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "toml") {
            out.push(p);
        }
    }
}

#[test]
fn every_key_of_every_scenario_file_is_documented() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc_path = root.join("../../docs/scenario-format.md");
    let doc = std::fs::read_to_string(&doc_path).expect("docs/scenario-format.md in the checkout");
    let mut files = Vec::new();
    for dir in ["scenarios", "tests/regressions", "../../assets/results"] {
        toml_files(&root.join(dir), &mut files);
    }
    assert!(files.len() >= 13, "found only {files:?}");
    let mut missing = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).expect("readable");
        let table: toml::Table = toml::from_str(&text).expect("TOML");
        let mut ks = Vec::new();
        keys("", &table, &mut ks);
        for k in ks {
            if !doc.contains(&format!("`{k}`")) {
                missing.push(format!("{k} ({})", f.display()));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "keys missing from docs/scenario-format.md: {missing:#?}"
    );
}

#[test]
fn documented_defaults_are_the_cores() {
    // The defaults the table states for the optional tables are what the core fills in.
    let s = rotorpath_core::Scenario::paper();
    assert_eq!(s.vehicle.inertia, [0.082, 0.0845, 0.1377]);
    assert_eq!(s.vehicle.arm, 0.3);
    assert_eq!(s.vehicle.drag_ratio, 0.05);
    assert_eq!(s.integrator.tolerance, 1e-9);
    assert_eq!((s.gains.l1, s.gains.l2, s.gains.kw), (1.0, 2.0, 2.0));
    assert_eq!(
        (s.gains.k1, s.gains.k2, s.gains.k3, s.gains.k4, s.gains.pmax),
        (1.0, 1.0, 10.0, 1.0, 5.0)
    );
    assert_eq!((s.gains.kgamma, s.gains.epsilon), (1.0, 3.0));
}
