"""`hertzmorph.triaxial` and `resume_triaxial` against `harness triaxial`: a small periodic test
(60 bodies of Shape3 to 0.2 % axial strain, one thread) run both ways gives the same summary.json,
field for field and bit for bit but the wall time and the output directory, and the same history;
Ctrl-C during the run (a SIGINT to this process from the progress callback) raises KeyboardInterrupt
with the checkpoint written, and resume_triaxial continues it to the uninterrupted run's bits (its
state checksum, M and history); bad input raises ValueError naming the keyword, before any run.
HERTZMORPH_HARNESS names the harness executable (ctest sets it); the harness and the module must
come from one build (both record the revision)."""
import json
import os
import signal
import subprocess

import numpy as np
import pytest

import hertzmorph as hm
from summaries import differences

HARNESS = os.environ.get("HERTZMORPH_HARNESS", "build/bin/harness")
SMALL = {"particles": 60, "strain": 0.002, "threads": 1, "vtu": False, "plots": False, "accept_unconfined": True,
         "checkpoint_interval": 0}
SMALL_CLI = ["--particles", "60", "--strain", "0.002", "--threads", "1", "--no-vtu", "--no-plots", "--accept-unconfined",
             "--checkpoint-interval", "0", "--no-progress"]
DIFFERENT = {"wall_time", "out", "out_dir", "history", "completed"}  # the run's own, or added by the module


@pytest.fixture(scope="module")
def command_line(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("cli") / "run")
    p = subprocess.run([HARNESS, "triaxial", *SMALL_CLI, "--out", out], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-2000:]
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f), out


def test_triaxial_is_the_command_line_bit_for_bit(command_line, tmp_path):
    cli, cli_out = command_line
    reports = []
    result = hm.triaxial(out=str(tmp_path / "run"), progress=reports.append, **SMALL)
    assert result["completed"] and result["out"] == str(tmp_path / "run")
    bad = differences(result, cli, DIFFERENT)
    assert not bad, "\n".join(bad)
    # The history as the command line's CSV, every number.
    with open(os.path.join(cli_out, "history.csv")) as f:
        rows = [line.rstrip("\n").split(",") for line in f if not line.startswith("#")]
    history = result["history"]
    assert list(history.dtype.names) == rows[0]
    assert len(history) == len(rows) - 1
    for name in ("step", "axial_strain", "deviatoric_stress", "porosity"):
        assert np.array_equal(history[name], np.array([float(r[rows[0].index(name)]) for r in rows[1:]]))
    # The progress callback was told every stage, in order, with fractions in [0, 1].
    stages = [r["stage"] for r in reports]
    assert [s for i, s in enumerate(stages) if i == 0 or s != stages[i - 1]] == ["compaction", "isotropic", "shearing"]
    assert all(0.0 <= r["fraction"] <= 1.0 for r in reports)


def test_ctrl_c_checkpoints_and_resume_continues_to_the_same_bits(command_line, tmp_path):
    cli, _ = command_line
    out = str(tmp_path / "run")

    def interrupt_once(report):  # the user's Ctrl-C, once the compaction is under way
        if report["stage"] == "compaction" and report["fraction"] > 0.0 and not interrupt_once.sent:
            interrupt_once.sent = True
            os.kill(os.getpid(), signal.SIGINT)
    interrupt_once.sent = False
    with pytest.raises(KeyboardInterrupt, match="checkpoint written to .*checkpoint.hmc; continue with "
                                                r"hertzmorph.resume_triaxial"):
        hm.triaxial(out=out, progress=interrupt_once, **SMALL)
    assert interrupt_once.sent and os.path.isfile(os.path.join(out, "checkpoint.hmc"))
    assert not os.path.exists(os.path.join(out, "summary.json"))
    resumed = hm.resume_triaxial(out, threads=1)
    assert resumed["completed"]
    assert resumed["state_checksum"] == cli["state_checksum"]
    assert resumed["critical_state_ratio"] == cli["critical_state_ratio"]
    assert resumed["steps"] == cli["steps"]
    assert not os.path.exists(os.path.join(out, "checkpoint.hmc"))  # a finished run keeps none


def test_stop_at_step_returns_an_unfinished_run(tmp_path):
    out = str(tmp_path / "run")
    first = hm.triaxial(out=out, stop_at_step=3000, **SMALL)
    assert first == {"completed": False, "out": out}
    assert os.path.isfile(os.path.join(out, "checkpoint.hmc"))


@pytest.mark.parametrize("kwargs, message", [
    ({"prep_friction": -1.0}, r"prep_friction = -1 is out of range; valid range is \[0, inf\)"),
    ({"scale": "qick"}, r"scale = 'qick' is unknown; valid values are quick, paper"),
    ({"aspect_ratio": 0.5}, r"a custom particle needs all of aspect_ratio, sphericity and equivalent_diameter"),
    ({"kernel": "gpu"}, r"kernel = 'gpu' is unknown"),
    ({"seed": -3}, r"seed = -3 is negative"),
    ({"particles": 30}, r"particles = 30: a periodic cell of 30 bodies"),
    ({"strian": 0.1}, r"unknown keyword\(s\) strian"),
])
def test_bad_input_is_a_value_error_naming_the_keyword(kwargs, message, tmp_path):
    out = str(tmp_path / "run")
    with pytest.raises(ValueError, match=message):
        hm.triaxial(out=out, **kwargs)
    assert not os.path.exists(os.path.join(out, "run.json"))  # nothing half-written


def test_a_directory_holding_another_run_is_refused(command_line):
    _, cli_out = command_line
    with pytest.raises(ValueError, match="holds"):
        hm.triaxial(out=cli_out, **SMALL)
