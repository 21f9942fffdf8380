//! `rotorpath merge` for sweeps: join the shard files of one `sweep --shard K/N` into the file
//! the unsharded `sweep --out` writes, byte for byte — or refuse, naming the file that does not
//! belong.

use std::path::{Path, PathBuf};

use rotorpath_core::sweep::{HEADER, MAGIC, RUNS};

use crate::shard::{check_builds, check_shard_set, read_shard, write_whole};

/// Whether the file at `path` starts like a sweep file of some version (so `merge` reads it
/// as one).
pub fn is_sweep_file(path: &Path) -> bool {
    use std::io::Read;
    let prefix = &MAGIC[..MAGIC.len() - 1];
    let mut head = vec![0u8; prefix.len()];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .is_ok()
        && head == prefix.as_bytes()
}

/// `rotorpath merge` of sweep shards into `out`.
pub fn run(files: &[PathBuf], out: &Path, allow_mixed_builds: bool) -> Result<(), String> {
    let shards = files
        .iter()
        .map(|p| read_shard(p, MAGIC, "sweep").map(|s| (p, s)))
        .collect::<Result<Vec<_>, _>>()?;
    let (first_path, first) = shards.first().ok_or("no shard files given")?;
    for (p, s) in &shards {
        if s.columns != HEADER {
            return Err(format!(
                "{}: its columns are not this version's sweep columns",
                p.display()
            ));
        }
    }
    check_shard_set(
        &shards
            .iter()
            .map(|(p, s)| (p.as_path(), s.k, s.n, s.identity == first.identity))
            .collect::<Vec<_>>(),
        "sweep",
        "its scenario or settings differ",
    )?;
    check_builds(
        &shards
            .iter()
            .map(|(p, s)| (p.as_path(), s.build.as_str()))
            .collect::<Vec<_>>(),
        allow_mixed_builds,
    )?;
    let runs: u64 = first
        .identity
        .lines()
        .find_map(|l| l.strip_prefix(RUNS))
        .and_then(|r| r.parse().ok())
        .ok_or_else(|| format!("{}: no `{RUNS}N` line", first_path.display()))?;
    let mut rows: Vec<(u64, &str)> = Vec::new();
    for (path, s) in &shards {
        for r in &s.rows {
            let index = r
                .split(',')
                .next()
                .and_then(|i| i.parse::<u64>().ok())
                .ok_or_else(|| format!("{}: a malformed row: {r:?}", path.display()))?;
            if index % s.n as u64 != s.k as u64 || index >= runs {
                return Err(format!(
                    "{}: run {index} does not belong to shard {}/{} of {runs} runs",
                    path.display(),
                    s.k,
                    s.n
                ));
            }
            rows.push((index, r));
        }
    }
    rows.sort_by_key(|(i, _)| *i);
    if let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(format!("run {} appears twice", w[0].0));
    }
    if rows.len() as u64 != runs {
        return Err(format!(
            "the shards hold {} runs, the sweep has {runs}: a shard is incomplete",
            rows.len()
        ));
    }
    let mut text = first.magic_and_build.clone();
    text.push_str(&first.identity);
    text.push_str(&first.columns);
    text.push('\n');
    let n = rows.len();
    for (_, r) in rows {
        text.push_str(r);
        text.push('\n');
    }
    rotorpath_core::provenance::seal(&mut text, n);
    write_whole(out, &text)
}
