#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Include direction: every project header a source file includes belongs to its own layer or one below it
(docs/design.md, "Layers and include direction"):

    firmware   its own headers; firmware/include/ntoa/app/ also the HAL's interfaces (hal/include)
    hal        firmware, hal
    apps       firmware, hal, apps              (the Linux controller depends on no simulator code)
    host_sim   firmware, hal, apps, host_sim

tests/ and bench/ may include anything. A header's layer is the folder that holds it, found by searching
each layer's include folders for the quoted path.

Usage: include_direction.py ROOT     exit 1 listing every include that points the wrong way
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
ORDER = ["firmware", "hal", "apps", "host_sim"]
SOURCES = (".hpp", ".cpp", ".h")


def include_roots(root):
    """(layer, folder) pairs a quoted include is looked up in: every include/ folder, plus host_sim's rooms."""
    roots = []
    for layer in ORDER:
        for dirpath, dirnames, _ in os.walk(os.path.join(root, layer)):
            if os.path.basename(dirpath) == "include":
                roots.append((layer, dirpath))
                dirnames[:] = []
    roots.append(("host_sim", os.path.join(root, "host_sim")))
    return roots


def owner(path, including_file, roots):
    if os.path.exists(os.path.join(os.path.dirname(including_file), path)):
        return None  # beside the including file: its own layer
    for layer, folder in roots:
        if os.path.exists(os.path.join(folder, path)):
            return layer
    return None  # not a project header


def allowed(layer, rel_file, target):
    if target == layer:
        return True
    if layer == "firmware":
        return target == "hal" and rel_file.startswith("firmware/include/ntoa/app/")
    return ORDER.index(target) < ORDER.index(layer)


def main():
    root = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else "."
    roots = include_roots(root)
    wrong = []
    for layer in ORDER:
        for dirpath, _, files in os.walk(os.path.join(root, layer)):
            for name in files:
                if not name.endswith(SOURCES):
                    continue
                path = os.path.join(dirpath, name)
                rel = os.path.relpath(path, root)
                with open(path, encoding="utf-8") as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        target = m and owner(m.group(1), path, roots)
                        if target and not allowed(layer, rel, target):
                            wrong.append(f"{rel}:{number}: {layer} includes \"{m.group(1)}\" of {target}")
    for w in wrong:
        print(w)
    if wrong:
        print(f"include direction: {len(wrong)} include(s) point the wrong way")
        return 1
    print("include direction: every include of firmware, hal, apps and host_sim points down")
    return 0


if __name__ == "__main__":
    sys.exit(main())
