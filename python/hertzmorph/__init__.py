"""hertzmorph from Python: the article's contact law as functions of numpy arrays (docs/python.md).

    import hertzmorph as hm
    a, b, c = hm.semi_axes(0.5, 0.25, 0.0063)          # Eq 5, m
    F = hm.hertz_force(hm.effective_modulus(1e10, 0.3, 1e10, 0.3), 1.25e-3, 5e-6)   # Eq 15, N

Every function takes scalars or numpy arrays (broadcast together) in SI units and refuses a value
outside its range with ValueError naming the parameter, the value and the range, as the command
line does.
"""
import json
import os
import re
import signal
import subprocess
import sys
import threading

import numpy as np

from ._hertzmorph import (  # noqa: F401
    __version__,
    _twoparticle,
    _collide,
    _validate,
    _triaxial,
    _resume_triaxial,
    _Scene,
    RunError,
    _semi_axis,
    _shape_parameter,
    volume,
    mass,
    wadell_sphericity,
    effective_radius,
    effective_modulus,
    hertz_force,
    normal_stiffness,
    effective_mass,
    normal_dashpot_force,
    shear_stiffness,
    shear_force,
    shear_dashpot_force,
    twoparticle_theory,
)


def semi_axes(aspect_ratio, sphericity, equivalent_diameter):
    """Eq 5: the semi-axes (a, b, c), m, a <= b <= c, of the ellipsoid of aspect ratio Omega = a/c,
    sphericity index S = ab/c^2 and equivalent diameter D_e (the sphere of the same volume)."""
    return tuple(_semi_axis(aspect_ratio, sphericity, equivalent_diameter, k) for k in range(3))


def shape_parameters(a, b, c):
    """Eqs 2-4 backwards: (Omega, S, D_e) of the semi-axes a <= b <= c (m)."""
    return tuple(_shape_parameter(a, b, c, k) for k in range(3))


def default_model():
    """The plugin the experiments load when model= is not given, as the harness finds it:
    $HERTZMORPH_MODEL, else lib/contactmodelmechanical3dhertzmorph.so of the build (or install)
    tree this module is in (build/python/hertzmorph -> build/lib)."""
    env = os.environ.get("HERTZMORPH_MODEL")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.normpath(os.path.join(here, "..", "..", "lib", "contactmodelmechanical3dhertzmorph.so"))


def twoparticle(shape="P3", *, aspect_ratio=None, sphericity=None, equivalent_diameter=None, convention="paper",
                kernel=None, timestep=None, overlap=None, geometry="exact", spheres=None, curvature="ellipsoid",
                rotate_lower=(), rotate_upper=(), model=None, shapes=None, material=None, progress=False):
    """The article's two-particle validation (Section 3.1), as `harness twoparticle`: the same options
    (None: the command line's default, from the one configuration they share) and the same summary,
    field for field and bit for bit, as a dict (`harness twoparticle --json`), with the run's plugin
    (path, name, version, hash) under ["run"]["plugin"] and its history as a numpy structured array
    under "history" (one row a step: time s, stage, upper_x/upper_z m, gap m, effective_radius m,
    forces N, stiffnesses N/m). rotate_lower / rotate_upper: turns "AXIS:DEG" about the global axes,
    in order. Bad input: ValueError naming the parameter; a plugin that cannot be loaded or a run that
    broke: RuntimeError with the diagnosis."""
    summary, columns = _twoparticle(model or default_model(), shapes or "", material or "", shape, aspect_ratio,
                                    sphericity, equivalent_diameter, convention, kernel or "", timestep, overlap, geometry,
                                    spheres, curvature, list(rotate_lower), list(rotate_upper), progress)
    names = list(columns)
    history = np.empty(len(columns["time"]), dtype=[(n, np.int32 if n == "stage" else np.float64) for n in names])
    for n in names:
        history[n] = columns[n]
    summary["history"] = history
    return summary


def collide(a="P1", b="P1", *, speed=None, angle=None, rotate_a=(), rotate_b=(), spin_a=None, spin_b=None,
            convention="paper", kernel=None, material=None, material_a=None, material_b=None, geometry="exact", spheres=None,
            curvature="ellipsoid", timestep=None, vtu=None, model=None, shapes=None):
    """A two-body impact, as `harness collide`: a and b a library particle's name, (Omega, S, D_e), or
    for b "wall"; the same options (None: the command line's default) and the same result as
    `harness collide --json`, as a dict (the plugin under "plugin")."""
    return _collide(model or default_model(), shapes or "", material or "", a, b, speed, angle, list(rotate_a),
                    list(rotate_b), None if spin_a is None else list(spin_a), None if spin_b is None else list(spin_b),
                    convention, kernel or "", material_a or "", material_b or "", geometry, spheres, curvature, timestep, vtu or "")


def validate(*, timestep=None, kernel=None, model=None, shapes=None, material=None):
    """The two-particle test of every particle of the shape library in both conventions, as
    `harness validate --json`: the report as a dict (the cases, the largest error, the theory curves,
    the plugin under "plugin")."""
    return _validate(model or default_model(), shapes or "", material or "", timestep, kernel or "")


_TRIAXIAL_KEYWORDS = ("sample", "mix", "aspect_ratio", "sphericity", "equivalent_diameter", "scale", "boundary", "particles",
                      "seed", "out", "overwrite", "convention", "kernel", "geometry", "spheres", "confining_pressure",
                      "prep_friction", "target_porosity", "strain", "inertial_number", "strain_rate", "wall_speed",
                      "output_interval", "equilibrium_ratio", "max_stage_steps", "shearing_local_damping", "timestep",
                      "checkpoint_interval", "stop_at_step", "threads", "vtu", "plots", "exceed_budget",
                      "accept_unconfined")


class _ProgressLine:
    """The progress of a run on sys.stderr, one line a stage redrawn in place: what `progress=True`
    shows, in a terminal and in a Jupyter cell alike."""

    def __init__(self):
        self.stage = None

    def __call__(self, report):
        if report["stage"] != self.stage:
            if self.stage is not None:
                sys.stderr.write("\n")
            self.stage = report["stage"]
        eta = report["eta_seconds"]
        bar = "#" * int(24 * report["fraction"])
        sys.stderr.write(f"\r{report['stage']:<11} [{bar:.<24}] {100 * report['fraction']:5.1f}%  {report['detail']}  "
                         f"ETA {'--' if eta is None else f'{eta:.0f} s'}   ")
        sys.stderr.flush()


def _progress_callback(progress):
    if progress is None or progress is False:
        return None
    if progress is True:
        return _ProgressLine()
    if callable(progress):
        return progress
    raise ValueError(f"progress = {progress!r}: give True (a progress line on stderr), False, or a callable taking "
                     "the report dict")


def _triaxial_result(result):
    if not result["completed"]:
        return result
    out = result["out"]
    summary = result["summary"]
    summary["out"] = out
    summary["completed"] = True
    with open(os.path.join(out, "history.csv"), encoding="utf-8") as f:  # its first lines: '#' comments
        table = [line for line in f if not line.startswith("#")]
    summary["history"] = np.genfromtxt(table, delimiter=",", names=True, dtype=None, encoding="utf-8")
    return summary


def triaxial(sample=None, *, progress=None, model=None, shapes=None, material=None, **options):
    """A drained triaxial test, as `harness triaxial`: the same options as keywords (the flag without
    its dashes: prep_friction, confining_pressure, strain, boundary, kernel, threads, seed, out,
    overwrite ...; aspect_ratio, sphericity, equivalent_diameter for --omega, --sphericity, --de;
    timestep for --dt; vtu=False, plots=False for --no-vtu, --no-plots), each left out taking the
    command line's default (one conversion for both: cli::triaxial_config). Writes the run directory
    as the command line does and returns its summary.json as a dict with "history" (history.csv as
    a numpy structured array) and "out"; the run's identity is in the summary (plugin path and
    hash, hertzmorph_revision, kernel, inputs.seed). Runs with the GIL released. progress: True for
    a progress line on stderr, or a callable taking a dict (stage, fraction, detail,
    elapsed_seconds, eta_seconds), called at most every 0.5 s. Ctrl-C (KeyboardInterrupt) stops the
    run with a checkpoint (continue with resume_triaxial(out)); with stop_at_step the run stops
    there the same way and {"completed": False, "out": ...} is returned. Bad input: ValueError
    naming the keyword; a run that broke: RuntimeError with the diagnosis."""
    unknown = sorted(set(options) - set(_TRIAXIAL_KEYWORDS))
    if unknown:
        raise ValueError(f"triaxial: unknown keyword(s) {', '.join(unknown)}; valid keywords are "
                         f"{', '.join(_TRIAXIAL_KEYWORDS)}")
    given = {k: v for k, v in options.items() if v is not None}
    if sample is not None:
        given["sample"] = sample
    return _triaxial_result(_triaxial(model or default_model(), shapes or "", material or "", given,
                                      _progress_callback(progress), False))


def resume_triaxial(out, *, threads=None, kernel=None, stop_at_step=0, progress=None, model=None):
    """Continues the triaxial run in `out` from its checkpoint (checkpoint.hmc), as `harness triaxial
    --resume OUT`: under the checkpoint's kernel unless `kernel` says otherwise, with the plugin that
    began it (refused otherwise); returns what triaxial() returns."""
    return _triaxial_result(_resume_triaxial(model or default_model(), out, threads, kernel or "", stop_at_step,
                                             _progress_callback(progress), False))


class Scene:
    """A DEM scene of the engine, built and stepped from Python: exact ellipsoids (and spheres) of
    the shape library or of (Omega, S, D_e), plane walls, gravity, each contact a model of the
    loaded plugin on the chosen kernel. SI units throughout.

        s = hm.Scene(gravity=(0, 0, -9.81))
        s.add_wall((0, 0, 0), (0, 0, 1), friction=0.3)
        i = s.add_body("P3", (0, 0, 0.004))
        s.step(1000, 1e-6)                       # the GIL released; Ctrl-C: KeyboardInterrupt
        s.positions, s.contacts()["normal_force"], s.energies()

    The array properties (positions, ...) are copies, the state when read; view(name) gives the
    same array without a copy, read-only, following the scene as it steps. step(n, dt) computes the
    forces first when bodies or walls were added (or a position set) since the last step. A run that
    breaks raises hertzmorph.RunError (a RuntimeError) with the diagnosis; bad input ValueError."""

    def __init__(self, *, material=None, convention="paper", kernel=None, threads=0, gravity=(0.0, 0.0, 0.0),
                 energy_tracking=False, pebble_curvature=False, model=None):
        """material: None (Table 1), a JSON file's path, or a dict of its keys (young_modulus,
        poisson_ratio, density, friction, normal_damping_ratio, shear_damping_ratio); kernel: None
        (the command line's default) or fast, batch, pfc; threads: 0 every core (results do not
        depend on it); pebble_curvature: clumps hand the model each pebble's curvature (PFC's
        default) instead of the ellipsoid's where the pebble's normal meets it (the article's)."""
        self._s = _Scene(model or default_model(), material, convention, kernel or "", threads)
        self._s.set_gravity(list(gravity))
        self._s.set_energy_tracking(bool(energy_tracking))
        self._s.set_pebble_curvature(bool(pebble_curvature))

    def add_body(self, shape, position, orientation=(1.0, 0.0, 0.0, 0.0), *, velocity=None, angular_velocity=None,
                 angular_momentum=None, density=None, pebbles=None):
        """A body of `shape` (a library particle's name, or (Omega, S, D_e)) at `position`, turned by
        the unit quaternion `orientation` (w, x, y, z; body -> world), of the material's density
        unless given; with `pebbles`, a bubble-packed clump of that many spheres on its long axis
        (the article's PFC way; its mass and inertia the ellipsoid's: docs/engine.md). Returns its
        index."""
        i = self._s.add_body(shape if isinstance(shape, str) else list(shape), list(position), list(orientation), density)
        if pebbles is not None:
            self._s.make_clump(i, int(pebbles))
        if velocity is not None:
            self._s.set_velocity(i, list(velocity))
        if angular_momentum is not None and angular_velocity is not None:
            raise ValueError("give angular_velocity or angular_momentum, not both")
        if angular_momentum is not None:
            self._s.set_angular_momentum(i, list(angular_momentum))
        if angular_velocity is not None:
            self._s.set_angular_velocity(i, list(angular_velocity))
        return i

    def add_wall(self, point, normal, *, velocity=(0.0, 0.0, 0.0), friction=0.0, young_modulus=None, poisson_ratio=None):
        """A plane through `point` with `normal` pointing into the domain, moving at `velocity`;
        frictionless unless given; the particles' elastic constants unless given. Returns its index."""
        return self._s.add_wall(list(point), list(normal), list(velocity), friction, young_modulus, poisson_ratio)

    def step(self, n=1, dt=None):
        """n steps of dt seconds (velocity Verlet, the engine's own loop), with the GIL released. Ctrl-C
        stops at the next step boundary (looked for every 50 ms) with KeyboardInterrupt, the scene as
        after that step (`steps` says how many were taken)."""
        if dt is None:
            raise ValueError("dt is needed: the timestep in s (e.g. 0.3 x critical_timestep() once contacts exist)")
        self._s.step(n, dt)

    def set_velocity(self, i, v):
        self._s.set_velocity(i, list(v))

    def set_angular_velocity(self, i, w):
        self._s.set_angular_velocity(i, list(w))

    def set_angular_momentum(self, i, l):
        self._s.set_angular_momentum(i, list(l))

    def set_position(self, i, x):
        self._s.set_position(i, list(x))

    def set_periodic_cell(self, lengths, strain_rate=(0.0, 0.0, 0.0)):
        """Makes the scene a periodic cell [0, L_x) x [0, L_y) x [0, L_z) (m), deformed homogeneously
        at `strain_rate` (1/s per axis: L_k <- L_k (1 + rate_k dt) each step, the centres mapped with
        it; docs/engine.md). A periodic scene has no walls (the engine refuses them)."""
        self._s.set_periodic_cell(list(lengths), list(strain_rate))

    def set_cell_strain_rate(self, strain_rate):
        """The cell's strain rate (1/s per axis) from the next step on: a servo written in Python sets it."""
        self._s.set_cell_strain_rate(list(strain_rate))

    def stress(self):
        """Pa, the contacts' stress tensor (Love-Weber), sum of branch (x) force over the contacts
        divided by the cell's volume; a periodic scene only. Compressive normal stresses are positive."""
        lengths = self.cell_lengths
        if lengths is None:
            raise ValueError("stress: the scene has no periodic cell (its volume is the cell's)")
        c = self._s.contacts()
        return np.einsum("ki,kj->ij", self._s.branches(), c["force"]) / float(np.prod(lengths))

    def set_wall_point(self, j, point):
        """Wall j moved to pass through `point` (m), its normal kept."""
        self._s.set_wall_point(j, list(point))

    def set_wall_servo(self, j, stress, area, *, gain=0.5, max_speed=1.0):
        """Wall j held at a normal stress (Pa, compressive > 0) over `area` (m^2) by the engine's servo
        (PFC's: each step v = G (sigma - target), G = gain A / (k_sum dt), at most max_speed, along
        its normal; the stress without the normal dashpots); stress=None switches it off."""
        self._s.set_wall_servo(j, stress, area, gain, max_speed)

    def wall_stress(self, j):
        """Pa, the particles' normal stress on wall j (compressive > 0) over its servo's area, without
        the normal dashpots: what its servo controls."""
        return self._s.wall_stress(j)

    def set_wall_velocity(self, j, v):
        """Wall j moves at v (m/s) from the next step on."""
        self._s.set_wall_velocity(j, list(v))

    def contacts(self):
        """The active contacts as arrays: a, b (bodies; a = -1 for a wall contact), wall (its index,
        else -1), normal (from a to b), point (m), force (N, on b), normal_force, shear_force (N),
        overlap (m), effective_radius (m, R_m)."""
        return self._s.contacts()

    def energies(self):
        """J: kinetic (translation and rotation), strain (stored in the contacts now), dashpot and slip
        (dissipated so far; tracked only with energy_tracking=True)."""
        return self._s.energies()

    def save_state(self):
        """The whole state (bodies, walls, contacts with their models' archives, the kernel) as a
        JSON string: restore_state continues it bit for bit."""
        return self._s.save_state()

    def restore_state(self, state):
        """Replaces the scene's state with one from save_state (of a scene of the same plugin and kernel
        family; refused by name otherwise)."""
        self._s.restore_state(state)

    def write_vtu(self, path):
        """The bodies as a VTU file (ParaView: ellipsoid glyphs from the semi-axes and orientations)."""
        self._s.write_vtu(path)

    _VIEWS = {"positions": "position_view", "velocities": "velocity_view", "angular_momenta": "angular_momentum_view",
              "forces": "force_view", "torques": "torque_view"}

    def view(self, name):
        """The engine's own (N, 3) array of `name` (positions m, velocities m/s, angular_momenta kg m^2/s,
        forces N, torques N m: the last step's), without a copy: read-only, and it changes as the scene
        steps (np.copy it to keep a state). While a view (or a slice of one) exists, add_body and
        restore_state are refused, since they move that memory; orientations are stored x, y, z, w
        and are read as copies (the orientations property, w, x, y, z)."""
        method = self._VIEWS.get(name)
        if method is None:
            raise ValueError(f"view: name = {name!r} is unknown; valid names are {', '.join(self._VIEWS)}")
        return getattr(self._s, method)()

    def critical_timestep(self):
        return self._s.critical_timestep()

    def __len__(self):
        return self._s.size()

    positions = property(lambda self: self._s.positions(), doc="m, (N, 3)")
    velocities = property(lambda self: self._s.velocities(), doc="m/s, (N, 3)")
    orientations = property(lambda self: self._s.orientations(), doc="unit quaternions w, x, y, z, (N, 4)")
    angular_velocities = property(lambda self: self._s.angular_velocities(), doc="rad/s, world axes, (N, 3)")
    angular_momenta = property(lambda self: self._s.angular_momenta(), doc="kg m^2/s, world axes, (N, 3)")
    forces = property(lambda self: self._s.forces(), doc="N, the last step's, (N, 3)")
    torques = property(lambda self: self._s.torques(), doc="N m, the last step's, world axes, (N, 3)")
    semi_axes = property(lambda self: self._s.semi_axes(), doc="m, a <= b <= c, (N, 3)")
    wall_forces = property(lambda self: self._s.wall_forces(), doc="N, the force on each wall, (walls, 3)")
    wall_points = property(lambda self: self._s.wall_points(), doc="m, a point of each wall (it moves with it), (walls, 3)")
    cell_lengths = property(lambda self: self._s.cell_lengths(), doc="m, (L_x, L_y, L_z) of the periodic cell, or None")
    local_damping = property(None, lambda self, d: self._s.set_local_damping(d),
                             doc="Cundall's local damping coefficient in [0, 1) (0: none; for settling, not dynamics)")
    time = property(lambda self: self._s.time(), doc="s simulated")
    steps = property(lambda self: self._s.steps(), doc="steps taken")
    kernel = property(lambda self: self._s.kernel(), doc="the contact-law kernel running")
    plugin = property(lambda self: self._s.plugin(), doc="the plugin's path, name, version and hash")
    gravity = property(lambda self: tuple(self._s.gravity()), lambda self, g: self._s.set_gravity(list(g)),
                       doc="m/s^2")


_CAMPAIGN_FLAGS = {"scale": "--scale", "replicates": "--replicates", "jobs": "--jobs", "seed": "--seed",
                   "convention": "--convention", "kernel": "--kernel", "geometry": "--geometry", "spheres": "--spheres",
                   "clump_ridge_angle": "--clump-ridge-angle", "strain": "--strain", "particles": "--particles",
                   "max_stage_steps": "--max-stage-steps", "boundary": "--boundary", "prep_friction": "--prep-friction",
                   "threads": "--threads", "samples": "--samples", "exceed_budget": "--exceed-budget",
                   "accept_unconfined": "--accept-unconfined", "report_only": "--report-only", "plots": "--no-plots",
                   "shapes": "--shapes", "material": "--material"}


def default_harness():
    """The harness executable campaign() runs: $HERTZMORPH_HARNESS, else bin/harness of the build
    (or install) tree this module is in (build/python/hertzmorph -> build/bin)."""
    env = os.environ.get("HERTZMORPH_HARNESS")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.normpath(os.path.join(here, "..", "..", "bin", "harness"))


def campaign(*, out="campaign", progress=None, model=None, harness=None, **options):
    """Shape1-5 and Size1-5 triaxial tests with replicates, as `harness campaign`: that command run
    with these keywords as its options (the flag without its dashes: replicates, samples (a list),
    particles, strain, boundary, prep_friction, kernel, jobs, threads, seed, ...; plots=False for
    --no-plots), each left out taking its default, so both take the same defaults and refuse the
    same inputs (ValueError with the command's message, the keyword named). A campaign runs its
    triaxial tests as processes of the harness (`harness`: default_harness()). Returns the report,
    campaign.json, as a dict (with "out"). progress: True echoes the command's lines to stderr, or a
    callable gets each line. Ctrl-C stops it: its runs write their checkpoints and KeyboardInterrupt
    is raised; the same call again continues (finished runs are kept)."""
    unknown = sorted(set(options) - set(_CAMPAIGN_FLAGS))
    if unknown:
        raise ValueError(f"campaign: unknown keyword(s) {', '.join(unknown)}; valid keywords are {', '.join(_CAMPAIGN_FLAGS)}")
    args = [harness or default_harness()] + (["--model", model] if model else []) + ["campaign", "--out", out]
    for key, value in options.items():
        if value is None:
            continue
        flag = _CAMPAIGN_FLAGS[key]
        if key == "plots":
            args += [] if value else [flag]
        elif isinstance(value, bool):
            args += [flag] if value else []
        elif key == "samples":
            args += [flag, value if isinstance(value, str) else ",".join(value)]
        elif isinstance(value, float):
            args += [flag, repr(value)]
        else:
            args += [flag, str(value)]
    echo = _progress_callback(progress)
    p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True)  # Ctrl-C reaches it from here, once, as SIGINT
    errors = []

    def pump(stream, keep):
        for line in stream:
            if keep:
                errors.append(line)
            if echo is _ProgressLine or isinstance(echo, _ProgressLine):
                sys.stderr.write(line)
            elif echo is not None:
                echo(line.rstrip("\n"))
    readers = [threading.Thread(target=pump, args=(p.stdout, False)), threading.Thread(target=pump, args=(p.stderr, True))]
    for r in readers:
        r.start()
    try:
        code = p.wait()
    except KeyboardInterrupt:
        p.send_signal(signal.SIGINT)
        p.wait()
        for r in readers:
            r.join()
        raise KeyboardInterrupt(f"campaign interrupted: its runs wrote their checkpoints in {out}; call campaign() "
                                "again with the same keywords to continue") from None
    for r in readers:
        r.join()
    message = "".join(errors).strip()
    if code == 2:
        names = {flag: key for key, flag in _CAMPAIGN_FLAGS.items()}
        first = next((line for line in message.splitlines() if line.startswith("error:")), message)
        raise ValueError(re.sub(r"--[a-z][a-z-]*", lambda m: names.get(m.group(0), m.group(0)[2:].replace("-", "_")),
                                first.removeprefix("error: ")))
    if code not in (0, 1):
        raise RunError(f"harness campaign exited {code}: {message[-2000:]}")
    with open(os.path.join(out, "campaign.json")) as f:
        report = json.load(f)
    report["out"] = out
    return report
