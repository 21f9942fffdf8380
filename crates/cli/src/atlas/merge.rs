//! `rotorpath merge`: join the shards of one atlas into the file the unsharded run writes,
//! byte for byte — or refuse, naming the file that does not belong. (Sweep shards go to
//! [`crate::sweep::merge`].)

use std::path::PathBuf;

use clap::Args;

const MERGE_HELP: &str = "\
Examples:
  rotorpath merge shard-*.csv --out atlas.csv
  rotorpath merge out/sweep-shard-*.csv --out sweep.csv

Output: the file the unsharded atlas or sweep writes, byte for byte. Refused with one line
naming the file, and nothing written: a shard of another atlas or sweep, a missing or repeated
shard, a file whose trailer is missing (cut short, or format v1 from before 0.2.0) or does not
match its rows (a line changed, lost or added), a shard of another build of rotorpath (its
`# build:` line; --allow-mixed-builds merges those knowingly).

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
    /// Merge shards written by different builds of rotorpath (their `# build:` lines differ):
    /// the merged file takes the first shard's build line, and standard error names the others.
    /// Without it such shards are refused.
    #[arg(long)]
    pub allow_mixed_builds: bool,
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
            shard = Some(super::parse_shard(kn).map_err(at)?);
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
///
/// Exit status 1 when the files are refused (nothing is written then).
pub fn run(args: &MergeArgs) -> Result<(), crate::failure::Failure> {
    Ok(merge(args)?)
}

fn merge(args: &MergeArgs) -> Result<(), String> {
    if args
        .files
        .first()
        .is_some_and(|f| crate::sweep::merge::is_sweep_file(f))
    {
        return crate::sweep::merge::run(&args.files, &args.out, args.allow_mixed_builds);
    }
    let shards = args
        .files
        .iter()
        .map(|p| read_shard(p, rotorpath_core::atlas::MAGIC, "atlas").map(|s| (p, s)))
        .collect::<Result<Vec<_>, _>>()?;
    let (_, first) = &shards[0];
    check_shard_set(
        &shards
            .iter()
            .map(|(p, s)| {
                let same = s.identity == first.identity && s.columns == first.columns;
                (p.as_path(), s.k, s.n, same)
            })
            .collect::<Vec<_>>(),
        "atlas",
        "its grid, scenario or settings differ",
    )?;
    check_builds(
        &shards
            .iter()
            .map(|(p, s)| (p.as_path(), s.build.as_str()))
            .collect::<Vec<_>>(),
        args.allow_mixed_builds,
    )?;
    let controllers: Vec<&str> = first
        .identity
        .lines()
        .find_map(|l| l.strip_prefix("# controllers: "))
        .ok_or("no `# controllers:` line in the header")?
        .split(',')
        .collect();
    let axis_cells = |name: &str| -> Result<usize, String> {
        first
            .identity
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
    super::write_whole(&args.out, &text)
}
