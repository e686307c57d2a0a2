"""`hertzmorph.campaign` against `harness campaign`: one Shape1 replicate of 140 bodies to 0.2 %
run both ways gives the same campaign.json but the wall times and the run directories; the progress
callback is told the command's lines; bad input raises ValueError naming the keyword, before any
run. HERTZMORPH_HARNESS names the harness executable (ctest sets it)."""
import json
import os
import subprocess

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
