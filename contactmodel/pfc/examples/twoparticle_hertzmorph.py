# The article's two-particle test (Section 3.1) in PFC3D 7 with the hertzmorph contact model.
# Run inside PFC3D's Python console (or `program call 'twoparticle_hertzmorph.py'`) after building
# contactmodelmechanical3dhertzmorph007.dll (docs/pfc.md). NOT RUN HERE: written without a PFC
# licence; the commands follow PFC 7's documented syntax and may need adjusting to your version.
#
# Two identical clumps of particle P3 (Omega 0.5, S 0.25, D_e 6.3 mm), tip to tip along their long
# (c, z) axes; the lower one fixed. The upper one approaches at 1 m/s from gap 0 to an overlap of
# 5 um (frictionless), then moves 0.5 um along x at 0.5 m/s with friction 0.3. Table 1 material,
# dt 1e-8 s. The contact's shape comes from the pebbles' surface properties (hm_omega, hm_sindex,
# hm_de): the model projects each pebble contact point onto the clump's ellipsoid (docs/pfc.md).
import math
import itasca as it

OMEGA, SINDEX, DE = 0.5, 0.25, 0.0063
E, NU, RHO, FRIC, BETA = 1.0e10, 0.3, 2500.0, 0.3, 0.02
DT, V_N, V_S = 1e-8, 1.0, 0.5

# Semi-axes, Eq 5: c = (D_e^3 / 8S)^(1/3), a = Omega c, b = (S/Omega) c.
c = (DE ** 3 / (8.0 * SINDEX)) ** (1.0 / 3.0)
a, b = OMEGA * c, SINDEX / OMEGA * c

def pebbles(n=9):
    """A simple bubble pack of the spheroid along its axis: n pebbles centred on z, each the
    largest sphere inside the ellipsoid at its height; the end pebbles touch the tips (radius a^2/c,
    the tip's radius of curvature)."""
    r_tip = a * a / c
    out = []
    for k in range(n):
        z = -(c - r_tip) + 2.0 * (c - r_tip) * k / (n - 1)
        # largest sphere centred at (0,0,z) inside x^2/a^2 + z^2/c^2 <= 1 (a = b here)
        r = a * math.sqrt(max(1.0 - z * z / (c * c - a * a), 0.0)) if abs(z) < c - r_tip else r_tip
        out.append((min(r, a), z))
    return out

cmd = it.command
cmd("model new")
cmd("program load contactmodelmechanical 'contactmodelmechanical3dhertzmorph007.dll'")
cmd("model domain extent -0.02 0.02")
cmd("model large-strain on")
cmd("contact cmat default model hertzmorph property dp_nratio {b} dp_sratio {b}".format(b=BETA))
spec = " ".join("{r} (0,0,{z})".format(r=r, z=z) for r, z in pebbles())
cmd("clump template create name 'p3' pebbles {n} {spec} calculate 0.005".format(n=len(pebbles()), spec=spec))
cmd("clump replicate name 'p3' position (0,0,0) id 1")
cmd("clump replicate name 'p3' position (0,0,{z}) id 2".format(z=2.0 * c))  # tips touching: gap 0
cmd("clump attribute density {rho}".format(rho=RHO))
# Surface properties of the pebbles: material and shape (inherited by the contact model).
cmd("clump property hm_emod {E} hm_poiss {nu} fric 0.0 hm_omega {o} hm_sindex {s} hm_de {d}".format(
    E=E, nu=NU, o=OMEGA, s=SINDEX, d=DE))
cmd("clump fix velocity spin range id 1")
cmd("clump fix velocity spin range id 2")
cmd("model timestep fix {dt}".format(dt=DT))

def tip_contact():
    for con in it.contact.list():  # the tip pebbles' contact
        if con.prop("hm_fh") > 0.0:
            return con
    return None

# Normal stage: 5 um at 1 m/s.
cmd("clump attribute velocity (0,0,{v}) range id 2".format(v=-V_N))
cmd("model cycle {n}".format(n=int(round(5e-6 / (V_N * DT)))))
con = tip_contact()
print("normal: hm_fh = {:.6g} N, hm_fdn = {:.6g} N, hm_rm = {:.6g} m".format(
    con.prop("hm_fh"), con.prop("hm_fdn"), con.prop("hm_rm")))
# Shear stage: friction 0.3 on the pebbles (the model inherits it), 0.5 um at 0.5 m/s.
cmd("clump property fric {f}".format(f=FRIC))
cmd("clump attribute velocity ({v},0,0) range id 2".format(v=V_S))
cmd("model cycle {n}".format(n=int(round(0.5e-6 / (V_S * DT)))))
con = tip_contact()
fs = con.prop("hm_fs")
print("shear: |elastic| = {:.6g} N, |dashpot| = {:.6g} N".format(
    math.hypot(fs[1], fs[2]), math.hypot(*con.prop("hm_fsd")[1:])))
