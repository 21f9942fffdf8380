//! Shard files, whichever command wrote them (`atlas` or `sweep` with `--shard K/N`): the
//! `K/N` of a shard, reading one proven whole, checking that a set of them is every `K` of one
//! `N` from one build, and writing a file whole. `merge` and both commands build on it.

use std::io::{BufWriter, Write};
use std::path::Path;

/// `--shard K/N` with `K < N` ([`rotorpath_core::provenance::parse_shard`]).
pub fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    rotorpath_core::provenance::parse_shard(text)
        .ok_or_else(|| format!("--shard `{text}`: expected K/N with 0 ≤ K < N, e.g. 0/4"))
}

/// One shard file, proven whole by its trailer and split into its parts.
pub(crate) struct Shard {
    /// The first line (the format) and the build line, as written.
    pub magic_and_build: String,
    /// The build line's text after `# build: `.
    pub build: String,
    /// The other `# ` lines before the column line, but the shard line: what identifies the
    /// atlas or sweep.
    pub identity: String,
    pub k: usize,
    pub n: usize,
    pub columns: String,
    pub rows: Vec<String>,
}

/// Read a shard of the kind whose first line is `magic`: it must be whole (its trailer's count
/// and digest: [`rotorpath_core::provenance::check`]), name its build and its shard.
pub(crate) fn read_shard(path: &std::path::Path, magic: &str, kind: &str) -> Result<Shard, String> {
    let at = |what: String| format!("{}: {what}", path.display());
    let text = std::fs::read_to_string(path).map_err(|e| at(format!("cannot read: {e}")))?;
    if !text.starts_with(&format!("{magic}\n")) {
        let older = text.starts_with(&format!("{}1\n", &magic[..magic.len() - 1]));
        return Err(at(if older {
            format!(
                "a {kind} file of format v1 (rotorpath before 0.2.0, no build line or trailer): compute it again with this build"
            )
        } else {
            format!("not a {kind} file of this format (no `{magic}` line)")
        }));
    }
    let checked = rotorpath_core::provenance::check(&text).map_err(at)?;
    let mut magic_and_build = String::new();
    let mut identity = String::new();
    let mut shard = None;
    for line in &checked.header {
        if let Some(kn) = line.trim_end().strip_prefix("# shard: ") {
            shard = Some(parse_shard(kn).map_err(at)?);
        } else if line.starts_with(rotorpath_core::provenance::BUILD_PREFIX)
            || line.trim_end() == magic
        {
            magic_and_build.push_str(line);
        } else {
            identity.push_str(line);
        }
    }
    let build = checked
        .build
        .ok_or_else(|| at("no `# build:` line".into()))?
        .to_string();
    let (k, n) = shard.ok_or_else(|| at("not a shard (no `# shard: K/N` line)".into()))?;
    Ok(Shard {
        magic_and_build,
        build,
        identity,
        k,
        n,
        columns: checked.columns.to_string(),
        rows: checked.rows.iter().map(|r| r.to_string()).collect(),
    })
}

/// Every shard from the same build as the first, or (with `--allow-mixed-builds`) a warning
/// naming the others.
pub(crate) fn check_builds(
    shards: &[(&std::path::Path, &str)],
    allow_mixed: bool,
) -> Result<(), String> {
    let Some(&(first_path, first)) = shards.first() else {
        return Ok(());
    };
    for &(path, build) in &shards[1..] {
        if build != first {
            if allow_mixed {
                eprintln!(
                    "rotorpath: warning: {} was written by `{build}`, {} by `{first}`: merged as asked (--allow-mixed-builds)",
                    path.display(),
                    first_path.display()
                );
            } else {
                return Err(format!(
                    "{}: written by `{build}`, {} by `{first}`: shards of two builds (--allow-mixed-builds to merge them anyway)",
                    path.display(),
                    first_path.display()
                ));
            }
        }
    }
    Ok(())
}

/// Shards `(file, K, N, same run as the first file)`: every K of one N exactly once, all of
/// one `kind` of run (atlas, sweep) — or the one line naming the file that does not belong.
pub(crate) fn check_shard_set(
    shards: &[(&std::path::Path, usize, usize, bool)],
    kind: &str,
    differ: &str,
) -> Result<(), String> {
    let Some(&(first_path, _, n, _)) = shards.first() else {
        return Err("no shard files given".into());
    };
    let mut seen = vec![None; n];
    for &(path, k, shard_n, same) in shards {
        if !same {
            return Err(format!(
                "{}: a shard of another {kind} than {} ({differ})",
                path.display(),
                first_path.display()
            ));
        }
        if shard_n != n {
            return Err(format!(
                "{}: shard {k}/{shard_n} among shards of {n}",
                path.display()
            ));
        }
        if let Some(other) = seen[k].replace(path) {
            return Err(format!(
                "{} and {}: both are shard {k}/{n}",
                other.display(),
                path.display()
            ));
        }
    }
    if let Some(k) = seen.iter().position(Option::is_none) {
        return Err(format!("shard {k}/{n} is missing"));
    }
    Ok(())
}

/// Write `text` to `path` through a temporary file, so a failed run leaves no partial file
/// under the final name.
pub fn write_whole(path: &Path, text: &str) -> Result<(), String> {
    let tmp = path.with_extension("partial");
    let result = (|| -> std::io::Result<()> {
        let mut w = BufWriter::new(std::fs::File::create(&tmp)?);
        w.write_all(text.as_bytes())?;
        w.flush()?;
        drop(w);
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("{}: cannot write: {e}", path.display())
    })
}
