#!/usr/bin/env python3
"""Fails if a crate's source files import each other in a circle.

For each crate below, every `crate::`/`super::`/`self::` path (in `use` items and inline, and
paths through a name a `use` brought in or a child `mod` declared) is resolved to the file of
the deepest module it names; the files and these references make a graph, and every strongly
connected component of more than one file is printed with one example reference for each edge
inside it. A path through a module that a `pub use` re-exports (`pub use physics::aero;` in
lib.rs, so `crate::aero::Vec3` is `crate::physics::aero::Vec3`) resolves to that module's own
file, not to the re-exporting one. `mod child;` declarations are not references (a parent only
points down to its children if it uses them). Comments (so doc links), string literals and `#[cfg(test)]` items
are skipped: a file's tests may import from above it.
"""
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CRATES = ["crates/samara/src", "crates/samara-cli/src", "crates/samara-py/src"]
# comments, then raw strings, strings and char literals (not lifetimes)
LITERAL = re.compile(
    r"""//[^\n]*|/\*.*?\*/|b?r(#*)".*?"\1|b?"(?:\\.|[^"\\])*"|b?'(?:\\.[^']*|[^\\'])'""", re.S
)
PATH = re.compile(r"(?<![\w:])(?:crate|super|self|[A-Za-z_]\w*)(?:::[A-Za-z_]\w*)+")
USE = re.compile(r"\buse\s+([^;]+);")
PUB_USE = re.compile(r"\bpub(?:\([^)]*\))?\s+use\s+([^;]+);")
CHILD = re.compile(r"^\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+(\w+)\s*;", re.M)


def code_of(text):
    """The text without comments, string literals and `#[cfg(test)]` items (newlines kept)."""
    def blank(m):
        lit = m.group(0)
        return re.sub(r"[^\n]", " ", lit) if lit[0] == "/" else '""' + "\n" * lit.count("\n")

    code = LITERAL.sub(blank, text)
    while (start := code.find("#[cfg(test)]")) >= 0:
        i, depth = start, 0  # the attribute's item ends at a `;` or at its closing brace
        while i < len(code) and not (depth == 0 and code[i] == ";"):
            depth += {"{": 1, "}": -1}.get(code[i], 0)
            i += 1
            if depth == 0 and code[i - 1] == "}":
                break
        code = code[:start] + re.sub(r"[^\n]", " ", code[start:i]) + code[i:]
    return code


def expand(tree):
    """The (path, name) pairs of a use tree: `a::{b, c::{self, d as e}}` gives
    (["a", "b"], "b"), (["a", "c"], "c") and (["a", "c", "d"], "e")."""
    tree = re.sub(r"\s+", "", re.sub(r"\s+as\s+", "@", tree))
    if "{" not in tree:
        path, _, alias = tree.partition("@")
        segs = [s for s in path.split("::") if s]
        segs = segs[:-1] if segs and segs[-1] == "self" else segs
        return [(segs, alias or (segs[-1] if segs else ""))]
    head, body = tree.split("{", 1)
    parts, depth, cur = [], 0, ""
    for ch in body[: body.rindex("}")] + ",":
        depth += {"{": 1, "}": -1}.get(ch, 0)
        if ch == "," and depth == 0:
            parts += [cur] if cur else []
            cur = ""
        else:
            cur += ch
    return [r for p in parts for r in expand(head + p)]


def graph(src):
    """The crate's files and its references, {(from, to): first example}."""
    files = sorted(src.rglob("*.rs"))
    root = next(f for f in (src / "lib.rs", src / "main.rs") if f.exists())

    def file_of(segs):  # the deepest module file along the path
        segs = canonical(segs)
        for k in range(len(segs), 0, -1):
            module = src.joinpath(*segs[:k])
            for cand in (module.with_suffix(".rs"), module / "mod.rs"):
                if cand.exists():
                    return cand
        return root

    def is_module(segs):
        module = src.joinpath(*segs) if segs else None
        return module is not None and any(
            c.exists() for c in (module.with_suffix(".rs"), module / "mod.rs")
        )

    def canonical(segs):  # the path with every re-exported module replaced by its own path
        for _ in range(len(reexports) + 1):
            k = next((k for k in range(len(segs), 0, -1) if tuple(segs[:k]) in reexports), 0)
            if not k:
                break
            segs = reexports[tuple(segs[:k])] + segs[k:]
        return segs

    def parse(f):  # the file's code, its module path, and an `absolute` over its names
        code = code_of(f.read_text()).replace("$crate", "crate")
        parts = list(f.relative_to(src).with_suffix("").parts)
        here = [] if f == root else parts[:-1] if parts[-1] == "mod" else parts
        names = {c: here + [c] for c in CHILD.findall(code)}  # name -> absolute path

        def absolute(segs):
            if segs[0] == "crate":
                return segs[1:]
            if segs[0] in ("self", "super"):
                base, rest = here, segs[1:] if segs[0] == "self" else segs
                while rest and rest[0] == "super":
                    base, rest = base[:-1], rest[1:]
                return base + rest
            return names[segs[0]] + segs[1:] if segs[0] in names else None

        return code, here, names, absolute

    reexports = {}  # a module's re-exported path -> its own path
    for f in files:
        code, here, _, absolute = parse(f)
        for m in PUB_USE.finditer(code):
            for segs, alias in expand(m.group(1)):
                full = absolute(segs) if segs else None
                if full is not None and alias and here + [alias] != full and is_module(full):
                    reexports[tuple(here + [alias])] = full

    edges = {}
    for f in files:
        code, here, names, absolute = parse(f)

        uses = [(m, expand(m.group(1))) for m in USE.finditer(code)]
        for _ in range(2):  # a use may go through a name an earlier use brought in
            for _, trees in uses:
                for segs, alias in trees:
                    if segs and (full := absolute(segs)) is not None:
                        names[alias] = full
        refs = [
            (m.start(), "use " + " ".join(m.group(1).split()), segs)
            for m, trees in uses
            for segs, _ in trees
        ]
        inline = USE.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), code)
        refs += [(m.start(), m.group(0), m.group(0).split("::")) for m in PATH.finditer(inline)]
        for pos, text, segs in refs:
            full = absolute(segs) if segs else None
            if full is not None and (target := file_of(full)) != f:
                line = code.count("\n", 0, pos) + 1
                edges.setdefault((f, target), f"{f.relative_to(src)}:{line}: {text}")
    return files, edges


def main():
    failed = False
    for crate in CRATES:
        src = ROOT / crate
        files, edges = graph(src)
        for comp in components(files, edges):
            failed = True
            listed = ", ".join(str(f.relative_to(src)) for f in comp)
            print(f"{src.parent.name}: {len(comp)} files import each other in a circle: {listed}")
            for (a, b), example in sorted(edges.items()):
                if a in comp and b in comp:
                    print(f"    {a.relative_to(src)} -> {b.relative_to(src)}    ({example})")
    if failed:
        sys.exit(1)
    print("import floors: no circles in " + ", ".join(CRATES))


def components(nodes, edges):
    """Tarjan's strongly connected components with more than one node."""
    out = {n: [b for (a, b) in edges if a == n] for n in nodes}
    index, low, stack, on, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in out[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while not comp or comp[-1] != v:
                comp.append(stack.pop())
                on.discard(comp[-1])
            if len(comp) > 1:
                found.append(sorted(comp))

    for n in nodes:
        if n not in index:
            visit(n)
    return found


if __name__ == "__main__":
    main()
