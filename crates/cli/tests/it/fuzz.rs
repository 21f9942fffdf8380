//! `merge` and `verify` fed mangled shard files (issue 20, item 4; the core's fuzz targets
//! cover the scenario TOML, expressions, axes and the trailer itself): whatever the bytes, the
//! binary exits 0 or 1 — never a panic (101) — with at most one line on standard error, and a
//! refused merge writes nothing. A handful of cases in CI (each is a process); more with
//! `PROPTEST_CASES=N cargo test -p rotorpath --test it fuzz::`, another seed with
//! `PROPTEST_RNG_SEED` (the core's configuration: `crates/core/tests/it/support/`).

use std::path::PathBuf;
use std::sync::OnceLock;

use proptest::prelude::*;

use crate::common::{bin, repo, scratch};

/// Two shards of a 2 × 2 atlas, made once.
fn shards() -> &'static (PathBuf, [String; 2]) {
    static SHARDS: OnceLock<(PathBuf, [String; 2])> = OnceLock::new();
    SHARDS.get_or_init(|| {
        let dir = scratch("fuzz-merge");
        let texts = [0, 1].map(|k| {
            let f = dir.join(format!("s{k}.csv"));
            let out = bin()
                .args([
                    "atlas",
                    "assets/scenarios/paper.toml",
                    "--x",
                    "tilt:0:180:2",
                ])
                .args(["--y", "k1:0.5:1:2", "--quiet", "--time-limit", "5"])
                .args(["--shard", &format!("{k}/2"), "--out"])
                .arg(&f)
                .current_dir(repo())
                .output()
                .expect("atlas runs");
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            std::fs::read_to_string(&f).expect("shard")
        });
        (dir, texts)
    })
}

proptest! {
    #![proptest_config(crate::proptest_config::config(24))]

    #[test]
    fn merge_of_a_mangled_shard_refuses_in_one_line_or_merges(
        which in 0..2usize,
        at in any::<prop::sample::Index>(),
        edit in prop_oneof![
            any::<u8>().prop_map(|b| vec![b]),
            Just(Vec::new()),
            Just(b"\r\n".to_vec()),
            Just(b"\n# shard: 0/2\n".to_vec()),
            Just(b",,,,".to_vec()),
            Just("\u{feff}".as_bytes().to_vec()),
        ],
        cut in any::<bool>(),
    ) {
        let (dir, texts) = shards();
        let mut bytes = texts[which].clone().into_bytes();
        let i = at.index(bytes.len());
        if cut {
            bytes.truncate(i);
        }
        bytes.splice(i..(i + 1).min(bytes.len()), edit);
        let mangled = dir.join(format!("mangled-{which}.csv"));
        std::fs::write(&mangled, &bytes).expect("write");
        let other = dir.join(format!("s{}.csv", 1 - which));
        let out_file = dir.join("merged.csv");
        let _ = std::fs::remove_file(&out_file);
        let out = bin()
            .arg("merge")
            .arg(&mangled)
            .arg(&other)
            .arg("--out")
            .arg(&out_file)
            .output()
            .expect("merge runs");
        let err = String::from_utf8_lossy(&out.stderr);
        prop_assert!(!err.contains("panicked"), "merge panicked: {err}");
        match out.status.code() {
            Some(0) => prop_assert!(out_file.exists(), "merged without a file"),
            Some(1) => {
                prop_assert!(err.lines().count() == 1, "not one line: {err:?}");
                prop_assert!(!out_file.exists(), "a refused merge wrote {}", out_file.display());
            }
            code => prop_assert!(false, "merge exited {code:?}: {err}"),
        }
        let out = bin().arg("verify").arg(&mangled).output().expect("verify runs");
        let code = out.status.code();
        prop_assert!(code == Some(0) || code == Some(1), "verify exited {code:?}");
        if bytes != texts[which].as_bytes() {
            prop_assert_eq!(code, Some(1), "a changed shard verified as whole");
        }
    }
}
