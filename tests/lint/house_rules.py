#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The project's house rules, one check per CTest (lint.RULE):

    spdx            every source, build and script file names its licence (SPDX-License-Identifier) in its
                    first three lines
    issue-numbers   no "issue N" in code, docs or README (history belongs in CHANGELOG.md)
    doc-lines       README.md, CHANGELOG.md and docs/*.md: no prose line over 120 characters (tables and
                    fenced code excepted)
    readme          README.md is a guide: at most 150 lines and 1,200 words
    readme-snippet  the README's API snippet is the text the install test compiles and runs
                    (tests/install_consumer/main.cpp, between its snippet markers)
    header-length   no firmware header over 300 lines (one concept per header)
    clang-format    the C++ of firmware/, hal/, apps/, host_sim/, bench/ and tests/ is laid out as .clang-format
                    says (clang-format --dry-run -Werror)

Usage: house_rules.py ROOT RULE     exit 0 when the rule holds, 1 listing every place it does not
"""
import os
import re
import subprocess
import sys

SOURCE_SUFFIXES = (".hpp", ".cpp", ".h", ".py", ".sh", ".cmake", ".ld", ".in")
SOURCE_NAMES = ("CMakeLists.txt", ".clang-tidy", ".clang-format", ".gitignore", "run")
MAX_DOC_LINE = 120
MAX_README_LINES, MAX_README_WORDS = 150, 1200
MAX_HEADER_LINES = 300
ISSUE = re.compile(r"\bissues? #?\d+|\(#\d+\)", re.IGNORECASE)
SNIPPET_MARK = "<!-- api snippet -->"
SNIPPET_BEGIN, SNIPPET_END = "// README snippet begin", "// README snippet end"


def tracked(root):
    """The repository's files (git ls-files), or every file below root outside build/ and .git/."""
    try:
        out = subprocess.run(["git", "-C", root, "ls-files"], capture_output=True, text=True, check=True).stdout
        return [f for f in out.split("\n") if f and os.path.exists(os.path.join(root, f))]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for dirpath, dirnames, names in os.walk(root):
            dirnames[:] = [d for d in dirnames if d not in ("build", ".git", "out")]
            files += [os.path.relpath(os.path.join(dirpath, n), root) for n in names]
        return files


def read(root, rel):
    with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
        return f.read()


def is_source(rel):
    name = os.path.basename(rel)
    return rel.endswith(SOURCE_SUFFIXES) or name in SOURCE_NAMES


def docs(files):
    return [f for f in files if f in ("README.md", "CHANGELOG.md") or (f.startswith("docs/") and f.endswith(".md"))]


def check_spdx(root, files):
    return [f"{f}: no SPDX-License-Identifier in its first three lines" for f in files
            if is_source(f) and "SPDX-License-Identifier:" not in "".join(read(root, f).splitlines(True)[:3])]


def check_issue_numbers(root, files):
    found = []
    for f in files:
        if f == "CHANGELOG.md" or not (is_source(f) or f.endswith(".md")) or f.startswith("tests/lint/house_rules"):
            continue
        for n, line in enumerate(read(root, f).splitlines(), start=1):
            if ISSUE.search(line):
                found.append(f"{f}:{n}: {line.strip()[:100]}")
    return found


def prose_lines(text):
    """(line number, line) of the lines outside fenced code, indented code blocks (four spaces after a blank
    line, as Markdown reads them) and tables."""
    fenced = indented = False
    previous = ""
    for n, line in enumerate(text.splitlines(), start=1):
        if line.lstrip().startswith("```"):
            fenced = not fenced
        elif line.startswith("    ") and (indented or not previous.strip()):
            indented = True
        elif line.strip():
            indented = False
            if not fenced and not line.lstrip().startswith("|"):
                yield n, line
        previous = line


def check_doc_lines(root, files):
    return [f"{f}:{n}: {len(line)} characters (at most {MAX_DOC_LINE})" for f in docs(files)
            for n, line in prose_lines(read(root, f)) if len(line) > MAX_DOC_LINE]


def check_readme(root, _files):
    text = read(root, "README.md")
    lines, words = len(text.splitlines()), len(text.split())
    found = []
    if lines > MAX_README_LINES:
        found.append(f"README.md: {lines} lines (at most {MAX_README_LINES})")
    if words > MAX_README_WORDS:
        found.append(f"README.md: {words} words (at most {MAX_README_WORDS})")
    return found


def readme_snippet(text):
    """The fenced block that follows the snippet marker, or None."""
    if SNIPPET_MARK not in text:
        return None
    after = text.split(SNIPPET_MARK, 1)[1].lstrip("\n")
    if not after.startswith("```"):
        return None
    return after.split("\n", 1)[1].split("```", 1)[0]


def check_readme_snippet(root, _files):
    snippet = readme_snippet(read(root, "README.md"))
    if snippet is None:
        return [f"README.md: no fenced code block after {SNIPPET_MARK}"]
    consumer = read(root, "tests/install_consumer/main.cpp")
    if SNIPPET_BEGIN not in consumer or SNIPPET_END not in consumer:
        return [f"tests/install_consumer/main.cpp: lacks the markers {SNIPPET_BEGIN} ... {SNIPPET_END}"]
    compiled = consumer.split(SNIPPET_BEGIN, 1)[1].split(SNIPPET_END, 1)[0].strip("\n") + "\n"
    if snippet == compiled:
        return []
    for n, (a, b) in enumerate(zip(snippet.splitlines(), compiled.splitlines()), start=1):
        if a != b:
            return [f"README.md's API snippet differs from the compiled one at its line {n}: '{a.strip()}' against '{b.strip()}'"]
    return ["README.md's API snippet and the compiled one differ in length"]


def check_header_length(root, files):
    found = []
    for f in files:
        if f.startswith("firmware/include/") and f.endswith(".hpp"):
            lines = len(read(root, f).splitlines())
            if lines > MAX_HEADER_LINES:
                found.append(f"{f}: {lines} lines (at most {MAX_HEADER_LINES})")
    return found


FORMATTED_FOLDERS = ("firmware/", "hal/", "apps/", "host_sim/", "bench/", "tests/")


def check_clang_format(root, files):
    sources = [f for f in files if f.startswith(FORMATTED_FOLDERS) and f.endswith((".hpp", ".cpp", ".h"))]
    try:
        run = subprocess.run(["clang-format", "--dry-run", "-Werror", "--style=file"] + sources, cwd=root,
                             capture_output=True, text=True)
    except OSError as e:
        return [f"cannot run clang-format ({e}): scripts/setup.sh installs it"]
    return sorted({line.split(": ")[0] + ": not formatted" for line in run.stderr.splitlines()
                   if ": error: " in line}) or ([] if run.returncode == 0 else [run.stderr.strip()[:200]])


RULES = {
    "spdx": check_spdx,
    "issue-numbers": check_issue_numbers,
    "doc-lines": check_doc_lines,
    "readme": check_readme,
    "readme-snippet": check_readme_snippet,
    "header-length": check_header_length,
    "clang-format": check_clang_format,
}


def main():
    if len(sys.argv) != 3 or sys.argv[2] not in RULES:
        print(f"usage: house_rules.py ROOT {{{','.join(RULES)}}}", file=sys.stderr)
        return 2
    root, rule = os.path.abspath(sys.argv[1]), sys.argv[2]
    found = RULES[rule](root, tracked(root))
    for line in found:
        print(f"{rule}: {line}")
    if not found:
        print(f"{rule}: holds")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
