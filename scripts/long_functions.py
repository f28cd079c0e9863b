#!/usr/bin/env python3
"""Lists functions longer than a limit (default 100 lines) in C++ sources.

Usage: scripts/long_functions.py [--limit N] [--check] [DIR_OR_FILE ...]   (default: engine app)

A heuristic brace matcher, not a parser: comments, strings and character
literals are blanked, then every top-level `{` (outside other function
bodies) whose preceding text looks like a function head (a parenthesised
parameter list, not a namespace, class, enum or initialiser) starts a
function that ends at its matching `}`. Prints "lines  file:line  head" for
each function over the limit, longest first, and whether the line before the
function head (or the head's own line) carries a comment giving a reason.
"""
import argparse
import os
import re
import sys


def blank(text):
    """Comments, string and char literals replaced by spaces (newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == 'R' and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == '_')):
            m = re.match(r'R"([^(]*)\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = ")" + m.group(1) + '"'
            j = text.find(end, i + m.end())
            j = n if j < 0 else j + len(end)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # digit separator 1'000
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


CONTAINER = re.compile(r"\b(namespace|struct|class|union|enum)\b[^()]*$|\bextern\s*$")


def functions(path):
    raw = open(path, encoding="utf-8", errors="replace").read()
    text = blank(raw)
    lines_raw = raw.split("\n")
    stack = []   # (kind, start offset, head)
    last_stmt = 0
    for i, c in enumerate(text):
        if c == "{":
            head = text[last_stmt:i].strip()
            in_function = any(k == "function" for k, _, _ in stack)
            kind = "other"
            if not in_function:
                h = re.sub(r"\s+", " ", head)
                h = re.sub(r"^(public|private|protected)\s*:\s*", "", h)
                if CONTAINER.search(h):
                    kind = "container"
                elif re.search(r"\)\s*(const|noexcept|override|final|mutable|->\s*[\w:<>,\s*&]+|\s)*$", h) or \
                        re.search(r"\)\s*:\s*.*$", h):  # constructor with an initialiser list
                    if not re.search(r"=\s*$", h) and "(" in h:
                        kind = "function"
            stack.append((kind, i, head))
            last_stmt = i + 1
        elif c == "}":
            if stack:
                kind, start, head = stack.pop()
                if kind == "function":
                    l0 = text.count("\n", 0, start) + 1
                    l1 = text.count("\n", 0, i) + 1
                    head_line = l0 - head.count("\n")
                    yield (l1 - l0 + 1, head_line, re.sub(r"\s+", " ", head)[-110:], lines_raw)
            last_stmt = i + 1
        elif c == ";":
            last_stmt = i + 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--limit", type=int, default=100)
    ap.add_argument("--check", action="store_true",
                    help="exit 1 when a function over the limit has no reason comment")
    ap.add_argument("paths", nargs="*", default=["engine", "app"])
    a = ap.parse_args()
    found = []
    for p in a.paths:
        files = [p] if os.path.isfile(p) else [os.path.join(d, f) for d, _, fs in os.walk(p) for f in fs
                                               if f.endswith((".cpp", ".hpp", ".h", ".cc"))]
        for f in sorted(files):
            if "third_party" in f.split(os.sep):
                continue
            for length, line, head, raw in functions(f):
                if length > a.limit:
                    before = raw[line - 2] if line >= 2 else ""
                    reason = "//" in before or "//" in raw[line - 1]
                    found.append((length, f, line, head, reason))
    found.sort(key=lambda t: -t[0])
    for length, f, line, head, reason in found:
        print(f"{length:5d}  {f}:{line}  {head}{'' if reason else '   [no reason comment]'}")
    print(f"{len(found)} function(s) over {a.limit} lines", file=sys.stderr)
    unexplained = sum(1 for t in found if not t[4])
    if a.check and unexplained:
        print(f"{unexplained} of them without a reason comment", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
