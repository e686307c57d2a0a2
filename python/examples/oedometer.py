#!/usr/bin/env python3
"""An oedometric (one-dimensional) compression of P3 ellipsoids, written only in Python on
hertzmorph.Scene: the e-log sigma_v curve of a loose sample pressed between rigid, frictionless
walls, its sides held (no lateral strain).

    PYTHONPATH=build/python /usr/bin/python3 python/examples/oedometer.py [--particles 300] [--seed 1]
        [--stress 400e3] [--speed 0.01] [--out oedometer]

1. Fill: the bodies on a cubic lattice of pitch 2.1 c (c the longest semi-axis: none touch), random
   orientations from --seed, in a square box (floor, four sides) about a third as wide as high.
2. Settle: gravity 10 g with local damping 0.5 until the kinetic energy is below 1e-7 J a body.
3. Compress: gravity off, local damping 0.5 (quasi-static loading: the lid's approach and the
   sample's rearrangements would ring otherwise), a lid put on the sample's top and moving down at --speed
   (m/s), a tenth of it once sigma_v passes 1 % of --stress (the stiff part slowly), until the
   vertical stress on it, sigma_v = F_lid / A, reaches --stress (Pa), recording sigma_v and the
   void ratio e = (A h - V_s) / V_s every 200 steps (h the lid's height, V_s the bodies' volume)
   from a seating stress of --seating (Pa) on.
Below about 10 kPa the curve shows the loose sample's collapses under the lid (its stress drops as
the structure gives way); above, the compression line. Table 1's material (E 10 GPa, nu 0.3,
friction 0.3, damping 0.02), dt 1e-6 s. Prints the table and
writes OUT/oedometer.json and OUT/oedometer_e_log_sigma.png (matplotlib, where it imports).
"""
import argparse
import json
import math
import os

import numpy as np

import hertzmorph as hm

D_E = 0.0063  # m, P3's equivalent diameter
DT = 1e-6     # s


def random_quaternion(rng):
    u1, u2, u3 = rng.random(3)  # Shoemake's uniform rotation
    return (math.sqrt(u1) * math.cos(2 * math.pi * u3), math.sqrt(1 - u1) * math.sin(2 * math.pi * u2),
            math.sqrt(1 - u1) * math.cos(2 * math.pi * u2), math.sqrt(u1) * math.sin(2 * math.pi * u3))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--particles", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--stress", type=float, default=400e3, help="final vertical stress, Pa")
    ap.add_argument("--speed", type=float, default=0.01, help="the lid's speed while compressing, m/s")
    ap.add_argument("--seating", type=float, default=1e3, help="the stress the curve starts from, Pa")
    ap.add_argument("--max-steps", type=int, default=2_000_000, help="a cap on each stage's steps")
    ap.add_argument("--out", default="oedometer")
    a = ap.parse_args()
    for name, value in (("particles", a.particles), ("stress", a.stress), ("speed", a.speed), ("max-steps", a.max_steps),
                        ("seating", a.seating)):
        if not value > 0:
            ap.error(f"--{name} = {value}; valid range is (0, inf)")
    rng = np.random.default_rng(a.seed)
    axes = hm.semi_axes(0.5, 0.25, D_E)
    c = float(axes[2])
    pitch = 2.1 * c
    per_side = math.ceil((a.particles / 3) ** (1 / 3))  # a loose column three times as high as wide
    width = per_side * pitch
    layers = math.ceil(a.particles / per_side ** 2)
    height = layers * pitch

    s = hm.Scene(gravity=(0, 0, -98.1), threads=0)
    s.local_damping = 0.5
    s.add_wall((0, 0, 0), (0, 0, 1))  # floor; the walls are frictionless (a lubricated ring)
    s.add_wall((0, 0, 0), (1, 0, 0))
    s.add_wall((width, 0, 0), (-1, 0, 0))
    s.add_wall((0, 0, 0), (0, 1, 0))
    s.add_wall((0, width, 0), (0, -1, 0))
    lid = s.add_wall((0, 0, height + pitch), (0, 0, -1))  # out of the way until the compression
    placed = 0
    for k in range(layers):
        for j in range(per_side):
            for i in range(per_side):
                if placed < a.particles:
                    s.add_body("P3", ((i + 0.5) * pitch, (j + 0.5) * pitch, (k + 0.5) * pitch), random_quaternion(rng))
                    placed += 1
    solid = a.particles * 4 / 3 * math.pi * float(axes[0] * axes[1] * axes[2])
    area = width * width
    print(f"oedometer: {a.particles} P3 in a {1e3 * width:.1f} mm square box, seed {a.seed}; settling ...", flush=True)

    steps = 0
    while True:
        s.step(2000, DT)
        steps += 2000
        if s.energies()["kinetic"] < 1e-7 * a.particles or steps >= a.max_steps:
            break
    top = float(np.max(s.positions[:, 2])) + c
    s.set_wall_point(lid, (0, 0, top))  # the lid on the highest point any body could reach
    print(f"  settled in {steps} steps; the top of the sample at {1e3 * top:.2f} mm", flush=True)

    s.gravity = (0, 0, 0)
    s.local_damping = 0.5
    s.set_wall_velocity(lid, (0, 0, -a.speed))
    rows, steps, slow = [], 0, False
    while steps < a.max_steps:
        s.step(200, DT)
        steps += 200
        h = float(s.wall_points[lid][2])
        sigma = float(s.wall_forces[lid][2]) / area  # the bodies push the lid up: the force on it is along +z
        if sigma >= a.seating or rows:
            rows.append({"step": steps, "lid_height": h, "vertical_stress": sigma, "void_ratio": (area * h - solid) / solid})
        if sigma >= a.stress:
            break
        if not slow and sigma > 0.01 * a.stress:
            slow = True
            s.set_wall_velocity(lid, (0, 0, -0.1 * a.speed))
    os.makedirs(a.out, exist_ok=True)
    print(f"{'sigma_v (kPa)':>14} {'e':>7}")
    for r in rows[:: max(1, len(rows) // 20)]:
        print(f"{r['vertical_stress'] / 1e3:14.2f} {r['void_ratio']:7.4f}")
    result = {"hertzmorph_version": hm.__version__, "plugin": s.plugin, "kernel": s.kernel, "particles": a.particles,
              "seed": a.seed, "box_width": width, "speed": a.speed, "timestep": DT, "rows": rows,
              "reached_stress": bool(rows and rows[-1]["vertical_stress"] >= a.stress)}
    with open(os.path.join(a.out, "oedometer.json"), "w") as f:
        json.dump(result, f, indent=1)
    if not result["reached_stress"]:
        raise SystemExit(f"oedometer: the lid did not reach {a.stress:g} Pa within {a.max_steps} steps "
                         f"(last sigma_v {rows[-1]['vertical_stress'] if rows else 0:g} Pa): raise --max-steps")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print(f"wrote {a.out}/oedometer.json (no matplotlib: no figure)")
        return
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.semilogx([r["vertical_stress"] for r in rows], [r["void_ratio"] for r in rows])
    ax.set_xlabel("vertical stress sigma_v (Pa)")
    ax.set_ylabel("void ratio e")
    ax.set_title(f"oedometer, {a.particles} P3, seed {a.seed}")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "oedometer_e_log_sigma.png"), dpi=110)
    print(f"wrote {a.out}/oedometer.json and oedometer_e_log_sigma.png")


if __name__ == "__main__":
    main()
