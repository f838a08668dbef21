#!/usr/bin/env python3
"""Regenerates seeds/ from the declarations in examples/*.rs, tests/*.rs and tests/ui/**/*.rs.

seeds/expand/<file>-<n>.txt holds a macro body as written; seeds/sections/<file>-<n>.txt the same declaration in the
line format of `lagrange_fuzz::declaration` (written only when the body splits into sections). Run from anywhere:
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


def bodies(text):
    """The bodies of every `lagrangian! { ... }` in a file."""
    for m in re.finditer(r"lagrangian!\s*\{", text):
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


def main():
    files = sorted(ROOT.glob("examples/*.rs")) + sorted(ROOT.glob("tests/*.rs")) + sorted(ROOT.glob("tests/ui/**/*.rs"))
    for target in ("expand", "sections"):
        shutil.rmtree(SEEDS / target, ignore_errors=True)
        (SEEDS / target).mkdir(parents=True)
    for path in files:
        name = "-".join(path.relative_to(ROOT).with_suffix("").parts)
        for n, body in enumerate(bodies(path.read_text())):
            stem = f"{name}-{n}.txt"
            (SEEDS / "expand" / stem).write_text(body.strip() + "\n")
            if (s := sections(body)) is not None:
                (SEEDS / "sections" / stem).write_text(s)


main()
