#!/usr/bin/env python3
"""Regenerates seeds/ from the declarations in examples/, tests/ (every folder), benches/, src/ and README.md, and
from every URDF file of the repository.

seeds/expand/<file>-<n>.txt holds a `lagrangian!` body as written; seeds/sections/<file>-<n>.txt the same
declaration in the line format of `lagrange_fuzz::declaration` (written only when the body splits into sections);
seeds/bodies/<file>-<n>.txt a declaration with `bodies:` in the format of `lagrange_fuzz::bodies_declaration`;
seeds/macros/<file>-<n>.txt the macro's name on the first line, then the body, for all four macros; seeds/urdf/ the
URDF files. Run from anywhere:
    python3 fuzz/extract_seeds.py
"""

import pathlib
import re
import shutil

ROOT = pathlib.Path(__file__).resolve().parent.parent
SEEDS = ROOT / "fuzz" / "seeds"


def skip(text, i):
    """The index after a comment or string literal starting at i, or i when there is none."""
    if text.startswith("//", i):
        end = text.find("\n", i)
        return len(text) if end < 0 else end
    if text[i] == '"':
        j = i + 1
        while j < len(text) and text[j] != '"':
            j += 2 if text[j] == "\\" else 1
        return j + 1
    return i


def bodies(text, macro="lagrangian"):
    """The bodies of every `macro! { ... }` in a file."""
    for m in re.finditer(r"\b%s!\s*\{" % macro, text):
        depth, i = 1, m.end()
        while depth and i < len(text):
            j = skip(text, i)
            if j != i:
                i = j
                continue
            depth += {"{": 1, "}": -1}.get(text[i], 0)
            i += 1
        yield text[m.end() : i - 1]


def one_line(text):
    """Doc comments as `#[doc]` attributes, other comments dropped, all on one line."""
    out = []
    for line in text.split("\n"):
        s = line.strip()
        if s.startswith("///"):
            out.append('#[doc = "%s"]' % s[3:].strip().replace("\\", "\\\\").replace('"', '\\"'))
        else:
            out.append(re.sub(r"\s//[^/].*$|^//.*$", "", s))
    return " ".join(x for x in out if x).strip()


def items(body):
    """The struct body's items: `let`s up to `;`, sections up to a top-level `,`."""
    start = body.find("{")
    if start < 0:
        return None
    inner, depth, cur, out, i = body[start + 1 : body.rfind("}")], 0, "", [], 0
    while i < len(inner):
        j = skip(inner, i)
        if j != i:
            cur += inner[i:j]
            i = j
            continue
        c = inner[i]
        depth += (c in "([{") - (c in ")]}")
        cur += c
        if depth == 0 and (c == ";" or (c == "," and not cur.strip().startswith("let"))):
            out.append(cur)
            cur = ""
        i += 1
    if cur.strip():
        out.append(cur)
    return [one_line(x) for x in out if one_line(x)]


def sections(body):
    """The body in the `sections` line format, or None."""
    found, lets = {}, []
    for item in items(body) or []:
        if item.startswith("let ") and item.endswith(";"):
            lets.append(item[4:-1].strip())
            continue
        m = re.match(r"(\w+)\s*:\s*(.*?),?$", item)
        if not m or m.group(1) in found:
            return None
        found[m.group(1)] = m.group(2)
    if not {"coordinates", "kinetic", "potential"} <= found.keys():
        return None
    strip = lambda s: s[1:-1].strip() if s.startswith("[") and s.endswith("]") else None
    coords, params = strip(found.pop("coordinates")), strip(found.pop("parameters", "[]"))
    if coords is None or params is None:
        return None
    fields = [coords, params, found.pop("kinetic"), found.pop("potential"), found.pop("dissipation", "")]
    return None if found else "\n".join(fields + lets) + "\n"


def split_top(text, sep=","):
    """`text` cut at the separators outside brackets, comments and strings."""
    depth, cur, out, i = 0, "", [], 0
    while i < len(text):
        j = skip(text, i)
        if j != i:
            cur += text[i:j]
            i = j
            continue
        c = text[i]
        depth += (c in "([{") - (c in ")]}")
        if depth == 0 and c == sep:
            out.append(cur)
            cur = ""
        else:
            cur += c
        i += 1
    if cur.strip():
        out.append(cur)
    return [x.strip() for x in out if x.strip()]


def bodies_format(body):
    """A declaration with `bodies:` in the line format of `bodies_declaration`, or None."""
    lines = []
    for item in items(body) or []:
        if item.startswith("let ") and item.endswith(";"):
            lines.append("let " + item[4:-1].strip())
            continue
        m = re.match(r"(\w+)\s*:\s*(.*?),?$", item)
        if not m:
            continue
        key, value = m.group(1), m.group(2).strip()
        inner = value[1:-1] if value.startswith("[") and value.endswith("]") else None
        if key in ("coordinates", "parameters") and inner is not None:
            lines.append(f"{key} {inner.strip()}")
        elif key == "bodies" and inner is not None:
            for entry in split_top(inner):
                m2 = re.match(r"Body\s*\{(.*)\}$", entry, re.S)
                if m2:
                    lines.append("body " + m2.group(1).strip().rstrip(","))
        elif key in ("outputs", "contacts", "constraints") and inner is not None:
            kind = key[:-1]
            lines.extend(f"{kind} {e}" for e in split_top(inner))
        elif key in ("gravity", "kinetic", "potential"):
            lines.append(f"{key} {value}")
    if not any(l.startswith("body ") for l in lines):
        return None
    return "\n".join(lines) + "\n"


MACROS = ("lagrangian", "planar_chain", "control_system", "robot")


def rust_sources():
    """The Rust files and the README, whose code blocks hold declarations too."""
    files = []
    for pattern in ("examples/**/*.rs", "tests/**/*.rs", "benches/**/*.rs", "src/**/*.rs", "*.md"):
        files += sorted(p for p in ROOT.glob(pattern) if "target" not in p.parts)
    return files


def main():
    for target in ("expand", "sections", "bodies", "macros", "urdf"):
        shutil.rmtree(SEEDS / target, ignore_errors=True)
        (SEEDS / target).mkdir(parents=True)
    for path in rust_sources():
        name = "-".join(path.relative_to(ROOT).with_suffix("").parts)
        text = path.read_text()
        for n, body in enumerate(bodies(text)):
            stem = f"{name}-{n}.txt"
            (SEEDS / "expand" / stem).write_text(body.strip() + "\n")
            if (s := sections(body)) is not None:
                (SEEDS / "sections" / stem).write_text(s)
            if (b := bodies_format(body)) is not None:
                (SEEDS / "bodies" / stem).write_text(b)
        for macro in MACROS:
            for n, body in enumerate(bodies(text, macro)):
                (SEEDS / "macros" / f"{name}-{macro}-{n}.txt").write_text(macro + "\n" + body.strip() + "\n")
    for path in sorted(ROOT.glob("**/*.urdf")):
        if "target" in path.parts or "fuzz" in path.parts:
            continue
        name = "-".join(path.relative_to(ROOT).with_suffix("").parts)
        shutil.copy(path, SEEDS / "urdf" / f"{name}.urdf")


main()
