//! `rotorpath merge` for sweeps: join the shard files of one `sweep --shard K/N` into the file
//! the unsharded `sweep --out` writes, byte for byte — or refuse, naming the file that does not
//! belong.

use std::path::{Path, PathBuf};

/// The first line of a sweep shard file.
pub const MAGIC: &str = "# rotorpath sweep v1";

/// The prefix of the line giving the sweep's number of runs.
pub const RUNS: &str = "# runs: ";

/// One shard file, split into its parts.
struct Shard {
    /// The `# ` lines other than the shard line (what identifies the sweep).
    identity: String,
    k: usize,
    n: usize,
    columns: String,
    rows: Vec<String>,
}

/// Whether the file at `path` starts like a sweep shard (so `merge` reads it as one).
pub fn is_sweep_file(path: &Path) -> bool {
    use std::io::Read;
    let mut head = [0u8; MAGIC.len()];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .is_ok()
        && head == *MAGIC.as_bytes()
}

fn read(path: &Path) -> Result<Shard, String> {
    let at = |what: String| format!("{}: {what}", path.display());
    let text = std::fs::read_to_string(path).map_err(|e| at(format!("cannot read: {e}")))?;
    if !text.starts_with(&format!("{MAGIC}\n")) {
        return Err(at(format!("not a sweep shard (no `{MAGIC}` line)")));
    }
    if !text.ends_with('\n') {
        return Err(at("ends mid-line: an incomplete file".into()));
    }
    let mut identity = String::new();
    let mut shard = None;
    let mut lines = text.lines();
    let columns = loop {
        let line = lines.next().ok_or_else(|| at("no column line".into()))?;
        if let Some(kn) = line.strip_prefix("# shard: ") {
            shard = Some(crate::atlas::parse_shard(kn).map_err(at)?);
        } else if line.starts_with("# ") {
            identity.push_str(line);
            identity.push('\n');
        } else {
            break line.to_string();
        }
    };
    if columns != super::HEADER {
        return Err(at("its columns are not this version's sweep columns".into()));
    }
    let (k, n) = shard.ok_or_else(|| at("not a shard (no `# shard: K/N` line)".into()))?;
    Ok(Shard {
        identity,
        k,
        n,
        columns,
        rows: lines.map(str::to_string).collect(),
    })
}

/// `rotorpath merge` of sweep shards into `out`.
pub fn run(files: &[PathBuf], out: &Path) -> Result<(), String> {
    let shards = files
        .iter()
        .map(|p| read(p).map(|s| (p, s)))
        .collect::<Result<Vec<_>, _>>()?;
    let (first_path, first) = shards.first().ok_or("no shard files given")?;
    crate::atlas::check_shard_set(
        &shards
            .iter()
            .map(|(p, s)| (p.as_path(), s.k, s.n, s.identity == first.identity))
            .collect::<Vec<_>>(),
        "sweep",
        "its scenario or settings differ",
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
    let mut text = first.columns.clone();
    text.push('\n');
    for (_, r) in rows {
        text.push_str(r);
        text.push('\n');
    }
    crate::atlas::write_whole(out, &text)
}
