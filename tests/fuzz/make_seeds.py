#!/usr/bin/env python3
"""Writes the fuzz targets' seed corpora into tests/fuzz/corpus/<target>/ (committed; rerun after
changing a target's input decoding). Usage: tests/fuzz/make_seeds.py"""
import json
import pathlib
import re
import struct

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
CORPUS = HERE / "corpus"


def write(target, name, data):
    folder = CORPUS / target
    folder.mkdir(parents=True, exist_ok=True)
    (folder / name).write_bytes(data if isinstance(data, bytes) else data.encode())


def u16(value):
    return struct.pack("<H", value)


def u32(value):
    return struct.pack("<I", value)


# --- fuzz_plugin_properties: operations as the target decodes them (op byte % 12) -------------
SET, GET, INDEX, VALIDATE, FORCE, RESET, ENERGY, ROUND_TRIP, COPY, PROPAGATE, STATE, PRESET = range(12)


def preset(convention, p3):
    return bytes([PRESET, convention, 1 if p3 else 0])


def overlap(fraction, decade):  # state.gap = -u16/65535 * 10^(-3 - decade)
    return bytes([STATE, 1]) + u16(int(fraction * 65535)) + bytes([decade])


def increment(x, y, z):  # each component (u16/65535 - 0.5) * 1e-6
    return bytes([STATE, 3]) + b"".join(u16(int((v + 0.5) * 65535)) for v in (x, y, z))


def surface(end, polar, azimuth, turn):  # a point on end's shape, as fractions of pi, 2 pi, 2 pi
    return bytes([STATE, 8 + end]) + u16(int(polar * 65535)) + u16(int(azimuth * 65535)) + u16(int(turn * 65535))


def energy_on():
    return bytes([STATE, 13, 1, 1, 0])


def propagate(restore_other):  # both axes from quaternions; optionally the old model = a restored copy
    return (bytes([PROPAGATE, 1]) + b"".join(struct.pack("<h", v) for v in (1000, 0, 0, 0)) + bytes([1])
            + b"".join(struct.pack("<h", v) for v in (900, 100, 0, 0)) + bytes([restore_other]))


def set_double(index, value):  # a raw 8-byte double (number() mode 2)
    return bytes([SET, index, 2, 2]) + struct.pack("<d", value)


def set_special(index, which):  # number() mode 0: the target's table of special values
    return bytes([SET, index, 2, 0, which])


steps = b"".join(increment(0.1 * i - 0.2, 0.3, -0.1) + bytes([FORCE]) for i in range(4))
write("fuzz_plugin_properties", "paper_spheres_steps",
      preset(0, False) + overlap(0.5, 2) + bytes([VALIDATE, FORCE]) + energy_on() + steps + bytes([ROUND_TRIP]))
write("fuzz_plugin_properties", "elliptic_p3_surface_points",
      preset(2, True) + surface(0, 0.1, 0.2, 0.3) + surface(1, 0.9, 0.6, 0.7) + overlap(0.3, 3)
      + bytes([VALIDATE, FORCE]) + energy_on() + steps + propagate(1) + propagate(0)
      + bytes([ROUND_TRIP, RESET, ROUND_TRIP]))
write("fuzz_plugin_properties", "hertz_p3_damped_mass_and_dt",
      preset(1, True) + bytes([STATE, 5, 2, 3]) + overlap(0.9, 1) + bytes([VALIDATE]) + steps
      + bytes([ENERGY, 2, 1, 3, 1]) + bytes([COPY, ROUND_TRIP]))
write("fuzz_plugin_properties", "bad_values",
      set_special(2, 15) + set_special(3, 17) + set_double(2, -1.0) + set_double(10, 1e308)
      + bytes([SET, 9, 1, 1]) + struct.pack("<q", -1) + bytes([SET, 1, 4, 1, 2]) + bytes([SET, 30, 0, 1])
      + bytes([GET, 0, 0, GET, 27, 27, INDEX, 8]) + b"friction" + preset(0, False)
      + set_double(10, 1e300) + bytes([VALIDATE, FORCE, ROUND_TRIP]))

# --- fuzz_number_parser ----------------------------------------------------------------------
# The texts of numeric options: decimal, leading zeros, prefixes, whitespace, signs, overflow,
# underflow, subnormals, non-finite names (harness/cli/number.h).
for index, text in enumerate(["100", "0100", "010", "0x40", "-1", "+7", "-0", "18446744073709551615",
                              "18446744073709551616", "9223372036854775807", "-9223372036854775808",
                              "1e-3", "-.5", "2.", "1e400", "1e-400", "1e-310", "0.9", "1e", "nan", "inf",
                              "\n-1", " 5", "5\t", "\v1"]):
    write("fuzz_number_parser", f"seed_{index:02d}", text.encode())


# --- fuzz_narrow_phase ------------------------------------------------------------------------
def axes(longest_exponent, ratio_1, ratio_2, long_axis=0, spheroid=False):
    """Longest semi-axis 10^e (e in [-6, 0]); the others longest * 10^(-2 r), r in [0, 1]."""
    return (u16(int((longest_exponent + 6.0) / 6.0 * 65535)) + u16(int(ratio_1 * 65535)) + u16(int(ratio_2 * 65535))
            + bytes([long_axis, 0 if spheroid else 1]))


def quaternion(w, x, y, z):
    return b"".join(u16(v & 0xFFFF) for v in (w, x, y, z))


def position(*fractions):  # reach byte 0: each coordinate (2u - 1) * 10 * the larger longest semi-axis
    return b"\x00" + b"".join(u32(int((f + 1.0) / 2.0 * 4294967295)) for f in fractions)


IDENTITY = quaternion(1000, 0, 0, 0)
write("fuzz_narrow_phase", "spheres_overlapping",
      axes(-3, 0, 0, 0, True) + axes(-3, 0, 0, 0, True) + IDENTITY + IDENTITY + position(0, 0, 0, 0.19, 0, 0) + b"\x00")
write("fuzz_narrow_phase", "prolate_tip_to_tip",
      axes(-2.3, 0.3, 0.3, 2, True) + axes(-2.3, 0.3, 0.3, 2, True) + IDENTITY + IDENTITY
      + position(0, 0, 0, 0, 0, 0.199) + b"\x00")
write("fuzz_narrow_phase", "crossed_triaxial_turned",
      axes(-2, 0.2, 0.5, 1) + axes(-2, 0.5, 0.9, 0) + quaternion(900, 300, -200, 100) + quaternion(-100, 700, 400, 0)
      + position(0.01, -0.02, 0.03, 0.1, 0.05, -0.08) + b"\x01\x00\x03")
write("fuzz_narrow_phase", "six_decades_apart",
      axes(-6, 0.5, 0.1, 0) + axes(0, 1.0, 0.8, 2) + IDENTITY + quaternion(500, 500, 500, 500)
      + position(0.0, 0.0, 0.0, 0.05, 0.0, 0.0) + b"\x00")
write("fuzz_narrow_phase", "separated_far",
      axes(-1, 0.1, 0.2, 0) + axes(-1.5, 0.3, 0.0, 1) + IDENTITY + IDENTITY + position(-0.9, 0.8, 0.7, 0.9, -0.8, -0.7)
      + b"\x00")

# --- fuzz_archive_restore: valid and broken archives -------------------------------------------
properties = {"convention": "paper", "young_modulus_1": 1e10, "poisson_ratio_1": 0.3, "young_modulus_2": 1e10,
              "poisson_ratio_2": 0.3, "friction": 0.3, "normal_damping_ratio": 0.02, "shear_damping_ratio": 0.02,
              "dashpot_mode": 0, "reference_gap": 0.0, "aspect_ratio_1": 0.5, "sphericity_1": 0.25,
              "equivalent_diameter_1": 0.0063, "aspect_ratio_2": 1.0, "sphericity_2": 1.0,
              "equivalent_diameter_2": 0.0}
archive = {"archive_version": 1, "history": {"energies": {"dashpot": 1e-12, "slip": 0.0, "strain": 3e-9},
                                             "shear_force": [0.01, -0.02], "slip": False},
           "model": "hertzmorph", "plugin_version": [1, 0], "properties": properties}
text = json.dumps(archive, separators=(",", ":"))
write("fuzz_archive_restore", "valid", text)
write("fuzz_archive_restore", "valid_no_energies",
      json.dumps({**archive, "history": {"shear_force": [0.0, 0.0], "slip": True}}, separators=(",", ":")))
write("fuzz_archive_restore", "truncated", text[: len(text) // 2])
write("fuzz_archive_restore", "wrong_version", text.replace('"archive_version":1', '"archive_version":2'))
write("fuzz_archive_restore", "version_wraps_to_1", text.replace('"archive_version":1', '"archive_version":4294967297'))
write("fuzz_archive_restore", "wrong_types",
      text.replace('"dashpot_mode":0', '"dashpot_mode":"0"').replace('"slip":false', '"slip":1'))
write("fuzz_archive_restore", "garbage", b"\x00\xff{\"model\":\"hertzmorph\",[]]\xc3\x28")

# --- fuzz_json_inputs: first byte picks the loader ((byte + 5) % 7: 'A' = 0 ... 'G' = 6) ---------
LOADER = {"material": "A", "shapes": "B", "mix": "C", "triaxial": "D", "checkpoint": "E", "reader": "F", "boundary": "G"}
# The bounded reader: a kind byte (0 regular, 1 FIFO, 4 oversize sparse file), a 16-bit limit, contents.
write("fuzz_json_inputs", "reader_regular", LOADER["reader"].encode() + bytes([0, 0x10, 0x00]) + b'{"young_modulus": 1e10}')
write("fuzz_json_inputs", "reader_fifo", LOADER["reader"].encode() + bytes([1, 0x10, 0x00]) + b"{}")
write("fuzz_json_inputs", "reader_oversize", LOADER["reader"].encode() + bytes([4, 0x08, 0x00]) + b'{"density": 2500}')
# The plugin boundary: calls and the hostile model's returns and throws.
write("fuzz_json_inputs", "boundary_clean", LOADER["boundary"].encode() + bytes([0, 4, 0, 0, 0, 6, 4, 0, 4, 3, 4, 0, 5]) * 8)
write("fuzz_json_inputs", "material_table1", LOADER["material"] + (ROOT / "data/material_table1.json").read_text())
write("fuzz_json_inputs", "material_partial", LOADER["material"] + '{"young_modulus": 2e9, "friction": 0.5}')
shapes = {"particles": {"P3": {"aspect_ratio": 0.5, "sphericity": 0.25, "equivalent_diameter": 0.0063},
                        "Q": {"aspect_ratio": 0.8, "sphericity": 0.7, "equivalent_diameter": 0.002}},
          "samples": {"Shape3": {"particle": "P3", "box": 0.07, "porosity_target": 0.25}, "Qs": {"particle": "Q"}}}
write("fuzz_json_inputs", "shapes_small", LOADER["shapes"] + json.dumps(shapes))
write("fuzz_json_inputs", "mix_two_kinds", LOADER["mix"] + json.dumps(
    {"name": "mix", "particles": [{"shape": "P3", "number_fraction": 0.5},
                                  {"aspect_ratio": 0.5, "sphericity": 0.25, "equivalent_diameter": 0.005,
                                   "number_fraction": 0.5}]}))
config = {"sample": "Shape3",
          "kinds": [{"name": "P3", "aspect_ratio": 0.5, "sphericity": 0.25, "equivalent_diameter": 0.0063,
                     "number_fraction": 1.0}],
          "scale": "quick", "particles": 0, "paper_box": 0.07, "seed": 1,
          "material": {"young_modulus": 1e10, "poisson_ratio": 0.3, "density": 2500.0, "friction": 0.3,
                       "normal_damping_ratio": 0.02, "shear_damping_ratio": 0.02},
          "convention": "paper", "geometry": "exact", "clump_spheres": 0, "generation_friction": 0.1,
          "confining_pressure": 400000.0, "target_porosity": 0.25, "initial_solid_fraction": 0.2,
          "loading": "inertial_number", "loading_value": 0.0005, "final_axial_strain": 0.25,
          "output_interval": 0.0025, "equilibrium_ratio": 1e-05, "max_stage_steps": 0,
          "preparation_local_damping": 0.7, "shearing_local_damping": 0.0, "timestep_safety": 0.3, "timestep": 0.0,
          "servo_gain": 0.5, "out_dir": "triaxial_Shape3", "vtu": True, "plots": True, "checkpoint_interval": 300.0}
write("fuzz_json_inputs", "triaxial_config", LOADER["triaxial"] + json.dumps(config))
version = re.search(r"project\(hertzmorph VERSION ([0-9.]+)", (ROOT / "CMakeLists.txt").read_text()).group(1)


def fnv1a64(data):
    h = 0xCBF29CE484222325
    for c in data:
        h = ((h ^ c) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


body = json.dumps({"kind": "triaxial", "config": config}, separators=(",", ":")).encode()
header = f"HERTZMORPH-CHECKPOINT format=1 version={version} bytes={len(body)} fnv1a64={fnv1a64(body):016x}\n"
write("fuzz_json_inputs", "checkpoint_valid", LOADER["checkpoint"].encode() + header.encode() + body)
write("fuzz_json_inputs", "checkpoint_truncated", LOADER["checkpoint"].encode() + header.encode() + body[:40])

# --- fuzz_json_inputs loader 7 ('H'): structured mutations of the valid checkpoint the target makes
# in-process (a tiny triaxial run stopped in shearing). The bytes: a flags byte (mutations << 2;
# low bits 3: no run.json in the directory), then per mutation a walk from the root (per container
# level: 0x00 and a u16 child index, an object's keys in sorted order; 0xff stops at a container;
# a leaf ends the walk) and an operation with its operands (fuzz_json_inputs.cpp, mutate()).
# The key lists below are the payload's (HERTZMORPH_FUZZ_RESUME_SETUP=/tmp/p.json writes it); if
# the layout changes, these seeds still decode, to other mutations.
KEYS = {
    "root": ["config", "driver", "identity", "kind", "scene"],
    "driver": ["box_initial", "closing_speed", "fabric", "frames", "height0", "inertial_number_max",
               "lateral_error_max", "lateral_wall_error_max", "mean_diameter", "next_output", "next_snapshot",
               "porosity_initial", "rows", "solid_volume", "stage", "stage_steps", "stages",
               "stress_agreement_max", "timestep", "volume0", "wall_time"],
    "scene": ["bodies", "clump_templates", "contacts", "convention", "material", "materials", "passes",
              "retired_dashpot_energy", "retired_slip_energy", "settings", "steps", "time", "unbalanced", "walls"],
    "bodies": ["angular_momentum", "aspect_ratio", "bounding_radius", "clump", "equivalent_diameter", "fixity",
               "force", "inertia", "inverse_mass", "mass", "material", "orientation", "position",
               "prescribed_angular_velocity", "prescribed_velocity", "semi_axes", "sphericity_index", "torque",
               "velocity"],
    "settings": ["detection_margin", "energy_tracking", "gravity", "local_damping", "overlap_limit",
                 "pebble_curvature"],
    "wall": ["elastic_force", "force", "friction", "normal", "normal_stiffness", "point", "poisson_ratio", "servo",
             "velocity", "young_modulus"],
    "servo": ["area", "enabled", "gain", "max_speed", "target_stress"],
    "contact": ["a", "active", "axes", "b", "contact_point", "gap", "lambda", "model", "pebble_a", "pebble_b", "seen",
                "wall"],
    "material": ["density", "friction", "normal_damping_ratio", "poisson_ratio", "shear_damping_ratio",
                 "young_modulus"],
    "config": ["checkpoint_interval", "clump_spheres", "confining_pressure", "convention", "equilibrium_ratio",
               "final_axial_strain", "generation_friction", "geometry", "initial_solid_fraction", "kinds", "loading",
               "loading_value", "material", "max_stage_steps", "out_dir", "output_interval", "paper_box", "particles",
               "plots", "plugin", "preparation_local_damping", "sample", "scale", "seed", "servo_gain",
               "shearing_local_damping", "target_porosity", "timestep", "timestep_safety", "vtu"],
    "frame": ["file", "part", "time"],
    "archive": ["archive_version", "history", "model", "plugin_version", "properties"],
    "properties": ["aspect_ratio_1", "aspect_ratio_2", "convention", "dashpot_mode", "equivalent_diameter_1",
                   "equivalent_diameter_2", "friction", "normal_damping_ratio", "poisson_ratio_1", "poisson_ratio_2",
                   "reference_gap", "shear_combination", "shear_damping_ratio", "sphericity_1", "sphericity_2",
                   "young_modulus_1", "young_modulus_2"],
}
CHILD = {("root", "driver"): "driver", ("root", "scene"): "scene", ("root", "config"): "config",
         ("scene", "bodies"): "bodies", ("scene", "settings"): "settings", ("scene", "walls"): "wall[]",
         ("scene", "contacts"): "contact[]", ("scene", "materials"): "material[]", ("wall", "servo"): "servo",
         ("config", "material"): "material", ("driver", "frames"): "frame[]", ("archive", "properties"): "properties"}
# Operations (mutate()'s switch) and the special numbers' indices (special_number()).
NUMBER, NUDGE, STRING, NULL, BOOL, EMPTY, WRAP, DELETE, DUPLICATE, TRUNCATE, SWAP, SPLICE, INNER, RETYPE, TO_STRING, MORE = range(16)
N = {"0": 0, "1": 3, "-1": 4, "-1.0": 5, "2": 7, "7": 11, "64": 12, "1e308": 14, "subnormal": 16, "1e300": 20,
     "int32_max": 24, "uint64_max": 32, "1e19": 36, "-5.5": 43}


def walk(*path, stop=False, schema="root"):
    out = b""
    for step in path:
        if isinstance(step, int):
            out += b"\x00" + u16(step)
            schema = schema[:-2] if schema is not None and schema.endswith("[]") else None
        else:
            out += b"\x00" + u16(KEYS[schema].index(step))
            schema = CHILD.get((schema, step))
    return out + (b"\xff" if stop else b"")


def resume(name, *mutations, run_json=True):
    write("fuzz_json_inputs", "resume_" + name,
          b"H" + bytes([(len(mutations) << 2) | (0 if run_json else 3)]) + b"".join(mutations))


resume("valid")
resume("valid_without_run_json", run_json=False)
resume("stage_7", walk("driver", "stage") + bytes([NUMBER, N["7"]]))
resume("stage_steps_minus_1", walk("driver", "stage_steps") + bytes([NUMBER, N["-1"]]))
resume("rows_stage_as_double", walk("driver", "rows", 2, 2) + bytes([NUMBER, N["-5.5"]]))
resume("frame_file_dotdot", walk("driver", "frames", 0, "file") + bytes([STRING, 10]))
resume("scene_steps_1e300", walk("scene", "steps") + bytes([NUMBER, N["1e300"]]))
resume("scene_steps_minus_1", walk("scene", "steps") + bytes([NUMBER, N["-1"]]))
resume("semi_axis_zero", walk("scene", "bodies", "semi_axes", 0, 0) + bytes([NUMBER, N["0"]]))
resume("position_null", walk("scene", "bodies", "position", 3, 1) + bytes([NULL]))
resume("orientation_not_unit", walk("scene", "bodies", "orientation", 2, 0) + bytes([NUMBER, N["2"]]))
resume("fixity_64", walk("scene", "bodies", "fixity", 0) + bytes([NUMBER, N["64"]]))
resume("clump_int32_max", walk("scene", "bodies", "clump", 1) + bytes([NUMBER, N["int32_max"]]))
resume("bodies_position_truncated", walk("scene", "bodies", "position", stop=True) + bytes([TRUNCATE]) + u16(7))
resume("walls_truncated", walk("scene", "walls", stop=True) + bytes([TRUNCATE]) + u16(5))
resume("walls_swapped", walk("scene", "walls", stop=True) + bytes([SWAP]) + u16(0) + u16(1))
resume("wall_normal_zero", walk("scene", "walls", 4, "normal", 2) + bytes([NUMBER, N["0"]]))
resume("contact_duplicated", walk("scene", "contacts", stop=True) + bytes([DUPLICATE]) + u16(0))
resume("contact_pebble_int32_max", walk("scene", "contacts", 2, "pebble_b") + bytes([NUMBER, N["int32_max"]]))
resume("contact_a_1e19", walk("scene", "contacts", 2, "a") + bytes([NUMBER, N["1e19"]]))
resume("contact_wall_7", walk("scene", "contacts", 0, "wall") + bytes([NUMBER, N["7"]]))
resume("contact_model_negative_modulus",
       walk("scene", "contacts", 1, "model") + bytes([INNER]) + walk("properties", "young_modulus_1", schema="archive")
       + bytes([NUMBER, N["-1"]]))
resume("materials_empty", walk("scene", "materials", stop=True) + bytes([TRUNCATE]) + u16(0))
resume("material_density_minus_1", walk("scene", "materials", 0, "density") + bytes([NUMBER, N["-1"]]))
resume("settings_damping_1", walk("scene", "settings", "local_damping") + bytes([NUMBER, N["1"]]))
resume("unbalanced_uint64_max", walk("scene", "unbalanced", 2) + bytes([NUMBER, N["uint64_max"]]))
resume("config_material_without_identity",
       walk("identity", stop=True) + bytes([DELETE]), walk("config", "material", "young_modulus") + bytes([NUMBER, N["-1"]]),
       run_json=False)
resume("scene_not_object", walk("scene", stop=True) + bytes([NUMBER, N["1"]]))
resume("walls_duplicated", walk("scene", "walls", stop=True) + bytes([DUPLICATE]) + u16(5))
resume("config_friction_without_identity",
       walk("identity", stop=True) + bytes([DELETE]), walk("config", "material", "friction") + bytes([NUMBER, N["-1"]]),
       run_json=False)

# The reproducers of defects R1-R3 that loader 7 found in harness/experiments/triaxial*.cpp and the
# material reader, fixed; kept as regression seeds (tests/fuzz/README.md).
def known(name, *mutations, run_json=True):
    (HERE / "corpus" / "fuzz_json_inputs" / ("regression_" + name)).write_bytes(
        b"H" + bytes([(len(mutations) << 2) | (0 if run_json else 3)]) + b"".join(mutations))


known("R1_kind_not_a_string", walk("kind") + bytes([NUMBER, N["1"]]))
known("R1_driver_missing", walk("driver", stop=True) + bytes([DELETE]))
known("R2_five_walls", walk("scene", "walls", stop=True) + bytes([TRUNCATE]) + u16(5))  # no contact on wall 5
known("R2_seven_walls", walk("scene", "walls", stop=True) + bytes([DUPLICATE]) + u16(5))
known("R2_walls_swapped", walk("scene", "walls", stop=True) + bytes([SWAP]) + u16(0) + u16(1))
known("R3_run_friction_minus_1",
      walk("identity", stop=True) + bytes([DELETE]), walk("config", "material", "friction") + bytes([NUMBER, N["-1"]]),
      run_json=False)
