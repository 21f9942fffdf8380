//! `rotorpath merge`: join the shards of one atlas into the file the unsharded run writes,
//! byte for byte — or refuse, naming the file that does not belong. (Sweep shards go to
//! [`crate::sweep::merge`].)

use std::path::PathBuf;

use clap::Args;

const MERGE_HELP: &str = "\
Examples:
  rotorpath merge shard-*.csv --out atlas.csv
  rotorpath merge out/sweep-shard-*.csv --out sweep.csv

Output: the file the unsharded atlas or sweep writes, byte for byte. Shards of another atlas or
sweep, a missing or repeated shard or a file cut short are refused with one line naming the
file, and nothing is written.

Exit status: 0 merged; 1 refused (with the reason on standard error). See docs/cli.md.";

/// Arguments of `rotorpath merge`.
#[derive(Debug, Args)]
#[command(after_long_help = MERGE_HELP)]
pub struct MergeArgs {
    /// The shard files (`rotorpath atlas|sweep --shard K/N --out F`), every K of one N once.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Write the merged atlas or sweep here.
    #[arg(long)]
    pub out: PathBuf,
}

/// One shard file, split into its parts.
struct Shard {
    /// The `# ` lines before the shard line (what identifies the atlas).
    header: String,
    k: usize,
    n: usize,
    columns: String,
    rows: Vec<String>,
}

fn read(path: &std::path::Path) -> Result<Shard, String> {
    let at = |what: String| format!("{}: {what}", path.display());
    let text = std::fs::read_to_string(path).map_err(|e| at(format!("cannot read: {e}")))?;
    if !text.starts_with("# rotorpath atlas v1\n") {
        return Err(at(
            "not an atlas file (no `# rotorpath atlas v1` line)".into()
        ));
    }
    if !text.ends_with('\n') {
        return Err(at("ends mid-line: an incomplete file".into()));
    }
    let mut header = String::new();
    let mut shard = None;
    let mut lines = text.lines();
    let columns = loop {
        let line = lines.next().ok_or_else(|| at("no column line".into()))?;
        if let Some(kn) = line.strip_prefix("# shard: ") {
            shard = Some(super::parse_shard(kn).map_err(at)?);
        } else if line.starts_with("# ") {
            header.push_str(line);
            header.push('\n');
        } else {
            break line.to_string();
        }
    };
    let (k, n) = shard.ok_or_else(|| at("not a shard (no `# shard: K/N` line)".into()))?;
    Ok(Shard {
        header,
        k,
        n,
        columns,
        rows: lines.map(str::to_string).collect(),
    })
}

/// The key rows sort by: controller in the header's order, then ix, then iy.
fn sort_key(controllers: &[&str], row: &str) -> Result<(usize, usize, usize), String> {
    let mut f = row.splitn(4, ',');
    let (c, ix, iy) = (f.next(), f.next(), f.next());
    let bad = || format!("a malformed row: {row:?}");
    let c = controllers
        .iter()
        .position(|x| Some(*x) == c)
        .ok_or_else(bad)?;
    let ix = ix.and_then(|x| x.parse().ok()).ok_or_else(bad)?;
    let iy = iy.and_then(|x| x.parse().ok()).ok_or_else(bad)?;
    Ok((c, ix, iy))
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

/// `rotorpath merge`: sweep shards (`# rotorpath sweep v1`) or atlas shards.
pub fn run(args: &MergeArgs) -> Result<(), String> {
    if args
        .files
        .first()
        .is_some_and(|f| crate::sweep::merge::is_sweep_file(f))
    {
        return crate::sweep::merge::run(&args.files, &args.out);
    }
    let shards = args
        .files
        .iter()
        .map(|p| read(p).map(|s| (p, s)))
        .collect::<Result<Vec<_>, _>>()?;
    let (_, first) = &shards[0];
    check_shard_set(
        &shards
            .iter()
            .map(|(p, s)| {
                let same = s.header == first.header && s.columns == first.columns;
                (p.as_path(), s.k, s.n, same)
            })
            .collect::<Vec<_>>(),
        "atlas",
        "its grid, scenario or settings differ",
    )?;
    let controllers: Vec<&str> = first
        .header
        .lines()
        .find_map(|l| l.strip_prefix("# controllers: "))
        .ok_or("no `# controllers:` line in the header")?
        .split(',')
        .collect();
    let axis_cells = |name: &str| -> Result<usize, String> {
        first
            .header
            .lines()
            .find_map(|l| l.strip_prefix(name))
            .ok_or_else(|| format!("no `{name}` line in the header"))?
            .parse::<rotorpath_core::atlas::Axis>()
            .map(|a| a.n)
    };
    let expected = axis_cells("# x: ")? * axis_cells("# y: ")? * controllers.len();
    let mut rows: Vec<((usize, usize, usize), &str)> = Vec::new();
    for (path, s) in &shards {
        for r in &s.rows {
            let key = sort_key(&controllers, r).map_err(|e| format!("{}: {e}", path.display()))?;
            rows.push((key, r));
        }
    }
    if rows.len() != expected {
        return Err(format!(
            "the shards hold {} rows, the atlas has {expected}: a shard is incomplete",
            rows.len()
        ));
    }
    rows.sort_by_key(|(key, _)| *key);
    if let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(format!("cell {:?} appears twice", w[0].0));
    }
    let mut text = first.header.clone();
    text.push_str(&first.columns);
    text.push('\n');
    for (_, r) in rows {
        text.push_str(r);
        text.push('\n');
    }
    super::write_whole(&args.out, &text)
}
