#!/usr/bin/env python3
"""What stepping through Python costs: the 1,000-body P3 bed stepped by the engine's own loop
(`harness bench bed --shape P3 --particles 1000 --steps S --threads 1`, its wall_seconds) and by
hertzmorph.Scene.step(S) on the same bed (rebuilt from the harness's --export-lammps data file,
the same walls, material, gravity, kernel and thread), alternating, ROUNDS rounds; prints each
round, the medians and the ratio Python / engine (the issue's bound: 1.05).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_step.py [--steps 1000] [--rounds 5]
        [--harness build/bin/harness] [--out /tmp/hertzmorph-python-step] [--cache DIR]

Run on an idle machine (a benchmark, not a test: not in CI).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "python", "tests"))
import hertzmorph as hm  # noqa: E402
from test_scene import read_data  # noqa: E402  (the data file's reader of the scene test)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--harness", default=os.path.join(here, "..", "build", "bin", "harness"))
    ap.add_argument("--out", default="/tmp/hertzmorph-python-step")
    ap.add_argument("--cache", default=None, help="the bed cache (default: the harness's, ~/.cache/hertzmorph)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    data = os.path.join(a.out, "bed.data")
    common = ["bench", "bed", "--shape", "P3", "--particles", "1000", "--threads", "1", "--json"] + \
        (["--cache", a.cache] if a.cache else [])
    report = json.loads(subprocess.run([a.harness, *common, "--steps", "1", "--export-lammps", data], check=True,
                                       capture_output=True, text=True).stdout)
    _, atoms = read_data(data)
    engine, python = [], []
    for r in range(1, a.rounds + 1):
        j = json.loads(subprocess.run([a.harness, *common, "--steps", str(a.steps)], check=True, capture_output=True,
                                      text=True).stdout)
        engine.append(j["wall_seconds"])
        s = hm.Scene(material=report["material"], kernel=j["kernel"], threads=1, gravity=(0, 0, -9.81))
        w, mu = report["box_width"], report["material"]["friction"]
        for point, normal in (((0, 0, 0), (0, 0, 1)), ((0, 0, 0), (1, 0, 0)), ((w, 0, 0), (-1, 0, 0)),
                              ((0, 0, 0), (0, 1, 0)), ((0, w, 0), (0, -1, 0))):
            s.add_wall(point, normal, friction=mu)
        for b in atoms:
            s.add_body((b["shape"][0], b["shape"][1], b["diameter"]), b["x"], b["q"], velocity=b["v"],
                       angular_momentum=b["L"])
        s.step(1, report["timestep"])  # the forces at the start and the neighbour list, as the engine's set-up
        t = time.perf_counter()
        s.step(a.steps, report["timestep"])
        python.append(time.perf_counter() - t)
        print(f"round {r}: engine {engine[-1]:.3f} s, Python {python[-1]:.3f} s ({python[-1] / engine[-1]:.3f})",
              flush=True)
    e, p = statistics.median(engine), statistics.median(python)
    print(f"medians: engine {e:.3f} s, Python {p:.3f} s for {a.steps} steps of 1,000 P3; Python / engine {p / e:.3f}")


if __name__ == "__main__":
    main()
