//! `rotorpath merge`: join the shards of one atlas into the file the unsharded run writes,
//! byte for byte — or refuse, naming the file that does not belong. (Sweep shards go to
//! [`crate::sweep::merge`].)

use std::path::PathBuf;

use clap::Args;

use crate::shard::{check_builds, check_shard_set, read_shard};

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
    crate::shard::write_whole(&args.out, &text)
}
