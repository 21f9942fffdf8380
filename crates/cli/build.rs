//! The CLI build's identity: an FNV-1a digest of its own sources (`src/`), which sweep
//! files name in their `# build:` line beside the core's, so that sweep shards computed by
//! two different builds are not merged as one. The same sources give the same digest on every
//! machine, with or without git.

use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            files(&path, out);
        } else {
            out.push(path);
        }
    }
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let src = root.join("src");
    println!("cargo:rerun-if-changed=src");
    let mut all = Vec::new();
    files(&src, &mut all);
    all.sort();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut feed = |bytes: &[u8]| {
        for &b in bytes {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    for path in &all {
        let rel = path.strip_prefix(root).unwrap_or(path);
        // `/` on every platform, so the digest does not depend on the host.
        let name = rel
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join("/");
        feed(name.as_bytes());
        feed(&[0]);
        if let Ok(bytes) = std::fs::read(path) {
            feed(&bytes);
        }
        feed(&[0]);
    }
    println!("cargo:rustc-env=ROTORPATH_CLI_SOURCE={h:016x}");
}
