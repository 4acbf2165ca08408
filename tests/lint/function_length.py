#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Function length: no function body in the given source folders longer than the limit (default 80
lines, the project's rule). A function is a definition whose signature starts at the line's first column
of its scope and whose body closes with a brace at the same indentation; class bodies are skipped, their
member functions are measured like free ones.

Usage: function_length.py [--limit N] DIR...     exit 1 listing every function over the limit
"""
import argparse
import os
import re
import sys

OPENER = re.compile(r"^(\s*)(?!(?:if|for|while|switch|do|else|namespace|class|struct|enum|union|extern|try|catch)\b)"
                    r"[A-Za-z_~][\w:<>,*&\s~\[\]]*\([^;]*$")


def functions(lines):
    """Yields (name line number, length) of each function definition."""
    i = 0
    while i < len(lines):
        m = OPENER.match(lines[i])
        if not m or lines[i].strip().startswith(("//", "#", "return")):
            i += 1
            continue
        indent = m.group(1)
        j = i
        while j < len(lines) and "{" not in lines[j] and ";" not in lines[j]:
            j += 1
        if j >= len(lines) or ";" in lines[j].split("{")[0]:
            i += 1
            continue
        if lines[j].rstrip().endswith("}"):  # one-line body
            i = j + 1
            continue
        end = j + 1
        closer = re.compile("^" + re.escape(indent) + r"\}")
        while end < len(lines) and not closer.match(lines[end]):
            end += 1
        if end < len(lines):
            yield i + 1, end - i + 1, lines[i].strip()
        i = j + 1


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--limit", type=int, default=80)
    p.add_argument("dirs", nargs="+")
    a = p.parse_args()
    over = 0
    for d in a.dirs:
        for root, _, files in os.walk(d):
            for f in sorted(files):
                if not f.endswith((".cpp", ".hpp")):
                    continue
                path = os.path.join(root, f)
                with open(path) as fh:
                    lines = fh.read().splitlines()
                for line, length, text in functions(lines):
                    if length > a.limit:
                        print(f"{path}:{line}: {length} lines (limit {a.limit}): {text[:70]}")
                        over += 1
    print(f"function_length: {over} function(s) over {a.limit} lines")
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
