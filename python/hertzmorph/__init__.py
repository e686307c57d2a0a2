"""hertzmorph from Python: the article's contact law as functions of numpy arrays (docs/python.md).

    import hertzmorph as hm
    a, b, c = hm.semi_axes(0.5, 0.25, 0.0063)          # Eq 5, m
    F = hm.hertz_force(hm.effective_modulus(1e10, 0.3, 1e10, 0.3), 1.25e-3, 5e-6)   # Eq 15, N

Every function takes scalars or numpy arrays (broadcast together) in SI units and refuses a value
outside its range with ValueError naming the parameter, the value and the range, as the command
line does.
"""
from ._hertzmorph import (  # noqa: F401
    __version__,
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
