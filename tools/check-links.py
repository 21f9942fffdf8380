#!/usr/bin/env python3
"""Every relative link and every repository path named in the README, ARCHITECTURE.md, the
changelog, the core's README and docs/*.md must exist.

- Markdown links and images `[text](target)`: a relative target (no scheme, not `#anchor`) is
  resolved against the file's directory; a `#fragment` on another Markdown file must name one of
  its headings (GitHub's slugs).
- Paths in backticks, e.g. `crates/core/src/scenario.rs` or `assets/results/atlas/*.png`: a token
  whose first component is a top-level entry of the repository is resolved against the
  repository's root (globs allowed). Paths elsewhere (`out/…`, `/tmp/…`) are outputs and are
  not checked.

Exit status 1, with one line per broken reference, if anything is missing.
"""
import glob
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FILES = ["README.md", "ARCHITECTURE.md", "CHANGELOG.md", "crates/core/README.md"] + sorted(
    os.path.relpath(p, ROOT) for p in glob.glob(os.path.join(ROOT, "docs", "*.md"))
)
TOP = {e for e in os.listdir(ROOT) if not e.startswith(".") or e == ".ci"} - {"target", "out", "dist"}
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
TICK = re.compile(r"`([^`\s]+)`")
PATHLIKE = re.compile(r"^[\w.-]+(/[\w.*\-]+)+/?$")


def slugs(path):
    out = set()
    in_code = False
    for line in open(path, encoding="utf-8"):
        if line.startswith("```"):
            in_code = not in_code
        if in_code or not line.startswith("#"):
            continue
        title = line.lstrip("#").strip().lower()
        title = re.sub(r"[^\w\- ]", "", title)
        out.add(title.replace(" ", "-"))
    return out


def main():
    broken = []
    for rel in FILES:
        path = os.path.join(ROOT, rel)
        if not os.path.exists(path):
            broken.append(f"{rel}: the file itself is missing")
            continue
        text = open(path, encoding="utf-8").read()
        base = os.path.dirname(path)
        for n, line in enumerate(text.split("\n"), 1):
            for target in LINK.findall(line):
                if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
                    continue
                file_part, _, frag = target.partition("#")
                full = os.path.normpath(os.path.join(base, file_part))
                if not os.path.exists(full):
                    broken.append(f"{rel}:{n}: link to a missing file: {target}")
                elif frag and full.endswith(".md") and frag not in slugs(full):
                    broken.append(f"{rel}:{n}: no heading #{frag} in {file_part}")
            for token in TICK.findall(line):
                token = token.rstrip(".,;:")
                if not PATHLIKE.match(token) or token.split("/")[0] not in TOP:
                    continue
                if not glob.glob(os.path.join(ROOT, token)):
                    broken.append(f"{rel}:{n}: names a path that does not exist: {token}")
    for b in broken:
        print(b, file=sys.stderr)
    if broken:
        print(f"check-links: {len(broken)} broken reference(s)", file=sys.stderr)
        return 1
    print(f"check-links: {len(FILES)} files, every link and path exists")
    return 0


if __name__ == "__main__":
    sys.exit(main())
