"""The law as Python functions against the same hand calculations as the C++ tests
(tests/test_force_law.cpp, tests/test_twoparticle.cpp): P3 of the article (Omega 0.5, S 0.25,
D_e 6.3 mm) in Table 1's material (E 10 GPa, nu 0.3, rho 2500 kg/m^3, beta 0.02).

By hand: Eq 5 with S = 0.25 gives k = (D_e^3 / (8 S))^(1/3) = D_e / 2^(1/3) = 5.000313 mm = c,
a = b = Omega k = 2.500157 mm. At the tip of the long axis both principal radii are a^2 / c =
1.250078 mm, so each end's curvature sum is 2 c / a^2 and Eq 13 gives R_m = a^2 / c. Eq 14:
E_e = E / (2 (1 - nu^2)) = 1e10 / 1.82 = 5.494505e9 Pa. Eq 15 at delta = 5 um (paper):
F = (4/3) E_e sqrt(R_m) delta^(3/2) = 2.8959 N; under hertz R = R_m / 2: F / sqrt(2).
"""
import math

import numpy as np
import pytest

import hertzmorph as hm

OMEGA, S, DE = 0.5, 0.25, 0.0063
E, NU, RHO = 1e10, 0.3, 2500.0
K = DE / 2.0 ** (1.0 / 3.0)             # Eq 5's k for S = 0.25
A, C = OMEGA * K, K
R_TIP = A * A / C                       # both principal radii at the tip
E_E = E / (2.0 * (1.0 - NU * NU))       # Eq 14, two equal ends
DELTA = 5e-6


def test_semi_axes_and_back():
    a, b, c = hm.semi_axes(OMEGA, S, DE)
    assert a == pytest.approx(A, rel=1e-14) and b == pytest.approx(A, rel=1e-14) and c == pytest.approx(C, rel=1e-14)
    assert a * b * c == pytest.approx((DE / 2) ** 3, rel=1e-14)  # Eq 4: the same volume as D_e's sphere
    omega, s, de = hm.shape_parameters(a, b, c)
    assert (omega, s, de) == pytest.approx((OMEGA, S, DE), rel=1e-14)


def test_vectorised_over_arrays():
    omegas = np.array([0.5, 0.6, 0.7, 0.8, 1.0])
    a, b, c = hm.semi_axes(omegas, 0.5 * omegas, DE)   # broadcast: S = Omega / 2 for each, one D_e
    assert a.shape == (5,)
    assert np.allclose(a * b * c, (DE / 2) ** 3, rtol=1e-14, atol=0)
    assert np.allclose(a / c, omegas, rtol=1e-14, atol=0)


def test_mass_volume_sphericity():
    volume = math.pi * DE ** 3 / 6.0
    assert hm.volume(OMEGA, S, DE) == pytest.approx(volume, rel=1e-14)
    assert hm.mass(OMEGA, S, DE, RHO) == pytest.approx(RHO * volume, rel=1e-14)
    assert hm.wadell_sphericity(1.0, 1.0, DE) == pytest.approx(1.0, rel=1e-14)  # a sphere
    assert 0.0 < hm.wadell_sphericity(OMEGA, S, DE) < 1.0


def test_tip_effective_radius_eq13():
    curvature_sum = 2.0 / R_TIP
    assert hm.effective_radius(curvature_sum, curvature_sum) == pytest.approx(R_TIP, rel=1e-14)
    assert R_TIP == pytest.approx(1.2500783e-3, rel=1e-7)  # docs/pfc.md: R_m 1.2500783 mm


def test_p3_hertz_force_eq15():
    e_e = hm.effective_modulus(E, NU, E, NU)
    assert e_e == pytest.approx(E_E, rel=1e-15)
    paper = hm.hertz_force(e_e, R_TIP, DELTA)
    assert paper == pytest.approx(4.0 / 3.0 * E_E * math.sqrt(R_TIP) * DELTA ** 1.5, rel=1e-14)
    assert paper == pytest.approx(2.8959, rel=1e-4)
    assert hm.hertz_force(e_e, R_TIP, DELTA, convention="hertz") == pytest.approx(paper / math.sqrt(2.0), rel=1e-14)


def test_stiffnesses_and_dashpots():
    k_n = hm.normal_stiffness(E_E, R_TIP, DELTA)
    assert k_n == pytest.approx(E_E * math.sqrt(2.0 * R_TIP * DELTA), rel=1e-14)     # Eq 18
    m = hm.mass(OMEGA, S, DE, RHO)
    m_star = hm.effective_mass(m, m)
    assert m_star == pytest.approx(m / 2.0, rel=1e-15)
    assert hm.effective_mass(m, math.inf) == pytest.approx(m, rel=1e-15)               # a fixed wall
    assert hm.normal_dashpot_force(0.02, m_star, k_n, 1.0) == pytest.approx(2 * 0.02 * math.sqrt(m_star * k_n), rel=1e-14)
    g = E / (2.0 * (1.0 + NU))
    f_h = hm.hertz_force(E_E, R_TIP, DELTA)
    k_s = hm.shear_stiffness(g, NU, R_TIP, f_h)
    assert k_s == pytest.approx(2.0 * g ** (2.0 / 3.0) / (2.0 - NU) * (3.0 * (1.0 - NU) * R_TIP * f_h) ** (1.0 / 3.0), rel=1e-14)
    assert hm.shear_force(k_s, 0.5e-6, 0.3, f_h) == pytest.approx(min(k_s * 0.5e-6, 0.3 * f_h), rel=1e-14)  # Eq 23
    assert hm.shear_force(k_s, 1.0, 0.3, f_h) == pytest.approx(0.3 * f_h, rel=1e-14)                          # sliding


def test_twoparticle_theory_is_the_hand_calculation():
    t = hm.twoparticle_theory(OMEGA, S, DE)
    assert t["effective_radius"] == pytest.approx(R_TIP, rel=1e-12)
    assert t["hertz_force"] == pytest.approx(4.0 / 3.0 * E_E * math.sqrt(R_TIP) * DELTA ** 1.5, rel=1e-12)


@pytest.mark.parametrize("call, name", [
    (lambda: hm.semi_axes(0.0, 0.25, 0.0063), "aspect_ratio"),
    (lambda: hm.semi_axes(0.5, 0.25, float("nan")), "equivalent_diameter"),
    (lambda: hm.hertz_force(E_E, R_TIP, -1e-6), "overlap"),
    (lambda: hm.effective_modulus(E, 0.5, E, NU), "poisson_ratio_1"),
    (lambda: hm.hertz_force(E_E, R_TIP, DELTA, convention="bogus"), "convention"),
    (lambda: hm.mass(OMEGA, S, DE, 0.0), "density"),
])
def test_bad_input_is_a_value_error_naming_the_parameter(call, name):
    with pytest.raises(ValueError, match=name):
        call()
