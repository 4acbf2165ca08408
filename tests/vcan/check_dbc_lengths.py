#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Every kind of frame in a `candump -L` log against the DBC, read with canmatrix (a standard DBC
reader, independent of the firmware's own message table): its id is a message of the DBC, and its
frame format (CAN FD or classical) and payload length are the DBC's for that id.

Usage: check_dbc_lengths.py DBC CANDUMP_LOG
Exit: 0 every frame agrees with the DBC, 1 some frame does not, 2 bad input.
"""
import logging
import sys

# canmatrix names at import time each file format whose optional dependency is missing: not ours.
logging.basicConfig(level=logging.ERROR)
import canmatrix.formats  # noqa: E402


def parse_frame(line):
    """(id, is_fd, payload bytes) of "(ts) vcan0 20A##1<hex>" (FD: a flags nibble first) or "... 701#05"."""
    fields = line.split()
    if len(fields) < 3 or not fields[0].startswith("(") or "#" not in fields[2]:
        return None
    ident, _, rest = fields[2].partition("#")
    is_fd = rest.startswith("#")
    data = rest[2:] if is_fd else rest
    return int(ident, 16), is_fd, len(data) // 2


def disagreements(messages, kinds):
    for ident, is_fd, length in sorted(kinds):
        message = messages.get(ident)
        if message is None:
            yield f"id 0x{ident:03X} ({length} bytes) is not a message of the DBC"
            continue
        if bool(message.is_fd) != is_fd:
            wire, dbc = ("CAN FD", "classical") if is_fd else ("classical", "CAN FD")
            yield f"{message.name} (0x{ident:03X}) is sent as {wire}, the DBC says {dbc}"
        if message.size != length:
            yield f"{message.name} (0x{ident:03X}) has {length} bytes on the wire, the DBC says {message.size}"


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        matrix = canmatrix.formats.loadp_flat(argv[1])
        with open(argv[2], encoding="ascii") as log:
            kinds = {kind for kind in map(parse_frame, log) if kind is not None}
    except (OSError, ValueError) as error:
        print(f"check_dbc_lengths: {error}", file=sys.stderr)
        return 2
    messages = {frame.arbitration_id.id: frame for frame in matrix.frames}
    problems = list(disagreements(messages, kinds))
    for problem in problems:
        print(f"  {problem}")
    if not kinds:
        print("  the log has no frames")
        return 1
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
