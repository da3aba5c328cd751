"""Closed forms and fitted film formulas for line contacts, each with its source.

Symbols: w load per length [N/m], R equivalent radius [m], E' reduced modulus [Pa],
eta0 ambient viscosity [Pa s], alpha pressure-viscosity coefficient [1/Pa],
u_mean = (u1 + u2)/2 the entrainment (mean) speed [m/s]. See docs/validation.md.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np

from vtlib import _validate as V


class HertzLineContact(NamedTuple):
    """Hertz line contact: half-width b [m], peak pressure p_H [Pa]; unpacks as (b, p_H)."""

    half_width: float
    max_pressure: float


def _hertz_inputs(load_per_length, radius, e_prime):
    """(w, R, E') checked finite and > 0: floats, or float arrays where given arrays."""
    out = []
    for name, value, unit in (
        ("load_per_length", load_per_length, "N/m"),
        ("radius", radius, "m"),
        ("e_prime", e_prime, "Pa"),
    ):
        check = V.positive if np.ndim(value) == 0 else V.positive_array
        out.append(check(name, value, unit))
    return out


def _float_or_array(x):
    return float(x) if np.ndim(x) == 0 else x


def _half_width(w, R, ep):
    """b = sqrt(8 w R/(pi E')), unchecked: the solvers' inner loops, on checked inputs."""
    if np.ndim(w) == np.ndim(R) == np.ndim(ep) == 0:
        return math.sqrt(8.0 * w * R / (math.pi * ep))
    return np.sqrt(8 * w * R / (np.pi * ep))


def hertz_half_width(load_per_length, radius, e_prime):
    """Hertz half-width b = sqrt(8 w R/(pi E')) [m] (Johnson, Contact Mechanics, 4.3).

    Floats give a float, arrays an array (broadcast).
    """
    return _half_width(*_hertz_inputs(load_per_length, radius, e_prime))


def hertz_line_contact(load_per_length, radius, e_prime) -> HertzLineContact:
    """b = sqrt(8 w R/(pi E')), p_H = sqrt(w E'/(2 pi R)) (Johnson, Contact Mechanics, 4.3).

    Floats give floats, arrays arrays (broadcast).
    """
    w, R, ep = _hertz_inputs(load_per_length, radius, e_prime)
    return HertzLineContact(
        _half_width(w, R, ep), _float_or_array(np.sqrt(w * ep / (2 * np.pi * R)))
    )


def moes_parameters(load_per_length, radius, e_prime, mean_velocity, eta0, alpha):
    """Moes M = W' U_sum^(-1/2), L = G U_sum^(1/4) with the SUM speed U_sum = eta0 2 u_mean/(E'R).

    Source: Moes (1992), as in Venner & Lubrecht, Multilevel Methods in Lubrication (2000).
    Returns (M, L).
    """
    w = V.positive("load_per_length", load_per_length, "N/m")
    R = V.positive("radius", radius, "m")
    ep = V.positive("e_prime", e_prime, "Pa")
    u = V.positive("mean_velocity", abs(mean_velocity), "m/s")
    eta0 = V.positive("eta0", eta0, "Pa s")
    alpha = V.non_negative("alpha", alpha, "1/Pa")
    u_sum = eta0 * 2 * u / (ep * R)
    return w / (ep * R) * u_sum**-0.5, alpha * ep * u_sum**0.25


def moes_state(M, L, speed_number, radius, e_prime, eta0):
    """The load, speed and pressure-viscosity coefficient of Moes's groups (inverse of
    :func:`moes_parameters` at a given speed number U = eta0 u_mean/(E' R)).

    w = M sqrt(2 U) E' R, u_mean = U E' R/eta0, alpha = L/(E' (2 U)^(1/4)) (U_sum = 2 U).
    Returns (load_per_length [N/m], mean_velocity [m/s], alpha [1/Pa]).
    """
    M = V.positive("M", M, "(-)")
    L = V.non_negative("L", L, "(-)")
    U = V.positive("speed_number", speed_number, "(-)")
    R = V.positive("radius", radius, "m")
    ep = V.positive("e_prime", e_prime, "Pa")
    eta0 = V.positive("eta0", eta0, "Pa s")
    return M * math.sqrt(2.0 * U) * ep * R, U * ep * R / eta0, L / (ep * (2.0 * U) ** 0.25)


def moes_dimensionless_film(M, L):
    """Moes's dimensionless central film H = (h_c/R) U_sum^(-1/2) of the groups M and L.

    H = [(H_RI^(7/3) + H_EI^(7/3))^(3s/7) + (H_RP^(-7/2) + H_EP^(-7/2))^(-2s/7)]^(1/s),
    H_RI = 3/M, H_EI = 2.621 M^(-1/5), H_RP = 1.287 L^(2/3), H_EP = 1.311 M^(-1/8) L^(3/4),
    s = (7 + 8 exp(-2 H_EI/H_RI))/5 (the second term only for L > 0). Fitted to Newtonian,
    isothermal, Barus, incompressible solutions (Moes 1992; Venner & Lubrecht 2000,
    eq. 5.21); its rigid term 3/M is not the exact rigid solution (docs/validation.md), so
    compare only where the elastic terms dominate (M >~ 5).
    """
    hri = 3.0 / M
    hei = 2.621 * M**-0.2
    s = (7.0 + 8.0 * math.exp(-2.0 * hei / hri)) / 5.0
    a = (hri ** (7 / 3) + hei ** (7 / 3)) ** (3 * s / 7)
    if L > 0.0:
        hrp = 1.287 * L ** (2 / 3)
        hep = 1.311 * M**-0.125 * L**0.75
        a += (hrp**-3.5 + hep**-3.5) ** (-2 * s / 7)
    return a ** (1 / s)


@numba.njit(cache=True, nogil=True)
def moes_dimensionless_film_slope(M, L):
    """(H, d ln H/d ln M) of :func:`moes_dimensionless_film` at fixed L, the slope exact
    (compiled: the film evaluator's kernel calls it for every state)."""
    hri = 3.0 / M
    hei = 2.621 * M**-0.2
    r = hei / hri
    ex = math.exp(-2.0 * r)
    s = (7.0 + 8.0 * ex) / 5.0
    ds = -2.56 * r * ex  # ds/d ln M, with d r/d ln M = 0.8 r
    a73, b73 = hri ** (7 / 3), hei ** (7 / 3)
    B = a73 + b73
    dB = -(7 / 3) * a73 - (7 / 15) * b73
    lnB = math.log(B)
    A = math.exp(3.0 * s / 7.0 * lnB)
    dA = A * (3.0 / 7.0 * ds * lnB + 3.0 * s / 7.0 * dB / B)
    if L > 0.0:
        hrp = 1.287 * L ** (2 / 3)
        cp = (1.311 * M**-0.125 * L**0.75) ** -3.5
        C = hrp**-3.5 + cp
        lnC = math.log(C)
        Ap = math.exp(-2.0 * s / 7.0 * lnC)
        dA += Ap * (-2.0 / 7.0 * ds * lnC - 2.0 * s / 7.0 * 0.4375 * cp / C)
        A += Ap
    lnA = math.log(A)
    return math.exp(lnA / s), dA / (A * s) - lnA * ds / (s * s)


def moes_central_film(load_per_length, radius, e_prime, mean_velocity, eta0, alpha):
    """Central film thickness h_c [m] from Moes's line-contact formula,
    h_c = R U_sum^(1/2) H(M, L) (:func:`moes_dimensionless_film`, :func:`moes_parameters`)."""
    M, L = moes_parameters(load_per_length, radius, e_prime, mean_velocity, eta0, alpha)
    u_sum = eta0 * 2 * abs(mean_velocity) / (e_prime * radius)
    return moes_dimensionless_film(M, L) * radius * u_sum**0.5


def _hamrock_groups(w, R, ep, u, eta0, alpha):
    w = V.positive("load_per_length", w, "N/m")
    R = V.positive("radius", R, "m")
    ep = V.positive("e_prime", ep, "Pa")
    u = V.positive("mean_velocity", abs(u), "m/s")
    return w / (ep * R), V.positive("eta0", eta0, "Pa s") * u / (ep * R), alpha * ep


def pan_hamrock_min_film(load_per_length, radius, e_prime, mean_velocity, eta0, alpha):
    """h_min [m] = R 1.714 W'^(-0.128) U^(0.694) G^(0.568) (mean speed U).

    Source: Pan & Hamrock (1989), Hamrock, Schmid & Jacobson, Fundamentals of Fluid Film
    Lubrication, eq. 18.72; fitted to isothermal Newtonian solutions with Roelands viscosity
    and Dowson-Higginson density.
    """
    wp, u, g = _hamrock_groups(load_per_length, radius, e_prime, mean_velocity, eta0, alpha)
    return radius * 1.714 * wp**-0.128 * u**0.694 * g**0.568


def pan_hamrock_central_film(load_per_length, radius, e_prime, mean_velocity, eta0, alpha):
    """h_c [m] = R 2.922 W'^(-0.166) U^(0.692) G^(0.470) (Pan & Hamrock 1989)."""
    wp, u, g = _hamrock_groups(load_per_length, radius, e_prime, mean_velocity, eta0, alpha)
    return radius * 2.922 * wp**-0.166 * u**0.692 * g**0.470


def dowson_higginson_min_film(load_per_length, radius, e_prime, mean_velocity, eta0, alpha):
    """h_min [m] = R 2.65 U^0.70 G^0.54 W'^(-0.13) (Dowson & Higginson 1966/1977)."""
    wp, u, g = _hamrock_groups(load_per_length, radius, e_prime, mean_velocity, eta0, alpha)
    return radius * 2.65 * u**0.70 * g**0.54 * wp**-0.13


def martin_rigid_film(load_per_length, radius, mean_velocity, eta0):
    """Rigid-isoviscous film h0 = 4.895 eta0 u_mean R / w [m] (Martin 1916, Reynolds outlet)."""
    w = V.positive("load_per_length", load_per_length, "N/m")
    return 4.895 * eta0 * abs(mean_velocity) * radius / w


SQUEEZE_CYLINDER_COEFFICIENT = 3.0 * math.sqrt(2.0) * math.pi
"""w_sq h^(3/2) / (eta0 R^(3/2) (-dh/dt)) for a rigid cylinder approaching a plane."""


def rigid_squeeze_film_damping(radius, film_thickness, eta0):
    """Squeeze-film damping per unit length c' = 3 sqrt(2) pi eta0 R^(3/2) / h^(3/2) [N s/m^2].

    A rigid cylinder of radius R approaches a plane through an isoviscous, incompressible film;
    h = h0 + x^2/(2R) with h0 the gap on the centre line. Reynolds with the squeeze term only,
    d/dx(h^3/(12 eta0) dp/dx) = dh/dt, p = 0 far away (on approach the pressure is positive
    everywhere: no cavitation), gives dp/dx = 12 eta0 V x/h^3 with V = -dh/dt > 0 and, by parts,
    w = int p dx = 12 eta0 V int x^2/h^3 dx = 12 eta0 V (pi/8) (2R)^(3/2)/h0^(3/2), i.e.
    w_sq = c' V. Source: the normal approach of a cylinder and a plane in the squeeze-film
    chapter of Hamrock, Schmid & Jacobson, Fundamentals of Fluid Film Lubrication (2004).
    Valid where the film is much thicker than the elastic deflection of the surfaces (rigid)
    and the pressure too low to raise the viscosity (isoviscous); near an EHL conjunction it
    over-estimates the squeeze force.

    Parameters
    ----------
    radius : float
        Equivalent radius R [m].
    film_thickness : float
        Centre-line gap h0 [m].
    eta0 : float
        Viscosity [Pa s].

    Returns
    -------
    float
        Damping per unit length [N s/m^2] (multiply by the cam width for N s/m).
    """
    R = V.positive("radius", radius, "m")
    h = V.positive("film_thickness", film_thickness, "m")
    eta0 = V.positive("eta0", eta0, "Pa s")
    return SQUEEZE_CYLINDER_COEFFICIENT * eta0 * (R / h) ** 1.5


def rigid_squeeze_film_load(radius, film_thickness, approach_velocity, eta0):
    """Squeeze-film load per unit length w_sq = 3 sqrt(2) pi eta0 R^(3/2) V / h^(3/2) [N/m].

    ``approach_velocity`` V = -dh/dt [m/s]: positive while the film thins; a separating film
    (V <= 0) cavitates and carries no load (returns 0). See ``rigid_squeeze_film_damping``.
    """
    v = V.finite("approach_velocity", approach_velocity, "m/s")
    c = rigid_squeeze_film_damping(radius, film_thickness, eta0)
    return c * v if v > 0.0 else 0.0
