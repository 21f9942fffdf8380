#!/usr/bin/env python3
"""No import circle between the files of a crate: the file-level module graph of each crate's
`src/` has no cycle.

The graph has one node per source file, reached from the crate root (`lib.rs` or `main.rs`)
through `mod name;` declarations. It has an edge A -> B when code in A names an item of B:

- `use` declarations (any visibility, groups `{…}`, `as`, `self`, globs) and paths in code
  (`crate::a::B`, `super::x`, `self::y::Z`, `$crate::…`), with comments, strings and char
  literals removed first, so a doc link such as [`super::Controller`] is not an edge;
- a bare path that starts with a child module of the current module (`run::simulate(…)` or
  `pub use merge::MergeArgs;` in `sweep/mod.rs`): that is the same dependency as `self::run::…`.
- a bare path that starts with a name the current module imported (`use crate::ui;`, then
  `ui::status::show(…)`): the path is read as the import's, `crate::ui::status::show`.

A path is resolved to the file of the module it names: `a::b::C` is the file of the deepest
module on the path (src/a/b.rs or src/a/b/mod.rs, else the nearest ancestor's file). When the
item after the module is only imported there (a `use`, e.g. `pub use gains::Gains;` in
`control/mod.rs`), the path is followed to where the item comes from, so `super::Gains` in a
child of `control` is an edge to `control/gains.rs`, not to `control/mod.rs`. A glob import
(`pub use x::*`) is not followed.

How a child and its parent count:
- The parent declaring `mod child;` is containment, not an edge.
- The parent naming the child's items (`child::f`, `pub use child::X`) is an edge parent -> child.
- A child naming an item defined in its parent's file (`super::X` where X is defined in
  `mod.rs`) is an edge child -> parent. So a parent that uses or re-exports its child, and a
  child that uses what the parent defines, make a circle: move the shared item down, into a
  module of its own below both.
- `use super::*;` in an inline `mod tests { … }` names the file's own module: no edge.

A file's unit tests are not its dependencies: an item under `#[cfg(test)]` (the `mod tests { … }`
block, a `use`) is skipped, so a test of `control` may fly a whole `Scenario`.

External crates (`glam::…`, `rotorpath_core::…`) are not in the graph. Inline modules are part
of their file. `#[path]` attributes are not supported (none are used).

Usage: tools/check-import-cycles.py [CRATE …]  (default: the crates in CRATES below). Every cycle
(a strongly connected component of more than one file) is printed with its edges and the names
used on them; exit status 1 if there is any.
"""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# The crates under crates/ that are checked.
CRATES = ["core", "cli", "py", "app"]

TOKEN = re.compile(r"\$?[A-Za-z_][A-Za-z0-9_]*|r#[A-Za-z_][A-Za-z0-9_]*|::|[{}();,*]|\S")


def strip(text):
    """The text with comments, strings and char literals blanked out (newlines kept)."""
    out = []
    i, n = 0, len(text)

    def blank(s):
        out.append(re.sub(r"[^\n]", " ", s))

    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            blank(text[i:j])
            i = j
        elif text.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            blank(text[i:j])
            i = j
        elif (m := re.compile(r'b?r(#*)"').match(text, i)) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            end = '"' + m.group(1)
            j = text.find(end, m.end())
            j = n if j < 0 else j + len(end)
            blank(text[i:j])
            i = j
        elif c == '"' or (c == "b" and text.startswith('b"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_"))):
            j = i + (2 if c == "b" else 1)
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            blank(text[i : j + 1])
            i = j + 1
        elif c == "'":
            # A char literal ('x', '\n', '\u{1F600}'), else a lifetime or label ('a).
            if i + 1 < n and text[i + 1] == "\\":
                j = text.find("'", i + 3)
                blank(text[i : j + 1])
                i = j + 1
            elif i + 2 < n and text[i + 2] == "'":
                blank(text[i : i + 3])
                i += 3
            else:
                out.append(c)
                i += 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def tokens(text):
    """(token, line) pairs of the stripped text."""
    line, pos = 1, 0
    for m in TOKEN.finditer(text):
        line += text.count("\n", pos, m.start())
        pos = m.start()
        tok = m.group()
        yield (tok[2:] if tok.startswith("r#") else tok), line


def parse_use_tree(toks, i, prefix, out):
    """Parse one use tree at toks[i]; append (segments, bound name) to out; return the index after it."""
    segs = list(prefix)
    while i < len(toks):
        t = toks[i][0]
        if t == "{":
            i += 1
            while toks[i][0] != "}":
                i = parse_use_tree(toks, i, segs, out)
                if toks[i][0] == ",":
                    i += 1
            return i + 1
        if t == "*":
            out.append((segs, "*"))
            return i + 1
        if t == "::":
            i += 1
            continue
        if re.match(r"\$?[A-Za-z_]", t):
            if t == "self" and segs and toks[i - 1][0] != "::":
                # `{self, …}`: the prefix itself.
                name = segs[-1]
            else:
                segs = segs + [t]
                name = t
            i += 1
            if i < len(toks) and toks[i][0] == "as":
                name = toks[i + 1][0]
                i += 2
            if i < len(toks) and toks[i][0] == "::":
                continue
            out.append((segs, name))
            return i
        return i + 1
    return i


def skip_item(toks, i):
    """The index after the item starting at toks[i] (its attributes, then up to `;` or its block)."""
    depth = 0
    while i < len(toks):
        t = toks[i][0]
        if t == "#" and depth == 0:
            # Another attribute: skip its brackets.
            j, d = i + 1, 0
            while j < len(toks):
                d += {"[": 1, "]": -1}.get(toks[j][0], 0)
                j += 1
                if d == 0:
                    break
            i = j
            continue
        if t in "{([":
            depth += 1
        elif t in "})]":
            depth -= 1
            if depth == 0 and t == "}":
                return i + 1
        elif t == ";" and depth == 0:
            return i + 1
        i += 1
    return i


class Crate:
    def __init__(self, name):
        self.name = name
        self.src = os.path.join(ROOT, "crates", name, "src")
        root = "lib.rs" if os.path.exists(os.path.join(self.src, "lib.rs")) else "main.rs"
        self.modules = {}  # module path (tuple) -> file (relative to src)
        self.children = {}  # module path -> set of child module names
        self.imports = {}  # module path -> {bound name: segments}
        self.refs = []  # (file, module path, segments, line)
        self.load((), root, is_dir_owner=True)

    def load(self, mpath, rel, is_dir_owner):
        self.modules[mpath] = rel
        text = strip(open(os.path.join(self.src, rel), encoding="utf-8").read())
        toks = list(tokens(text))
        # The directory a `mod x;` in this file looks in.
        base = os.path.dirname(rel) if is_dir_owner else os.path.splitext(rel)[0]
        stack = []  # (inline module name, brace depth where it opened)
        depth = 0
        i = 0
        cur = lambda: mpath + tuple(name for name, _ in stack)  # noqa: E731
        while i < len(toks):
            t, line = toks[i]
            if [x for x, _ in toks[i : i + 7]] == ["#", "[", "cfg", "(", "test", ")", "]"]:
                i = skip_item(toks, i + 7)
                continue
            if t == "mod" and i + 2 < len(toks) and re.match(r"[A-Za-z_]", toks[i + 1][0]):
                name, after = toks[i + 1][0], toks[i + 2][0]
                self.children.setdefault(cur(), set()).add(name)
                if after == "{":
                    self.modules[cur() + (name,)] = rel
                    stack.append((name, depth))
                    depth += 1
                    i += 3
                    continue
                if after == ";":
                    if stack:
                        raise SystemExit(f"{self.name}/{rel}:{line}: `mod {name};` inside an inline module is not supported")
                    for cand, owner in ((f"{name}.rs", False), (f"{name}/mod.rs", True)):
                        path = os.path.normpath(os.path.join(base, cand))
                        if os.path.exists(os.path.join(self.src, path)):
                            self.load(mpath + (name,), path, owner)
                            break
                    else:
                        raise SystemExit(f"{self.name}/{rel}:{line}: no file for `mod {name};`")
                    i += 3
                    continue
            if t == "{":
                depth += 1
            elif t == "}":
                depth -= 1
                if stack and stack[-1][1] == depth:
                    stack.pop()
            elif t == "use":
                trees = []
                j = parse_use_tree(toks, i + 1, [], trees)
                for segs, name in trees:
                    if name != "*":
                        self.imports.setdefault(cur(), {})[name] = segs
                    self.refs.append((rel, cur(), segs, line))
                while j < len(toks) and toks[j][0] != ";":
                    j += 1
                i = j + 1
                continue
            elif re.match(r"\$?[A-Za-z_]", t) and i + 1 < len(toks) and toks[i + 1][0] == "::" and (i == 0 or toks[i - 1][0] != "::"):
                segs, j = [t], i + 1
                while j + 1 < len(toks) and toks[j][0] == "::" and re.match(r"[A-Za-z_]", toks[j + 1][0]):
                    segs.append(toks[j + 1][0])
                    j += 2
                self.refs.append((rel, cur(), segs, line))
                i = j
                continue
            i += 1

    def resolve(self, here, segs, seen=()):
        """(file, name) for a path used in module `here`, or None if it is outside the crate."""
        first = segs[0]
        if first in ("crate", "$crate"):
            m, rest = (), segs[1:]
        elif first == "self":
            m, rest = here, segs[1:]
        elif first == "super":
            m, rest = here, segs
            while rest and rest[0] == "super":
                m, rest = m[:-1], rest[1:]
            if rest and rest[0] == "self":
                rest = rest[1:]
        elif first in self.children.get(here, ()):
            m, rest = here, segs
        elif first in self.imports.get(here, {}) and (here, first) not in seen:
            # A name this module imported (`use crate::ui;` then `ui::status::show`).
            target = self.imports[here][first]
            return self.resolve(here, target + segs[1:], seen + ((here, first),))
        else:
            return None
        while rest and m + (rest[0],) in self.modules:
            m, rest = m + (rest[0],), rest[1:]
        if rest:
            target = self.imports.get(m, {}).get(rest[0])
            key = (m, rest[0])
            if target is not None and key not in seen:
                found = self.resolve(m, target + rest[1:], seen + (key,))
                if found is not None:
                    return found
            return self.modules[m], rest[0]
        return self.modules[m], m[-1] if m else "crate"

    def edges(self):
        """{(from file, to file): {name: first line}}."""
        out = {}
        for rel, here, segs, line in self.refs:
            found = self.resolve(here, segs)
            if found is None or found[0] == rel:
                continue
            out.setdefault((rel, found[0]), {}).setdefault(found[1], line)
        return out


def cycles(nodes, edges):
    """The strongly connected components of more than one node (Tarjan)."""
    succ = {n: sorted(b for (a, b) in edges if a == n) for n in nodes}
    index, low, on, stack, out = {}, {}, set(), [], []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in succ[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(nodes):
        if v not in index:
            visit(v)
    return out


def shortest_circle(comp, edges):
    """One shortest circle inside the component, as a list of files (first = last)."""
    succ = {n: sorted(b for (a, b) in edges if a == n and b in comp) for n in comp}
    best = None
    for start in sorted(comp):
        prev, queue, found = {start: None}, [start], None
        while queue and found is None:
            nxt = []
            for v in queue:
                for w in succ[v]:
                    if w == start:
                        found = v
                        break
                    if w not in prev:
                        prev[w] = v
                        nxt.append(w)
                if found is not None:
                    break
            queue = nxt
        if found is None:
            continue
        path = [start]
        v = found
        while v is not None:
            path.append(v)
            v = prev[v]
        path = path[::-1]  # start -> … -> found -> start
        if best is None or len(path) < len(best):
            best = path
    return best


def main():
    found = False
    for name in sys.argv[1:] or CRATES:
        crate = Crate(name)
        edges = crate.edges()
        files = set(crate.modules.values())
        comps = cycles(files, edges)
        for comp in comps:
            found = True
            print(f"crates/{name}/src: import circle of {len(comp)} files: {', '.join(comp)}")
            print(f"  shortest: {' -> '.join(shortest_circle(comp, edges))}")
            for (a, b), names in sorted(edges.items()):
                if a in comp and b in comp:
                    used = ", ".join(f"{n} (line {ln})" for n, ln in sorted(names.items()))
                    print(f"  {a} -> {b}: {used}")
        if not comps:
            print(f"crates/{name}/src: no import circle ({len(files)} files, {len(edges)} edges)")
    if found:
        print("Move what both sides use down, into a module below them (see this script's header).")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
