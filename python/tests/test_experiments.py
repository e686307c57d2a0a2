"""The experiments as calls: `hertzmorph.twoparticle` against `harness twoparticle --json`, field
for field and bit for bit (the same configuration, the same plugin, the same summary), its history
against the CSV the command line writes, and the refusals as ValueError naming the parameter.
HERTZMORPH_HARNESS names the harness executable (ctest sets it). The harness and the module must come
from one build of one source tree: both record its revision, which the comparison includes (build
every target, not one of them, after a change)."""
import csv
import json
import os
import subprocess
import tempfile

import numpy as np
import pytest

import hertzmorph as hm

HARNESS = os.environ.get("HERTZMORPH_HARNESS", "build/bin/harness")


def harness_json(*args, out=None, command="twoparticle"):
    cmd = [HARNESS, command, "--json", *args] + (["--out", out] if out else [])
    p = subprocess.run(cmd, capture_output=True, text=True)
    assert p.returncode == 0, f"{' '.join(cmd)} exited {p.returncode}:\n{p.stderr[-2000:]}"
    return json.loads(p.stdout)


@pytest.mark.parametrize("kwargs, args", [
    ({}, []),
    ({"shape": "P5", "convention": "hertz"}, ["--shape", "P5", "--convention", "hertz"]),
    ({"rotate_upper": ["y:40", "x:10"], "kernel": "pfc"}, ["--rotate-upper", "y:40", "--rotate-upper", "x:10", "--kernel", "pfc"]),
])
def test_twoparticle_is_the_command_line_bit_for_bit(kwargs, args):
    from_python = hm.twoparticle(**kwargs)
    history = from_python.pop("history")
    from_cli = harness_json(*args)
    # The run's own identity: the plugin's name, version and hash are the same file's (the path too).
    def differences(a, b, path=""):
        if isinstance(a, dict) and isinstance(b, dict):
            return [d for k in sorted(set(a) | set(b)) for d in differences(a.get(k), b.get(k), f"{path}.{k}")]
        return [] if a == b else [f"{path}: python {a!r}, command line {b!r}"]
    assert from_python == from_cli, differences(from_python, from_cli)
    assert len(history) > 100 and history["stage"][0] == 0 and history["stage"][-1] == 1  # approach, then shear


def test_history_is_the_csv_of_the_command_line():
    with tempfile.TemporaryDirectory() as out:
        harness_json(out=out)
        lines = [l for l in open(os.path.join(out, "twoparticle_P3_paper_history.csv")) if not l.startswith("#")]
    rows = list(csv.DictReader(lines))
    history = hm.twoparticle()["history"]
    assert len(history) == len(rows)
    # The CSV's columns are the array's, its numbers the same to the 10 to 13 digits it prints.
    for name in ("time", "hertz_force", "shear_force_s", "effective_radius"):
        column = [k for k in rows[0] if k.startswith(name)][0]
        assert np.allclose(history[name], np.array([float(r[column]) for r in rows]), rtol=1e-9, atol=1e-300), name


@pytest.mark.parametrize("kwargs, name", [
    ({"shape": "P9"}, "P9"),
    ({"aspect_ratio": 0.5}, "aspect_ratio"),
    ({"convention": "bogus"}, "convention"),
    ({"rotate_upper": ["w:10"]}, "rotate_upper"),
    ({"rotate_upper": ["y:1e308"]}, "rotate_upper angle"),
    ({"rotate_upper": ["y: 40"]}, "holds whitespace"),   # the command line's parser: no whitespace
    ({"rotate_upper": ["y:0x10"]}, "not a decimal number"),
    ({"timestep": 1e-16}, "timestep"),
])
def test_bad_input_is_a_value_error(kwargs, name):
    with pytest.raises(ValueError, match=name):
        hm.twoparticle(**kwargs)


def test_a_missing_plugin_is_named():
    with pytest.raises(RuntimeError, match="no_such_plugin.so"):
        hm.twoparticle(model="/nonexistent/no_such_plugin.so")


def differences(a, b, path=""):
    if isinstance(a, dict) and isinstance(b, dict):
        return [d for k in sorted(set(a) | set(b)) for d in differences(a.get(k), b.get(k), f"{path}.{k}")]
    return [] if a == b else [f"{path}: python {a!r}, command line {b!r}"]


@pytest.mark.parametrize("kwargs, args", [
    ({}, []),
    ({"a": "P3", "b": "wall", "angle": 30.0, "rotate_a": ["y:40"]}, ["--a", "P3", "--b", "wall", "--angle", "30", "--rotate-a", "y:40"]),
    ({"a": (0.5, 0.25, 0.0063), "b": "P2", "spin_a": (0, 0, 50)}, ["--a", "0.5,0.25,0.0063", "--b", "P2", "--spin-a", "0,0,50"]),
    ({"a": "P3", "angle": 40.0, "kernel": "batch"}, ["--a", "P3", "--angle", "40", "--kernel", "batch"]),
])
def test_collide_is_the_command_line_bit_for_bit(kwargs, args):
    from_python = hm.collide(**kwargs)
    from_cli = harness_json(*args, command="collide")
    assert from_python == from_cli, differences(from_python, from_cli)


def test_validate_is_the_command_line_bit_for_bit():
    from_python = hm.validate()
    with tempfile.TemporaryDirectory() as out:
        p = subprocess.run([HARNESS, "validate", "--json", "--no-plots", "--out", out], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-2000:]
    from_cli = json.loads(p.stdout)
    for report in (from_python, from_cli):  # the wall time of the run is its own
        report.pop("wall_time", None)
    assert from_python == from_cli, differences(from_python, from_cli)
    assert from_python["passed"] is True


def test_collide_refusals():
    with pytest.raises(ValueError, match="a aspect ratio"):
        hm.collide(a=(0.0, 0.25, 0.0063))
    with pytest.raises(ValueError, match="rotate_b and spin_b do not apply"):
        hm.collide(b="wall", rotate_b=["x:10"])
    with pytest.raises(ValueError, match="speed"):
        hm.collide(speed=-1.0)
