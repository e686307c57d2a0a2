"""hertzmorph.Scene against the engine: the harness's settled bed of 60 P3 (`harness bench bed
--export-lammps`, which also steps the exported state 50 steps in the engine and writes the result,
17 digits, to FILE.after) rebuilt in Python from the data file, its floor and four walls added,
stepped 50 steps: every position, velocity, orientation and angular momentum equal to the engine's
bit for bit, and the kinetic and strain energies too. A checkpoint (save_state) restored into a new
scene continues to the same bits; Ctrl-C during step() raises KeyboardInterrupt at a step boundary
with the scene intact (it steps on); bad input raises ValueError naming the parameter; a scene
that breaks raises hertzmorph.RunError (a RuntimeError) with the diagnosis.
HERTZMORPH_HARNESS names the harness executable (ctest sets it)."""
import gc
import json
import os
import signal
import subprocess
import threading

import numpy as np
import pytest

import hertzmorph as hm

HARNESS = os.environ.get("HERTZMORPH_HARNESS", "build/bin/harness")
STEPS = 50


def read_data(path):
    """A hertzmorph LAMMPS data file: per atom id the diameter, position, velocity and the Hertzmorph
    section (Omega, S, quaternion, angular momentum); the title line."""
    with open(path) as f:
        lines = f.read().split("\n")
    atoms, section = {}, None
    for line in lines[1:]:
        words = line.split()
        if len(words) == 1 and words[0] in ("Velocities", "Hertzmorph") or line.startswith("Atoms"):
            section = words[0]
            continue
        if not words or section is None or not words[0].isdigit():
            continue
        atom = atoms.setdefault(int(words[0]), {"v": [0.0, 0.0, 0.0]})
        values = [float(w) for w in words[1:]]
        if section == "Atoms":
            atom["diameter"], atom["x"] = values[1], values[3:6]
        elif section == "Velocities":
            atom["v"] = values[0:3]
        else:
            atom["shape"], atom["q"], atom["L"] = values[0:2], values[2:6], values[6:9]
    return lines[0], [atoms[i] for i in sorted(atoms)]


@pytest.fixture(scope="module")
def bed(tmp_path_factory):
    folder = tmp_path_factory.mktemp("bed")
    data = str(folder / "bed.data")
    p = subprocess.run([HARNESS, "bench", "bed", "--shape", "P3", "--particles", "60", "--box", "0.03", "--seed", "2",
                        "--steps", str(STEPS), "--threads", "1", "--json", "--cache", str(folder / "cache"),
                        "--export-lammps", data], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-2000:]
    return json.loads(p.stdout), data


def scene_of(bed):
    """The bed as `bench bed` steps its export: the material, the floor and four side walls with its
    friction, gravity 9.81 m/s^2, energy tracking, the fast kernel, one thread."""
    report, data = bed
    _, atoms = read_data(data)
    s = hm.Scene(material=report["material"], convention="paper", kernel="fast", threads=1, gravity=(0, 0, -9.81),
                 energy_tracking=True)
    w, mu = report["box_width"], report["material"]["friction"]
    for point, normal in (((0, 0, 0), (0, 0, 1)), ((0, 0, 0), (1, 0, 0)), ((w, 0, 0), (-1, 0, 0)),
                          ((0, 0, 0), (0, 1, 0)), ((0, w, 0), (0, -1, 0))):
        s.add_wall(point, normal, friction=mu)
    for a in atoms:
        s.add_body((a["shape"][0], a["shape"][1], a["diameter"]), a["x"], a["q"], velocity=a["v"], angular_momentum=a["L"])
    return s


def test_a_bed_stepped_from_python_is_the_engines_bit_for_bit(bed):
    report, data = bed
    s = scene_of(bed)
    s.step(STEPS, report["timestep"])
    title, after = read_data(data + ".after")
    assert np.array_equal(s.positions, np.array([a["x"] for a in after]))
    assert np.array_equal(s.velocities, np.array([a["v"] for a in after]))
    assert np.array_equal(s.orientations, np.array([a["q"] for a in after]))
    assert np.array_equal(s.angular_momenta, np.array([a["L"] for a in after]))
    words = title.split()
    e = s.energies()
    assert e["kinetic"] == float(words[words.index("kinetic_energy") + 1])
    assert e["strain"] == float(words[words.index("strain_energy") + 1])
    c = s.contacts()
    assert int(np.sum(c["wall"] < 0)) == int(words[words.index("body_contacts") + 1])
    assert int(np.sum(c["wall"] >= 0)) == int(words[words.index("wall_contacts") + 1])
    assert s.steps == STEPS and s.kernel == "fast"


def test_save_and_restore_continue_bit_for_bit(bed):
    report, _ = bed
    whole = scene_of(bed)
    whole.step(STEPS, report["timestep"])
    first = scene_of(bed)
    first.step(20, report["timestep"])
    state = first.save_state()
    second = hm.Scene(material=report["material"], kernel="fast", threads=1, gravity=(0, 0, -9.81), energy_tracking=True)
    second.restore_state(state)
    second.step(STEPS - 20, report["timestep"])
    for name in ("positions", "velocities", "orientations", "angular_momenta"):
        assert np.array_equal(getattr(second, name), getattr(whole, name)), name
    assert second.steps == STEPS


def test_views_read_the_engines_arrays_without_a_copy_and_guard_their_memory(bed):
    report, _ = bed
    s = scene_of(bed)
    x = s.view("positions")
    f = s.view("forces")
    before = x.copy()
    assert x.shape == (len(s), 3) and not x.flags.writeable and not x.flags.owndata
    with pytest.raises(ValueError):
        x[0, 0] = 1.0
    s.step(5, report["timestep"])
    # the same array, read again without being asked for: the scene's state after the 5 steps
    assert np.array_equal(x, s.positions) and not np.array_equal(x, before)
    assert np.array_equal(f, s.forces)
    assert np.array_equal(s.view("velocities"), s.velocities)
    assert np.array_equal(s.view("angular_momenta"), s.angular_momenta)
    assert np.array_equal(s.view("torques"), s.torques)
    column = x[:, 2]  # a slice keeps the guard alive through its base
    del x
    with pytest.raises(ValueError, match="array view"):
        s.add_body("P3", (0.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="array view"):
        s.restore_state(s.save_state())
    height = float(column[0])
    del column, f
    gc.collect()
    s.add_body("P3", (0.0, 0.0, 1.0))  # no view left: the arrays may move
    assert s.positions[0, 2] == height and len(s) == s.view("positions").shape[0]
    with pytest.raises(ValueError, match="valid names are positions"):
        s.view("orientations")
    del s
    # a view keeps its scene: deleting the scene leaves it readable
    t = scene_of(bed)
    v = t.view("positions")
    del t
    gc.collect()
    assert np.all(np.isfinite(v))


def test_ctrl_c_stops_at_a_step_boundary_with_the_scene_intact(bed):
    report, _ = bed
    s = scene_of(bed)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        s.step(10 ** 8, report["timestep"])
    timer.cancel()
    taken = s.steps
    assert 0 < taken < 10 ** 8
    assert np.all(np.isfinite(s.positions))
    s.step(10, report["timestep"])  # it steps on from where it stopped
    assert s.steps == taken + 10


@pytest.mark.parametrize("call, message", [
    (lambda s: s.add_body((0.0, 0.25, 0.0063), (0, 0, 0)), "shape aspect ratio = 0"),
    (lambda s: s.add_body("P3", (0, 0)), "position needs three numbers"),
    (lambda s: s.add_body("P3", (0, 0, 0), (0, 0, 0, 0)), "orientation has norm 0"),
    (lambda s: s.add_wall((0, 0, 0), (0, 0, 0)), r"normal = \(0, 0, 0\)"),
    (lambda s: s.add_wall((0, 0, 0), (0, 0, 1), friction=-1), "friction = -1"),
    (lambda s: s.step(10, -1e-6), "dt = -1e-06"),
    (lambda s: s.set_velocity(5, (0, 0, 0)), r"body = 5 is out of range; valid range is \[0, 0\)"),
    (lambda s: s.add_body("P9", (0, 0, 0)), "P9"),
])
def test_bad_input_is_a_value_error(call, message):
    with pytest.raises(ValueError, match=message):
        call(hm.Scene())


def test_a_scene_that_breaks_is_a_run_error():
    s = hm.Scene()
    s.add_body("P1", (0, 0, 0))
    s.add_body("P1", (0.004, 0, 0))  # 2.3 mm inside each other: past the overlap limit at once
    with pytest.raises(hm.RunError, match="overlap"):
        s.step(1, 1e-7)
    assert issubclass(hm.RunError, RuntimeError)


def test_a_clump_rests_on_the_floor_through_its_end_pebble():
    # P3 upright (c = 5 mm along z) as a clump of 8 pebbles, its tip 10 um above a floor: it touches
    # it through its lowest pebble, whose contact point is on the long axis.
    s = hm.Scene(gravity=(0, 0, -9.81))
    s.add_wall((0, 0, 0), (0, 0, 1), friction=0.3)
    s.add_body("P3", (0, 0, 0.00501), pebbles=8)
    seen = []
    for _ in range(40):
        s.step(500, 1e-6)
        c = s.contacts()
        seen += [(int(w), float(p[0]), float(p[1]), float(p[2])) for w, p in zip(c["wall"], c["point"])]
    assert seen, "no contact with the floor in 20 ms"
    assert all(w == 0 and abs(x) < 1e-9 and abs(y) < 1e-9 and abs(z) < 1e-5 for w, x, y, z in seen)
    with pytest.raises(ValueError, match=r"pebbles = 0 is out of range"):
        s.add_body("P3", (0.1, 0, 0), pebbles=0)


def test_a_periodic_cell_finds_contacts_through_its_faces_and_deforms():
    # Two P1 (D_e 6.3 mm) 3.1 mm inside each face of a 25.2 mm cell: they touch through the x faces,
    # 0.1 mm inside each other, the branch from body 0 to body 1's image 6.2 mm along -x.
    s = hm.Scene()
    length = 0.0252
    s.set_periodic_cell((length, 0.03, 0.03))
    s.add_body("P1", (0.0031, 0.015, 0.015))
    s.add_body("P1", (length - 0.0031, 0.015, 0.015))
    s.step(1, 1e-9)
    c = s.contacts()
    assert list(c["a"]) == [0] and list(c["b"]) == [1]
    assert np.allclose(c["normal"][0], (-1, 0, 0), atol=1e-12)
    assert abs(c["overlap"][0] - 1e-4) < 1e-9
    # Love-Weber: sigma_xx = branch_x force_x / V = 6.2 mm x F_n / (L_x L_y L_z), compressive.
    expected = 0.0062 * c["normal_force"][0] / (length * 0.03 * 0.03)
    assert abs(s.stress()[0, 0] - expected) < 1e-6 * expected
    s.set_cell_strain_rate((-1.0, 0.0, 0.0))
    s.step(10, 1e-6)
    assert s.cell_lengths[0] == pytest.approx(length * (1 - 1e-6) ** 10, rel=1e-15)
    with pytest.raises(ValueError, match="periodic cell length L_x = 0.01 m is shorter"):
        t = hm.Scene()
        t.set_periodic_cell((0.01, 0.03, 0.03))
        t.add_body("P1", (0.005, 0.015, 0.015))
        t.step(1, 1e-7)


def test_a_servo_lid_holds_its_stress():
    # 27 P1 (6.3 mm) on a 7 mm lattice in a 21 mm square box without gravity, a lid above them
    # servoed to 50 kPa over the box's area: it comes down, and once the bodies have settled under
    # it the stress it reads stays within 2 % of the target.
    s = hm.Scene()
    s.local_damping = 0.3
    width, pitch = 0.021, 0.007
    for point, normal in (((0, 0, 0), (0, 0, 1)), ((0, 0, 0), (1, 0, 0)), ((width, 0, 0), (-1, 0, 0)),
                          ((0, 0, 0), (0, 1, 0)), ((0, width, 0), (0, -1, 0))):
        s.add_wall(point, normal)
    lid = s.add_wall((0, 0, 3 * pitch + 0.0005), (0, 0, -1))
    for k in range(3):
        for j in range(3):
            for i in range(3):
                s.add_body("P1", ((i + 0.5) * pitch, (j + 0.5) * pitch, (k + 0.5) * pitch))
    s.set_wall_servo(lid, 50e3, width * width, max_speed=0.5)
    stresses = []
    for _ in range(60):
        s.step(1000, 1e-6)
        stresses.append(s.wall_stress(lid))
    assert s.wall_points[lid][2] < 3 * pitch  # it came down onto the bodies
    assert all(abs(x / 50e3 - 1.0) < 0.02 for x in stresses[-10:]), stresses[-10:]
    with pytest.raises(ValueError, match="gain = 1 is out of range"):
        s.set_wall_servo(lid, 50e3, width * width, gain=1.0)
