#!/usr/bin/env python3
"""Reliability class 7: the ranges `--help` shows are the ranges enforced.

For every subcommand, every numeric option whose help line ends in "valid range [a, b]" (or with
open ends) is run with a value just outside each finite end, which must exit 2 with a message
naming the option, and with the end itself (closed) or the nearest double inside it (open), which
must not be refused for that option (the run is made to fail later, on a missing shape library or
an unknown bench section, so nothing is computed). Usage: help_ranges.py HARNESS
"""
import math
import os
import re
import subprocess
import sys
import tempfile

harness = sys.argv[1]
# The --out directories of this run only (never shared with another run of the test); no run
# reaches its output, but the directory may be checked or created before the failure.
scratch = tempfile.mkdtemp(prefix="hertzmorph-help-ranges-")
# subcommand -> arguments that make it fail after the options are checked, without naming them
COMMANDS = {
    ("twoparticle",): ["--shapes", "/nonexistent/shapes.json"],
    ("validate",): ["--shapes", "/nonexistent/shapes.json", "--out", os.path.join(scratch, "validate")],
    ("collide",): ["--shapes", "/nonexistent/shapes.json"],
    ("triaxial",): ["--shapes", "/nonexistent/shapes.json", "--out", os.path.join(scratch, "triaxial")],
    ("campaign",): ["--shapes", "/nonexistent/shapes.json", "--out", os.path.join(scratch, "campaign")],
    ("bench", "bed"): ["--shapes", "/nonexistent/shapes.json"],
    ("bench", "suite"): ["--sections", "no-such-section", "--out", os.path.join(scratch, "suite")],
}
LINE = re.compile(r"^\s+(--[\w-]+) (FLOAT|INT|UINT)\b")
RANGE = re.compile(r"valid range ([\[(])(\S+), (\S+?)([\])])")


def run(args):
    # No time limit here: each call is refused or fails at once; ctest's TIMEOUT bounds a hang.
    p = subprocess.run([harness, *args], capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def options(command):
    code, text = run([*command, "--help"])
    assert code == 0, text
    found, current = [], None
    for line in text.splitlines():  # CLI11 wraps long help onto the next line
        m = LINE.match(line)
        if m:
            current = (m.group(1), m.group(2))
        r = RANGE.search(line)
        if r and current:
            found.append((*current, r.group(1) == "[", float(r.group(2)), float(r.group(3)), r.group(4) == "]"))
            current = None
    return found


def fmt(value, integer):
    return str(int(value)) if integer else repr(value)


failures, checked = [], 0
for command, tail in COMMANDS.items():
    opts = options(command)
    if not opts:
        failures.append(f"{' '.join(command)}: no option with a range in --help")
    for flag, kind, low_closed, low, high, high_closed in opts:
        integer = kind != "FLOAT"
        cases = []  # (value, refused?)
        for end, closed, direction in ((low, low_closed, -1), (high, high_closed, +1)):
            if math.isinf(end):
                continue
            if integer:
                outside = end + direction if closed else end
                inside = end if closed else end - direction
            else:
                outside = math.nextafter(end, direction * math.inf) if closed else end
                inside = end if closed else math.nextafter(end, -direction * math.inf)
            if not (kind == "UINT" and outside < 0):  # negative unsigned: tested on its own
                cases.append((outside, True))
            cases.append((inside, False))
        for value, refused in cases:
            code, text = run([*command, flag, fmt(value, integer), *tail])
            checked += 1
            named = re.search(re.escape(flag) + r"(:| =) ", text) is not None  # a refusal of this option
            if refused and not (code == 2 and named):
                failures.append(f"{' '.join(command)} {flag} {fmt(value, integer)}: expected exit 2 naming {flag}, got "
                                f"{code}: {text.strip()[:200]}")
            if not refused and (code == 0 or named):
                failures.append(f"{' '.join(command)} {flag} {fmt(value, integer)} (inside the range its help shows) was "
                                f"refused or ran: exit {code}: {text.strip()[:200]}")
subprocess.run(["rm", "-rf", scratch], check=False)
print(f"help_ranges: {checked} values checked against the ranges in --help")
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
