//! What a results file (an atlas, a sweep, a shard of either) says about itself: the program
//! that wrote it, in a `# build:` line of its header, and a last line that proves it whole.
//!
//! ```text
//! # rotorpath atlas v2                                  ← the kind of file and its format
//! # build: rotorpath 0.2.0 core 3f0c…                   ← BUILD_LINE: version, source digest
//! # …                                                   ← what the rows depend on
//! controller,ix,iy,…                                    ← the columns
//! paper,0,0,…                                           ← the rows
//! # end: rows 256 fnv1a64 0x5d1f…                       ← the trailer
//! ```
//!
//! The trailer counts the rows (every line between the column line and the trailer) and
//! digests everything above it (FNV-1a 64 of the bytes), so a file cut short, a row lost,
//! added or changed, or an edited header is found by [`check`] (`rotorpath verify`), and
//! `rotorpath merge` refuses such a shard. (FNV-1a finds accidents — a cut transfer, an edit,
//! a bad disk —, not a forger.) The core's digest in the build line is of its own sources
//! (`build.rs`): the same on every machine and in wasm for the same code, different for any
//! change to it.

/// A shard's `K/N` (`"1/4"`, spaces around either number allowed): `Some((k, n))` with
/// `0 ≤ k < n`, else `None` (each front end words the refusal for its own option).
pub fn parse_shard(text: &str) -> Option<(usize, usize)> {
    let (k, n) = text.split_once('/')?;
    let (k, n): (usize, usize) = (k.trim().parse().ok()?, n.trim().parse().ok()?);
    (k < n).then_some((k, n))
}

/// The program's version (the workspace's).
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// FNV-1a 64 of the core's sources, 16 hex digits: which build of the core wrote a file.
pub const CORE_SOURCE: &str = env!("ROTORPATH_CORE_SOURCE");

/// The prefix of the build line.
pub const BUILD_PREFIX: &str = "# build: ";

/// The prefix of the trailer, the file's last line.
pub const TRAILER_PREFIX: &str = "# end: rows ";

/// The build line of a file whose rows the core computes (an atlas), with its newline:
/// `# build: rotorpath <version> core <digest>`.
pub fn build_line() -> String {
    format!("{BUILD_PREFIX}rotorpath {VERSION} core {CORE_SOURCE}\n")
}

/// Append the trailer to a results file's `text` (its header, column line and `rows` rows,
/// each line ending in a newline): `# end: rows N fnv1a64 0x<16 hex digits>` and a newline,
/// the digest of `text` as it was.
pub fn seal(text: &mut String, rows: usize) {
    let digest = crate::csv::fnv1a64(text.as_bytes());
    text.push_str(&format!("{TRAILER_PREFIX}{rows} fnv1a64 {digest:#018x}\n"));
}

/// A results file taken apart and checked whole by [`check`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Checked<'a> {
    /// The `# ` lines before the column line, each with its newline (the build line among
    /// them).
    pub header: Vec<&'a str>,
    /// The build line's text after `# build: `, if the header has one.
    pub build: Option<&'a str>,
    /// The column line.
    pub columns: &'a str,
    /// The rows, without their newlines.
    pub rows: Vec<&'a str>,
}

/// Take a results file apart and prove it whole: it ends with a newline, its last line is a
/// trailer whose row count is its rows' and whose digest is of everything above it. The error is one line saying what is
/// wrong (no trailer: a file cut short, or written before the trailer existed; a count or
/// digest that does not match: rows lost, added or changed).
pub fn check(text: &str) -> Result<Checked<'_>, String> {
    if text.starts_with('\u{feff}') {
        return Err("starts with a byte-order mark (not as written)".into());
    }
    if text.contains('\r') {
        return Err("has carriage returns (CRLF line ends: not as written)".into());
    }
    if !text.ends_with('\n') {
        return Err("ends mid-line: an incomplete file".into());
    }
    let body = &text[..text.len() - 1];
    let (body, last) = match body.rfind('\n') {
        Some(i) => (&body[..i + 1], &body[i + 1..]),
        None => ("", body),
    };
    let Some(tail) = last.strip_prefix(TRAILER_PREFIX) else {
        return Err(format!(
            "no trailer (`{TRAILER_PREFIX}N fnv1a64 0x…` as the last line): cut short, or written by a rotorpath before 0.2.0"
        ));
    };
    let bad = || format!("a malformed trailer: {last:?}");
    let (n_text, digest) = tail.split_once(" fnv1a64 ").ok_or_else(bad)?;
    // Exactly as written: the count in plain decimal digits, no sign, no leading zero.
    if !n_text.bytes().all(|b| b.is_ascii_digit()) || (n_text.len() > 1 && n_text.starts_with('0'))
    {
        return Err(bad());
    }
    let n: u64 = n_text.parse().map_err(|_| bad())?;
    // Exactly as written: `0x` and 16 lowercase hex digits.
    let digest = digest
        .strip_prefix("0x")
        .filter(|d| {
            d.len() == 16
                && d.bytes()
                    .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
        })
        .and_then(|d| u64::from_str_radix(d, 16).ok())
        .ok_or_else(bad)?;
    let mut header = Vec::new();
    let mut lines = body.split_inclusive('\n');
    let columns = loop {
        let line = lines.next().ok_or("no column line")?;
        if line.starts_with("# ") {
            header.push(line);
        } else {
            break line.trim_end_matches('\n');
        }
    };
    let rows: Vec<&str> = lines.map(|l| l.trim_end_matches('\n')).collect();
    if rows.len() as u64 != n {
        return Err(format!(
            "holds {} rows, its trailer says {n}: rows were lost or added",
            rows.len()
        ));
    }
    let actual = crate::csv::fnv1a64(body.as_bytes());
    if actual != digest {
        return Err(format!(
            "its digest is {actual:#018x}, its trailer says {digest:#018x}: a line was changed"
        ));
    }
    let build = header
        .iter()
        .find_map(|l| l.strip_prefix(BUILD_PREFIX))
        .map(|b| b.trim_end_matches('\n'));
    Ok(Checked {
        header,
        build,
        columns,
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shard_is_k_of_n_with_k_below_n() {
        assert_eq!(parse_shard("1/4"), Some((1, 4)));
        assert_eq!(parse_shard(" 0 / 1 "), Some((0, 1)));
        for bad in ["4/4", "0/0", "1", "a/4", "1/b", "-1/4", "1/4/5", ""] {
            assert_eq!(parse_shard(bad), None, "`{bad}` is no shard");
        }
    }

    fn file(rows: &[&str]) -> String {
        let mut t = format!("# rotorpath test v1\n{}c1,c2\n", build_line());
        for r in rows {
            t.push_str(r);
            t.push('\n');
        }
        seal(&mut t, rows.len());
        t
    }

    #[test]
    fn a_whole_file_checks_and_gives_its_parts() {
        let t = file(&["1,2", "3,4"]);
        let c = check(&t).expect("whole");
        assert_eq!(c.rows, ["1,2", "3,4"]);
        assert_eq!(c.columns, "c1,c2");
        assert_eq!(c.header.len(), 2);
        assert_eq!(
            c.build.map(str::to_string),
            Some(format!("rotorpath {VERSION} core {CORE_SOURCE}"))
        );
        assert!(check(&file(&[])).is_ok(), "no rows is a whole file too");
    }

    #[test]
    fn a_changed_lost_or_added_row_or_a_cut_is_found() {
        let t = file(&["1,2", "3,4"]);
        let changed = t.replace("3,4", "3,5");
        assert!(
            check(&changed)
                .expect_err("refused")
                .contains("a line was changed")
        );
        let header = t.replace("test v1", "test v2");
        assert!(
            check(&header)
                .expect_err("refused")
                .contains("a line was changed")
        );
        let lost = t.replace("1,2\n", "");
        assert!(check(&lost).expect_err("refused").contains("lost or added"));
        let added = t.replace("3,4\n", "3,4\n5,6\n");
        assert!(
            check(&added)
                .expect_err("refused")
                .contains("lost or added")
        );
        let cut = &t[..t.len() - 5];
        assert!(check(cut).expect_err("refused").contains("mid-line"));
        let no_trailer = &t[..t.rfind("# end").expect("trailer")];
        assert!(
            check(no_trailer)
                .expect_err("refused")
                .contains("no trailer")
        );
        assert!(check(&t.replace('\n', "\r\n")).is_err());
        assert!(check(&format!("\u{feff}{t}")).is_err());
        let bad = t.replace(" fnv1a64 0x", " fnv1a64 0y");
        assert!(
            check(&bad)
                .expect_err("refused")
                .contains("malformed trailer")
        );
    }
}
