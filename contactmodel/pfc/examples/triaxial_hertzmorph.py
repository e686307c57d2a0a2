# Triaxial sample generation and drained shearing (the article's Section 4) in PFC3D 7 with the
# hertzmorph contact model, for sample Shape3 (P3 clumps). Run inside PFC3D's Python console
# after building contactmodelmechanical3dhertzmorph007.dll (docs/pfc.md). NOT RUN HERE: written
# without a PFC licence; the commands follow PFC 7's documented syntax and may need adjusting.
#
# Stages as the project's harness (`harness triaxial`): random loose cloud of clumps, compaction by
# six frictionless servo walls to 400 kPa at generation friction 0.1, friction raised to 0.3 and
# held at 400 kPa to equilibrium, then shearing: the platens close at constant speed while the
# lateral walls servo-hold 400 kPa, to STRAIN_END axial strain.
import math
import itasca as it

OMEGA, SINDEX, DE = 0.5, 0.25, 0.0063
E, NU, RHO, BETA = 1.0e10, 0.3, 2500.0, 0.02
FRIC_GEN, FRIC = 0.1, 0.3
P_CONF = 4.0e5
# The defaults are the small run quoted in docs/pfc.md beside the harness's numbers
# (`harness triaxial --sample Shape3 --particles 100 --strain 0.02 --geometry clump --spheres 10`);
# the article's runs: its 70 mm box (thousands of clumps) and STRAIN_END = 0.25.
N_CLUMPS = 100
STRAIN_END = 0.02
CLOSING_SPEED = 0.0283          # m/s, both platens together (the harness's, inertial number 5e-4)
# The loose cloud's box: solid fraction 0.2, as the harness's random packing.
BOX = 0.5 * (N_CLUMPS * math.pi * DE ** 3 / 6.0 / 0.2) ** (1.0 / 3.0)  # half width, m

c = (DE ** 3 / (8.0 * SINDEX)) ** (1.0 / 3.0)
a = OMEGA * c
cmd = it.command

cmd("model new")
cmd("program load contactmodelmechanical 'contactmodelmechanical3dhertzmorph007.dll'")
cmd("model domain extent {x} {X}".format(x=-3 * BOX, X=3 * BOX))
cmd("model large-strain on")
cmd("contact cmat default model hertzmorph property dp_nratio {b} dp_sratio {b}".format(b=BETA))
cmd("wall generate box {x} {X} id 1".format(x=-BOX, X=BOX))
# Walls: material only (no shape: the model uses PFC's facet curvature 0 for that end), no friction.
cmd("wall property hm_emod {E} hm_poiss {nu} fric 0.0".format(E=E, nu=NU))

# The clump template: a bubble pack of the ellipsoid from a triangulated surface (PFC's own).
cmd("geometry generate sphere radius 1.0 resolution 0.1 name 'unit'")  # scaled to the ellipsoid below
cmd("geometry transform scale ({a},{a},{c}) range geometry-set 'unit'".format(a=a, c=c))
cmd("clump template create name 'p3' geometry 'unit' bubblepack ratio 0.3 distance 150 surfcalculate")
cmd("clump generate diameter size {d} number {n} template 'p3' box {x} {X}".format(
    d=DE, n=N_CLUMPS, x=-BOX, X=BOX))
cmd("clump attribute density {rho} damp 0.7".format(rho=RHO))
cmd("clump property hm_emod {E} hm_poiss {nu} fric {f} hm_omega {o} hm_sindex {s} hm_de {d}".format(
    E=E, nu=NU, f=FRIC_GEN, o=OMEGA, s=SINDEX, d=DE))
cmd("model mechanical timestep scale")

def wall_stresses():
    """Mean stresses on the three wall pairs (ids 1-6 of `wall generate box`: x-, x+, y-, y+,
    z-, z+) and the box size."""
    walls = [it.wall.find(i) for i in range(1, 7)]
    pos = [w.pos() for w in walls]
    size = (pos[1][0] - pos[0][0], pos[3][1] - pos[2][1], pos[5][2] - pos[4][2])
    force = [abs(walls[i].force_contact()[i // 2]) for i in range(6)]  # normal component per wall
    areas = (size[1] * size[2], size[0] * size[2], size[0] * size[1])
    sx, sy, sz = ((force[2 * k] + force[2 * k + 1]) / (2.0 * areas[k]) for k in range(3))
    return sx, sy, sz, size

def servo(ids, stress, area):
    for i in ids:
        cmd("wall servo activate true force {f} vmax 0.5 gain-factor 0.5 range id {i}".format(f=stress * area, i=i))

# Compaction to 400 kPa at friction 0.1, then friction 0.3 and equilibrium at 400 kPa.
for fric, label in ((FRIC_GEN, "compaction"), (FRIC, "equilibrium")):
    cmd("clump property fric {f}".format(f=fric))
    for _ in range(200):
        sx, sy, sz, (lx, ly, lz) = wall_stresses()
        servo((1, 2), P_CONF, ly * lz); servo((3, 4), P_CONF, lx * lz); servo((5, 6), P_CONF, lx * ly)
        cmd("model cycle 500")
        if max(abs(s / P_CONF - 1.0) for s in (sx, sy, sz)) < 0.01 and it.mech_ratio_avg() < 1e-5:
            break
    print(label, "stresses", sx, sy, sz)

# Shearing: platens (z walls) at constant speed, lateral walls servo-held at 400 kPa.
cmd("wall servo activate false range id 5 6")
cmd("wall attribute velocity-z {v} range id 5".format(v=0.5 * CLOSING_SPEED))
cmd("wall attribute velocity-z {v} range id 6".format(v=-0.5 * CLOSING_SPEED))
_, _, _, (lx0, ly0, lz0) = wall_stresses()
with open("triaxial_hertzmorph.csv", "w") as out:
    out.write("axial_strain,sigma_x,sigma_y,sigma_z,q,p\n")
    while True:
        sx, sy, sz, (lx, ly, lz) = wall_stresses()
        strain = 1.0 - lz / lz0
        out.write("{},{},{},{},{},{}\n".format(strain, sx, sy, sz, sz - 0.5 * (sx + sy), (sx + sy + sz) / 3))
        if strain >= STRAIN_END:
            break
        servo((1, 2), P_CONF, ly * lz); servo((3, 4), P_CONF, lx * lz)
        cmd("model cycle 200")
