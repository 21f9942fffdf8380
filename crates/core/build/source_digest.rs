// The digest of a crate's sources that its `build.rs` hands to the code as its build identity:
// FNV-1a 64 over the files under `src/`, sorted, each as its path relative to the crate (with
// `/` on every host) and its bytes, NUL after each. Included by the core's `build.rs`; a second
// crate whose files a results file depends on would include it too, to digest alike.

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

/// The digest of the files under `root/src`, as 16 hex digits' worth of `u64`.
fn source_digest(root: &Path) -> u64 {
    let src = root.join("src");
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
    h
}
