"""`hertzmorph.campaign` against `harness campaign`: one Shape1 replicate of 140 bodies to 0.2 %
run both ways gives the same campaign.json but the wall times and the run directories; the progress
callback is told the command's lines; bad input raises ValueError naming the keyword, before any
run. HERTZMORPH_HARNESS names the harness executable (ctest sets it)."""
import json
import os
import signal
import subprocess
import threading
import time

import pytest

import hertzmorph as hm
from summaries import differences

HARNESS = os.environ.get("HERTZMORPH_HARNESS", "build/bin/harness")
SMALL = {"samples": ["Shape1"], "replicates": 1, "particles": 140, "strain": 0.002, "jobs": 1, "threads": 1,
         "plots": False, "accept_unconfined": True}
SMALL_CLI = ["--samples", "Shape1", "--replicates", "1", "--particles", "140", "--strain", "0.002", "--jobs", "1",
             "--threads", "1", "--no-plots", "--accept-unconfined"]
DIFFERENT = {"wall_time", "directory", "out"}


def test_campaign_is_the_command_line(tmp_path):
    cli_out = str(tmp_path / "cli")
    p = subprocess.run([HARNESS, "campaign", *SMALL_CLI, "--out", cli_out], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-2000:]
    with open(os.path.join(cli_out, "campaign.json")) as f:
        cli = json.load(f)
    lines = []
    report = hm.campaign(out=str(tmp_path / "py"), harness=HARNESS, progress=lines.append, **SMALL)
    assert report["out"] == str(tmp_path / "py") and report["completed"] == report["runs"] == 1
    bad = differences(report, cli, DIFFERENT)
    assert not bad, "\n".join(bad)
    assert "campaign: [1/1] Shape1 replicate 1 done" in lines


@pytest.mark.parametrize("kwargs, message", [
    ({"replicates": 0}, r"replicates: '0' is out of range; valid range is \[1, 100\]"),
    ({"samples": ["Shape9"]}, r"Shape9"),
    ({"replictes": 2}, r"unknown keyword\(s\) replictes"),
])
def test_bad_input_is_a_value_error_naming_the_keyword(kwargs, message, tmp_path):
    out = str(tmp_path / "run")
    with pytest.raises(ValueError, match=message):
        hm.campaign(out=out, harness=HARNESS, **kwargs)
    assert not os.path.exists(os.path.join(out, "campaign.json"))


def test_ctrl_c_checkpoints_the_run_and_the_same_call_continues_it(tmp_path):
    """A SIGINT while the run shears raises KeyboardInterrupt, the run's checkpoint written; the same
    call again continues it, and the report is that of a campaign never interrupted."""
    longer = dict(SMALL, strain=0.08)
    whole = hm.campaign(out=str(tmp_path / "whole"), harness=HARNESS, **longer)  # the command line's (above)

    out = str(tmp_path / "py")
    run_dir = os.path.join(out, "Shape1", "rep1")

    def interrupt_once_shearing():
        deadline = time.monotonic() + 60
        while not os.path.isdir(run_dir) and time.monotonic() < deadline:
            time.sleep(0.01)
        time.sleep(1.0)  # into the run (4-5 s in all here, its preparation about 1.5 s)
        os.kill(os.getpid(), signal.SIGINT)
    t = threading.Thread(target=interrupt_once_shearing)
    t.start()
    with pytest.raises(KeyboardInterrupt, match="call campaign\\(\\) again"):
        hm.campaign(out=out, harness=HARNESS, **longer)
    t.join()
    assert os.path.exists(os.path.join(run_dir, "checkpoint.hmc"))
    if os.path.exists(os.path.join(out, "campaign.json")):
        with open(os.path.join(out, "campaign.json")) as f:
            assert json.load(f)["completed"] == 0
    report = hm.campaign(out=out, harness=HARNESS, **longer)
    assert report["completed"] == 1
    bad = differences(report, whole, DIFFERENT)
    assert not bad, "\n".join(bad)
